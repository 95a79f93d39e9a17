"""Fuzz tests of the public entry points (profile ``ci`` or ``long``, see tests/conftest.py):
any input gives finite results or a ValueError/TypeError naming the argument."""

from __future__ import annotations

import math

import numpy as np
from fuzzing import NASTY, SPECIAL, SPEEDS, check
from hypothesis import given
from hypothesis import strategies as st

import bikestab as bs
from bikestab import PARAMETER_NAMES, Bicycle, Compliance, Extended, Tyre, Whipple

BIKE = Bicycle.benchmark()
WHIPPLE = Whipple(BIKE)
RIGID = Extended(BIKE, rigid_front=True)


@given(SPEEDS, st.sampled_from([None, 1, 2, 0, -1, 1.5, 2**63, True, "2"]))
def test_whipple_eigenvalues(speeds, threads) -> None:
    check(lambda: WHIPPLE.eigenvalues(speeds, threads=threads), ["speeds", "threads"])


@given(SPEEDS)
def test_extended_eigenvalues(speeds) -> None:
    check(lambda: RIGID.eigenvalues(speeds), ["speeds"])


@given(st.dictionaries(st.sampled_from(["c", "w", "lam", "mB", "rR"]), st.one_of(st.floats(0.01, 2.0), NASTY),
                       max_size=2), SPEEDS)  # fmt: skip
def test_batched_eigenvalues(bikes, speeds) -> None:
    bikes = {k: [v] for k, v in bikes.items()} or BIKE
    check(lambda: bs.eigenvalues(bikes, speeds), ["speeds", *PARAMETER_NAMES, "bike"])


@given(st.one_of(NASTY, st.from_regex(r"\A-?[0-9e.+-]{0,6}(:[0-9e.+-]{0,8}){0,3}\Z")))
def test_parse_speeds(spec) -> None:
    check(lambda: bs.parse_speeds(spec), ["speeds", "speed range"])


@given(NASTY, NASTY, st.one_of(NASTY, st.floats(0.01, 5.0)))
def test_speed_range(start, stop, step) -> None:
    check(lambda: bs.speed_range(start, stop, step), ["speed range", "speeds"])


@given(st.sampled_from(PARAMETER_NAMES + ("nope",)), st.one_of(NASTY, st.floats(-2.0, 2.0)))
def test_bicycle_replace(name, value) -> None:
    check(lambda: BIKE.replace(**{name: value}).values, [name, "unknown"])


@given(st.one_of(NASTY, st.sampled_from(["rear_frame", "front_frame"])), st.one_of(NASTY, st.floats(-5.0, 5.0)),
       st.one_of(NASTY, st.floats(-1.0, 1.0)), st.one_of(NASTY, st.just((0.1, 0.1, 0.1, 0.0)),
                                                          st.just({"box": (0.1, 0.2, 0.3)})))  # fmt: skip
def test_add_mass(body, m, x, inertia) -> None:
    check(lambda: BIKE.add_mass(body, m=m, x=x, z=-0.5, inertia=inertia).values,
          ["body", "m", "x", "inertia", "box", "mB", "mH", "IB", "IH", "mass", "frame"])  # fmt: skip


@given(st.sampled_from(["C_alpha", "C_gamma", "sigma_alpha", "k_beta", "c_beta", "h_beta"]),
       st.one_of(NASTY, st.floats(-1e7, 1e7)))  # fmt: skip
def test_tyre_and_compliance_replace(name, value) -> None:
    base = Compliance.nominal() if name.endswith("beta") else Tyre.nominal()
    check(lambda: base.replace(**{name: value}).to_dict(), [name])


@given(st.one_of(NASTY, st.floats(-1e4, 1e4)), st.one_of(NASTY, st.floats(-1e4, 1e4)),
       st.one_of(NASTY, st.floats(1e-9, 0.5)))  # fmt: skip
def test_indexes(v_min, v_max, rtol) -> None:
    if isinstance(v_min, float) and isinstance(v_max, float) and math.isfinite(v_max - v_min):
        v_max = v_min + min(abs(v_max - v_min), 30.0)  # keep each example cheap
    check(lambda: WHIPPLE.indexes(v_min, v_max, rtol).self_stability_range, ["v_min", "v_max", "rtol"])


@given(st.one_of(NASTY, st.floats(-100.0, 100.0)), st.one_of(NASTY, st.floats(-100.0, 200.0)))
def test_critical_speeds(v_min, v_max) -> None:
    check(lambda: WHIPPLE.critical_speeds(v_min, v_max).events, ["v_min", "v_max"])


@given(st.one_of(NASTY, st.floats(1e-3, 20.0)), st.one_of(NASTY, st.floats(1e-3, 1.0)), SPEEDS,
       st.sampled_from(["steer-impulse", "roll-impulse", "none", "bogus", None, 5]))  # fmt: skip
def test_simulate(t_end, dt, speed, disturbance) -> None:
    if isinstance(t_end, float) and isinstance(dt, float) and t_end / max(dt, 1e-300) > 2000:
        dt = t_end / 2000  # keep each example cheap
    check(lambda: bs.simulate(WHIPPLE, t_end, dt, speed=speed, disturbance=disturbance).frame.to_numpy(),
          ["t_end", "dt_out", "speed", "disturbance", "x0", "time"])  # fmt: skip


@given(st.one_of(NASTY, st.floats(-30.0, 30.0)), st.one_of(SPEEDS, st.lists(st.floats(0.0, 100.0), max_size=4)),
       st.sampled_from(["Tdelta", "Tphi", "bogus", 3]))  # fmt: skip
def test_frequency_response(v, freqs, inp) -> None:
    check(lambda: WHIPPLE.frequency_response(v, inp, "phi", freqs).response, ["v", "freqs", "input"])


@given(st.one_of(NASTY, st.sampled_from(["benchmark", "pista_rider", "electra_glide", "nope"])))
def test_vehicle_load(spec) -> None:
    check(lambda: bs.Vehicle.load(spec).describe(), ["vehicle", "bundled", "file", "parameter"])


@given(SPEEDS)
def test_sweep(speeds) -> None:
    if isinstance(speeds, list):
        speeds = speeds[:3]
    check(lambda: WHIPPLE.sweep(speeds).eigenvalues, ["speeds"])


def test_special_values_are_all_tried() -> None:
    assert len(SPECIAL) > 30 and any(isinstance(v, int) and v > 1e308 for v in SPECIAL if not isinstance(v, bool))
    assert np.isfinite(WHIPPLE.eigenvalues([5.0])).all()
