"""Motorcycle study: weave and wobble of the Harley-Davidson Electra-Glide (bundled vehicle
``electra_glide``, converted from the Calspan data by :mod:`bikestab.calspan`) with the
extended model, 20-45 m/s, marked at 70, 80 and 87 mph, compared with what the Calspan
study reports (Roland 1973, as recorded in ``bikestab/data/calspan/electra_glide.toml``).

Mode labels: the ``weave``/``wobble`` labels of the mode-tracking layer (``model.sweep``:
eigenvector composition at fixed label speeds, so they do not depend on the speeds or the
range asked for): weave = the low-frequency roll-steer pair born from two real roots at
6.1 m/s (1.5-1.95 Hz at 20-45 m/s), wobble = the steer pair (4.2-4.3 Hz there).

Time response (one cycle of a 2 Hz, 100 lbf lateral force at the saddle):
:func:`saddle_pulse` (``model.simulate``, linear tyres, exact path) at the marked speeds.

Every model is built from the vehicle by :meth:`Vehicle.model` (``"rigid"`` for the
primary model, ``"extended"`` for the assumed compliance) with its own tyres and damper.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from bikestab.extended import Extended
from bikestab.vehicle import Vehicle

MPH = 0.44704  # m/s
#: The speeds of the Calspan study [mph].
MARKS_MPH = (70.0, 80.0, 87.0)
#: What the Calspan study reports (hands off, standard configuration): mph -> real part of
#: the weave [1/s] from the halving/doubling times (ln 2 / t) and frequency [Hz] (None if
#: not given). 70 mph: "convergent" only (no number).
CALSPAN = {
    70.0: {"real": None, "freq_hz": None, "note": "convergent"},
    80.0: {
        "real": -math.log(2) / 21.3,
        "freq_hz": 2.0,
        "note": "roll amplitude halves after 21.3 s; steer leads roll ~110 deg",
    },
    87.0: {"real": math.log(2) / 28.2, "freq_hz": None, "note": "divergent, doubling time 28.2 s"},
}
CALSPAN_WOBBLE_HZ = 4.0
SADDLE_FORCE_N = 100 * 4.4482216  # 100 lbf
SADDLE_FORCE_HZ = 2.0


def label_weave_wobble(model: Extended, speeds: np.ndarray) -> dict[str, np.ndarray]:
    """Eigenvalue (upper half plane) of weave and wobble at each speed.

    The labels are those of the mode-tracking layer (``model.sweep``: eigenvector
    composition at fixed label speeds, then continuity), so they do not depend on the speeds
    or the range asked for.

    Parameters
    ----------
    model : Extended
        The motorcycle model (extended or rigid-front, Doria & Roa 2017,
        doi:10.1080/00423114.2017.1403032, with the vehicle's own tyres and damper).
    speeds : numpy.ndarray
        Forward speeds [m/s], shape ``(n,)``.

    Returns
    -------
    dict of str to numpy.ndarray
        ``{"weave": (n,), "wobble": (n,)}`` complex eigenvalues [1/s] (NaN where the mode is
        absent).

    Examples
    --------
    >>> import numpy as np
    >>> from bikestab import Vehicle
    >>> model = Vehicle.load("electra_glide").model("rigid")
    >>> lam = label_weave_wobble(model, np.array([30.0, 40.0]))
    >>> np.round(lam["weave"], 4).tolist()
    [(-0.0493+10.9093j), (0.4833+11.8708j)]
    >>> np.round(lam["wobble"], 4).tolist()
    [(-1.0085+26.4014j), (0.2223+26.7394j)]
    """
    speeds = np.asarray(speeds, dtype=float)
    # Labels from the modes layer (eigenvector composition at the fixed label speeds, and
    # continuity): the same whatever the speeds and range (tests/test_motorcycle.py).
    modes = model.sweep(speeds).modes
    nan = np.full(len(speeds), complex(np.nan, np.nan))
    return {k: np.asarray(modes[k]) if k in modes else nan for k in ("weave", "wobble")}


def mode_table(model: Extended, speeds: Any, variant: str) -> pd.DataFrame:
    """Long table of weave and wobble at ``speeds`` for one model variant.

    Parameters
    ----------
    model : Extended
        The motorcycle model.
    speeds : array_like
        Forward speeds [m/s], shape ``(n,)``.
    variant : str
        Label written in the ``variant`` column.

    Returns
    -------
    pandas.DataFrame
        ``2 n`` rows (weave first, then wobble):
        ``variant``, ``v`` [m/s], ``v_mph`` [mph], ``mode`` (``weave``, ``wobble``),
        ``real`` [1/s], ``freq_hz`` (damped frequency) [Hz], ``zeta`` (damping ratio
        ``-Re/|lambda|``) [-], ``t_half_s`` (``ln 2 / -Re`` when decaying, else inf) [s] and
        ``t_double_s`` (``ln 2 / Re`` when growing, else inf) [s].

    Examples
    --------
    >>> from bikestab import Vehicle
    >>> model = Vehicle.load("electra_glide").model("rigid")
    >>> df = mode_table(model, [30.0, 40.0], "rigid front")
    >>> for row in df[["mode", "v", "real", "freq_hz"]].round(4).values.tolist():
    ...     print(row)
    ['weave', 30.0, -0.0493, 1.7363]
    ['weave', 40.0, 0.4833, 1.8893]
    ['wobble', 30.0, -1.0085, 4.2019]
    ['wobble', 40.0, 0.2223, 4.2557]
    """
    speeds = np.asarray(speeds, dtype=float)
    rows = []
    for mode, lam in label_weave_wobble(model, speeds).items():
        for v, z in zip(speeds, lam, strict=True):
            re, im = float(z.real), float(z.imag)
            rows.append(
                {
                    "variant": variant,
                    "v": v,
                    "v_mph": v / MPH,
                    "mode": mode,
                    "real": re,
                    "freq_hz": im / (2 * np.pi),
                    "zeta": -re / abs(z) if np.isfinite(re) else np.nan,
                    "t_half_s": math.log(2) / -re if re < 0 else np.inf,
                    "t_double_s": math.log(2) / re if re > 0 else np.inf,
                }
            )
    return pd.DataFrame(rows)


def variants(veh: Vehicle) -> dict[str, Extended]:
    """The models compared: rigid front (primary) and, if the vehicle has one, the assumed
    twist compliance.

    Parameters
    ----------
    veh : Vehicle
        The motorcycle with its own tyres, damper and (optional) compliance.

    Returns
    -------
    dict of str to Extended
        ``"rigid front"`` -> ``veh.model("rigid")`` and, when ``veh.compliance`` is set,
        ``"compliant front"`` -> ``veh.model("extended")``.

    Examples
    --------
    >>> from bikestab import Vehicle
    >>> list(variants(Vehicle.load("electra_glide")))
    ['rigid front', 'compliant front']
    """
    out = {"rigid front": veh.model("rigid")}
    if veh.compliance is not None:
        out["compliant front"] = veh.model("extended")
    return out


def saddle_pulse(model: Extended, v: float, saddle: tuple[float, float], t_end: float = 60.0) -> dict[str, Any]:
    """Response to one cycle of a 2 Hz, 100 lbf lateral force at the saddle at speed ``v``.

    Constant speed, linear tyres, exact path (``model.simulate`` with
    :meth:`Disturbance.saddle_sine`, output every 0.005 s); the metrics of DESIGN.md "Time
    domain" of the weave in the roll angle, from :meth:`Response.metrics` (``mode="weave"``:
    at high speed an unstable capsize can outgrow it).

    Parameters
    ----------
    model : Extended
        The motorcycle model.
    v : float
        Forward speed [m/s].
    saddle : tuple of (float, float)
        Point of the force ``(x, z)`` in benchmark axes [m] (z < 0 above the ground).
    t_end : float, default 60.0
        Simulated time [s].

    Returns
    -------
    dict of str to Any
        ``status`` (``"done"``), ``t_half`` or ``t_double`` (the other NaN) [s], envelope
        ``exponent`` [1/s], ``frequency`` [Hz] and the number of roll ``peaks``.

    Examples
    --------
    >>> from bikestab import Vehicle
    >>> veh = Vehicle.load("electra_glide")
    >>> r = saddle_pulse(veh.model("rigid"), 80 * MPH, veh.saddle, t_end=10.0)
    >>> r["status"], round(r["frequency"], 3), round(r["exponent"], 3)  # [Hz], [1/s]: weave grows
    ('done', 1.832, 0.322)
    """
    from bikestab.sim import Disturbance

    res = model.simulate(
        t_end, 0.005, speed=float(v),
        disturbance=Disturbance.saddle_sine(SADDLE_FORCE_N, SADDLE_FORCE_HZ, point=saddle),
    )  # fmt: skip
    m = res.metrics("phi", mode="weave")  # the weave in the roll (a growing capsize may dominate it)
    return {"status": "done", "t_half": m.t_half, "t_double": m.t_double, "exponent": m.exponent,
            "frequency": m.frequency, "peaks": m.peaks}  # fmt: skip


def sign_sensitivity(speeds: Any) -> pd.DataFrame:
    """Weave and wobble with the opposite product-of-inertia convention (assumption A3 of
    :mod:`bikestab.calspan`), converted again from the bundled data sheet, rigid front.

    Parameters
    ----------
    speeds : array_like
        Forward speeds [m/s], shape ``(n,)``.

    Returns
    -------
    pandas.DataFrame
        The :func:`mode_table` (variant ``"rigid front, products flipped"``, ``2 n`` rows):
        ``variant``, ``v`` [m/s], ``v_mph`` [mph], ``mode`` (``weave``, ``wobble``),
        ``real`` [1/s], ``freq_hz`` (damped frequency) [Hz], ``zeta`` (damping ratio
        ``-Re/|lambda|``) [-], ``t_half_s`` (``ln 2 / -Re`` when decaying, else inf) [s] and
        ``t_double_s`` (``ln 2 / Re`` when growing, else inf) [s].

    Examples
    --------
    >>> df = sign_sensitivity([35.0])
    >>> df[["mode", "real"]].round(4).values.tolist()  # [1/s]
    [['weave', 0.5083], ['wobble', -0.3054]]
    """
    from bikestab import calspan
    from bikestab.bicycle import Bicycle
    from bikestab.tyres import Tyre

    conv = calspan.convert(calspan.load_sheet(), product_sign=+1.0)
    model = Extended(
        Bicycle(conv["bike"], name="electra_glide_flipped"),
        tyre=Tyre.from_dict(conv["tyre"]),
        rigid_front=True,
        c_delta=conv["c_delta"],
    )
    return mode_table(model, speeds, "rigid front, products flipped")


def sensitivity(veh: Vehicle, speeds: Any) -> pd.DataFrame:
    """Rigid-front weave and wobble at ``speeds`` when one assumed input changes.

    The cases: as converted, relaxation length ``sigma_alpha`` 0.15 and 0.10 m (A11),
    pneumatic trail 0 and 0.05 m (A10), no steering damper, a twisting moment
    ``C_Mgamma`` = 0.02 m/rad the data does not give, and the product-of-inertia sign (A3,
    :func:`sign_sensitivity`) - the assumptions of :mod:`bikestab.calspan`.

    Parameters
    ----------
    veh : Vehicle
        The motorcycle (its tyre is changed on both wheels).
    speeds : array_like
        Forward speeds [m/s], shape ``(n,)``.

    Returns
    -------
    pandas.DataFrame
        The :func:`mode_table` of every case, ``16 n`` rows, the case in ``variant``:
        ``variant``, ``v`` [m/s], ``v_mph`` [mph], ``mode`` (``weave``, ``wobble``),
        ``real`` [1/s], ``freq_hz`` (damped frequency) [Hz], ``zeta`` (damping ratio
        ``-Re/|lambda|``) [-], ``t_half_s`` (``ln 2 / -Re`` when decaying, else inf) [s] and
        ``t_double_s`` (``ln 2 / Re`` when growing, else inf) [s].

    Examples
    --------
    >>> from bikestab import Vehicle
    >>> df = sensitivity(Vehicle.load("electra_glide"), [35.0])
    >>> df[df["variant"] == "no steering damper"][["mode", "real"]].round(4).values.tolist()  # [1/s]
    [['weave', 0.1356], ['wobble', 0.8349]]
    """
    t = veh.tyre

    def tyre(**change: float) -> Any:
        return veh.with_tyre(t.replace(**change)).model("rigid")

    cases = {
        "as converted": veh.model("rigid"),
        "sigma_alpha 0.15 m": tyre(sigma_alpha=0.15),
        "sigma_alpha 0.10 m": tyre(sigma_alpha=0.10),
        "pneumatic trail 0": tyre(C_Malpha=0.0),
        "pneumatic trail 0.05 m": tyre(C_Malpha=0.05 * t.C_alpha),
        "no steering damper": veh.with_c_delta(0.0).model("rigid"),
        "C_Mgamma 0.02 m/rad": tyre(C_Mgamma=0.02),
    }
    frames = [mode_table(m, speeds, k) for k, m in cases.items()]
    try:
        frames.append(sign_sensitivity(speeds))
    except (RuntimeError, OSError):  # installed without the source tree
        pass
    return pd.concat(frames, ignore_index=True)


def run(out: str | Path, name: str | Path | Vehicle = "electra_glide", quick: bool = False) -> dict[str, pd.DataFrame]:
    """The motorcycle study: CSV tables and a figure in ``out``; returns the tables.

    Weave and wobble of every :func:`variants` model at 20-45 m/s and at the Calspan speeds
    :data:`MARKS_MPH`, what the Calspan study reports (Roland 1973), the sensitivity to the
    assumptions and the saddle-pulse responses. Needs matplotlib.

    Parameters
    ----------
    out : str or pathlib.Path
        Output directory, created if missing: ``motorcycle_{modes,marks,calspan,sensitivity,
        saddle_pulse}.csv`` and ``motorcycle_modes.png``.
    name : str, pathlib.Path or Vehicle, default "electra_glide"
        Bundled vehicle name or vehicle file (:meth:`Vehicle.load`), or a vehicle (one
        loaded with its own inertia rule, ``Vehicle.load(file, strict=...)``).
    quick : bool, default False
        26 speeds instead of 251 (for tests).

    Returns
    -------
    dict of str to pandas.DataFrame
        ``modes`` and ``marks`` (:func:`mode_table` columns), ``calspan`` (``v_mph``, ``v``,
        ``mode``, ``real`` [1/s], ``freq_hz`` [Hz], ``note``), ``sensitivity``
        (:func:`sensitivity` at the marks) and ``saddle_pulse`` (``variant``, ``v``,
        ``v_mph`` and the keys of :func:`saddle_pulse`).

    Examples
    --------
    The quick run takes about a second (simulations and a figure), so it is not run here:

    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as tmp:  # doctest: +SKIP
    ...     tables = run(tmp, quick=True)
    >>> [df.shape for df in tables.values()]  # doctest: +SKIP
    [(104, 9), (12, 9), (4, 6), (48, 9), (6, 9)]
    """
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    veh = Vehicle.load(name)
    speeds = np.linspace(20.0, 45.0, 26 if quick else 251)
    marks = np.array([m * MPH for m in MARKS_MPH])
    models = variants(veh)
    modes = pd.concat([mode_table(m, speeds, k) for k, m in models.items()], ignore_index=True)
    at_marks = pd.concat([mode_table(m, marks, k) for k, m in models.items()], ignore_index=True)
    rows = []
    for mph, d in CALSPAN.items():
        rows.append(
            {
                "v_mph": mph,
                "v": mph * MPH,
                "mode": "weave",
                "real": d["real"],
                "freq_hz": d["freq_hz"],
                "note": d["note"],
            }
        )
    rows.append(
        {
            "v_mph": 80.0,
            "v": 80 * MPH,
            "mode": "wobble",
            "real": None,
            "freq_hz": CALSPAN_WOBBLE_HZ,
            "note": "wobble near 4 Hz mentioned",
        }
    )
    data = pd.DataFrame(rows)
    pulses = []
    saddle = veh.saddle or (0.4 * veh.bike["w"], -1.0)
    for k, m in models.items():
        for v in marks:
            r = saddle_pulse(m, float(v), saddle)
            pulses.append({"variant": k, "v": v, "v_mph": v / MPH, **r})
    tables = {
        "modes": modes,
        "marks": at_marks,
        "calspan": data,
        "sensitivity": sensitivity(veh, marks),
        "saddle_pulse": pd.DataFrame(pulses),
    }
    for key, df in tables.items():
        df.to_csv(out / f"motorcycle_{key}.csv", index=False)
    from bikestab._mpl import save_png
    from bikestab.plots import _pyplot
    from bikestab.studies.figures import plot_motorcycle

    plt = _pyplot()
    fig = plot_motorcycle(
        modes,
        {f"{m:g} mph": m * MPH for m in MARKS_MPH},
        data=data.dropna(subset=["freq_hz"]).assign(real=data.real.astype(float)),
        title=f"{veh.bike.name}: weave and wobble, extended model",
    )
    save_png(fig, out / "motorcycle_modes.png", dpi=130)
    plt.close(fig)
    return tables


def summary(tables: dict[str, pd.DataFrame]) -> str:
    """Model vs Calspan at the marked speeds, one line per (variant, speed, mode).

    Parameters
    ----------
    tables : dict of str to pandas.DataFrame
        The tables of :func:`run`; reads ``marks`` (:func:`mode_table` columns) and
        ``calspan`` (``v_mph``, ``mode``, ``note``).

    Returns
    -------
    str
        Per row of ``marks``: frequency [Hz], real part [1/s], damping ratio and the halving
        (T1/2) or doubling (T2) time [s]; then one line per Calspan observation.

    Examples
    --------
    >>> import pandas as pd
    >>> from bikestab import Vehicle
    >>> model = Vehicle.load("electra_glide").model("rigid")
    >>> tables = {"marks": mode_table(model, [80 * MPH], "rigid front"),
    ...           "calspan": pd.DataFrame([{"v_mph": 80.0, "mode": "weave", "note": CALSPAN[80.0]["note"]}])}
    >>> print(summary(tables))
    rigid front       80.0 mph weave   1.832 Hz  Re +0.3220 1/s  zeta -0.0280  T2 2.2 s
    rigid front       80.0 mph wobble  4.227 Hz  Re -0.2611 1/s  zeta +0.0098  T1/2 2.7 s
    Calspan           80.0 mph weave  roll amplitude halves after 21.3 s; steer leads roll ~110 deg
    """
    lines = []
    for r in tables["marks"].itertuples():
        th = f"T1/2 {r.t_half_s:.1f} s" if r.real < 0 else f"T2 {r.t_double_s:.1f} s"
        lines.append(
            f"{r.variant:16s} {r.v_mph:5.1f} mph {r.mode:6s} {r.freq_hz:6.3f} Hz  "
            f"Re {r.real:+.4f} 1/s  zeta {r.zeta:+.4f}  {th}"
        )
    for r in tables["calspan"].itertuples():
        lines.append(f"Calspan          {r.v_mph:5.1f} mph {r.mode:6s} {r.note}")
    return "\n".join(lines)
