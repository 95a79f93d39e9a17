"""The no-lag tyre, the aerodynamics and the rider's lean in every face (issue 17): grids, samples and the
batched studies build the same model as :meth:`Vehicle.model`, so their indexes equal the
single-model API's bit for bit, and a range that starts below the no-lag tyre's smallest
speed is refused as it is there."""

from __future__ import annotations

import numpy as np
import pytest

from bikestab import Vehicle
from bikestab.studies.batch import evaluate_points, parameter_arrays
from bikestab.studies.grid import grid
from bikestab.tyres import NO_LAG_MIN_SPEED

FIELDS = ("weave_area", "capsize_area", "wobble_area", "self_stability_area", "self_stability_range", "n_solves")


def no_lag(name: str, front: bool = True, rear: bool = True) -> Vehicle:
    veh = Vehicle.named(name).with_kind("rigid")
    f = veh.front_tyre.no_lag() if front else veh.front_tyre
    r = veh.rear_tyre.no_lag() if rear else veh.rear_tyre
    return veh.with_tyre(f, r)


@pytest.mark.parametrize(("front", "rear"), [(True, True), (True, False), (False, True)])
def test_batched_indexes_equal_the_model_api(front: bool, rear: bool) -> None:
    veh = no_lag("benchmark", front, rear)
    lo, hi = 0.5, 12.0
    arrays = parameter_arrays("rigid", veh.bike.to_dict(), veh.front_tyre.to_dict(), veh.rear_tyre.to_dict(), {},
                              veh.c_delta, {}, 1)  # fmt: skip
    assert arrays["lags"] == (veh.front_tyre.lag, veh.rear_tyre.lag)
    out = evaluate_points("rigid", **arrays, v_min=lo, v_max=hi)
    want = veh.model().indexes(lo, hi)
    for name in FIELDS:
        np.testing.assert_equal(out[name][0], getattr(want, name), err_msg=name)
    # the relaxation model differs: the lag reached the core
    relaxed = Vehicle.named("benchmark").with_kind("rigid").model().indexes(lo, hi)
    assert out["weave_area"][0] != relaxed.weave_area


def test_grid_of_a_no_lag_motorcycle_equals_the_model_api() -> None:
    veh = no_lag("electra_glide")
    axes = {"c_delta": [2.0, 3.819, 6.0]}
    ds = grid(veh, axes, speeds=(5.0, 45.0), chunk_size=2, progress=False)
    for c in axes["c_delta"]:
        want = veh.with_c_delta(c).model().indexes(5.0, 45.0)
        got = ds.sel(c_delta=c)
        for name in ("weave_area", "wobble_area", "self_stability_range"):
            np.testing.assert_equal(float(got[name]), getattr(want, name), err_msg=f"{name} at c_delta={c}")


def test_a_range_below_the_smallest_speed_is_refused_in_the_batch_too() -> None:
    veh = no_lag("benchmark")
    arrays = parameter_arrays("rigid", veh.bike.to_dict(), veh.front_tyre.to_dict(), veh.rear_tyre.to_dict(), {},
                              veh.c_delta, {}, 1)  # fmt: skip
    with pytest.raises(ValueError, match="no-lag") as single:
        veh.model().indexes(0.0, 10.0)
    with pytest.raises((ValueError, RuntimeError), match="no-lag") as batch:
        evaluate_points("rigid", **arrays, v_min=0.0, v_max=10.0)
    assert str(NO_LAG_MIN_SPEED) in str(single.value) and str(NO_LAG_MIN_SPEED) in str(batch.value)


def with_aero(veh: Vehicle) -> Vehicle:
    from bikestab import calspan

    return veh.with_aero(calspan.electra_glide_aero(), "Calspan data")


@pytest.mark.parametrize("lag", [False, True])
def test_batched_indexes_with_aerodynamics_equal_the_model_api(lag: bool) -> None:
    veh = with_aero(no_lag("electra_glide") if lag else Vehicle.named("electra_glide").with_kind("rigid"))
    lo, hi = 5.0, 45.0
    arrays = parameter_arrays("rigid", veh.bike.to_dict(), veh.front_tyre.to_dict(), veh.rear_tyre.to_dict(), {},
                              veh.c_delta, {}, 1, aero=veh.aero.to_dict())  # fmt: skip
    out = evaluate_points("rigid", **arrays, v_min=lo, v_max=hi)
    want = veh.model().indexes(lo, hi)
    for name in FIELDS:
        np.testing.assert_equal(out[name][0], getattr(want, name), err_msg=name)
    without = (no_lag("electra_glide") if lag else veh.with_aero(None)).model().indexes(lo, hi)
    assert out["weave_area"][0] != without.weave_area  # the aerodynamics reached the core


