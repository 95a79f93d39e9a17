"""The explorer's model options (issue 17): tyre lag, aerodynamics and rider lean give the
model that the API builds from the same vehicle, bit for bit; the speed range follows what
the model accepts and says so; bad values come back as the field's message; the downloads
carry the options."""

from __future__ import annotations

import base64
import tempfile
from pathlib import Path

import numpy as np
import pytest

from bikestab import Vehicle, calspan
from bikestab.explorer import compute as C
from bikestab.explorer.options import ASSUMED_LEAN, CALSPAN_AERO, CALSPAN_LEAN, option_controls
from bikestab.tables import eigen_table

EG = {"bike": {"name": "electra_glide"}}
#: The Calspan rider with the page's assumed hinge (A16: not in the data).
HINGE = (ASSUMED_LEAN["lean_hinge_height"], ASSUMED_LEAN["lean_stiffness"], ASSUMED_LEAN["lean_damping"])


def f64(s: str) -> np.ndarray:
    return np.frombuffer(base64.b64decode(s), dtype="<f8")


def curves(r: dict) -> np.ndarray:
    shape = (r["n_speeds"], r["n_eigenvalues"])
    re, fr = f64(r["real"]).reshape(shape), f64(r["frequency"]).reshape(shape)
    return re, fr


def api_vehicle(option: str) -> Vehicle:
    """The electra_glide with one option, built through the API alone."""
    eg = Vehicle.named("electra_glide")
    if option == "no lag":
        return eg.with_tyre(eg.front_tyre.no_lag())
    if option == "front no lag":
        return eg.with_tyre(eg.front_tyre.no_lag(), eg.rear_tyre)
    if option == "aero":
        return eg.with_aero(calspan.electra_glide_aero())
    if option == "rider lean":
        return eg.with_rider_lean(calspan.electra_glide_rider_lean(*HINGE))
    assert option == "all"
    return api_vehicle("no lag").with_aero(calspan.electra_glide_aero()).with_rider_lean(
        calspan.electra_glide_rider_lean(*HINGE)
    )


FORMS = {
    "no lag": {"lag": "none"},
    "front no lag": {"lag": {"front": "none"}},
    "aero": {"aero": "calspan"},
    "rider lean": {"rider_lean": "hinged"},
    "all": {"lag": "none", "aero": "calspan", "rider_lean": "hinged"},
}


@pytest.mark.parametrize("kind", ["extended", "rigid"])
@pytest.mark.parametrize("option", list(FORMS))
def test_each_option_is_the_api_model_bit_for_bit(option: str, kind: str) -> None:
    state = {**EG, "model": kind, "v_min": "1", "v_max": "40", **FORMS[option]}
    r = C.compute(state)
    assert r["ok"], r["errors"]
    model = api_vehicle(option).model(kind)
    speeds = np.linspace(1.0, 40.0, C.N_SPEEDS)
    np.testing.assert_array_equal(f64(r["speeds"]), speeds)
    sweep = model.sweep(speeds)
    re, _ = curves(r)
    assert np.array_equal(re, sweep.eigenvalues.real)
    assert r["labels"] == list(sweep.curve_labels)
    assert r["state_names"] == list(model.state_names) and r["n_eigenvalues"] == model.n_states
    # the CSV download is model.eigenvalues(...) of the same model, as `bikestab eig --out` writes it
    assert C.export_csv(state) == eigen_table(speeds, model.eigenvalues(speeds))
    # and the option reached the core: the curves differ from the vehicle's own model
    assert not np.array_equal(re, Vehicle.named("electra_glide").model(kind).sweep(speeds).eigenvalues.real)
    assert C.parse(state).vehicle == api_vehicle(option)


def test_the_defaults_are_the_output_of_before() -> None:
    """Locked, off and the tyres' own lag, whether given or left out, are the vehicle's own
    model: electra_glide's 0.8353743519667203 1/s at 20 m/s (test_explorer)."""
    base = {**EG, "model": "extended", "v_min": "0", "v_max": "20"}
    before = C.compute(base)
    explicit = C.compute({**base, "lag": {"front": "relaxation", "rear": "relaxation"}, "aero": "off",
                          "rider_lean": "locked", "lean": {"lean_stiffness": "-5"}})  # fmt: skip
    assert explicit["ok"], explicit["errors"]
    for key in ("real", "frequency", "speeds", "labels", "vehicle", "state_names", "notes"):
        assert explicit[key] == before[key], key
    assert abs(curves(before)[0][-1].max() - 0.8353743519667203) <= 1e-12
    assert before["n_eigenvalues"] == 12 and before["notes"] == {}
    assert C.parse(base).vehicle == Vehicle.named("electra_glide")


