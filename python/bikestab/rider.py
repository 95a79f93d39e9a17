"""A rider on the bicycle: a rigid lumped body added to the rear frame.

:class:`Rider` is a mass, its centre of mass ``(x, z)`` and its inertia tensor about that
centre in the benchmark axes (Meijaard et al. 2007: x forward, y right, z down, origin at
the rear contact point). It comes from numbers (:class:`Rider` itself), from a
``yeadon.Human`` (Yeadon 1990's 95 anthropometric measurements, the ``yeadon`` package) placed
on the seat (:meth:`Rider.from_yeadon`), or from yeadon measurement and posture files seated on
a measured bicycle as BicycleParameters seats its riders (:meth:`Rider.seated`: the posture
that puts hands on the handlebar and feet on the pedals is solved by
``bicycleparameters.rider.rider_on_bike``). :meth:`bikestab.Bicycle.add_rider` attaches it
to the rear frame B; the exact combination (mass, centre of mass and the parallel-axis
theorem for the tensor) is the Rust core's, as for :meth:`bikestab.Bicycle.add_mass`.

A rider is rigid and symmetric in this model: the ``Ixy`` and ``Iyz`` products of a yeadon
human (non-zero when the left and right measurements differ) and the lateral offset of its
centre of mass do not enter the benchmark's plane-symmetric model, as in BicycleParameters.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from bikestab.errors import invalid, shorten
from bikestab.loading import real_number

#: Yeadon's frame to the benchmark frame: ``v_bike = YEADON_TO_BIKE @ v_yeadon`` (yeadon: z
#: from the pelvis to the head, x to the rider's left, y forward).
YEADON_TO_BIKE = np.array([[0.0, -1.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.0, -1.0]])
#: The measurements of a bicycle :meth:`Rider.seated` needs [m, rad]: seat tube and seat post
#: lengths, seat tube angle from horizontal, bottom bracket height, chain stay length,
#: handlebar width and the distances from the rear and front hubs to a hand grip.
SEAT_MEASUREMENTS = ("lst", "lsp", "lamst", "hbb", "lcs", "whb", "LhbR", "LhbF")


@dataclass(frozen=True)
class Rider:
    """A rigid rider: mass, centre of mass and inertia tensor in the benchmark axes.

    Parameters
    ----------
    m : float
        Mass [kg], > 0.
    x, z : float
        Centre of mass [m] (rear contact origin, z down: negative above the ground).
    inertia : tuple of 4 float
        ``(Ixx, Iyy, Izz, Ixz)`` about the centre of mass [kg m^2], benchmark sign
        convention (``Ixz = -int x z dm``).
    name : str, optional
        A label (default ``"rider"``).

    Examples
    --------
    A 70 kg rider as a uniform box 0.3 m x 0.4 m x 0.6 m (x, y, z edges) at the seat:

    >>> r = Rider.box(70.0, (0.3, 0.4, 0.6), x=0.3, z=-1.1)
    >>> [round(i, 4) for i in r.inertia]
    [3.0333, 2.625, 1.4583, 0.0]
    """

    m: float
    x: float
    z: float
    inertia: tuple[float, float, float, float]
    name: str = "rider"

    def __post_init__(self) -> None:
        for k in ("m", "x", "z"):
            object.__setattr__(self, k, real_number(k, getattr(self, k)))
        if self.m <= 0:
            raise invalid("m", self.m, "> 0", f"rider mass m must be > 0 kg, got {self.m!r}")
        if isinstance(self.inertia, (str, bytes)) or len(self.inertia) != 4:
            raise invalid(
                "inertia",
                self.inertia,
                "(Ixx, Iyy, Izz, Ixz)",
                f"rider inertia must be (Ixx, Iyy, Izz, Ixz) [kg m^2], got {shorten(self.inertia)}",
            )
        object.__setattr__(self, "inertia", tuple(real_number("inertia", i) for i in self.inertia))

    @classmethod
    def box(cls, m: float, edges: Sequence[float], x: float, z: float, name: str = "rider") -> Rider:
        """A uniform box (edges ``lx, ly, lz`` [m] along x, y, z) of mass ``m`` [kg] centred at ``(x, z)``.

        Parameters
        ----------
        m : float
            Mass [kg].
        edges : sequence of 3 float
            Edge lengths along x, y, z [m].
        x, z : float
            Centre [m].
        name : str, optional
            A label.

        Returns
        -------
        Rider
            ``Ixx = m (ly^2 + lz^2) / 12`` etc., ``Ixz = 0``.

        Examples
        --------
        >>> Rider.box(12.0, (1.0, 1.0, 1.0), 0.0, -1.0).inertia
        (2.0, 2.0, 2.0, 0.0)
        """
        lx, ly, lz = (real_number("box edge", e) for e in edges)
        m = real_number("m", m)
        return cls(m, x, z, (m * (ly**2 + lz**2) / 12, m * (lx**2 + lz**2) / 12, m * (lx**2 + ly**2) / 12, 0.0), name)

    @classmethod
    def from_yeadon(cls, human: Any, seat: Sequence[float], name: str = "rider") -> Rider:
        """The rider of a configured ``yeadon.Human`` whose origin (the centre of its lowest
        pelvis stadium, Ls0) sits at ``seat``.

        Parameters
        ----------
        human : yeadon.Human
            The human in its posture (``human.set_CFG_dict``).
        seat : (float, float)
            ``(x, z)`` of the human's origin in the benchmark frame [m].
        name : str, optional
            A label.

        Returns
        -------
        Rider
            Mass ``human.mass``; centre ``seat + R c`` with ``c = human.center_of_mass`` and
            ``R`` = :data:`YEADON_TO_BIKE`; inertia ``R I R^T`` about the centre
            (``human.inertia_transformed(rotmat=R)``), as ``(Ixx, Iyy, Izz, Ixz)``.

        Examples
        --------
        >>> class Sphere:  # a stand-in with yeadon's attributes: a 1 kg ball 1 m above Ls0
        ...     mass, center_of_mass = 1.0, np.array([[0.0], [0.0], [1.0]])
        ...     def inertia_transformed(self, rotmat):
        ...         return 0.1 * np.eye(3)
        >>> r = Rider.from_yeadon(Sphere(), seat=(0.3, -0.8))
        >>> r.m, r.x, r.z, r.inertia
        (1.0, 0.3, -1.8, (0.1, 0.1, 0.1, 0.0))
        """
        sx, sz = (real_number("seat", s) for s in seat)
        com = np.array([sx, 0.0, sz]) + YEADON_TO_BIKE @ np.asarray(human.center_of_mass, float).reshape(3)
        i = np.asarray(human.inertia_transformed(rotmat=YEADON_TO_BIKE), float)
        return cls(float(human.mass), float(com[0]), float(com[2]), (i[0, 0], i[1, 1], i[2, 2], i[0, 2]), name)

    @classmethod
    def seated(
        cls,
        measurements: str | Path,
        posture: str | Path,
        bike: Any,
        measured: Mapping[str, float],
        name: str | None = None,
    ) -> Rider:
        """A yeadon rider seated on a measured bicycle, as BicycleParameters does it.

        The human is built from its measurement and posture files; its joint angles are
        solved (``bicycleparameters.rider.rider_on_bike``) so that the hands reach the
        handlebar and the feet the pedals; its origin sits on the seat, at distance
        ``lsp + lst`` from the bottom bracket along the seat tube:
        ``x = sqrt(lcs^2 - (rR - hbb)^2) - (lsp + lst) cos(lamst)``,
        ``z = -hbb - (lsp + lst) sin(lamst)``.

        Parameters
        ----------
        measurements : str or Path
            A yeadon measurement file (the 95 measurements, YAML ``name: value``).
        posture : str or Path
            A yeadon configuration file (``somersault`` is used: the torso's lean).
        bike : Bicycle
            The bicycle without rider (``w``, ``rR``, ``rF`` are used).
        measured : Mapping[str, float]
            The bicycle's :data:`SEAT_MEASUREMENTS` [m, rad].
        name : str, optional
            A label (default: the measurement file's stem).

        Returns
        -------
        Rider

        Raises
        ------
        ImportError
            Without ``yeadon`` and ``bicycleparameters`` (``pip install bikestab[rider]``).
        ValueError
            On a missing measurement.

        Examples
        --------
        >>> from bikestab import Bicycle
        >>> meas = dict(lst=0.55, lsp=0.2, lamst=1.27, hbb=0.29, lcs=0.42, whb=0.54, LhbR=1.08, LhbF=0.91)
        >>> Rider.seated("JasonYeadonMeas.txt", "cfg.txt", Bicycle.benchmark(), meas)  # doctest: +SKIP
        """
        missing = [k for k in SEAT_MEASUREMENTS if k not in measured]
        if missing:
            raise invalid(
                f"measured[{missing[0]!r}]",
                None,
                SEAT_MEASUREMENTS,
                f"measured needs {', '.join(SEAT_MEASUREMENTS)}; missing {', '.join(missing)}",
            )
        try:
            import yeadon  # noqa: F401  (rider_on_bike builds the human with it)
            from bicycleparameters.rider import rider_on_bike
        except ImportError:
            raise ImportError("Rider.seated needs yeadon and bicycleparameters: pip install bikestab[rider]") from None
        meas = {k: real_number(k, measured[k]) for k in SEAT_MEASUREMENTS}
        human = rider_on_bike(bike.to_dict(), meas, str(measurements), str(posture), False)
        length = meas["lsp"] + meas["lst"]
        seat = (
            math.sqrt(meas["lcs"] ** 2 - (bike["rR"] - meas["hbb"]) ** 2) - length * math.cos(meas["lamst"]),
            -meas["hbb"] - length * math.sin(meas["lamst"]),
        )
        return cls.from_yeadon(human, seat, name or Path(measurements).stem.removesuffix("YeadonMeas"))


def add_rider(bike: Any, rider: Rider) -> Any:
    """``bike`` with ``rider`` attached to its rear frame (:meth:`bikestab.Bicycle.add_rider`).

    Parameters
    ----------
    bike : Bicycle
        The bicycle.
    rider : Rider
        The rider.

    Returns
    -------
    Bicycle
        ``mB' = mB + m``, ``(xB', zB')`` the combined centre of mass and the rear frame's
        inertia about it by the parallel-axis theorem (the core's
        :meth:`~bikestab.Bicycle.add_mass`); named ``"<bike> + <rider>"``.

    Examples
    --------
    >>> from bikestab import Bicycle
    >>> b = add_rider(Bicycle.benchmark(), Rider(10.0, 0.3, -0.9, (0.0, 0.0, 0.0, 0.0)))
    >>> b["mB"], b["xB"], b["IBxx"], b.name
    (95.0, 0.3, 9.2, 'benchmark + rider')
    """
    if not isinstance(rider, Rider):
        raise TypeError(f"rider must be a bikestab.rider.Rider, got {type(rider).__name__}")
    out = bike.add_mass("rear_frame", m=rider.m, x=rider.x, z=rider.z, inertia=rider.inertia)
    out.name = f"{bike.name} + {rider.name}"
    return out
