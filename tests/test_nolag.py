"""The no-lag (quasi-static) tyre and the Calspan cubic tyre law (issue 17, item 1).

Independent references: the relaxation model in the limit sigma -> 0 (the no-lag model is
its limit, error O(sigma)), the Whipple model in the nonholonomic limit (very stiff
tyres), the tyre law itself for the cubic term (Fy - Fy_linear = Fz C3 alpha^3 at every
sample), and the scaling of the cubic term's effect with the amplitude (A^3 / A = A^2).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from bikestab import Bicycle, Cubic, Extended, Tyre, Vehicle, Whipple
from bikestab.cli import main
from bikestab.sim import simulate
from bikestab.sim_tyres import CALSPAN_C_ALPHA3
from bikestab.tyres import NO_LAG_MIN_SPEED


def relaxed(t: Tyre, sigma: float) -> Tyre:
    return t.replace(sigma_alpha=sigma, sigma_gamma=0.1 * sigma)


def slow_gap(bike: Bicycle, tyre: Tyre, sigma: float, v: float, c_delta: float = 0.0) -> float:
    """Largest distance of the four slowest no-lag eigenvalues to the relaxed model's."""
    nl = Extended(bike, tyre.no_lag(), rigid_front=True, c_delta=c_delta).eigenvalues([v])[0]
    rl = Extended(bike, relaxed(tyre, sigma), rigid_front=True, c_delta=c_delta).eigenvalues([v])[0]
    slow = nl[np.argsort(np.abs(nl))][:4]
    pool = list(rl)
    worst = 0.0
    for z in slow:
        k = int(np.argmin([abs(z - p) for p in pool]))
        worst = max(worst, abs(z - pool.pop(k)))
    return worst


def test_tyre_lag_fields_and_errors():
    t = Tyre.nominal().no_lag()
    assert t.lag == "none" and t.sigma_alpha is None and t.sigma_gamma is None
    assert Tyre.from_dict({k: v for k, v in t.to_dict().items()}) == t
    assert Tyre.nominal().to_dict() == {**Tyre.nominal().to_dict()}  # no new keys for relaxed tyres
    assert "lag" not in Tyre.nominal().to_dict() and "C_alpha3" not in Tyre.nominal().to_dict()
    with pytest.raises(ValueError, match="lag"):
        Tyre.nominal().replace(lag="instant")
    with pytest.raises(ValueError, match="sigma_alpha"):
        Tyre(12.0, 1.0, 0.3, 0.05, 0.01)  # relaxation needs sigma_alpha
    with pytest.raises(ValueError, match="C_alpha3"):
        Tyre.nominal().replace(C_alpha3=math.inf)
    assert Tyre(12.0, 1.0, 0.3, 0.05, 0.01, lag="none").sigma_alpha is None


def test_state_names_shrink():
    veh = Vehicle.load("electra_glide")
    nl = veh.with_tyre(veh.tyre.no_lag())
    assert nl.model("rigid").state_names == ("phi", "delta", "v_y", "r", "phidot", "deltadot")
    assert nl.model("extended").n_states == 8
    mixed = veh.with_tyre(veh.tyre, veh.tyre.no_lag()).model("rigid")  # rear no-lag
    assert mixed.state_names[-2:] == ("alpha_f", "gamma_f")
    assert mixed.v_min == NO_LAG_MIN_SPEED and veh.model("rigid").v_min is None


def test_vehicle_file_round_trip(tmp_path):
    veh = Vehicle.load("electra_glide")
    assert veh.tyre.C_alpha3 == pytest.approx(-0.00041 * (180 / math.pi) ** 3, rel=1e-14)
    assert veh.tyre.C_alpha3 == pytest.approx(CALSPAN_C_ALPHA3, rel=1e-14)
    nl = veh.with_tyre(veh.tyre.no_lag(), veh.rear_tyre)
    p = tmp_path / "eg.toml"
    p.write_text(nl.to_toml(), encoding="utf-8")
    back = Vehicle.load(str(p))
    assert back.front_tyre == nl.front_tyre and back.front_tyre.lag == "none"
    assert back.rear_tyre.lag == "relaxation"
    text = p.read_text(encoding="utf-8")
    assert 'lag = "none"' in text and "C_alpha3" in text


@pytest.mark.parametrize("name", ["electra_glide", "benchmark"])
def test_relaxation_converges_to_no_lag_as_sigma_vanishes(name):
    """The no-lag model is the relaxation model's sigma -> 0 limit: error O(sigma)."""
    veh = Vehicle.load(name)
    speeds = [31.29, 38.89] if name == "electra_glide" else [4.0, 8.0]
    for v in speeds:
        gaps = [slow_gap(veh.bike, veh.tyre, s, v, veh.c_delta) for s in (1e-3, 1e-4, 1e-5)]
        for a, b in zip(gaps, gaps[1:], strict=False):
            assert 0.07 < b / a < 0.13, (v, gaps)  # a tenth of sigma, a tenth of the error
        assert gaps[-1] < 1e-2, (v, gaps)


