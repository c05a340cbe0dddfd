#!/usr/bin/env python3
"""Checks the book (docs/) and README.md without mdBook (Python 3.11 standard library only).

    python3 scripts/check_book.py [--ftc target/release/ftc] [--root DIR]
    python3 scripts/check_book.py --self-test [--ftc target/release/ftc]

Checks:
  * every page listed in docs/src/SUMMARY.md exists, and every .md under docs/src is listed;
  * every relative link of every page and of README.md points at a file that exists, and
    every `#anchor` (in the same page or another .md) names a heading of that page, with ids
    computed as mdBook 0.5 does (the heading's text after smart punctuation, lowercased;
    alphanumerics, `_` and `-` kept, whitespace to `-`, everything else dropped; repeats get
    -1, -2, ...; `{#id}` wins);
    a page of the book links nowhere outside docs/src (mdBook would not copy the target);
  * no issue numbers (the word issue followed by a number, or a hash and a number) in the book
    or README.md;
  * every `<!-- generated: NAME (...) -->` block is closed by `<!-- end generated -->`, its NAME
    is a block of scripts/book/regenerate.py, and each of those blocks is in the book once;
  * with --ftc: every `ftc COMMAND [SUBCOMMAND]` in a code block or an inline code span of the
    book (the generated CLI page aside) and of README.md exists in `ftc --help` (`ftc COMMAND
    --help` for the nested ones), every `--flag` used with it is in that command's --help, and
    docs/src/reference/cli.md is what scripts/book/cli_reference.py would write.

Prints every problem as FILE:LINE: what, and exits 1 if there is any.
--self-test builds broken copies of the book in a temporary folder and checks that each
planted problem is found (and that the book itself passes).
"""
from __future__ import annotations

import argparse
import re
import shlex
import shutil
import subprocess
import sys
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE / "book"))

FENCE = re.compile(r"^\s*(```+|~~~+)\s*([A-Za-z0-9_+-]*)")
HEADING = re.compile(r"^(#{1,6})\s+(.*?)\s*#*\s*$")
LINK = re.compile(r"(?<!\\)!?\[(?P<text>(?:[^\[\]]|\[[^\]]*\])*)\]\((?P<target><[^>]*>|[^()\s]*(?:\([^()\s]*\)[^()\s]*)*)(?:\s+\"[^\"]*\")?\)")
REFDEF = re.compile(r"^\s{0,3}\[[^\]]+\]:\s*(\S+)")
HTML_HREF = re.compile(r"""<a\s[^>]*href=["']([^"']+)["']""")
ISSUE_WORD, HASH = "iss" + "ue", "#"
ISSUE = re.compile(r"\bissues?\s+#?\d+|(?<![&\w/])#\d+\b", re.IGNORECASE)
GEN_BEGIN = re.compile(r"<!-- generated: ([^ ]+) \(")
GEN_END = "<!-- end generated -->"
SHELL_LANGS = {"", "sh", "bash", "shell", "console", "zsh"}
# A repository file named in code: a path under one of these folders, with an extension.
REPO_PATH = re.compile(r"(?<![\w./-])((?:scenarios|sweeps|campaigns|examples|python/examples|python/benchmarks|scripts|include)/[\w./-]*\w\.(?:toml|py|c|h|sh|xml|urdf))(?![\w/])")
STARTERS = {"|", "||", "&&", ";", "time", "exec", "then", "do", "sudo", "$(", "`"}


@dataclass
class Page:
    path: Path
    lines: list[str]
    # per line: None outside code fences, else the fence's language
    code: list[str | None] = field(default_factory=list)

    @staticmethod
    def read(path: Path) -> "Page":
        lines = path.read_text().splitlines()
        code: list[str | None] = []
        fence, lang = None, None
        for line in lines:
            m = FENCE.match(line)
            if fence is None and m:
                fence, lang = m.group(1), m.group(2).lower()
                code.append("fence")
            elif fence is not None and line.strip().startswith(fence[0] * len(fence)) and line.strip().strip(fence[0]) == "":
                fence = None
                code.append("fence")
            else:
                code.append(lang if fence is not None else None)
        return Page(path, lines, code)


