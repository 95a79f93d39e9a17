"""Tyre and front-frame compliance parameters of the extended model.

Linear tyres normalised by each tyre's static load Fz (Doria & Roa 2017,
doi:10.1080/00423114.2017.1403032, Table 4; bikestab DESIGN.md "Extended"):

- lateral force ``Fy = Fz (C_alpha a' + C_gamma g')`` (slip force opposes lateral sliding,
  camber force pushes towards the lean side),
- yaw moment ``Mz = Fz (-C_Malpha a' + C_Mgamma g')`` (self-aligning moment turns the
  wheel towards its direction of travel, twisting moment towards the lean side),
- overturning moment ``Mx = -Fz C_Mx g`` (g, the actual camber: it rights the wheel),
- relaxation ``(sigma_alpha / v) d(a')/dt + a' = a``, likewise for camber with
  ``sigma_gamma`` (default ``0.1 sigma_alpha``); or, with ``lag="none"``, no lag: the
  forces follow the slip ``a = -s / v`` and camber ``g`` instantly (the tyre has no
  states, its model a ``1/v`` term and a smallest speed :data:`NO_LAG_MIN_SPEED`),
- for time responses only, the Calspan cubic cornering term ``C_alpha3 a^3`` of
  ``Fy / Fz`` (``simulate(..., tyres="cubic")``; 0 by default).

Compliance: a twist joint between front frame and front wheel, axis in the plane of
symmetry perpendicular to the steer axis through the point ``h_beta`` above the front
wheel centre, stiffness ``k_beta`` and damping ``c_beta``.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import asdict, dataclass, fields, replace
from importlib import resources
from typing import Any

import numpy as np

from bikestab import _core
from bikestab.errors import invalid
from bikestab.loading import parse_toml, real_number

_NAMES = _core.parameter_names()
TYRE_NAMES: tuple[str, ...] = tuple(_NAMES["tyre"])
#: The lag choices of a tyre: first-order relaxation, or none (quasi-static).
LAGS: tuple[str, ...] = ("relaxation", "none")
#: Smallest speed [m/s] of a model with a no-lag tyre (the core's ``NO_LAG_MIN_SPEED``).
NO_LAG_MIN_SPEED = 0.1
#: Tyre fields beside the core's :data:`TYRE_NAMES`.
EXTRA_NAMES: tuple[str, ...] = ("lag", "C_alpha3")
COMPLIANCE_NAMES: tuple[str, ...] = tuple(_NAMES["compliance"])
#: The levels of the factor table (Doria & Roa 2017, Table 4).
LEVELS: tuple[str, ...] = ("nominal", "low", "high")


def _factor_table() -> dict[str, Any]:
    text = (resources.files("bikestab") / "data" / "factors" / "doria2017.toml").read_text(encoding="utf-8")
    return parse_toml(text, "bikestab/data/factors/doria2017.toml")


def _level(which: str) -> dict[str, float]:
    if which not in LEVELS:
        raise invalid("level", which, LEVELS, f"level {which!r}: expected 'nominal', 'low' or 'high'")
    return {name: float(spec[which]) for name, spec in _factor_table()["factors"].items()}


def _check_keys(kind: str, given: Mapping[str, Any], allowed: tuple[str, ...]) -> None:
    unknown = [k for k in given if k not in allowed]
    if unknown:
        message = f"unknown {kind} parameter(s) {unknown}; allowed: {', '.join(allowed)}"
        raise invalid(unknown[0], given[unknown[0]], allowed, message)


@dataclass(frozen=True)
class Tyre:
    """Linear tyre coefficients normalised by static load (see the module docstring).

    ``Fy = Fz (C_alpha a' + C_gamma g')``, ``Mz = Fz (-C_Malpha a' + C_Mgamma g')``,
    ``Mx = -Fz C_Mx g`` and ``(sigma_alpha / v) da'/dt + a' = a`` (Doria & Roa 2017,
    doi:10.1080/00423114.2017.1403032, Table 4); with ``lag="none"`` the forces use the
    slip ``a = -s / v`` and camber ``g`` themselves (no relaxation states).

    Parameters
    ----------
    C_alpha : float
        Cornering stiffness per load [1/rad], >= 0.
    C_gamma : float
        Camber stiffness per load [1/rad], >= 0.
    C_Malpha : float
        Self-aligning moment stiffness per load [m/rad], >= 0.
    C_Mgamma : float
        Twisting moment stiffness per load [m/rad], >= 0.
    C_Mx : float
        Overturning moment coefficient per load [m/rad], >= 0.
    sigma_alpha : float or None
        Slip relaxation length [m], > 0; required with ``lag="relaxation"``, unused
        (and may be None) with ``lag="none"``.
    sigma_gamma : float or None, optional
        Camber relaxation length [m], > 0; None: ``0.1 sigma_alpha``.
    lag : {"relaxation", "none"}, optional
        First-order relaxation of slip and camber (default), or none: a quasi-static
        tyre whose states are eliminated (models with it accept speeds >=
        :data:`NO_LAG_MIN_SPEED` only).
    C_alpha3 : float, optional
        Cubic cornering coefficient per load [1/rad^3] of ``Fy / Fz = C_alpha a +
        C_alpha3 a^3 + C_gamma g``, used by time responses with ``tyres="cubic"`` only
        (default 0; the Calspan Electra-Glide: ``-0.00041 (180/pi)^3``).

    Raises
    ------
    TypeError
        On a value that is not a real number.
    ValueError
        On a value out of range (naming it).

    Examples
    --------
    >>> t = Tyre.nominal()
    >>> t.C_alpha, t.sigma_gamma
    (12.753, 0.0075)
    >>> q = Tyre.nominal().no_lag()
    >>> q.lag, q.sigma_alpha
    ('none', None)
    """

    C_alpha: float
    C_gamma: float
    C_Malpha: float
    C_Mgamma: float
    C_Mx: float
    sigma_alpha: float | None = None
    sigma_gamma: float | None = None
    lag: str = "relaxation"
    C_alpha3: float = 0.0

    def __post_init__(self) -> None:
        if not isinstance(self.lag, str) or self.lag not in LAGS:
            raise invalid("lag", self.lag, LAGS, f"lag = {self.lag!r}: allowed 'relaxation' or 'none'")
        if self.sigma_alpha is None and self.lag == "relaxation":
            raise invalid("sigma_alpha", None, "required", "sigma_alpha: required for a tyre with lag='relaxation'")
        if self.sigma_gamma is None and self.sigma_alpha is not None:
            object.__setattr__(self, "sigma_gamma", 0.1 * real_number("sigma_alpha", self.sigma_alpha))
        for f in fields(self):
            value = getattr(self, f.name)
            if f.name != "lag" and not (value is None and f.name.startswith("sigma")):
                object.__setattr__(self, f.name, real_number(f.name, value))
        if not abs(self.C_alpha3) <= 1e12:
            raise invalid("C_alpha3", self.C_alpha3, "|C_alpha3| <= 1e12", "C_alpha3 must satisfy |C_alpha3| <= 1e12")
        values = self.values
        if self.lag == "none":  # relaxation lengths are not part of a no-lag tyre
            values[-2:] = 1.0
        _core.validate_tyres(values.reshape(1, -1))

    @classmethod
    def nominal(cls) -> Tyre:
        """The nominal tyre of Doria & Roa (2017), doi:10.1080/00423114.2017.1403032, Table 4.

        Returns
        -------
        Tyre
            With ``sigma_gamma = 0.1 sigma_alpha``.

        Examples
        --------
        >>> t = Tyre.nominal()
        >>> t.C_alpha, t.C_Malpha, t.sigma_alpha
        (12.753, 0.312, 0.075)
        """
        return cls.from_dict(_level("nominal"))

    @classmethod
    def level(cls, which: str) -> Tyre:
        """One level of every tyre factor of Doria & Roa (2017), Table 4.

        Parameters
        ----------
        which : {"low", "nominal", "high"}
            The level.

        Returns
        -------
        Tyre
            Every coefficient at that level (``sigma_gamma = 0.1 sigma_alpha``).

        Raises
        ------
        ValueError
            On another level name.

        Examples
        --------
        >>> Tyre.level("low").C_alpha, Tyre.level("high").C_alpha
        (9.565, 15.941)
        """
        return cls.from_dict(_level(which))

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> Tyre:
        """A tyre from a mapping of its coefficients.

        Parameters
        ----------
        d : Mapping[str, float]
            Names of :data:`TYRE_NAMES` to values (``sigma_gamma`` optional); keys that
            are compliance parameters are ignored (so one factor row can feed both).

        Returns
        -------
        Tyre
            The validated tyre.

        Raises
        ------
        ValueError
            On an unknown or missing name, or a value out of range.

        Examples
        --------
        >>> d = {**Tyre.nominal().to_dict(), "k_beta": 2800.0}
        >>> Tyre.from_dict(d) == Tyre.nominal()
        True
        """
        allowed = TYRE_NAMES + EXTRA_NAMES
        _check_keys("tyre", {k: v for k, v in d.items() if k not in COMPLIANCE_NAMES}, allowed)
        optional = ("sigma_gamma",) if d.get("lag", "relaxation") == "relaxation" else ("sigma_alpha", "sigma_gamma")
        missing = [k for k in TYRE_NAMES if k not in d and k not in optional]
        if missing:
            raise invalid(missing[0], None, "required", f"missing tyre parameter(s): {', '.join(missing)}")
        return cls(**{k: d[k] for k in allowed if k in d})

    @property
    def values(self) -> np.ndarray:
        """Values in the order of :data:`TYRE_NAMES`: ndarray of float, shape (7,) [1/rad, m/rad, m].

        A relaxation length a no-lag tyre does not have reads NaN.
        """
        return np.array([np.nan if getattr(self, k) is None else getattr(self, k) for k in TYRE_NAMES], dtype=float)

    def no_lag(self) -> Tyre:
        """The same coefficients as a no-lag (quasi-static) tyre.

        Returns
        -------
        Tyre
            ``lag="none"``, relaxation lengths dropped (None).

        Examples
        --------
        >>> Tyre.nominal().no_lag().to_dict()["lag"]
        'none'
        """
        return replace(self, lag="none", sigma_alpha=None, sigma_gamma=None)

    def replace(self, **changes: float) -> Tyre:
        """A copy with some coefficients changed (validated).

        Changing ``sigma_alpha`` alone keeps ``sigma_gamma`` at 0.1 sigma_alpha only if it
        was at that default before.

        Parameters
        ----------
        **changes : float
            Names of :data:`TYRE_NAMES` to new values.

        Returns
        -------
        Tyre
            The changed copy.

        Raises
        ------
        ValueError
            On an unknown name or a value out of range.

        Examples
        --------
        >>> t = Tyre.nominal().replace(sigma_alpha=0.1)
        >>> t.sigma_alpha, round(t.sigma_gamma, 12)
        (0.1, 0.01)
        """
        _check_keys("tyre", changes, TYRE_NAMES + EXTRA_NAMES)
        if "sigma_alpha" in changes and "sigma_gamma" not in changes and self.sigma_alpha is not None:
            if abs(self.sigma_gamma - 0.1 * self.sigma_alpha) <= 1e-15 * self.sigma_alpha:  # type: ignore[operator]
                changes = {**changes, "sigma_gamma": 0.1 * real_number("sigma_alpha", changes["sigma_alpha"])}
        return replace(self, **changes)

    def to_dict(self) -> dict[str, Any]:
        """The coefficients as a plain dictionary.

        Returns
        -------
        dict[str, float or str]
            Names of :data:`TYRE_NAMES` to values (a no-lag tyre's missing relaxation
            lengths left out), plus ``lag`` when it is ``"none"`` and ``C_alpha3`` when
            it is not 0, so that a relaxed linear tyre's dictionary is what it was.

        Examples
        --------
        >>> Tyre.nominal().to_dict()["C_gamma"]
        1.149
        """
        d = {k: v for k, v in asdict(self).items() if v is not None}
        if self.lag == "relaxation":
            del d["lag"]
        if self.C_alpha3 == 0.0:
            del d["C_alpha3"]
        return d


@dataclass(frozen=True)
class Compliance:
    """Front-frame twist compliance (see the module docstring).

    A twist joint between front frame and front wheel, axis in the plane of symmetry
    perpendicular to the steer axis, ``h_beta`` above the front wheel centre (Doria & Roa
    2017, doi:10.1080/00423114.2017.1403032).

    Parameters
    ----------
    k_beta : float
        Twist stiffness [N m/rad], > 0.
    c_beta : float
        Twist damping [N m s/rad], >= 0.
    h_beta : float
        Height of the twist axis above the front wheel centre [m].

    Raises
    ------
    TypeError
        On a value that is not a real number.
    ValueError
        On a value out of range (naming it).

    Examples
    --------
    >>> Compliance.nominal()
    Compliance(k_beta=2800.0, c_beta=25.0, h_beta=0.32)
    """

    k_beta: float
    c_beta: float
    h_beta: float

    def __post_init__(self) -> None:
        for f in fields(self):
            object.__setattr__(self, f.name, real_number(f.name, getattr(self, f.name)))
        _core.validate_compliances(self.values.reshape(1, -1))

    @classmethod
    def nominal(cls) -> Compliance:
        """The nominal compliance of Doria & Roa (2017), doi:10.1080/00423114.2017.1403032, Table 4.

        Returns
        -------
        Compliance
            ``k_beta`` [N m/rad], ``c_beta`` [N m s/rad], ``h_beta`` [m].

        Examples
        --------
        >>> Compliance.nominal().k_beta
        2800.0
        """
        return cls.from_dict(_level("nominal"))

    @classmethod
    def level(cls, which: str) -> Compliance:
        """One level of the compliance factors of Doria & Roa (2017), Table 4.

        Parameters
        ----------
        which : {"low", "nominal", "high"}
            The level.

        Returns
        -------
        Compliance
            Every compliance parameter at that level.

        Raises
        ------
        ValueError
            On another level name.

        Examples
        --------
        >>> Compliance.level("low")
        Compliance(k_beta=2100.0, c_beta=19.0, h_beta=0.24)
        """
        return cls.from_dict(_level(which))

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> Compliance:
        """A compliance from a mapping of its parameters.

        Parameters
        ----------
        d : Mapping[str, float]
            ``k_beta``, ``c_beta``, ``h_beta`` to values; tyre parameter names are ignored.

        Returns
        -------
        Compliance
            The validated compliance.

        Raises
        ------
        ValueError
            On an unknown or missing name, or a value out of range.

        Examples
        --------
        >>> Compliance.from_dict({"k_beta": 3000.0, "c_beta": 20.0, "h_beta": 0.3, "C_alpha": 12.0})
        Compliance(k_beta=3000.0, c_beta=20.0, h_beta=0.3)
        """
        _check_keys("compliance", {k: v for k, v in d.items() if k not in TYRE_NAMES}, COMPLIANCE_NAMES)
        missing = [k for k in COMPLIANCE_NAMES if k not in d]
        if missing:
            raise invalid(missing[0], None, "required", f"missing compliance parameter(s): {', '.join(missing)}")
        return cls(**{k: d[k] for k in COMPLIANCE_NAMES})

    @property
    def values(self) -> np.ndarray:
        """Values in the order of :data:`COMPLIANCE_NAMES`: ndarray of float, shape (3,) [N m/rad, N m s/rad, m]."""
        return np.array([getattr(self, k) for k in COMPLIANCE_NAMES], dtype=float)

    def replace(self, **changes: float) -> Compliance:
        """A copy with some parameters changed (validated).

        Parameters
        ----------
        **changes : float
            Names of :data:`COMPLIANCE_NAMES` to new values.

        Returns
        -------
        Compliance
            The changed copy.

        Raises
        ------
        ValueError
            On an unknown name or a value out of range.

        Examples
        --------
        >>> Compliance.nominal().replace(k_beta=1e5).k_beta
        100000.0
        """
        _check_keys("compliance", changes, COMPLIANCE_NAMES)
        return replace(self, **changes)

    def to_dict(self) -> dict[str, float]:
        """The parameters as a plain dictionary.

        Returns
        -------
        dict[str, float]
            ``k_beta``, ``c_beta``, ``h_beta`` to values.

        Examples
        --------
        >>> Compliance.nominal().to_dict()
        {'k_beta': 2800.0, 'c_beta': 25.0, 'h_beta': 0.32}
        """
        return asdict(self)
