"""Figures of the design studies (matplotlib, imported lazily)."""

from __future__ import annotations

from typing import Any

import numpy as np
import pandas as pd

from bikestab.plots import _pyplot
from bikestab.style import SELF_STABLE, mode_style

#: Line styles that tell the variants of one panel apart (the colours are the modes').
_VARIANT_STYLES = ("-", "--", ":", "-.")


def _band(ax: Any, x: np.ndarray, df: pd.DataFrame, label: str, k: int = 0) -> None:
    """The self-stable band (light, :data:`SELF_STABLE`) between the weave speed (weave
    colour) and the capsize speed (capsize colour), variant ``k`` in its line style."""
    lo, hi = df.self_stable_from.to_numpy(), df.self_stable_to.to_numpy()
    ls = _VARIANT_STYLES[k % len(_VARIANT_STYLES)]
    ax.fill_between(x, lo, hi, where=np.isfinite(lo), alpha=0.18 if k == 0 else 0.10, color=SELF_STABLE, lw=0)
    ax.plot(x, df.weave_speed, ls, color=mode_style("weave").colour, lw=1.4, gid="mode:weave",
            label=f"{label + ': ' if label else ''}weave speed")  # fmt: skip
    ax.plot(x, df.capsize_speed, ls, color=mode_style("capsize").colour, lw=1.4, gid="mode:capsize",
            label=f"{label + ': ' if label else ''}capsize speed")  # fmt: skip