class Problems:
    def __init__(self, root: Path):
        self.root = root
        self.items: list[str] = []

    def add(self, path: Path, line: int, what: str) -> None:
        try:
            shown = path.relative_to(self.root)
        except ValueError:
            shown = path
        self.items.append(f"{shown}:{line}: {what}")


# --- headings and anchors -------------------------------------------------------------------


def inline_text(md: str) -> str:
    """The text mdBook would see in a heading: code spans' content, link texts, no markup."""
    out, i = [], 0
    for m in re.finditer(r"(`+)(.+?)\1", md):
        out.append(plain(md[i:m.start()]))
        out.append(m.group(2))
        i = m.end()
    out.append(plain(md[i:]))
    return "".join(out)


def plain(s: str) -> str:
    # mdBook's default smart punctuation turns -- and --- into dashes outside code (dropped from ids)
    s = s.replace("---", "\u2014").replace("--", "\u2013")
    s = re.sub(r"!?\[([^\]]*)\]\([^)]*\)", r"\1", s)
    s = re.sub(r"<[^>]+>", "", s)
    s = re.sub(r"&[a-z]+;|&#\d+;", "", s)
    s = s.replace("\\", "")
    return re.sub(r"(\*{1,3})(.+?)\1", r"\2", s).replace("*", "")


def heading_id(text: str) -> str:
    """mdBook 0.5 (mdbook-html, utils::id_from_content)."""
    out = []
    for ch in text.strip().lower():
        if ch.isalnum() or ch in "_-":
            out.append(ch)
        elif ch.isspace():
            out.append("-")
    return "".join(out)


def anchors(page: Page) -> set[str]:
    used: set[str] = set()
    for line, code in zip(page.lines, page.code):
        if code is not None:
            continue
        m = HEADING.match(line)
        if not m:
            continue
        text = m.group(2)
        explicit = re.search(r"\s*\{#([^}\s]+)[^}]*\}\s*$", text)
        if explicit:
            used.add(explicit.group(1))
            continue
        base = heading_id(inline_text(text))
        ident, n = base, 0
        while ident in used:
            n += 1
            ident = f"{base}-{n}"
        used.add(ident)
    return used


# --- the checks -----------------------------------------------------------------------------


def summary_pages(src: Path, p: Problems) -> list[Path]:
    summary = src / "SUMMARY.md"
    if not summary.exists():
        p.add(summary, 0, "SUMMARY.md is missing")
        return []
    pages = []
    page = Page.read(summary)
    for n, (line, code) in enumerate(zip(page.lines, page.code), 1):
        if code is not None:
            continue
        for m in LINK.finditer(line):
            target = m.group("target").strip("<>")
            if not target:
                continue  # a draft chapter
            f = (src / target.split("#")[0]).resolve()
            pages.append(f)
            if not f.is_file():
                p.add(summary, n, f"listed page {target} does not exist")
    for f in sorted(src.rglob("*.md")):
        if f.resolve() != summary.resolve() and f.resolve() not in pages:
            p.add(f, 1, "page is not listed in SUMMARY.md")
    return pages


def link_targets(page: Page):
    """(line number, target) of every link outside code."""
    for n, (line, code) in enumerate(zip(page.lines, page.code), 1):
        if code is not None:
            continue
        stripped = re.sub(r"(`+).+?\1", lambda m: " " * len(m.group(0)), line)
        for m in LINK.finditer(stripped):
            yield n, m.group("target").strip("<>")
        m = REFDEF.match(stripped)
        if m:
            yield n, m.group(1)
        for m in HTML_HREF.finditer(stripped):
            yield n, m.group(1)


