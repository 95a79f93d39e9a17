"""One visual language: the colour and line style of every mode, used by every figure and
the explorer.

The colours are the Okabe & Ito (2008) colour-blind-safe palette
(https://jfly.uni-koeln.de/color/); each mode label of the core
(``bikecore::modes::Label``: weave, capsize, castering, wobble, tyre, rider, other) has one
colour and one line style, so a curve is identified by either alone (print in grey, or
colour-blind readers). Numbered curves of one label (``tyre_2``, ``tyre_3``) share the
label's colour and are told apart by line style.
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["MODE_STYLES", "SELF_STABLE", "ModeStyle", "mode_style", "style_table"]


@dataclass(frozen=True)
class ModeStyle:
    """How a mode is drawn.

    Attributes
    ----------
    colour : str
        Hex colour ``#rrggbb``.
    linestyle : str
        Matplotlib line style (``"-"``, ``"--"``, ``"-."``, ``":"``).
    dash : str
        The same line style in plotly's names (``"solid"``, ``"dash"``, ``"dashdot"``,
        ``"dot"``).

    Examples
    --------
    >>> ModeStyle("#0072B2", "-", "solid").dash
    'solid'
    """

    colour: str
    linestyle: str
    dash: str


#: The style of each mode label of the core, in the core's label order.
MODE_STYLES: dict[str, ModeStyle] = {
    "weave": ModeStyle("#0072B2", "-", "solid"),  # blue
    "capsize": ModeStyle("#D55E00", "-", "solid"),  # vermillion
    "castering": ModeStyle("#000000", "-.", "dashdot"),  # black
    "wobble": ModeStyle("#CC79A7", "-", "solid"),  # reddish purple
    "tyre": ModeStyle("#E69F00", "--", "dash"),  # orange
    "rider": ModeStyle("#56B4E9", "-.", "dashdot"),  # sky blue
    "other": ModeStyle("#999999", ":", "dot"),  # grey
}

#: The self-stable speed band: bluish green, drawn as a light band behind the curves.
SELF_STABLE = "#009E73"

_DASHES = (("-", "solid"), ("--", "dash"), (":", "dot"), ("-.", "dashdot"))


def mode_style(name: str) -> ModeStyle:
    """The style of a tracked curve, from its name.

    Parameters
    ----------
    name : str
        A curve name of a ``Sweep``: a label (``"weave"``) or a label with a number
        (``"tyre_3"``, ``"other_2"``); the number changes the line style, never the colour.

    Returns
    -------
    ModeStyle
        Colour and line style; an unknown label is drawn as ``"other"``.

    Examples
    --------
    >>> mode_style("weave").colour
    '#0072B2'
    >>> mode_style("tyre_3").colour == mode_style("tyre").colour
    True
    >>> [mode_style(n).linestyle for n in ("tyre", "tyre_2", "tyre_3", "tyre_4")]
    ['--', ':', '-.', '-']
    """
    label, _, number = name.partition("_")
    base = MODE_STYLES.get(label, MODE_STYLES["other"])
    if not number.isdigit():
        return base
    first = [d[0] for d in _DASHES].index(base.linestyle)
    ls, dash = _DASHES[(first + int(number) - 1) % len(_DASHES)]
    return ModeStyle(base.colour, ls, dash)


def style_table() -> dict[str, dict[str, str]]:
    """The mode styles as plain data, for the explorer's page.

    Returns
    -------
    dict of str to dict
        ``{label: {"colour": ..., "linestyle": ..., "dash": ...}}`` for every label, plus
        ``"self_stable": {"colour": ...}``.

    Examples
    --------
    >>> style_table()["wobble"]["colour"]
    '#CC79A7'
    """
    table = {k: {"colour": s.colour, "linestyle": s.linestyle, "dash": s.dash} for k, s in MODE_STYLES.items()}
    table["self_stable"] = {"colour": SELF_STABLE}
    return table
