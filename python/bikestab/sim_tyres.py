"""Tyre laws of time responses beside the linear one: the Magic-Formula saturation
(:class:`Saturation`) and the Calspan cubic cornering law (:class:`Cubic`).

The cubic law (``simulate(..., tyres="cubic")``) adds ``C_alpha3 alpha^3`` to each tyre's
normalised lateral force, ``Fy / Fz = C_alpha alpha + C_alpha3 alpha^3 + C_gamma gamma``,
with ``alpha`` the slip angle the model's force uses (the transient slip of a relaxed
tyre, ``-s / v`` of a no-lag one); the aligning and overturning moments stay linear. Its
coefficient is each tyre's :attr:`bikestab.Tyre.C_alpha3` unless a :class:`Cubic` gives
another. Source of the Electra-Glide's value: the Calspan data sheet (Roland 1973,
"Simulation study of motorcycle stability at high speed", Figure 3;
``bikestab/data/calspan/electra_glide.toml``), ``cornering_cubic_coefficient_per_deg3 =
-0.00041`` with the cornering coefficient 0.101 per deg, i.e. ``-0.00041 (180/pi)^3 =
-77.12`` per rad^3 (:data:`CALSPAN_C_ALPHA3`). That the sheet's coefficient multiplies
``alpha^3`` in ``Fy / Fz`` is how its name reads; the report's equation was not available.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field
from typing import Any

from bikestab import _core
from bikestab.loading import real_number as _real

#: The Calspan Electra-Glide's cubic cornering coefficient [1/rad^3]: -0.00041 per deg^3.
CALSPAN_C_ALPHA3 = -0.00041 * (180.0 / math.pi) ** 3


@dataclass(frozen=True)
class Saturation:
    """Magic-Formula saturation ``Y(s) = D sin(C atan(s / (C D)))`` of both tyres.

    ``Y'(0) = 1``, so small motions equal the linear model (Pacejka, *Tire and Vehicle
    Dynamics*, 3rd ed. 2012, sec. 4.3.2). Defaults come from the Rust core (see the module
    docstring).

    Parameters
    ----------
    force_D : float, optional
        Peak of the normalised lateral force ``Fy / Fz``: a friction coefficient [-], > 0
        (default 1.0).
    force_C : float, optional
        Shape factor of the force [-], > 0 (default 1.3).
    moment_D : float, optional
        Peak of the normalised aligning moment ``Mz / Fz`` [m], > 0 (default 0.017).
    moment_C : float, optional
        Shape factor of the moment [-], > 0 (default 2.4).

    Examples
    --------
    >>> Saturation()
    Saturation(force_D=1.0, force_C=1.3, moment_D=0.017, moment_C=2.4)
    """

    force_D: float = field(default_factory=lambda: _core.sim_saturation_defaults()[0])
    force_C: float = field(default_factory=lambda: _core.sim_saturation_defaults()[1])
    moment_D: float = field(default_factory=lambda: _core.sim_saturation_defaults()[2])
    moment_C: float = field(default_factory=lambda: _core.sim_saturation_defaults()[3])

    def values(self) -> list[float]:
        """The four factors in field order.

        Returns
        -------
        list of float
            ``[force_D, force_C, moment_D [m], moment_C]``.

        Raises
        ------
        TypeError
            On a factor that is not a real number.

        Examples
        --------
        >>> Saturation(force_D=0.8).values()
        [0.8, 1.3, 0.017, 2.4]
        """
        return [_real(k, v) for k, v in asdict(self).items()]


@dataclass(frozen=True)
class Cubic:
    """The cubic cornering coefficients of ``tyres="cubic"`` (see the module docstring).

    Parameters
    ----------
    front, rear : float or None, optional
        ``C_alpha3`` [1/rad^3] of the front / rear tyre in ``Fy / Fz = C_alpha alpha +
        C_alpha3 alpha^3 + C_gamma gamma``; None (default): the model's tyre's own
        :attr:`bikestab.Tyre.C_alpha3`.

    Examples
    --------
    >>> round(Cubic.calspan().front, 2)
    -77.12
    """

    front: float | None = None
    rear: float | None = None

    @classmethod
    def calspan(cls) -> Cubic:
        """Both tyres at the Calspan Electra-Glide's :data:`CALSPAN_C_ALPHA3`.

        Returns
        -------
        Cubic
            ``front = rear = -0.00041 (180/pi)^3`` [1/rad^3].

        Examples
        --------
        >>> Cubic.calspan() == Cubic(CALSPAN_C_ALPHA3, CALSPAN_C_ALPHA3)
        True
        """
        return cls(CALSPAN_C_ALPHA3, CALSPAN_C_ALPHA3)


def cubic_values(model: Any, cubic: Cubic | None) -> list[float]:
    """``[C_alpha3 rear, C_alpha3 front]`` [1/rad^3] of a response with cubic tyres.

    Parameters
    ----------
    model : Extended
        The model (its tyres give the coefficients ``cubic`` leaves None).
    cubic : Cubic or None
        Overrides; None: the model's tyres'.

    Returns
    -------
    list of float
        Rear first, as the core's spec takes them.

    Raises
    ------
    TypeError
        On a ``cubic`` that is not a :class:`Cubic`, or a coefficient that is not a real number.

    Examples
    --------
    >>> from bikestab import Vehicle
    >>> [round(c, 2) for c in cubic_values(Vehicle.load("electra_glide").model("rigid"), None)]
    [-77.12, -77.12]
    """
    cubic = cubic or Cubic()
    if not isinstance(cubic, Cubic):
        raise TypeError(f"cubic must be a Cubic, got {type(cubic).__name__}")
    rear = model.rear_tyre.C_alpha3 if cubic.rear is None else cubic.rear
    front = model.front_tyre.C_alpha3 if cubic.front is None else cubic.front
    return [_real("cubic.rear", rear), _real("cubic.front", front)]
