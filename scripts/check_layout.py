#!/usr/bin/env python3
"""The project's layout, checked: the crate graph is the one the design allows, and no crate
has an import circle between its modules.

Crates: `cargo metadata` gives each workspace member's dependencies on the others; every
normal (and build) edge must be one of ALLOWED below, and dev-only crates appear only as
dev-dependencies.

Modules: in each crate, every top-level module (a file or folder under src/) and, inside each
folder module, every child module is a node; `crate::a::..` (also inside grouped `use
crate::{a, b::c}`) and, for children, `super::x` are edges. Comments, string literals and
`#[cfg(test)]` modules are left out (a test may reach anywhere). The graph of each level must
be acyclic.

Exit status 1 with every problem listed; `--self-test` plants a circle and a forbidden crate
edge in a temporary tree and checks both are found.
"""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
import tempfile
from pathlib import Path

# Our crates and which of ours each may depend on (normal and build dependencies).
ALLOWED: dict[str, set[str]] = {
    "ftc-dynamics": set(),
    "ftc-core": {"ftc-dynamics"},
    "ftc-run": {"ftc-core", "ftc-dynamics"},
    "ftc-figures": {"ftc-run", "ftc-core"},
    "ftc": {"ftc-run", "ftc-figures", "ftc-core", "ftc-dynamics"},
    "ftc-ffi": {"ftc-core"},
    "ftc-python": {"ftc-run", "ftc-figures", "ftc-core", "ftc-dynamics"},
    "ftc-test-support": set(),
}
# Crates only ever used by tests.
DEV_ONLY = {"ftc-test-support"}


def strip_code(text: str) -> str:
    """The source with comments and string/char literals blanked (newlines kept)."""
    out = []
    i, n = 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            i = n if j < 0 else j
        elif text.startswith("/*", i):
            depth, i = 1, i + 2
            while i < n and depth:
                if text.startswith("/*", i):
                    depth, i = depth + 1, i + 2
                elif text.startswith("*/", i):
                    depth, i = depth - 1, i + 2
                else:
                    out.append("\n" if text[i] == "\n" else "")
                    i += 1
        elif c == "r" and re.match(r'r#*"', text[i:]):
            m = re.match(r'r(#*)"', text[i:])
            end = text.find('"' + m.group(1), i + len(m.group(0)))
            end = n if end < 0 else end + 1 + len(m.group(1))
            out.append('""' + "\n" * text[i:end].count("\n"))
            i = end
        elif c == '"':
            j = i + 1
            while j < n and text[j] != '"':
                j += 2 if text[j] == "\\" else 1
            out.append('""' + "\n" * text[i:j].count("\n"))
            i = j + 1
        elif c == "'" and re.match(r"'(\\.|[^\\'])'", text[i:]):
            i += len(re.match(r"'(\\.|[^\\'])'", text[i:]).group(0))
            out.append("' '")
        else:
            out.append(c)
            i += 1
    return "".join(out)


def drop_test_modules(code: str) -> str:
    """Removes `#[cfg(test)] mod x { ... }` blocks (balanced braces)."""
    while True:
        m = re.search(r"#\[cfg\(test\)\]\s*(pub(\([^)]*\))?\s+)?mod\s+\w+\s*\{", code)
        if not m:
            return code
        depth, i = 1, m.end()
        while i < len(code) and depth:
            depth += {"{": 1, "}": -1}.get(code[i], 0)
            i += 1
        code = code[: m.start()] + "\n" * code[m.start() : i].count("\n") + code[i:]


def paths_after(code: str, root: str) -> set[str]:
    """First segments of the paths that start with `root::` (`crate` or `super`), groups included."""
    names: set[str] = set()
    for m in re.finditer(rf"\b{root}::", code):
        rest = code[m.end() :]
        if rest.startswith("{"):
            depth, i, cur, top = 1, 1, "", []
            while i < len(rest) and depth:
                ch = rest[i]
                if ch == "{":
                    depth += 1
                elif ch == "}":
                    depth -= 1
                elif ch == "," and depth == 1:
                    top.append(cur)
                    cur = ""
                    i += 1
                    continue
                if depth == 1 and ch not in "{}":
                    cur += ch
                elif depth > 1 or ch == "{":
                    cur += ch
                i += 1
            top.append(cur)
            for t in top:
                seg = re.match(r"\s*(\w+)", t)
                if seg:
                    names.add(seg.group(1))
        else:
            seg = re.match(r"(\w+)", rest)
            if seg:
                names.add(seg.group(1))
    return names


def rust_files(d: Path) -> list[Path]:
    return sorted(p for p in d.rglob("*.rs"))


def module_of(src: Path, f: Path) -> list[str]:
    """Module path segments of a source file relative to src (lib.rs/main.rs -> [])."""
    rel = f.relative_to(src).with_suffix("")
    parts = list(rel.parts)
    if parts and parts[-1] in ("mod", "lib", "main"):
        parts = parts[:-1]
    return parts


