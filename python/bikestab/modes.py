"""Modes, critical speeds, stability indexes, mode shapes and frequency responses.

The numerics (tracking by eigenvalue continuity and eigenvector similarity, labels from
eigenvector composition, Brent-refined critical speeds, adaptive Gauss-Kronrod areas)
live in the Rust core (``bikecore::modes``, ``bikecore::indexes``); this module holds the
result types, tables and plots.

With ``g_m(v) = max Re lambda`` over the eigenvalue curves of mode ``m`` (a complex pair
counted once; below its coalescence the weave's larger real root):

- stability area of a mode: ``int max(0, -g_m(v)) dv`` [1/s * m/s];
- self-stability area: ``int max(0, min_m -g_m(v)) dv`` over weave, capsize, wobble;
- self-stability range: total length where those modes are all stable [m/s].
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from bikestab import _core, _html
from bikestab.arguments import frequencies_array, speed_value, speeds_array
from bikestab.errors import shorten
from bikestab.loading import real_number


@dataclass(frozen=True)
class Indexes:
    """Stability indexes over ``[v_min, v_max]``.

    With ``g_m(v) = max Re lambda`` over the eigenvalue curves of mode ``m``, the
    stability area of a mode is ``int max(0, -g_m(v)) dv`` and the self-stability area
    ``int max(0, min_m -g_m(v)) dv`` over weave, capsize and wobble, integrated
    adaptively (Gauss-Kronrod, split at every critical speed).

    Attributes
    ----------
    v_min, v_max : float
        The speed range [m/s].
    weave_area, capsize_area, wobble_area : float or None
        Stability area of the mode [1/s * m/s]; None when the model has no such mode
        (``wobble_area`` for the Whipple model).
    self_stability_area : float
        Area where all of weave, capsize (and wobble) are stable [1/s * m/s].
    self_stability_range : float
        Total length of the self-stable intervals [m/s].
    self_stable_intervals : tuple of (float, float)
        The self-stable speed intervals ``(start, end)`` [m/s].
    weave_unstable, capsize_unstable, wobble_unstable : bool or None
        The mode's real part exceeds 1e-9 1/s somewhere in the range (None: no such mode).
    tolerance : float
        Largest relative error estimate of the areas reached.
    n_solves : int
        Number of eigenvalue solves used.
    critical : tuple of (str, float, str, complex)
        ``(mode, speed [m/s], crossing, eigenvalue [1/s])`` for every critical speed and
        coalescence of every mode.

    Examples
    --------
    The benchmark bicycle from 0 to 25 m/s: self-stable between the weave speed
    4.2923825363 m/s and the capsize speed 6.0242620154 m/s:

    >>> from bikestab import Bicycle, Whipple
    >>> ix = Whipple(Bicycle.benchmark()).indexes(0.0, 25.0)
    >>> [(round(a, 10), round(b, 10)) for a, b in ix.self_stable_intervals]
    [(4.2923825363, 6.0242620154)]
    >>> round(ix.weave_area, 6), round(ix.capsize_area, 6), round(ix.self_stability_area, 6)
    (120.264173, 12.161511, 0.360873)
    """

    v_min: float
    v_max: float
    weave_area: float | None
    capsize_area: float | None
    wobble_area: float | None
    self_stability_area: float
    self_stability_range: float
    self_stable_intervals: tuple[tuple[float, float], ...]
    weave_unstable: bool | None
    capsize_unstable: bool | None
    wobble_unstable: bool | None
    tolerance: float
    n_solves: int
    critical: tuple[tuple[str, float, str, complex], ...] = field(default=())

    def __repr__(self) -> str:
        return _html.indexes_summary(self)

    def _repr_html_(self) -> str:
        return _html.indexes(self)

    @classmethod
    def _from_core(cls, raw: dict[str, Any], v_min: float, v_max: float) -> Indexes:
        return cls(
            v_min=float(v_min),
            v_max=float(v_max),
            weave_area=raw["weave_area"],
            capsize_area=raw["capsize_area"],
            wobble_area=raw["wobble_area"],
            self_stability_area=raw["self_stability_area"],
            self_stability_range=raw["self_stability_range"],
            self_stable_intervals=tuple(tuple(x) for x in raw["self_stable_intervals"]),
            weave_unstable=raw["weave_unstable"],
            capsize_unstable=raw["capsize_unstable"],
            wobble_unstable=raw["wobble_unstable"],
            tolerance=raw["tolerance"],
            n_solves=raw["n_solves"],
            critical=tuple((n, s, c, complex(e)) for n, s, c, e in raw["critical"]),
        )


@dataclass(frozen=True)
class ModeShape:
    """The right eigenvector of one mode at one speed: ``A(v) x = lambda x``.

    Normalised so that its largest component is 1. ``magnitudes[k] = |x_k|``,
    ``phases[k] = arg x_k`` in degrees relative to the largest component; :meth:`phase`
    gives one state's phase relative to another (e.g. how far steer leads roll in weave:
    ``shape.phase('delta', 'phi')``).

    Attributes
    ----------
    mode : str
        The mode's name (e.g. ``'weave'``).
    speed : float
        The speed [m/s].
    eigenvalue : complex
        ``lambda`` [1/s].
    states : tuple of str
        The state names, in the order of ``vector``.
    vector : ndarray of complex, shape (n_states,)
        The eigenvector ``x`` (mixed units: rad, m/s, rad/s, as the states).

    Examples
    --------
    >>> from bikestab import Bicycle, Whipple
    >>> shape = Whipple(Bicycle.benchmark()).sweep([5.0]).mode_shape("weave", 5.0)
    >>> round(shape.eigenvalue.real, 4), round(shape.eigenvalue.imag, 4), shape.states
    (-0.7753, 4.4649, ('phi', 'delta', 'phidot', 'deltadot'))
    """

    mode: str
    speed: float
    eigenvalue: complex
    states: tuple[str, ...]
    vector: np.ndarray

    @property
    def magnitudes(self) -> np.ndarray:
        """``|x_k|`` of each state (largest 1): ndarray of float, shape (n_states,)."""
        return np.abs(self.vector)

    @property
    def phases(self) -> np.ndarray:
        """``arg x_k`` of each state [deg], in (-180, 180]: ndarray of float, shape (n_states,)."""
        return np.degrees(np.angle(self.vector))

    def phase(self, state: str, relative_to: str) -> float:
        """Phase of one state relative to another, ``arg(x_state / x_relative_to)``.

        Parameters
        ----------
        state, relative_to : str
            State names of :attr:`states`.

        Returns
        -------
        float
            The phase difference [deg], in (-180, 180]; positive: ``state`` leads.

        Raises
        ------
        ValueError
            If a name is not in :attr:`states`.

        Examples
        --------
        In the benchmark's weave at 5 m/s the steer angle lags the roll angle by about 10 degrees:

        >>> from bikestab import Bicycle, Whipple
        >>> shape = Whipple(Bicycle.benchmark()).sweep([5.0]).mode_shape("weave", 5.0)
        >>> round(shape.phase("delta", "phi"), 4)
        -10.0032
        """
        a = self.vector[self.states.index(state)]
        b = self.vector[self.states.index(relative_to)]
        d = float(np.degrees(np.angle(a / b)))
        return d

    def ratio(self, state: str, relative_to: str) -> float:
        """Amplitude ratio of two states, ``|x_state| / |x_relative_to|``.

        Parameters
        ----------
        state, relative_to : str
            State names of :attr:`states`.

        Returns
        -------
        float
            The ratio (in the states' units, e.g. [rad/rad]).

        Raises
        ------
        ValueError
            If a name is not in :attr:`states`.

        Examples
        --------
        >>> from bikestab import Bicycle, Whipple
        >>> shape = Whipple(Bicycle.benchmark()).sweep([5.0]).mode_shape("weave", 5.0)
        >>> round(shape.ratio("delta", "phi"), 4)
        1.2979
        """
        return float(abs(self.vector[self.states.index(state)] / self.vector[self.states.index(relative_to)]))


@dataclass(frozen=True)
class FrequencyResponse:
    """A frequency response ``G(i w) = e_out^T (i w I - A(v))^-1 B e_in``, ``w = 2 pi f``.

    Attributes
    ----------
    speed : float
        The speed [m/s].
    input : str
        The input name (``'Tphi'`` or ``'Tdelta'`` [N m]).
    output : str
        The output state name.
    freqs : ndarray of float, shape (n_freqs,)
        Frequencies ``f`` [Hz].
    response : ndarray of complex, shape (n_freqs,)
        ``G(i 2 pi f)`` [output unit / input unit, e.g. rad/(N m)].

    Examples
    --------
    Roll angle per steer torque of the benchmark bicycle at 5 m/s:

    >>> from bikestab import Bicycle, Whipple
    >>> fr = Whipple(Bicycle.benchmark()).frequency_response(5.0, "Tdelta", "phi", [0.1, 1.0])
    >>> fr.magnitude.round(4).tolist(), fr.phase.round(2).tolist()
    ([0.5041, 0.0541], [115.1, -53.27])
    """

    speed: float
    input: str
    output: str
    freqs: np.ndarray
    response: np.ndarray

    @property
    def magnitude(self) -> np.ndarray:
        """``|G|`` [output unit / input unit]: ndarray of float, shape (n_freqs,)."""
        return np.abs(self.response)

    @property
    def magnitude_db(self) -> np.ndarray:
        """``20 log10 |G|`` [dB]: ndarray of float, shape (n_freqs,)."""
        return 20.0 * np.log10(np.abs(self.response))

    @property
    def phase(self) -> np.ndarray:
        """Unwrapped ``arg G`` [deg]: ndarray of float, shape (n_freqs,)."""
        return np.degrees(np.unwrap(np.angle(self.response)))


@dataclass(frozen=True)
class Sweep:
    """Tracked and labelled eigenvalues of a model over speed.

    ``eigenvalues[k, i]`` is curve ``i`` at ``speeds[k]``; each column is one continuous
    curve (columns in mode order: a pair's ``+Im`` member, or the larger real root, first).
    ``curve_labels[i]`` names the mode of curve ``i``. ``modes[name]`` is the mode's
    representative eigenvalue at each speed (the ``+Im`` member of a pair, else the
    root with the larger real part, in the upper half plane); ``frequencies[name]`` its
    ``|Im| / (2 pi)`` [Hz].
    ``critical_speeds[name]`` lists ``(speed, 'stabilises' | 'destabilises')`` between the
    smallest and largest speed, ``coalescences[name]`` ``(speed, 'real_to_complex' |
    'complex_to_real')``, each refined to about 1e-12 m/s. Two events of a mode between two
    neighbouring nodes of the tracking (1.25 m/s apart), e.g. a mode that destabilises and
    stabilises again, are reported when the given speeds show them (a speed between them).

    Attributes
    ----------
    speeds : ndarray of float, shape (n_speeds,)
        The speeds [m/s], as given.
    eigenvalues : ndarray of complex, shape (n_speeds, n_states)
        Tracked eigenvalues [1/s], one continuous curve per column.
    curve_labels : tuple of str, length n_states
        Mode name of each curve.
    mode_curves : dict[str, tuple of int]
        Mode name to its curve columns.
    mode_labels : dict[str, str]
        Mode name to its kind (``'weave'``, ``'capsize'``, ``'wobble'``, ``'castering'``,
        ...).
    critical_speeds : dict[str, list of (float, str)]
        Mode name to ``(speed [m/s], 'stabilises' | 'destabilises')``.
    coalescences : dict[str, list of (float, str)]
        Mode name to ``(speed [m/s], 'real_to_complex' | 'complex_to_real')``.
    n_solves : int
        Eigenvalue solves used (the given speeds plus refinement).
    state_space : bikestab._core.StateSpace
        The model the sweep was computed from (used by :meth:`indexes`, :meth:`mode_shape`).

    Examples
    --------
    >>> from bikestab import Bicycle, Whipple
    >>> s = Whipple(Bicycle.benchmark()).sweep([0.0, 5.0, 10.0])
    >>> s.eigenvalues.shape, s.curve_labels
    ((3, 4), ('weave', 'weave', 'capsize', 'castering'))
    >>> [(round(v, 10), c) for v, c in s.critical_speeds["capsize"]]
    [(6.0242620154, 'destabilises')]
    """

    speeds: np.ndarray
    eigenvalues: np.ndarray
    curve_labels: tuple[str, ...]
    mode_curves: dict[str, tuple[int, ...]]
    mode_labels: dict[str, str]
    critical_speeds: dict[str, list[tuple[float, str]]]
    coalescences: dict[str, list[tuple[float, str]]]
    n_solves: int
    state_space: Any = field(repr=False)

    def __repr__(self) -> str:
        return _html.sweep_summary(self)

    def _repr_html_(self) -> str:
        return _html.sweep(self)

    @classmethod
    def _compute(cls, ss: Any, speeds: Any) -> Sweep:
        v = speeds_array(speeds, empty=False)
        raw = ss.sweep(v)
        names = [m["name"] for m in raw["modes"]]
        curve_labels = tuple(names[k] for k in raw["curve_mode"])
        crit: dict[str, list[tuple[float, str]]] = {n: [] for n in names}
        coal: dict[str, list[tuple[float, str]]] = {n: [] for n in names}
        for name, speed, crossing, _ in raw["critical"]:
            (crit if crossing in ("stabilises", "destabilises") else coal)[name].append((speed, crossing))
        return cls(
            speeds=v,
            eigenvalues=raw["eigenvalues"],
            curve_labels=curve_labels,
            mode_curves={m["name"]: tuple(m["curves"]) for m in raw["modes"]},
            mode_labels={m["name"]: m["label"] for m in raw["modes"]},
            critical_speeds=crit,
            coalescences=coal,
            n_solves=raw["n_solves"],
            state_space=ss,
        )

    @property
    def modes(self) -> dict[str, np.ndarray]:
        """Mode name -> representative eigenvalue [1/s]: ndarray of complex, shape (n_speeds,) each."""
        out = {}
        for name, curves in self.mode_curves.items():
            ev = self.eigenvalues[:, list(curves)]
            # The first curve of a mode is its +Im member / root with the larger real part;
            # a root paired with another mode's root (e.g. the Electra-Glide's capsize root
            # below 3.1 m/s) is given in the upper half plane, as in the core.
            out[name] = ev[:, 0].real + 1j * np.abs(ev[:, 0].imag)
        return out

    @property
    def frequencies(self) -> dict[str, np.ndarray]:
        """Mode name -> damped natural frequency ``|Im lambda| / (2 pi)`` [Hz], shape (n_speeds,) each."""
        return {k: np.abs(v.imag) / (2.0 * np.pi) for k, v in self.modes.items()}

    def real_parts(self) -> dict[str, np.ndarray]:
        """The real part ``g_m(v) = max Re lambda`` over each mode's curves.

        Returns
        -------
        dict[str, ndarray of float, shape (n_speeds,)]
            Mode name to ``g_m`` at :attr:`speeds` [1/s]; the mode is stable where < 0.

        Examples
        --------
        >>> from bikestab import Bicycle, Whipple
        >>> g = Whipple(Bicycle.benchmark()).sweep([0.0, 5.0, 10.0]).real_parts()
        >>> g["weave"].round(4).tolist(), g["capsize"].round(4).tolist()
        ([5.5309, -0.7753, -3.7202], [-3.1316, -0.3229, 0.1611])
        """
        return {n: self.eigenvalues[:, list(c)].real.max(axis=1) for n, c in self.mode_curves.items()}

    def indexes(self, v_min: float = 0.0, v_max: float = 25.0, rtol: float = 1e-8) -> Indexes:
        """Stability indexes of the swept model over ``[v_min, v_max]``.

        Adaptive, independent of this sweep's grid: the same as
        ``model.indexes(v_min, v_max, rtol)``.

        Parameters
        ----------
        v_min, v_max : float, optional
            The speed range [m/s], finite, ``v_min < v_max`` (default 0 to 25).
        rtol : float, optional
            Relative tolerance of the areas, in (0, 1) (default 1e-8).

        Returns
        -------
        Indexes
            Areas [1/s * m/s], self-stable intervals [m/s] and critical speeds.

        Raises
        ------
        ValueError
            On a bad range or tolerance.

        Examples
        --------
        >>> from bikestab import Bicycle, Whipple
        >>> ix = Whipple(Bicycle.benchmark()).sweep([0.0, 10.0]).indexes(0.0, 10.0)
        >>> round(ix.self_stability_range, 9)
        1.731879479
        """
        lo, hi = speed_value(v_min, "v_min"), speed_value(v_max, "v_max")
        raw = self.state_space.indexes(lo, hi, real_number("rtol", rtol))
        return Indexes._from_core(raw, v_min, v_max)

    def mode_shape(self, label: str, v: float) -> ModeShape:
        """The eigenvector of one mode at one speed.

        Parameters
        ----------
        label : str
            A mode name of :attr:`mode_curves` (e.g. ``'weave'``).
        v : float
            The speed [m/s], finite (need not be one of :attr:`speeds`).

        Returns
        -------
        ModeShape
            ``A(v) x = lambda x`` with the largest component of ``x`` equal to 1.

        Raises
        ------
        ValueError
            On an unknown mode name or a bad speed.

        Examples
        --------
        >>> from bikestab import Bicycle, Whipple
        >>> shape = Whipple(Bicycle.benchmark()).sweep([5.0]).mode_shape("weave", 5.0)
        >>> shape.magnitudes.round(4).tolist()
        [0.17, 0.2207, 0.7705, 1.0]
        """
        lam, x = self.state_space.mode_shape(label, speed_value(v, "v"))
        return ModeShape(label, float(v), complex(lam), tuple(self.state_space.state_names), x)

    def to_frame(self, form: str = "long") -> Any:
        """The sweep as a pandas DataFrame.

        Parameters
        ----------
        form : {"long", "wide"}, optional
            ``'long'`` (default): one row per speed and curve with columns ``speed`` [m/s],
            ``mode``, ``curve``, ``real``, ``imag`` [1/s], ``frequency_hz`` [Hz];
            ``'wide'``: indexed by ``speed``, one complex column per mode (its
            representative eigenvalue [1/s]).

        Returns
        -------
        pandas.DataFrame
            ``n_speeds * n_states`` rows (long) or ``n_speeds`` rows (wide).

        Raises
        ------
        ValueError
            On another ``form``.

        Examples
        --------
        >>> from bikestab import Bicycle, Whipple
        >>> df = Whipple(Bicycle.benchmark()).sweep([5.0]).to_frame()
        >>> print(df.round(4).to_string())
           speed       mode  curve     real    imag  frequency_hz
        0    5.0      weave      0  -0.7753  4.4649        0.7106
        1    5.0      weave      1  -0.7753 -4.4649        0.7106
        2    5.0    capsize      2  -0.3229  0.0000        0.0000
        3    5.0  castering      3 -14.0784  0.0000        0.0000
        """
        import pandas as pd

        if form == "wide":
            return pd.DataFrame(self.modes, index=pd.Index(self.speeds, name="speed"))
        if form != "long":
            raise ValueError(f"form must be 'long' or 'wide', got {form!r}")
        ns, n = self.eigenvalues.shape
        ev = self.eigenvalues.ravel()
        return pd.DataFrame(
            {
                "speed": np.repeat(self.speeds, n),
                "mode": np.tile(np.array(self.curve_labels, dtype=object), ns),
                "curve": np.tile(np.arange(n), ns),
                "real": ev.real,
                "imag": ev.imag,
                "frequency_hz": np.abs(ev.imag) / (2.0 * np.pi),
            }
        )

    def plot(self, indexes: Indexes | None = None, title: str = "") -> Any:
        """Real parts of the modes with their stability areas shaded and the self-stable
        intervals marked; frequencies in a second panel (see :func:`bikestab.plots.plot_sweep`).

        Parameters
        ----------
        indexes : Indexes or None, optional
            The indexes to shade and mark (None: computed over this sweep's speed range).
        title : str, optional
            Figure title.

        Returns
        -------
        matplotlib.figure.Figure
            Two panels: real parts [1/s] and frequencies [Hz] against speed [m/s].

        Examples
        --------
        >>> from bikestab import Bicycle, Whipple
        >>> fig = Whipple(Bicycle.benchmark()).sweep([0.0, 5.0, 10.0]).plot(title="benchmark")
        >>> [ax.get_ylabel() for ax in fig.axes]
        ['real part [1/s]', 'frequency [Hz]']
        >>> import matplotlib.pyplot as plt
        >>> plt.close(fig)
        """
        from bikestab.plots import plot_sweep

        if indexes is None:
            indexes = self.indexes(float(self.speeds.min()), float(self.speeds.max()))
        return plot_sweep(self, indexes, title=title)


class ModalAnalysis:
    """Mode sweeps, indexes and frequency responses for a model of ``x' = A(v) x + B u``.

    A base class: the model provides ``_core_state_space()`` (a
    ``bikestab._core.StateSpace``). The default builds the Whipple model from
    ``self._params``; other models override it.

    Examples
    --------
    >>> from bikestab import Bicycle, Whipple
    >>> isinstance(Whipple(Bicycle.benchmark()), ModalAnalysis)
    True
    """

    _params: np.ndarray

    def _core_state_space(self) -> Any:
        return _core.whipple_state_space(self._params)

    def sweep(self, speeds: Any) -> Sweep:
        """Tracked, labelled eigenvalues of ``A(v)`` over speed.

        Curves are tracked by eigenvalue continuity and eigenvector similarity, labelled by
        eigenvector composition, and the critical speeds and coalescences between the
        given speeds refined by Brent's method (in the Rust core).

        Parameters
        ----------
        speeds : array_like of float
            Speeds [m/s], 1-D, non-empty, finite; results keep their order.

        Returns
        -------
        Sweep
            ``eigenvalues`` of shape (n_speeds, n_states) [1/s], mode labels and critical
            speeds [m/s].

        Raises
        ------
        ValueError
            If ``speeds`` is empty, not 1-D or not finite.

        Examples
        --------
        >>> from bikestab import Bicycle, Whipple
        >>> s = Whipple(Bicycle.benchmark()).sweep([0.0, 5.0, 10.0])
        >>> list(s.modes)
        ['weave', 'capsize', 'castering']
        >>> round(s.critical_speeds['weave'][0][0], 9), s.critical_speeds['weave'][0][1]
        (4.292382536, 'stabilises')
        """
        return Sweep._compute(self._core_state_space(), speeds)

    def indexes(self, v_min: float = 0.0, v_max: float = 25.0, rtol: float = 1e-8) -> Indexes:
        """Stability indexes over ``[v_min, v_max]`` to relative tolerance ``rtol``.

        ``int max(0, -g_m(v)) dv`` per mode and ``int max(0, min_m -g_m(v)) dv`` over
        weave, capsize and wobble (``g_m = max Re lambda`` of mode ``m``), integrated by
        adaptive Gauss-Kronrod quadrature split at every critical speed.

        Parameters
        ----------
        v_min, v_max : float, optional
            The speed range [m/s], finite, ``v_min < v_max`` (default 0 to 25).
        rtol : float, optional
            Relative tolerance of the areas, in (0, 1) (default 1e-8).

        Returns
        -------
        Indexes
            Areas [1/s * m/s], self-stable intervals and range [m/s], critical speeds.

        Raises
        ------
        ValueError
            On a bad range or tolerance.

        Examples
        --------
        The benchmark is self-stable from 4.2923825363 to 6.0242620154 m/s:

        >>> from bikestab import Bicycle, Whipple
        >>> ix = Whipple(Bicycle.benchmark()).indexes()
        >>> round(ix.self_stability_range, 9), ix.wobble_area
        (1.731879479, None)
        """
        lo, hi = speed_value(v_min, "v_min"), speed_value(v_max, "v_max")
        raw = self._core_state_space().indexes(lo, hi, real_number("rtol", rtol))
        return Indexes._from_core(raw, v_min, v_max)

    def frequency_response(self, v: float, input: str, output: str, freqs: Any) -> FrequencyResponse:
        """Bode data of one state to one input at one speed.

        ``G(i w) = e_out^T (i w I - A(v))^-1 B e_in`` with ``w = 2 pi f``, computed in Rust.

        Parameters
        ----------
        v : float
            The speed [m/s].
        input : str
            An input name of the model (``'Tphi'`` or ``'Tdelta'`` [N m]).
        output : str
            A state name of the model (e.g. ``'phi'``).
        freqs : float or array_like of float
            Frequencies ``f`` [Hz].

        Returns
        -------
        FrequencyResponse
            ``response`` of shape (n_freqs,) [output unit / input unit], with
            ``magnitude``, ``magnitude_db`` [dB] and ``phase`` [deg].

        Raises
        ------
        ValueError
            On an unknown input or output name.

        Examples
        --------
        >>> from bikestab import Bicycle, Whipple
        >>> fr = Whipple(Bicycle.benchmark()).frequency_response(5.0, "Tdelta", "phi", 1.0)
        >>> round(float(fr.magnitude_db[0]), 3)
        -25.337
        """
        ss = self._core_state_space()
        states, inputs = list(ss.state_names), list(ss.input_names)
        if input not in inputs:
            raise ValueError(f"input must be one of {inputs}, got {shorten(input)}")
        if output not in states:
            raise ValueError(f"output must be one of {states}, got {shorten(output)}")
        f = frequencies_array(freqs)
        g = ss.frequency_response(speed_value(v, "v"), inputs.index(input), states.index(output), f)
        return FrequencyResponse(float(v), input, output, f, g)
