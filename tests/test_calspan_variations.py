"""The Calspan parameter-variation study (issue 17, item 4): what each variation changes in the
converted vehicle, its direction against the standard by two independent methods (the
eigenvalue and the simulated response), the standard against the motorcycle study, the
extension points and the CLI."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from bikestab import Bicycle, Vehicle, calspan
from bikestab.cli import main
from bikestab.sim import Saturation
from bikestab.studies import calspan_variations as cv
from bikestab.studies import motorcycle

IN, LB, LBIN2, DEG = 0.0254, 0.45359237, 0.112984829, math.pi / 180
SHEET = calspan.load_sheet()
VARS = {v.key: v for v in cv.variations()}
STD = cv.vehicle_from_sheet(SHEET)
STD_CONV = calspan.convert(SHEET)

#: The direction of every variation's weave damping against the 80 mph standard, from the
#: eigenvalue ("+" more damped, "-" less damped, "=" the same), as computed when the study was
#: written: a change of the conversion, the model or the labels shows here.
DIRECTIONS = {
    "standard:70mph": "+", "standard:80mph": "=", "standard:87mph": "-",
    "cg-longitudinal:5inforward:motorcycle": "+", "cg-longitudinal:5inforward:with-rider": "+",
    "cg-longitudinal:2inforward:motorcycle": "+", "cg-longitudinal:2inforward:with-rider": "+",
    "cg-longitudinal:1inforward:motorcycle": "+", "cg-longitudinal:1inforward:with-rider": "+",
    "cg-longitudinal:5inrearward:motorcycle": "-", "cg-longitudinal:5inrearward:with-rider": "-",
    "cg-height:+20%:motorcycle": "+", "cg-height:+20%:with-rider": "+",
    "cg-height:-20%:motorcycle": "-", "cg-height:-20%:with-rider": "-",
    "wheelbase:+12in:fractions": "+", "wheelbase:+12in:from-rear-kept": "-",
    "wheelbase:+6in:fractions": "+", "wheelbase:+6in:from-rear-kept": "-",
    "wheelbase:+3in:fractions": "+", "wheelbase:+3in:from-rear-kept": "-",
    "wheelbase:-12in:fractions": "-", "wheelbase:-12in:from-rear-kept": "+",
    "weight:-20%:motorcycle": "-", "weight:-20%:with-rider": "-",
    "weight:+20%:motorcycle": "+", "weight:+20%:with-rider": "+",
    "yaw-inertia:-20%:motorcycle": "-", "yaw-inertia:-20%:whole": "-",
    "yaw-inertia:+20%:motorcycle": "+", "yaw-inertia:+20%:whole": "+",
    "roll-inertia:+20%:motorcycle": "+", "roll-inertia:+20%:whole": "+",
    "roll-inertia:-20%:motorcycle": "-", "roll-inertia:-20%:whole": "-",
    "front-offset:zero:totals-held": "+", "front-offset:zero:rear-frame-kept": "+",
    "front-offset:0.4inforward:absolute-totals-held": "+", "front-offset:0.4inforward:absolute-rear-frame-kept": "+",
    "front-offset:0.4inforward:change-totals-held": "-", "front-offset:0.4inforward:change-rear-frame-kept": "-",
    "front-offset:0.4inrearward:absolute-totals-held": "+", "front-offset:0.4inrearward:absolute-rear-frame-kept": "+",
    "front-offset:0.4inrearward:change-totals-held": "+", "front-offset:0.4inrearward:change-rear-frame-kept": "+",
    "caster:+6deg:totals-held": "+", "caster:+6deg:rear-frame-kept": "+",
    "caster:+4deg:totals-held": "+", "caster:+4deg:rear-frame-kept": "+",
    "caster:+2deg:totals-held": "+", "caster:+2deg:rear-frame-kept": "+",
    "caster:-6deg:totals-held": "-", "caster:-6deg:rear-frame-kept": "-",
    "trail:-1in:totals-held": "-", "trail:-1in:rear-frame-kept": "-",
    "trail:+1in:totals-held": "+", "trail:+1in:rear-frame-kept": "+",
    "steer-inertia:-20%:totals-held": "+", "steer-inertia:-20%:rear-frame-kept": "+",
    "steer-inertia:-15%:totals-held": "+", "steer-inertia:-15%:rear-frame-kept": "+",
    "steer-inertia:-8%:totals-held": "+", "steer-inertia:-8%:rear-frame-kept": "+",
    "steer-inertia:+20%:totals-held": "-", "steer-inertia:+20%:rear-frame-kept": "-",
    "steering-damping:-20%": "+", "steering-damping:+20%": "-",
    "front-spin:+20%": "+", "front-spin:-20%": "-",
    "rear-spin:enginereversed:engine-4.40": "+", "rear-spin:enginereversed:engine-2.20": "+",
    "rear-spin:-20%": "+", "rear-spin:+20%": "-",
    "front-tyre:+10%:aligning-follows": "+", "front-tyre:+10%:aligning-held": "+",
    "front-tyre:-10%:aligning-follows": "-", "front-tyre:-10%:aligning-held": "-",
    "rear-tyre:+10%:aligning-follows": "+", "rear-tyre:+10%:aligning-held": "+",
    "rear-tyre:-10%:aligning-follows": "-", "rear-tyre:-10%:aligning-held": "-",
    "aero:frontalarea+20%": "=", "aero:frontalarea-20%": "=",
    "aero:windshieldarea+20%": "=", "aero:windshieldarea-20%": "=",
}  # fmt: skip
SIGN = {"more damped": "+", "less damped": "-", "same": "="}


@pytest.fixture(scope="module")
def table() -> pd.DataFrame:
    return cv.run()


def conv(key: str) -> dict:
    return calspan.convert(VARS[key].edit(SHEET))  # the per-wheel tyre keys are not read by convert


def built(key: str) -> Vehicle:
    return cv.vehicle_from_sheet(VARS[key].edit(SHEET))


# -- the conversion and what each variation changes --------------------------------------
def test_the_sheet_converts_to_the_bundled_vehicle() -> None:
    assert STD == Vehicle.named("electra_glide").with_kind("rigid")
    assert STD.front_tyre == STD.rear_tyre == Vehicle.named("electra_glide").tyre


def test_every_key_is_unique_and_listed() -> None:
    keys = [v.key for v in cv.variations()]
    assert len(keys) == len(set(keys)) == len(DIRECTIONS)
    assert set(keys) == set(DIRECTIONS)


#: key -> (converted parameters that may change, the ones that must). B and H absorb totals.
B = {"xB", "zB", "mB", "IBxx", "IByy", "IBzz", "IBxz"}
H = {"xH", "zH", "IHxx", "IHyy", "IHzz", "IHxz"}
ALLOWED = {
    "wheelbase:+12in:fractions": (B | H | {"w", "saddle.x"}, {"w"}),
    "wheelbase:-12in:from-rear-kept": (B | H | {"w"}, {"w"}),
    "trail:+1in:totals-held": (B | H | {"c"}, {"c"}),
    "trail:+1in:rear-frame-kept": (H | {"c"}, {"c"}),
    "caster:+6deg:totals-held": (B | H | {"lam"}, {"lam"}),
    "caster:-6deg:rear-frame-kept": (H | {"lam"}, {"lam"}),
    "steering-damping:+20%": ({"c_delta"}, {"c_delta"}),
    "front-spin:+20%": ({"IFyy", "IFxx", "mF", "mR", "mH"} | B | H, {"IFyy"}),  # the wheel mass follows (A6)
    "rear-spin:enginereversed:engine-4.40": ({"IRyy", "IRxx"} | B, {"IRyy"}),
    "front-tyre:+10%:aligning-follows": ({"front.C_alpha", "front.C_Malpha"}, {"front.C_alpha", "front.C_Malpha"}),
    "front-tyre:+10%:aligning-held": ({"front.C_alpha"}, {"front.C_alpha"}),
    "rear-tyre:-10%:aligning-held": ({"rear.C_alpha"}, {"rear.C_alpha"}),
    "weight:+20%:motorcycle": (B, {"mB"}),
    "weight:+20%:with-rider": (B, {"mB"}),
    "cg-longitudinal:5inforward:motorcycle": (B, {"xB"}),
    "cg-longitudinal:5inforward:with-rider": (B | {"saddle.x"}, {"xB", "saddle.x"}),
    "cg-height:+20%:with-rider": (B | {"saddle.z"}, {"zB", "saddle.z"}),
    "yaw-inertia:+20%:whole": (B, {"IBzz", "IByy"}),
    "roll-inertia:-20%:motorcycle": (B, {"IBxx", "IByy"}),
    "front-offset:zero:totals-held": (B | H, {"xH", "zH"}),
    "front-offset:zero:rear-frame-kept": (H, {"xH", "zH"}),
    "steer-inertia:-20%:rear-frame-kept": (H, {"IHxx", "IHzz", "IHxz"}),
    "aero:frontalarea+20%": (set(), set()),
}


@pytest.mark.parametrize("key", sorted(ALLOWED))
def test_a_variation_changes_what_it_names_and_nothing_else(key: str) -> None:
    may, must = ALLOWED[key]
    changed = set(cv.changed_parts(built(key), STD).split())
    assert must <= changed, (key, changed)
    assert changed <= may, (key, changed - may)


def test_geometry_variations_move_their_parameter_by_the_stated_amount() -> None:
    b0 = STD.bike
    assert built("wheelbase:+12in:fractions").bike["w"] == pytest.approx(b0["w"] + 12 * IN, abs=1e-15)
    assert built("wheelbase:-12in:fractions").bike["w"] == pytest.approx(b0["w"] - 12 * IN, abs=1e-15)
    assert built("trail:-1in:totals-held").bike["c"] == pytest.approx(b0["c"] - IN, abs=1e-15)
    assert built("caster:+4deg:totals-held").bike["lam"] == pytest.approx(b0["lam"] + 4 * DEG, abs=1e-15)
    assert built("caster:-6deg:totals-held").bike["lam"] == pytest.approx(b0["lam"] - 6 * DEG, abs=1e-15)
    assert built("steering-damping:-20%").c_delta == pytest.approx(0.8 * STD.c_delta, rel=1e-14)
    assert built("front-spin:-20%").bike["IFyy"] == pytest.approx(0.8 * 7.20 * LBIN2, rel=1e-14)
    assert built("rear-spin:+20%").bike["IRyy"] == pytest.approx(1.2 * 11.60 * LBIN2, rel=1e-14)
    # engine reversed: wheel - engine = 11.60 - 2 e (the assumed engine shares)
    assert built("rear-spin:enginereversed:engine-4.40").bike["IRyy"] == pytest.approx(2.80 * LBIN2, rel=1e-14)
    assert built("rear-spin:enginereversed:engine-2.20").bike["IRyy"] == pytest.approx(7.20 * LBIN2, rel=1e-14)
    t = built("front-tyre:-10%:aligning-follows")
    assert t.front_tyre.C_alpha == pytest.approx(0.9 * STD.front_tyre.C_alpha, rel=1e-14)
    assert t.front_tyre.C_Malpha == pytest.approx(0.9 * STD.front_tyre.C_Malpha, rel=1e-14)
    assert t.rear_tyre == STD.rear_tyre


def test_whole_vehicle_readings_move_the_whole_vehicle() -> None:
    w0 = STD_CONV["whole"]
    m_m, m_p = 790 * LB, 220 * LB
    w = conv("cg-longitudinal:5inforward:with-rider")["whole"]
    assert w["x"] == pytest.approx(w0["x"] + 5 * IN, abs=1e-12) and w["z"] == pytest.approx(w0["z"], abs=1e-12)
    w = conv("cg-longitudinal:5inforward:motorcycle")["whole"]
    assert w["x"] == pytest.approx(w0["x"] + 5 * IN * m_m / (m_m + m_p), abs=1e-12)
    w = conv("cg-height:-20%:with-rider")["whole"]
    assert w["z"] == pytest.approx(0.8 * w0["z"], abs=1e-12)
    w = conv("weight:+20%:with-rider")["whole"]
    assert w["m"] == pytest.approx(1.2 * w0["m"], rel=1e-14)
    assert (w["x"], w["z"]) == pytest.approx((w0["x"], w0["z"]), abs=1e-12)  # both c.g.s held
    assert conv("weight:-20%:motorcycle")["whole"]["m"] == pytest.approx(w0["m"] - 0.2 * m_m, rel=1e-14)
    assert conv("yaw-inertia:+20%:whole")["whole"]["inertia"][2] == pytest.approx(1.2 * w0["inertia"][2], rel=1e-12)
    assert conv("roll-inertia:-20%:whole")["whole"]["inertia"][0] == pytest.approx(0.8 * w0["inertia"][0], rel=1e-12)
    assert conv("yaw-inertia:-20%:motorcycle")["whole"]["inertia"][2] == pytest.approx(
        w0["inertia"][2] - 0.2 * 1000 * LBIN2, rel=1e-12)  # fmt: skip
    # the wheelbase readings: the c.g. in proportion, or at its distance from the rear contact
    w_new = (61.5 + 12) / 61.5
    assert conv("wheelbase:+12in:fractions")["whole"]["x"] == pytest.approx(w_new * w0["x"], rel=1e-12)
    assert conv("wheelbase:+12in:from-rear-kept")["whole"]["x"] == pytest.approx(w0["x"], rel=1e-12)


def _offset_from_axis(c: dict) -> float:
    """Perpendicular distance of the front-assembly c.g. from the steer axis, + ahead [m]."""
    b, fa = c["bike"], c["front_assembly"]
    lam, ground = b["lam"], b["w"] + b["c"]
    return (fa["x"] - ground) * math.cos(lam) - fa["z"] * math.sin(lam)


def test_front_assembly_readings() -> None:
    assert _offset_from_axis(STD_CONV) == pytest.approx(1.90 * IN, abs=1e-12)  # the geometry is right
    assert _offset_from_axis(conv("front-offset:zero:totals-held")) == pytest.approx(0.0, abs=1e-12)
    assert _offset_from_axis(conv("front-offset:0.4inforward:absolute-totals-held")) == pytest.approx(0.4 * IN)
    assert _offset_from_axis(conv("front-offset:0.4inrearward:absolute-totals-held")) == pytest.approx(-0.4 * IN)
    assert _offset_from_axis(conv("front-offset:0.4inforward:change-totals-held")) == pytest.approx(2.30 * IN)
    # steer inertia: the assembly's inertia about the steer axis x 0.8, nothing else of it
    d = np.subtract(conv("steer-inertia:-20%:totals-held")["front_assembly"]["inertia"],
                    STD_CONV["front_assembly"]["inertia"])  # fmt: skip
    expect = calspan.rotate_steer(0.0, 0.0, -0.2 * 16.40 * LBIN2, 0.0, STD.bike["lam"])
    np.testing.assert_allclose(d, expect, atol=1e-14)
    # rear frame kept: B is the standard's exactly, the motorcycle totals moved instead
    for key in ("front-offset:zero:rear-frame-kept", "caster:+6deg:rear-frame-kept", "trail:-1in:rear-frame-kept",
                "steer-inertia:+20%:rear-frame-kept"):  # fmt: skip
        b = conv(key)["bike"]
        for k in sorted(B):
            assert b[k] == pytest.approx(STD.bike[k], rel=1e-10, abs=1e-12), (key, k)


def test_the_pitch_inertia_added_to_the_inertia_variations_does_not_change_the_lateral_dynamics() -> None:
    b = STD.bike.to_dict()
    b["IByy"] -= 20.0
    moved = STD.replace(bike=Bicycle(b, name="pitch"))
    v = [30.0, 35.76, 40.0]
    np.testing.assert_array_equal(moved.model("rigid").eigenvalues(v), STD.model("rigid").eigenvalues(v))


# -- the results ------------------------------------------------------------------------
def test_the_standard_rows_equal_the_motorcycle_study(table: pd.DataFrame) -> None:
    model = Vehicle.named("electra_glide").model("rigid")
    marks = motorcycle.mode_table(model, [m * motorcycle.MPH for m in (70.0, 80.0, 87.0)], "rigid front")
    weave = marks[marks["mode"] == "weave"]
    std = table[table["group"] == "standard"].sort_values("v_mph")
    np.testing.assert_array_equal(std["eig_real_1_per_s"].to_numpy(), weave["real"].to_numpy())
    np.testing.assert_array_equal(std["eig_freq_hz"].to_numpy(), weave["freq_hz"].to_numpy())
    pulse = motorcycle.saddle_pulse(model, 80 * motorcycle.MPH, Vehicle.named("electra_glide").saddle)
    row = std[std["v_mph"] == 80.0].iloc[0]
    assert row["linear_t_double_s"] == pytest.approx(pulse["t_double"], rel=1e-6)
    assert row["linear_freq_hz"] == pytest.approx(pulse["frequency"], rel=1e-6)
    assert row["eig_t_double_s"] == pytest.approx(math.log(2) / row["eig_real_1_per_s"], rel=1e-15)
    assert row["linear_initial_amplitude_rel"] == 1.0 and row["saturating_initial_amplitude_rel"] == 1.0


def test_directions_are_reproducible(table: pd.DataFrame) -> None:
    got = dict(zip(table["key"], (SIGN[d] for d in table["eig_direction"]), strict=True))
    assert got == DIRECTIONS
    again = cv.run(only=["trail", "rear spin"])
    mine = table.set_index("key").loc[again["key"]]
    cols = [c for c in again.columns if c.endswith(("_1_per_s", "_hz", "_rad"))]
    np.testing.assert_array_equal(again[cols].to_numpy(dtype=float), mine[cols].to_numpy(dtype=float))


def test_time_domain_agrees_with_the_eigenvalue(table: pd.DataFrame) -> None:
    """Two time-domain measurements against the eigenvalue: the modal fit of the linear response
    (equal to the eigenvalue), and the filtered roll's peaks (no modes: the measurement of the
    nonlinear laws), whose direction must agree wherever the eigenvalue moves by more than its
    error. The saturating law equals the linear one at small amplitude, so its directions agree
    too."""
    measured = table.dropna(subset=["linear_filtered_exponent_1_per_s"])
    np.testing.assert_allclose(table["linear_exponent_1_per_s"], table["eig_real_1_per_s"], atol=2e-4)
    err = (measured["linear_filtered_exponent_1_per_s"] - measured["eig_real_1_per_s"]).abs()
    assert err.max() < 5e-3 and len(measured) >= 75, (err.max(), len(measured))
    ref = table[table["key"] == "standard:80mph"].iloc[0]
    d_eig = table["eig_real_1_per_s"] - ref["eig_real_1_per_s"]
    for col, tol in (("linear_exponent_1_per_s", 1e-3), ("linear_filtered_exponent_1_per_s", 2 * err.max()),
                     ("saturating_exponent_1_per_s", 5e-3)):  # fmt: skip
        d = table[col] - ref[col]
        clear = (d_eig.abs() > tol) & d.notna()
        assert clear.sum() >= 60, (col, clear.sum())
        wrong = clear & (np.sign(d) != np.sign(d_eig))
        assert not wrong.any(), (col, list(table.loc[wrong, "key"]))
    # convergent / divergent by both methods
    both = table.dropna(subset=["saturating_exponent_1_per_s"])
    strong = both["eig_real_1_per_s"].abs() > 0.02
    assert (both.loc[strong, "eig_convergent"] == both.loc[strong, "saturating_convergent"]).all()
    assert table.loc[table["key"] == "cg-longitudinal:5inforward:with-rider", "linear_convergent"].item()


def test_the_initial_amplitude(table: pd.DataFrame) -> None:
    """The second roll peak comes just after the force (0.5 s), is the same for both tyre laws
    (0.03 rad is small for the tyres) and scales as the inertia says: 20 % more mass with the
    rider under the same force gives a smaller swing, 20 % less a larger one."""
    assert table["linear_second_peak_time_s"].between(0.5, 0.7).all()
    np.testing.assert_allclose(table["saturating_initial_amplitude_rel"], table["linear_initial_amplitude_rel"],
                               rtol=5e-3)  # fmt: skip
    amp = table.set_index("key")["linear_initial_amplitude_rel"]
    assert amp["weight:+20%:with-rider"] < 0.9 < 1.1 < amp["weight:-20%:with-rider"]
    assert amp["standard:80mph"] == 1.0


def test_a_variation_without_effect_is_flagged(table: pd.DataFrame) -> None:
    aero = table[table["group"] == "aero"]
    assert aero["no_effect"].all() and not table.loc[table["group"] != "aero", "no_effect"].any()
    assert (aero["changed"] == "").all()


# -- the extension points ---------------------------------------------------------------
def test_build_transform_and_law_options_reach_the_results() -> None:
    # a build that uses the frontal area (as an aerodynamic conversion would) gives the aero rows an effect
    def build(s: dict) -> Vehicle:
        veh = cv.vehicle_from_sheet(s)
        return veh.with_c_delta(veh.c_delta * s["frontal_area_in2"] / 1193.0)

    df = cv.run(only=["aero:frontalarea+20%"], laws=["linear"], build=build)
    row = df.set_index("key").loc["aero:frontalarea+20%"]
    assert not row["no_effect"] and row["changed"] == "c_delta" and row["eig_direction"] == "less damped"
    # a transform applies to the standard too
    df = cv.run(only=["standard:80mph"], laws=["linear"], transform=lambda v: v.with_c_delta(0.0))
    model = Vehicle.named("electra_glide").with_c_delta(0.0).model("rigid")
    assert df["eig_real_1_per_s"].item() == cv.weave_eigen(model, 80 * motorcycle.MPH)["eig_real_1_per_s"]
    # per-law simulate keywords
    soft = cv.run(only=["standard:80mph"], laws={"saturating": {"saturation": Saturation(force_D=0.3)}})
    hard = cv.run(only=["standard:80mph"], laws={"saturating": {}})
    assert soft["saturating_exponent_1_per_s"].item() != hard["saturating_exponent_1_per_s"].item()
    with pytest.raises(TypeError, match="laws"):
        cv.run(only=["standard"], laws="linear")


def test_select() -> None:
    assert [v.key for v in cv.select(["wheelbase:+12in"])] == [
        "standard:80mph", "wheelbase:+12in:fractions", "wheelbase:+12in:from-rear-kept"]  # fmt: skip
    with pytest.raises(ValueError, match="'nope' matches no variation"):
        cv.select(["nope"])


# -- the CLI ------------------------------------------------------------------------------
def test_cli_writes_the_table_and_figure(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["study", "motorcycle", "--variations", "--only", "steering damping,trail:+1in",
                 "--out", str(tmp_path)]) == 0  # fmt: skip
    df = pd.read_csv(tmp_path / "calspan_variations.csv")
    assert list(df["key"]) == ["standard:80mph", "trail:+1in:totals-held", "trail:+1in:rear-frame-kept",
                               "steering-damping:-20%", "steering-damping:+20%"]  # fmt: skip
    for col in ("v_mph", "v_m_per_s", "eig_real_1_per_s", "eig_freq_hz", "eig_t_half_s", "eig_t_double_s",
                "linear_t_double_s", "saturating_t_double_s", "linear_initial_amplitude_rel"):  # fmt: skip
        assert col in df.columns
    assert (tmp_path / "calspan_variations.png").stat().st_size > 10_000
    out = capsys.readouterr().out
    assert "steering damping" in out and "T2" in out
    assert main(["study", "motorcycle", "--variations", "--only", "nosuch", "--out", str(tmp_path)]) == 2
    assert main(["study", "motorcycle", "--variations", "--laws", "nosuch", "--out", str(tmp_path)]) == 2
    assert main(["study", "motorcycle", "--only", "trail", "--out", str(tmp_path)]) == 2
    assert "nosuch" in capsys.readouterr().err
