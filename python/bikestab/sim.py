"""Time-domain responses: disturbances, speed profiles, linear, saturating and cubic tyres.

The numerics are in the Rust core (``bikecore::sim``): ``x' = A(v) x + b u(t)`` is
integrated exactly by the matrix exponential of the augmented system when the speed is
constant and the tyres linear (piecewise-linear and sine inputs are exact between
samples, Van Loan 1978, doi:10.1109/TAC.1978.1101743), and by the Dormand-Prince 5(4)
pair with dense output otherwise (a speed profile ``A(v(t))`` is quasi-static: no
``dv/dt`` terms, static loads held). Saturating tyres replace the extended model's
lateral force and aligning moment by ``Fz Y(s)`` with
``Y(s) = D sin(C atan(s / (C D)))`` of the normalised linear force
``s = C_alpha a' + C_gamma g'`` (and likewise the moment ``m = -C_Malpha a' + C_Mgamma
g'``), so ``Y'(0) = 1`` and small motions equal the linear model. Defaults
(:class:`Saturation`): force ``D = 1.0``, ``C = 1.3``; moment ``D = 0.017`` m,
``C = 2.4`` (Pacejka, *Tire and Vehicle Dynamics*, 3rd ed. 2012, sec. 4.3.2, shape
factors; the moment peak chosen to fall at 0.10 rad slip on the nominal tyre). Cubic
tyres (``tyres="cubic"``, :class:`Cubic`) add the Calspan cubic cornering term
``C_alpha3 alpha^3`` to ``Fy / Fz`` (:mod:`bikestab.sim_tyres`). No-lag tyres
(``Tyre(lag="none")``) are simulated with their algebraic slip ``alpha = -s / v``.

:func:`simulate` (also ``model.simulate``) returns a :class:`Response`: ``.frame`` is a
pandas DataFrame indexed by time ``t`` [s] with one column per state, the tyre loads
``Fy_r, Fy_f, Mz_r, Mz_f`` (extended model), the disturbance ``input`` and the
``speed``; ``.metrics()`` gives the roll envelope metrics (``T_1/2``, ``T_2``, exponent,
frequency, damping ratio), ``.plot()`` the time histories and ``.spectrogram()`` the
frequency content over time (scipy, imported lazily: only that method needs it).

>>> from bikestab import Bicycle, Extended
>>> model = Extended(Bicycle.named("pista_rider"), rigid_front=True)
>>> r = model.simulate(10.0, 0.001, speed=13.0, disturbance="steer-impulse")
>>> m = r.metrics()
>>> round(m.frequency, 3), round(m.exponent, 3), round(m.t_half, 3)
(0.948, -2.182, 0.318)
>>> ev = model.eigenvalues([13.0])[0]
>>> complex(ev[-2].round(3))
(-2.182+5.955j)
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np
import pandas as pd

from bikestab import _core, _html
from bikestab.arguments import threads_value
from bikestab.disturbance import DISTURBANCE_NAMES, Disturbance
from bikestab.disturbance import LBF_100 as LBF_100
from bikestab.errors import invalid
from bikestab.loading import is_real
from bikestab.loading import real_number as _real
from bikestab.sim_tyres import Cubic as Cubic
from bikestab.sim_tyres import Saturation as Saturation
from bikestab.sim_tyres import cubic_values

TYRE_MODES: tuple[str, ...] = ("linear", "saturating", "cubic")
METRIC_NAMES: tuple[str, ...] = tuple(_core.sim_metric_names())
TYRE_LOAD_NAMES: tuple[str, ...] = ("Fy_r", "Fy_f", "Mz_r", "Mz_f")


@dataclass(frozen=True)
class Metrics:
    """Envelope metrics of one state's free response (DESIGN.md "Time domain").

    The peaks after the disturbance are fitted by ``A exp(exponent t)``, so
    ``t_half = ln 2 / -exponent`` and the damping ratio is ``-exponent / sqrt(exponent^2
    + (2 pi frequency)^2)``.

    Attributes
    ----------
    t_half, t_double : float
        Time for the peak envelope to halve / double [s] (NaN unless the response
        oscillates and decays / grows).
    exponent : float
        Fitted envelope exponent [1/s] (of ``|y|`` when it does not oscillate).
    frequency : float
        Oscillation frequency [Hz] (NaN if it does not oscillate).
    damping_ratio : float
        [-], NaN if it does not oscillate.
    initial_amplitude, initial_time : float
        The first peak of the fit [state unit], [s] (the peak of the second cycle after
        the disturbance ends).
    peaks : int
        Number of peaks fitted.
    mode : str
        The mode measured (``""``: the raw signal, see :meth:`Response.metrics`).
    eigenvalue : complex
        The mode's eigenvalue fitted from the response [1/s] (NaN for the raw signal).

    Examples
    --------
    >>> from bikestab import Bicycle, Extended
    >>> model = Extended(Bicycle.named("pista_rider"), rigid_front=True)
    >>> m = model.simulate(10.0, 0.001, speed=13.0).metrics()
    >>> m.mode, round(m.t_half, 3), round(m.damping_ratio, 3), m.peaks
    ('weave', 0.318, 0.344, 18)
    """

    t_half: float
    t_double: float
    exponent: float
    frequency: float
    damping_ratio: float
    initial_amplitude: float
    initial_time: float
    peaks: int
    #: The mode measured: its name in the model's sweep (``"weave"``, ``"wobble"``, ...),
    #: ``""`` when the raw signal was measured (a speed profile, or no model known).
    mode: str = ""
    #: The fitted eigenvalue of that mode [1/s] (NaN when the raw signal was measured).
    eigenvalue: complex = complex("nan")

    @classmethod
    def _from_row(cls, row: Sequence[float]) -> Metrics:
        d = dict(zip(METRIC_NAMES, map(float, row), strict=True))
        d["peaks"] = int(d["peaks"])
        return cls(**d)

    def to_dict(self) -> dict[str, float]:
        """The metrics as a plain dictionary.

        Returns
        -------
        dict[str, float]
            :data:`METRIC_NAMES` to values (units as the attributes).

        Examples
        --------
        >>> Metrics(0.3, float("nan"), -2.0, 1.0, 0.3, 0.01, 1.4, 12, "weave").to_dict()["peaks"]
        12
        """
        return asdict(self)


@dataclass(frozen=True)
class Spectrogram:
    """Power spectral density of one state over time.

    Attributes
    ----------
    frequencies : ndarray of float, shape (n_freqs,)
        [Hz].
    times : ndarray of float, shape (n_windows,)
        Window centres [s].
    power : ndarray of float, shape (n_freqs, n_windows)
        PSD at ``frequencies[i]`` and ``times[j]`` [state unit^2 / Hz].
    state : str
        The state's name.

    Examples
    --------
    >>> import numpy as np
    >>> s = Spectrogram(np.array([0.0, 1.0, 2.0]), np.array([0.5]), np.array([[9.0], [1.0], [4.0]]), "delta")
    >>> s.dominant_frequency().tolist()
    [2.0]
    """

    frequencies: np.ndarray
    times: np.ndarray
    power: np.ndarray
    state: str

    def dominant_frequency(self) -> np.ndarray:
        """The frequency of largest power in each window (the DC bin excluded).

        Returns
        -------
        ndarray of float, shape (n_windows,)
            [Hz].

        Examples
        --------
        >>> import numpy as np
        >>> s = Spectrogram(np.array([0.0, 1.0]), np.array([0.5, 1.5]), np.array([[9.0, 9.0], [1.0, 2.0]]), "phi")
        >>> s.dominant_frequency().tolist()
        [1.0, 1.0]
        """
        return self.frequencies[1:][np.argmax(self.power[1:], axis=0)]


class Response:
    """A simulated response and its setup (returned by :func:`simulate`).

    Parameters
    ----------
    frame : pandas.DataFrame
        Indexed by time ``t`` [s]: states [rad, m/s, rad/s], tyre loads ``Fy_r, Fy_f`` [N]
        and ``Mz_r, Mz_f`` [N m] (extended model), ``input`` [N m or N], ``speed`` [m/s].
    state_names : tuple of str
        The model's states, in column order.
    disturbance : Disturbance
        The disturbance applied.
    tyres : str
        ``"linear"`` or ``"saturating"``.
    info : Mapping[str, Any]
        Integrator statistics: ``steps``, ``rejected``, ``exact`` (matrix exponential used).
    title : str, optional
        Title of the figures.
    model : Whipple or Extended or None, optional
        The model simulated: it names the modes of :meth:`metrics` (None: the raw
        signal is measured).

    Examples
    --------
    >>> from bikestab import Bicycle, Whipple
    >>> r = Whipple(Bicycle.benchmark()).simulate(5.0, 0.01, speed=5.0)
    >>> r
    Response(501 samples, t_end=5 s, impulse Tdelta, tyres=linear)
    >>> r.info["exact"], r.frame.index.name
    (True, 't')
    """

    def __init__(
        self,
        frame: pd.DataFrame,
        state_names: tuple[str, ...],
        disturbance: Disturbance,
        tyres: str,
        info: Mapping[str, Any],
        title: str = "",
        model: Any = None,
    ) -> None:
        self.frame = frame
        self._model = model
        self._modes: list[tuple[str, complex]] | None = None
        self.state_names = state_names
        self.disturbance = disturbance
        self.tyres = tyres
        self.info = dict(info)
        self.title = title

    def __repr__(self) -> str:
        return (
            f"Response({len(self.frame)} samples, t_end={self.frame.index[-1]:g} s, "
            f"{self.disturbance.kind} {self.disturbance.input}, tyres={self.tyres})"
        )

    def _repr_html_(self) -> str:
        return _html.response(self)

    def metrics(
        self, state: str = "phi", mode: str | None = None, band: tuple[float, float] | None = None, raw: bool = False
    ) -> Metrics:
        """Envelope metrics of one mode in one state after the disturbance ends.

        At a constant speed the free response is split into its modes, fitted from the
        samples (:mod:`bikestab.free_modes`: the poles equal the model's eigenvalues to
        about 1e-10 for linear tyres); the mode asked for, or the dominant one, is taken
        out of the signal (every other mode removed) and its half-cycle peaks give
        ``T_1/2`` or ``T_2``, the exponent and the frequency (DESIGN.md "Time domain"), so
        a roll that swings about a slowly decaying offset is measured too. The dominant
        mode is the oscillatory one of largest RMS in ``state`` unless it carries less
        than :data:`bikestab.free_modes.OSCILLATION_SHARE` of the largest mode's RMS
        (then that mode: a real one gives NaN times and frequency and its exponent).
        A record too short for three peaks of an oscillatory mode gives the fitted
        eigenvalue's figures with ``peaks`` 0. A speed profile or saturating tyres make
        the response nonlinear or time-varying, without modes of its own: then the raw
        signal is measured (``mode`` ``""``).

        Parameters
        ----------
        state : str, optional
            A column of :attr:`frame` (default ``"phi"``, the roll angle).
        mode : str or None, optional
            A mode name of the model's sweep at this speed (``"weave"``, ``"wobble"``,
            ``"capsize"``, ``"castering"``, ``"tyre_2"``, ...); None: the dominant one.
        band : (float, float) or None, optional
            Only modes oscillating in this band [Hz] (ends included); the largest of them.
        raw : bool, optional
            Measure the raw signal, all modes together (what :func:`response_metrics`
            computes in the core); default False.

        Returns
        -------
        Metrics
            ``t_half`` [s], ``exponent`` [1/s], ``frequency`` [Hz], damping ratio, ...,
            the ``mode`` measured and its fitted ``eigenvalue`` [1/s].

        Raises
        ------
        ValueError
            On an unknown column, a mode not in the response, an empty band, or ``mode``
            or ``band`` with a speed profile or saturating tyres.

        Examples
        --------
        The fitted envelope matches the weave eigenvalue ``-2.182 +- 5.955i`` 1/s
        (``5.955 / 2 pi = 0.948`` Hz):

        >>> from bikestab import Bicycle, Extended
        >>> model = Extended(Bicycle.named("pista_rider"), rigid_front=True)
        >>> m = model.simulate(10.0, 0.001, speed=13.0).metrics("phi")
        >>> m.mode, round(m.exponent, 3), round(m.frequency, 3)
        ('weave', -2.182, 0.948)
        >>> m = model.simulate(10.0, 0.001, speed=13.0).metrics("delta", band=(5.0, 12.0))
        >>> m.mode, round(m.frequency, 3), round(m.eigenvalue.real, 3), round(m.eigenvalue.imag, 3)
        ('wobble', 9.739, -24.896, 61.197)
        """
        from bikestab.free_modes import fit_modes, mode_signal, name_poles, select_pole

        if state not in self.frame.columns:
            raise ValueError(f"state {state!r}: allowed {', '.join(self.frame.columns)}")
        t = np.ascontiguousarray(self.frame.index.to_numpy(dtype=float))
        t_free = float(self.disturbance.end)
        speed = self.frame["speed"].to_numpy(dtype=float)
        linear = float(np.ptp(speed)) == 0.0 and state in self.state_names and self.tyres == "linear"
        if raw or not linear or self._model is None:
            if mode is not None or band is not None:
                raise ValueError("mode and band need a linear-tyre, constant-speed response of a model's state")
            y = np.ascontiguousarray(self.frame[state].to_numpy(dtype=float))
            return Metrics._from_row(_core.sim_envelope_metrics(t, y, t_free))
        fit = fit_modes(t, self.frame[list(self.state_names)].to_numpy(dtype=float), t_free)
        if fit.poles.size == 0:  # the response stays zero
            y = np.ascontiguousarray(self.frame[state].to_numpy(dtype=float))
            return Metrics._from_row(_core.sim_envelope_metrics(t, y, t_free))
        names = name_poles(fit, self._labelled(float(speed[0])))
        if mode is not None and mode not in {n for n, _ in self._labelled(float(speed[0]))}:
            known = sorted({n for n, _ in self._labelled(float(speed[0]))})
            raise invalid("mode", mode, tuple(known), f"mode = {mode!r}: the model's modes are {', '.join(known)}")
        j = select_pole(fit, self.state_names.index(state), names, mode, band)
        tm, y = mode_signal(fit, j, self.state_names.index(state))
        if len(y) >= 3:
            row = _core.sim_envelope_metrics(np.ascontiguousarray(tm), np.ascontiguousarray(y), float(tm[0]))
            m = Metrics._from_row(row).to_dict()
        else:  # the mode never stands out of the rounding of the others: the fitted pole alone
            nan = float("nan")
            m = {"t_half": nan, "t_double": nan, "exponent": nan, "frequency": nan, "damping_ratio": nan,
                 "initial_amplitude": nan, "initial_time": nan, "peaks": 0}  # fmt: skip
        pole = complex(fit.poles[j])
        if m["peaks"] == 0 and (pole.imag > 0 or len(y) < 3):  # fewer than three peaks: the fitted pole
            ln2, w = np.log(2.0), abs(pole)
            m |= {"exponent": pole.real, "frequency": pole.imag / (2 * np.pi) if pole.imag > 0 else np.nan,
                  "damping_ratio": -pole.real / w if pole.imag > 0 else np.nan,
                  "t_half": ln2 / -pole.real if pole.real < 0 and pole.imag > 0 else np.nan,
                  "t_double": ln2 / pole.real if pole.real > 0 and pole.imag > 0 else np.nan}  # fmt: skip
        return Metrics(**{**m, "mode": names[j], "eigenvalue": pole})

    def _labelled(self, speed: float) -> list[tuple[str, complex]]:
        """The model's named eigenvalues at ``speed`` (computed once)."""
        if self._modes is None:
            from bikestab.free_modes import labelled_eigenvalues

            self._modes = labelled_eigenvalues(self._model, speed)
        return self._modes

    def spectrogram(self, state: str = "delta", window_s: float = 2.0, overlap: float = 0.9) -> Spectrogram:
        """Spectrogram of one state with ``scipy.signal.spectrogram``.

        Hann windows of ``window_s`` seconds, overlapping by the fraction ``overlap``,
        linear detrend, PSD scaling. Needs scipy (imported here only).

        Parameters
        ----------
        state : str, optional
            A column of :attr:`frame` (default ``"delta"``).
        window_s : float, optional
            Window length [s] (default 2; at least 8 samples, at most the record).
        overlap : float, optional
            Overlap fraction, in [0, 1) (default 0.9).

        Returns
        -------
        Spectrogram
            ``power`` of shape (n_freqs, n_windows) [state unit^2 / Hz].

        Raises
        ------
        ValueError
            On an unknown column or ``overlap`` outside [0, 1).

        Examples
        --------
        >>> from bikestab import Bicycle, Extended
        >>> model = Extended(Bicycle.named("pista_rider"), rigid_front=True)
        >>> sp = model.simulate(10.0, 0.01, speed=13.0).spectrogram("delta", window_s=2.0)
        >>> sp.power.shape, float(sp.frequencies[1])
        ((101, 41), 0.5)
        """
        from scipy import signal

        if state not in self.frame.columns:
            raise ValueError(f"state {state!r}: allowed {', '.join(self.frame.columns)}")
        t = self.frame.index.to_numpy(dtype=float)
        fs = 1.0 / (t[1] - t[0])
        nper = max(8, min(len(t), int(round(window_s * fs))))
        if not 0.0 <= overlap < 1.0:
            raise ValueError(f"overlap = {overlap}: must be in [0, 1)")
        f, tt, p = signal.spectrogram(
            self.frame[state].to_numpy(dtype=float),
            fs=fs,
            window="hann",
            nperseg=nper,
            noverlap=int(overlap * nper),
            detrend="linear",
            scaling="density",
            mode="psd",
        )
        return Spectrogram(f, tt + t[0], p, state)

    def plot(self, states: Sequence[str] | None = None) -> Any:
        """Time histories, one panel per state (angles in degrees).

        Parameters
        ----------
        states : sequence of str or None, optional
            Columns of :attr:`frame`; None: the first four of roll, steer, twist (if
            present), yaw rate and roll rate.

        Returns
        -------
        matplotlib.figure.Figure
            One panel per state against time [s].

        Examples
        --------
        >>> from bikestab import Bicycle, Whipple
        >>> fig = Whipple(Bicycle.benchmark()).simulate(2.0, 0.01, speed=5.0).plot(["phi", "delta"])
        >>> [ax.get_ylabel() for ax in fig.axes]
        ['roll phi [deg]', 'steer delta [deg]']
        >>> import matplotlib.pyplot as plt
        >>> plt.close(fig)
        """
        from bikestab.plots import plot_response

        if states is None:
            states = [s for s in ("phi", "delta", "beta", "r", "phidot") if s in self.frame.columns][:4]
        return plot_response(self.frame, list(states), title=self.title)

    def plot_spectrogram(self, state: str = "delta", **kw: Any) -> Any:
        """The spectrogram of one state as a figure (speed overlaid when it varies).

        Parameters
        ----------
        state : str, optional
            A column of :attr:`frame` (default ``"delta"``).
        **kw
            ``window_s`` and ``overlap`` of :meth:`spectrogram`.

        Returns
        -------
        matplotlib.figure.Figure
            Log10 PSD over time [s] and frequency [Hz].

        Examples
        --------
        >>> from bikestab import Bicycle, Whipple
        >>> r = Whipple(Bicycle.benchmark()).simulate(6.0, 0.01, speed=5.0)
        >>> fig = r.plot_spectrogram("delta", window_s=1.0)
        >>> fig.axes[0].get_ylabel()
        'frequency [Hz]'
        >>> import matplotlib.pyplot as plt
        >>> plt.close(fig)
        """
        from bikestab.plots import plot_spectrogram

        return plot_spectrogram(self.spectrogram(state, **kw), self.frame["speed"], title=self.title)


