#!/usr/bin/env python3
"""Architecture gate: no import cycles between modules, no oversized source files.

Run from anywhere (exit 0 when clean, 1 with a list of the violations)::

    python3 tools/check_architecture.py            # the repository this file lives in
    python3 tools/check_architecture.py --root DIR # another tree with the same layout

Checks
------
(a) Cycles. The Rust crates (every ``crates/*/src`` and the bindings' ``src``, each with a
    ``lib.rs``) and the Python packages (every ``python/*/__init__.py``). A module is a file
    (``hqr.rs``, ``hqr/lanes.rs``, ``grid.py``, ``explorer/compute.py``); a folder's own
    file (``hqr.rs`` or ``hqr/mod.rs``, ``explorer/__init__.py``) is the folder's module.
    Dependencies: Rust ``crate::``, ``super::`` and ``self::`` paths (in ``use`` trees and
    inline), Python ``import``/``from ... import`` statements anywhere in a file (function-
    local imports included, ``if TYPE_CHECKING:`` blocks excluded). A name taken from a
    module that only re-exports it (``pub use`` in Rust, an import in Python, e.g.
    ``crate::Bicycle`` or ``from bikestab import Bicycle``) counts as a dependency on the
    module that defines it. Dependencies between a module and its own ancestors or
    descendants (a folder's file and the files inside it) are not cycles; any other
    dependency counts between the two sibling modules that contain the ends (``hqr/lanes.rs
    -> eig.rs`` is ``hqr -> eig``). Test code (Rust ``#[cfg(test)]`` modules, ``tests.rs``,
    ``tests/``) is left out: tests may use any module.
(b) Length. A source file (``.rs``, ``.py``, ``.js`` under ``crates``, ``src``, ``python``,
    ``tools``, ``benches``, ``examples``) over ``--max-lines`` (800) lines, except generated
    code (a first line containing ``@generated``) and test files (``tests.rs``, anything in
    a ``tests`` folder, ``test_*.py``).
"""

from __future__ import annotations

import argparse
import ast
import re
import sys
from collections.abc import Iterable
from dataclasses import dataclass, field
from pathlib import Path

MAX_LINES = 800
SOURCE_DIRS = ("crates", "src", "python", "tools", "benches", "examples")
SOURCE_SUFFIXES = (".rs", ".py", ".js")
SKIP_DIRS = {"target", ".git", "node_modules", "__pycache__", ".venv", "site"}

Mod = tuple[str, ...]  # a module path, e.g. ("hqr", "lanes"); () is the crate or package root


@dataclass
class Graph:
    """Dependencies of one crate or package: edges between sibling modules, each with the
    places that make it (``file:line: path``)."""

    name: str
    modules: set[Mod] = field(default_factory=set)
    edges: dict[tuple[Mod, Mod], list[str]] = field(default_factory=dict)

    def add(self, src: Mod, dst: Mod, where: str) -> None:
        """Record that module ``src`` uses module ``dst``, collapsed to the siblings below
        their common ancestor; nothing when one contains the other."""
        k = 0
        while k < min(len(src), len(dst)) and src[k] == dst[k]:
            k += 1
        if k == len(src) or k == len(dst):
            return  # the same module, or an ancestor and its descendant
        self.edges.setdefault((src[: k + 1], dst[: k + 1]), []).append(where)

    def cycles(self) -> list[list[Mod]]:
        """The strongly connected components with more than one module (Tarjan)."""
        succ: dict[Mod, list[Mod]] = {}
        for a, b in self.edges:
            succ.setdefault(a, []).append(b)
            succ.setdefault(b, [])
        index: dict[Mod, int] = {}
        low: dict[Mod, int] = {}
        stack: list[Mod] = []
        on: set[Mod] = set()
        out: list[list[Mod]] = []

        def visit(v: Mod) -> None:
            index[v] = low[v] = len(index)
            stack.append(v)
            on.add(v)
            for w in succ[v]:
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

        for v in sorted(succ):
            if v not in index:
                visit(v)
        return sorted(out)

    def report(self, sep: str) -> list[str]:
        lines = []
        for comp in self.cycles():
            names = [sep.join(m) for m in comp]
            lines.append(f"import cycle in {self.name}: {' <-> '.join(names)}")
            members = set(comp)
            for (a, b), where in sorted(self.edges.items()):
                if a in members and b in members:
                    more = f" (+{len(where) - 1} more)" if len(where) > 1 else ""
                    lines.append(f"    {sep.join(a)} -> {sep.join(b)}: {where[0]}{more}")
        return lines


