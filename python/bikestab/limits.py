"""The documented limits on sizes and speeds, and the checks against them, written once.

- :data:`MAX_BYTES`: the most memory one result may need, 1 GiB (``2**30`` bytes), as the
  compiled core's ``bikecore::checks::MAX_ALLOCATION_BYTES``. Every size that drives an
  allocation (speeds of a range, samples of a simulation, points of a grid, levels of an
  axis) is checked with :func:`check_allocation` before anything is allocated; beyond it
  the error says how much it would take (``"would need 6.94 EiB"``), instead of a
  ``MemoryError`` or an aborted interpreter.
- :data:`MAX_SPEED`: ``|v| <= 1e6`` m/s for every speed (the bound on every bicycle
  parameter, ``bikecore::checks::MAX_SPEED``); beyond it the model means nothing and the
  Whipple quartic overflows from about 4e25 m/s.
- :data:`MAX_THREADS`: at most 1024 worker threads.

A leaf: it imports only :mod:`bikestab.errors`.
"""

from __future__ import annotations

import math
from typing import Any

from bikestab.errors import invalid, shorten

__all__ = ["MAX_BYTES", "MAX_SPEED", "MAX_THREADS", "check_allocation", "format_bytes"]

#: Most memory one result may need [bytes] (1 GiB).
MAX_BYTES = 2**30
#: Largest speed magnitude [m/s].
MAX_SPEED = 1e6
#: Most worker threads one call may ask for.
MAX_THREADS = 1024

_UNITS = ("B", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB", "ZiB", "YiB")


def format_bytes(n: float) -> str:
    """``n`` bytes in binary units, three significant digits.

    Parameters
    ----------
    n : float
        A number of bytes, >= 0 (may be larger than any integer type).

    Returns
    -------
    str
        E.g. ``"6.94 EiB"``, ``"1 GiB"``, ``"512 B"``.

    Examples
    --------
    >>> format_bytes(8e18), format_bytes(2**30), format_bytes(512), format_bytes(8e12)
    ('6.94 EiB', '1 GiB', '512 B', '7.28 TiB')
    """
    x, k = float(n), 0
    while x >= 1024 and k + 1 < len(_UNITS):
        x /= 1024
        k += 1
    if k == 0:
        return f"{x:.0f} B"
    if x >= 1000:  # beyond the largest unit
        return f"{x:.3g} {_UNITS[k]}"
    text = f"{x:.{0 if x >= 100 else 1 if x >= 10 else 2}f}"
    if "." in text:
        text = text.rstrip("0").rstrip(".")
    return f"{text} {_UNITS[k]}"


def check_allocation(field: str, value: Any, count: float, item_bytes: float, what: str) -> int:
    """``count`` items of ``item_bytes`` bytes each fit in :data:`MAX_BYTES`; ``count`` as
    an int.

    Parameters
    ----------
    field : str
        The argument that drives the size, for the error.
    value : Any
        Its value, for the error.
    count : float
        How many items (a float: may be far beyond any integer type, or inf).
    item_bytes : float
        Bytes per item.
    what : str
        What the items are (``"speeds"``, ``"grid points"``).

    Returns
    -------
    int
        ``count``.

    Raises
    ------
    InvalidParameterError
        ``"FIELD = VALUE: would need SIZE for COUNT WHAT; at most 1 GiB per result"``.

    Examples
    --------
    >>> check_allocation("num", 10, 10, 8, "levels")
    10
    >>> try:
    ...     check_allocation("num", 10**12, 1e12, 8, "levels")
    ... except ValueError as e:
    ...     print(e)
    num = 1000000000000: would need 7.28 TiB for 1e+12 levels; at most 1 GiB per result
    """
    count = float(count)
    need = count * float(item_bytes)
    if math.isfinite(need) and need <= MAX_BYTES:
        return int(count)
    allowed = f"would need {format_bytes(need)} for {count:.3g} {what}; at most {format_bytes(MAX_BYTES)} per result"
    raise invalid(field, value, allowed, f"{field} = {shorten(value)}: {allowed}")
