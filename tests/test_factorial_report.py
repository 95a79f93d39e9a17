"""The factorial report a reader can act on (issue 18, item 2): units of every index, the
factor table, Lenth's screen (checked against its definition on the study's own effects),
the 0/1 wobble as proportions with no ANOVA share, the Whipple baseline (against the
Whipple model's own critical speeds), a "what next" paragraph, and a codebook that covers
every column of every CSV written, with no always-empty column."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from bikestab import Bicycle, Whipple
from bikestab.studies.doe import FactorialDesign, lenth
from bikestab.studies.factorial import run_factorial, write_outputs, write_report

SMALL = {"C_alpha": {"low": 9.565, "high": 15.941, "nominal": 12.753},
         "c_beta": {"low": 19.0, "high": 31.0, "nominal": 25.0},
         "h_beta": {"low": 0.24, "high": 0.40, "nominal": 0.32}}  # fmt: skip


@pytest.fixture(scope="module")
def outputs(tmp_path_factory):
    out = tmp_path_factory.mktemp("factorial")
    study = run_factorial([Bicycle.named("pista_rider")], FactorialDesign.from_mapping(SMALL), (0.0, 25.0),
                          ofat_levels=3)  # fmt: skip
    files = write_outputs(study, out)
    report = write_report(study, out, 1.0, "bikestab study factorial").read_text()
    return study, out, files, report


def test_every_csv_column_is_in_the_codebook_with_a_unit(outputs):
    _, out, files, _ = outputs
    book = pd.read_csv(out / "codebook.csv")
    assert list(book.columns) == ["file", "column", "unit", "meaning"]
    assert book["unit"].notna().all() and book["meaning"].str.len().gt(5).all()
    for path in files:
        if path.name == "codebook.csv":
            continue
        cols = pd.read_csv(path).columns
        known = set(book.loc[book["file"] == path.name, "column"])
        assert set(cols) <= known, (path.name, set(cols) - known)
    units = book.set_index(["file", "column"])["unit"]
    assert units[("runs.csv", "weave_area")] == "1/s x m/s"
    assert units[("runs.csv", "weave_speed")] == "m/s"
    assert units[("runs.csv", "c_beta")] == "N m s/rad"
    # every mode label of critical_speeds.csv is explained, the `other` one included
    crit = pd.read_csv(out / "critical_speeds.csv")
    for mode in set(crit["mode"]) | {"other"}:
        assert f"mode={mode.split('_')[0]}" in set(book["column"]), mode


def test_no_always_empty_column(outputs):
    _, out, files, _ = outputs
    runs = pd.read_csv(out / "runs.csv")
    assert "error" not in runs.columns
    for path in files:
        frame = pd.read_csv(path)
        empty = [c for c in frame.columns if frame[c].isna().all()]
        assert not empty, (path.name, empty)


def test_binary_wobble_is_a_proportion_and_has_no_anova_share(outputs):
    study, out, _, report = outputs
    anova = pd.read_csv(out / "anova.csv")
    assert "wobble_unstable" not in anova.columns
    props = pd.read_csv(out / "wobble_unstable.csv")
    runs = study.runs
    for f in SMALL:
        row = props[props["factor"] == f].iloc[0]
        lo = runs.loc[runs[f] == SMALL[f]["low"], "wobble_unstable"].mean()
        hi = runs.loc[runs[f] == SMALL[f]["high"], "wobble_unstable"].mean()
        assert row["proportion_low"] == pytest.approx(lo) and row["proportion_high"] == pytest.approx(hi)
    n = int(runs["wobble_unstable"].sum())
    assert f"- runs with an unstable wobble somewhere in the range: {n} of 8 (proportion {n / 8:.3f})" in report
    table = [ln for ln in report.splitlines() if ln.startswith("| wobble_unstable")]
    assert table == []  # not in the effects table: no share, no screen


def test_screen_is_lenths_method_on_the_studys_effects(outputs):
    study, out, _, report = outputs
    screen = pd.read_csv(out / "screen.csv")
    e = study.analyses["pista_rider"].effects["weave_area"].to_numpy()
    c = np.abs(e)
    s0 = 1.5 * np.median(c)
    pse = 1.5 * np.median(c[c < 2.5 * s0])
    row = screen[screen["index"] == "weave_area"].iloc[0]
    assert row["pse"] == pytest.approx(pse, rel=1e-12) and row["unit"] == "1/s x m/s"
    assert row["me"] == pytest.approx(lenth(e).me, rel=1e-12) and row["sme"] > row["me"] > row["pse"]
    assert row["n_above_sme"] == int(np.sum(c > row["sme"]))
    assert "Lenth" in report and "PSE" in report and "SME" in report


def test_factor_table_and_units_in_the_report(outputs):
    _, out, _, report = outputs
    factors = pd.read_csv(out / "factors.csv")
    assert factors[["factor", "unit", "low", "nominal", "high"]].values.tolist() == [
        ["C_alpha", "1/rad", 9.565, 12.753, 15.941], ["c_beta", "N m s/rad", 19.0, 25.0, 31.0],
        ["h_beta", "m", 0.24, 0.32, 0.40]]  # fmt: skip
    assert "| c_beta | front assembly twist damping | N m s/rad | 19 | 25 | 31 |" in report
    assert "1/s x m/s" in report and "`other`" in report
    assert "## What next" in report


def test_whipple_baseline_is_the_whipple_models(outputs):
    _, out, _, report = outputs
    base = pd.read_csv(out / "baseline.csv").set_index("model")
    crit = Whipple(Bicycle.named("pista_rider")).critical_speeds()
    row = base.loc["Whipple (no tyres)"]
    assert row["weave_speed"] == pytest.approx(crit.weave_speed, abs=1e-9)
    assert row["capsize_speed"] == pytest.approx(crit.capsize_speed, abs=1e-9)
    assert np.isnan(row["wobble_area"])  # the Whipple model has no wobble
    assert f"- Whipple (no tyres): weave speed {crit.weave_speed:.3f} m/s" in report
