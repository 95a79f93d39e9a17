"""The variations of the Calspan parameter study (Roland 1973) as edits of the data sheet,
and the conversion of a sheet into the vehicle (as the bundled ``electra_glide``).

Used by :mod:`bikestab.studies.calspan_variations` (the study); every assumption of a
reading is stated in :func:`variations` and in ``docs/motorcycle_study.md``.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from bikestab import calspan
from bikestab.vehicle import Vehicle

#: The study speed [mph] (80 mph = 35.76 m/s).
STUDY_MPH = 80.0
#: The standard configuration's extra speeds [mph].
STANDARD_MPH = (70.0, 80.0, 87.0)
#: The engine's share of the 11.60 lb-in-s^2 effective rear spin inertia [lb-in-s^2]: NOT in
#: the data. ASSUMED readings: the rear wheel's own spin inertia equals the front wheel's 7.20
#: (same size and tyre, assumption A6 of bikestab.calspan), so the engine is 4.40; or a
#: heavier rear wheel (hub, brake, sprocket) of 9.40, the engine 2.20.
ENGINE_SHARES = {"engine 4.40": 4.40, "engine 2.20": 2.20}

Sheet = dict[str, Any]


@dataclass(frozen=True)
class Variation:
    """One variation of the standard configuration, applied to the data sheet.

    Parameters
    ----------
    key : str
        Unique identifier, ``GROUP:LEVEL[:READING]`` (e.g. ``"wheelbase:+12in:fractions"``).
    group : str
        The Calspan variation group (``"wheelbase"``, ``"caster"``, ...).
    level : str
        The change as the study states it (``"+12 in"``).
    reading : str
        Which reading of an ambiguous change (``""``: unambiguous).
    how : str
        How the change is applied to the sheet.
    edit : callable
        ``sheet -> sheet`` (a changed copy; the sheet's keys and units of
        :func:`bikestab.calspan.load_sheet`, plus the per-wheel tyre keys of
        :func:`vehicle_from_sheet`).
    speed_mph : float, default 80.0
        Forward speed [mph].

    Examples
    --------
    >>> v = {x.key: x for x in variations()}["wheelbase:+12in:fractions"]
    >>> v.edit(calspan.load_sheet())["wheelbase_in"]
    73.5
    """

    key: str
    group: str
    level: str
    reading: str
    how: str
    edit: Callable[[Sheet], Sheet]
    speed_mph: float = STUDY_MPH


def vehicle_from_sheet(sheet: Mapping[str, Any], name: str = "electra_glide") -> Vehicle:
    """The vehicle of a data sheet, converted as the bundled ``electra_glide`` is.

    :func:`bikestab.calspan.convert` (assumptions A1-A12), then the parts as
    ``tools/electra_glide.py`` writes them: bicycle, tyres, compliance, steering damper and
    saddle point. Two optional per-wheel keys (the sheet gives one value for both tyres):
    ``front_cornering_coefficient_per_deg`` and ``rear_cornering_coefficient_per_deg``
    [1/deg] replace ``cornering_coefficient_per_deg`` for that wheel, and
    ``aligning_cornering_coefficient_per_deg`` [1/deg], when given, is the cornering
    coefficient the aligning coefficient is computed from (``C_Malpha = 0.03 m x C_alpha``,
    A10), so that the aligning moment can be held while the side force changes.

    Parameters
    ----------
    sheet : mapping
        The data sheet (:func:`bikestab.calspan.load_sheet` keys, US units).
    name : str, default "electra_glide"
        The bicycle's name.

    Returns
    -------
    Vehicle
        Kind ``"rigid"`` (the study's primary model: rigid front, tyres, damper).

    Examples
    --------
    >>> vehicle_from_sheet(calspan.load_sheet()) == Vehicle.named("electra_glide").with_kind("rigid")
    True
    """
    from bikestab.bicycle import Bicycle
    from bikestab.tyres import Compliance, Tyre

    sheet = dict(sheet)
    extra = {k: sheet.pop(k) for k in list(sheet) if k in _TYRE_KEYS}
    conv = calspan.convert(sheet)
    tyres = []
    for wheel in ("front", "rear"):
        t = dict(conv["tyre"])
        per_deg = extra.get(f"{wheel}_cornering_coefficient_per_deg", sheet["cornering_coefficient_per_deg"])
        t["C_alpha"] = per_deg / calspan.DEG
        aligning = extra.get("aligning_cornering_coefficient_per_deg", per_deg)
        t["C_Malpha"] = calspan.PNEUMATIC_TRAIL * aligning / calspan.DEG
        tyres.append(Tyre.from_dict(t))
    src = {"bike": f"from the data sheet ({name})", "tyres": "from the data sheet", "compliance": "assumed (A12)",
           "c_delta": "from the data sheet", "saddle": "from the data sheet"}  # fmt: skip
    saddle = (conv["saddle"]["x"], conv["saddle"]["z"])
    return Vehicle(Bicycle(conv["bike"], name=name), tyres[0], tyres[1], Compliance.from_dict(conv["compliance"]),
                   conv["c_delta"], saddle, "rigid", src)  # fmt: skip


_TYRE_KEYS = (
    "front_cornering_coefficient_per_deg",
    "rear_cornering_coefficient_per_deg",
    "aligning_cornering_coefficient_per_deg",
)


# -- the sheet edits ----------------------------------------------------------------------
Edit = Callable[[Sheet], Sheet]


def _then(*edits: Edit) -> Edit:
    def edit(s: Sheet) -> Sheet:
        for e in edits:
            s = e(s)
        return s

    return edit


def _scale(key: str, f: float) -> Edit:
    return lambda s: {**s, key: s[key] * f}


def _add(key: str, d: float) -> Edit:
    return lambda s: {**s, key: s[key] + d}


def _to(key: str, x: float) -> Edit:
    return lambda s: {**s, key: x}


def _cg_x(dx: float, with_rider: bool) -> Edit:
    """Motorcycle (and rider) c.g. ``dx`` [in] forward, through the front weight fractions."""

    def edit(s: Sheet) -> Sheet:
        d = dx / s["wheelbase_in"] * 100
        out = {**s, "front_weight_fraction_percent": s["front_weight_fraction_percent"] + d}
        if with_rider:
            out["rider_weight_portion_front_percent"] = s["rider_weight_portion_front_percent"] + d
        return out

    return edit


def _cg_z(f: float, with_rider: bool) -> Edit:
    """Motorcycle (and rider, with the saddle) c.g. height x ``f``."""

    def edit(s: Sheet) -> Sheet:
        out = {**s, "cg_height_motorcycle_in": s["cg_height_motorcycle_in"] * f}
        if with_rider:
            out["rider_cg_height_in"] = s["rider_cg_height_in"] * f
            out["saddle_height_in"] = s["saddle_height_in"] + (f - 1) * s["rider_cg_height_in"]
        return out

    return edit


def _wheelbase(dw: float, from_rear: bool) -> Edit:
    """Wheelbase ``dw`` [in] longer; ``from_rear``: the c.g. distances from the rear contact kept."""

    def edit(s: Sheet) -> Sheet:
        w0, w1 = s["wheelbase_in"], s["wheelbase_in"] + dw
        out = {**s, "wheelbase_in": w1}
        if from_rear:
            for k in ("front_weight_fraction_percent", "rider_weight_portion_front_percent"):
                out[k] = s[k] * w0 / w1
        return out

    return edit


def _tyre(wheel: str, f: float, aligning_held: bool) -> Edit:
    """One wheel's cornering coefficient x ``f`` (the keys of :func:`vehicle_from_sheet`)."""

    def edit(s: Sheet) -> Sheet:
        out = {**s, f"{wheel}_cornering_coefficient_per_deg": s["cornering_coefficient_per_deg"] * f}
        if aligning_held:
            out["aligning_cornering_coefficient_per_deg"] = s["cornering_coefficient_per_deg"]
        return out

    return edit


#: The inertia variations change the pitch inertia by the same amount: pitch does not enter the
#: lateral equations (tested), and without it the converted rear frame violates the triangle
#: inequality at yaw inertia -20 % (the sheet's 1115 pitch is close to roll + yaw).
PITCH_NOTE = "; pitch inertia by the same amount (not in the lateral equations; keeps B physical)"


def _inertia(key: str, axis: int, f: float, whole: bool) -> Edit:
    """The motorcycle's roll or yaw inertia (``key``, benchmark ``axis`` 0 or 2) changed by
    ``(f - 1)`` times its own or the whole vehicle's about its c.g.; pitch by the same."""

    def edit(s: Sheet) -> Sheet:
        base = calspan.convert(s)["whole"]["inertia"][axis] / calspan.LBIN2 if whole else s[key]
        d = (f - 1) * base
        return {**s, key: s[key] + d, "pitch_inertia_motorcycle": s["pitch_inertia_motorcycle"] + d}

    return edit


def _pct(f: float) -> str:
    return f"{(f - 1) * 100:+.0f} %"


def _motorcycle(s: Sheet) -> tuple[float, float, float, list[float]]:
    """The motorcycle without rider: mass [kg], c.g. x, z [m], inertia about it (benchmark
    tensor entries, product sign of A3) [kg m^2]."""
    w = s["wheelbase_in"] * calspan.IN
    i = [s["roll_inertia_motorcycle"], s["pitch_inertia_motorcycle"], s["yaw_inertia_motorcycle"],
         -s["roll_yaw_product_motorcycle"]]  # fmt: skip
    return (s["total_weight_motorcycle_lb"] * calspan.LB, s["front_weight_fraction_percent"] / 100 * w,
            -s["cg_height_motorcycle_in"] * calspan.IN, [x * calspan.LBIN2 for x in i])  # fmt: skip


def keep_rear_frame(edit: Callable[[Sheet], Sheet]) -> Callable[[Sheet], Sheet]:
    """A front-assembly edit under the reading "the rest of the motorcycle stays".

    The sheet's motorcycle totals (weight fraction, c.g. height, inertias, product) include
    the front assembly. ``edit`` changes the front assembly only; converted as it stands the
    rear frame would absorb the change (the motorcycle totals held). Here the motorcycle
    totals are recomputed instead, as the unchanged remainder (motorcycle minus the standard
    front assembly) plus the changed front assembly, by the parallel-axis theorem
    (:func:`bikestab.calspan.shift`), so the converted rear frame B equals the standard's.

    Parameters
    ----------
    edit : callable
        ``sheet -> sheet`` changing front-assembly or steering-geometry keys only (not the
        wheelbase or any motorcycle total).

    Returns
    -------
    callable
        ``sheet -> sheet``.

    Examples
    --------
    >>> s = calspan.load_sheet()
    >>> e = keep_rear_frame(_add("caster_angle_deg", 6.0))
    >>> b0, b1 = calspan.convert(s)["bike"], calspan.convert(e(s))["bike"]
    >>> abs(b1["mB"] - b0["mB"]) < 1e-12, abs(b1["IBzz"] - b0["IBzz"]) < 1e-10
    (True, True)
    """

    def kept(s: Sheet) -> Sheet:
        new = edit(s)
        fa0, fa1 = calspan.convert(s)["front_assembly"], calspan.convert(new)["front_assembly"]
        m, x, z, i = _motorcycle(s)
        about = [a + b for a, b in zip(i, calspan.shift(m, x, z), strict=True)]
        for sign, fa in ((-1, fa0), (1, fa1)):
            moved = calspan.shift(fa["m"], fa["x"], fa["z"])
            about = [a + sign * (b + c) for a, b, c in zip(about, fa["inertia"], moved, strict=True)]
        x1, z1 = x + fa0["m"] * (fa1["x"] - fa0["x"]) / m, z + fa0["m"] * (fa1["z"] - fa0["z"]) / m
        i1 = [a - b for a, b in zip(about, calspan.shift(m, x1, z1), strict=True)]
        w = new["wheelbase_in"] * calspan.IN
        return {**new, "front_weight_fraction_percent": x1 / w * 100, "cg_height_motorcycle_in": -z1 / calspan.IN,
                "roll_inertia_motorcycle": i1[0] / calspan.LBIN2, "pitch_inertia_motorcycle": i1[1] / calspan.LBIN2,
                "yaw_inertia_motorcycle": i1[2] / calspan.LBIN2,
                "roll_yaw_product_motorcycle": -i1[3] / calspan.LBIN2}  # fmt: skip

    return kept


def variations() -> list[Variation]:
    """Every variation of the Calspan study, each reading of an ambiguous one separately.

    Readings (the data sheet does not say which the study meant):

    - c.g. position and height, weight, yaw and roll inertia: of the motorcycle alone (the
      sheet's motorcycle entries; the rider and front assembly stay, the rear frame takes
      the change) or of the motorcycle with its rider (both moved or scaled, the whole
      vehicle's c.g. moves by the stated amount; the saddle moves with the rider; the
      inertias: the whole vehicle's about its c.g. +-20 %, the change put on the motorcycle).
    - wheelbase: the sheet's weight fractions kept (the c.g.s of motorcycle and rider move
      in proportion) or the c.g. distances from the rear contact kept (the frame is
      lengthened ahead of them); the front assembly stays at the front wheel.
    - front-assembly c.g. offset "0.4 in forward/rearward": the offset set to +-0.4 in
      (absolute) or changed by +-0.4 in from the standard 1.90 in (change); and for every
      front-assembly change (offset, caster, trail, steer inertia): the motorcycle totals
      held (the rear frame absorbs it, as converted) or the rear frame kept
      (:func:`keep_rear_frame`). Caster and trail change with the wheelbase held.
    - engine spin reversed: the effective rear spin inertia becomes wheel - engine =
      11.60 - 2 e, e from :data:`ENGINE_SHARES` (assumed).
    - tyre cornering coefficient of one wheel: the aligning moment follows it (the
      pneumatic trail 0.03 m held, as converted) or is held.
    - weight: the inertias about the c.g. are held; the tyre forces scale with the load
      (the coefficients are per unit load).
    - frontal and windshield area: no effect until the model has aerodynamics.

    Returns
    -------
    list of Variation
        The standard at 70, 80 and 87 mph first (key ``standard:80mph`` is the reference),
        then the variations by group.

    Examples
    --------
    >>> vs = variations()
    >>> len(vs), vs[1].key
    (85, 'standard:80mph')
    >>> sorted({v.group for v in vs})[:4]
    ['aero', 'caster', 'cg height', 'cg longitudinal']
    """
    out: list[Variation] = []

    def add(group: str, level: str, reading: str, how: str, edit: Edit, **kw: Any) -> None:
        key = f"{group.replace(' ', '-')}:{level.replace(' ', '')}"
        key += f":{reading.replace(' ', '-')}" if reading else ""
        out.append(Variation(key, group, level, reading, how, edit, **kw))

    for mph in STANDARD_MPH:
        add("standard", f"{mph:g} mph", "", "the data sheet as given", dict, speed_mph=mph)
    for dx in (5.0, 2.0, 1.0, -5.0):
        level = f"{abs(dx):g} in {'forward' if dx > 0 else 'rearward'}"
        add("cg longitudinal", level, "motorcycle",
            f"motorcycle c.g. {dx:+g} in (front weight fraction), rider stays", _cg_x(dx, False))  # fmt: skip
        add("cg longitudinal", level, "with rider",
            f"motorcycle and rider c.g. each {dx:+g} in (whole c.g. {dx:+g} in)", _cg_x(dx, True))  # fmt: skip
    for f in (1.2, 0.8):
        add("cg height", _pct(f), "motorcycle", f"motorcycle c.g. height x {f:g}, rider stays", _cg_z(f, False))
        add("cg height", _pct(f), "with rider", f"motorcycle and rider c.g. heights x {f:g} (whole c.g. height "
            f"x {f:g}); the saddle moves with the rider", _cg_z(f, True))  # fmt: skip
    for dw in (12.0, 6.0, 3.0, -12.0):
        level = f"{dw:+g} in"
        add("wheelbase", level, "fractions", f"wheelbase {dw:+g} in, weight fractions kept (c.g.s move in "
            "proportion)", _wheelbase(dw, False))  # fmt: skip
        add("wheelbase", level, "from rear kept", f"wheelbase {dw:+g} in, c.g.s of motorcycle and rider stay "
            "at their distance from the rear contact", _wheelbase(dw, True))  # fmt: skip
    for f in (0.8, 1.2):
        add("weight", _pct(f), "motorcycle", f"motorcycle weight x {f:g} (rear frame), c.g. and inertias held",
            _scale("total_weight_motorcycle_lb", f))  # fmt: skip
        add("weight", _pct(f), "with rider", f"motorcycle and rider weights x {f:g}, c.g.s and inertias held",
            _then(_scale("total_weight_motorcycle_lb", f), _scale("rider_weight_lb", f)))  # fmt: skip
    for group, key, axis, levels in (("yaw inertia", "yaw_inertia_motorcycle", 2, (0.8, 1.2)),
                                     ("roll inertia", "roll_inertia_motorcycle", 0, (1.2, 0.8))):  # fmt: skip
        for f in levels:
            add(group, _pct(f), "motorcycle", f"the sheet's motorcycle {group} x {f:g}" + PITCH_NOTE,
                _inertia(key, axis, f, False))  # fmt: skip
            add(group, _pct(f), "whole",
                f"the whole vehicle's {group} about its c.g. x {f:g} (put on the motorcycle)" + PITCH_NOTE,
                _inertia(key, axis, f, True))  # fmt: skip
    off = "front_assembly_cg_offset_from_steer_axis_in"
    fa_cases: list[tuple[str, str, str, str, Edit]] = [("front offset", "zero", "", "offset 0", _to(off, 0.0))]
    for d, word in ((0.4, "forward"), (-0.4, "rearward")):
        fa_cases.append(("front offset", f"0.4 in {word}", "absolute", f"offset set to {d:+g} in (+: ahead of "
                         "the axis)", _to(off, d)))  # fmt: skip
        fa_cases.append(("front offset", f"0.4 in {word}", "change", f"offset 1.90 {d:+g} in", _add(off, d)))
    for d in (6.0, 4.0, 2.0, -6.0):
        fa_cases.append(("caster", f"{d:+g} deg", "", f"caster {d:+g} deg (trail, wheelbase held)",
                         _add("caster_angle_deg", d)))  # fmt: skip
    for d in (-1.0, 1.0):
        fa_cases.append(("trail", f"{d:+g} in", "", f"trail {d:+g} in (caster, wheelbase held)", _add("trail_in", d)))
    for f in (0.8, 0.85, 0.92, 1.2):
        fa_cases.append(("steer inertia", _pct(f), "", f"front-assembly inertia about the steer axis x {f:g}",
                         _scale("front_assembly_yaw_inertia_about_steer_axis", f)))  # fmt: skip
    for group, level, reading, how, edit in fa_cases:
        pre = f"{reading} " if reading else ""
        add(group, level, pre + "totals held", how + "; motorcycle totals held (rear frame absorbs)", edit)
        add(group, level, pre + "rear frame kept", how + "; rear frame kept (motorcycle totals follow)",
            keep_rear_frame(edit))  # fmt: skip
    for f in (0.8, 1.2):
        add("steering damping", _pct(f), "", f"steering damper x {f:g}",
            _scale("steering_viscous_damping_in_lb_per_deg_per_s", f))  # fmt: skip
    for f in (1.2, 0.8):
        add("front spin", _pct(f), "", f"front wheel spin inertia x {f:g}", _scale("front_wheel_spin_inertia", f))
    for reading, e in ENGINE_SHARES.items():
        how = f"rear spin inertia 11.60 - 2 x {e:.2f} = {11.6 - 2 * e:.2f} (ASSUMED engine share; "
        how += f"rear wheel {11.6 - e:.2f})"
        add("rear spin", "engine reversed", reading, how, _add("rear_wheel_spin_inertia", -2 * e))
    for f in (0.8, 1.2):
        add("rear spin", _pct(f), "", f"rear wheel + engine spin inertia x {f:g}", _scale("rear_wheel_spin_inertia", f))
    for wheel in ("front", "rear"):
        for f in (1.1, 0.9):
            add(f"{wheel} tyre", _pct(f), "aligning follows",
                f"{wheel} cornering coefficient x {f:g}, pneumatic trail held", _tyre(wheel, f, False))  # fmt: skip
            add(f"{wheel} tyre", _pct(f), "aligning held",
                f"{wheel} cornering coefficient x {f:g}, aligning coefficient held", _tyre(wheel, f, True))  # fmt: skip
    for key, name in (("frontal_area_in2", "frontal area"), ("windshield_area_in2", "windshield area")):
        for f in (1.2, 0.8):
            add("aero", f"{name} {_pct(f)}", "", f"{name} x {f:g} (no effect without aerodynamics)", _scale(key, f))
    return out


def select(only: Sequence[str] | None = None) -> list[Variation]:
    """The variations whose key or group is in ``only`` (all if None), the 80 mph standard
    always included (the reference of every comparison).

    Parameters
    ----------
    only : sequence of str or None
        Variation keys (``"wheelbase:+12in:fractions"``), key prefixes (``"wheelbase:+12in"``)
        or groups (``"wheelbase"``, ``"cg longitudinal"``).

    Returns
    -------
    list of Variation

    Raises
    ------
    ValueError
        A name matching no variation (the message lists the groups).

    Examples
    --------
    >>> [v.key for v in select(["trail:+1in"])]
    ['standard:80mph', 'trail:+1in:totals-held', 'trail:+1in:rear-frame-kept']
    """
    every = variations()
    if only is None:
        return every
    picked = set()
    for name in only:
        hit = {v.key for v in every if v.key == name or v.key.startswith(name + ":") or v.group == name}
        if not hit:
            groups = ", ".join(sorted({v.group for v in every}))
            raise ValueError(f"only: {name!r} matches no variation; give a key, key prefix or group ({groups})")
        picked |= hit
    return [v for v in every if v.key in picked or v.key == "standard:80mph"]
