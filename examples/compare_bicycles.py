"""Eigenvalues of several bicycles in one figure.

``bikestab.plots.compare`` tracks and labels the modes of each bicycle or vehicle
(``model.sweep``) and draws the real part and the frequency of every mode against speed:
colour is the mode (``bikestab.style``), line style the vehicle. The benchmark bicycle,
the Batavus Browser with rider Jason (BicycleParameters' ``browser_jason``) and the
benchmark with a 10 mm shorter trail.
"""

from __future__ import annotations

import sys

import numpy as np

import bikestab
from bikestab import plots


def main(out: str = "compare_bicycles.png") -> None:
    bench = bikestab.Bicycle.benchmark()
    bikes = [bench, bikestab.Bicycle.named("browser_jason"), bench.replace(c=0.07)]
    labels = ["benchmark", "browser_jason", "benchmark, c = 0.07 m"]
    fig = plots.compare(bikes, np.linspace(0.0, 10.0, 201), labels=labels)
    fig.savefig(out, dpi=120)


if __name__ == "__main__":
    main(*sys.argv[1:])
