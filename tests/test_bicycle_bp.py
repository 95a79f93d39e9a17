"""BicycleParameters (BP) users at home (issue 16, items 1-3): every file BP ships, BP's
objects and parameter dicts, BP's eigenvalues, and the uncertainties BP gives.

The files are found in the installed ``bicycleparameters`` (a test dependency), so the
files of a new BP release are tested too: every file must load, by default or, for the
inertias that are not a rigid body's (``NOT_RIGID``), with ``strict=False``.
"""

from __future__ import annotations

import warnings
from pathlib import Path

import bicycleparameters as bp
import numpy as np
import pytest
import yaml
from bicycleparameters.io import load_parameter_text_file
from bicycleparameters.models import Meijaard2007Model
from bicycleparameters.parameter_dicts import meijaard2007_browser_jason, moore2019_browser_jason
from bicycleparameters.parameter_sets import Meijaard2007ParameterSet, Moore2019ParameterSet
from scipy.optimize import linear_sum_assignment

from bikestab import Bicycle, Extended, InvalidParameterError, Whipple
from bikestab import eigenvalues as bikestab_eigenvalues
from bikestab._bpcompat import TRIANGLE_K, triangle_violations, txt_value
from bikestab.errors import ParameterFileWarning

BP_DIR = Path(bp.__file__).parent
APP_DATA = BP_DIR / "app-data"
TXT_FILES = sorted(APP_DATA.glob("bicycles/*/Parameters/*Benchmark.txt"))
YML_FILES = sorted(BP_DIR.rglob("*.yml"))
BP_NAMES = sorted(p.name for p in (APP_DATA / "bicycles").iterdir() if (p / "Parameters").is_dir())
SPEEDS = np.linspace(0.0, 10.0, 101)
#: uncertainties warns about ufloats with std_dev == 0, which BP makes from "+/-0.0".
ZERO_STD = "ignore:Using UFloat objects with std_dev==0:UserWarning"

#: The shipped files whose inertias are not a rigid body's beyond any stated measurement
#: error: refused by default, they load with ``strict=False``, warning once per body and
#: inequality (a zero principal moment: "zero"), and BP computes eigenvalues for them too.
NOT_RIGID = {
    # rear frame 5.2 standard uncertainties out (> k = 3)
    "BrowserBenchmark.txt": [("rear frame", "I3 <= I1 + I2")],
    # the same rear frame, with no uncertainty given
    "benchmark-browser.yml": [("rear frame", "I3 <= I1 + I2")],
    # optimiser outputs: wheel polar inertias 4-5 x the diametral ones, a front frame with IHyy = 0
    "benchmark-extendedoptc.yml": [
        ("front frame", "zero"),
        ("rear wheel", "I3 <= I1 + I2"),
        ("front frame", "I3 <= I1 + I2"),
        ("front wheel", "I3 <= I1 + I2"),
    ],
    "benchmark-realizedopttwo.yml": [("rear wheel", "I3 <= I1 + I2")],
    "principal-extendedoptf.yml": [
        ("rear wheel", "I3 <= I1 + I2"),
        ("front frame", "I3 <= I1 + I2"),
        ("front wheel", "I3 <= I1 + I2"),
    ],
}
#: The inertia names of each body, as the warnings name them.
BODY_NAMES = {
    "rear wheel": ("IRxx", "IRyy", "IRxx", None),
    "rear frame": ("IBxx", "IByy", "IBzz", "IBxz"),
    "front frame": ("IHxx", "IHyy", "IHzz", "IHxz"),
    "front wheel": ("IFxx", "IFyy", "IFxx", None),
}
#: The shipped files whose inertias violate a triangle inequality within measurement error:
#: they load with a warning naming the body, the inequality and its margin in standard
#: uncertainties (Moore 2012's measured Yellow bicycle, front frame).
WITHIN_ERROR = {
    "YellowBenchmark.txt": ("front frame", "I3 <= I1 + I2", 0.884),
    "YellowrevBenchmark.txt": ("front frame", "I3 <= I1 + I2", 1.36),
}


def _params(paths):
    return [pytest.param(p, id=p.name) for p in paths]


def _strictness(filename):
    """The ``strict=`` a file needs: False for NOT_RIGID (refused by default), else the default."""
    if filename not in NOT_RIGID:
        return {}
    return {"strict": False}


