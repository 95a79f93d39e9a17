"""The explorer's compute layer (no browser): validation messages, numbers against the
Python API, downloads, and that no input makes it raise."""

from __future__ import annotations

import base64
import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from bikestab import Bicycle, Compliance, Extended, Tyre, Vehicle, Whipple
from bikestab.errors import ParameterFileWarning
from bikestab.explorer import compute as C

DATA = Path(__file__).parent / "data"


def form(**changes):
    d = C.defaults()
    state = {
        "bike": {"name": "benchmark"},
        "model": "whipple",
        "v_min": "0",
        "v_max": "25",
        "params": {k: str(v) for k, v in d["params"].items()},
        "battery": dict(d["battery"]),
        "hubs": dict(d["hubs"]),
        "tyre": {k: ("" if v is None else str(v)) for k, v in d["tyre"].items()},
        "c_delta": "0",
        "compliance": dict(d["compliance"]),
    }
    for k, v in changes.items():
        if k in C.BIKE_FIELDS:
            state["params"][k] = v
        elif k in C.BATTERY_FIELDS:
            state["battery"][k] = v
        elif k.startswith("hub_"):
            state["hubs"][k] = v
        elif k in state["tyre"]:
            state["tyre"][k] = v
        elif k in state["compliance"]:
            state["compliance"][k] = v
        else:
            state[k] = v
    return state


def f64(s: str) -> np.ndarray:
    return np.frombuffer(base64.b64decode(s), dtype="<f8")


@pytest.mark.parametrize("c", [0.02, 0.08, 0.12])
def test_whipple_weave_speed_is_the_api_value(c):
    r = C.compute(form(c=str(c)))
    assert r["ok"], r["errors"]
    crit = Whipple(Bicycle.benchmark().replace(c=c)).critical_speeds()
    assert r["text"]["weave_speed"] == C.format_speed(crit.weave_speed)
    assert r["weave_speed"] == pytest.approx(crit.weave_speed, abs=1e-12)
    assert r["capsize_speed"] == pytest.approx(crit.capsize_speed, abs=1e-12)


def test_whipple_stable_band_is_weave_to_capsize():
    """The band is the core's self-stable interval (Indexes); its ends are the exact
    quartic weave and capsize speeds to rounding."""
    r = C.compute(form())
    crit = Whipple(Bicycle.benchmark()).critical_speeds()
    ix = Whipple(Bicycle.benchmark()).indexes(0.0, 25.0)
    assert r["stable_intervals"] == [list(ix.self_stable_intervals[0])]
    np.testing.assert_allclose(r["stable_intervals"], [[crit.weave_speed, crit.capsize_speed]], rtol=1e-12)
    assert [c["mode"] for c in r["changes"]] == ["weave", "capsize"]


def test_curves_are_the_api_sweep():
    """The plotted curves are the tracked curves of ``model.sweep`` with their labels."""
    r = C.compute(form(model="extended"))
    v = f64(r["speeds"])
    re = f64(r["real"]).reshape(r["n_speeds"], r["n_eigenvalues"])
    sweep = Extended(Bicycle.benchmark()).sweep(v)
    np.testing.assert_array_equal(re, sweep.eigenvalues.real)
    assert r["labels"] == list(sweep.curve_labels) and r["labels"][:2] == ["weave", "weave"]
    assert v[0] == 0.0 and v[-1] == 25.0
    assert r["text"]["vehicle"].startswith("tyres: nominal (Doria & Roa 2017); compliance: nominal")


def test_a_vehicle_brings_its_own_tyres():
    """electra_glide: the extended model with the motorcycle's own tyre, compliance and
    damper (issue 13: the nominal bicycle tyre gave 6.48 1/s at 20 m/s)."""
    state = {"bike": {"name": "electra_glide"}, "model": "extended", "v_min": "0", "v_max": "20"}
    r = C.compute(state)
    assert r["ok"], r["errors"]
    re = f64(r["real"]).reshape(r["n_speeds"], r["n_eigenvalues"])
    assert abs(re[-1].max() - 0.8353743519667203) <= 1e-12
    assert r["text"]["vehicle"].startswith("tyres: from electra_glide; compliance: from electra_glide")
    # The page sends the controls it was given by /api/bike: the same numbers.
    own = C.vehicle_controls(Vehicle.named("electra_glide"))
    r2 = C.compute({**state, "tyre": own["tyre"], "compliance": own["compliance"], "c_delta": own["c_delta"]})
    assert r2["real"] == r["real"] and r2["vehicle"] == r["vehicle"]
    # A changed control overrides the vehicle's part and says so.
    r3 = C.compute({**state, "tyre": {**own["tyre"], "C_alpha": "12.753"}})
    assert r3["text"]["vehicle"].startswith("tyres: explorer controls; compliance: from electra_glide")


