"""Electra-Glide: the conversion (units, totals, signs), the bundled vehicle file and the
motorcycle study."""

from __future__ import annotations

import importlib.util
import math
import sys
from pathlib import Path

import numpy as np
import pytest

from bikestab import Bicycle, Compliance, Extended, Tyre, Vehicle, Whipple, calspan, vehicle
from bikestab.cli import main
from bikestab.studies import motorcycle

ROOT = Path(__file__).resolve().parents[1]
IN, LB, LBIN2 = 0.0254, 0.45359237, 0.112984829


def _tool():  # noqa: ANN202
    spec = importlib.util.spec_from_file_location("electra_glide_tool_t", ROOT / "tools" / "electra_glide.py")
    mod = importlib.util.module_from_spec(spec)
    sys.modules["electra_glide_tool_t"] = mod
    spec.loader.exec_module(mod)
    return mod


tool = _tool()
DATA = calspan.load_sheet()


def composite(b: Bicycle, bodies: str = "RBHF") -> tuple[float, np.ndarray, np.ndarray]:
    """Mass, centre of mass (x, z) and (Ixx, Iyy, Izz, Ixz tensor entry) about it, summed
    body by body (as in test_design)."""
    table = {
        "R": (b["mR"], 0.0, -b["rR"], (b["IRxx"], b["IRyy"], b["IRxx"], 0.0)),
        "B": (b["mB"], b["xB"], b["zB"], (b["IBxx"], b["IByy"], b["IBzz"], b["IBxz"])),
        "H": (b["mH"], b["xH"], b["zH"], (b["IHxx"], b["IHyy"], b["IHzz"], b["IHxz"])),
        "F": (b["mF"], b["w"], -b["rF"], (b["IFxx"], b["IFyy"], b["IFxx"], 0.0)),
    }
    parts = [table[k] for k in bodies]
    m = sum(p[0] for p in parts)
    x = sum(p[0] * p[1] for p in parts) / m
    z = sum(p[0] * p[2] for p in parts) / m
    i = np.zeros(4)
    for mi, xi, zi, own in parts:
        dx, dz = xi - x, zi - z
        i += np.array(own) + mi * np.array([dz * dz, dx * dx + dz * dz, dx * dx, -dx * dz])
    return m, np.array([x, z]), i


@pytest.fixture(scope="module")
def eg() -> Vehicle:
    return vehicle("electra_glide")


def test_units_and_geometry(eg: Vehicle) -> None:
    b = eg.bike
    assert b["w"] == pytest.approx(61.5 * 0.0254, rel=1e-15)
    assert b["c"] == pytest.approx(5.36 * 0.0254, rel=1e-15)
    assert b["lam"] == pytest.approx(math.radians(30.7), rel=1e-15)
    assert b["rF"] == b["rR"] == pytest.approx(13.2 * 0.0254, rel=1e-15)
    assert b["IFyy"] == pytest.approx(7.2 * LBIN2, rel=1e-15)
    assert b["IRyy"] == pytest.approx(11.6 * LBIN2, rel=1e-15)
    assert eg.c_delta == pytest.approx(0.59 * 0.112984829 * 180 / math.pi, rel=1e-14)  # 3.8194 N m s/rad
    assert eg.tyre.C_alpha == pytest.approx(0.101 * 180 / math.pi, rel=1e-15)
    assert eg.tyre.C_gamma == pytest.approx(0.0115 * 180 / math.pi, rel=1e-15)
    assert eg.tyre.C_Mx == pytest.approx(5.10 / 2 * 0.0254, rel=1e-15)
    assert eg.saddle == pytest.approx((0.26 * b["w"], -40.1 * IN))


