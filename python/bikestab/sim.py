"""Time-domain responses: disturbances, speed profiles, linear and saturating tyres.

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
factors; the moment peak chosen to fall at 0.10 rad slip on the nominal tyre).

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
from dataclasses import asdict, dataclass, field
from typing import Any

import numpy as np
import pandas as pd

from bikestab import _core

#: 100 lbf in N (the classic lateral-force disturbance amplitude).
LBF_100 = 444.822_161_526_05

DISTURBANCE_NAMES: tuple[str, ...] = ("steer-impulse", "steer-pulse", "saddle-sine", "roll-impulse", "none")
TYRE_MODES: tuple[str, ...] = ("linear", "saturating")
METRIC_NAMES: tuple[str, ...] = tuple(_core.sim_metric_names())
TYRE_LOAD_NAMES: tuple[str, ...] = ("Fy_r", "Fy_f", "Mz_r", "Mz_f")
_INPUTS = ("Tphi", "Tdelta", "lateral")
_KINDS = ("none", "sine", "impulse", "pulse", "table")


def _real(name: str, value: Any) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.floating, np.integer)):
        raise TypeError(f"{name} must be a real number, got {value!r}")
    return float(value)


@dataclass(frozen=True)
class Saturation:
    """Magic-Formula saturation ``Y(s) = D sin(C atan(s / (C D)))`` of both tyres.

    ``force_D`` is a friction coefficient, ``moment_D`` a length [m]; ``*_C`` are the
    shape factors. Defaults come from the Rust core (see the module docstring).

    >>> Saturation()
    Saturation(force_D=1.0, force_C=1.3, moment_D=0.017, moment_C=2.4)
    """

    force_D: float = field(default_factory=lambda: _core.sim_saturation_defaults()[0])
    force_C: float = field(default_factory=lambda: _core.sim_saturation_defaults()[1])
    moment_D: float = field(default_factory=lambda: _core.sim_saturation_defaults()[2])
    moment_C: float = field(default_factory=lambda: _core.sim_saturation_defaults()[3])

    def values(self) -> list[float]:
        return [_real(k, v) for k, v in asdict(self).items()]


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
        """A steer-torque impulse [N m s] (default 0.5 N m s at t = 0)."""
        return cls("impulse", "Tdelta", amplitude=magnitude, start=time)

    @classmethod
    def roll_impulse(cls, magnitude: float = 5.0, time: float = 0.0) -> Disturbance:
        """A roll-torque impulse [N m s] on the rear frame."""
        return cls("impulse", "Tphi", amplitude=magnitude, start=time)

    @classmethod
    def steer_pulse(cls, amplitude: float = 10.0, duration: float = 0.05, start: float = 0.0) -> Disturbance:
        """A rectangular steer-torque pulse [N m] of ``duration`` [s]."""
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
        """One cycle of a sine lateral force at the saddle (default 100 lbf, 2 Hz)."""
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
        """Any tabulated input, piecewise linear (evaluated in Rust)."""
        return cls("table", input, point=point, table=(list(map(float, times)), list(map(float, values))))

    @classmethod
    def named(cls, name: str) -> Disturbance:
        """One of :data:`DISTURBANCE_NAMES` with its defaults."""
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


@dataclass(frozen=True)
class Metrics:
    """Envelope metrics of one state's free response (DESIGN.md "Time domain").

    ``t_half`` / ``t_double``: time for the peak envelope to halve / double [s] (NaN
    unless the response oscillates and decays / grows); ``exponent``: fitted envelope
    exponent [1/s] (of ``|y|`` when it does not oscillate); ``frequency`` [Hz];
    ``damping_ratio``; ``initial_amplitude`` and ``initial_time``: the first peak of the
    fit (the peak of the second cycle after the disturbance ends); ``peaks``: number of
    peaks fitted.
    """

    t_half: float
    t_double: float
    exponent: float
    frequency: float
    damping_ratio: float
    initial_amplitude: float
    initial_time: float
    peaks: int

    @classmethod
    def _from_row(cls, row: Sequence[float]) -> Metrics:
        d = dict(zip(METRIC_NAMES, map(float, row), strict=True))
        d["peaks"] = int(d["peaks"])
        return cls(**d)

    def to_dict(self) -> dict[str, float]:
        return asdict(self)


@dataclass(frozen=True)
class Spectrogram:
    """Power spectral density of one state over time: ``power[i, j]`` at
    ``frequencies[i]`` [Hz] and window centre ``times[j]`` [s]."""

    frequencies: np.ndarray
    times: np.ndarray
    power: np.ndarray
    state: str

    def dominant_frequency(self) -> np.ndarray:
        """The frequency of largest power in each window [Hz] (the DC bin excluded)."""
        return self.frequencies[1:][np.argmax(self.power[1:], axis=0)]


class Response:
    """A simulated response: ``frame`` (DataFrame indexed by time ``t`` [s]: states
    [rad, m/s, rad/s], tyre loads [N, N m], ``input``, ``speed`` [m/s]) plus the setup."""

    def __init__(
        self,
        frame: pd.DataFrame,
        state_names: tuple[str, ...],
        disturbance: Disturbance,
        tyres: str,
        info: Mapping[str, Any],
        title: str = "",
    ) -> None:
        self.frame = frame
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

    def metrics(self, state: str = "phi") -> Metrics:
        """Envelope metrics of ``state`` (default the roll angle) after the disturbance."""
        if state not in self.frame.columns:
            raise ValueError(f"state {state!r}: allowed {', '.join(self.frame.columns)}")
        t = np.ascontiguousarray(self.frame.index.to_numpy(dtype=float))
        y = np.ascontiguousarray(self.frame[state].to_numpy(dtype=float))
        return Metrics._from_row(_core.sim_envelope_metrics(t, y, float(self.disturbance.end)))

    def spectrogram(self, state: str = "delta", window_s: float = 2.0, overlap: float = 0.9) -> Spectrogram:
        """Spectrogram of ``state`` with ``scipy.signal.spectrogram`` (Hann windows of
        ``window_s`` seconds, overlapping by the fraction ``overlap``, linear detrend).
        Needs scipy (imported here only)."""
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
        """Time histories (default roll, steer, twist if present, yaw rate)."""
        from bikestab.plots import plot_response

        if states is None:
            states = [s for s in ("phi", "delta", "beta", "r", "phidot") if s in self.frame.columns][:4]
        return plot_response(self.frame, list(states), title=self.title)

    def plot_spectrogram(self, state: str = "delta", **kw: Any) -> Any:
        """The spectrogram of ``state`` as a figure (speed overlaid when it varies)."""
        from bikestab.plots import plot_spectrogram

        return plot_spectrogram(self.spectrogram(state, **kw), self.frame["speed"], title=self.title)


def _speed_arrays(speed: Any) -> tuple[list[float], list[float]]:
    if speed is None:
        raise ValueError("speed is required: a number [m/s] or a (times, speeds) profile")
    if isinstance(speed, (int, float, np.floating, np.integer)) and not isinstance(speed, bool):
        return [0.0], [float(speed)]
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
) -> dict[str, Any]:
    if tyres not in TYRE_MODES:
        raise ValueError(f"tyres = {tyres!r}: allowed {', '.join(repr(m) for m in TYRE_MODES)}")
    if tyres == "saturating" and not hasattr(model, "front_tyre"):
        raise ValueError("tyres = 'saturating' needs the Extended model (the Whipple model has no tyres)")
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
) -> Response:
    """Response of ``model`` (``Whipple`` or ``Extended``) over ``[0, t_end]`` sampled
    every ``dt_out`` [s].

    ``speed``: a number [m/s] or a profile ``(times, speeds)`` (piecewise linear, held at
    the ends; quasi-static). ``disturbance``: a :class:`Disturbance` or a name in
    :data:`DISTURBANCE_NAMES`. ``tyres``: ``"linear"`` or ``"saturating"`` (Extended
    only; ``saturation`` sets the factors). ``x0``: initial state (array or
    ``{name: value}``). ``method``: ``"auto"`` (exact when possible), ``"exact"``,
    ``"adaptive"``; ``rtol``, ``atol``: tolerances of the adaptive path.
    """
    d = _disturbance(disturbance)
    spec = _spec(model, t_end, dt_out, d, speed, tyres, x0, saturation, method, rtol, atol)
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
    kind = type(model).__name__
    front = "" if kind == "Whipple" else (" rigid front" if model.rigid_front else " compliant front")
    title = f"{model.bike.name}: {kind}{front}, {tyres} tyres, {d.kind} {d.input}"
    return Response(frame, tuple(model.state_names), d, tyres, info, title)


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
) -> pd.DataFrame:
    """Envelope metrics of ``state`` for many ``Extended`` models (same front type), one
    row per model, computed in parallel in Rust (identical for any ``threads``)."""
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
    spec = _spec(m0, t_end, dt_out, d, speed, tyres, None, saturation, "auto", rtol, atol)
    out = _core.extended_simulate_metrics([m._model for m in models], spec, m0.state_names.index(state), threads)
    frame = pd.DataFrame(out, columns=list(METRIC_NAMES))
    frame["peaks"] = frame["peaks"].astype(int)
    return frame
