"""Aerodynamics and load transfer of the extended model (bikestab.aero): bit-identity without
it, the damping against a hand derivation (k J^T J of the lateral partial velocities), the
load transfer against a hand pitch balance, the Calspan conversion and bad input."""

from __future__ import annotations

import math

import numpy as np
import pytest

from bikestab import Aero, Bicycle, Extended, Vehicle, calspan

IN = 0.0254


def sample() -> Aero:
    return Aero(cd_area=0.6, x=0.5, z=-0.8, windshield_cd_area=0.3, windshield_x=1.25, windshield_z=-1.05,
                cl_area=0.05, cm_volume=0.02)


def coefficients(m: Extended) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A0, A1, A2 from A(v) at v = 1, 2, 3 (exact up to rounding)."""
    a1, a2, a3 = m.state_matrix([1.0, 2.0, 3.0])
    c2 = (a3 - 2 * a2 + a1) / 2
    c1 = a2 - a1 - 3 * c2
    return a1 - c1 - c2, c1, c2


def test_without_aero_every_matrix_is_bit_identical() -> None:
    bike = Bicycle.benchmark()
    speeds = [0.0, 3.0, 7.5, 30.0]
    for rigid in (False, True):
        old = Extended(bike, rigid_front=rigid, c_delta=0.3)
        new = Extended(bike, rigid_front=rigid, c_delta=0.3, aero=None)
        assert np.array_equal(old.state_matrix(speeds), new.state_matrix(speeds))
        assert np.array_equal(old.eigenvalues(speeds), new.eigenvalues(speeds))
    eg = Vehicle.named("electra_glide")
    assert eg.aero is None and eg.sources["aero"] == "none"
    again = eg.with_aero(sample()).with_aero(None)
    assert np.array_equal(again.model("rigid").state_matrix(speeds), eg.model("rigid").state_matrix(speeds))


def test_aero_damping_is_k_jt_j_of_the_partial_velocities() -> None:
    """M (A1_aero - A1) on the speeds = -(k_a J_A^T J_A + k_w J_W^T J_W), J the zeroth-order lateral
    velocities of the centres of pressure per unit speed [v_y, r, phidot, deltadot]: 1, x, -z, and
    the distance d ahead of the steer axis for the windshield (on the front frame)."""
    bike, a = Bicycle.benchmark(), sample()
    plain, aero = Extended(bike, rigid_front=True), Extended(bike, rigid_front=True, aero=a)
    _, p1, _ = coefficients(plain)
    a0, a1, _ = coefficients(aero)
    assert np.array_equal(a0, coefficients(plain)[0]) or np.allclose(a0, coefficients(plain)[0], atol=1e-9)
    mass = plain.mass_matrix()
    got = mass @ (a1 - p1)[2:6, 2:6]
    lam, w, c = bike["lam"], bike["w"], bike["c"]
    d = (a.windshield_x - w - c) * math.cos(lam) - a.windshield_z * math.sin(lam)
    ja = np.array([1.0, a.x, -a.z, 0.0])
    jw = np.array([1.0, a.windshield_x, -a.windshield_z, d])
    k_a, k_w = 0.5 * a.rho * a.cd_area, 0.5 * a.rho * a.windshield_cd_area
    want = -(k_a * np.outer(ja, ja) + k_w * np.outer(jw, jw))
    np.testing.assert_allclose(got, want, atol=1e-9 * np.abs(want).max())


def hand_loads(bike: Bicycle, a: Aero, v: float) -> tuple[float, float]:
    """Normal loads from the pitch balance about the rear contact (z down, nose-up positive)."""
    m = sum(bike[k] for k in ("mR", "mB", "mH", "mF"))
    x_g = (bike["mB"] * bike["xB"] + bike["mH"] * bike["xH"] + bike["mF"] * bike["w"]) / m
    g, q = bike["g"], 0.5 * a.rho * v * v
    drag_moment = q * a.cd_area * -a.z + q * a.windshield_cd_area * -a.windshield_z  # thrust at the ground: none
    front = (m * g * x_g - drag_moment - q * a.cl_area * a.x - q * a.cm_volume) / bike["w"]
    return m * g - q * a.cl_area - front, front


def test_load_transfer_is_the_hand_pitch_balance() -> None:
    bike, a = Bicycle.benchmark(), sample()
    plain, aero = Extended(bike, rigid_front=True), Extended(bike, rigid_front=True, aero=a)
    for v in (0.0, 8.0, 20.0):
        np.testing.assert_allclose(aero.normal_loads(v), hand_loads(bike, a, v), rtol=1e-12)
    assert plain.normal_loads(20.0) == plain.normal_loads(0.0)
    # the tyre forces scale with the loads: the slip-state columns of A gain v^2 (Fz2 / Fz0) x A0's
    r0, f0 = hand_loads(bike, a, 0.0)
    r1, f1 = hand_loads(bike, a, 1.0)
    a0, _, a2 = coefficients(aero)
    p0, _, p2 = coefficients(plain)
    names = aero.state_names
    for state, ratio in (("alpha_r", (r1 - r0) / r0), ("alpha_f", (f1 - f0) / f0)):
        j = names.index(state)
        np.testing.assert_allclose((a2 - p2)[:, j], ratio * p0[:, j], atol=1e-9 * np.abs(p0[:, j]).max())
    # a speed at which the front load would vanish is refused
    vmax = aero.speed_limit
    assert hand_loads(bike, a, vmax)[1] == pytest.approx(0.0, abs=1e-6)
    with pytest.raises(ValueError, match="speed"):
        aero.normal_loads(1.01 * vmax)
    with pytest.raises(ValueError, match="speed limit"):
        aero.eigenvalues([5.0, 1.01 * vmax])
    with pytest.raises(ValueError, match=">= 0"):
        aero.state_matrix(-1.0)


def test_calspan_aero_conversion_keeps_the_data() -> None:
    d = calspan.load_sheet()
    a = calspan.electra_glide_aero()
    total = d["aero_drag_coefficient"] * d["frontal_area_in2"] * IN**2
    shield = d["windshield_drag_coefficient"] * d["windshield_area_in2"] * IN**2
    assert a.cd_area + a.windshield_cd_area == pytest.approx(total, rel=1e-14)
    assert a.windshield_cd_area == pytest.approx(shield, rel=1e-14)
    # the total drag's moment about the ground is at the data's 24 in (A13)
    moment = a.cd_area * -a.z + a.windshield_cd_area * -a.windshield_z
    assert moment == pytest.approx(total * d["centre_of_pressure_height_in"] * IN, rel=1e-13)
    # windshield 12 in ahead of the steer axis (perpendicular distance, A14)
    bike = Vehicle.named("electra_glide").bike
    ahead = (a.windshield_x - bike["w"] - bike["c"]) * math.cos(bike["lam"]) - a.windshield_z * math.sin(bike["lam"])
    assert ahead == pytest.approx(12 * IN, rel=1e-13)
    assert a.rho == 1.225 and a.cl_area == 0.0 and a.cm_volume == 0.0


def test_vehicle_file_round_trip_and_faces(tmp_path) -> None:
    eg = Vehicle.named("electra_glide").with_aero(calspan.electra_glide_aero(), "Calspan")
    p = tmp_path / "eg.toml"
    p.write_text(eg.to_toml())
    back = Vehicle.from_file(p)
    assert back == eg and back.aero == eg.aero and back.sources["aero"] == f"from {p}"
    m = back.model("rigid")
    assert m.aero == eg.aero and back.model("extended").aero == eg.aero
    assert "aero: Calspan" in eg.describe("rigid")
    assert np.array_equal(m.state_matrix(30.0), eg.model("rigid").state_matrix(30.0))


@pytest.mark.parametrize(("change", "field"), [
    ({"cd_area": -0.1}, "aero.cd_area"),
    ({"windshield_cd_area": -1e-3}, "aero.windshield_cd_area"),
    ({"windshield_z": float("nan")}, "aero.windshield_z"),
    ({"rho": 0.0}, "aero.rho"),
    ({"x": float("inf")}, "aero.x"),
])
def test_bad_aero_input_names_the_field(change: dict, field: str) -> None:
    with pytest.raises(ValueError, match=field.replace(".", r"\.")):
        sample().replace(**change)


def test_bad_aero_table_raises(tmp_path) -> None:
    base = Bicycle.benchmark().to_toml()
    for table, match in (("[aero]\ncd_area = 0.5\nx = 0.5\nz = -0.8\nlift = 1.0\n", "unknown aero"),
                         ("[aero]\ncd_area = 0.5\nx = 0.5\n", "missing aero"),
                         ("[aero]\ncd_area = -0.5\nx = 0.5\nz = -0.8\n", "aero.cd_area")):
        p = tmp_path / "bad.toml"
        p.write_text(base + table)
        with pytest.raises(ValueError, match=match):
            Vehicle.from_file(p)
    with pytest.raises(TypeError, match="aero"):
        Vehicle.named("benchmark").with_aero("drag")  # type: ignore[arg-type]


def test_every_face_refuses_speeds_beyond_the_load_transfer_limit() -> None:
    # above Extended.speed_limit a normal load would be negative: the sweep, the indexes,
    # the time responses and the batched studies refuse it as the eigenvalues do
    from bikestab import calspan, simulate
    from bikestab.studies.batch import evaluate_points, parameter_arrays

    veh = Vehicle.named("electra_glide").with_kind("rigid").with_aero(calspan.electra_glide_aero())
    m = veh.model()
    limit = m.speed_limit
    assert 84.7 < limit < 84.8
    calls = {
        "eigenvalues": lambda: m.eigenvalues([80.0, 90.0]),
        "sweep": lambda: m.sweep([80.0, 90.0]),
        "indexes": lambda: m.indexes(10.0, 90.0),
        "simulate": lambda: simulate(m, 1.0, 0.01, speed=90.0),
        "simulate ramp": lambda: simulate(m, 1.0, 0.01, speed=([0.0, 1.0], [80.0, 86.0])),
    }
    for what, call in calls.items():
        with pytest.raises(ValueError, match=r"84\.78") as e:
            call()
        assert "speed" in str(e.value) or "v_max" in str(e.value), what
    arrays = parameter_arrays("rigid", veh.bike.to_dict(), veh.front_tyre.to_dict(), veh.rear_tyre.to_dict(), {},
                              veh.c_delta, {}, 1, aero=veh.aero.to_dict())  # fmt: skip
    with pytest.raises((ValueError, RuntimeError), match=r"84\.78"):
        evaluate_points("rigid", **arrays, v_min=10.0, v_max=90.0)
    # just below the limit every face still answers
    assert np.isfinite(m.sweep([limit - 0.1]).eigenvalues).all()