@pytest.mark.parametrize(("model", "speeds"), [("extended", [7.696, 24.487]), ("rigid", [7.455])])
def test_extended_stability_changes(model, speeds):
    """docs/extended_model.md: weave stable from 7.70 m/s (7.46 rigid), unstable again at
    24.49 m/s with the nominal compliance; each speed bisected to 1e-10 m/s."""
    r = C.compute(form(model=model))
    got = [ch["speed"] for ch in r["changes"]]
    assert got == pytest.approx(speeds, abs=1e-3)
    tyre, comp = Tyre.nominal(), None if model == "rigid" else Compliance.nominal()
    m = Extended(Bicycle.benchmark(), tyre=tyre, compliance=comp, rigid_front=model == "rigid")
    for s in got:
        lo, hi = m.eigenvalues([s - 1e-9, s + 1e-9]).real.max(axis=1)
        assert lo * hi < 0


def test_battery_and_hub_motors_change_the_bicycle():
    r = C.compute(
        form(
            battery_m="4",
            battery_x="0.6",
            battery_z="-0.5",
            hub_rear_m="3",
            hub_rear_Ixx="0.02",
            hub_rear_Iyy="0.03",
        )
    )
    assert r["ok"], r["errors"]
    want = Bicycle.benchmark().add_mass("rear_frame", m=4, x=0.6, z=-0.5).add_hub_motor("rear", m=3, Ixx=0.02, Iyy=0.03)
    assert r["effective"] == want.to_dict()
    assert r["weave_speed"] == pytest.approx(Whipple(want).critical_speeds(0, 25).weave_speed, abs=1e-12)


@pytest.mark.parametrize(
    ("changes", "key", "expected"),
    [
        ({"mB": "-5"}, "mB", lambda: _message(lambda: Bicycle.benchmark().replace(mB=-5))),
        ({"c": "abc"}, "c", lambda: "c = 'abc': not a number"),
        ({"lam": "2"}, "lam", lambda: _message(lambda: Bicycle.benchmark().replace(lam=2))),
        ({"w": ""}, "w", lambda: "w: enter a number"),
        (
            {"model": "extended", "C_alpha": "-1"},
            "C_alpha",
            lambda: _message(lambda: Tyre.nominal().replace(C_alpha=-1)),
        ),
        (
            {"model": "extended", "k_beta": "0"},
            "k_beta",
            lambda: _message(lambda: Compliance.nominal().replace(k_beta=0)),
        ),
        (
            {"model": "rigid", "c_delta": "-1"},
            "c_delta",
            lambda: _message(lambda: Extended(Bicycle.benchmark(), c_delta=-1)),
        ),
        (
            {"battery_m": "-2"},
            "battery_m",
            lambda: "battery_m = -2: must be >= 0 kg (the explorer adds masses)",
        ),
        ({"v_max": "0"}, "v_max", lambda: "v_max = 0: must be > v_min = 0 m/s"),
        ({"v_min": "-1"}, "v_min", lambda: "v_min = -1: must be >= 0 m/s"),
        ({"v_max": "1e6"}, "v_max", lambda: "v_max = 1e+06: must be <= 100 m/s"),
        (
            {"model": "unicycle"},
            "model",
            lambda: "model = 'unicycle': expected one of whipple, extended, rigid",
        ),
        ({"c": "nan"}, "c", lambda: "c = nan: must be a finite number"),
    ],
)
def test_bad_values_name_their_control(changes, key, expected):
    r = C.compute(form(**changes))
    assert not r["ok"]
    assert r["errors"][key] == expected()


def _message(f) -> str:
    with pytest.raises(ValueError) as e:
        f()
    return str(e.value)


def test_whipple_ignores_bad_tyre_values():
    """Tyre controls are disabled for the Whipple model and not validated."""
    assert C.compute(form(C_alpha="-1"))["ok"]


