"""Geometry of the benchmark bicycle with a battery and a hub motor.

``bikestab.plots.geometry`` draws a bicycle to scale from its benchmark parameters
(``bikestab.geometry.geometry_data`` gives the same drawing as plain numbers): wheels, rear
frame and fork, the steer axis and the trail on the ground, the centre of mass of each body
and of the whole bicycle, and each body's equimomental inertia ellipse (the x-z section of
the uniform ellipsoid with the body's mass and inertia). Here a 4 kg battery is added to
the rear frame and a 3 kg hub motor to the rear wheel, and both are marked.
"""

from __future__ import annotations

import sys

import bikestab
from bikestab import plots


def main(out: str = "bicycle_geometry.png") -> None:
    battery = {"name": "battery", "m": 4.0, "x": 0.6, "z": -0.5}
    motor = {"wheel": "rear", "m": 3.0}
    bike = (
        bikestab.Bicycle.benchmark()
        .add_mass("rear_frame", m=4.0, x=0.6, z=-0.5)
        .add_hub_motor("rear", m=3.0, Ixx=0.01, Iyy=0.02)
    )
    fig = plots.geometry(bike, masses=[battery], motors=[motor])
    fig.savefig(out, dpi=120)


if __name__ == "__main__":
    main(*sys.argv[1:])
