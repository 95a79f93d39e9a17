"""bikestab's batched 12x12 eigenvalues against numpy.linalg.eigvals, one process.

    env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE OPENBLAS_NUM_THREADS=1 python benches/hqr_numpy.py

The matrices are the state matrices of the extended model (benchmark bicycle, nominal
tyres and front-frame compliance: 12 states; and its rigid-front cut, 10 states) at 1000
speeds, 5..25 m/s. Per matrix, single thread, best of 7 calls per round and the best of 5
alternating rounds (on a shared machine the load drifts; alternating lets both sides see
the same load):

- bikestab: ``Extended.eigenvalues(speeds, threads=1)``, i.e. assembly of
  ``A0 + v A1 + v^2 A2``, the fixed-size kernel ``bikecore::hqr::eigenvalues_batch`` and
  the Python call overhead, everything included;
- numpy: ``numpy.linalg.eigvals`` (LAPACK ``dgeev``, no eigenvectors) on the stacked
  ``(1000, n, n)`` array that ``Extended.state_matrix(speeds)`` exports, assembly
  excluded (it is not timed for numpy).

It prints both times and the ratio numpy / bikestab, and checks that both give the same
eigenvalues (largest distance over ``||A||_F``). With ``cargo bench -p bikecore --bench
hqr`` run before, it also prints criterion's medians of the Rust kernels. Not part of the
tests (no timed assertions).
"""

from __future__ import annotations

import json
import os
import time
from pathlib import Path

import numpy as np

from bikestab import Bicycle, Extended

ROOT = Path(__file__).resolve().parent.parent
CRIT = ROOT / "target" / "criterion"
N_SPEEDS = 1000
ROUNDS = 5


def best_of(fn, repeat: int = 7) -> float:
    best = float("inf")
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def criterion_median_us(group: str, name: str, per: int) -> float | None:
    path = CRIT / group / name / "new" / "estimates.json"
    if not path.exists():
        return None
    est = json.loads(path.read_text())
    return est["median"]["point_estimate"] / per / 1e3  # ns per iteration -> us per matrix


def max_distance(ours: np.ndarray, theirs: np.ndarray, a: np.ndarray) -> float:
    """Largest distance from each of our eigenvalues to the nearest of numpy's, over
    ``||A||_F``, across the stack."""
    d = np.abs(ours[:, :, None] - theirs[:, None, :]).min(axis=2).max(axis=1)
    return float((d / np.linalg.norm(a, axis=(1, 2))).max())


def compare(label: str, model: Extended, speeds: np.ndarray) -> tuple[float, float]:
    a = model.state_matrix(speeds)
    n = a.shape[1]
    t_np = t_bs = float("inf")
    for _ in range(ROUNDS):
        t_np = min(t_np, best_of(lambda: np.linalg.eigvals(a)))
        t_bs = min(t_bs, best_of(lambda: model.eigenvalues(speeds, threads=1)))
    us_np = t_np / len(speeds) * 1e6
    us_bs = t_bs / len(speeds) * 1e6
    err = max_distance(model.eigenvalues(speeds, threads=1), np.linalg.eigvals(a), a)
    print(f"{label} ({n}x{n}), us per matrix:")
    print(f"  numpy.linalg.eigvals (stacked, assembly excluded)   {us_np:7.3f}")
    print(f"  bikestab Extended.eigenvalues (assembly included)   {us_bs:7.3f}")
    print(f"  ratio numpy / bikestab                              {us_np / us_bs:7.2f}x")
    print(f"  max |lambda_bikestab - lambda_numpy| / ||A||_F      {err:9.2e}")
    return us_np, us_bs


def main(argv: list[str] | None = None) -> None:
    import argparse

    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--json", default=None, help="also write the tracked figures to this JSON file")
    args = p.parse_args(argv)
    speeds = np.linspace(5.0, 25.0, N_SPEEDS)
    blas = os.environ.get("OPENBLAS_NUM_THREADS", "(unset)")
    print(f"numpy {np.__version__}, OPENBLAS_NUM_THREADS={blas}; {N_SPEEDS} speeds 5..25 m/s,")
    print(f"single thread, best of {ROUNDS} alternating rounds of best-of-7 calls")
    bike = Bicycle.benchmark()
    figures = {}
    for key, label, model in (
        ("compliant", "extended model, compliant front", Extended(bike)),
        ("rigid", "extended model, rigid front", Extended(bike, rigid_front=True)),
    ):
        us_np, us_bs = compare(label, model, speeds)
        figures[f"hqr_numpy/{key}_bikestab_us"] = us_bs
        figures[f"hqr_numpy/{key}_numpy_us"] = us_np
        figures[f"hqr_numpy/{key}_numpy_over_bikestab"] = us_np / us_bs
    rows = [
        ("hqr12real", "batch"),
        ("hqr12real", "cold"),
        ("hqr12", "batch"),
        ("hqr12", "cold"),
        ("hqr12", "warm"),
        ("nalgebra12", "static"),
        ("nalgebra12", "dense"),
    ]
    med = [(g, n, criterion_median_us(g, n, N_SPEEDS)) for g, n in rows]
    if any(m is not None for _, _, m in med):
        print("criterion medians from the last `cargo bench -p bikecore --bench hqr`, us/matrix:")
        for g, n, m in med:
            if m is not None:
                print(f"  {g}/{n:<10} {m:7.3f}")
    if args.json is not None:
        Path(args.json).write_text(json.dumps(figures, indent=1))


if __name__ == "__main__":
    main()
