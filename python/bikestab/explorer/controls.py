"""The explorer's controls: every parameter the page edits, its group, label, unit and the
range of its slider.

The page builds its sliders and number fields from :func:`control_table` (served by
``/api/defaults``), so the 26 bicycle parameters, the tyre, the compliance, the steering
damper and the rider-lean hinge are described once, here (the choices of the model
options, lag, aerodynamics and rider lean, are :mod:`bikestab.explorer.options`'); a
slider's range follows the chosen vehicle (:func:`slider_range`), the number field beside
it takes any value, and the value is checked by the core.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import Any


@dataclass(frozen=True)
class Control:
    """One edited parameter.

    Attributes
    ----------
    key : str
        Its name in the form's state (a benchmark, tyre or compliance parameter name).
    group : str
        Id of the collapsible group it is shown in (:data:`GROUPS`).
    label : str
        What it is, for the page.
    unit : str
        Its SI unit (``""`` if none).
    sign : {"pos", "nonneg", "any"}
        Where its slider may go: > 0, >= 0, or either side of zero.
    scale : float
        Its typical size, the slider's half-width when the value is 0 or small.

    Examples
    --------
    >>> CONTROLS["lam"].unit, CONTROLS["lam"].group
    ('rad', 'geometry')
    """

    key: str
    group: str
    label: str
    unit: str
    sign: str
    scale: float


#: The groups of controls in page order: id -> title.
GROUPS: dict[str, str] = {
    "geometry": "Geometry",
    "rear_wheel": "Rear wheel",
    "rear_frame": "Rear frame and rider",
    "front_frame": "Front frame (fork, handlebar)",
    "front_wheel": "Front wheel",
    "tyre": "Tyres (both wheels)",
    "compliance": "Twist compliance",
    "steering": "Steering damper",
    "lean": "Rider lean hinge",
    "battery": "Battery on the rear frame",
    "hubs": "Hub motors",
}

_KGM2 = "kg m²"
_ROWS: tuple[tuple[str, str, str, str, str, float], ...] = (
    ("w", "geometry", "wheelbase w", "m", "pos", 1.0),
    ("c", "geometry", "trail c", "m", "any", 0.1),
    ("lam", "geometry", "steer axis tilt λ", "rad", "any", 0.3),
    ("g", "geometry", "gravity g", "m/s²", "pos", 9.81),
    ("rR", "rear_wheel", "radius rR", "m", "pos", 0.3),
    ("mR", "rear_wheel", "mass mR", "kg", "pos", 2.0),
    ("IRxx", "rear_wheel", "IRxx", _KGM2, "pos", 0.06),
    ("IRyy", "rear_wheel", "IRyy (spin)", _KGM2, "pos", 0.12),
    ("xB", "rear_frame", "centre of mass xB", "m", "any", 0.3),
    ("zB", "rear_frame", "centre of mass zB (down)", "m", "any", 0.9),
    ("mB", "rear_frame", "mass mB", "kg", "pos", 85.0),
    ("IBxx", "rear_frame", "IBxx", _KGM2, "pos", 9.2),
    ("IByy", "rear_frame", "IByy", _KGM2, "pos", 11.0),
    ("IBzz", "rear_frame", "IBzz", _KGM2, "pos", 2.8),
    ("IBxz", "rear_frame", "IBxz", _KGM2, "any", 2.4),
    ("xH", "front_frame", "centre of mass xH", "m", "any", 0.9),
    ("zH", "front_frame", "centre of mass zH (down)", "m", "any", 0.7),
    ("mH", "front_frame", "mass mH", "kg", "pos", 4.0),
    ("IHxx", "front_frame", "IHxx", _KGM2, "pos", 0.06),
    ("IHyy", "front_frame", "IHyy", _KGM2, "pos", 0.06),
    ("IHzz", "front_frame", "IHzz", _KGM2, "pos", 0.007),
    ("IHxz", "front_frame", "IHxz", _KGM2, "any", 0.0076),
    ("rF", "front_wheel", "radius rF", "m", "pos", 0.35),
    ("mF", "front_wheel", "mass mF", "kg", "pos", 3.0),
    ("IFxx", "front_wheel", "IFxx", _KGM2, "pos", 0.14),
    ("IFyy", "front_wheel", "IFyy (spin)", _KGM2, "pos", 0.28),
    ("C_alpha", "tyre", "cornering stiffness C_alpha", "1/rad", "pos", 12.8),
    ("C_gamma", "tyre", "camber stiffness C_gamma", "1/rad", "nonneg", 1.15),
    ("C_Malpha", "tyre", "self-aligning C_Malpha", "m/rad", "nonneg", 0.31),
    ("C_Mgamma", "tyre", "twisting C_Mgamma", "m/rad", "nonneg", 0.05),
    ("C_Mx", "tyre", "overturning C_Mx", "m/rad", "nonneg", 0.015),
    ("sigma_alpha", "tyre", "relaxation length sigma_alpha", "m", "pos", 0.075),
    ("sigma_gamma", "tyre", "camber relaxation sigma_gamma (blank: 0.1 sigma_alpha)", "m", "pos", 0.0075),
    ("k_beta", "compliance", "twist stiffness k_beta", "N m/rad", "pos", 2800.0),
    ("c_beta", "compliance", "twist damping c_beta", "N m s/rad", "nonneg", 25.0),
    ("h_beta", "compliance", "twist axis height h_beta", "m", "any", 0.32),
    ("c_delta", "steering", "steer damping c_delta", "N m s/rad", "nonneg", 5.0),
    ("lean_hinge_height", "lean", "hinge height above the ground", "m", "pos", 0.7),
    ("lean_stiffness", "lean", "lean stiffness", "N m/rad", "nonneg", 2000.0),
    ("lean_damping", "lean", "lean damping", "N m s/rad", "nonneg", 100.0),
    ("battery_m", "battery", "mass", "kg", "nonneg", 10.0),
    ("battery_x", "battery", "x (forward)", "m", "any", 0.6),
    ("battery_z", "battery", "z (down)", "m", "any", 0.5),
    ("hub_rear_m", "hubs", "rear: mass", "kg", "nonneg", 5.0),
    ("hub_rear_Ixx", "hubs", "rear: Ixx", _KGM2, "nonneg", 0.02),
    ("hub_rear_Iyy", "hubs", "rear: Iyy", _KGM2, "nonneg", 0.04),
    ("hub_front_m", "hubs", "front: mass", "kg", "nonneg", 5.0),
    ("hub_front_Ixx", "hubs", "front: Ixx", _KGM2, "nonneg", 0.02),
    ("hub_front_Iyy", "hubs", "front: Iyy", _KGM2, "nonneg", 0.04),
)
#: Every control by key, in page order.
CONTROLS: dict[str, Control] = {r[0]: Control(*r) for r in _ROWS}


def _nice(x: float) -> float:
    """``x`` rounded to one significant digit (a slider step)."""
    if x <= 0 or not math.isfinite(x):
        return 1e-6
    return float(f"{x:.1g}")


def slider_range(key: str, value: float | None) -> list[float]:
    """The slider of a control around a value: ``[low, high, step]``.

    A positive quantity spans ``value / 4`` to ``2.5 value``; one that may be zero or of
    either sign spans ``value -+ max(|value|, scale)`` (not below 0 for ``nonneg``). The
    step is a round number near 1/500 of the span.

    Parameters
    ----------
    key : str
        A key of :data:`CONTROLS`.
    value : float or None
        The control's value (None or not finite: the control's typical size).

    Returns
    -------
    list of float
        ``[low, high, step]`` in the control's unit.

    Examples
    --------
    >>> slider_range("mB", 85.0)
    [21.25, 212.5, 0.4]
    >>> slider_range("c", 0.08)
    [-0.02, 0.18, 0.0004]
    >>> slider_range("c_delta", 0.0)
    [0.0, 5.0, 0.01]
    """
    ctl = CONTROLS[key]
    v = value if value is not None and math.isfinite(value) else ctl.scale
    if ctl.sign == "pos" and v > 0:
        lo, hi = v / 4, 2.5 * v
    else:
        half = max(abs(v), ctl.scale)
        lo, hi = v - half, v + half
        if ctl.sign != "any":
            lo = max(lo, 0.0)
    step = _nice((hi - lo) / 500)
    return [float(f"{lo:.6g}"), float(f"{hi:.6g}"), step]


def control_table() -> dict[str, Any]:
    """The controls as plain data for the page.

    Returns
    -------
    dict of str to Any
        ``groups`` (``[[id, title], ...]`` in page order) and ``controls`` (a list of
        :class:`Control` as dicts, in page order).

    Examples
    --------
    >>> t = control_table()
    >>> t["groups"][0], len(t["controls"]), t["controls"][0]["unit"]
    (['geometry', 'Geometry'], 49, 'm')
    """
    return {"groups": [[k, v] for k, v in GROUPS.items()], "controls": [asdict(c) for c in CONTROLS.values()]}
