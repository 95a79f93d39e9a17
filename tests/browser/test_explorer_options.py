"""The model options in the page (issue 17): toggling the rider lean and the tyre lag
redraws the curves of the model the API builds from the same vehicle, with the speed
clamp and the assumed hinge values said on the page."""

from __future__ import annotations

import numpy as np
import pytest

from bikestab import Vehicle, calspan
from bikestab.explorer.options import ASSUMED_LEAN

expect = pytest.importorskip("playwright.sync_api", reason="playwright is not installed").expect

_CURVES = "document.getElementById('plot-real').data.map((t) => [t.name, Array.from(t.x), Array.from(t.y)])"


def wait_for_curves(page, n: int) -> list:
    """The real-part traces once the plot has ``n`` of them (the answer of the last change)."""
    page.wait_for_function(f"document.getElementById('plot-real').data.length === {n}", timeout=15_000)
    expect(page.locator("body")).to_have_attribute("data-ok", "true")
    return page.evaluate(_CURVES)


def assert_curves_are(traces: list, model, v_min: float, v_max: float) -> None:
    speeds = np.linspace(v_min, v_max, 251)
    sweep = model.sweep(speeds)
    assert [t[0] for t in traces] == list(sweep.curve_labels)
    assert np.array_equal(np.array(traces[0][1]), speeds)
    assert np.array_equal(np.array([t[2] for t in traces]).T, sweep.eigenvalues.real)


def test_rider_lean_and_lag_redraw_the_api_model(page):
    eg = Vehicle.named("electra_glide")
    page.select_option("#f-bike", "electra_glide")
    page.select_option("#f-model", "extended")
    expect(page.locator("#r-vehicle")).to_contain_text("compliance: from electra_glide")
    assert_curves_are(wait_for_curves(page, 12), eg.model("extended"), 0.0, 25.0)
    expect(page.locator("#f-aero")).to_be_enabled()
    expect(page.locator("#f-rider_lean")).to_be_enabled()

    # hinged: two more states, the hinge's fields open with their values labelled assumed
    page.select_option("#f-rider_lean", "hinged")
    hinge = (ASSUMED_LEAN["lean_hinge_height"], ASSUMED_LEAN["lean_stiffness"], ASSUMED_LEAN["lean_damping"])
    leaning = eg.with_rider_lean(calspan.electra_glide_rider_lean(*hinge))
    assert_curves_are(wait_for_curves(page, 14), leaning.model("extended"), 0.0, 25.0)
    expect(page.locator("#n-lean")).to_contain_text("NOT in the data")
    expect(page.locator("#h-lean_stiffness")).to_have_text("(assumed: not in the data)")
    expect(page.locator("#f-lean_stiffness")).to_have_value("2000")
    expect(page.locator("#r-vehicle")).to_contain_text("rider lean: the Calspan sheet's rider (A16)")

    # no lag on both tyres: four states fewer, the range from 0.1 m/s (said), sigma fields off
    page.select_option("#f-lag_front", "none")
    page.select_option("#f-lag_rear", "none")
    no_lag = leaning.with_tyre(eg.front_tyre.no_lag())
    assert_curves_are(wait_for_curves(page, 10), no_lag.model("extended"), 0.1, 25.0)
    expect(page.locator("#n-v_min")).to_contain_text("plotted from 0.1 m/s")
    expect(page.locator("#f-sigma_alpha")).to_be_disabled()
    expect(page.locator("#r-vehicle")).to_contain_text("(lag: front none, rear none)")

    # a stiffer hinge typed in: the plot follows; a negative one is the field's message
    page.fill("#f-lean_stiffness", "3000")
    stiffer = no_lag.with_rider_lean(calspan.electra_glide_rider_lean(hinge[0], 3000.0, hinge[2]))
    want = stiffer.model("extended").sweep(np.linspace(0.1, 25.0, 251)).eigenvalues.real
    page.wait_for_function(
        f"document.getElementById('plot-real').data[0].y[250] === {float(want[250, 0])!r}", timeout=15_000
    )
    assert_curves_are(wait_for_curves(page, 10), stiffer.model("extended"), 0.1, 25.0)
    page.fill("#f-lean_stiffness", "-1")
    expect(page.locator("#e-lean_stiffness")).to_have_text("rider_lean.stiffness = -1: must be >= 0")
    expect(page.locator("#status")).to_have_text("not recomputed: fix the marked value")

    # locked again and relaxed tyres: the vehicle's own model, as at the start
    page.fill("#f-lean_stiffness", "2000")
    page.select_option("#f-rider_lean", "locked")
    page.select_option("#f-lag_front", "relaxation")
    page.select_option("#f-lag_rear", "relaxation")
    expect(page.locator("#n-v_min")).to_be_hidden()
    assert_curves_are(wait_for_curves(page, 12), eg.model("extended"), 0.0, 25.0)


def test_options_a_vehicle_lacks_are_disabled_with_a_note(page):
    page.select_option("#f-model", "extended")
    expect(page.locator("#f-aero")).to_be_disabled()
    expect(page.locator("#n-aero")).to_contain_text("no [aero] table")
    expect(page.locator("#f-rider_lean")).to_be_disabled()
    expect(page.locator("#n-rider_lean")).to_contain_text("no [rider_lean] table")
    expect(page.locator("#f-lag_front")).to_be_enabled()
