"""Shared fixtures: the reference data of ``tests/reference`` (also read by the Rust tests);
and the hypothesis profiles of the fuzz suite (``tests/test_fuzz_*.py``), chosen with the
environment variable ``HYPOTHESIS_PROFILE``: ``ci`` (the default: derandomized, 1,000
examples per fuzz test, over 10,000 in all, a few minutes) and ``long`` (50,000 per test,
random, for local runs: ``HYPOTHESIS_PROFILE=long python -m pytest tests/test_fuzz_*.py``).
Tests that set their own ``settings`` (tests/test_properties.py) keep them."""

from __future__ import annotations

import os
from pathlib import Path

import pytest
from hypothesis import HealthCheck, settings

_QUIET = [HealthCheck.too_slow, HealthCheck.filter_too_much, HealthCheck.data_too_large]
settings.register_profile("ci", max_examples=1000, derandomize=True, deadline=None, database=None,
                          suppress_health_check=_QUIET)  # fmt: skip
settings.register_profile("long", max_examples=50_000, deadline=None, suppress_health_check=_QUIET)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))

_REFERENCE = Path(__file__).resolve().parent / "reference"


def reference_dir() -> Path:
    """The folder with the reference files: the benchmark's 40-digit matrices and
    eigenvalues, the reference bicycles and the Doria & Roa (2017) factor table (each file
    says where its numbers come from)."""
    return _REFERENCE


@pytest.fixture(scope="session")
def refdir() -> Path:
    d = reference_dir()
    if not (d / "benchmark_eigenvalues.csv").is_file():
        pytest.fail(f"reference data missing from {d} (part of the repository)")
    return d
