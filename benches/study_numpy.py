"""The factorial study by bikestab against the obvious numpy pipeline, in one process.

    env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE OPENBLAS_NUM_THREADS=1 \\
        python benches/study_numpy.py [--runs N] [--repeat R] [--bikes benchmark,pista_rider]

The study is the main job, ``bikestab study factorial``: the Doria & Roa (2017) factors
(``data/factors/doria2017.toml``, 2^9 = 512 runs), each bicycle, the extended model,
0-25 m/s.

bikestab
    ``bikestab.studies.factorial.run_factorial``'s engine, ``studies.evaluate_points``: every
    index of every run (weave, capsize and wobble areas, self-stability area and range,
    critical speeds) adaptively to a relative tolerance of 1e-8, on one thread and on
    all threads.
numpy (the obvious way)
    per run: bikestab's exported ``A(v) = A0 + v A1 + v^2 A2`` (``StateSpace.matrices``),
    assembled in numpy at 0.01 m/s (2501 speeds, 0-25 m/s), stacked, one
    ``numpy.linalg.eigvals`` call, ``g(v) = max Re lambda`` over *all* 12 eigenvalues,
    area ``trapezoid(max(0, -g), v)`` and range = length of ``{g < 0}`` (grid crossings
    interpolated linearly).

What the numpy pipeline computes is not the self-stability area. It has no mode labels,
so it takes the least-damped of *all* eigenvalues, castering and the four tyre relaxation
modes included, where the index takes the least-damped of weave, capsize and wobble
(DESIGN.md). The two agree only where every other mode is more damped than those three.
To separate that difference from the trapezoid error, the script also integrates the
*labelled* quantity on the same grid (bikestab's tracked ``Sweep`` at the 2501 speeds,
``max`` of the weave, capsize and wobble real parts), and reports both:

    naive - adaptive = (naive - labelled grid)  +  (labelled grid - adaptive)
                        which eigenvalues           trapezoid error at 0.01 m/s

Timing: ``--repeat R`` rounds (default 3), each timing bikestab on one thread, on all
threads and the numpy pipeline on the same runs back to back, best of the rounds (so the
ratio sees the same machine load). ``--runs N`` times N runs per bicycle (evenly spaced in
Yates order, the first and last included); the numpy total for all runs is then
*extrapolated* from that subset, and the output says so, while bikestab is also timed once
on every run (and its subset results are checked bit-identical to the full batch).
``--only bikestab|numpy|setup`` does one untimed pass of one pipeline on the subset, for
instruction counts (subtract the ``setup`` run)::

    RAYON_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 valgrind --tool=callgrind \
        python benches/study_numpy.py --runs 4 --only numpy

Not part of the tests; timings on a shared machine are noisy.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import time
from collections.abc import Callable
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np

import bikestab
from bikestab import _core
from bikestab.cli import load_bike
from bikestab.modes import Sweep
from bikestab.studies import evaluate_points
from bikestab.studies.doe import FactorialDesign
from bikestab.studies.factorial import _parameter_arrays

MODEL = "extended"
V_MIN, V_MAX, DV = 0.0, 25.0, 0.01
SELF_MODES = ("weave", "capsize", "wobble")


def positive_length(v: np.ndarray, g: np.ndarray) -> float:
    """Length of ``{v : g(v) < 0}`` for g sampled at v, linear between samples."""
    neg = g < 0
    total = 0.0
    for k in range(len(v) - 1):
        a, b = g[k], g[k + 1]
        if neg[k] and neg[k + 1]:
            total += v[k + 1] - v[k]
        elif neg[k] != neg[k + 1]:
            t = a / (a - b)  # zero of the chord
            total += (v[k + 1] - v[k]) * (t if neg[k] else 1.0 - t)
    return float(total)


def numpy_run(ss: Any, v: np.ndarray) -> tuple[float, float, dict[str, float]]:
    """The obvious pipeline for one run: (area, range, seconds per stage)."""
    t0 = time.perf_counter()
    a0, a1, a2, _ = ss.matrices()
    vv = v[:, None, None]
    a = a0 + vv * (a1 + vv * a2)
    t1 = time.perf_counter()
    ev = np.linalg.eigvals(a)
    t2 = time.perf_counter()
    g = ev.real.max(axis=1)
    area = float(np.trapezoid(np.maximum(0.0, -g), v))
    rng = positive_length(v, g)
    t3 = time.perf_counter()
    return area, rng, {"assembly": t1 - t0, "eigvals": t2 - t1, "indexes": t3 - t2}


def labelled_run(ss: Any, v: np.ndarray) -> tuple[float, float, int, int]:
    """The self-stability quantity itself on the same grid, from bikestab's tracked and
    labelled sweep: (area, range, number of grid speeds where a mode other than weave,
    capsize and wobble is the least damped, and how many of those have weave, capsize and
    wobble all stable, i.e. where the naive integrand differs)."""
    sw = Sweep._compute(ss, v)
    parts = sw.real_parts()
    g = np.max([parts[m] for m in SELF_MODES if m in parts], axis=0)
    g_all = sw.eigenvalues.real.max(axis=1)
    other = g_all > g + 1e-12 * np.maximum(1.0, np.abs(g))
    area = float(np.trapezoid(np.maximum(0.0, -g), v))
    return area, positive_length(v, g), int(np.count_nonzero(other)), int(np.count_nonzero(other & (g < 0)))


def subset(n_runs: int, n: int | None) -> np.ndarray:
    if n is None or n >= n_runs:
        return np.arange(n_runs)
    if n < 2:
        raise SystemExit("--runs must be at least 2")
    return np.unique(np.round(np.linspace(0, n_runs - 1, n)).astype(int))


def describe(name: str, x: np.ndarray, y: np.ndarray) -> str:
    """Absolute and relative differences ``x - y`` (relative to ``|y|``; 0 where both are 0)."""
    d = x - y
    with np.errstate(divide="ignore", invalid="ignore"):
        r = np.where(d == 0.0, 0.0, np.abs(d) / np.abs(y))
    return (
        f"  {name:<34} max |diff| {np.max(np.abs(d)):9.3e}  median {np.median(np.abs(d)):9.3e}"
        f"  max rel {np.max(r):9.3e}  median rel {np.median(r):9.3e}"
    )


def environment() -> list[str]:
    lines = [
        f"python {platform.python_version()}, numpy {np.__version__}, bikestab {bikestab.__version__}",
        f"cores: {os.cpu_count()}, RAYON_NUM_THREADS={os.environ.get('RAYON_NUM_THREADS', '(unset)')}",
    ]
    for var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "OPENBLAS_CORETYPE", "OPENBLAS_L2_SIZE"):
        lines.append(f"{var}={os.environ.get(var, '(unset)')}")
    return lines


class Bike:
    """One bicycle's factorial: its stacked parameter arrays, the timed subset of runs and
    their state spaces (built once, outside the timings)."""

    def __init__(self, name: str, runs: Any, n: int | None) -> None:
        self.name = name
        self.arrays = _parameter_arrays(load_bike(name), runs, MODEL)
        self.n_runs = len(runs)
        self.idx = subset(self.n_runs, n)
        ar = self.arrays

        def per_run(a: Any) -> bool:
            return isinstance(a, np.ndarray) and a.ndim >= 1 and a.shape[0] == self.n_runs

        # Per-run arrays are subset; the tyre lags (one pair for all runs) and the
        # one-row aero / rider arrays (or None) apply to every run as they are.
        self.sub = {k: (a[self.idx] if per_run(a) else a) for k, a in ar.items()}

        def row(a: np.ndarray | None, i: int) -> np.ndarray | None:
            return None if a is None else a[i if per_run(a) else 0]

        front_lag, rear_lag = ar["lags"]
        self.spaces = [
            _core.ExtendedModel(
                ar["bikes"][i], ar["front"][i], ar["rear"][i], row(ar["compliance"], i), float(ar["c_delta"][i]),
                front_lag, rear_lag, row(ar["aero"], i), row(ar["rider"], i),
            ).state_space()
            for i in self.idx
        ]  # fmt: skip

    def bikestab(self, threads: int | None, every: bool = False) -> dict[str, np.ndarray]:
        """All indexes of the subset (or of every run) by bikestab."""
        arrays = self.arrays if every else self.sub
        return evaluate_points(MODEL, **arrays, v_min=V_MIN, v_max=V_MAX, rtol=1e-8, threads=threads, strict=False)

    def numpy(self, v: np.ndarray) -> tuple[np.ndarray, np.ndarray, dict[str, float]]:
        """The obvious pipeline on the subset: areas, ranges, seconds per stage."""
        areas, ranges, stages = [], [], {"assembly": 0.0, "eigvals": 0.0, "indexes": 0.0}
        for ss in self.spaces:
            a, r, st = numpy_run(ss, v)
            areas.append(a)
            ranges.append(r)
            for k in stages:
                stages[k] += st[k]
        return np.array(areas), np.array(ranges), stages


def timed(fn: Callable[[], Any]) -> tuple[float, Any]:
    t0 = time.perf_counter()
    out = fn()
    return time.perf_counter() - t0, out


def main(argv: list[str] | None = None) -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--runs", type=int, default=None, help="time N runs per bicycle (default: all 512)")
    p.add_argument("--bikes", default="benchmark,pista_rider")
    p.add_argument("--repeat", type=int, default=3, help="interleaved rounds, best of (default 3)")
    p.add_argument("--no-labelled", action="store_true", help="skip the labelled-grid reference")
    p.add_argument("--json", default=None, help="also write the tracked figures to this JSON file")
    p.add_argument("--only", choices=["bikestab", "numpy", "setup"], default=None,
                   help="one untimed pass of one pipeline on the subset (for valgrind --tool=callgrind)")  # fmt: skip
    args = p.parse_args(argv)
    design = FactorialDesign.from_file(str(resources.files("bikestab") / "data" / "factors" / "doria2017.toml"))
    runs = design.runs()
    v = np.linspace(V_MIN, V_MAX, round((V_MAX - V_MIN) / DV) + 1)
    bikes = [Bike(name, runs, args.runs) for name in args.bikes.split(",")]
    if args.only is not None:
        for b in bikes:
            if args.only == "bikestab":
                b.bikestab(1)
            elif args.only == "numpy":
                b.numpy(v)
        print(f"--only {args.only}: {sum(len(b.idx) for b in bikes)} runs")
        return

    for line in environment():
        print(line)
    print(f"factorial {', '.join(design.names)}: 2^{design.k} = {len(runs)} runs per bicycle, "
          f"{MODEL} model, {V_MIN:g}-{V_MAX:g} m/s; numpy grid {v.size} speeds (step {DV} m/s)")  # fmt: skip
    n_all = sum(b.n_runs for b in bikes)
    n_sub = sum(len(b.idx) for b in bikes)
    every = n_sub == n_all
    print(f"timed: {n_sub} of {n_all} runs" + ("" if every else " (evenly spaced in Yates order)") +
          f", best of {args.repeat} interleaved rounds (bikestab 1 thread, all threads, numpy)")  # fmt: skip

    best = {(b.name, k): float("inf") for b in bikes for k in ("bs1", "bsN", "np")}
    stages = {}
    res: dict[str, Any] = {}
    for _ in range(args.repeat):
        for b in bikes:
            t, res[b.name] = timed(lambda b=b: b.bikestab(1))
            best[b.name, "bs1"] = min(best[b.name, "bs1"], t)
            t, _ = timed(lambda b=b: b.bikestab(None))
            best[b.name, "bsN"] = min(best[b.name, "bsN"], t)
            t, out = timed(lambda b=b: b.numpy(v))
            if t < best[b.name, "np"]:
                best[b.name, "np"] = t
                stages[b.name] = out[2]
            res[b.name, "np"] = out
    full = {}
    if not every:
        for b in bikes:
            t1, full[b.name] = timed(lambda b=b: b.bikestab(1, every=True))
            tn, _ = timed(lambda b=b: b.bikestab(None, every=True))
            full[b.name, "t"] = (t1, tn)

    ms = 1e3
    print()
    print(f"per run, mean over the {n_sub} timed runs [ms]:")
    print(f"  {'bicycle':<12} {'bikestab 1 thr':>15} {'all threads':>12} {'numpy':>10} {'ratio':>7}  solves/run")
    for b in bikes:
        k = len(b.idx)
        b1, bn, tn = best[b.name, "bs1"] / k, best[b.name, "bsN"] / k, best[b.name, "np"] / k
        solves = res[b.name]["n_solves"].mean()
        print(f"  {b.name:<12} {b1 * ms:15.3f} {bn * ms:12.3f} {tn * ms:10.3f} {tn / b1:6.1f}x  "
              f"{solves:.0f} (numpy: {v.size})")  # fmt: skip
    b1 = sum(best[b.name, "bs1"] for b in bikes) / n_sub
    bn = sum(best[b.name, "bsN"] for b in bikes) / n_sub
    tn = sum(best[b.name, "np"] for b in bikes) / n_sub
    print(f"  {'all':<12} {b1 * ms:15.3f} {bn * ms:12.3f} {tn * ms:10.3f} {tn / b1:6.1f}x")
    if args.json is not None:
        figures = {
            "study_numpy/bikestab_1_thread_ms_per_run": b1 * ms,
            "study_numpy/bikestab_all_threads_ms_per_run": bn * ms,
            "study_numpy/numpy_ms_per_run": tn * ms,
            "study_numpy/numpy_over_bikestab_per_core": tn / b1,
            "study_numpy/solves_per_run": float(np.mean(np.concatenate([res[b.name]["n_solves"] for b in bikes]))),
        }
        Path(args.json).write_text(json.dumps(figures, indent=1))
    st = {k: sum(stages[b.name][k] for b in bikes) / n_sub for k in ("assembly", "eigvals", "indexes")}
    print("  numpy stages: " + ", ".join(f"{k} {t * ms:.3f} ms ({t / v.size * 1e6:.2f} us per speed)"
                                        for k, t in st.items()))  # fmt: skip
    print()
    print(f"all {n_all} runs [s]:")
    if every:
        print(f"  bikestab 1 thread {b1 * n_all:8.2f}, all threads {bn * n_all:8.2f}, numpy {tn * n_all:8.2f} "
              f"(measured, best of {args.repeat})")  # fmt: skip
    else:
        t1 = sum(full[b.name, "t"][0] for b in bikes)
        t2 = sum(full[b.name, "t"][1] for b in bikes)
        print(f"  bikestab 1 thread {t1:8.2f}, all threads {t2:8.2f} (measured, one pass over every run)")
        print(f"  numpy             {tn * n_all:8.2f} (EXTRAPOLATED from {n_sub} runs: mean per run x {n_all})")
        same = all(
            np.array_equal(full[b.name][f][b.idx], res[b.name][f], equal_nan=True)
            for b in bikes for f in ("self_stability_area", "self_stability_range", "n_solves")
        )  # fmt: skip
        print(f"  bikestab subset results bit-identical to the same runs in the full batch: {same}")

    vals: dict[str, list[np.ndarray]] = {}
    for b in bikes:
        got = {
            "area_adaptive": res[b.name]["self_stability_area"],
            "range_adaptive": res[b.name]["self_stability_range"],
            "area_naive": res[b.name, "np"][0],
            "range_naive": res[b.name, "np"][1],
        }
        if not args.no_labelled:
            lab = [labelled_run(ss, v) for ss in b.spaces]
            got["area_labelled"] = np.array([x[0] for x in lab])
            got["range_labelled"] = np.array([x[1] for x in lab])
            got["other"] = np.array([x[2] for x in lab])
            got["other_stable"] = np.array([x[3] for x in lab])
        for k, x in got.items():
            vals.setdefault(k, []).append(np.asarray(x, dtype=float))
    cat = {k: np.concatenate(x) for k, x in vals.items() if x}
    print()
    print(f"agreement over the {n_sub} runs of the numpy pipeline (adaptive = bikestab's index, rtol 1e-8):")
    for q, unit in (("area", "m/s^2"), ("range", "m/s")):
        print(f"self-stability {q} [{unit}]:")
        print(describe("naive - adaptive", cat[f"{q}_naive"], cat[f"{q}_adaptive"]))
        if f"{q}_labelled" in cat:
            print(describe("naive - labelled grid (eigenvalues)", cat[f"{q}_naive"], cat[f"{q}_labelled"]))
            print(describe("labelled grid - adaptive (trapezoid)", cat[f"{q}_labelled"], cat[f"{q}_adaptive"]))
    if "other" in cat:
        print("grid speeds where a mode other than weave, capsize and wobble (castering, tyre) is the least")
        print(f"damped: {int(cat['other'].sum())} of {n_sub * v.size} ({int(np.count_nonzero(cat['other']))} runs); "
              f"of those with weave, capsize and wobble all stable (where the naive integrand differs): "
              f"{int(cat['other_stable'].sum())}")  # fmt: skip
    print()
    print("The numpy pipeline gives one number per run: no weave/capsize/wobble areas, no critical")
    print("speeds beyond the grid's resolution, no mode labels (whether wobble is unstable).")


if __name__ == "__main__":
    main()
