"""Shared helpers of the book's table generators (Python 3.11 standard library only).

A generated block in a page of the book is

    <!-- generated: NAME (COMMAND) -->
    ...table...
    <!-- end generated -->

`replace_block` rewrites what lies between the two markers of NAME and leaves everything else
of the page, the markers included, as it was.
"""
from __future__ import annotations

import json
import os
import re
import subprocess
import sys
from pathlib import Path
from typing import Callable, Iterable, Optional

ROOT = Path(__file__).resolve().parents[2]
BOOK = ROOT / "docs" / "src"

BEGIN = re.compile(r"<!-- generated: (?P<name>[a-z0-9-]+) \((?P<command>[^)]*(?:\([^)]*\)[^)]*)*)\) -->")
END = "<!-- end generated -->"


def blocks(text: str) -> list[tuple[str, str, int, int]]:
    """(name, command, start of the content, end of the content) of every generated block."""
    out = []
    for m in BEGIN.finditer(text):
        start = m.end()
        end = text.find(END, start)
        if end < 0:
            raise ValueError(f"generated block '{m['name']}' has no '{END}'")
        out.append((m["name"], m["command"], start, end))
    return out


def replace_block(page: Path, name: str, content: str) -> bool:
    """Rewrites block NAME of PAGE with CONTENT; True if the page changed."""
    text = page.read_text()
    found = [b for b in blocks(text) if b[0] == name]
    if len(found) != 1:
        raise ValueError(f"{page}: {len(found)} generated blocks named '{name}' (want exactly 1)")
    _, _, start, end = found[0]
    new = text[:start] + "\n" + content.strip("\n") + "\n" + text[end:]
    if new != text:
        page.write_text(new)
        return True
    return False


def write(book: Path, page: str, name: str, content: str) -> None:
    """replace_block on BOOK/PAGE, with a line saying what happened."""
    changed = replace_block(book / page, name, content)
    print(f"{'rewrote' if changed else 'unchanged'}: {page} [{name}]")


def g(v: Optional[float], scale: float = 1.0, digits: int = 3) -> str:
    """`digits` significant digits, '-' for None."""
    return "-" if v is None else f"{v * scale:.{digits}g}"


def f(v: Optional[float], decimals: int = 3, scale: float = 1.0) -> str:
    """Fixed decimals, '-' for None."""
    return "-" if v is None else f"{v * scale:.{decimals}f}"


def table(head: list[str], rows: Iterable[list[str]]) -> str:
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    lines += ["| " + " | ".join(str(c).replace("|", "\\|") for c in r) + " |" for r in rows]
    return "\n".join(lines)


def load_json(path: Path):
    return json.loads(Path(path).read_text())


def ftc(binary: str, *args: str, capture: bool = True) -> str:
    """Runs the ftc binary; its stdout. Fails loudly with its stderr."""
    p = subprocess.run([binary, *args], capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"{binary} {' '.join(args)} exited {p.returncode}:\n{p.stderr}")
    return p.stdout


def csv_columns(path: Path) -> Callable[[str], list[float]]:
    """A runs/<id>.csv as a column getter by name without its unit (`q1`, `fxtsosmo.kind2`)."""
    import csv

    with open(path, newline="") as fh:
        rows = list(csv.reader(fh))
    head = [h.split(" [")[0] for h in rows[0]]
    index = {h: i for i, h in enumerate(head)}
    cache: dict[str, list[float]] = {}

    def col(name: str) -> list[float]:
        if name not in cache:
            i = index[name]
            cache[name] = [float(r[i]) for r in rows[1:]]
        return cache[name]

    return col


def scenario_without_faults(toml_text: str) -> str:
    """A scenario dump with every `[[faults]]` table (and its sub-tables) removed."""
    out, skip = [], False
    for line in toml_text.splitlines(keepends=True):
        s = line.strip()
        if s.startswith("["):
            skip = s.startswith("[[faults]]") or s.startswith("[faults.") or s.startswith("[[faults.")
        if not skip:
            out.append(line)
    return "".join(out)


def set_key(toml_text: str, table_name: Optional[str], key: str, value: str) -> str:
    """Sets `key = value` in table TABLE_NAME (None: the top level) of a scenario dump, which
    writes every key on its own line."""
    lines = toml_text.splitlines(keepends=True)
    current = None
    for i, line in enumerate(lines):
        s = line.strip()
        if s.startswith("["):
            current = s.strip("[]")
            continue
        if current == table_name and re.match(rf"{re.escape(key)}\s*=", s):
            lines[i] = f"{key} = {value}\n"
            return "".join(lines)
    raise KeyError(f"no key {key} in table {table_name}")


def nearest(thresholds: list[float], value: float) -> int:
    """The index of the grid threshold nearest `value`."""
    return min(range(len(thresholds)), key=lambda i: abs(thresholds[i] - value))


def book_dir(argv_book: Optional[str]) -> Path:
    return Path(argv_book) if argv_book else BOOK


def env_ftc() -> Optional[str]:
    return os.environ.get("FTC_BIN")


def table_main(doc: str, page: str, block: str, make: Callable[[str, Path], str], argv=None) -> None:
    """The command line of a generator that runs ftc into DIR and rewrites one block of a page:
    `SCRIPT FTC DIR [--book BOOK] [--print]`; `make(ftc, dir)` returns the block's text."""
    import argparse

    p = argparse.ArgumentParser(description=doc.splitlines()[0])
    p.add_argument("ftc")
    p.add_argument("dir", type=Path)
    p.add_argument("--book")
    p.add_argument("--print", action="store_true", help="print the table instead of rewriting the page")
    a = p.parse_args(argv)
    text = make(a.ftc, a.dir)
    if a.print:
        print(text)
    else:
        write(book_dir(a.book), page, block, text)


def output_table_main(doc: str, what: str, page: str, block: str, make: Callable[[dict], str], argv=None, file: Optional[str] = None) -> None:
    """The command line of a table made from one JSON file ftc wrote: `SCRIPT PATH [--book BOOK]`,
    PATH the file, or the output folder holding `file`; `make(loaded json)` returns the block."""
    import argparse

    p = argparse.ArgumentParser(description=doc.splitlines()[0])
    p.add_argument("path", type=Path, help=what)
    p.add_argument("--book")
    a = p.parse_args(argv)
    write(book_dir(a.book), page, block, make(load_json(a.path / file if file else a.path)))
