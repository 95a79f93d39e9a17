"""The Whipple-Carvallo benchmark bicycle model.

``M q'' + v C1 q' + (g K0 + v**2 K2) q = f`` with ``q = [phi, delta]`` (roll, steer) and
``f = [Tphi, Tdelta]``; Meijaard, Papadopoulos, Ruina & Schwab (2007),
doi:10.1098/rspa.2007.1857. State ``x = [phi, delta, phidot, deltadot]``,
``x' = A(v) x + B f``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from bikestab import _core
from bikestab.arguments import speed_value, speeds_array, threads_value
from bikestab.bicycle import Bicycle, as_parameter_array
from bikestab.errors import not_a_bicycle
from bikestab.modes import ModalAnalysis


@dataclass(frozen=True)
class CanonicalMatrices:
    """The benchmark's canonical matrices and gravity.

    ``M q'' + v C1 q' + (g K0 + v**2 K2) q = f`` with ``q = [phi, delta]``
    (Meijaard et al. 2007, doi:10.1098/rspa.2007.1857, appendix A).

    Attributes
    ----------
    M : ndarray of float, shape (2, 2)
        Mass matrix [kg m^2].
    C1 : ndarray of float, shape (2, 2)
        Velocity-damping-like matrix, multiplied by ``v`` [kg m].
    K0 : ndarray of float, shape (2, 2)
        Gravity stiffness, multiplied by ``g`` [kg m].
    K2 : ndarray of float, shape (2, 2)
        Velocity stiffness, multiplied by ``v**2`` [kg].
    g : float
        Gravity [m/s^2].

    Examples
    --------
    >>> cm = Whipple(Bicycle.benchmark()).canonical_matrices()
    >>> cm.M.round(6).tolist()
    [[80.81722, 2.319413], [2.319413, 0.297842]]
    """

    M: np.ndarray
    C1: np.ndarray
    K0: np.ndarray
    K2: np.ndarray
    g: float


@dataclass(frozen=True)
class CriticalEvent:
    """A speed where a root changes stability or structure.

    Attributes
    ----------
    speed : float
        The speed [m/s], refined to machine precision.
    eigenvalue : complex
        The root there [1/s] (purely imaginary at a Hopf crossing, 0 at a real crossing,
        the double real root at a coalescence).
    crossing : str
        ``'stabilises'`` / ``'destabilises'`` (a real part changes sign as v increases) or
        ``'real_to_complex'`` / ``'complex_to_real'`` (coalescence).
    kind : str
        ``'hopf'`` (a complex pair crosses), ``'real_crossings'`` (a real root crosses
        zero, ``det K = 0``) or ``'coalescences'`` (discriminant zero).

    Examples
    --------
    >>> e = Whipple(Bicycle.benchmark()).critical_speeds().events[1]
    >>> round(e.speed, 10), round(e.eigenvalue.imag, 6), e.crossing, e.kind
    (4.2923825363, 3.435034, 'stabilises', 'hopf')
    """

    speed: float
    eigenvalue: complex
    crossing: str
    kind: str


@dataclass(frozen=True)
class CriticalSpeeds:
    """Critical speeds of a Whipple bicycle, refined to machine precision.

    Attributes
    ----------
    weave_speed : float
        First speed where a complex pair (weave) becomes stable [m/s] (4.2923825363 for
        the benchmark bicycle, Meijaard et al. 2007, doi:10.1098/rspa.2007.1857).
    capsize_speed : float
        First speed where a real root (capsize) becomes unstable [m/s] (6.0242620154 for
        the benchmark).
    coalescence_speed : float
        First speed where two real roots merge into the weave pair [m/s].
    events : tuple of CriticalEvent
        Every event in the range, by speed.

    Each speed is NaN when it does not occur in the range.

    Examples
    --------
    >>> cs = Whipple(Bicycle.benchmark()).critical_speeds()
    >>> round(cs.weave_speed, 10), round(cs.capsize_speed, 10), round(cs.coalescence_speed, 6)
    (4.2923825363, 6.0242620154, 0.684283)
    """

    weave_speed: float
    capsize_speed: float
    coalescence_speed: float
    events: tuple[CriticalEvent, ...] = field(default=())

    @property
    def self_stable_range(self) -> tuple[float, float]:
        """``(weave_speed, capsize_speed)`` [m/s]: the self-stable speed range."""
        return (self.weave_speed, self.capsize_speed)


def _speeds(speeds: Any) -> np.ndarray:
    return speeds_array(speeds)


class Whipple(ModalAnalysis):
    """The linear Whipple model of one bicycle.

    ``M q'' + v C1 q' + (g K0 + v**2 K2) q = f`` with ``q = [phi, delta]`` (roll, steer)
    and ``f = [Tphi, Tdelta]`` (Meijaard et al. 2007, doi:10.1098/rspa.2007.1857); as a
    first-order system ``x' = A(v) x + B f`` with ``x = [phi, delta, phidot, deltadot]``.

    Parameters
    ----------
    bike : Bicycle
        The benchmark parameters.

    Raises
    ------
    TypeError
        If ``bike`` is not a :class:`Bicycle`.

    Examples
    --------
    The benchmark's published eigenvalues at 5 m/s (Meijaard et al. 2007: castering
    -14.0784, weave -0.7753 +- 4.4649i, capsize -0.3229) and weave speed:

    >>> model = Whipple(Bicycle.benchmark())
    >>> ev = model.eigenvalues([5.0])[0]
    >>> [round(float(x.real), 6) for x in ev]
    [-14.07839, -0.775342, -0.775342, -0.322866]
    >>> round(model.critical_speeds().weave_speed, 9)
    4.292382536
    """

    state_names: tuple[str, ...] = ("phi", "delta", "phidot", "deltadot")
    input_names: tuple[str, ...] = ("Tphi", "Tdelta")

    def __init__(self, bike: Bicycle) -> None:
        if not isinstance(bike, Bicycle):
            raise not_a_bicycle("Whipple", bike)
        self.bike = bike
        self._params = bike.core_row

    def canonical_matrices(self) -> CanonicalMatrices:
        """The canonical matrices M, C1, K0, K2 (Meijaard et al. 2007, appendix A).

        Returns
        -------
        CanonicalMatrices
            ``M`` [kg m^2], ``C1`` [kg m], ``K0`` [kg m], ``K2`` [kg] (2 x 2 each) and ``g``
            [m/s^2] of ``M q'' + v C1 q' + (g K0 + v**2 K2) q = f``.

        Examples
        --------
        The benchmark's published values (Meijaard et al. 2007; 40-digit values in
        ``tests/reference/benchmark_matrices.toml`` of the repository):

        >>> cm = Whipple(Bicycle.benchmark()).canonical_matrices()
        >>> cm.C1.round(6).tolist()
        [[0.0, 33.866414], [-0.850356, 1.685404]]
        >>> cm.K0.round(6).tolist(), cm.K2.round(6).tolist()
        ([[-80.95, -2.599517], [-2.599517, -0.803295]], [[0.0, 76.597346], [0.0, 2.654315]])
        """
        m, c1, k0, k2 = _core.whipple_canonical(self._params)
        return CanonicalMatrices(m, c1, k0, k2, self.bike["g"])

    def state_matrix(self, v: float | Sequence[float] | np.ndarray) -> np.ndarray:
        """The state matrix ``A(v) = [[0, I], [-M^-1 (g K0 + v^2 K2), -v M^-1 C1]]``.

        Parameters
        ----------
        v : float or array_like of float
            Forward speed(s) [m/s], any finite value.

        Returns
        -------
        ndarray of float, shape (4, 4) or (n_speeds, 4, 4)
            ``A(v)`` for ``x = [phi, delta, phidot, deltadot]`` [1/s^2 and 1/s blocks];
            shape (4, 4) for a scalar speed.

        Raises
        ------
        ValueError
            If ``v`` has more than one dimension or is not finite.

        Examples
        --------
        >>> a = Whipple(Bicycle.benchmark()).state_matrix(5.0)
        >>> a[2:].round(4).tolist()
        [[9.4898, -22.8515, -0.5276, -1.6526], [11.7195, -18.3841, 18.384, -15.4243]]
        >>> Whipple(Bicycle.benchmark()).state_matrix([0.0, 5.0]).shape
        (2, 4, 4)
        """
        a = _core.whipple_state_matrices(self._params, _speeds(v))
        return a[0] if np.ndim(v) == 0 else a

    def input_matrix(self) -> np.ndarray:
        """The input matrix ``B = [[0], [M^-1]]`` for the inputs ``f = [Tphi, Tdelta]``.

        Returns
        -------
        ndarray of float, shape (4, 2)
            ``B`` [1/(kg m^2)]: ``x' = A(v) x + B f`` with ``f`` in [N m].

        Examples
        --------
        >>> Whipple(Bicycle.benchmark()).input_matrix()[2:].round(4).tolist()
        [[0.0159, -0.1241], [-0.1241, 4.3238]]
        """
        return _core.whipple_input_matrix(self._params)

    def eigenvalues(self, speeds: Any, threads: int | None = None) -> np.ndarray:
        """Eigenvalues of ``A(v)``: roots of ``det(lambda^2 M + lambda v C1 + g K0 + v^2 K2) = 0``.

        Parameters
        ----------
        speeds : float or array_like of float
            Forward speeds [m/s], scalar or 1-D, finite.
        threads : int or None, optional
            Worker threads (None: all cores); results do not depend on it.

        Returns
        -------
        ndarray of complex, shape (n_speeds, 4)
            Eigenvalues [1/s], each row sorted by real part (a complex pair with ``+im``
            first). Not tracked or labelled: see :meth:`sweep` for modes.

        Raises
        ------
        ValueError
            If ``speeds`` has more than one dimension or is not finite.

        Examples
        --------
        >>> ev = Whipple(Bicycle.benchmark()).eigenvalues([5.0])
        >>> ev.shape, complex(ev[0, 1].round(4))
        ((1, 4), (-0.7753+4.4649j))
        """
        return _core.whipple_eigenvalues(self._params, _speeds(speeds), threads_value(threads))[0]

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
            ``(times, speeds)`` profile), ``disturbance``, ``x0``, ``method``, ``rtol``,
            ``atol`` (``tyres`` must be ``"linear"``).

        Returns
        -------
        Response
            ``frame`` indexed by ``t`` [s] with ``phi, delta`` [rad], ``phidot, deltadot``
            [rad/s], ``input`` and ``speed`` [m/s].

        Raises
        ------
        ValueError
            On a bad keyword value (see :func:`bikestab.sim.simulate`).

        Examples
        --------
        >>> r = Whipple(Bicycle.benchmark()).simulate(5.0, 0.01, speed=5.0)
        >>> r.frame.shape, round(float(r.frame["phi"].iloc[-1]), 4)
        ((501, 6), -0.0388)
        """
        from bikestab.sim import simulate

        return simulate(self, t_end, dt_out, **kw)

    def critical_speeds(self, v_min: float = 0.0, v_max: float = 100.0) -> CriticalSpeeds:
        """Weave, capsize and coalescence speeds in ``[v_min, v_max]``.

        Found without a grid from the monic characteristic quartic ``p(s, v) = s^4 + a3
        s^3 + a2 s^2 + a1 s + a0`` of ``det(s^2 M + s v C1 + g K0 + v^2 K2)``: a real
        root crosses zero where ``a0 = det K(v) / det M = 0`` (capsize), a complex pair
        crosses the imaginary axis where the Hurwitz determinant ``a3 a2 a1 - a1^2 -
        a3^2 a0`` vanishes (weave), two real roots coalesce where the discriminant does;
        each root is polished by Newton's method.

        Parameters
        ----------
        v_min, v_max : float, optional
            The speed range [m/s], finite with ``v_min < v_max`` (default 0 to 100).

        Returns
        -------
        CriticalSpeeds
            The first weave, capsize and coalescence speeds [m/s] (NaN if absent) and
            every event in the range.

        Raises
        ------
        ValueError
            On a range that is not finite or has ``v_max <= v_min``.

        Examples
        --------
        The benchmark's published weave and capsize speeds (Meijaard et al. 2007,
        doi:10.1098/rspa.2007.1857):

        >>> cs = Whipple(Bicycle.benchmark()).critical_speeds()
        >>> round(cs.weave_speed, 10), round(cs.capsize_speed, 10)
        (4.2923825363, 6.0242620154)
        """
        raw = _core.whipple_critical_speeds(self._params, speed_value(v_min, "v_min"), speed_value(v_max, "v_max"))
        events = tuple(
            sorted(
                (CriticalEvent(s, complex(ev), c, kind) for kind in raw for s, ev, c in raw[kind]),
                key=lambda e: e.speed,
            )
        )

        def first(kind: str, crossing: str) -> float:
            return next((e.speed for e in events if e.kind == kind and e.crossing == crossing), float("nan"))

        return CriticalSpeeds(
            weave_speed=first("hopf", "stabilises"),
            capsize_speed=first("real_crossings", "destabilises"),
            coalescence_speed=first("coalescences", "real_to_complex"),
            events=events,
        )


