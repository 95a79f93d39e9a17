"""The tables and the text of the factorial study's report: the factor table, Lenth's
significance screen of the effects, the 0/1 responses as proportions, the Whipple
baseline, a "what next" paragraph drawn from the results, and the codebook of every
column of every CSV the study writes (units from :mod:`bikestab.quantities`).

Every function takes a ``FactorialStudy`` (:mod:`bikestab.studies.factorial`) or its
parts and returns plain tables or lines; :func:`bikestab.studies.factorial.write_report`
and ``write_outputs`` write them.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np
import pandas as pd

from bikestab.quantities import AREA_UNIT, INDEX_MEANINGS, MODE_MEANINGS, PARAMETER_MEANINGS, unit
from bikestab.studies.doe import FactorialAnalysis, FactorialDesign, lenth

if TYPE_CHECKING:
    from bikestab.studies.factorial import FactorialStudy

__all__ = ["BINARY", "baseline_lines", "codebook", "factor_table", "proportions", "screen", "significant",
           "what_next"]  # fmt: skip

#: The 0/1 responses: summarised as proportions, never given an ANOVA share or a t screen.
BINARY: tuple[str, ...] = ("wobble_unstable",)

#: Where the bundled factor levels come from.
DORIA_SOURCE = "Doria & Roa 2017, doi:10.1080/00423114.2017.1403032, Table 4"


def factor_table(design: FactorialDesign, source: str = DORIA_SOURCE) -> pd.DataFrame:
    """The factors with their levels, units, meanings and source.

    Parameters
    ----------
    design : FactorialDesign
        The design.
    source : str, default :data:`DORIA_SOURCE`
        Where the levels come from (one source for all factors).

    Returns
    -------
    pandas.DataFrame
        One row per factor in design order: ``factor``, ``unit``, ``meaning``, ``low``,
        ``nominal``, ``high`` [the factor's unit], ``source``.

    Examples
    --------
    >>> d = FactorialDesign.from_mapping({"k_beta": {"low": 2100.0, "high": 3500.0, "nominal": 2800.0}})
    >>> r = factor_table(d).iloc[0]
    >>> r["factor"], r["unit"], float(r["low"]), float(r["nominal"]), float(r["high"])
    ('k_beta', 'N m/rad', 2100.0, 2800.0, 3500.0)
    """
    nominal = design.nominal()
    return pd.DataFrame(
        {
            "factor": design.names,
            "unit": [unit(n) for n in design.names],
            "meaning": [PARAMETER_MEANINGS.get(n, "") for n in design.names],
            "low": [f.low for f in design.factors],
            "nominal": [nominal[n] for n in design.names],
            "high": [f.high for f in design.factors],
            "source": source,
        }
    )


def screen(analysis: FactorialAnalysis, indexes: list[str]) -> pd.DataFrame:
    """Lenth's screen of every continuous index: PSE, ME, SME and how many effects pass.

    Parameters
    ----------
    analysis : FactorialAnalysis
        Effects of one bicycle's runs.
    indexes : list of str
        The continuous indexes (the binary ones of :data:`BINARY` are skipped).

    Returns
    -------
    pandas.DataFrame
        One row per index: ``index``, ``unit``, ``pse``, ``me``, ``sme`` [index unit],
        ``dof``, ``n_effects``, ``n_above_me``, ``n_above_sme``.

    Examples
    --------
    >>> d = FactorialDesign.from_mapping({"c": {"low": 0.06, "high": 0.1}, "k_beta": {"low": 2100, "high": 3500},
    ...                                   "h_beta": {"low": 0.2, "high": 0.4}})
    >>> from bikestab.studies.doe import analyse
    >>> a = analyse(d, {"weave_speed": [1.0, 3.0, 2.0, 6.0, 1.1, 3.0, 2.1, 6.2]})
    >>> screen(a, ["weave_speed"])[["index", "n_effects", "n_above_sme"]].values.tolist()
    [['weave_speed', 7, 3]]
    """
    rows = []
    for index in indexes:
        if index in BINARY:
            continue
        e = analysis.effects[index].dropna().to_numpy()
        r = lenth(e)
        rows.append({"index": index, "unit": unit(index), "pse": r.pse, "me": r.me, "sme": r.sme, "dof": r.dof,
                     "n_effects": r.m, "n_above_me": int(np.sum(np.abs(e) > r.me)),
                     "n_above_sme": int(np.sum(np.abs(e) > r.sme))})  # fmt: skip
    return pd.DataFrame(rows)


def significant(analysis: FactorialAnalysis, index: str, limit: float, k: int = 5) -> list[tuple[str, float]]:
    """The ``k`` largest effects above ``limit`` in magnitude, signed.

    Parameters
    ----------
    analysis : FactorialAnalysis
        The effects.
    index : str
        The response.
    limit : float
        E.g. Lenth's SME [index unit].
    k : int, default 5
        At most this many.

    Returns
    -------
    list of (str, float)
        ``(term, effect)``, largest first.

    Examples
    --------
    >>> from bikestab.studies.doe import analyse
    >>> d = FactorialDesign.from_mapping({"c": {"low": 0.06, "high": 0.1}, "k_beta": {"low": 2100, "high": 3500}})
    >>> significant(analyse(d, {"y": [1.0, 3.0, 2.0, 6.0]}), "y", 1.5)
    [('c', 3.0), ('k_beta', 2.0)]
    """
    col = analysis.effects[index].dropna()
    col = col[col.abs() > limit]
    return [(str(t), float(col[t])) for t in col.abs().sort_values(ascending=False).index[:k]]


def proportions(runs: pd.DataFrame, design: FactorialDesign, response: str = "wobble_unstable") -> pd.DataFrame:
    """A 0/1 response as proportions: overall and at each factor's low and high level.

    Parameters
    ----------
    runs : pandas.DataFrame
        One bicycle's rows of ``FactorialStudy.runs``.
    design : FactorialDesign
        The design (factor columns of ``runs``).
    response : str, default "wobble_unstable"
        The 0/1 column.

    Returns
    -------
    pandas.DataFrame
        Rows ``all`` and one per factor: ``factor``, ``runs_low``, ``yes_low``,
        ``proportion_low``, ``runs_high``, ``yes_high``, ``proportion_high`` [-] (for
        ``all``: the whole design in the ``_low`` columns, NaN in the others).

    Examples
    --------
    >>> d = FactorialDesign.from_mapping({"c": {"low": 0.06, "high": 0.1}})
    >>> r = pd.DataFrame({"c": [0.06, 0.1, 0.06, 0.1], "wobble_unstable": [0, 1, 0, 1]})
    >>> proportions(r, d)[["factor", "proportion_low", "proportion_high"]].values.tolist()
    [['all', 0.5, nan], ['c', 0.0, 1.0]]
    """
    y = runs[response].to_numpy(dtype=float)
    rows = [{"factor": "all", "runs_low": len(y), "yes_low": int(np.nansum(y)), "proportion_low": float(np.nanmean(y)),
             "runs_high": np.nan, "yes_high": np.nan, "proportion_high": np.nan}]  # fmt: skip
    for f in design.factors:
        lo, hi = y[runs[f.name].to_numpy() == f.low], y[runs[f.name].to_numpy() == f.high]
        rows.append({"factor": f.name, "runs_low": len(lo), "yes_low": int(np.nansum(lo)),
                     "proportion_low": float(np.nanmean(lo)) if len(lo) else np.nan, "runs_high": len(hi),
                     "yes_high": int(np.nansum(hi)),
                     "proportion_high": float(np.nanmean(hi)) if len(hi) else np.nan})  # fmt: skip
    return pd.DataFrame(rows)


def baseline_lines(baseline: dict[str, Any]) -> list[str]:
    """Markdown lines of one bicycle's baselines (Whipple model and the nominal levels).

    Parameters
    ----------
    baseline : dict
        ``{model label: {"weave_speed", "capsize_speed" [m/s], "self_stable" [(a, b), ...]
        m/s, "weave_area", "capsize_area", "wobble_area", "self_stability_area"
        [1/s x m/s] (None: no such mode)}}``.

    Returns
    -------
    list of str
        One bullet per model.

    Examples
    --------
    >>> b = {"Whipple": {"weave_speed": 4.29, "capsize_speed": 6.02, "self_stable": [(4.29, 6.02)],
    ...      "weave_area": 120.3, "capsize_area": 12.2, "wobble_area": None, "self_stability_area": 0.36}}
    >>> baseline_lines(b)[0][:60]
    '- Whipple: weave speed 4.290 m/s, capsize speed 6.020 m/s, s'
    """
    out = []
    for label, b in baseline.items():
        stable = ", ".join(f"{a:.3f}-{c:.3f}" for a, c in b["self_stable"]) or "none"
        areas = ", ".join(f"{k} {b[k]:.4g}" for k in ("weave_area", "capsize_area", "wobble_area",
                                                      "self_stability_area") if b.get(k) is not None)  # fmt: skip
        speeds = ", ".join(f"{name} speed {b[key]:.3f} m/s" if np.isfinite(b[key]) else f"no {name} speed in the range"
                           for name, key in (("weave", "weave_speed"), ("capsize", "capsize_speed")))  # fmt: skip
        out.append(f"- {label}: {speeds}, self-stable {stable} m/s; areas [{AREA_UNIT}]: {areas}")
    return out


def what_next(study: FactorialStudy, screens: dict[str, pd.DataFrame]) -> list[str]:
    """A "what next" paragraph per bicycle, drawn from the results.

    For each bicycle: the factors that dominate (the main effects above Lenth's SME that
    come first in most indexes), whether the wobble becomes unstable and under which
    levels (the factors whose proportions differ most between low and high), and the
    interactions that are not negligible.

    Parameters
    ----------
    study : FactorialStudy
        The study.
    screens : dict of str to pandas.DataFrame
        Bicycle -> :func:`screen` of its analysis.

    Returns
    -------
    list of str
        Markdown lines.

    Examples
    --------
    >>> from bikestab import Bicycle
    >>> from bikestab.studies.factorial import run_factorial
    >>> design = FactorialDesign.from_mapping({"C_alpha": {"low": 10.0, "high": 14.0},
    ...                                        "k_beta": {"low": 2100.0, "high": 3500.0}})
    >>> st = run_factorial([Bicycle.benchmark()], design, speeds=(0.5, 10.0), ofat_levels=3)
    >>> what_next(st, {"benchmark": screen(st.analyses["benchmark"], ["weave_speed"])})[0][:30]
    '- **benchmark**: the factors t'
    """
    lines = []
    for bike, a in study.analyses.items():
        sc = screens[bike].set_index("index")
        votes: dict[str, float] = {}
        for index, row in sc.iterrows():
            mains = a.effects.loc[a.effects["order"] == 1, index].dropna()
            total = float(mains.abs().sum()) or 1.0
            for t, v in mains.items():
                if abs(v) > row["sme"]:
                    votes[str(t)] = votes.get(str(t), 0.0) + abs(float(v)) / total
        top = [t for t, _ in sorted(votes.items(), key=lambda kv: -kv[1])[:3]]
        text = f"- **{bike}**: the factors that dominate the indexes are {', '.join(top) or 'none'}"
        text += "; measure or specify them first. "
        runs = study.runs[study.runs["bike"] == bike]
        p = proportions(runs, study.design)
        n_yes, n = int(p.iloc[0]["yes_low"]), int(p.iloc[0]["runs_low"])
        if n_yes:
            diff = (p.iloc[1:]["proportion_high"] - p.iloc[1:]["proportion_low"]).to_numpy()
            big = np.abs(diff)
            order = [i for i in np.argsort(-big, kind="stable") if big[i] >= 0.8 * big.max()][:5]
            drivers = [f"{p.iloc[1 + i]['factor']} {'high' if diff[i] > 0 else 'low'} "
                       f"({p.iloc[1 + i]['proportion_low']:.0%} unstable at low, "
                       f"{p.iloc[1 + i]['proportion_high']:.0%} at high)" for i in order]  # fmt: skip
            text += (f"The wobble becomes unstable in {n_yes} of {n} runs, mostly with {'; '.join(drivers)}: "
                     "check those corners with a finer grid (`bikestab study grid`) or a steering damper "
                     "(`c_delta`). ")  # fmt: skip
        else:
            text += f"The wobble stays stable in all {n} runs. "
        inter = []
        for index, row in sc.iterrows():
            mask = (a.effects["order"] >= 2) & (a.effects[index].abs() > row["sme"])
            biggest = a.effects.loc[mask, index].abs()
            main_max = float(a.effects.loc[a.effects["order"] == 1, index].abs().max())
            if len(biggest) and float(biggest.max()) > 0.25 * main_max:
                inter.append(f"{index} ({biggest.idxmax()})")
        if inter:
            text += ("Interactions as large as a quarter of the largest main effect appear in "
                     f"{', '.join(inter)}: vary those factors together, not one at a time.")  # fmt: skip
        else:
            text += ("No interaction reaches a quarter of the largest main effect: the one-factor curves are "
                     "a fair guide.")
        lines.append(text)
    return lines


def codebook(factors: list[str]) -> pd.DataFrame:
    """Every column of every CSV the factorial study writes, with its unit and meaning.

    Parameters
    ----------
    factors : list of str
        The factor names (columns of ``runs.csv``).

    Returns
    -------
    pandas.DataFrame
        Columns ``file``, ``column``, ``unit``, ``meaning``.

    Examples
    --------
    >>> cb = codebook(["k_beta"])
    >>> cb[(cb.file == "runs.csv") & (cb.column == "k_beta")]["unit"].item()
    'N m/rad'
    >>> cb[(cb.file == "critical_speeds.csv") & (cb.column == "mode=other")]["meaning"].item()[:25]
    'a tracked curve that matc'
    """
    rows: list[tuple[str, str, str, str]] = []
    index_cols = [(i, unit(i), INDEX_MEANINGS[i]) for i in INDEX_MEANINGS]
    fac = [(f, unit(f), f"factor level: {PARAMETER_MEANINGS.get(f, f)}") for f in factors]
    rows += [("runs.csv", "run", "-", "run number in Yates standard order (bit j set: factor j at its high level)"),
             ("runs.csv", "bike", "-", "bicycle name")]  # fmt: skip
    rows += [("runs.csv", *f) for f in fac] + [("runs.csv", *i) for i in index_cols]
    rows += [("runs.csv", "tolerance", "-", "largest relative error estimate of the run's areas"),
             ("runs.csv", "n_solves", "-", "eigenvalue solves the run's indexes took"),
             ("runs.csv", "error", "-", "why the run failed (only present when one did; its indexes are empty)")]
    rows += [("critical_speeds.csv", "bike", "-", "bicycle name"), ("critical_speeds.csv", "run", "-", "run number"),
             ("critical_speeds.csv", "mode", "-", "mode label of the curve (see the mode=... rows)"),
             ("critical_speeds.csv", "speed", "m/s", "speed of the event"),
             ("critical_speeds.csv", "direction", "-",
              "stabilises / destabilises (the real part crosses zero going down / up with speed), "
              "real_to_complex / complex_to_real (two real roots join into an oscillation, or split)")]  # fmt: skip
    rows += [("critical_speeds.csv", f"mode={m}", "-", text) for m, text in MODE_MEANINGS.items()]
    for name, what in (("effects.csv", "effect: mean at the high level minus mean at the low level"),
                       ("correlations.csv", "Pearson r of the factor's coded level with the index [-]"),
                       ("ofat.csv", "index with one factor at value, the others nominal")):  # fmt: skip
        rows += [(name, "bike", "-", "bicycle name")]
        if name == "effects.csv":
            rows += [(name, "term", "-", "main effect (a factor) or interaction (factors joined by :)"),
                     (name, "order", "-", "number of factors in the term")]  # fmt: skip
        if name == "correlations.csv":
            rows += [(name, "factor", "-", "factor name")]
        if name == "ofat.csv":
            rows += [(name, "factor", "-", "the factor varied"),
                     (name, "value", "factor's unit", "its level (units in factors.csv)")]  # fmt: skip
        rows += [(name, i, "-" if name == "correlations.csv" else u, f"{what}: {m}") for i, u, m in index_cols]
    rows += [("anova.csv", "bike", "-", "bicycle name"),
             ("anova.csv", "source", "-", "main effects / interactions / total sums of squares of the saturated "
              "model, and the main effects' share of the total"),
             ("anova.csv", "df", "-", "degrees of freedom")]  # fmt: skip
    rows += [("anova.csv", i, f"({u})^2; share [-]", f"sum of squares of {i}") for i, u, _ in index_cols
             if i not in BINARY]  # fmt: skip
    rows += [("factors.csv", "factor", "-", "factor name"), ("factors.csv", "unit", "-", "unit of its levels"),
             ("factors.csv", "meaning", "-", "what it is"), ("factors.csv", "low", "factor's unit", "level coded -1"),
             ("factors.csv", "nominal", "factor's unit", "nominal level (the one-factor curves' centre)"),
             ("factors.csv", "high", "factor's unit", "level coded +1"),
             ("factors.csv", "source", "-", "where the levels come from")]  # fmt: skip
    rows += [("screen.csv", "bike", "-", "bicycle name"), ("screen.csv", "index", "-", "the index screened"),
             ("screen.csv", "unit", "-", "its unit"),
             ("screen.csv", "pse", "index unit", "Lenth's pseudo standard error of the effects"),
             ("screen.csv", "me", "index unit", "margin of error t(0.975, d) PSE"),
             ("screen.csv", "sme", "index unit", "simultaneous margin of error t(gamma, d) PSE"),
             ("screen.csv", "dof", "-", "d = number of effects / 3"),
             ("screen.csv", "n_effects", "-", "effects screened"),
             ("screen.csv", "n_above_me", "-", "effects larger than ME"),
             ("screen.csv", "n_above_sme", "-", "effects larger than SME")]  # fmt: skip
    rows += [("wobble_unstable.csv", "bike", "-", "bicycle name"),
             ("wobble_unstable.csv", "factor", "-", "factor (all: the whole design, in the _low columns)"),
             ("wobble_unstable.csv", "runs_low", "-", "runs at the factor's low level"),
             ("wobble_unstable.csv", "yes_low", "-", "of them with an unstable wobble"),
             ("wobble_unstable.csv", "proportion_low", "-", "their proportion"),
             ("wobble_unstable.csv", "runs_high", "-", "runs at the high level"),
             ("wobble_unstable.csv", "yes_high", "-", "of them with an unstable wobble"),
             ("wobble_unstable.csv", "proportion_high", "-", "their proportion")]  # fmt: skip
    rows += [("baseline.csv", "bike", "-", "bicycle name"),
             ("baseline.csv", "model", "-", "Whipple (no tyres) or the study's model at the nominal levels"),
             ("baseline.csv", "weave_speed", "m/s", "lowest speed where the weave becomes stable"),
             ("baseline.csv", "capsize_speed", "m/s", "speed where the capsize becomes unstable"),
             ("baseline.csv", "self_stable_from", "m/s", "start of the first self-stable interval"),
             ("baseline.csv", "self_stable_to", "m/s", "end of the first self-stable interval")]  # fmt: skip
    rows += [("baseline.csv", i, AREA_UNIT, INDEX_MEANINGS[i]) for i in ("weave_area", "capsize_area",
                                                                          "wobble_area", "self_stability_area")]
    return pd.DataFrame(rows, columns=["file", "column", "unit", "meaning"])
