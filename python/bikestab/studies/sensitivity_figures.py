"""Figures of the sensitivity studies: S1/ST bars with their bootstrap intervals, the
convergence check (N/2 against N base samples), Morris's mu*-sigma bars, and the
side-by-side comparison with the factorial's main-effect shares."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from bikestab._mpl import save_png
from bikestab.plots import _pyplot

LABELS = {"weave_speed": "weave speed", "capsize_speed": "capsize speed", "wobble_speed": "wobble speed",
          "weave_area": "weave area", "capsize_area": "capsize area", "wobble_area": "wobble area",
          "self_stability_area": "self-stability area", "self_stability_range": "self-stable range"}  # fmt: skip
#: Bar colours of first- and total-order indices (neutral greys and blue; no mode colours).
S1_COLOUR, ST_COLOUR = "0.35", "#0072B2"


def save(fig: Any, path: str | Path) -> Path:
    """Save a figure as a PNG file (150 dpi, :func:`bikestab._mpl.save_png`) and close it.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
    path : str or pathlib.Path
        The PNG file written (whatever its suffix).

    Returns
    -------
    pathlib.Path

    Examples
    --------
    >>> import tempfile
    >>> plt = _pyplot()
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     save(plt.figure(), Path(tmp) / "f.png").name
    'f.png'
    """
    p = Path(path)
    save_png(fig, p, dpi=150)
    _pyplot().close(fig)
    return p


def _grid(n: int) -> tuple[Any, Any]:
    plt = _pyplot()
    cols = min(n, 3)
    rows = -(-n // cols)
    fig, axes = plt.subplots(rows, cols, figsize=(4.2 * cols, 3.0 * rows), squeeze=False)
    for ax in axes.ravel()[n:]:
        ax.set_visible(False)
    return fig, axes.ravel()


def sobol_bars(result: Any) -> Any:
    """S1 and ST of every factor with their bootstrap intervals, one panel per output.

    Parameters
    ----------
    result : SensitivityResult
        A Sobol' study (:func:`bikestab.studies.sensitivity.sobol`).

    Returns
    -------
    matplotlib.figure.Figure

    Examples
    --------
    >>> from bikestab.studies.sensitivity import sobol
    >>> r = sobol("benchmark", {"c": {"low": 0.07, "high": 0.09}, "mB": {"low": 80, "high": 90}}, n=8,
    ...           outputs=["weave_speed"], progress=False)
    >>> fig = sobol_bars(r)
    >>> fig.axes[0].get_title()
    'weave speed'
    >>> _pyplot().close(fig)
    """
    outs = list(dict.fromkeys(result.indices.index.get_level_values(0)))
    fig, axes = _grid(len(outs))
    for ax, o in zip(axes, outs, strict=False):
        t = result.indices.loc[o]
        x = np.arange(len(t))
        ax.bar(x - 0.2, t["S1"], 0.4, yerr=t["S1_conf"], color=S1_COLOUR, capsize=2, label="S1 (first order)")
        ax.bar(x + 0.2, t["ST"], 0.4, yerr=t["ST_conf"], color=ST_COLOUR, capsize=2, label="ST (total)")
        ax.set_xticks(x, list(t.index), rotation=60, fontsize=7)
        ax.set_ylim(-0.05, 1.05)
        ax.axhline(0.0, color="0.5", lw=0.6)
        ax.set_title(LABELS.get(o, o))
        ax.set_ylabel("Sobol' index")
    axes[0].legend(fontsize=7, loc="upper right")
    m = result.meta
    fig.suptitle(f"Sobol' indices, {m['model']} model, N = {m['n']} ({m['runs']} runs), "
                 f"{100 * m['conf_level']:g} % bootstrap intervals", fontsize=9)  # fmt: skip
    fig.tight_layout()
    return fig


def convergence(result: Any) -> Any:
    """Indices from the first N/2 base samples against all N: points on the diagonal have
    converged.

    Parameters
    ----------
    result : SensitivityResult
        A Sobol' study.

    Returns
    -------
    matplotlib.figure.Figure

    Examples
    --------
    >>> from bikestab.studies.sensitivity import sobol
    >>> r = sobol("benchmark", {"c": {"low": 0.07, "high": 0.09}, "mB": {"low": 80, "high": 90}}, n=8,
    ...           outputs=["weave_speed"], progress=False)
    >>> fig = convergence(r)
    >>> fig.axes[0].get_xlabel()
    'index from N = 4'
    >>> _pyplot().close(fig)
    """
    plt = _pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(8, 3.8))
    t = result.indices
    n = result.meta["n"]
    for ax, (k, colour) in zip(axes, (("S1", S1_COLOUR), ("ST", ST_COLOUR)), strict=True):
        ax.errorbar(t[f"{k}_half"], t[k], yerr=t[f"{k}_conf"], fmt="o", ms=3, color=colour, lw=0.8)
        ax.plot([-0.1, 1.05], [-0.1, 1.05], color="0.6", lw=0.8, ls="--")
        ax.set_xlabel(f"index from N = {n // 2}")
        ax.set_ylabel(f"index from N = {n}")
        ax.set_title(f"{k}: every output and factor", fontsize=9)
        dev = np.nanmax(np.abs(t[f"{k}_half"] - t[k])) if len(t) else np.nan
        ax.text(0.02, 0.92, f"max |change| {dev:.3f}", transform=ax.transAxes, fontsize=8)
    fig.tight_layout()
    return fig


def morris_bars(result: Any) -> Any:
    """Morris ``mu*`` (with interval) and ``sigma`` per factor, one panel per output,
    factors sorted by ``mu*`` of the self-stability area (else of the first output).

    Parameters
    ----------
    result : SensitivityResult
        A Morris study (:func:`bikestab.studies.sensitivity.morris`).

    Returns
    -------
    matplotlib.figure.Figure

    Examples
    --------
    >>> from bikestab.studies.sensitivity import morris
    >>> r = morris("benchmark", {"c": {"low": 0.07, "high": 0.09}}, trajectories=2, outputs=["weave_speed"],
    ...            progress=False)
    >>> fig = morris_bars(r)
    >>> fig.axes[0].get_title()
    'weave speed'
    >>> _pyplot().close(fig)
    """
    plt = _pyplot()
    outs = list(dict.fromkeys(result.indices.index.get_level_values(0)))
    k = len(result.factors)
    fig, axes = plt.subplots(1, len(outs), figsize=(2.6 * len(outs) + 1.0, 0.16 * k + 1.6), squeeze=False)
    key = "self_stability_area" if "self_stability_area" in outs else outs[0]
    order = result.indices.loc[key]["mu_star"].sort_values().index
    for ax, o in zip(axes[0], outs, strict=True):
        t = result.indices.loc[o].loc[order]
        y = np.arange(len(t))
        ax.barh(y + 0.2, t["mu_star"], 0.4, xerr=t["mu_star_conf"], color=ST_COLOUR, label="mu*", capsize=1.5)
        ax.barh(y - 0.2, t["sigma"], 0.4, color=S1_COLOUR, label="sigma")
        ax.set_yticks(y, list(t.index) if o == outs[0] else [""] * len(t), fontsize=6)
        ax.set_title(LABELS.get(o, o), fontsize=9)
        ax.tick_params(axis="x", labelsize=7)
    axes[0][0].legend(fontsize=7, loc="lower right")
    m = result.meta
    fig.suptitle(f"Morris screening, {k} factors, {m['n']} trajectories ({m['runs']} runs); output units",
                 fontsize=9)  # fmt: skip
    fig.tight_layout()
    return fig


def factorial_shares(analysis: Any, outputs: list[str]) -> pd.DataFrame:
    """Main-effect shares of the factorial: each factor's sum of squares over the total
    (all 2^k - 1 terms), per output.

    Parameters
    ----------
    analysis : FactorialAnalysis
        Of :func:`bikestab.studies.factorial.run_factorial`.
    outputs : list of str

    Returns
    -------
    pandas.DataFrame
        Factors x outputs.

    Examples
    --------
    >>> from bikestab import Bicycle
    >>> from bikestab.studies.doe import FactorialDesign
    >>> from bikestab.studies.factorial import run_factorial
    >>> d = FactorialDesign.from_mapping({"C_alpha": {"low": 10.0, "high": 14.0}, "k_beta": {"low": 2100.0,
    ...                                   "high": 3500.0}})
    >>> s = run_factorial([Bicycle.benchmark()], d, speeds=(0.5, 10.0), ofat_levels=2)
    >>> factorial_shares(s.analyses["benchmark"], ["weave_speed"]).round(2)["weave_speed"].tolist()
    [0.3, 0.7]
    """
    ss = analysis.sum_squares
    main = ss[ss["order"] == 1]
    out = {o: main[o].to_numpy(dtype=float) / ss[o].to_numpy(dtype=float).sum() for o in outputs}
    names = list(main.index)
    return pd.DataFrame(out, index=names)


def comparison(sobol_results: dict[str, Any], factorials: dict[str, Any], outputs: list[str]) -> Any:
    """Sobol' S1 against the factorial's main-effect shares, per bicycle and output.

    Parameters
    ----------
    sobol_results : dict of str to SensitivityResult
        Bicycle -> Sobol' study of the factorial's factors.
    factorials : dict of str to FactorialAnalysis
        Bicycle -> factorial analysis.
    outputs : list of str

    Returns
    -------
    matplotlib.figure.Figure

    Examples
    --------
    >>> callable(comparison)
    True
    """
    plt = _pyplot()
    bikes = list(sobol_results)
    fig, axes = plt.subplots(len(bikes), len(outputs), figsize=(4.4 * len(outputs), 3.0 * len(bikes)), squeeze=False)
    for i, b in enumerate(bikes):
        shares = factorial_shares(factorials[b], outputs)
        for j, o in enumerate(outputs):
            ax = axes[i][j]
            t = sobol_results[b].indices.loc[o].loc[shares.index]
            x = np.arange(len(t))
            ax.bar(x - 0.2, t["S1"], 0.4, yerr=t["S1_conf"], color=S1_COLOUR, capsize=2, label="Sobol' S1")
            ax.bar(x + 0.2, shares[o], 0.4, color=ST_COLOUR, label="factorial main-effect share")
            ax.set_xticks(x, list(t.index), rotation=60, fontsize=7)
            ax.set_ylim(-0.05, 1.05)
            ax.set_title(f"{b}: {LABELS.get(o, o)}", fontsize=9)
    axes[0][0].legend(fontsize=7)
    fig.tight_layout()
    return fig


def docs_figures(studies: dict[str, Any], folder: Path) -> list[Path]:
    """The figures of docs/uncertainty.md from the pickled studies of
    ``tools/uncertainty_docs.py compute``.

    Parameters
    ----------
    studies : dict
        ``sobol_<bike>``, ``factorial`` and ``morris``.
    folder : pathlib.Path

    Returns
    -------
    list of pathlib.Path

    Examples
    --------
    >>> callable(docs_figures)
    True
    """
    folder.mkdir(parents=True, exist_ok=True)
    out = []
    for b in ("benchmark", "pista_rider"):
        r = studies[f"sobol_{b}"]
        out.append(save(sobol_bars(r), folder / f"uncertainty_sobol_{b}.png"))
        out.append(save(convergence(r), folder / f"uncertainty_sobol_convergence_{b}.png"))
    sob = {b: studies[f"sobol_{b}"] for b in ("benchmark", "pista_rider")}
    fig = comparison(sob, studies["factorial"], ["self_stability_area", "wobble_area"])
    out.append(save(fig, folder / "uncertainty_sobol_vs_factorial.png"))
    out.append(save(morris_bars(studies["morris"]), folder / "uncertainty_morris.png"))
    if "bands" in studies:
        from bikestab.plots import plot_eigenvalues
        from bikestab.whipple import Whipple

        b = studies["bands"]
        model = Whipple(studies["bands_bike"])
        cs = model.critical_speeds(0.0, 10.0)
        marks = {"weave": cs.weave_speed, "capsize": cs.capsize_speed}
        fig, axes = _pyplot().subplots(1, 2, figsize=(12, 4.5))
        for ax, title in zip(axes, ("Pista with rider, measured +/- (Whipple)", "zoom: the bands at 2 std"),
                             strict=True):  # fmt: skip
            plot_eigenvalues(b.speeds, model.eigenvalues(b.speeds), marks, title=title, ax=ax, uncertainty=b)
        axes[1].set_xlim(3.0, 9.0)
        axes[1].set_ylim(-3.5, 2.5)
        axes[1].get_legend().remove()
        out.append(save(fig, folder / "uncertainty_eig_bands.png"))
    return out
