"""Readers for the reference files of ``tests/reference`` (test helpers)."""

from __future__ import annotations

import tomllib
from pathlib import Path

import numpy as np


def read_eigenvalue_csv(path: Path) -> tuple[np.ndarray, np.ndarray]:
    """``(speeds, eigenvalues)`` of a ``v,re1,im1,...`` CSV (``#`` comments, one header)."""
    rows = []
    for line in path.read_text(encoding="utf-8").splitlines():
        line = line.strip()
        if not line or line.startswith("#") or line.startswith("v,"):
            continue
        rows.append([float(x) for x in line.split(",")])
    a = np.array(rows)
    return a[:, 0], a[:, 1::2] + 1j * a[:, 2::2]


def read_toml(path: Path) -> dict:
    with path.open("rb") as f:
        return tomllib.load(f)


def rel_err(got: np.ndarray, want: np.ndarray) -> np.ndarray:
    """``|got - want| / max(1, |want|)`` elementwise."""
    got, want = np.asarray(got), np.asarray(want)
    return np.abs(got - want) / np.maximum(1.0, np.abs(want))
