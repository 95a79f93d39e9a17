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
    """Eigenvalue (upper half plane) of weave and wobble at each speed: ``{"weave": (n,),
    "wobble": (n,)}`` complex arrays (NaN where absent)."""
    speeds = np.asarray(speeds, dtype=float)
    # Labels from the modes layer (eigenvector composition at the fixed label speeds, and
    # continuity): the same whatever the speeds and range (tests/test_motorcycle.py).
    modes = model.sweep(speeds).modes
    nan = np.full(len(speeds), complex(np.nan, np.nan))
    return {k: np.asarray(modes[k]) if k in modes else nan for k in ("weave", "wobble")}


def mode_table(model: Extended, speeds: Any, variant: str) -> pd.DataFrame:
    """Long table: variant, v [m/s], v_mph, mode, real [1/s], freq_hz (damped), zeta
    (damping ratio -Re/|lambda|), t_half_s (ln2/-Re when decaying), t_double_s."""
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
    """The models compared: rigid front (primary) and the assumed twist compliance."""
    out = {"rigid front": veh.model("rigid")}
    if veh.compliance is not None:
        out["compliant front"] = veh.model("extended")
    return out


def saddle_pulse(model: Extended, v: float, saddle: tuple[float, float], t_end: float = 60.0) -> dict[str, Any]:
    """Response to one cycle of a 2 Hz, 100 lbf lateral force at the saddle at speed ``v``
    (constant speed, linear tyres, exact path): the roll metrics of DESIGN.md "Time domain"
    (``t_half`` or ``t_double`` [s], envelope ``exponent`` [1/s], ``frequency`` [Hz])."""
    from bikestab.sim import Disturbance

    res = model.simulate(
        t_end, 0.005, speed=float(v),
        disturbance=Disturbance.saddle_sine(SADDLE_FORCE_N, SADDLE_FORCE_HZ, point=saddle),
    )  # fmt: skip
    m = res.metrics("phi")
    return {"status": "done", "t_half": m.t_half, "t_double": m.t_double, "exponent": m.exponent,
            "frequency": m.frequency, "peaks": m.peaks}  # fmt: skip


def sign_sensitivity(speeds: Any) -> pd.DataFrame:
    """Weave and wobble with the opposite product-of-inertia convention (assumption A3 of
    :mod:`bikestab.calspan`), converted again from the bundled data sheet, rigid front."""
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
    """Rigid-front weave and wobble at ``speeds`` when one assumed input changes: the
    product-of-inertia sign (A3), relaxation length (A11), pneumatic trail (A10), the
    steering damper, and a twisting moment C_Mgamma the data does not give."""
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


def run(out: str | Path, name: str = "electra_glide", quick: bool = False) -> dict[str, pd.DataFrame]:
    """The study: CSV tables and a figure in ``out``; returns the tables."""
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
    from bikestab.plots import _pyplot
    from bikestab.studies.figures import plot_motorcycle

    plt = _pyplot()
    fig = plot_motorcycle(
        modes,
        {f"{m:g} mph": m * MPH for m in MARKS_MPH},
        data=data.dropna(subset=["freq_hz"]).assign(real=data.real.astype(float)),
        title=f"{name}: weave and wobble, extended model",
    )
    fig.savefig(out / "motorcycle_modes.png", dpi=130)
    plt.close(fig)
    return tables


def summary(tables: dict[str, pd.DataFrame]) -> str:
    """Model vs Calspan at the marked speeds."""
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