@pytest.mark.parametrize(
    ("kind", "form", "n", "extra"),
    [
        ("extended", {}, 12, []),
        ("extended", {"rider_lean": "hinged"}, 14, ["phi_rider", "phi_riderdot"]),
        ("rigid", {"rider_lean": "hinged"}, 12, ["phi_rider", "phi_riderdot"]),
        ("extended", {"lag": "none"}, 8, []),
        ("extended", {"lag": {"rear": "none"}}, 10, []),
        ("extended", {"lag": "none", "rider_lean": "hinged"}, 10, ["phi_rider", "phi_riderdot"]),
        ("whipple", {"lag": "none", "rider_lean": "hinged", "aero": "calspan"}, 4, []),
    ],
)
def test_the_states_follow_the_options(kind: str, form: dict, n: int, extra: list) -> None:
    r = C.compute({**EG, "model": kind, **form})
    assert r["ok"], r["errors"]
    assert r["n_eigenvalues"] == n == len(r["state_names"])
    assert all(s in r["state_names"] for s in extra)
    lag = form.get("lag")
    if kind != "whipple" and lag is not None:
        both = {"rear": "relaxation", "front": "relaxation"}
        lags = {"rear": lag, "front": lag} if isinstance(lag, str) else {**both, **lag}
        relaxed = sorted(f"alpha_{w[0]}" for w, how in lags.items() if how == "relaxation")
        assert sorted(s for s in r["state_names"] if s.startswith("alpha_")) == relaxed


def test_a_no_lag_range_starts_at_0_1_and_says_so() -> None:
    r = C.compute({**EG, "model": "rigid", "lag": "none", "v_min": "0", "v_max": "30"})
    assert r["ok"], r["errors"]
    v = f64(r["speeds"])
    assert v[0] == 0.1 == r["v_min"] and v[-1] == 30.0
    assert "plotted from 0.1 m/s" in r["notes"]["v_min"] and "v_max" not in r["notes"]
    # above 0.1 nothing is clamped; a range entirely below it is the field's error, no traceback
    assert C.compute({**EG, "model": "rigid", "lag": "none", "v_min": "0.5"})["notes"] == {}
    bad = C.compute({**EG, "model": "rigid", "lag": "none", "v_min": "0", "v_max": "0.05"})
    assert bad == {"ok": False, "errors": {"v_max": "v_max = 0.05: must be > 0.1 m/s, the smallest speed of a "
                                                    "model with a no-lag tyre"}}  # fmt: skip
    # the Whipple model has no tyres: nothing to clamp
    assert C.compute({**EG, "model": "whipple", "lag": "none", "v_min": "0"})["v_min"] == 0.0


def test_an_aero_range_stays_below_the_speed_limit_and_says_so() -> None:
    limit = api_vehicle("aero").model("extended").speed_limit
    assert 84.78 < limit < 84.79  # about 84.8 m/s for the Electra-Glide (a normal load reaches zero)
    r = C.compute({**EG, "model": "extended", "aero": "calspan", "v_min": "5", "v_max": "100"})
    assert r["ok"], r["errors"]
    v = f64(r["speeds"])
    assert v[-1] == 84.78 == r["v_max"] < limit and v[0] == 5.0
    assert r["notes"]["v_max"] == (f"plotted up to 84.78 m/s: with aerodynamics a normal load reaches zero at "
                                   f"{limit:.4f} m/s (Extended.speed_limit)")  # fmt: skip
    re, _ = curves(r)
    want = api_vehicle("aero").model("extended").sweep(np.linspace(5.0, 84.78, C.N_SPEEDS))
    assert np.array_equal(re, want.eigenvalues.real)
    assert C.compute({**EG, "model": "extended", "aero": "calspan", "v_max": "84"})["notes"] == {}
    bad = C.compute({**EG, "model": "extended", "aero": "calspan", "v_min": "90", "v_max": "95"})
    assert not bad["ok"] and "must be < 84.78" in bad["errors"]["v_min"]


@pytest.mark.parametrize(
    ("lean", "field", "message"),
    [
        ({"lean_stiffness": "-1"}, "lean_stiffness", "rider_lean.stiffness = -1: must be >= 0"),
        ({"lean_damping": "-3"}, "lean_damping", "rider_lean.damping = -3: must be >= 0"),
        ({"lean_hinge_height": "0"}, "lean_hinge_height",
         "rider_lean.hinge_height = 0: must be > 0 m (above the ground)"),  # fmt: skip
        ({"lean_stiffness": "stiff"}, "lean_stiffness", "lean_stiffness = 'stiff': not a number"),
    ],
)
def test_a_bad_hinge_value_is_its_field_error(lean: dict, field: str, message: str) -> None:
    r = C.compute({**EG, "model": "extended", "rider_lean": "hinged", "lean": lean})
    assert r == {"ok": False, "errors": {field: message}}
    with pytest.raises(C.InputError) as e:
        C.export_toml({**EG, "model": "extended", "rider_lean": "hinged", "lean": lean})
    assert e.value.errors == {field: message}


