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
from typing import Any

import numpy as np
import pandas as pd

from bikestab import _core
from bikestab.bicycle import Bicycle
from bikestab.kinds import TYRE_KINDS, check_kind
from bikestab.studies.batch import evaluate_points, parameter_arrays
from bikestab.studies.doe import FactorialAnalysis, FactorialDesign, analyse, lenth_margins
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
    baselines : dict of str to dict
        Bicycle name -> ``{"Whipple (no tyres)": ..., "MODEL model, factors nominal": ...}``,
        each ``weave_speed``, ``capsize_speed`` [m/s] (NaN: none in the range),
        ``self_stable`` (intervals [m/s]) and the areas [1/s x m/s] (None: no such mode).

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
    #: Bicycle name -> model label -> critical speeds [m/s], self-stable intervals and areas
    #: [1/s x m/s] of the Whipple model and of the study's model at the factors' nominal levels.
    baselines: dict[str, dict[str, dict[str, Any]]] = field(default_factory=dict)


def _parameter_arrays(bike: Bicycle | Vehicle, values: pd.DataFrame, model: str) -> dict[str, np.ndarray | None]:
    """Arguments of ``evaluate_points``: the factor columns override the vehicle's own tyres,
    compliance and damper (a :class:`Bicycle`: the nominal ones), and any bicycle parameter
    or ``c_delta`` named as a factor."""
    veh = Vehicle.load(bike)
    overrides = {name: values[name].to_numpy(dtype=float) for name in values.columns}
    comp = (veh.compliance or Compliance.nominal()).to_dict()
    return parameter_arrays(model, veh.bike.to_dict(), veh.front_tyre.to_dict(), veh.rear_tyre.to_dict(), comp,
                            veh.c_delta, overrides, len(values),
                            aero=None if veh.aero is None else veh.aero.to_dict(),
                            rider_lean=None if veh.rider_lean is None else veh.rider_lean.to_dict(),
                            triangle_tolerance=veh.bike.triangle_tolerance)  # fmt: skip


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
    baselines: dict[str, dict[str, dict[str, Any]]] = {}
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
        baselines[bike.name] = {
            "Whipple (no tyres)": _baseline(veh.model("whipple"), v_min, v_max, rtol),
            f"{model} model, factors nominal": _baseline(_nominal_model(veh, design, model), v_min, v_max, rtol),
        }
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
        baselines=baselines,
    )


def _nominal_model(veh: Vehicle, design: FactorialDesign, model: str) -> Any:
    """The vehicle's ``model`` with every tyre, compliance and damper factor at its nominal level."""
    arrays = _parameter_arrays(veh, pd.DataFrame([design.nominal()]), model)
    front, rear = (Tyre.from_dict(dict(zip(TYRE_NAMES, arrays[k][0], strict=True))) for k in ("front", "rear"))
    nominal_veh = veh.with_tyre(front, rear, source="the factors' nominal levels")
    if arrays["compliance"] is not None:
        comp = Compliance.from_dict(dict(zip(COMPLIANCE_NAMES, arrays["compliance"][0], strict=True)))
        nominal_veh = nominal_veh.with_compliance(comp, source="the factors' nominal levels")
    return nominal_veh.with_c_delta(float(arrays["c_delta"][0])).model(model)


def _baseline(m: Any, v_min: float, v_max: float, rtol: float) -> dict[str, Any]:
    """Critical speeds [m/s], self-stable intervals and areas of one model."""
    ix = m.indexes(v_min, v_max, rtol)
    first = {(mode, cross): speed for mode, speed, cross, _ in reversed(ix.critical)}
    return {
        "weave_speed": first.get(("weave", "stabilises"), float("nan")),
        "capsize_speed": first.get(("capsize", "destabilises"), float("nan")),
        "self_stable": list(ix.self_stable_intervals),
        "weave_area": ix.weave_area, "capsize_area": ix.capsize_area, "wobble_area": ix.wobble_area,
        "self_stability_area": ix.self_stability_area,
    }  # fmt: skip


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


