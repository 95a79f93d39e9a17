"""Tyre and front-frame compliance parameters of the extended model.

Linear tyres normalised by each tyre's static load Fz (Doria & Roa 2017,
doi:10.1080/00423114.2017.1403032, Table 4; bikestab DESIGN.md "Extended"):

- lateral force ``Fy = Fz (C_alpha a' + C_gamma g')`` (slip force opposes lateral sliding,
  camber force pushes towards the lean side),
- yaw moment ``Mz = Fz (-C_Malpha a' + C_Mgamma g')`` (self-aligning moment turns the
  wheel towards its direction of travel, twisting moment towards the lean side),
- overturning moment ``Mx = -Fz C_Mx g`` (g, the actual camber: it rights the wheel),
- relaxation ``(sigma_alpha / v) d(a')/dt + a' = a``, likewise for camber with
  ``sigma_gamma`` (default ``0.1 sigma_alpha``).

Compliance: a twist joint between front frame and front wheel, axis in the plane of
symmetry perpendicular to the steer axis through the point ``h_beta`` above the front
wheel centre, stiffness ``k_beta`` and damping ``c_beta``.
"""

from __future__ import annotations

import tomllib
from collections.abc import Mapping
from dataclasses import asdict, dataclass, fields, replace
from importlib import resources
from typing import Any

import numpy as np

from bikestab import _core

_NAMES = _core.parameter_names()
TYRE_NAMES: tuple[str, ...] = tuple(_NAMES["tyre"])
COMPLIANCE_NAMES: tuple[str, ...] = tuple(_NAMES["compliance"])


def _factor_table() -> dict[str, Any]:
    text = (resources.files("bikestab") / "data" / "factors" / "doria2017.toml").read_text(encoding="utf-8")
    return tomllib.loads(text)


def _level(which: str) -> dict[str, float]:
    if which not in ("nominal", "low", "high"):
        raise ValueError(f"level {which!r}: expected 'nominal', 'low' or 'high'")
    return {name: float(spec[which]) for name, spec in _factor_table()["factors"].items()}


def _check_keys(kind: str, given: Mapping[str, Any], allowed: tuple[str, ...]) -> None:
    unknown = [k for k in given if k not in allowed]
    if unknown:
        raise ValueError(f"unknown {kind} parameter(s) {unknown}; allowed: {', '.join(allowed)}")


@dataclass(frozen=True)
class Tyre:
    """Linear tyre coefficients normalised by static load (see the module docstring).

    >>> t = Tyre.nominal()
    >>> t.C_alpha, t.sigma_gamma
    (12.753, 0.0075)
    """

    C_alpha: float
    C_gamma: float
    C_Malpha: float
    C_Mgamma: float
    C_Mx: float
    sigma_alpha: float
    sigma_gamma: float | None = None

    def __post_init__(self) -> None:
        if self.sigma_gamma is None:
            object.__setattr__(self, "sigma_gamma", 0.1 * float(self.sigma_alpha))
        for f in fields(self):
            v = getattr(self, f.name)
            if isinstance(v, bool) or not isinstance(v, (int, float, np.floating, np.integer)):
                raise TypeError(f"{f.name} must be a real number, got {v!r}")
            object.__setattr__(self, f.name, float(v))
        _core.validate_tyres(self.values.reshape(1, -1))

    @classmethod
    def nominal(cls) -> Tyre:
        """Nominal values of Doria & Roa (2017), Table 4 (``sigma_gamma = 0.1 sigma_alpha``)."""
        return cls.from_dict(_level("nominal"))

    @classmethod
    def level(cls, which: str) -> Tyre:
        """The ``'low'``, ``'nominal'`` or ``'high'`` level of every tyre factor of Table 4."""
        return cls.from_dict(_level(which))

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> Tyre:
        """From a mapping; keys that are not tyre parameters are ignored only if they are
        compliance parameters (so one factor row can feed both)."""
        _check_keys("tyre", {k: v for k, v in d.items() if k not in COMPLIANCE_NAMES}, TYRE_NAMES)
        missing = [k for k in TYRE_NAMES if k not in d and k != "sigma_gamma"]
        if missing:
            raise ValueError(f"missing tyre parameter(s): {', '.join(missing)}")
        return cls(**{k: d[k] for k in TYRE_NAMES if k in d})

    @property
    def values(self) -> np.ndarray:
        """Values in the order of :data:`TYRE_NAMES`."""
        return np.array([getattr(self, k) for k in TYRE_NAMES], dtype=float)

    def replace(self, **changes: float) -> Tyre:
        """A copy with changes; changing ``sigma_alpha`` alone keeps ``sigma_gamma`` at
        0.1 sigma_alpha only if it was at that default before."""
        _check_keys("tyre", changes, TYRE_NAMES)
        if "sigma_alpha" in changes and "sigma_gamma" not in changes:
            if abs(self.sigma_gamma - 0.1 * self.sigma_alpha) <= 1e-15 * self.sigma_alpha:  # type: ignore[operator]
                changes = {**changes, "sigma_gamma": 0.1 * float(changes["sigma_alpha"])}
        return replace(self, **changes)

    def to_dict(self) -> dict[str, float]:
        """Parameter names to values."""
        return asdict(self)


@dataclass(frozen=True)
class Compliance:
    """Front-frame twist compliance (see the module docstring).

    >>> Compliance.nominal()
    Compliance(k_beta=2800.0, c_beta=25.0, h_beta=0.32)
    """

    k_beta: float
    c_beta: float
    h_beta: float

    def __post_init__(self) -> None:
        for f in fields(self):
            v = getattr(self, f.name)
            if isinstance(v, bool) or not isinstance(v, (int, float, np.floating, np.integer)):
                raise TypeError(f"{f.name} must be a real number, got {v!r}")
            object.__setattr__(self, f.name, float(v))
        _core.validate_compliances(self.values.reshape(1, -1))

    @classmethod
    def nominal(cls) -> Compliance:
        """Nominal values of Doria & Roa (2017), Table 4."""
        return cls.from_dict(_level("nominal"))

    @classmethod
    def level(cls, which: str) -> Compliance:
        """The ``'low'``, ``'nominal'`` or ``'high'`` level of Table 4."""
        return cls.from_dict(_level(which))

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> Compliance:
        """From a mapping; tyre parameter names are ignored."""
        _check_keys("compliance", {k: v for k, v in d.items() if k not in TYRE_NAMES}, COMPLIANCE_NAMES)
        missing = [k for k in COMPLIANCE_NAMES if k not in d]
        if missing:
            raise ValueError(f"missing compliance parameter(s): {', '.join(missing)}")
        return cls(**{k: d[k] for k in COMPLIANCE_NAMES})

    @property
    def values(self) -> np.ndarray:
        """Values in the order of :data:`COMPLIANCE_NAMES`."""
        return np.array([getattr(self, k) for k in COMPLIANCE_NAMES], dtype=float)

    def replace(self, **changes: float) -> Compliance:
        """A copy with changes."""
        _check_keys("compliance", changes, COMPLIANCE_NAMES)
        return replace(self, **changes)

    def to_dict(self) -> dict[str, float]:
        """Parameter names to values."""
        return asdict(self)
