"""Time-domain responses against independent references: scipy's expm and solve_ivp, the
eigenvalues (numpy/LAPACK) of the dominant mode, the linear model at tiny amplitude."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from scipy.integrate import solve_ivp
from scipy.linalg import expm

import bikestab as bs
from bikestab.cli import main
from bikestab.sim import LBF_100, Disturbance, Saturation, response_metrics


@pytest.fixture(scope="module")
def pista() -> bs.Bicycle:
    return bs.Bicycle.named("pista_rider")


def test_frame_columns_and_index(pista: bs.Bicycle) -> None:
    m = bs.Extended(pista)
    r = m.simulate(1.0, 0.01, speed=13.0)
    assert isinstance(r.frame, pd.DataFrame)
    assert r.frame.index.name == "t" and len(r.frame) == 101
    assert list(r.frame.columns) == [*m.state_names, "Fy_r", "Fy_f", "Mz_r", "Mz_f", "input", "speed"]
    w = bs.Whipple(pista).simulate(1.0, 0.01, speed=5.0)
    assert list(w.frame.columns) == ["phi", "delta", "phidot", "deltadot", "input", "speed"]


def test_free_response_equals_scipy_expm(pista: bs.Bicycle) -> None:
    m = bs.Extended(pista)
    x0 = np.linspace(0.01, -0.01, m.n_states)
    r = m.simulate(3.0, 0.005, speed=9.0, disturbance="none", x0=x0)
    a = m.state_matrix(9.0)
    for t in (0.5, 1.25, 3.0):
        want = expm(a * t) @ x0
        got = r.frame.loc[t, list(m.state_names)].to_numpy()
        assert np.max(np.abs(got - want)) < 1e-11 * np.max(np.abs(want))


def test_saddle_sine_equals_solve_ivp(pista: bs.Bicycle) -> None:
    # 100 lbf, 2 Hz, one cycle at the saddle: exact path vs scipy's DOP853 at 1e-12.
    m = bs.Extended(pista, rigid_front=True)
    d = Disturbance.saddle_sine(start=0.1)
    r = m.simulate(3.0, 0.01, speed=13.0, disturbance=d)
    a = m.state_matrix(13.0)
    b = m.lateral_force_input(pista["xB"], pista["zB"])

    def f(t: float, x: np.ndarray) -> np.ndarray:
        u = LBF_100 * np.sin(2 * np.pi * 2.0 * (t - 0.1)) if 0.1 <= t <= 0.6 else 0.0
        return a @ x + b * u

    t = r.frame.index.to_numpy()
    sol = solve_ivp(f, (0, 3.0), np.zeros(m.n_states), method="DOP853", t_eval=t, rtol=1e-12, atol=1e-14, max_step=0.01)
    got = r.frame[list(m.state_names)].to_numpy()
    assert np.max(np.abs(got - sol.y.T)) < 1e-8 * np.max(np.abs(got))
    assert r.info["exact"]


def test_adaptive_equals_exact_to_1e8(pista: bs.Bicycle) -> None:
    m = bs.Extended(pista)
    kw = dict(speed=13.0, disturbance=Disturbance.steer_pulse(5.0, 0.05), rtol=1e-11, atol=1e-13)
    ex = m.simulate(4.0, 0.001, method="exact", **kw)
    rk = m.simulate(4.0, 0.001, method="adaptive", **kw)
    x, y = ex.frame[list(m.state_names)].to_numpy(), rk.frame[list(m.state_names)].to_numpy()
    assert np.max(np.abs(x - y)) < 1e-8 * np.max(np.abs(x))


def test_metrics_equal_the_dominant_eigenvalue(pista: bs.Bicycle) -> None:
    # Rigid front at 13 m/s: the steer impulse's roll response is the weave's.
    m = bs.Extended(pista, rigid_front=True)
    r = m.simulate(10.0, 0.001, speed=13.0, disturbance="steer-impulse")
    got = r.metrics()
    ev = m.eigenvalues([13.0])[0]
    osc = ev[ev.imag > 1e-6]
    weave = osc[np.argmax(osc.real)]
    assert got.exponent == pytest.approx(weave.real, rel=0.01)
    assert got.frequency == pytest.approx(weave.imag / (2 * np.pi), rel=0.01)
    assert got.t_half == pytest.approx(np.log(2) / -weave.real, rel=0.01)
    assert np.isnan(got.t_double)
    # Whipple weave from a pure-mode initial state (eigenvector from LAPACK), growing at 3 m/s.
    w = bs.Whipple(bs.Bicycle.benchmark())
    lam, vec = np.linalg.eig(w.state_matrix(3.0))
    k = int(np.argmax(np.where(lam.imag > 0, lam.real, -np.inf)))
    r = w.simulate(12.0, 0.001, speed=3.0, disturbance="none", x0=0.01 * vec[:, k].real)
    got = r.metrics()
    assert got.t_double == pytest.approx(np.log(2) / lam[k].real, rel=0.01)
    assert got.frequency == pytest.approx(lam[k].imag / (2 * np.pi), rel=0.01)


def test_non_oscillating_gives_nan_and_exponent() -> None:
    # Whipple benchmark at 5 m/s: the steer impulse excites the weave (-0.775 +- 4.465i) and
    # the capsize (-0.3229); asked for the capsize, the metrics are its pure decay.
    r = bs.Whipple(bs.Bicycle.benchmark()).simulate(20.0, 0.01, speed=5.0)
    got = r.metrics(mode="capsize")
    assert np.isnan(got.t_half) and np.isnan(got.frequency) and got.peaks == 0
    assert got.mode == "capsize"
    assert got.exponent == pytest.approx(-0.3228664, rel=1e-4)
    # the dominant mode of the roll is the visible weave, not the offset it swings about
    dom = r.metrics()
    assert dom.mode == "weave" and dom.frequency == pytest.approx(4.464868 / (2 * np.pi), rel=1e-4)
    # a pure capsize initial state does not oscillate at all
    w = bs.Whipple(bs.Bicycle.benchmark())
    lam, vec = np.linalg.eig(w.state_matrix(5.0))
    k = int(np.argmin(np.abs(lam - (-0.3228664))))
    got = w.simulate(20.0, 0.01, speed=5.0, disturbance="none", x0=0.01 * vec[:, k].real).metrics()
    assert got.mode == "capsize" and np.isnan(got.frequency) and got.peaks == 0
    assert got.exponent == pytest.approx(lam[k].real, rel=1e-6)


@pytest.mark.parametrize("state", ["phi", "delta"])
@pytest.mark.parametrize("mode", [None, "weave", "wobble"])
def test_metrics_of_each_mode_equal_the_eigenvalues(state: str, mode: str | None) -> None:
    # The case: benchmark, extended model, 13 m/s, steer impulse. The roll swings
    # about a decaying offset (no zero crossings: the old metrics said "nan Hz (0 peaks)");
    # each mode taken out of the signal must give that mode's eigenvalue of the same model
    # at that speed: frequency to 1e-4 relative, decay rate to 1e-3 relative.
    model = bs.Vehicle.load("benchmark").model("extended")
    r = model.simulate(10.0, 0.001, speed=13.0, disturbance="steer-impulse")
    sweep = model.sweep(np.linspace(0.0, 13.0, 131))
    modes = {n: ev[-1] for n, ev in sweep.modes.items()}
    got = r.metrics(state, mode=mode)
    want = modes[mode or "weave"]  # the weave dominates roll and steer here
    assert got.mode == (mode or "weave")
    assert got.peaks >= 10
    assert got.frequency == pytest.approx(want.imag / (2 * np.pi), rel=1e-4)
    assert got.exponent == pytest.approx(want.real, rel=1e-3)
    assert got.t_half == pytest.approx(np.log(2) / -want.real, rel=1e-3)
    assert abs(got.eigenvalue - want) < 1e-6 * abs(want)


def test_metrics_band_and_bad_mode() -> None:
    model = bs.Vehicle.load("benchmark").model("extended")
    r = model.simulate(4.0, 0.001, speed=13.0, disturbance="steer-impulse")
    assert r.metrics("delta", band=(5.0, 12.0)).mode == "wobble"
    with pytest.raises(bs.InvalidParameterError, match="wobbel"):
        r.metrics("delta", mode="wobbel")
    with pytest.raises(ValueError, match="band 20-30 Hz"):
        r.metrics("delta", band=(20.0, 30.0))
    ramp = model.simulate(2.0, 0.001, speed=([0.0, 2.0], [12.0, 14.0]))
    assert ramp.metrics("delta").mode == ""
    with pytest.raises(ValueError, match="constant-speed"):
        ramp.metrics("delta", mode="wobble")


def test_titles_name_the_model_kind() -> None:
    bike = bs.Bicycle.benchmark()
    assert "no tyres" in bs.Whipple(bike).simulate(1.0, 0.01, speed=5.0).title
    assert "tyres" not in bs.Whipple(bike).simulate(1.0, 0.01, speed=5.0).title.split("no tyres")[1]
    assert "extended model (twist-compliant front), linear tyres" in bs.Extended(bike).simulate(
        1.0, 0.01, speed=5.0).title  # fmt: skip
    assert "rigid model" in bs.Extended(bike, rigid_front=True).simulate(1.0, 0.01, speed=5.0).title


@pytest.mark.parametrize("rigid", [True, False])
def test_saturating_at_tiny_amplitude_equals_linear(pista: bs.Bicycle, rigid: bool) -> None:
    m = bs.Extended(pista, rigid_front=rigid)
    kw = dict(speed=13.0, disturbance=Disturbance.steer_impulse(1e-6), method="adaptive")
    lin = m.simulate(3.0, 0.001, tyres="linear", **kw).frame
    sat = m.simulate(3.0, 0.001, tyres="saturating", **kw).frame
    np.testing.assert_allclose(sat.to_numpy(), lin.to_numpy(), rtol=0, atol=1e-9 * np.abs(lin.to_numpy()).max())
    # a huge moment peak and friction: saturation never bites
    big = Saturation(force_D=1e6, moment_D=1e6)
    kw |= dict(disturbance=Disturbance.steer_impulse(0.5), rtol=1e-11, atol=1e-13)
    lin = m.simulate(3.0, 0.001, tyres="linear", **kw).frame.to_numpy()
    sat = m.simulate(3.0, 0.001, tyres="saturating", saturation=big, **kw).frame.to_numpy()
    assert np.all(np.abs(sat - lin).max(axis=0) <= 1e-8 * np.abs(lin).max(axis=0))


def test_constant_ramp_equals_constant_speed(pista: bs.Bicycle) -> None:
    m = bs.Extended(pista)
    kw = dict(disturbance="steer-pulse", rtol=1e-11, atol=1e-13)
    c = m.simulate(3.0, 0.001, speed=13.0, **kw).frame
    ramp = m.simulate(3.0, 0.001, speed=([0.0, 1.1, 2.0], [13.0, 13.0, 13.0]), method="adaptive", **kw).frame
    assert np.max(np.abs(c.to_numpy() - ramp.to_numpy())) < 1e-8 * np.max(np.abs(c.to_numpy()))


def test_spectrogram_follows_the_wobble_on_a_ramp(pista: bs.Bicycle) -> None:
    m = bs.Extended(pista)
    r = m.simulate(40.0, 0.002, speed=([0.0, 40.0], [10.0, 20.0]), disturbance="steer-pulse", rtol=1e-6, atol=1e-9)
    sp = r.spectrogram("delta", window_s=2.0)
    v = np.interp(sp.times, [0.0, 40.0], [10.0, 20.0])
    ev = m.eigenvalues(v)
    f = ev.imag / (2 * np.pi)
    wobble = np.array([row[(fk > 5) & (fk < 12)].real.argmax() for row, fk in zip(ev, f, strict=True)])
    wf = np.array([fk[(fk > 5) & (fk < 12)][i] for fk, i in zip(f, wobble, strict=True)])
    resolution = sp.frequencies[1] - sp.frequencies[0]
    assert np.all(np.abs(sp.dominant_frequency() - wf) <= resolution)
    assert sp.dominant_frequency()[-1] > sp.dominant_frequency()[0]


def test_results_identical_across_thread_counts(pista: bs.Bicycle) -> None:
    models = [
        bs.Extended(pista, compliance=bs.Compliance.nominal().replace(k_beta=k)) for k in np.linspace(2000, 3500, 12)
    ]
    one = response_metrics(models, 4.0, 0.001, speed=13.0, threads=1)
    two = response_metrics(models, 4.0, 0.001, speed=13.0, threads=2)
    pd.testing.assert_frame_equal(one, two, check_exact=True)
    single = models[3].simulate(4.0, 0.001, speed=13.0).metrics(raw=True)
    assert one.loc[3, "exponent"] == single.exponent


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        (dict(t_end=-1.0), "t_end = -1"),
        (dict(dt_out=0.0), "dt_out = 0"),
        (dict(disturbance=Disturbance("sine", "lateral", amplitude=float("nan"))), "amplitude = NaN"),
        (dict(disturbance="sideways-kick"), "disturbance 'sideways-kick': allowed"),
        (dict(tyres="sticky"), "tyres = 'sticky': allowed"),
        (dict(speed=float("inf")), "speed = inf"),
        (dict(x0=[0.0, 1.0]), "x0"),
    ],
)
def test_bad_input_is_a_value_error_naming_the_argument(pista: bs.Bicycle, kwargs: dict, match: str) -> None:
    args = dict(t_end=1.0, dt_out=0.01, speed=13.0) | kwargs
    with pytest.raises(ValueError, match=match):
        bs.Extended(pista).simulate(args.pop("t_end"), args.pop("dt_out"), **args)


def test_whipple_has_no_saturating_tyres(pista: bs.Bicycle) -> None:
    with pytest.raises(ValueError, match="saturating"):
        bs.Whipple(pista).simulate(1.0, 0.01, speed=5.0, tyres="saturating")


def test_cli_simulate(tmp_path, capsys) -> None:  # noqa: ANN001
    out, png = tmp_path / "r.csv", tmp_path / "r.png"
    rc = main(
        [
            "simulate",
            "pista_rider",
            "--model",
            "extended",
            "--speed",
            "13",
            "--disturbance",
            "steer-impulse",
            "--tyres",
            "saturating",
            "--rigid-front",
            "--t-end",
            "5",
            "--out",
            str(out),
            "--plot",
            str(png),
        ]
    )
    assert rc == 0
    frame = pd.read_csv(out, index_col="t")
    assert len(frame) == 5001 and "Fy_f" in frame.columns
    assert png.stat().st_size > 10_000
    assert "phi: frequency 0.94" in capsys.readouterr().err  # saturating: the raw signal
    assert main(["simulate", "pista_rider", "--speed=nan"]) == 2
    assert "speed = NaN" in capsys.readouterr().err


def test_readme_snippet_comments_are_what_metrics_returns() -> None:
    readme = (Path(__file__).parents[1] / "README.md").read_text()
    assert "# steer angle's dominant mode, named: weave, 1.99 Hz, T_1/2 0.31 s" in readme
    assert "# the wobble in it: 8.60 Hz, T_1/2 0.139 s" in readme
    resp = bs.Extended(bs.Bicycle.named("benchmark")).simulate(10.0, 0.001, speed=13.0, disturbance="steer-impulse")
    m = resp.metrics("delta")
    assert (m.mode, f"{m.frequency:.2f}", f"{m.t_half:.2f}") == ("weave", "1.99", "0.31")
    w = resp.metrics("delta", mode="wobble")
    assert (w.mode, f"{w.frequency:.2f}", f"{w.t_half:.3f}") == ("wobble", "8.60", "0.139")