def check_links(page: Page, src: Path, in_book: bool, p: Problems, cache: dict) -> None:
    for n, target in link_targets(page):
        if re.match(r"^[a-z][a-z0-9+.-]*:", target, re.IGNORECASE) or target.startswith("//"):
            continue  # http:, https:, mailto:
        file, _, anchor = target.partition("#")
        if file:
            f = (page.path.parent / file).resolve()
            if not f.exists():
                p.add(page.path, n, f"broken link: {target} ({file} does not exist)")
                continue
            if in_book and src.resolve() not in f.parents and f != src.resolve():
                p.add(page.path, n, f"link leaves the book: {target} (mdBook does not copy it; name the path in code instead)")
                continue
        else:
            f = page.path.resolve()
        if anchor:
            if f.suffix != ".md" or not f.is_file():
                continue
            if f not in cache:
                cache[f] = anchors(Page.read(f))
            if anchor not in cache[f]:
                p.add(page.path, n, f"broken anchor: {target} (no heading with id '{anchor}' in {f.name})")


def check_issue_numbers(page: Page, p: Problems) -> None:
    for n, line in enumerate(page.lines, 1):
        if "<!--" in line and "generated" in line:
            continue
        m = ISSUE.search(line)
        if m:
            p.add(page.path, n, f"issue number '{m.group(0)}': say what it is instead")


def check_generated(pages: list[Page], p: Problems) -> None:
    try:
        from regenerate import GENERATORS
    except Exception as e:  # pragma: no cover - a broken generator package
        p.add(HERE / "book" / "regenerate.py", 1, f"cannot import the generator list: {e}")
        return
    known = {b: g for g, bs in GENERATORS.items() for b in bs}
    seen: dict[str, tuple[Path, int]] = {}
    for page in pages:
        open_block = None
        for n, (line, code) in enumerate(zip(page.lines, page.code), 1):
            if code is not None:
                continue
            m = GEN_BEGIN.search(line)
            if m:
                if open_block:
                    p.add(page.path, n, f"generated block '{m.group(1)}' starts inside block '{open_block[0]}' (no '{GEN_END}' before it)")
                name = m.group(1)
                open_block = (name, n)
                if name not in known:
                    p.add(page.path, n, f"generated block '{name}' is not a block of scripts/book/regenerate.py")
                if name in seen:
                    p.add(page.path, n, f"generated block '{name}' appears twice (also {seen[name][0].name}:{seen[name][1]})")
                seen[name] = (page.path, n)
            elif GEN_END in line:
                if not open_block:
                    p.add(page.path, n, f"'{GEN_END}' without a generated block")
                open_block = None
        if open_block:
            p.add(page.path, open_block[1], f"generated block '{open_block[0]}' has no '{GEN_END}'")
    for name, group in known.items():
        if name not in seen:
            p.add(HERE / "book" / "regenerate.py", 1, f"block '{name}' of generator '{group}' is in no page of the book")


# --- commands against the CLI ---------------------------------------------------------------


class Cli:
    def __init__(self, binary: str):
        self.binary = binary
        self.cache: dict[tuple[str, ...], str | None] = {}

    def help(self, path: tuple[str, ...]) -> str | None:
        if path not in self.cache:
            r = subprocess.run([self.binary, *path, "--help"], capture_output=True, text=True)
            self.cache[path] = r.stdout if r.returncode == 0 else None
        return self.cache[path]

    def subcommands(self, path: tuple[str, ...]) -> list[str]:
        from cli_reference import subcommands

        text = self.help(path)
        return subcommands(text) if text else []

    def flags(self, path: tuple[str, ...]) -> set[str]:
        text = self.help(path) or ""
        return set(re.findall(r"(?<![\w-])(--[a-z0-9][a-z0-9-]*)", text)) | {"--help"}


def tokens(text: str) -> list[str]:
    try:
        return shlex.split(text, comments=False, posix=True)
    except ValueError:
        return text.split()


def strip_comment(line: str) -> str:
    return re.sub(r"(^|\s)#.*$", "", line)