def plot_stable_bands(tables: dict[str, pd.DataFrame], title: str = "", v_max: float = 12.0) -> Any:
    """Four panels of the self-stable speed band of the e-bike study.

    Against trail, steer-axis tilt, hub-motor mass (front and rear) and battery mass per
    mount: the self-stable band between the weave speed (in the weave's colour of
    :mod:`bikestab.style`) and the capsize speed (the capsize's colour) shaded in
    :data:`bikestab.style.SELF_STABLE`; variants of one panel (front/rear hub, mounts)
    differ by line style; legends outside the data (Whipple model, Meijaard et al. 2007,
    doi:10.1098/rspa.2007.1857).

    Parameters
    ----------
    tables : dict of str to pandas.DataFrame
        ``trail``, ``tilt``, ``hub_motor`` and ``battery``: the frames of
        :func:`bikestab.studies.ebike.trail_sweep`, ``tilt_sweep``, ``hub_motor_sweep`` and
        ``battery_sweep`` (speeds in m/s).
    title : str, default ""
        Figure title (a legend line is appended); none if empty.
    v_max : float, default 12.0
        Upper speed limit of the top panels [m/s] (the bottom panels zoom on 3.5-7.5 m/s).

    Returns
    -------
    matplotlib.figure.Figure
        2 x 2 axes: trail [cm], tilt [deg], hub-motor mass [kg], battery mass [kg] against
        speed [m/s].

    Examples
    --------
    >>> from bikestab import Bicycle
    >>> from bikestab.studies import ebike
    >>> b = Bicycle.benchmark()
    >>> tables = {"trail": ebike.trail_sweep(b, [0.06, 0.08]), "tilt": ebike.tilt_sweep(b, [15.0, 18.0]),
    ...           "hub_motor": ebike.hub_motor_sweep(b, [0.0, 4.0]), "battery": ebike.battery_sweep(b, [5.0])}
    >>> fig = plot_stable_bands(tables, title="benchmark")
    >>> [ax.get_xlabel() for ax in fig.axes]
    ['trail c [cm]', 'steer-axis tilt [deg]', 'hub-motor mass [kg]', 'battery mass [kg]']
    >>> import matplotlib.pyplot as plt; plt.close(fig)
    """
    plt = _pyplot()
    fig, axes = plt.subplots(2, 2, figsize=(12, 9))
    t = tables["trail"]
    _band(axes[0, 0], t.c.to_numpy() * 100, t, "")
    axes[0, 0].set_xlabel("trail c [cm]")
    t = tables["tilt"]
    _band(axes[0, 1], t.lam_deg.to_numpy(), t, "")
    axes[0, 1].set_xlabel("steer-axis tilt [deg]")
    h = tables["hub_motor"]
    for i, w in enumerate(("front", "rear")):
        d = h[h.wheel == w]
        _band(axes[1, 0], d.m.to_numpy(), d, f"{w} hub", i)
    axes[1, 0].set_xlabel("hub-motor mass [kg]")
    b = tables["battery"]
    for i, k in enumerate(b["mount"].unique()):
        d = b[b["mount"] == k]
        _band(axes[1, 1], d.m.to_numpy(), d, k.replace("_", " "), i)
    axes[1, 1].set_xlabel("battery mass [kg]")
    for ax in axes.ravel():
        ax.set_ylabel("speed [m/s]")
        ax.set_ylim(0, v_max)
        ax.grid(alpha=0.3)
    for ax in axes[1]:  # small effects: zoom on the band
        ax.set_ylim(3.5, 7.5)
    axes[0, 1].legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.02, 1.0), frameon=False)
    for ax in axes[1]:  # below the panel: the right one would cover its neighbour
        ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.16), ncol=2, frameon=False)
    if title:
        fig.suptitle(title + "\n(shaded: self-stable speeds, between the weave and the capsize speed)", fontsize=10)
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
    wheels, a frame outline, the rear-frame centre of mass and the named mounts.

    Parameters
    ----------
    df : pandas.DataFrame
        The frame of :func:`bikestab.studies.ebike.battery_map` (columns ``x``, ``z`` [m]
        and ``self_stable_range`` [m/s], a full grid).
    bike : Bicycle
        The base bicycle (wheels, ``xB``, ``zB`` and its name in the title).
    mounts : dict of str to Mount
        Named mounts drawn as dots (:func:`bikestab.studies.ebike.battery_mounts`).
    points : dict of str to tuple of (float, float)
        Frame points ``(x, z)`` [m] for the outline
        (:func:`bikestab.studies.ebike.frame_points`).
    m : float
        Battery mass [kg], quoted in the title.

    Returns
    -------
    matplotlib.figure.Figure
        One map axis (battery centre x [m] against height -z [m]) and its colour bar
        (self-stable range [m/s]).

    Examples
    --------
    >>> from bikestab import Bicycle
    >>> from bikestab.studies import ebike
    >>> b = Bicycle.benchmark()
    >>> df = ebike.battery_map(b, 5.0, [0.2, 0.5, 0.8], [-0.8, -0.5])
    >>> fig = plot_battery_map(df, b, ebike.battery_mounts(b), ebike.frame_points(b), m=5.0)
    >>> len(fig.axes), fig.axes[0].get_title()
    (2, 'benchmark + 5 kg battery: self-stable range (Whipple)')
    >>> import matplotlib.pyplot as plt; plt.close(fig)
    """
    plt = _pyplot()
    xs, zs = np.sort(df.x.unique()), np.sort(df.z.unique())
    grid = df.pivot(index="z", columns="x", values="self_stable_range").loc[zs, xs].to_numpy()
    fig, ax = plt.subplots(figsize=(8, 6.6))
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
    ax.plot(bike["xB"], -bike["zB"], "P", color="w", mec="k", ms=9, label="rear frame + rider CoM")
    for k, mt in mounts.items():
        ax.plot(mt.x, -mt.z, "o", ms=6, mec="k", label=k.replace("_", " "))
    ax.set_aspect("equal")
    ax.set_xlim(xs[0], xs[-1])
    ax.set_ylim(-zs[-1], -zs[0])
    ax.set_xlabel("battery centre x [m]")
    ax.set_ylabel("battery centre height -z [m]")
    ax.set_title(f"{bike.name} + {m:g} kg battery: self-stable range (Whipple)")
    # the legend under the axes (outside the data): beside the colour bar it squeezed the map
    ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.11), ncol=3, frameon=False)
    fig.tight_layout()
    return fig


def plot_motorcycle(
    df: pd.DataFrame, marks: dict[str, float], data: pd.DataFrame | None = None, title: str = ""
) -> Any:
    """Weave and wobble frequency and real part against speed, one colour per model variant.

    Parameters
    ----------
    df : pandas.DataFrame
        The long table of :func:`bikestab.studies.motorcycle.mode_table` (columns
        ``variant``, ``v`` [m/s], ``mode``, ``freq_hz`` [Hz], ``real`` [1/s]); weave and
        wobble in their colours of :mod:`bikestab.style`, one line style per variant,
        the legend outside the data.
    marks : dict of str to float
        Label -> speed [m/s] of the dotted vertical marks.
    data : pandas.DataFrame or None, default None
        Points drawn as black crosses (columns ``v`` [m/s], ``freq_hz`` [Hz], ``real``
        [1/s]), e.g. what the Calspan study reports.
    title : str, default ""
        Title of the top panel.

    Returns
    -------
    matplotlib.figure.Figure
        Two axes sharing speed [m/s]: frequency [Hz] on top, real part [1/s] below.

    Examples
    --------
    >>> import numpy as np
    >>> from bikestab import Vehicle
    >>> from bikestab.studies.motorcycle import MPH, mode_table
    >>> model = Vehicle.load("electra_glide").model("rigid")
    >>> df = mode_table(model, np.linspace(20.0, 45.0, 6), "rigid front")
    >>> fig = plot_motorcycle(df, {"80 mph": 80 * MPH}, title="electra_glide")
    >>> [ax.get_ylabel() for ax in fig.axes]
    ['frequency [Hz]', 'real part [1/s]']
    >>> import matplotlib.pyplot as plt; plt.close(fig)
    """
    plt = _pyplot()
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(9.5, 7), sharex=True)
    for i, (variant, d) in enumerate(df.groupby("variant", sort=False)):
        ls = _VARIANT_STYLES[i % len(_VARIANT_STYLES)]
        for mode in ("weave", "wobble"):
            e = d[d["mode"] == mode]
            colour = mode_style(mode).colour
            a1.plot(e.v, e.freq_hz, ls, color=colour, label=f"{mode}, {variant}", gid=f"mode:{mode}")
            a2.plot(e.v, e.real, ls, color=colour, gid=f"mode:{mode}")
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
    a1.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.02, 1.0), frameon=False)
    if title:
        a1.set_title(title)
    fig.tight_layout()
    return fig