def test_uploads():
    bike = Bicycle.benchmark().replace(c=0.07)
    r = C.compute(form(bike={"filename": "mine.toml", "text": bike.to_toml()}, c="0.07"))
    assert r["ok"] and r["effective"] == bike.to_dict()
    yml = (DATA / "benchmark.yml").read_text()
    assert C.base_bicycle({"filename": "benchmark.yml", "text": yml}) == Bicycle.from_file(DATA / "benchmark.yml")
    txt = (DATA / "pista_riderBenchmark.txt").read_text()
    got = C.base_bicycle({"filename": "pista_riderBenchmark.txt", "text": txt})
    assert got == Bicycle.from_file(DATA / "pista_riderBenchmark.txt")
    bad = C.compute(form(bike={"filename": "bad.toml", "text": "w = [1"}))
    assert not bad["ok"] and bad["errors"]["bike"].startswith("bad.toml: malformed TOML")
    assert "/tmp" not in bad["errors"]["bike"]
    odd = C.compute(form(bike={"filename": "bike.json", "text": "{}"}))
    assert "unknown parameter file type" in odd["errors"]["bike"]


def not_rigid_toml() -> str:
    """The benchmark with a rear frame that is no rigid body (Iyy 30 > Ixx + Izz, no
    uncertainty): refused under the default rule, loaded (with a warning) by strict=False."""
    text = Bicycle.benchmark().to_toml()
    assert "Iyy = 11.0" in text
    return text.replace("Iyy = 11.0", "Iyy = 30.0")


def test_uploads_follow_the_servers_inertia_rule():
    state = form(bike={"filename": "frame.toml", "text": not_rigid_toml()})
    refused = C.compute(state)
    assert not refused["ok"] and "frame.toml" in refused["errors"]["bike"]
    message = refused["errors"]["bike"]
    assert "rear_frame" in message and message.endswith("started with 'bikestab serve --strict false' loads it")
    with pytest.warns(ParameterFileWarning, match="rear"):
        assert C.compute(state, strict=False)["ok"]
    with pytest.warns(ParameterFileWarning, match="rear"):
        assert "Iyy = 30.0" in C.export_toml(form(bike={"filename": "frame2.toml", "text": not_rigid_toml()},
                                                  params={}), strict=False)  # fmt: skip


def test_export_toml_round_trip(tmp_path):
    state = form(model="extended", c="0.1", battery_m="4", hub_front_m="2.5", hub_front_Ixx="0.02")
    text = C.export_toml(state)
    assert text.startswith("# bikestab explorer: model extended")
    path = tmp_path / "explorer.toml"
    path.write_text(text)
    want = Bicycle.benchmark().replace(c=0.1).add_mass("rear_frame", m=4, x=0.6, z=-0.5)
    want = want.add_hub_motor("front", m=2.5, Ixx=0.02)
    assert Bicycle.from_file(path) == want
    # It is a vehicle file: the tyres, compliance and damper used read back too.
    back = Vehicle.from_file(path)
    assert back.bike == want and back.tyre == Tyre.nominal() and back.compliance == Compliance.nominal()
    own = Vehicle.named("electra_glide")
    state = {"bike": {"name": "electra_glide"}, "model": "rigid", "c_delta": "2.5"}
    path.write_text(C.export_toml(state))
    assert Vehicle.from_file(path) == own.with_c_delta(2.5)


def test_export_csv():
    text = C.export_csv(form(model="rigid"))
    lines = text.splitlines()
    assert lines[0] == "v," + ",".join(f"re{k},im{k}" for k in range(1, 11))
    assert len(lines) == 1 + C.N_SPEEDS
    with pytest.raises(C.InputError):
        C.export_csv(form(mB="-5"))


def test_format_speed():
    assert C.format_speed(4.2923825363411) == "4.292383 m/s"
    assert C.format_speed(None) == C.format_speed(math.nan) == "none in range"


_junk = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(-(10**6), 10**6),
    st.floats(allow_nan=True, allow_infinity=True),
    st.text(max_size=8),
    st.lists(st.integers(), max_size=2),
    st.dictionaries(st.text(max_size=3), st.integers(), max_size=2),
)


