"""The Calspan parameter-variation study (issue 17, item 4): each variation of the standard
Electra-Glide that the Calspan study ran (Roland 1973), applied to the *data sheet*
(``bikestab/data/calspan/electra_glide.toml``) and converted as the bundled vehicle is
(:func:`bikestab.calspan.convert`), at 80 mph, hands off, after one cycle of a 2 Hz, 100 lbf
lateral force at the saddle.

For each variation (and each reading of an ambiguous one, :func:`variations`):

- the weave eigenvalue at the speed (mode tracking of ``model.sweep``: real part, frequency,
  T1/2 or T2 = ln 2 / |Re|) and the weave onset speed (the batched sweep, 15-50 m/s);
- per time-domain tyre law (``simulate(..., tyres=LAW)``: ``"linear"``, ``"saturating"``
  (Magic Formula) and ``"cubic"`` (the data sheet's cubic cornering term)): convergent or
  divergent, the envelope exponent, T1/2 or T2 and the "initial" amplitude = the second
  roll peak normalised by the standard configuration's.

Time-domain measurement (:func:`pulse_metrics`). Linear tyres: the weave taken out of the
roll by the modal fit of :meth:`bikestab.sim.Response.metrics` (``mode="weave"``, as the
motorcycle study's :func:`~bikestab.studies.motorcycle.saddle_pulse`). Any other law is
nonlinear, without modes: the roll angle minus its centred moving average over one weave
period, then averaged over one wobble period (:func:`filtered_roll`: linear filters, so they
keep every mode's exponent; they pass the weave, remove the wobble and keep the
non-oscillating capsize, which diverges at about +0.5 1/s at 80 mph, at about 0.3 %), cut
where ``|phi|`` first exceeds :data:`PHI_LIMIT` (an assumption: beyond it the capsize's lean
saturates the tyres and the motorcycle falls), and its half-cycle peaks fitted by the core's
envelope metrics. The same filtered roll gives the second roll peak (the first after the
force, :func:`second_peak`) for every law.
For linear tyres the filtered measurement is also reported (``linear_filtered_*``), which
checks the nonlinear laws' measurement against the modal one.

Extension points (for the no-lag tyre, the cubic law and aerodynamics): :func:`run` takes
``laws`` (the time-domain laws, each with extra :func:`bikestab.sim.simulate` keywords),
``transform`` (a ``Vehicle -> Vehicle`` applied to every built vehicle, e.g. no-lag tyres)
and ``build`` (data sheet -> Vehicle, default :func:`vehicle_from_sheet`; the aerodynamic
conversion of the sheet goes there). A variation whose built vehicle equals the standard's
(the frontal and windshield areas, while the model has no aerodynamics) is flagged
``no_effect`` and gets the standard's results without being recomputed.
"""

from __future__ import annotations

import math
import re
import time
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from bikestab import calspan
from bikestab.studies.calspan_variations_spec import (
    ENGINE_SHARES,
    STANDARD_MPH,
    STUDY_MPH,
    Variation,
    keep_rear_frame,
    select,
    variations,
    vehicle_from_sheet,
)
from bikestab.studies.motorcycle import MPH, SADDLE_FORCE_HZ, SADDLE_FORCE_N
from bikestab.vehicle import Vehicle

__all__ = ["ENGINE_SHARES", "STANDARD_MPH", "STUDY_MPH", "Variation", "keep_rear_frame", "select", "variations",
           "vehicle_from_sheet", "run", "evaluate", "weave_eigen", "pulse", "pulse_metrics", "filtered_roll",
           "second_peak", "changed_parts", "plot_variations", "summary"]  # fmt: skip

