"""Track the benchmark figures against a saved baseline (issue 19, target 6).

One command saves a baseline, one prints the change of every tracked figure against the
last saved one:

    python tools/bench_compare.py save [--name NAME]     # run everything, keep it as NAME
    python tools/bench_compare.py compare [--name NAME]  # run everything, print the changes
    python tools/bench_compare.py show [--name NAME]     # print the changes of the last runs only

Tracked figures:

- the criterion benches of ``bikecore`` (``eig``, ``hqr``, ``modes``, ``sim``): ``save``
  runs ``cargo bench -p bikecore --bench eig --bench hqr --bench modes --bench sim --
  --save-baseline NAME``, ``compare`` the same with ``--baseline NAME`` (criterion
  prints its own verdicts as it goes); the figure is each benchmark's median
  (``target/criterion/**/NAME/estimates.json`` against ``**/new/estimates.json``);
- the Python side-by-side benches ``benches/compare.py`` (Whipple eigenvalues),
  ``benches/hqr_numpy.py`` (12x12 kernel against numpy) and ``benches/study_numpy.py``
  (factorial index runs against the numpy pipeline, ``--runs 16``), each run with
  ``--json`` into ``target/bench-baselines/NAME/python.json`` (``save``) or
  ``.../now.json`` (``compare``), with the OpenBLAS tuning variables unset and
  ``OPENBLAS_NUM_THREADS=1``.

NAME defaults to ``main`` for ``save`` and to the last saved name
(``target/bench-baselines/LAST``) otherwise. A time that grows, or a ratio over numpy
that falls, by more than ``--threshold`` (default 5%) is flagged ``REGRESSION`` (and
``faster`` the other way); the exit status is 1 when any figure regressed. Timings on a
loaded machine are noise: save and compare on the same quiet machine. ``--quick``
shortens the Python benches (fewer speeds and runs; do not compare a quick run against
a full baseline), ``--skip-cargo`` / ``--skip-python`` leave one side out and
``--filter REGEX`` passes a benchmark filter to criterion.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
CRITERION = ROOT / "target" / "criterion"
STORE = ROOT / "target" / "bench-baselines"
BENCHES = ("eig", "hqr", "modes", "sim")


def python_benches(quick: bool) -> list[tuple[str, list[str]]]:
    """The Python benches and their arguments."""
    study = ["--runs", "4", "--repeat", "1"] if quick else ["--runs", "16"]
    return [
        ("compare.py", ["--quick"] if quick else []),
        ("hqr_numpy.py", []),
        ("study_numpy.py", [*study, "--no-labelled"]),
    ]


def run_cargo(flag: str, name: str, filt: str | None) -> None:
    """``cargo bench`` of the tracked benches with ``flag NAME`` (criterion's options)."""
    cmd = ["cargo", "bench", "-p", "bikecore"]
    for b in BENCHES:
        cmd += ["--bench", b]
    cmd += ["--", flag, name]
    if filt is not None:
        cmd.append(filt)
    print("$ " + " ".join(cmd), flush=True)
    subprocess.run(cmd, cwd=ROOT, check=True)


def run_python(out: Path, quick: bool) -> None:
    """Run every Python bench with ``--json`` and merge their figures into ``out``."""
    env = {k: v for k, v in os.environ.items() if k not in ("OPENBLAS_CORETYPE", "OPENBLAS_L2_SIZE")}
    env["OPENBLAS_NUM_THREADS"] = "1"
    figures: dict[str, float] = {}
    out.parent.mkdir(parents=True, exist_ok=True)
    for script, args in python_benches(quick):
        part = out.with_suffix(f".{Path(script).stem}.json")
        cmd = [sys.executable, str(ROOT / "benches" / script), *args, "--json", str(part)]
        print("$ " + " ".join(cmd), flush=True)
        subprocess.run(cmd, cwd=ROOT, env=env, check=True)
        figures.update(json.loads(part.read_text()))
        part.unlink()
    out.write_text(json.dumps(figures, indent=1, sort_keys=True))


def criterion_figures(baseline: str) -> dict[str, float]:
    """Median [ns] of every criterion benchmark saved under ``baseline``, by its folder
    (``group/function[/parameter]``)."""
    out = {}
    if not CRITERION.is_dir():
        return out
    for est in sorted(CRITERION.glob(f"**/{baseline}/estimates.json")):
        bench = est.parent.parent.relative_to(CRITERION).as_posix()
        out[f"criterion/{bench}"] = json.loads(est.read_text())["median"]["point_estimate"]
    return out


def reference_only(name: str) -> bool:
    """numpy's own times are printed for reference, never flagged (the ratios are)."""
    return name.rsplit("/", 1)[-1].startswith("numpy_") and "_over_" not in name


def higher_is_better(name: str) -> bool:
    """Ratios over numpy grow when bikestab gets faster; every other figure is a time."""
    return "_over_" in name


def report(old: dict[str, float], new: dict[str, float], threshold: float) -> int:
    """Print each figure's change; return the number of regressions."""
    names = sorted(set(old) | set(new))
    width = max((len(n) for n in names), default=10)
    print(f"\n{'figure':<{width}} {'baseline':>12} {'now':>12} {'change':>8}")
    bad = 0
    for n in names:
        a, b = old.get(n), new.get(n)
        if a is None or b is None or a == 0:
            sa, sb = ("-" if x is None else f"{x:.4g}" for x in (a, b))
            print(f"{n:<{width}} {sa:>12} {sb:>12} {'new' if a is None else 'gone':>8}")
            continue
        change = b / a - 1.0
        worse = -change if higher_is_better(n) else change
        verdict = "REGRESSION" if worse > threshold else ("faster" if worse < -threshold else "")
        verdict = "(reference)" if reference_only(n) else verdict
        bad += verdict == "REGRESSION"
        print(f"{n:<{width}} {a:12.4g} {b:12.4g} {100 * change:+7.1f}% {verdict}")
    units = "criterion: medians in ns; *_us, *_ms: times; *_over_*: ratios, higher is better; numpy's: reference"
    print(f"\n{bad} regression(s) beyond {100 * threshold:.0f}% ({units})")
    return bad


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("action", choices=["save", "compare", "show"])
    p.add_argument("--name", default=None, help="baseline name (save: main; else the last saved)")
    p.add_argument("--threshold", type=float, default=0.05, help="relative change flagged (default 0.05)")
    p.add_argument("--quick", action="store_true", help="shorter Python benches")
    p.add_argument("--skip-cargo", action="store_true")
    p.add_argument("--skip-python", action="store_true")
    p.add_argument("--filter", default=None, help="criterion benchmark filter (regex)")
    args = p.parse_args(argv)
    last = STORE / "LAST"
    if args.action == "save":
        name = args.name or "main"
        if not args.skip_cargo:
            run_cargo("--save-baseline", name, args.filter)
        if not args.skip_python:
            run_python(STORE / name / "python.json", args.quick)
        STORE.mkdir(parents=True, exist_ok=True)
        last.write_text(name)
        print(f"saved baseline {name!r} ({STORE / name}, criterion: {CRITERION}/**/{name})")
        return 0
    name = args.name or (last.read_text().strip() if last.exists() else None)
    if name is None:
        p.error("no saved baseline: run `python tools/bench_compare.py save` first")
    if args.action == "compare":
        if not args.skip_cargo:
            run_cargo("--baseline", name, args.filter)
        if not args.skip_python:
            run_python(STORE / name / "now.json", args.quick)
    old = criterion_figures(name)
    new = criterion_figures("new") if old else {}
    new = {k: v for k, v in new.items() if k in old}  # benchmarks not run this time are not compared
    for path, into in ((STORE / name / "python.json", old), (STORE / name / "now.json", new)):
        if path.exists():
            into.update(json.loads(path.read_text()))
    print(f"baseline {name!r}")
    return 1 if report(old, new, args.threshold) else 0


if __name__ == "__main__":
    sys.exit(main())
