"""Which model reproduces Calspan (issue 17, item 5): the four configurations of tyre lag and
aerodynamics on the standard Electra-Glide. The time-domain measurement (saddle pulse, linear
tyres) is a second method for every eigenvalue; the directions Calspan reports are pinned
where a configuration reproduces them, and the relaxation model's disagreement too."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from bikestab import calspan
from bikestab.cli import main
from bikestab.studies import calspan_models as cm
from bikestab.studies.calspan_variations import run


@pytest.fixture(scope="module")
def table() -> pd.DataFrame:
    return cm.compare(laws=["linear"])


def test_every_eigenvalue_equals_the_time_response(table: pd.DataFrame) -> None:
    assert len(table) == 12
    np.testing.assert_allclose(table["linear_exponent_1_per_s"], table["eig_real_1_per_s"], atol=2e-3)
    # and the weave frequency (1.74-1.98 Hz, Calspan about 2.0 Hz)
    np.testing.assert_allclose(table["linear_freq_hz"], table["eig_freq_hz"], rtol=2e-3)


def test_the_no_lag_tyre_reproduces_calspan_directions(table: pd.DataFrame) -> None:
    d = {(r.configuration, r.v_mph): r for r in table.itertuples()}
    for conf in ("no lag", "no lag + aero"):
        assert d[conf, 70.0].direction == "convergent"  # Calspan: convergent at 70 mph
        assert d[conf, 87.0].direction == "divergent"  # Calspan: divergent at 87 mph (T2 28.2 s)
        assert 75.0 < d[conf, 70.0].weave_onset_mph < 80.0
    for conf in ("relaxation", "relaxation + aero"):  # the assumed relaxation length does not
        assert d[conf, 70.0].direction == "divergent"
        assert d[conf, 70.0].weave_onset_mph < 70.0
    # aerodynamics make the weave less damped at 80 and 87 mph, with either tyre
    for lag in ("relaxation", "no lag"):
        for mph in (80.0, 87.0):
            assert d[f"{lag} + aero", mph].eig_real_1_per_s > d[lag, mph].eig_real_1_per_s
    assert math.isclose(d["no lag", 80.0].calspan_real_1_per_s, -math.log(2) / 21.3)


def test_configure_and_builder_agree_on_the_bundled_sheet() -> None:
    from bikestab import Vehicle

    base = Vehicle.named("electra_glide")
    for name in cm.CONFIGURATIONS:
        built = cm.builder(name)(calspan.load_sheet())
        conf = cm.configure(base, name)
        assert built.front_tyre == conf.front_tyre and built.rear_tyre == conf.rear_tyre and built.aero == conf.aero
        m1, m2 = built.model("rigid"), conf.model("rigid")
        np.testing.assert_array_equal(m1.eigenvalues([35.76]), m2.eigenvalues([35.76]))
    with pytest.raises(ValueError, match="configuration"):
        cm.builder("magic")


def test_with_aerodynamics_the_area_variations_have_an_effect() -> None:
    df = run(only=["aero:windshieldarea+20%", "aero:windshieldarea-20%"], laws=["linear"],
             build=cm.builder("no lag + aero"))  # fmt: skip
    std = df.loc[df["key"] == "standard:80mph", "eig_real_1_per_s"].iloc[0]
    rows = df[df["group"] == "aero"]
    assert len(rows) == 2 and not rows["no_effect"].any()
    up = rows.loc[rows["variation"].str.contains(r"\+20"), "eig_real_1_per_s"].iloc[0]
    down = rows.loc[rows["variation"].str.contains("-20"), "eig_real_1_per_s"].iloc[0]
    assert down < std < up  # more windshield drag ahead of the steer axis: a less damped weave


def test_cli_config(tmp_path, capsys) -> None:
    assert main(["study", "motorcycle", "--variations", "--config", "no lag", "--only", "trail:+1in",
                 "--laws", "linear", "--out", str(tmp_path)]) == 0  # fmt: skip
    df = pd.read_csv(tmp_path / "calspan_variations.csv")
    assert set(df["key"]) >= {"standard:80mph", "trail:+1in:totals-held"}
    assert "no lag" in capsys.readouterr().err
    assert main(["study", "motorcycle", "--variations", "--config", "magic", "--out", str(tmp_path)]) == 2
    assert main(["study", "motorcycle", "--config", "no lag", "--out", str(tmp_path)]) == 2
