"""Batched evaluation of arbitrary parameter samples (rows of a matrix), the engine of the
Monte Carlo propagation (:mod:`bikestab.uncertainty`) and of the global sensitivity
studies (:mod:`bikestab.studies.sensitivity`).

A grid (:mod:`bikestab.studies.grid`) is a Cartesian product of levels; a sample is any
``(n, k)`` matrix of values of ``k`` named parameters. Both are evaluated the same way: in
fixed chunks of rows, each chunk one parallel call into the Rust core
(:func:`bikestab.studies.batch.evaluate_points`), optionally checkpointed (the folder layout
and verification of :mod:`bikestab.studies.checkpoint`), on a ``dask.distributed`` cluster
(``client=``) and with a progress bar.
"""

from __future__ import annotations

import hashlib
import json
import warnings
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from bikestab.bicycle import PARAMETER_NAMES
from bikestab.kinds import check_kind
from bikestab.studies.batch import recorded_tolerance, tolerance_setting
from bikestab.tyres import COMPLIANCE_NAMES, EXTRA_NAMES, TYRE_NAMES, Compliance
from bikestab.vehicle import Vehicle

#: The per-sample output columns of :func:`evaluate_samples`, in order: the indexes of
#: :func:`bikestab.studies.batch.evaluate_points` (areas [1/s * m/s], speeds [m/s],
#: ``wobble_unstable`` 0/1) and the critical speeds taken from its events.
SAMPLE_OUTPUTS: tuple[str, ...] = (
    "weave_speed", "capsize_speed", "wobble_speed", "weave_area", "capsize_area", "wobble_area",
    "self_stability_area", "self_stability_range", "wobble_unstable",
)  # fmt: skip


def parameter_names(model: str) -> tuple[str, ...]:
    """Names a sample may vary for a model kind.

    Parameters
    ----------
    model : {"whipple", "extended", "rigid"}
        Model kind.

    Returns
    -------
    tuple of str
        The 26 bicycle parameters and ``c_delta``; with tyres (``"extended"``, ``"rigid"``)
        the tyre names (both tyres at once); for ``"extended"`` the compliance names.

    Examples
    --------
    >>> len(parameter_names("whipple")), len(parameter_names("rigid")), parameter_names("extended")[-3:]
    (27, 34, ('k_beta', 'c_beta', 'h_beta'))
    """
    names = (*PARAMETER_NAMES, "c_delta")
    if check_kind(model, "model") != "whipple":
        names += TYRE_NAMES
    if model == "extended":
        names += COMPLIANCE_NAMES
    return names


