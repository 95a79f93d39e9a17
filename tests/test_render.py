"""The figure workers (issue 19, target 3) write the same files as drawing in the process,
in the order submitted, and pass a figure's error on."""

from __future__ import annotations

import sys

import pandas as pd
import pytest

from bikestab.studies.doe import FactorialDesign
from bikestab.studies.factorial_plots import plot_correlations, plot_half_normal_grid, plot_ofat
from bikestab.studies.render import FigureRenderer

CORR = pd.DataFrame({"weave_area": [0.5, -0.2], "weave_speed": [0.1, 0.9]}, index=["C_alpha", "k_beta"])
DESIGN = FactorialDesign.from_mapping({"C_alpha": {"low": 10.0, "high": 14.0, "nominal": 12.0},
                                       "k_beta": {"low": 2100.0, "high": 3500.0, "nominal": 2800.0}})  # fmt: skip
OFAT = pd.concat([pd.DataFrame({"factor": f, "value": v, "weave_area": [1.0, 2.5, 3.0], "weave_speed": [5.0, 4.0, 6.5]})
                  for f, v in (("C_alpha", [10.0, 12.0, 14.0]), ("k_beta", [2100.0, 2800.0, 3500.0]))])  # fmt: skip
EFFECTS = pd.DataFrame({"order": [1, 1, 2], "weave_area": [0.4, -0.1, 0.02], "weave_speed": [1.0, 0.3, -0.05]},
                       index=["C_alpha", "k_beta", "C_alpha:k_beta"])  # fmt: skip


def _figures(tmp, workers):
    out = tmp / f"w{workers}"
    out.mkdir()
    with FigureRenderer(workers=workers) as r:
        r.submit(out / "ofat.png", plot_ofat, OFAT, DESIGN, title="t")
        r.submit(out / "corr.png", plot_correlations, CORR, ["weave_area", "weave_speed"], title="t")
        r.submit(out / "hn.png", plot_half_normal_grid, EFFECTS, ["weave_area", "weave_speed"], title="t")
        done = r.wait()
        used = r.workers
    return done, used


def test_workers_write_the_files_drawn_in_the_process(tmp_path):
    serial, none = _figures(tmp_path, 1)
    pooled, used = _figures(tmp_path, 2)
    assert none == 0
    assert used == (2 if sys.platform.startswith("linux") else 0)
    assert [p.name for p in serial] == [p.name for p in pooled] == ["ofat.png", "corr.png", "hn.png"]
    for a, b in zip(serial, pooled, strict=True):
        assert a.read_bytes() == b.read_bytes(), a.name  # Agg draws the same pixels in any process


def _fails(value: float):
    raise ValueError(f"bad value {value}")


def test_a_figures_error_reaches_the_caller(tmp_path):
    with FigureRenderer(workers=2) as r:
        if not r.workers:  # drawn at submit
            with pytest.raises(ValueError, match="bad value 1.5"):
                r.submit(tmp_path / "x.png", _fails, 1.5)
            return
        r.submit(tmp_path / "ok.png", plot_correlations, CORR, ["weave_area"])
        r.submit(tmp_path / "x.png", _fails, 1.5)
        with pytest.raises(ValueError, match="bad value 1.5"):
            r.wait()
    assert (tmp_path / "ok.png").stat().st_size > 0 and not (tmp_path / "x.png").exists()


@pytest.mark.parametrize("workers", [0, -1, 1.5, True, "2"])
def test_workers_must_be_a_positive_integer(workers):
    with pytest.raises(ValueError, match=f"workers must be an integer >= 1 .*got {workers!r}"):
        FigureRenderer(workers=workers)
