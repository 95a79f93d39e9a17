"""Global sensitivity: Sobol' and Morris against the linear derivatives (a second method),
the spec file and CLI, checkpoints and dask."""

from __future__ import annotations

import numpy as np
import pytest

from bikestab import Bicycle, InvalidParameterError
from bikestab.cli import main
from bikestab.studies import sensitivity
from bikestab.studies.sensitivity_spec import load_spec, run_spec
from bikestab.uncertainty import propagate

BENCH = Bicycle.benchmark()
#: Narrow uniform ranges (+/- 1 %): the weave speed is then linear in the factors to about
#: 1e-3, so S1 = ST = J_i^2 var_i / sum_j J_j^2 var_j, var_i = (b - a)^2 / 12.
NARROW = {k: {"low": 0.99 * BENCH[k], "high": 1.01 * BENCH[k]} for k in ("c", "lam", "mB", "w")}


def linear_shares(output: str) -> dict[str, float]:
    sd = {k: (v["high"] - v["low"]) / np.sqrt(12) for k, v in NARROW.items()}
    j = propagate(BENCH, outputs=[output], sigma=sd).jacobian.loc[output]
    var = {k: (j[k] * sd[k]) ** 2 for k in sd}
    return {k: v / sum(var.values()) for k, v in var.items()}


def test_sobol_matches_the_linear_variance_shares():
    r = sensitivity.sobol(BENCH, NARROW, n=512, outputs=["weave_speed"], progress=False)
    assert r.meta["runs"] == 512 * (2 * 4 + 2)
    want = linear_shares("weave_speed")
    t = r.indices.loc["weave_speed"]
    for k, share in want.items():
        # the estimator's own error is what the bootstrap interval says: hold it to that
        assert abs(t.loc[k, "S1"] - share) < max(t.loc[k, "S1_conf"], 0.02), (k, t.loc[k, "S1"], share)
        assert abs(t.loc[k, "ST"] - share) < max(t.loc[k, "ST_conf"], 0.02), (k, t.loc[k, "ST"], share)
    assert {"S1_half", "ST_half"} <= set(t.columns)


def test_morris_mu_star_is_the_derivative_times_the_range():
    r = sensitivity.morris(BENCH, NARROW, trajectories=10, outputs=["weave_speed"], progress=False)
    assert r.meta["runs"] == 10 * (4 + 1)
    sd = {k: 1.0 for k in NARROW}
    j = propagate(BENCH, outputs=["weave_speed"], sigma=sd).jacobian.loc["weave_speed"]
    for k, v in NARROW.items():
        want = abs(j[k]) * (v["high"] - v["low"])
        # an elementary effect is a secant over 2/3 of the range at a random point, the
        # derivative a tangent at the nominal: their mean differs by the sampling error of
        # 10 effects (sigma / sqrt(10)) plus the curvature (1 %)
        row = r.indices.loc[("weave_speed", k)]
        assert abs(row["mu_star"] - want) < 3 * row["sigma"] / np.sqrt(10) + 0.01 * want, (k, row["mu_star"], want)


def test_normal_factors_and_reproducibility():
    f = {"c": {"mean": 0.08, "std": 0.002}, "mB": {"low": 80.0, "high": 90.0}}
    a = sensitivity.sobol(BENCH, f, n=16, outputs=["weave_speed"], progress=False, num_resamples=50)
    b = sensitivity.sobol(BENCH, f, n=16, outputs=["weave_speed"], progress=False, num_resamples=50)
    assert a.indices.equals(b.indices)
    c = a.samples["c"].to_numpy()
    assert abs(c.mean() - 0.08) < 0.001 and 0.0015 < c.std() < 0.0025
    assert a.samples["mB"].between(80.0, 90.0).all()


def test_outputs_without_a_value_are_skipped():
    r = sensitivity.sobol("benchmark", {"C_alpha": {"low": 10.0, "high": 14.0}}, n=8, model="extended",
                          outputs=["weave_speed", "capsize_speed"], progress=False, num_resamples=20)  # fmt: skip
    assert r.skipped == ("capsize_speed",)
    assert list(dict.fromkeys(r.indices.index.get_level_values(0))) == ["weave_speed"]