#: The time-domain tyre laws run by default (:data:`bikestab.sim.TYRE_MODES`).
TIME_LAWS: tuple[str, ...] = ("linear", "saturating", "cubic")
#: Simulated time [s] and output step [s] of each response.
T_END, DT = 10.0, 0.005
#: Roll angle [rad] beyond which a response's filtered roll is not measured (ASSUMED: about
#: 5.7 deg; the capsize's lean grows past it within 5-7 s at 80 mph, and with saturating tyres
#: the steady camber force then saturates and the motorcycle falls, which is no weave).
PHI_LIMIT = 0.1
#: Fewest half-cycle peaks for a filtered measurement (fewer: NaN).
MIN_PEAKS = 4
#: Speeds [m/s] of the sweep that gives the weave onset (batched, one call per variation).
ONSET_SPEEDS = np.linspace(15.0, 50.0, 71)


# -- the measurements ---------------------------------------------------------------------
def weave_eigen(model: Any, v: float) -> dict[str, float]:
    """The weave eigenvalue at ``v`` and the weave onset speed, from one batched sweep.

    ``model.sweep`` over :data:`ONSET_SPEEDS` and ``v`` (mode tracking with the fixed label
    speeds, so the weave at ``v`` is the one of :func:`bikestab.studies.motorcycle.mode_table`).

    Parameters
    ----------
    model : Extended
        The motorcycle model.
    v : float
        Forward speed [m/s].

    Returns
    -------
    dict of str to float
        ``eig_real_1_per_s``, ``eig_freq_hz``, ``eig_t_half_s`` (``ln 2 / -Re`` when
        decaying, else NaN), ``eig_t_double_s`` (``ln 2 / Re`` when growing, else NaN) and
        ``weave_onset_mph`` (the first speed in 15-50 m/s where the weave destabilises, NaN
        if none) and ``wobble_freq_hz`` (NaN without a wobble) [Hz].

    Examples
    --------
    >>> d = weave_eigen(Vehicle.named("electra_glide").model("rigid"), 80 * MPH)
    >>> round(d["eig_real_1_per_s"], 4), round(d["eig_t_double_s"], 2), round(d["weave_onset_mph"], 1)
    (0.322, 2.15, 68.5)
    """
    speeds = np.union1d(ONSET_SPEEDS, [float(v)])
    sw = model.sweep(speeds)
    i = int(np.searchsorted(speeds, float(v)))
    lam = complex(np.asarray(sw.modes["weave"])[i])
    wob = complex(np.asarray(sw.modes["wobble"])[i]) if "wobble" in sw.modes else complex(math.nan, math.nan)
    onset = [s for s, what in sw.critical_speeds.get("weave", []) if what == "destabilises"]
    re = lam.real
    return {
        "eig_real_1_per_s": re,
        "eig_freq_hz": lam.imag / (2 * math.pi),
        "eig_t_half_s": math.log(2) / -re if re < 0 else math.nan,
        "eig_t_double_s": math.log(2) / re if re > 0 else math.nan,
        "weave_onset_mph": onset[0] / MPH if onset else math.nan,
        "wobble_freq_hz": wob.imag / (2 * math.pi),
    }


def _centred_mean(x: np.ndarray, h: int) -> np.ndarray:
    """The mean of ``x[k - h : k + h + 1]`` at each ``k`` (zeros before ``x[0]``: at rest),
    for the ``len(x) - h`` samples whose window ends inside the record."""
    n = 2 * h + 1
    c = np.concatenate([[0.0], np.cumsum(np.concatenate([np.zeros(h), x]))])
    return (c[n:] - c[:-n]) / n