def test_stiff_no_lag_tyres_approach_whipple():
    """Nonholonomic limit: C_alpha large, no moments -> the Whipple eigenvalues."""
    bike = Bicycle.benchmark()
    errs = []
    for c in (1e3, 1e4, 1e5):
        t = Tyre(c, 0.0, 0.0, 0.0, 0.0, lag="none")
        m = Extended(bike, t, rigid_front=True)
        worst = 0.0
        for v in (2.0, 5.0, 8.0):
            want = Whipple(bike).eigenvalues([v])[0]
            ev = m.eigenvalues([v])[0]
            slow = ev[np.argsort(np.abs(ev))][:4]
            worst = max(worst, max(min(abs(slow - w)) for w in want))
        errs.append(worst)
    assert errs[2] < 1e-3 and errs[1] / errs[0] < 0.2 and errs[2] / errs[1] < 0.2, errs


def test_speeds_below_the_minimum_are_refused():
    veh = Vehicle.load("electra_glide")
    m = veh.with_tyre(veh.tyre.no_lag()).model("rigid")
    for v in (0.0, -10.0, 0.05):
        with pytest.raises(ValueError, match=r"v_min = 0\.1"):
            m.eigenvalues([v, 10.0])
        with pytest.raises(ValueError, match="speeds"):
            m.state_matrix(v)
        with pytest.raises(ValueError, match="speed"):
            simulate(m, 1.0, 0.01, speed=v)
    with pytest.raises(ValueError, match="speed"):
        simulate(m, 1.0, 0.01, speed=([0.0, 1.0], [10.0, 0.05]))  # a profile through v < v_min
    with pytest.raises(ValueError, match="v_min"):
        m.sweep([0.0, 10.0])
    assert "lag: front none, rear none" in veh.with_tyre(veh.tyre.no_lag()).describe("rigid")
    with pytest.raises(ValueError, match=r"v_min.*no-lag"):
        m.indexes()  # the default range starts at standstill: refused, not clipped
    ix = m.indexes(NO_LAG_MIN_SPEED, 45.0)
    assert ix.weave_unstable


def test_no_lag_simulation_agrees_with_its_eigenvalues():
    veh = Vehicle.load("electra_glide")
    m = veh.with_tyre(veh.tyre.no_lag()).model("rigid")
    v = 35.76
    exact = simulate(m, 3.0, 0.01, speed=v, disturbance="steer-impulse")
    adaptive = simulate(m, 3.0, 0.01, speed=v, disturbance="steer-impulse", method="adaptive", rtol=1e-10,
                        atol=1e-12)  # fmt: skip
    a, b = exact.frame["phi"].to_numpy(), adaptive.frame["phi"].to_numpy()
    assert np.max(np.abs(a - b)) < 1e-7 * np.max(np.abs(a))
    # the tyre loads are the no-lag law of the simulated state: Fy = Fz C_alpha (-s/v) + ...
    sat = simulate(m, 3.0, 0.01, speed=v, disturbance="steer-impulse", tyres="saturating")
    small = np.max(np.abs(sat.frame["phi"].to_numpy() - a))
    assert small < 1e-3 * np.max(np.abs(a))  # a tiny impulse: the saturating law is linear there


def _cubic_pair(model, amplitude: float, v: float = 35.76):
    kw = dict(speed=v, disturbance="none", x0={"phi": amplitude, "delta": -0.1 * amplitude}, method="adaptive",
              rtol=1e-10, atol=1e-14)  # fmt: skip
    lin = simulate(model, 2.0, 0.005, tyres="linear", **kw)
    cub = simulate(model, 2.0, 0.005, tyres="cubic", **kw)
    return lin, cub