def _speed_arrays(speed: Any) -> tuple[list[float], list[float]]:
    if speed is None:
        raise ValueError("speed is required: a number [m/s] or a (times, speeds) profile")
    if is_real(speed):
        return [0.0], [_real("speed", speed)]
    try:
        t, v = speed
        t, v = np.asarray(t, dtype=float).ravel(), np.asarray(v, dtype=float).ravel()
    except (TypeError, ValueError):
        raise TypeError("speed must be a number or a (times, speeds) pair of sequences") from None
    return t.tolist(), v.tolist()


def _spec(
    model: Any,
    t_end: float,
    dt_out: float,
    disturbance: Disturbance,
    speed: Any,
    tyres: str,
    x0: Any,
    saturation: Saturation | None,
    method: str,
    rtol: float,
    atol: float,
    cubic: Cubic | None = None,
) -> dict[str, Any]:
    if tyres not in TYRE_MODES:
        raise ValueError(f"tyres = {tyres!r}: allowed {', '.join(repr(m) for m in TYRE_MODES)}")
    if tyres != "linear" and not hasattr(model, "front_tyre"):
        raise ValueError(f"tyres = {tyres!r} needs the Extended model (the Whipple model has no tyres)")
    point = disturbance.point
    if point is None:
        point = (model.bike["xB"], model.bike["zB"])
    t_tab, u_tab = disturbance.table if disturbance.table is not None else ([], [])
    st, sv = _speed_arrays(speed)
    if x0 is not None:
        if isinstance(x0, Mapping):
            unknown = [k for k in x0 if k not in model.state_names]
            if unknown:
                raise ValueError(f"x0: unknown state(s) {unknown}; allowed {', '.join(model.state_names)}")
            x0 = [float(x0.get(s, 0.0)) for s in model.state_names]
        else:
            x0 = np.asarray(x0, dtype=float).ravel().tolist()
    return {
        "t_end": _real("t_end", t_end),
        "dt_out": _real("dt_out", dt_out),
        "input": disturbance.input,
        "x": float(point[0]),
        "z": float(point[1]),
        "signal": disturbance.kind,
        "amplitude": _real("amplitude", disturbance.amplitude),
        "frequency": _real("frequency", disturbance.frequency),
        "start": _real("start", disturbance.start),
        "cycles": _real("cycles", disturbance.cycles),
        "duration": _real("duration", disturbance.duration),
        "table_t": [float(x) for x in t_tab],
        "table_u": [float(x) for x in u_tab],
        "speed_t": st,
        "speed_v": sv,
        "tyres": tyres,
        "saturation": (saturation or Saturation()).values(),
        "cubic": cubic_values(model, cubic) if tyres == "cubic" else [0.0, 0.0],
        "x0": x0,
        "method": method,
        "rtol": _real("rtol", rtol),
        "atol": _real("atol", atol),
    }


