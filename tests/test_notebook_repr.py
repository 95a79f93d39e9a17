"""Notebook friendliness (issue 16, item 6): ``_repr_html_`` and a short ``__repr__`` for
Bicycle, Vehicle, Sweep, Indexes and Response: compact tables whose size does not grow
with the arrays behind them, showing the reference numbers."""

from __future__ import annotations

import re
from html.parser import HTMLParser

import numpy as np
import pytest

from bikestab import Bicycle, Vehicle, Whipple

#: Benchmark weave and capsize speeds (Meijaard et al. 2007, 40-digit reference), 6 digits.
WEAVE, CAPSIZE = "4.29238", "6.02426"


class _Cells(HTMLParser):
    """The (header, cell) text pairs of a two-column table, and that it parses cleanly."""

    def __init__(self) -> None:
        super().__init__()
        self.rows: list[list[str]] = []
        self.caption = ""
        self._in: str | None = None

    def handle_starttag(self, tag, attrs):
        if tag == "tr":
            self.rows.append([])
        if tag in ("th", "td", "caption"):
            self._in = tag

    def handle_endtag(self, tag):
        self._in = None

    def handle_data(self, data):
        if self._in == "caption":
            self.caption += data
        elif self._in in ("th", "td"):
            self.rows[-1].append(data)


def cells(html: str) -> tuple[str, dict[str, str]]:
    p = _Cells()
    p.feed(html)
    assert all(len(r) == 2 for r in p.rows), p.rows
    return p.caption, {k: v for k, v in p.rows}


def test_bicycle_table_has_every_parameter_once_with_its_uncertainty():
    bike = Bicycle.benchmark().replace(c=0.07)
    bike = Bicycle.from_dict(bike.to_dict(), name="b<1>", uncertainty={"mB": 0.5})
    caption, rows = cells(bike._repr_html_())
    assert "b<1>" in caption  # escaped in the HTML, text again after parsing
    assert "<1>" not in bike._repr_html_()
    assert list(rows) == ["geometry", "rear wheel R", "rear frame B", "front frame H", "front wheel F"]
    shown = dict(kv.split("=", 1) for row in rows.values() for kv in row.split(", "))
    assert set(shown) == set(bike.to_dict())
    assert (
        shown["c"] == "0.07"
        and shown["mB"] == "85+/-0.5"
        and float(shown["lam"]) == pytest.approx(np.pi / 10, rel=1e-6)
    )
    assert repr(bike).startswith("Bicycle('b<1>', w=1.02, c=0.07")


def test_vehicle_table_names_its_parts():
    v = Vehicle.named("electra_glide")
    caption, rows = cells(v._repr_html_())
    assert caption == "Vehicle 'electra_glide'"
    assert rows["steering damper"] == f"c_delta={v.c_delta:.4g} N m s/rad" and v.c_delta == pytest.approx(
        3.8194, abs=1e-4
    )
    assert rows["front tyre"].startswith(f"C_alpha={v.front_tyre.C_alpha:.4g} 1/rad")
    assert rows["parts used"] == v.describe()


def test_sweep_and_indexes_show_the_reference_critical_speeds_in_constant_size():
    model = Whipple(Bicycle.benchmark())
    small, large = model.sweep([0.0, 5.0, 10.0]), model.sweep(np.linspace(0.0, 10.0, 2001))
    for s in (small, large):
        _, rows = cells(s._repr_html_())
        assert rows["critical speeds"] == f"weave stabilises at {WEAVE} m/s; capsize destabilises at {CAPSIZE} m/s"
        assert rows["modes"].startswith("weave (weave, 2 curves), capsize (capsize, 1 curve)")
        assert f"weave stabilises at {WEAVE} m/s" in repr(s)
    assert cells(large._repr_html_())[1]["speeds"] == "2001 speeds, 0 to 10 m/s"
    # The table does not grow with the number of speeds (no array is dumped).
    assert abs(len(large._repr_html_()) - len(small._repr_html_())) < 40
    assert len(repr(large)) < 200
    ix = model.indexes(0.0, 25.0)
    _, rows = cells(ix._repr_html_())
    assert rows["self-stable"] == f"[{WEAVE}, {CAPSIZE}] m/s (total 1.73188 m/s)"
    assert float(rows["weave area"].split()[0]) == pytest.approx(120.264173, rel=5e-6)
    assert rows["wobble area"] == "-"
    assert re.fullmatch(r"Indexes\(0 to 25 m/s, self-stable \[4.29238, 6.02426\] m/s, .*\)", repr(ix))


def test_response_table_shows_the_peaks_of_the_frame():
    r = Whipple(Bicycle.benchmark()).simulate(5.0, 0.01, speed=5.0)
    _, rows = cells(r._repr_html_())
    assert rows["samples"] == "501, t = 0 to 5 s"
    peaks = dict(kv.split("=") for kv in rows["peak |state|"].split(", "))
    assert set(peaks) == set(r.state_names)
    for s, p in peaks.items():
        assert float(p) == pytest.approx(float(np.abs(r.frame[s]).max()), rel=1e-3)
    assert len(r._repr_html_()) < 1500
