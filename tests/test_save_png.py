"""``bikestab._mpl.save_png``, the writer of the package's PNG figures: the pixels of
matplotlib's own ``savefig`` with unhinted text, without the alpha channel when every pixel
is opaque, and the caller's ``rcParams`` untouched."""

from __future__ import annotations

import matplotlib
import numpy as np
import pytest
from PIL import Image
from test_render import CORR

from bikestab._mpl import TEXT_HINTING, pyplot, save_png
from bikestab.studies.factorial_plots import plot_correlations


def _pixels(path):
    with Image.open(path) as im:
        return im.mode, np.asarray(im), dict(im.info)


@pytest.mark.parametrize("dpi", [120, 77])
def test_an_opaque_figure_is_savefigs_pixels_in_rgb(tmp_path, dpi):
    fig = plot_correlations(CORR, ["weave_area", "weave_speed"], title="t")
    hinting = matplotlib.rcParams["text.hinting"]
    with matplotlib.rc_context({"text.hinting": TEXT_HINTING}):
        fig.savefig(tmp_path / "ref.png", dpi=dpi)
    fig.savefig(tmp_path / "hinted.png", dpi=dpi)
    save_png(fig, tmp_path / "new.png", dpi)
    pyplot().close(fig)
    assert matplotlib.rcParams["text.hinting"] == hinting
    ref_mode, ref, ref_info = _pixels(tmp_path / "ref.png")
    mode, new, info = _pixels(tmp_path / "new.png")
    assert (ref_mode, mode) == ("RGBA", "RGB")
    assert (ref[..., 3] == 255).all()
    np.testing.assert_array_equal(new, ref[..., :3])
    assert (info["Software"], info["dpi"]) == (ref_info["Software"], ref_info["dpi"])
    # the hinting is what save_png changes: the caller's default draws other glyphs
    assert not np.array_equal(_pixels(tmp_path / "hinted.png")[1], ref)


def test_a_figure_with_transparent_pixels_keeps_its_alpha(tmp_path):
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(3.0, 2.0))
    fig.patch.set_alpha(0.4)
    ax.plot([0, 1], [0, 1])
    with matplotlib.rc_context({"text.hinting": TEXT_HINTING}):
        fig.savefig(tmp_path / "ref.png", dpi=60)
    save_png(fig, tmp_path / "new.png", 60)
    plt.close(fig)
    ref_mode, ref, _ = _pixels(tmp_path / "ref.png")
    mode, new, _ = _pixels(tmp_path / "new.png")
    assert (ref_mode, mode) == ("RGBA", "RGBA")
    assert ref[..., 3].min() < 255
    np.testing.assert_array_equal(new, ref)


# the last: the one-factor grid's width, a sum of panel widths a rounding error below 18.5 in
SIZES = [(6.4, 77), (3.33, 33.3), (7.77, 96.5), (2.01, 120), (18.499999999999996, 120)]


@pytest.mark.parametrize(("width", "dpi"), SIZES)
def test_a_size_of_fractional_pixels_is_cut_like_aggs_canvas(tmp_path, width, dpi):
    # figsize x dpi is not whole: Agg's canvas is the integer part each way (or, a rounding
    # error below a whole pixel, that pixel), and so is the PNG; drawn once
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(width, 0.61 * width))
    ax.plot([0, 1], [1, 0])
    with matplotlib.rc_context({"text.hinting": TEXT_HINTING}):
        fig.savefig(tmp_path / "ref.png", dpi=dpi)
    draws = []
    fig.canvas.mpl_connect("draw_event", draws.append)
    save_png(fig, tmp_path / "new.png", dpi)
    plt.close(fig)
    _, ref, _ = _pixels(tmp_path / "ref.png")
    mode, new, _ = _pixels(tmp_path / "new.png")
    assert (mode, len(draws)) == ("RGB", 1)  # the raw canvas read, not a second draw into savefig's PNG
    assert new.shape == ref.shape[:2] + (3,)
    assert abs(new.shape[1] - width * dpi) < 1 and abs(new.shape[0] - 0.61 * width * dpi) < 1
    np.testing.assert_array_equal(new, ref[..., :3])


def test_the_canvas_size_is_the_one_pixel_pair_the_buffer_holds():
    from bikestab._mpl import _canvas_size

    assert _canvas_size(2219.9999999999995, 1284.0, 4 * 2220 * 1284) == (2220, 1284)  # rounded up (3.11)
    assert _canvas_size(2219.9999999999995, 1284.0, 4 * 2219 * 1284) == (2219, 1284)  # truncated (3.10)
    assert _canvas_size(492.8, 300.3, 4 * 492 * 300) == (492, 300)
    assert _canvas_size(492.8, 300.3, 4 * 492 * 301) == (492, 301)
    assert _canvas_size(492.8, 300.3, 4 * 491 * 300) is None  # more than a pixel off
    assert _canvas_size(2.5, 2.5, 4 * 6) is None  # (2, 3) and (3, 2): ambiguous, so none


def test_a_canvas_size_not_told_falls_back_to_savefigs_own_png(tmp_path, monkeypatch):
    import bikestab._mpl as mpl_writer

    monkeypatch.setattr(mpl_writer, "_canvas_size", lambda *a: None)
    fig = plot_correlations(CORR, ["weave_area", "weave_speed"], title="t")
    with matplotlib.rc_context({"text.hinting": TEXT_HINTING}):
        fig.savefig(tmp_path / "ref.png", dpi=60)
    save_png(fig, tmp_path / "new.png", 60)
    pyplot().close(fig)
    _, ref, _ = _pixels(tmp_path / "ref.png")
    mode, new, _ = _pixels(tmp_path / "new.png")
    assert mode == "RGBA"
    np.testing.assert_array_equal(new, ref)


def test_a_figure_laid_out_once_is_drawn_once_and_keeps_its_layout(tmp_path):
    # tight_layout leaves a placeholder engine, for which savefig draws the whole figure once
    # more (without rendering) before the real draw; save_png draws it once, the same pixels
    from matplotlib.layout_engine import PlaceHolderLayoutEngine

    plt = pyplot()
    fig, (a, b) = plt.subplots(2, 1, figsize=(4.0, 3.0))
    a.plot([0, 1], [0, 1], label="a line")
    a.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0))
    b.set_xlabel("speed v [m/s]")
    fig.tight_layout()
    engine = fig.get_layout_engine()
    assert isinstance(engine, PlaceHolderLayoutEngine)
    draws = []
    fig.canvas.mpl_connect("draw_event", draws.append)
    with matplotlib.rc_context({"text.hinting": TEXT_HINTING}):
        fig.savefig(tmp_path / "ref.png", dpi=60)
    assert len(draws) == 2  # savefig's own: the layout pass, then the drawing
    save_png(fig, tmp_path / "new.png", 60)
    assert len(draws) == 3
    assert fig.get_layout_engine() is engine
    plt.close(fig)
    _, ref, _ = _pixels(tmp_path / "ref.png")
    mode, new, _ = _pixels(tmp_path / "new.png")
    assert mode == "RGB"
    np.testing.assert_array_equal(new, ref[..., :3])