def eigenvalues(bikes: Any, speeds: Any, threads: int | None = None) -> np.ndarray:
    """Whipple eigenvalues of many bicycles at many speeds in one parallel call.

    Roots of ``det(lambda^2 M + lambda v C1 + g K0 + v^2 K2) = 0`` for every bicycle and
    speed (Meijaard et al. 2007, doi:10.1098/rspa.2007.1857).

    Parameters
    ----------
    bikes : Bicycle, sequence of Bicycle, ndarray or mapping
        A :class:`Bicycle`, a list of them, a ``(n_bikes, 26)`` array in the order of
        :data:`PARAMETER_NAMES`, or a mapping of parameter names to arrays (broadcast;
        others from the benchmark).
    speeds : float or array_like of float
        Forward speeds [m/s], scalar or 1-D, finite.
    threads : int or None, optional
        Worker threads (None: all cores); results do not depend on it.

    Returns
    -------
    ndarray of complex, shape (n_bikes, n_speeds, 4)
        Eigenvalues [1/s], each row sorted by real part (a complex pair with ``+im`` first).

    Raises
    ------
    ValueError
        On an invalid parameter set (naming the bicycle and parameter) or bad speeds.

    Examples
    --------
    Trail 0.06 m and 0.08 m (the benchmark) at 0 and 5 m/s:

    >>> ev = eigenvalues({"c": [0.06, 0.08]}, [0.0, 5.0])
    >>> ev.shape
    (2, 2, 4)
    >>> complex(ev[1, 1, 1].round(4)), complex(ev[0, 1, 1].round(4))
    ((-0.7753+4.4649j), (-1.0302+4.5663j))
    """
    return _core.whipple_eigenvalues(as_parameter_array(bikes), _speeds(speeds), threads_value(threads))
