"""The explorer's computation: a form's state (a JSON object) -> curves and numbers.

No web framework is imported here: :func:`compute` takes the plain dict that the browser
sends and returns a plain, JSON-ready dict, so it is tested and timed on its own
(``benches/explorer_latency.py``).

Every bad value becomes an entry of ``errors`` (control id -> bikestab's ValueError
text); nothing a user types raises out of :func:`compute`.

The chosen bicycle is a :class:`bikestab.Vehicle` (:meth:`Vehicle.load`): its own tyres,
compliance and damper are the defaults of the tyre controls, a control changed in the page
overrides them, and the model is built by :meth:`Vehicle.model`, as in every other face.
The numbers are the core's: the tracked, labelled curves of ``model.sweep(speeds)``, the
self-stable intervals and indexes of ``sweep.indexes(v_min, v_max)`` and the critical
speeds of :func:`bikestab.tables.critical_speeds`; :func:`modal_summary` only formats them.
"""

from __future__ import annotations

import base64
import math
from collections.abc import Mapping
from dataclasses import dataclass, replace
from dataclasses import field as dc_field
from typing import Any

import numpy as np

from bikestab._bpcompat import TRIANGLE_K
from bikestab.bicycle import PARAMETER_NAMES, Bicycle, bundled_names
from bikestab.errors import shorten
from bikestab.explorer.controls import CONTROLS, control_table, slider_range
from bikestab.explorer.formatting import change_text, format_interval, format_speed, index_text
from bikestab.explorer.options import LEAN_FIELDS, apply_options, clamp_speeds, control_of, option_controls, parse_lags
from bikestab.explorer.outline import outline
from bikestab.explorer.source import MAX_UPLOAD as MAX_UPLOAD  # the app's limit
from bikestab.explorer.source import base_bicycle as base_bicycle  # kept here for callers
from bikestab.explorer.source import base_vehicle
from bikestab.extended import Extended
from bikestab.kinds import MODEL_KINDS, check_kind
from bikestab.style import mode_style, style_table
from bikestab.tables import critical_speeds, eigen_table
from bikestab.tyres import COMPLIANCE_NAMES, TYRE_NAMES, Compliance, Tyre
from bikestab.vehicle import Vehicle
from bikestab.whipple import Whipple

#: Bicycle parameters that have a control of their own: all 26 (:data:`PARAMETER_NAMES`).
BIKE_FIELDS: tuple[str, ...] = PARAMETER_NAMES
#: Lumped masses added by the explorer: control id -> (group, argument).
BATTERY_FIELDS: tuple[str, ...] = ("battery_m", "battery_x", "battery_z")
#: The battery's controls in a new page: no mass, 0.6 m ahead of and 0.5 m above the rear contact.
BATTERY_DEFAULTS: dict[str, float] = {"battery_m": 0.0, "battery_x": 0.6, "battery_z": -0.5}
HUB_FIELDS: dict[str, tuple[str, ...]] = {
    "rear": ("hub_rear_m", "hub_rear_Ixx", "hub_rear_Iyy"),
    "front": ("hub_front_m", "hub_front_Ixx", "hub_front_Iyy"),
}
#: The model kinds (:data:`bikestab.kinds.MODEL_KINDS`).
MODELS: tuple[str, ...] = MODEL_KINDS
#: Largest speed the explorer accepts [m/s] and the number of plotted speeds.
V_LIMIT = 100.0
N_SPEEDS = 251
#: The keys a form's state may have, and those of its groups.
STATE_KEYS: tuple[str, ...] = (
    "bike",
    "model",
    "v_min",
    "v_max",
    "params",
    "battery",
    "hubs",
    "tyre",
    "compliance",
    "c_delta",
    "lag",
    "aero",
    "rider_lean",
    "lean",
)
GROUP_KEYS: dict[str, tuple[str, ...]] = {
    "params": BIKE_FIELDS,
    "battery": BATTERY_FIELDS,
    "hubs": tuple(k for ks in HUB_FIELDS.values() for k in ks),
    "tyre": TYRE_NAMES,
    "compliance": COMPLIANCE_NAMES,
    "lean": tuple(LEAN_FIELDS),
}


