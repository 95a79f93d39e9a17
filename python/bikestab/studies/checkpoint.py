"""The folder of a checkpointed grid: ``manifest.json`` and ``chunk_NNNNNN.npz`` files.

The manifest records the full specification of the grid (:meth:`GridSpec.fields
<bikestab.studies.grid.GridSpec.fields>`, the package version included) and its SHA-256;
every chunk file records that digest, its own index, a SHA-256 of its result arrays and the
specification. A resume verifies all of it: a folder of another grid is refused with one
error naming the folder and the first differing field, and a chunk that fails its check
(copied from another index, truncated, empty, altered, unreadable) is computed again with a
:class:`CheckpointWarning`. Files are written atomically (temporary file, fsync, rename),
so a run killed at any moment leaves only whole chunks.
"""

from __future__ import annotations

import hashlib
import io
import json
import os
import tempfile
import warnings
from collections.abc import Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from bikestab.errors import shorten

if TYPE_CHECKING:
    from bikestab.studies.grid import GridSpec


class CheckpointWarning(UserWarning):
    """A chunk file of a checkpoint failed its verification (copied from another index,
    truncated, empty, altered, from another grid or unreadable) and is computed again; the
    message names the file and the reason.

    Examples
    --------
    >>> issubclass(CheckpointWarning, UserWarning)
    True
    """


#: Version of the checkpoint layout (manifest and chunk files).
CHECKPOINT_FORMAT = 2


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
                    return f"params = {shorten(na)} there, {shorten(nb)} here"
                for (name, la), (_, lb) in zip(a, b, strict=True):
                    if la != lb:
                        return f"params.{name} = {shorten(la)} there, {shorten(lb)} here"
            return f"{key} = {shorten(a)} there, {shorten(b)} here"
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
            raise self._refuse(f"digest = {shorten(saved.get('digest'))} there, {self.digest[:16]}... here")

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
            return self._reject(i, f"unreadable ({type(e).__name__}: {shorten(str(e), 80)})")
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
            return f"it is chunk {shorten(data['_index'].tolist())}, not {i}"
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
