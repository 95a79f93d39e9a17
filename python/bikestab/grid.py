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
import os
import tempfile
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from bikestab.bicycle import PARAMETER_NAMES, Bicycle
from bikestab.tyres import COMPLIANCE_NAMES, TYRE_NAMES, Compliance, Tyre

MODELS = ("whipple", "extended", "rigid")


@dataclass(frozen=True)
class GridSpec:
    """Everything that defines a grid's results (and so its checkpoint)."""

    model: str
    bike: dict[str, float]
    tyre: dict[str, float]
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

    def digest(self) -> str:
        """SHA-256 of the specification (identifies a checkpoint)."""
        text = json.dumps({k: getattr(self, k) for k in self.__dataclass_fields__}, sort_keys=True, default=repr)
        return hashlib.sha256(text.encode()).hexdigest()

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
    from bikestab.studies import evaluate_points, parameter_arrays

    flat, values = spec.chunk_points(i)
    arrays = parameter_arrays(spec.model, spec.bike, spec.tyre, spec.compliance, spec.c_delta, values, len(flat),
                              sigma_gamma_follows=bool(spec.tyre.get("_sigma_gamma_default")))  # fmt: skip
    out = evaluate_points(spec.model, **arrays, v_min=spec.v_min, v_max=spec.v_max, rtol=spec.rtol,
                          threads=threads)  # fmt: skip
    out = {k: v for k, v in out.items() if not k.startswith("event_")}  # per point only
    out["point"] = flat
    return out


class _Checkpoint:
    """A folder of finished chunks: ``manifest.json`` and ``chunk_NNNNNN.npz``."""

    def __init__(self, root: Path, spec: GridSpec) -> None:
        self.root = root
        root.mkdir(parents=True, exist_ok=True)
        manifest = root / "manifest.json"
        digest = spec.digest()
        if manifest.exists():
            saved = json.loads(manifest.read_text())
            if saved.get("digest") != digest:
                raise ValueError(
                    f"checkpoint {root} belongs to a different grid (digest {saved.get('digest', '?')[:12]}, "
                    f"this grid {digest[:12]}): use another folder or delete it"
                )
        else:
            self._atomic_write(manifest, json.dumps({"digest": digest, "size": spec.size,
                                                     "chunk_size": spec.chunk_size}).encode())  # fmt: skip

    def path(self, i: int) -> Path:
        return self.root / f"chunk_{i:06d}.npz"

    def done(self, i: int) -> bool:
        return self.path(i).exists()

    def load(self, i: int) -> dict[str, np.ndarray]:
        with np.load(self.path(i)) as z:
            return {k: z[k] for k in z.files}

    def save(self, i: int, result: Mapping[str, np.ndarray]) -> None:
        import io

        buf = io.BytesIO()
        np.savez(buf, **result)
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


def make_spec(
    bike: Bicycle,
    params: Mapping[str, Iterable[float]],
    model: str = "whipple",
    tyre: Tyre | None = None,
    compliance: Compliance | None = None,
    c_delta: float = 0.0,
    speeds: tuple[float, float] | Sequence[float] | np.ndarray = (0.0, 25.0),
    rtol: float = 1e-8,
    chunk_size: int = 4096,
) -> GridSpec:
    """Validate the arguments of :func:`grid` and build its :class:`GridSpec`."""
    if model not in MODELS:
        raise ValueError(f"model {model!r}: expected one of {', '.join(MODELS)}")
    if not isinstance(bike, Bicycle):
        raise TypeError(f"bike must be a Bicycle, got {type(bike).__name__}")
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
    tyre = tyre or Tyre.nominal()
    tyre_d = tyre.to_dict()
    tyre_d["_sigma_gamma_default"] = float(abs(tyre.sigma_gamma - 0.1 * tyre.sigma_alpha) <= 1e-15)
    comp = (compliance or Compliance.nominal()).to_dict()
    return GridSpec(
        model=model,
        bike=bike.to_dict(),
        tyre=tyre_d,
        compliance=comp,
        c_delta=float(c_delta),
        axes=tuple(axes),
        v_min=float(v.min()),
        v_max=float(v.max()),
        rtol=float(rtol),
        chunk_size=int(chunk_size),
    )


