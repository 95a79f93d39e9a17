"""bikestab.Vehicle: loading, where each part came from, overrides, the one model builder,
and the model kinds defined once (bikestab.kinds)."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

import bikestab
from bikestab import Bicycle, Compliance, Extended, Tyre, Vehicle, Whipple
from bikestab.kinds import MODEL_KINDS, check_kind

DATA = Path(__file__).parent / "data"
NOMINAL = "nominal (Doria & Roa 2017)"


def test_kinds_are_defined_once() -> None:
    from bikestab import studies
    from bikestab.explorer import compute
    from bikestab.studies import grid

    assert MODEL_KINDS == ("whipple", "extended", "rigid")
    assert grid.MODELS is MODEL_KINDS and compute.MODELS is MODEL_KINDS
    with pytest.raises(ValueError, match=r"^kind = 'bicycle': expected one of whipple, extended, rigid$"):
        check_kind("bicycle")
    with pytest.raises(ValueError, match=r"^model = 3: expected one of"):
        studies.evaluate_points(3, np.zeros((1, 26)), None, None, None, np.zeros(1), 0.0, 1.0)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="model = 'whipple': expected one of extended, rigid"):
        from bikestab.studies.factorial import run_factorial

        run_factorial([Bicycle.benchmark()], None, model="whipple")  # type: ignore[arg-type]


@pytest.mark.parametrize("name", bikestab.bundled_names())
def test_every_bundled_vehicle_carries_its_parts(name: str) -> None:
    v = Vehicle.load(name)
    assert v == Vehicle.named(name) == bikestab.vehicle(name)
    assert v.bike == Bicycle.named(name)
    assert set(v.sources) == {"bike", "tyres", "compliance", "c_delta", "saddle", "aero", "rider_lean"}
    if name == "electra_glide":
        assert v.sources["tyres"] == v.sources["compliance"] == v.sources["c_delta"] == "from electra_glide"
        assert v.tyre.C_alpha == pytest.approx(5.7868737308213145, rel=1e-15) and v.c_delta > 3.8
        assert v.compliance is not None and v.compliance.k_beta == 1e5
    else:  # a bicycle file without [tyre] / [compliance] / [steering]: the documented nominal parts
        assert v.front_tyre == v.rear_tyre == Tyre.nominal() and v.compliance == Compliance.nominal()
        assert v.sources["tyres"] == v.sources["compliance"] == NOMINAL
        assert v.c_delta == 0.0 and v.sources["c_delta"] == "none"


def test_load_reads_every_file_type(tmp_path: Path) -> None:
    for f in ("benchmark.yml", "pista_riderBenchmark.txt"):
        v = Vehicle.load(str(DATA / f))
        assert v.bike == Bicycle.from_file(DATA / f)
        assert v.sources["bike"] == f"from {DATA / f}" and v.sources["tyres"] == NOMINAL
    # A TOML with separate front and rear tyres.
    front, rear = Tyre.nominal().replace(C_alpha=10.0), Tyre.nominal().replace(C_alpha=14.0)
    tables = "".join(f"[{k}]\n" + "".join(f"{n} = {x!r}\n" for n, x in t.to_dict().items())
                     for k, t in (("front_tyre", front), ("rear_tyre", rear)))  # fmt: skip
    path = tmp_path / "two.toml"
    path.write_text(Bicycle.benchmark().to_toml() + tables + "[steering]\nc_delta = 0.5\n", encoding="utf-8")
    v = Vehicle.load(path)
    assert (v.front_tyre, v.rear_tyre, v.c_delta) == (front, rear, 0.5)
    assert v.sources["tyres"] == f"from {path}" and v.sources["compliance"] == NOMINAL
    m = v.model("extended")
    assert isinstance(m, Extended) and (m.front_tyre, m.rear_tyre) == (front, rear)
    # The model is Extended's with the same parts, in the (front, rear) order.
    want = Extended(v.bike, tyre=(front, rear), compliance=Compliance.nominal(), c_delta=0.5)
    np.testing.assert_array_equal(m.eigenvalues([3.0, 9.0]), want.eigenvalues([3.0, 9.0]))
    swapped = Extended(v.bike, tyre=(rear, front), c_delta=0.5)
    assert not np.array_equal(m.eigenvalues([9.0]), swapped.eigenvalues([9.0]))
    path.write_text(Bicycle.benchmark().to_toml() + "[tyre]\nC_alpha = 1\n" + tables, encoding="utf-8")
    with pytest.raises(ValueError, match="not both"):
        Vehicle.load(path)
    with pytest.raises(ValueError, match="neither a bundled bicycle"):
        Vehicle.load("no_such_bike")
    with pytest.raises(TypeError, match="vehicle must be"):
        Vehicle.load(3)  # type: ignore[arg-type]


def test_model_kinds_and_overrides() -> None:
    eg = Vehicle.named("electra_glide")
    assert isinstance(eg.model(), Whipple) and eg.kind == "whipple"
    rigid, ext = eg.model("rigid"), eg.model("extended")
    assert isinstance(rigid, Extended) and rigid.rigid_front and rigid.n_states == 10
    assert isinstance(ext, Extended) and not ext.rigid_front and ext.compliance == eg.compliance
    assert ext.c_delta == eg.c_delta and ext.front_tyre == eg.tyre
    # extended() is model("extended") / model("rigid").
    np.testing.assert_array_equal(eg.extended().eigenvalues([20.0]), ext.eigenvalues([20.0]))
    np.testing.assert_array_equal(eg.extended(rigid_front=True).eigenvalues([20.0]), rigid.eigenvalues([20.0]))
    assert eg.with_kind("rigid").model().n_states == 10
    with pytest.raises(ValueError, match="kind = 'bicycle'"):
        eg.model("bicycle")
    # Overrides: immutable copies, and the sources say so.
    low = eg.with_tyre(Tyre.level("low"), source="low level")
    assert low.tyre == low.rear_tyre == Tyre.level("low") and eg.tyre != low.tyre
    assert low.sources["tyres"] == "low level" and low.sources["compliance"] == "from electra_glide"
    assert low.describe("rigid").startswith("tyres: low level; compliance: none (rigid front); c_delta: 3.8194")
    rigid_front = eg.with_compliance(None)
    assert rigid_front.sources["compliance"] == "none (rigid front)"
    np.testing.assert_array_equal(rigid_front.model("extended").eigenvalues([20.0]), rigid.eigenvalues([20.0]))
    assert eg.with_c_delta(0.0).model("rigid").c_delta == 0.0 and eg.c_delta > 0
    with pytest.raises(dataclasses.FrozenInstanceError):
        eg.c_delta = 1.0  # type: ignore[misc]
    with pytest.raises(ValueError, match="c_delta"):  # the core's message, when the model is built
        eg.with_c_delta(-1.0).model("rigid")
    with pytest.raises(TypeError, match="front_tyre must be a Tyre"):
        eg.replace(front_tyre=None)
    assert eg.describe() == "bike: from electra_glide; Whipple model (no tyres, compliance or damper)"


def test_legacy_tuple_view() -> None:
    eg = bikestab.vehicle("electra_glide")
    bike, tyre, compliance, c_delta = eg[:4]
    assert (bike, tyre, compliance, c_delta) == (eg.bike, eg.tyre, eg.compliance, eg.c_delta)
    b, t, c, d, saddle = eg
    assert saddle == eg.saddle == (0.406146, -1.01854) and len(eg) == 5


def test_pickle_and_copy() -> None:
    import copy
    import pickle

    eg = Vehicle.named("electra_glide").with_kind("rigid")
    for other in (pickle.loads(pickle.dumps(eg)), copy.deepcopy(eg)):
        assert other == eg and dict(other.sources) == dict(eg.sources) and other.kind == "rigid"


def test_grid_starts_from_the_vehicle() -> None:
    """grid(Vehicle): its own tyres, compliance and damper are the base values of every point."""
    from bikestab.studies.grid import grid

    eg = Vehicle.named("electra_glide")
    ds = grid(eg, {"c": [eg.bike["c"]]}, model="rigid", speeds=(0.0, 20.0), as_frame=True, progress=False)
    ix = eg.model("rigid").indexes(0.0, 20.0)
    assert ds["self_stability_area"].iloc[0] == ix.self_stability_area
    assert ds["weave_area"].iloc[0] == ix.weave_area
    # The same grid from a bare Bicycle uses the nominal parts: another answer.
    bare = grid(eg.bike, {"c": [eg.bike["c"]]}, model="rigid", speeds=(0.0, 20.0), as_frame=True, progress=False)
    assert bare["weave_area"].iloc[0] != ds["weave_area"].iloc[0]
    assert bare.attrs["vehicle"].startswith(f"tyres: {NOMINAL}")
