"""E-bike design study: stability against trail, steer-axis tilt, hub-motor mass and a
battery's mass and position (bikestab issue 7).

Every design point is a :class:`Bicycle` changed consistently in the Rust core
(:meth:`Bicycle.replace`, :meth:`Bicycle.add_hub_motor`, :meth:`Bicycle.add_mass` with exact
parallel-axis updates); its stability comes from the exact Whipple critical speeds
(:meth:`Whipple.critical_speeds`). Python only builds the design points and tables.

Stability measures (all from :func:`stability`): weave speed, capsize speed, the
self-stable speed range (total length of the speeds in ``[v_min, v_max]`` where weave,
capsize and castering are all stable; for the benchmark bicycle exactly capsize - weave
speed) and the self-stability area, from the core's :class:`bikestab.Indexes`.

Battery mounts on the benchmark bicycle (Meijaard et al. 2007; axes x forward, z down,
origin at the rear contact point; the benchmark gives no frame tubes, so these points are
defined here, for a typical 1.02 m wheelbase city frame):

==================  ===============================================================
rear axle           (0, -rR) = (0, -0.30)
bottom bracket BB   (0.42, -0.28): chainstay 0.42 m, BB 0.28 m above the ground
head tube           on the steer axis, from 0.60 m (bottom) to 0.75 m (top) above
                    the ground: x = w + c - h tan(lam)
seat cluster ST     (0.26, -0.80): top of the seat tube (seat-tube angle ~73 deg)
top tube            ST -> head-tube top;  down tube: BB -> head-tube bottom;
seat tube           BB -> ST
rear carrier        deck 0.70 m above the ground (0.10 m above the tyre), battery
                    centred 0.05 m ahead of the rear axle
==================  ===============================================================

The battery is a uniform box of ``BATTERY_BOX`` = 0.36 x 0.09 x 0.10 m (length x width x
height; a typical 36 V 10-14 Ah frame pack), its length along the tube (pitched by the
tube's angle) or horizontal on the carrier; its centre sits 0.07 m off the tube axis (tube
radius 0.02 m + half the box height) on the inside of the main triangle (down and seat
tube), above the top tube, and half a box height above the carrier deck. It is rigidly
attached to the rear frame B. For another bicycle the points are scaled by ``w / 1.02`` in
x and ``(rR + rF) / 0.65`` in z; the head-tube points stay on its steer axis.

Hub motor (front or rear): a solid cylinder of radius ``HUB_RADIUS`` = 0.09 m and axial
length ``HUB_LENGTH`` = 0.06 m centred on the axle (an assumption; geared hub motors are
about 0.18-0.20 m in diameter): polar ``Iyy = m r^2 / 2``, diametral
``Ixx = m (3 r^2 + L^2) / 12``.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from bikestab.bicycle import Bicycle
from bikestab.tables import critical_speeds
from bikestab.vehicle import Vehicle

#: Battery edge lengths (length along the tube, width, height) [m].
BATTERY_BOX: tuple[float, float, float] = (0.36, 0.09, 0.10)
#: Offset of the battery centre from the tube axis [m] (tube radius + half box height).
BATTERY_OFFSET = 0.07
#: Hub motor as a solid cylinder: radius and axial length [m].
HUB_RADIUS, HUB_LENGTH = 0.09, 0.06
#: Default speed range of the indexes [m/s] (DESIGN.md: 0-25 m/s).
V_RANGE = (0.0, 25.0)
MOUNTS = ("top_tube", "down_tube", "seat_tube", "rear_carrier")


@dataclass(frozen=True)
class Mount:
    """A battery position on the rear frame (see the module's table of mounts).

    Attributes
    ----------
    name : str
        Mount name, one of :data:`MOUNTS`.
    x, z : float
        Centre of the battery box in benchmark axes (x forward, z down, origin at the rear
        contact point) [m].
    pitch : float
        Pitch of the box's long edge from horizontal (positive nose up) [rad].

    Examples
    --------
    >>> from bikestab import Bicycle
    >>> m = battery_mounts(Bicycle.benchmark())["down_tube"]
    >>> m.name, round(m.x, 4), round(m.z, 4), round(m.pitch, 4)
    ('down_tube', 0.624, -0.4984, 0.5832)
    """

    name: str
    x: float
    z: float
    pitch: float


def frame_points(bike: Bicycle) -> dict[str, tuple[float, float]]:
    """The frame points of the module docstring, scaled to ``bike``.

    x scales by ``w / 1.02`` and z by ``(rR + rF) / 0.65``; the head-tube points stay on the
    steer axis, ``x = w + c - h tan(lam)`` at height ``h``.

    Parameters
    ----------
    bike : Bicycle
        The bicycle (benchmark parameters, Meijaard et al. 2007, doi:10.1098/rspa.2007.1857).

    Returns
    -------
    dict of str to tuple of (float, float)
        ``rear_axle``, ``bottom_bracket``, ``seat_cluster``, ``head_bottom``, ``head_top``,
        ``carrier_front``, ``carrier_rear`` -> ``(x, z)`` in benchmark axes [m] (z < 0 above
        the ground).

    Examples
    --------
    >>> from bikestab import Bicycle
    >>> f = frame_points(Bicycle.benchmark())
    >>> [tuple(round(v, 4) for v in f[k]) for k in ("bottom_bracket", "head_top")]
    [(0.42, -0.28), (0.8563, -0.75)]
    """
    sx, sz = bike["w"] / 1.02, (bike["rR"] + bike["rF"]) / 0.65
    on_axis = lambda h: (bike["w"] + bike["c"] - h * math.tan(bike["lam"]), -h)  # noqa: E731
    return {
        "rear_axle": (0.0, -bike["rR"]),
        "bottom_bracket": (0.42 * sx, -0.28 * sz),
        "seat_cluster": (0.26 * sx, -0.80 * sz),
        "head_bottom": on_axis(0.60 * sz),
        "head_top": on_axis(0.75 * sz),
        "carrier_front": (0.25 * sx, -0.70 * sz),
        "carrier_rear": (-0.15 * sx, -0.70 * sz),
    }


def _on_tube(name: str, p: tuple[float, float], q: tuple[float, float], toward: tuple[float, float]) -> Mount:
    dx, dz = q[0] - p[0], q[1] - p[1]
    length = math.hypot(dx, dz)
    dx, dz = dx / length, dz / length
    mx, mz = (p[0] + q[0]) / 2, (p[1] + q[1]) / 2
    nx, nz = dz, -dx
    if nx * (toward[0] - mx) + nz * (toward[1] - mz) < 0:
        nx, nz = -nx, -nz
    return Mount(name, mx + BATTERY_OFFSET * nx, mz + BATTERY_OFFSET * nz, math.atan2(-dz, dx))


def battery_mounts(bike: Bicycle) -> dict[str, Mount]:
    """Top tube, down tube, seat tube and rear carrier battery positions for ``bike``.

    On a tube the box centre sits :data:`BATTERY_OFFSET` off the tube's midpoint, inside the
    main triangle (above the top tube), pitched along the tube; on the carrier it is
    horizontal, half a box height above the deck, 0.05 m (scaled) ahead of the rear axle.

    Parameters
    ----------
    bike : Bicycle
        The bicycle; the points come from :func:`frame_points`.

    Returns
    -------
    dict of str to Mount
        :data:`MOUNTS` -> :class:`Mount` (centre [m], pitch [rad]).

    Examples
    --------
    >>> from bikestab import Bicycle
    >>> for k, m in battery_mounts(Bicycle.benchmark()).items():
    ...     print(k, round(m.x, 3), round(m.z, 3), round(m.pitch, 3))
    top_tube 0.564 -0.845 -0.084
    down_tube 0.624 -0.498 0.583
    seat_tube 0.407 -0.561 1.869
    rear_carrier 0.05 -0.75 0.0
    """
    f = frame_points(bike)
    centroid = tuple(np.mean([f["bottom_bracket"], f["seat_cluster"], f["head_top"], f["head_bottom"]], axis=0))
    above = (0.0, -10.0)
    carrier_x = 0.05 * bike["w"] / 1.02
    return {
        "top_tube": _on_tube("top_tube", f["seat_cluster"], f["head_top"], above),
        "down_tube": _on_tube("down_tube", f["bottom_bracket"], f["head_bottom"], centroid),  # type: ignore[arg-type]
        "seat_tube": _on_tube("seat_tube", f["bottom_bracket"], f["seat_cluster"], centroid),  # type: ignore[arg-type]
        "rear_carrier": Mount("rear_carrier", carrier_x, f["carrier_front"][1] - BATTERY_BOX[2] / 2, 0.0),
    }


def with_battery(bike: Bicycle, m: float, x: float, z: float, pitch: float = 0.0) -> Bicycle:
    """``bike`` with a battery box of mass ``m`` centred at ``(x, z)`` on the rear frame.

    The box (:data:`BATTERY_BOX`, uniform) is added to body B by :meth:`Bicycle.add_mass`
    with its own inertia and the exact parallel-axis update.

    Parameters
    ----------
    bike : Bicycle
        The bicycle.
    m : float
        Battery mass [kg], finite and >= 0 (0 returns ``bike`` unchanged).
    x, z : float
        Centre of the box in benchmark axes [m] (z < 0 above the ground).
    pitch : float, default 0.0
        Pitch of the box's long edge [rad].

    Returns
    -------
    Bicycle
        A new bicycle; ``mB`` grows by ``m`` and ``xB``, ``zB``, ``IB**`` move accordingly.

    Raises
    ------
    ValueError
        ``m`` is not a finite number >= 0.

    Examples
    --------
    >>> from bikestab import Bicycle
    >>> b = with_battery(Bicycle.benchmark(), 4.0, 0.5, -0.6)
    >>> round(b["mB"], 3), round(b["xB"], 4)  # [kg], [m]; the benchmark has 85 kg at 0.3 m
    (89.0, 0.309)
    """
    if not (isinstance(m, (int, float)) and math.isfinite(m) and m >= 0):
        raise ValueError(f"battery mass m = {m!r} must be a finite number >= 0 kg")
    if m == 0:
        return bike
    return bike.add_mass("rear_frame", m=m, x=x, z=z, inertia={"box": BATTERY_BOX, "pitch": pitch})


def with_hub_motor(bike: Bicycle, wheel: str, m: float) -> Bicycle:
    """``bike`` with a solid-cylinder hub motor of mass ``m`` in ``wheel``.

    The motor is a cylinder of radius :data:`HUB_RADIUS` and length :data:`HUB_LENGTH` on the
    axle: polar ``Iyy = m r^2 / 2``, diametral ``Ixx = m (3 r^2 + L^2) / 12``, added to the
    wheel by :meth:`Bicycle.add_hub_motor`.

    Parameters
    ----------
    bike : Bicycle
        The bicycle.
    wheel : {"front", "rear"}
        The wheel that gets the motor.
    m : float
        Motor mass [kg], finite and >= 0.

    Returns
    -------
    Bicycle
        A new bicycle with the wheel's mass and inertias increased.

    Raises
    ------
    ValueError
        ``wheel`` is not "front" or "rear", or ``m`` is not a finite number >= 0.

    Examples
    --------
    >>> from bikestab import Bicycle
    >>> b = with_hub_motor(Bicycle.benchmark(), "front", 3.0)
    >>> round(b["mF"], 3), round(b["IFyy"], 5)  # [kg], [kg m^2]; was 3 kg, 0.28 kg m^2
    (6.0, 0.29215)
    """
    if wheel not in ("front", "rear"):
        raise ValueError(f"wheel = {wheel!r}: expected 'front' or 'rear'")
    if not (isinstance(m, (int, float)) and math.isfinite(m) and m >= 0):
        raise ValueError(f"hub motor mass m = {m!r} must be a finite number >= 0 kg")
    iyy = m * HUB_RADIUS**2 / 2
    ixx = m * (3 * HUB_RADIUS**2 + HUB_LENGTH**2) / 12
    return bike.add_hub_motor(wheel, m=m, Ixx=ixx, Iyy=iyy)


def stability(bike: Bicycle, v_min: float = V_RANGE[0], v_max: float = V_RANGE[1]) -> dict[str, Any]:
    """Weave and capsize speeds, self-stable range and self-stability area of the Whipple
    model of ``bike`` on ``[v_min, v_max]``.

    The critical speeds are the exact ones of the characteristic quartic of the benchmark
    model (Meijaard et al. 2007, doi:10.1098/rspa.2007.1857;
    :func:`bikestab.tables.critical_speeds`, as every face reports them); the self-stable
    intervals, their total length and the self-stability area are the core's
    (:class:`bikestab.Indexes` of ``model.indexes(v_min, v_max)``).

    Parameters
    ----------
    bike : Bicycle
        The bicycle.
    v_min, v_max : float, default 0.0, 25.0
        Speed range [m/s], finite, ``0 <= v_min < v_max``.

    Returns
    -------
    dict of str to float
        ``weave_speed``, ``capsize_speed`` [m/s] (NaN if not in the range),
        ``self_stable_range`` (total length of the self-stable speeds) [m/s],
        ``self_stable_from``, ``self_stable_to`` (start of the first and end of the last
        self-stable interval, NaN if none) [m/s] and ``self_stability_area`` [1/s * m/s].

    Raises
    ------
    ValueError
        The speed range is not finite or not ``0 <= v_min < v_max``.

    Examples
    --------
    >>> from bikestab import Bicycle
    >>> for k, v in stability(Bicycle.benchmark()).items():
    ...     print(k, round(v, 4))
    weave_speed 4.2924
    capsize_speed 6.0243
    self_stable_range 1.7319
    self_stable_from 4.2924
    self_stable_to 6.0243
    self_stability_area 0.3609
    """
    if not (math.isfinite(v_min) and math.isfinite(v_max) and 0 <= v_min < v_max):
        raise ValueError(f"speed range v_min = {v_min}, v_max = {v_max}: need 0 <= v_min < v_max")
    model = Vehicle.from_bicycle(bike).model("whipple")
    crit = critical_speeds(model, v_min, v_max)
    ix = model.indexes(v_min, v_max)
    intervals = ix.self_stable_intervals
    return {
        "weave_speed": crit["weave_speed"],
        "capsize_speed": crit["capsize_speed"],
        "self_stable_range": float(ix.self_stability_range),
        "self_stable_from": intervals[0][0] if intervals else float("nan"),
        "self_stable_to": intervals[-1][1] if intervals else float("nan"),
        "self_stability_area": float(ix.self_stability_area),
    }


def _table(rows: Iterable[tuple[dict[str, Any], Bicycle]], v_range: tuple[float, float]) -> pd.DataFrame:
    return pd.DataFrame([{**keys, **stability(b, *v_range)} for keys, b in rows])


def _check_levels(name: str, values: Sequence[float], lo: float, hi: float) -> np.ndarray:
    v = np.asarray(values, dtype=float)
    if v.ndim != 1 or v.size == 0 or not np.all(np.isfinite(v)) or np.any(v < lo) or np.any(v > hi):
        raise ValueError(f"{name} must be a non-empty 1-D list of numbers in [{lo}, {hi}], got {values!r}")
    return v


def trail_sweep(bike: Bicycle, trails: Sequence[float], v_range: tuple[float, float] = V_RANGE) -> pd.DataFrame:
    """Stability against trail ``c`` (everything else as ``bike``).

    Parameters
    ----------
    bike : Bicycle
        The base bicycle.
    trails : Sequence of float
        Trail levels [m], each in [-0.5, 0.5].
    v_range : tuple of (float, float), default V_RANGE
        Speed range ``(v_min, v_max)`` of the indexes [m/s], ``0 <= v_min < v_max``.

    Returns
    -------
    pandas.DataFrame
        One row per level: ``c`` [m] and
        ``weave_speed``, ``capsize_speed``, ``self_stable_range``, ``self_stable_from``,
        ``self_stable_to`` [m/s] and ``self_stability_area`` [1/s * m/s] (:func:`stability`).

    Raises
    ------
    ValueError
        The levels are empty, not 1-D, not finite or outside the range stated, or the speed
        range is invalid.

    Examples
    --------
    >>> from bikestab import Bicycle
    >>> df = trail_sweep(Bicycle.benchmark(), [0.06, 0.08])
    >>> df[["c", "weave_speed", "self_stable_range"]].round(4).values.tolist()
    [[0.06, 4.0449, 1.3794], [0.08, 4.2924, 1.7319]]
    """
    c = _check_levels("trails", trails, -0.5, 0.5)
    return _table((({"c": x}, bike.replace(c=float(x))) for x in c), v_range)


def tilt_sweep(bike: Bicycle, tilts_deg: Sequence[float], v_range: tuple[float, float] = V_RANGE) -> pd.DataFrame:
    """Stability against steer-axis tilt ``lam`` at constant trail and wheelbase.

    Parameters
    ----------
    bike : Bicycle
        The base bicycle.
    tilts_deg : Sequence of float
        Steer-axis tilts from vertical [deg], each in [-89, 89].
    v_range : tuple of (float, float), default V_RANGE
        Speed range ``(v_min, v_max)`` of the indexes [m/s], ``0 <= v_min < v_max``.

    Returns
    -------
    pandas.DataFrame
        One row per level: ``lam_deg`` [deg] and
        ``weave_speed``, ``capsize_speed``, ``self_stable_range``, ``self_stable_from``,
        ``self_stable_to`` [m/s] and ``self_stability_area`` [1/s * m/s] (:func:`stability`).

    Raises
    ------
    ValueError
        The levels are empty, not 1-D, not finite or outside the range stated, or the speed
        range is invalid.

    Examples
    --------
    >>> from bikestab import Bicycle
    >>> tilt_sweep(Bicycle.benchmark(), [15.0, 18.0])[["lam_deg", "capsize_speed"]].round(4).values.tolist()
    [[15.0, 5.8008], [18.0, 6.0243]]
    """
    t = _check_levels("tilts_deg", tilts_deg, -89.0, 89.0)
    return _table((({"lam_deg": x}, bike.replace(lam=math.radians(x))) for x in t), v_range)


def hub_motor_sweep(bike: Bicycle, masses: Sequence[float], v_range: tuple[float, float] = V_RANGE) -> pd.DataFrame:
    """Stability against hub-motor mass in the front and in the rear wheel
    (:func:`with_hub_motor`).

    Parameters
    ----------
    bike : Bicycle
        The base bicycle.
    masses : Sequence of float
        Motor masses [kg], each in [0, 1000].
    v_range : tuple of (float, float), default V_RANGE
        Speed range ``(v_min, v_max)`` of the indexes [m/s], ``0 <= v_min < v_max``.

    Returns
    -------
    pandas.DataFrame
        ``2 * len(masses)`` rows (front first): ``wheel``, ``m`` [kg] and
        ``weave_speed``, ``capsize_speed``, ``self_stable_range``, ``self_stable_from``,
        ``self_stable_to`` [m/s] and ``self_stability_area`` [1/s * m/s] (:func:`stability`).

    Raises
    ------
    ValueError
        The levels are empty, not 1-D, not finite or outside the range stated, or the speed
        range is invalid.

    Examples
    --------
    >>> from bikestab import Bicycle
    >>> df = hub_motor_sweep(Bicycle.benchmark(), [0.0, 4.0])
    >>> df[["wheel", "m"]].values.tolist()
    [['front', 0.0], ['front', 4.0], ['rear', 0.0], ['rear', 4.0]]
    >>> df["self_stable_range"].round(4).tolist()  # [m/s]
    [1.7319, 2.0962, 1.7319, 1.6917]
    """
    m = _check_levels("masses", masses, 0.0, 1e3)
    rows = ((({"wheel": w, "m": x}), with_hub_motor(bike, w, float(x))) for w in ("front", "rear") for x in m)
    return _table(rows, v_range)


def battery_sweep(
    bike: Bicycle,
    masses: Sequence[float],
    mounts: Sequence[str] = MOUNTS,
    v_range: tuple[float, float] = V_RANGE,
) -> pd.DataFrame:
    """Stability against battery mass at each named mount (:func:`battery_mounts`,
    :func:`with_battery`).

    Parameters
    ----------
    bike : Bicycle
        The base bicycle.
    masses : Sequence of float
        Battery masses [kg], each in [0, 1000].
    mounts : Sequence of str, default MOUNTS
        Mount names, from ``"top_tube"``, ``"down_tube"``, ``"seat_tube"``,
        ``"rear_carrier"``.
    v_range : tuple of (float, float), default V_RANGE
        Speed range ``(v_min, v_max)`` of the indexes [m/s], ``0 <= v_min < v_max``.

    Returns
    -------
    pandas.DataFrame
        ``len(mounts) * len(masses)`` rows: ``mount``, ``m`` [kg], ``x``, ``z`` [m],
        ``pitch`` [rad] and ``weave_speed``, ``capsize_speed``, ``self_stable_range``, ``self_stable_from``,
        ``self_stable_to`` [m/s] and ``self_stability_area`` [1/s * m/s] (:func:`stability`).

    Raises
    ------
    ValueError
        Invalid masses or speed range, or an unknown mount.

    Examples
    --------
    >>> from bikestab import Bicycle
    >>> df = battery_sweep(Bicycle.benchmark(), [5.0], mounts=["down_tube", "rear_carrier"])
    >>> df[["mount", "self_stable_range"]].round(4).values.tolist()
    [['down_tube', 2.0182], ['rear_carrier', 1.6599]]
    """
    m = _check_levels("masses", masses, 0.0, 1e3)
    where = battery_mounts(bike)
    bad = [k for k in mounts if k not in where]
    if bad:
        raise ValueError(f"mounts: unknown {bad}; allowed: {', '.join(MOUNTS)}")

    def rows() -> Iterable[tuple[dict[str, Any], Bicycle]]:
        for k in mounts:
            p = where[k]
            for x in m:
                keys = {"mount": k, "m": x, "x": p.x, "z": p.z, "pitch": p.pitch}
                yield keys, with_battery(bike, float(x), p.x, p.z, p.pitch)

    return _table(rows(), v_range)


def battery_map(
    bike: Bicycle,
    m: float,
    xs: Sequence[float],
    zs: Sequence[float],
    v_range: tuple[float, float] = V_RANGE,
) -> pd.DataFrame:
    """Stability with a horizontal battery of mass ``m`` centred at every ``(x, z)`` of the
    grid ``xs`` x ``zs``.

    Parameters
    ----------
    bike : Bicycle
        The base bicycle.
    m : float
        Battery mass [kg], finite and >= 0.
    xs : Sequence of float
        Centre positions forward of the rear contact [m], each in [-5, 5].
    zs : Sequence of float
        Centre heights as benchmark z [m] (z < 0 above the ground), each in [-5, 0].
    v_range : tuple of (float, float), default V_RANGE
        Speed range ``(v_min, v_max)`` of the indexes [m/s], ``0 <= v_min < v_max``.

    Returns
    -------
    pandas.DataFrame
        ``len(xs) * len(zs)`` rows, x varying fastest: ``x``, ``z`` [m] and
        ``weave_speed``, ``capsize_speed``, ``self_stable_range``, ``self_stable_from``,
        ``self_stable_to`` [m/s] and ``self_stability_area`` [1/s * m/s] (:func:`stability`).

    Raises
    ------
    ValueError
        Invalid positions, mass or speed range.

    Examples
    --------
    >>> from bikestab import Bicycle
    >>> df = battery_map(Bicycle.benchmark(), 5.0, [0.3, 0.6], [-0.5])
    >>> df[["x", "z", "self_stable_range"]].round(4).values.tolist()
    [[0.3, -0.5, 1.8361], [0.6, -0.5, 2.0071]]
    """
    x = _check_levels("xs", xs, -5.0, 5.0)
    z = _check_levels("zs", zs, -5.0, 0.0)
    rows = (({"x": a, "z": b}, with_battery(bike, m, float(a), float(b))) for b in z for a in x)
    return _table(rows, v_range)


def run(bike: Bicycle, out: str | Path, quick: bool = False) -> dict[str, pd.DataFrame]:
    """The whole e-bike study: CSV tables and figures in ``out``; returns the tables.

    Trail 0.01-0.12 m, tilt 8-30 deg, hub motor 1-6 kg, battery 2-10 kg at every mount and a
    5 kg battery map over x in [-0.3, 1.1] m, z in [-1.3, -0.2] m. Needs matplotlib.

    Parameters
    ----------
    bike : Bicycle
        The base bicycle.
    out : str or pathlib.Path
        Output directory, created if missing: ``ebike_{trail,tilt,hub_motor,battery,
        battery_map}.csv``, ``ebike_bands.png`` and ``ebike_battery_map.png``.
    quick : bool, default False
        Coarse levels (6 trails and tilts, 6 motor masses, 5 battery masses, an 8 x 6 map)
        instead of 45, 45, 26, 17 and 57 x 45 (for tests).

    Returns
    -------
    dict of str to pandas.DataFrame
        ``trail``, ``tilt``, ``hub_motor``, ``battery``, ``battery_map``: the frames of
        :func:`trail_sweep`, :func:`tilt_sweep`, :func:`hub_motor_sweep`,
        :func:`battery_sweep` and :func:`battery_map`.

    Examples
    --------
    Even the quick run draws two figures (about 1.5 s), so it is not run here:

    >>> import tempfile
    >>> from bikestab import Bicycle
    >>> with tempfile.TemporaryDirectory() as tmp:  # doctest: +SKIP
    ...     tables = run(Bicycle.benchmark(), tmp, quick=True)
    >>> [v.shape for v in tables.values()]  # doctest: +SKIP
    [(6, 7), (6, 7), (12, 8), (20, 11), (48, 8)]
    """
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    n = 6 if quick else 45
    tables = {
        "trail": trail_sweep(bike, np.linspace(0.01, 0.12, n)),
        "tilt": tilt_sweep(bike, np.linspace(8.0, 30.0, n)),
        "hub_motor": hub_motor_sweep(bike, np.linspace(1.0, 6.0, 6 if quick else 26)),
        "battery": battery_sweep(bike, np.linspace(2.0, 10.0, 5 if quick else 17)),
        "battery_map": battery_map(
            bike, 5.0, np.linspace(-0.3, 1.1, 8 if quick else 57), np.linspace(-1.3, -0.2, 6 if quick else 45)
        ),
    }
    for name, df in tables.items():
        df.to_csv(out / f"ebike_{name}.csv", index=False)
    from bikestab._mpl import save_png
    from bikestab.plots import _pyplot
    from bikestab.studies.figures import plot_battery_map, plot_stable_bands

    plt = _pyplot()
    fig = plot_stable_bands(tables, title=f"{bike.name}: self-stable speed range (Whipple)")
    save_png(fig, out / "ebike_bands.png", dpi=130)
    plt.close(fig)
    fig = plot_battery_map(tables["battery_map"], bike, battery_mounts(bike), frame_points(bike), m=5.0)
    save_png(fig, out / "ebike_battery_map.png", dpi=130)
    plt.close(fig)
    return tables


def summary(tables: dict[str, pd.DataFrame], bike: Bicycle) -> str:
    """A few lines of headline numbers of the e-bike study.

    Parameters
    ----------
    tables : dict of str to pandas.DataFrame
        The tables of :func:`run` (keys ``trail``, ``tilt``, ``hub_motor``, ``battery``,
        ``battery_map``).
    bike : Bicycle
        The base bicycle (its own stability on the default speed range heads the text).

    Returns
    -------
    str
        One line each for the base bicycle, trail, tilt, front and rear hub motor, the
        heaviest battery by mount and the battery map (speeds in m/s, positions in m).

    Examples
    --------
    >>> from bikestab import Bicycle
    >>> b = Bicycle.benchmark()
    >>> tables = {"trail": trail_sweep(b, [0.06, 0.08]), "tilt": tilt_sweep(b, [15.0, 18.0]),
    ...           "hub_motor": hub_motor_sweep(b, [0.0, 4.0]), "battery": battery_sweep(b, [5.0]),
    ...           "battery_map": battery_map(b, 5.0, [0.3, 0.6], [-0.5])}
    >>> print(summary(tables, b).splitlines()[0])
    benchmark: weave 4.292 m/s, capsize 6.024 m/s, self-stable range 1.732 m/s
    >>> print(summary(tables, b).splitlines()[3])
    hub motor front: range 1.732 m/s at 0.0 kg -> 2.096 at 4.0 kg
    """
    base = stability(bike)
    lines = [
        f"{bike.name}: weave {base['weave_speed']:.3f} m/s, capsize {base['capsize_speed']:.3f} m/s, "
        f"self-stable range {base['self_stable_range']:.3f} m/s"
    ]
    for key, col in (("trail", "c"), ("tilt", "lam_deg")):
        df = tables[key]
        best = df.loc[df.self_stable_range.idxmax()]
        lines.append(
            f"{key}: range {df.self_stable_range.iloc[0]:.3f} m/s at {col}={df[col].iloc[0]:.3g}, "
            f"{df.self_stable_range.iloc[-1]:.3f} at {df[col].iloc[-1]:.3g}; "
            f"best {best.self_stable_range:.3f} "
            f"at {col}={best[col]:.3g}"
        )
    hub = tables["hub_motor"]
    for w in ("front", "rear"):
        h = hub[hub.wheel == w]
        lines.append(
            f"hub motor {w}: range {h.self_stable_range.iloc[0]:.3f} m/s at {h.m.iloc[0]:.1f} kg -> "
            f"{h.self_stable_range.iloc[-1]:.3f} at {h.m.iloc[-1]:.1f} kg"
        )
    bat = tables["battery"]
    top = bat[bat.m == bat.m.max()].sort_values("self_stable_range", ascending=False)
    lines.append(
        f"battery {bat.m.max():.0f} kg by range: "
        + ", ".join(f"{r.mount} {r.self_stable_range:.3f}" for r in top.itertuples())
    )
    mp = tables["battery_map"]
    b, w = mp.loc[mp.self_stable_range.idxmax()], mp.loc[mp.self_stable_range.idxmin()]
    lines.append(
        f"battery map 5 kg: best ({b.x:.3f}, {b.z:.3f}) m range {b.self_stable_range:.3f}; "
        f"worst ({w.x:.3f}, {w.z:.3f}) m range {w.self_stable_range:.3f}"
    )
    return "\n".join(lines)
