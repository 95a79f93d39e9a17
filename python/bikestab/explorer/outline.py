"""A side view of a bicycle for the page: :func:`bikestab.geometry.geometry_data` (the
geometry every figure draws) as the plain shapes the page's script draws.

:func:`outline` gives circles, polylines and mass points in metres, x forward from the
rear contact and y *up* (the benchmark's z points down); the page scales and draws them
and knows nothing of the bicycle.
"""

from __future__ import annotations

from typing import Any

from bikestab.bicycle import Bicycle
from bikestab.geometry import geometry_data

#: The bodies' centres of mass, in the order the page lists them.
_BODY_NAMES = {"R": "rear wheel", "B": "rear frame", "H": "front frame", "F": "front wheel"}


def outline(bike: Bicycle) -> dict[str, Any]:
    """The wheels, steer axis, frame and centres of mass of a bicycle, seen from the right.

    The front wheel centre lies at the benchmark's trail geometry: the steer axis meets the
    ground ``c`` ahead of the front contact, tilted back by ``lam`` from the vertical; the
    fork offset is the distance of the wheel centre from that axis (Meijaard et al. 2007,
    doi:10.1098/rspa.2007.1857, Fig. 1).

    Parameters
    ----------
    bike : Bicycle
        The bicycle.

    Returns
    -------
    dict of str to Any
        ``circles``: ``[{"name", "x", "y", "r"}]`` (the wheels); ``lines``: ``[{"name",
        "points": [[x, y], ...]}]`` (ground, steer axis, frame, fork); ``masses``:
        ``[{"name", "x", "y", "m"}]`` (centres of mass [m], masses [kg]); lengths in m, y
        up.

    Examples
    --------
    >>> o = outline(Bicycle.benchmark())
    >>> [(c["name"], c["x"], c["y"]) for c in o["circles"]]
    [('rear wheel', 0.0, 0.3), ('front wheel', 1.02, 0.35)]
    >>> [round(p, 4) for p in o["lines"][1]["points"][0]]  # the steer axis meets the ground
    [1.1, 0.0]
    >>> [(m["name"], m["y"]) for m in o["masses"]][1]
    ('rear frame', 0.9)
    """
    g = geometry_data(bike)

    def points(ps: Any) -> list[list[float]]:
        return [[float(x), float(y)] for x, y in ps]

    return {
        "circles": [
            {
                "name": f"{k} wheel",
                "x": g["wheels"][k]["centre"][0],
                "y": g["wheels"][k]["centre"][1],
                "r": g["wheels"][k]["radius"],
            }
            for k in ("rear", "front")
        ],
        "lines": [
            {"name": "ground", "points": points(g["ground"])},
            {"name": "steer axis", "points": points(g["steer_axis"])},
            {"name": "fork", "points": points(g["frames"]["fork"])},
            {"name": "rear frame", "points": points(g["frames"]["rear frame"])},
        ],
        "masses": [
            {"name": name, "x": g["centres"][b][0], "y": g["centres"][b][1], "m": float(bike[f"m{b}"])}
            for b, name in _BODY_NAMES.items()
        ],
    }