def _disturbance(d: Disturbance | str | None) -> Disturbance:
    if d is None:
        return Disturbance("none")
    if isinstance(d, str):
        return Disturbance.named(d)
    if not isinstance(d, Disturbance):
        raise TypeError(f"disturbance must be a Disturbance or one of {DISTURBANCE_NAMES}, got {d!r}")
    return d


def simulate(
    model: Any,
    t_end: float,
    dt_out: float = 0.001,
    *,
    speed: Any,
    disturbance: Disturbance | str | None = "steer-impulse",
    tyres: str = "linear",
    x0: Any = None,
    saturation: Saturation | None = None,
    method: str = "auto",
    rtol: float = 1e-8,
    atol: float = 1e-10,
    cubic: Cubic | None = None,
) -> Response:
    """Time response of a model over ``[0, t_end]`` sampled every ``dt_out``.

    Integrates ``x' = A(v) x + b u(t)`` exactly by the matrix exponential of the augmented
    system when the speed is constant and the tyres linear (Van Loan 1978,
    doi:10.1109/TAC.1978.1101743), else by the Dormand-Prince 5(4) pair with dense output
    (a speed profile is quasi-static: ``A(v(t))``, no ``dv/dt`` terms).

    Parameters
    ----------
    model : Whipple or Extended
        The model.
    t_end : float
        End time [s], > 0.
    dt_out : float, optional
        Output sample interval [s], > 0 (default 1 ms).
    speed : float or (array_like, array_like)
        A constant speed [m/s] or a profile ``(times [s], speeds [m/s])``, piecewise
        linear, held at the ends. Keyword only, required.
    disturbance : Disturbance, str or None, optional
        A :class:`Disturbance`, a name in :data:`DISTURBANCE_NAMES` (default
        ``"steer-impulse"``), or None for a free response from ``x0``.
    tyres : {"linear", "saturating", "cubic"}, optional
        Tyre model; ``"saturating"`` and ``"cubic"`` (the Calspan cubic cornering term,
        :class:`Cubic`) need the Extended model.
    x0 : array_like or Mapping[str, float] or None, optional
        Initial state, shape (n_states,) or ``{state name: value}`` (others 0) [rad, m/s,
        rad/s]; None: at rest.
    saturation : Saturation or None, optional
        Magic-Formula factors of ``"saturating"`` tyres (None: :class:`Saturation` ()).
    method : {"auto", "exact", "adaptive"}, optional
        ``"auto"``: exact when possible.
    rtol, atol : float, optional
        Relative and absolute tolerances of the adaptive path (default 1e-8, 1e-10).
    cubic : Cubic or None, optional
        ``C_alpha3`` of ``"cubic"`` tyres (None: each tyre's own :attr:`Tyre.C_alpha3`).

    Returns
    -------
    Response
        ``frame`` with ``round(t_end / dt_out) + 1`` rows indexed by ``t`` [s]: one column
        per state, tyre loads ``Fy_r, Fy_f`` [N], ``Mz_r, Mz_f`` [N m] (Extended), ``input``
        and ``speed`` [m/s].

    Raises
    ------
    ValueError
        On an unknown disturbance, tyre model, method or state name, a missing speed, or
        a bad time, tolerance or speed profile.
    TypeError
        On arguments of the wrong type.

    Examples
    --------
    >>> from bikestab import Bicycle, Extended
    >>> model = Extended(Bicycle.named("pista_rider"), rigid_front=True)
    >>> r = simulate(model, 10.0, 0.001, speed=13.0, disturbance="saddle-sine", tyres="saturating")
    >>> r.frame.shape, r.info["exact"], round(r.metrics().frequency, 3)
    ((10001, 16), False, 0.948)
    """
    d = _disturbance(disturbance)
    spec = _spec(model, t_end, dt_out, d, speed, tyres, x0, saturation, method, rtol, atol, cubic)
    if hasattr(model, "front_tyre"):
        out = model._model.simulate(spec)
    else:
        out = _core.whipple_simulate(model._params, spec)
    t = pd.Index(out["t"], name="t")
    frame = pd.DataFrame(out["x"], index=t, columns=list(model.state_names))
    if out["tyre_loads"] is not None:
        for k, name in enumerate(TYRE_LOAD_NAMES):
            frame[name] = out["tyre_loads"][:, k]
    frame["input"] = out["input"]
    frame["speed"] = out["speed"]
    info = {k: out[k] for k in ("steps", "rejected", "exact")}
    return Response(frame, tuple(model.state_names), d, tyres, info, describe_model(model, tyres, d), model)


