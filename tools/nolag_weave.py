"""The Electra-Glide's weave with relaxed and with no-lag tyres (issue 17, item 1).

Usage::

    PYTHONPATH=python python3 tools/nolag_weave.py

Prints, for the bundled Electra-Glide with a rigid front (``Vehicle.load("electra_glide")
.model("rigid")``: its own tyres, sigma_alpha = 0.2286 m, and the same tyres with
``lag="none"``), the weave eigenvalue at 70, 80 and 87 mph (31.29, 35.76, 38.89 m/s), its
frequency, T_1/2 or T_2 (ln 2 / |Re|), and the weave's critical speeds (onset) between
0.1 and 60 m/s from the core's mode tracking (Brent-refined).
"""

from __future__ import annotations

import math

import numpy as np

from bikestab import Vehicle

MPH = 0.44704
SPEEDS = (31.29, 35.76, 38.89)


def main() -> None:
    veh = Vehicle.load("electra_glide")
    models = {
        "relaxation (sigma 0.2286 m)": veh.model("rigid"),
        "no lag": veh.with_tyre(veh.tyre.no_lag()).model("rigid"),
    }
    grid = np.concatenate([np.linspace(0.1, 60.0, 300), SPEEDS])
    for name, m in models.items():
        s = m.sweep(grid)
        weave = np.asarray(s.modes["weave"])[-len(SPEEDS):]
        print(f"{name}: states {', '.join(m.state_names)}")
        for v, z in zip(SPEEDS, weave, strict=True):
            re = float(z.real)
            t = f"T_2 = {math.log(2) / re:.3g} s" if re > 0 else f"T_1/2 = {math.log(2) / -re:.3g} s"
            print(f"  {v:6.2f} m/s ({v / MPH:4.1f} mph): weave {z.real:+.4f} {z.imag:+.4f}j 1/s, "
                  f"{z.imag / 2 / math.pi:.3f} Hz, {t}")  # fmt: skip
        for v, d in s.critical_speeds.get("weave", []):
            print(f"  weave {d} at {v:.4f} m/s ({v / MPH:.2f} mph)")


if __name__ == "__main__":
    main()
