"""matplotlib's pyplot on the Agg backend, imported only when a figure is drawn (the numerics
never need matplotlib); for the figure modules that :mod:`bikestab.plots` re-exports. Also
:func:`save_png`, how the package's own commands and studies write their PNG figures."""

from __future__ import annotations

import io
import math
import os
from typing import Any

#: zlib level of the PNG figures: on RGB it gives files about the size of matplotlib's RGBA
#: at its default level 6, with 40% less CPU spent compressing (``docs/performance.md``).
PNG_LEVEL = 3

#: Glyph hinting of the PNG figures' text (matplotlib's ``text.hinting``): unhinted
#: outlines, as in matplotlib's PDF and SVG output. Hinting runs each font's TrueType
#: instructions as matplotlib 3.11 draws each glyph, a tenth of a figure's instructions
#: (``docs/performance.md``).
TEXT_HINTING = "no_hinting"


def pyplot() -> Any:
    """``matplotlib.pyplot``, with the non-interactive Agg backend unless one is chosen."""
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    return plt


def _canvas_size(width: float, height: float, nbytes: int) -> tuple[int, int] | None:
    """The pixels ``(width, height)`` of an RGBA canvas of ``nbytes`` bytes whose exact size is
    ``width x height`` pixels: each side truncated or, within a rounding error, rounded up
    (matplotlib 3.10 truncates ``figure.bbox.size``, 3.11 adds ``1e-8`` first); None unless
    exactly one such pair holds ``nbytes``."""
    pairs = {(w, h) for w in {math.floor(width), math.ceil(width)} for h in {math.floor(height), math.ceil(height)}
             if 4 * w * h == nbytes}  # fmt: skip
    return pairs.pop() if len(pairs) == 1 else None


def save_png(fig: Any, path: str | os.PathLike[str], dpi: float) -> None:
    """Save ``fig`` as a PNG file: RGB when every pixel is opaque, else RGBA as ``savefig``.

    The figure is drawn by ``fig.savefig`` (its own facecolor, layout and ``dpi``) into raw
    RGBA, its text unhinted (:data:`TEXT_HINTING`; the caller's ``rcParams`` are restored
    after); an opaque image loses nothing without its alpha channel, which is a quarter of
    the bytes to compress. The file carries matplotlib's ``Software`` text and the ``dpi``,
    like ``savefig``'s. A figure laid out once (``tight_layout``, which leaves a placeholder
    layout engine) is drawn once, not twice: ``savefig`` would first run a layout pass that
    the placeholder does not use (the same pixels; the engine is put back after).

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure.
    path : str or os.PathLike
        The PNG file to write (overwritten).
    dpi : float
        Resolution [dots per inch]; the image is ``figsize * dpi`` pixels.

    Returns
    -------
    None

    Examples
    --------
    >>> import os, tempfile
    >>> import matplotlib.figure
    >>> from PIL import Image
    >>> fig = matplotlib.figure.Figure(figsize=(2.0, 1.0))
    >>> with tempfile.TemporaryDirectory() as d:
    ...     save_png(fig, os.path.join(d, "f.png"), dpi=50)
    ...     with Image.open(os.path.join(d, "f.png")) as im:
    ...         print(im.mode, im.size)
    RGB (100, 50)
    """
    import matplotlib
    from matplotlib.layout_engine import PlaceHolderLayoutEngine
    from PIL import Image, PngImagePlugin

    buf = io.BytesIO()
    # A layout done once (``tight_layout``) leaves a placeholder engine, whose ``execute``
    # does nothing; ``savefig`` would still draw the whole figure for it, without rendering,
    # before the real draw. The figure is saved without it, and gets it back after.
    frozen = fig.get_layout_engine()
    if not isinstance(frozen, PlaceHolderLayoutEngine):
        frozen = None
    try:
        if frozen is not None:
            with matplotlib.rc_context({"figure.autolayout": False, "figure.constrained_layout.use": False}):
                fig.set_layout_engine(None)  # None, not a default engine from rcParams
        with matplotlib.rc_context({"text.hinting": TEXT_HINTING}):
            fig.savefig(buf, format="rgba", dpi=dpi)
            raw = buf.getbuffer()
            size = _canvas_size(fig.get_figwidth() * dpi, fig.get_figheight() * dpi, len(raw))
            if size is None:
                fig.savefig(path, dpi=dpi, format="png")  # a canvas of a size not told: savefig's own PNG
                return
    finally:
        if frozen is not None:
            fig.set_layout_engine(frozen)
    image = Image.frombuffer("RGBA", size, raw, "raw", "RGBA", 0, 1)
    if image.getchannel("A").getextrema() == (255, 255):
        image = image.convert("RGB")
    info = PngImagePlugin.PngInfo()
    info.add_text("Software", f"Matplotlib version{matplotlib.__version__}, https://matplotlib.org/")
    image.save(path, format="png", compress_level=PNG_LEVEL, pnginfo=info, dpi=(dpi, dpi))