def test_totals_equal_the_data(eg: Vehicle) -> None:
    """Whole vehicle (motorcycle + rider) from the raw data, computed here independently,
    with the Calspan products negated (assumption A3)."""
    b, w = eg.bike, 61.5 * IN
    mm, mp = 790 * LB, 220 * LB
    xm, zm, xp, zp = 0.379 * w, -17.9 * IN, 0.26 * w, -40.0 * IN
    m = mm + mp
    x, z = (mm * xm + mp * xp) / m, (mm * zm + mp * zp) / m
    im = np.array([226.0, 1115.0, 1000.0, +7.30]) * LBIN2
    ip = np.array([50.0, 40.0, 30.0, 0.0]) * LBIN2
    want = im + ip
    for mi, xi, zi in ((mm, xm, zm), (mp, xp, zp)):
        dx, dz = xi - x, zi - z
        want += mi * np.array([dz * dz, dx * dx + dz * dz, dx * dx, -dx * dz])
    got_m, got_c, got_i = composite(b)
    assert got_m == pytest.approx(m, rel=1e-12)
    np.testing.assert_allclose(got_c, [x, z], rtol=1e-12)
    np.testing.assert_allclose(got_i, want, rtol=1e-12, atol=1e-12 * np.max(np.abs(want)))
    # the static load split the tyres see: 37.9 % of the motorcycle and 26 % of the rider
    assert got_c[0] / w == pytest.approx((790 * 0.379 + 220 * 0.26) / 1010, rel=1e-12)


def test_front_assembly_and_its_sign(eg: Vehicle) -> None:
    b = eg.bike
    m, (x, z), i = composite(b, "HF")
    assert m == pytest.approx(128 * LB, rel=1e-12)
    lam = b["lam"]
    # centre of mass: 1.90 in ahead of the steer axis, 12.80 in above the wheel centre along it
    e1, e3 = np.array([math.cos(lam), -math.sin(lam)]), np.array([math.sin(lam), math.cos(lam)])
    ground, wheel = np.array([b["w"] + b["c"], 0.0]), np.array([b["w"], -b["rF"]])
    assert (np.array([x, z]) - ground) @ e1 == pytest.approx(1.90 * IN, rel=1e-12)
    assert (wheel - np.array([x, z])) @ e3 == pytest.approx(12.80 * IN, rel=1e-12)
    # back to steer axes: the data's roll, pitch, yaw and the negated roll-yaw product
    t = np.array([[i[0], i[3]], [i[3], i[2]]])
    r = np.column_stack([e1, e3])
    steer = r.T @ t @ r
    np.testing.assert_allclose(
        [steer[0, 0], i[1], steer[1, 1], steer[0, 1]], np.array([69.0, 67.8, 16.4, -3.82]) * LBIN2, rtol=1e-12
    )
    assert (wheel - ground) @ e1 == pytest.approx(13.2 * IN * math.sin(lam) - 5.36 * IN * math.cos(lam), rel=1e-12)


def test_flipping_the_product_convention_flips_only_the_products() -> None:
    a, f = calspan.convert(DATA, -1.0)["whole"], calspan.convert(DATA, +1.0)["whole"]
    assert a["inertia"][:3] == pytest.approx(f["inertia"][:3], rel=1e-14)
    assert a["inertia"][3] - f["inertia"][3] == pytest.approx(2 * 7.30 * LBIN2, rel=1e-12)


def test_regenerating_reproduces_the_committed_file() -> None:
    text = tool.render(calspan.convert(DATA))
    committed = (ROOT / "python" / "bikestab" / "data" / "vehicles" / "electra_glide.toml").read_text("utf-8")
    assert text == committed
    assert tool.main(["--check"]) == 0


def test_wheel_split_does_not_change_the_rigid_dynamics(monkeypatch: pytest.MonkeyPatch) -> None:
    """Assumption A6 (wheel masses) moves mass between wheel and frame inside each assembly
    only: the Whipple and rigid-front extended eigenvalues must not change."""
    base = calspan.convert(DATA)
    monkeypatch.setattr(calspan, "WHEEL_GYRATION_RATIO", 0.6)
    other = calspan.convert(DATA)
    assert other["bike"]["mF"] != base["bike"]["mF"]
    b0, b1 = Bicycle(base["bike"]), Bicycle(other["bike"])
    v = [5.0, 20.0, 35.0]
    np.testing.assert_allclose(Whipple(b1).eigenvalues(v), Whipple(b0).eigenvalues(v), rtol=1e-9, atol=1e-9)
    t = Vehicle.named("electra_glide").tyre
    e0 = Extended(b0, tyre=t, rigid_front=True).eigenvalues(v)
    e1 = Extended(b1, tyre=t, rigid_front=True).eigenvalues(v)
    np.testing.assert_allclose(e1, e0, rtol=1e-9, atol=1e-9)


