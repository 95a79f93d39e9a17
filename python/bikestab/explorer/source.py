"""Where the explorer's vehicle comes from: a bundled name or an uploaded file.

:func:`base_vehicle` reads it as :meth:`bikestab.Vehicle.load` does; an uploaded file is
written to a temporary directory and read with :meth:`Vehicle.from_file` under the
server's inertia rule (``strict``, ``bikestab serve --strict``), and messages name the
uploaded file, not the temporary path.
"""

from __future__ import annotations

import functools
import tempfile
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from bikestab._bpcompat import HOW_TO_ACCEPT, TRIANGLE_K
from bikestab.bicycle import Bicycle
from bikestab.vehicle import Vehicle

#: How a refused upload loads, in an error message of the page (:data:`HOW_TO_ACCEPT`
#: names the API's keyword and the command-line option of the other commands).
SERVER_ACCEPTS = "an explorer started with 'bikestab serve --strict false' loads it"

#: Most characters accepted for an uploaded parameter file.
MAX_UPLOAD = 1_000_000


@functools.lru_cache(maxsize=16)
def _parse_upload(filename: str, text: str, strict: bool | float) -> Vehicle:
    suffix = Path(filename).suffix.lower()
    if suffix not in (".toml", ".yml", ".yaml", ".txt"):
        raise ValueError(f"{filename}: unknown parameter file type {suffix!r} (use .toml, .yml or .txt)")
    if len(text) > MAX_UPLOAD:
        raise ValueError(f"{filename}: larger than {MAX_UPLOAD} characters")
    stem = Path(filename).name[: -len(suffix)] or "uploaded"
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / f"{stem}{suffix}"
        path.write_text(text, encoding="utf-8")
        try:
            veh = Vehicle.from_file(path, strict=strict)
        except (ValueError, TypeError) as e:
            # the remedy in the page's terms: the server's rule, not a keyword of the API
            msg = str(e).replace(str(path), filename).replace(HOW_TO_ACCEPT, SERVER_ACCEPTS)
            raise ValueError(msg) from None
        except RecursionError:
            raise ValueError(f"{filename}: nested too deeply to be a parameter file") from None
    said = {k: v.replace(str(path), filename) for k, v in veh.sources.items()}
    return veh.replace(sources=said)


def base_vehicle(source: Mapping[str, Any] | None, strict: bool | float = TRIANGLE_K) -> Vehicle:
    """The vehicle chosen in the page, as :meth:`Vehicle.load` reads it.

    Parameters
    ----------
    source : Mapping[str, Any] or None
        ``{"name": "benchmark"}`` (bundled; None means the benchmark) or
        ``{"filename": "my.toml", "text": "..."}`` (an uploaded vehicle TOML,
        BicycleParameters YAML or ``*Benchmark.txt`` file, at most :data:`MAX_UPLOAD`
        characters).
    strict : bool or float, default 3.0
        An uploaded file's inertias that violate a triangle inequality, as for
        :meth:`Vehicle.load`: K standard uncertainties accepted, False any (with a
        warning), True none.

    Returns
    -------
    Vehicle
        The vehicle with its own tyres, compliance and damper (nominal where the file has
        none); messages name the uploaded file, not a temporary path.

    Raises
    ------
    ValueError
        Not a mapping, an unknown bundled name, an unknown file type, a file too large or
        one that does not load.

    Examples
    --------
    >>> print(base_vehicle({"name": "electra_glide"}).describe("rigid"))
    tyres: from electra_glide; compliance: none (rigid front); c_delta: 3.8194 N m s/rad (from electra_glide)
    """
    source = source or {"name": "benchmark"}
    if not isinstance(source, Mapping):
        raise ValueError("bike: expected a bundled name or an uploaded file")
    if "text" in source:
        filename = str(source.get("filename") or "uploaded.toml")
        return _parse_upload(filename, str(source["text"]), strict)
    return Vehicle.named(str(source.get("name", "benchmark")))


def base_bicycle(source: Mapping[str, Any] | None) -> Bicycle:
    """The bicycle of :func:`base_vehicle`.

    Parameters
    ----------
    source : Mapping[str, Any] or None
        As for :func:`base_vehicle`.

    Returns
    -------
    Bicycle
        The vehicle's bicycle (benchmark parameters, SI units).

    Raises
    ------
    ValueError
        As :func:`base_vehicle`.

    Examples
    --------
    >>> b = base_bicycle(None)
    >>> b.name, b["w"]
    ('benchmark', 1.02)
    """
    return base_vehicle(source).bike
