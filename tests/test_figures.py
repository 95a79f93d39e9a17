"""Figures speak one visual language (issue 18): every mode's line has the colour and line
style of the one table in :mod:`bikestab.style`, legends sit outside the axes' data area,
every axis has a unit, the one-factor panels have the factor's physical level on x; and
the half-normal plot's points are the sorted |effects| against the half-normal quantiles."""

from __future__ import annotations

from statistics import NormalDist

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
import pytest  # noqa: E402
from matplotlib.colors import to_hex  # noqa: E402

import bikestab as bs  # noqa: E402
from bikestab.plots import plot_eigenvalues, plot_sweep  # noqa: E402
from bikestab.studies.doe import FactorialDesign, lenth  # noqa: E402
from bikestab.studies.factorial_plots import INDEX_STYLES, OFAT_GAP, plot_half_normal, plot_ofat  # noqa: E402
from bikestab.style import MODE_STYLES, SELF_STABLE, mode_style  # noqa: E402


def _mode_lines(fig):
    for ax in fig.axes:
        for line in ax.get_lines():
            gid = line.get_gid() or ""
            if gid.startswith("mode:"):
                yield gid[5:], line


def _assert_legends_outside(fig):
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    legends = [ax.get_legend() for ax in fig.axes if ax.get_legend() is not None] + list(fig.legends)
    assert legends, "no legend"
    for leg in legends:
        box = leg.get_window_extent(renderer)
        for ax in fig.axes:
            if not ax.get_visible():
                continue
            assert not box.overlaps(ax.get_window_extent(renderer)), (leg, ax)


@pytest.fixture(scope="module")
def nominal_figure():
    model = bs.Vehicle.load("benchmark").model("extended")
    sweep = model.sweep(np.linspace(0.0, 25.0, 126))
    fig = plot_sweep(sweep, sweep.indexes(0.0, 25.0), title="benchmark")
    yield fig, sweep
    plt.close(fig)


def test_every_mode_line_has_the_style_tables_colour_and_line_style(nominal_figure):
    fig, sweep = nominal_figure
    seen = set()
    for name, line in _mode_lines(fig):
        st = mode_style(name)
        assert to_hex(line.get_color()) == st.colour.lower(), name
        assert line.get_linestyle() == st.linestyle, name
        seen.add(name)
    assert seen == set(sweep.mode_labels)  # every tracked mode is drawn, and only through the table
    # the clash: weave and tyre_3 were one blue
    assert mode_style("weave").colour != mode_style("tyre_3").colour
    # the colours of the figure are the table's and nothing else (plus black/grey axes lines)
    table = {s.colour.lower() for s in MODE_STYLES.values()}
    assert {to_hex(ln.get_color()) for _, ln in _mode_lines(fig)} <= table


def test_nominal_figure_legend_outside_units_and_self_stable_band(nominal_figure):
    fig, sweep = nominal_figure
    _assert_legends_outside(fig)
    ax, axf = fig.axes[:2]
    assert ax.get_ylabel() == "real part [1/s]" and axf.get_ylabel() == "frequency [Hz]"
    assert axf.get_xlabel() == "speed v [m/s]"
    texts = [t.get_text() for t in ax.get_legend().get_texts()]
    assert any(t.startswith("weave area") and t.endswith("(1/s x m/s)") for t in texts)
    assert any(t.startswith("self-stable") and t.endswith("m/s") for t in texts)
    # the self-stable band is a strip at the top of the panel in SELF_STABLE, not a wash over the areas
    bands = [p for p in ax.patches if to_hex(p.get_facecolor()) == SELF_STABLE.lower()]
    assert bands and all(p.get_bbox().y0 >= 0.93 for p in bands)


def test_eigenvalue_plot_marks_in_mode_colours_and_legend_outside():
    w = bs.Whipple(bs.Bicycle.benchmark())
    v = np.linspace(0.0, 10.0, 101)
    cs = w.critical_speeds()
    fig = plot_eigenvalues(v, w.eigenvalues(v), {"weave": cs.weave_speed, "capsize": cs.capsize_speed})
    try:
        marks = dict(_mode_lines(fig))
        assert to_hex(marks["weave"].get_color()) == MODE_STYLES["weave"].colour.lower()
        assert to_hex(marks["capsize"].get_color()) == MODE_STYLES["capsize"].colour.lower()
        _assert_legends_outside(fig)
    finally:
        plt.close(fig)