def grid(
    bike: Bicycle,
    params: Mapping[str, Iterable[float]],
    model: str = "whipple",
    tyre: Tyre | None = None,
    compliance: Compliance | None = None,
    c_delta: float = 0.0,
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

    ``params`` maps parameter names (bicycle, tyre, compliance names, or ``c_delta``) to
    their levels; ``speeds`` gives the range ``[v_min, v_max]`` of the indexes (its min and
    max). Returns an ``xarray.Dataset`` with one dimension per parameter (or, without
    xarray or with ``as_frame=True``, a pandas DataFrame with one row per point).

    >>> import numpy as np
    >>> ds = grid(Bicycle.benchmark(), {"c": [0.06, 0.08]}, as_frame=True, progress=False)
    >>> [round(x, 6) for x in ds["weave_speed"]]
    [4.044865, 4.292383]
    """
    spec = make_spec(bike, params, model, tyre, compliance, c_delta, speeds, rtol, chunk_size)
    store = _Checkpoint(Path(checkpoint), spec) if checkpoint is not None else None
    results: dict[int, dict[str, np.ndarray]] = {}
    todo = []
    for i in range(spec.n_chunks):
        if store is not None and store.done(i):
            results[i] = store.load(i)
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
    return _assemble(spec, merged, as_frame)


def grid_from_spec(path: str | Path, checkpoint: str | Path | None = None, threads: int | None = None) -> pd.DataFrame:
    """Run the grid described by a TOML file and return it as a DataFrame (one row per point).

    Layout::

        bike = "benchmark"          # bundled name or parameter file
        model = "whipple"           # or "extended", "rigid"
        speeds = [0.0, 25.0]        # index range [m/s]
        rtol = 1e-8
        chunk_size = 4096
        [params]                    # any bicycle, tyre or compliance parameter, or c_delta
        c = [0.04, 0.06, 0.08]                          # explicit levels
        lam = { start = 0.2, stop = 0.4, num = 11 }     # or evenly spaced, stop included
    """
    import tomllib

    from bikestab.cli import load_bike

    p = Path(path)
    try:
        doc = tomllib.loads(p.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise ValueError(f"no such grid spec: {p}") from None
    except tomllib.TOMLDecodeError as e:
        raise ValueError(f"{p}: malformed TOML: {e}") from None
    allowed = {"bike", "model", "speeds", "rtol", "chunk_size", "params"}
    unknown = set(doc) - allowed
    if unknown:
        raise ValueError(f"{p}: unknown key(s) {sorted(unknown)}; allowed: {', '.join(sorted(allowed))}")
    params: dict[str, Any] = {}
    for name, spec in doc.get("params", {}).items():
        if isinstance(spec, dict):
            if set(spec) != {"start", "stop", "num"}:
                raise ValueError(f"{p}: params.{name} needs start, stop and num (or a list of levels)")
            params[name] = np.linspace(float(spec["start"]), float(spec["stop"]), int(spec["num"]))
        else:
            params[name] = spec
    if not params:
        raise ValueError(f"{p}: a [params] table with at least one parameter is required")
    return grid(
        load_bike(str(doc.get("bike", "benchmark"))),
        params,
        model=str(doc.get("model", "whipple")),
        speeds=tuple(doc.get("speeds", (0.0, 25.0))),
        rtol=float(doc.get("rtol", 1e-8)),
        chunk_size=int(doc.get("chunk_size", 4096)),
        checkpoint=checkpoint,
        threads=threads,
        as_frame=True,
        progress=None,
    )


def _assemble(spec: GridSpec, merged: dict[str, np.ndarray], as_frame: bool | None) -> Any:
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
        return pd.DataFrame(merged, index=index)
    coords = {n: list(levels) for n, levels in spec.axes}
    data = {k: (names, v.reshape(spec.shape)) for k, v in merged.items()}
    ds = xr.Dataset(data, coords=coords)
    ds.attrs.update({"model": spec.model, "v_min": spec.v_min, "v_max": spec.v_max, "rtol": spec.rtol})
    return ds