@settings(max_examples=150, deadline=None)
@given(
    key=st.sampled_from(
        [
            *C.BIKE_FIELDS,
            *C.BATTERY_FIELDS,
            "hub_rear_m",
            "hub_front_Iyy",
            "C_alpha",
            "sigma_gamma",
            "k_beta",
            "h_beta",
            "c_delta",
            "v_min",
            "v_max",
            "model",
            "bike",
        ]
    ),
    value=_junk,
    model=st.sampled_from(C.MODELS),
)
def test_no_input_raises(key, value, model):
    """Whatever is typed into one control, compute answers (ok, or a message for it)."""
    r = C.compute(form(**{"model": model, key: value}))
    assert r["ok"] or (r["errors"] and all(isinstance(m, str) and m for m in r["errors"].values()))


@pytest.mark.parametrize(
    "state",
    [
        None,
        [],
        "x",
        3,
        {"params": 5},
        {"params": {"c": {}}},
        {"hubs": [1]},
        {"battery": "x"},
        {"model": "extended", "tyre": [1]},
        {"model": "extended", "compliance": 3},
        {"bike": 7},
        {"bike": {"text": 5}},
        {"bike": {"name": None}},
        {"model": ["whipple"]},
    ],
)
def test_malformed_states(state):
    r = C.compute(state)
    assert not r["ok"] and all(isinstance(m, str) and m for m in r["errors"].values())


def test_every_bicycle_parameter_has_a_control():
    """All 26 benchmark parameters are edited (issue 18: 7 of 26 were), each changes the
    numbers as the API does."""
    from bikestab.bicycle import PARAMETER_NAMES
    from bikestab.explorer.controls import CONTROLS, GROUPS

    assert [k for k in CONTROLS if k in PARAMETER_NAMES] == list(PARAMETER_NAMES)
    groups = {CONTROLS[k].group for k in PARAMETER_NAMES}
    assert groups == {"geometry", "rear_wheel", "rear_frame", "front_frame", "front_wheel"}
    assert all(c.group in GROUPS and c.unit for c in CONTROLS.values())
    for key, value in (("IBxz", 1.8), ("zH", -0.75), ("IFyy", 0.27), ("g", 9.0)):
        r = C.compute(form(**{key: str(value)}))
        want = Whipple(Bicycle.benchmark().replace(**{key: value})).critical_speeds()
        assert r["weave_speed"] == pytest.approx(want.weave_speed, abs=1e-12), key


def test_shown_numbers_have_units_and_no_float_noise():
    r = C.compute(form(model="extended"))
    ix = Extended(Bicycle.benchmark()).indexes(0.0, 25.0)
    ((a, b),) = ix.self_stable_intervals
    assert r["text"]["stable_interval"] == f"[{a:.6f}, {b:.6f}] m/s"
    assert r["text"]["indexes"]["weave_area"] == f"{ix.weave_area:.6g} 1/s × m/s"
    assert r["text"]["indexes"]["self_stability_range"] == f"{ix.self_stability_range:.6g} m/s"
    from bikestab.explorer.formatting import rounded

    assert rounded(Vehicle.named("electra_glide").bike["c"]) == "0.136144"
    assert C.compute(form())["text"]["indexes"]["wobble_area"] == "no such mode"


def test_curve_styles_come_from_the_style_table():
    from bikestab.style import mode_style, style_table

    r = C.compute(form(model="extended"))
    assert r["styles"] == [{"colour": mode_style(k).colour, "dash": mode_style(k).dash} for k in r["labels"]]
    assert C.defaults()["styles"] == style_table()
    js = (Path(C.__file__).parent / "static" / "explorer.js").read_text()
    assert not any(s["colour"].lower() in js.lower() for s in style_table().values())


def test_unknown_fields_are_rejected_with_the_known_ones():
    r = C.compute({"params": {"cc": "1"}, "speed": 3})
    assert r["errors"]["params"].startswith("params: unknown field(s) ['cc']; known: w, c, lam, g, rR")
    assert r["errors"]["form"].startswith("unknown field(s) ['speed']; known: bike, model")


def test_whipple_export_keeps_the_tyre_controls(tmp_path):
    """The download is the whole vehicle whatever model is shown: tyre, compliance and damper
    set in the page are real keys of the file, and it loads back through Vehicle.load."""
    state = form(model="whipple", C_alpha="10.5", k_beta="3000", c_delta="1.5")
    path = tmp_path / "v.toml"
    path.write_text(C.export_toml(state))
    back = Vehicle.load(path)
    assert back.tyre == Tyre.nominal().replace(C_alpha=10.5)
    assert back.compliance == Compliance.nominal().replace(k_beta=3000.0) and back.c_delta == 1.5
    bad = form(model="whipple", C_alpha="-1")  # unused by Whipple: the vehicle's own is kept
    path.write_text(C.export_toml(bad))
    assert Vehicle.load(path).tyre == Tyre.nominal()


