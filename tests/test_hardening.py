"""The cases of issue 15 (items 2-4, 6, 7), each checked against the behaviour it asks for:
sizes refused with the memory they would need, no silent NaN, valid tiny speeds that
compute, and bad arguments that are one ValueError/TypeError naming the argument."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import bikestab as bs
from bikestab import Bicycle, Extended, InvalidParameterError, Whipple, parse_speeds
from bikestab.limits import MAX_BYTES, format_bytes
from bikestab.studies.grid import grid_from_spec


@pytest.fixture(scope="module")
def bike() -> Bicycle:
    return Bicycle.benchmark()


# -- item 2: sizes that drive an allocation ---------------------------------------------
def test_a_huge_speed_range_says_how_much_it_would_need() -> None:
    with pytest.raises(InvalidParameterError, match=r"would need 6\.94 EiB for 1e\+18 speeds; at most 1 GiB") as e:
        parse_speeds("0:1e9:1e-9")
    assert e.value.field == "speeds"
    # 4e8 speeds of 8 bytes: 2.98 GiB, refused before the array exists
    with pytest.raises(InvalidParameterError, match=r"would need 2\.98 GiB"):
        parse_speeds("0:4e8:1")
    assert parse_speeds("0:1e3:0.001").size == 1_000_001  # 8 MB: fine


def test_format_bytes_against_hand_values() -> None:
    assert format_bytes(8e18) == "6.94 EiB"  # 8e18 / 2**60 = 6.939
    assert format_bytes(1e12 * 8) == "7.28 TiB"  # 8e12 / 2**40 = 7.276
    assert format_bytes(MAX_BYTES) == "1 GiB"


def test_a_grid_spec_with_a_huge_num_is_refused_before_linspace(tmp_path: Path) -> None:
    spec = tmp_path / "g.toml"
    spec.write_text("[params]\nc = { start = 0.06, stop = 0.1, num = 1000000000000 }\n")
    with pytest.raises(InvalidParameterError, match=r"params\.c\.num = 1000000000000: would need 7\.28 TiB"):
        grid_from_spec(spec)
    # the product of modest axes is checked too: 3000^3 points x 128 bytes = 3.2 TiB
    axes = "".join(f"{p} = {{ start = 0.1, stop = 0.2, num = 3000 }}\n" for p in ("c", "w", "rR"))
    spec.write_text("[params]\n" + axes)
    with pytest.raises(InvalidParameterError, match=r"would need 3\.14 TiB for 2\.7e\+10 grid points"):
        grid_from_spec(spec)


def test_eig_cli_with_a_huge_speed_range_is_one_line(tmp_path: Path) -> None:
    p = subprocess.run([sys.executable, "-m", "bikestab.cli", "eig", "benchmark", "--speeds", "0:4e8:1"],
                       capture_output=True, text=True, timeout=120)  # fmt: skip
    assert p.returncode == 2, p.stderr
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and "would need 2.98 GiB" in lines[0], p.stderr


def test_simulate_under_ulimit_is_a_clean_error_not_an_abort(tmp_path: Path) -> None:
    # issue 15: exit 134 (SIGABRT from a failed Rust allocation) before the limit
    cmd = (f"ulimit -v 6000000; exec {sys.executable} -m bikestab.cli simulate benchmark --model extended "
           f"--speed 13 --t-end 99999 --dt 0.001 --out {tmp_path / 'x.csv'}")  # fmt: skip
    p = subprocess.run(["bash", "-c", cmd], capture_output=True, text=True, timeout=300)
    assert p.returncode == 2, (p.returncode, p.stderr[-500:])
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and "would need" in lines[0] and "dt_out" in lines[0], p.stderr
    assert not (tmp_path / "x.csv").exists()


# -- item 3: no silent NaN ----------------------------------------------------------------
def test_eigenvalues_beyond_the_speed_limit_are_refused(bike: Bicycle) -> None:
    for model in (Whipple(bike), Extended(bike)):
        with pytest.raises(InvalidParameterError, match=r"speeds = 1e\+26: .*\|x\| <= 1e6 m/s"):
            model.eigenvalues([1.0, 1e26])
    # at the limit the Whipple quartic is still right: trace of A = sum of eigenvalues
    w = Whipple(bike)
    ev = w.eigenvalues([1e6])[0]
    a = w.state_matrix([1e6])[0]
    assert np.all(np.isfinite(ev))
    assert abs(ev.sum().real - np.trace(a)) <= 1e-9 * np.abs(ev).sum()


def test_eig_cli_at_a_huge_speed_exits_2() -> None:
    p = subprocess.run([sys.executable, "-m", "bikestab.cli", "eig", "benchmark", "--speeds", "1e26"],
                       capture_output=True, text=True, timeout=120)  # fmt: skip
    assert p.returncode == 2 and "1e6 m/s" in p.stderr and len(p.stderr.strip().splitlines()) == 1, p.stderr


def test_an_unstable_simulation_stops_and_says_when(bike: Bicycle, tmp_path: Path) -> None:
    # issue 15's case (--speed 5, 2000 s): every value written is finite
    out = tmp_path / "x.csv"
    p = subprocess.run([sys.executable, "-m", "bikestab.cli", "simulate", "benchmark", "--speed", "5",
                        "--t-end", "2000", "--dt", "0.01", "--out", str(out)],
                       capture_output=True, text=True, timeout=300)  # fmt: skip
    assert p.returncode == 0, p.stderr
    assert np.all(np.isfinite(np.loadtxt(out, delimiter=",", skiprows=1)))
    # the weave is unstable at 2 m/s: the states pass 1e100 before t = 5000 s and overflow
    p = subprocess.run([sys.executable, "-m", "bikestab.cli", "simulate", "benchmark", "--speed", "2",
                        "--t-end", "5000", "--dt", "0.01", "--out", str(out)],
                       capture_output=True, text=True, timeout=300)  # fmt: skip
    assert p.returncode == 2, p.stderr
    assert "leaves the linear range at t = " in p.stderr and "t_end < " in p.stderr, p.stderr
    assert len(p.stderr.strip().splitlines()) == 1
    with pytest.raises(InvalidParameterError, match=r"must satisfy \|v\| <= 1e6 m/s"):
        Whipple(bike).simulate(1.0, 0.01, speed=1e300)


# -- item 4: tiny speeds, wide sweeps ------------------------------------------------------
@pytest.mark.parametrize("v", [1e-300, 1e-291, 1e-250, 1e-200, -1e-200, 1e-149, 1e-100])
def test_tiny_speeds_compute_the_zero_speed_limit(bike: Bicycle, v: float) -> None:
    for model in (Extended(bike), Extended(bike, rigid_front=True)):
        got = model.eigenvalues([v])[0]
        assert np.array_equal(got, model.eigenvalues([0.0])[0])
        # independent check: LAPACK on A(0)
        want = np.linalg.eigvals(model.state_matrix([0.0])[0])
        assert np.abs(np.sort_complex(got) - np.sort_complex(want)).max() < 1e-9 * np.abs(want).max()


def test_indexes_from_a_tiny_negative_speed(bike: Bicycle) -> None:
    for model in (Extended(bike), Extended(bike, rigid_front=True)):
        a = model.indexes(-1e-200, 10.0).self_stability_range
        b = model.indexes(0.0, 10.0).self_stability_range
        assert np.isfinite(a) and abs(a - b) <= 1e-9


def test_wide_sweeps_are_refused_up_front_with_the_supported_range(bike: Bicycle) -> None:
    for model in (Whipple(bike), Extended(bike)):
        with pytest.raises(InvalidParameterError, match=r"v_max = 100000: mode tracking .* \|v\| <= 1e4 m/s"):
            model.indexes(0.0, 1e5)
    assert np.isfinite(Whipple(bike).indexes(0.0, 1e4).self_stability_range)


# -- item 6: exception types and messages --------------------------------------------------
@pytest.mark.parametrize(
    ("call", "kind", "name"),
    [
        (lambda b: b.replace(c=10**400), ValueError, "c"),
        (lambda b: Whipple(b).eigenvalues([1.0], threads=2**63), ValueError, "threads"),
        (lambda b: Whipple(b).eigenvalues([1.0], threads=1.5), TypeError, "threads"),
        (lambda b: b.add_mass(None, m=1), TypeError, "body"),
        (lambda b: b.add_mass(m=1, inertia=5.0), TypeError, "inertia"),
        (lambda b: Bicycle.from_file("x" * 5000 + ".toml"), ValueError, "parameter file"),
        (lambda b: bs.Vehicle.load("x" * 5000), ValueError, "bundled"),
        (lambda b: Whipple(b).indexes("1.0", True), TypeError, "v_min"),
    ],
)
def test_bad_arguments_are_one_clean_error(bike: Bicycle, call, kind: type, name: str) -> None:
    with pytest.raises(kind) as e:
        call(bike)
    assert type(e.value) in (kind, InvalidParameterError) and name in str(e.value)
    assert len(str(e.value)) <= 300


def test_huge_values_are_shortened_in_messages(bike: Bicycle) -> None:
    with pytest.raises(InvalidParameterError) as e:
        bike.replace(c=1e300)
    assert str(e.value).startswith("c = 1e300: ") and len(str(e.value)) < 80


def test_deeply_nested_yaml_and_latin1_toml_name_the_file(tmp_path: Path) -> None:
    deep = tmp_path / "deep.yml"
    deep.write_text("c: " + "[" * 100_000)
    with pytest.raises(ValueError, match=r"deep\.yml: malformed YAML: nested deeper than 100"):
        Bicycle.from_file(deep)
    latin = tmp_path / "latin.toml"
    latin.write_bytes("name = 'caf\u00e9'\nc = 0.08\n".encode("latin-1"))
    with pytest.raises(ValueError, match=r"latin\.toml: not UTF-8 text"):
        Bicycle.from_file(latin)


# -- item 7: one rule for numbers ------------------------------------------------------------
def test_txt_values_must_be_decimal_numbers(tmp_path: Path, bike: Bicycle) -> None:
    good = "".join(f"{k} = {v!r}\n" for k, v in bike.to_dict().items() if k != "name")
    for bad in ("1.0+/-garbage", "1.0 +/- ", "1_0", "0x10", "1.0garbage"):
        p = tmp_path / "mineBenchmark.txt"
        p.write_text(good.replace(f"w = {bike['w']!r}", f"w = {bad}"))
        with pytest.raises(ValueError, match=r"mineBenchmark\.txt, line \d+"):
            Bicycle.from_file(p)


def test_yaml_exponent_without_a_dot_is_a_number(tmp_path: Path, bike: Bicycle) -> None:
    # PyYAML (YAML 1.1) reads 8.5e1 and 1e0 as strings; YAML 1.2 and TOML as numbers
    lines = [f"{k}: {v!r}" for k, v in bike.to_dict().items() if k != "name"]
    text = "\n".join(lines).replace(f"mB: {bike['mB']!r}", "mB: 8.5e1").replace(f"w: {bike['w']!r}", "w: 1.02e0")
    p = tmp_path / "bike.yml"
    p.write_text(text)
    b = Bicycle.from_file(p)
    assert b["mB"] == 85.0 and b["w"] == 1.02
    p.write_text(text.replace("mB: 8.5e1", "mB: '85'"))
    with pytest.raises(TypeError, match=r"mB must be a real number, got str"):
        Bicycle.from_file(p)


@pytest.mark.parametrize("bad", [True, "1.0", None, [1.0, "2"], {"a": 1}])
def test_speeds_are_numbers_everywhere(bike: Bicycle, bad) -> None:
    with pytest.raises(TypeError, match="speeds"):
        Whipple(bike).eigenvalues(bad)
    if not isinstance(bad, str):  # a string is a "start:stop:step" spec there
        with pytest.raises(TypeError, match="speeds"):
            parse_speeds(bad)
