"""Uncertainty propagation: linear derivatives against central differences of the core,
linear against Monte Carlo for small sigmas, reproducible seeded Monte Carlo, bands."""

from __future__ import annotations

import numpy as np
import pytest

from bikestab import Bicycle, InvalidParameterError, Vehicle, Whipple
from bikestab.studies.samples import evaluate_samples, sample_spec
from bikestab.uncertainty import eigenvalue_bands, linear, propagate

BENCH = Bicycle.benchmark()


def central(vehicle, model, name, x0, h, output):
    """Central difference of an output of the batched core (an independent path: no
    eigenvectors, no implicit differentiation)."""
    s = sample_spec(vehicle, [name], np.array([[x0 + h], [x0 - h]]), model=model, rtol=1e-12)
    y = evaluate_samples(s, progress=False)[output].to_numpy()
    return (y[0] - y[1]) / (2 * h)


@pytest.mark.parametrize("name", ["c", "w", "lam", "mB", "IBxx", "xH", "rF"])
def test_whipple_critical_speed_derivatives_match_central_differences(name):
    sigma = {name: 1e-3 * abs(BENCH[name])}
    lin = propagate(BENCH, outputs=["weave_speed", "capsize_speed"], sigma=sigma)
    for out in ("weave_speed", "capsize_speed"):
        exact = float(lin.jacobian.loc[out, name])
        fd = central(BENCH, "whipple", name, BENCH[name], 1e-5 * abs(BENCH[name]), out)
        assert exact == pytest.approx(fd, rel=1e-6, abs=1e-9), (out, exact, fd)


@pytest.mark.parametrize(("bike", "name", "out"), [
    ("benchmark", "C_alpha", "weave_speed"), ("benchmark", "k_beta", "weave_speed"),
    ("benchmark", "h_beta", "weave_speed"), ("pista_rider", "C_Malpha", "wobble_speed"),
    ("pista_rider", "c_beta", "wobble_speed"), ("pista_rider", "sigma_alpha", "weave_speed"),
])  # fmt: skip
def test_extended_critical_speed_derivatives_match_central_differences(bike, name, out):
    veh = Vehicle.load(bike)
    lin = propagate(veh, outputs=[out], sigma={name: 1e-3}, model="extended")
    x0 = float(lin.table.loc[out, "nominal"])
    assert np.isfinite(x0)
    spec = sample_spec(veh, [name], np.zeros((1, 1)), model="extended")
    from bikestab.studies.samples import nominal_values

    p0 = float(nominal_values(spec, [name])[0])
    fd = central(veh, "extended", name, p0, 1e-5 * abs(p0), out)
    assert float(lin.jacobian.loc[out, name]) == pytest.approx(fd, rel=2e-5), (fd,)


def test_eigenvalue_derivative_matches_central_difference_of_eigenvalues():
    lin = propagate(BENCH, outputs=["weave_speed"], sigma={"c": 1e-3, "mH": 0.1}, eigenvalues={"weave": [3.0, 5.0]})
    for name, h in (("c", 1e-6), ("mH", 1e-4)):
        plus = Whipple(BENCH.replace(**{name: BENCH[name] + h})).sweep([2.0, 3.0, 5.0]).modes["weave"]
        minus = Whipple(BENCH.replace(**{name: BENCH[name] - h})).sweep([2.0, 3.0, 5.0]).modes["weave"]
        d = (plus - minus) / (2 * h)
        for k, v in ((1, 3), (2, 5)):
            assert lin.jacobian.loc[f"re(weave@{v})", name] == pytest.approx(d[k].real, rel=1e-6)
            assert lin.jacobian.loc[f"im(weave@{v})", name] == pytest.approx(d[k].imag, rel=1e-6)


@pytest.mark.parametrize(("bike", "model"), [("benchmark", "whipple"), ("pista_rider", "extended"),
                                             ("benchmark", "extended")])  # fmt: skip
def test_range_derivative_matches_central_differences(bike, model):
    # the range ends at the weave and capsize speeds (Whipple), the weave and wobble speeds
    # (Pista, extended) or the two weave crossings (benchmark, extended, 7.7 and 24.5 m/s)
    veh = Vehicle.load(bike)
    lin = propagate(veh, outputs=["self_stability_range"], sigma={"c": 1e-3, "mB": 0.5}, model=model)
    assert lin.table.loc["self_stability_range", "derivative"] == "exact"
    for name, p0 in (("c", veh.bike["c"]), ("mB", veh.bike["mB"])):
        fd = central(veh, model, name, p0, 1e-5 * p0, "self_stability_range")
        assert lin.jacobian.loc["self_stability_range", name] == pytest.approx(fd, rel=1e-5)


