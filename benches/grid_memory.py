"""Peak memory and time of a dense Whipple grid of 10^5 bicycles (issue 5's target:
within 500 MB peak, keeping only indexes and critical speeds, not eigenvalues).

Run: ``python benches/grid_memory.py [--points 100000]``. The peak resident set size is
read from ``resource.getrusage`` (Linux: kilobytes) after the run.
"""

from __future__ import annotations

import argparse
import resource
import time

import numpy as np


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--points", type=int, default=100_000)
    p.add_argument("--chunk-size", type=int, default=4096)
    args = p.parse_args()
    from bikestab import Bicycle
    from bikestab.studies.grid import grid

    n_c = 100
    n_lam = 100
    n_m = max(1, args.points // (n_c * n_lam))
    axes = {
        "c": np.linspace(0.01, 0.12, n_c),
        "lam": np.deg2rad(np.linspace(8.0, 30.0, n_lam)),
        "mB": np.linspace(60.0, 110.0, n_m),
    }
    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    t0 = time.perf_counter()
    ds = grid(Bicycle.benchmark(), axes, speeds=(0.0, 25.0), chunk_size=args.chunk_size, progress=False)
    dt = time.perf_counter() - t0
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    n = int(np.prod(list(ds.sizes.values())))
    stable = int(np.isfinite(ds["self_stable_start"]).sum())
    print(f"{n} Whipple bicycles over 0-25 m/s (exact critical speeds and self-stable intervals)")
    print(f"  time {dt:.3f} s ({dt / n * 1e6:.2f} us per bicycle)")
    print(f"  peak RSS {peak:.0f} MB (before the grid: {before:.0f} MB)")
    print(f"  {stable} bicycles have a self-stable interval; fields: {', '.join(ds.data_vars)}")


if __name__ == "__main__":
    main()
