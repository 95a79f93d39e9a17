"""``bikestab._mpl.save_png``, the writer of the package's PNG figures: the pixels of
matplotlib's own ``savefig``, without the alpha channel when every pixel is opaque."""

from __future__ import annotations

import numpy as np
import pytest
from PIL import Image
from test_render import CORR

from bikestab._mpl import pyplot, save_png
from bikestab.studies.factorial_plots import plot_correlations


def _pixels(path):
    with Image.open(path) as im:
        return im.mode, np.asarray(im), dict(im.info)


@pytest.mark.parametrize("dpi", [120, 77])
def test_an_opaque_figure_is_savefigs_pixels_in_rgb(tmp_path, dpi):
    fig = plot_correlations(CORR, ["weave_area", "weave_speed"], title="t")
    fig.savefig(tmp_path / "ref.png", dpi=dpi)
    save_png(fig, tmp_path / "new.png", dpi)
    pyplot().close(fig)
    ref_mode, ref, ref_info = _pixels(tmp_path / "ref.png")
    mode, new, info = _pixels(tmp_path / "new.png")
    assert (ref_mode, mode) == ("RGBA", "RGB")
    assert (ref[..., 3] == 255).all()
    np.testing.assert_array_equal(new, ref[..., :3])
    assert (info["Software"], info["dpi"]) == (ref_info["Software"], ref_info["dpi"])


def test_a_figure_with_transparent_pixels_keeps_its_alpha(tmp_path):
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(3.0, 2.0))
    fig.patch.set_alpha(0.4)
    ax.plot([0, 1], [0, 1])
    fig.savefig(tmp_path / "ref.png", dpi=60)
    save_png(fig, tmp_path / "new.png", 60)
    plt.close(fig)
    ref_mode, ref, _ = _pixels(tmp_path / "ref.png")
    mode, new, _ = _pixels(tmp_path / "new.png")
    assert (ref_mode, mode) == ("RGBA", "RGBA")
    assert ref[..., 3].min() < 255
    np.testing.assert_array_equal(new, ref)
