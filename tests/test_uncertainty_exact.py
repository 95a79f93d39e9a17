"""The exact dA/dp of the core (complex step) against independent references: Richardson
extrapolation of central differences of the core's f64 state matrices, the eigenvalues'
central differences, and the model options the derivative must honour."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg

from bikestab import Vehicle, _core
from bikestab.calspan import electra_glide_aero, electra_glide_rider_lean
from bikestab.studies.samples import nominal_values, sample_spec
from bikestab.uncertainty import linear


def richardson(f, x0: np.ndarray, j: int, h: float) -> np.ndarray:
    """Two Richardson levels over central differences at h, h/2, h/4 (error O(h^6))."""

    def central(s: float) -> np.ndarray:
        xp, xm = x0.copy(), x0.copy()
        xp[j] += s
        xm[j] -= s
        return (f(xp) - f(xm)) / (2 * s)

    d1, d2, d4 = central(h), central(h / 2), central(h / 4)
    r1, r2 = (4 * d2 - d1) / 3, (4 * d4 - d2) / 3
    return (16 * r2 - r1) / 15


def worst_relative_error(spec, x0: np.ndarray, speeds: np.ndarray, f=None, absent=()) -> float:
    """Worst ``max |exact - Richardson| / max |exact|`` over the parameters (``f(x)``: the
    state matrices at ``speeds``, default the spec's model; ``absent``: parameters the model
    does not read, whose derivative must be zero)."""
    _, da, _ = linear.matrix_derivatives(spec, x0, speeds)
    f = f or (lambda x: linear._matrices(spec, x[None, :], speeds)[0])
    worst = 0.0
    for j, name in enumerate(spec.names):
        ref = richardson(f, x0, j, 5e-3 * abs(x0[j]))
        scale = np.max(np.abs(da[j]))
        if name in absent:
            assert scale == 0 and np.max(np.abs(ref)) == 0, name
            continue
        assert scale > 0, name
        err = np.max(np.abs(da[j] - ref)) / scale
        assert err < 1e-9, (name, err)
        worst = max(worst, err)
    return worst


def test_extended_benchmark_every_parameter_kind():
    # geometry (lam, c), mass and inertia (mH, IBxx), tyre coefficients on both tyres
    # (all five coefficients; sigma_alpha with sigma_gamma following it), compliance, damper
    veh = Vehicle.named("benchmark").with_c_delta(0.7)
    names = ["lam", "c", "mH", "IBxx", "C_alpha", "C_gamma", "C_Malpha", "C_Mgamma", "C_Mx", "sigma_alpha", "k_beta",
             "c_beta", "h_beta", "c_delta"]
    spec = sample_spec(veh, names, np.zeros((1, len(names))), model="extended")
    x0 = nominal_values(spec, names)
    spec = sample_spec(veh, names, x0[None, :], model="extended")
    assert worst_relative_error(spec, x0, np.array([0.5, 5.0, 12.0])) < 1e-9


def test_extended_nolag_aero_electra_glide():
    veh = Vehicle.named("electra_glide")
    veh = veh.with_tyre(veh.front_tyre.no_lag(), veh.rear_tyre.no_lag()).with_aero(electra_glide_aero())
    names = ["c", "w", "mB", "IBzz", "C_alpha", "C_Malpha", "k_beta"]
    spec0 = sample_spec(veh, names, np.zeros((1, len(names))), model="extended")
    x0 = nominal_values(spec0, names)
    spec = sample_spec(veh, names, x0[None, :], model="extended")
    v = np.array([2.0, 15.0, 30.0])
    a, da, dv = linear.matrix_derivatives(spec, x0, v)
    # the model differentiated is the vehicle's own (no-lag, aero): same A as its model
    want = np.stack([veh.model("extended").state_matrix(s) for s in v])
    assert a.shape == want.shape == (3, 8, 8)
    np.testing.assert_array_equal(a, want)
    # dA/dv = A1 + 2 v A2 - A_{-1} / v^2 against a central difference in v
    model = veh.model("extended")
    for i, s in enumerate(v):
        ref = (model.state_matrix(s + 1e-4) - model.state_matrix(s - 1e-4)) / 2e-4
        assert np.max(np.abs(dv[i] - ref)) < 1e-6 * np.max(np.abs(dv[i]))
    assert worst_relative_error(spec, x0, v) < 1e-9


def test_rider_lean_is_differentiated_as_the_model():
    veh = Vehicle.named("electra_glide").with_rider_lean(electra_glide_rider_lean(0.7, 2000.0, 100.0))
    names = ["zB", "C_alpha"]
    spec0 = sample_spec(veh, names, np.zeros((1, 2)), model="extended")
    x0 = nominal_values(spec0, names)
    spec = sample_spec(veh, names, x0[None, :], model="extended")
    a, _, _ = linear.matrix_derivatives(spec, x0, [10.0])
    np.testing.assert_array_equal(a[0], veh.model("extended").state_matrix(10.0))
    assert worst_relative_error(spec, x0, np.array([10.0])) < 1e-9


def test_whipple_every_bicycle_parameter():
    veh = Vehicle.named("benchmark")
    from bikestab.bicycle import PARAMETER_NAMES

    names = list(PARAMETER_NAMES)
    x0 = np.array([veh.bike.to_dict()[n] for n in names])
    spec = sample_spec(veh, names, x0[None, :], model="whipple")
    # the wheels are thin discs (IRyy = 2 IRxx): the differences step off the triangle
    # inequality, so the reference accepts any positive semidefinite inertia (tolerance inf)
    v = np.array([0.0, 3.0, 6.0])
    def f(x: np.ndarray) -> np.ndarray:
        return _core.whipple_state_matrices(np.append(x, np.inf)[None, :], v)

    # IByy and IHyy do not enter the benchmark's equations (Meijaard et al. 2007, A 6-A 27)
    assert worst_relative_error(spec, x0, v, f, absent=("IByy", "IHyy")) < 1e-9
    # analytic structure: A0 = [[0, I], [-g M^-1 K0, 0]] and g appears nowhere else
    _, da, _ = linear.matrix_derivatives(spec, x0, [0.0, 4.0])
    a0 = linear._matrices(spec, x0[None, :], np.array([0.0]))[0, 0]
    j = names.index("g")
    want = np.zeros((4, 4))
    want[2:, :2] = a0[2:, :2] / x0[j]
    np.testing.assert_allclose(da[j, 0], want, rtol=1e-14, atol=1e-15)
    np.testing.assert_allclose(da[j, 1], want, rtol=1e-14, atol=1e-15)


@pytest.mark.parametrize("model", ["whipple", "extended"])
def test_eigenvalue_derivative_matches_richardson_of_eigenvalues(model):
    veh = Vehicle.named("benchmark")
    names = ["c", "mH"] if model == "whipple" else ["c", "mH", "C_alpha", "k_beta"]
    spec0 = sample_spec(veh, names, np.zeros((1, len(names))), model=model)
    x0 = nominal_values(spec0, names)
    spec = sample_spec(veh, names, x0[None, :], model=model)
    v = 5.0
    a, da, _ = linear.matrix_derivatives(spec, x0, [v])
    lam0 = scipy.linalg.eigvals(a[0])
    target = lam0[np.argmax(np.where(lam0.imag > 1e-9, lam0.real, -np.inf))]  # weave at 5 m/s
    _, d = linear.eigen_derivative(a[0], da[:, 0], target)

    def eig(x: np.ndarray) -> np.ndarray:
        ev = scipy.linalg.eigvals(linear._matrices(spec, x[None, :], np.array([v]))[0, 0])
        k = int(np.argmin(np.abs(ev - target)))
        return np.array([ev[k].real, ev[k].imag])

    for j, name in enumerate(names):
        ref = richardson(eig, x0, j, 1e-3 * abs(x0[j]))
        assert abs(d[j].real - ref[0]) < 1e-8 * abs(d[j]), (name, d[j], ref)
        assert abs(d[j].imag - ref[1]) < 1e-8 * abs(d[j]), (name, d[j], ref)


def test_tangents_follow_the_spec():
    veh = Vehicle.named("benchmark")
    spec = sample_spec(veh, ["sigma_alpha", "k_beta", "c_delta"], np.array([[0.075, 2800.0, 0.0]]), model="extended")
    t = linear.tangents(spec)
    assert t.shape == (3, 44)
    # sigma_alpha on both tyres, sigma_gamma = 0.1 sigma_alpha following it (nominal tyres)
    assert t[0, [31, 32, 38, 39]].tolist() == [1.0, 0.1, 1.0, 0.1]
    assert np.flatnonzero(t[1]).tolist() == [40] and np.flatnonzero(t[2]).tolist() == [43]
    both = sample_spec(veh, ["sigma_alpha", "sigma_gamma"], np.array([[0.075, 0.01]]), model="extended")
    assert linear.tangents(both)[0, [31, 32, 38, 39]].tolist() == [1.0, 0.0, 1.0, 0.0]
