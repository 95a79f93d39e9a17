"""Aerodynamic parameters of the extended model: drag, lift, pitching moment.

The loads (derived in ``tools/derive_aero.py``, closed in ``crates/bikecore/src/extended/aero.rs``;
benchmark axes: x forward, z down, origin at the rear contact point, upright):

- body drag ``F = -(rho Cd A / 2) |V| V`` at ``(x, z)`` on the rear frame, ``V`` the velocity
  of that point relative to still air;
- windshield drag, the same with ``windshield_cd_area`` at ``(windshield_x, windshield_z)``
  fixed in the front frame (it turns with the fork: its moment about the steer axis);
- lift ``rho C_L A v^2 / 2`` (up) at ``(x, z)``; pitching moment ``rho C_M A l v^2 / 2``
  (nose up) on the rear frame;
- a drive thrust at the rear contact balancing the drag (a rear-wheel drive torque).

Linearized about upright running at ``v > 0`` they add a damping ``v C1a`` and a stiffness
``v^2 K2a`` to the mechanics, and the steady normal loads become
``Fz(v) = Fz0 + v^2 Fz2`` by the pitch balance about the rear contact::

    Fz_f(v) = Fz_f0 - v^2 (k_a h_a + k_w h_w + k_l x + c_m) / w,    Fz_r(v) = m g - k_l v^2 - Fz_f(v)

(``k = rho C A / 2``, ``h = -z``); the tyre forces, per unit load, follow them. Speeds at
which a normal load would be <= 0 are refused (:meth:`bikestab.Extended.normal_loads`).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import asdict, dataclass, fields, replace
from typing import Any

import numpy as np

from bikestab import _core
from bikestab.errors import invalid
from bikestab.loading import real_number

#: Names of the aerodynamic values, in the order of :attr:`Aero.values` (the core's).
AERO_NAMES: tuple[str, ...] = tuple(_core.aero_names())
#: ISA sea-level air density [kg/m^3] (ISO 2533:1975, Standard Atmosphere; ICAO Doc 7488).
RHO_ISA = 1.225


@dataclass(frozen=True, kw_only=True)
class Aero:
    """Aerodynamic parameters (SI units; see the module docstring for the loads).

    Parameters
    ----------
    cd_area : float
        Body drag area ``Cd A`` [m^2], >= 0 (on the rear frame).
    x, z : float
        Body centre of pressure [m] (benchmark axes, z down: ``z < 0`` above the ground);
        lift acts there too.
    windshield_cd_area : float, default 0.0
        Windshield drag area ``Cd A`` [m^2], >= 0 (on the front frame).
    windshield_x, windshield_z : float, default 0.0
        Windshield centre of pressure [m], fixed in the front frame, given upright.
    cl_area : float, default 0.0
        Lift area ``C_L A`` [m^2] (positive: up).
    cm_volume : float, default 0.0
        Pitching-moment volume ``C_M A l`` [m^3] (positive: nose up).
    rho : float, default 1.225
        Air density [kg/m^3], > 0 (ISA sea level, :data:`RHO_ISA`).

    Raises
    ------
    TypeError
        A value that is not a real number.
    ValueError
        A value out of range (a negative area, NaN, ``rho <= 0``), naming the field.

    Examples
    --------
    >>> a = Aero(cd_area=0.6, x=0.6, z=-0.6)
    >>> a.rho, a.windshield_cd_area
    (1.225, 0.0)
    >>> Aero(cd_area=-1.0, x=0.0, z=0.0)
    Traceback (most recent call last):
    ...
    bikestab.InvalidParameterError: aero.cd_area = -1: a drag area must be >= 0 m^2
    """

    rho: float = RHO_ISA
    cd_area: float
    x: float
    z: float
    windshield_cd_area: float = 0.0
    windshield_x: float = 0.0
    windshield_z: float = 0.0
    cl_area: float = 0.0
    cm_volume: float = 0.0

    def __post_init__(self) -> None:
        for f in fields(self):
            object.__setattr__(self, f.name, real_number(f"aero.{f.name}", getattr(self, f.name)))
        _core.validate_aero(list(self.values))

    @property
    def values(self) -> np.ndarray:
        """Values in the order of :data:`AERO_NAMES`: ndarray of float, shape (9,)."""
        return np.array([getattr(self, k) for k in AERO_NAMES], dtype=float)

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> Aero:
        """Aerodynamic parameters from a mapping (e.g. the ``[aero]`` table of a vehicle file).

        Parameters
        ----------
        d : Mapping[str, float]
            Names of :data:`AERO_NAMES` to values; ``cd_area``, ``x``, ``z`` required.

        Returns
        -------
        Aero

        Raises
        ------
        ValueError
            An unknown or missing key, or a value out of range.

        Examples
        --------
        >>> Aero.from_dict({"cd_area": 0.5, "x": 0.6, "z": -0.7}).cd_area
        0.5
        """
        unknown = [k for k in d if k not in AERO_NAMES]
        if unknown:
            raise invalid(unknown[0], d[unknown[0]], AERO_NAMES,
                          f"unknown aero parameter(s) {unknown}; allowed: {', '.join(AERO_NAMES)}")
        missing = [k for k in ("cd_area", "x", "z") if k not in d]
        if missing:
            raise invalid(missing[0], None, "required", f"missing aero parameter(s): {', '.join(missing)}")
        return cls(**dict(d))

    def to_dict(self) -> dict[str, float]:
        """The parameters as a plain dictionary (every name of :data:`AERO_NAMES`).

        Returns
        -------
        dict[str, float]

        Examples
        --------
        >>> Aero(cd_area=0.5, x=0.6, z=-0.7).to_dict()["rho"]
        1.225
        """
        return asdict(self)

    def replace(self, **changes: float) -> Aero:
        """A copy with some parameters changed (validated).

        Parameters
        ----------
        **changes : float
            Names of :data:`AERO_NAMES` to new values.

        Returns
        -------
        Aero

        Examples
        --------
        >>> Aero(cd_area=0.5, x=0.6, z=-0.7).replace(cd_area=0.6).cd_area
        0.6
        """
        return replace(self, **changes)
