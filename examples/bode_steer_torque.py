"""Bode plot: steer torque to roll and steer angle.

``bikestab.plots.bode`` draws the magnitude (dB re 1 rad/(N m)) and phase (deg) of the
frequency response ``G(i 2 pi f) = e_out^T (i 2 pi f I - A(v))^-1 B e_in`` of the
benchmark bicycle's Whipple model (``model.frequency_response``, computed in the Rust core)
at 2, 4.5 (just above the weave speed, 4.29 m/s), 6 and 10 m/s: at 4.5 m/s the lightly
damped weave shows as a resonance near its frequency, 0.6 Hz.
"""

from __future__ import annotations

import sys

import bikestab
from bikestab import plots


def main(out: str = "bode_steer_torque.png") -> None:
    fig = plots.bode(bikestab.Bicycle.benchmark(), [2.0, 4.5, 6.0, 10.0])
    fig.savefig(out, dpi=120)


if __name__ == "__main__":
    main(*sys.argv[1:])
