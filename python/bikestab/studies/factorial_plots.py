"""Figures of the factorial study (matplotlib, imported lazily): the one-factor-at-a-time
curves against each factor's physical level, the half-normal plot of the effects with
Lenth's margins, and the correlation bars. Colours of the indexes come from
:mod:`bikestab.style` (an index of a mode in the mode's colour, the self-stability
indexes in :data:`bikestab.style.SELF_STABLE`); legends sit outside the data."""

from __future__ import annotations

from statistics import NormalDist
from typing import Any

import numpy as np
import pandas as pd

from bikestab.plots import _pyplot
from bikestab.quantities import unit
from bikestab.studies.doe import FactorialDesign, Lenth, lenth_margins
from bikestab.style import SELF_STABLE, mode_style

__all__ = ["INDEX_STYLES", "OFAT_GAP", "plot_correlations", "plot_half_normal", "plot_half_normal_grid", "plot_ofat"]

#: Index -> (colour, line style, axis): areas on the left axis [1/s x m/s], speeds on the right [m/s].
INDEX_STYLES: dict[str, tuple[str, str, str]] = {
    "weave_area": (mode_style("weave").colour, "-", "area"),
    "capsize_area": (mode_style("capsize").colour, "-", "area"),
    "wobble_area": (mode_style("wobble").colour, "-", "area"),
    "self_stability_area": (SELF_STABLE, "-", "area"),
    "weave_speed": (mode_style("weave").colour, "--", "speed"),
    "self_stability_range": (SELF_STABLE, "--", "speed"),
}


#: Gap between two factors' panels of a row of :func:`plot_ofat`, in panel widths.
OFAT_GAP = 0.16


