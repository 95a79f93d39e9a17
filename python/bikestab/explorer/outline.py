"""A side view of a bicycle for the page: :func:`bikestab.geometry.geometry_data` (the
geometry every figure draws) as the plain shapes the page's script draws.

:func:`outline` gives circles, polylines, mass points, the inertia ellipses and the added
masses and hub motors in metres, x forward from the rear contact and y *up* (the
benchmark's z points down); the page scales and draws them and knows nothing of the
bicycle.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

from bikestab.bicycle import Bicycle
from bikestab.geometry import BODIES, BODY_COLOURS, MARK_COLOURS, geometry_data


def outline(
    bike: Bicycle, masses: Sequence[Mapping[str, Any]] = (), motors: Sequence[Mapping[str, Any]] = ()
) -> dict[str, Any]:
    """The wheels, steer axis, frame, centres of mass, inertia ellipses and added masses of
    a bicycle, seen from the right: :func:`bikestab.geometry.geometry_data`, reshaped.

    The front wheel centre lies at the benchmark's trail geometry: the steer axis meets the
    ground ``c`` ahead of the front contact, tilted back by ``lam`` from the vertical; the
    fork offset is the distance of the wheel centre from that axis (Meijaard et al. 2007,
    doi:10.1098/rspa.2007.1857, Fig. 1). The ellipses are ``geometry_data``'s equimomental
    ones (those of ``plots.geometry``), with its body colours.

    Parameters
    ----------
    bike : Bicycle
        The bicycle (with the added masses and motors already in its parameters).
    masses, motors : sequence of mapping, optional
        Added masses and hub motors to mark, as :func:`bikestab.geometry.geometry_data`
        takes them (``{"name", "m", "x", "z"}``, ``{"wheel", "m"}``).

    Returns
    -------
    dict of str to Any
        ``circles``: ``[{"name", "x", "y", "r"}]`` (the wheels); ``lines``: ``[{"name",
        "points": [[x, y], ...]}]`` (ground, steer axis, frame, fork); ``masses``:
        ``[{"name", "x", "y", "m"}]`` (centres of mass [m], masses [kg]); ``ellipses``:
        ``[{"name", "x", "y", "width", "height", "angle", "m", "colour"}]`` (full axes [m],
        the first axis at ``angle`` [deg] from +x towards +y); ``marks``: ``[{"name",
        "kind": "mass" | "motor", "x", "y", "m", "colour"}]``; lengths in m, y up.

    Examples
    --------
    >>> o = outline(Bicycle.benchmark())
    >>> [(c["name"], c["x"], c["y"]) for c in o["circles"]]
    [('rear wheel', 0.0, 0.3), ('front wheel', 1.02, 0.35)]
    >>> [round(p, 4) for p in o["lines"][1]["points"][0]]  # the steer axis meets the ground
    [1.1, 0.0]
    >>> [(m["name"], m["y"]) for m in o["masses"]][1]
    ('rear frame', 0.9)
    >>> [e["name"] for e in o["ellipses"]], o["marks"]
    (['rear wheel', 'rear frame', 'front frame', 'front wheel'], [])
    """
    g = geometry_data(bike, masses, motors)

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
            for b, name in BODIES.items()
        ],
        "ellipses": [
            {
                "name": BODIES[b],
                "x": float(e["centre"][0]),
                "y": float(e["centre"][1]),
                "width": float(e["width"]),
                "height": float(e["height"]),
                "angle": float(e["angle"]),
                "m": float(e["mass"]),
                "colour": BODY_COLOURS[b],
            }
            for b, e in g["ellipses"].items()
        ],
        "marks": [
            {
                "name": a["name"],
                "kind": kind,
                "x": float(a["centre"][0]),
                "y": float(a["centre"][1]),
                "m": a["m"],
                "colour": MARK_COLOURS[kind],
            }
            for kind, group in (("mass", g["masses"]), ("motor", g["motors"]))
            for a in group
        ],
    }