def describe_model(model: Any, tyres: str, disturbance: Disturbance) -> str:
    """The title of a response: bicycle, model kind (the names of :mod:`bikestab.kinds`),
    tyres and disturbance.

    Parameters
    ----------
    model : Whipple or Extended
        The model.
    tyres : {"linear", "saturating"}
        The tyre law (the Whipple model has none: its wheels roll without slip).
    disturbance : Disturbance
        What disturbed it.

    Returns
    -------
    str
        E.g. ``"benchmark: extended model (twist-compliant front), linear tyres, impulse Tdelta"``.

    Examples
    --------
    >>> from bikestab import Bicycle, Whipple
    >>> describe_model(Whipple(Bicycle.benchmark()), "linear", Disturbance.named("steer-impulse"))
    'benchmark: whipple model (no tyres: the wheels roll without slip), impulse Tdelta'
    """
    if not hasattr(model, "front_tyre"):
        kind = "whipple model (no tyres: the wheels roll without slip)"
    elif model.rigid_front:
        kind = f"rigid model (extended, rigid front), {tyres} tyres"
    else:
        kind = f"extended model (twist-compliant front), {tyres} tyres"
    return f"{model.bike.name}: {kind}, {disturbance.kind} {disturbance.input}"


def response_metrics(
    models: Sequence[Any],
    t_end: float,
    dt_out: float = 0.001,
    *,
    speed: Any,
    disturbance: Disturbance | str | None = "steer-impulse",
    tyres: str = "linear",
    state: str = "phi",
    saturation: Saturation | None = None,
    rtol: float = 1e-8,
    atol: float = 1e-10,
    threads: int | None = None,
    cubic: Cubic | None = None,
) -> pd.DataFrame:
    """Envelope metrics of one state for many Extended models, computed in parallel in Rust.

    Each model is simulated as :func:`simulate` does and its raw signal reduced to
    :class:`Metrics` (all modes together: ``Response.metrics(state, raw=True)``); the
    results are identical for any ``threads``.

    Parameters
    ----------
    models : sequence of Extended
        Non-empty; all rigid or all compliant front.
    t_end : float
        End time [s], > 0.
    dt_out : float, optional
        Output sample interval [s], > 0 (default 1 ms).
    speed : float or (array_like, array_like)
        Constant speed [m/s] or ``(times, speeds)`` profile. Keyword only, required.
    disturbance : Disturbance, str or None, optional
        As in :func:`simulate` (default ``"steer-impulse"``).
    tyres : {"linear", "saturating", "cubic"}, optional
        Tyre model.
    state : str, optional
        The state whose envelope is measured (default ``"phi"``).
    saturation : Saturation or None, optional
        Factors of ``"saturating"`` tyres.
    rtol, atol : float, optional
        Tolerances of the adaptive path.
    threads : int or None, optional
        Worker threads (None: all cores).
    cubic : Cubic or None, optional
        ``C_alpha3`` of ``"cubic"`` tyres (None: the first model's tyres').

    Returns
    -------
    pandas.DataFrame
        One row per model, columns :data:`METRIC_NAMES` (``t_half`` [s], ``t_double`` [s],
        ``exponent`` [1/s], ``frequency`` [Hz], ``damping_ratio``, ``initial_amplitude``,
        ``initial_time`` [s], ``peaks``).

    Raises
    ------
    ValueError
        On an empty list, mixed or non-Extended models, an unknown state or bad settings.

    Examples
    --------
    A steering damper of 2 N m s/rad slows the weave's decay at 13 m/s:

    >>> from bikestab import Bicycle, Extended
    >>> bike = Bicycle.named("pista_rider")
    >>> models = [Extended(bike, rigid_front=True, c_delta=c) for c in (0.0, 2.0)]
    >>> df = response_metrics(models, 10.0, speed=13.0)
    >>> df["t_half"].round(3).tolist(), df["peaks"].tolist()
    ([0.318, 0.479], [17, 17])
    """
    models = list(models)
    if not models:
        raise ValueError("models must not be empty")
    rigid = {m.rigid_front for m in models}
    if len(rigid) != 1 or not all(hasattr(m, "front_tyre") for m in models):
        raise ValueError("response_metrics needs Extended models that all have the same front (rigid or not)")
    m0 = models[0]
    if state not in m0.state_names:
        raise ValueError(f"state {state!r}: allowed {', '.join(m0.state_names)}")
    d = _disturbance(disturbance)
    spec = _spec(m0, t_end, dt_out, d, speed, tyres, None, saturation, "auto", rtol, atol, cubic)
    out = _core.extended_simulate_metrics(
        [m._model for m in models], spec, m0.state_names.index(state), threads_value(threads)
    )
    frame = pd.DataFrame(out, columns=list(METRIC_NAMES))
    frame["peaks"] = frame["peaks"].astype(int)
    return frame
