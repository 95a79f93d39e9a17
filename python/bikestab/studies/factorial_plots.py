"""Figures of the factorial study (matplotlib, imported lazily): the one-factor-at-a-time
curves against each factor's physical level, the half-normal plot of the effects with
Lenth's margins, and the correlation bars. Colours of the indexes come from
:mod:`bikestab.style` (an index of a mode in the mode's colour, the self-stability
indexes in :data:`bikestab.style.SELF_STABLE`); legends sit outside the data."""

from __future__ import annotations

from typing import Any

import numpy as np
import pandas as pd

from bikestab.plots import _pyplot
from bikestab.quantities import unit
from bikestab.studies.doe import FactorialDesign, Lenth
from bikestab.style import SELF_STABLE, mode_style

__all__ = ["INDEX_STYLES", "plot_correlations", "plot_half_normal", "plot_half_normal_grid", "plot_ofat"]

#: Index -> (colour, line style, axis): areas on the left axis [1/s x m/s], speeds on the right [m/s].
INDEX_STYLES: dict[str, tuple[str, str, str]] = {
    "weave_area": (mode_style("weave").colour, "-", "area"),
    "capsize_area": (mode_style("capsize").colour, "-", "area"),
    "wobble_area": (mode_style("wobble").colour, "-", "area"),
    "self_stability_area": (SELF_STABLE, "-", "area"),
    "weave_speed": (mode_style("weave").colour, "--", "speed"),
    "self_stability_range": (SELF_STABLE, "--", "speed"),
}


def plot_ofat(ofat: pd.DataFrame, design: FactorialDesign, title: str = "") -> Any:
    """Main-effects grid of the one-factor-at-a-time curves: one row per index, one column
    per factor, the others at their nominal levels.

    Each panel shows an index against the factor's physical level (its unit on the bottom
    axis, the coded level -1 low / +1 high on the top axis of the first row), the nominal
    level dotted; a row shares its y axis, in the index's unit, so that the factors'
    influence on an index compares at a glance. The rows are labelled directly (no legend);
    each line's ``gid`` is ``"index:NAME"`` and its colour that of :data:`INDEX_STYLES`.

    Parameters
    ----------
    ofat : pandas.DataFrame
        One bicycle's rows of ``FactorialStudy.ofat`` (columns ``factor``, ``value`` and
        the indexes of :data:`INDEX_STYLES`; others are ignored).
    design : FactorialDesign
        The design (levels, nominal values and order of the factors).
    title : str, default ""
        Figure title.

    Returns
    -------
    matplotlib.figure.Figure
        ``n_indexes x k`` panels.

    Examples
    --------
    >>> d = FactorialDesign.from_mapping({"C_alpha": {"low": 10.0, "high": 14.0, "nominal": 12.0}})
    >>> of = pd.DataFrame({"factor": "C_alpha", "value": [10.0, 12.0, 14.0], "weave_area": [1.0, 2.0, 3.0],
    ...                    "weave_speed": [5.0, 5.5, 6.0]})
    >>> fig = plot_ofat(of, d)
    >>> ax = fig.axes[0]
    >>> ax.get_ylabel(), fig.axes[1].get_xlabel()
    ('weave_area\\n[1/s x m/s]', 'C_alpha [1/rad]')
    >>> import matplotlib.pyplot as plt; plt.close(fig)
    """
    plt = _pyplot()
    indexes = [i for i in INDEX_STYLES if i in ofat.columns]
    k = design.k
    fig, axes = plt.subplots(len(indexes), k, figsize=(1.9 * k + 1.4, 1.55 * len(indexes) + 1.4), sharex="col",
                             sharey="row", squeeze=False)  # fmt: skip
    # fixed margins: a constrained layout of n_indexes x k panels takes seconds to solve
    fig.subplots_adjust(left=0.07, right=0.99, bottom=0.07, top=0.87, wspace=0.16, hspace=0.18)
    for c, f in enumerate(design.factors):
        d = ofat[ofat["factor"] == f.name].sort_values("value")
        x = d["value"].to_numpy(dtype=float)
        nominal = design.nominal()[f.name]
        for r, index in enumerate(indexes):
            ax = axes[r, c]
            colour, ls, _ = INDEX_STYLES[index]
            ax.plot(x, d[index].to_numpy(dtype=float), color=colour, ls=ls, lw=1.5, gid=f"index:{index}")
            # the nominal level: axvline's line without its autoscaling of the shared axes (54 panels)
            ax.plot([nominal, nominal], [0.0, 1.0], color="0.6", lw=0.7, ls=":", transform=ax.get_xaxis_transform(),
                    scalex=False, scaley=False)  # fmt: skip
            if r < len(indexes) - 1:
                # an inner panel's x axis is not drawn: its unlabelled ticks at low, nominal and high
                # lie on the panel's edges and under the nominal line (a quarter of the drawing time)
                ax.xaxis.set_visible(False)
            for axis in (ax.xaxis, ax.yaxis) if r == len(indexes) - 1 else (ax.yaxis,):
                axis.set_tick_params(which="major", labelsize=7, gridOn=True, grid_alpha=0.25)  # grid, tick_params
            if c == 0:
                ax.set_ylabel(f"{index}\n[{unit(index)}]", fontsize=8)
        bottom = axes[-1, c]
        bottom.set_xlim(f.low, f.high)
        bottom.set_xticks([f.low, nominal, f.high])
        labels = bottom.set_xticklabels([f"{v:.4g}" for v in (f.low, nominal, f.high)], fontsize=7)
        labels[0].set_horizontalalignment("left")  # the end labels stay inside their panel
        labels[-1].set_horizontalalignment("right")
        bottom.set_xlabel(f"{f.name} [{unit(f.name)}]", fontsize=8)
        mid, half = 0.5 * (f.low + f.high), 0.5 * (f.high - f.low)
        top = axes[0, c].secondary_xaxis("top", functions=(lambda p, m=mid, h=half: (p - m) / h,
                                                           lambda q, m=mid, h=half: m + h * q))  # fmt: skip
        top.set_xticks([-1.0, 0.0, 1.0])
        top.tick_params(labelsize=7)
        top.set_xlabel(f"{f.name} coded", fontsize=7)
    _row_ticks(axes)
    if title:
        fig.suptitle(f"{title}\n(dotted: nominal level; each row shares its axis)", fontsize=10)
    return fig


