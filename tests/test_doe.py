"""Factorial analysis against independent references: statsmodels' ``anova_lm`` on the
saturated OLS model, numpy's least squares (effects = twice the coefficients) and
``numpy.corrcoef``."""

from __future__ import annotations

import itertools
import warnings

import numpy as np
import pandas as pd
import pytest

from bikestab.studies.doe import FactorialDesign, analyse

from conftest import reference_dir

statsmodels_formula = pytest.importorskip("statsmodels.formula.api")
statsmodels_anova = pytest.importorskip("statsmodels.stats.anova")


def design(k: int) -> FactorialDesign:
    names = [
        "C_alpha",
        "C_gamma",
        "C_Malpha",
        "C_Mgamma",
        "C_Mx",
        "sigma_alpha",
        "k_beta",
        "c_beta",
        "h_beta",
    ][:k]
    return FactorialDesign.from_mapping({n: {"low": 1.0 + j, "high": 2.0 + 2 * j} for j, n in enumerate(names)})


def responses(coded: np.ndarray, seed: int) -> pd.DataFrame:
    rng = np.random.default_rng(seed)
    n, k = coded.shape
    main = rng.normal(size=k)
    y1 = 3.0 + coded @ main + 0.7 * coded[:, 0] * coded[:, 1] + 0.1 * rng.normal(size=n)
    y2 = np.exp(0.3 * coded[:, -1]) + 0.05 * rng.normal(size=n)
    return pd.DataFrame({"y1": y1, "y2": y2})


def model_matrix(coded: np.ndarray) -> np.ndarray:
    n, k = coded.shape
    cols = [np.prod(coded[:, [j for j in range(k) if (t >> j) & 1]], axis=1) for t in range(2**k)]
    return np.column_stack(cols)


def test_yates_order_first_factor_fastest() -> None:
    coded = design(3).coded()
    assert coded[:4].tolist() == [[-1, -1, -1], [1, -1, -1], [-1, 1, -1], [1, 1, -1]]
    assert sorted(map(tuple, coded.tolist())) == sorted(itertools.product([-1.0, 1.0], repeat=3))


@pytest.mark.parametrize("k", [3, 5, 9])
def test_effects_are_twice_the_least_squares_coefficients(k: int) -> None:
    d = design(k)
    coded = d.coded()
    y = responses(coded, seed=k)
    a = analyse(d, y)
    coef, *_ = np.linalg.lstsq(model_matrix(coded), y.to_numpy(), rcond=None)
    np.testing.assert_allclose(a.effects[["y1", "y2"]].to_numpy(), 2 * coef[1:], rtol=1e-9, atol=1e-12)
    assert a.effects["order"].max() == k


def test_anova_equals_statsmodels_on_the_saturated_model() -> None:
    k = 5
    d = design(k)
    coded = d.coded()
    y = responses(coded, seed=11)
    letters = [f"x{j}" for j in range(k)]
    frame = pd.DataFrame(coded, columns=letters).assign(y=y["y1"].to_numpy())
    fit = statsmodels_formula.ols("y ~ " + "*".join(letters), data=frame).fit()
    # The saturated model has no residual: statsmodels divides by zero for F (not used).
    with np.errstate(divide="ignore", invalid="ignore"), warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        table = statsmodels_anova.anova_lm(fit, typ=1)
    a = analyse(d, y)
    # statsmodels names terms x0, x1, x0:x1, ...; map to our factor names.
    rename = dict(zip(letters, d.names, strict=True))
    ours = a.sum_squares["y1"]
    theirs = table["sum_sq"].drop("Residual", errors="ignore")
    theirs.index = [":".join(rename[p] for p in t.split(":")) for t in theirs.index]
    for term, ss in theirs.items():
        assert ours[term] == pytest.approx(ss, rel=1e-9, abs=1e-12), term
    main = sum(ours[n] for n in d.names)
    assert a.anova.loc["main effects", "y1"] == pytest.approx(main, rel=1e-12)
    total = float(((y["y1"] - y["y1"].mean()) ** 2).sum())
    assert a.anova.loc["total", "y1"] == pytest.approx(total, rel=1e-12)
    assert a.anova.loc["interactions", "y1"] == pytest.approx(total - main, rel=1e-9)
    assert a.anova["df"].tolist()[:3] == [k, 2**k - 1 - k, 2**k - 1]


def test_correlations_equal_numpy_corrcoef() -> None:
    d = design(4)
    coded = d.coded()
    y = responses(coded, seed=3)
    a = analyse(d, y)
    physical = d.runs().to_numpy()
    for j, name in enumerate(d.names):
        for col in y.columns:
            r = np.corrcoef(physical[:, j], y[col])[0, 1]
            assert a.correlations.loc[name, col] == pytest.approx(r, rel=1e-12)


def test_reference_factor_file_keeps_its_order() -> None:
    d = FactorialDesign.from_file(reference_dir() / "doria2017_factors.toml")
    assert d.names == [
        "C_alpha", "C_gamma", "C_Malpha", "C_Mgamma", "C_Mx", "sigma_alpha", "k_beta", "c_beta", "h_beta",
    ]  # fmt: skip
    runs = d.runs()
    assert len(runs) == 512
    assert runs.iloc[0].tolist() == [f.low for f in d.factors]
    assert runs.iloc[1]["C_alpha"] == 15.941 and runs.iloc[1]["C_gamma"] == 0.862
    assert d.nominal()["k_beta"] == 2800.0


@pytest.mark.parametrize(
    ("text", "match"),
    [
        ("[factors.C_alpha]\nlow = 1.0\n", "C_alpha.*missing level 'high'"),
        ("[factors.C_alpha]\nlow = 2.0\nhigh = 1.0\n", "C_alpha.*low = 2.0 must be < high"),
        ("[factors.C_alpha]\nlow = 1.0\nhigh = 1.0\n", "C_alpha.*must be < high"),
        ("[factors.grip]\nlow = 1.0\nhigh = 2.0\n", "grip.*unknown parameter"),
        ("[factors.C_alpha]\nlow = 1.0\nhigh = 2.0\nmid = 1.5\n", "C_alpha.*unknown key"),
        ("[factors.C_alpha]\nlow = nan\nhigh = 2.0\n", "C_alpha.*finite"),
        ("[factors.C_alpha]\nlow = 1.0\nhigh = 2.0\nnominal = 3.0\n", "C_alpha.*nominal"),
        ("[factors.C_alpha\nlow = 1.0\n", "malformed TOML"),
        ("title = 'no factors'\n", "factors"),
    ],
)
def test_invalid_factor_files_name_the_factor(tmp_path, text: str, match: str) -> None:
    p = tmp_path / "factors.toml"
    p.write_text(text)
    with pytest.raises(ValueError, match=match):
        FactorialDesign.from_file(p)
