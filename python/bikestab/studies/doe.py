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
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from bikestab import _core
from bikestab.loading import is_real, read_toml

_NAMES = _core.parameter_names()
#: Every parameter a factor may vary: bicycle, tyre and compliance names, and ``c_delta``.
KNOWN_PARAMETERS: frozenset[str] = frozenset([*_NAMES["bicycle"], *_NAMES["tyre"], *_NAMES["compliance"], "c_delta"])


@dataclass(frozen=True)
class Factor:
    """A factor with its low and high levels (and optional nominal value).

    Parameters
    ----------
    name : str
        A parameter of :data:`KNOWN_PARAMETERS` (bicycle, tyre, compliance or ``c_delta``).
    low, high : float
        The levels coded -1 and +1, finite, ``low < high`` [the parameter's unit].
    nominal : float or None, optional
        The nominal value, in ``[low, high]``.

    Raises
    ------
    ValueError
        On an unknown name, levels that are not finite or not ordered, or a nominal
        value outside the levels.

    Examples
    --------
    >>> Factor("C_alpha", 9.565, 15.941, nominal=12.753)
    Factor(name='C_alpha', low=9.565, high=15.941, nominal=12.753)
    """

    name: str
    low: float
    high: float
    nominal: float | None = None

    def __post_init__(self) -> None:
        if self.name not in KNOWN_PARAMETERS:
            raise ValueError(f"factor {self.name!r}: unknown parameter; allowed: {', '.join(sorted(KNOWN_PARAMETERS))}")
        for field in ("low", "high"):
            v = getattr(self, field)
            if not is_real(v) or not math.isfinite(v):
                raise ValueError(f"factor {self.name!r}: {field} = {v!r} must be a finite number")
        if not self.low < self.high:
            raise ValueError(f"factor {self.name!r}: low = {self.low} must be < high = {self.high}")
        if self.nominal is not None and not (self.low <= self.nominal <= self.high):
            raise ValueError(
                f"factor {self.name!r}: nominal = {self.nominal} must lie in [low, high] = [{self.low}, {self.high}]"
            )

    def physical(self, coded: np.ndarray) -> np.ndarray:
        """Physical values for coded levels: ``(low + high) / 2 + (high - low) / 2 * coded``.

        Exactly ``low`` at -1 and ``high`` at +1, linear in between.

        Parameters
        ----------
        coded : array_like of float
            Coded levels, any shape.

        Returns
        -------
        ndarray of float, same shape as ``coded``
            Physical values [the parameter's unit].

        Examples
        --------
        >>> Factor("k_beta", 2100.0, 3500.0).physical([-1.0, 0.0, 1.0]).tolist()
        [2100.0, 2800.0, 3500.0]
        """
        c = np.asarray(coded, dtype=float)
        mid = 0.5 * (self.low + self.high) + 0.5 * (self.high - self.low) * c
        return np.where(c == 1.0, self.high, np.where(c == -1.0, self.low, mid))


