"""Bicycle parameter sets: loaders, round trips, changes and validation.

The reference bicycles are the TOML files of ``tests/reference``; the fixtures in
``tests/data`` hold the same numbers in BicycleParameters' ``*Benchmark.txt`` and flat
YAML layouts.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

import bikestab
from bikestab import PARAMETER_NAMES, Bicycle, bundled_names, parse_speeds, speed_range
from bikestab.bicycle import as_parameter_array

from refdata import read_toml

DATA = Path(__file__).parent / "data"

#: Meijaard et al. (2007), Table 1, typed in here independently of any file.
TABLE1 = {
    "w": 1.02, "c": 0.08, "lam": math.pi / 10, "g": 9.81,
    "rR": 0.3, "mR": 2.0, "IRxx": 0.0603, "IRyy": 0.12,
    "xB": 0.3, "zB": -0.9, "mB": 85.0, "IBxx": 9.2, "IByy": 11.0, "IBzz": 2.8, "IBxz": 2.4,
    "xH": 0.9, "zH": -0.7, "mH": 4.0, "IHxx": 0.05892, "IHyy": 0.06, "IHzz": 0.00708,
    "IHxz": -0.00756,
    "rF": 0.35, "mF": 3.0, "IFxx": 0.1405, "IFyy": 0.28,
}  # fmt: skip

REFERENCE_FILES = {
    "benchmark": "benchmark_bicycle.toml",
    "browser_jason": "browser_jason.toml",
    "pista_rider": "pista_rider.toml",
}


# -- construction and loaders ----------------------------------------------------------
def test_parameter_names_are_the_benchmarks():
    assert set(PARAMETER_NAMES) == set(TABLE1)
    assert len(PARAMETER_NAMES) == 26
    assert PARAMETER_NAMES[:4] == ("w", "c", "lam", "g")


def test_benchmark_equals_table1():
    bike = Bicycle.benchmark()
    assert bike.to_dict() == TABLE1
    assert bike == Bicycle.from_dict(TABLE1)
    assert bike.name == "benchmark"


def test_from_file_reference_toml_equals_benchmark(refdir):
    bike = Bicycle.from_file(refdir / "benchmark_bicycle.toml")
    assert bike == Bicycle.benchmark()
    assert bike.name == "benchmark"


@pytest.mark.parametrize("name", sorted(REFERENCE_FILES))
def test_named_equals_reference_file(refdir, name):
    bike = Bicycle.named(name)
    assert bike.name == name
    assert bike == Bicycle.from_file(refdir / REFERENCE_FILES[name])
    # Spot-check against the reference file read without bikestab.
    doc = read_toml(refdir / REFERENCE_FILES[name])
    assert bike["w"] == doc["w"]
    assert bike["IBxz"] == doc["rear_frame"]["Ixz"]
    assert bike["mF"] == doc["front_wheel"]["m"]
    assert bike["zH"] == doc["front_frame"]["z"]


def test_bundled_names():
    names = bundled_names()
    assert set(REFERENCE_FILES) <= set(names)
    assert names == sorted(names)
    for name in names:
        assert Bicycle.named(name).name == name


def test_benchmark_txt_loader():
    bike = Bicycle.from_file(DATA / "benchmarkBenchmark.txt")
    assert bike == Bicycle.benchmark()
    assert bike.name == "benchmark"  # "Benchmark" suffix dropped from the stem


def test_benchmark_txt_loader_all_ufloat_forms():
    # Spaces around +/-, trailing comment, "(m+/-u)e-03" exponent form, and v ignored.
    bike = Bicycle.from_file(DATA / "pista_riderBenchmark.txt")
    assert bike == Bicycle.named("pista_rider")
    assert bike["IHxz"] == -0.0044084941665


def test_benchmark_txt_averages_comma_separated_values(tmp_path):
    # bicycleparameters.io.load_parameter_text_file averages "a+/-u, b+/-u" values.
    text = (DATA / "benchmarkBenchmark.txt").read_text()
    text = text.replace("c = 0.08+/-0.001", "c = 0.07+/-0.001, 0.09+/-0.002")
    p = tmp_path / "avgBenchmark.txt"
    p.write_text(text)
    assert Bicycle.from_file(p)["c"] == pytest.approx(0.08, rel=1e-15)


def test_yaml_loader():
    bike = Bicycle.from_file(DATA / "benchmark.yml")
    assert bike == Bicycle.benchmark()
    assert "v: 3.0" in (DATA / "benchmark.yml").read_text()  # the extra key is ignored


def test_yaml_extension_variants(tmp_path):
    p = tmp_path / "bike.yaml"
    p.write_text((DATA / "benchmark.yml").read_text())
    assert Bicycle.from_file(p) == Bicycle.benchmark()


def test_flat_toml(tmp_path):
    p = tmp_path / "flat.toml"
    p.write_text("\n".join(f"{k} = {v!r}" for k, v in TABLE1.items()) + "\n")
    bike = Bicycle.from_file(p)
    assert bike == Bicycle.benchmark()
    assert bike.name == "flat"


@pytest.mark.parametrize("name", ["benchmark", "browser_jason", "pista_rider"])
def test_to_toml_round_trips(tmp_path, name):
    bike = Bicycle.named(name)
    p = tmp_path / "out.toml"
    p.write_text(bike.to_toml())
    back = Bicycle.from_file(p)
    assert back == bike
    assert back.name == name
    np.testing.assert_array_equal(back.values, bike.values)


def test_to_toml_round_trips_awkward_floats(tmp_path):
    bike = Bicycle.benchmark().replace(c=0.1 + 0.2, IBxz=1 / 3, zB=-0.9000000000000001)
    p = tmp_path / "odd.toml"
    p.write_text(bike.to_toml())
    assert Bicycle.from_file(p) == bike


# -- access and changes ----------------------------------------------------------------
def test_values_are_read_only_and_ordered():
    bike = Bicycle.benchmark()
    assert bike.values.shape == (26,)
    assert [bike[k] for k in PARAMETER_NAMES] == bike.values.tolist()
    with pytest.raises(ValueError):
        bike.values[0] = 2.0
    with pytest.raises(KeyError):
        bike["nope"]


def test_replace():
    bike = Bicycle.benchmark()
    new = bike.replace(c=0.06, mB=90)
    assert new["c"] == 0.06 and new["mB"] == 90.0
    assert bike["c"] == 0.08  # the original is unchanged
    assert new.name == bike.name
    assert new != bike
    rest = {k: v for k, v in new.to_dict().items() if k not in ("c", "mB")}
    assert rest == {k: v for k, v in TABLE1.items() if k not in ("c", "mB")}
    assert bike.replace() == bike
    assert hash(bike.replace()) == hash(bike)


def test_numpy_scalars_and_ints_accepted():
    d = dict(TABLE1, mB=np.float64(85.0), mR=np.int64(2), w=np.float32(1.5))
    bike = Bicycle.from_dict(d)
    assert bike["mR"] == 2.0 and bike["w"] == 1.5


def test_as_parameter_array():
    b = Bicycle.benchmark()
    assert as_parameter_array(b).shape == (1, 26)
    assert as_parameter_array([b, b]).shape == (2, 26)
    assert as_parameter_array([]).shape == (0, 26)
    arr = as_parameter_array({"c": [0.06, 0.07, 0.08], "mB": 80.0})
    assert arr.shape == (3, 26)
    np.testing.assert_array_equal(arr[:, PARAMETER_NAMES.index("c")], [0.06, 0.07, 0.08])
    np.testing.assert_array_equal(arr[:, PARAMETER_NAMES.index("mB")], 80.0)
    np.testing.assert_array_equal(arr[2], b.replace(mB=80.0).values)
    with pytest.raises(ValueError, match="nope"):
        as_parameter_array({"nope": [1.0]})
    with pytest.raises(TypeError):
        as_parameter_array([b, "benchmark"])


# -- validation: every invalid input raises, naming the field ---------------------------
@pytest.mark.parametrize("field", ["mR", "mB", "mH", "mF"])
@pytest.mark.parametrize("value", [0.0, -1.0])
def test_non_positive_mass(field, value):
    with pytest.raises(ValueError, match=rf"{field}\b.*> 0"):
        Bicycle.benchmark().replace(**{field: value})


@pytest.mark.parametrize("field", ["rR", "rF", "w"])
@pytest.mark.parametrize("value", [0.0, -0.3])
def test_non_positive_lengths(field, value):
    with pytest.raises(ValueError, match=rf"{field}\b.*> 0"):
        Bicycle.benchmark().replace(**{field: value})


@pytest.mark.parametrize("lam", [math.pi / 2, -math.pi / 2, 2.0, -3.0, math.pi])
def test_steer_axis_tilt_range(lam):
    with pytest.raises(ValueError, match=r"lam\b.*\|lam\| < pi/2"):
        Bicycle.benchmark().replace(lam=lam)


def test_steer_axis_tilt_just_inside_range_is_valid():
    assert Bicycle.benchmark().replace(lam=-1.5)["lam"] == -1.5


@pytest.mark.parametrize("field", PARAMETER_NAMES)
def test_absurd_magnitudes_are_rejected_before_computing(field):
    # 1e152 is finite but squares to overflow in the matrices: rejected with the bound.
    with pytest.raises(ValueError, match=rf"\b{field}\b.*1e6"):
        Bicycle.benchmark().replace(**{field: 1e152})


@pytest.mark.parametrize("field", ["w", "rR", "rF", "mR", "mB", "mH", "mF"])
def test_vanishing_sizes_are_rejected(field):
    with pytest.raises(ValueError, match=rf"\b{field}\b.*\[1e-6, 1e6\]"):
        Bicycle.benchmark().replace(**{field: 1e-200})


def test_negative_gravity():
    with pytest.raises(ValueError, match=r"g\b.*>= 0"):
        Bicycle.benchmark().replace(g=-9.81)


@pytest.mark.parametrize("field", PARAMETER_NAMES)
@pytest.mark.parametrize("value", [math.nan, math.inf, -math.inf])
def test_non_finite_values(field, value):
    with pytest.raises(ValueError, match=rf"\b{field}\b.*finite"):
        Bicycle.benchmark().replace(**{field: value})


@pytest.mark.parametrize(
    ("changes", "fields"),
    [
        ({"IBxz": 6.0}, "IBxz"),  # 9.2 * 2.8 - 6^2 < 0
        ({"IBxz": -5.1}, "IBxz"),
        ({"IHxz": 0.03}, "IHxz"),
        ({"IBxx": -1.0}, "IBxx"),
        ({"IHzz": 0.0}, "IHzz"),
    ],
)
def test_non_positive_definite_inertia(changes, fields):
    with pytest.raises(ValueError, match=rf"{fields}.*positive definite"):
        Bicycle.benchmark().replace(**changes)


@pytest.mark.parametrize(
    ("changes", "body"),
    [
        ({"IRyy": 2 * 0.0603 * 1.01}, "IRyy"),  # a disc: Iyy <= 2 Ixx
        ({"IFyy": 0.3}, "IFyy"),
        ({"IRxx": 0.05}, "IRxx"),  # IRyy = 0.12 > 2 * 0.05
        ({"IBzz": 25.0}, "IBzz"),  # rear frame principal moments violate the inequality
    ],
)
def test_triangle_inequality(changes, body):
    with pytest.raises(ValueError, match=rf"{body}.*triangle inequality"):
        Bicycle.benchmark().replace(**changes)


def test_triangle_inequality_boundary_is_valid():
    # A thin disc has Iyy = 2 Ixx exactly: allowed.
    Bicycle.benchmark().replace(IRyy=0.1206)


@pytest.mark.parametrize("field", ["IHxz", "w", "g", "mB"])
def test_missing_field(field):
    d = dict(TABLE1)
    del d[field]
    with pytest.raises(ValueError, match=rf"missing.*\b{field}\b"):
        Bicycle.from_dict(d)


def test_unknown_name_from_dict():
    with pytest.raises(ValueError, match=r"unknown.*'IBxy'.*allowed names"):
        Bicycle.from_dict(dict(TABLE1, IBxy=0.1))


def test_unknown_name_replace():
    with pytest.raises(ValueError, match=r"unknown.*'trail'"):
        Bicycle.benchmark().replace(trail=0.06)


def test_unknown_key_in_body_table():
    nested = read_toml_text(Bicycle.benchmark().to_toml())
    nested["rear_frame"]["Ixy"] = 0.0
    with pytest.raises(ValueError, match=r"rear_frame\.Ixy"):
        Bicycle.from_dict(nested)
    nested = read_toml_text(Bicycle.benchmark().to_toml())
    nested["front_wheel"] = 3.0
    with pytest.raises(ValueError, match="front_wheel"):
        Bicycle.from_dict(nested)


@pytest.mark.parametrize("value", ["0.08", None, True, [0.08], 1 + 0j])
def test_non_number_is_type_error(value):
    with pytest.raises(TypeError, match=r"\bc\b.*real number"):
        Bicycle.benchmark().replace(c=value)
    with pytest.raises(TypeError, match=r"\bc\b"):
        Bicycle.from_dict(dict(TABLE1, c=value))


def read_toml_text(text: str) -> dict:
    import tomllib

    return tomllib.loads(text)


# -- malformed files -------------------------------------------------------------------
def test_malformed_toml_names_line(tmp_path):
    p = tmp_path / "bad.toml"
    p.write_text("w = 1.02\nc = 0.08\nlam = = 0.3\n")
    with pytest.raises(ValueError, match=r"bad\.toml.*line 3"):
        Bicycle.from_file(p)


def test_malformed_yaml_names_line(tmp_path):
    p = tmp_path / "bad.yml"
    p.write_text("w: 1.02\nc: 0.08\nlam: [0.3\nmB: 85\n")
    with pytest.raises(ValueError, match=r"(?s)bad\.yml.*line \d"):
        Bicycle.from_file(p)


def test_yaml_not_a_mapping(tmp_path):
    p = tmp_path / "list.yml"
    p.write_text("- 1.0\n- 2.0\n")
    with pytest.raises(ValueError, match="mapping"):
        Bicycle.from_file(p)


@pytest.mark.parametrize(
    ("line", "lineno"),
    [("lam 0.3141592653589793", 17), ("lam = pi/10", 17), ("= 0.3", 17), ("lam = (0.3+/-0.1", 17)],
)
def test_malformed_benchmark_txt_names_line(tmp_path, line, lineno):
    lines = (DATA / "benchmarkBenchmark.txt").read_text().splitlines()
    assert lines[lineno - 1].startswith("lam = ")
    lines[lineno - 1] = line
    p = tmp_path / "badBenchmark.txt"
    p.write_text("\n".join(lines) + "\n")
    with pytest.raises(ValueError, match=rf"badBenchmark\.txt, line {lineno}\b"):
        Bicycle.from_file(p)


def test_benchmark_txt_duplicate_key(tmp_path):
    p = tmp_path / "dupBenchmark.txt"
    p.write_text((DATA / "benchmarkBenchmark.txt").read_text() + "c = 0.07\n")
    with pytest.raises(ValueError, match=r"line 29: c given twice"):
        Bicycle.from_file(p)


def test_invalid_value_in_file_names_file_and_field(tmp_path):
    p = tmp_path / "neg.toml"
    p.write_text(Bicycle.benchmark().to_toml().replace("m = 85.0", "m = -85.0"))
    with pytest.raises(ValueError, match=r"neg\.toml.*mB"):
        Bicycle.from_file(p)
    p = tmp_path / "str.yml"
    p.write_text((DATA / "benchmark.yml").read_text().replace("mB: 85.0", "mB: heavy"))
    with pytest.raises(TypeError, match=r"str\.yml.*mB"):
        Bicycle.from_file(p)


def test_unknown_extension(tmp_path):
    p = tmp_path / "bike.json"
    p.write_text("{}")
    with pytest.raises(ValueError, match=r"unknown parameter file type '\.json'"):
        Bicycle.from_file(p)


def test_missing_file(tmp_path):
    with pytest.raises(ValueError, match="no such parameter file"):
        Bicycle.from_file(tmp_path / "nope.toml")


def test_unknown_bundled_name():
    with pytest.raises(ValueError, match=r"no bundled bicycle 'nope'.*benchmark"):
        Bicycle.named("nope")


# -- speeds ----------------------------------------------------------------------------
def test_speed_range_includes_stop():
    v = speed_range(0.0, 10.0, 0.5)
    assert len(v) == 21 and v[0] == 0.0 and v[-1] == 10.0
    np.testing.assert_allclose(v, np.arange(21) * 0.5, rtol=0, atol=1e-12)
    v = parse_speeds("0:1:0.1")
    assert len(v) == 11 and v[-1] == 1.0
    v = parse_speeds("0:1:0.3")  # stop included even off the grid
    np.testing.assert_allclose(v, [0.0, 0.3, 0.6, 0.9, 1.0])
    assert parse_speeds("0:1").size == 101
    assert parse_speeds("2.5").tolist() == [2.5]
    assert parse_speeds(3).tolist() == [3.0]
    assert parse_speeds(np.array([1.0, 2.0])).tolist() == [1.0, 2.0]
    assert parse_speeds("3:3:1").tolist() == [3.0]


@pytest.mark.parametrize(
    ("spec", "match"),
    [
        ("a:b", "start:stop:step"),
        ("1:2:3:4", "start:stop:step"),
        ("", "start:stop:step"),
        ("0:10:0", "step.*> 0"),
        ("0:10:-1", "step.*> 0"),
        ("10:0:1", "stop.*>= start"),
        ("0:nan:1", "stop.*finite"),
        ("nan:1:0.1", "start.*finite"),
        ("0:1:inf", "step.*finite"),
        ("nan", "finite"),
        ("inf", "finite"),
        (math.nan, "finite"),
        (np.array([1.0, math.nan]), "finite"),
    ],
)
def test_bad_speed_strings(spec, match):
    with pytest.raises(ValueError, match=match):
        parse_speeds(spec)


def test_package_exports():
    assert set(bikestab.__all__) >= {"Bicycle", "Whipple", "eigenvalues", "parse_speeds"}
