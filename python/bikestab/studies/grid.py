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
import io
import json
import os
import tempfile
import warnings
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from bikestab.bicycle import PARAMETER_NAMES, Bicycle
from bikestab.errors import invalid
from bikestab.kinds import MODEL_KINDS, check_kind
from bikestab.loading import read_toml
from bikestab.tyres import COMPLIANCE_NAMES, TYRE_NAMES, Compliance, Tyre
from bikestab.vehicle import Vehicle

#: The model kinds (kept for ``bikestab.studies.grid.MODELS``; defined in :mod:`bikestab.kinds`).
MODELS = MODEL_KINDS


@dataclass(frozen=True)
class GridSpec:
    """Everything that defines a grid's results (and so its checkpoint)."""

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
        (``bikestab.__version__``) included: what a checkpoint records and compares."""
        import bikestab

        d = json.loads(json.dumps({k: getattr(self, k) for k in self.__dataclass_fields__}, default=repr))
        d["version"] = bikestab.__version__
        return d

    def digest(self) -> str:
        """SHA-256 of :meth:`fields` (identifies a checkpoint and every chunk of it)."""
        return hashlib.sha256(json.dumps(self.fields(), sort_keys=True).encode()).hexdigest()

    def chunk_points(self, i: int) -> tuple[np.ndarray, dict[str, np.ndarray]]:
        """Flat point indices of chunk ``i`` and the parameter arrays of its points."""
        lo = i * self.chunk_size
        flat = np.arange(lo, min(lo + self.chunk_size, self.size))
        values: dict[str, np.ndarray] = {}
        if self.axes:
            idx = np.unravel_index(flat, self.shape)
            for (name, levels), ix in zip(self.axes, idx, strict=True):
                values[name] = np.asarray(levels, dtype=float)[ix]
        return flat, values


def evaluate_chunk(spec: GridSpec, i: int, threads: int | None = None) -> dict[str, np.ndarray]:
    """Evaluate chunk ``i`` of ``spec``: a dict of 1-D arrays, one value per point (plus
    ``point``, the flat point index). Pure: the same inputs give the same bits."""
    from bikestab.studies.batch import evaluate_points, parameter_arrays

    flat, values = spec.chunk_points(i)
    follows = tuple(bool(t.get("_sigma_gamma_default")) for t in (spec.front_tyre, spec.rear_tyre))
    arrays = parameter_arrays(spec.model, spec.bike, spec.front_tyre, spec.rear_tyre, spec.compliance, spec.c_delta,
                              values, len(flat), sigma_gamma_follows=follows)  # fmt: skip
    out = evaluate_points(spec.model, **arrays, v_min=spec.v_min, v_max=spec.v_max, rtol=spec.rtol,
                          threads=threads)  # fmt: skip
    out = {k: v for k, v in out.items() if not k.startswith("event_")}  # per point only
    out["point"] = flat
    return out


class CheckpointWarning(UserWarning):
    """A chunk file of a checkpoint failed its verification and is computed again."""


#: Version of the checkpoint layout (manifest and chunk files).
CHECKPOINT_FORMAT = 2


def _short(value: Any, limit: int = 60) -> str:
    text = repr(value)
    return text if len(text) <= limit else text[: limit - 3] + "..."


def _first_difference(there: Mapping[str, Any], here: Mapping[str, Any]) -> str:
    """``"field = X there, Y here"`` for the first field in which two specifications differ."""
    for key in sorted(set(there) | set(here)):
        a, b = there.get(key, "<missing>"), here.get(key, "<missing>")
        if a != b:
            if isinstance(a, Mapping) and isinstance(b, Mapping):
                inner = _first_difference(a, b)
                return f"{key}.{inner}"
            if key == "axes" and isinstance(a, list) and isinstance(b, list):
                na, nb = [x[0] for x in a], [x[0] for x in b]
                if na != nb:
                    return f"params = {_short(na)} there, {_short(nb)} here"
                for (name, la), (_, lb) in zip(a, b, strict=True):
                    if la != lb:
                        return f"params.{name} = {_short(la)} there, {_short(lb)} here"
            return f"{key} = {_short(a)} there, {_short(b)} here"
    return "digest differs"


def _content_checksum(arrays: Mapping[str, np.ndarray]) -> str:
    """SHA-256 over the names, dtypes, shapes and bytes of ``arrays`` (sorted by name)."""
    h = hashlib.sha256()
    for name in sorted(arrays):
        a = np.ascontiguousarray(arrays[name])
        h.update(f"{name}|{a.dtype.str}|{a.shape}|".encode())
        h.update(a.tobytes())
    return h.hexdigest()


class _Checkpoint:
    """A folder of finished chunks: ``manifest.json`` and ``chunk_NNNNNN.npz``.

    The manifest records the specification (:meth:`GridSpec.fields`, the package version
    included) and its digest; every chunk file records the digest, its own index and a
    SHA-256 of its result arrays. Opening a folder whose manifest (or, without a manifest,
    whose chunk files) belong to another specification raises ValueError naming the first
    differing field; :meth:`load` returns None (with a :class:`CheckpointWarning`) for a
    chunk that fails any check, so that it is computed again.
    """

    META = ("_digest", "_index", "_sha256", "_spec")

    def __init__(self, root: Path, spec: GridSpec) -> None:
        self.root = root
        self.spec = spec
        self.fields = spec.fields()
        self.digest = spec.digest()
        if root.exists() and not root.is_dir():
            raise ValueError(f"checkpoint {root}: not a directory")
        root.mkdir(parents=True, exist_ok=True)
        manifest = root / "manifest.json"
        if manifest.exists():
            self._check_manifest(manifest)
        else:
            self._check_orphans()
            body = {"format": CHECKPOINT_FORMAT, "digest": self.digest, "size": spec.size,
                    "chunk_size": spec.chunk_size, "n_chunks": spec.n_chunks, "spec": self.fields}  # fmt: skip
            self._atomic_write(manifest, json.dumps(body, indent=1, sort_keys=True).encode())

    def _refuse(self, why: str) -> ValueError:
        return ValueError(f"checkpoint {self.root} belongs to another grid: {why}; use another folder or delete it")

    def _check_manifest(self, manifest: Path) -> None:
        try:
            saved = json.loads(manifest.read_text(encoding="utf-8"))
        except (OSError, ValueError) as e:
            raise ValueError(f"checkpoint {self.root}: manifest.json is unreadable ({e}); delete the folder") from None
        if not isinstance(saved, dict):
            raise ValueError(f"checkpoint {self.root}: manifest.json is not a JSON object; delete the folder")
        there = saved.get("spec")
        if not isinstance(there, dict):
            raise self._refuse(f"its manifest has no specification (format {saved.get('format', 1)!r}, "
                               f"this is format {CHECKPOINT_FORMAT})")  # fmt: skip
        if there != self.fields:
            raise self._refuse(_first_difference(there, self.fields))
        if saved.get("digest") != self.digest:
            raise self._refuse(f"digest = {_short(saved.get('digest'))} there, {self.digest[:16]}... here")

    def _check_orphans(self) -> None:
        """No manifest: refuse if a readable chunk file records another specification."""
        for path in sorted(self.root.glob("chunk_*.npz")):
            try:
                with np.load(io.BytesIO(path.read_bytes())) as z:
                    there = json.loads(str(z["_spec"])) if "_spec" in z.files else None
            except Exception:  # noqa: BLE001 - BadZipFile, EOFError, OSError, zlib.error: load() recomputes it
                continue
            if there is None:
                raise self._refuse(f"{path.name} records no specification (written by an older bikestab)")
            if there != self.fields:
                raise self._refuse(f"{path.name}: {_first_difference(there, self.fields)}")

    def path(self, i: int) -> Path:
        return self.root / f"chunk_{i:06d}.npz"

    def load(self, i: int) -> dict[str, np.ndarray] | None:
        """The verified results of chunk ``i``, or None (not there, or failed a check: warned)."""
        path = self.path(i)
        if not path.exists():
            return None
        try:  # read here: np.load leaves its file open when the zip is broken
            with np.load(io.BytesIO(path.read_bytes())) as z:
                data = {k: z[k] for k in z.files}
        except Exception as e:  # noqa: BLE001 - any unreadable file is recomputed, never trusted
            return self._reject(i, f"unreadable ({type(e).__name__}: {_short(str(e), 80)})")
        why = self._verify(i, data)
        if why is not None:
            return self._reject(i, why)
        return {k: v for k, v in data.items() if k not in self.META}

    def _verify(self, i: int, data: Mapping[str, np.ndarray]) -> str | None:
        missing = [k for k in self.META if k not in data]
        if missing:
            return f"no {', '.join(missing)} recorded"
        if str(data["_digest"]) != self.digest:
            return "written for another grid specification (digest differs)"
        if data["_index"].shape != () or int(data["_index"]) != i:
            return f"it is chunk {_short(data['_index'].tolist())}, not {i}"
        content = {k: v for k, v in data.items() if k not in self.META}
        if str(data["_sha256"]) != _content_checksum(content):
            return "content checksum mismatch"
        flat, _ = self.spec.chunk_points(i)
        point = content.get("point")
        if point is None or point.shape != flat.shape or not np.array_equal(point, flat):
            return "its points are not the points of this chunk"
        if any(v.shape != flat.shape for v in content.values()):
            return "an array has the wrong length"
        return None

    def _reject(self, i: int, why: str) -> None:
        warnings.warn(f"checkpoint {self.root}: {self.path(i).name}: {why}; computing it again",
                      CheckpointWarning, stacklevel=4)  # fmt: skip
        return None

    def save(self, i: int, result: Mapping[str, np.ndarray]) -> None:
        content = {k: np.asarray(v) for k, v in result.items()}
        meta = {"_digest": np.array(self.digest), "_index": np.array(i, dtype=np.int64),
                "_sha256": np.array(_content_checksum(content)),
                "_spec": np.array(json.dumps(self.fields, sort_keys=True))}  # fmt: skip
        buf = io.BytesIO()
        np.savez(buf, **content, **meta)
        self._atomic_write(self.path(i), buf.getvalue())

    @staticmethod
    def _atomic_write(path: Path, data: bytes) -> None:
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=path.name + ".", suffix=".tmp")
        try:
            with os.fdopen(fd, "wb") as f:
                f.write(data)
                f.flush()
                os.fsync(f.fileno())
            os.replace(tmp, path)
        except BaseException:
            Path(tmp).unlink(missing_ok=True)
            raise


def _progress(total: int, enabled: bool | None) -> Any:
    from tqdm.auto import tqdm

    disable = (not enabled) if enabled is not None else (total < 4)
    return tqdm(total=total, unit="chunk", desc="bikestab grid", disable=disable, leave=False)


def _tyre_dict(tyre: Tyre) -> dict[str, float]:
    d = tyre.to_dict()
    assert tyre.sigma_gamma is not None
    d["_sigma_gamma_default"] = float(abs(tyre.sigma_gamma - 0.1 * tyre.sigma_alpha) <= 1e-15)
    return d


def grid_vehicle(
    bike: Bicycle | Vehicle | str,
    model: str | None = None,
    tyre: Tyre | tuple[Tyre, Tyre] | None = None,
    compliance: Compliance | None = None,
    c_delta: float | None = None,
) -> Vehicle:
    """The vehicle a grid starts from: ``bike`` (a :class:`Vehicle`, a :class:`Bicycle`
    with the nominal parts, or a name/file for :meth:`Vehicle.load`) with the given
    parts as overrides (None: the vehicle's own) and model kind ``model``."""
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
    """Validate the arguments of :func:`grid` and build its :class:`GridSpec`."""
    veh = grid_vehicle(bike, model, tyre, compliance, c_delta)
    model = veh.kind
    allowed = set(PARAMETER_NAMES) | {"c_delta"}
    if model != "whipple":
        allowed |= set(TYRE_NAMES)
    if model == "extended":
        allowed |= set(COMPLIANCE_NAMES)
    axes = []
    for name, levels in params.items():
        if name not in allowed:
            raise ValueError(
                f"grid parameter {name!r} is not a parameter of the {model} model; allowed: "
                f"{', '.join(sorted(allowed))}"
            )
        arr = np.asarray(list(levels) if not isinstance(levels, np.ndarray) else levels, dtype=float).ravel()
        if arr.size == 0:
            raise ValueError(f"grid parameter {name!r} has no levels")
        if not np.all(np.isfinite(arr)):
            raise ValueError(f"grid parameter {name!r}: every level must be finite")
        axes.append((name, tuple(float(x) for x in arr)))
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

    ``bike``: a :class:`Vehicle` (its tyres, compliance and damper are the base values)
    or a :class:`Bicycle` (the nominal ones); ``model`` (default the vehicle's kind),
    ``tyre`` (one :class:`Tyre` or ``(front, rear)``), ``compliance`` and ``c_delta``
    override the vehicle's own. ``params`` maps parameter names (bicycle, tyre (both
    tyres), compliance names, or ``c_delta``) to their levels; ``speeds`` gives the range
    ``[v_min, v_max]`` of the indexes (its min and max). Returns an ``xarray.Dataset``
    with one dimension per parameter (or, without xarray or with ``as_frame=True``, a
    pandas DataFrame with one row per point); its ``attrs["vehicle"]`` says which tyres,
    compliance and damper were used.

    >>> import numpy as np
    >>> ds = grid(Bicycle.benchmark(), {"c": [0.06, 0.08]}, as_frame=True, progress=False)
    >>> [round(x, 6) for x in ds["weave_speed"]]
    [4.044865, 4.292383]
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

            futures = {client.submit(evaluate_chunk, spec, i, None, pure=True): i for i in todo}
            for fut in as_completed(list(futures)):
                i = futures[fut]
                results[i] = fut.result()
                if store is not None:
                    store.save(i, results[i])
                bar.update(1)
    finally:
        bar.close()
    merged = {k: np.concatenate([results[i][k] for i in range(spec.n_chunks)]) for k in results[0]}
    return _assemble(spec, merged, as_frame, veh.describe())