@dataclass(frozen=True)
class FactorialDesign:
    """A 2^k full factorial in Yates standard order (the first factor varying fastest).

    Parameters
    ----------
    factors : tuple of Factor
        The factors, in design order.

    Examples
    --------
    >>> d = FactorialDesign.from_mapping({"C_alpha": {"low": 10.0, "high": 14.0, "nominal": 12.753},
    ...                                   "k_beta": {"low": 2100.0, "high": 3500.0}})
    >>> d.k, d.names
    (2, ['C_alpha', 'k_beta'])
    """

    factors: tuple[Factor, ...]

    @classmethod
    def from_file(cls, path: str | Path) -> FactorialDesign:
        """Read a design from a TOML factor file.

        Parameters
        ----------
        path : str or pathlib.Path
            A file of ``[factors.NAME]`` tables with ``low``, ``high`` (and ``nominal``);
            the file's order is the design order (the layout of ``doria2017_factors.toml``).

        Returns
        -------
        FactorialDesign
            One factor per table.

        Raises
        ------
        ValueError
            If the file is missing or malformed, or a factor is invalid (naming the file).

        Examples
        --------
        The nine tyre and compliance factors of Doria & Roa (2017),
        doi:10.1080/00423114.2017.1403032, Table 4, shipped with bikestab:

        >>> from importlib import resources
        >>> d = FactorialDesign.from_file(resources.files("bikestab") / "data" / "factors" / "doria2017.toml")
        >>> d.k, d.factors[0]
        (9, Factor(name='C_alpha', low=9.565, high=15.941, nominal=12.753))
        """
        p = Path(path)
        doc = read_toml(p, "factor file")
        try:
            return cls.from_mapping(doc.get("factors", None))
        except ValueError as e:
            raise ValueError(f"{p}: {e}") from None

    @classmethod
    def from_mapping(cls, factors: Mapping[str, Mapping[str, Any]] | None) -> FactorialDesign:
        """A design from a mapping of factor tables.

        Parameters
        ----------
        factors : Mapping[str, Mapping[str, float]]
            ``{name: {"low": ..., "high": ..., "nominal": ...}}`` in design order
            (``nominal`` optional), non-empty.

        Returns
        -------
        FactorialDesign
            One factor per entry.

        Raises
        ------
        ValueError
            On an empty or malformed mapping, an unknown key or an invalid factor.

        Examples
        --------
        >>> d = FactorialDesign.from_mapping({"C_alpha": {"low": 10.0, "high": 14.0, "nominal": 12.753},
        ...                                   "k_beta": {"low": 2100.0, "high": 3500.0}})
        >>> d.factors[0]
        Factor(name='C_alpha', low=10.0, high=14.0, nominal=12.753)
        """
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
        """Number of factors ``k`` (int); the design has ``2^k`` runs."""
        return len(self.factors)

    @property
    def names(self) -> list[str]:
        """Factor names in design order (list of str)."""
        return [f.name for f in self.factors]

    def coded(self) -> np.ndarray:
        """Coded design matrix in Yates standard order: run ``i`` has factor ``j`` at
        ``+1`` if bit ``j`` of ``i`` is set, else ``-1``.

        Returns
        -------
        ndarray of float, shape (2**k, k)
            Coded levels -1 / +1.

        Examples
        --------
        >>> FactorialDesign.from_mapping({"C_alpha": {"low": 1, "high": 2},
        ...                               "k_beta": {"low": 3, "high": 4}}).coded().tolist()
        [[-1.0, -1.0], [1.0, -1.0], [-1.0, 1.0], [1.0, 1.0]]
        """
        return _core.doe_design_matrix(self.k)

    def runs(self) -> pd.DataFrame:
        """Physical factor values, one row per run.

        Returns
        -------
        pandas.DataFrame
            ``2^k`` rows (index ``run`` from 0), one column per factor [its unit].

        Examples
        --------
        >>> d = FactorialDesign.from_mapping({"C_alpha": {"low": 10.0, "high": 14.0, "nominal": 12.753},
        ...                                   "k_beta": {"low": 2100.0, "high": 3500.0}})
        >>> runs = d.runs()
        >>> runs.index.name, runs.to_numpy().tolist()
        ('run', [[10.0, 2100.0], [14.0, 2100.0], [10.0, 3500.0], [14.0, 3500.0]])
        """
        coded = self.coded()
        data = {f.name: f.physical(coded[:, j]) for j, f in enumerate(self.factors)}
        return pd.DataFrame(data, index=pd.RangeIndex(len(coded), name="run"))

    def nominal(self) -> dict[str, float]:
        """Nominal values of the factors (midpoints where none is given).

        Returns
        -------
        dict[str, float]
            Factor name to nominal value [its unit].

        Examples
        --------
        >>> d = FactorialDesign.from_mapping({"C_alpha": {"low": 10.0, "high": 14.0, "nominal": 12.753},
        ...                                   "k_beta": {"low": 2100.0, "high": 3500.0}})
        >>> d.nominal()
        {'C_alpha': 12.753, 'k_beta': 2800.0}
        """
        return {f.name: f.nominal if f.nominal is not None else 0.5 * (f.low + f.high) for f in self.factors}

    def term_names(self) -> list[str]:
        """Names of the terms by bit mask 1..2^k-1: ``A``, ``B``, ``A:B``, ``C``, ...

        Returns
        -------
        list of str
            ``2^k - 1`` names, interactions joined by ``:``.

        Examples
        --------
        >>> d = FactorialDesign.from_mapping({"C_alpha": {"low": 10.0, "high": 14.0, "nominal": 12.753},
        ...                                   "k_beta": {"low": 2100.0, "high": 3500.0}})
        >>> d.term_names()
        ['C_alpha', 'k_beta', 'C_alpha:k_beta']
        """
        return [":".join(n for j, n in enumerate(self.names) if (t >> j) & 1) for t in range(1, 2**self.k)]