class InputError(ValueError):
    """Bad values of a form, as ``{control id: message}``; a ``ValueError``.

    Parameters
    ----------
    errors : dict of str to str
        Control id (``"v_max"``, ``"C_alpha"``, ``"bike"``, ``"form"``, ...) -> the message
        shown beside it; also the ``errors`` attribute.

    Examples
    --------
    >>> e = InputError({"v_max": "v_max = 200: must be <= 100 m/s"})
    >>> e.errors, str(e)
    ({'v_max': 'v_max = 200: must be <= 100 m/s'}, 'v_max: v_max = 200: must be <= 100 m/s')
    """

    def __init__(self, errors: dict[str, str]) -> None:
        super().__init__("; ".join(f"{k}: {v}" for k, v in errors.items()))
        self.errors = errors


# -- defaults -------------------------------------------------------------------------
def defaults() -> dict[str, Any]:
    """What the page needs to fill its controls: the bundled bicycles, and the benchmark's
    values with its own (the nominal, Doria & Roa 2017, doi:10.1080/00423114.2017.1403032,
    Table 4) tyre and compliance.

    Returns
    -------
    dict of str to Any
        ``bikes`` (bundled names), ``bike`` (``"benchmark"``), the keys of
        :func:`vehicle_controls` (``params``, ``tyre``, ``compliance``, ``c_delta``,
        ``sources``), ``battery`` and ``hubs`` (zero masses), ``model`` (``"whipple"``),
        ``v_min``, ``v_max`` [m/s], ``tyre_names``, ``compliance_names``, ``controls``
        (:func:`bikestab.explorer.controls.control_table`) and ``styles``
        (:func:`bikestab.style.style_table`, the mode colours of the plots).

    Examples
    --------
    >>> d = defaults()
    >>> d["model"], d["v_min"], d["v_max"], d["tyre"]["C_alpha"], "electra_glide" in d["bikes"]
    ('whipple', 0.0, 25.0, 12.753, True)
    """
    return {
        "bikes": bundled_names(),
        "bike": "benchmark",
        **vehicle_controls(Vehicle.named("benchmark")),
        "battery": dict(BATTERY_DEFAULTS),
        "hubs": {k: 0.0 for ks in HUB_FIELDS.values() for k in ks},
        "model": "whipple",
        "v_min": 0.0,
        "v_max": 25.0,
        "tyre_names": list(TYRE_NAMES),
        "compliance_names": list(COMPLIANCE_NAMES),
        "controls": control_table(),
        "styles": style_table(),
    }


def bike_controls(bike: Bicycle) -> dict[str, float]:
    """The values of the bicycle's own controls (:data:`BIKE_FIELDS`).

    Parameters
    ----------
    bike : Bicycle
        The bicycle.

    Returns
    -------
    dict of str to float
        The 26 benchmark parameters [SI units] (:meth:`Bicycle.to_dict`).

    Examples
    --------
    >>> from bikestab import Bicycle
    >>> c = bike_controls(Bicycle.benchmark())
    >>> len(c), c["c"], c["IBxz"]
    (26, 0.08, 2.4)
    """
    return {k: bike[k] for k in BIKE_FIELDS}


def vehicle_controls(veh: Vehicle) -> dict[str, Any]:
    """The values of a vehicle's controls.

    Parameters
    ----------
    veh : Vehicle
        The vehicle (bicycle, tyres, compliance, damper).

    Returns
    -------
    dict of str to Any
        ``params`` (:func:`bike_controls`), ``tyre`` (the front tyre by
        :data:`bikestab.tyres.TYRE_NAMES`; ``sigma_gamma`` None = blank when it is 0.1
        ``sigma_alpha``), ``compliance`` (``k_beta`` [N m/rad], ``c_beta`` [N m s/rad],
        ``h_beta`` [m]; nominal when the vehicle has none), ``c_delta`` [N m s/rad] and
        ``sources`` (part -> where it came from), ``ranges`` (control -> the slider's
        ``[low, high, step]`` around this vehicle's value,
        :func:`bikestab.explorer.controls.slider_range`) and the model options' ``lag``,
        ``aero``, ``rider_lean`` and ``lean`` (:func:`bikestab.explorer.options.option_controls`).

    Examples
    --------
    >>> from bikestab import Vehicle
    >>> c = vehicle_controls(Vehicle.named("electra_glide"))
    >>> round(c["tyre"]["C_alpha"], 3), c["tyre"]["sigma_gamma"], round(c["c_delta"], 4)
    (5.787, None, 3.8194)
    """
    # the controls: TYRE_NAMES (C_alpha3 has none: compute keeps the vehicle's; lag: options);
    # the relaxation lengths of a tyre with lag (blank when neither has one)
    front, rear = veh.front_tyre, veh.rear_tyre
    relaxed = rear if front.lag == "none" and rear.lag == "relaxation" else front
    tyre: dict[str, Any] = {k: (relaxed if k.startswith("sigma") else front).to_dict().get(k) for k in TYRE_NAMES}
    if tyre["sigma_alpha"] is not None and replace(relaxed, sigma_gamma=None) == relaxed:
        tyre["sigma_gamma"] = None  # blank = 0.1 sigma_alpha
    out: dict[str, Any] = {
        "params": bike_controls(veh.bike),
        "tyre": tyre,
        "compliance": (veh.compliance or Compliance.nominal()).to_dict(),
        "c_delta": veh.c_delta,
        "sources": dict(veh.sources),
        **option_controls(veh),
    }
    values = {**out["params"], **tyre, **out["compliance"], "c_delta": veh.c_delta, **out["lean"]}
    if values["sigma_gamma"] is None and tyre["sigma_alpha"] is not None:
        values["sigma_gamma"] = 0.1 * tyre["sigma_alpha"]
    values.update(BATTERY_DEFAULTS, **{k: 0.0 for ks in HUB_FIELDS.values() for k in ks})
    out["ranges"] = {k: slider_range(k, values[k]) for k in CONTROLS}
    return out


