"""The explorer as a design tool (issue 18): sliders that redraw fast, a download that is a
whole vehicle, curves and numbers that are the API's, a layout that works at 900 px."""

from __future__ import annotations

import os
import statistics

import numpy as np
import pytest

from bikestab import Compliance, Tyre, Vehicle
from bikestab.explorer.formatting import format_interval, format_speed
from bikestab.style import mode_style

expect = pytest.importorskip("playwright.sync_api", reason="playwright is not installed").expect

#: p95 of a slider move to both plots redrawn [ms]: the issue's 150 ms on a quiet machine
#: (load per core <= 1, as CI), scaled by the load per core up to 4x where the machine is
#: shared (measured December 2026 at load 13-16 on 2 cores: p95 234-604 ms, the page before
#: these sliders 277-290 ms in the same minutes); ``BIKESTAB_SLIDER_P95_MS`` sets it outright.
_LOAD = os.getloadavg()[0] / (os.cpu_count() or 1) if hasattr(os, "getloadavg") else 1.0
SLIDER_P95_MS = float(os.environ.get("BIKESTAB_SLIDER_P95_MS", 150.0 * min(4.0, max(1.0, _LOAD))))

_SLIDE_AND_WAIT = """async ([key, value]) => {
  const s = document.getElementById('s-' + key), s0 = +document.body.dataset.seq;
  const t0 = performance.now();
  s.value = value; s.dispatchEvent(new Event('input'));
  while (+document.body.dataset.seq === s0) await new Promise((r) => setTimeout(r, 1));
  await new Promise((r) => requestAnimationFrame(() => r()));
  return performance.now() - t0;
}"""


def slide(page, key: str, value: float) -> float:
    """Move a slider to ``value``; the ms until both plots are redrawn."""
    return page.evaluate(_SLIDE_AND_WAIT, [key, str(value)])


def test_a_slider_redraws_within_150_ms_at_p95(page):
    """Each move of the trail slider is a new computation (Whipple, 251 speeds, critical
    speeds and indexes) and both plots redrawn; p95 over 40 moves."""
    for k in range(5):  # warm up
        slide(page, "c", 0.07 + 0.001 * k)
    ms = [slide(page, "c", 0.06 + 0.0007 * k) for k in range(40)]
    p95 = statistics.quantiles(ms, n=20)[18]
    print(f"slider to redrawn plots: median {statistics.median(ms):.0f} ms, p95 {p95:.0f} ms")
    assert p95 < SLIDER_P95_MS, (SLIDER_P95_MS, sorted(ms))
    # The number field follows the slider (which snaps to its step), rounded.
    assert page.input_value("#f-c") == f"{float(page.input_value('#s-c')):.6g}"


def test_labels_colours_and_critical_speeds_are_the_api(page):
    page.select_option("#f-model", "extended")
    veh = Vehicle.load("benchmark")
    model = veh.model("extended")
    sweep = model.sweep(np.linspace(0, 25, 251))
    ix = sweep.indexes(0.0, 25.0)
    intervals = [list(i) for i in ix.self_stable_intervals]
    expect(page.locator("#r-stable-interval")).to_have_text(format_interval(intervals))
    traces = page.evaluate(
        "document.getElementById('plot-real').data.map((t) => [t.name, t.line.color, t.line.dash, t.showlegend])"
    )
    assert [t[0] for t in traces] == list(sweep.curve_labels)
    assert [(t[1], t[2]) for t in traces] == [(mode_style(k).colour, mode_style(k).dash) for k in sweep.curve_labels]
    legend = page.evaluate(
        "[...document.querySelectorAll('#plot-real .legend .traces text')].map((e) => e.textContent)"
    )  # noqa: E501
    assert legend == list(dict.fromkeys(sweep.curve_labels))  # one entry per mode
    mode, speed, _, _ = next(e for e in ix.critical if e[2] == "stabilises")
    assert mode == "weave" and speed == pytest.approx(intervals[0][0], abs=1e-9)
    first = f"{format_speed(intervals[0][0])} stabilises (weave, oscillatory"
    expect(page.locator("#r-changes")).to_contain_text(first)
    page.select_option("#f-model", "whipple")
    crit = Vehicle.load("benchmark").model("whipple").critical_speeds()
    expect(page.locator("#r-weave")).to_have_text(format_speed(crit.weave_speed))
    expect(page.locator("#r-capsize")).to_have_text(format_speed(crit.capsize_speed))
    expect(page.locator("#r-stable-interval")).to_have_text(format_interval([[crit.weave_speed, crit.capsize_speed]]))


def test_the_download_is_a_whole_vehicle(page, tmp_path):
    """Changed sliders and fields of the bicycle, tyre, compliance and damper come back
    from the downloaded file through Vehicle.load, as real keys."""
    page.select_option("#f-model", "extended")
    page.evaluate("document.querySelectorAll('#groups details').forEach((d) => { d.open = true; })")
    slide(page, "IBxz", 2.0)
    for key, value in (("C_alpha", "11.5"), ("k_beta", "3100"), ("c_delta", "0.8"), ("zH", "-0.72")):
        page.fill(f"#f-{key}", value)
    bike = Vehicle.load("benchmark").bike.replace(IBxz=2.0, zH=-0.72)
    want = Vehicle.from_bicycle(bike).with_tyre(Tyre.nominal().replace(C_alpha=11.5))
    want = want.with_compliance(Compliance.nominal().replace(k_beta=3100.0)).with_c_delta(0.8)
    expect(page.locator("#r-vehicle")).to_contain_text("c_delta: 0.8 N m s/rad (explorer controls)")
    ix = want.model("extended").sweep(np.linspace(0, 25, 251)).indexes(0.0, 25.0)
    interval = format_interval([list(i) for i in ix.self_stable_intervals])
    expect(page.locator("#r-stable-interval")).to_have_text(interval)  # every change has landed
    with page.expect_download() as info:
        page.click("#dl-toml")
    path = tmp_path / info.value.suggested_filename
    info.value.save_as(path)
    text = path.read_text()
    assert "[tyre]\nC_alpha = 11.5\n" in text and "[steering]\nc_delta = 0.8\n" in text
    back = Vehicle.load(path)
    assert back == want
    # Loaded back into the page, it gives the same numbers.
    page.set_input_files("#f-upload", str(path))
    expect(page.locator("#f-C_alpha")).to_have_value("11.5")
    expect(page.locator("#r-vehicle")).to_contain_text("c_delta: 0.8 N m s/rad (from ")
    expect(page.locator("#r-stable-interval")).to_have_text(interval)


def test_layout_at_900_px(browser, explorer_url):
    """At 900 px the controls, the plots and their titles do not overlap, nor does the
    plot toolbar cover a title (it did: titles were inside the plot)."""
    page = browser.new_page(viewport={"width": 900, "height": 1000})
    try:
        page.goto(explorer_url + "/")
        page.wait_for_selector("body[data-ok=true]")
        page.hover("#plot-real")
        bar = page.locator("#plot-real .modebar")
        title, plot, controls = (page.locator(s).bounding_box() for s in ("#t-real", "#plot-real", "#controls"))
        assert controls["x"] + controls["width"] <= plot["x"]
        assert plot["x"] + plot["width"] <= 900
        assert title["y"] + title["height"] <= plot["y"] + 1
        if bar.count() and bar.is_visible():
            b = bar.bounding_box()
            assert b["y"] >= title["y"] + title["height"] - 1
        svg = page.locator("#drawing circle").count()
        assert svg == 6  # two wheels and four centres of mass
    finally:
        page.close()
