"""Dense parameter grids: any bicycle, tyre or compliance parameters at any levels, N-D.

The grid is the Cartesian product of the levels (C order: the last parameter varies
fastest), evaluated in fixed chunks of points. Each chunk is one call into the Rust core
(parallel over its points, GIL released), so memory stays bounded by the chunk and only
the indexes and critical speeds are kept, never the eigenvalues. With ``checkpoint=DIR``
every finished chunk is written atomically (temporary file + rename), so an interrupted
run (Ctrl-C or kill -9) resumes where it stopped and loses no finished chunk; results are
identical to an uninterrupted run because every chunk is a pure function of the grid
specification and its index. ``client=`` (a ``dask.distributed.Client``) hands the chunks
to a cluster instead of evaluating them here.
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from bikestab._bpcompat import TRIANGLE_K
from bikestab.bicycle import PARAMETER_NAMES, Bicycle
from bikestab.errors import invalid, shorten
from bikestab.kinds import MODEL_KINDS, check_kind
from bikestab.limits import check_allocation
from bikestab.loading import read_toml
from bikestab.studies.batch import recorded_tolerance, tolerance_setting
from bikestab.studies.checkpoint import CHECKPOINT_FORMAT, CheckpointWarning, _Checkpoint
from bikestab.tyres import COMPLIANCE_NAMES, TYRE_NAMES, Compliance, Tyre
from bikestab.vehicle import Vehicle

#: The model kinds (kept for ``bikestab.studies.grid.MODELS``; defined in :mod:`bikestab.kinds`).
MODELS = MODEL_KINDS
#: The checkpoint layout lives in :mod:`bikestab.studies.checkpoint` (re-exported here).
__all__ = [
    "CHECKPOINT_FORMAT", "CheckpointWarning", "GridSpec", "evaluate_chunk", "grid", "grid_from_spec", "grid_vehicle",
    "make_spec",
]  # fmt: skip


@dataclass(frozen=True)
class GridSpec:
    """Everything that defines a grid's results (and so its checkpoint): built by
    :func:`make_spec`.

    Attributes
    ----------
    model : {"whipple", "extended", "rigid"}
        Model kind.
    bike : dict of str to float
        Base benchmark parameters (SI units).
    front_tyre, rear_tyre : dict of str to float
        Base tyre parameters (:data:`bikestab.tyres.TYRE_NAMES`), plus
        ``_sigma_gamma_default`` (1.0 when ``sigma_gamma`` is ``0.1 sigma_alpha`` and so
        follows a varied ``sigma_alpha``).
    compliance : dict of str to float
        Base compliance (``k_beta`` [N m/rad], ``c_beta`` [N m s/rad], ``h_beta`` [m]).
    c_delta : float
        Base steering damper [N m s/rad].
    axes : tuple of (str, tuple of float)
        ``(name, levels)`` per grid dimension, in order.
    v_min, v_max : float
        Speed range of the indexes [m/s].
    rtol : float
        Relative tolerance of the indexes.
    chunk_size : int
        Points per chunk.
    extra : tuple of (str, Any), default ()
        Further settings that change the results (part of the digest): ``triangle_tolerance``,
        the inertia excess the base bicycle was loaded with (:attr:`Bicycle.triangle_tolerance`;
        present only when nonzero, so a grid of a rigid-body bicycle keeps its digest).
    aero : dict of str to float or None, default None
        The base vehicle's aerodynamics (:data:`bikestab.aero.AERO_NAMES`), or None.
    rider_lean : dict of str to float or None, default None
        The base vehicle's rider-lean hinge (:data:`bikestab.rider_lean.RIDER_LEAN_NAMES`),
        or None (a rigid rider).

    Examples
    --------
    >>> from bikestab import Bicycle
    >>> spec = make_spec(Bicycle.benchmark(), {"c": [0.06, 0.08, 0.1], "lam": [0.3, 0.35]}, chunk_size=4)
    >>> spec.model, spec.shape, spec.size, spec.n_chunks
    ('whipple', (3, 2), 6, 2)
    """

    model: str
    bike: dict[str, float]
    front_tyre: dict[str, float]
    rear_tyre: dict[str, float]
    compliance: dict[str, float]
    c_delta: float
    axes: tuple[tuple[str, tuple[float, ...]], ...]
    v_min: float
    v_max: float
    rtol: float
    chunk_size: int
    extra: tuple[tuple[str, Any], ...] = field(default=())
    aero: dict[str, float] | None = None
    rider_lean: dict[str, float] | None = None

    @property
    def shape(self) -> tuple[int, ...]:
        """Number of levels per axis."""
        return tuple(len(levels) for _, levels in self.axes)

    @property
    def size(self) -> int:
        """Number of grid points."""
        return int(np.prod(self.shape, dtype=np.int64)) if self.axes else 1

    @property
    def n_chunks(self) -> int:
        """Number of chunks."""
        return -(-self.size // self.chunk_size)

    def fields(self) -> dict[str, Any]:
        """Everything the results depend on as plain JSON values, the package version
        (``bikestab.__version__``) included: what a checkpoint records and compares.

        Returns
        -------
        dict
            The dataclass fields (axes as ``[name, [levels...]]`` lists) plus ``version``.

        Examples
        --------
        >>> from bikestab import Bicycle
        >>> f = make_spec(Bicycle.benchmark(), {"c": [0.06, 0.08]}).fields()
        >>> f["model"], f["axes"], f["rtol"]
        ('whipple', [['c', [0.06, 0.08]]], 1e-08)
        """
        import bikestab

        d = json.loads(json.dumps({k: getattr(self, k) for k in self.__dataclass_fields__}, default=repr))
        d["version"] = bikestab.__version__
        return d

    def digest(self) -> str:
        """SHA-256 of :meth:`fields` (identifies a checkpoint and every chunk of it).

        Returns
        -------
        str
            64 hexadecimal digits; equal specifications give equal digests.

        Examples
        --------
        >>> from bikestab import Bicycle
        >>> spec = make_spec(Bicycle.benchmark(), {"c": [0.06, 0.08, 0.1], "lam": [0.3, 0.35]}, chunk_size=4)
        >>> same = make_spec(Bicycle.benchmark(), {"c": [0.06, 0.08, 0.1], "lam": [0.3, 0.35]}, chunk_size=4)
        >>> other = make_spec(Bicycle.benchmark(), {"c": [0.06]})
        >>> len(spec.digest()), spec.digest() == same.digest(), spec.digest() == other.digest()
        (64, True, False)
        """
        return hashlib.sha256(json.dumps(self.fields(), sort_keys=True).encode()).hexdigest()

    def chunk_points(self, i: int) -> tuple[np.ndarray, dict[str, np.ndarray]]:
        """Flat point indices of chunk ``i`` and the parameter arrays of its points.

        Parameters
        ----------
        i : int
            Chunk index, ``0 <= i < n_chunks``.

        Returns
        -------
        flat : numpy.ndarray
            Flat (C-order) point indices of the chunk, shape ``(m,)``, ``m <= chunk_size``.
        values : dict of str to numpy.ndarray
            Axis name -> its level at each point, shape ``(m,)`` (SI units).

        Examples
        --------
        >>> from bikestab import Bicycle
        >>> spec = make_spec(Bicycle.benchmark(), {"c": [0.06, 0.08, 0.1], "lam": [0.3, 0.35]}, chunk_size=4)
        >>> flat, values = spec.chunk_points(1)
        >>> flat.tolist(), values["c"].tolist(), values["lam"].tolist()
        ([4, 5], [0.1, 0.1], [0.3, 0.35])
        """
        lo = i * self.chunk_size
        flat = np.arange(lo, min(lo + self.chunk_size, self.size))
        values: dict[str, np.ndarray] = {}
        if self.axes:
            idx = np.unravel_index(flat, self.shape)
            for (name, levels), ix in zip(self.axes, idx, strict=True):
                values[name] = np.asarray(levels, dtype=float)[ix]
        return flat, values


def evaluate_chunk(spec: GridSpec, i: int, threads: int | None = None) -> dict[str, np.ndarray]:
    """Evaluate chunk ``i`` of ``spec``. Pure: the same inputs give the same bits.

    Parameters
    ----------
    spec : GridSpec
        The grid.
    i : int
        Chunk index, ``0 <= i < spec.n_chunks``.
    threads : int or None, default None
        Worker threads (results do not depend on it).

    Returns
    -------
    dict of str to numpy.ndarray
        1-D arrays, one value per point of the chunk: the fields of
        :func:`bikestab.studies.batch.evaluate_points` without the ``event_*`` arrays
        (speeds [m/s], areas [1/s * m/s]), plus ``point``, the flat point index.

    Raises
    ------
    RuntimeError
        A point failed (strict evaluation).

    Examples
    --------
    >>> from bikestab import Bicycle
    >>> spec = make_spec(Bicycle.benchmark(), {"c": [0.06, 0.08, 0.1], "lam": [0.3, 0.35]}, chunk_size=4)
    >>> out = evaluate_chunk(spec, 1)
    >>> out["point"].tolist(), out["weave_speed"].round(4).tolist(), out["capsize_speed"].round(4).tolist()
    ([4, 5], [4.453, 4.6578], [6.5313, 6.7209])
    """
    from bikestab.studies.batch import evaluate_points, parameter_arrays

    flat, values = spec.chunk_points(i)
    follows = tuple(bool(t.get("_sigma_gamma_default")) for t in (spec.front_tyre, spec.rear_tyre))
    arrays = parameter_arrays(spec.model, spec.bike, spec.front_tyre, spec.rear_tyre, spec.compliance, spec.c_delta,
                              values, len(flat), sigma_gamma_follows=follows, aero=spec.aero,
                              rider_lean=spec.rider_lean,
                              triangle_tolerance=recorded_tolerance(spec.extra))  # fmt: skip
    out = evaluate_points(spec.model, **arrays, v_min=spec.v_min, v_max=spec.v_max, rtol=spec.rtol,
                          threads=threads)  # fmt: skip
    out = {k: v for k, v in out.items() if not k.startswith("event_")}  # per point only
    out["point"] = flat
    return out


def _progress(total: int, enabled: bool | None) -> Any:
    from tqdm.auto import tqdm

    disable = (not enabled) if enabled is not None else (total < 4)
    return tqdm(total=total, unit="chunk", desc="bikestab grid", disable=disable, leave=False)


def _tyre_dict(tyre: Tyre) -> dict[str, float]:
    d = tyre.to_dict()
    # a no-lag tyre has no relaxation lengths, so none follows the other
    relaxed = tyre.sigma_gamma is not None and tyre.sigma_alpha is not None
    d["_sigma_gamma_default"] = float(relaxed and abs(tyre.sigma_gamma - 0.1 * tyre.sigma_alpha) <= 1e-15)
    return d


def grid_vehicle(
    bike: Bicycle | Vehicle | str,
    model: str | None = None,
    tyre: Tyre | tuple[Tyre, Tyre] | None = None,
    compliance: Compliance | None = None,
    c_delta: float | None = None,
) -> Vehicle:
    """The vehicle a grid starts from, with the given parts as overrides.

    Parameters
    ----------
    bike : Bicycle or Vehicle or str
        A :class:`Vehicle`, a :class:`Bicycle` (with the nominal parts) or a bundled
        name/file for :meth:`Vehicle.load`.
    model : {"whipple", "extended", "rigid"} or None, default None
        Model kind; None: the vehicle's own kind. ``"extended"`` on a vehicle without
        compliance becomes ``"rigid"`` (as :meth:`Vehicle.model`).
    tyre : Tyre or tuple of (Tyre, Tyre) or None, default None
        One tyre for both wheels or ``(front, rear)``; None: the vehicle's own.
    compliance : Compliance or None, default None
        Frame compliance; None: the vehicle's own.
    c_delta : float or None, default None
        Steering damper [N m s/rad]; None: the vehicle's own.

    Returns
    -------
    Vehicle
        The vehicle with the overrides and its model kind set.

    Raises
    ------
    TypeError
        ``bike`` is not a Bicycle, Vehicle, name or path.
    InvalidParameterError
        ``model`` is not a model kind, or an override is out of range.

    Examples
    --------
    >>> from bikestab import Bicycle
    >>> v = grid_vehicle("electra_glide", "extended")
    >>> v.kind, round(v.c_delta, 4)
    ('extended', 3.8194)
    >>> grid_vehicle(Bicycle.benchmark()).kind
    'whipple'
    """
    if not isinstance(bike, (Bicycle, Vehicle, str, Path)):
        raise TypeError(f"bike must be a Bicycle or a Vehicle, got {type(bike).__name__}")
    veh = Vehicle.load(bike)
    if tyre is not None:
        front, rear = (tyre, tyre) if isinstance(tyre, Tyre) else tyre
        veh = veh.with_tyre(front, rear)
    if compliance is not None:
        veh = veh.with_compliance(compliance)
    if c_delta is not None:
        veh = veh.with_c_delta(c_delta)
    kind = check_kind(veh.kind if model is None else model, "model")
    if kind == "extended" and veh.compliance is None:  # as Vehicle.model: no twist joint
        kind = "rigid"
    return veh.with_kind(kind)


def make_spec(
    bike: Bicycle | Vehicle,
    params: Mapping[str, Iterable[float]],
    model: str | None = None,
    tyre: Tyre | tuple[Tyre, Tyre] | None = None,
    compliance: Compliance | None = None,
    c_delta: float | None = None,
    speeds: tuple[float, float] | Sequence[float] | np.ndarray = (0.0, 25.0),
    rtol: float = 1e-8,
    chunk_size: int = 4096,
) -> GridSpec:
    """Validate the arguments of :func:`grid` and build its :class:`GridSpec`.

    Parameters
    ----------
    bike : Bicycle or Vehicle
        The base vehicle: a :class:`Vehicle` (its tyres, compliance and damper are the base
        values) or a :class:`Bicycle` (the nominal ones, Doria & Roa 2017,
        doi:10.1080/00423114.2017.1403032).
    params : Mapping[str, Iterable[float]]
        Parameter name -> its levels (finite, at least one each), in SI units: any bicycle
        parameter (Meijaard et al. 2007, doi:10.1098/rspa.2007.1857), ``c_delta``
        [N m s/rad], and for the tyre models any tyre name (both tyres), for
        ``"extended"`` any compliance name, and on a vehicle with a rider-lean hinge
        ``"rider_lean.<name>"`` of its values (:data:`bikestab.rider_lean.RIDER_LEAN_NAMES`,
        e.g. ``"rider_lean.stiffness"`` [N m/rad]). The grid is their Cartesian product, the
        last parameter varying fastest.
    model : {"whipple", "extended", "rigid"} or None, default None
        Model kind; None: the vehicle's own kind. ``"extended"`` on a vehicle without
        compliance becomes ``"rigid"`` (as :meth:`Vehicle.model`).
    tyre : Tyre or tuple of (Tyre, Tyre) or None, default None
        One tyre for both wheels or ``(front, rear)``; None: the vehicle's own.
    compliance : Compliance or None, default None
        Frame compliance; None: the vehicle's own.
    c_delta : float or None, default None
        Steering damper [N m s/rad]; None: the vehicle's own.
    speeds : tuple of (float, float) or array_like, default (0.0, 25.0)
        The range ``[v_min, v_max]`` of the indexes [m/s] (its min and max; finite,
        ``v_min < v_max``).
    rtol : float, default 1e-8
        Relative tolerance of the indexes, in (0, 1).
    chunk_size : int, default 4096
        Points per Rust call (and per checkpoint file), >= 1.

    Returns
    -------
    GridSpec
        The specification (the base vehicle's parts as dicts, the axes, speeds, tolerance).

    Raises
    ------
    ValueError
        A parameter not of the model (the message lists the allowed ones), no or non-finite
        levels, a bad speed range, ``rtol`` outside (0, 1) or ``chunk_size < 1``.
    TypeError
        ``bike`` is of the wrong type.

    Examples
    --------
    >>> from bikestab import Bicycle
    >>> spec = make_spec(Bicycle.benchmark(), {"c": [0.06, 0.08, 0.1], "lam": [0.3, 0.35]}, chunk_size=4)
    >>> spec.axes, spec.v_max
    ((('c', (0.06, 0.08, 0.1)), ('lam', (0.3, 0.35))), 25.0)
    >>> try:
    ...     make_spec(Bicycle.benchmark(), {"C_alpha": [10.0]})
    ... except ValueError as e:
    ...     print(str(e)[:68])
    grid parameter 'C_alpha' is not a parameter of the whipple model; al
    """
    veh = grid_vehicle(bike, model, tyre, compliance, c_delta)
    model = veh.kind
    allowed = set(PARAMETER_NAMES) | {"c_delta"}
    if model != "whipple":
        allowed |= set(TYRE_NAMES)
    if model == "extended":
        allowed |= set(COMPLIANCE_NAMES)
    if model != "whipple" and veh.rider_lean is not None:
        from bikestab.rider_lean import RIDER_LEAN_NAMES

        allowed |= {f"rider_lean.{n}" for n in RIDER_LEAN_NAMES}
    axes = []
    for name, levels in params.items():
        if name not in allowed:
            raise ValueError(
                f"grid parameter {name!r} is not a parameter of the {model} model; allowed: "
                f"{', '.join(sorted(allowed))}"
            )
        if hasattr(levels, "__len__"):
            check_allocation(f"grid parameter {name!r}", f"{len(levels)} levels", len(levels), 8, "levels")
        arr = np.asarray(list(levels) if not isinstance(levels, np.ndarray) else levels, dtype=float).ravel()
        if arr.size == 0:
            raise ValueError(f"grid parameter {name!r} has no levels")
        if not np.all(np.isfinite(arr)):
            raise ValueError(f"grid parameter {name!r}: every level must be finite")
        axes.append((name, tuple(float(x) for x in arr)))
    n_points = float(np.prod([float(len(levels)) for _, levels in axes]))
    # every point's result row: up to 16 fields of 8 bytes (see evaluate_chunk)
    check_allocation("params", f"{' x '.join(str(len(lv)) for _, lv in axes)} levels", n_points, 128, "grid points")
    v = np.asarray(speeds, dtype=float).ravel()
    if v.size < 2 or not np.all(np.isfinite(v)) or not v.min() < v.max():
        raise ValueError(f"speeds: need a range with v_min < v_max (finite), got {speeds!r}")
    if not (0 < rtol < 1):
        raise ValueError(f"rtol = {rtol}: must lie in (0, 1)")
    if int(chunk_size) < 1:
        raise ValueError(f"chunk_size = {chunk_size}: must be >= 1")
    comp = (veh.compliance or Compliance.nominal()).to_dict()
    return GridSpec(
        model=model,
        bike=veh.bike.to_dict(),
        front_tyre=_tyre_dict(veh.front_tyre),
        rear_tyre=_tyre_dict(veh.rear_tyre),
        compliance=comp,
        c_delta=veh.c_delta,
        axes=tuple(axes),
        v_min=float(v.min()),
        v_max=float(v.max()),
        rtol=float(rtol),
        chunk_size=int(chunk_size),
        aero=None if veh.aero is None else veh.aero.to_dict(),
        rider_lean=None if veh.rider_lean is None else veh.rider_lean.to_dict(),
        extra=tuple(tolerance_setting(veh.bike).items()),
    )


def grid(
    bike: Bicycle | Vehicle,
    params: Mapping[str, Iterable[float]],
    model: str | None = None,
    tyre: Tyre | tuple[Tyre, Tyre] | None = None,
    compliance: Compliance | None = None,
    c_delta: float | None = None,
    speeds: tuple[float, float] | Sequence[float] | np.ndarray = (0.0, 25.0),
    rtol: float = 1e-8,
    chunk_size: int = 4096,
    checkpoint: str | Path | None = None,
    client: Any = None,
    progress: bool | None = None,
    threads: int | None = None,
    as_frame: bool | None = None,
    _on_chunk: Callable[[int], None] | None = None,
) -> Any:
    """Evaluate the stability indexes over a dense grid of parameter values.

    The grid is evaluated in chunks of ``chunk_size`` points, each one Rust call
    (:func:`evaluate_chunk`), optionally checkpointed or on a dask cluster; only the
    indexes and critical speeds are kept.

    Parameters
    ----------
    bike : Bicycle or Vehicle
        The base vehicle: a :class:`Vehicle` (its tyres, compliance and damper are the base
        values) or a :class:`Bicycle` (the nominal ones, Doria & Roa 2017,
        doi:10.1080/00423114.2017.1403032).
    params : Mapping[str, Iterable[float]]
        Parameter name -> its levels (finite, at least one each), in SI units: any bicycle
        parameter (Meijaard et al. 2007, doi:10.1098/rspa.2007.1857), ``c_delta``
        [N m s/rad], and for the tyre models any tyre name (both tyres), for
        ``"extended"`` any compliance name, and on a vehicle with a rider-lean hinge
        ``"rider_lean.<name>"`` of its values (:data:`bikestab.rider_lean.RIDER_LEAN_NAMES`,
        e.g. ``"rider_lean.stiffness"`` [N m/rad]). The grid is their Cartesian product, the
        last parameter varying fastest.
    model : {"whipple", "extended", "rigid"} or None, default None
        Model kind; None: the vehicle's own kind. ``"extended"`` on a vehicle without
        compliance becomes ``"rigid"`` (as :meth:`Vehicle.model`).
    tyre : Tyre or tuple of (Tyre, Tyre) or None, default None
        One tyre for both wheels or ``(front, rear)``; None: the vehicle's own.
    compliance : Compliance or None, default None
        Frame compliance; None: the vehicle's own.
    c_delta : float or None, default None
        Steering damper [N m s/rad]; None: the vehicle's own.
    speeds : tuple of (float, float) or array_like, default (0.0, 25.0)
        The range ``[v_min, v_max]`` of the indexes [m/s] (its min and max; finite,
        ``v_min < v_max``).
    rtol : float, default 1e-8
        Relative tolerance of the indexes, in (0, 1).
    chunk_size : int, default 4096
        Points per Rust call (and per checkpoint file), >= 1.
    checkpoint : str or pathlib.Path or None, default None
        Folder of finished chunks: an interrupted run resumes there with identical results
        (a folder of another grid is refused).
    client : dask.distributed.Client or None, default None
        Evaluate the chunks on this cluster instead of here (a ``LocalCluster`` or a
        remote scheduler, ``Client("tcp://host:8786")``; the workers need the same
        bikestab build). The results are bit-identical to a local run.
    progress : bool or None, default None
        Progress bar; None shows it from 4 chunks on.
    threads : int or None, default None
        Threads per chunk, here or on each dask worker (results do not depend on it);
        None: all cores of the machine that evaluates the chunk.
    as_frame : bool or None, default None
        True: a DataFrame; False: an ``xarray.Dataset`` (ImportError without xarray);
        None: a Dataset if xarray is installed, else a DataFrame.

    Returns
    -------
    xarray.Dataset or pandas.DataFrame
        A Dataset with one dimension per parameter (coordinates: the levels), or a
        DataFrame with one row per point (a MultiIndex of the levels); the variables are
        the fields of :func:`evaluate_chunk` without ``point``: for the Whipple model
        ``weave_speed``, ``capsize_speed``, ``self_stable_start``, ``self_stable_end``,
        ``self_stability_range`` [m/s] and ``n_intervals``; otherwise the indexes (areas
        [1/s * m/s], ``self_stability_range``, ``weave_speed`` [m/s], ``wobble_unstable``,
        ``tolerance``, ``n_solves``, ``error``). ``attrs``: ``model``, ``vehicle`` (which
        tyres, compliance and damper were used) and, for a Dataset, ``v_min``, ``v_max``,
        ``rtol``.

    Raises
    ------
    ValueError
        As :func:`make_spec`, or a checkpoint of another grid.
    RuntimeError
        A point failed.

    Examples
    --------
    >>> from bikestab import Bicycle
    >>> ds = grid(Bicycle.benchmark(), {"c": [0.06, 0.08]}, as_frame=True, progress=False)
    >>> [round(x, 6) for x in ds["weave_speed"]]
    [4.044865, 4.292383]
    >>> df = grid(Bicycle.benchmark(), {"C_alpha": [10.0, 14.0]}, model="rigid", speeds=(0.5, 10.0),
    ...           as_frame=True, progress=False)
    >>> df["weave_speed"].round(4).tolist(), df.attrs["model"]
    ([7.5139, 7.4348], 'rigid')
    """
    veh = grid_vehicle(bike, model, tyre, compliance, c_delta)
    spec = make_spec(veh, params, None, None, None, None, speeds, rtol, chunk_size)
    store = _Checkpoint(Path(checkpoint), spec) if checkpoint is not None else None
    results: dict[int, dict[str, np.ndarray]] = {}
    todo = []
    for i in range(spec.n_chunks):
        loaded = store.load(i) if store is not None else None
        if loaded is not None:
            results[i] = loaded
        else:
            todo.append(i)
    bar = _progress(spec.n_chunks, progress)
    bar.update(len(results))
    try:
        if client is None:
            for i in todo:
                results[i] = evaluate_chunk(spec, i, threads)
                if store is not None:
                    store.save(i, results[i])
                bar.update(1)
                if _on_chunk is not None:
                    _on_chunk(i)
        else:
            from distributed import as_completed

            futures = {client.submit(evaluate_chunk, spec, i, threads, pure=True): i for i in todo}
            for fut in as_completed(list(futures)):
                i = futures.pop(fut)
                results[i] = fut.result()
                fut.release()  # the worker may drop the chunk's result now
                if store is not None:
                    store.save(i, results[i])
                bar.update(1)
    finally:
        bar.close()
    merged = {k: np.concatenate([results[i][k] for i in range(spec.n_chunks)]) for k in results[0]}
    return _assemble(spec, merged, as_frame, veh.describe())


def grid_from_spec(
    path: str | Path,
    checkpoint: str | Path | None = None,
    threads: int | None = None,
    strict: bool | float = TRIANGLE_K,
) -> pd.DataFrame:
    """Run the grid described by a TOML file and return it as a DataFrame (one row per point).

    Layout::

        bike = "benchmark"          # bundled name or vehicle/parameter file: its tyres,
                                    # compliance and damper are the base values
        model = "whipple"           # or "extended", "rigid" (default: whipple)
        speeds = [0.0, 25.0]        # index range [m/s]
        rtol = 1e-8
        chunk_size = 4096
        [params]                    # any bicycle, tyre or compliance parameter, or c_delta
        c = [0.04, 0.06, 0.08]                          # explicit levels
        lam = { start = 0.2, stop = 0.4, num = 11 }     # or evenly spaced, stop included

    Parameters
    ----------
    path : str or pathlib.Path
        The TOML grid specification.
    checkpoint : str or pathlib.Path or None, default None
        Checkpoint folder, as for :func:`grid`.
    threads : int or None, default None
        Worker threads.
    strict : bool or float, default 3.0
        The inertia rule for a parameter file named by ``bike``, as for :meth:`Vehicle.load`
        (``False``: any inertias, with a warning; a number K: K standard uncertainties).

    Returns
    -------
    pandas.DataFrame
        As :func:`grid` with ``as_frame=True``: one row per point, a MultiIndex of the
        levels, the index fields as columns.

    Raises
    ------
    ValueError
        An unknown key, a ``params`` table without levels or with a malformed range, a bad
        model kind, or anything :func:`grid` refuses (messages name the file).

    Examples
    --------
    >>> import tempfile
    >>> from pathlib import Path
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     path = Path(tmp) / "grid.toml"
    ...     _ = path.write_text(chr(10).join(['bike = "benchmark"', "[params]", "c = [0.06, 0.08]"]))
    ...     df = grid_from_spec(path)
    >>> df["weave_speed"].round(4).tolist(), df["capsize_speed"].round(4).tolist()
    ([4.0449, 4.2924], [5.4243, 6.0243])
    """
    p = Path(path)
    doc = read_toml(p, "grid spec")
    allowed = {"bike", "model", "speeds", "rtol", "chunk_size", "params"}
    unknown = set(doc) - allowed
    if unknown:
        raise ValueError(f"{p}: unknown key(s) {sorted(unknown)}; allowed: {', '.join(sorted(allowed))}")

    def number(value: Any, key: str, integer: bool = False) -> Any:
        ok = isinstance(value, int) if integer else isinstance(value, (int, float))
        if isinstance(value, bool) or not ok:
            what = "an integer" if integer else "a number"
            raise invalid(f"{p}: {key}", value, f"must be {what}, got {type(value).__name__} {shorten(value)}")
        return value

    def numbers(value: Any, key: str) -> list[float]:
        if not isinstance(value, list):
            got = f"{type(value).__name__} {shorten(value)}"
            raise invalid(f"{p}: {key}", value, f"must be a list of numbers, got {got}")
        return [float(number(x, f"{key}[{k}]")) for k, x in enumerate(value)]

    table = doc.get("params", {})
    if not isinstance(table, dict):
        raise invalid(f"{p}: params", table, f"must be a table of parameter = levels, got "
                      f"{type(table).__name__} {shorten(table)}")  # fmt: skip
    params: dict[str, Any] = {}
    for name, spec in table.items():
        if isinstance(spec, dict):
            if set(spec) != {"start", "stop", "num"}:
                raise ValueError(f"{p}: params.{name} needs start, stop and num (or a list of levels)")
            num = number(spec["num"], f"params.{name}.num", integer=True)
            if num < 1:
                raise invalid(f"{p}: params.{name}.num", num, "must be >= 1")
            check_allocation(f"{p}: params.{name}.num", num, num, 8, "levels")
            start, stop = (float(number(spec[k], f"params.{name}.{k}")) for k in ("start", "stop"))
            params[name] = np.linspace(start, stop, num)
        else:
            params[name] = numbers(spec, f"params.{name}")
    if not params:
        raise ValueError(f"{p}: a [params] table with at least one parameter is required")
    bike = doc.get("bike", "benchmark")
    if not isinstance(bike, str):
        raise invalid(f"{p}: bike", bike, f"must be a string (a bundled name or a file), got {type(bike).__name__}")
    model = doc.get("model", "whipple")
    if not isinstance(model, str):
        raise invalid(f"{p}: model", model, MODEL_KINDS)
    speeds = numbers(doc.get("speeds", [0.0, 25.0]), "speeds")
    kind = check_kind(model, f"{p}: model")
    rtol = float(number(doc.get("rtol", 1e-8), "rtol"))
    chunk_size = int(number(doc.get("chunk_size", 4096), "chunk_size", integer=True))
    vehicle = Vehicle.load(bike, strict=strict)
    try:
        return grid(vehicle, params, model=kind, speeds=tuple(speeds), rtol=rtol, chunk_size=chunk_size,
                    checkpoint=checkpoint, threads=threads, as_frame=True, progress=None)  # fmt: skip
    except (ValueError, TypeError) as e:  # name the file
        if str(p) in str(e):
            raise
        raise type(e)(f"{p}: {e}") from None


def _assemble(spec: GridSpec, merged: dict[str, np.ndarray], as_frame: bool | None, vehicle: str) -> Any:
    merged.pop("point")
    names = [n for n, _ in spec.axes]
    use_xarray = as_frame is False or as_frame is None
    if use_xarray:
        try:
            import xarray as xr
        except ImportError:
            if as_frame is False:
                raise
            use_xarray = False
    if not use_xarray:
        index = pd.MultiIndex.from_product([list(levels) for _, levels in spec.axes], names=names) if names \
            else pd.RangeIndex(1)  # fmt: skip
        frame = pd.DataFrame(merged, index=index)
        frame.attrs.update({"model": spec.model, "vehicle": vehicle})
        return frame
    coords = {n: list(levels) for n, levels in spec.axes}
    data = {k: (names, v.reshape(spec.shape)) for k, v in merged.items()}
    ds = xr.Dataset(data, coords=coords)
    ds.attrs.update({"model": spec.model, "v_min": spec.v_min, "v_max": spec.v_max, "rtol": spec.rtol,
                     "vehicle": vehicle})  # fmt: skip
    return ds
