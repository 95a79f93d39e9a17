"""How the explorer prints its numbers: speeds, intervals and indexes with their units,
and rounded values (no float noise)."""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

__all__ = ["change_text", "format_interval", "format_speed", "index_text", "rounded"]


def format_speed(v: float | None) -> str:
    """How the explorer prints a speed: ``'4.292383 m/s'``, or ``'none in range'``.

    Parameters
    ----------
    v : float or None
        Speed [m/s]; None or not finite means no such speed in the range.

    Returns
    -------
    str
        Six decimals and the unit, or ``'none in range'``.

    Examples
    --------
    >>> format_speed(4.2923825363)
    '4.292383 m/s'
    >>> format_speed(float("nan"))
    'none in range'
    """
    if v is None or not math.isfinite(v):
        return "none in range"
    return f"{v:.6f} m/s"


def rounded(x: float | None, digits: int = 6) -> str:
    """A number as the page shows it: ``digits`` significant digits, no float noise.

    Parameters
    ----------
    x : float or None
        The value (None or not finite: ``"-"``).
    digits : int, default 6
        Significant digits.

    Returns
    -------
    str
        The shortest text of ``x`` rounded to ``digits`` significant digits.

    Examples
    --------
    >>> rounded(0.13614400000000002), rounded(24.76517939), rounded(2800.0), rounded(None)
    ('0.136144', '24.7652', '2800', '-')
    """
    if x is None or not math.isfinite(x):
        return "-"
    return f"{x:.{digits}g}"


def format_interval(intervals: list[list[float]]) -> str:
    """Self-stable intervals as the page shows them: ``'[4.292383, 6.024262] m/s'``.

    Parameters
    ----------
    intervals : list of [float, float]
        ``[[start, end], ...]`` [m/s] (``Indexes.self_stable_intervals``).

    Returns
    -------
    str
        Each interval with six decimals, joined by ``' and '``; ``'none in range'``.

    Examples
    --------
    >>> format_interval([[4.2923825, 6.0242620]])
    '[4.292383, 6.024262] m/s'
    >>> format_interval([])
    'none in range'
    """
    if not intervals:
        return "none in range"
    return " and ".join(f"[{a:.6f}, {b:.6f}]" for a, b in intervals) + " m/s"


def index_text(key: str, x: float | None) -> str:
    """An index of ``Indexes`` with its unit: areas in 1/s x m/s, the range in m/s.

    Parameters
    ----------
    key : str
        ``"weave_area"``, ``"capsize_area"``, ``"wobble_area"``, ``"self_stability_area"``
        or ``"self_stability_range"``.
    x : float or None
        Its value (None: the mode does not exist in the model).

    Returns
    -------
    str
        Six significant digits and the unit, or ``'no such mode'``.

    Examples
    --------
    >>> index_text("weave_area", 24.765179390), index_text("self_stability_range", 1.7318794)
    ('24.7652 1/s × m/s', '1.73188 m/s')
    """
    if x is None:
        return "no such mode"
    return f"{rounded(x)} m/s" if key == "self_stability_range" else f"{rounded(x)} 1/s × m/s"


def change_text(c: Mapping[str, Any]) -> str:
    """A change of stability as the page shows it.

    Parameters
    ----------
    c : Mapping[str, Any]
        ``speed`` [m/s], ``crossing``, ``mode``, ``kind`` and ``frequency_hz`` [Hz] (an
        entry of ``changes`` of :func:`bikestab.explorer.compute.modal_summary`).

    Returns
    -------
    str

    Examples
    --------
    >>> change_text({"speed": 4.29238, "crossing": "stabilises", "mode": "weave", "kind": "oscillatory",
    ...              "frequency_hz": 0.7626})
    '4.292380 m/s stabilises (weave, oscillatory, 0.763 Hz)'
    """
    how = f"oscillatory, {c['frequency_hz']:.3f} Hz" if c["kind"] == "oscillatory" else "real"
    return f"{format_speed(c['speed'])} {c['crossing']} ({c['mode']}, {how})"