def is_ftc(tok: str) -> bool:
    return "=" not in tok and (tok == "ftc" or tok.endswith("/ftc"))


def check_command(words: list[str], cli: Cli, where: tuple[Path, int], p: Problems) -> None:
    """WORDS start after `ftc`; checks the (nested) subcommand and every --flag up to the next ftc."""
    if not words:
        return
    path: tuple[str, ...] = ()
    i = 0
    if words[0].startswith("-"):
        pass  # ftc --help / --version
    else:
        while i < len(words):
            subs = cli.subcommands(path)
            if not subs:
                break
            w = words[i]
            if w not in subs:
                name = " ".join(("ftc",) + path + (w,))
                p.add(where[0], where[1], f"`{name}`: no such command (`ftc {' '.join(path + ('--help',))}` lists {', '.join(subs)})")
                return
            path += (w,)
            i += 1
    allowed = cli.flags(path)
    for w in words[i:]:
        for flag in re.findall(r"(?<![\w-])(--[a-z0-9][a-z0-9-]*)", w):
            if flag not in allowed:
                p.add(where[0], where[1], f"`ftc {' '.join(path)} {flag}`: no such flag in `ftc {' '.join(path)} --help`")


def check_commands(page: Page, cli: Cli, p: Problems) -> None:
    for n, (line, code) in enumerate(zip(page.lines, page.code), 1):
        texts = []
        if code is None:
            texts = [m.group(2) for m in re.finditer(r"(`+)(.+?)\1", line)]
            texts = [t for t in texts if re.match(r"^\s*(\S*/)?ftc\s", t)]
        elif code in SHELL_LANGS:
            texts = [strip_comment(line)]
        for text in texts:
            for words in invocations(tokens(text)):
                check_command(words, cli, (page.path, n), p)


def invocations(toks: list[str]) -> list[list[str]]:
    """The argument lists of every ftc invocation in a shell line: `ftc ...` or `.../ftc ...` at
    the start of a command (after `|`, `&&`, `;`, env assignments), and `cargo run -p ftc -- ...`."""
    starts = []
    for k, t in enumerate(toks):
        prev = toks[k - 1] if k else None
        if is_ftc(t) and (prev is None or prev in STARTERS or ("=" in prev and not prev.startswith("-"))):
            starts.append((k, k + 1))
        elif t == "ftc" and prev in ("-p", "--package", "--bin") and "--" in toks[k:]:
            starts.append((k, toks.index("--", k) + 1))
    out = []
    for i, (k, first) in enumerate(starts):
        end = starts[i + 1][0] if i + 1 < len(starts) else len(toks)
        words = []
        for t in toks[first:end]:
            if t in (">", ">>", "2>", "<", "&&", ";", "||") or t.startswith((">", "2>")):
                break
            if t != "|":
                words.append(t)
        out.append(words)
    return out


def repo_paths(page: Page) -> list[tuple[int, str]]:
    """(line, path) of every repository file named in a code block or an inline code span."""
    out = []
    for n, (line, code) in enumerate(zip(page.lines, page.code), 1):
        if code == "fence":
            continue
        texts = [m.group(2) for m in re.finditer(r"(`+)(.+?)\1", line)] if code is None else [line]
        for text in texts:
            out += [(n, m.group(1)) for m in REPO_PATH.finditer(text)]
    return out


def check_repo_paths(page: Page, root: Path, p: Problems) -> None:
    for n, path in repo_paths(page):
        if not (root / path).exists():
            p.add(page.path, n, f"{path} does not exist in the repository")


def check_c_page(root: Path, src: Path, p: Problems) -> None:
    import c_reference

    header, page = root / "include" / "ftc.h", src / "reference" / "c-api.md"
    if header.is_file() and (not page.is_file() or page.read_text() != c_reference.render(header.read_text())):
        p.add(page, 1, "out of date with include/ftc.h: run python3 scripts/book/c_reference.py")


# --- driver ---------------------------------------------------------------------------------


