"""Steer-impulse responses of the pista_rider bicycle at 13 m/s (nominal tyres), rigid and
compliant front, linear and saturating tyres, plus a spectrogram on a 10 -> 20 m/s ramp.

Run from the repository root::

    python examples/time_responses.py [GALLERY.png]   # writes docs/figures/sim_*.png, prints the table

The table in docs/time_domain.md is this script's output.
"""

from __future__ import annotations

import sys
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

import bikestab as bs

OUT = Path(__file__).resolve().parents[1] / "docs" / "figures"
SPEED = 13.0
IMPULSE = bs.Disturbance.steer_impulse(0.5)  # 0.5 N m s at t = 0


def fmt(x: float, digits: int = 3) -> str:
    return "NaN" if not np.isfinite(x) else f"{x:.{digits}f}"


def mode(ev: np.ndarray, lo_hz: float, hi_hz: float) -> complex:
    """Least-damped oscillatory eigenvalue with frequency in [lo_hz, hi_hz]."""
    sel = ev[(ev.imag / (2 * np.pi) > lo_hz) & (ev.imag / (2 * np.pi) < hi_hz)]
    return complex(sel[np.argmax(sel.real)]) if len(sel) else complex("nan")


def main() -> None:
    OUT.mkdir(parents=True, exist_ok=True)
    bike = bs.Bicycle.named("pista_rider")
    print(
        "| front | tyres | state | mode | frequency [Hz] | exponent [1/s] | T_1/2 [s] | T_2 [s] | peaks "
        "| max roll [deg] | max steer [deg] |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    eig_lines = []
    for rigid in (True, False):
        model = bs.Extended(bike, rigid_front=rigid)
        ev = model.eigenvalues([SPEED])[0]
        weave, wobble = mode(ev, 0.1, 3.0), mode(ev, 3.0, 20.0)
        front = "rigid" if rigid else "compliant"
        eig_lines.append(
            f"{front}: weave {weave.real:.3f} +- {weave.imag:.3f}i 1/s ({weave.imag / 2 / np.pi:.3f} Hz)"
            + (
                ""
                if rigid
                else f", wobble {wobble.real:.3f} +- {wobble.imag:.3f}i 1/s ({wobble.imag / 2 / np.pi:.3f} Hz)"
            )
        )
        for tyres in ("linear", "saturating"):
            r = model.simulate(10.0, 0.001, speed=SPEED, disturbance=IMPULSE, tyres=tyres)
            f = r.frame
            for state in ("phi",) if rigid else ("phi", "delta"):
                m = r.metrics(state)
                print(
                    f"| {front} | {tyres} | {state} | {m.mode or 'raw signal'} | {fmt(m.frequency)} | "
                    f"{fmt(m.exponent)} | "
                    f"{fmt(m.t_half)} | {fmt(m.t_double)} | {m.peaks} | "
                    f"{np.degrees(f.phi.abs().max()):.2f} | {np.degrees(f.delta.abs().max()):.2f} |"
                )
            fig = r.plot()
            name = OUT / f"sim_steer_impulse_{front}_{tyres}.png"
            fig.savefig(name, dpi=120)
            plt.close(fig)
    print()
    for line in eig_lines:
        print(f"- eigenvalues at {SPEED} m/s, {line}")
    # wobble frequency over a speed ramp (compliant front, linear tyres)
    model = bs.Extended(bike)
    r = model.simulate(40.0, 0.002, speed=([0.0, 40.0], [10.0, 20.0]), disturbance="steer-pulse", rtol=1e-6, atol=1e-9)
    sp = r.spectrogram("delta", window_s=2.0)
    fig = r.plot_spectrogram("delta", window_s=2.0)
    fig.axes[0].set_ylim(0.0, 20.0)
    fig.savefig(OUT / "sim_ramp_spectrogram.png", dpi=120)
    if len(sys.argv) > 1:  # the docs gallery passes the path of its figure
        fig.savefig(sys.argv[1], dpi=120)
    plt.close(fig)
    dom = sp.dominant_frequency()
    v = np.interp(sp.times, [0.0, 40.0], [10.0, 20.0])
    print(
        f"- ramp 10 -> 20 m/s in 40 s: dominant steer frequency {dom[0]:.2f} Hz at {v[0]:.1f} m/s, "
        f"{dom[len(dom) // 2]:.2f} Hz at {v[len(v) // 2]:.1f} m/s, {dom[-1]:.2f} Hz at {v[-1]:.1f} m/s "
        f"(bin {sp.frequencies[1]:.2f} Hz)"
    )


if __name__ == "__main__":
    main()
