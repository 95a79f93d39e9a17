"""Two-level full factorial designs and their analysis.

Factors come in the order of the factor file, coded -1 (low) / +1 (high), the first
varying fastest (Yates standard order). Effects (mean at +1 minus mean at -1, twice the
least-squares coefficient in coded units) of all ``2^k - 1`` terms come from the fast
Walsh-Hadamard (Yates) transform in the Rust core; the ANOVA of the saturated model gives
sums of squares and degrees of freedom of the main effects, of all interactions and the
total (no F or p: the saturated model has no residual).
"""

from __future__ import annotations

import math
import tomllib
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from bikestab import _core

_NAMES = _core.parameter_names()
#: Every parameter a factor may vary: bicycle, tyre and compliance names, and ``c_delta``.
KNOWN_PARAMETERS: frozenset[str] = frozenset([*_NAMES["bicycle"], *_NAMES["tyre"], *_NAMES["compliance"], "c_delta"])


@dataclass(frozen=True)
class Factor:
    """A factor with its low and high levels (and optional nominal value)."""

    name: str
    low: float
    high: float
    nominal: float | None = None

    def __post_init__(self) -> None:
        if self.name not in KNOWN_PARAMETERS:
            raise ValueError(f"factor {self.name!r}: unknown parameter; allowed: {', '.join(sorted(KNOWN_PARAMETERS))}")
        for field in ("low", "high"):
            v = getattr(self, field)
            if not isinstance(v, (int, float)) or isinstance(v, bool) or not math.isfinite(v):
                raise ValueError(f"factor {self.name!r}: {field} = {v!r} must be a finite number")
        if not self.low < self.high:
            raise ValueError(f"factor {self.name!r}: low = {self.low} must be < high = {self.high}")
        if self.nominal is not None and not (self.low <= self.nominal <= self.high):
            raise ValueError(
                f"factor {self.name!r}: nominal = {self.nominal} must lie in [low, high] = [{self.low}, {self.high}]"
            )

    def physical(self, coded: np.ndarray) -> np.ndarray:
        """Physical values for coded levels: exactly ``low`` at -1 and ``high`` at +1,
        linear in between."""
        c = np.asarray(coded, dtype=float)
        mid = 0.5 * (self.low + self.high) + 0.5 * (self.high - self.low) * c
        return np.where(c == 1.0, self.high, np.where(c == -1.0, self.low, mid))