def check(root: Path, binary: str | None) -> list[str]:
    src = root / "docs" / "src"
    readme = root / "README.md"
    p = Problems(root)
    if not (root / "docs" / "book.toml").is_file():
        p.add(root / "docs" / "book.toml", 0, "book.toml is missing")
    summary_pages(src, p)
    book_pages = [Page.read(f) for f in sorted(src.rglob("*.md"))]
    pages = book_pages + ([Page.read(readme)] if readme.is_file() else [])
    if not readme.is_file():
        p.add(readme, 0, "README.md is missing")
    cache: dict = {}
    for page in pages:
        check_links(page, src, page.path != readme, p, cache)
        check_issue_numbers(page, p)
        check_repo_paths(page, root, p)
    check_generated(book_pages, p)
    check_c_page(root, src, p)
    if binary:
        cli = Cli(binary)
        if cli.help(()) is None:
            p.add(Path(binary), 0, "cannot run `--help`")
        else:
            cli_page = (src / "reference" / "cli.md").resolve()
            for page in pages:
                if page.path.resolve() != cli_page:
                    check_commands(page, cli, p)
            import cli_reference

            want = cli_reference.render(binary)
            if not cli_page.is_file() or cli_page.read_text() != want:
                p.add(cli_page, 1, f"out of date with `ftc --help`: run python3 scripts/book/cli_reference.py --ftc {binary}")
    return p.items


def self_test(binary: str | None) -> int:
    """Plants one problem of each kind in a copy of the book and checks each is reported."""
    root = HERE.parent
    clean = check(root, binary)
    failures = []
    if clean:
        failures.append("the book itself has problems:\n  " + "\n  ".join(clean))
    plants = [
        ("missing page", lambda t: (t / "docs/src/guide/quick-start.md").unlink(), "listed page guide/quick-start.md does not exist"),
        ("unlisted page", lambda t: (t / "docs/src/guide/orphan.md").write_text("# Orphan\n"), "orphan.md:1: page is not listed in SUMMARY.md"),
        ("broken link", lambda t: append(t / "docs/src/guide/scenarios.md", "See [nowhere](no-such-page.md).\n"), "broken link: no-such-page.md"),
        ("broken anchor", lambda t: append(t / "docs/src/guide/scenarios.md", "See [the field](../reference/scenario.md#no-such-field).\n"), "broken anchor: ../reference/scenario.md#no-such-field"),
        ("broken own anchor", lambda t: append(t / "README.md", "Back to [the top](#no-such-heading).\n"), "broken anchor: #no-such-heading"),
        ("link out of the book", lambda t: (touch(t / "include/ftc.h"), append(t / "docs/src/guide/c.md", "The [header](../../../include/ftc.h).\n")), "link leaves the book"),
        # Planted numbers are assembled so that this file names none itself.
        ("issue number", lambda t: append(t / "docs/src/design/determinism.md", f"As asked in {ISSUE_WORD} 12.\n"), f"issue number '{ISSUE_WORD} 12'"),
        ("issue hash", lambda t: append(t / "README.md", f"Fixed in {HASH}11.\n"), f"issue number '{HASH}11'"),
        ("unclosed generated block", lambda t: append(t / "docs/src/results/speed.md", "<!-- generated: paper-rms (ftc paper) -->\n| x |\n"), "appears twice"),
        ("unknown generated block", lambda t: append(t / "docs/src/results/speed.md", "<!-- generated: no-such-table (ftc paper) -->\n<!-- end generated -->\n"), "'no-such-table' is not a block"),
        ("missing repository file", lambda t: append(t / "docs/src/guide/sweeps.md", "```sh\nftc sweep sweeps/no-such-sweep.toml --out DIR\n```\n"), "sweeps/no-such-sweep.toml does not exist"),
        ("stale C page", lambda t: append(t / "docs/src/reference/c-api.md", "\nedited by hand\n"), "out of date with include/ftc.h"),
    ]
    if binary:
        plants += [
            ("unknown command", lambda t: append(t / "docs/src/guide/quick-start.md", "```sh\nftc simulate --out DIR\n```\n"), "`ftc simulate`: no such command"),
            ("unknown nested command", lambda t: append(t / "README.md", "```sh\nftc robot export puma560\n```\n"), "`ftc robot export`: no such command"),
            ("unknown flag", lambda t: append(t / "docs/src/guide/sweeps.md", "```sh\nftc sweep sweeps/fault-1000.toml --out DIR --threads 4\n```\n"), "`ftc sweep --threads`: no such flag"),
            ("unknown flag inline", lambda t: append(t / "docs/src/guide/scenarios.md", "Run `ftc run --scenario paper-fault --seed 3 --out D`.\n"), "`ftc run --seed`: no such flag"),
            ("stale CLI page", lambda t: append(t / "docs/src/reference/cli.md", "\nedited by hand\n"), "out of date with `ftc --help`"),
        ]
    for what, plant, expect in plants:
        with tempfile.TemporaryDirectory(prefix="check-book-") as tmp:
            t = Path(tmp)
            copy_book(root, t)
            plant(t)
            found = check(t, binary)
            if not any(expect in x for x in found):
                failures.append(f"planted '{what}' not found (expected '{expect}'); found:\n  " + "\n  ".join(found))
    # every problem at once, in one broken book
    with tempfile.TemporaryDirectory(prefix="check-book-") as tmp:
        t = Path(tmp)
        copy_book(root, t)
        for _, plant, _ in plants[1:]:
            plant(t)
        found = check(t, binary)
        missing = [e for _, _, e in plants[1:] if not any(e in x for x in found)]
        if missing:
            failures.append("with every problem planted at once, not found: " + "; ".join(missing))
    if failures:
        print("self-test FAILED:\n" + "\n".join(failures))
        return 1
    print(f"self-test passed: the book is clean and each of {len(plants)} planted problems is reported")
    return 0