@pytest.mark.parametrize(("bike", "model", "names"), [
    ("benchmark", "whipple", ("c", "lam")), ("pista_rider", "extended", ("C_alpha", "k_beta")),
    ("benchmark", "extended", ("h_beta",)),
])  # fmt: skip
def test_area_derivatives_match_central_differences(bike, model, names):
    # differentiated quadrature (split at critical speeds and where the least stable mode
    # changes) against central differences of the core's adaptive areas (rtol 1e-12)
    veh = Vehicle.load(bike)
    outs = ["weave_area", "capsize_area", "self_stability_area"] + (["wobble_area"] if model != "whipple" else [])
    lin = propagate(veh, outputs=outs, sigma={n: 1e-3 for n in names}, model=model)
    assert set(lin.table.loc[outs, "derivative"]) == {"exact (quadrature of the eigenvalue derivatives)"}
    from bikestab.studies.samples import nominal_values

    spec = sample_spec(veh, list(names), np.zeros((1, len(names))), model=model)
    for name, p0 in zip(names, nominal_values(spec, names), strict=True):
        for out in outs:
            fd = central(veh, model, name, p0, 1e-5 * abs(p0), out)
            assert lin.jacobian.loc[out, name] == pytest.approx(fd, rel=1e-4, abs=1e-6), (out, name)


def test_linear_agrees_with_monte_carlo_for_small_sigmas():
    # 0.5 % standard uncertainties: the outputs are nearly linear; Monte Carlo's std has a
    # relative standard error of 1/sqrt(2 n) = 1.6 % at n = 2000, the test allows 5 %.
    sig = {k: 0.005 * abs(BENCH[k]) for k in ("c", "w", "lam", "mB", "xB", "zB", "IBxx", "mH")}
    bike = Bicycle.from_dict(BENCH.to_dict(), uncertainty=sig)
    outs = ["weave_speed", "capsize_speed", "weave_area", "self_stability_range"]
    lin = propagate(bike, outputs=outs, eigenvalues={"weave": [5.0]})
    mc = propagate(bike, outputs=outs, eigenvalues={"weave": [5.0]}, method="montecarlo", n=2000, seed=3)
    ratio = mc.table["std"] / lin.table["std"]
    assert np.all(np.abs(ratio - 1) < 0.05), ratio
    # the means agree with the nominal to a fraction of a standard deviation
    assert np.all(np.abs(mc.table["mean"] - lin.table["nominal"]) < 0.1 * lin.table["std"])
    # 2.5 / 97.5 % quantiles near nominal -/+ 1.96 std
    width = (mc.table["q97.5"] - mc.table["q2.5"]) / (2 * 1.96 * lin.table["std"])
    assert np.all(np.abs(width - 1) < 0.08), width


def test_monte_carlo_is_seeded_and_reproducible_and_lhs_works():
    bike = Bicycle.from_dict(BENCH.to_dict(), uncertainty={"c": 0.003, "mB": 2.0})
    a = propagate(bike, outputs=["weave_speed"], method="montecarlo", n=64, seed=11)
    b = propagate(bike, outputs=["weave_speed"], method="montecarlo", n=64, seed=11)
    c = propagate(bike, outputs=["weave_speed"], method="montecarlo", n=64, seed=12)
    assert a.samples.equals(b.samples) and a.table.equals(b.table)
    assert not a.samples["c"].equals(c.samples["c"])
    lhs = propagate(bike, outputs=["weave_speed"], method="montecarlo", n=64, seed=11, sampling="lhs")
    z = (lhs.samples["c"].to_numpy() - BENCH["c"]) / 0.003
    from scipy.stats import norm

    # a Latin hypercube: one sample in each of the 64 equiprobable strata
    assert sorted(np.floor(norm.cdf(z) * 64).astype(int).tolist()) == list(range(64))


def test_correlation_changes_the_linear_std_as_j_s_jt():
    bike = Bicycle.from_dict(BENCH.to_dict(), uncertainty={"c": 0.002, "w": 0.005})
    ind = propagate(bike, outputs=["weave_speed"])
    cor = propagate(bike, outputs=["weave_speed"], correlation=[[1.0, 0.8], [0.8, 1.0]])
    j = ind.jacobian.loc["weave_speed"].to_numpy()
    s = np.array([0.005, 0.002])  # order of the names: PARAMETER_NAMES (w before c)
    assert list(ind.names) == ["w", "c"]
    want = np.sqrt(j @ (np.outer(s, s) * np.array([[1, 0.8], [0.8, 1]])) @ j)
    assert float(cor.table.loc["weave_speed", "std"]) == pytest.approx(want, rel=1e-12)
    mc = propagate(bike, outputs=["weave_speed"], correlation=[[1.0, 0.8], [0.8, 1.0]], method="montecarlo",
                   n=1500, seed=2)  # fmt: skip
    assert np.corrcoef(mc.samples["w"], mc.samples["c"])[0, 1] == pytest.approx(0.8, abs=0.03)


