"""The explorer's side view in a real browser: the inertia ellipses and the added masses
are bikestab.geometry.geometry_data's, and they are redrawn when a slider moves.

Set ``BIKESTAB_SCREENSHOTS=DIR`` to keep the screenshots (else they go to pytest's tmp_path).
"""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from bikestab import Bicycle
from bikestab.geometry import geometry_data

expect = pytest.importorskip("playwright.sync_api", reason="playwright is not installed").expect

_SLIDE_AND_WAIT = """async ([key, value]) => {
  const s = document.getElementById('s-' + key), s0 = +document.body.dataset.seq;
  s.value = value; s.dispatchEvent(new Event('input'));
  while (+document.body.dataset.seq === s0) await new Promise((r) => setTimeout(r, 1));
  await new Promise((r) => requestAnimationFrame(() => r()));
}"""

_ELLIPSES = """[...document.querySelectorAll('#drawing ellipse.inertia')].map((e) => [e.dataset.body,
  +e.getAttribute('cx'), +e.getAttribute('cy'), +e.getAttribute('rx'), +e.getAttribute('ry'),
  e.getAttribute('transform')])"""


def ellipses(page) -> list:
    return page.evaluate(_ELLIPSES)


def assert_geometry_data(drawn, bike) -> None:
    """The drawn ellipses are geometry_data's: centre (x, -height), half axes, rotation -angle."""
    want = geometry_data(bike)["ellipses"]
    assert [d[0] for d in drawn] == ["rear wheel", "rear frame", "front frame", "front wheel"]
    for (_, cx, cy, rx, ry, transform), e in zip(drawn, want.values(), strict=True):
        assert (cx, cy) == pytest.approx((e["centre"][0], -e["centre"][1]), rel=1e-12, abs=1e-15)
        assert (rx, ry) == pytest.approx((e["width"] / 2, e["height"] / 2), rel=1e-12)
        angle = float(transform.removeprefix("rotate(").split()[0])
        assert angle == pytest.approx(-e["angle"], rel=1e-12, abs=1e-12)


def shot(page, name: str, tmp_path: Path) -> Path:
    folder = Path(os.environ.get("BIKESTAB_SCREENSHOTS", tmp_path))
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / name
    page.locator("#drawing").screenshot(path=str(path))
    return path


def test_side_view_ellipses_are_geometry_datas_and_follow_the_sliders(page, tmp_path):
    expect(page.locator("#drawing ellipse.inertia")).to_have_count(4)
    bike = Bicycle.benchmark()
    before = ellipses(page)
    assert_geometry_data(before, bike)
    assert shot(page, "side_view_benchmark.png", tmp_path).stat().st_size > 0
    page.evaluate("document.querySelectorAll('#groups details').forEach((d) => { d.open = true; })")
    page.evaluate(_SLIDE_AND_WAIT, ["IBxz", "1.0"])
    after = ellipses(page)
    bike = bike.replace(IBxz=float(page.input_value("#s-IBxz")))
    assert_geometry_data(after, bike)
    changed = [a[0] for a, b in zip(before, after, strict=True) if a != b]
    assert changed == ["rear frame"]  # only the rear frame's inertia moved
    # A battery and a hub motor: marked, and the ellipses of the bodies they join redrawn.
    page.fill("#f-battery_m", "4")
    page.fill("#f-hub_rear_m", "3")
    expect(page.locator("#drawing polygon.mark")).to_have_count(2)
    kinds = page.evaluate("[...document.querySelectorAll('#drawing polygon.mark')].map((p) => p.dataset.kind)")
    assert kinds == ["mass", "motor"]
    bike = bike.add_mass("rear_frame", m=4.0, x=0.6, z=-0.5).add_hub_motor("rear", m=3.0)
    expect(page.locator("#drawing polygon.mark title").first).to_contain_text("battery: 4 kg")
    assert_geometry_data(ellipses(page), bike)
    assert shot(page, "side_view_battery_motor.png", tmp_path).stat().st_size > 0