def test_options_a_vehicle_lacks_are_refused_and_disabled() -> None:
    bench = option_controls(Vehicle.named("benchmark"))
    assert bench["aero"]["choices"] == [["off", "off"]] and not bench["rider_lean"]["available"]
    assert "no [aero] table" in bench["aero"]["note"] and "no [rider_lean] table" in bench["rider_lean"]["note"]
    eg = option_controls(Vehicle.named("electra_glide"))
    assert [c[0] for c in eg["aero"]["choices"]] == ["off", "calspan"] and eg["rider_lean"]["assumed"]
    assert "assumed" in eg["rider_lean"]["note"] and "NOT in the data" in eg["rider_lean"]["note"]
    assert eg["lean"] == ASSUMED_LEAN
    r = C.compute({"model": "extended", "aero": "calspan", "rider_lean": "hinged", "lag": "sometimes"})
    assert r["errors"] == {
        "lag": "lag (front tyre) = 'sometimes': allowed 'relaxation' or 'none'",
        "aero": "aero = 'calspan': this vehicle has 'off' only",
        "rider_lean": "rider_lean = 'hinged': this vehicle has no rider-lean body (no [rider_lean] table)",
    }
    # the rider is part of the rear frame: a rear frame lighter than him is the option's error
    r = C.compute({**EG, "model": "extended", "rider_lean": "hinged", "params": {"mB": "90"}})
    assert list(r["errors"]) == ["rider_lean"] and "below the rear frame's mass mB = 90 kg" in r["errors"]["rider_lean"]


def test_no_lag_tyres_do_not_use_the_relaxation_lengths() -> None:
    """Both tyres without lag: a blank or bad sigma is no error (its fields are off); one
    tyre with lag: it is."""
    own = C.vehicle_controls(Vehicle.named("electra_glide"))["tyre"]
    bad = {**own, "sigma_alpha": ""}
    r = C.compute({**EG, "model": "rigid", "lag": "none", "tyre": bad, "v_min": "1"})
    assert r["ok"], r["errors"]
    assert np.array_equal(curves(r)[0], curves(C.compute({**EG, "model": "rigid", "lag": "none", "v_min": "1"}))[0])
    r = C.compute({**EG, "model": "rigid", "lag": {"front": "none"}, "tyre": bad})
    assert r["errors"] == {"sigma_alpha": "sigma_alpha: enter a number"}


def _from_text(text: str) -> Vehicle:
    with tempfile.TemporaryDirectory() as d:
        path = Path(d) / "explorer.toml"
        path.write_text(text)
        return Vehicle.from_file(path)


@pytest.mark.parametrize("kind", ["extended", "whipple"])
def test_the_toml_download_carries_the_options_and_reads_back(kind: str) -> None:
    state = {**EG, "model": kind, "lag": {"front": "none"}, "aero": "calspan", "rider_lean": "hinged",
             "lean": {"lean_stiffness": "1500", "lean_damping": "80"}}  # fmt: skip
    text = C.export_toml(state)
    used = C.parse(state).vehicle
    want = api_vehicle("front no lag").with_aero(calspan.electra_glide_aero()).with_rider_lean(
        calspan.electra_glide_rider_lean(0.7, 1500.0, 80.0)
    )
    assert used == want
    back = _from_text(text)
    assert back == used
    assert "[front_tyre]" in text and 'lag = "none"' in text and "[aero]" in text and "[rider_lean]" in text
    assert "stiffness = 1500.0\n" in text and "damping = 80.0\n" in text
    assert back.front_tyre.lag == "none" and back.rear_tyre.lag == "relaxation"
    # the file's options are its own when uploaded: same model, bit for bit
    up = {"bike": {"filename": "mine.toml", "text": text}, "model": "extended", "v_min": "1"}
    own = C.vehicle_controls(C.base_vehicle(up["bike"]))
    assert own["aero"]["value"] == "vehicle" and own["rider_lean"]["value"] == "hinged"
    assert own["lag"] == {"front": "none", "rear": "relaxation"}
    assert own["lean"] == {"lean_hinge_height": 0.7, "lean_stiffness": 1500.0, "lean_damping": 80.0}
    assert own["tyre"]["sigma_alpha"] == want.rear_tyre.sigma_alpha  # the relaxed tyre's
    r = C.compute(up)
    speeds = np.linspace(1.0, 25.0, C.N_SPEEDS)
    assert np.array_equal(curves(r)[0], want.model("extended").sweep(speeds).eigenvalues.real)


def test_the_describe_line_names_the_options() -> None:
    r = C.compute({**EG, "model": "extended", "lag": "none", "aero": "calspan", "rider_lean": "hinged"})
    assert r["text"]["vehicle"] == (
        "tyres: from electra_glide, lag set in the explorer (lag: front none, rear none); compliance: from "
        f"electra_glide; c_delta: 3.8194 N m s/rad (from electra_glide); aero: {CALSPAN_AERO}; rider lean: "
        f"{CALSPAN_LEAN}"
    )
    assert C.compute({**EG, "model": "extended", "rider_lean": "locked"})["text"]["vehicle"].endswith(
        "c_delta: 3.8194 N m s/rad (from electra_glide)"
    )