def _margin(values, body):
    """The largest principal moment's excess over the sum of the other two [kg m^2], from
    the closed-form moments of the tensor [[xx, 0, xz], [0, yy, 0], [xz, 0, zz]]."""
    nxx, nyy, nzz, nxz = BODY_NAMES[body]
    xx, yy, zz, xz = (float(values[n]) if n else 0.0 for n in (nxx, nyy, nzz, nxz))
    rad = np.hypot(0.5 * (xx - zz), xz)
    p = sorted([0.5 * (xx + zz) + rad, 0.5 * (xx + zz) - rad, yy])
    return p[2] - p[0] - p[1]


def _check_not_rigid(filename, bike, values, messages):
    """A NOT_RIGID file is refused by default (the error says strict=False loads it); with
    strict=False it warns once per body and inequality, naming the body's inertias, the
    inequality and its margin in kg m^2, and carries an infinite tolerance."""
    found = [m for m in messages if "not a rigid body's inertia" in m]
    if filename not in NOT_RIGID:
        assert found == []
        return
    want = NOT_RIGID[filename]
    assert len(found) == len(want), found
    for (body, inequality), message in zip(want, found, strict=True):
        names = ", ".join(dict.fromkeys(n for n in BODY_NAMES[body] if n))
        assert f"{body} ({names})" in message, message
        assert "strict=False" in message and "unchanged" in message
        if inequality == "zero":
            assert "a zero principal moment" in message
        else:
            assert f"violate {inequality} by {_margin(values, body):.4g} kg m^2" in message, message
    assert bike.triangle_tolerance == np.inf and bike.core_row.shape == (1, 27)


