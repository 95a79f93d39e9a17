"""Modes, critical speeds and stability indexes (``Whipple.sweep`` / ``.indexes``).

References: the weave and capsize speeds of ``benchmark_matrices.toml`` (40-digit
computation, Meijaard et al. 2007, doi:10.1098/rspa.2007.1857) and an independent mpmath
quadrature (30 digits) of the real parts of the roots of
``det(M s^2 + v C1 s + g K0 + v^2 K2)`` built from the reference matrices.
"""

from __future__ import annotations

import math

import mpmath as mp
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import bikestab
from bikestab import Bicycle, Whipple, studies

from refdata import read_toml

SPEED_TOL = 1e-10


@pytest.fixture(scope="module")
def ref(refdir):
    return read_toml(refdir / "benchmark_matrices.toml")


@pytest.fixture(scope="module")
def model():
    return Whipple(Bicycle.benchmark())


def test_critical_speeds_match_reference_and_quartic(model, ref):
    ix = model.indexes()
    crit = {(n, c): s for n, s, c, _ in ix.critical}
    assert abs(crit[("weave", "stabilises")] - ref["weave_speed"]) < SPEED_TOL
    assert abs(crit[("capsize", "destabilises")] - ref["capsize_speed"]) < SPEED_TOL
    exact = model.critical_speeds(0.0, 25.0)
    assert abs(crit[("weave", "real_to_complex")] - exact.coalescence_speed) < SPEED_TOL
    assert len(ix.self_stable_intervals) == 1
    assert ix.self_stable_intervals[0] == pytest.approx((ref["weave_speed"], ref["capsize_speed"]), abs=1e-10)
    assert abs(ix.self_stability_range - (ref["capsize_speed"] - ref["weave_speed"])) < 1e-10
    assert ix.wobble_area is None and ix.wobble_unstable is None
    assert ix.weave_unstable and ix.capsize_unstable
    assert ix.tolerance <= 1e-8
    assert ix.n_solves < 400
    s = model.sweep(np.linspace(0, 10, 11))
    assert s.critical_speeds["weave"] == [(pytest.approx(ref["weave_speed"], abs=1e-10), "stabilises")]
    assert s.critical_speeds["capsize"] == [(pytest.approx(ref["capsize_speed"], abs=1e-10), "destabilises")]


def _mp_reference(ref: dict) -> dict[str, mp.mpf]:
    """Areas by mpmath quadrature of the root real parts (30 digits)."""
    mp.mp.dps = 30
    m, c1, k0, k2 = (mp.matrix(ref[k]) for k in ("M", "C1", "K0", "K2"))
    g = mp.mpf("9.81")

    def coeffs(v):
        # det of the 2x2 polynomial matrix P(s) = M s^2 + v C1 s + g K0 + v^2 K2.
        p = [[[m[i, j], v * c1[i, j], g * k0[i, j] + v * v * k2[i, j]] for j in range(2)] for i in range(2)]

        def mul(a, b):
            out = [mp.mpf(0)] * (len(a) + len(b) - 1)
            for x, ax in enumerate(a):
                for y, by in enumerate(b):
                    out[x + y] += ax * by
            return out

        d1, d2 = mul(p[0][0], p[1][1]), mul(p[0][1], p[1][0])
        return [x - y for x, y in zip(d1, d2, strict=True)]

    def roots(v):
        return mp.polyroots(coeffs(mp.mpf(v)), maxsteps=200, extraprec=60)

    def parts(v):
        r = roots(v)
        real = sorted(z.real for z in r if abs(z.imag) < mp.mpf("1e-20"))
        pair = [z for z in r if abs(z.imag) >= mp.mpf("1e-20")]
        if len(real) == 4:  # below coalescence: castering, capsize, weave, weave
            return real[3], real[1]
        return pair[0].real, real[-1]  # weave pair; capsize = the larger real root

    vw, vc = mp.mpf(ref["weave_speed"]), mp.mpf(ref["capsize_speed"])
    weave = mp.quad(lambda v: -parts(v)[0], [vw, 10, 25])
    capsize = mp.quad(lambda v: -parts(v)[1], [0, 1, vc])
    # Least-damped switch inside [vw, vc]: weave and capsize real parts equal.
    vs = mp.findroot(lambda v: parts(v)[0] - parts(v)[1], (vw + mp.mpf("0.1"), vc - mp.mpf("0.1")), solver="anderson")
    selfs = mp.quad(lambda v: -max(parts(v)), [vw, vs, vc])
    return {"weave": weave, "capsize": capsize, "self": selfs}