@dataclass(frozen=True)
class FactorialDesign:
    """A 2^k full factorial in Yates standard order."""

    factors: tuple[Factor, ...]

    @classmethod
    def from_file(cls, path: str | Path) -> FactorialDesign:
        """Read ``[factors.NAME]`` tables with ``low``, ``high`` (and ``nominal``) from a TOML
        file, keeping the file's order (the layout of ``doria2017_factors.toml``)."""
        p = Path(path)
        try:
            doc = tomllib.loads(p.read_text(encoding="utf-8"))
        except FileNotFoundError:
            raise ValueError(f"no such factor file: {p}") from None
        except tomllib.TOMLDecodeError as e:
            raise ValueError(f"{p}: malformed TOML: {e}") from None
        try:
            return cls.from_mapping(doc.get("factors", None))
        except ValueError as e:
            raise ValueError(f"{p}: {e}") from None

    @classmethod
    def from_mapping(cls, factors: Mapping[str, Mapping[str, Any]] | None) -> FactorialDesign:
        """From ``{name: {"low": ..., "high": ..., "nominal": ...}}`` in factor order."""
        if not isinstance(factors, Mapping) or not factors:
            raise ValueError("expected a non-empty [factors] table")
        out = []
        for name, spec in factors.items():
            if not isinstance(spec, Mapping):
                raise ValueError(f"factor {name!r}: expected a table with low and high")
            unknown = set(spec) - {"low", "high", "nominal"}
            if unknown:
                raise ValueError(f"factor {name!r}: unknown key(s) {sorted(unknown)}; allowed: low, high, nominal")
            for key in ("low", "high"):
                if key not in spec:
                    raise ValueError(f"factor {name!r}: missing level {key!r}")
            out.append(Factor(name, spec["low"], spec["high"], spec.get("nominal")))
        return cls(tuple(out))

    @property
    def k(self) -> int:
        """Number of factors."""
        return len(self.factors)

    @property
    def names(self) -> list[str]:
        """Factor names in order."""
        return [f.name for f in self.factors]

    def coded(self) -> np.ndarray:
        """Coded design matrix (2^k x k) in Yates standard order.

        >>> FactorialDesign.from_mapping({"C_alpha": {"low": 1, "high": 2},
        ...                               "k_beta": {"low": 3, "high": 4}}).coded().tolist()
        [[-1.0, -1.0], [1.0, -1.0], [-1.0, 1.0], [1.0, 1.0]]
        """
        return _core.doe_design_matrix(self.k)

    def runs(self) -> pd.DataFrame:
        """Physical factor values, one row per run (index ``run`` from 0)."""
        coded = self.coded()
        data = {f.name: f.physical(coded[:, j]) for j, f in enumerate(self.factors)}
        return pd.DataFrame(data, index=pd.RangeIndex(len(coded), name="run"))

    def nominal(self) -> dict[str, float]:
        """Nominal values (midpoints where none is given)."""
        return {f.name: f.nominal if f.nominal is not None else 0.5 * (f.low + f.high) for f in self.factors}

    def term_names(self) -> list[str]:
        """Names of the terms by bit mask 1..2^k-1: ``A``, ``B``, ``A:B``, ``C``, ..."""
        return [":".join(n for j, n in enumerate(self.names) if (t >> j) & 1) for t in range(1, 2**self.k)]


@dataclass(frozen=True)
class FactorialAnalysis:
    """Effects, ANOVA and correlations of a set of responses of one design."""

    effects: pd.DataFrame
    sum_squares: pd.DataFrame
    anova: pd.DataFrame
    correlations: pd.DataFrame


def analyse(design: FactorialDesign, responses: pd.DataFrame | Mapping[str, Sequence[float]]) -> FactorialAnalysis:
    """Analyse responses (one column per index, one row per run in Yates order).

    Returns ``effects`` and ``sum_squares`` (term x response, with an ``order`` column),
    ``anova`` (rows ``main effects``, ``interactions``, ``total`` with ``df`` and each
    response's sum of squares, plus ``main share``), and ``correlations`` (factor x response
    Pearson r). Boolean responses are analysed as 0/1.
    """
    y = pd.DataFrame(responses).astype(float)
    n = 2**design.k
    if len(y) != n:
        raise ValueError(f"{len(y)} responses for a 2^{design.k} = {n}-run design")
    arr = np.ascontiguousarray(y.to_numpy(dtype=float))
    effects, ss, summary = _core.doe_analyse(arr)
    terms = design.term_names()
    order = _core.doe_term_orders(design.k)[1:]
    idx = pd.Index(terms, name="term")
    eff = pd.DataFrame(effects[1:], index=idx, columns=y.columns)
    eff.insert(0, "order", order)
    sums = pd.DataFrame(ss[1:], index=idx, columns=y.columns)
    sums.insert(0, "order", order)
    anova = pd.DataFrame(
        summary, index=pd.Index(["main effects", "interactions", "total"], name="source"), columns=y.columns
    )
    anova.insert(0, "df", [design.k, n - 1 - design.k, n - 1])
    with np.errstate(invalid="ignore", divide="ignore"):
        share = summary[0] / summary[2]
    anova.loc["main share"] = [np.nan, *share]
    corr = pd.DataFrame(
        _core.doe_correlations(np.ascontiguousarray(design.coded()), arr),
        index=pd.Index(design.names, name="factor"),
        columns=y.columns,
    )
    return FactorialAnalysis(eff, sums, anova, corr)