def _shown(p: Path, base: Path | None) -> str:
    if base is not None and p.is_relative_to(base):
        return str(p.relative_to(base))
    return str(p)


# -- Rust ------------------------------------------------------------------------------
_RUST_TOKENS = re.compile(
    r"//[^\n]*"  # line and doc comments
    r"|/\*"  # block comment (nesting handled below)
    r"|b?r(#*)\"(?:.|\n)*?\"\1"  # raw strings
    r"|b?\"(?:\\[\s\S]|[^\"\\])*\""  # strings (a backslash may end a line)
    r"|b?'(?:\\.|[^'\\\n])'"  # char literals (lifetimes have no closing quote)
)


def strip_rust(text: str) -> str:
    """The text with comments, strings and char literals blanked (newlines kept, so line
    numbers and brace structure survive)."""
    out = []
    pos = 0
    while True:
        m = _RUST_TOKENS.search(text, pos)
        if m is None:
            out.append(text[pos:])
            break
        out.append(text[pos : m.start()])
        if m.group(0) == "/*":
            depth, j = 1, m.end()
            while depth and j < len(text):
                if text.startswith("/*", j):
                    depth, j = depth + 1, j + 2
                elif text.startswith("*/", j):
                    depth, j = depth - 1, j + 2
                else:
                    j += 1
            end = j
        else:
            end = m.end()
        out.append(re.sub(r"[^\n]", " ", text[m.start() : end]))
        pos = end
    return "".join(out)


def _matching_brace(text: str, open_at: int) -> int:
    depth = 0
    for j in range(open_at, len(text)):
        if text[j] == "{":
            depth += 1
        elif text[j] == "}":
            depth -= 1
            if depth == 0:
                return j
    return len(text) - 1


def _blank(text: str, a: int, b: int) -> str:
    return text[:a] + re.sub(r"[^\n]", " ", text[a:b]) + text[b:]


_CFG_TEST_ITEM = re.compile(r"#\[cfg\(test\)\]\s*(?:#\[[^\]]*\]\s*)*(?:pub(?:\([^)]*\))?\s+)?(?:mod|fn|impl)\b[^{;]*\{")
_INLINE_MOD = re.compile(r"\bmod\s+(\w+)\s*\{")
_USE = re.compile(r"\b(pub(?:\s*\([^)]*\))?\s+)?use\s+([^;]*);")
_PATH = re.compile(r"\b(?:crate|super|self)(?:\s*::\s*\w+)+")


def expand_use_tree(tree: str) -> list[tuple[list[str], str]]:
    """``a::{b::C, d as E, f::*}`` -> ``[(["a","b","C"], "C"), (["a","d"], "E"), (["a","f","*"], "*")]``."""
    tree = re.sub(r"\s+", " ", tree).strip()

    def parse(s: str, prefix: list[str]) -> list[tuple[list[str], str]]:
        s = s.strip()
        if not s:
            return []
        if s.startswith("::"):
            s = s[2:]
        brace = s.find("{")
        if brace >= 0 and s.endswith("}"):
            head = [p.strip() for p in s[:brace].split("::") if p.strip()]
            inner, parts, depth, cur = s[brace + 1 : -1], [], 0, ""
            for ch in inner:
                depth += ch == "{"
                depth -= ch == "}"
                if ch == "," and depth == 0:
                    parts.append(cur)
                    cur = ""
                else:
                    cur += ch
            parts.append(cur)
            return [leaf for p in parts for leaf in parse(p, prefix + head)]
        alias = None
        if " as " in s:
            s, alias = (x.strip() for x in s.split(" as ", 1))
        segs = prefix + [p.strip() for p in s.split("::") if p.strip()]
        if segs and segs[-1] == "self":
            segs = segs[:-1]
        return [(segs, alias or (segs[-1] if segs else ""))] if segs else []

    return parse(tree, [])


@dataclass
class RustFile:
    path: Path
    module: Mod
    text: str  # stripped, test items blanked
    reexports: dict[str, list[str]] = field(default_factory=dict)  # name -> absolute path


def rust_module_of(rel: Path) -> Mod | None:
    """Module path of a file under ``src`` (None for test files)."""
    parts = list(rel.with_suffix("").parts)
    if "tests" in parts[:-1] or parts[-1] == "tests":
        return None
    if parts == ["lib"] or parts == ["main"]:
        return ()
    if parts[-1] == "mod":
        parts = parts[:-1]
    return tuple(parts)