def plot_ofat(ofat: pd.DataFrame, design: FactorialDesign, title: str = "") -> Any:
    """Main-effects grid of the one-factor-at-a-time curves: one row per index, one panel
    per factor, the others at their nominal levels.

    Each panel shows an index against the factor's physical level (its unit under the
    bottom row, the coded level -1 low / +1 high on top of the first row), the nominal
    level dotted; a row shares its y axis, in the index's unit, so that the factors'
    influence on an index compares at a glance. The rows are labelled directly (no legend).

    A row is one axes whose x axis lays the panels side by side: factor ``c`` (in the
    order of the design) spans ``[c (1 + g), c (1 + g) + 1]`` with ``g`` =
    :data:`OFAT_GAP`, its level mapped linearly from ``[low, high]``; the panels' frames
    and grid lines are drawn per panel. (Fifty-four axes of their own took most of the
    figure's drawing time.) Each row's axes has the ``gid`` ``"row:INDEX"``; each line's
    ``gid`` is ``"index:INDEX:FACTOR"``, its colour and style those of
    :data:`INDEX_STYLES`; a factor's label under the bottom row has the ``gid``
    ``"factor:FACTOR"``.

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
        One axes per index (``n_indexes``, top to bottom), then the first row's coded axis.

    Examples
    --------
    >>> d = FactorialDesign.from_mapping({"C_alpha": {"low": 10.0, "high": 14.0, "nominal": 12.0}})
    >>> of = pd.DataFrame({"factor": "C_alpha", "value": [10.0, 12.0, 14.0], "weave_area": [1.0, 2.0, 3.0],
    ...                    "weave_speed": [5.0, 5.5, 6.0]})
    >>> fig = plot_ofat(of, d)
    >>> ax = fig.axes[0]
    >>> ax.get_ylabel(), [t.get_text() for t in fig.axes[1].texts]
    ('weave_area\\n[1/s x m/s]', ['C_alpha [1/rad]'])
    >>> ax.get_lines()[0].get_xdata().tolist()  # the panel spans [0, 1]
    [0.0, 0.5, 1.0]
    >>> import matplotlib.pyplot as plt; plt.close(fig)
    """
    from matplotlib.collections import LineCollection, PolyCollection
    from matplotlib.ticker import FixedLocator

    plt = _pyplot()
    mpl = plt.matplotlib
    indexes = [i for i in INDEX_STYLES if i in ofat.columns]
    k, n = design.k, len(indexes)
    fig = plt.figure(figsize=(1.9 * k + 1.4, 1.55 * n + 1.4))
    # fixed margins (a constrained layout takes seconds), the rows spaced as subplots' hspace
    left, right, bottom, top, hspace = 0.07, 0.99, 0.07, 0.87, 0.18
    height = (top - bottom) / (n + hspace * (n - 1))
    start = [c * (1.0 + OFAT_GAP) for c in range(k)]  # each panel's left end on the row's x axis
    span = (0.0, start[-1] + 1.0)
    nominal = design.nominal()
    curves = []
    for f, x0 in zip(design.factors, start, strict=True):
        d = ofat[ofat["factor"] == f.name].sort_values("value")
        u = x0 + (d["value"].to_numpy(dtype=float) - f.low) / (f.high - f.low)
        curves.append((f, x0, u, d, x0 + (nominal[f.name] - f.low) / (f.high - f.low)))
    axes = []
    for r, index in enumerate(indexes):
        ax = fig.add_axes((left, top - height * (r + 1 + hspace * r), right - left, height), gid=f"row:{index}")
        axes.append(ax)
        colour, ls, _ = INDEX_STYLES[index]
        for f, _, u, d, _ in curves:
            ax.plot(u, d[index].to_numpy(dtype=float), color=colour, ls=ls, lw=1.5, gid=f"index:{index}:{f.name}")
        ax.set_xlim(span)
        ax.set_ylabel(f"{index}\n[{unit(index)}]", fontsize=8)
        ax.yaxis.set_tick_params(labelsize=7)
        for spine in ax.spines.values():
            spine.set_visible(False)
        x_data_y_axes = _x_data_y_axes(ax)
        # per panel: its frame, its nominal level (dotted) and the row's grid lines
        frames = [[(x0, 0.0), (x0 + 1.0, 0.0), (x0 + 1.0, 1.0), (x0, 1.0)] for x0 in start]
        ax.add_collection(PolyCollection(frames, transform=x_data_y_axes, facecolors="none",
                                         edgecolors=mpl.rcParams["axes.edgecolor"],
                                         linewidths=mpl.rcParams["axes.linewidth"], zorder=2.5, clip_on=False),
                          autolim=False)  # fmt: skip
        ax.add_collection(LineCollection([[(c[4], 0.0), (c[4], 1.0)] for c in curves], transform=x_data_y_axes,
                                         colors="0.6", linewidths=0.7, linestyles=":"), autolim=False)  # fmt: skip
        ax.set_ylim(ax.get_ylim())  # the data's limits, fixed
        _ticks_in_view(ax)
        locs = ax.yaxis.get_major_locator().locs
        ax.add_collection(LineCollection([[(x0, y), (x0 + 1.0, y)] for x0 in start for y in locs],
                                         colors=mpl.rcParams["grid.color"], linewidths=mpl.rcParams["grid.linewidth"],
                                         alpha=0.25, zorder=0.5), autolim=False)  # fmt: skip
        if r < n - 1:
            ax.xaxis.set_visible(False)
    # the bottom row: each factor's low, nominal and high level, and its name and unit
    ax = axes[-1]
    ticks = [x for _, x0, _, _, xn in curves for x in (x0, xn, x0 + 1.0)]
    ax.xaxis.set_major_locator(FixedLocator(ticks))
    labels = ax.set_xticklabels([f"{v:.4g}" for f, *_ in curves for v in (f.low, nominal[f.name], f.high)],
                                fontsize=7)  # fmt: skip
    for c in range(k):  # the end labels stay inside their panel
        labels[3 * c].set_horizontalalignment("left")
        labels[3 * c + 2].set_horizontalalignment("right")
    ax.xaxis.set_tick_params(gridOn=True, grid_alpha=0.25)
    x_data_y_axes = _x_data_y_axes(ax)
    for f, x0, *_ in curves:
        ax.annotate(f"{f.name} [{unit(f.name)}]", (x0 + 0.5, 0.0), xycoords=x_data_y_axes, xytext=(0.0, -19.0),
                    textcoords="offset points", ha="center", va="top", fontsize=8, gid=f"factor:{f.name}")  # fmt: skip
    # the first row's top: the coded level, -1 at low, 0 between, +1 at high
    coded = axes[0].secondary_xaxis("top")
    coded.set_xticks([x0 + q for x0 in start for q in (0.0, 0.5, 1.0)],
                     ["\N{MINUS SIGN}1", "0", "1"] * k, fontsize=7)  # fmt: skip
    coded.spines["top"].set_visible(False)
    for f, x0, *_ in curves:
        axes[0].annotate(f"{f.name} coded", (x0 + 0.5, 1.0), xycoords=_x_data_y_axes(axes[0]), xytext=(0.0, 13.0),
                         textcoords="offset points", ha="center", va="bottom", fontsize=7)  # fmt: skip
    if title:
        fig.suptitle(f"{title}\n(dotted: nominal level; each row shares its axis)", fontsize=10)
    return fig


