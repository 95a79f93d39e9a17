"""The factorial study end to end on a small design: every run and every one-factor point
equals the single-model API, a run's self-stability area equals numpy's eigenvalues
integrated by the trapezoid rule (a second method), the effects equal the direct
definition (mean at +1 minus mean at -1), and the CLI writes the whole output directory
and reports compute and writing times apart."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from bikestab import Bicycle, Compliance, Extended, Tyre
from bikestab.cli import main
from bikestab.studies.doe import FactorialDesign
from bikestab.studies.factorial import INDEX_FIELDS, run_factorial

SMALL = {"C_Mgamma": {"low": 0.039, "high": 0.065, "nominal": 0.052},
         "k_beta": {"low": 2100.0, "high": 3500.0, "nominal": 2800.0},
         "sigma_alpha": {"low": 0.056, "high": 0.094, "nominal": 0.075}}  # fmt: skip


@pytest.fixture(scope="module")
def study():
    design = FactorialDesign.from_mapping(SMALL)
    return run_factorial([Bicycle.benchmark()], design, (0.0, 25.0), ofat_levels=3)


def test_runs_equal_the_single_model_api(study) -> None:
    runs = study.runs
    assert len(runs) == 8 and list(runs["run"]) == list(range(8))
    for i in (0, 5, 7):
        row = runs.iloc[i]
        tyre = Tyre.nominal().replace(C_Mgamma=row["C_Mgamma"], sigma_alpha=row["sigma_alpha"])
        assert tyre.sigma_gamma == pytest.approx(0.1 * row["sigma_alpha"])
        comp = Compliance.nominal().replace(k_beta=row["k_beta"])
        ix = Extended(Bicycle.benchmark(), tyre=tyre, compliance=comp).indexes(0.0, 25.0)
        assert row["weave_area"] == pytest.approx(ix.weave_area, rel=1e-12)
        assert row["self_stability_range"] == pytest.approx(ix.self_stability_range, rel=1e-12)
        weave = next(e[1] for e in ix.critical if e[0] == "weave" and e[2] == "stabilises")
        assert row["weave_speed"] == pytest.approx(weave, rel=1e-12)
        assert row["tolerance"] <= 1e-8 * 1.05


def test_ofat_points_equal_the_single_model_api(study) -> None:
    # The one-factor points are evaluated as one deduplicated batch and mapped back: every
    # row must be its own parameter set's indexes (a wrong mapping fails here).
    of = study.ofat
    design = FactorialDesign.from_mapping(SMALL)
    assert len(of) == 3 * len(SMALL) and list(of["factor"]) == [n for n in SMALL for _ in range(3)]
    nominal = design.nominal()
    for _, row in of.iterrows():
        p = {**nominal, row["factor"]: row["value"]}
        tyre = Tyre.nominal().replace(C_Mgamma=p["C_Mgamma"], sigma_alpha=p["sigma_alpha"])
        comp = Compliance.nominal().replace(k_beta=p["k_beta"])
        ix = Extended(Bicycle.benchmark(), tyre=tyre, compliance=comp).indexes(0.0, 25.0)
        assert row["wobble_area"] == pytest.approx(ix.wobble_area, rel=1e-12)
        assert row["self_stability_area"] == pytest.approx(ix.self_stability_area, rel=1e-12)
    # The all-nominal point is the middle level of k_beta and sigma_alpha (exactly; that of
    # C_Mgamma is 1 ulp off): one evaluation, identical rows.
    mid = of[of["value"] == of["factor"].map(nominal)]
    assert list(mid["factor"]) == ["k_beta", "sigma_alpha"]
    assert mid[list(INDEX_FIELDS)].iloc[0].equals(mid[list(INDEX_FIELDS)].iloc[1])


def test_self_stability_area_equals_numpy_trapezoid(study) -> None:
    # Second method: numpy.linalg.eigvals of A(v) at 0.01 m/s, the least-damped of all
    # eigenvalues (on this run no castering or tyre mode is ever the least damped while
    # weave, capsize and wobble are stable), trapezoid rule. At this step its error is
    # 4e-9 relative on this run and below 7e-7 on all eight (kinks where the least-damped
    # mode changes); the grid range is good to one step per stability change.
    row = study.runs.iloc[5]
    tyre = Tyre.nominal().replace(C_Mgamma=row["C_Mgamma"], sigma_alpha=row["sigma_alpha"])
    comp = Compliance.nominal().replace(k_beta=row["k_beta"])
    v = np.linspace(0.0, 25.0, 2501)
    g = np.linalg.eigvals(Extended(Bicycle.benchmark(), tyre=tyre, compliance=comp).state_matrix(v)).real.max(axis=1)
    area = np.trapezoid(np.maximum(0.0, -g), v)
    assert row["self_stability_area"] > 1.0
    assert area == pytest.approx(row["self_stability_area"], rel=1e-6, abs=0.0)
    stable = g < 0
    assert np.count_nonzero(stable) * 0.01 == pytest.approx(row["self_stability_range"], abs=0.02)


def test_effects_equal_the_definition(study) -> None:
    a = study.analyses["benchmark"]
    runs = study.runs
    coded = FactorialDesign.from_mapping(SMALL).coded()
    for index in ("weave_speed", "self_stability_area"):
        y = runs[index].to_numpy()
        for j, name in enumerate(SMALL):
            want = y[coded[:, j] > 0].mean() - y[coded[:, j] < 0].mean()
            assert a.effects.loc[name, index] == pytest.approx(want, rel=1e-10)
        inter = y[coded[:, 0] * coded[:, 1] > 0].mean() - y[coded[:, 0] * coded[:, 1] < 0].mean()
        assert a.effects.loc["C_Mgamma:k_beta", index] == pytest.approx(inter, rel=1e-9, abs=1e-12)
    # DESIGN.md: the twisting moment moves the weave speed up.
    assert a.effects.loc["C_Mgamma", "weave_speed"] > 0


def test_cli_writes_the_output_directory(tmp_path, capsys) -> None:
    factors = tmp_path / "factors.toml"
    factors.write_text("".join(f"[factors.{k}]\nlow = {v['low']}\nhigh = {v['high']}\nnominal = {v['nominal']}\n"
                               for k, v in SMALL.items()))  # fmt: skip
    out = tmp_path / "out"
    assert main(["study", "factorial", "--bikes", "benchmark", "--factors", str(factors), "--out", str(out)]) == 0
    for name in (
        "runs.csv",
        "critical_speeds.csv",
        "effects.csv",
        "anova.csv",
        "correlations.csv",
        "ofat.csv",
        "report.md",
        "correlations_benchmark.png",
        "nominal_benchmark.png",
        "ofat_benchmark.png",
    ):
        assert (out / name).stat().st_size > 0, name  # fmt: skip
    runs = pd.read_csv(out / "runs.csv")
    assert {"bike", *SMALL, *INDEX_FIELDS} <= set(runs.columns)
    crit = pd.read_csv(out / "critical_speeds.csv")
    assert set(crit.columns) == {"bike", "run", "mode", "speed", "direction"}
    assert np.all(crit.loc[crit["mode"] == "weave", "speed"] > 0)
    report = (out / "report.md").read_text()
    assert "## benchmark" in report and "C_Mgamma" in report
    assert "one-factor-at-a-time curves" in report
    # The parts the factors do not vary are the vehicle's own, and the report names them.
    assert "- base vehicle (parts the factors do not vary): tyres: nominal (Doria & Roa 2017); " in report
    captured = capsys.readouterr()
    assert "benchmark: extended model; tyres: nominal (Doria & Roa 2017)" in captured.err
    line = captured.out
    for part in ("1 x 8 runs: compute", "indexes", "one-factor curves", "writing", "figures", "16 files"):
        assert part in line, (part, line)