def _load_recording(path, **kw):
    """Load, returning the bicycle and the warnings raised (all must be ParameterFileWarning)."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        bike = Bicycle.from_file(path, **kw)
    assert all(issubclass(w.category, ParameterFileWarning) for w in caught), [str(w.message) for w in caught]
    return bike, [str(w.message) for w in caught]


def matched_error(got, want):
    """Largest ``|got - want| / max(1, |want|)`` over all rows, eigenvalues paired optimally."""
    worst = 0.0
    for g, w in zip(got, want, strict=True):
        i, j = linear_sum_assignment(np.abs(g[:, None] - w[None, :]))
        worst = max(worst, float((np.abs(g[i] - w[j]) / np.maximum(1.0, np.abs(w[j]))).max()))
    return worst


def test_the_installed_package_ships_the_files():
    assert len(TXT_FILES) >= 10, TXT_FILES
    assert len(YML_FILES) >= 9, YML_FILES


# -- 1. every file ------------------------------------------------------------------------
def _refused_by_default(path):
    if path.name in NOT_RIGID:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", ParameterFileWarning)  # extra names
            with pytest.raises(
                InvalidParameterError, match=r"(strict=False|or False) \(CLI: --strict.*loads it"
            ):
                Bicycle.from_file(path)


@pytest.mark.parametrize("path", _params(TXT_FILES))
@pytest.mark.filterwarnings(ZERO_STD)
def test_every_bp_txt_file_loads_with_bp_values_and_uncertainties(path):
    _refused_by_default(path)
    bike, messages = _load_recording(path, **_strictness(path.name))
    assert bike.name == path.stem.removesuffix("Benchmark")
    want = load_parameter_text_file(str(path))
    _check_not_rigid(path.name, bike, {k: v.nominal_value for k, v in want.items()}, messages)
    messages = [m for m in messages if "not a rigid body's inertia" not in m]
    for name, value in bike.to_dict().items():
        assert value == pytest.approx(want[name].nominal_value, rel=1e-15, abs=0), name
        assert bike.uncertainty[name] == pytest.approx(want[name].std_dev, rel=1e-12, abs=0), name
    triangle = [m for m in messages if "violate" in m]
    messages = [m for m in messages if m not in triangle]
    extra = sorted(set(want) - set(bike.to_dict()))
    assert bool(extra) == bool(messages)
    for name in extra:
        assert name in messages[0]
    _check_within_error(path.name, bike, triangle)


def _check_within_error(filename, bike, triangle):
    """A file of WITHIN_ERROR warns once, naming body, inequality and margin in sigmas, and
    its bicycle carries the tolerance 3 u(margin) (the violation recomputed here)."""
    if filename not in WITHIN_ERROR:
        assert triangle == [] and bike.triangle_tolerance in (0.0, np.inf)
        return
    body, inequality, sigmas = WITHIN_ERROR[filename]
    (message,) = triangle
    assert body in message and inequality in message and f"{sigmas:.3g} x its combined" in message, message
    assert "values unchanged" in message and "strict=True" in message
    (t,) = triangle_violations(bike.to_dict(), bike.uncertainty)
    assert t.margin / t.std == pytest.approx(sigmas, abs=5e-3)
    assert bike.triangle_tolerance == pytest.approx(TRIANGLE_K * t.std, rel=1e-12)
    assert t.margin < bike.triangle_tolerance


@pytest.mark.parametrize("path", _params(YML_FILES))
def test_every_bp_yml_file_loads_and_matches_bp_eigenvalues(path):
    _refused_by_default(path)
    bike, messages = _load_recording(path, **_strictness(path.name))
    doc = yaml.safe_load(path.read_text())
    values = doc.get("values", doc)
    if "alphaD" in values:  # principal parameterization: BP's conversion
        pset = Moore2019ParameterSet(values).to_parameterization("Meijaard2007")
    else:
        pset = Meijaard2007ParameterSet(values, False)
    values = pset.parameters
    for name, value in bike.to_dict().items():
        assert value == pytest.approx(float(values[name]), rel=1e-15, abs=0), name
    assert bike.uncertainty == {}
    _check_not_rigid(path.name, bike, values, messages)
    messages = [m for m in messages if "not a rigid body's inertia" not in m]
    extra = sorted(set(values) - set(bike.to_dict()) - {"v"})
    assert [m for m in messages if all(e in m for e in extra)] if extra else not messages
    want, _ = Meijaard2007Model(pset).calc_eigen(v=SPEEDS)
    assert matched_error(np.asarray(Whipple(bike).eigenvalues(SPEEDS)), np.atleast_2d(want)) < 1e-8


def test_extra_keys_warn_naming_them():
    with pytest.warns(ParameterFileWarning, match=r"ignored parameter\(s\).*: IRzz, yB, yH, IFzz$"):
        bike = Bicycle.from_file(APP_DATA / "bicycles/Silver/Parameters/SilverBenchmark.txt")
    assert bike["IRxx"] == 0.078
    with pytest.warns(ParameterFileWarning, match=r"IGxx, IGxz, IGyy, IGzz, ISxx"):
        Bicycle.from_file(APP_DATA / "bicycles/Rigid/Parameters/RigidBenchmark.txt")


def test_bikestab_toml_and_from_dict_still_reject_unknown_names():
    with pytest.raises(InvalidParameterError, match="unknown parameter"):
        Bicycle.from_dict({**Bicycle.benchmark().to_dict(), "IRzz": 0.06})
    with pytest.warns(ParameterFileWarning, match="IRzz"):
        bike = Bicycle.from_dict({**Bicycle.benchmark().to_dict(), "IRzz": 0.06}, extra="warn")
    assert bike == Bicycle.benchmark()
    with pytest.raises(InvalidParameterError, match="extra"):
        Bicycle.from_dict(Bicycle.benchmark().to_dict(), extra="ignore")


def test_nested_layout_and_unknown_parameterization(tmp_path):
    values = Bicycle.benchmark().to_dict()
    nested = tmp_path / "nested.yml"
    nested.write_text(yaml.safe_dump({"parameterization": "benchmark", "rider": True, "values": values}))
    assert Bicycle.from_file(nested) == Bicycle.benchmark()
    other = tmp_path / "other.yml"
    other.write_text(yaml.safe_dump({"parameterization": "Moore2012", "values": values}))
    with pytest.raises(ValueError, match="parameterization 'moore2012' is not supported"):
        Bicycle.from_file(other)
    stray = tmp_path / "stray.yml"
    stray.write_text(yaml.safe_dump({"parameterization": "benchmark", "values": values, "w": 1.0}))
    with pytest.raises(ValueError, match=r"unexpected top-level keys \['w'\]"):
        Bicycle.from_file(stray)


def test_principal_file_is_bps_moore2019_browser_jason():
    # BP's principal browser+Jason file holds its moore2019_browser_jason dict to 5 digits
    # (the rounded radii of gyration move the rear-frame inertias by up to 0.6 %).
    with pytest.warns(ParameterFileWarning):
        bike = Bicycle.from_file(BP_DIR / "tests/parameter_sets/principal-browserjason.yml")
    with pytest.warns(ParameterFileWarning):
        want = Bicycle.from_bicycleparameters(Moore2019ParameterSet(moore2019_browser_jason))
    np.testing.assert_allclose(bike.values, want.values, rtol=1e-2, atol=1e-4)


# -- triangle inequality within the stated uncertainty -----------------------------------------
def test_triangle_margin_and_its_uncertainty():
    d = Bicycle.benchmark().to_dict()
    assert triangle_violations(d, {}) == []
    d["IRyy"] = 2 * d["IRxx"] + 0.004  # polar > 2 x diametral: I3 <= I1 + I2 fails by 0.004
    (v,) = triangle_violations(d, {"IRxx": 0.001, "IRyy": 0.002})
    assert v.body == "rear wheel" and v.inequality == "I3 <= I1 + I2"
    assert v.margin == pytest.approx(0.004, rel=1e-12)
    # margin = IRyy - 2 IRxx: u^2 = u(IRyy)^2 + 4 u(IRxx)^2
    assert v.std == pytest.approx(np.sqrt(0.002**2 + 4 * 0.001**2), rel=1e-12)
    assert v.within() and TRIANGLE_K == 3.0
    (v,) = triangle_violations(d, {"IRyy": 0.001})
    assert not v.within() and v.within(4.0 + 1e-9) and v.sigmas == pytest.approx(4.0)  # 4 standard uncertainties
    (v,) = triangle_violations(d, {})
    assert not v.within(1e9)  # no uncertainty stated: no tolerance


def test_triangle_uncertainty_of_a_tilted_frame_matches_finite_differences():
    d = {**Bicycle.benchmark().to_dict(), "IHxx": 0.0860, "IHyy": 0.02, "IHzz": 0.0169, "IHxz": -0.0311}
    names = ("IHxx", "IHyy", "IHzz", "IHxz")
    (v,) = triangle_violations(d, {})
    grads = []
    for n in names:
        h = 1e-7
        up, dn = triangle_violations({**d, n: d[n] + h}, {}), triangle_violations({**d, n: d[n] - h}, {})
        grads.append((up[0].margin - dn[0].margin) / (2 * h))
    u = dict(zip(names, (0.001, 0.002, 0.0005, 0.0007), strict=True))
    (v,) = triangle_violations(d, u)
    want = np.sqrt(sum((g * u[n]) ** 2 for g, n in zip(grads, names, strict=True)))
    assert v.std == pytest.approx(want, rel=1e-6)


def test_within_tolerance_loads_with_a_warning_and_strict_raises_as_today():
    yellow = APP_DATA / "bicycles/Yellow/Parameters/YellowBenchmark.txt"
    with pytest.warns(
        ParameterFileWarning, match=r"front frame .* violate I3 <= I1 \+ I2 by 0.002317 kg m\^2, 0.884 x"
    ):
        bike = Bicycle.from_file(yellow)
    want = load_parameter_text_file(str(yellow))
    assert all(bike[k] == want[k].nominal_value for k in bike.to_dict())  # never changed
    # The tolerance travels with the bicycle into every model the core builds.
    assert bike.core_row.shape == (1, 27) and bike.core_row[0, -1] == bike.triangle_tolerance
    assert np.isfinite(Whipple(bike).critical_speeds().weave_speed)
    assert Extended(bike).eigenvalues([5.0]).shape == (1, 12)
    with pytest.warns(ParameterFileWarning, match="0.884 x"):  # every copy is checked again
        assert bike.replace(c=0.07).triangle_tolerance == bike.triangle_tolerance
    with pytest.raises(InvalidParameterError, match="triangle inequality: .* exceeds the sum") as e:
        Bicycle.from_file(yellow, strict=True)
    assert e.value.field == "front_frame (IHxx, IHyy, IHzz, IHxz) inertia"
    # A tighter explicit tolerance (0.5 sigma) refuses it, naming the strict= that would accept it.
    with pytest.raises(InvalidParameterError, match=r"0.884 x .*k = 0.5.*strict=0.9 ") as e:
        Bicycle.from_file(yellow, strict=0.5)
    assert e.value.field == "front frame inertia"
    # The core refuses a row whose tolerance is smaller than the excess.
    row = bike.core_row.copy()
    row[0, -1] = 0.5 * 0.002317
    with pytest.raises(InvalidParameterError, match="by more than the triangle tolerance"):
        bikestab_eigenvalues(row, [5.0])
    for bad in (0.0, -1.0, float("inf"), float("nan")):
        with pytest.raises(InvalidParameterError, match="strict"):
            Bicycle.from_file(yellow, strict=bad)
    with pytest.raises(TypeError, match="strict"):
        Bicycle.from_file(yellow, strict="yes")


def test_browser_is_refused_unless_a_looser_tolerance_is_explicit():
    browser = APP_DATA / "bicycles/Browser/Parameters/BrowserBenchmark.txt"
    with pytest.raises(
        InvalidParameterError, match=r"rear frame .* 5.21 x .*k = 3.*strict=5.3 or False \(CLI"
    ) as e:
        Bicycle.from_file(browser)
    assert e.value.field == "rear frame inertia" and e.value.value == pytest.approx(0.03, rel=1e-9)
    with pytest.warns(ParameterFileWarning, match=r"rear frame .* 5.21 x .*k = 5.3"):
        bike = Bicycle.from_file(browser, strict=5.3)
    with pytest.warns(ParameterFileWarning, match=r"rear frame .* 5.21 x its combined .* not a rigid body's"):
        loose = Bicycle.from_file(browser, strict=False)
    assert loose == bike and loose.triangle_tolerance == np.inf
    bp_bike = _bp_bicycle("Browser")
    want, _ = bp_bike.eig(SPEEDS)
    assert matched_error(np.asarray(Whipple(bike).eigenvalues(SPEEDS)), np.asarray(want)) < 1e-8
    np.testing.assert_array_equal(Whipple(loose).eigenvalues(SPEEDS), Whipple(bike).eigenvalues(SPEEDS))


def test_strict_false_loads_any_violation_and_copies_keep_it():
    d = {**Bicycle.benchmark().to_dict(), "IRyy": 4 * 0.0603}  # an optimiser's rear wheel
    with pytest.raises(InvalidParameterError, match=r"triangle inequality.*strict=False \(CLI: --strict false\)"):
        Bicycle(d)
    with pytest.raises(InvalidParameterError, match="triangle inequality") as e:
        Bicycle(d, strict=True)
    assert "strict=False" not in str(e.value)  # strict=True asked for no violation
    with pytest.warns(ParameterFileWarning, match=r"rear wheel \(IRxx, IRyy\).*violate I3 <= I1 \+ I2 by 0.1206 kg"):
        bike = Bicycle(d, strict=False)
    assert bike["IRyy"] == 4 * 0.0603 and bike.triangle_tolerance == np.inf
    with pytest.warns(ParameterFileWarning, match="rear wheel"):  # a copy is checked with strict=False again
        assert bike.replace(c=0.07).triangle_tolerance == np.inf
    # A rigid body's inertias loaded with strict=False: no warning, no tolerance, the same row.
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        plain = Bicycle(Bicycle.benchmark().to_dict(), strict=False)
    assert plain.core_row.shape == (1, 26) and plain == Bicycle.benchmark()
    # Whipple's M does not involve IRyy: the same M as the benchmark, other C1 and K2.
    m_bike, m_bench = Whipple(bike).canonical_matrices(), Whipple(Bicycle.benchmark()).canonical_matrices()
    np.testing.assert_array_equal(m_bike.M, m_bench.M)
    assert not np.array_equal(m_bike.C1, m_bench.C1)
    # An indefinite tensor is refused whatever strict says.
    with warnings.catch_warnings(), pytest.raises(InvalidParameterError, match="positive semidefinite"):
        warnings.simplefilter("ignore", ParameterFileWarning)  # the rear wheel's, before the core's error
        Bicycle({**d, "IHxz": 0.1}, strict=False)


def test_a_singular_mass_matrix_is_a_clear_error():
    """lam = 0, c = 0, the front frame's and wheel's centres on the (vertical) steer axis and
    no front inertia about it: nothing resists steering, M22 = 0 (Meijaard et al. 2007,
    (A 15)-(A 27)); strict=False loads the semidefinite tensors, every model refuses them."""
    d = {**Bicycle.benchmark().to_dict(), "lam": 0.0, "c": 0.0, "w": 1.0, "xH": 1.0, "mH": 1.0, "mF": 1.0}
    d.update(IHzz=0.0, IHxz=0.0, IFxx=0.0)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        bike = Bicycle(d, strict=False)
    zero = [str(w.message) for w in caught if "a zero principal moment" in str(w.message)]
    assert [z.split(":")[1] for z in zero] == [" front frame (IHxx, IHyy, IHzz, IHxz)", " front wheel (IFxx, IFyy)"]
    for model in (Whipple, Extended):
        with pytest.raises(InvalidParameterError, match="mass matrix .*must be positive definite") as e:
            model(bike).eigenvalues([5.0])
        assert e.value.field == "mass matrix"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ParameterFileWarning)
        stiff = Bicycle({**d, "IHzz": 1e-3}, strict=False)
    assert Whipple(stiff).canonical_matrices().M[1, 1] == pytest.approx(1e-3, rel=1e-12)
    assert np.isfinite(Whipple(stiff).eigenvalues([5.0])).all()


# -- 2. BP objects and dicts ----------------------------------------------------------------
def _bp_bicycle(name):
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", "Using UFloat objects with std_dev==0", UserWarning)
        return bp.Bicycle(name, pathToData=str(APP_DATA))


@pytest.mark.parametrize("name", BP_NAMES)
@pytest.mark.filterwarnings(ZERO_STD)
def test_every_bp_bicycle_object_matches_bp_eigenvalues(name):
    bp_bike = _bp_bicycle(name)
    kw = _strictness(f"{name}Benchmark.txt")
    if kw:
        with pytest.raises(InvalidParameterError, match="or False"):
            Bicycle.from_bicycleparameters(bp_bike)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ParameterFileWarning)  # Silver's, Rigid's extra names
        bike = Bicycle.from_bicycleparameters(bp_bike, **kw)
        from_file = Bicycle.from_file(APP_DATA / f"bicycles/{name}/Parameters/{name}Benchmark.txt", **kw)
    assert bike.name == name
    bench = bp_bike.parameters["Benchmark"]
    assert bike.uncertainty == {k: pytest.approx(bench[k].std_dev, rel=1e-12, abs=0) for k in bike.to_dict()}
    assert bike == from_file and bike.uncertainty == pytest.approx(from_file.uncertainty, rel=1e-12)
    want, _ = bp_bike.eig(SPEEDS)
    got = Whipple(bike).eigenvalues(SPEEDS)
    assert matched_error(np.asarray(got), np.asarray(want)) < 1e-8


def test_parameter_sets_and_dicts():
    pset = Meijaard2007ParameterSet(meijaard2007_browser_jason, True)
    assert "v" in pset.parameters  # BP's speed: ignored silently, as in files
    bike = Bicycle.from_bicycleparameters(pset)
    assert bike == Bicycle.named("browser_jason")
    evals, _ = Meijaard2007Model(pset).calc_eigen(v=SPEEDS)
    assert matched_error(np.asarray(Whipple(bike).eigenvalues(SPEEDS)), np.atleast_2d(evals)) < 1e-8
    moore_set = Moore2019ParameterSet(moore2019_browser_jason)  # converted by BP's own code
    with pytest.warns(ParameterFileWarning, match="IRzz"):
        moore = Bicycle.from_bicycleparameters(moore_set)
    evals, _ = Meijaard2007Model(moore_set.to_parameterization("Meijaard2007")).calc_eigen(v=SPEEDS)
    assert matched_error(np.asarray(Whipple(moore).eigenvalues(SPEEDS)), np.atleast_2d(evals)) < 1e-8
    plain = Bicycle.from_bicycleparameters(dict(meijaard2007_browser_jason), name="bj")
    assert plain == bike and plain.name == "bj" and plain.uncertainty == {}


def test_ufloat_dict_keeps_uncertainties():
    from uncertainties import ufloat

    d = {k: ufloat(v, abs(v) * 0.01 + 1e-6) for k, v in Bicycle.benchmark().to_dict().items()}
    bike = Bicycle.from_bicycleparameters(d)
    assert bike == Bicycle.benchmark()
    assert bike.uncertainty["mB"] == pytest.approx(0.85 + 1e-6, rel=1e-12)
    assert Bicycle.from_dict(d).uncertainty == bike.uncertainty


def test_ufloats_are_duck_typed():
    class Measured:  # what uncertainties' numbers look like, without the package
        def __init__(self, v, s):
            self.nominal_value, self.std_dev = v, s

    d = {**Bicycle.benchmark().to_dict(), "c": Measured(0.08, 0.002)}
    bike = Bicycle(d)
    assert bike["c"] == 0.08 and bike.uncertainty == {"c": 0.002}


@pytest.mark.filterwarnings(ZERO_STD)
def test_models_say_how_to_convert():
    bp_bike = _bp_bicycle("Pista")
    for model in (Whipple, Extended):
        with pytest.raises(
            TypeError, match=r"needs a bikestab.Bicycle, got Bicycle from bicycleparameters.*from_bicycleparameters"
        ):
            model(bp_bike)
    with pytest.raises(TypeError, match=r"got dict: convert it with bikestab.Bicycle.from_dict"):
        Whipple(Bicycle.benchmark().to_dict())
    with pytest.raises(TypeError, match="got int"):
        Bicycle.from_bicycleparameters(3)


# -- 3. uncertainties -------------------------------------------------------------------------
def test_uncertainty_round_trip_repr_replace_and_add_mass():
    bike = Bicycle.from_dict(Bicycle.benchmark().to_dict(), uncertainty={"w": 0.002, "mB": 0.5, "mR": 0.02})
    assert bike.uncertainty == {"w": 0.002, "mR": 0.02, "mB": 0.5}
    assert "w=1.02+/-0.002" in repr(bike) and "3 with uncertainty" in repr(bike)
    d = bike.to_dict(uncertainty=True)
    assert d["uncertainty"] == bike.uncertainty and "uncertainty" not in bike.to_dict()
    back = Bicycle.from_dict(d)
    assert back == bike and back.uncertainty == bike.uncertainty
    assert Bicycle.from_dict(d, uncertainty={"w": 0.001}).uncertainty["w"] == 0.001
    assert bike.replace(w=1.05).uncertainty == {"mR": 0.02, "mB": 0.5}
    assert bike.replace(w=1.02).uncertainty == {"mR": 0.02, "mB": 0.5}  # a replaced one is dropped
    assert bike.add_mass("rear_frame", m=2.0, x=0.5, z=-0.5).uncertainty == {"w": 0.002, "mR": 0.02}
    assert bike.add_hub_motor("rear", m=1.0).uncertainty == {"w": 0.002, "mB": 0.5}
    assert "uncertainty" not in repr(Bicycle.benchmark())


def test_uncertainty_round_trips_through_toml(tmp_path):
    bike = Bicycle.from_dict(Bicycle.benchmark().to_dict(), uncertainty={"w": 0.002, "IBxz": 0.05})
    assert "[uncertainty]\nw = 0.002\nIBxz = 0.05\n" in bike.to_toml()
    assert "[uncertainty]" not in Bicycle.benchmark().to_toml()
    path = tmp_path / "measured.toml"
    path.write_text(bike.to_toml())
    back = Bicycle.from_file(path)
    assert back == bike and back.uncertainty == bike.uncertainty


def test_bad_uncertainties_are_rejected():
    d = Bicycle.benchmark().to_dict()
    with pytest.raises(InvalidParameterError, match="unknown") as e:
        Bicycle.from_dict(d, uncertainty={"IRzz": 0.1})
    assert e.value.field == "uncertainty['IRzz']"
    with pytest.raises(InvalidParameterError, match=">= 0"):
        Bicycle.from_dict(d, uncertainty={"w": -0.1})
    with pytest.raises(TypeError):
        Bicycle.from_dict(d, uncertainty={"w": "small"})


def test_txt_values_and_their_uncertainties():
    assert txt_value("0.5+/-0.1") == (0.5, 0.1)
    assert txt_value("0.5") == (0.5, None)
    v, s = txt_value("(1.20+/-0.10)e-05")
    assert v == pytest.approx(1.2e-5, rel=1e-15) and s == pytest.approx(1e-6, rel=1e-15)
    v, s = txt_value("1.0+/-0.3, 2.0+/-0.4")  # averaged as BP does: u = sqrt(0.09 + 0.16) / 2
    assert v == 1.5 and s == pytest.approx(0.25, rel=1e-15)
    with pytest.raises(ValueError):
        txt_value("1.0+/-0.3, 2.0")