def absolute(segs: list[str], module: Mod) -> list[str] | None:
    """A ``crate::``/``super::``/``self::`` path as segments from the crate root."""
    if not segs:
        return None
    if segs[0] == "crate":
        return segs[1:]
    base = list(module)
    i = 0
    if segs[0] == "self":
        i = 1
    while i < len(segs) and segs[i] == "super":
        if not base:
            return None
        base.pop()
        i += 1
    if i == 0:
        return None
    return base + segs[i:]


def rust_graph(src: Path, name: str, shown_from: Path | None = None) -> Graph:
    g = Graph(name)
    files: dict[Mod, RustFile] = {}
    for p in sorted(src.rglob("*.rs")):
        mod = rust_module_of(p.relative_to(src))
        if mod is None:
            continue
        text = strip_rust(p.read_text(encoding="utf-8"))
        while (m := _CFG_TEST_ITEM.search(text)) is not None:
            text = _blank(text, m.start(), _matching_brace(text, m.end() - 1) + 1)
        files[mod] = RustFile(p, mod, text)
        g.modules.add(mod)

    def scope(f: RustFile, pos: int) -> Mod:
        """The module at ``pos``, inside inline ``mod name { ... }`` blocks."""
        inner = []
        for m in _INLINE_MOD.finditer(f.text, 0, pos):
            if _matching_brace(f.text, m.end() - 1) >= pos:
                inner.append(m.group(1))
        return f.module + tuple(inner)

    def resolve(segs: list[str], depth: int = 0) -> Mod | None:
        """The module that defines what ``segs`` (absolute) names: the longest module
        prefix, followed through that module's ``pub use`` re-exports."""
        k = len(segs)
        while k > 0 and tuple(segs[:k]) not in g.modules:
            k -= 1
        mod = tuple(segs[:k])
        rest = segs[k:]
        if rest and depth < 8 and mod in files and rest[0] in files[mod].reexports:
            target = files[mod].reexports[rest[0]] + rest[1:]
            return resolve(target, depth + 1) or mod
        return mod

    uses: dict[Mod, list[tuple[list[str], int, str]]] = {}
    for mod, f in files.items():
        found = []
        for m in _USE.finditer(f.text):
            here = scope(f, m.start())
            line = f.text.count("\n", 0, m.start()) + 1
            for segs, alias in expand_use_tree(m.group(2)):
                first = segs[0]
                if first not in ("crate", "super", "self") and here + (first,) in g.modules:
                    segs = ["self", *segs]  # a child module, 2018 uniform paths
                ab = absolute(segs, here)
                if ab is None:
                    continue
                found.append((ab, line, "::".join(segs)))
                if m.group(1) and alias and alias != "*":
                    f.reexports[alias] = ab
        blanked = f.text
        for m in _USE.finditer(f.text):
            blanked = _blank(blanked, m.start(), m.end())
        for m in _PATH.finditer(blanked):
            segs = [s.strip() for s in m.group(0).split("::")]
            ab = absolute(segs, scope(f, m.start()))
            if ab is not None:
                found.append((ab, blanked.count("\n", 0, m.start()) + 1, "::".join(segs)))
        uses[mod] = found
    for mod, found in uses.items():
        for ab, line, text in found:
            dst = resolve([s for s in ab if s != "*"])
            if dst is not None:
                g.add(mod, dst, f"{_shown(files[mod].path, shown_from)}:{line}: {text}")
    return g


# -- Python ----------------------------------------------------------------------------
def _is_type_checking(test: ast.expr) -> bool:
    return (isinstance(test, ast.Name) and test.id == "TYPE_CHECKING") or (
        isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING"
    )


def _imports(tree: ast.AST) -> Iterable[ast.Import | ast.ImportFrom]:
    """Every import statement, function-local ones included, outside ``if TYPE_CHECKING:``."""
    todo = [tree]
    while todo:
        node = todo.pop()
        if isinstance(node, ast.If) and _is_type_checking(node.test):
            todo.extend(node.orelse)
            continue
        if isinstance(node, (ast.Import, ast.ImportFrom)):
            yield node
        todo.extend(ast.iter_child_nodes(node))


