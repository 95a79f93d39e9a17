"""The Whipple model against the benchmark's 40-digit reference values.

References (``tests/reference``): ``benchmark_matrices.toml`` (canonical matrices and
critical speeds) and ``benchmark_eigenvalues.csv`` (eigenvalues at 0-10 m/s plus the
weave and capsize speeds), both from Meijaard et al. (2007), doi:10.1098/rspa.2007.1857,
recomputed at 40 digits. Tolerances are those of the design: 1e-12 relative to
max(1, |value|) for matrices and eigenvalues, 1e-10 m/s for critical speeds.
"""

from __future__ import annotations

import numpy as np
import pytest

import bikestab
from bikestab import Bicycle, Whipple

from refdata import read_eigenvalue_csv, read_toml, rel_err

TOL = 1e-12
SPEED_TOL = 1e-10


@pytest.fixture(scope="module")
def model() -> Whipple:
    return Whipple(Bicycle.benchmark())


@pytest.fixture(scope="module")
def ref_matrices(refdir):
    return read_toml(refdir / "benchmark_matrices.toml")


@pytest.fixture(scope="module")
def ref_eigenvalues(refdir):
    return read_eigenvalue_csv(refdir / "benchmark_eigenvalues.csv")


@pytest.mark.parametrize("name", ["M", "C1", "K0", "K2"])
def test_canonical_matrices_match_reference(model, ref_matrices, name):
    got = getattr(model.canonical_matrices(), name)
    want = np.array(ref_matrices[name], dtype=float)
    assert got.shape == (2, 2)
    assert rel_err(got, want).max() <= TOL, (name, got, want)


def test_canonical_matrices_gravity_and_symmetry(model):
    cm = model.canonical_matrices()
    assert cm.g == 9.81
    # M and K0 are symmetric by construction (Meijaard et al. 2007, eqs. A20, A21).
    assert cm.M[0, 1] == pytest.approx(cm.M[1, 0], rel=1e-15)
    assert cm.K0[0, 1] == pytest.approx(cm.K0[1, 0], rel=1e-15)
    assert np.all(np.linalg.eigvalsh(cm.M) > 0)


def test_reference_file_has_expected_speeds(ref_eigenvalues):
    v, ev = ref_eigenvalues
    # 0..10 in 0.5 steps, plus 4.9 and the weave and capsize speeds.
    assert ev.shape == (len(v), 4)
    assert len(v) == 24
    assert v[0] == 0.0 and v[-1] == 10.0


def test_eigenvalues_match_reference(model, ref_eigenvalues):
    v, want = ref_eigenvalues
    got = model.eigenvalues(v)
    assert got.shape == want.shape
    assert got.dtype == np.complex128
    err = rel_err(got, want)
    worst = np.unravel_index(np.argmax(err), err.shape)
    assert err.max() <= TOL, f"at v = {v[worst[0]]}: {got[worst]} vs {want[worst]}"


def test_eigenvalues_one_speed_at_a_time(model, ref_eigenvalues):
    v, want = ref_eigenvalues
    for k in (0, 2, 11, 15):
        got = model.eigenvalues(float(v[k]))
        assert got.shape == (1, 4)
        assert rel_err(got[0], want[k]).max() <= TOL


def test_rows_are_sorted_by_real_part_with_positive_imag_first(model):
    ev = model.eigenvalues(np.linspace(0, 10, 201))
    assert np.all(np.diff(ev.real, axis=1) >= -1e-12)
    for row in ev:
        for k in range(3):
            if row[k].imag != 0 and np.isclose(row[k], np.conj(row[k + 1])):
                assert row[k].imag > 0


def test_state_matrix_structure_and_eigenvalues(model, ref_eigenvalues):
    v, want = ref_eigenvalues
    cm = model.canonical_matrices()
    a = model.state_matrix(v)
    assert a.shape == (len(v), 4, 4)
    # A = [[0, I], [-M^-1 (g K0 + v^2 K2), -v M^-1 C1]], rebuilt independently here.
    minv = np.linalg.inv(cm.M)
    for k, vk in enumerate(v):
        lower = np.hstack([-minv @ (cm.g * cm.K0 + vk**2 * cm.K2), -vk * minv @ cm.C1])
        expect = np.vstack([np.hstack([np.zeros((2, 2)), np.eye(2)]), lower])
        np.testing.assert_allclose(a[k], expect, rtol=1e-13, atol=1e-13)
    # LAPACK on the same matrices agrees with the reference to its own accuracy.
    lapack = np.sort_complex(np.linalg.eigvals(a))
    assert rel_err(lapack, np.sort_complex(want)).max() < 1e-9
    assert model.state_matrix(5.0).shape == (4, 4)