def find_cycles(nodes: set[str], edges: dict[str, set[str]]) -> list[list[str]]:
    """Every strongly connected component with more than one node (Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on: set[str] = set()
    out: list[list[str]] = []
    counter = [0]

    def visit(v: str) -> None:
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in sorted(edges.get(v, ())):
            if w not in nodes:
                continue
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    sys.setrecursionlimit(10000)
    for v in sorted(nodes):
        if v not in index:
            visit(v)
    return out


def module_problems(crate: str, src: Path) -> list[str]:
    """Circles between the top-level modules of `src`, and between the children of each folder module."""
    problems = []
    top_nodes: set[str] = set()
    top_edges: dict[str, set[str]] = {}
    child_nodes: dict[str, set[str]] = {}
    child_edges: dict[str, dict[str, set[str]]] = {}
    for f in rust_files(src):
        if f.name in ("main.rs",) and f.parent == src and (src / "lib.rs").exists():
            continue
        mod = module_of(src, f)
        if not mod:
            continue
        code = drop_test_modules(strip_code(f.read_text()))
        top = mod[0]
        top_nodes.add(top)
        for d in paths_after(code, "crate"):
            if d != top:
                top_edges.setdefault(top, set()).add(d)
        if len(mod) >= 2:
            child = mod[1]
            child_nodes.setdefault(top, set()).add(child)
            refs = set()
            if len(mod) == 2:
                refs |= paths_after(code, "super")
            for m in re.finditer(rf"\bcrate::{top}::(\w+)", code):
                refs.add(m.group(1))
            for d in refs:
                if d != child:
                    child_edges.setdefault(top, {}).setdefault(child, set()).add(d)
    for cyc in find_cycles(top_nodes, top_edges):
        problems.append(f"{crate}: import circle between modules {' <-> '.join(cyc)}")
    for top, nodes in child_nodes.items():
        for cyc in find_cycles(nodes, child_edges.get(top, {})):
            problems.append(f"{crate}: import circle inside {top}/ between {' <-> '.join(cyc)}")
    return problems


def crate_problems(metadata: dict) -> list[str]:
    problems = []
    members = {p["id"]: p for p in metadata["packages"] if p["id"] in metadata["workspace_members"]}
    names = {p["name"] for p in members.values()}
    for p in members.values():
        name = p["name"]
        if name not in ALLOWED:
            problems.append(f"crate {name}: not in the design's crate list (scripts/check_layout.py ALLOWED)")
            continue
        for dep in p["dependencies"]:
            d = dep["name"]
            if d not in names:
                continue
            kind = dep.get("kind") or "normal"
            if kind == "dev":
                continue
            if d in DEV_ONLY:
                problems.append(f"crate {name}: depends on the dev-only {d} as a {kind} dependency")
            elif d not in ALLOWED[name]:
                problems.append(f"crate {name}: depends on {d}; allowed: {', '.join(sorted(ALLOWED[name])) or 'none of ours'}")
    return problems


def check(root: Path, metadata: dict) -> list[str]:
    problems = crate_problems(metadata)
    for p in metadata["packages"]:
        if p["id"] not in metadata["workspace_members"]:
            continue
        src = Path(p["manifest_path"]).parent / "src"
        if src.is_dir():
            problems += module_problems(p["name"], src)
    return problems


def self_test() -> int:
    with tempfile.TemporaryDirectory() as d:
        src = Path(d) / "src"
        (src / "a").mkdir(parents=True)
        (src / "lib.rs").write_text("pub mod a; pub mod b; pub mod c;\n")
        (src / "a" / "mod.rs").write_text("mod x; mod y;\nuse crate::{b::Thing, c};\n")
        (src / "a" / "x.rs").write_text("use super::y::Y; // crate::c in a comment\n")
        (src / "a" / "y.rs").write_text('use super::x::X;\nconst S: &str = "crate::b";\n')
        (src / "b.rs").write_text("use crate::a::Z;\n#[cfg(test)]\nmod tests { use crate::c::T; }\n")
        (src / "c.rs").write_text("/* crate::a */ pub struct T;\n")
        found = module_problems("demo", src)
        want = ["demo: import circle between modules a <-> b", "demo: import circle inside a/ between x <-> y"]
        meta = {
            "workspace_members": ["1", "2"],
            "packages": [
                {"id": "1", "name": "ftc-ffi", "manifest_path": "/x/Cargo.toml", "dependencies": [{"name": "ftc-run", "kind": None}]},
                {"id": "2", "name": "ftc-run", "manifest_path": "/y/Cargo.toml", "dependencies": []},
            ],
        }
        crates = crate_problems(meta)
    ok = sorted(found) == sorted(want) and len(crates) == 1 and "ftc-ffi: depends on ftc-run" in crates[0]
    print("self-test", "passed" if ok else f"FAILED: modules {found}, crates {crates}")
    return 0 if ok else 1


def main() -> int:
    if "--self-test" in sys.argv:
        return self_test()
    root = Path(__file__).resolve().parent.parent
    meta = json.loads(subprocess.run(["cargo", "metadata", "--format-version", "1", "--no-deps"], cwd=root, check=True, capture_output=True, text=True).stdout)
    problems = check(root, meta)
    for p in problems:
        print(p)
    if problems:
        print(f"{len(problems)} layout problem(s)", file=sys.stderr)
        return 1
    print(f"layout: {len(meta['workspace_members'])} crates, crate graph as designed, no import circles")
    return 0


if __name__ == "__main__":
    sys.exit(main())