def write_outputs(study: FactorialStudy, out: Path, factor_source: str | None = None) -> list[Path]:
    """Write the CSV tables of a study and their codebook.

    Parameters
    ----------
    study : FactorialStudy
        The result of :func:`run_factorial`.
    out : pathlib.Path
        Output directory, created if missing; files are overwritten.
    factor_source : str or None, default None
        Where the factor levels come from, for ``factors.csv`` (None: Doria & Roa 2017,
        Table 4, the bundled levels).

    Returns
    -------
    list of pathlib.Path
        The files written: ``runs.csv`` (its ``error`` column only if a run failed) and
        ``critical_speeds.csv`` (the frames of :class:`FactorialStudy`), ``effects.csv``,
        ``anova.csv`` (continuous indexes only: no share for the 0/1 ``wobble_unstable``),
        ``correlations.csv`` (the analyses, a ``bike`` column first), ``ofat.csv``,
        ``factors.csv`` (levels, units, source), ``screen.csv`` (Lenth's PSE, ME and SME of
        each index), ``wobble_unstable.csv`` (proportions at each factor's levels),
        ``baseline.csv`` (Whipple and nominal) and ``codebook.csv`` (unit and meaning of
        every column); floats with 12 significant digits.

    Examples
    --------
    >>> import tempfile
    >>> from pathlib import Path
    >>> from bikestab import Bicycle
    >>> from bikestab.studies.doe import FactorialDesign
    >>> design = FactorialDesign.from_mapping({"C_alpha": {"low": 10.0, "high": 14.0},
    ...                                        "k_beta": {"low": 2100.0, "high": 3500.0}})
    >>> study = run_factorial([Bicycle.benchmark()], design, speeds=(0.5, 10.0), ofat_levels=3)
    >>> with tempfile.TemporaryDirectory() as tmp:  # doctest: +NORMALIZE_WHITESPACE
    ...     print([p.name for p in write_outputs(study, Path(tmp))])
    ['runs.csv', 'critical_speeds.csv', 'effects.csv', 'anova.csv', 'correlations.csv', 'ofat.csv', 'factors.csv',
     'screen.csv', 'wobble_unstable.csv', 'baseline.csv', 'codebook.csv']
    """
    from bikestab.studies import factorial_report as fr

    out.mkdir(parents=True, exist_ok=True)
    written = []

    def save(frame: pd.DataFrame, name: str, index: bool = False) -> None:
        path = out / name
        frame.to_csv(path, index=index, float_format="%.12g")
        written.append(path)

    runs = study.runs
    if "error" in runs and not runs["error"].fillna("").astype(str).str.len().any():
        runs = runs.drop(columns="error")
    save(runs, "runs.csv")
    save(study.critical_speeds, "critical_speeds.csv")
    effects, anova, corr, screens, props, base = [], [], [], [], [], []
    continuous = [i for i in INDEX_FIELDS if i not in fr.BINARY]
    for bike, a in study.analyses.items():
        effects.append(a.effects.reset_index().assign(bike=bike))
        anova.append(a.anova[["df", *continuous]].reset_index().assign(bike=bike))
        corr.append(a.correlations.reset_index().assign(bike=bike))
        screens.append(fr.screen(a, continuous).assign(bike=bike))
        props.append(fr.proportions(study.runs[study.runs["bike"] == bike], study.design).assign(bike=bike))
        for label, b in study.baselines.get(bike, {}).items():
            first = b["self_stable"][0] if b["self_stable"] else (np.nan, np.nan)
            base.append({"bike": bike, "model": label, "weave_speed": b["weave_speed"],
                         "capsize_speed": b["capsize_speed"], "self_stable_from": first[0], "self_stable_to": first[1],
                         **{k: b[k] for k in ("weave_area", "capsize_area", "wobble_area", "self_stability_area")}})
    save(_bike_first(pd.concat(effects)), "effects.csv")
    save(_bike_first(pd.concat(anova)), "anova.csv")
    save(_bike_first(pd.concat(corr)), "correlations.csv")
    save(study.ofat, "ofat.csv")
    save(fr.factor_table(study.design, factor_source or fr.DORIA_SOURCE), "factors.csv")
    save(_bike_first(pd.concat(screens)), "screen.csv")
    save(_bike_first(pd.concat(props)), "wobble_unstable.csv")
    save(pd.DataFrame(base, columns=["bike", "model", "weave_speed", "capsize_speed", "self_stable_from",
                                     "self_stable_to", "weave_area", "capsize_area", "wobble_area",
                                     "self_stability_area"]), "baseline.csv")  # fmt: skip
    save(fr.codebook(study.design.names), "codebook.csv")
    return written


