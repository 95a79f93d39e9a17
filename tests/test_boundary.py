"""The Python/Rust boundary: the extended-model handle, the stacked parameter sets, option
strings as enums, the study columns and the structured InvalidParameterError."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import bikestab as bs
from bikestab import _core
from bikestab.errors import InvalidParameterError, invalid
from bikestab.studies import evaluate_points, parameter_arrays
from bikestab.studies.factorial import INDEX_FIELDS

from refdata import read_toml

#: The benchmark's weave speed [m/s] from the 40-digit recomputation of Meijaard et al. (2007)
#: (tests/reference/benchmark_matrices.toml).
WEAVE_SPEED = read_toml(Path(__file__).resolve().parent / "reference" / "benchmark_matrices.toml")["weave_speed"]


def _sets(n: int = 3, compliance: bool = True) -> dict[str, np.ndarray | None]:
    bike = bs.Bicycle.benchmark()
    c = np.linspace(0.06, 0.10, n)
    return parameter_arrays(
        "extended" if compliance else "rigid",
        bike.to_dict(),
        bs.Tyre.nominal().to_dict(),
        bs.Tyre.nominal().to_dict(),
        bs.Compliance.nominal().to_dict(),
        0.5,
        {"c": c},
        n,
    )


# -- the handle ----------------------------------------------------------------------


def test_handle_eigenvalues_are_those_of_its_state_matrices() -> None:
    model = bs.Extended(bs.Bicycle.benchmark(), c_delta=0.5)._model
    speeds = np.array([2.0, 6.0, 11.0])
    ev = model.eigenvalues(speeds)
    assert ev.shape == (3, 12) and model.n_states == 12 and not model.rigid_front
    for k, a in enumerate(model.state_matrices(speeds)):
        ref = np.linalg.eigvals(a)
        ref = ref[np.lexsort((-ref.imag, ref.real))]
        np.testing.assert_allclose(ev[k], ref, rtol=1e-9, atol=1e-9)


def test_handle_and_batch_agree_bit_for_bit() -> None:
    sets = _sets(3)
    speeds = np.array([1.0, 5.0, 9.0])
    batch = _core.extended_eigenvalues(sets, speeds, threads=1)
    for i in range(3):
        arrays = (sets[k] for k in ("bikes", "front", "rear", "compliance", "c_delta"))
        one = _core.ExtendedModel(*(None if a is None else a[i] for a in arrays), *sets["lags"],
                                  None if sets["aero"] is None else sets["aero"][0])  # fmt: skip
        assert np.array_equal(one.eigenvalues(speeds), batch[i])
    rigid = _sets(2, compliance=False)
    assert _core.extended_eigenvalues(rigid, speeds).shape == (2, 3, 10)


def test_handle_is_validated_once_when_built() -> None:
    bike, tyre = bs.Bicycle.benchmark(), bs.Tyre.nominal()
    with pytest.raises(InvalidParameterError, match="c_delta") as e:
        _core.ExtendedModel(bike.values, tyre.values, tyre.values, None, -1.0)
    assert (e.value.field, e.value.value) == ("c_delta", -1.0)
    bad = tyre.values.copy()
    bad[0] = -1.0
    with pytest.raises(InvalidParameterError) as e:
        _core.ExtendedModel(bike.values, tyre.values, bad, None, 0.0)
    assert e.value.field == "rear tyre C_alpha" and e.value.value == -1.0
    with pytest.raises(ValueError, match="shape"):
        _core.ExtendedModel(bike.values[:5], tyre.values, tyre.values, None, 0.0)


def test_parameter_sets_errors_name_the_key() -> None:
    speeds = np.array([5.0])
    with pytest.raises(TypeError, match="dict"):
        _core.extended_eigenvalues([1, 2], speeds)
    with pytest.raises(KeyError, match="bikes"):
        _core.extended_eigenvalues({"front": None}, speeds)
    with pytest.raises(KeyError, match="tyres"):
        _core.extended_eigenvalues({**_sets(1), "tyres": None}, speeds)
    sets = _sets(2)
    with pytest.raises(ValueError, match="needs a compliance"):
        _core.study_indexes("extended", {**sets, "compliance": None}, 0.0, 10.0, 1e-6)
    with pytest.raises(ValueError, match="batch of 2 bicycles"):
        _core.extended_eigenvalues({**sets, "c_delta": np.zeros(3)}, speeds)


# -- option strings ---------------------------------------------------------------------


def test_model_kinds_and_study_columns_come_from_rust() -> None:
    assert _core.MODEL_KINDS == ("whipple", "extended", "rigid")
    assert INDEX_FIELDS == _core.STUDY_INDEX_COLUMNS == _core.STUDY_COLUMNS[: len(INDEX_FIELDS)]
    assert _core.STUDY_COLUMNS[len(INDEX_FIELDS) :] == ("tolerance", "n_solves")


def test_a_bad_option_string_lists_the_allowed_values() -> None:
    sets = _sets(1)
    with pytest.raises(InvalidParameterError, match=r"model = 'bogus': allowed 'whipple', 'extended', 'rigid'") as e:
        _core.study_indexes("bogus", sets, 0.0, 10.0, 1e-6)
    assert (e.value.field, e.value.value, e.value.allowed) == ("model", "bogus", _core.MODEL_KINDS)
    with pytest.raises(InvalidParameterError) as e:
        bs.Bicycle.benchmark().add_mass("seat_post", m=1.0)
    assert (e.value.field, e.value.value, e.value.allowed) == ("frame", "seat_post", ("rear_frame", "front_frame"))
    with pytest.raises(InvalidParameterError) as e:
        bs.Extended(bs.Bicycle.benchmark()).simulate(1.0, 0.01, speed=5.0, method="fast")
    assert (e.value.field, e.value.allowed) == ("method", ("auto", "exact", "adaptive"))
    with pytest.raises(TypeError):
        _core.study_indexes(3, sets, 0.0, 10.0, 1e-6)


def test_study_table_weave_speed_matches_the_exact_quartic() -> None:
    bikes = np.stack([bs.Bicycle.benchmark().values, bs.Bicycle.benchmark().replace(c=0.09).values])
    full = evaluate_points("whipple", bikes, None, None, None, None, 0.0, 10.0, full=True)
    exact = evaluate_points("whipple", bikes, None, None, None, None, 0.0, 10.0)
    assert set(_core.STUDY_COLUMNS) <= set(full)
    np.testing.assert_allclose(full["weave_speed"], exact["weave_speed"], rtol=1e-8)
    assert abs(full["weave_speed"][0] - WEAVE_SPEED) < 1e-10  # DESIGN.md: critical speeds to 1e-10 m/s
    assert np.isnan(full["wobble_area"]).all() and np.isnan(full["wobble_unstable"]).all()


# -- InvalidParameterError ----------------------------------------------------------------


def test_rust_raised_error_carries_field_value_and_allowed() -> None:
    with pytest.raises(ValueError, match=r"mB\b.*> 0") as e:
        bs.Bicycle.benchmark().replace(mB=-2.0)
    err = e.value
    assert isinstance(err, bs.InvalidParameterError) and isinstance(err, ValueError)
    assert (err.field, err.value) == ("mB", -2.0)
    assert isinstance(err.allowed, str) and "> 0" in err.allowed


def test_rust_unknown_name_lists_the_known_names() -> None:
    ss = bs.Whipple(bs.Bicycle.benchmark())._core_state_space()
    with pytest.raises(InvalidParameterError, match="wobble") as e:
        ss.mode_shape("wobble", 5.0)
    assert e.value.field == "wobble" and e.value.value is None
    assert "weave" in e.value.allowed and "capsize" in e.value.allowed


def test_python_raised_error_has_the_same_attributes() -> None:
    with pytest.raises(ValueError, match=r"unknown.*'trail'") as e:
        bs.Bicycle.benchmark().replace(trail=0.08)
    assert isinstance(e.value, InvalidParameterError)
    assert (e.value.field, e.value.value, e.value.allowed) == ("trail", 0.08, bs.PARAMETER_NAMES)
    with pytest.raises(InvalidParameterError, match="level 'medium'") as e:
        bs.Tyre.level("medium")
    assert (e.value.field, e.value.value, e.value.allowed) == ("level", "medium", ("nominal", "low", "high"))
    with pytest.raises(InvalidParameterError, match="missing tyre parameter.*C_Mx") as e:
        bs.Tyre.from_dict({k: v for k, v in bs.Tyre.nominal().to_dict().items() if k != "C_Mx"})
    assert (e.value.field, e.value.value) == ("C_Mx", None)


def test_invalid_helper_message_and_defaults() -> None:
    e = invalid("tyres", "sticky", ["linear", "saturating"])
    assert str(e) == "tyres = 'sticky': allowed 'linear', 'saturating'"
    assert e.allowed == ("linear", "saturating")
    e = invalid("k_beta", -1.0, "must be > 0")
    assert (str(e), e.allowed) == ("k_beta = -1.0: must be > 0", "must be > 0")
    bare = InvalidParameterError("plain")
    assert (bare.field, bare.value, bare.allowed) == (None, None, None)
