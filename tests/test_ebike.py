"""E-bike study: each study point checked against an independent direct computation."""

from __future__ import annotations

import math

import numpy as np
import pytest

from bikestab import Bicycle, Whipple
from bikestab.cli import main
from bikestab.studies import ebike


@pytest.fixture(scope="module")
def bike() -> Bicycle:
    return Bicycle.benchmark()


def test_benchmark_range_is_capsize_minus_weave(bike: Bicycle) -> None:
    s = ebike.stability(bike)
    crit = Whipple(bike).critical_speeds(0.0, 25.0)
    assert s["weave_speed"] == crit.weave_speed and s["capsize_speed"] == crit.capsize_speed
    assert s["self_stable_range"] == pytest.approx(crit.capsize_speed - crit.weave_speed, abs=1e-12)
    assert s["self_stable_range"] == pytest.approx(1.731879479, abs=1e-9)  # modes-branch doctest value


def test_a_study_point_equals_the_direct_critical_speeds(bike: Bicycle) -> None:
    df = ebike.battery_sweep(bike, [6.0], mounts=["down_tube"])
    p = ebike.battery_mounts(bike)["down_tube"]
    direct = bike.add_mass("rear_frame", m=6.0, x=p.x, z=p.z, inertia={"box": ebike.BATTERY_BOX, "pitch": p.pitch})
    crit = Whipple(direct).critical_speeds(0.0, 25.0)
    row = df.iloc[0]
    assert row.weave_speed == crit.weave_speed and row.capsize_speed == crit.capsize_speed
    trail = ebike.trail_sweep(bike, [0.05]).iloc[0]
    assert trail.weave_speed == Whipple(bike.replace(c=0.05)).critical_speeds(0.0, 25.0).weave_speed


def test_battery_at_the_rear_frame_centre_of_mass(bike: Bicycle) -> None:
    point = bike.add_mass("rear_frame", m=5.0, x=bike["xB"], z=bike["zB"])
    changed = [k for k in bike.to_dict() if point[k] != bike[k]]
    assert changed == ["mB"] and point["mB"] == bike["mB"] + 5.0
    box = ebike.with_battery(bike, 5.0, bike["xB"], bike["zB"])
    lx, ly, lz = ebike.BATTERY_BOX
    own = {"IBxx": ly**2 + lz**2, "IByy": lx**2 + lz**2, "IBzz": lx**2 + ly**2}
    for k, v in bike.to_dict().items():
        want = v + 5.0 if k == "mB" else v + 5.0 * own[k] / 12 if k in own else v
        assert box[k] == pytest.approx(want, rel=1e-14, abs=1e-15), k


def test_pitched_box_rotates_the_principal_moments(bike: Bicycle) -> None:
    a = ebike.with_battery(bike, 4.0, 0.5, -0.6, pitch=0.0)
    b = ebike.with_battery(bike, 4.0, 0.5, -0.6, pitch=math.pi / 2)
    lx, _, lz = ebike.BATTERY_BOX
    # quarter turn about y swaps the box's xx and zz moments: the difference is exact
    d = 4.0 * (lz**2 - lx**2) / 12
    assert b["IBxx"] - a["IBxx"] == pytest.approx(-d, rel=1e-9)
    assert b["IBzz"] - a["IBzz"] == pytest.approx(d, rel=1e-9)


def test_mounts_lie_on_the_frame(bike: Bicycle) -> None:
    f = ebike.frame_points(bike)
    for key in ("head_bottom", "head_top"):  # on the steer axis
        x, z = f[key]
        assert x == pytest.approx(bike["w"] + bike["c"] + z * math.tan(bike["lam"]), abs=1e-15)
    m = ebike.battery_mounts(bike)
    assert m["top_tube"].z < min(f["seat_cluster"][1], f["head_top"][1]) + 0.0  # above the top tube
    assert f["bottom_bracket"][0] < m["down_tube"].x < f["head_bottom"][0]
    assert m["rear_carrier"].z < -bike["rR"] * 2  # above the rear tyre
    for p in m.values():
        assert 0.07 - 1e-12 <= min(abs(p.z - q[1]) + abs(p.x - q[0]) for q in f.values())


def test_hub_motor_is_a_solid_cylinder_and_front_mass_helps(bike: Bicycle) -> None:
    hub = ebike.with_hub_motor(bike, "front", 4.0)
    r, length = ebike.HUB_RADIUS, ebike.HUB_LENGTH
    assert hub["IFyy"] - bike["IFyy"] == pytest.approx(4.0 * r**2 / 2, rel=1e-14)
    assert hub["IFxx"] - bike["IFxx"] == pytest.approx(4.0 * (3 * r**2 + length**2) / 12, rel=1e-14)
    df = ebike.hub_motor_sweep(bike, [1.0, 2.0, 4.0, 6.0])
    front = df[df.wheel == "front"].self_stable_range.to_numpy()
    assert np.all(np.diff(front) > 0)  # a heavier front wheel widens the range (gyroscopic, inertia)


def test_trail_physics(bike: Bicycle) -> None:
    df = ebike.trail_sweep(bike, [0.01, 0.04, 0.08, 0.12])
    assert np.all(np.diff(df.self_stable_range) > 0)  # more trail, wider range, on this bicycle
    # both critical speeds rise with trail, capsize faster (range 0.42 -> 2.42 m/s)
    assert np.all(np.diff(df.weave_speed) > 0) and np.all(np.diff(df.capsize_speed) > np.diff(df.weave_speed))


def test_map_point_equals_direct(bike: Bicycle) -> None:
    df = ebike.battery_map(bike, 5.0, [0.2, 0.6], [-0.9, -0.5])
    row = df[(df.x == 0.6) & (df.z == -0.5)].iloc[0]
    assert row.self_stable_range == ebike.stability(ebike.with_battery(bike, 5.0, 0.6, -0.5))["self_stable_range"]


@pytest.mark.parametrize(
    ("call", "name"),
    [
        (lambda b: ebike.with_battery(b, -1.0, 0.5, -0.5), "battery mass"),
        (lambda b: ebike.with_hub_motor(b, "middle", 2.0), "wheel"),
        (lambda b: ebike.with_hub_motor(b, "rear", float("nan")), "hub motor mass"),
        (lambda b: ebike.trail_sweep(b, []), "trails"),
        (lambda b: ebike.tilt_sweep(b, [95.0]), "tilts_deg"),
        (lambda b: ebike.battery_sweep(b, [2.0], mounts=["handlebar"]), "mounts"),
        (lambda b: ebike.battery_map(b, 2.0, [0.5], [0.3]), "zs"),
        (lambda b: ebike.stability(b, 5.0, 1.0), "v_min"),
    ],
)
def test_bad_input_names_the_argument(bike: Bicycle, call, name: str) -> None:  # noqa: ANN001
    with pytest.raises(ValueError, match=name):
        call(bike)


def test_cli_quick(tmp_path, capsys) -> None:  # noqa: ANN001
    assert main(["study", "ebike", "--out", str(tmp_path), "--quick"]) == 0
    for name in ("trail", "tilt", "hub_motor", "battery", "battery_map"):
        assert (tmp_path / f"ebike_{name}.csv").stat().st_size > 0
    assert (tmp_path / "ebike_battery_map.png").stat().st_size > 0
    assert "self-stable range 1.732" in capsys.readouterr().out
    assert main(["study", "ebike", "--bike", "nosuch", "--out", str(tmp_path)]) == 2