def test_bundled_vehicle_loads(eg: Vehicle, tmp_path: Path) -> None:
    assert Bicycle.named("electra_glide") == eg.bike
    bike, tyre, compliance, c_delta = eg[:4]
    assert compliance.k_beta == 1.0e5 and tyre.sigma_gamma == pytest.approx(0.1 * tyre.sigma_alpha)
    bench = Vehicle.named("benchmark")  # no [tyre]/[compliance]/[steering]: the documented nominal parts
    assert bench.tyre == Tyre.nominal() == bench.rear_tyre and bench.compliance == Compliance.nominal()
    assert bench.c_delta == 0.0 and bench.sources["tyres"] == "nominal (Doria & Roa 2017)"
    assert eg.sources["tyres"] == eg.sources["compliance"] == "from electra_glide"
    text = (ROOT / "python" / "bikestab" / "data" / "vehicles" / "electra_glide.toml").read_text("utf-8")
    bad = tmp_path / "bad.toml"
    bad.write_text(text + "[fairing]\nm = 3.0\n", encoding="utf-8")
    with pytest.raises(ValueError, match="fairing"):
        Vehicle.from_file(bad)
    with pytest.raises(ValueError, match="fairing"):
        Bicycle.from_file(bad)
    bad.write_text(text.replace("\nc_delta = ", "\nk_delta = 1.0\nc_delta = "), encoding="utf-8")
    with pytest.raises(ValueError, match="k_delta"):
        Vehicle.from_file(bad)
    bad.write_text(text.replace("\nC_Mx = ", "\nC_Mz = 1.0\nC_Mx = "), encoding="utf-8")
    with pytest.raises(ValueError, match="C_Mz"):
        Vehicle.from_file(bad)
    with pytest.raises(ValueError, match="nosuch"):
        vehicle("nosuch")


def test_weave_and_wobble(eg: Vehicle) -> None:
    speeds = np.array([m * motorcycle.MPH for m in motorcycle.MARKS_MPH])
    model = eg.extended(rigid_front=True)
    lab = motorcycle.label_weave_wobble(model, speeds)
    ev = model.eigenvalues(speeds)
    for k in ("weave", "wobble"):  # labels are eigenvalues of the model
        for i, z in enumerate(lab[k]):
            # to rounding level: the tracking and the batch path are different (backward
            # stable) solvers, so the last bits may differ
            assert np.min(np.abs(ev[i] - z)) <= 1e-13 * np.abs(ev[i]).max()
    f_weave, f_wobble = lab["weave"].imag / (2 * np.pi), lab["wobble"].imag / (2 * np.pi)
    assert np.all((1.5 < f_weave) & (f_weave < 2.5))  # Calspan: ~2.0 Hz at 80 mph
    assert np.all((3.5 < f_wobble) & (f_wobble < 5.0))  # Calspan: near 4 Hz
    assert np.all(np.diff(lab["weave"].real) > 0)  # weave damping falls with speed, as reported
    r = motorcycle.saddle_pulse(model, 35.0, eg.saddle)
    assert r["status"] == "done"
    # the roll envelope follows the least-damped oscillatory (weave) eigenvalue at 35 m/s
    weave = motorcycle.label_weave_wobble(model, np.array([35.0]))["weave"][0]
    assert r["frequency"] == pytest.approx(weave.imag / (2 * np.pi), rel=0.03)
    assert np.sign(r["exponent"]) == np.sign(weave.real)


def test_cli_quick(tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch) -> None:
    from bikestab.studies import figures

    titles = []
    plot = figures.plot_motorcycle

    def recording(*args, **kwargs):
        titles.append(kwargs["title"])
        return plot(*args, **kwargs)

    monkeypatch.setattr(figures, "plot_motorcycle", recording)
    assert main(["study", "motorcycle", "--out", str(tmp_path), "--quick"]) == 0
    for name in ("modes", "marks", "calspan", "sensitivity", "saddle_pulse"):
        assert (tmp_path / f"motorcycle_{name}.csv").stat().st_size > 0
    assert (tmp_path / "motorcycle_modes.png").stat().st_size > 0
    # The CLI passes the loaded vehicle: the title names it, not its whole description.
    assert titles == ["electra_glide: weave and wobble, extended model"]
    assert "80.0 mph weave" in capsys.readouterr().out
    assert main(["study", "motorcycle", "--vehicle", "nosuch", "--out", str(tmp_path)]) == 2


