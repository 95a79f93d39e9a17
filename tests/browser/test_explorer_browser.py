"""The explorer in a real browser: controls, numbers, messages, downloads."""

from __future__ import annotations

import pytest

from bikestab import Bicycle, Whipple
from bikestab.explorer.compute import format_speed

expect = pytest.importorskip("playwright.sync_api", reason="playwright is not installed").expect


def weave_text(bike: Bicycle) -> str:
    return format_speed(Whipple(bike).critical_speeds().weave_speed)


def open_groups(page) -> None:
    """Unfold every group of controls (all but the geometry start folded)."""
    page.evaluate("document.querySelectorAll('#groups details').forEach((d) => { d.open = true; })")


def test_trail_changes_the_weave_speed(page):
    bike = Bicycle.benchmark()
    expect(page.locator("#r-weave")).to_have_text(weave_text(bike))
    for c in (0.05, 0.11):
        page.fill("#f-c", str(c))
        want = weave_text(bike.replace(c=c))
        assert want != weave_text(bike)
        expect(page.locator("#r-weave")).to_have_text(want)


def test_negative_mass_shows_the_message(page):
    with pytest.raises(ValueError) as e:
        Bicycle.benchmark().replace(mB=-5)
    open_groups(page)
    page.fill("#f-mB", "-5")
    expect(page.locator("#e-mB")).to_have_text(str(e.value))
    expect(page.locator("#f-mB")).to_have_class("invalid")
    expect(page.locator("#status")).to_have_text("not recomputed: fix the marked value")
    page.fill("#f-battery_m", "-1")
    expect(page.locator("#e-battery_m")).to_have_text("battery_m = -1: must be >= 0 kg (the explorer adds masses)")
    # Correcting the values clears the messages and recomputes.
    page.fill("#f-mB", "85")
    page.fill("#f-battery_m", "0")
    expect(page.locator("#e-mB")).to_be_empty()
    expect(page.locator("body")).to_have_attribute("data-ok", "true")
    expect(page.locator("#r-weave")).to_have_text(weave_text(Bicycle.benchmark()))


def test_download_toml_loads_back(page, tmp_path):
    open_groups(page)
    page.fill("#f-c", "0.1")
    page.fill("#f-battery_m", "4")
    page.fill("#f-hub_rear_m", "3")
    page.fill("#f-hub_rear_Ixx", "0.02")
    page.fill("#f-hub_rear_Iyy", "0.03")
    want = Bicycle.benchmark().replace(c=0.1).add_mass("rear_frame", m=4, x=0.6, z=-0.5)
    want = want.add_hub_motor("rear", m=3, Ixx=0.02, Iyy=0.03)
    expect(page.locator("#r-weave")).to_have_text(weave_text(want))
    with page.expect_download() as info:
        page.click("#dl-toml")
    download = info.value
    assert download.suggested_filename == "benchmark.toml"
    path = tmp_path / download.suggested_filename
    download.save_as(path)
    assert Bicycle.from_file(path) == want
    with page.expect_download() as info:
        page.click("#dl-csv")
    csv = tmp_path / "curves.csv"
    info.value.save_as(csv)
    assert csv.read_text().startswith("v,re1,im1,re2,im2,re3,im3,re4,im4\n")


def test_upload_a_parameter_file(page, tmp_path):
    bike = Bicycle.named("pista_rider").replace(c=0.07)
    path = tmp_path / "my_pista.toml"
    path.write_text(bike.to_toml())
    page.set_input_files("#f-upload", str(path))
    expect(page.locator("#f-c")).to_have_value("0.07")
    expect(page.locator("#r-weave")).to_have_text(weave_text(bike))
    bad = tmp_path / "bad.toml"
    bad.write_text("w = [1")
    page.set_input_files("#f-upload", str(bad))
    expect(page.locator("#e-bike")).to_contain_text("bad.toml: malformed TOML")


def test_extended_model(page):
    page.select_option("#f-model", "extended")
    expect(page.locator("#r-changes")).to_contain_text("7.695850 m/s stabilises")
    # The weave area shown is the Python API's (JS prints 8 significant digits).
    from bikestab import Bicycle, Extended

    area = Extended(Bicycle.benchmark()).indexes(0.0, 25.0).weave_area
    expect(page.locator("#i-weave_area")).to_have_text(f"{area:.6g} 1/s × m/s")
    open_groups(page)
    page.fill("#f-k_beta", "-1")
    expect(page.locator("#e-k_beta")).to_have_text("k_beta = -1: must be > 0")


def test_a_vehicle_fills_its_own_tyre_and_says_so(page):
    """Choosing electra_glide puts its own tyre, compliance and damper into the controls
    (issue 13) and the page names where they came from."""
    from bikestab import Vehicle

    page.select_option("#f-model", "extended")
    expect(page.locator("#r-vehicle")).to_contain_text("tyres: nominal (Doria & Roa 2017)")
    page.select_option("#f-bike", "electra_glide")
    own = Vehicle.named("electra_glide")
    expect(page.locator("#f-C_alpha")).to_have_value(f"{own.tyre.C_alpha:.6g}")  # shown rounded
    expect(page.locator("#f-c_delta")).to_have_value(f"{own.c_delta:.6g}")
    expect(page.locator("#r-vehicle")).to_contain_text("tyres: from electra_glide; compliance: from electra_glide")