def test_checkpoint_resume_and_refusal(tmp_path):
    f = {"c": {"low": 0.07, "high": 0.09}}
    ck = tmp_path / "ck"
    a = sensitivity.sobol(BENCH, f, n=16, outputs=["weave_speed"], chunk_size=16, checkpoint=ck, progress=False,
                          num_resamples=20)  # fmt: skip
    assert len(list(ck.glob("chunk_*.npz"))) == 4
    b = sensitivity.sobol(BENCH, f, n=16, outputs=["weave_speed"], chunk_size=16, checkpoint=ck, progress=False,
                          num_resamples=20)  # fmt: skip
    assert a.samples.equals(b.samples)
    with pytest.raises(ValueError, match="belongs to another grid"):
        sensitivity.sobol(BENCH, f, n=16, seed=1, outputs=["weave_speed"], chunk_size=16, checkpoint=ck,
                          progress=False)  # fmt: skip


def test_dask_client_gives_the_same_samples():
    distributed = pytest.importorskip("distributed")
    f = {"c": {"low": 0.07, "high": 0.09}}
    local = sensitivity.sobol(BENCH, f, n=8, outputs=["weave_speed"], chunk_size=8, progress=False, num_resamples=20)
    with distributed.Client(processes=False, n_workers=1, threads_per_worker=1, dashboard_address=None) as client:
        remote = sensitivity.sobol(BENCH, f, n=8, outputs=["weave_speed"], chunk_size=8, client=client,
                                   progress=False, num_resamples=20)  # fmt: skip
    assert local.samples.equals(remote.samples)


@pytest.mark.parametrize(("bad", "field"), [
    ({"n": 1000}, "n"), ({"factors": {"bogus": {"low": 0, "high": 1}}}, "names"),
    ({"factors": {"c": {"low": 0.09, "high": 0.07}}}, "factors['c']"),
    ({"factors": {"c": {"mean": 0.08}}}, "factors['c']"), ({"factors": {}}, "factors"),
])  # fmt: skip
def test_bad_arguments(bad, field):
    kw = {"factors": {"c": {"low": 0.07, "high": 0.09}}, "n": 8} | bad
    with pytest.raises(InvalidParameterError) as e:
        sensitivity.sobol(BENCH, kw.pop("factors"), **kw, progress=False)
    assert e.value.field == field


def test_relative_factors_keep_the_wheel_inertias_valid():
    names = list(BENCH.to_dict())
    f = sensitivity.relative_factors("benchmark", names, 0.02)
    assert len(f) == 26
    # the extremes of every range give valid bicycles (Bicycle validates the triangle inequality)
    for pick in ("low", "high"):
        Bicycle.from_dict({k: v[pick] for k, v in f.items()})


def test_bundled_example_specs_load():
    from pathlib import Path

    root = Path(__file__).resolve().parents[1] / "examples"
    s = load_spec(root / "sobol_doria.toml")
    assert s["n"] == 1024 and len(s["factors"]) == 9
    m = load_spec(root / "morris_35.toml")
    assert m["method"] == "morris" and len(m["factors"]) == 35


def test_cli_sobol_writes_tables_and_figures(tmp_path, capsys):
    spec = tmp_path / "s.toml"
    spec.write_text('bike = "benchmark"\nn = 8\noutputs = ["weave_speed"]\n[factors]\n'
                    'c = { low = 0.07, high = 0.09 }\nmB = { mean = 85.0, std = 2.0 }\n')  # fmt: skip
    assert main(["study", "sobol", str(spec), "--out", str(tmp_path / "out")]) == 0
    assert sorted(p.name for p in (tmp_path / "out").iterdir()) == [
        "indices.csv", "samples.csv", "sobol.png", "sobol_convergence.png"]  # fmt: skip
    assert "sobol: 48 runs" in capsys.readouterr().out
    r = run_spec(spec, progress=False)
    assert r.meta["runs"] == 48


@pytest.mark.parametrize(("text", "needle"), [
    ("bogus = 1\n", "unknown key(s) ['bogus']"), ('method = "anova"\n[factors]\nc = {low = 0.07, high = 0.09}\n',
                                                   "method"),
    ("n = 8\n", "no factors"), ("n = 8\n[factors]\nc = { low = 0.07 }\n", "{low, high}"),
    ('preset = "x"\n', "preset"), ("n = 6\n[factors]\nc = { low = 0.07, high = 0.09 }\n", "power of 2"),
])  # fmt: skip
def test_cli_errors_are_one_line(tmp_path, capsys, text, needle):
    spec = tmp_path / "s.toml"
    spec.write_text(text)
    assert main(["study", "sobol", str(spec), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert err.startswith("bikestab: error: ") and err.count("\n") == 1 and needle in err, err
