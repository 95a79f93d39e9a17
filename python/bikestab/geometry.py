"""The bicycle's geometry as plain numbers, and its to-scale side view.

:func:`geometry_data` turns the benchmark parameters (Meijaard et al. 2007,
doi:10.1098/rspa.2007.1857, Table 1) into what a side view draws: wheel circles, the
frames as polylines, the steer axis, the trail, the centres of mass and inertia ellipses,
plus any added masses and hub motors, all in metres in the plane of symmetry with ``x``
forward and ``height = -z`` up (the rear contact point at the origin). The explorer can
draw the same dictionary; :func:`geometry` draws it with matplotlib (``plots.geometry``).

The frames follow from the benchmark parameters alone: the steer axis meets the ground a
trail ``c`` ahead of the front contact point and leans back by ``lam``; the fork offset
(the front hub's distance from the steer axis) is ``d = rF sin(lam) - c cos(lam)``
(BicycleParameters' ``geometry.trail``: ``c = (rF sin(lam) - d) / cos(lam)``); the rear
frame joins the rear hub to its foot on the steer axis, and the fork runs along the axis
to the front hub's foot and out to the hub.

Inertia ellipses (``ellipse="equimomental"``, default): the section in the x-z plane of the
uniform solid ellipsoid with the body's mass and principal moments, semi-axis along the
principal direction of moment ``I_i`` equal to ``sqrt(5 (I_j + I_k - I_i) / (2 m))``
(``j, k`` the other two, one of them ``Iyy``); to scale. ``ellipse="bicycleparameters"``:
as BicycleParameters' ``plot_bicycle_geometry`` draws them, full axes ``Imax / 2`` along the
direction of the smaller in-plane moment and ``sqrt(Imin Imax) / 2`` across (numbers in
kg m^2 drawn as metres: the shape is the ellipse of inertia, the size is not a length).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from bikestab._mpl import pyplot

#: The bodies of the benchmark model and their labels.
BODIES = {"R": "rear wheel", "B": "rear frame", "H": "front frame", "F": "front wheel"}
ELLIPSE_KINDS = ("equimomental", "bicycleparameters")


def _tensor(bike: Any, body: str) -> tuple[float, float, float, float, float]:
    """Mass and ``(Ixx, Iyy, Izz, Ixz)`` of one body."""
    if body in "RF":
        return bike[f"m{body}"], bike[f"I{body}xx"], bike[f"I{body}yy"], bike[f"I{body}xx"], 0.0
    return (bike[f"m{body}"], *(bike[f"I{body}{k}"] for k in ("xx", "yy", "zz", "xz")))


def _ellipse(m: float, ixx: float, iyy: float, izz: float, ixz: float, kind: str) -> dict[str, float]:
    """Full axis lengths [m] and the angle [deg] (from +x towards +height) of the first axis."""
    moments, vecs = np.linalg.eigh(np.array([[ixx, ixz], [ixz, izz]]))
    i_min, i_max = (float(v) for v in moments)
    v = vecs[:, 0]  # direction of the smaller in-plane moment, (x, z)
    angle = math.degrees(math.atan2(-v[1], v[0]))  # height = -z
    angle = (angle + 90.0) % 180.0 - 90.0
    if kind == "equimomental":
        # Along the direction of I_min: the moments about the other two axes are I_max and Iyy.
        width = 2.0 * math.sqrt(max(0.0, 2.5 * (i_max + iyy - i_min) / m))
        height = 2.0 * math.sqrt(max(0.0, 2.5 * (i_min + iyy - i_max) / m))
    else:
        width, height = i_max / 2.0, math.sqrt(i_min * i_max) / 2.0
    return {"width": width, "height": height, "angle": angle}


def geometry_data(
    bike: Any,
    masses: Sequence[Mapping[str, Any]] = (),
    motors: Sequence[Mapping[str, Any]] = (),
    ellipse: str = "equimomental",
) -> dict[str, Any]:
    """The side view of a bicycle as plain numbers [m] (``x`` forward, ``height = -z`` up).

    Parameters
    ----------
    bike : Bicycle
        The bicycle.
    masses : sequence of mapping, optional
        Added masses to mark: ``{"name": str, "m": kg, "x": m, "z": m}`` each (as given to
        :meth:`Bicycle.add_mass`; already included in ``bike``'s parameters).
    motors : sequence of mapping, optional
        Hub motors to mark: ``{"wheel": "rear" | "front", "m": kg}`` each.
    ellipse : {"equimomental", "bicycleparameters"}, optional
        How inertia ellipses are sized (see the module doc).

    Returns
    -------
    dict
        ``wheels``: ``{"rear"|"front": {"centre": (x, h), "radius": r}}``;
        ``frames``: ``{"rear frame"|"fork": [(x, h), ...]}`` polylines;
        ``steer_axis``: ``((x0, h0), (x1, h1))``, from the ground up;
        ``trail``: ``{"from": (w, 0), "to": (w + c, 0), "c": c, "fork_offset": d}``;
        ``centres``: ``{"R"|"B"|"H"|"F"|"total": (x, h)}``;
        ``ellipses``: ``{body: {"centre": (x, h), "width", "height" [m], "angle" [deg], "mass" [kg]}}``;
        ``masses``, ``motors``: ``[{"name", "m", "centre": (x, h)}]``;
        ``ground``: ``((x0, 0), (x1, 0))``; ``name``: the bicycle's name.

    Examples
    --------
    >>> from bikestab import Bicycle
    >>> g = geometry_data(Bicycle.benchmark())
    >>> g["trail"]["c"], round(g["trail"]["fork_offset"], 6), g["wheels"]["front"]
    (0.08, 0.032071, {'centre': (1.02, 0.35), 'radius': 0.35})
    """
    if ellipse not in ELLIPSE_KINDS:
        raise ValueError(f"ellipse must be one of {ELLIPSE_KINDS}, got {ellipse!r}")
    w, c, lam, r_r, r_f = (bike[k] for k in ("w", "c", "lam", "rR", "rF"))
    up = np.array([-math.sin(lam), math.cos(lam)])  # along the steer axis, upwards (x, h)
    ground = np.array([w + c, 0.0])
    hub_r, hub_f = np.array([0.0, r_r]), np.array([w, r_f])

    def foot(p: np.ndarray) -> np.ndarray:
        return ground + float((p - ground) @ up) * up

    top_len = float((hub_r - ground) @ up) + 0.25 * (r_r + r_f)
    steer = (tuple(map(float, ground)), tuple(map(float, ground + max(top_len, 2.5 * r_f) * up)))
    foot_r, foot_f = foot(hub_r), foot(hub_f)
    m_t = sum(bike[f"m{b}"] for b in BODIES)
    x_t = (bike["xB"] * bike["mB"] + bike["xH"] * bike["mH"] + w * bike["mF"]) / m_t
    z_t = (-r_r * bike["mR"] + bike["zB"] * bike["mB"] + bike["zH"] * bike["mH"] - r_f * bike["mF"]) / m_t
    centres = {
        "R": (0.0, r_r),
        "B": (bike["xB"], -bike["zB"]),
        "H": (bike["xH"], -bike["zH"]),
        "F": (w, r_f),
        "total": (float(x_t), float(-z_t)),
    }
    ellipses = {}
    for body in BODIES:
        m, ixx, iyy, izz, ixz = _tensor(bike, body)
        ellipses[body] = {"centre": centres[body], "mass": m, **_ellipse(m, ixx, iyy, izz, ixz, ellipse)}

    def pts(*ps: np.ndarray) -> list[tuple[float, float]]:
        return [(float(p[0]), float(p[1])) for p in ps]

    hubs = {"rear": (0.0, r_r), "front": (w, r_f)}
    return {
        "name": bike.name,
        "wheels": {"rear": {"centre": (0.0, r_r), "radius": r_r}, "front": {"centre": (w, r_f), "radius": r_f}},
        "frames": {"rear frame": pts(hub_r, foot_r), "fork": pts(foot_r, foot_f, hub_f)},
        "steer_axis": steer,
        "trail": {"from": (w, 0.0), "to": (w + c, 0.0), "c": c, "fork_offset": r_f * math.sin(lam) - c * math.cos(lam)},
        "centres": centres,
        "ellipses": ellipses,
        "masses": [
            {"name": str(a.get("name", "mass")), "m": float(a["m"]), "centre": (float(a["x"]), -float(a["z"]))}
            for a in masses
        ],
        "motors": [
            {"name": f"{a['wheel']} hub motor", "m": float(a["m"]), "centre": hubs[str(a["wheel"])]} for a in motors
        ],
        "ground": ((-r_r, 0.0), (w + r_f + max(c, 0.0), 0.0)),
    }


#: Colours of the bodies (Okabe-Ito, as :mod:`bikestab.style`; the bodies are not modes).
BODY_COLOURS = {"R": "#0072B2", "B": "#D55E00", "H": "#CC79A7", "F": "#56B4E9", "total": "#000000"}
#: Colours of the added masses and hub motors' marks (Okabe-Ito).
MARK_COLOURS = {"mass": "#009E73", "motor": "#F0E442"}


def geometry(
    bike: Any,
    masses: Sequence[Mapping[str, Any]] = (),
    motors: Sequence[Mapping[str, Any]] = (),
    ellipse: str = "equimomental",
    ax: Any = None,
) -> Any:
    """The to-scale side view of a bicycle (``bikestab.plots.geometry``).

    Draws :func:`geometry_data`: wheels, rear frame and fork, the steer axis (dash-dot),
    the trail on the ground, each body's centre of mass (and the whole bicycle's) and its
    inertia ellipse, added masses (squares) and hub motors (diamonds); equal axes in m.

    Parameters
    ----------
    bike : Bicycle
        The bicycle.
    masses, motors, ellipse :
        As :func:`geometry_data`.
    ax : matplotlib.axes.Axes or None, optional
        Axes to draw into (None: a new figure).

    Returns
    -------
    matplotlib.figure.Figure

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> from bikestab import Bicycle
    >>> fig = geometry(Bicycle.benchmark())
    >>> fig.axes[0].get_xlabel(), fig.axes[0].get_aspect()
    ('x [m]', 1.0)
    >>> plt.close(fig)
    """
    from matplotlib.patches import Circle, Ellipse

    g = geometry_data(bike, masses, motors, ellipse)
    plt = pyplot()
    if ax is None:
        fig, ax = plt.subplots(figsize=(8, 5), constrained_layout=True)
    else:
        fig = ax.figure
    (gx0, _), (gx1, _) = g["ground"]
    ax.plot([gx0, gx1], [0, 0], color="0.3", lw=1)
    for wheel in g["wheels"].values():
        ax.add_patch(Circle(wheel["centre"], wheel["radius"], fill=False, color="k", lw=1.5))
    for name, line in g["frames"].items():
        xs, hs = zip(*line, strict=True)
        ax.plot(xs, hs, color="k", lw=2.5, solid_capstyle="round", label=None if name == "fork" else "frames")
    (sx0, sh0), (sx1, sh1) = g["steer_axis"]
    ax.plot(
        [sx0, sx1],
        [sh0, sh1],
        color="0.4",
        ls="-.",
        lw=1,
        label=f"steer axis (lam = {math.degrees(bike['lam']):.1f} deg)",
    )
    t = g["trail"]
    ax.plot([t["from"][0], t["to"][0]], [0, 0], color="#E69F00", lw=4, label=f"trail c = {t['c'] * 1000:.1f} mm")
    for body, e in g["ellipses"].items():
        colour = BODY_COLOURS[body]
        ax.add_patch(
            Ellipse(e["centre"], e["width"], e["height"], angle=e["angle"], fill=False, color=colour, alpha=0.6)
        )
        ax.plot(*e["centre"], "o", color=colour, ms=7, mfc="white", mew=2, label=f"{BODIES[body]} {e['mass']:.3g} kg")
    ax.plot(*g["centres"]["total"], "X", color="k", ms=9, label="whole bicycle")
    for a in g["masses"]:
        ax.plot(*a["centre"], "s", color=MARK_COLOURS["mass"], ms=8, label=f"{a['name']} {a['m']:.3g} kg")
    for a in g["motors"]:
        ax.plot(*a["centre"], "D", color=MARK_COLOURS["motor"], mec="k", ms=8, label=f"{a['name']} {a['m']:.3g} kg")
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("height [m]")
    kind = "equimomental ellipses" if ellipse == "equimomental" else "BicycleParameters' inertia ellipses"
    ax.set_title(f"{bike.name}: geometry, centres of mass, {kind}")
    ax.legend(loc="upper left", fontsize=7, bbox_to_anchor=(1.01, 1.0))
    ax.autoscale_view()
    return fig