def filtered_roll(
    t: np.ndarray, phi: np.ndarray, f_weave: float, f_wobble: float | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """The weave band of the roll angle: the roll minus its centred moving average over one
    weave period, then (with ``f_wobble``) averaged over one wobble period.

    Linear time-invariant filters: a mode ``exp(lambda t)`` comes out as ``H(lambda)
    exp(lambda t)``, its exponent unchanged. The first is ``1 - S(lambda T)`` with
    ``S(x) = sinh(x/2) / (x/2)`` and ``T = 1 / f_weave``: it keeps a real root of about
    0.5 1/s (the capsize) at about 0.3 % and the weave at about 1; the second, ``S(lambda
    T_w)`` with ``T_w = 1 / f_wobble``, removes the wobble and keeps the weave at about 0.7.
    The vehicle is at rest before the record (zeros padded before ``t[0]``); the last half
    windows are dropped.

    Parameters
    ----------
    t : numpy.ndarray
        Times [s], shape ``(n,)``, evenly spaced.
    phi : numpy.ndarray
        Roll angle [rad], shape ``(n,)``.
    f_weave : float
        Weave frequency [Hz].
    f_wobble : float or None, default None
        Wobble frequency [Hz]; None: no second filter.

    Returns
    -------
    tuple of numpy.ndarray
        ``(t, y)``, shape ``(m,)`` with ``m < n`` (the half windows dropped) [s], [rad].

    Examples
    --------
    >>> import numpy as np
    >>> t = np.arange(0.0, 10.0, 0.005)
    >>> tt, y = filtered_roll(t, np.exp(0.3 * t) + 0.01 * np.sin(2 * np.pi * 2.0 * t), 2.0)
    >>> rest = y - 0.01 * np.sin(2 * np.pi * 2.0 * tt)   # what is left of the exponential
    >>> x = 0.3 * 101 * 0.005                            # lambda T, the window of 101 samples
    >>> round(float(rest[-1] / np.exp(0.3 * tt[-1])), 5), round(float(1 - np.sinh(x / 2) / (x / 2)), 5)
    (-0.00096, -0.00096)
    """
    dt = float(t[1] - t[0])
    phi = np.asarray(phi, dtype=float)
    h = max(1, int(round(0.5 / (f_weave * dt))))
    y = phi[: len(phi) - h] - _centred_mean(phi, h)
    if f_wobble is not None and np.isfinite(f_wobble) and f_wobble > 0:
        h2 = max(1, int(round(0.5 / (f_wobble * dt))))
        y = _centred_mean(y, h2)
    return np.asarray(t[: len(y)], dtype=float), y


def second_peak(t: np.ndarray, y: np.ndarray, f_weave: float, t_after: float) -> tuple[float, float]:
    """The roll's second peak: the first half-cycle peak after the force ends (the first
    peak of the response comes during the one-cycle force).

    Taken on the filtered roll (:func:`filtered_roll`), so the capsize's drift does not bias
    it; the filter's non-causal lead-in before the response's first swing falls before
    ``t_after`` and is not counted. Half cycles are the stretches between zero crossings;
    those shorter than a quarter of the weave period or below 1e-3 of the largest peak
    (rounding) are not counted.

    Parameters
    ----------
    t, y : numpy.ndarray
        Times [s] and signal [rad], shape ``(n,)``.
    f_weave : float
        Weave frequency [Hz].
    t_after : float
        The end of the force [s].

    Returns
    -------
    tuple of float
        ``(time [s], |peak| [rad])``; NaNs if no half cycle peaks after ``t_after``.

    Examples
    --------
    >>> import numpy as np
    >>> t = np.arange(0.0, 3.0, 0.001)
    >>> tp, a = second_peak(t, np.exp(-t) * np.sin(2 * np.pi * t), 1.0, 0.5)
    >>> round(tp, 2), round(a, 3)  # analytic: t = (pi + atan(2 pi)) / (2 pi) = 0.725, 0.478
    (0.72, 0.478)
    """
    cross = np.flatnonzero(np.signbit(y[1:]) != np.signbit(y[:-1])) + 1
    bounds = np.concatenate([[0], cross, [len(y)]])
    top = float(np.abs(y).max()) if len(y) else 0.0
    for a, b in zip(bounds[:-1], bounds[1:], strict=True):
        if b - a < 2:
            continue
        k = a + int(np.argmax(np.abs(y[a:b])))
        if t[k] >= t_after and abs(y[k]) > 1e-3 * top and (t[b - 1] - t[a]) > 0.25 / f_weave:
            return float(t[k]), float(abs(y[k]))
    return math.nan, math.nan


def pulse(model: Any, v: float, saddle: tuple[float, float], law: str, t_end: float = T_END, **kw: Any) -> Any:
    """The response to one cycle of a 2 Hz, 100 lbf lateral force at the saddle.

    A response that overflows (a nonlinear law whose weave saturates and diverges) is
    simulated again up to 95 % of the time at which it left the linear range (if that is
    after two force periods); the measurement stops at :data:`PHI_LIMIT` anyway.

    Parameters
    ----------
    model : Extended
        The motorcycle model.
    v : float
        Forward speed [m/s].
    saddle : tuple of (float, float)
        Point of the force ``(x, z)`` [m].
    law : str
        Time-domain tyre law (``tyres`` of :func:`bikestab.sim.simulate`).
    t_end : float, default :data:`T_END`
        Simulated time [s] (output every :data:`DT`).
    **kw
        Further keywords of :func:`bikestab.sim.simulate`.

    Returns
    -------
    bikestab.sim.Response

    Examples
    --------
    >>> veh = Vehicle.named("electra_glide")
    >>> r = pulse(veh.model("rigid"), 80 * MPH, veh.saddle, "linear", t_end=2.0)
    >>> r.tyres, len(r.frame)
    ('linear', 401)
    """
    from bikestab.errors import InvalidParameterError
    from bikestab.sim import Disturbance

    d = Disturbance.saddle_sine(SADDLE_FORCE_N, SADDLE_FORCE_HZ, point=saddle)
    while True:
        try:
            return model.simulate(t_end, DT, speed=float(v), disturbance=d, tyres=law, **kw)
        except InvalidParameterError as e:  # a nonlinear law's divergence overflows: a shorter record
            left = re.search(r"leaves the linear range at t = ([0-9.eE+-]+) s", str(e))
            if left is None or float(left.group(1)) <= 2.0 * (1.0 / SADDLE_FORCE_HZ):
                raise
            # the record up to just before it left (the measurement stops at PHI_LIMIT anyway)
            t_end = math.floor(0.95 * float(left.group(1)) / DT) * DT


def pulse_metrics(res: Any, law: str, f_weave: float, f_wobble: float | None = None) -> dict[str, float]:
    """The weave's envelope and second roll peak in one response (module docstring).

    Parameters
    ----------
    res : bikestab.sim.Response
        A :func:`pulse` response.
    law : str
        Its tyre law; ``"linear"``: the weave by the modal fit (``metrics("phi",
        mode="weave")``), else the filtered roll (:func:`filtered_roll`) up to
        :data:`PHI_LIMIT`.
    f_weave : float
        The weave frequency [Hz] of the filter's window (the eigenvalue's).
    f_wobble : float or None, default None
        The wobble frequency [Hz] of the second window (None: not filtered).

    Returns
    -------
    dict of str to float
        ``exponent_1_per_s``, ``freq_hz``, ``t_half_s``, ``t_double_s`` (NaN when not
        decaying / growing), ``second_peak_rad``, ``second_peak_time_s``, ``t_limit_s``
        (when ``|phi|`` first exceeds :data:`PHI_LIMIT`, NaN if never) and ``peaks``; for
        ``"linear"`` also ``filtered_exponent_1_per_s`` (the filtered measurement). A
        filtered measurement of fewer than :data:`MIN_PEAKS` peaks is NaN.

    Examples
    --------
    >>> veh = Vehicle.named("electra_glide")
    >>> r = pulse(veh.model("rigid"), 80 * MPH, veh.saddle, "linear")
    >>> m = pulse_metrics(r, "linear", 1.8317, 4.2267)
    >>> round(m["exponent_1_per_s"], 4), round(m["filtered_exponent_1_per_s"], 2)
    (0.322, 0.32)
    """
    from bikestab import _core

    t = res.frame.index.to_numpy(dtype=float)
    phi = res.frame["phi"].to_numpy(dtype=float)
    over = np.flatnonzero(~(np.abs(phi) <= PHI_LIMIT))
    cut = int(over[0]) if over.size else len(t)
    tt, y = filtered_roll(t[:cut], phi[:cut], f_weave, f_wobble)
    t_free = float(res.disturbance.end)
    names = ("t_half", "t_double", "exponent", "frequency", "damping_ratio", "a0", "t0", "peaks")
    row = dict(zip(names, _core.sim_envelope_metrics(np.ascontiguousarray(tt), np.ascontiguousarray(y), t_free),
                   strict=True))  # fmt: skip
    if not row["peaks"] >= MIN_PEAKS:
        row |= {k: math.nan for k in ("t_half", "t_double", "exponent", "frequency")}
    tp, ap = second_peak(tt, y, f_weave, t_free)
    out = {"exponent_1_per_s": row["exponent"], "freq_hz": row["frequency"], "t_half_s": row["t_half"],
           "t_double_s": row["t_double"], "peaks": row["peaks"]}  # fmt: skip
    if law == "linear":
        m = res.metrics("phi", mode="weave")
        out = {"exponent_1_per_s": m.exponent, "freq_hz": m.frequency, "t_half_s": m.t_half,
               "t_double_s": m.t_double, "peaks": m.peaks, "filtered_exponent_1_per_s": row["exponent"]}  # fmt: skip
    return {**out, "second_peak_rad": ap, "second_peak_time_s": tp,
            "t_limit_s": float(t[cut]) if over.size else math.nan}  # fmt: skip


def evaluate(
    veh: Vehicle, v: float, laws: Mapping[str, Mapping[str, Any]], kind: str = "rigid", t_end: float = T_END
) -> dict[str, float]:
    """One row of the study: the weave eigenvalue and every law's response at ``v``.

    Parameters
    ----------
    veh : Vehicle
        The vehicle (with a saddle point).
    v : float
        Forward speed [m/s].
    laws : mapping of str to mapping
        Time-domain tyre law -> extra :func:`bikestab.sim.simulate` keywords.
    kind : str, default "rigid"
        Model kind (:meth:`Vehicle.model`).
    t_end : float, default :data:`T_END`
        Simulated time [s].

    Returns
    -------
    dict of str to float
        The keys of :func:`weave_eigen`, and those of :func:`pulse_metrics` prefixed by
        ``LAW_``.

    Examples
    --------
    >>> row = evaluate(Vehicle.named("electra_glide"), 80 * MPH, {"linear": {}})
    >>> round(row["eig_real_1_per_s"], 4), round(row["linear_exponent_1_per_s"], 4)
    (0.322, 0.322)
    """
    model = veh.model(kind)
    row = weave_eigen(model, v)
    saddle = veh.saddle or (0.4 * veh.bike["w"], -1.0)
    for law, kw in laws.items():
        m = pulse_metrics(pulse(model, v, saddle, law, t_end, **kw), law, row["eig_freq_hz"], row["wobble_freq_hz"])
        row |= {f"{law}_{k}": x for k, x in m.items()}
    return row


def changed_parts(veh: Vehicle, ref: Vehicle, rtol: float = 1e-12) -> str:
    """The converted parameters of ``veh`` that differ from ``ref``'s.

    Parameters
    ----------
    veh, ref : Vehicle
        The varied and the standard vehicle.
    rtol : float, default 1e-12
        Relative tolerance of "equal".

    Returns
    -------
    str
        Space-separated names: benchmark parameters, ``front.NAME`` / ``rear.NAME`` of the
        tyres, ``c_delta``, ``saddle.x``, ``saddle.z``, ``aero.NAME`` (``aero``: one has
        aerodynamics, the other none) (``""``: none).

    Examples
    --------
    >>> eg = Vehicle.named("electra_glide")
    >>> changed_parts(eg.with_c_delta(1.0), eg)
    'c_delta'
    """
    pairs = [(k, veh.bike[k], ref.bike[k]) for k in ref.bike.to_dict()]
    for wheel in ("front", "rear"):
        a, b = getattr(veh, f"{wheel}_tyre").to_dict(), getattr(ref, f"{wheel}_tyre").to_dict()
        pairs += [(f"{wheel}.{k}", a[k], b[k]) for k in b]
    pairs.append(("c_delta", veh.c_delta, ref.c_delta))
    if veh.saddle and ref.saddle:
        pairs += [("saddle.x", veh.saddle[0], ref.saddle[0]), ("saddle.z", veh.saddle[1], ref.saddle[1])]
    if veh.aero is not None and ref.aero is not None:
        a, b = veh.aero.to_dict(), ref.aero.to_dict()
        pairs += [(f"aero.{k}", a[k], b[k]) for k in b]
    elif (veh.aero is None) != (ref.aero is None):
        pairs.append(("aero", veh.aero is None, ref.aero is None))

    def same(a: Any, b: Any) -> bool:
        if isinstance(a, str) or isinstance(b, str) or isinstance(a, bool):
            return a == b  # the tyre's lag
        a, b = float(a), float(b)
        return (math.isnan(a) and math.isnan(b)) or math.isclose(a, b, rel_tol=rtol, abs_tol=1e-14)

    return " ".join(k for k, a, b in pairs if not same(a, b))


# -- the study ----------------------------------------------------------------------------
def _laws(laws: Sequence[str] | Mapping[str, Mapping[str, Any]]) -> dict[str, dict[str, Any]]:
    if isinstance(laws, str):
        raise TypeError(f"laws must be a sequence of tyre laws or a mapping, got the string {laws!r}")
    if isinstance(laws, Mapping):
        return {str(k): dict(v) for k, v in laws.items()}
    return {str(k): {} for k in laws}


def run(
    out: str | Path | None = None,
    *,
    only: Sequence[str] | None = None,
    laws: Sequence[str] | Mapping[str, Mapping[str, Any]] = TIME_LAWS,
    transform: Callable[[Vehicle], Vehicle] | None = None,
    build: Callable[[Mapping[str, Any]], Vehicle] = vehicle_from_sheet,
    kind: str = "rigid",
    t_end: float = T_END,
    label: str = "relaxation tyres, no aerodynamics",
) -> pd.DataFrame:
    """The Calspan parameter-variation table (and, with ``out``, its CSV and figure).

    Parameters
    ----------
    out : str, pathlib.Path or None, default None
        Folder for ``calspan_variations.csv`` and ``calspan_variations.png`` (created if
        missing); None: nothing written.
    only : sequence of str or None, default None
        A subset (:func:`select`); None: every variation.
    laws : sequence of str or mapping of str to mapping, default :data:`TIME_LAWS`
        Time-domain tyre laws (``tyres`` of :func:`bikestab.sim.simulate`), optionally
        each with extra ``simulate`` keywords, e.g. ``{"linear": {}, "cubic": {}}``.
    transform : callable or None, default None
        ``Vehicle -> Vehicle`` applied to every built vehicle, the standard's too (e.g. a
        no-lag tyre or aerodynamics switched on).
    build : callable, default :func:`vehicle_from_sheet`
        Data sheet -> Vehicle (the conversion; one that also converts the sheet's
        aerodynamic data gives the area variations their effect).
    kind : str, default "rigid"
        Model kind (:meth:`Vehicle.model`).
    t_end : float, default :data:`T_END`
        Simulated time of each response [s].
    label : str, default "relaxation tyres, no aerodynamics"
        The model configuration, for the figure's title (``attrs["label"]``).

    Returns
    -------
    pandas.DataFrame
        One row per variation and reading: ``group``, ``variation``, ``reading``, ``key``,
        ``how``, ``changed`` (:func:`changed_parts`), ``no_effect``, ``v_mph``,
        ``v_m_per_s``, the :func:`weave_eigen` columns, ``eig_convergent``,
        ``eig_direction`` (``"more damped"``, ``"less damped"`` or ``"same"`` than the
        80 mph standard), and per law ``LAW_convergent``, ``LAW_direction``,
        ``LAW_initial_amplitude_rel`` (second roll peak / the standard's) and the
        :func:`pulse_metrics` columns prefixed ``LAW_``. ``attrs["seconds"]`` is the wall
        time [s].

    Examples
    --------
    >>> df = run(only=["steering damping"], laws=["linear"])
    >>> df[["key", "eig_real_1_per_s", "eig_direction", "linear_direction"]].round(4).values.tolist()
    [['standard:80mph', 0.322, 'same', 'same'], ['steering-damping:-20%', 0.2922, 'more damped', 'more damped'], \
['steering-damping:+20%', 0.3517, 'less damped', 'less damped']]
    """
    t0 = time.perf_counter()
    laws = _laws(laws)
    sheet = calspan.load_sheet()
    chosen = select(only)

    def made(s: Mapping[str, Any]) -> Vehicle:
        veh = build(s)
        return transform(veh) if transform is not None else veh

    ref_veh = made(sheet)
    ref_row = evaluate(ref_veh, STUDY_MPH * MPH, laws, kind, t_end)
    rows = []
    for var in chosen:
        veh = made(var.edit(sheet))
        v = var.speed_mph * MPH
        same = veh == ref_veh and var.speed_mph == STUDY_MPH
        res = dict(ref_row) if same else evaluate(veh, v, laws, kind, t_end)
        rows.append({"group": var.group, "variation": var.level, "reading": var.reading, "key": var.key,
                     "how": var.how, "changed": changed_parts(veh, ref_veh),
                     "no_effect": bool(same and var.group != "standard"),
                     "v_mph": var.speed_mph, "v_m_per_s": v, **res})  # fmt: skip
    df = pd.DataFrame(rows)

    def direction(x: pd.Series, ref: float, tol: float) -> list[str]:
        return ["same" if abs(a - ref) <= tol else ("more damped" if a < ref else "less damped") for a in x]

    df.insert(df.columns.get_loc("eig_freq_hz"), "eig_convergent", df["eig_real_1_per_s"] < 0)
    df["eig_direction"] = direction(df["eig_real_1_per_s"], ref_row["eig_real_1_per_s"], 1e-9)
    for law in laws:
        e = df[f"{law}_exponent_1_per_s"]
        df[f"{law}_convergent"] = e < 0
        df[f"{law}_direction"] = direction(e, ref_row[f"{law}_exponent_1_per_s"], 1e-6)
        df[f"{law}_initial_amplitude_rel"] = df[f"{law}_second_peak_rad"] / ref_row[f"{law}_second_peak_rad"]
    df.attrs["seconds"] = time.perf_counter() - t0
    df.attrs["laws"] = tuple(laws)
    df.attrs["label"] = label
    if out is not None:
        out = Path(out)
        out.mkdir(parents=True, exist_ok=True)
        df.to_csv(out / "calspan_variations.csv", index=False, float_format="%.10g")
        fig = plot_variations(df)
        from bikestab._mpl import save_png
        from bikestab.plots import _pyplot

        save_png(fig, out / "calspan_variations.png", dpi=110)

        _pyplot().close(fig)
    return df


def plot_variations(df: pd.DataFrame) -> Any:
    """Weave real part and relative initial amplitude per variation, grouped as in the study.

    Parameters
    ----------
    df : pandas.DataFrame
        The table of :func:`run` (its ``attrs["laws"]`` name the time-domain laws drawn).

    Returns
    -------
    matplotlib.figure.Figure
        Left: the weave real part [1/s], eigenvalue (dot) and each law's envelope exponent,
        the 80 mph standard (dashed) and Calspan's 80 mph value ln 2 / 21.3 s (dotted);
        right: the second roll peak relative to the standard's. Rows without effect grey.

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> fig = plot_variations(run(only=["trail:+1in"], laws=["linear"]))
    >>> len(fig.axes[0].get_yticklabels())  # the 80 mph standard and the two readings
    3
    >>> plt.close(fig)
    """
    from bikestab.plots import _pyplot
    from bikestab.studies.motorcycle import CALSPAN

    plt = _pyplot()
    laws = df.attrs.get("laws", TIME_LAWS)
    n = len(df)
    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(12, 1.6 + 0.19 * n), sharey=True,
                                  gridspec_kw={"width_ratios": [3, 1.2]})  # fmt: skip
    y = np.arange(n)[::-1]
    ref = df.loc[df["key"] == "standard:80mph"].iloc[0]
    marks = {"linear": ("s", False), "saturating": ("x", True), "cubic": ("+", True)}
    grey = df["no_effect"].to_numpy()
    ax.scatter(df["eig_real_1_per_s"], y, c=np.where(grey, "0.7", "C0"), s=22, zorder=3, label="eigenvalue")
    for i, law in enumerate(laws):
        mk, filled = marks.get(law, ("^", False))
        style = {"c": f"C{i + 1}"} if filled else {"facecolors": "none", "edgecolors": f"C{i + 1}"}
        ax.scatter(df[f"{law}_exponent_1_per_s"], y, marker=mk, s=30, zorder=2, label=f"time domain, {law} tyres",
                   **style)  # fmt: skip
        ax2.scatter(df[f"{law}_initial_amplitude_rel"], y, marker=mk, s=30, label=law, **style)
    ax.axvline(ref["eig_real_1_per_s"], color="C0", ls="--", lw=1, label="standard, 80 mph")
    ax.axvline(CALSPAN[80.0]["real"], color="k", ls=":", lw=1, label="Calspan standard, 80 mph (T1/2 21.3 s)")
    ax.axvline(0.0, color="k", lw=0.6)
    ax2.axvline(1.0, color="k", lw=0.6)
    cols = zip(df["group"], df["variation"], df["reading"], df["no_effect"], strict=True)
    labels = [f"{g}: {v}" + (f" [{r}]" if r else "") + (" (no effect w/o aero)" if ne else "") for g, v, r, ne in cols]
    ax.set_yticks(y, labels, fontsize=7)
    groups = df["group"].to_numpy()
    for k in range(1, n):
        if groups[k] != groups[k - 1]:
            for a in (ax, ax2):
                a.axhline(y[k] + 0.5, color="0.85", lw=0.8)
    ax.set_xlabel("weave real part [1/s] (> 0: divergent)")
    ax2.set_xlabel("second roll peak / standard's [-]")
    ax.set_ylim(-0.7, n - 0.3)
    ax.legend(fontsize=7, loc="lower right")
    label = df.attrs.get("label")
    ax.set_title("Electra-Glide, Calspan variations: 80 mph, hands off, 100 lbf 2 Hz saddle pulse"
                 + (f"; {label}" if label else ""), fontsize=9)  # fmt: skip
    fig.tight_layout()
    fig.subplots_adjust(left=0.27)  # the longest labels
    return fig


