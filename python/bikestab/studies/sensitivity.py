"""Global sensitivity of the stability indexes: Sobol' indices (Saltelli sampling) and Morris
screening with SALib (Herman & Usher 2017, doi:10.21105/joss.00097; Saltelli et al. 2010,
doi:10.1016/j.cpc.2009.09.018; Morris 1991, doi:10.1080/00401706.1991.10484804).

Every factor is a bicycle, tyre (both tyres) or compliance parameter or ``c_delta``, uniform
over ``[low, high]`` or normal ``(mean, std)``. The unit-cube sample of SALib is mapped to
the factors here (normal: the inverse CDF; for Morris's grid levels of ``[0, 1]`` the
quantiles ``0.001 + 0.998 u``, i.e. the normal truncated at +/- 3.09 std) and evaluated by
:func:`bikestab.studies.samples.evaluate_samples` (chunked, checkpointed, progress bar,
``client=`` for dask), the same batched core call as grids.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from bikestab.errors import invalid
from bikestab.studies.samples import evaluate_samples, sample_spec

#: Outputs analysed by default (finite for every sample of the bundled studies).
DEFAULT_OUTPUTS: tuple[str, ...] = ("weave_speed", "weave_area", "capsize_area", "wobble_area", "self_stability_area",
                                    "self_stability_range")  # fmt: skip
#: Relative tolerance of the indexes in a sensitivity study (their spread is far larger).
STUDY_RTOL = 1e-6


@dataclass(frozen=True)
class Factor:
    """One uncertain factor of a sensitivity study.

    Parameters
    ----------
    name : str
        Parameter name (SI units).
    dist : {"uniform", "normal"}
        Distribution.
    a, b : float
        ``low, high`` (uniform) or ``mean, std`` (normal).

    Examples
    --------
    >>> Factor("C_alpha", "uniform", 9.565, 15.941).transform(np.array([0.0, 0.5, 1.0])).round(3).tolist()
    [9.565, 12.753, 15.941]
    """

    name: str
    dist: str
    a: float
    b: float

    def __post_init__(self) -> None:
        if self.dist not in ("uniform", "normal"):
            raise invalid(f"factors[{self.name!r}]", self.dist, ("uniform", "normal"))
        if not (np.isfinite(self.a) and np.isfinite(self.b)):
            raise invalid(f"factors[{self.name!r}]", (self.a, self.b), "finite numbers")
        if self.dist == "uniform" and not self.a < self.b:
            raise invalid(f"factors[{self.name!r}]", (self.a, self.b), "low < high")
        if self.dist == "normal" and not self.b > 0:
            raise invalid(f"factors[{self.name!r}]", self.b, "std > 0")

    def transform(self, u: np.ndarray, clip: float = 1e-9) -> np.ndarray:
        """Map unit-interval values to the factor (uniform: linear; normal: inverse CDF of
        ``u`` clipped to ``[clip, 1 - clip]``).

        Parameters
        ----------
        u : numpy.ndarray
            Values in ``[0, 1]``.
        clip : float
            Clipping of the normal's quantiles.

        Returns
        -------
        numpy.ndarray
            Same shape, the factor's unit.

        Examples
        --------
        >>> float(Factor("k_beta", "normal", 2800.0, 100.0).transform(np.array([0.5]))[0])
        2800.0
        """
        if self.dist == "uniform":
            return self.a + u * (self.b - self.a)
        from scipy.stats import norm

        return self.a + self.b * norm.ppf(np.clip(u, clip, 1.0 - clip))


def factors_from(spec: Mapping[str, Any]) -> list[Factor]:
    """Factors from a mapping ``name -> {low, high}`` or ``{mean, std}`` (or a Factor).

    Parameters
    ----------
    spec : Mapping[str, Mapping or Factor]
        One entry per factor.

    Returns
    -------
    list of Factor

    Raises
    ------
    InvalidParameterError
        An entry without ``low``/``high`` or ``mean``/``std``.

    Examples
    --------
    >>> [f.dist for f in factors_from({"c": {"low": 0.07, "high": 0.09}, "mB": {"mean": 85.0, "std": 2.0}})]
    ['uniform', 'normal']
    """
    out = []
    for name, s in spec.items():
        if isinstance(s, Factor):
            out.append(s)
        elif isinstance(s, Mapping) and {"low", "high"} <= set(s):
            out.append(Factor(name, "uniform", float(s["low"]), float(s["high"])))
        elif isinstance(s, Mapping) and {"mean", "std"} <= set(s):
            out.append(Factor(name, "normal", float(s["mean"]), float(s["std"])))
        else:
            raise invalid(f"factors[{name!r}]", s, "{low, high} (uniform) or {mean, std} (normal)")
    if not out:
        raise invalid("factors", spec, "at least one factor")
    return out


def doria_factors() -> list[Factor]:
    """The nine Doria & Roa (2017) tyre and compliance factors, uniform over their low-high
    levels (the bundled factor file of the factorial study).

    Returns
    -------
    list of Factor

    Examples
    --------
    >>> [f.name for f in doria_factors()][:3]
    ['C_alpha', 'C_gamma', 'C_Malpha']
    """
    from importlib import resources

    from bikestab.studies.doe import FactorialDesign

    design = FactorialDesign.from_file(str(resources.files("bikestab") / "data" / "factors" / "doria2017.toml"))
    return [Factor(f.name, "uniform", f.low, f.high) for f in design.factors]


def _bootstrap_seed(seed: int) -> int:
    """A non-zero seed of SALib's bootstrap derived from ``seed`` (SALib's Sobol' analysis
    ignores a seed of 0, leaving its intervals unreproducible)."""
    return int(np.random.SeedSequence(seed).generate_state(1)[0]) or 1


def _problem(factors: Sequence[Factor]) -> dict[str, Any]:
    return {"num_vars": len(factors), "names": [f.name for f in factors], "bounds": [[0.0, 1.0]] * len(factors)}


def _evaluate(vehicle: Any, factors: Sequence[Factor], x: np.ndarray, model: str | None, speeds: Any, rtol: float,
              chunk_size: int, checkpoint: Any, client: Any, progress: bool | None, threads: int | None,
              extra: Mapping[str, Any], desc: str) -> pd.DataFrame:  # fmt: skip
    spec = sample_spec(vehicle, [f.name for f in factors], x, model, speeds, rtol, chunk_size, extra=extra)
    return evaluate_samples(spec, checkpoint=checkpoint, client=client, progress=progress, threads=threads, desc=desc)


def _outputs(frame: pd.DataFrame, outputs: Sequence[str] | None) -> tuple[list[str], list[str]]:
    wanted = list(DEFAULT_OUTPUTS if outputs is None else outputs)
    for o in wanted:
        if o not in frame.columns or o in {"tolerance", "n_solves"}:
            raise invalid("outputs", o, DEFAULT_OUTPUTS)
    ok = [o for o in wanted if np.all(np.isfinite(frame[o].to_numpy(dtype=float)))]
    return ok, [o for o in wanted if o not in ok]


@dataclass(frozen=True)
class SensitivityResult:
    """Indices of a Sobol' or Morris study.

    Attributes
    ----------
    method : {"sobol", "morris"}
    indices : pandas.DataFrame
        Sobol': one row per (output, parameter): ``S1``, ``S1_conf``, ``ST``, ``ST_conf``
        (bootstrap half-widths at ``conf_level``) and, for the convergence check, ``S1_half``,
        ``ST_half`` from the first half of the base samples. Morris: ``mu``, ``mu_star``,
        ``mu_star_conf``, ``sigma``.
    samples : pandas.DataFrame
        Every run: the factors and the outputs of :func:`evaluate_samples`.
    factors : tuple of Factor
    skipped : tuple of str
        Outputs not analysed because some run had no value (e.g. no wobble speed).
    meta : dict
        ``runs``, ``n`` (base samples or trajectories), ``seconds``, ``model``, ``seed``.

    Examples
    --------
    >>> r = sobol("benchmark", {"c": {"low": 0.07, "high": 0.09}, "mB": {"low": 80, "high": 90}}, n=64,
    ...           outputs=["weave_speed"], progress=False)
    >>> bool(r.indices.loc[("weave_speed", "c"), "S1"] > r.indices.loc[("weave_speed", "mB"), "S1"])
    True
    """

    method: str
    indices: pd.DataFrame
    samples: pd.DataFrame
    factors: tuple[Factor, ...]
    skipped: tuple[str, ...]
    meta: dict[str, Any]


def sobol(
    vehicle: Any,
    factors: Mapping[str, Any] | Sequence[Factor],
    n: int = 1024,
    outputs: Sequence[str] | None = None,
    model: str | None = None,
    speeds: tuple[float, float] = (0.0, 25.0),
    seed: int = 0,
    second_order: bool = True,
    num_resamples: int = 1000,
    conf_level: float = 0.95,
    rtol: float = STUDY_RTOL,
    chunk_size: int = 2048,
    checkpoint: str | Path | None = None,
    client: Any = None,
    progress: bool | None = None,
    threads: int | None = None,
) -> SensitivityResult:
    """First- and total-order Sobol' indices with bootstrap confidence intervals.

    Saltelli's sampling (SALib ``sample.sobol``, scrambled Sobol' sequence):
    ``n (2k + 2)`` runs with ``second_order`` (``n (k + 2)`` without) for ``k`` factors.
    Each output is analysed by SALib ``analyze.sobol``; the first half of the base samples
    is a design of ``n/2`` of its own, analysed too as the convergence check.

    Parameters
    ----------
    vehicle : Vehicle, Bicycle or str
        The base vehicle.
    factors : Mapping[str, Mapping] or sequence of Factor
        ``name -> {low, high}`` (uniform) or ``{mean, std}`` (normal), SI units.
    n : int, default 1024
        Base samples, a power of 2 (>= 4).
    outputs : sequence of str or None
        Outputs to analyse; None: :data:`DEFAULT_OUTPUTS`. Outputs with a missing value in
        some run are skipped (listed in ``skipped``).
    model : {"whipple", "extended", "rigid"} or None
        Model kind; None: the vehicle's own.
    speeds : tuple of (float, float), default (0.0, 25.0)
        Range of the indexes [m/s].
    seed : int, default 0
        Seed of the scrambling and of the bootstrap.
    second_order : bool, default True
        Saltelli's design with the second-order blocks (the indices S2 are not reported).
    num_resamples : int, default 1000
        Bootstrap resamples.
    conf_level : float, default 0.95
        Confidence level of the intervals.
    rtol : float, default :data:`STUDY_RTOL`
        Relative tolerance of the indexes.
    chunk_size : int, default 2048
        Runs per core call (and checkpoint file).
    checkpoint, client, progress, threads
        As :func:`bikestab.studies.samples.evaluate_samples`.

    Returns
    -------
    SensitivityResult

    Raises
    ------
    InvalidParameterError
        Bad factors, ``n`` not a power of two, or an unknown output.

    Examples
    --------
    >>> r = sobol("benchmark", {"c": {"low": 0.07, "high": 0.09}}, n=64, outputs=["weave_speed"], progress=False)
    >>> r.meta["runs"], round(float(r.indices["ST"].iloc[0]), 1)  # one factor: all of the variance
    (256, 1.0)
    """
    import time

    from SALib.analyze import sobol as analyze
    from SALib.sample import sobol as sample

    fs = list(factors) if not isinstance(factors, Mapping) else factors_from(factors)
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 4 or n & (n - 1):
        raise invalid("n", n, "a power of 2, >= 4")
    problem = _problem(fs)
    u = sample.sample(problem, int(n), calc_second_order=second_order, seed=seed)
    x = np.column_stack([f.transform(u[:, j]) for j, f in enumerate(fs)])
    t0 = time.perf_counter()
    frame = _evaluate(vehicle, fs, x, model, speeds, rtol, chunk_size, checkpoint, client, progress, threads,
                      {"method": "sobol", "n": int(n), "seed": seed}, "bikestab sobol")  # fmt: skip
    seconds = time.perf_counter() - t0
    ok, skipped = _outputs(frame, outputs)
    boot = _bootstrap_seed(seed)
    rows = []
    half = (len(x) // 2) // (len(x) // n) * (len(x) // n)
    for o in ok:
        y = frame[o].to_numpy(dtype=float)
        full = analyze.analyze(problem, y, calc_second_order=second_order, num_resamples=num_resamples,
                               conf_level=conf_level, seed=boot)  # fmt: skip
        part = analyze.analyze(problem, y[:half], calc_second_order=second_order, num_resamples=num_resamples,
                               conf_level=conf_level, seed=boot)  # fmt: skip
        for j, f in enumerate(fs):
            rows.append({"output": o, "parameter": f.name, "S1": full["S1"][j], "S1_conf": full["S1_conf"][j],
                         "ST": full["ST"][j], "ST_conf": full["ST_conf"][j], "S1_half": part["S1"][j],
                         "ST_half": part["ST"][j]})  # fmt: skip
    idx = pd.DataFrame(rows).set_index(["output", "parameter"]) if rows else pd.DataFrame()
    meta = {"runs": len(x), "n": int(n), "seconds": seconds, "model": frame.attrs["model"], "seed": seed,
            "conf_level": conf_level, "rtol": rtol}  # fmt: skip
    return SensitivityResult("sobol", idx, frame, tuple(fs), tuple(skipped), meta)


def morris(
    vehicle: Any,
    factors: Mapping[str, Any] | Sequence[Factor],
    trajectories: int = 20,
    outputs: Sequence[str] | None = None,
    model: str | None = None,
    speeds: tuple[float, float] = (0.0, 25.0),
    seed: int = 0,
    num_levels: int = 4,
    num_resamples: int = 1000,
    conf_level: float = 0.95,
    rtol: float = STUDY_RTOL,
    chunk_size: int = 2048,
    checkpoint: str | Path | None = None,
    client: Any = None,
    progress: bool | None = None,
    threads: int | None = None,
) -> SensitivityResult:
    """Morris elementary-effects screening (SALib ``sample.morris``, ``analyze.morris``).

    ``trajectories (k + 1)`` runs for ``k`` factors. ``mu_star`` (mean absolute elementary
    effect, in the output's unit, the factor scaled to its range) ranks the factors;
    ``sigma`` large against ``mu_star`` flags interactions or non-linearity.

    Parameters
    ----------
    vehicle, factors, outputs, model, speeds, seed
        As :func:`sobol`.
    num_resamples, conf_level, rtol, chunk_size, checkpoint, client, progress, threads
        As :func:`sobol`.
    trajectories : int, default 20
        Number of trajectories (>= 2).
    num_levels : int, default 4
        Grid levels of each factor.

    Returns
    -------
    SensitivityResult
        ``indices``: ``mu``, ``mu_star``, ``mu_star_conf``, ``sigma`` per (output, parameter).

    Examples
    --------
    >>> r = morris("benchmark", {"c": {"low": 0.07, "high": 0.09}, "mB": {"low": 80, "high": 90}},
    ...            trajectories=4, outputs=["weave_speed"], progress=False)
    >>> r.meta["runs"], bool(r.indices.loc[("weave_speed", "c"), "mu_star"] > 0.1)
    (12, True)
    """
    import time

    from SALib.analyze import morris as analyze
    from SALib.sample import morris as sample

    fs = list(factors) if not isinstance(factors, Mapping) else factors_from(factors)
    if isinstance(trajectories, bool) or not isinstance(trajectories, (int, np.integer)) or trajectories < 2:
        raise invalid("trajectories", trajectories, "an integer >= 2")
    problem = _problem(fs)
    u = sample.sample(problem, int(trajectories), num_levels=num_levels, seed=seed)
    x = np.column_stack([f.transform(0.001 + 0.998 * u[:, j] if f.dist == "normal" else u[:, j])
                         for j, f in enumerate(fs)])  # fmt: skip
    t0 = time.perf_counter()
    frame = _evaluate(vehicle, fs, x, model, speeds, rtol, chunk_size, checkpoint, client, progress, threads,
                      {"method": "morris", "n": int(trajectories), "seed": seed}, "bikestab morris")  # fmt: skip
    seconds = time.perf_counter() - t0
    ok, skipped = _outputs(frame, outputs)
    rows = []
    for o in ok:
        r = analyze.analyze(problem, u, frame[o].to_numpy(dtype=float), num_resamples=num_resamples,
                            conf_level=conf_level, num_levels=num_levels, seed=_bootstrap_seed(seed))  # fmt: skip
        for j, f in enumerate(fs):
            rows.append({"output": o, "parameter": f.name, "mu": r["mu"][j], "mu_star": r["mu_star"][j],
                         "mu_star_conf": r["mu_star_conf"][j], "sigma": r["sigma"][j]})  # fmt: skip
    idx = pd.DataFrame(rows).set_index(["output", "parameter"]) if rows else pd.DataFrame()
    meta = {"runs": len(x), "n": int(trajectories), "seconds": seconds, "model": frame.attrs["model"],
            "seed": seed, "conf_level": conf_level, "rtol": rtol}  # fmt: skip
    return SensitivityResult("morris", idx, frame, tuple(fs), tuple(skipped), meta)


def relative_factors(vehicle: Any, names: Sequence[str], rel: float = 0.02,
                     model: str | None = None) -> dict[str, dict[str, float]]:  # fmt: skip
    """Uniform ranges ``nominal (1 +/- rel)`` of parameters of a vehicle, keeping every
    wheel's inertia valid (``Iyy <= 2 Ixx`` holds with equality for a thin disc): the wheel
    ``Ixx`` varies over ``[1, 1 + rel]``, ``Iyy`` over ``[1 - rel, 1]`` times nominal.

    Parameters
    ----------
    vehicle : Vehicle, Bicycle or str
    names : sequence of str
        Parameter names.
    rel : float, default 0.02
        Relative half-width.
    model : str or None
        Model kind (for the base values).

    Returns
    -------
    dict of str to dict
        ``name -> {"low": ..., "high": ...}``.

    Examples
    --------
    >>> r = relative_factors("benchmark", ["c", "IRxx", "IRyy"])
    >>> [round(r[k]["low"], 5) for k in ("c", "IRxx", "IRyy")]
    [0.0784, 0.0603, 0.1176]
    """
    from bikestab.studies.samples import nominal_values

    spec = sample_spec(vehicle, [], np.zeros((1, 0)), model)
    x0 = nominal_values(spec, list(names))
    out = {}
    for name, x in zip(names, x0, strict=True):
        lo, hi = (1.0, 1.0 + rel) if name in ("IRxx", "IFxx") else (1.0 - rel, 1.0) if name in ("IRyy", "IFyy") \
            else (1.0 - rel, 1.0 + rel)  # fmt: skip
        a, b = sorted((x * lo, x * hi))
        if a == b:
            a, b = x - rel, x + rel
        out[name] = {"low": float(a), "high": float(b)}
    return out
