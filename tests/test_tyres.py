"""Tyre and compliance parameter types: presets from the reference factor table and
validation messages."""

from __future__ import annotations

import math
import tomllib

import pytest

from bikestab import Compliance, Tyre

from conftest import reference_dir


def reference_levels(which: str) -> dict[str, float]:
    doc = tomllib.loads((reference_dir() / "doria2017_factors.toml").read_text())
    return {k: v[which] for k, v in doc["factors"].items()}


@pytest.mark.parametrize("which", ["nominal", "low", "high"])
def test_presets_equal_the_reference_table(which: str) -> None:
    ref = reference_levels(which)
    t = Tyre.level(which)
    c = Compliance.level(which)
    for k in ("C_alpha", "C_gamma", "C_Malpha", "C_Mgamma", "C_Mx", "sigma_alpha"):
        assert getattr(t, k) == ref[k]
    assert t.sigma_gamma == pytest.approx(0.1 * ref["sigma_alpha"], rel=1e-15)
    assert (c.k_beta, c.c_beta, c.h_beta) == (ref["k_beta"], ref["c_beta"], ref["h_beta"])


def test_sigma_gamma_default_follows_sigma_alpha() -> None:
    t = Tyre.nominal().replace(sigma_alpha=0.05)
    assert t.sigma_gamma == pytest.approx(0.005)
    own = Tyre.nominal().replace(sigma_gamma=0.02).replace(sigma_alpha=0.05)
    assert own.sigma_gamma == 0.02


@pytest.mark.parametrize(
    ("changes", "match"),
    [
        ({"sigma_alpha": 0.0}, "sigma_alpha = 0.*> 0"),
        ({"sigma_alpha": -0.1}, "sigma_alpha"),
        ({"sigma_gamma": 0.0}, "sigma_gamma"),
        ({"C_alpha": -1.0}, "C_alpha = -1.*>= 0"),
        ({"C_Mx": math.nan}, "C_Mx = NaN.*finite"),
        ({"C_gamma": math.inf}, "C_gamma = inf"),
        ({"grip": 1.0}, "unknown tyre parameter"),
    ],
)
def test_invalid_tyre_values_name_the_field(changes, match) -> None:
    with pytest.raises(ValueError, match=match):
        Tyre.nominal().replace(**changes)


@pytest.mark.parametrize(
    ("changes", "match"),
    [
        ({"k_beta": 0.0}, "k_beta = 0.*> 0"),
        ({"c_beta": -1.0}, "c_beta = -1.*>= 0"),
        ({"h_beta": math.nan}, "h_beta = NaN"),
        ({"stiffness": 1.0}, "unknown compliance parameter"),
    ],
)
def test_invalid_compliance_values_name_the_field(changes, match) -> None:
    with pytest.raises(ValueError, match=match):
        Compliance.nominal().replace(**changes)


def test_missing_and_mistyped_fields() -> None:
    with pytest.raises(ValueError, match="missing tyre parameter.*C_Mx"):
        Tyre.from_dict({k: v for k, v in Tyre.nominal().to_dict().items() if k != "C_Mx"})
    with pytest.raises(TypeError, match="C_alpha"):
        Tyre.nominal().replace(C_alpha="12")
    with pytest.raises(ValueError, match="level 'medium'"):
        Tyre.level("medium")
