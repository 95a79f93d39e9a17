"""Batched evaluation of stability indexes for many parameter sets (the engine of grids
and factorial studies). Each call is one Rust call, parallel over its parameter sets."""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from bikestab import _core
from bikestab.bicycle import PARAMETER_NAMES
from bikestab.kinds import check_kind
from bikestab.tyres import COMPLIANCE_NAMES, TYRE_NAMES


def parameter_arrays(
    model: str,
    bike: Mapping[str, float],
    front: Mapping[str, float],
    rear: Mapping[str, float],
    compliance: Mapping[str, float],
    c_delta: float,
    overrides: Mapping[str, np.ndarray],
    n: int,
    sigma_gamma_follows: bool | tuple[bool, bool] = True,
) -> dict[str, np.ndarray | None]:
    """Stacked arguments of :func:`evaluate_points` for ``n`` parameter sets: the base
    values (bicycle, ``front`` and ``rear`` tyre, compliance, damper) with every parameter
    named in ``overrides`` replaced by its array (a tyre parameter on both tyres). When
    ``sigma_alpha`` varies and ``sigma_gamma`` does not, ``sigma_gamma = 0.1 sigma_alpha``
    (DESIGN.md) on each tyre whose ``sigma_gamma_follows`` (one flag, or ``(front, rear)``)."""
    check_kind(model, "model")

    def table(names: Sequence[str], base: Mapping[str, float]) -> np.ndarray:
        out = np.empty((n, len(names)))
        for j, name in enumerate(names):
            out[:, j] = overrides[name] if name in overrides else base[name]
        return out

    follows = (sigma_gamma_follows, sigma_gamma_follows) if isinstance(sigma_gamma_follows, bool) \
        else sigma_gamma_follows  # fmt: skip
    tyres = []
    for base, follow in zip((front, rear), follows, strict=True):
        t = table(TYRE_NAMES, base)
        if follow and "sigma_alpha" in overrides and "sigma_gamma" not in overrides:
            t[:, TYRE_NAMES.index("sigma_gamma")] = 0.1 * t[:, TYRE_NAMES.index("sigma_alpha")]
        tyres.append(t)
    c = overrides["c_delta"] if "c_delta" in overrides else np.full(n, float(c_delta))
    return {
        "bikes": table(PARAMETER_NAMES, bike),
        "front": tyres[0],
        "rear": tyres[1],
        "compliance": table(COMPLIANCE_NAMES, compliance) if model == "extended" else None,
        "c_delta": np.ascontiguousarray(c, dtype=float),
    }


def evaluate_points(
    model: str,
    bikes: np.ndarray,
    front: np.ndarray,
    rear: np.ndarray,
    compliance: np.ndarray | None,
    c_delta: np.ndarray,
    v_min: float,
    v_max: float,
    rtol: float = 1e-8,
    threads: int | None = None,
    full: bool = False,
    strict: bool = True,
) -> dict[str, np.ndarray]:
    """Indexes and critical speeds of every parameter set (rows of the arrays).

    ``model``: ``"whipple"`` (bicycle parameters only), ``"extended"`` (with compliance) or
    ``"rigid"`` (extended with a rigid front). Returns 1-D arrays keyed by field name.
    For the Whipple model the default is the exact summary from the characteristic quartic
    (critical speeds and self-stable intervals, no areas); ``full=True`` computes every
    index by the modes layer as for the other models (areas, tolerance, solve count, the
    critical speeds as ``event_*`` arrays). ``strict`` raises if any parameter set failed;
    otherwise its row is NaN with the message in ``error``.
    """
    check_kind(model, "model")
    bikes = np.ascontiguousarray(bikes, dtype=float)
    if model == "whipple" and not full:
        out = _core.whipple_critical_batch(bikes, v_min, v_max, threads)
        return {k: np.asarray(v) for k, v in out.items()}
    sets = {"bikes": bikes} | {
        k: None if a is None else np.ascontiguousarray(a, dtype=float)
        for k, a in (("front", front), ("rear", rear), ("compliance", compliance), ("c_delta", c_delta))
    }
    raw = _core.study_indexes(model, sets, float(v_min), float(v_max), float(rtol), threads)
    out = {k: (np.asarray(v, dtype=str) if isinstance(v, list) else np.asarray(v)) for k, v in raw.items()}
    failed = [(i, e) for i, e in enumerate(raw["error"]) if e]
    if failed and strict:
        i, e = failed[0]
        raise RuntimeError(f"{len(failed)} of {len(raw['error'])} parameter sets failed; the first (row {i}): {e}")
    return out