# -- parsing ----------------------------------------------------------------------------
def _number(raw: Any, key: str, *, blank: float | None = None) -> float | None:
    """A control's value as a float; strings are parsed, blank gives ``blank``."""
    if raw is None or (isinstance(raw, str) and not raw.strip()):
        if blank is not None or key == "sigma_gamma":
            return blank
        raise ValueError(f"{key}: enter a number")
    if isinstance(raw, bool):
        raise ValueError(f"{key} = {raw!r}: not a number")
    if isinstance(raw, (int, float)):
        return float(raw)
    try:
        return float(str(raw).strip())
    except ValueError:
        raise ValueError(f"{key} = {str(raw)!r}: not a number") from None


def _finite(value: float, key: str) -> float:
    if not math.isfinite(value):
        raise ValueError(f"{key} = {value}: must be a finite number")
    return value


def _field_of(error: Exception, candidates: tuple[str, ...] | list[str], fallback: str) -> str:
    """The control an error names: its ``field`` (:class:`bikestab.InvalidParameterError`)
    when that is one of ``candidates``, else ``fallback``."""
    field = getattr(error, "field", None)
    return field if field in candidates else fallback


@dataclass(frozen=True)
class Setup:
    """A validated form (:func:`parse`): the bicycle after every change, the vehicle, the
    model and the speeds.

    Attributes
    ----------
    bike : Bicycle
        The bicycle after the explorer's changes (parameters, battery, hub motors).
    model_name : {"whipple", "extended", "rigid"}
        Model kind.
    model : Whipple or Extended
        The model built by :meth:`Vehicle.model`.
    v_min, v_max : float
        Speed range [m/s].
    n_speeds : int
        Number of plotted speeds (:data:`N_SPEEDS`).
    vehicle : Vehicle or None
        That bicycle with the tyres, compliance and damper used.
    masses, motors : tuple of dict
        The battery and hub motors added, as :func:`bikestab.geometry.geometry_data` marks them.
    notes : dict of str to str
        ``v_min`` / ``v_max`` -> why the plotted range is narrower than the one asked for
        (:func:`bikestab.explorer.options.clamp_speeds`); empty when it is not.

    Examples
    --------
    >>> s = parse({"model": "rigid", "v_max": 10})
    >>> s.model_name, s.v_min, s.v_max, s.n_speeds, type(s.model).__name__
    ('rigid', 0.0, 10.0, 251, 'Extended')
    """

    bike: Bicycle
    model_name: str
    model: Whipple | Extended
    v_min: float
    v_max: float
    n_speeds: int
    vehicle: Vehicle | None = None
    masses: tuple[dict[str, Any], ...] = ()
    motors: tuple[dict[str, Any], ...] = ()
    notes: dict[str, str] = dc_field(default_factory=dict)


def _lag_only(veh: Vehicle, tyres: list[Tyre]) -> bool:
    """Whether ``tyres`` are the vehicle's own (one for both wheels) but for their lag."""
    own = veh.front_tyre
    relaxed = ("sigma_alpha", "sigma_gamma")
    return veh.rear_tyre == own and all(
        getattr(t, k) == getattr(own, k) for t in tyres for k in TYRE_NAMES if t.lag == "relaxation" or k not in relaxed
    )