def test_probabilities_of_properties():
    # pista_rider (extended): nominal wobble unstable from 8.62 m/s; C_Malpha is the
    # strongest wobble factor of the factorial.
    veh = Vehicle.load("pista_rider")
    mc = propagate(veh, outputs=["wobble_speed"], sigma={"C_Malpha": 0.05}, model="extended",
                   method="montecarlo", n=40, seed=0)  # fmt: skip
    p = mc.probabilities
    assert set(p.index) == {"self-stable somewhere in 0-10 m/s", "wobble stable up to 25 m/s"}
    frac = float((mc.samples["wobble_unstable"] == 0).mean())
    assert p["wobble stable up to 25 m/s"] == frac and 0 < frac < 1


def test_ufloats_are_correlated():
    pytest.importorskip("uncertainties")
    bike = Bicycle.from_dict(BENCH.to_dict(), uncertainty={"c": 0.002})
    u = propagate(bike, outputs=["weave_speed", "capsize_speed"]).ufloats()
    j = propagate(bike, outputs=["weave_speed", "capsize_speed"]).jacobian["c"]
    assert (u["capsize_speed"] - u["weave_speed"]).s == pytest.approx(abs(j.iloc[1] - j.iloc[0]) * 0.002, rel=1e-9)


def test_bands_equal_linear_propagation_of_the_eigenvalue():
    bike = Bicycle.from_dict(BENCH.to_dict(), uncertainty={"c": 0.002, "mB": 1.0})
    bands = eigenvalue_bands(bike, [3.0, 5.0, 8.0])
    lin = propagate(bike, outputs=["weave_speed"], eigenvalues={"weave": [3.0, 5.0, 8.0], "capsize": [8.0]})
    for k, v in enumerate((3, 5, 8)):
        assert bands.std_real["weave"][k] == pytest.approx(lin.table.loc[f"re(weave@{v})", "std"], rel=1e-9)
    assert bands.std_real["capsize"][2] == pytest.approx(lin.table.loc["re(capsize@8)", "std"], rel=1e-9)


def test_plot_eigenvalues_draws_the_bands(tmp_path):
    from bikestab.plots import plot_eigenvalues

    bike = Bicycle.from_dict(BENCH.to_dict(), uncertainty={"c": 0.002, "mB": 1.0})
    v = np.linspace(0.5, 10, 40)
    fig = plot_eigenvalues(v, Whipple(bike).eigenvalues(v), uncertainty=eigenvalue_bands(bike, v))
    labels = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    assert "weave Re \u00b1 2 std" in labels
    import matplotlib.pyplot as plt

    plt.close(fig)
    with pytest.raises(TypeError, match="EigenvalueBands"):
        plot_eigenvalues(v, Whipple(bike).eigenvalues(v), uncertainty={"c": 1})


def test_exact_matrix_derivative_against_the_central_difference():
    # the core's exact dA/dp against the 1e-6 central difference the module used before
    # (truncation ~1e-12, rounding ~1e-10 relative); tests/test_uncertainty_exact.py
    # checks it to 1e-9 against Richardson extrapolation
    spec = sample_spec("benchmark", ["lam"], np.array([[BENCH["lam"]]]))
    x0 = np.array([BENCH["lam"]])
    _, da, _ = linear.matrix_derivatives(spec, x0, [5.0])
    h = 1e-6 * x0[0]
    up, down = (linear._matrices(spec, (x0 + s)[None, :], np.array([5.0])) for s in (h, -h))
    fd = (up - down) / (2 * h)
    assert np.max(np.abs(da[0] - fd[0])) < 1e-8 * np.max(np.abs(da[0]))


@pytest.mark.parametrize(("kw", "field"), [
    ({"method": "exact"}, "method"), ({"sampling": "sobol"}, "sampling"), ({"outputs": ["speed"]}, "outputs"),
    ({"sigma": {"bogus": 1.0}}, "sigma['bogus']"), ({"sigma": {"c": -1.0}}, "sigma['c']"),
    ({"sigma": {}}, "sigma"), ({"method": "montecarlo", "n": 1}, "n"),
    ({"correlation": [[1.0, 2.0], [2.0, 1.0]], "sigma": {"c": 0.1, "w": 0.1}}, "correlation"),
    ({"eigenvalues": {"wobble": [5.0]}}, "eigenvalues['wobble']"),
])  # fmt: skip
def test_bad_arguments_name_the_field(kw, field):
    kw = {"sigma": {"c": 0.002}} | kw
    with pytest.raises(InvalidParameterError) as e:
        propagate(BENCH, **kw)
    assert e.value.field == field


def test_wrong_type_is_a_type_error():
    with pytest.raises(TypeError, match="model_or_vehicle"):
        propagate(3.0, sigma={"c": 0.1})
