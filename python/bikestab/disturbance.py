"""Disturbances of a time response: where a torque or force enters and its signal.

:class:`Disturbance` is the input of :func:`bikestab.simulate` (and of ``model.simulate``
and :func:`bikestab.response_metrics`); the named ones (:data:`DISTURBANCE_NAMES`) are the
inputs of ``bikestab simulate --disturbance``. Re-exported by :mod:`bikestab.sim`, where it
was defined before.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

#: 100 lbf in N (the classic lateral-force disturbance amplitude).
LBF_100 = 444.822_161_526_05

DISTURBANCE_NAMES: tuple[str, ...] = ("steer-impulse", "steer-pulse", "saddle-sine", "roll-impulse", "none")
_INPUTS = ("Tphi", "Tdelta", "lateral")
_KINDS = ("none", "sine", "impulse", "pulse", "table")


@dataclass(frozen=True)
class Disturbance:
    """A disturbance: where it enters (``input``) and its signal (``kind``).

    ``input``: ``"Tphi"`` (roll torque [N m]), ``"Tdelta"`` (steer torque [N m]) or
    ``"lateral"`` (lateral force [N], positive right, on the rear frame at ``point`` =
    ``(x, z)`` [m]; None: the rear-frame mass centre ``(xB, zB)``, rider included, as the
    stand-in for the saddle). ``kind``:

    - ``"impulse"``: a Dirac impulse of ``amplitude`` [input units s] at ``start``;
    - ``"pulse"``: ``amplitude`` from ``start`` for ``duration`` [s];
    - ``"sine"``: ``amplitude sin(2 pi frequency (t - start))`` for ``cycles`` cycles;
    - ``"table"``: piecewise linear through ``table = (times, values)``, zero outside
      (a repeated time is a jump);
    - ``"none"``: free response from ``x0``.

    Parameters
    ----------
    kind : {"impulse", "pulse", "sine", "table", "none"}, optional
        The signal (default ``"impulse"``).
    input : {"Tdelta", "Tphi", "lateral"}, optional
        Where it enters (default ``"Tdelta"``).
    amplitude : float, optional
        Amplitude [N m or N; N m s or N s for an impulse] (default 0.5).
    frequency : float, optional
        Sine frequency [Hz] (default 2.0).
    start : float, optional
        Start time [s] (default 0).
    cycles : float, optional
        Number of sine cycles (default 1).
    duration : float, optional
        Pulse duration [s] (default 0.05).
    point : (float, float) or None, optional
        ``(x, z)`` of a lateral force [m]; None: ``(xB, zB)``.
    table : (sequence of float, sequence of float) or None, optional
        ``(times [s], values)`` of a ``"table"`` signal.

    Raises
    ------
    ValueError
        On an unknown kind or input, or a ``"table"`` kind without ``table``.

    Examples
    --------
    >>> d = Disturbance("sine", "Tdelta", amplitude=2.0, frequency=1.0, cycles=3)
    >>> d.end
    3.0
    """

    kind: str = "impulse"
    input: str = "Tdelta"
    amplitude: float = 0.5
    frequency: float = 2.0
    start: float = 0.0
    cycles: float = 1.0
    duration: float = 0.05
    point: tuple[float, float] | None = None
    table: tuple[Sequence[float], Sequence[float]] | None = None

    def __post_init__(self) -> None:
        if self.kind not in _KINDS:
            raise ValueError(f"disturbance kind {self.kind!r}: allowed {', '.join(_KINDS)}")
        if self.input not in _INPUTS:
            raise ValueError(f"disturbance input {self.input!r}: allowed {', '.join(_INPUTS)}")
        if self.kind == "table" and self.table is None:
            raise ValueError("a 'table' disturbance needs table=(times, values)")

    @classmethod
    def steer_impulse(cls, magnitude: float = 0.5, time: float = 0.0) -> Disturbance:
        """A steer-torque impulse ``magnitude * dirac(t - time)``.

        Parameters
        ----------
        magnitude : float, optional
            Impulse [N m s] (default 0.5).
        time : float, optional
            When [s] (default 0).

        Returns
        -------
        Disturbance
            ``kind="impulse"``, ``input="Tdelta"``.

        Examples
        --------
        >>> d = Disturbance.steer_impulse(1.0, time=0.2)
        >>> d.kind, d.input, d.amplitude, d.end
        ('impulse', 'Tdelta', 1.0, 0.2)
        """
        return cls("impulse", "Tdelta", amplitude=magnitude, start=time)

    @classmethod
    def roll_impulse(cls, magnitude: float = 5.0, time: float = 0.0) -> Disturbance:
        """A roll-torque impulse on the rear frame, ``magnitude * dirac(t - time)``.

        Parameters
        ----------
        magnitude : float, optional
            Impulse [N m s] (default 5.0).
        time : float, optional
            When [s] (default 0).

        Returns
        -------
        Disturbance
            ``kind="impulse"``, ``input="Tphi"``.

        Examples
        --------
        >>> Disturbance.roll_impulse().amplitude
        5.0
        """
        return cls("impulse", "Tphi", amplitude=magnitude, start=time)

    @classmethod
    def steer_pulse(cls, amplitude: float = 10.0, duration: float = 0.05, start: float = 0.0) -> Disturbance:
        """A rectangular steer-torque pulse.

        Parameters
        ----------
        amplitude : float, optional
            Torque [N m] (default 10).
        duration : float, optional
            Length [s] (default 0.05).
        start : float, optional
            Start time [s] (default 0).

        Returns
        -------
        Disturbance
            ``kind="pulse"``, ``input="Tdelta"``.

        Examples
        --------
        >>> Disturbance.steer_pulse(20.0, duration=0.1, start=0.5).end
        0.6
        """
        return cls("pulse", "Tdelta", amplitude=amplitude, start=start, duration=duration)

    @classmethod
    def saddle_sine(
        cls,
        amplitude: float = LBF_100,
        frequency: float = 2.0,
        point: tuple[float, float] | None = None,
        start: float = 0.0,
        cycles: float = 1.0,
    ) -> Disturbance:
        """A sine lateral force at the saddle, ``amplitude sin(2 pi frequency (t - start))``.

        Parameters
        ----------
        amplitude : float, optional
            Force [N], positive right (default 100 lbf = 444.822 N).
        frequency : float, optional
            [Hz] (default 2).
        point : (float, float) or None, optional
            ``(x, z)`` on the rear frame [m]; None: its mass centre ``(xB, zB)``.
        start : float, optional
            Start time [s] (default 0).
        cycles : float, optional
            Number of cycles (default 1).

        Returns
        -------
        Disturbance
            ``kind="sine"``, ``input="lateral"``.

        Examples
        --------
        >>> d = Disturbance.saddle_sine()
        >>> round(d.amplitude, 3), d.frequency, d.end
        (444.822, 2.0, 0.5)
        """
        return cls(
            "sine",
            "lateral",
            amplitude=amplitude,
            frequency=frequency,
            start=start,
            cycles=cycles,
            point=point,
        )

    @classmethod
    def tabulated(
        cls,
        times: Sequence[float],
        values: Sequence[float],
        input: str = "Tdelta",
        point: tuple[float, float] | None = None,
    ) -> Disturbance:
        """Any tabulated input, piecewise linear (evaluated in Rust), zero outside.

        Parameters
        ----------
        times : sequence of float
            Sample times [s], non-decreasing (a repeated time is a jump).
        values : sequence of float
            Input values at ``times`` [N m, or N for ``"lateral"``].
        input : {"Tdelta", "Tphi", "lateral"}, optional
            Where it enters (default ``"Tdelta"``).
        point : (float, float) or None, optional
            ``(x, z)`` of a lateral force [m]; None: ``(xB, zB)``.

        Returns
        -------
        Disturbance
            ``kind="table"``.

        Examples
        --------
        >>> d = Disturbance.tabulated([0.0, 0.1, 0.2], [0.0, 5.0, 0.0])
        >>> d.kind, d.end
        ('table', 0.2)
        """
        return cls("table", input, point=point, table=(list(map(float, times)), list(map(float, values))))

    @classmethod
    def named(cls, name: str) -> Disturbance:
        """A named disturbance with its defaults.

        Parameters
        ----------
        name : str
            One of :data:`DISTURBANCE_NAMES`: ``"steer-impulse"``, ``"steer-pulse"``,
            ``"saddle-sine"``, ``"roll-impulse"``, ``"none"``.

        Returns
        -------
        Disturbance
            As :meth:`steer_impulse`, :meth:`steer_pulse`, :meth:`saddle_sine`,
            :meth:`roll_impulse` or ``Disturbance("none")``.

        Raises
        ------
        ValueError
            On another name.

        Examples
        --------
        >>> Disturbance.named("steer-pulse").amplitude
        10.0
        """
        makers = {
            "steer-impulse": cls.steer_impulse,
            "steer-pulse": cls.steer_pulse,
            "saddle-sine": cls.saddle_sine,
            "roll-impulse": cls.roll_impulse,
            "none": lambda: cls("none"),
        }
        if name not in makers:
            raise ValueError(f"disturbance {name!r}: allowed {', '.join(DISTURBANCE_NAMES)}")
        return makers[name]()

    @property
    def end(self) -> float:
        """Time [s] after which the disturbance is over (the free response starts)."""
        if self.kind == "sine":
            return self.start + self.cycles / self.frequency
        if self.kind == "pulse":
            return self.start + self.duration
        if self.kind == "table":
            return float(self.table[0][-1]) if len(self.table[0]) else 0.0  # type: ignore[index]
        if self.kind == "impulse":
            return self.start
        return 0.0