def _row_ticks(axes: np.ndarray) -> None:
    """Fix each row's y ticks to the ones drawn; the inner panels get the row's grid lines
    as one line collection instead of a y axis.

    A row of shared panels asks its locator for ticks, which include one beyond each limit
    that is never drawn; every panel builds a tick object (five artists) for each, which was
    the drawing's largest cost. The ticks inside the limits become a fixed locator of the
    row; an inner panel's y axis has no labels (the row shares the first panel's), so it is
    not drawn: its grid lines, at the same heights in the same style, are one collection
    (its unlabelled tick marks on the left edge go)."""
    from matplotlib.collections import LineCollection
    from matplotlib.ticker import FixedLocator

    for row in axes:
        lo, hi = sorted(row[0].get_ylim())
        tol = 1e-10 * (hi - lo)  # the tolerance of matplotlib's own test for a tick in view
        locs = [v for v in row[0].yaxis.get_major_locator()() if lo - tol <= v <= hi + tol]
        row[0].yaxis.set_major_locator(FixedLocator(locs))  # shared by the row
        grid = row[0].yaxis.get_gridlines()[0] if row[0].yaxis.get_gridlines() else None
        for ax in row[1:]:
            ax.yaxis.set_visible(False)
            if grid is not None:
                ax.add_collection(LineCollection([[(0.0, y), (1.0, y)] for y in locs],
                                                 transform=ax.get_yaxis_transform(), colors=grid.get_color(),
                                                 linewidths=grid.get_linewidth(), linestyles=grid.get_linestyle(),
                                                 alpha=grid.get_alpha(), zorder=grid.get_zorder()),
                                  autolim=False)  # fmt: skip