def test_ofat_panels_have_physical_levels_units_and_index_colours():
    d = FactorialDesign.from_mapping({"C_alpha": {"low": 10.0, "high": 14.0, "nominal": 12.0},
                                      "k_beta": {"low": 2100.0, "high": 3500.0, "nominal": 2800.0}})  # fmt: skip
    x = {"C_alpha": [10.0, 12.0, 14.0], "k_beta": [2100.0, 2800.0, 3500.0]}
    of = pd.concat([pd.DataFrame({"factor": f, "value": x[f], **{i: [1.0, 2.0, 3.0] for i in INDEX_STYLES}})
                    for f in x])  # fmt: skip
    fig = plot_ofat(of, d, title="t")
    try:
        rows = [ax for ax in fig.axes if (ax.get_gid() or "").startswith("row:")]
        assert [ax.get_gid()[4:] for ax in rows] == list(INDEX_STYLES)
        assert rows[0].get_ylabel() == "weave_area\n[1/s x m/s]"
        # the bottom row: each factor's name and unit, and its low, nominal and high level
        assert [t.get_text() for t in rows[-1].texts] == ["C_alpha [1/rad]", "k_beta [N m/rad]"]
        assert [t.get_text() for t in rows[-1].get_xticklabels()] == ["10", "12", "14", "2100", "2800", "3500"]
        # factor c's panel spans [c (1 + gap), c (1 + gap) + 1]: low at its left edge, high at its right
        start = {"C_alpha": 0.0, "k_beta": 1.0 + OFAT_GAP}
        for ax in rows:
            assert ax.get_xlim() == (0.0, 2.0 + OFAT_GAP)
            lines = [ln for ln in ax.get_lines() if (ln.get_gid() or "").startswith("index:")]
            assert len(lines) == 2
            for line in lines:
                _, index, factor = line.get_gid().split(":")
                assert index == ax.get_gid()[4:]
                np.testing.assert_allclose(line.get_xdata(), start[factor] + np.array([0.0, 0.5, 1.0]), atol=1e-15)
                colour, ls, _ = INDEX_STYLES[index]
                assert to_hex(line.get_color()) == to_hex(colour) and line.get_linestyle() == ls
        # the coded level on top of the first row: -1 at low, 0 between, +1 at high
        (top,) = rows[0].child_axes
        np.testing.assert_allclose(top.get_xticks(), [0.0, 0.5, 1.0, *(start["k_beta"] + np.array([0.0, 0.5, 1.0]))])
        assert [t.get_text() for t in rows[0].texts] == ["C_alpha coded", "k_beta coded"]
        assert INDEX_STYLES["weave_area"][0] == MODE_STYLES["weave"].colour
        assert INDEX_STYLES["self_stability_area"][0] == SELF_STABLE
    finally:
        plt.close(fig)


MONTGOMERY_6_2 = {  # Montgomery, Design and Analysis of Experiments, Example 6.2 (filtration rate)
    "A": 21.625, "B": 3.125, "AB": 0.125, "C": 9.875, "AC": -18.125, "BC": 2.375, "ABC": 1.875, "D": 14.625,
    "AD": 16.625, "BD": -0.375, "ABD": 4.125, "CD": -1.125, "ACD": -1.625, "BCD": -2.625, "ABCD": 1.375,
}  # fmt: skip


def test_lenth_against_the_hand_computed_example():
    # By hand: sorted |c| median (8th of 15) = 2.625, s0 = 3.9375, 2.5 s0 = 9.84375; the ten
    # effects below it have median (1.625 + 1.875) / 2 = 1.75, PSE = 2.625; d = 5,
    # t(0.975, 5) = 2.570582, gamma = (1 + 0.95^(1/15)) / 2 = 0.9982905, t(gamma, 5) = 5.2186.
    r = lenth(list(MONTGOMERY_6_2.values()))
    assert r.pse == 2.625 and r.dof == 5.0 and r.m == 15
    assert r.me == pytest.approx(2.570582 * 2.625, rel=1e-6)
    assert r.sme == pytest.approx(5.2186 * 2.625, rel=2e-4)
    # Montgomery's reading: A, C, D, AC, AD are active (above ME); B and the rest are not
    e = pd.Series(MONTGOMERY_6_2)
    assert set(e.index[e.abs() > r.me]) == {"A", "C", "D", "AC", "AD"}
    assert set(e.index[e.abs() > r.sme]) == {"A", "D", "AC", "AD"}


