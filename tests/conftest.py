"""Shared fixtures: the reference data of ``tests/reference`` (also read by the Rust tests)."""

from __future__ import annotations

from pathlib import Path

import pytest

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