def plot_half_normal(
    effects: pd.Series, lenth: Lenth, title: str = "", label_top: int = 5, ax: Any = None,
    main_terms: set[str] | None = None, unit: str = "response unit",
) -> Any:  # fmt: skip
    """Half-normal plot of the effects of an unreplicated 2^k design (Daniel 1959).

    The absolute effects sorted, ``|e|_(i)`` for ``i = 1..m``, against the half-normal
    quantiles ``Phi^-1(0.5 + 0.5 (i - 0.5) / m)``; inactive effects fall on a line through
    the origin of slope about Lenth's PSE (drawn); Lenth's margin of error ME and
    simultaneous margin SME are horizontal lines at those effect sizes (Lenth 1989,
    doi:10.1080/00401706.1989.10488595). The ``label_top`` largest effects beyond ME are
    named, largest first.

    Parameters
    ----------
    effects : pandas.Series
        Effect of every term (index: term names) [the response's unit].
    lenth : Lenth
        :func:`bikestab.studies.doe.lenth` of the same effects.
    title : str, default ""
        Axes title.
    label_top : int, default 5
        How many of the largest significant effects to label (in a column, each with a
        leader line to its point).
    ax : matplotlib.axes.Axes or None, default None
        Axes to draw into (None: a new figure with the legend outside).
    main_terms : set of str or None, default None
        Terms drawn as filled points (the main effects); the others hollow.
    unit : str, default "response unit"
        The effects' unit, for the y label.

    Returns
    -------
    matplotlib.figure.Figure
        ``|effect|`` [response unit] against the half-normal quantile [-]; the points are
        the axes' first line (``gid`` ``"effects"``).

    Examples
    --------
    >>> from bikestab.studies.doe import lenth
    >>> e = pd.Series([10.0, 0.5, -0.3, 0.2, -0.1, 0.4, 0.05], index=list("ABCDEFG"))
    >>> fig = plot_half_normal(e, lenth(e.to_numpy()))
    >>> line = fig.axes[0].lines[0]
    >>> [round(float(v), 3) for v in line.get_xdata()[:2]], float(line.get_ydata()[-1])
    ([0.09, 0.272], 10.0)
    >>> import matplotlib.pyplot as plt; plt.close(fig)
    """
    from scipy.special import ndtri  # scipy.stats.norm.ppf's function, without importing scipy.stats

    plt = _pyplot()
    a = effects.abs().sort_values()
    m = len(a)
    q = ndtri(0.5 + 0.5 * (np.arange(1, m + 1) - 0.5) / m)
    own = ax is None
    if own:
        fig, ax = plt.subplots(figsize=(7.5, 4.5), layout="constrained")
    else:
        fig = ax.figure
    ax.plot(q, a.to_numpy(), "o", ms=3.5, color="0.2", mfc="none", label="|effect| of a term", gid="effects")
    if main_terms:
        sel = np.array([t in main_terms for t in a.index])
        ax.plot(q[sel], a.to_numpy()[sel], "o", ms=3.5, color="0.2", label="main effect")
    ax.plot([0, q[-1]], [0, lenth.pse * q[-1]], color="0.5", lw=0.9, label=f"PSE x quantile (PSE {lenth.pse:.3g})")
    ax.axhline(lenth.me, color="#D55E00", lw=1.0, ls="--", label=f"ME {lenth.me:.3g} (95 %)")
    ax.axhline(lenth.sme, color="#D55E00", lw=1.0, ls=":", label=f"SME {lenth.sme:.3g} (95 % simultaneous)")
    big = [t for t in a.index[::-1] if a[t] > lenth.me][:label_top]
    for n, t in enumerate(big):  # labels in a column, each with a leader to its point
        i = list(a.index).index(t)
        # the leader leaves the label's end nearer its point (no clipping of the line to the
        # label's box at every draw: that cost more than the rest of the labels)
        side = 1.0 if q[i] / (1.05 * q[-1]) >= 0.62 else 0.0
        leader = {"arrowstyle": "-", "lw": 0.5, "color": "0.5", "relpos": (side, 0.5), "patchA": None, "shrinkA": 3}
        ax.annotate(t, (q[i], a[t]), xytext=(0.62, 0.9 - 0.1 * n), textcoords="axes fraction", ha="right",
                    va="center", fontsize=7, arrowprops=leader)  # fmt: skip
    ax.set_xlabel("half-normal quantile [-]")
    ax.set_ylabel(f"|effect| [{unit}]")
    ax.set_xlim(0.0, q[-1] * 1.05)
    ax.set_ylim(0.0, None)
    if own:
        ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=8, frameon=False)
    else:  # a panel of a grid: the margins named in the panel's corner, clear of the points
        ax.text(0.02, 0.97, f"PSE {lenth.pse:.3g}\nME {lenth.me:.3g}\nSME {lenth.sme:.3g}", transform=ax.transAxes,
                va="top", fontsize=7, color="#D55E00")  # fmt: skip
    if title:
        ax.set_title(title, fontsize=9, y=1.0)  # where matplotlib puts it, without re-measuring the axis per draw
    return fig