def python_graph(pkg: Path, shown_from: Path | None = None) -> Graph:
    root = pkg.name
    g = Graph(root)
    files: dict[Mod, tuple[Path, ast.AST, bool]] = {}
    for p in sorted(pkg.rglob("*.py")):
        rel = p.relative_to(pkg).with_suffix("")
        parts = rel.parts
        is_pkg = parts[-1] == "__init__"
        mod = tuple(parts[:-1]) if is_pkg else tuple(parts)
        files[mod] = (p, ast.parse(p.read_text(encoding="utf-8"), filename=str(p)), is_pkg)
        g.modules.add(mod)

    def absolute_from(node: ast.ImportFrom, mod: Mod, is_pkg: bool) -> list[str] | None:
        if node.level == 0:
            segs = (node.module or "").split(".")
            return segs[1:] if segs[0] == root else None
        base = list(mod if is_pkg else mod[:-1])
        for _ in range(node.level - 1):
            if not base:
                return None
            base.pop()
        return base + (node.module.split(".") if node.module else [])

    # name -> module path it was imported from, per package module (re-exports)
    reexports: dict[Mod, dict[str, list[str]]] = {}
    for mod, (_, tree, is_pkg) in files.items():
        names: dict[str, list[str]] = {}
        for node in getattr(tree, "body", []):
            if isinstance(node, ast.ImportFrom):
                base = absolute_from(node, mod, is_pkg)
                if base is not None:
                    for a in node.names:
                        names[a.asname or a.name] = base + [a.name]
        reexports[mod] = names

    def resolve(segs: list[str], depth: int = 0) -> Mod:
        k = len(segs)
        while k > 0 and tuple(segs[:k]) not in g.modules:
            k -= 1
        mod, rest = tuple(segs[:k]), segs[k:]
        if rest and depth < 8 and rest[0] in reexports.get(mod, {}):
            return resolve(reexports[mod][rest[0]] + rest[1:], depth + 1)
        return mod

    for mod, (path, tree, is_pkg) in files.items():
        p = _shown(path, shown_from)
        for node in _imports(tree):
            if isinstance(node, ast.Import):
                for a in node.names:
                    segs = a.name.split(".")
                    if segs[0] == root:
                        g.add(mod, resolve(segs[1:]), f"{p}:{node.lineno}: import {a.name}")
                continue
            base = absolute_from(node, mod, is_pkg)
            if base is None:
                continue
            for a in node.names:
                target = base if a.name == "*" else base + [a.name]
                text = f"from {'.' * node.level}{node.module or ''} import {a.name}"
                g.add(mod, resolve(target), f"{p}:{node.lineno}: {text}")
    return g


# -- length ----------------------------------------------------------------------------
def is_test_file(rel: Path) -> bool:
    return rel.name == "tests.rs" or "tests" in rel.parts[:-1] or rel.name.startswith("test_")


def long_files(root: Path, max_lines: int) -> list[str]:
    out = []
    for top in SOURCE_DIRS:
        d = root / top
        if not d.is_dir():
            continue
        for p in sorted(d.rglob("*")):
            rel = p.relative_to(root)
            if SKIP_DIRS.intersection(rel.parts) or p.suffix not in SOURCE_SUFFIXES or not p.is_file():
                continue
            if is_test_file(rel):
                continue
            lines = p.read_text(encoding="utf-8", errors="replace").splitlines()
            if lines and "@generated" in lines[0]:
                continue
            if len(lines) > max_lines:
                out.append(f"too long: {rel}: {len(lines)} lines (limit {max_lines})")
    return out


def crates(root: Path) -> list[tuple[Path, str]]:
    found = [(d, d.parent.name) for d in sorted((root / "crates").glob("*/src")) if (d / "lib.rs").is_file()]
    if (root / "src" / "lib.rs").is_file():
        found.append((root / "src", "src (bindings)"))
    return found


def check(root: Path, max_lines: int = MAX_LINES) -> list[str]:
    """Every violation under ``root``, one line each (indented lines give the evidence)."""
    problems: list[str] = []
    for src, name in crates(root):
        problems += rust_graph(src, name, root).report("::")
    for init in sorted((root / "python").glob("*/__init__.py")):
        problems += python_graph(init.parent, root).report(".")
    problems += long_files(root, max_lines)
    return problems


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--root", type=Path, default=Path(__file__).resolve().parents[1])
    p.add_argument("--max-lines", type=int, default=MAX_LINES)
    args = p.parse_args(argv)
    problems = check(args.root, args.max_lines)
    for line in problems:
        print(line)
    n = sum(not line.startswith(" ") for line in problems)
    print(f"architecture: {n} problem(s)" if n else "architecture: no import cycles, no oversized files")
    return 1 if n else 0


if __name__ == "__main__":
    sys.exit(main())
