"""Throughput, overhead per chunk and peak memory of an extended-model grid through
dask.distributed (issue 19, target 5), against the serial run of the same grid.

Run: ``python benches/grid_dask.py [--points 100000] [--chunk-size 2048] [--workers 1 2]``.
The grid is the extended (compliant) benchmark bicycle over tyre cornering stiffness x
relaxation length x frame stiffness x trail (Cartesian product, about ``--points``
points). It is evaluated

1. serially in this process (``threads=1``),
2. on a ``LocalCluster`` of ``k`` worker processes, one thread each, for each ``k`` of
   ``--workers`` (``threads=1`` per chunk, so ``k`` workers use ``k`` cores),

and every dask result is checked to be bit-identical to the serial one (raw bits of
every column). Printed per run: wall time, points per second, speed-up over the serial
run, the overhead per chunk ``(t_dask(k) * k - t_serial) / n_chunks`` (the scheduling,
pickling and transfer cost one chunk adds, assuming perfect parallel work), and the peak
resident set size of this process and of each worker (``resource.getrusage``, Linux
kilobytes): a worker holds one chunk's models and results at a time, so its peak is
bounded by the chunk size, not by the grid. ``--serial-points`` lets the serial
reference run on a prefix of the grid only (its throughput then extrapolates). The whole
grid is then also evaluated in this process with ``--reference-threads`` threads (results
are bit-identical for any thread count: ``tests/test_grid.py``), and every dask result
is checked against that whole reference. ``--prefix-workers K ...`` runs those cluster
sizes on the serial prefix only (their throughput compared with the serial run on the same
points), so that e.g. one worker need not take as long as the serial run over 10^5 points.

The same call runs on a remote cluster: start ``dask scheduler`` and ``dask worker
tcp://HOST:8786 --nthreads 1`` on the machines (same bikestab build), then pass
``--scheduler tcp://HOST:8786`` (``grid(..., client=Client("tcp://HOST:8786"))``).
"""

from __future__ import annotations

import argparse
import resource
import time

import numpy as np


def peak_mb() -> float:
    """Peak resident set size of this process [MB] (Linux: ru_maxrss in kB)."""
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