def _bike_first(frame: pd.DataFrame) -> pd.DataFrame:
    cols = ["bike", *[c for c in frame.columns if c != "bike"]]
    return frame[cols]


def write_figures(study: FactorialStudy, out: Path, bikes: Sequence[Bicycle | Vehicle], model: str,
                  renderer: Any = None) -> list[Path]:  # fmt: skip
    """Figures of a study: per bicycle the correlation bar charts, the nominal real-part curves,
    the one-factor-at-a-time curves and a half-normal plot of the effects of each index.

    The correlation chart has one panel per index (Pearson r of each factor, [-1, 1]); the
    nominal figure is the real parts of the eigenvalues [1/s] against speed [m/s] at the
    factors' nominal levels with the stability areas shaded per mode
    (:func:`bikestab.plots.plot_sweep`); the one-factor figure has one panel per factor, the
    indexes against its physical level (coded level on the top axis;
    :func:`bikestab.studies.factorial_plots.plot_ofat`); the half-normal plots show the
    effects with Lenth's margins (:func:`bikestab.studies.factorial_plots.plot_half_normal_grid`;
    not for the 0/1 ``wobble_unstable``). Colours come from :mod:`bikestab.style`. Needs
    matplotlib and scipy.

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
    renderer : bikestab.studies.render.FigureRenderer or None, default None
        Where the figures are drawn (e.g. two worker processes, while the caller writes
        the tables); None: in this process, one after the other. With a renderer the
        figures are only submitted: its ``wait()`` returns when they are written.

    Returns
    -------
    list of pathlib.Path
        ``correlations_NAME.png``, ``nominal_NAME.png``, ``ofat_NAME.png`` and
        ``halfnormal_NAME.png`` per bicycle (written, or submitted to ``renderer``).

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
    ['correlations_benchmark.png', 'nominal_benchmark.png', 'ofat_benchmark.png', 'halfnormal_benchmark.png']
    """
    import dataclasses

    from bikestab.plots import plot_sweep
    from bikestab.studies.factorial_plots import plot_correlations, plot_half_normal_grid, plot_ofat
    from bikestab.studies.render import FigureRenderer

    own = renderer is None
    renderer = renderer or FigureRenderer(workers=1)
    out.mkdir(parents=True, exist_ok=True)
    indexes = [i for i in INDEX_FIELDS if i != "wobble_unstable"]
    n_runs = len(study.design.runs())
    jobs: dict[str, tuple] = {}  # file name -> (builder, args, kwargs), in the order of the returned list
    for veh in (Vehicle.load(b) for b in bikes):
        name = veh.bike.name
        a = study.analyses[name]
        jobs[f"correlations_{name}.png"] = (plot_correlations, (a.correlations, indexes), {
            "title": f"{name}: Pearson r of each factor with each index ({n_runs} runs)"})  # fmt: skip
        # the sweep is computed here (the Rust core), so that a worker only draws; its state
        # space (a core object) stays behind
        sweep = _nominal_model(veh, study.design, model).sweep(np.linspace(study.v_min, study.v_max, 251))
        ix = sweep.indexes(study.v_min, study.v_max)
        jobs[f"nominal_{name}.png"] = (plot_sweep, (dataclasses.replace(sweep, state_space=None), ix), {
            "title": f"{name}: {model} model, the factors at their nominal levels"})  # fmt: skip
        jobs[f"ofat_{name}.png"] = (plot_ofat, (study.ofat[study.ofat["bike"] == name], study.design), {
            "title": f"{name}: one factor at a time, the others nominal"})  # fmt: skip
        jobs[f"halfnormal_{name}.png"] = (plot_half_normal_grid, (a.effects, indexes), {
            "title": f"{name}: half-normal plots of the {len(a.effects)} effects of each index with Lenth's "
                     "margins (filled: main effects)"})  # fmt: skip
    # Each bicycle's four figures cost the same as the other's, so two workers finish
    # together in any order of the kinds. The half-normal grids go last: their Lenth margins
    # are computed here, so that a worker needs no scipy, and the first one imports
    # scipy.special (0.15 s) while the workers draw the other figures.
    cost = {"ofat": 0, "correlations": 1, "nominal": 2, "halfnormal": 3}
    for file in sorted(jobs, key=lambda f: cost[f.split("_", 1)[0]]):
        build, args, kwargs = jobs[file]
        if build is plot_half_normal_grid:
            kwargs = {**kwargs, "margins": lenth_margins(args[0], indexes)}  # args[0]: the effects
        renderer.submit(out / file, build, *args, **kwargs)
    if own:
        renderer.wait()
    return [out / f for f in jobs]


