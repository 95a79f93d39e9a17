"""Regenerate the figures and tables of docs/uncertainty.md.

    python tools/uncertainty_docs.py compute   # the studies (minutes), pickled to --cache
    python tools/uncertainty_docs.py figures   # figures and tables from the cache
    python tools/uncertainty_docs.py propagation   # only the propagation part, into the cache

Sobol' studies of the nine Doria & Roa factors (N base samples, default 256), the 2^9
factorial of both bicycles, a Morris screening of 35 parameters, Monte Carlo vs linear
propagation; figures go to docs/figures/uncertainty_*.png.
"""

from __future__ import annotations

import argparse
import pickle
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
BIKES = ("benchmark", "pista_rider")


def compute(cache: Path, n: int) -> None:
    from bikestab import Bicycle
    from bikestab.studies import factorial, sensitivity
    from bikestab.studies.doe import FactorialDesign

    cache.mkdir(parents=True, exist_ok=True)
    out = {}
    for bike in BIKES:
        t = time.perf_counter()
        out[f"sobol_{bike}"] = sensitivity.sobol(
            bike, sensitivity.doria_factors(), n=n, model="extended", checkpoint=cache / f"ck_sobol_{bike}_{n}"
        )
        print(f"sobol {bike}: {out[f'sobol_{bike}'].meta['runs']} runs {time.perf_counter() - t:.1f} s", flush=True)
    design = FactorialDesign.from_file(str(ROOT / "python/bikestab/data/factors/doria2017.toml"))
    t = time.perf_counter()
    study = factorial.run_factorial([Bicycle.named(b) for b in BIKES], design, ofat_levels=2)
    out["factorial"] = {b: study.analyses[b] for b in BIKES}
    print(f"factorial: {time.perf_counter() - t:.1f} s", flush=True)
    names = [*Bicycle.benchmark().to_dict(), *[f.name for f in sensitivity.doria_factors()]]
    fac = sensitivity.relative_factors("benchmark", names[:26], 0.02, model="extended")
    fac.update({f.name: {"low": f.a, "high": f.b} for f in sensitivity.doria_factors()})
    t = time.perf_counter()
    out["morris"] = sensitivity.morris("benchmark", fac, trajectories=20, model="extended")
    print(f"morris: {out['morris'].meta['runs']} runs {time.perf_counter() - t:.1f} s", flush=True)
    out.update(propagation())
    (cache / f"studies_{n}.pkl").write_bytes(pickle.dumps(out))


def propagation() -> dict:
    """Linear against Monte Carlo for the Pista with rider's measured uncertainties (the
    BicycleParameters-style file of the tests, 26 parameters with +/-)."""
    import numpy as np

    from bikestab import Bicycle
    from bikestab.uncertainty import eigenvalue_bands, propagate

    bike = Bicycle.from_file(ROOT / "tests/data/pista_riderBenchmark.txt")
    out = {}
    for model in ("whipple", "extended"):
        t = time.perf_counter()
        out[f"linear_{model}"] = propagate(bike, model=model, eigenvalues={"weave": [5.0]})
        t1 = time.perf_counter()
        out[f"mc_{model}"] = propagate(
            bike, model=model, method="montecarlo", n=2000, seed=0, sampling="lhs", eigenvalues={"weave": [5.0]}
        )
        t2 = time.perf_counter()
        out[f"seconds_{model}"] = (t1 - t, t2 - t1)
        print(f"propagation {model}: linear {t1 - t:.1f} s, Monte Carlo 2000 {t2 - t1:.1f} s", flush=True)
    out["bands"] = eigenvalue_bands(bike, np.linspace(0.0, 10.0, 201))
    out["bands_bike"] = bike
    return out


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("stage", choices=("compute", "propagation", "figures"))
    p.add_argument("--cache", default=str(ROOT / ".uncertainty_cache"))
    p.add_argument("--n", type=int, default=256)
    a = p.parse_args(argv)
    if a.stage == "compute":
        compute(Path(a.cache), a.n)
    elif a.stage == "propagation":  # only this part, into the existing cache
        path = Path(a.cache) / f"studies_{a.n}.pkl"
        path.write_bytes(pickle.dumps(pickle.loads(path.read_bytes()) | propagation()))
    else:
        from bikestab.studies.sensitivity_figures import docs_figures

        docs_figures(pickle.loads((Path(a.cache) / f"studies_{a.n}.pkl").read_bytes()), ROOT / "docs" / "figures")
    return 0


if __name__ == "__main__":
    sys.exit(main())