def axes_for(points: int) -> dict[str, np.ndarray]:
    """Four axes whose product is the smallest one of at least ``points`` points."""
    per = max(2, int(np.ceil(points**0.25)))
    return {
        "C_alpha": np.linspace(8.0, 20.0, per),
        "sigma_alpha": np.linspace(0.01, 0.06, per),
        "k_beta": np.linspace(1000.0, 6000.0, per),
        "c": np.linspace(0.06, 0.10, max(1, -(-points // per**3))),
    }


def bits(df) -> dict[str, np.ndarray]:
    """Raw bits of every column (floats as int64 views)."""
    return {k: (df[k].to_numpy().view(np.int64) if df[k].dtype == np.float64 else df[k].to_numpy()) for k in df}


def same_bits(a, b) -> bool:
    """Whether two frames hold the same index and the same bits in every column."""
    if list(a.index) != list(b.index) or list(a.columns) != list(b.columns):
        return False
    ba, bb = bits(a), bits(b)
    return all(np.array_equal(ba[k], bb[k]) for k in ba)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--points", type=int, default=100_000, help="grid size (at least; default 100000)")
    p.add_argument("--chunk-size", type=int, default=2048)
    p.add_argument("--workers", type=int, nargs="+", default=[1, 2], help="LocalCluster sizes to run")
    p.add_argument("--serial-points", type=int, default=None, help="serial run on this prefix only")
    p.add_argument("--reference-threads", type=int, default=2,
                   help="threads of the in-process run over the whole grid when --serial-points cuts the serial run")
    p.add_argument("--prefix-workers", type=int, nargs="*", default=[],
                   help="cluster sizes that run on the serial prefix only")
    p.add_argument("--scheduler", default=None, help="address of a running cluster, e.g. tcp://host:8786")
    args = p.parse_args()

    import distributed

    from bikestab import Bicycle
    from bikestab.studies.grid import grid

    bike = Bicycle.benchmark()
    axes = axes_for(args.points)
    n = int(np.prod([len(v) for v in axes.values()]))
    n_chunks = -(-n // args.chunk_size)
    kw = dict(model="extended", chunk_size=args.chunk_size, progress=False, as_frame=True, threads=1)
    print(f"extended grid: {n} points ({' x '.join(f'{k} {len(v)}' for k, v in axes.items())}), "
          f"chunk size {args.chunk_size}, {n_chunks} chunks")  # fmt: skip

    serial_axes = axes
    if args.serial_points is not None and args.serial_points < n:
        # A prefix of the grid: the leading axis cut so that about serial_points remain.
        rest = n // len(axes["C_alpha"])
        keep = max(1, args.serial_points // rest)
        serial_axes = {**axes, "C_alpha": axes["C_alpha"][:keep]}
    n_serial = int(np.prod([len(v) for v in serial_axes.values()]))
    t0 = time.perf_counter()
    serial = grid(bike, serial_axes, **kw)
    t_serial_prefix = time.perf_counter() - t0
    t_serial = t_serial_prefix * n / n_serial
    note = "" if n_serial == n else f" (extrapolated from {n_serial} points: {t_serial_prefix:.2f} s)"
    print(f"serial, 1 thread: {t_serial:.2f} s{note}, {n / t_serial:.0f} points/s, "
          f"{1e3 * t_serial / n:.3f} ms per point; peak RSS {peak_mb():.0f} MB")  # fmt: skip
    reference = serial
    if n_serial < n:
        t0 = time.perf_counter()
        reference = grid(bike, axes, **{**kw, "threads": args.reference_threads})
        dt = time.perf_counter() - t0
        same = same_bits(reference.iloc[:n_serial], serial)
        print(f"whole grid in this process, {args.reference_threads} threads: {dt:.2f} s, {n / dt:.0f} points/s; "
              f"its first {n_serial} points bit-identical to the serial run: {same}; "
              f"peak RSS {peak_mb():.0f} MB")  # fmt: skip
        if not same:
            raise SystemExit("the threaded reference differs from the serial run")

    def run(client: distributed.Client, label: str, k: int, prefix: bool = False) -> None:
        run_axes, n_run = (serial_axes, n_serial) if prefix else (axes, n)
        t_base = t_serial_prefix if prefix else t_serial
        chunks = -(-n_run // args.chunk_size)
        t0 = time.perf_counter()
        df = grid(bike, run_axes, client=client, **kw)
        dt = time.perf_counter() - t0
        rss = client.run(lambda: resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024)
        same = same_bits(df, reference.iloc[:n_run])
        over = (dt * k - t_base) / chunks
        where = f" ({n_run} points, {chunks} chunks)" if prefix else ""
        print(f"{label}{where}: {dt:.2f} s, {n_run / dt:.0f} points/s, speed-up {t_base / dt:.2f}x, "
              f"overhead per chunk {1e3 * over:.1f} ms; worker peak RSS "
              f"{', '.join(f'{v:.0f}' for v in rss.values())} MB; bit-identical to serial: {same}")  # fmt: skip
        if not same:
            raise SystemExit("dask results differ from the serial run")

    if args.scheduler is not None:
        with distributed.Client(args.scheduler) as client:
            k = len(client.scheduler_info()["workers"])
            run(client, f"cluster {args.scheduler}, {k} workers", k)
        return
    for k in args.workers:
        with distributed.LocalCluster(n_workers=k, threads_per_worker=1, processes=True, dashboard_address=None) as cl:
            with distributed.Client(cl) as client:
                run(client, f"LocalCluster, {k} worker{'s' if k > 1 else ''}", k, prefix=k in args.prefix_workers)
    print(f"this process: peak RSS {peak_mb():.0f} MB")


if __name__ == "__main__":
    main()