def test_input_matrix(model):
    b = model.input_matrix()
    minv = np.linalg.inv(model.canonical_matrices().M)
    np.testing.assert_array_equal(b[:2], 0.0)
    np.testing.assert_allclose(b[2:], minv, rtol=1e-14)
    assert Whipple.state_names == ("phi", "delta", "phidot", "deltadot")
    assert Whipple.input_names == ("Tphi", "Tdelta")


def test_critical_speeds_match_reference(model, ref_matrices):
    cs = model.critical_speeds()
    assert abs(cs.weave_speed - ref_matrices["weave_speed"]) <= SPEED_TOL
    assert abs(cs.capsize_speed - ref_matrices["capsize_speed"]) <= SPEED_TOL
    assert cs.self_stable_range == (cs.weave_speed, cs.capsize_speed)


def test_critical_speeds_are_where_the_reference_says(model, ref_eigenvalues, ref_matrices):
    v, ev = ref_eigenvalues
    # The reference rows at the critical speeds have a zero real part: the weave pair at
    # the weave speed, the capsize root at the capsize speed.
    iw = int(np.argmin(np.abs(v - ref_matrices["weave_speed"])))
    ic = int(np.argmin(np.abs(v - ref_matrices["capsize_speed"])))
    assert abs(ev[iw, 2].real) < 1e-30 and ev[iw, 2].imag > 3
    assert ev[ic].real.max() == 0.0
    cs = model.critical_speeds()
    weave = [e for e in cs.events if e.kind == "hopf"][0]
    assert abs(weave.eigenvalue.real) < 1e-9
    assert abs(abs(weave.eigenvalue.imag) - ev[iw, 2].imag) < 1e-9


def test_coalescence_speed(model):
    # Below the coalescence the two unstable roots are real, above it they form the weave.
    cs = model.critical_speeds()
    vd = cs.coalescence_speed
    assert 0.5 < vd < 1.0  # ~0.684 m/s in Meijaard et al. (2007), section 6
    below, above = model.eigenvalues([vd - 1e-3, vd + 1e-3])
    assert np.all(below.imag == 0)
    assert np.count_nonzero(above.imag) == 2


def test_critical_speeds_in_a_subrange(model, ref_matrices):
    cs = model.critical_speeds(5.0, 10.0)
    assert np.isnan(cs.weave_speed)
    assert abs(cs.capsize_speed - ref_matrices["capsize_speed"]) <= SPEED_TOL
    with pytest.raises(ValueError, match="v_max"):
        model.critical_speeds(3.0, 1.0)


def test_batched_function_equals_model_method(model, ref_eigenvalues):
    v, _ = ref_eigenvalues
    bikes = [Bicycle.benchmark(), Bicycle.named("pista_rider")]
    ev = bikestab.eigenvalues(bikes, v)
    assert ev.shape == (2, len(v), 4)
    np.testing.assert_array_equal(ev[0], model.eigenvalues(v))
    np.testing.assert_array_equal(ev[1], Whipple(bikes[1]).eigenvalues(v))


def test_batched_mapping_of_arrays(model):
    ev = bikestab.eigenvalues({"c": [0.08, 0.06]}, [5.0])
    np.testing.assert_array_equal(ev[0], model.eigenvalues([5.0]))
    np.testing.assert_array_equal(ev[1], Whipple(Bicycle.benchmark().replace(c=0.06)).eigenvalues([5.0]))
    assert not np.array_equal(ev[0], ev[1])


def test_whipple_needs_a_bicycle():
    with pytest.raises(TypeError, match="Bicycle"):
        Whipple({"w": 1.0})  # type: ignore[arg-type]


def test_speeds_must_be_one_dimensional(model):
    with pytest.raises(ValueError, match="1-D"):
        model.eigenvalues(np.zeros((2, 2)))


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_non_finite_speeds_raise(model, bad):
    with pytest.raises(ValueError, match="speed"):
        model.eigenvalues([1.0, bad])
    with pytest.raises(ValueError, match="speed"):
        bikestab.eigenvalues([Bicycle.benchmark()], [bad])
    with pytest.raises(ValueError):
        model.critical_speeds(0.0, bad)


def test_state_matrix_rejects_nan_speed(model):
    with pytest.raises(ValueError, match="speed"):
        model.state_matrix([np.nan])