def _parts(veh: Vehicle, state: Mapping[str, Any], group: Any, num: Any, errors: dict[str, str],
           uses_tyres: bool, uses_compliance: bool) -> Vehicle:  # fmt: skip
    """The vehicle with the tyre (and lag), compliance and damper controls that differ from
    its own; a bad value is an error only where the model uses it (``errors`` gets it)."""
    own = vehicle_controls(veh)
    found: dict[str, str] = {}
    lags = parse_lags(state.get("lag"), veh, found)

    def value(table: Mapping[str, Any], key: str, **kw: Any) -> float | None:
        before = dict(errors)
        v = num(table, key, **kw)
        for k in set(errors) - set(before):
            found[k] = errors.pop(k)
        return v

    tyre_vals = {k: value({**own["tyre"], **group("tyre")}, k) for k in TYRE_NAMES}
    comp_vals = {k: value({**own["compliance"], **group("compliance")}, k) for k in COMPLIANCE_NAMES}
    c_delta = value({"c_delta": veh.c_delta, **state}, "c_delta", blank=veh.c_delta)
    if "relaxation" not in lags:  # no tyre uses the relaxation lengths (their fields are off)
        for k in ("sigma_alpha", "sigma_gamma"):
            found.pop(k, None)
    if not any(k in found for k in TYRE_NAMES):
        try:
            # the cubic coefficient has no control: the vehicle's own; a no-lag tyre has no sigma
            tyres = []
            for lag in lags:
                vals = tyre_vals if lag == "relaxation" else {**tyre_vals, "sigma_alpha": None, "sigma_gamma": None}
                tyres.append(Tyre(**vals, lag=lag, C_alpha3=veh.front_tyre.C_alpha3))  # type: ignore[arg-type]
            if tuple(tyres) != (veh.front_tyre, veh.rear_tyre):
                lag_only = _lag_only(veh, tyres)
                said = f"{veh.sources['tyres']}, lag set in the explorer" if lag_only else "explorer controls"
                veh = veh.with_tyre(tyres[0], tyres[1], source=said)
        except (ValueError, TypeError) as e:
            found[_field_of(e, TYRE_NAMES, "tyre")] = str(e)
    if not any(k in found for k in COMPLIANCE_NAMES):
        try:
            compliance = Compliance(**comp_vals)  # type: ignore[arg-type]
            if compliance != veh.compliance:
                veh = veh.with_compliance(compliance, source="explorer controls")
        except (ValueError, TypeError) as e:
            found[_field_of(e, COMPLIANCE_NAMES, "compliance")] = str(e)
    if "c_delta" not in found and c_delta != veh.c_delta and (uses_tyres or c_delta >= 0):  # type: ignore[operator]
        veh = veh.with_c_delta(c_delta, source="explorer controls")  # type: ignore[arg-type]
    for key, msg in found.items():
        if key in TYRE_NAMES or key in ("tyre", "c_delta", "lag"):
            if uses_tyres:
                errors[key] = msg
        elif uses_compliance:
            errors[key] = msg
    return veh


