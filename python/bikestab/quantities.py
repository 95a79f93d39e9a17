"""Units and meanings of every parameter, index and mode label, defined once for the
figures, the report and the codebook of the studies.

The area indexes integrate a real part [1/s] over speed [m/s], so their unit is
``1/s x m/s`` (= m/s^2, written as the product so that its origin stays visible).

>>> unit("k_beta"), unit("weave_area")
('N m/rad', '1/s x m/s')
>>> MODE_MEANINGS["other"][:40]
'a tracked curve that matches none of the'
"""

from __future__ import annotations

__all__ = ["AREA_UNIT", "INDEX_MEANINGS", "INDEX_UNITS", "MODE_MEANINGS", "PARAMETER_MEANINGS", "PARAMETER_UNITS",
           "axis_label", "unit"]  # fmt: skip

#: The unit of the stability areas: a real part [1/s] integrated over speed [m/s].
AREA_UNIT = "1/s x m/s"

#: Parameter name -> unit (the benchmark parameters of Meijaard et al. 2007, the tyre
#: coefficients normalised by the vertical load and the twist compliance of Doria & Roa 2017).
PARAMETER_UNITS: dict[str, str] = {
    "w": "m", "c": "m", "lam": "rad", "g": "m/s^2", "rR": "m", "mR": "kg", "IRxx": "kg m^2", "IRyy": "kg m^2",
    "xB": "m", "zB": "m", "mB": "kg", "IBxx": "kg m^2", "IByy": "kg m^2", "IBzz": "kg m^2", "IBxz": "kg m^2",
    "xH": "m", "zH": "m", "mH": "kg", "IHxx": "kg m^2", "IHyy": "kg m^2", "IHzz": "kg m^2", "IHxz": "kg m^2",
    "rF": "m", "mF": "kg", "IFxx": "kg m^2", "IFyy": "kg m^2",
    "C_alpha": "1/rad", "C_gamma": "1/rad", "C_Malpha": "m/rad", "C_Mgamma": "m/rad", "C_Mx": "m/rad",
    "sigma_alpha": "m", "sigma_gamma": "m", "k_beta": "N m/rad", "c_beta": "N m s/rad", "h_beta": "m",
    "c_delta": "N m s/rad",
}  # fmt: skip

#: Parameter name -> what it is (tyre and compliance names as in Doria & Roa 2017, Table 4).
PARAMETER_MEANINGS: dict[str, str] = {
    "C_alpha": "cornering stiffness (lateral force / vertical load per slip angle)",
    "C_gamma": "camber stiffness (lateral force / vertical load per camber angle)",
    "C_Malpha": "self-aligning torque stiffness (per vertical load)",
    "C_Mgamma": "twisting torque stiffness (per vertical load)",
    "C_Mx": "overturning couple stiffness (crown radius)",
    "sigma_alpha": "relaxation length of side slip",
    "sigma_gamma": "relaxation length of camber",
    "k_beta": "front assembly twist stiffness",
    "c_beta": "front assembly twist damping",
    "h_beta": "height of the twist axis above the front wheel centre",
    "c_delta": "steering damper",
    "w": "wheelbase", "c": "trail", "lam": "steer axis tilt", "g": "gravity",
    "rR": "rear wheel radius", "rF": "front wheel radius", "mB": "rear frame + rider mass",
    "mH": "front frame mass", "mR": "rear wheel mass", "mF": "front wheel mass",
}  # fmt: skip

#: Index -> unit.
INDEX_UNITS: dict[str, str] = {
    "weave_area": AREA_UNIT, "capsize_area": AREA_UNIT, "wobble_area": AREA_UNIT,
    "self_stability_area": AREA_UNIT, "self_stability_range": "m/s", "weave_speed": "m/s",
    "wobble_unstable": "0/1",
}  # fmt: skip

#: Index -> meaning (``g_m(v)`` is the largest real part of mode ``m``'s eigenvalues).
INDEX_MEANINGS: dict[str, str] = {
    "weave_area": "stability area of the weave, integral of max(0, -g_weave(v)) dv over the speed range",
    "capsize_area": "stability area of the capsize, integral of max(0, -g_capsize(v)) dv",
    "wobble_area": "stability area of the wobble, integral of max(0, -g_wobble(v)) dv",
    "self_stability_area": "integral of max(0, min over weave, capsize, wobble of -g_m(v)) dv: "
    "how stable the least stable of them is where all are stable",
    "self_stability_range": "total length of the self-stable speed intervals",
    "weave_speed": "lowest speed where the weave becomes stable (empty: it never does in the range)",
    "wobble_unstable": "1 if the wobble's real part exceeds 1e-9 1/s somewhere in the range, else 0 "
    "(a binary response: summarised as a proportion)",
}

#: Mode label -> meaning (the labels of ``bikecore::modes::Label``; a number ``_2``, ``_3``
#: tells curves of one label apart).
MODE_MEANINGS: dict[str, str] = {
    "weave": "low-frequency roll-steer oscillation, born from two real roots at low speed",
    "capsize": "real, roll-dominated mode (a slow fall to the side when unstable)",
    "castering": "real, strongly negative, steer-dominated mode",
    "wobble": "steer (and twist) oscillation above the weave frequency (shimmy)",
    "tyre": "tyre relaxation mode: the transient slip and camber states dominate",
    "rider": "the rider's lean on its hinge (bikestab.RiderLean): the lean phi_rider dominates",
    "other": "a tracked curve that matches none of the six patterns above (e.g. a mixed twist-tyre "
    "mode of the compliant front); its critical speeds are listed but enter no index",
}


def unit(name: str) -> str:
    """The unit of a parameter or index.

    Parameters
    ----------
    name : str
        A parameter (``"k_beta"``) or index (``"weave_area"``) name.

    Returns
    -------
    str
        Its unit, ``"-"`` if unknown.

    Examples
    --------
    >>> unit("C_alpha"), unit("weave_speed"), unit("nonsense")
    ('1/rad', 'm/s', '-')
    """
    return PARAMETER_UNITS.get(name) or INDEX_UNITS.get(name) or "-"


def axis_label(name: str) -> str:
    """``"name [unit]"`` for an axis.

    Parameters
    ----------
    name : str
        A parameter or index name.

    Returns
    -------
    str
        The label.

    Examples
    --------
    >>> axis_label("wobble_area")
    'wobble_area [1/s x m/s]'
    """
    return f"{name} [{unit(name)}]"
