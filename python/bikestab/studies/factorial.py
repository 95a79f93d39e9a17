"""The factorial study of tyre and compliance properties (Doria & Roa 2017 style).

For each bicycle, every run of a 2^k full factorial (factors in the order of the factor
file, Yates standard order) is evaluated with the extended model over a speed range:
all stability indexes, the critical speeds and whether wobble is ever unstable. The runs
are analysed by :mod:`bikestab.studies.doe` (effects by the Walsh-Hadamard transform, saturated
ANOVA, correlations). One-factor-at-a-time curves sweep each factor between its levels
with the others at their nominal values.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd

from bikestab import _core
from bikestab.bicycle import Bicycle
from bikestab.kinds import TYRE_KINDS, check_kind
from bikestab.studies.batch import evaluate_points, parameter_arrays
from bikestab.studies.doe import FactorialAnalysis, FactorialDesign, analyse
from bikestab.tyres import COMPLIANCE_NAMES, TYRE_NAMES, Compliance, Tyre
from bikestab.vehicle import Vehicle

#: The model kinds of the factorial study (its factors are tyre and compliance properties).
FACTORIAL_KINDS = TYRE_KINDS

#: The index fields of every run, in report order.
INDEX_FIELDS: tuple[str, ...] = _core.STUDY_INDEX_COLUMNS


@dataclass(frozen=True)
class FactorialStudy:
    """Results of a factorial study (:func:`run_factorial`).

    One row per (bike, run), the critical speeds in long format, and per bicycle the
    factorial analysis and the one-factor-at-a-time curves (the study of Doria & Roa 2017,
    doi:10.1080/00423114.2017.1403032).

    Attributes
    ----------
    design : FactorialDesign
        The design evaluated (2^k runs in Yates order).
    runs : pandas.DataFrame
        One row per (bike, run): ``run``, ``bike``, one column per factor (its physical
        level), the index fields :data:`INDEX_FIELDS` (speeds [m/s], areas [1/s * m/s],
        ``wobble_unstable`` 0/1), ``tolerance``, ``n_solves`` and ``error`` (empty if the run
        succeeded).
    critical_speeds : pandas.DataFrame
        One row per critical speed: ``bike``, ``run``, ``mode`` (weave, capsize, wobble),
        ``speed`` [m/s] and ``direction`` (e.g. ``stabilises``, ``real_to_complex``).
    analyses : dict of str to FactorialAnalysis
        Bicycle name -> effects, ANOVA and correlations of the index fields.
    ofat : pandas.DataFrame
        One-factor-at-a-time curves: ``bike``, ``factor``, ``value`` (physical level) and
        the index fields, ``ofat_levels`` rows per factor and bicycle.
    v_min, v_max : float
        Speed range of the indexes [m/s].
    meta : dict of str to float
        Wall-clock seconds of the stages of :func:`run_factorial`: ``seconds_runs`` (the
        indexes of every run), ``seconds_analysis`` (effects, ANOVA, correlations) and
        ``seconds_ofat`` (the one-factor-at-a-time curves).
    vehicles : dict of str to str
        Bicycle name -> :meth:`Vehicle.describe` of the base vehicle (its parts not varied).
    model : {"extended", "rigid"}
        Model kind evaluated.

    Examples
    --------
    >>> from bikestab import Bicycle
    >>> from bikestab.studies.doe import FactorialDesign
    >>> design = FactorialDesign.from_mapping({"C_alpha": {"low": 10.0, "high": 14.0},
    ...                                        "k_beta": {"low": 2100.0, "high": 3500.0}})
    >>> study = run_factorial([Bicycle.benchmark()], design, speeds=(0.5, 10.0), ofat_levels=3)
    >>> study.runs[["C_alpha", "k_beta", "weave_speed"]].round(4).values.tolist()
    [[10.0, 2100.0, 7.8118], [14.0, 2100.0, 7.7434], [10.0, 3500.0, 7.7073], [14.0, 3500.0, 7.6349]]
    >>> study.ofat.shape, list(study.analyses)
    ((6, 10), ['benchmark'])
    """

    design: FactorialDesign
    runs: pd.DataFrame
    critical_speeds: pd.DataFrame
    analyses: dict[str, FactorialAnalysis]
    ofat: pd.DataFrame
    v_min: float
    v_max: float
    meta: dict[str, float] = field(default_factory=dict)
    #: Bicycle name -> :meth:`Vehicle.describe` of the base vehicle (its parts not varied).
    vehicles: dict[str, str] = field(default_factory=dict)
    model: str = "extended"


def _parameter_arrays(bike: Bicycle | Vehicle, values: pd.DataFrame, model: str) -> dict[str, np.ndarray | None]:
    """Arguments of ``evaluate_points``: the factor columns override the vehicle's own tyres,
    compliance and damper (a :class:`Bicycle`: the nominal ones), and any bicycle parameter
    or ``c_delta`` named as a factor."""
    veh = Vehicle.load(bike)
    overrides = {name: values[name].to_numpy(dtype=float) for name in values.columns}
    comp = (veh.compliance or Compliance.nominal()).to_dict()
    return parameter_arrays(model, veh.bike.to_dict(), veh.front_tyre.to_dict(), veh.rear_tyre.to_dict(), comp,
                            veh.c_delta, overrides, len(values))  # fmt: skip


def run_factorial(
    bikes: Sequence[Bicycle | Vehicle],
    design: FactorialDesign,
    speeds: tuple[float, float] = (0.0, 25.0),
    model: str = "extended",
    rtol: float = 1e-8,
    ofat_levels: int = 21,
    threads: int | None = None,
) -> FactorialStudy:
    """Evaluate every run of ``design`` for every vehicle and analyse it.

    A :class:`Bicycle` gets the nominal tyres and compliance (Doria & Roa 2017,
    doi:10.1080/00423114.2017.1403032); the factors override the vehicle's own parts (any
    tyre, compliance or bicycle parameter, or ``c_delta``). Each run's stability indexes come
    from one batched Rust call (:func:`bikestab.studies.batch.evaluate_points`), then
    :func:`bikestab.studies.doe.analyse` computes effects, ANOVA and correlations, and each
    factor is swept alone between its levels with the others nominal.

    Parameters
    ----------
    bikes : Sequence of Bicycle or Vehicle
        The base vehicles; their names label the rows.
    design : FactorialDesign
        The 2^k design; factor names are parameter names, levels in their SI units.
    speeds : tuple of (float, float), default (0.0, 25.0)
        Speed range of the indexes [m/s] (order does not matter).
    model : {"extended", "rigid"}, default "extended"
        Model kind (:data:`FACTORIAL_KINDS`; the factors are tyre and compliance properties).
    rtol : float, default 1e-8
        Relative tolerance of the indexes.
    ofat_levels : int, default 21
        Points per factor of the one-factor-at-a-time curves.
    threads : int or None, default None
        Worker threads (results do not depend on it).

    Returns
    -------
    FactorialStudy
        ``runs`` with ``len(bikes) * 2^k`` rows, ``critical_speeds``, ``analyses``, ``ofat``
        with ``len(bikes) * k * ofat_levels`` rows, and timings in ``meta``. A run that failed
        has NaN indexes and its message in ``error``.

    Raises
    ------
    InvalidParameterError
        ``model`` is not one of :data:`FACTORIAL_KINDS`.

    Examples
    --------
    >>> from bikestab import Bicycle
    >>> from bikestab.studies.doe import FactorialDesign
    >>> design = FactorialDesign.from_mapping({"C_alpha": {"low": 10.0, "high": 14.0},
    ...                                        "k_beta": {"low": 2100.0, "high": 3500.0}})
    >>> study = run_factorial([Bicycle.benchmark()], design, speeds=(0.5, 10.0), ofat_levels=3)
    >>> study.runs.shape, study.analyses["benchmark"].effects["weave_speed"].round(4).tolist()
    ((4, 14), [-0.0704, -0.1065, -0.002])
    >>> row = study.critical_speeds.iloc[1]
    >>> row["mode"], row["direction"], round(float(row["speed"]), 4)
    ('weave', 'stabilises', 7.8118)
    """
    check_kind(model, "model", FACTORIAL_KINDS)
    vehicles = [Vehicle.load(b) for b in bikes]
    v_min, v_max = float(min(speeds)), float(max(speeds))
    runs = design.runs()
    rows, events, analyses, curves = [], [], {}, []
    seconds = {"seconds_runs": 0.0, "seconds_ofat": 0.0, "seconds_analysis": 0.0}
    for veh in vehicles:
        bike = veh.bike
        t0 = time.perf_counter()
        out = evaluate_points(model, **_parameter_arrays(veh, runs, model), v_min=v_min, v_max=v_max,
                              rtol=rtol, threads=threads, strict=False)  # fmt: skip
        t1 = time.perf_counter()
        table = runs.copy()
        table.insert(0, "bike", bike.name)
        for name in (*INDEX_FIELDS, "tolerance", "n_solves", "error"):
            table[name] = out[name]
        rows.append(table.reset_index())
        ev = pd.DataFrame(
            {
                "bike": bike.name,
                "run": out["event_run"],
                "mode": out["event_mode"],
                "speed": out["event_speed"],
                "direction": out["event_direction"],
            }  # fmt: skip
        )
        events.append(ev)
        analyses[bike.name] = analyse(design, table[list(INDEX_FIELDS)].astype(float))
        t2 = time.perf_counter()
        curves.append(_ofat(veh, design, model, v_min, v_max, rtol, ofat_levels, threads))
        t3 = time.perf_counter()
        seconds["seconds_runs"] += t1 - t0
        seconds["seconds_analysis"] += t2 - t1
        seconds["seconds_ofat"] += t3 - t2
    return FactorialStudy(
        design=design,
        runs=pd.concat(rows, ignore_index=True),
        critical_speeds=pd.concat(events, ignore_index=True),
        analyses=analyses,
        ofat=pd.concat(curves, ignore_index=True),
        v_min=v_min,
        v_max=v_max,
        meta=seconds,
        vehicles={v.bike.name: v.describe(model) for v in vehicles},
        model=model,
    )


def _ofat(
    veh: Vehicle, design: FactorialDesign, model: str, v_min: float, v_max: float, rtol: float,
    levels: int, threads: int | None,
) -> pd.DataFrame:  # fmt: skip
    """One factor at a time between its low and high level, the others nominal.

    All factors' points go to the Rust core in one batch, each distinct parameter set once
    (the all-nominal point recurs as the middle level of every factor whose nominal is
    exactly the ``linspace`` midpoint: 6 of 189 points per bicycle for the Doria & Roa
    factors). Each set is evaluated independently, so the values are bit-identical to one
    call per factor; one call balances the threads over all points instead of ``levels``."""
    nominal = design.nominal()
    blocks = []
    for f in design.factors:
        values = pd.DataFrame({name: np.full(levels, v) for name, v in nominal.items()})
        values[f.name] = np.linspace(f.low, f.high, levels)
        blocks.append(values)
    points = pd.concat(blocks, ignore_index=True)
    unique, inverse = np.unique(points.to_numpy(dtype=float), axis=0, return_inverse=True)
    distinct = pd.DataFrame(unique, columns=points.columns)
    out = evaluate_points(model, **_parameter_arrays(veh, distinct, model), v_min=v_min, v_max=v_max,
                          rtol=rtol, threads=threads, strict=False)  # fmt: skip
    frame = pd.DataFrame({name: np.asarray(out[name])[inverse.ravel()] for name in INDEX_FIELDS})
    grids = [b[f.name].to_numpy() for b, f in zip(blocks, design.factors, strict=True)]
    frame.insert(0, "value", np.concatenate(grids))
    frame.insert(0, "factor", np.repeat([f.name for f in design.factors], levels))
    frame.insert(0, "bike", veh.bike.name)
    return frame


def write_outputs(study: FactorialStudy, out: Path) -> list[Path]:
    """Write the CSV tables of a study (runs, critical_speeds, effects, anova, correlations, ofat).

    Parameters
    ----------
    study : FactorialStudy
        The result of :func:`run_factorial`.
    out : pathlib.Path
        Output directory, created if missing; files are overwritten.

    Returns
    -------
    list of pathlib.Path
        The files written: ``runs.csv`` and ``critical_speeds.csv`` (the frames of
        :class:`FactorialStudy`), ``effects.csv``, ``anova.csv``, ``correlations.csv`` (the
        analyses, a ``bike`` column first) and ``ofat.csv``; floats with 12 significant digits.

    Examples
    --------
    >>> import tempfile
    >>> from pathlib import Path
    >>> from bikestab import Bicycle
    >>> from bikestab.studies.doe import FactorialDesign
    >>> design = FactorialDesign.from_mapping({"C_alpha": {"low": 10.0, "high": 14.0},
    ...                                        "k_beta": {"low": 2100.0, "high": 3500.0}})
    >>> study = run_factorial([Bicycle.benchmark()], design, speeds=(0.5, 10.0), ofat_levels=3)
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     print([p.name for p in write_outputs(study, Path(tmp))])
    ['runs.csv', 'critical_speeds.csv', 'effects.csv', 'anova.csv', 'correlations.csv', 'ofat.csv']
    """
    out.mkdir(parents=True, exist_ok=True)
    written = []

    def save(frame: pd.DataFrame, name: str, index: bool = False) -> None:
        path = out / name
        frame.to_csv(path, index=index, float_format="%.12g")
        written.append(path)

    save(study.runs, "runs.csv")
    save(study.critical_speeds, "critical_speeds.csv")
    effects, anova, corr = [], [], []
    for bike, a in study.analyses.items():
        effects.append(a.effects.reset_index().assign(bike=bike))
        anova.append(a.anova.reset_index().assign(bike=bike))
        corr.append(a.correlations.reset_index().assign(bike=bike))
    save(_bike_first(pd.concat(effects)), "effects.csv")
    save(_bike_first(pd.concat(anova)), "anova.csv")
    save(_bike_first(pd.concat(corr)), "correlations.csv")
    save(study.ofat, "ofat.csv")
    return written


def _bike_first(frame: pd.DataFrame) -> pd.DataFrame:
    cols = ["bike", *[c for c in frame.columns if c != "bike"]]
    return frame[cols]


def _top_effects(a: FactorialAnalysis, index: str, k: int = 3, main: bool = True) -> list[tuple[str, float]]:
    e = a.effects
    sel = e[e["order"] == 1] if main else e[e["order"] >= 2]
    col = sel[index].dropna()
    order = col.abs().sort_values(ascending=False).index[:k]
    return [(str(t), float(col[t])) for t in order]


def write_figures(study: FactorialStudy, out: Path, bikes: Sequence[Bicycle | Vehicle], model: str) -> list[Path]:
    """Figures of a study: per bicycle the correlation bar charts, the nominal real-part curves
    and the one-factor-at-a-time curves.

    The correlation chart has one panel per index (Pearson r of each factor, [-1, 1]); the
    nominal figure is the real parts of the eigenvalues [1/s] against speed [m/s] at the
    factors' nominal levels with the stability areas shaded; the one-factor figure plots each
    index against the coded factor level (-1 low, +1 high). Needs matplotlib.

    Parameters
    ----------
    study : FactorialStudy
        The result of :func:`run_factorial`.
    out : pathlib.Path
        Output directory, created if missing.
    bikes : Sequence of Bicycle or Vehicle
        The vehicles of the study (the same as given to :func:`run_factorial`).
    model : {"extended", "rigid"}
        Model kind of the nominal curves.

    Returns
    -------
    list of pathlib.Path
        ``correlations_NAME.png``, ``nominal_NAME.png`` and ``ofat_NAME.png`` per bicycle.

    Examples
    --------
    Drawing takes about two seconds, so the call is not run here:

    >>> import tempfile
    >>> from pathlib import Path
    >>> from bikestab import Bicycle
    >>> from bikestab.studies.doe import FactorialDesign
    >>> design = FactorialDesign.from_mapping({"C_alpha": {"low": 10.0, "high": 14.0},
    ...                                        "k_beta": {"low": 2100.0, "high": 3500.0}})
    >>> study = run_factorial([Bicycle.benchmark()], design, speeds=(0.5, 10.0), ofat_levels=3)
    >>> with tempfile.TemporaryDirectory() as tmp:  # doctest: +SKIP
    ...     print([p.name for p in write_figures(study, Path(tmp), [Bicycle.benchmark()], "extended")])
    ['correlations_benchmark.png', 'nominal_benchmark.png', 'ofat_benchmark.png']
    """
    from bikestab.plots import _pyplot

    plt = _pyplot()
    out.mkdir(parents=True, exist_ok=True)
    written = []
    indexes = [i for i in INDEX_FIELDS if i != "wobble_unstable"]
    for veh in (Vehicle.load(b) for b in bikes):
        bike = veh.bike
        corr = study.analyses[bike.name].correlations
        fig, axes = plt.subplots(2, 3, figsize=(12, 6.5), sharey=True)
        for ax, index in zip(axes.ravel(), indexes, strict=True):
            r = corr[index].fillna(0.0)
            ax.barh(r.index, r.to_numpy(), color=np.where(r.to_numpy() >= 0, "tab:blue", "tab:red"))
            ax.axvline(0.0, color="0.4", lw=0.8)
            ax.set_xlim(-1, 1)
            ax.set_title(index, fontsize=9)
        fig.suptitle(
            f"{bike.name}: Pearson correlation of each factor with each index ({len(study.design.runs())} runs)"
        )
        fig.tight_layout()
        path = out / f"correlations_{bike.name}.png"
        fig.savefig(path, dpi=120)
        plt.close(fig)
        written.append(path)

        nominal = pd.DataFrame([study.design.nominal()])
        arrays = _parameter_arrays(veh, nominal, model)
        front, rear = (Tyre.from_dict(dict(zip(TYRE_NAMES, arrays[k][0], strict=True))) for k in ("front", "rear"))
        nominal_veh = veh.with_tyre(front, rear, source="the factors' nominal levels")
        if arrays["compliance"] is not None:
            comp = Compliance.from_dict(dict(zip(COMPLIANCE_NAMES, arrays["compliance"][0], strict=True)))
            nominal_veh = nominal_veh.with_compliance(comp, source="the factors' nominal levels")
        m = nominal_veh.with_c_delta(float(arrays["c_delta"][0])).model(model)
        sweep = m.sweep(np.linspace(study.v_min, study.v_max, 251))
        fig = sweep.plot(sweep.indexes(study.v_min, study.v_max),
                         title=f"{bike.name}: extended model, nominal tyre and compliance")  # fmt: skip
        path = out / f"nominal_{bike.name}.png"
        fig.savefig(path, dpi=120)
        plt.close(fig)
        written.append(path)

        of = study.ofat[study.ofat["bike"] == bike.name]
        fig, axes = plt.subplots(2, 3, figsize=(12, 6.5), sharex=True)
        for ax, index in zip(axes.ravel(), indexes, strict=True):
            for j, f in enumerate(study.design.factors):
                rows = of[of["factor"] == f.name]
                coded = 2 * (rows["value"] - f.low) / (f.high - f.low) - 1
                ax.plot(coded, rows[index], color=f"C{j}", lw=1.2, label=f.name)
            ax.set_title(index, fontsize=9)
            ax.set_xlabel("factor level (coded: low -1, high +1)", fontsize=8)
        axes.ravel()[0].legend(fontsize=7, ncol=2)
        fig.suptitle(f"{bike.name}: one factor at a time, the others nominal")
        fig.tight_layout()
        path = out / f"ofat_{bike.name}.png"
        fig.savefig(path, dpi=120)
        plt.close(fig)
        written.append(path)
    return written


def write_report(study: FactorialStudy, out: Path, seconds: float, command: str) -> Path:
    """Write ``report.md``: per bicycle the most influential factors per index with signs,
    the ANOVA shares, the largest interactions and how many runs have an unstable wobble.

    Parameters
    ----------
    study : FactorialStudy
        The result of :func:`run_factorial`.
    out : pathlib.Path
        Output directory (must exist; :func:`write_outputs` creates it).
    seconds : float
        The evaluation time quoted [s] (the CLI passes the indexes of all runs,
        ``study.meta['seconds_runs']``; the one-factor curves are quoted from ``meta``).
    command : str
        The command line quoted at the top of the report.

    Returns
    -------
    pathlib.Path
        ``out / "report.md"``; it links the figures of :func:`write_figures`.

    Examples
    --------
    >>> import tempfile
    >>> from pathlib import Path
    >>> from bikestab import Bicycle
    >>> from bikestab.studies.doe import FactorialDesign
    >>> design = FactorialDesign.from_mapping({"C_alpha": {"low": 10.0, "high": 14.0},
    ...                                        "k_beta": {"low": 2100.0, "high": 3500.0}})
    >>> study = run_factorial([Bicycle.benchmark()], design, speeds=(0.5, 10.0), ofat_levels=3)
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     text = write_report(study, Path(tmp), 0.1, "bikestab study factorial").read_text()
    >>> print(text.splitlines()[0])
    # Factorial study of tyre and compliance properties
    >>> [line for line in text.splitlines() if line.startswith("- runs with")]
    ['- runs with an unstable wobble somewhere in the range: 0 of 4']
    """
    n_runs = len(study.design.runs())
    lines = [
        "# Factorial study of tyre and compliance properties",
        "",
        f"Command: `{command}`. {len(study.analyses)} bicycle(s) x {n_runs} runs (2^{study.design.k}, "
        f"factors {', '.join(study.design.names)} in Yates order), {study.model} model, speeds "
        f"{study.v_min:g}-{study.v_max:g} m/s; every index to a relative tolerance of 1e-8 "
        f"(largest estimate reached: {study.runs['tolerance'].max():.2g}); the indexes of all runs took "
        f"{seconds:.2f} s ({int(study.runs['n_solves'].sum())} eigenvalue solves)"
        + (
            f", the one-factor-at-a-time curves {study.meta['seconds_ofat']:.2f} s."
            if "seconds_ofat" in study.meta
            else "."
        ),
        "",
        "Effects are mean at the high level minus mean at the low level (physical units of each "
        "index); shares are of the total sum of squares of the saturated model.",
        "",
    ]
    for bike, a in study.analyses.items():
        runs = study.runs[study.runs["bike"] == bike]
        unstable = int(np.nansum(runs["wobble_unstable"]))
        lines += [
            f"## {bike}",
            "",
            f"- runs with an unstable wobble somewhere in the range: {unstable} of {n_runs}",
        ]
        if bike in study.vehicles:
            lines.append(f"- base vehicle (parts the factors do not vary): {study.vehicles[bike]}")
        ws = runs["weave_speed"]
        lines.append(
            f"- weave speed: {np.nanmin(ws):.3f} to {np.nanmax(ws):.3f} m/s "
            f"({int(ws.isna().sum())} runs without a stabilising weave)"
        )
        lines += ["", "| index | mean | main-effect share | largest main effects (signed) | largest interactions |",
                  "| --- | --- | --- | --- | --- |"]  # fmt: skip
        for index in INDEX_FIELDS:
            share = a.anova.loc["main share", index]
            tops = ", ".join(f"{t} {v:+.3g}" for t, v in _top_effects(a, index))
            inter = ", ".join(f"{t} {v:+.3g}" for t, v in _top_effects(a, index, 2, main=False))
            mean = float(np.nanmean(runs[index]))
            lines.append(f"| {index} | {mean:.4g} | {share:.1%} | {tops} | {inter} |")
        lines += ["", f"![correlations](correlations_{bike}.png)", "", f"![nominal](nominal_{bike}.png)", "",
                  f"![one factor at a time](ofat_{bike}.png)", ""]  # fmt: skip
    path = out / "report.md"
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path
