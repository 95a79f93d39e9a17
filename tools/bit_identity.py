"""Bit-identity of existing models between two builds of bikestab.

Usage (run once per build, then compare)::

    PYTHONPATH=/path/to/old/python python3 tools/bit_identity.py dump old.npz
    PYTHONPATH=python python3 tools/bit_identity.py dump new.npz
    python3 tools/bit_identity.py compare old.npz new.npz

Dumps, for the bundled benchmark, electra_glide and pista_rider in the whipple, extended and
rigid kinds: eigenvalues and tracked sweeps at 0-30 m/s, the self-stability indexes over
0-25 m/s, and linear, saturating and speed-ramp responses; the electra_glide with no-lag tyres, with
aerodynamics and with both (extended and rigid kinds); ``compare`` checks every array
byte for byte (``==`` on the bits, not a tolerance).
"""

from __future__ import annotations

import sys

import numpy as np


def dump(path: str) -> None:
    from bikestab import Vehicle
    from bikestab.sim import simulate

    out: dict[str, np.ndarray] = {}
    for name in ("benchmark", "electra_glide", "pista_rider"):
        veh = Vehicle.load(name)
        for kind in ("whipple", "extended", "rigid"):
            m = veh.model(kind)
            v = np.linspace(0.0, 30.0, 61)
            out[f"{name}-{kind}-ev"] = m.eigenvalues(v)
            out[f"{name}-{kind}-sweep"] = np.asarray(m.sweep(v).eigenvalues)
            ix = m.indexes(0.0, 25.0)
            out[f"{name}-{kind}-ix"] = np.array([ix.self_stability_range, ix.self_stability_area])
            out[f"{name}-{kind}-sim"] = simulate(m, 2.0, 0.01, speed=6.0).frame.to_numpy()
            if kind != "whipple":
                r = simulate(m, 2.0, 0.01, speed=6.0, tyres="saturating", disturbance="saddle-sine")
                out[f"{name}-{kind}-sat"] = r.frame.to_numpy()
                r = simulate(m, 2.0, 0.01, speed=([0.0, 2.0], [3.0, 8.0]))
                out[f"{name}-{kind}-ramp"] = r.frame.to_numpy()
    # the model options: no-lag tyres, aerodynamics, both (the Calspan-like model)
    from bikestab import calspan

    eg = Vehicle.load("electra_glide")
    nolag = eg.replace(front_tyre=eg.front_tyre.no_lag(), rear_tyre=eg.rear_tyre.no_lag())
    for label, veh in (("nolag", nolag), ("aero", eg.with_aero(calspan.electra_glide_aero())),
                       ("nolag_aero", nolag.with_aero(calspan.electra_glide_aero()))):
        for kind in ("extended", "rigid"):
            m = veh.model(kind)
            v = np.linspace(1.0, 40.0, 40)
            out[f"eg_{label}-{kind}-ev"] = m.eigenvalues(v)
            out[f"eg_{label}-{kind}-sweep"] = np.asarray(m.sweep(v).eigenvalues)
            ix = m.indexes(1.0, 40.0)
            out[f"eg_{label}-{kind}-ix"] = np.array([ix.self_stability_range, ix.self_stability_area])
            out[f"eg_{label}-{kind}-sim"] = simulate(m, 2.0, 0.01, speed=30.0).frame.to_numpy()
            r = simulate(m, 2.0, 0.01, speed=30.0, tyres="saturating", disturbance="saddle-sine")
            out[f"eg_{label}-{kind}-sat"] = r.frame.to_numpy()
    np.savez(path, **out)
    print(f"{len(out)} arrays -> {path}")


def compare(a_path: str, b_path: str) -> int:
    a, b = np.load(a_path), np.load(b_path)
    bad = [k for k in a.files if k not in b.files or a[k].shape != b[k].shape or a[k].tobytes() != b[k].tobytes()]
    print(f"{len(a.files)} arrays, {len(bad)} differ{': ' + ', '.join(bad) if bad else ''}")
    return 1 if bad else 0


if __name__ == "__main__":
    if sys.argv[1:2] == ["dump"]:
        dump(sys.argv[2])
    else:
        sys.exit(compare(sys.argv[2], sys.argv[3]))
