"""Propagation of parameter uncertainties to critical speeds, indexes and eigenvalues."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from bikestab.errors import invalid
from bikestab.studies.samples import SAMPLE_OUTPUTS, SampleSpec, evaluate_samples, nominal_values, sample_spec
from bikestab.uncertainty import linear

#: Critical speeds differentiated implicitly (output -> crossing kind of the eigenvalue).
CRITICAL = {"weave_speed": "oscillatory", "capsize_speed": "real", "wobble_speed": "oscillatory"}
#: Default properties whose probability Monte Carlo reports: label -> (kind, v_min, v_max).
PROPERTIES = {
    "self-stable somewhere in 0-10 m/s": ("self_stable_somewhere", 0.0, 10.0),
    "wobble stable up to 25 m/s": ("wobble_stable", 0.0, 25.0),
}
PROPERTY_KINDS = ("self_stable_somewhere", "wobble_stable")


@dataclass(frozen=True)
class Propagation:
    """Result of :func:`propagate`.

    Attributes
    ----------
    table : pandas.DataFrame
        One row per output: ``nominal``, ``mean``, ``std`` and (Monte Carlo) ``q2.5``,
        ``q97.5``; ``derivative`` says how the linear derivative was obtained
        (``"exact"``: eigenvector / implicit differentiation, ``"numerical"``: central
        difference of the core's index).
    method : {"linear", "montecarlo"}
    names : tuple of str
        The uncertain parameters.
    sigma : numpy.ndarray
        Their standard uncertainties, shape ``(k,)``.
    correlation : numpy.ndarray
        Their correlation matrix, ``(k, k)``.
    jacobian : pandas.DataFrame or None
        Linear: outputs x parameters, d output / d parameter.
    covariance : pandas.DataFrame
        Covariance of the outputs (linear: ``J S J^T``; Monte Carlo: of the samples).
    samples : pandas.DataFrame or None
        Monte Carlo: every sample's parameters and outputs.
    probabilities : pandas.Series
        Monte Carlo: label -> probability that the property holds (empty for linear).

    Examples
    --------
    >>> from bikestab import Bicycle
    >>> bike = Bicycle.from_dict(Bicycle.benchmark().to_dict(), uncertainty={"c": 0.002})
    >>> r = propagate(bike, outputs=["weave_speed"])
    >>> round(float(r.table.loc["weave_speed", "std"]), 4)  # 11.48 m/s per m of trail x 2 mm
    0.023
    """

    table: pd.DataFrame
    method: str
    names: tuple[str, ...]
    sigma: np.ndarray
    correlation: np.ndarray
    jacobian: pd.DataFrame | None
    covariance: pd.DataFrame
    samples: pd.DataFrame | None = None
    probabilities: pd.Series = field(default_factory=lambda: pd.Series(dtype=float))

    def ufloats(self) -> dict[str, Any]:
        """The outputs as correlated ``uncertainties`` numbers (needs that package).

        Returns
        -------
        dict of str to uncertainties.UFloat
            Output -> value +/- standard uncertainty, correlated as :attr:`covariance`
            (nominal value: the nominal for linear, the mean for Monte Carlo).

        Raises
        ------
        ImportError
            ``uncertainties`` is not installed.

        Examples
        --------
        >>> from bikestab import Bicycle
        >>> bike = Bicycle.from_dict(Bicycle.benchmark().to_dict(), uncertainty={"c": 0.002})
        >>> u = propagate(bike, outputs=["weave_speed", "capsize_speed"]).ufloats()
        >>> d = u["capsize_speed"] - u["weave_speed"]  # correlated: smaller than the sum
        >>> round(d.n, 4), round(d.s, 4)
        (1.7319, 0.0348)
        """
        from uncertainties import correlated_values

        col = "nominal" if self.method == "linear" else "mean"
        ok = [k for k in self.table.index if np.isfinite(self.table.loc[k, col])]
        cov = self.covariance.loc[ok, ok].to_numpy()
        vals = correlated_values(self.table.loc[ok, col].to_numpy(dtype=float), np.nan_to_num(cov))
        return dict(zip(ok, vals, strict=True))


def _vehicle_of(obj: Any) -> Any:
    """A Vehicle from a Vehicle, Bicycle, name/file, or a Whipple/Extended model."""
    from bikestab.extended import Extended
    from bikestab.vehicle import Vehicle
    from bikestab.whipple import Whipple

    if isinstance(obj, Whipple):
        return Vehicle.from_bicycle(obj.bike).with_kind("whipple")
    if isinstance(obj, Extended):
        veh = Vehicle.from_bicycle(obj.bike).with_tyre(obj.front_tyre, obj.rear_tyre)
        veh = veh.with_compliance(obj.compliance).with_c_delta(obj.c_delta)
        return veh.with_kind("rigid" if obj.rigid_front else "extended")
    if isinstance(obj, (Vehicle, str, Path)) or type(obj).__name__ == "Bicycle":
        return Vehicle.load(obj)
    raise TypeError(f"model_or_vehicle must be a Vehicle, Bicycle, name, file, Whipple or Extended, got "
                    f"{type(obj).__name__}")  # fmt: skip


def _uncertain(spec0: SampleSpec, veh: Any, sigma: Mapping[str, float] | None) -> tuple[tuple[str, ...], np.ndarray]:
    given = dict(veh.bike.uncertainty if sigma is None else sigma)
    if not given:
        raise invalid("sigma", {}, "a mapping name -> standard uncertainty",
                      "sigma: no uncertainties (the bicycle has none; pass sigma={name: std})")  # fmt: skip
    from bikestab.studies.samples import parameter_names

    allowed = parameter_names(spec0.model)
    for k, s in given.items():
        if k not in allowed:
            raise invalid(f"sigma[{k!r}]", s, allowed, f"sigma: {k!r} is not a parameter of the {spec0.model} model")
        if not (np.isfinite(s) and s >= 0):
            raise invalid(f"sigma[{k!r}]", s, "a finite standard uncertainty >= 0")
    names = tuple(k for k in allowed if k in given and given[k] > 0)
    return names, np.array([given[k] for k in names], dtype=float)


def _correlation(correlation: Any, names: Sequence[str]) -> np.ndarray:
    k = len(names)
    if correlation is None:
        return np.eye(k)
    if isinstance(correlation, pd.DataFrame):
        correlation = correlation.loc[list(names), list(names)].to_numpy()
    r = np.asarray(correlation, dtype=float)
    if r.shape != (k, k) or not np.all(np.isfinite(r)) or not np.allclose(r, r.T) or \
            not np.allclose(np.diag(r), 1.0) or np.linalg.eigvalsh(r).min() < -1e-12:  # fmt: skip
        raise invalid("correlation", r.shape, f"a symmetric positive semi-definite ({k}, {k}) matrix with unit "
                      f"diagonal (parameters in the order {list(names)})")  # fmt: skip
    return r


def _eig_outputs(eigenvalues: Mapping[str, Sequence[float]] | None) -> list[tuple[str, float]]:
    out = []
    for mode, speeds in (eigenvalues or {}).items():
        for v in np.atleast_1d(np.asarray(speeds, dtype=float)):
            if not np.isfinite(v):
                raise invalid(f"eigenvalues[{mode!r}]", v, "finite speeds [m/s]")
            out.append((str(mode), float(v)))
    return out


def _mode_targets(veh: Any, kind: str, eig: list[tuple[str, float]]) -> dict[tuple[str, float], complex]:
    """Nominal eigenvalue of each (mode, speed) from a tracked sweep of the base vehicle."""
    if not eig:
        return {}
    model = veh.model(kind)
    speeds = sorted({v for _, v in eig})
    grid = np.unique(np.concatenate([np.linspace(0.0, max(speeds), 201), speeds]))
    modes = model.sweep(grid).modes
    out = {}
    for mode, v in eig:
        if mode not in modes:
            raise invalid(f"eigenvalues[{mode!r}]", mode, sorted(modes), f"eigenvalues: no mode {mode!r} in the "
                          f"{kind} model")  # fmt: skip
        out[(mode, v)] = complex(modes[mode][int(np.searchsorted(grid, v))])
    return out


def propagate(
    model_or_vehicle: Any,
    outputs: Sequence[str] | None = None,
    method: str = "linear",
    n: int = 1000,
    seed: int | None = 0,
    correlation: Any = None,
    sampling: str = "random",
    sigma: Mapping[str, float] | None = None,
    model: str | None = None,
    speeds: tuple[float, float] = (0.0, 25.0),
    eigenvalues: Mapping[str, Sequence[float]] | None = None,
    properties: Mapping[str, tuple[str, float, float]] | None = None,
    rtol: float = 1e-8,
    chunk_size: int = 1024,
    client: Any = None,
    progress: bool | None = None,
    threads: int | None = None,
) -> Propagation:
    """Propagate parameter uncertainties to critical speeds, indexes and eigenvalues.

    The parameters are normal with the nominal values as means, standard uncertainties
    ``sigma`` (default: the bicycle's own, :attr:`Bicycle.uncertainty`) and a correlation
    matrix (default: independent). ``"linear"``: first-order, ``cov(y) = J S J^T`` with
    the derivatives of :mod:`bikestab.uncertainty.linear` (eigenvalues and critical speeds
    exact from eigenvectors and implicit differentiation; areas and ranges by a central
    difference of the core's index). ``"montecarlo"``: ``n`` samples (random or Latin
    hypercube) through the batched core (:func:`bikestab.studies.samples.evaluate_samples`:
    chunked, parallel, ``client=`` for dask), seeded and reproducible.

    Parameters
    ----------
    model_or_vehicle : Vehicle, Bicycle, str, Whipple or Extended
        The vehicle (or a name/file, or a model whose parts are used).
    outputs : sequence of str or None
        Of :data:`bikestab.studies.samples.SAMPLE_OUTPUTS`; None: all of the model
        but the 0/1 ``wobble_unstable`` (and without the wobble ones for the Whipple
        model).
    method : {"linear", "montecarlo"}, default "linear"
    n : int, default 1000
        Monte Carlo samples (>= 2).
    seed : int or None, default 0
        Seed of the samples (same seed, same results).
    correlation : array_like or pandas.DataFrame or None
        Correlation matrix of the uncertain parameters (in the order of
        :attr:`Propagation.names`, or labelled); None: independent.
    sampling : {"random", "lhs"}, default "random"
        Monte Carlo: independent draws or a Latin hypercube (of the standard normals).
    sigma : Mapping[str, float] or None
        Parameter -> standard uncertainty (SI units); any bicycle, tyre (both tyres) or
        compliance parameter or ``c_delta``. None: the bicycle's own.
    model : {"whipple", "extended", "rigid"} or None
        Model kind; None: the vehicle's own.
    speeds : tuple of (float, float), default (0.0, 25.0)
        Range of the indexes and critical speeds [m/s].
    eigenvalues : Mapping[str, sequence of float] or None
        Mode -> speeds [m/s]: adds the outputs ``re(mode@v)`` and ``im(mode@v)`` [1/s].
    properties : Mapping[str, tuple of (str, float, float)] or None
        Monte Carlo: label -> ``(kind, v_min, v_max)`` with kind ``"self_stable_somewhere"``
        or ``"wobble_stable"``; None: :data:`PROPERTIES` (the wobble one only with tyres).
    rtol : float, default 1e-8
        Relative tolerance of the indexes.
    chunk_size : int, default 1024
        Samples per core call.
    client : dask.distributed.Client or None
        Monte Carlo on this cluster.
    progress : bool or None
        Progress bar (None: from 4 chunks on).
    threads : int or None
        Worker threads.

    Returns
    -------
    Propagation
        ``table`` (DataFrame, one row per output), Jacobian or samples, covariance,
        probabilities; :meth:`Propagation.ufloats`.

    Raises
    ------
    InvalidParameterError
        A bad method, sampling, output, sigma, correlation, ``n`` or mode name.
    TypeError
        ``model_or_vehicle`` of the wrong type.

    Examples
    --------
    >>> from bikestab import Bicycle
    >>> bike = Bicycle.from_dict(Bicycle.benchmark().to_dict(), uncertainty={"c": 0.002, "mB": 1.0})
    >>> lin = propagate(bike, outputs=["weave_speed", "capsize_speed"])
    >>> lin.table["std"].round(4).tolist()
    [0.0275, 0.0631]
    >>> mc = propagate(bike, outputs=["weave_speed", "capsize_speed"], method="montecarlo", n=400, seed=1)
    >>> mc.table["std"].round(2).tolist(), round(float(mc.probabilities.iloc[0]), 2)
    ([0.03, 0.06], 1.0)
    """
    if method not in ("linear", "montecarlo"):
        raise invalid("method", method, ("linear", "montecarlo"))
    if sampling not in ("random", "lhs"):
        raise invalid("sampling", sampling, ("random", "lhs"))
    if method == "montecarlo" and (isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 2):
        raise invalid("n", n, "an integer >= 2")
    veh = _vehicle_of(model_or_vehicle)
    spec0 = sample_spec(veh, [], np.zeros((1, 0)), model, speeds, rtol, chunk_size)
    kind = spec0.model
    default = [o for o in SAMPLE_OUTPUTS if (kind != "whipple" or "wobble" not in o) and o != "wobble_unstable"]
    outs = list(default if outputs is None else outputs)
    for o in outs:
        if o not in SAMPLE_OUTPUTS:
            raise invalid("outputs", o, SAMPLE_OUTPUTS)
    eig = _eig_outputs(eigenvalues)
    names, sd = _uncertain(spec0, veh, sigma)
    corr = _correlation(correlation, names)
    x0 = nominal_values(spec0, names)
    spec = sample_spec(veh, names, x0[None, :], kind, speeds, rtol, chunk_size)
    targets = _mode_targets(_base_of(spec), kind, eig)
    nominal = evaluate_samples(spec, progress=False, threads=threads).iloc[0]
    labels = outs + [f"{p}({m}@{v:g})" for m, v in eig for p in ("re", "im")]
    cov_x = np.outer(sd, sd) * corr
    jac, how = _jacobian(spec, x0, sd, outs, eig, targets, nominal, threads)
    nom = {o: float(nominal[o]) for o in outs}
    for (m, v), lam in targets.items():
        nom[f"re({m}@{v:g})"], nom[f"im({m}@{v:g})"] = lam.real, lam.imag
    table = pd.DataFrame({"nominal": [nom[o] for o in labels]}, index=labels)
    table["derivative"] = [how.get(o, "exact") for o in labels]
    if method == "linear":
        j = np.array([jac[o] for o in labels])
        cov = j @ cov_x @ j.T
        table["mean"] = table["nominal"]
        table["std"] = np.sqrt(np.clip(np.diag(cov), 0.0, None))
        return Propagation(table=table[["nominal", "mean", "std", "derivative"]], method=method, names=names,
                           sigma=sd, correlation=corr, jacobian=pd.DataFrame(j, index=labels, columns=list(names)),
                           covariance=pd.DataFrame(cov, index=labels, columns=labels))  # fmt: skip
    x = _draw(x0, sd, corr, n, seed, sampling)
    mc = sample_spec(veh, names, x, kind, speeds, rtol, chunk_size, extra={"seed": seed, "sampling": sampling})
    frame = evaluate_samples(mc, client=client, progress=progress, threads=threads, desc="bikestab montecarlo")
    for (m, v), lam in targets.items():
        ev = _sample_eigenvalues(mc, v, threads)
        pred = lam + (x - x0) @ np.array([jac[f"re({m}@{v:g})"][j] + 1j * jac[f"im({m}@{v:g})"][j]
                                          for j in range(len(names))])  # fmt: skip
        pick = ev[np.arange(len(x)), np.argmin(np.abs(ev - pred[:, None]), axis=1)]
        frame[f"re({m}@{v:g})"], frame[f"im({m}@{v:g})"] = pick.real, pick.imag
    y = frame[labels]
    table["mean"] = y.mean().to_numpy()
    table["std"] = y.std(ddof=1).to_numpy()
    table["q2.5"] = y.quantile(0.025).to_numpy()
    table["q97.5"] = y.quantile(0.975).to_numpy()
    table["n_valid"] = y.notna().sum().to_numpy()
    probs = _probabilities(mc, frame, properties, threads, progress, client)
    return Propagation(table=table[["nominal", "mean", "std", "q2.5", "q97.5", "n_valid", "derivative"]],
                       method=method, names=names, sigma=sd, correlation=corr, jacobian=None,
                       covariance=y.cov(), samples=frame, probabilities=probs)  # fmt: skip


def _jacobian(spec: SampleSpec, x0: np.ndarray, sd: np.ndarray, outs: list[str], eig: list[tuple[str, float]],
              targets: Mapping[tuple[str, float], complex], nominal: pd.Series,
              threads: int | None) -> tuple[dict[str, np.ndarray], dict[str, str]]:  # fmt: skip
    k = len(x0)
    jac: dict[str, np.ndarray] = {}
    how: dict[str, str] = {}
    for o in outs:
        if o in CRITICAL:
            jac[o] = linear.critical_speed_derivative(spec, x0, float(nominal[o]), CRITICAL[o])
    if "self_stability_range" in outs:
        jac["self_stability_range"] = linear.range_derivative(spec, x0, spec.v_min, spec.v_max, spec.rtol)
    areas = [o for o in outs if o.endswith("_area")]
    if areas:
        d = linear.area_derivatives(spec, x0, spec.v_min, spec.v_max, rtol=spec.rtol)
        for o in areas:
            jac[o] = d.get(o, np.full(k, np.nan))
            how[o] = "exact (quadrature of the eigenvalue derivatives)"
    numeric = [o for o in outs if o not in CRITICAL and o != "self_stability_range" and o not in areas]
    if numeric:
        hi = linear.steps(x0, sd, linear.INDEX_STEP)
        rows = np.repeat(x0[None, :], 2 * k, axis=0)
        for j in range(k):
            rows[2 * j, j] += hi[j]
            rows[2 * j + 1, j] -= hi[j]
        fd = sample_spec(_base_of(spec), spec.names, rows, spec.model, (spec.v_min, spec.v_max),
                         min(spec.rtol, linear.INDEX_RTOL), spec.chunk_size)  # fmt: skip
        y = evaluate_samples(fd, progress=False, threads=threads)
        for o in numeric:
            v = y[o].to_numpy(dtype=float)
            jac[o] = (v[0::2] - v[1::2]) / (2 * hi)
            how[o] = f"numerical (central difference, relative step {linear.INDEX_STEP:g}, rtol {fd.rtol:g})"
    for m, v in eig:
        a, da, _ = linear.matrix_derivatives(spec, x0, [v])
        _, d = linear.eigen_derivative(a[0], da[:, 0], targets[(m, v)])
        jac[f"re({m}@{v:g})"], jac[f"im({m}@{v:g})"] = d.real, d.imag
    return jac, how


def _base_of(spec: SampleSpec) -> Any:
    from bikestab.studies.samples import base_vehicle

    return base_vehicle(spec)


def _draw(x0: np.ndarray, sd: np.ndarray, corr: np.ndarray, n: int, seed: int | None, sampling: str) -> np.ndarray:
    from scipy.stats import norm, qmc

    k = len(x0)
    if sampling == "lhs":
        z = norm.ppf(qmc.LatinHypercube(d=k, seed=np.random.default_rng(seed)).random(n))
    else:
        z = np.random.default_rng(seed).standard_normal((n, k))
    w, q = np.linalg.eigh(corr)  # semi-definite allowed (a Cholesky factor may not exist)
    root = q * np.sqrt(np.clip(w, 0.0, None))
    return x0 + (z @ root.T) * sd


def _sample_eigenvalues(spec: SampleSpec, v: float, threads: int | None) -> np.ndarray:
    from bikestab import _core
    from bikestab.studies.samples import arrays_of

    a = arrays_of(spec, {nm: spec.samples[:, j] for j, nm in enumerate(spec.names)}, spec.size)
    speeds = np.array([v])
    if spec.model == "whipple":
        return np.asarray(_core.whipple_eigenvalues(a["bikes"], speeds, threads))[:, 0, :]
    sets = {k: a[k] for k in ("bikes", "front", "rear", "compliance", "c_delta")}
    return np.asarray(_core.extended_eigenvalues(sets, speeds, threads))[:, 0, :]


def _probabilities(spec: SampleSpec, frame: pd.DataFrame, properties: Any, threads: int | None,
                   progress: bool | None, client: Any) -> pd.Series:  # fmt: skip
    props = dict(PROPERTIES if properties is None else properties)
    if properties is None and spec.model == "whipple":
        props.pop("wobble stable up to 25 m/s")
    out = {}
    for label, p in props.items():
        kind, a, b = p
        if kind not in PROPERTY_KINDS:
            raise invalid(f"properties[{label!r}]", kind, PROPERTY_KINDS)
        if (float(a), float(b)) == (spec.v_min, spec.v_max):
            y = frame
        else:
            other = sample_spec(_base_of(spec), spec.names, spec.samples, spec.model, (a, b), spec.rtol,
                                spec.chunk_size)  # fmt: skip
            y = evaluate_samples(other, client=client, progress=progress, threads=threads, desc=label)
        ok = y["self_stability_range"] > 0 if kind == "self_stable_somewhere" else y["wobble_unstable"] == 0
        out[label] = float(ok.mean()) if kind == "self_stable_somewhere" or spec.model == "extended" else np.nan
    return pd.Series(out, dtype=float)