def summary(df: pd.DataFrame) -> str:
    """One line per row: weave real part and T1/2 or T2 of the eigenvalue and each law.

    Parameters
    ----------
    df : pandas.DataFrame
        The table of :func:`run`.

    Returns
    -------
    str

    Examples
    --------
    >>> print(summary(run(only=["standard"], laws=["linear"])).splitlines()[1])  # doctest: +NORMALIZE_WHITESPACE
    standard 80 mph Re +0.3220 T2 2.2 s same | linear T2 2.2 s
    """

    def t(row: Any, p: str) -> str:
        h, d = row[f"{p}_t_half_s"], row[f"{p}_t_double_s"]
        return f"T1/2 {h:.1f} s" if np.isfinite(h) else (f"T2 {d:.1f} s" if np.isfinite(d) else "T n/a")

    laws = df.attrs.get("laws", TIME_LAWS)
    lines = []
    for _, r in df.iterrows():
        label = f"{r['group']:20s} {r['variation']:14s} {r['reading'][:24]:24s}"
        lines.append(f"{label} Re {r['eig_real_1_per_s']:+.4f} {t(r, 'eig'):10s} {r['eig_direction']:12s} | "
                     + "  ".join(f"{law} {t(r, law)}" for law in laws))  # fmt: skip
    return "\n".join(lines)