def grid_from_spec(path: str | Path, checkpoint: str | Path | None = None, threads: int | None = None) -> pd.DataFrame:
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
            raise invalid(f"{p}: {key}", value, f"must be {what}, got {type(value).__name__} {_short(value)}")
        return value

    def numbers(value: Any, key: str) -> list[float]:
        if not isinstance(value, list):
            got = f"{type(value).__name__} {_short(value)}"
            raise invalid(f"{p}: {key}", value, f"must be a list of numbers, got {got}")
        return [float(number(x, f"{key}[{k}]")) for k, x in enumerate(value)]

    table = doc.get("params", {})
    if not isinstance(table, dict):
        raise invalid(f"{p}: params", table, f"must be a table of parameter = levels, got "
                      f"{type(table).__name__} {_short(table)}")  # fmt: skip
    params: dict[str, Any] = {}
    for name, spec in table.items():
        if isinstance(spec, dict):
            if set(spec) != {"start", "stop", "num"}:
                raise ValueError(f"{p}: params.{name} needs start, stop and num (or a list of levels)")
            num = number(spec["num"], f"params.{name}.num", integer=True)
            if num < 1:
                raise invalid(f"{p}: params.{name}.num", num, "must be >= 1")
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
    return grid(
        Vehicle.load(bike),
        params,
        model=check_kind(model, f"{p}: model"),
        speeds=tuple(speeds),
        rtol=float(number(doc.get("rtol", 1e-8), "rtol")),
        chunk_size=int(number(doc.get("chunk_size", 4096), "chunk_size", integer=True)),
        checkpoint=checkpoint,
        threads=threads,
        as_frame=True,
        progress=None,
    )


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