def parse(state: Mapping[str, Any], strict: bool | float = TRIANGLE_K) -> Setup:
    """Validate a form's state into a :class:`Setup`.

    Parameters
    ----------
    state : Mapping[str, Any]
        The form's state as the browser sends it (JSON object): ``bike`` (``{"name": ...}``
        or ``{"filename": ..., "text": ...}``, :func:`base_vehicle`), ``params`` (the
        :data:`BIKE_FIELDS` [m], [rad], [kg]), ``battery`` (``battery_m`` [kg],
        ``battery_x``, ``battery_z`` [m]), ``hubs`` (mass [kg] and ``Ixx``, ``Iyy``
        [kg m^2] per wheel), ``model`` (``"whipple"``, ``"extended"`` or ``"rigid"``),
        ``v_min``, ``v_max`` [m/s] (``0 <= v_min < v_max <= V_LIMIT``; the plotted range
        is clamped to what the model accepts, :func:`bikestab.explorer.options.clamp_speeds`),
        ``tyre``, ``compliance``, ``c_delta`` [N m s/rad] and the model options (module
        :mod:`bikestab.explorer.options`): ``lag`` (``"relaxation"`` or ``"none"``, or
        ``{"front": ..., "rear": ...}``), ``aero`` (``"off"``, ``"vehicle"``,
        ``"calspan"``), ``rider_lean`` (``"locked"``, ``"hinged"``) and ``lean`` (the
        hinge's ``lean_hinge_height`` [m], ``lean_stiffness`` [N m/rad], ``lean_damping``
        [N m s/rad]). Numbers may be strings; absent values are the defaults (the
        vehicle's own parts and options, 0-25 m/s).
    strict : bool or float, default 3.0
        The inertia rule of an uploaded file (:func:`base_vehicle`; the server's
        ``bikestab serve --strict``).

    Returns
    -------
    Setup
        The bicycle, vehicle, model and speeds.

    Raises
    ------
    InputError
        With every message found, keyed by control id (the ``field`` of an
        :class:`bikestab.InvalidParameterError` when it names a control).

    Examples
    --------
    >>> s = parse({"bike": {"name": "benchmark"}, "model": "whipple", "v_max": 10})
    >>> s.model_name, s.v_max, type(s.model).__name__
    ('whipple', 10.0, 'Whipple')
    >>> try:
    ...     parse({"v_max": "fast", "model": "boat"})
    ... except InputError as e:
    ...     print(e.errors)
    {'v_max': "v_max = 'fast': not a number", 'model': "model = 'boat': expected one of whipple, extended, rigid"}
    """
    if not isinstance(state, Mapping):
        raise InputError({"form": "expected a JSON object"})
    errors: dict[str, str] = {}

    def num(group: Mapping[str, Any], key: str, **kw: Any) -> float | None:
        try:
            v = _number(group.get(key), key, **kw)
            return None if v is None else _finite(v, key)
        except ValueError as e:
            errors[key] = str(e)
            return None

    def group(name: str) -> Mapping[str, Any]:
        value = state.get(name)
        if value is None:
            return {}
        if not isinstance(value, Mapping):
            errors[name] = f"{name}: expected an object of control values, got {type(value).__name__}"
            return {}
        unknown = [str(k) for k in value if k not in GROUP_KEYS[name]]
        if unknown:
            errors[name] = f"{name}: unknown field(s) {shorten(unknown)}; known: {', '.join(GROUP_KEYS[name])}"
        return value

    unknown = [str(k) for k in state if k not in STATE_KEYS]
    if unknown:
        errors["form"] = f"unknown field(s) {shorten(unknown)}; known: {', '.join(STATE_KEYS)}"

    # The bicycle and the changes to its own parameters.
    try:
        veh = base_vehicle(state.get("bike"), strict)
    except (ValueError, TypeError) as e:
        raise InputError({"bike": str(e)}) from None
    bike = veh.bike
    params = group("params")
    changes = {k: num(params, k) for k in BIKE_FIELDS if k in params}
    if not errors:
        try:
            with np.errstate(over="ignore", invalid="ignore"):  # huge values: the range check says so
                bike = bike.replace(**changes)  # type: ignore[arg-type]
        except (ValueError, TypeError) as e:
            errors[_field_of(e, BIKE_FIELDS, "bicycle")] = str(e)
    # A battery on the rear frame and hub motors (explorer controls add mass only).
    battery = group("battery")
    bm, bx, bz = (num(battery, k, blank=0.0) for k in BATTERY_FIELDS)
    hubs = group("hubs")
    hub_values = {w: [num(hubs, k, blank=0.0) for k in keys] for w, keys in HUB_FIELDS.items()}
    for key, value in [("battery_m", bm)] + [(HUB_FIELDS[w][0], v[0]) for w, v in hub_values.items()]:
        if value is not None and value < 0:
            errors[key] = f"{key} = {value:g}: must be >= 0 kg (the explorer adds masses)"
    marks: dict[str, list[dict[str, Any]]] = {"masses": [], "motors": []}
    if not errors:
        try:
            if bm:
                bike = bike.add_mass("rear_frame", m=bm, x=bx, z=bz)  # type: ignore[arg-type]
                marks["masses"].append({"name": "battery", "m": bm, "x": bx, "z": bz})
        except (ValueError, TypeError) as e:
            errors["battery"] = str(e)
        for wheel, (m, ixx, iyy) in hub_values.items():
            if m or ixx or iyy:
                try:
                    bike = bike.add_hub_motor(wheel, m=m, Ixx=ixx, Iyy=iyy)  # type: ignore[arg-type]
                    marks["motors"].append({"wheel": wheel, "m": m})
                except (ValueError, TypeError) as e:
                    errors[f"hub_{wheel}"] = str(e)
    # Speeds.
    speeds = {"v_min": 0.0, "v_max": 25.0, **state}  # absent: the default range
    v_min, v_max = num(speeds, "v_min"), num(speeds, "v_max")
    if v_min is not None and v_min < 0:
        errors["v_min"] = f"v_min = {v_min:g}: must be >= 0 m/s"
    if v_max is not None and not (v_max <= V_LIMIT):
        errors["v_max"] = f"v_max = {v_max:g}: must be <= {V_LIMIT:g} m/s"
    if v_min is not None and v_max is not None and "v_min" not in errors and v_max <= v_min:
        errors["v_max"] = f"v_max = {v_max:g}: must be > v_min = {v_min:g} m/s"
    # The model: the vehicle's own parts, overridden by the controls that differ from them.
    model_name = str(state.get("model", "whipple"))
    try:
        check_kind(model_name, "model")
    except ValueError as e:
        errors["model"] = str(e)
    model: Whipple | Extended | None = None
    if model_name in MODEL_KINDS:
        # Absent values are the vehicle's own; blank or bad ones are errors where the model
        # uses them, and leave the vehicle's own part (kept in the download) where not.
        uses_tyres, uses_compliance = model_name != "whipple", model_name == "extended"
        veh = _parts(veh, state, group, num, errors, uses_tyres, uses_compliance)
        veh = apply_options(veh, state, group("lean"), num, errors, uses_tyres)
    notes: dict[str, str] = {}
    if not errors:
        try:
            if bike != veh.bike:
                veh = veh.replace(bike=bike, sources={"bike": f"{veh.sources['bike']}, changed in the explorer"})
            model = veh.model(model_name)
        except (ValueError, TypeError) as e:
            field = getattr(e, "field", None)
            errors[control_of(field) or _field_of(e, ("c_delta",), "model")] = str(e)
    if model is not None and not errors:
        v_min, v_max, notes = clamp_speeds(model, v_min, v_max, errors)  # type: ignore[arg-type]
    if errors or model is None:
        raise InputError(errors or {"form": "incomplete input"})
    return Setup(bike, model_name, model, float(v_min), float(v_max), N_SPEEDS, veh,  # type: ignore[arg-type]
                 tuple(marks["masses"]), tuple(marks["motors"]), notes)  # fmt: skip


