"""A yeadon rider on a BicycleParameters bicycle.

BicycleParameters' Rigid bicycle (its ``RigidBenchmark.txt``, measured without rider) and
rider Jason from his 95 yeadon measurements, seated on the bicycle as BicycleParameters
seats him (``bikestab.rider.Rider.seated``: hands on the handlebar, feet on the pedals,
from the bicycle's seat, crank and handlebar measurements) and combined exactly with the
rear frame (``Bicycle.add_rider``, the Rust core's parallel-axis combination). Left: the
bicycle with its rider to scale; right: the eigenvalues without and with the rider. Needs
the ``rider`` extra (``yeadon``, ``bicycleparameters``).
"""

from __future__ import annotations

import sys
import tomllib
import warnings
from pathlib import Path

import bicycleparameters
import matplotlib.pyplot as plt
import numpy as np

import bikestab
from bikestab import plots
from bikestab.errors import ParameterFileWarning
from bikestab.rider import Rider
from bikestab.style import mode_style

DATA = Path(__file__).resolve().parent.parent / "tests" / "reference" / "bp_rider"


def main(out: str = "rider_on_rigid.png") -> None:
    app = Path(bicycleparameters.__file__).parent / "app-data" / "bicycles"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ParameterFileWarning)  # its extra IG*, IS* names
        rigid = bikestab.Bicycle.from_file(app / "Rigid" / "Parameters" / "RigidBenchmark.txt")
    measured = tomllib.loads((DATA / "rigid_measured.toml").read_text())
    jason = Rider.seated(DATA / "JasonYeadonMeas.txt", DATA / "JasonRigidYeadonCFG.txt", rigid, measured)
    ridden = rigid.add_rider(jason)
    print(f"rider {jason.name}: m = {jason.m:.3f} kg at x = {jason.x:.4f} m, z = {jason.z:.4f} m")
    v = np.linspace(0.0, 10.0, 201)
    fig, (ax_g, ax_e) = plt.subplots(1, 2, figsize=(13, 5), constrained_layout=True)
    plots.geometry(ridden, masses=[{"name": "rider", "m": jason.m, "x": jason.x, "z": jason.z}], ax=ax_g)
    for bike, ls in ((rigid, ":"), (ridden, "-")):
        sweep = bikestab.Whipple(bike).sweep(v)
        for mode, ev in sweep.modes.items():
            ax_e.plot(v, ev.real, ls=ls, color=mode_style(mode).colour, label=f"{bike.name}: {mode}")
    ax_e.axhline(0.0, color="0.5", lw=0.8)
    ax_e.set_ylim(-10, 10)
    ax_e.set_xlabel("speed [m/s]")
    ax_e.set_ylabel("real part [1/s]")
    ax_e.legend(fontsize=7)
    fig.savefig(out, dpi=120)


if __name__ == "__main__":
    main(*sys.argv[1:])
