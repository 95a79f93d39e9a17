"""bikestab.loading: the TOML reader and the real-number check every module shares."""

from __future__ import annotations

import ast
from pathlib import Path

import numpy as np
import pytest

from bikestab import Bicycle, Compliance, Tyre, Vehicle, loading
from bikestab.loading import is_real, parse_toml, read_toml, real_number
from bikestab.studies.doe import Factor

PACKAGE = Path(loading.__file__).parent


@pytest.mark.parametrize("value", [0, 3, 2.5, -1e300, float("inf"), np.float64(1), np.float32(2), np.int64(4)])
def test_real_numbers_are_accepted(value: object) -> None:
    assert is_real(value)
    assert real_number("x", value) == float(value)  # type: ignore[arg-type]


@pytest.mark.parametrize("value", [True, False, np.bool_(True), "1.0", None, 1j, [1.0], np.array([1.0])])
def test_other_values_are_refused_with_the_name(value: object) -> None:
    assert not is_real(value)
    with pytest.raises(TypeError, match=rf"^c_beta must be a real number, got {type(value).__name__}: "):
        real_number("c_beta", value)


def test_every_reader_uses_the_one_check() -> None:
    """Bicycle, Tyre, Compliance, Vehicle and Factor refuse a bool the same way."""
    for make, name in (
        (lambda: Bicycle.benchmark().replace(c=True), "c"),
        (lambda: Tyre(**{**Tyre.nominal().to_dict(), "C_alpha": True}), "C_alpha"),
        (lambda: Compliance(k_beta=True, c_beta=25.0, h_beta=0.32), "k_beta"),
        (lambda: Vehicle.named("benchmark").with_c_delta(True), "c_delta"),
    ):
        with pytest.raises(TypeError, match=rf"\b{name} must be a real number, got bool: True"):
            make()
    with pytest.raises(ValueError, match="low = True must be a finite number"):
        Factor("c", True, 1.0)  # type: ignore[arg-type]


def test_toml_messages_name_the_file(tmp_path: Path) -> None:
    assert parse_toml("[a]\nb = 1.5\n", "x.toml") == {"a": {"b": 1.5}}
    with pytest.raises(ValueError, match=r"^x\.toml: malformed TOML: .*line 2"):
        parse_toml("a = 1\nb = \n", "x.toml")
    missing = tmp_path / "none.toml"
    with pytest.raises(ValueError, match=rf"^no such grid spec: {missing}$"):
        read_toml(missing, "grid spec")
    bad = tmp_path / "bad.toml"
    bad.write_text("a = [", encoding="utf-8")
    with pytest.raises(ValueError, match=rf"^{bad}: malformed TOML: "):
        read_toml(bad, "factor file")


def test_loading_is_a_leaf() -> None:
    """It imports nothing from bikestab, so any module may import it without a cycle."""
    tree = ast.parse((PACKAGE / "loading.py").read_text(encoding="utf-8"))
    imported = [a.name for n in ast.walk(tree) if isinstance(n, ast.Import) for a in n.names]
    imported += [n.module or "" for n in ast.walk(tree) if isinstance(n, ast.ImportFrom)]
    assert imported and not [m for m in imported if m.split(".")[0] == "bikestab"]


def test_no_other_module_parses_toml_or_checks_reals_itself() -> None:
    """TOML reading and the real-number check are written once: no other module imports tomllib."""
    offenders = []
    for path in PACKAGE.rglob("*.py"):
        if path.name == "loading.py":
            continue
        tree = ast.parse(path.read_text(encoding="utf-8"))
        for n in ast.walk(tree):
            names = [a.name for a in n.names] if isinstance(n, ast.Import) else []
            names += [n.module or ""] if isinstance(n, ast.ImportFrom) else []
            if {"tomllib", "tomli"} & {m.split(".")[0] for m in names}:
                offenders.append(f"{path.relative_to(PACKAGE)}:{n.lineno}")
    assert offenders == []