# -- analysis ---------------------------------------------------------------------------
def modal_summary(setup: Setup) -> dict[str, Any]:
    """Curves, critical speeds, stable bands and indexes of one setup, all from the core.

    Parameters
    ----------
    setup : Setup
        A validated form (:func:`parse`).

    Returns
    -------
    dict of str to Any
        - ``speeds`` ``(n_speeds,)`` [m/s];
        - ``eigenvalues`` ``(n_speeds, n)`` complex [1/s] and ``labels`` (n): the tracked
          curves of ``model.sweep(speeds)`` and the mode of each (``Sweep.curve_labels``);
        - ``stable_intervals``: ``Indexes.self_stable_intervals`` of ``sweep.indexes(v_min,
          v_max)`` as ``[[start, end], ...]`` [m/s]; ``changes``: their ends inside the
          range, each with ``speed`` [m/s], ``crossing``, the ``mode`` whose critical speed
          it is (``Indexes.critical``), ``frequency_hz`` [Hz] and ``kind``;
        - ``weave_speed``, ``capsize_speed``, ``coalescence_speed`` [m/s] and ``events``:
          :func:`bikestab.tables.critical_speeds` (exact quartic speeds for Whipple,
          Meijaard et al. 2007, doi:10.1098/rspa.2007.1857; the labelled speeds of the
          modes layer otherwise), as every face reports them;
        - ``indexes``: ``weave_area``, ``capsize_area``, ``wobble_area`` (None for
          Whipple), ``self_stability_area`` [1/s * m/s] and ``self_stability_range`` [m/s].

    Examples
    --------
    >>> r = modal_summary(parse({"v_max": 10}))
    >>> r["eigenvalues"].shape, r["labels"]
    ((251, 4), ['weave', 'weave', 'capsize', 'castering'])
    >>> [[round(a, 4), round(b, 4)] for a, b in r["stable_intervals"]]
    [[4.2924, 6.0243]]
    """
    speeds = np.linspace(setup.v_min, setup.v_max, setup.n_speeds)
    sweep = setup.model.sweep(speeds)
    ix = sweep.indexes(setup.v_min, setup.v_max)
    crit = critical_speeds(setup.model, setup.v_min, setup.v_max, indexes=ix)
    intervals = [[float(a), float(b)] for a, b in ix.self_stable_intervals]
    changes = []
    for a, b in intervals:
        for speed, crossing in ((a, "stabilises"), (b, "destabilises")):
            if setup.v_min < speed < setup.v_max:
                events = [e for e in ix.critical if e[2] == crossing] or list(ix.critical)
                mode, _, _, z = min(events, key=lambda e: abs(e[1] - speed))
                changes.append(
                    {
                        "speed": speed,
                        "crossing": crossing,
                        "mode": mode,
                        "frequency_hz": abs(z.imag) / (2 * np.pi),
                        "kind": "oscillatory" if abs(z.imag) > 1e-6 else "real",
                    }
                )
    indexes = {
        "weave_area": ix.weave_area,
        "capsize_area": ix.capsize_area,
        "wobble_area": ix.wobble_area,
        "self_stability_area": ix.self_stability_area,
        "self_stability_range": ix.self_stability_range,
    }
    return {
        "speeds": speeds,
        "eigenvalues": sweep.eigenvalues,
        "labels": list(sweep.curve_labels),
        "weave_speed": crit["weave_speed"],
        "capsize_speed": crit["capsize_speed"],
        "coalescence_speed": crit["coalescence_speed"],
        "events": crit["events"],
        "changes": changes,
        "stable_intervals": intervals,
        "indexes": indexes,
    }