def test_grid_with_aerodynamics_equals_the_model_api_and_keys_its_checkpoint() -> None:
    from bikestab.studies.grid import make_spec

    veh = with_aero(no_lag("electra_glide"))
    axes = {"c_delta": [2.0, 6.0]}
    ds = grid(veh, axes, speeds=(5.0, 45.0), progress=False)
    for c in axes["c_delta"]:
        want = veh.with_c_delta(c).model().indexes(5.0, 45.0)
        np.testing.assert_equal(float(ds.sel(c_delta=c)["weave_area"]), want.weave_area)
    # a checkpoint of the grid without aerodynamics is not this grid's
    assert make_spec(veh, axes, speeds=(5.0, 45.0)).digest() != make_spec(veh.with_aero(None), axes,
                                                                          speeds=(5.0, 45.0)).digest()  # fmt: skip


def with_rider_lean(veh: Vehicle, stiffness: float = 2000.0) -> Vehicle:
    from bikestab import calspan

    return veh.with_rider_lean(calspan.electra_glide_rider_lean(0.7, stiffness, 100.0), "assumed hinge")


@pytest.mark.parametrize("kind", ["rigid", "extended"])
def test_batched_indexes_with_a_leaning_rider_equal_the_model_api(kind: str) -> None:
    veh = with_rider_lean(Vehicle.named("electra_glide").with_kind(kind))
    lo, hi = 5.0, 45.0
    comp = veh.compliance.to_dict() if kind == "extended" else {}
    arrays = parameter_arrays(kind, veh.bike.to_dict(), veh.front_tyre.to_dict(), veh.rear_tyre.to_dict(), comp,
                              veh.c_delta, {}, 1, rider_lean=veh.rider_lean.to_dict())  # fmt: skip
    assert arrays["rider"].shape == (1, 10)
    out = evaluate_points(kind, **arrays, v_min=lo, v_max=hi)
    want = veh.model().indexes(lo, hi)
    for name in FIELDS:
        np.testing.assert_equal(out[name][0], getattr(want, name), err_msg=name)
    locked = veh.with_rider_lean(None).model().indexes(lo, hi)
    assert out["weave_area"][0] != locked.weave_area  # the hinge reached the core


def test_grid_and_samples_with_a_leaning_rider_equal_the_model_api_and_key_their_checkpoints() -> None:
    from bikestab.studies.grid import make_spec
    from bikestab.studies.samples import base_vehicle, sample_spec

    veh = with_rider_lean(Vehicle.named("electra_glide").with_kind("rigid"))
    axes = {"c_delta": [2.0, 6.0]}
    ds = grid(veh, axes, speeds=(5.0, 45.0), progress=False)
    for c in axes["c_delta"]:
        want = veh.with_c_delta(c).model().indexes(5.0, 45.0)
        np.testing.assert_equal(float(ds.sel(c_delta=c)["weave_area"]), want.weave_area)
    spec = make_spec(veh, axes, speeds=(5.0, 45.0))
    assert spec.digest() != make_spec(veh.with_rider_lean(None), axes, speeds=(5.0, 45.0)).digest()
    assert spec.digest() != make_spec(with_rider_lean(veh, 3000.0), axes, speeds=(5.0, 45.0)).digest()
    s = sample_spec(veh, ["c_delta"], np.array([[3.0]]))
    assert base_vehicle(s).rider_lean == veh.rider_lean


def test_a_leaning_rider_that_is_not_part_of_the_rear_frame_is_refused_by_the_batch_too() -> None:
    from bikestab import RiderLean

    veh = Vehicle.named("benchmark").with_kind("rigid")
    heavy = RiderLean(mass=90.0, x=0.3, z=-1.1, ixx=1.5, iyy=1.4, izz=0.5, hinge_height=0.9)
    with pytest.raises(ValueError, match="rider_lean.mass") as single:
        veh.with_rider_lean(heavy).model()
    arrays = parameter_arrays("rigid", veh.bike.to_dict(), veh.front_tyre.to_dict(), veh.rear_tyre.to_dict(), {},
                              veh.c_delta, {}, 1, rider_lean=heavy.to_dict())  # fmt: skip
    with pytest.raises((ValueError, RuntimeError), match="rider_lean.mass") as batch:
        evaluate_points("rigid", **arrays, v_min=1.0, v_max=10.0)
    assert "85" in str(single.value) and "85" in str(batch.value)
