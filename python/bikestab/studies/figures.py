"""Figures of the design studies (matplotlib, imported lazily)."""

from __future__ import annotations

from typing import Any

import numpy as np
import pandas as pd

from bikestab.plots import _pyplot


def _band(ax: Any, x: np.ndarray, df: pd.DataFrame, label: str, color: str) -> None:
    lo, hi = df.self_stable_from.to_numpy(), df.self_stable_to.to_numpy()
    ax.fill_between(x, lo, hi, where=np.isfinite(lo), alpha=0.3, color=color, label=f"{label} self-stable")
    ax.plot(x, df.weave_speed, "-", color=color, lw=1.2)
    ax.plot(x, df.capsize_speed, "--", color=color, lw=1.2)


def plot_stable_bands(tables: dict[str, pd.DataFrame], title: str = "", v_max: float = 12.0) -> Any:
    """Four panels: self-stable speed band (shaded; solid line weave speed, dashed capsize
    speed) against trail, steer-axis tilt, hub-motor mass and battery mass per mount."""
    plt = _pyplot()
    fig, axes = plt.subplots(2, 2, figsize=(10, 7.5))
    t = tables["trail"]
    _band(axes[0, 0], t.c.to_numpy() * 100, t, "", "C0")
    axes[0, 0].set_xlabel("trail c [cm]")
    t = tables["tilt"]
    _band(axes[0, 1], t.lam_deg.to_numpy(), t, "", "C0")
    axes[0, 1].set_xlabel("steer-axis tilt [deg]")
    h = tables["hub_motor"]
    for i, w in enumerate(("front", "rear")):
        d = h[h.wheel == w]
        _band(axes[1, 0], d.m.to_numpy(), d, f"{w} hub", f"C{i}")
    axes[1, 0].set_xlabel("hub-motor mass [kg]")
    b = tables["battery"]
    for i, k in enumerate(b["mount"].unique()):
        d = b[b["mount"] == k]
        _band(axes[1, 1], d.m.to_numpy(), d, k.replace("_", " "), f"C{i}")
    axes[1, 1].set_xlabel("battery mass [kg]")
    for ax in axes.ravel():
        ax.set_ylabel("speed [m/s]")
        ax.set_ylim(0, v_max)
        ax.grid(alpha=0.3)
    for ax in axes[1]:  # small effects: zoom on the band
        ax.set_ylim(3.5, 7.5)
    axes[1, 0].legend(fontsize=7, loc="upper left")
    axes[1, 1].legend(fontsize=7, loc="upper left")
    if title:
        fig.suptitle(title + "\n(shaded: self-stable; solid: weave speed; dashed: capsize speed)", fontsize=10)
    fig.tight_layout()
    return fig


def plot_battery_map(
    df: pd.DataFrame,
    bike: Any,
    mounts: dict[str, Any],
    points: dict[str, tuple[float, float]],
    m: float,
) -> Any:
    """Colour map of the self-stable speed range over the battery centre (x, z), with the
    wheels, a frame outline, the rear-frame centre of mass and the named mounts."""
    plt = _pyplot()
    xs, zs = np.sort(df.x.unique()), np.sort(df.z.unique())
    grid = df.pivot(index="z", columns="x", values="self_stable_range").loc[zs, xs].to_numpy()
    fig, ax = plt.subplots(figsize=(8, 6))
    mesh = ax.pcolormesh(xs, -zs, grid, shading="nearest", cmap="viridis")
    fig.colorbar(mesh, ax=ax, label="self-stable speed range [m/s]")
    for xc, r in ((0.0, bike["rR"]), (bike["w"], bike["rF"])):
        ax.add_patch(plt.Circle((xc, r), r, fill=False, color="w", lw=1.0))
    p = points
    for a, b in (
        ("seat_cluster", "head_top"),
        ("bottom_bracket", "head_bottom"),
        ("bottom_bracket", "seat_cluster"),
        ("rear_axle", "bottom_bracket"),
        ("rear_axle", "seat_cluster"),
        ("head_bottom", "head_top"),
        ("carrier_rear", "carrier_front"),
    ):
        ax.plot([p[a][0], p[b][0]], [-p[a][1], -p[b][1]], color="w", lw=1.5)
    ax.plot(bike["xB"], -bike["zB"], "w+", ms=10, label="rear frame + rider CoM")
    for k, mt in mounts.items():
        ax.plot(mt.x, -mt.z, "o", ms=6, mec="k", label=k.replace("_", " "))
    ax.set_aspect("equal")
    ax.set_xlim(xs[0], xs[-1])
    ax.set_ylim(-zs[-1], -zs[0])
    ax.set_xlabel("battery centre x [m]")
    ax.set_ylabel("battery centre height -z [m]")
    ax.set_title(f"{bike.name} + {m:g} kg battery: self-stable range (Whipple)")
    ax.legend(fontsize=7, loc="upper right")
    fig.tight_layout()
    return fig


def plot_motorcycle(
    df: pd.DataFrame, marks: dict[str, float], data: pd.DataFrame | None = None, title: str = ""
) -> Any:
    """Weave and wobble frequency [Hz] and real part [1/s] against speed, one line per
    model variant, vertical marks at ``marks`` (label -> speed m/s); ``data`` points
    (columns v, mode, freq_hz, real) drawn as crosses."""
    plt = _pyplot()
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(7.5, 7), sharex=True)
    styles = {"weave": "-", "wobble": "--"}
    for i, (variant, d) in enumerate(df.groupby("variant", sort=False)):
        for mode, ls in styles.items():
            e = d[d["mode"] == mode]
            a1.plot(e.v, e.freq_hz, ls, color=f"C{i}", label=f"{mode}, {variant}")
            a2.plot(e.v, e.real, ls, color=f"C{i}")
    if data is not None:
        a1.plot(data.v, data.freq_hz, "kx", ms=8, label="Calspan data")
        a2.plot(data.v, data.real, "kx", ms=8)
    for ax in (a1, a2):
        for label, v in marks.items():
            ax.axvline(v, color="0.5", lw=0.8, ls=":")
            if ax is a1:
                ax.text(v, 0.2, label, rotation=90, fontsize=8, va="bottom", ha="right")
        ax.grid(alpha=0.3)
    a2.axhline(0, color="k", lw=0.8)
    a1.set_ylabel("frequency [Hz]")
    a1.set_ylim(0, None)
    a2.set_ylabel("real part [1/s]")
    a2.set_xlabel("speed v [m/s]")
    a1.legend(fontsize=7)
    if title:
        a1.set_title(title)
    fig.tight_layout()
    return fig