# -- the response -----------------------------------------------------------------------
def _b64(a: np.ndarray) -> str:
    return base64.b64encode(np.ascontiguousarray(a, dtype="<f8").tobytes()).decode("ascii")


def _clean(x: float) -> float | None:
    return x if math.isfinite(x) else None


def compute(state: Mapping[str, Any], strict: bool | float = TRIANGLE_K) -> dict[str, Any]:
    """Validate ``state`` and analyse it: the explorer's compute endpoint.

    Nothing a user types raises: bad values come back as ``errors``.

    Parameters
    ----------
    state : Mapping[str, Any]
        The form's state, as for :func:`parse`.
    strict : bool or float, default 3.0
        The inertia rule of an uploaded file (:func:`base_vehicle`; the server's
        ``bikestab serve --strict``).

    Returns
    -------
    dict of str to Any
        ``{"ok": False, "errors": {control id: message}}`` for bad values, else
        ``{"ok": True, ...}`` with the curves ``speeds`` [m/s], ``real`` [1/s] and
        ``frequency`` [Hz] (base64 little-endian float64, row-major
        ``(n_speeds, n_eigenvalues)``), ``n_speeds``, ``n_eigenvalues``, ``labels`` and
        ``styles`` (each curve's ``colour`` and ``dash``, :func:`bikestab.style.mode_style`
        of its label), the critical speeds [m/s] (None when absent) and ``critical``
        events, ``vehicle`` (what the model used), ``text`` (the numbers as shown, with
        units: the speeds, ``stable_interval``, ``indexes``), ``changes``,
        ``stable_intervals``, ``indexes`` (:func:`modal_summary`), ``params`` and
        ``effective`` (every bicycle parameter), ``outline`` (the side view,
        :func:`bikestab.explorer.outline.outline`).

    Examples
    --------
    >>> r = compute({"bike": {"name": "benchmark"}, "v_max": 10})
    >>> r["ok"], r["text"]["weave_speed"], r["text"]["stable_interval"], r["n_eigenvalues"]
    (True, '4.292383 m/s', '[4.292383, 6.024262] m/s', 4)
    >>> r["text"]["indexes"]["weave_area"], r["styles"][0]["colour"]
    ('12.1489 1/s × m/s', '#0072B2')
    >>> compute({"v_max": -1})
    {'ok': False, 'errors': {'v_max': 'v_max = -1: must be > v_min = 0 m/s'}}
    """
    try:
        setup = parse(state, strict)
        res = modal_summary(setup)
    except InputError as e:
        return {"ok": False, "errors": e.errors}
    except (ValueError, TypeError) as e:  # a message from deeper down: show it, do not crash
        return {"ok": False, "errors": {"form": str(e)}}
    except RuntimeError as e:  # the core's numerical failures (e.g. w = 1e152 passes validation)
        return {"ok": False, "errors": {"form": f"could not compute: {e}"}}
    ev = res["eigenvalues"]
    freq = np.abs(ev.imag) / (2 * np.pi)
    freq[ev.imag <= 1e-9] = np.nan  # one member of a pair, no real roots
    vehicle = setup.vehicle.describe(setup.model_name) if setup.vehicle is not None else ""
    return {
        "ok": True,
        "errors": {},
        "model": setup.model_name,
        "bike_name": setup.bike.name,
        "n_speeds": int(ev.shape[0]),
        "n_eigenvalues": int(ev.shape[1]),
        "state_names": list(setup.model.state_names),
        "v_min": setup.v_min,
        "v_max": setup.v_max,
        "notes": dict(setup.notes),
        "speeds": _b64(res["speeds"]),
        "real": _b64(ev.real),
        "frequency": _b64(freq),
        "weave_speed": _clean(res["weave_speed"]),
        "capsize_speed": _clean(res["capsize_speed"]),
        "coalescence_speed": _clean(res["coalescence_speed"]),
        "labels": res["labels"],
        "styles": [{"colour": st.colour, "dash": st.dash} for st in map(mode_style, res["labels"])],
        "critical": [{"mode": m, "speed": s, "crossing": c} for m, s, c in res["events"]],
        "vehicle": vehicle,
        "text": {
            "weave_speed": format_speed(res["weave_speed"]),
            "capsize_speed": format_speed(res["capsize_speed"]),
            "stable_interval": format_interval(res["stable_intervals"]),
            "indexes": {k: index_text(k, x) for k, x in res["indexes"].items()},
            "vehicle": vehicle,
        },
        "changes": [{**c, "text": change_text(c)} for c in res["changes"]],
        "stable_intervals": res["stable_intervals"],
        "indexes": res["indexes"],
        "params": bike_controls(setup.bike),
        "effective": setup.bike.to_dict(),
        "outline": outline(setup.bike, setup.masses, setup.motors),
    }


