"""The explorer's model options: tyre lag, aerodynamics and the rider's lean (issue 17).

Each option is a part of the :class:`bikestab.Vehicle` (``Tyre.lag``, ``Vehicle.aero``,
``Vehicle.rider_lean``), set with ``Vehicle.with_tyre``, ``with_aero`` and
``with_rider_lean``; the model is then built by :meth:`Vehicle.model` as in every other
face. Where the values come from:

- tyre lag, per tyre: ``"relaxation"`` (the relaxation lengths apply) or ``"none"``
  (``Tyre.no_lag()``: no relaxation lengths; the model accepts speeds >= 0.1 m/s only);
- aerodynamics: off, the vehicle's own ``[aero]`` table, or for the bundled
  ``electra_glide`` the Calspan data (:func:`bikestab.calspan.electra_glide_aero`,
  assumptions A13-A15); the model then holds below ``Extended.speed_limit``;
- rider lean: locked (a rigid rider) or hinged: the vehicle's own ``[rider_lean]`` body, or
  for ``electra_glide`` the sheet's rider (:func:`bikestab.calspan.electra_glide_rider_lean`,
  A16), whose hinge height, stiffness and damping the sheet does not give: the page starts
  them at :data:`ASSUMED_LEAN` and labels them as assumed.

:func:`clamp_speeds` keeps the speed range inside what the model accepts and says so.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from typing import Any

from bikestab import calspan
from bikestab.extended import Extended
from bikestab.tyres import LAGS, NO_LAG_MIN_SPEED
from bikestab.vehicle import Vehicle
from bikestab.whipple import Whipple

#: The rider-lean hinge's controls: control id -> :class:`bikestab.RiderLean` field.
LEAN_FIELDS: dict[str, str] = {
    "lean_hinge_height": "hinge_height",
    "lean_stiffness": "stiffness",
    "lean_damping": "damping",
}
#: Starting values of the hinge for the Calspan rider (A16: NOT in the data, the page labels
#: them assumed): hinge height [m], stiffness [N m/rad], damping [N m s/rad].
ASSUMED_LEAN: dict[str, float] = {"lean_hinge_height": 0.7, "lean_stiffness": 2000.0, "lean_damping": 100.0}
#: The aerodynamics choices: value -> label.
AERO_CHOICES: dict[str, str] = {
    "off": "off",
    "vehicle": "the vehicle's own ([aero] table)",
    "calspan": "Calspan data (Roland 1973; A13-A15)",
}
#: The rider-lean choices.
LEAN_CHOICES: tuple[str, ...] = ("locked", "hinged")
#: What ``Vehicle.sources`` says of the Calspan parts set in the explorer.
CALSPAN_AERO = "Calspan data (bikestab.calspan A13-A15)"
CALSPAN_LEAN = "the Calspan sheet's rider (A16); hinge height, stiffness and damping assumed in the explorer"


def is_electra_glide(veh: Vehicle) -> bool:
    """Whether ``veh`` is the bundled ``electra_glide`` (its Calspan data applies).

    Parameters
    ----------
    veh : Vehicle
        A vehicle as :func:`bikestab.explorer.compute.base_vehicle` loads it.

    Returns
    -------
    bool
        True for the bundled vehicle, False for any other (an uploaded file too).

    Examples
    --------
    >>> is_electra_glide(Vehicle.named("electra_glide")), is_electra_glide(Vehicle.named("benchmark"))
    (True, False)
    """
    return veh.bike.name == "electra_glide" and veh.sources["bike"] == "from electra_glide"


def option_controls(veh: Vehicle) -> dict[str, Any]:
    """The model options' controls of a vehicle: their values, choices and notes.

    Parameters
    ----------
    veh : Vehicle
        The chosen vehicle (its own parts are the starting values).

    Returns
    -------
    dict of str to Any
        ``lag`` (``{"front": ..., "rear": ...}``, the tyres' own), ``aero`` (``value``: the
        vehicle's own, ``"vehicle"`` or ``"off"``; ``choices``: ``[[value, label], ...]``;
        ``note``: where the values come from, or why there are none), ``rider_lean``
        (``value`` ``"locked"`` or ``"hinged"``, ``available``, ``assumed``: the hinge's
        values are the page's assumption, not data; ``note``) and ``lean``
        (the hinge's controls, :data:`LEAN_FIELDS`: the vehicle's own values, else
        :data:`ASSUMED_LEAN`).

    Examples
    --------
    >>> o = option_controls(Vehicle.named("electra_glide"))
    >>> o["lag"], o["aero"]["value"], [c[0] for c in o["aero"]["choices"]], o["rider_lean"]["value"]
    ({'front': 'relaxation', 'rear': 'relaxation'}, 'off', ['off', 'calspan'], 'locked')
    >>> option_controls(Vehicle.named("benchmark"))["aero"]["note"]
    'no aerodynamic data: this vehicle has no [aero] table (upload a vehicle file with one)'
    """
    eg = is_electra_glide(veh)
    choices = ["off"] + (["vehicle"] if veh.aero is not None else []) + (["calspan"] if eg else [])
    if veh.aero is not None:
        aero_note = f"values: the vehicle's [aero] table ({veh.sources['aero']})"
    elif eg:
        aero_note = ("Calspan data (Roland 1973): drag areas and the centres of pressure, with the assumed air "
                     "density, split and heights of A13-A15 (bikestab.calspan)")  # fmt: skip
    else:
        aero_note = "no aerodynamic data: this vehicle has no [aero] table (upload a vehicle file with one)"
    own = veh.rider_lean
    if own is not None:
        lean = {k: float(getattr(own, f)) for k, f in LEAN_FIELDS.items()}
        said = veh.sources["rider_lean"]
        lean_note = f"body, hinge height, stiffness and damping: the vehicle's [rider_lean] table ({said})"
    else:
        lean = dict(ASSUMED_LEAN)
        lean_note = ("body: the Calspan sheet's rider (A16); hinge height, stiffness and damping are NOT in the "
                     "data: the starting values 0.7 m, 2000 N m/rad, 100 N m s/rad are assumed, your choice"
                     if eg else "no rider-lean body: this vehicle has no [rider_lean] table "
                     "(upload a vehicle file with one)")  # fmt: skip
    return {
        "lag": {"front": veh.front_tyre.lag, "rear": veh.rear_tyre.lag},
        "aero": {
            "value": "vehicle" if veh.aero is not None else "off",
            "choices": [[c, AERO_CHOICES[c]] for c in choices],
            "note": aero_note,
        },  # fmt: skip
        "rider_lean": {
            "value": "hinged" if own is not None else "locked",
            "available": own is not None or eg,
            "assumed": own is None and eg,
            "note": lean_note,
        },  # fmt: skip
        "lean": lean,
    }


def parse_lags(raw: Any, veh: Vehicle, errors: dict[str, str]) -> tuple[str, str]:
    """The tyres' lags of a form: ``"relaxation"`` or ``"none"`` for both (a string) or per
    tyre (``{"front": ..., "rear": ...}``); absent: the vehicle's own.

    Parameters
    ----------
    raw : Any
        The form's ``lag`` value.
    veh : Vehicle
        The vehicle (its own lags fill what is absent).
    errors : dict of str to str
        Gets ``{"lag": message}`` for a bad value.

    Returns
    -------
    (str, str)
        Front and rear lag (the vehicle's own where bad).

    Examples
    --------
    >>> parse_lags({"front": "none"}, Vehicle.named("benchmark"), {})
    ('none', 'relaxation')
    """
    own = {"front": veh.front_tyre.lag, "rear": veh.rear_tyre.lag}
    if raw is None:
        return own["front"], own["rear"]
    given = {"front": raw, "rear": raw} if isinstance(raw, str) else raw
    if not isinstance(given, Mapping) or any(k not in own for k in given):
        errors["lag"] = f"lag = {str(raw)[:80]}: expected 'relaxation', 'none' or {{'front': ..., 'rear': ...}}"
        return own["front"], own["rear"]
    out = {**own, **given}
    for wheel, lag in out.items():
        if lag not in LAGS:
            errors["lag"] = f"lag ({wheel} tyre) = {str(lag)[:40]!r}: allowed 'relaxation' or 'none'"
            return own["front"], own["rear"]
    return out["front"], out["rear"]


def control_of(field: str | None) -> str | None:
    """The control id of a :class:`bikestab.InvalidParameterError` field of the options.

    Parameters
    ----------
    field : str or None
        E.g. ``"rider_lean.stiffness"``.

    Returns
    -------
    str or None
        ``"lean_stiffness"``; ``"rider_lean"`` for another field of the body, ``"aero"``
        for one of the aerodynamics; None when it is not an option's.

    Examples
    --------
    >>> control_of("rider_lean.stiffness"), control_of("rider_lean.mass"), control_of("mB")
    ('lean_stiffness', 'rider_lean', None)
    """
    if not isinstance(field, str):
        return None
    if field.startswith("rider_lean."):
        name = field.split(".", 1)[1]
        return next((k for k, f in LEAN_FIELDS.items() if f == name), "rider_lean")
    return "aero" if field.startswith("aero.") else None


def apply_options(veh: Vehicle, state: Mapping[str, Any], lean_group: Mapping[str, Any],
                  num: Callable[..., float | None], errors: dict[str, str], used: bool) -> Vehicle:  # fmt: skip
    """The vehicle with the form's aerodynamics and rider lean.

    Parameters
    ----------
    veh : Vehicle
        The chosen vehicle (before the bicycle changes of the page: its own parts and
        whether it is ``electra_glide``).
    state : Mapping[str, Any]
        The form: ``aero`` (a key of :data:`AERO_CHOICES`; absent: the vehicle's own) and
        ``rider_lean`` (``"locked"`` or ``"hinged"``; absent: the vehicle's own).
    lean_group : Mapping[str, Any]
        The hinge's controls (:data:`LEAN_FIELDS`; absent: :func:`option_controls`' values).
    num : callable
        ``num(table, key)``: a control's number, or None with the message put in ``errors``.
    errors : dict of str to str
        Gets control id -> message for bad values, where the model uses them.
    used : bool
        Whether the model uses the options (not the Whipple model): bad values are errors
        only then, and leave the vehicle's own part otherwise.

    Returns
    -------
    Vehicle
        ``veh.with_aero(...)`` / ``veh.with_rider_lean(...)`` as chosen.

    Examples
    --------
    >>> eg = Vehicle.named("electra_glide")
    >>> v = apply_options(eg, {"aero": "calspan", "rider_lean": "hinged"}, {}, lambda t, k: t.get(k), {}, True)
    >>> round(v.aero.cd_area, 4), v.rider_lean.stiffness, v.rider_lean.hinge_height
    (0.601, 2000.0, 0.7)
    """
    found: dict[str, str] = {}
    eg = is_electra_glide(veh)
    aero = state.get("aero", "vehicle" if veh.aero is not None else "off")
    if aero == "off":
        veh = veh.with_aero(None)
    elif aero == "vehicle" and veh.aero is not None:
        pass  # the vehicle's own
    elif aero == "calspan" and eg:
        veh = veh.with_aero(calspan.electra_glide_aero(), source=CALSPAN_AERO)
    else:
        have = [c for c, _ in option_controls(veh)["aero"]["choices"]]
        found["aero"] = f"aero = {str(aero)[:40]!r}: this vehicle has {', '.join(map(repr, have))} only"
    lean = state.get("rider_lean", "hinged" if veh.rider_lean is not None else "locked")
    own = veh.rider_lean
    if lean == "locked":
        veh = veh.with_rider_lean(None)
    elif lean == "hinged" and (own is not None or eg):
        start = option_controls(veh)["lean"]
        before = dict(errors)
        vals = {k: num({**start, **lean_group}, k) for k in LEAN_FIELDS}
        for k in set(errors) - set(before):
            found[k] = errors.pop(k)
        if not any(k in found for k in LEAN_FIELDS):
            hinge = {LEAN_FIELDS[k]: v for k, v in vals.items()}
            try:
                if own is not None:
                    if hinge != {f: getattr(own, f) for f in hinge}:
                        veh = veh.with_rider_lean(
                            own.replace(**hinge),  # type: ignore[arg-type]
                            source=f"{veh.sources['rider_lean']}, hinge set in the explorer",
                        )
                else:
                    body = calspan.electra_glide_rider_lean(**hinge)  # type: ignore[arg-type]
                    veh = veh.with_rider_lean(body, source=CALSPAN_LEAN)
            except (ValueError, TypeError) as e:
                found[control_of(getattr(e, "field", None)) or "rider_lean"] = str(e)
    elif lean == "hinged":
        found["rider_lean"] = "rider_lean = 'hinged': this vehicle has no rider-lean body (no [rider_lean] table)"
    else:
        found["rider_lean"] = f"rider_lean = {str(lean)[:40]!r}: expected 'locked' or 'hinged'"
    if used:
        errors.update(found)
    return veh


def _below(limit: float) -> float:
    """The largest speed on a 0.01 m/s grid below ``limit`` [m/s]."""
    top = math.floor(limit * 100) / 100
    return top - 0.01 if top >= limit else top


def clamp_speeds(model: Whipple | Extended, v_min: float, v_max: float,
                 errors: dict[str, str]) -> tuple[float, float, dict[str, str]]:  # fmt: skip
    """The speed range the model accepts: ``v_min`` raised to a no-lag model's
    ``Extended.v_min``, ``v_max`` lowered below an aerodynamic model's ``speed_limit``.

    Parameters
    ----------
    model : Whipple or Extended
        The model built by :meth:`Vehicle.model`.
    v_min, v_max : float
        The range asked for [m/s].
    errors : dict of str to str
        Gets ``v_min`` / ``v_max`` -> message when nothing of the range is left.

    Returns
    -------
    (float, float, dict of str to str)
        The range plotted [m/s] and the notes (``v_min`` / ``v_max`` -> what was clamped
        and why; empty when nothing was).

    Examples
    --------
    >>> veh = Vehicle.named("benchmark")
    >>> m = veh.with_tyre(veh.front_tyre.no_lag()).model("rigid")
    >>> lo, hi, notes = clamp_speeds(m, 0.0, 10.0, {})
    >>> lo, hi, list(notes)
    (0.1, 10.0, ['v_min'])
    """
    notes: dict[str, str] = {}
    if not isinstance(model, Extended):
        return v_min, v_max, notes
    low = model.v_min
    if low is not None and v_min < low:
        if v_max <= low:
            errors["v_max"] = (f"v_max = {v_max:g}: must be > {low:g} m/s, the smallest speed of a model with a "
                               "no-lag tyre")  # fmt: skip
            return v_min, v_max, notes
        notes["v_min"] = (f"plotted from {low:g} m/s: with a no-lag tyre (slip angle -s/v, singular at v = 0) "
                          f"the model accepts v >= {NO_LAG_MIN_SPEED:g} m/s only (Extended.v_min)")  # fmt: skip
        v_min = low
    limit = model.speed_limit
    if math.isfinite(limit) and v_max >= limit:
        top = _below(limit)
        if top <= v_min:
            errors["v_min"] = (f"v_min = {v_min:g}: must be < {limit:.4f} m/s, where the aerodynamic load transfer "
                               "leaves a normal load at zero (Extended.speed_limit)")  # fmt: skip
            return v_min, v_max, notes
        notes["v_max"] = (f"plotted up to {top:g} m/s: with aerodynamics a normal load reaches zero at "
                          f"{limit:.4f} m/s (Extended.speed_limit)")  # fmt: skip
        v_max = top
    return v_min, v_max, notes