def plot_half_normal_grid(effects: pd.DataFrame, indexes: list[str], title: str = "") -> Any:
    """Half-normal plots of the effects of several indexes, one panel each (3 per row).

    Each panel is :func:`plot_half_normal` of one index's effects with Lenth's margins
    (:func:`bikestab.studies.doe.lenth`), the main effects filled and the index's unit on
    the y axis. The margins are fixed (no constrained layout: solving it drew every panel
    twice and cost as much as the drawing).

    Parameters
    ----------
    effects : pandas.DataFrame
        ``FactorialAnalysis.effects``: one row per term, an ``order`` column (1: main
        effect) and one column per index [the index's unit].
    indexes : list of str
        The indexes to show, in panel order.
    title : str, default ""
        Figure title.

    Returns
    -------
    matplotlib.figure.Figure
        ``ceil(len(indexes) / 3) x 3`` panels, ``|effect|`` against the half-normal quantile.

    Examples
    --------
    >>> e = pd.DataFrame({"order": [1, 1, 2], "weave_speed": [0.4, -0.1, 0.02]}, index=["A", "B", "A:B"])
    >>> fig = plot_half_normal_grid(e, ["weave_speed"])
    >>> fig.axes[0].get_title(), fig.axes[0].get_ylabel()
    ('weave_speed', '|effect| [m/s]')
    >>> import matplotlib.pyplot as plt; plt.close(fig)
    """
    from bikestab.studies.doe import lenth

    plt = _pyplot()
    cols = min(3, len(indexes))
    rows = int(np.ceil(len(indexes) / cols))
    fig, axes = plt.subplots(rows, cols, figsize=(14, 3.75 * rows), squeeze=False)
    top = 1.0 - 0.6 / (3.75 * rows)  # room for the suptitle
    fig.subplots_adjust(left=0.045, right=0.99, bottom=0.6 / (3.75 * rows), top=top, wspace=0.2,
                        hspace=0.35)  # fmt: skip
    main = set(effects.index[effects["order"] == 1])
    for ax, index in zip(axes.ravel(), indexes, strict=False):
        e = effects[index].dropna()
        plot_half_normal(e, lenth(e.to_numpy()), title=index, ax=ax, main_terms=main, unit=unit(index))
    for ax in axes.ravel()[len(indexes):]:
        ax.set_visible(False)
    if title:
        fig.suptitle(title, y=1.0 - 0.12 / (3.75 * rows), va="top")
    return fig


def plot_correlations(corr: pd.DataFrame, indexes: list[str], title: str = "") -> Any:
    """Pearson r of each factor with each index: one horizontal bar chart per index.

    Parameters
    ----------
    corr : pandas.DataFrame
        Factor x index correlations [-] (``FactorialAnalysis.correlations``).
    indexes : list of str
        The indexes to show (one panel each, 3 per row).
    title : str, default ""
        Figure title.

    Returns
    -------
    matplotlib.figure.Figure
        The panels, r in [-1, 1] on x.

    Examples
    --------
    >>> c = pd.DataFrame({"weave_area": [0.5, -0.2]}, index=["C_alpha", "k_beta"])
    >>> fig = plot_correlations(c, ["weave_area"])
    >>> fig.axes[0].get_xlabel()
    'Pearson r [-]'
    >>> import matplotlib.pyplot as plt; plt.close(fig)
    """
    plt = _pyplot()
    cols = min(3, len(indexes))
    rows = int(np.ceil(len(indexes) / cols))
    height = 3.1 * rows + 0.6
    fig, axes = plt.subplots(rows, cols, figsize=(4 * cols, height), sharey=True, squeeze=False)
    # fixed margins (a constrained layout drew the figure twice): the left one fits the longest
    # factor name (about 0.085 in per character at 10 pt)
    left = (0.3 + 0.085 * max((len(str(n)) for n in corr.index), default=1)) / (4 * cols)
    fig.subplots_adjust(left=left, right=0.985, bottom=0.55 / height, top=1.0 - (0.65 if title else 0.35) / height,
                        wspace=0.2, hspace=0.4)  # fmt: skip
    for ax, index in zip(axes.ravel(), indexes, strict=False):
        r = corr[index].fillna(0.0)
        colour = INDEX_STYLES.get(index, ("0.3",))[0]
        ax.barh(r.index, r.to_numpy(), color=colour, alpha=0.85)
        ax.axvline(0.0, color="0.4", lw=0.8)
        ax.set_xlim(-1, 1)
        ax.set_xlabel("Pearson r [-]")
        ax.set_title(f"{index} [{unit(index)}]", fontsize=9, y=1.0)  # placed, not re-measured at each draw
    for ax in axes.ravel()[len(indexes):]:
        ax.set_visible(False)
    if title:
        fig.suptitle(title)
    return fig
