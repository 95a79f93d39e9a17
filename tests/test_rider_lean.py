"""The rider's lean hinge (issue 17, item 3) through the Python API: the values and their
checks, the vehicle file, the locked default, the limits, the Calspan rider and the time
domain (independent references: the stiff-hinge limit, the eigenvalue against the saddle
pulse's decay, the data sheet's values)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from bikestab import Bicycle, Extended, RiderLean, Vehicle, calspan
from bikestab.studies.calspan_models import configure
from bikestab.studies.calspan_variations import evaluate
from bikestab.studies.motorcycle import MPH

TORSO = dict(mass=40.0, x=0.3, z=-1.1, ixx=1.5, iyy=1.4, izz=0.5, hinge_height=0.9)


def test_values_and_checks_name_the_field() -> None:
    r = RiderLean(**TORSO, stiffness=800.0, damping=40.0)
    assert r.values.tolist() == [40.0, 0.3, -1.1, 1.5, 1.4, 0.5, 0.0, 0.9, 800.0, 40.0]
    with pytest.raises(TypeError, match="rider_lean.mass"):
        RiderLean(**{**TORSO, "mass": "heavy"})
    for field, value, allowed in (("mass", -1.0, "> 0"), ("stiffness", -5.0, ">= 0"), ("ixz", 2.0, "semi-definite"),
                                  ("hinge_height", -0.1, "above the ground"), ("damping", math.nan, "finite")):
        with pytest.raises(ValueError, match=f"rider_lean.{field}.*{allowed}"):
            RiderLean(**{**TORSO, field: value})
    # a part of the rear frame: lighter than mB, and a possible remainder
    with pytest.raises(ValueError, match="mB = 85"):
        Extended(Bicycle.benchmark(), rider_lean=RiderLean(**{**TORSO, "mass": 85.0}))
    with pytest.raises(ValueError, match="impossible inertia"):
        Extended(Bicycle.benchmark(), rider_lean=RiderLean(**{**TORSO, "ixx": 20.0}))
    with pytest.raises(TypeError, match="rider_lean must be a RiderLean"):
        Extended(Bicycle.benchmark(), rider_lean={"mass": 40.0})  # type: ignore[arg-type]


def test_the_remainder_of_the_rear_frame_by_the_parallel_axis_theorem() -> None:
    r = RiderLean(**{**TORSO, "x": 0.25, "ixz": 0.2})
    mb, xb, zb = 85.0, 0.3, -0.9
    m = mb - 40.0
    x, z = (mb * xb - 40.0 * 0.25) / m, (mb * zb - 40.0 * -1.1) / m
    ixx = 9.2 + mb * (zb - z) ** 2 - 1.5 - 40.0 * (-1.1 - z) ** 2
    izz = 2.8 + mb * (xb - x) ** 2 - 0.5 - 40.0 * (0.25 - x) ** 2
    ixz = 2.4 - mb * (xb - x) * (zb - z) - 0.2 + 40.0 * (0.25 - x) * (-1.1 - z)
    got = r.remainder_inertia(Bicycle.benchmark())
    np.testing.assert_allclose(got[[0, 2, 3]], [ixx, izz, ixz], rtol=0, atol=1e-12)


def test_vehicle_file_round_trip_and_its_checks(tmp_path) -> None:
    veh = Vehicle.named("electra_glide").with_rider_lean(calspan.electra_glide_rider_lean(0.7, 2000.0, 100.0))
    p = tmp_path / "eg.toml"
    p.write_text(veh.to_toml())
    back = Vehicle.from_file(p)
    assert back == veh and back.sources["rider_lean"] == f"from {p}"
    np.testing.assert_array_equal(back.model("rigid").eigenvalues([30.0]), veh.model("rigid").eigenvalues([30.0]))
    text = p.read_text()
    q = tmp_path / "missing.toml"
    q.write_text(text.replace("hinge_height = 0.7\n", ""))
    with pytest.raises(ValueError, match="missing rider_lean parameter.*hinge_height"):
        Vehicle.from_file(q)
    q.write_text(text.replace("damping = 100.0\n", ""))  # optional: 0
    assert Vehicle.from_file(q).rider_lean.damping == 0.0
    q = tmp_path / "unknown.toml"
    q.write_text(text.replace("[rider_lean]\n", "[rider_lean]\nspring = 3.0\n"))
    with pytest.raises(ValueError, match="unknown rider_lean parameter"):
        Vehicle.from_file(q)


def test_locked_is_the_default_and_is_the_model_without_the_option() -> None:
    eg = Vehicle.named("electra_glide")
    assert eg.rider_lean is None and eg.sources["rider_lean"] == "none"
    hinged = eg.with_rider_lean(calspan.electra_glide_rider_lean(0.7, 2000.0, 100.0)).with_rider_lean(None)
    v = np.linspace(1.0, 40.0, 7)
    np.testing.assert_array_equal(hinged.model("extended").eigenvalues(v), eg.model("extended").eigenvalues(v))
    assert hinged.model("rigid").state_names == eg.model("rigid").state_names


def test_a_stiff_hinge_gives_the_rigid_rider_back() -> None:
    eg = Vehicle.named("electra_glide")
    v = [20.0, 35.76]
    locked = eg.model("rigid").eigenvalues(v)
    gaps = []
    for k in (1e4, 1e5, 1e6):
        ev = eg.with_rider_lean(calspan.electra_glide_rider_lean(0.7, k, 100.0)).model("rigid").eigenvalues(v)
        # every locked root has a counterpart; the two left over are the hinge's own
        gaps.append(max(np.min(np.abs(ev[s] - z)) / max(1.0, abs(z)) for s in range(2) for z in locked[s]))
    # O(1/k) once the hinge roots are far from the others: tenfold stiffer, about tenfold closer
    assert gaps[2] < 3e-3 and gaps[1] < gaps[0] and 0.05 < gaps[2] / gaps[1] < 0.2, gaps


def test_the_calspan_rider_is_the_data_sheets() -> None:
    r = calspan.electra_glide_rider_lean(0.7, 2000.0, 100.0)
    sheet = calspan.load_sheet()
    assert r.mass == pytest.approx(sheet["rider_weight_lb"] * 0.45359237, rel=1e-15)
    assert r.z == pytest.approx(-sheet["rider_cg_height_in"] * 0.0254, rel=1e-15)
    assert r.x == pytest.approx(0.26 * 61.5 * 0.0254, rel=1e-15)
    assert r.ixx == pytest.approx(50.0 * 0.112984829, rel=1e-15)
    assert (r.hinge_height, r.stiffness, r.damping) == (0.7, 2000.0, 100.0)


def test_a_compliant_rider_damps_the_weave_and_the_saddle_pulse_shows_it() -> None:
    # no-lag model at 80 mph: locked, the weave is just unstable; a 1e4 N m/rad hinge (with
    # the assumed 0.7 m, 100 N m s/rad) makes it convergent; the linear saddle pulse's decay
    # equals the eigenvalue (a second method: the time domain)
    base = configure(Vehicle.named("electra_glide"), "no lag")
    locked = evaluate(base, 80.0 * MPH, {"linear": {}})
    hinged = evaluate(base.with_rider_lean(calspan.electra_glide_rider_lean(0.7, 1e4, 100.0)), 80.0 * MPH,
                      {"linear": {}})
    assert locked["eig_real_1_per_s"] > 0 > hinged["eig_real_1_per_s"]
    assert hinged["eig_real_1_per_s"] == pytest.approx(-0.0547, abs=5e-4)
    assert abs(hinged["linear_exponent_1_per_s"] - hinged["eig_real_1_per_s"]) < 1e-3
    assert hinged["weave_onset_mph"] > 80.0 > locked["weave_onset_mph"]


def test_the_lean_mode_has_its_own_label_and_style() -> None:
    from bikestab.style import MODE_STYLES, mode_style

    eg = Vehicle.named("electra_glide")
    v = np.linspace(5.0, 40.0, 36)
    locked = eg.model("rigid").sweep(v)
    hinged = eg.with_rider_lean(calspan.electra_glide_rider_lean(0.7, 2000.0, 100.0)).model("rigid").sweep(v)
    assert "rider" not in locked.modes and "rider" in hinged.modes
    for name in ("weave", "wobble", "capsize"):
        assert name in hinged.modes
    # the weave keeps its frequency band (about 1.8 Hz at 80 mph), the lean mode is its own
    k = int(np.argmin(np.abs(v - 35.0)))
    assert 1.5 < abs(np.asarray(hinged.modes["weave"])[k].imag) / (2 * np.pi) < 2.2
    assert mode_style("rider") == MODE_STYLES["rider"] != MODE_STYLES["other"]