def test_areas_match_independent_mpmath_quadrature(model, ref):
    want = _mp_reference(ref)
    ix = model.indexes(0.0, 25.0)
    for got, key in [
        (ix.weave_area, "weave"),
        (ix.capsize_area, "capsize"),
        (ix.self_stability_area, "self"),
    ]:
        assert abs(got - float(want[key])) <= 1e-8 * float(want[key]), (key, got, want[key])


def test_sweep_modes_frequencies_and_frame(model):
    v = np.linspace(0.0, 10.0, 101)
    s = model.sweep(v)
    assert list(s.modes) == ["weave", "capsize", "castering"]
    assert s.eigenvalues.shape == (101, 4)
    np.testing.assert_allclose(np.sort_complex(s.eigenvalues), np.sort_complex(model.eigenvalues(v)), atol=1e-10)
    w = s.modes["weave"]
    assert np.all(w[v > 0.7].imag > 0) and np.all(w[v < 0.68].imag == 0)
    assert np.all(s.modes["capsize"].imag == 0)
    np.testing.assert_allclose(s.frequencies["weave"], np.abs(w.imag) / (2 * np.pi))
    long = s.to_frame()
    assert len(long) == 404 and set(long["mode"]) == {"weave", "capsize", "castering"}
    wide = s.to_frame("wide")
    assert list(wide.columns) == ["weave", "capsize", "castering"]


def test_mode_shape_weave_steer_leads_roll(model):
    s = model.sweep([5.0])
    shape = s.mode_shape("weave", 5.0)
    a = model.state_matrix(5.0)
    np.testing.assert_allclose(a @ shape.vector, shape.eigenvalue * shape.vector, atol=1e-10)
    assert shape.magnitudes.max() == pytest.approx(1.0)
    # Independent: numpy's eigenvector of the same eigenvalue, phase of steer w.r.t. roll.
    lam, vec = np.linalg.eig(a)
    k = int(np.argmin(np.abs(lam - shape.eigenvalue)))
    want = np.degrees(np.angle(vec[1, k] / vec[0, k]))
    assert shape.phase("delta", "phi") == pytest.approx(want, abs=1e-8)
    with pytest.raises(ValueError, match="wobble"):
        s.mode_shape("wobble", 5.0)


def test_frequency_response_matches_numpy(model):
    v = 4.0
    freqs = np.logspace(-2, 1, 30)
    a, b = model.state_matrix(v), model.input_matrix()
    for inp, j in (("Tphi", 0), ("Tdelta", 1)):
        for out, i in (("phi", 0), ("delta", 1), ("deltadot", 3)):
            fr = model.frequency_response(v, inp, out, freqs)
            want = np.array([np.linalg.solve(2j * np.pi * f * np.eye(4) - a, b)[i, j] for f in freqs])
            np.testing.assert_allclose(fr.response, want, rtol=1e-11)
            np.testing.assert_allclose(fr.magnitude_db, 20 * np.log10(np.abs(want)), atol=1e-9)
    with pytest.raises(ValueError, match="input"):
        model.frequency_response(v, "Fy", "phi", freqs)


def test_plot_runs(model, tmp_path):
    s = model.sweep(np.linspace(0, 10, 51))
    fig = s.plot()
    fig.savefig(tmp_path / "sweep.png")
    assert (tmp_path / "sweep.png").stat().st_size > 0