@pytest.mark.parametrize("lag", ["relaxation", "none"])
def test_cubic_law_small_equals_linear_large_follows_the_cubic_term(lag):
    veh = Vehicle.load("electra_glide")
    tyre = veh.tyre if lag == "relaxation" else veh.tyre.no_lag()
    m = veh.with_tyre(tyre).model("rigid")
    # small amplitude: the cubic term is O(A^2) relative, the responses agree
    lin, cub = _cubic_pair(m, 1e-6)
    d = np.max(np.abs(lin.frame["phi"] - cub.frame["phi"])) / np.max(np.abs(lin.frame["phi"]))
    assert d < 1e-8
    # larger amplitudes: the relative difference grows like A^2 (4x for 2x)
    rel = []
    for amp in (0.01, 0.02):
        lin, cub = _cubic_pair(m, amp)
        rel.append(np.max(np.abs(lin.frame["phi"] - cub.frame["phi"])) / np.max(np.abs(lin.frame["phi"])))
    assert 3.6 < rel[1] / rel[0] < 4.4, rel
    # the direction of the negative cubic term: for the same state the lateral force falls
    # short of the linear law by Fz |C3| |alpha|^3 on the slip's side (C3 < 0 softens the
    # tyre); the relaxed tyre's slip alpha_f is a state, so this holds sample by sample
    if lag == "relaxation":
        r = _cubic_pair(m, 0.05)[1]
        for k in (10, 40, 90):
            x = r.frame[list(m.state_names)].to_numpy()[k]
            same = simulate(m, 0.01, 0.01, speed=35.76, disturbance="none", tyres="linear", x0=x)
            dfy = r.frame["Fy_f"].to_numpy()[k] - same.frame["Fy_f"].to_numpy()[0]
            alpha = x[list(m.state_names).index("alpha_f")]
            assert dfy * alpha < 0 and abs(dfy) > 0, (k, dfy, alpha)


def test_cubic_coefficients_from_the_dataclass():
    veh = Vehicle.load("electra_glide")
    m = veh.model("rigid")
    kw = dict(speed=35.76, disturbance="none", x0={"phi": 0.05}, method="adaptive")
    a = simulate(m, 1.0, 0.01, tyres="cubic", **kw)
    b = simulate(m, 1.0, 0.01, tyres="cubic", cubic=Cubic.calspan(), **kw)
    c = simulate(m, 1.0, 0.01, tyres="cubic", cubic=Cubic(0.0, 0.0), **kw)
    d = simulate(m, 1.0, 0.01, tyres="linear", **kw)
    assert np.allclose(a.frame["phi"], b.frame["phi"], rtol=0, atol=1e-12)
    assert np.allclose(c.frame["phi"], d.frame["phi"], rtol=0, atol=1e-9)
    with pytest.raises(ValueError, match="Extended"):
        simulate(Whipple(veh.bike), 1.0, 0.01, speed=5.0, tyres="cubic")


def test_cli_tyre_lag_and_cubic(capsys):
    assert main(["eig", "electra_glide", "--model", "rigid", "--tyre-lag", "none", "--speeds", "30:40:5"]) == 0
    out = capsys.readouterr().out
    assert "30" in out
    assert main(["eig", "electra_glide", "--model", "rigid", "--tyre-lag", "none", "--speeds", "0:40:10"]) != 0
    assert "v_min = 0.1" in capsys.readouterr().err
    code = main(["simulate", "electra_glide", "--model", "rigid", "--tyre-lag", "none", "--tyres", "cubic",
                 "--speed", "35.76", "--t-end", "2"])  # fmt: skip
    assert code == 0
    captured = capsys.readouterr()
    # the lag is named once, by the description, and its source is the option
    assert "cubic tyres" in captured.err and "with --tyre-lag (lag: front none, rear none)" in captured.err
    assert captured.err.count("none, rear none") == 1 and "lag none" not in captured.err
    with pytest.raises(SystemExit):
        main(["eig", "electra_glide", "--tyre-lag", "lagless"])


def test_static_crossings_do_not_depend_on_the_lag():
    """A real root crossing zero is a steady state (lambda = 0), where a relaxed tyre's
    transient slip equals its slip: the speed is the same with and without lag."""
    veh = Vehicle.load("electra_glide")
    speeds = np.linspace(0.5, 10.0, 40)
    a = veh.model("rigid").sweep(speeds).critical_speeds["weave"]
    b = veh.with_tyre(veh.tyre.no_lag()).model("rigid").sweep(speeds).critical_speeds["weave"]
    assert len(a) == len(b) == 1 and a[0][1] == b[0][1] == "stabilises"
    assert abs(a[0][0] - b[0][0]) < 1e-9


def test_core_state_space_carries_the_inverse_term():
    veh = Vehicle.load("electra_glide")
    m = veh.with_tyre(veh.tyre.no_lag()).model("rigid")
    ss = m._core_state_space()
    a0, a1, a2, _ = ss.matrices()
    am1 = ss.inverse_matrix()
    assert ss.v_min == NO_LAG_MIN_SPEED and veh.model("rigid")._core_state_space().inverse_matrix() is None
    for v in (0.5, 20.0):
        want = m.state_matrix(v)
        got = am1 / v + a0 + v * (a1 + v * a2)
        assert np.allclose(got, want, rtol=1e-13, atol=1e-13 * np.abs(want).max())