def test_lenth_effects_come_from_the_montgomery_data():
    # the effects above are those of the published responses (Yates order (1), a, b, ab, ...)
    y = [45, 71, 48, 65, 68, 60, 80, 65, 43, 100, 45, 104, 75, 86, 70, 96]
    d = FactorialDesign.from_mapping({n: {"low": 0.0, "high": 1.0} for n in ("c", "k_beta", "h_beta", "c_beta")})
    from bikestab.studies.doe import analyse

    got = analyse(d, {"y": y}).effects["y"].to_numpy()
    np.testing.assert_allclose(got, list(MONTGOMERY_6_2.values()), rtol=0, atol=1e-12)


def test_half_normal_points_are_sorted_effects_against_half_normal_quantiles():
    e = pd.Series(MONTGOMERY_6_2)
    fig = plot_half_normal(e, lenth(e.to_numpy()))
    try:
        line = [ln for ln in fig.axes[0].get_lines() if ln.get_gid() == "effects"][0]
        m = len(e)
        want_x = [NormalDist().inv_cdf(0.5 + 0.5 * (i - 0.5) / m) for i in range(1, m + 1)]
        np.testing.assert_allclose(line.get_xdata(), want_x, rtol=1e-12)
        # a second method: scipy's ndtri (cephes), which the figure used before
        from scipy.special import ndtri

        np.testing.assert_allclose(line.get_xdata(), ndtri(0.5 + 0.5 * (np.arange(1, m + 1) - 0.5) / m), rtol=2e-15)
        np.testing.assert_array_equal(line.get_ydata(), np.sort(np.abs(e.to_numpy())))
        assert line.get_ydata()[-1] == 21.625 and want_x[0] == pytest.approx(0.041789, abs=1e-6)
        _assert_legends_outside(fig)
    finally:
        plt.close(fig)


def test_study_figures_draw_modes_from_the_table_with_legends_outside():
    from bikestab import Vehicle
    from bikestab.studies import ebike
    from bikestab.studies.figures import plot_motorcycle, plot_stable_bands
    from bikestab.studies.motorcycle import MPH, mode_table

    b = bs.Bicycle.benchmark()
    tables = {"trail": ebike.trail_sweep(b, [0.06, 0.08]), "tilt": ebike.tilt_sweep(b, [15.0, 18.0]),
              "hub_motor": ebike.hub_motor_sweep(b, [0.0, 4.0]), "battery": ebike.battery_sweep(b, [5.0])}  # fmt: skip
    veh = Vehicle.load("electra_glide")
    df = mode_table(veh.model("rigid"), np.linspace(20.0, 45.0, 6), "rigid front")
    for fig in (plot_stable_bands(tables, title="benchmark"), plot_motorcycle(df, {"80 mph": 80 * MPH})):
        try:
            lines = list(_mode_lines(fig))
            assert {n for n, _ in lines} >= {"weave"}
            for name, line in lines:
                assert to_hex(line.get_color()) == MODE_STYLES[name].colour.lower(), name
            _assert_legends_outside(fig)
        finally:
            plt.close(fig)


def test_the_half_normal_grid_draws_the_margins_it_is_given():
    # the study's figure workers get Lenth's margins computed in the main process; without
    # them the grid computes the same ones itself
    from bikestab.studies.doe import Lenth
    from bikestab.studies.factorial_plots import plot_half_normal_grid

    e = pd.DataFrame({"order": [1, 1, 2, 1], "weave_speed": [0.4, -0.1, 0.02, 0.05]}, index=["A", "B", "A:B", "C"])
    drawn = []  # per call: the margins' text in the panel's corner, the SME line's heights
    for margins in (None, {"weave_speed": lenth(e["weave_speed"].to_numpy())},
                    {"weave_speed": Lenth(pse=0.125, me=0.25, sme=0.5, dof=1.0, m=4)}):  # fmt: skip
        fig = plot_half_normal_grid(e, ["weave_speed"], margins=margins)
        try:
            ax = fig.axes[0]
            text = [t.get_text() for t in ax.texts if t.get_text().startswith("PSE")][0]
            sme = [list(ln.get_ydata()) for ln in ax.get_lines() if ln.get_linestyle() == ":"][0]
            drawn.append((text, sme))
        finally:
            plt.close(fig)
    assert drawn[0] == drawn[1] != drawn[2] == ("PSE 0.125\nME 0.25\nSME 0.5", [0.5, 0.5])
