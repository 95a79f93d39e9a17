"""Fuzz tests of the file loaders (parameter files in TOML, YAML and text, vehicle files,
grid specs): a valid file with one value or line replaced by something hostile either
loads into finite parameters or raises a ValueError/TypeError naming the file."""

from __future__ import annotations

import tempfile
from pathlib import Path

import pytest
from fuzzing import check
from hypothesis import given
from hypothesis import strategies as st

from bikestab import Bicycle, Vehicle
from bikestab.studies.grid import grid_from_spec

# a file with names bikestab does not use loads with a warning naming them (tested elsewhere)
pytestmark = pytest.mark.filterwarnings("ignore::bikestab.errors.ParameterFileWarning")

BIKE = Bicycle.benchmark()
NAMES = [k for k in BIKE.to_dict() if k != "name"]
TMP = Path(tempfile.mkdtemp(prefix="bikestab-fuzz-"))

#: Replacement text for one value: numbers in every spelling, junk, structure.
TOKENS = st.one_of(
    st.sampled_from(["8.5e1", "1e400", "-1e400", "nan", "inf", ".inf", "1_0", "0x10", "1.0+/-garbage", "1.0+/-0.1",
                     "(1.0+/-0.1)e-3", "''", '""', "[]", "{}", "[1, 2]", "true", "null", "~", "- 1", "1,2", "é",
                     "1e-400", "0", "-0", "[" * 60, "{a: [b: {c: ", "!!python/object:os.system", "&a [*a]"]),
    st.text(max_size=10),
    st.floats(allow_nan=False).map(repr),
)


def _write(name: str, text: str | bytes) -> Path:
    p = TMP / name
    p.write_bytes(text if isinstance(text, bytes) else text.encode("utf-8", "surrogatepass"))
    return p


@given(st.sampled_from(NAMES), TOKENS)
def test_flat_toml(name, token) -> None:
    text = "".join(f"{k} = {token if k == name else repr(v)}\n" for k, v in BIKE.to_dict().items() if k != "name")
    p = _write("fuzz.toml", text)
    check(lambda: Bicycle.from_file(p).values, ["fuzz.toml"], str(TMP))


@given(st.sampled_from(NAMES), TOKENS)
def test_yaml(name, token) -> None:
    text = "".join(f"{k}: {token if k == name else repr(v)}\n" for k, v in BIKE.to_dict().items() if k != "name")
    p = _write("fuzz.yml", text)
    check(lambda: Bicycle.from_file(p).values, ["fuzz.yml"], str(TMP))


@given(st.sampled_from(NAMES), TOKENS)
def test_benchmark_txt(name, token) -> None:
    text = "".join(f"{k} = {token if k == name else repr(v)}\n" for k, v in BIKE.to_dict().items() if k != "name")
    p = _write("fuzzBenchmark.txt", text)
    check(lambda: Bicycle.from_file(p).values, ["fuzzBenchmark.txt"], str(TMP))


@given(st.binary(max_size=200), st.sampled_from(["raw.toml", "raw.yml", "rawBenchmark.txt"]))
def test_raw_bytes(data, name) -> None:
    p = _write(name, data)
    check(lambda: Bicycle.from_file(p).values, [name], str(TMP))


@given(st.sampled_from(["[steering]\nc_delta = {t}\n", "[tyres.front]\nC_alpha = {t}\n", "[compliance]\nk_beta = {t}\n",
                        "[saddle]\nx = {t}\nz = 0.5\n", "model = {t}\n", "{t} = 1\n"]), TOKENS)  # fmt: skip
def test_vehicle_file(section, token) -> None:
    p = _write("fuzzvehicle.toml", BIKE.to_toml() + section.replace("{t}", token))
    check(lambda: Vehicle.from_file(p).describe(), ["fuzzvehicle.toml"], str(TMP))


@given(st.sampled_from(["c = {t}\n", "c = [{t}]\n", "c = {{ start = 0.06, stop = 0.1, num = {t} }}\n",
                        "{t} = [0.1]\n"]), TOKENS,
       st.sampled_from(["", 'model = "rigid"\n', "speeds = [0.0, 1e5]\n", "chunk_size = 0\n", "rtol = 2\n"]),
       )  # fmt: skip
def test_grid_spec(line, token, head) -> None:
    p = _write("fuzzgrid.toml", head + "[params]\n" + line.replace("{t}", token))
    if "num" in line and token.isdigit() and int(token) > 4:
        return  # a valid spec that would compute many points: not a cheap example
    # NaN in a grid's table means "none in the range" (no weave speed): only errors are checked
    check(lambda: grid_from_spec(p) is None, ["fuzzgrid.toml"], str(TMP))