bikes = st.fixed_dictionaries(
    {
        "c": st.floats(0.05, 0.11),
        "w": st.floats(0.95, 1.1),
        "lam": st.floats(0.25, 0.4),
        "xB": st.floats(0.25, 0.35),
        "zB": st.floats(-1.0, -0.8),
    }
)
grids = st.lists(st.floats(0.0, 12.0), min_size=3, max_size=40)


@settings(max_examples=12, derandomize=True, deadline=None)
@given(bikes, grids)
def test_labels_and_curves_do_not_depend_on_the_grid(changes, grid):
    model = Whipple(Bicycle.benchmark().replace(**changes))
    fixed = [0.3, 2.0, 5.0, 9.0]
    a = model.sweep(fixed)
    b = model.sweep(sorted(grid) + fixed)
    assert a.curve_labels == b.curve_labels
    np.testing.assert_array_equal(a.eigenvalues, b.eigenvalues[-4:])
    # The grid values are the eigenvalues of A(v), each once.
    np.testing.assert_allclose(np.sort_complex(b.eigenvalues), np.sort_complex(model.eigenvalues(b.speeds)), atol=1e-9)
    # Continuity on a fine grid: no curve jumps by more than its neighbours allow.
    # (curves of the same mode, a pair's members, may approach each other faster).
    v = np.linspace(0.0, 12.0, 241)
    fine = model.sweep(v)
    ev = fine.eigenvalues
    step = np.abs(np.diff(ev, axis=0))
    labels = np.array(fine.curve_labels)
    same = (labels[:, None] == labels[None, :])[None]
    other = np.where(same, np.inf, np.abs(ev[1:, :, None] - ev[1:, None, :]))
    assert np.all(step <= other.min(axis=2) + 1e-6), "a curve jumped onto another"


@settings(max_examples=8, derandomize=True, deadline=None)
@given(bikes)
def test_indexes_agree_within_tolerance(changes):
    model = Whipple(Bicycle.benchmark().replace(**changes))
    ix = model.indexes(0.0, 20.0)
    tight = model.indexes(0.0, 20.0, rtol=1e-12)
    assert ix.tolerance <= 1e-8
    for f in ("weave_area", "capsize_area", "self_stability_area"):
        x, t = getattr(ix, f), getattr(tight, f)
        assert abs(x - t) <= 1e-8 * abs(t) + 1e-12, (f, x, t)
    assert ix.self_stability_range == pytest.approx(tight.self_stability_range, abs=1e-10)
    exact = model.critical_speeds(0.0, 20.0)
    crit = {(n, c): s for n, s, c, _ in ix.critical}
    if np.isfinite(exact.weave_speed):
        assert abs(crit[("weave", "stabilises")] - exact.weave_speed) < SPEED_TOL
    if np.isfinite(exact.capsize_speed):
        assert abs(crit[("capsize", "destabilises")] - exact.capsize_speed) < SPEED_TOL


def test_an_empty_self_stable_range_is_plus_zero():
    """electra_glide (its own tyres) is never self-stable in 0-25 m/s: the range is 0.0, not
    -0.0 (Rust's ``Sum for f64`` starts at -0.0, which CSV files and the explorer print)."""
    ix = bikestab.Vehicle.named("electra_glide").model("extended").indexes(0.0, 25.0)
    assert len(ix.self_stable_intervals) == 0 and ix.self_stability_range == 0.0
    assert math.copysign(1.0, ix.self_stability_range) == 1.0
    summary = studies.evaluate_points("whipple", Bicycle.benchmark().values[None, :], None, None, None,
                                      np.zeros(1), 0.0, 1.0)  # fmt: skip
    assert summary["self_stability_range"][0] == 0.0
    assert math.copysign(1.0, float(summary["self_stability_range"][0])) == 1.0