def write_report(study: FactorialStudy, out: Path, seconds: float, command: str,
                 factor_source: str | None = None) -> Path:  # fmt: skip
    """Write ``report.md``: units, the factor table, per bicycle its baselines, the effects
    screened by Lenth's method, the wobble's instability as proportions, a "what next"
    paragraph drawn from the results, and the codebook of the CSV files.

    Effects of an unreplicated 2^k design have no error estimate of their own; Lenth's
    pseudo standard error (PSE) of the effects, with its margin of error ME (individual,
    95 %) and simultaneous margin SME, screens them (Lenth 1989, Technometrics 31:469-473).
    The study is a deterministic computer experiment: the PSE measures the bulk of small
    (mostly high-order) effects, not noise, so "above SME" reads "distinguishable from that
    bulk". The 0/1 ``wobble_unstable`` gets proportions, no ANOVA share and no screen.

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
    factor_source : str or None, default None
        Where the factor levels come from (None: Doria & Roa 2017, Table 4).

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
    ['- runs with an unstable wobble somewhere in the range: 0 of 4 (proportion 0.000)']
    """
    from bikestab.quantities import AREA_UNIT, INDEX_MEANINGS, MODE_MEANINGS, unit
    from bikestab.studies import factorial_report as fr

    n_runs = len(study.design.runs())
    continuous = [i for i in INDEX_FIELDS if i not in fr.BINARY]
    source = factor_source or fr.DORIA_SOURCE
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
        f"**Units.** Areas (`weave_area`, `capsize_area`, `wobble_area`, `self_stability_area`) are a real "
        f"part [1/s] integrated over speed [m/s]: {AREA_UNIT}. Speeds (`weave_speed`, `self_stability_range`) "
        "are in m/s; `wobble_unstable` is 0/1. An effect has the unit of its index: mean at the high level "
        "minus mean at the low level. Every CSV column is in `codebook.csv` (and the codebook below).",
        "",
        "## Factors",
        "",
        f"Levels from {source}; low is coded -1, high +1.",
        "",
        "| factor | meaning | unit | low | nominal | high |",
        "| --- | --- | --- | --- | --- | --- |",
    ]
    for _, r in fr.factor_table(study.design, source).iterrows():
        lines.append(f"| {r['factor']} | {r['meaning']} | {r['unit']} | {r['low']:g} | {r['nominal']:g} | "
                     f"{r['high']:g} |")  # fmt: skip
    lines += [
        "",
        "**Which effects matter.** The 2^k design is unreplicated, so its effects are screened by Lenth's "
        "pseudo standard error PSE (1.5 x the median of the absolute effects below 2.5 s0, s0 = 1.5 x their "
        "median; Lenth 1989, Technometrics 31:469-473) with the margin of error ME = t(0.975, m/3) PSE and the "
        "simultaneous margin SME = t((1 + 0.95^(1/m))/2, m/3) PSE over the m effects. These runs are a "
        "deterministic computer experiment: the PSE is the size of the bulk of small, mostly high-order "
        "effects (not noise), and an effect above SME stands out of that bulk. `screen.csv` has the numbers, "
        "`halfnormal_*.png` the half-normal plots.",
        "",
    ]
    screens: dict[str, pd.DataFrame] = {}
    for bike, a in study.analyses.items():
        runs = study.runs[study.runs["bike"] == bike]
        sc = fr.screen(a, continuous)
        screens[bike] = sc
        props = fr.proportions(runs, study.design)
        unstable = int(props.iloc[0]["yes_low"])
        lines += [f"## {bike}", ""]
        if bike in study.vehicles:
            lines.append(f"- base vehicle (parts the factors do not vary): {study.vehicles[bike]}")
        lines += fr.baseline_lines(study.baselines.get(bike, {}))
        ws = runs["weave_speed"]
        lines.append(
            f"- weave speed over the runs: {np.nanmin(ws):.3f} to {np.nanmax(ws):.3f} m/s "
            f"({int(ws.isna().sum())} runs without a stabilising weave)"
        )
        lines.append(f"- runs with an unstable wobble somewhere in the range: {unstable} of {n_runs} "
                     f"(proportion {unstable / n_runs:.3f})")  # fmt: skip
        lines += ["", "| index [unit] | mean | main-effect share | PSE / SME | main effects above SME (signed) | "
                  "interactions above SME |", "| --- | --- | --- | --- | --- | --- |"]  # fmt: skip
        for _, row in sc.iterrows():
            index = row["index"]
            share = a.anova.loc["main share", index]
            mains = a.effects[a.effects["order"] == 1]
            top = [(t, v) for t, v in fr.significant(a, index, row["sme"], k=9) if t in mains.index][:4]
            inter = [(t, v) for t, v in fr.significant(a, index, row["sme"], k=50) if t not in mains.index][:2]
            lines.append(
                f"| {index} [{unit(index)}] | {float(np.nanmean(runs[index])):.4g} | {share:.1%} | "
                f"{row['pse']:.2g} / {row['sme']:.2g} | {', '.join(f'{t} {v:+.3g}' for t, v in top) or 'none'} | "
                f"{', '.join(f'{t} {v:+.3g}' for t, v in inter) or 'none'} |"
            )
        if unstable:
            lines += ["", "Wobble unstable (a 0/1 response, as proportions of the runs at each level):", "",
                      "| factor | unstable at low | unstable at high |", "| --- | --- | --- |"]  # fmt: skip
            for _, r in props.iloc[1:].iterrows():
                low = f"{int(r['yes_low'])}/{int(r['runs_low'])} ({r['proportion_low']:.1%})"
                high = f"{int(r['yes_high'])}/{int(r['runs_high'])} ({r['proportion_high']:.1%})"
                lines.append(f"| {r['factor']} | {low} | {high} |")
        lines += ["", f"![nominal](nominal_{bike}.png)", "", f"![one factor at a time](ofat_{bike}.png)", "",
                  f"![half-normal plots](halfnormal_{bike}.png)", "", f"![correlations](correlations_{bike}.png)",
                  ""]  # fmt: skip
    lines += ["## What next", "", *fr.what_next(study, screens), ""]
    lines += ["## Codebook", "", "Index definitions (`g_m(v)`: the largest real part of mode m at speed v):", ""]
    lines += [f"- `{i}` [{unit(i)}]: {m}" for i, m in INDEX_MEANINGS.items()]
    lines += ["", "Mode labels (`mode` in `critical_speeds.csv`, curve names in the figures; `_2`, `_3` number "
              "curves of one label):", ""]  # fmt: skip
    lines += [f"- `{m}`: {t}" for m, t in MODE_MEANINGS.items()]
    lines += ["", "Every column of every CSV file, with its unit: `codebook.csv`.", ""]
    path = out / "report.md"
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path
