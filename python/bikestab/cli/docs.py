"""Build the documentation site: ``bikestab docs build`` (from the repository root).

It needs a source checkout (``mkdocs.yml``, ``docs/``, ``examples/``), which an installed
package does not have, so it belongs to the command line, not the library; run elsewhere
it says so at once. Before it runs the examples it also checks that the ``docs`` extra
(``pip install 'bikestab[docs]'``) is importable.

1. Runs every script in ``examples/`` (``python examples/NAME.py docs/gallery/NAME.png``,
   headless matplotlib); each must write its figure, or the build fails.
2. Writes ``docs/gallery/index.md``: per example its docstring, the figure and the source.
3. Runs ``mkdocs build --strict`` (mkdocs-material + mkdocstrings-python, the ``docs``
   extra) into ``site/``.

Generated files (``docs/gallery/*``) are not committed; they are rebuilt every time.
"""

from __future__ import annotations

import ast
import importlib.util
import os
import subprocess
import sys
import time
from pathlib import Path

#: The modules of the ``docs`` extra that ``mkdocs build`` needs (mkdocs, mkdocs-material,
#: mkdocstrings-python).
DOCS_MODULES = ("mkdocs", "material", "mkdocstrings", "mkdocstrings_handlers.python")


def _root(root: str | Path) -> Path:
    r = Path(root).resolve()
    if not (r / "mkdocs.yml").is_file() or not (r / "examples").is_dir():
        raise ValueError(
            f"{r}: not a source checkout of bikestab (needs mkdocs.yml and examples/): bikestab docs build "
            "builds the site from the repository; run it in a clone, or pass --root CLONE"
        )
    return r


def _importable(name: str) -> bool:
    try:
        return importlib.util.find_spec(name) is not None
    except ModuleNotFoundError:  # a dotted name whose parent is missing
        return False


def check_docs_extra() -> None:
    """Raise ValueError naming the ``docs`` extra if a module of it is not importable."""
    missing = [m for m in DOCS_MODULES if not _importable(m)]
    if missing:
        raise ValueError(
            f"bikestab docs build needs the docs extra: pip install 'bikestab[docs]' "
            f"(not importable: {', '.join(missing)})"
        )


def run_examples(root: str | Path = ".") -> list[tuple[str, str, str]]:
    """Run each example and write the gallery page; return ``(name, title, body)``."""
    r = _root(root)
    gallery = r / "docs" / "gallery"
    gallery.mkdir(parents=True, exist_ok=True)
    env = {**os.environ, "MPLBACKEND": "Agg"}
    entries = []
    for script in sorted((r / "examples").glob("*.py")):
        name = script.stem
        png = gallery / f"{name}.png"
        png.unlink(missing_ok=True)
        t0 = time.perf_counter()
        proc = subprocess.run([sys.executable, str(script), str(png)], cwd=r, env=env, capture_output=True, text=True)
        if proc.returncode != 0 or not png.is_file():
            raise ValueError(f"example {script.name} failed (exit {proc.returncode}):\n{proc.stderr}")
        print(f"  {script.name}: {time.perf_counter() - t0:.1f} s -> {png.relative_to(r)}", flush=True)
        source = script.read_text(encoding="utf-8")
        doc = ast.get_docstring(ast.parse(source)) or name
        title, _, body = doc.partition("\n")
        entries.append((name, title.strip().rstrip("."), body.strip(), source, proc.stdout.strip()))
    lines = [
        "# Gallery",
        "",
        "Each figure is made by a script in `examples/`; `bikestab docs build` runs them all",
        "and regenerates this page. Run one yourself with `python examples/NAME.py out.png`.",
        "",
    ]
    for name, title, body, source, stdout in entries:
        lines += [f"## {title}", "", body, "", f"![{title}]({name}.png)", ""]
        lines += [f"Regenerate: `python examples/{name}.py docs/gallery/{name}.png`", ""]
        if stdout:
            lines += ["Output:", "", "```text", stdout, "```", ""]
        lines += [f'??? example "`examples/{name}.py`"', "", "    ```python"]
        lines += [f"    {ln}" if ln else "" for ln in source.rstrip().splitlines()]
        lines += ["    ```", ""]
    (gallery / "index.md").write_text("\n".join(lines), encoding="utf-8")
    return [(n, t, b) for n, t, b, _, _ in entries]


def build(root: str | Path = ".", examples_only: bool = False, strict: bool = True) -> int:
    """The whole site into ``site/``; returns the exit status of mkdocs."""
    r = _root(root)
    if not examples_only:
        check_docs_extra()  # now, not after the examples have run
    print("running the examples:", flush=True)
    run_examples(r)
    if examples_only:
        return 0
    cmd = [sys.executable, "-m", "mkdocs", "build", "--clean", "--site-dir", str(r / "site")]
    if strict:
        cmd.append("--strict")
    print(" ".join(cmd[1:]), flush=True)
    # The theme's end-of-life banner (mkdocs-material, May 2027) is noted in the commit
    # that chose it; keep the build log to what concerns this site.
    env = {**os.environ, "NO_MKDOCS_2_WARNING": "1"}
    return subprocess.run(cmd, cwd=r, env=env).returncode