def _ticks_in_view(ax: Any) -> None:
    """Fix both major locators of ``ax`` to the ticks its limits show (call once the
    limits are final). A locator also returns a tick beyond each limit, which is never
    drawn, but every tick is an object of five artists built at each draw: for a figure
    of several panels, that was a third of the drawing time."""
    from matplotlib.ticker import FixedLocator

    for axis, (lo, hi) in ((ax.xaxis, ax.get_xlim()), (ax.yaxis, ax.get_ylim())):
        lo, hi = sorted((lo, hi))
        tol = 1e-10 * (hi - lo)  # the tolerance of matplotlib's own test for a tick in view
        axis.set_major_locator(FixedLocator([v for v in axis.get_major_locator()() if lo - tol <= v <= hi + tol]))


def _x_data_y_axes(ax: Any) -> Any:
    """The transform of ``ax``'s data x and axes y (a blended transform)."""
    from matplotlib.transforms import blended_transform_factory

    return blended_transform_factory(ax.transData, ax.transAxes)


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
    plt = _pyplot()
    a = effects.abs().sort_values()
    m = len(a)
    # the standard normal quantiles (Wichura's AS 241, to about 1e-16 of scipy's ndtri): no
    # scipy in the figure workers, which import nothing once forked
    normal = NormalDist()
    q = np.array([normal.inv_cdf(p) for p in (0.5 + 0.5 * (np.arange(1, m + 1) - 0.5) / m).tolist()])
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


def plot_half_normal_grid(effects: pd.DataFrame, indexes: list[str], title: str = "",
                          margins: dict[str, Lenth] | None = None) -> Any:  # fmt: skip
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
    margins : dict of str to Lenth, optional
        Lenth's margins of each index's effects, as computed already (the study's figure
        workers get them, so that they need no scipy); None: computed here by
        :func:`bikestab.studies.doe.lenth_margins`.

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
    plt = _pyplot()
    cols = min(3, len(indexes))
    rows = int(np.ceil(len(indexes) / cols))
    fig, axes = plt.subplots(rows, cols, figsize=(14, 3.75 * rows), squeeze=False)
    top = 1.0 - 0.6 / (3.75 * rows)  # room for the suptitle
    fig.subplots_adjust(left=0.045, right=0.99, bottom=0.6 / (3.75 * rows), top=top, wspace=0.2,
                        hspace=0.35)  # fmt: skip
    main = set(effects.index[effects["order"] == 1])
    margins = margins if margins is not None else lenth_margins(effects, indexes)
    for ax, index in zip(axes.ravel(), indexes, strict=False):
        e = effects[index].dropna()
        plot_half_normal(e, margins[index], title=index, ax=ax, main_terms=main, unit=unit(index))
        _ticks_in_view(ax)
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