def touch(path: Path) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.touch()


def append(path: Path, text: str) -> None:
    with open(path, "a") as fh:
        fh.write("\n" + text)


def copy_book(root: Path, to: Path) -> None:
    """docs/ and README.md, and a stand-in for every repository file they link to."""
    shutil.copytree(root / "docs", to / "docs", ignore=shutil.ignore_patterns("book"))
    shutil.copy(root / "README.md", to / "README.md")
    (to / "include").mkdir(exist_ok=True)
    shutil.copy(root / "include" / "ftc.h", to / "include" / "ftc.h")
    for src in [root / "README.md"] + sorted((root / "docs" / "src").rglob("*.md")):
        page = Page.read(src)
        for _, path in repo_paths(page):
            if (root / path).is_file() and not (to / path).exists():
                (to / path).parent.mkdir(parents=True, exist_ok=True)
                (to / path).write_text("")
        for _, target in link_targets(page):
            file = target.partition("#")[0]
            if not file or re.match(r"^[a-z][a-z0-9+.-]*:", file, re.IGNORECASE):
                continue
            real = (src.parent / file).resolve()
            try:
                rel = real.relative_to(root.resolve())
            except ValueError:
                continue
            mirror = to / rel
            if real.exists() and not mirror.exists():
                if real.is_dir():
                    mirror.mkdir(parents=True, exist_ok=True)
                else:
                    mirror.parent.mkdir(parents=True, exist_ok=True)
                    mirror.write_text("")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--ftc", help="the ftc binary: also check commands, flags and the CLI page")
    ap.add_argument("--root", type=Path, default=HERE.parent, help="repository root (default: this script's)")
    ap.add_argument("--self-test", action="store_true")
    a = ap.parse_args(argv)
    if a.self_test:
        return self_test(a.ftc)
    problems = check(a.root, a.ftc)
    for x in problems:
        print(x)
    if problems:
        print(f"{len(problems)} problem(s)")
        return 1
    print("book ok")
    return 0


if __name__ == "__main__":
    sys.exit(main())
