"""Wall time of the whole ``bikestab study factorial`` (issue 19, target 3): the median of
``--runs`` runs (default 5) of this version and of a previous one, timed by this script in
the same session, runs alternating so both see the same load.

Run: ``python benches/study_wall.py --rev REV [--runs 5] [--out-root DIR] [-- ARGS...]``.

- *this version*: ``python -m bikestab.cli study factorial`` with the interpreter running
  this script (e.g. the project's venv);
- *previous version*: git revision ``REV`` of this repository, installed once into its own
  venv ``target/bench-venvs/REV`` (``git worktree add --detach``, ``python -m venv
  --system-site-packages``, ``pip install --no-deps``: the Rust core is built with the
  release profile, which takes minutes); ``--old-python PATH`` uses an interpreter that
  already has it instead.

Each run is the full command (interpreter start, imports, indexes, one-factor curves,
tables, figures, report) writing into a fresh folder; the wall time is measured around
the subprocess (``time.perf_counter``), its CPU time too (user + system of the command
and of the processes it waited for, e.g. the figure workers; ``getrusage``), and the
stage times the CLI prints (``compute ... (indexes ..., one-factor curves ...); writing
... (figures ...)``) are kept and their medians printed too. ``ARGS`` after ``--`` are
passed to both commands (e.g. ``--bikes benchmark``). Wall times on a loaded machine are
noise (the CPU time less so): run it on a quiet one.
"""

from __future__ import annotations

import argparse
import re
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
STAGES = re.compile(
    r"compute (?P<compute>[\d.]+) s \(indexes (?P<indexes>[\d.]+) s, one-factor curves (?P<curves>[\d.]+) s, "
    r"analysis (?P<analysis>[\d.]+) s\); writing (?P<writing>[\d.]+) s \(tables (?P<tables>[\d.]+) s, "
    r"figures (?P<figures>[\d.]+) s, report (?P<report>[\d.]+) s[;)]"
)


def old_python(rev: str) -> Path:
    """The interpreter of a venv with revision ``rev`` installed (built once)."""
    sha = subprocess.run(["git", "rev-parse", rev], cwd=ROOT, check=True, capture_output=True, text=True)
    sha = sha.stdout.strip()
    venv = ROOT / "target" / "bench-venvs" / sha[:12]
    python = venv / "bin" / "python"
    if python.exists():
        return python
    src = venv.with_name(venv.name + "-src")
    if not src.exists():
        subprocess.run(["git", "worktree", "add", "--detach", str(src), sha], cwd=ROOT, check=True)
    subprocess.run([sys.executable, "-m", "venv", "--system-site-packages", str(venv)], check=True)
    print(f"building {rev} ({sha[:12]}) into {venv} (minutes)", flush=True)
    subprocess.run([str(python), "-m", "pip", "install", "--no-deps", "--quiet", str(src)], check=True)
    return python


def _children_cpu() -> float:
    """User + system CPU seconds of the waited-for children (and theirs) so far."""
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def one_run(python: Path | str, extra: list[str], root: Path) -> tuple[float, float, dict[str, float]]:
    """Wall time [s] and CPU time [s] (user + system, the command's processes together) of one
    ``study factorial``, and the stage times it printed."""
    out = Path(tempfile.mkdtemp(dir=root))
    cmd = [str(python), "-m", "bikestab.cli", "study", "factorial", "--out", str(out), *extra]
    c0 = _children_cpu()
    t0 = time.perf_counter()
    done = subprocess.run(cmd, cwd=root, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    cpu = _children_cpu() - c0
    if done.returncode != 0:
        raise SystemExit(f"{' '.join(cmd)} failed:\n{done.stderr}")
    m = STAGES.search(done.stdout)
    return wall, cpu, ({k: float(v) for k, v in m.groupdict().items()} if m else {})


def main(argv: list[str] | None = None) -> None:
    argv = sys.argv[1:] if argv is None else argv
    extra: list[str] = []
    if "--" in argv:
        k = argv.index("--")
        argv, extra = argv[:k], argv[k + 1 :]
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--rev", default=None, help="git revision of the previous version")
    p.add_argument("--old-python", default=None, help="interpreter that has the previous version installed")
    p.add_argument("--runs", type=int, default=5)
    p.add_argument("--out-root", default=None, help="folder for the runs' outputs (default: a temporary one)")
    args = p.parse_args(argv)
    if args.rev is None and args.old_python is None:
        p.error("give --rev REV or --old-python PATH")
    old = Path(args.old_python) if args.old_python else old_python(args.rev)
    versions = {"this version": sys.executable, f"previous ({args.rev or old})": str(old)}
    with tempfile.TemporaryDirectory(dir=args.out_root) as tmp:
        root = Path(tmp)
        walls: dict[str, list[float]] = {k: [] for k in versions}
        cpus: dict[str, list[float]] = {k: [] for k in versions}
        stages: dict[str, list[dict[str, float]]] = {k: [] for k in versions}
        for r in range(args.runs):
            for label, python in versions.items():
                wall, cpu, st = one_run(python, extra, root)
                walls[label].append(wall)
                cpus[label].append(cpu)
                stages[label].append(st)
                print(f"run {r + 1}/{args.runs} {label}: {wall:.2f} s wall, {cpu:.2f} s CPU", flush=True)
    print(f"\n`bikestab study factorial {' '.join(extra)}`, median of {args.runs} alternating runs:")
    med = {}
    for label in versions:
        med[label] = statistics.median(walls[label])
        parts = ""
        if all(stages[label]):
            keys = stages[label][0].keys()
            parts = ", ".join(f"{k} {statistics.median(s[k] for s in stages[label]):.2f}" for k in keys)
        print(f"  {label:<30} wall {med[label]:6.2f} s (min {min(walls[label]):.2f}, max {max(walls[label]):.2f}), "
              f"CPU {statistics.median(cpus[label]):.2f} s; stages [s]: {parts or 'not printed'}")  # fmt: skip
    new, prev = med["this version"], med[next(k for k in versions if k != "this version")]
    print(f"  ratio previous / this: {prev / new:.2f}x")


if __name__ == "__main__":
    main()