@pytest.mark.parametrize("rigid", [True, False])
def test_electra_glide_labels_weave_and_wobble(rigid):
    """Labels from the tracked core (not the study's frequency rule): the weave is the
    low-frequency roll-steer pair (Calspan: about 1.7-1.9 Hz at 70-87 mph = 31.3-38.9
    m/s), not the fast roll pair that is complex at low speed and dies into a real root
    (about -11 1/s) near 13 m/s; wobble is the 4.2 Hz steer pair."""
    m = vehicle("electra_glide").extended(rigid_front=rigid)
    v = np.linspace(0.0, 45.0, 91)
    s = m.sweep(v)
    assert s.mode_labels["weave"] == "weave" and s.mode_labels["wobble"] == "wobble"
    weave, wobble = s.modes["weave"], s.modes["wobble"]
    band = (v >= 31.3) & (v <= 38.9)
    fw = np.abs(weave[band].imag) / (2 * np.pi)
    fo = np.abs(wobble[band].imag) / (2 * np.pi)
    assert np.all((fw > 1.6) & (fw < 2.0)), fw
    assert np.all((fo > 4.0) & (fo < 4.4)), fo
    # Roll-steer: roll and steer angles of the weave's eigenvector are comparable there.
    shape = s.mode_shape("weave", 35.0)
    mag = dict(zip(shape.states, shape.magnitudes, strict=True))
    assert 0.1 < mag["phi"] / mag["delta"] < 10.0, mag
    # Weave is oscillatory above 7 m/s (below, it is real between about 3.1 and 6.1 m/s),
    # always below the wobble's frequency.
    hi = v >= 7.0
    assert np.all(weave[hi].imag != 0.0) and np.all(np.abs(wobble[hi].imag) > np.abs(weave[hi].imag))
    # No real root is called weave: the fast roll pair that turns real near 13 m/s is 'other'.
    for name, lab in s.mode_labels.items():
        if lab == "weave":
            assert np.any(s.modes[name].imag != 0.0)


def test_sensitivity_variant_weave_is_the_oscillatory_pair(eg: Vehicle) -> None:
    """On the sensitivity variants (here sigma_alpha = 0.15 m) the weave is the 1.5-2.5 Hz
    pair at 80 mph, not the divergent real (capsize) root the old grouping merged into it."""
    t = eg.tyre.replace(sigma_alpha=0.15)
    model = Extended(eg.bike, t, None, True, eg.c_delta)
    weave = motorcycle.label_weave_wobble(model, np.array([80 * motorcycle.MPH]))["weave"][0]
    assert 1.5 < weave.imag / (2 * np.pi) < 2.5, weave


@pytest.mark.parametrize("rigid", [True, False])
def test_electra_glide_labels_do_not_depend_on_the_range(rigid):
    """Issue #4: the same weave and wobble (bit for bit) whether the study asks for 0-45,
    5-45, 20-45 or 0-60 m/s, on a coarse or a fine grid; and the capsize root is a mode of
    its own (it used to be merged into the weave through the pair it forms with a weave
    root below 3.1 m/s)."""
    m = vehicle("electra_glide").extended(rigid_front=rigid)
    common = np.linspace(20.0, 45.0, 11)
    ref = motorcycle.label_weave_wobble(m, np.union1d(np.linspace(0.0, 45.0, 91), common))
    at = np.searchsorted(np.union1d(np.linspace(0.0, 45.0, 91), common), common)
    for grid in (np.linspace(5.0, 45.0, 17), np.linspace(20.0, 45.0, 251), np.linspace(0.0, 60.0, 7)):
        v = np.union1d(grid, common)
        lab = motorcycle.label_weave_wobble(m, v)
        k = np.searchsorted(v, common)
        for mode in ("weave", "wobble"):
            np.testing.assert_array_equal(lab[mode][k], ref[mode][at])
    s = m.sweep(np.linspace(0.0, 45.0, 46))
    assert sorted(s.mode_labels.values()).count("capsize") == 1
    assert all(len(c) <= 2 for c in s.mode_curves.values())
    # Independent check of the capsize root: at 10 m/s it is the only positive real
    # eigenvalue of the state matrix (numpy), about 1.48 1/s (divergent, as on motorcycles).
    cap = s.modes["capsize"][np.searchsorted(s.speeds, 10.0)]
    ev = np.linalg.eigvals(m.state_matrix(10.0))
    pos = ev[(np.abs(ev.imag) < 1e-12) & (ev.real > 0)]
    assert len(pos) == 1 and cap.imag == 0.0
    assert cap.real == pytest.approx(pos[0].real, rel=1e-10)
    assert 1.3 < cap.real < 1.7
