"""The extended model: tyre slip with relaxation and front-frame twist compliance.

Same bodies as the Whipple model, hands off, constant forward speed v; the lateral no-slip
constraints are replaced by linear tyres with relaxation (Doria & Roa 2017,
doi:10.1080/00423114.2017.1403032), and a twist joint lets the front wheel rotate about an
axis perpendicular to the steer axis, ``h_beta`` above the front wheel centre. The
mechanics are derived symbolically in ``tools/derive_extended.py`` (every axis and sign is
documented there) and closed in Rust as ``x' = A(v) x + B u`` with
``A(v) = A0 + v A1 + v^2 A2`` and the states

``phi, delta, beta, v_y, r, phidot, deltadot, betadot, alpha_r, alpha_f, gamma_r, gamma_f``

(without ``beta`` and ``betadot`` when ``rigid_front=True``, and without the ``alpha``,
``gamma`` of a tyre with ``lag="none"``: its forces follow the slip ``-s/v`` instantly,
which adds ``A_{-1} / v`` to ``A(v)``; such a model accepts speeds ``>= v_min = 0.1`` m/s
only, and every call refuses lower or negative speeds with a ValueError). With ``aero``
(:class:`bikestab.aero.Aero`) drag, lift, pitching moment and the load transfer of the
normal loads enter ``A1`` and ``A2`` (``tools/derive_aero.py``; with a no-lag tyre ``A1``
also gets the load transfer of its ``1/v`` term); without it the model is bit-identical to
the one without the argument. With ``rider_lean`` (:class:`bikestab.rider_lean.RiderLean`)
part of the rear frame leans on a hinge: the states gain ``phi_rider`` (after the other
angles) and ``phi_riderdot`` (after the other rates), ``tools/derive_rider.py``.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from bikestab import _core
from bikestab.aero import Aero
from bikestab.arguments import speeds_array, threads_value
from bikestab.bicycle import Bicycle
from bikestab.errors import not_a_bicycle
from bikestab.modes import ModalAnalysis
from bikestab.rider_lean import RiderLean
from bikestab.tyres import Compliance, Tyre


def _speeds(speeds: Any) -> np.ndarray:
    return speeds_array(speeds)


class Extended(ModalAnalysis):
    """The linear extended model of one bicycle with tyres and compliance.

    ``x' = A(v) x + B u`` with ``A(v) = A0 + v A1 + v^2 A2``, the Whipple bodies with
    linear relaxed tyres and a front-frame twist joint (Doria & Roa 2017,
    doi:10.1080/00423114.2017.1403032; bodies of Meijaard et al. 2007,
    doi:10.1098/rspa.2007.1857). States ``phi, delta, beta, v_y, r, phidot, deltadot,
    betadot, alpha_r, alpha_f, gamma_r, gamma_f`` (without ``beta, betadot`` when
    ``rigid_front=True``), inputs ``u = [Tphi, Tdelta]`` [N m].

    Parameters
    ----------
    bike : Bicycle
        The benchmark parameters.
    tyre : Tyre or (Tyre, Tyre) or None, optional
        One :class:`Tyre` for both wheels, or ``(front, rear)``; None: :meth:`Tyre.nominal`.
    compliance : Compliance or None, optional
        The twist joint; None: :meth:`Compliance.nominal` (must be None with
        ``rigid_front=True``).
    rigid_front : bool, optional
        No twist joint (10 states instead of 12).
    c_delta : float, optional
        Steering damper [N m s/rad], >= 0 (default 0).
    aero : Aero or None, optional
        Aerodynamics and load transfer (:mod:`bikestab.aero`); None (default): none. With
        it the model holds for ``0 <= v <`` :attr:`speed_limit` (speeds outside are refused
        by :meth:`state_matrix` and :meth:`eigenvalues`).
    rider_lean : RiderLean or None, optional
        The rider's lean hinge (:mod:`bikestab.rider_lean`): a part of the rear frame leans
        about a longitudinal axis (states ``phi_rider``, ``phi_riderdot``); None (default):
        a rigid rider.

    Raises
    ------
    TypeError
        On arguments of the wrong type.
    ValueError
        On a compliance with ``rigid_front=True`` or an invalid parameter (naming it).

    Examples
    --------
    >>> model = Extended(Bicycle.benchmark())
    >>> model.state_names[:5]
    ('phi', 'delta', 'beta', 'v_y', 'r')
    >>> ev = model.eigenvalues([10.0])[0]
    >>> bool(np.all(ev.real < 0))
    True
    """

    input_names: tuple[str, ...] = ("Tphi", "Tdelta")

    def __init__(
        self,
        bike: Bicycle,
        tyre: Tyre | tuple[Tyre, Tyre] | None = None,
        compliance: Compliance | None = None,
        rigid_front: bool = False,
        c_delta: float = 0.0,
        aero: Aero | None = None,
        rider_lean: RiderLean | None = None,
    ) -> None:
        if aero is not None and not isinstance(aero, Aero):
            raise TypeError(f"aero must be an Aero or None, got {type(aero).__name__}")
        if rider_lean is not None and not isinstance(rider_lean, RiderLean):
            raise TypeError(f"rider_lean must be a RiderLean or None, got {type(rider_lean).__name__}")
        if not isinstance(bike, Bicycle):
            raise not_a_bicycle("Extended", bike)
        if tyre is None:
            tyre = Tyre.nominal()
        if isinstance(tyre, Tyre):
            front, rear = tyre, tyre
        else:
            try:
                front, rear = tyre
            except (TypeError, ValueError):
                raise TypeError("tyre must be a Tyre or a (front, rear) pair of Tyre") from None
        if not (isinstance(front, Tyre) and isinstance(rear, Tyre)):
            raise TypeError("tyre must be a Tyre or a (front, rear) pair of Tyre")
        if rigid_front and compliance is not None:
            raise ValueError("rigid_front=True has no twist joint: pass compliance=None")
        if not rigid_front and compliance is None:
            compliance = Compliance.nominal()
        if compliance is not None and not isinstance(compliance, Compliance):
            raise TypeError(f"compliance must be a Compliance, got {type(compliance).__name__}")
        if isinstance(c_delta, bool) or not isinstance(c_delta, (int, float)):
            raise TypeError(f"c_delta must be a real number, got {c_delta!r}")
        self.bike = bike
        self.front_tyre = front
        self.rear_tyre = rear
        self.compliance = compliance
        self.rigid_front = bool(rigid_front)
        self.c_delta = float(c_delta)
        self.aero = aero
        self.rider_lean = rider_lean
        # Built and validated once (ValueError naming the field), before any computation.
        self._model = _core.ExtendedModel(
            bike.core_row[0],
            front.values,
            rear.values,
            None if compliance is None else compliance.values,
            self.c_delta,
            front.lag,
            rear.lag,
            None if aero is None else aero.values,
            None if rider_lean is None else rider_lean.values,
        )
        self.state_names: tuple[str, ...] = tuple(self._model.state_names)

    @property
    def n_states(self) -> int:
        """Number of states: 12, or 10 with a rigid front frame, two fewer per no-lag tyre (int)."""
        return len(self.state_names)

    @property
    def v_min(self) -> float | None:
        """Smallest speed [m/s] the model accepts: 0.1 with a no-lag tyre, else None (any speed)."""
        return self._model.v_min

    @property
    def speed_limit(self) -> float:
        """The speed [m/s] at which the aerodynamic load transfer leaves a normal load at
        zero (float; ``inf`` without :attr:`aero`)."""
        return float(self._model.speed_limit)

    def normal_loads(self, v: float) -> tuple[float, float]:
        """The steady normal loads ``(Fz_r, Fz_f)`` [N] at a speed: ``Fz0 + v^2 Fz2``.

        Parameters
        ----------
        v : float
            Forward speed [m/s].

        Returns
        -------
        (float, float)
            Rear and front normal load [N] (the static loads without :attr:`aero`).

        Raises
        ------
        ValueError
            A speed at which a normal load would be <= 0 (naming ``speed``).

        Examples
        --------
        >>> from bikestab.aero import Aero
        >>> m = Extended(Bicycle.benchmark(), aero=Aero(cd_area=0.5, x=0.5, z=-1.0))
        >>> [round(f, 3) for f in m.normal_loads(10.0)]
        [642.861, 279.279]
        """
        return self._model.normal_loads(float(v))

    def _checked(self, speeds: np.ndarray) -> np.ndarray:
        if self.aero is not None and speeds.size and not (
            np.all(speeds >= 0.0) and np.all(speeds < self.speed_limit)
        ):
            bad = speeds[(speeds < 0.0) | (speeds >= self.speed_limit)][0]
            raise ValueError(
                f"speed = {bad!r}: with aerodynamics speeds must be >= 0 (the drag is -k v |v|) and below "
                f"the speed limit {self.speed_limit:.6g} m/s where a normal load reaches zero"
            )
        return speeds

    def state_matrix(self, v: float | Any) -> np.ndarray:
        """The state matrix ``A(v) = A0 + v A1 + v^2 A2``.

        Parameters
        ----------
        v : float or array_like of float
            Forward speed(s) [m/s], scalar or 1-D, finite.

        Returns
        -------
        ndarray of float, shape (n_states, n_states) or (n_speeds, n_states, n_states)
            ``A(v)`` in the order of :attr:`state_names` [SI units]; 2-D for a scalar speed.

        Raises
        ------
        ValueError
            On bad speeds.

        Examples
        --------
        >>> model = Extended(Bicycle.benchmark())
        >>> model.state_matrix(5.0).shape, model.state_matrix([1.0, 2.0]).shape
        ((12, 12), (2, 12, 12))
        """
        a = self._model.state_matrices(self._checked(_speeds(v)))
        return a[0] if np.ndim(v) == 0 else a

    def input_matrix(self) -> np.ndarray:
        """The input matrix ``B`` for ``u = [Tphi, Tdelta]`` [N m].

        Returns
        -------
        ndarray of float, shape (n_states, 2)
            ``B`` in the order of :attr:`state_names` [state unit / (N m s)].

        Examples
        --------
        >>> Extended(Bicycle.benchmark()).input_matrix().shape
        (12, 2)
        """
        return self._model.input_matrix()

    def lateral_force_input(self, x: float, z: float) -> np.ndarray:
        """The input column of a lateral force on the rear frame, e.g. at the saddle.

        Parameters
        ----------
        x, z : float
            Point of application [m] (x forward, z down, from the rear contact point).

        Returns
        -------
        ndarray of float, shape (n_states,)
            ``b`` with ``x' = A(v) x + b F`` for a force ``F`` [N], positive to the right.

        Examples
        --------
        >>> b = Extended(Bicycle.benchmark()).lateral_force_input(0.3, -0.9)
        >>> b.shape, round(float(b[3]), 4)
        ((12,), 0.0097)
        """
        return self._model.lateral_force_input(float(x), float(z))

    def mass_matrix(self) -> np.ndarray:
        """The mechanical mass matrix on the speeds ``v_y, r, phidot, deltadot[, betadot]``.

        Returns
        -------
        ndarray of float, shape (5, 5) or (4, 4)
            Symmetric positive definite [kg, kg m, kg m^2 blocks]; (4, 4) with a rigid
            front frame.

        Examples
        --------
        >>> mm = Extended(Bicycle.benchmark()).mass_matrix()
        >>> mm.shape, round(float(mm[0, 0]), 3)
        ((5, 5), 94.0)
        """
        return self._model.mechanics()[0]

    def gravity_stiffness(self) -> np.ndarray:
        """The gravity stiffness ``g K0`` on ``phi, delta[, beta]``.

        Returns
        -------
        ndarray of float, shape (3, 3) or (2, 2)
            Symmetric [N m/rad]; (2, 2) with a rigid front frame (then ``g K0`` of the
            benchmark, Meijaard et al. 2007, doi:10.1098/rspa.2007.1857).

        Examples
        --------
        >>> k = Extended(Bicycle.benchmark(), rigid_front=True).gravity_stiffness()
        >>> (k / 9.81).round(6).tolist()
        [[-80.95, -2.599517], [-2.599517, -0.803295]]
        """
        return self._model.mechanics()[1]

    def eigenvalues(self, speeds: Any, threads: int | None = None) -> np.ndarray:
        """Eigenvalues of ``A(v) = A0 + v A1 + v^2 A2`` at many speeds.

        Parameters
        ----------
        speeds : float or array_like of float
            Forward speeds [m/s], scalar or 1-D, finite.
        threads : int or None, optional
            Worker threads (None: all cores); results do not depend on it.

        Returns
        -------
        ndarray of complex, shape (n_speeds, n_states)
            Eigenvalues [1/s], each row sorted by real part (a complex pair with ``+im``
            first). Not tracked or labelled: see :meth:`sweep` for modes.

        Raises
        ------
        ValueError
            On bad speeds.

        Examples
        --------
        >>> ev = Extended(Bicycle.benchmark()).eigenvalues([5.0, 10.0])
        >>> ev.shape, ev.real.max(axis=1).round(4).tolist()
        ((2, 12), [1.8122, -1.3443])
        """
        return self._model.eigenvalues(self._checked(_speeds(speeds)), threads_value(threads))

    def _core_state_space(self) -> Any:
        """The model as a ``bikestab._core.StateSpace`` (for sweeps, indexes, responses)."""
        return self._model.state_space()

    def simulate(self, t_end: float, dt_out: float = 0.001, **kw: Any) -> Any:
        """Time response of this model: ``simulate(self, t_end, dt_out, **kw)``.

        Parameters
        ----------
        t_end : float
            End time [s], > 0.
        dt_out : float, optional
            Output sample interval [s], > 0 (default 1 ms).
        **kw
            Keywords of :func:`bikestab.sim.simulate`: ``speed`` (required, [m/s] or a
            ``(times, speeds)`` profile), ``disturbance``, ``tyres`` (``"linear"`` or
            ``"saturating"``), ``x0``, ``saturation``, ``method``, ``rtol``, ``atol``.

        Returns
        -------
        Response
            ``frame`` indexed by ``t`` [s]: the states, tyre loads ``Fy_r, Fy_f`` [N] and
            ``Mz_r, Mz_f`` [N m], ``input`` and ``speed`` [m/s].

        Raises
        ------
        ValueError
            On a bad keyword value (see :func:`bikestab.sim.simulate`).

        Examples
        --------
        >>> r = Extended(Bicycle.benchmark()).simulate(2.0, 0.01, speed=5.0)
        >>> r.frame.shape, list(r.frame.columns[-6:])
        ((201, 18), ['Fy_r', 'Fy_f', 'Mz_r', 'Mz_f', 'input', 'speed'])
        """
        from bikestab.sim import simulate

        return simulate(self, t_end, dt_out, **kw)

    def __repr__(self) -> str:
        front = "rigid front" if self.rigid_front else f"{self.compliance}"
        aero = "" if self.aero is None else f", {self.aero}"
        lean = "" if self.rider_lean is None else f", {self.rider_lean}"
        return f"Extended({self.bike.name!r}, {front}, c_delta={self.c_delta}{aero}{lean})"
