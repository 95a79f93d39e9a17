"""bikestab's Whipple model against BicycleParameters' ``Meijaard2007Model``.

BicycleParameters (PyPI ``bicycleparameters``, Moore et al.) builds the same canonical
matrices from the benchmark parameters in its own code and takes LAPACK eigenvalues of
the state matrix one speed at a time: an independent implementation. Both bicycles
(``browser_jason``, ``pista_rider``) are the parameter sets that BicycleParameters itself
publishes.
"""

from __future__ import annotations

import numpy as np
import pytest

# A declared test dependency (pyproject's ``test`` extras): a missing install must fail,
# not skip. It imports cleanly under filterwarnings=error, so no warning filter is needed.
from bicycleparameters.models import Meijaard2007Model
from bicycleparameters.parameter_sets import Meijaard2007ParameterSet
from scipy.optimize import brentq, linear_sum_assignment

from bikestab import Bicycle, Whipple

from refdata import rel_err

BIKES = ["browser_jason", "pista_rider"]
SPEEDS = np.linspace(0.0, 10.0, 1001)
TOL = 1e-8
#: Half-width [m/s] of the window left out around each coalescence (double root) speed.
#: At a double root LAPACK's eigenvalues are only accurate to ~sqrt(eps) (a perturbation
#: eps of A moves a double root by sqrt(eps)), so within ~1e-6 m/s of the coalescence the
#: reference itself is worse than 1e-8; outside it the roots are simple and well separated.
COALESCENCE_WINDOW = 1e-6


def bp_model(name: str) -> Meijaard2007Model:
    params = dict(Bicycle.named(name).to_dict(), v=0.0)
    return Meijaard2007Model(Meijaard2007ParameterSet(params, True))


def bp_eigenvalues(model: Meijaard2007Model, speeds: np.ndarray) -> np.ndarray:
    evals, _ = model.calc_eigen(v=np.asarray(speeds, dtype=float))
    return np.atleast_2d(evals)


def matched_error(got: np.ndarray, want: np.ndarray) -> np.ndarray:
    """Per row, the largest ``|got - want| / max(1, |want|)`` after pairing the two
    eigenvalue sets optimally (Hungarian assignment on the distances)."""
    out = np.empty(len(got))
    for k, (g, w) in enumerate(zip(got, want, strict=True)):
        cost = np.abs(g[:, None] - w[None, :])
        i, j = linear_sum_assignment(cost)
        out[k] = rel_err(g[i], w[j]).max()
    return out


@pytest.fixture(scope="module", params=BIKES)
def pair(request):
    name = request.param
    return name, Whipple(Bicycle.named(name)), bp_model(name)


def test_browser_jason_matches_bicycleparameters_parameter_dict():
    from bicycleparameters.parameter_dicts import meijaard2007_browser_jason

    d = {k: v for k, v in meijaard2007_browser_jason.items() if k != "v"}
    assert Bicycle.named("browser_jason") == Bicycle.from_dict(d)


def test_pista_rider_matches_bicycleparameters_yaml():
    from pathlib import Path

    import bicycleparameters

    yml = Path(bicycleparameters.__file__).parent / "tests/parameter_sets/benchmark-pistarider.yml"
    assert yml.is_file(), f"{yml}: this bicycleparameters does not ship its test parameter sets"
    # BicycleParameters' own flat YAML file, read by bikestab's loader (its v: 3.0 ignored).
    assert Bicycle.from_file(yml) == Bicycle.named("pista_rider")


def test_documentation_example_at_1_m_per_s():
    # BicycleParameters' calc_eigen docstring (quoted in tests/reference/browser_jason.toml):
    # -6.74423162, -2.9146438, 3.39244999 +/- 0.61085077j at v = 1 m/s.
    want = np.array([-6.74423162, -2.9146438, 3.39244999 + 0.61085077j, 3.39244999 - 0.61085077j])
    got = Whipple(Bicycle.named("browser_jason")).eigenvalues([1.0])[0]
    assert np.all(np.abs(got.real - want.real) <= 5e-9), got
    assert np.all(np.abs(got.imag - want.imag) <= 5e-9), got


def test_canonical_matrices(pair):
    _, ours, theirs = pair
    m, c1, k0, k2 = theirs.form_reduced_canonical_matrices()
    cm = ours.canonical_matrices()
    for got, want in ((cm.M, m), (cm.C1, c1), (cm.K0, k0), (cm.K2, k2)):
        assert rel_err(got, want).max() <= 1e-12


def test_state_matrices(pair):
    _, ours, theirs = pair
    a_theirs, b_theirs = theirs.form_state_space_matrices(v=SPEEDS[::50])
    a_ours = ours.state_matrix(SPEEDS[::50])
    assert rel_err(a_ours, a_theirs).max() <= 1e-12
    assert rel_err(ours.input_matrix(), b_theirs[0]).max() <= 1e-12


def test_eigenvalues_0_to_10(pair):
    name, ours, theirs = pair
    got = ours.eigenvalues(SPEEDS)
    want = bp_eigenvalues(theirs, SPEEDS)
    coalescences = [e.speed for e in ours.critical_speeds(0.0, 10.0).events if e.kind == "coalescences"]
    assert coalescences, f"{name}: expected the weave to be born from two real roots"
    keep = np.ones(len(SPEEDS), dtype=bool)
    for vd in coalescences:
        keep &= np.abs(SPEEDS - vd) > COALESCENCE_WINDOW
    assert keep.sum() >= len(SPEEDS) - 2 * len(coalescences)
    err = matched_error(got[keep], want[keep])
    k = int(np.argmax(err))
    assert err.max() <= TOL, f"{name} at v = {SPEEDS[keep][k]}: {got[keep][k]} vs {want[keep][k]}"


def test_eigenvalues_at_and_near_coalescence(pair):
    # At the double root itself both solvers are accurate to ~sqrt(eps) * |lambda|:
    # check that looser bound there, and the full 1e-8 just outside the window.
    name, ours, theirs = pair
    vd = ours.critical_speeds(0.0, 10.0).coalescence_speed
    v = np.array([vd, vd - 1e-4, vd + 1e-4])
    err = matched_error(ours.eigenvalues(v), bp_eigenvalues(theirs, v))
    assert err[0] <= 1e-6, name
    assert err[1:].max() <= TOL, name


def _max_real(theirs: Meijaard2007Model, v: float, which: str) -> float:
    ev = bp_eigenvalues(theirs, np.array([v]))[0]
    sel = ev.imag != 0 if which == "complex" else ev.imag == 0
    return float(ev[sel].real.max())


def test_critical_speeds_against_bicycleparameters_root_finding(pair):
    # Independent: bracket and refine the sign changes of BicycleParameters' eigenvalues.
    name, ours, theirs = pair
    cs = ours.critical_speeds(0.0, 10.0)
    weave = brentq(lambda v: _max_real(theirs, v, "complex"), 2.0, cs.capsize_speed - 1.0, xtol=1e-13)
    capsize = brentq(lambda v: _max_real(theirs, v, "real"), weave + 1.0, 10.0, xtol=1e-13)
    assert abs(cs.weave_speed - weave) <= 1e-10, name
    assert abs(cs.capsize_speed - capsize) <= 1e-10, name
    assert 4.0 < cs.weave_speed < cs.capsize_speed < 10.0
