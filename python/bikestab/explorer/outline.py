"""A side view of a bicycle from its benchmark parameters, as drawing data for the page.

:func:`outline` gives plain shapes (circles, polylines, mass points) in metres, x forward
from the rear contact and y *up* (the benchmark's z points down); the page scales and
draws them and knows nothing of the bicycle. Any function returning the same layout can
replace it.
"""

from __future__ import annotations

import math
from typing import Any

from bikestab.bicycle import Bicycle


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
    w, c, lam, r_r, r_f = (bike[k] for k in ("w", "c", "lam", "rR", "rF"))
    s, co = math.sin(lam), math.cos(lam)
    ground = (w + c, 0.0)  # where the steer axis meets the ground

    def axis(t: float) -> list[float]:  # the point of the steer axis at distance t from the ground
        return [ground[0] - t * s, ground[1] + t * co]

    # The axis point nearest to the front hub: the fork's crown side of the offset.
    t_hub = (w - ground[0]) * -s + (r_f - ground[1]) * co
    top = max(2.2 * r_f, -bike["zH"] + 0.25, t_hub + 0.3) / max(co, 0.2)
    head = axis(max(t_hub + 0.35 * r_f, 1.45 * r_f / max(co, 0.2)))
    return {
        "circles": [
            {"name": "rear wheel", "x": 0.0, "y": r_r, "r": r_r},
            {"name": "front wheel", "x": w, "y": r_f, "r": r_f},
        ],
        "lines": [
            {"name": "ground", "points": [[-r_r - 0.1, 0.0], [w + r_f + 0.1, 0.0]]},
            {"name": "steer axis", "points": [axis(0.0), axis(top)]},
            {"name": "fork", "points": [[w, r_f], axis(t_hub), head]},
            {"name": "rear frame", "points": [[0.0, r_r], head, [bike["xB"], -bike["zB"]], [0.0, r_r]]},
        ],
        "masses": [
            {"name": "rear wheel", "x": 0.0, "y": r_r, "m": bike["mR"]},
            {"name": "rear frame", "x": bike["xB"], "y": -bike["zB"], "m": bike["mB"]},
            {"name": "front frame", "x": bike["xH"], "y": -bike["zH"], "m": bike["mH"]},
            {"name": "front wheel", "x": w, "y": r_f, "m": bike["mF"]},
        ],
    }