@dataclass(frozen=True, eq=False)
class SampleSpec:
    """Everything the results of a sample depend on (and so its checkpoint).

    Attributes
    ----------
    model : {"whipple", "extended", "rigid"}
        Model kind.
    bike, front_tyre, rear_tyre, compliance : dict of str to float
        Base values of the parameters not sampled (SI units).
    c_delta : float
        Base steering damper [N m s/rad].
    names : tuple of str
        The sampled parameters (columns of ``samples``).
    samples : numpy.ndarray
        Shape ``(n, len(names))``, SI units.
    v_min, v_max : float
        Speed range of the indexes [m/s].
    rtol : float
        Relative tolerance of the indexes.
    chunk_size : int
        Rows per core call and per checkpoint file.
    extra : tuple of (str, Any)
        Further settings recorded in the checkpoint (e.g. the sampling method and seed), and
        ``triangle_tolerance``, the inertia excess the base bicycle was loaded with
        (:attr:`Bicycle.triangle_tolerance`; present only when nonzero, so a sample of a
        rigid-body bicycle keeps its digest).
    aero : dict of str to float or None, default None
        The base vehicle's aerodynamics (:data:`bikestab.aero.AERO_NAMES`), or None.
    rider_lean : dict of str to float or None, default None
        The base vehicle's rider-lean hinge (:data:`bikestab.rider_lean.RIDER_LEAN_NAMES`),
        or None (a rigid rider).

    Examples
    --------
    >>> import numpy as np
    >>> spec = sample_spec("benchmark", ["c"], np.array([[0.06], [0.08], [0.10]]), chunk_size=2)
    >>> spec.size, spec.n_chunks, spec.chunk_points(1)[1]["c"].tolist()
    (3, 2, [0.1])
    """

    model: str
    bike: dict[str, float]
    front_tyre: dict[str, float]
    rear_tyre: dict[str, float]
    compliance: dict[str, float]
    c_delta: float
    names: tuple[str, ...]
    samples: np.ndarray
    v_min: float
    v_max: float
    rtol: float
    chunk_size: int
    extra: tuple[tuple[str, Any], ...] = field(default=())
    aero: dict[str, float] | None = None
    rider_lean: dict[str, float] | None = None

    @property
    def size(self) -> int:
        """Number of samples (rows)."""
        return int(self.samples.shape[0])

    @property
    def n_chunks(self) -> int:
        """Number of chunks."""
        return -(-self.size // self.chunk_size)

    def fields(self) -> dict[str, Any]:
        """The specification as JSON values (the samples as their shape and SHA-256).

        Returns
        -------
        dict
            Every field, ``samples`` replaced by ``{"shape": ..., "sha256": ...}``, plus
            ``version`` (``bikestab.__version__``).

        Examples
        --------
        >>> import numpy as np
        >>> f = sample_spec("benchmark", ["c"], np.array([[0.06], [0.08]])).fields()
        >>> f["names"], f["samples"]["shape"]
        (['c'], [2, 1])
        """
        import bikestab

        a = np.ascontiguousarray(self.samples, dtype=float)
        d = {k: getattr(self, k) for k in self.__dataclass_fields__ if k != "samples"}
        d = json.loads(json.dumps(d, default=repr))
        d["samples"] = {"shape": list(a.shape), "sha256": hashlib.sha256(a.tobytes()).hexdigest()}
        d["version"] = bikestab.__version__
        return d

    def digest(self) -> str:
        """SHA-256 of :meth:`fields` (64 hexadecimal digits).

        Returns
        -------
        str
            Equal specifications give equal digests.

        Examples
        --------
        >>> import numpy as np
        >>> a = sample_spec("benchmark", ["c"], np.array([[0.06]])).digest()
        >>> a == sample_spec("benchmark", ["c"], np.array([[0.06]])).digest(), len(a)
        (True, 64)
        """
        return hashlib.sha256(json.dumps(self.fields(), sort_keys=True).encode()).hexdigest()

    def chunk_points(self, i: int) -> tuple[np.ndarray, dict[str, np.ndarray]]:
        """Row indices of chunk ``i`` and the sampled values of those rows.

        Parameters
        ----------
        i : int
            Chunk index, ``0 <= i < n_chunks``.

        Returns
        -------
        rows : numpy.ndarray
            Shape ``(m,)``, ``m <= chunk_size``.
        values : dict of str to numpy.ndarray
            Parameter name -> its values at those rows, shape ``(m,)``.

        Examples
        --------
        >>> import numpy as np
        >>> spec = sample_spec("benchmark", ["c"], np.array([[0.06], [0.08], [0.1]]), chunk_size=2)
        >>> spec.chunk_points(0)[0].tolist()
        [0, 1]
        """
        lo = i * self.chunk_size
        rows = np.arange(lo, min(lo + self.chunk_size, self.size))
        return rows, {n: np.asarray(self.samples[rows, j], dtype=float) for j, n in enumerate(self.names)}


def sample_spec(
    vehicle: Any,
    names: Any,
    samples: np.ndarray,
    model: str | None = None,
    speeds: tuple[float, float] = (0.0, 25.0),
    rtol: float = 1e-8,
    chunk_size: int = 1024,
    extra: Mapping[str, Any] | None = None,
) -> SampleSpec:
    """Validate a sample and build its :class:`SampleSpec`.

    Parameters
    ----------
    vehicle : Vehicle or Bicycle or str
        The base vehicle (a name or file for :meth:`Vehicle.load`); its parts give the
        values not sampled.
    names : sequence of str
        Sampled parameters (:func:`parameter_names` of the model), one per column.
    samples : array_like
        Shape ``(n, len(names))``, finite, SI units.
    model : {"whipple", "extended", "rigid"} or None, default None
        Model kind; None: the vehicle's own (``"extended"`` without compliance becomes
        ``"rigid"``).
    speeds : tuple of (float, float), default (0.0, 25.0)
        Speed range of the indexes [m/s], ``v_min < v_max``.
    rtol : float, default 1e-8
        Relative tolerance of the indexes, in (0, 1).
    chunk_size : int, default 1024
        Rows per core call, >= 1.
    extra : Mapping or None
        Further settings to record.

    Returns
    -------
    SampleSpec

    Raises
    ------
    InvalidParameterError
        An unknown name, a sample of the wrong shape or not finite, a bad range,
        tolerance or chunk size.

    Examples
    --------
    >>> import numpy as np
    >>> sample_spec("benchmark", ["C_alpha"], np.array([[12.0]]), model="extended").model
    'extended'
    """
    from bikestab.errors import invalid, shorten
    from bikestab.studies.grid import grid_vehicle

    veh = grid_vehicle(vehicle, model)
    allowed = parameter_names(veh.kind)
    names = tuple(names)
    for n in names:
        if n not in allowed:
            raise invalid("names", n, allowed, f"names: {n!r} is not a parameter of the {veh.kind} model")
    x = np.asarray(samples, dtype=float)
    if x.ndim != 2 or x.shape[1] != len(names) or x.shape[0] < 1:
        raise invalid("samples", x.shape, f"shape (n >= 1, {len(names)})", f"samples: shape {x.shape}, "
                      f"need (n >= 1, {len(names)}) for the names {shorten(list(names))}")  # fmt: skip
    if not np.all(np.isfinite(x)):
        raise invalid("samples", "non-finite", "finite values", "samples: every value must be finite")
    v_min, v_max = (float(s) for s in speeds)
    if not (np.isfinite(v_min) and np.isfinite(v_max) and v_min < v_max):
        raise invalid("speeds", speeds, "v_min < v_max, finite")
    if not 0 < rtol < 1:
        raise invalid("rtol", rtol, "(0, 1)")
    if isinstance(chunk_size, bool) or int(chunk_size) < 1:
        raise invalid("chunk_size", chunk_size, ">= 1")
    comp = (veh.compliance or Compliance.nominal()).to_dict()
    from bikestab.studies.grid import _tyre_dict

    settings = {**(extra or {}), **tolerance_setting(veh.bike)}

    return SampleSpec(
        model=veh.kind, bike=veh.bike.to_dict(), front_tyre=_tyre_dict(veh.front_tyre),
        rear_tyre=_tyre_dict(veh.rear_tyre), compliance=comp, c_delta=veh.c_delta, names=names,
        samples=np.ascontiguousarray(x), v_min=v_min, v_max=v_max, rtol=float(rtol), chunk_size=int(chunk_size),
        extra=tuple(sorted(settings.items())), aero=None if veh.aero is None else veh.aero.to_dict(),
        rider_lean=None if veh.rider_lean is None else veh.rider_lean.to_dict(),
    )  # fmt: skip


def nominal_values(spec: SampleSpec, names: Any) -> np.ndarray:
    """Base values of parameters in a sample's base vehicle (a tyre name: the front tyre's).

    Parameters
    ----------
    spec : SampleSpec
        The base vehicle.
    names : sequence of str
        Parameter names.

    Returns
    -------
    numpy.ndarray
        Shape ``(len(names),)``, SI units.

    Examples
    --------
    >>> spec = sample_spec("benchmark", [], np.zeros((1, 0)), model="extended")
    >>> nominal_values(spec, ["c", "C_alpha", "k_beta", "c_delta"]).round(3).tolist()
    [0.08, 12.753, 2800.0, 0.0]
    """

    def value(n: str) -> float:
        if n == "c_delta":
            return spec.c_delta
        if n in TYRE_NAMES:
            return spec.front_tyre[n]
        if n in COMPLIANCE_NAMES:
            return spec.compliance[n]
        return spec.bike[n]

    return np.array([value(n) for n in names], dtype=float)


def arrays_of(spec: SampleSpec, values: Mapping[str, np.ndarray], n: int) -> dict[str, np.ndarray | None]:
    """Keyword arguments of :func:`~bikestab.studies.batch.evaluate_points` for ``n`` rows
    of ``values`` over the base of ``spec`` (``sigma_gamma`` follows ``sigma_alpha`` where it
    was ``0.1 sigma_alpha``).

    Parameters
    ----------
    spec : SampleSpec
        The base values.
    values : Mapping[str, numpy.ndarray]
        Parameter name -> shape ``(n,)``.
    n : int
        Number of rows.

    Returns
    -------
    dict
        ``bikes``, ``front``, ``rear``, ``compliance``, ``c_delta`` arrays.

    Examples
    --------
    >>> import numpy as np
    >>> spec = sample_spec("benchmark", ["c"], np.array([[0.06]]))
    >>> arrays_of(spec, {"c": np.array([0.07])}, 1)["bikes"].shape
    (1, 26)
    """
    from bikestab.studies.batch import parameter_arrays

    follows = tuple(bool(t.get("_sigma_gamma_default")) for t in (spec.front_tyre, spec.rear_tyre))
    return parameter_arrays(spec.model, spec.bike, spec.front_tyre, spec.rear_tyre, spec.compliance, spec.c_delta,
                            values, n, sigma_gamma_follows=follows, aero=spec.aero, rider_lean=spec.rider_lean,
                            triangle_tolerance=recorded_tolerance(spec.extra))  # fmt: skip


def _first_event(out: Mapping[str, np.ndarray], n: int, mode: str, direction: str) -> np.ndarray:
    speed = np.full(n, np.nan)
    runs, modes, dirs, speeds = out["event_run"], out["event_mode"], out["event_direction"], out["event_speed"]
    sel = np.flatnonzero((modes == mode) & (dirs == direction))
    for k in sel[::-1]:  # reversed: the first event of each run is written last
        speed[int(runs[k])] = speeds[k]
    return speed


def evaluate_sample_chunk(spec: SampleSpec, i: int, threads: int | None = None) -> dict[str, np.ndarray]:
    """Evaluate chunk ``i`` of ``spec`` (pure: the same inputs give the same bits).

    Parameters
    ----------
    spec : SampleSpec
        The sample.
    i : int
        Chunk index.
    threads : int or None, default None
        Worker threads (results do not depend on it).

    Returns
    -------
    dict of str to numpy.ndarray
        :data:`SAMPLE_OUTPUTS` (``capsize_speed`` and ``wobble_speed``: the first speed
        where the mode destabilises, NaN if none, [m/s]), ``tolerance``, ``n_solves``
        and ``point`` (the row indices), shape ``(m,)`` each.

    Raises
    ------
    RuntimeError
        A row failed.

    Examples
    --------
    >>> import numpy as np
    >>> spec = sample_spec("benchmark", ["c"], np.array([[0.06], [0.08]]))
    >>> out = evaluate_sample_chunk(spec, 0)
    >>> out["weave_speed"].round(4).tolist(), out["capsize_speed"].round(4).tolist()
    ([4.0449, 4.2924], [5.4243, 6.0243])
    """
    from bikestab.studies.batch import evaluate_points

    rows, values = spec.chunk_points(i)
    n = len(rows)
    out = evaluate_points(spec.model, **arrays_of(spec, values, n), v_min=spec.v_min, v_max=spec.v_max,
                          rtol=spec.rtol, threads=threads, full=True)  # fmt: skip
    res = {k: np.asarray(out[k], dtype=float) for k in SAMPLE_OUTPUTS if k in out}
    res["capsize_speed"] = _first_event(out, n, "capsize", "destabilises")
    res["wobble_speed"] = _first_event(out, n, "wobble", "destabilises")
    res = {k: res[k] for k in SAMPLE_OUTPUTS}
    res["tolerance"] = np.asarray(out["tolerance"], dtype=float)
    res["n_solves"] = np.asarray(out["n_solves"], dtype=float)
    res["point"] = rows
    return res


def _progress(total: int, enabled: bool | None, desc: str) -> Any:
    from tqdm.auto import tqdm

    disable = (not enabled) if enabled is not None else (total < 4)
    return tqdm(total=total, unit="chunk", desc=desc, disable=disable, leave=False)


def evaluate_samples(
    spec: SampleSpec,
    checkpoint: str | Path | None = None,
    client: Any = None,
    progress: bool | None = None,
    threads: int | None = None,
    desc: str = "bikestab samples",
) -> pd.DataFrame:
    """Evaluate every row of a sample, chunked, optionally checkpointed or on a cluster.

    Parameters
    ----------
    spec : SampleSpec
        The sample (:func:`sample_spec`).
    checkpoint : str or pathlib.Path or None, default None
        Folder of finished chunks (verified on resume, a folder of another sample is
        refused).
    client : dask.distributed.Client or None, default None
        Evaluate the chunks on this cluster.
    progress : bool or None, default None
        Progress bar; None shows it from 4 chunks on.
    threads : int or None, default None
        Worker threads of local evaluation.
    desc : str
        Label of the progress bar.

    Returns
    -------
    pandas.DataFrame
        One row per sample: the sampled parameters, :data:`SAMPLE_OUTPUTS`,
        ``tolerance`` and ``n_solves``; ``attrs["model"]``.

    Examples
    --------
    >>> import numpy as np
    >>> spec = sample_spec("benchmark", ["c"], np.array([[0.06], [0.08], [0.1]]), chunk_size=2)
    >>> evaluate_samples(spec, progress=False)["weave_speed"].round(4).tolist()
    [4.0449, 4.2924, 4.5071]
    """
    from bikestab.studies.checkpoint import _Checkpoint

    store = _Checkpoint(Path(checkpoint), spec) if checkpoint is not None else None  # type: ignore[arg-type]
    results: dict[int, dict[str, np.ndarray]] = {}
    todo = []
    for i in range(spec.n_chunks):
        loaded = store.load(i) if store is not None else None
        if loaded is not None:
            results[i] = loaded
        else:
            todo.append(i)
    bar = _progress(spec.n_chunks, progress, desc)
    bar.update(len(results))
    try:
        if client is None:
            for i in todo:
                results[i] = evaluate_sample_chunk(spec, i, threads)
                if store is not None:
                    store.save(i, results[i])
                bar.update(1)
        else:
            from distributed import as_completed

            futures = {client.submit(evaluate_sample_chunk, spec, i, None, pure=False): i for i in todo}
            for fut in as_completed(list(futures)):
                i = futures[fut]
                results[i] = fut.result()
                if store is not None:
                    store.save(i, results[i])
                bar.update(1)
    finally:
        bar.close()
    merged = {k: np.concatenate([results[i][k] for i in range(spec.n_chunks)]) for k in results[0] if k != "point"}
    frame = pd.DataFrame({n: spec.samples[:, j] for j, n in enumerate(spec.names)} | merged)
    frame.attrs["model"] = spec.model
    return frame


def base_vehicle(spec: SampleSpec) -> Vehicle:
    """The base vehicle of a sample as a :class:`Vehicle` (for the models of one row).

    Parameters
    ----------
    spec : SampleSpec

    Returns
    -------
    Vehicle

    Examples
    --------
    >>> import numpy as np
    >>> base_vehicle(sample_spec("benchmark", ["c"], np.array([[0.06]]))).kind
    'whipple'
    """
    from bikestab.aero import Aero
    from bikestab.bicycle import Bicycle
    from bikestab.rider_lean import RiderLean
    from bikestab.tyres import Tyre

    def tyre(d: Mapping[str, float]) -> Tyre:
        return Tyre.from_dict({k: d[k] for k in (*TYRE_NAMES, *EXTRA_NAMES) if k in d})

    if recorded_tolerance(spec.extra):
        # loaded from a file whose inertias are no rigid body's, under a relaxed rule (which
        # warned then): rebuilt accepting them, without warning again
        from bikestab.errors import ParameterFileWarning

        with warnings.catch_warnings():
            warnings.simplefilter("ignore", ParameterFileWarning)
            bike = Bicycle.from_dict(dict(spec.bike), strict=False)
    else:
        bike = Bicycle.from_dict(dict(spec.bike))
    veh = Vehicle.from_bicycle(bike)
    veh = veh.with_tyre(tyre(spec.front_tyre), tyre(spec.rear_tyre))
    veh = veh.with_compliance(Compliance.from_dict(spec.compliance) if spec.model == "extended" else None)
    veh = veh.with_aero(None if spec.aero is None else Aero.from_dict(spec.aero))
    veh = veh.with_rider_lean(None if spec.rider_lean is None else RiderLean.from_dict(spec.rider_lean))
    return veh.with_c_delta(spec.c_delta).with_kind(spec.model)
