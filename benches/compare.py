"""Side-by-side timing of Whipple eigenvalues: bikestab vs numpy vs BicycleParameters.

All three work on the benchmark bicycle (Meijaard et al. 2007) and the same speeds:

- bikestab ``Whipple.eigenvalues`` over N speeds, one thread and all threads;
- ``numpy.linalg.eigvals`` on the stacked ``(N, 4, 4)`` state matrices from
  ``Whipple.state_matrix`` (only the eigvals call is timed; LAPACK per matrix);
- BicycleParameters' ``Meijaard2007Model.calc_eigen(v=speeds)`` over N/100 speeds (the
  call a user makes: it builds A per speed and calls ``numpy.linalg.eig`` in a loop).

N = 1,000,000 (``--quick``: 100,000). Fast paths are best of 3 (time.perf_counter).
OPENBLAS_CORETYPE / OPENBLAS_L2_SIZE, where set, slow numpy; for a fair comparison run

    env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE python benches/compare.py

Not part of the test suite.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

import bikestab
from bikestab import Bicycle, Whipple


def best_of(fn: Callable[[], Any], repeat: int = 3) -> tuple[float, Any]:
    """Best wall time [s] of ``repeat`` calls, and the last result."""
    best, out = float("inf"), None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t0)
    return best, out


def environment() -> list[str]:
    lines = [
        f"python {platform.python_version()}, numpy {np.__version__}, bikestab {bikestab.__version__}",
        f"cores: {os.cpu_count()}, RAYON_NUM_THREADS={os.environ.get('RAYON_NUM_THREADS', '(unset)')}",
    ]
    for var in ("OPENBLAS_CORETYPE", "OPENBLAS_L2_SIZE", "OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS"):
        lines.append(f"{var}={os.environ.get(var, '(unset)')}")
    if os.environ.get("OPENBLAS_CORETYPE") or os.environ.get("OPENBLAS_L2_SIZE"):
        lines.append(
            "note: OPENBLAS_CORETYPE/OPENBLAS_L2_SIZE are set and may slow numpy; for a fair run: "
            "env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE python benches/compare.py"
        )
    try:
        from threadpoolctl import threadpool_info
    except ImportError:
        lines.append("threadpoolctl: not installed (pip install threadpoolctl to see the BLAS kernel)")
    else:
        for info in threadpool_info():
            keys = ("internal_api", "version", "architecture", "num_threads")
            lines.append("threadpoolctl: " + ", ".join(f"{k}={info.get(k)}" for k in keys))
    try:
        import bicycleparameters

        lines.append(f"bicycleparameters {bicycleparameters.__version__}")
    except ImportError:
        lines.append("bicycleparameters: not installed (pip install bicycleparameters)")
    return lines


def run(n: int, n_bp: int) -> dict[str, float]:
    for line in environment():
        print(line)
    bike = Bicycle.benchmark()
    model = Whipple(bike)
    speeds = np.linspace(0.0, 10.0, n)
    a = model.state_matrix(speeds)  # the same matrices for numpy

    # Warm up the thread pools and the allocator with one full-size call of each path: the
    # first writes into a fresh 64 MB output can cost more in page faults (and transparent
    # huge page compaction) than the solve itself on some machines, and whichever path ran
    # first would pay for it. Then best of 5, alternating the paths.
    model.eigenvalues(speeds)
    model.eigenvalues(speeds, threads=1)
    np.linalg.eigvals(a[:1000])
    t_one = t_all = t_np = float("inf")
    for _ in range(5):
        t, ev_one = best_of(lambda: model.eigenvalues(speeds, threads=1), 1)
        t_one = min(t_one, t)
        t, ev_all = best_of(lambda: model.eigenvalues(speeds), 1)
        t_all = min(t_all, t)
    for _ in range(2):
        t, ev_np = best_of(lambda: np.linalg.eigvals(a), 1)
        t_np = min(t_np, t)
    assert ev_one.tobytes() == ev_all.tobytes(), "thread count changed the result"

    # Sanity: largest deviation from LAPACK after pairing each row's eigenvalues.
    ref = np.sort_complex(ev_np)
    mine = np.sort_complex(ev_one)
    dev = np.abs(mine - ref) / np.maximum(1.0, np.abs(ref))
    worst = np.unravel_index(np.argmax(dev), dev.shape)

    t_bp = float("nan")
    try:
        from bicycleparameters.models import Meijaard2007Model
        from bicycleparameters.parameter_sets import Meijaard2007ParameterSet
    except ImportError:
        pass
    else:
        bp = Meijaard2007Model(Meijaard2007ParameterSet(dict(bike.to_dict(), v=0.0), True))
        v_bp = np.linspace(0.0, 10.0, n_bp)
        t0 = time.perf_counter()
        ev_bp, _ = bp.calc_eigen(v=v_bp)
        t_bp = time.perf_counter() - t0
        assert ev_bp.shape == (n_bp, 4)

    us = 1e6
    print()
    print(f"Whipple eigenvalues of the benchmark bicycle, {n:,} speeds (BicycleParameters {n_bp:,})")
    print(f"  bikestab, 1 thread       {t_one / n * us:9.4f} us/speed   ({t_one:.3f} s)")
    print(f"  bikestab, all threads    {t_all / n * us:9.4f} us/speed   ({t_all:.3f} s)")
    print(f"  numpy.linalg.eigvals     {t_np / n * us:9.4f} us/speed   ({t_np:.3f} s, stacked (n, 4, 4))")
    print(f"  BicycleParameters        {t_bp / n_bp * us:9.4f} us/speed   ({t_bp:.3f} s, calc_eigen(v=...))")
    print()
    print(f"  numpy / bikestab per core            {t_np / t_one:8.1f}x")
    print(f"  numpy / bikestab all cores           {t_np / t_all:8.1f}x")
    print(f"  bikestab all cores speed-up          {t_one / t_all:8.2f}x over 1 thread")
    print(f"  BicycleParameters / bikestab 1 core  {(t_bp / n_bp) / (t_one / n):8.0f}x")
    print(f"  BicycleParameters / bikestab all     {(t_bp / n_bp) / (t_all / n):8.0f}x")
    print()
    print(
        f"sanity: max |bikestab - numpy| / max(1, |lambda|) = {dev.max():.2e} "
        f"(at v = {speeds[worst[0]]:.6f} m/s); threads=1 and all threads bit-identical"
    )
    return {
        "whipple_eigenvalues/bikestab_1_thread_us": t_one / n * us,
        "whipple_eigenvalues/bikestab_all_threads_us": t_all / n * us,
        "whipple_eigenvalues/numpy_us": t_np / n * us,
        "whipple_eigenvalues/numpy_over_bikestab_per_core": t_np / t_one,
    }


def main(argv: list[str] | None = None) -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--quick", action="store_true", help="10x fewer speeds")
    p.add_argument("--json", default=None, help="also write the tracked figures to this JSON file")
    args = p.parse_args(argv)
    n = 100_000 if args.quick else 1_000_000
    figures = run(n, n // 100)
    if args.json is not None:
        Path(args.json).write_text(json.dumps(figures, indent=1))


if __name__ == "__main__":
    main()