@dataclass(frozen=True)
class FactorialAnalysis:
    """Effects, ANOVA and correlations of a set of responses of one design (see :func:`analyse`).

    Attributes
    ----------
    effects : pandas.DataFrame
        Term x response effects (mean at +1 minus mean at -1) [response unit], with an
        ``order`` column (1: main effect).
    sum_squares : pandas.DataFrame
        Term x response sums of squares ``2^k effect^2 / 4`` [response unit^2], with ``order``.
    anova : pandas.DataFrame
        Rows ``main effects``, ``interactions``, ``total``, ``main share``; columns ``df``
        and one per response.
    correlations : pandas.DataFrame
        Factor x response Pearson r [-].

    Examples
    --------
    >>> d = FactorialDesign.from_mapping({"c": {"low": 0.06, "high": 0.1}, "k_beta": {"low": 2100, "high": 3500}})
    >>> a = analyse(d, {"y": [1.0, 3.0, 2.0, 6.0]})
    >>> a.effects["y"].tolist(), a.sum_squares["y"].tolist()
    ([3.0, 2.0, 1.0], [9.0, 4.0, 1.0])
    """

    effects: pd.DataFrame
    sum_squares: pd.DataFrame
    anova: pd.DataFrame
    correlations: pd.DataFrame


def analyse(design: FactorialDesign, responses: pd.DataFrame | Mapping[str, Sequence[float]]) -> FactorialAnalysis:
    """Analyse the responses of a full factorial design.

    Effects of all ``2^k - 1`` terms by the fast Walsh-Hadamard (Yates) transform,
    ``effect = 2 / 2^k * sum_i s_i y_i`` (``s_i = +-1`` the term's sign in run ``i``),
    sums of squares ``2^k effect^2 / 4`` (Montgomery, *Design and Analysis of
    Experiments*); the saturated model has no residual, so no F or p.

    Parameters
    ----------
    design : FactorialDesign
        The design (``2^k`` runs).
    responses : pandas.DataFrame or Mapping[str, sequence of float]
        One column per response, one row per run in Yates order; booleans as 0/1.

    Returns
    -------
    FactorialAnalysis
        ``effects`` and ``sum_squares`` (term x response, with an ``order`` column),
        ``anova`` (rows ``main effects``, ``interactions``, ``total`` with ``df`` and each
        response's sum of squares, plus ``main share``), and ``correlations`` (factor x
        response Pearson r).

    Raises
    ------
    ValueError
        If the number of rows is not ``2^k``.

    Examples
    --------
    >>> d = FactorialDesign.from_mapping({"c": {"low": 0.06, "high": 0.1}, "k_beta": {"low": 2100, "high": 3500}})
    >>> a = analyse(d, {"y": [1.0, 3.0, 2.0, 6.0]})
    >>> a.anova["y"].round(4).tolist()
    [13.0, 1.0, 14.0, 0.9286]
    >>> a.correlations["y"].round(4).tolist()
    [0.8018, 0.5345]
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


@dataclass(frozen=True)
class Lenth:
    """Lenth's (1989) significance screen of the effects of an unreplicated 2^k design.

    Attributes
    ----------
    pse : float
        Pseudo standard error [response unit]: ``1.5 median(|c_j| : |c_j| < 2.5 s0)``,
        ``s0 = 1.5 median |c_j|``.
    me : float
        Margin of error ``t_{0.975, d} PSE`` [response unit], ``d = m / 3``.
    sme : float
        Simultaneous margin of error ``t_{gamma, d} PSE``, ``gamma = (1 + 0.95^(1/m)) / 2``.
    dof : float
        The degrees of freedom ``d = m / 3`` of the t quantiles.
    m : int
        Number of effects.

    Examples
    --------
    >>> Lenth(2.625, 6.748, 13.70, 5.0, 15).me
    6.748
    """

    pse: float
    me: float
    sme: float
    dof: float
    m: int


def lenth(effects: Sequence[float] | np.ndarray, alpha: float = 0.05) -> Lenth:
    """Lenth's pseudo standard error and margins of error of a set of effects.

    Lenth, R. V. (1989), "Quick and easy analysis of unreplicated factorials",
    Technometrics 31(4):469-473, doi:10.1080/00401706.1989.10488595: an effect whose
    magnitude exceeds ME is active at level ``alpha`` individually, one above SME with
    the ``m`` effects considered simultaneously. The t quantiles are scipy's
    (``scipy.special.stdtrit``, which ``scipy.stats.t.ppf`` evaluates: the same numbers
    without the second of importing ``scipy.stats``).

    Parameters
    ----------
    effects : sequence of float
        The ``m = 2^k - 1`` effects (contrasts) [response unit]; NaNs are dropped.
    alpha : float, default 0.05
        Level of the margins.

    Returns
    -------
    Lenth
        PSE, ME, SME [response unit], ``d`` and ``m``; NaN margins for fewer than 2 effects.

    Examples
    --------
    The 2^4 filtration-rate experiment of Montgomery, *Design and Analysis of
    Experiments*, Example 6.2 (PSE 2.625, ME 6.75, SME 13.70):

    >>> e = [21.625, 3.125, 0.125, 9.875, -18.125, 2.375, 1.875, 14.625, 16.625, -0.375,
    ...      4.125, -1.125, -1.625, -2.625, 1.375]
    >>> r = lenth(e)
    >>> round(r.pse, 4), round(r.me, 2), round(r.sme, 2)
    (2.625, 6.75, 13.7)
    """
    from scipy.special import stdtrit

    c = np.abs(np.asarray(effects, dtype=float))
    c = c[np.isfinite(c)]
    m = int(c.size)
    if m < 2:
        return Lenth(math.nan, math.nan, math.nan, math.nan, m)
    s0 = 1.5 * float(np.median(c))
    trimmed = c[c < 2.5 * s0]
    pse = 1.5 * float(np.median(trimmed)) if trimmed.size else 0.0
    d = m / 3.0
    gamma = 0.5 * (1.0 + (1.0 - alpha) ** (1.0 / m))
    return Lenth(pse, float(stdtrit(d, 1.0 - alpha / 2.0)) * pse, float(stdtrit(d, gamma)) * pse, d, m)


def lenth_margins(effects: pd.DataFrame, indexes: Sequence[str]) -> dict[str, Lenth]:
    """:func:`lenth` of each index's effects (one column each, NaNs dropped).

    Parameters
    ----------
    effects : pandas.DataFrame
        ``FactorialAnalysis.effects``: one row per term, one column per index [the
        index's unit].
    indexes : sequence of str
        The columns to screen.

    Returns
    -------
    dict of str to Lenth
        Per index, its PSE, ME and SME [the index's unit].

    Examples
    --------
    >>> e = pd.DataFrame({"y": [21.625, 3.125, 0.125, 9.875, -18.125, 2.375, 1.875, 14.625,
    ...                         16.625, -0.375, 4.125, -1.125, -1.625, -2.625, 1.375]})
    >>> round(lenth_margins(e, ["y"])["y"].me, 2)
    6.75
    """
    return {i: lenth(effects[i].dropna().to_numpy()) for i in indexes}
