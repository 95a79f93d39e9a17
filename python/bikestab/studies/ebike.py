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
    """A battery position: centre ``(x, z)`` [m] and pitch of the box's long edge [rad]."""

    name: str
    x: float
    z: float
    pitch: float


def frame_points(bike: Bicycle) -> dict[str, tuple[float, float]]:
    """The frame points of the module docstring, for ``bike`` (x, z) [m]."""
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
    """Top tube, down tube, seat tube and rear carrier positions for ``bike``."""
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
    """``bike`` with a battery box of mass ``m`` [kg] centred at ``(x, z)`` on the rear frame."""
    if not (isinstance(m, (int, float)) and math.isfinite(m) and m >= 0):
        raise ValueError(f"battery mass m = {m!r} must be a finite number >= 0 kg")
    if m == 0:
        return bike
    return bike.add_mass("rear_frame", m=m, x=x, z=z, inertia={"box": BATTERY_BOX, "pitch": pitch})


def with_hub_motor(bike: Bicycle, wheel: str, m: float) -> Bicycle:
    """``bike`` with a solid-cylinder hub motor of mass ``m`` [kg] in ``wheel``."""
    if wheel not in ("front", "rear"):
        raise ValueError(f"wheel = {wheel!r}: expected 'front' or 'rear'")
    if not (isinstance(m, (int, float)) and math.isfinite(m) and m >= 0):
        raise ValueError(f"hub motor mass m = {m!r} must be a finite number >= 0 kg")
    iyy = m * HUB_RADIUS**2 / 2
    ixx = m * (3 * HUB_RADIUS**2 + HUB_LENGTH**2) / 12
    return bike.add_hub_motor(wheel, m=m, Ixx=ixx, Iyy=iyy)


def stability(bike: Bicycle, v_min: float = V_RANGE[0], v_max: float = V_RANGE[1]) -> dict[str, Any]:
    """Weave and capsize speeds, self-stable range (with its intervals) and self-stability
    area of the Whipple model of ``bike`` on ``[v_min, v_max]``.

    The critical speeds are the exact ones of the characteristic quartic
    (:func:`bikestab.tables.critical_speeds`, as every face reports them); the self-stable
    intervals, their total length and the self-stability area are the core's
    (:class:`bikestab.Indexes` of ``model.indexes(v_min, v_max)``).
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
    """Stability against trail ``c`` [m] (everything else as ``bike``)."""
    c = _check_levels("trails", trails, -0.5, 0.5)
    return _table((({"c": x}, bike.replace(c=float(x))) for x in c), v_range)


def tilt_sweep(bike: Bicycle, tilts_deg: Sequence[float], v_range: tuple[float, float] = V_RANGE) -> pd.DataFrame:
    """Stability against steer-axis tilt ``lam`` [deg] at constant trail and wheelbase."""
    t = _check_levels("tilts_deg", tilts_deg, -89.0, 89.0)
    return _table((({"lam_deg": x}, bike.replace(lam=math.radians(x))) for x in t), v_range)


def hub_motor_sweep(bike: Bicycle, masses: Sequence[float], v_range: tuple[float, float] = V_RANGE) -> pd.DataFrame:
    """Stability against hub-motor mass [kg] in the front and in the rear wheel."""
    m = _check_levels("masses", masses, 0.0, 1e3)
    rows = ((({"wheel": w, "m": x}), with_hub_motor(bike, w, float(x))) for w in ("front", "rear") for x in m)
    return _table(rows, v_range)


def battery_sweep(
    bike: Bicycle,
    masses: Sequence[float],
    mounts: Sequence[str] = MOUNTS,
    v_range: tuple[float, float] = V_RANGE,
) -> pd.DataFrame:
    """Stability against battery mass [kg] at each named mount."""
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
    """Stability with a horizontal battery of mass ``m`` [kg] centred at every ``(x, z)``
    of the grid ``xs`` x ``zs`` [m] (z < 0 above the ground)."""
    x = _check_levels("xs", xs, -5.0, 5.0)
    z = _check_levels("zs", zs, -5.0, 0.0)
    rows = (({"x": a, "z": b}, with_battery(bike, m, float(a), float(b))) for b in z for a in x)
    return _table(rows, v_range)


def run(bike: Bicycle, out: str | Path, quick: bool = False) -> dict[str, pd.DataFrame]:
    """The whole study: CSV tables and figures in ``out``; returns the tables.

    ``quick`` uses coarse levels (for tests)."""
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
    from bikestab.plots import _pyplot
    from bikestab.studies.figures import plot_battery_map, plot_stable_bands

    plt = _pyplot()
    fig = plot_stable_bands(tables, title=f"{bike.name}: self-stable speed range (Whipple)")
    fig.savefig(out / "ebike_bands.png", dpi=130)
    plt.close(fig)
    fig = plot_battery_map(tables["battery_map"], bike, battery_mounts(bike), frame_points(bike), m=5.0)
    fig.savefig(out / "ebike_battery_map.png", dpi=130)
    plt.close(fig)
    return tables


def summary(tables: dict[str, pd.DataFrame], bike: Bicycle) -> str:
    """A few lines of headline numbers."""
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