@pytest.mark.parametrize("name", ["benchmark", "electra_glide"])
def test_outline_is_the_benchmark_geometry(name):
    """The side view: wheels of radius rR, rF at 0 and w; the steer axis meets the ground at
    w + c with tilt lam; the front hub is the fork offset rF sin(lam) - c cos(lam) from it."""
    from bikestab.explorer.outline import outline

    bike = Vehicle.named(name).bike
    o = outline(bike)
    rear, front = o["circles"]
    assert (rear["x"], rear["y"], rear["r"]) == (0.0, bike["rR"], bike["rR"])
    assert (front["x"], front["y"], front["r"]) == (bike["w"], bike["rF"], bike["rF"])
    (gx, gy), (tx, ty) = o["lines"][1]["points"]
    assert (gx, gy) == (bike["w"] + bike["c"], 0.0)
    assert math.atan2(gx - tx, ty - gy) == pytest.approx(bike["lam"], abs=1e-12)
    ux, uy = (tx - gx) / math.hypot(tx - gx, ty - gy), (ty - gy) / math.hypot(tx - gx, ty - gy)
    offset = abs((bike["w"] - gx) * uy - (bike["rF"] - gy) * ux)
    assert offset == pytest.approx(bike["rF"] * math.sin(bike["lam"]) - bike["c"] * math.cos(bike["lam"]), abs=1e-12)
    assert [(m["x"], m["y"], m["m"]) for m in o["masses"]][1:3] == [
        (bike["xB"], -bike["zB"], bike["mB"]),
        (bike["xH"], -bike["zH"], bike["mH"]),
    ]


def test_outline_ellipses_and_marks_are_geometry_datas():
    """The side view's inertia ellipses, added mass and hub motor are those of
    bikestab.geometry.geometry_data (what plots.geometry draws) of the explorer's bicycle,
    the bicycle built by the API from the same changes; a slider that changes an inertia
    changes its ellipse and no other."""
    from bikestab.geometry import BODIES, BODY_COLOURS, geometry_data

    r = C.compute(form(battery_m="4", battery_x="0.6", battery_z="-0.5", hub_rear_m="3", IBxz="2.0"))
    bike = Bicycle.benchmark().replace(IBxz=2.0).add_mass("rear_frame", m=4.0, x=0.6, z=-0.5)
    bike = bike.add_hub_motor("rear", m=3.0)
    g = geometry_data(bike, [{"name": "battery", "m": 4.0, "x": 0.6, "z": -0.5}], [{"wheel": "rear", "m": 3.0}])
    got = r["outline"]["ellipses"]
    assert [e["name"] for e in got] == list(BODIES.values())
    for e, (body, want) in zip(got, g["ellipses"].items(), strict=True):
        assert (e["x"], e["y"]) == want["centre"]
        assert [e[k] for k in ("width", "height", "angle")] == [want[k] for k in ("width", "height", "angle")]
        assert e["m"] == want["mass"]
        assert e["colour"] == BODY_COLOURS[body]
    # The equimomental ellipse of the front wheel (Izz = Ixx, no Ixz): the moments about the
    # in-plane axes are Iyy + Ixx - Ixx = Iyy, so full axes 2 sqrt(5 Iyy / (2 m)), a circle.
    front = got[3]
    assert front["width"] == pytest.approx(2 * math.sqrt(2.5 * 0.28 / 3.0), rel=1e-12) == front["height"]
    marks = r["outline"]["marks"]
    assert [(m["name"], m["kind"], m["x"], m["y"], m["m"]) for m in marks] == [
        ("battery", "mass", 0.6, 0.5, 4.0),
        ("rear hub motor", "motor", 0.0, 0.3, 3.0),
    ]
    # A slider of the rear frame's inertia moves only the rear frame's ellipse.
    other = C.compute(form(battery_m="4", battery_x="0.6", battery_z="-0.5", hub_rear_m="3", IBxz="1.0"))
    changed = [a["name"] for a, b in zip(got, other["outline"]["ellipses"], strict=True) if a != b]
    assert changed == ["rear frame"]
    assert C.compute(form())["outline"]["marks"] == []
