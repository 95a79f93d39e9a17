"""The rider's lean relative to the rear frame: an optional degree of freedom.

The eighth degree of freedom of the Calspan motorcycle simulation (Roland 1973), which its
weave runs locked ("rider rigid, hands off"). A part of the rear frame, the rider's leaning
body (mass, centre of mass, inertia about it), is hinged to the rest of the rear frame
about a longitudinal axis at ``hinge_height`` above the ground, with a spring and a damper
in the hinge (derived in ``tools/derive_rider.py``, closed in
``crates/bikecore/src/extended/rider.rs``; benchmark axes: x forward, z down, origin at
the rear contact point, upright)::

    T_rider = -stiffness phi_rider - damping phi_riderdot    (on the body, reaction on the frame)

The rear frame's benchmark parameters keep holding the whole rider: the leaning body is a
*part* of them (lighter than the rear frame, and what remains must have a possible inertia;
both are checked). The model gains the states ``phi_rider`` (the body's lean relative to the
frame, positive to the right) and ``phi_riderdot``. Without a :class:`RiderLean` (the
default, a rigid rider) every model is the one without it, bit for bit.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import asdict, dataclass, fields, replace
from typing import TYPE_CHECKING, Any

import numpy as np

from bikestab import _core
from bikestab.errors import invalid
from bikestab.loading import real_number

if TYPE_CHECKING:
    from bikestab.bicycle import Bicycle
    from bikestab.rider import Rider

#: Names of the rider-lean values, in the order of :attr:`RiderLean.values` (the core's).
RIDER_LEAN_NAMES: tuple[str, ...] = tuple(_core.rider_names())
#: The values a vehicle file's ``[rider_lean]`` table must give (the others default to 0).
REQUIRED = ("mass", "x", "z", "ixx", "iyy", "izz", "hinge_height")


@dataclass(frozen=True, kw_only=True)
class RiderLean:
    """The rider's leaning body and its hinge (SI units, benchmark axes, upright).

    Parameters
    ----------
    mass : float
        Mass of the leaning body [kg], > 0 and below the rear frame's ``mB`` (which holds it).
    x, z : float
        Its centre of mass [m] (z down: negative above the ground).
    ixx, iyy, izz : float
        Its moments of inertia about its centre of mass [kg m^2], >= 0.
    ixz : float, default 0.0
        Its product of inertia [kg m^2] (benchmark sign, ``Ixz = -int x z dm``);
        ``ixz^2 <= ixx izz``.
    hinge_height : float
        Height of the longitudinal hinge axis above the ground [m], > 0.
    stiffness : float, default 0.0
        Lean stiffness of the hinge [N m/rad], >= 0.
    damping : float, default 0.0
        Lean damping of the hinge [N m s/rad], >= 0.

    Raises
    ------
    TypeError
        A value that is not a real number.
    ValueError
        A value out of range, naming the field (``rider_lean.<field>``). Whether the body is
        a part of a given rear frame is checked with the bicycle (:meth:`validate_on`, and
        by every model built with it).

    Examples
    --------
    >>> torso = RiderLean(mass=40.0, x=0.3, z=-1.1, ixx=1.5, iyy=1.4, izz=0.5,
    ...                   hinge_height=0.9, stiffness=800.0, damping=40.0)
    >>> torso.ixz, torso.values.shape
    (0.0, (10,))
    >>> RiderLean(mass=40.0, x=0.3, z=-1.1, ixx=1.5, iyy=1.4, izz=0.5, hinge_height=0.0)
    Traceback (most recent call last):
    ...
    bikestab.InvalidParameterError: rider_lean.hinge_height = 0: must be > 0 m (above the ground)
    """

    mass: float
    x: float
    z: float
    ixx: float
    iyy: float
    izz: float
    ixz: float = 0.0
    hinge_height: float
    stiffness: float = 0.0
    damping: float = 0.0

    def __post_init__(self) -> None:
        for f in fields(self):
            object.__setattr__(self, f.name, real_number(f"rider_lean.{f.name}", getattr(self, f.name)))
        _core.validate_rider(list(self.values))  # the body alone; the rear frame: validate_on

    @property
    def values(self) -> np.ndarray:
        """Values in the order of :data:`RIDER_LEAN_NAMES`: ndarray of float, shape (10,)."""
        return np.array([getattr(self, k) for k in RIDER_LEAN_NAMES], dtype=float)

    def validate_on(self, bike: Bicycle) -> None:
        """Check that the leaning body is a part of the rear frame of ``bike``.

        Parameters
        ----------
        bike : Bicycle
            The bicycle whose rear frame (``mB``, ``xB``, ``zB``, ``IB..``) holds the body.

        Raises
        ------
        ValueError
            The body is as heavy as the rear frame or heavier, or the rest of the rear frame
            would have an impossible inertia (the message gives it).

        Examples
        --------
        >>> from bikestab import Bicycle
        >>> RiderLean(mass=40.0, x=0.3, z=-1.1, ixx=1.5, iyy=1.4, izz=0.5,
        ...           hinge_height=0.9).validate_on(Bicycle.benchmark())
        >>> RiderLean(mass=90.0, x=0.3, z=-1.1, ixx=1.5, iyy=1.4, izz=0.5,
        ...           hinge_height=0.9).validate_on(Bicycle.benchmark())  # doctest: +ELLIPSIS
        Traceback (most recent call last):
        ...
        bikestab.InvalidParameterError: rider_lean.mass = 90: must be > 0 and below the rear frame's mass mB = 85 kg...
        """
        _core.validate_rider(list(self.values), list(bike.core_row[0]))

    def remainder_inertia(self, bike: Bicycle) -> np.ndarray:
        """Inertia of the rear frame of ``bike`` without the leaning body.

        Parameters
        ----------
        bike : Bicycle
            The bicycle whose rear frame holds the body.

        Returns
        -------
        ndarray of float, shape (4,)
            ``(Ixx, Iyy, Izz, Ixz)`` [kg m^2] about the remainder's own centre of mass
            (parallel-axis theorem, benchmark sign of ``Ixz``).

        Examples
        --------
        >>> from bikestab import Bicycle
        >>> r = RiderLean(mass=40.0, x=0.3, z=-1.1, ixx=1.5, iyy=1.4, izz=0.5, hinge_height=0.9)
        >>> [round(float(i), 4) for i in r.remainder_inertia(Bicycle.benchmark())]
        [4.6778, 6.5778, 2.3, 2.4]
        """
        return np.array(_core.rider_remainder_inertia(list(self.values), list(bike.core_row[0])))

    @classmethod
    def from_rider(cls, rider: Rider, hinge_height: float, stiffness: float = 0.0,
                   damping: float = 0.0) -> RiderLean:
        """The leaning body from a lumped :class:`bikestab.rider.Rider` (e.g. the upper body).

        Parameters
        ----------
        rider : Rider
            Mass, centre of mass and inertia ``(Ixx, Iyy, Izz, Ixz)`` of the part that leans.
        hinge_height : float
            Height of the hinge axis above the ground [m].
        stiffness, damping : float, default 0.0
            Lean stiffness [N m/rad] and damping [N m s/rad] of the hinge.

        Returns
        -------
        RiderLean

        Examples
        --------
        >>> from bikestab.rider import Rider
        >>> upper = Rider(40.0, 0.3, -1.1, (1.5, 1.4, 0.5, 0.0))
        >>> RiderLean.from_rider(upper, 0.9, stiffness=800.0).mass
        40.0
        """
        ixx, iyy, izz, ixz = rider.inertia
        return cls(mass=rider.m, x=rider.x, z=rider.z, ixx=ixx, iyy=iyy, izz=izz, ixz=ixz,
                   hinge_height=hinge_height, stiffness=stiffness, damping=damping)

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> RiderLean:
        """The leaning body from a mapping (e.g. the ``[rider_lean]`` table of a vehicle file).

        Parameters
        ----------
        d : Mapping[str, float]
            Names of :data:`RIDER_LEAN_NAMES` to values; those of :data:`REQUIRED` required.

        Returns
        -------
        RiderLean

        Raises
        ------
        ValueError
            An unknown or missing key, or a value out of range.

        Examples
        --------
        >>> RiderLean.from_dict({"mass": 40.0, "x": 0.3, "z": -1.1, "ixx": 1.5, "iyy": 1.4,
        ...                      "izz": 0.5, "hinge_height": 0.9}).stiffness
        0.0
        """
        unknown = [k for k in d if k not in RIDER_LEAN_NAMES]
        if unknown:
            raise invalid(unknown[0], d[unknown[0]], RIDER_LEAN_NAMES,
                          f"unknown rider_lean parameter(s) {unknown}; allowed: {', '.join(RIDER_LEAN_NAMES)}")
        missing = [k for k in REQUIRED if k not in d]
        if missing:
            raise invalid(missing[0], None, "required", f"missing rider_lean parameter(s): {', '.join(missing)}")
        return cls(**dict(d))

    def to_dict(self) -> dict[str, float]:
        """The parameters as a plain dictionary (every name of :data:`RIDER_LEAN_NAMES`).

        Returns
        -------
        dict[str, float]

        Examples
        --------
        >>> RiderLean(mass=40.0, x=0.3, z=-1.1, ixx=1.5, iyy=1.4, izz=0.5,
        ...           hinge_height=0.9).to_dict()["damping"]
        0.0
        """
        return asdict(self)

    def replace(self, **changes: float) -> RiderLean:
        """A copy with some parameters changed (validated).

        Parameters
        ----------
        **changes : float
            Names of :data:`RIDER_LEAN_NAMES` to new values.

        Returns
        -------
        RiderLean

        Examples
        --------
        >>> r = RiderLean(mass=40.0, x=0.3, z=-1.1, ixx=1.5, iyy=1.4, izz=0.5, hinge_height=0.9)
        >>> r.replace(stiffness=500.0).stiffness
        500.0
        """
        return replace(self, **changes)