# -- downloads --------------------------------------------------------------------------
def export_toml(state: Mapping[str, Any], strict: bool | float = TRIANGLE_K) -> str:
    """The current vehicle as a vehicle file (the explorer's TOML download).

    The bicycle after every change, with the tyres, compliance and damper used:
    ``Vehicle.from_file`` reads it back as the same vehicle, ``Bicycle.from_file`` as the
    same bicycle; the model and speeds are recorded as comments.

    Parameters
    ----------
    state : Mapping[str, Any]
        The form's state, as for :func:`parse`.
    strict : bool or float, default 3.0
        The inertia rule of an uploaded file (:func:`base_vehicle`; the server's
        ``bikestab serve --strict``).

    Returns
    -------
    str
        TOML text (SI units, benchmark parameter names).

    Raises
    ------
    InputError
        The state is invalid (as :func:`parse`).

    Examples
    --------
    >>> for line in export_toml({"v_max": 10}).splitlines()[:3]:
    ...     print(line)
    # bikestab explorer: model whipple, speeds 0-10 m/s
    # bike: from benchmark; Whipple model (no tyres, compliance or damper)
    name = "benchmark"
    """
    setup = parse(state, strict)
    veh = setup.vehicle if setup.vehicle is not None else Vehicle.from_bicycle(setup.bike)
    head = [
        f"# bikestab explorer: model {setup.model_name}, speeds {setup.v_min:g}-{setup.v_max:g} m/s",
        f"# {veh.describe(setup.model_name)}",
    ]
    return "\n".join(head) + "\n" + veh.to_toml()


def export_csv(state: Mapping[str, Any], strict: bool | float = TRIANGLE_K) -> str:
    """The eigenvalues at the plotted speeds as CSV, exactly what ``bikestab eig --out``
    writes.

    Parameters
    ----------
    state : Mapping[str, Any]
        The form's state, as for :func:`parse`.
    strict : bool or float, default 3.0
        The inertia rule of an uploaded file (:func:`base_vehicle`; the server's
        ``bikestab serve --strict``).

    Returns
    -------
    str
        Header ``v, re1, im1, ...``, then one row per plotted speed: ``v`` [m/s] and the
        eigenvalues [1/s], each row sorted by real part.

    Raises
    ------
    InputError
        The state is invalid (as :func:`parse`), or the core failed numerically.

    Examples
    --------
    >>> lines = export_csv({"v_max": 10}).splitlines()
    >>> lines[0], len(lines)
    ('v,re1,im1,re2,im2,re3,im3,re4,im4', 252)
    """
    setup = parse(state, strict)
    speeds = np.linspace(setup.v_min, setup.v_max, setup.n_speeds)
    try:
        ev = setup.model.eigenvalues(speeds)
    except RuntimeError as e:
        raise InputError({"form": f"could not compute: {e}"}) from None
    return eigen_table(speeds, ev)
