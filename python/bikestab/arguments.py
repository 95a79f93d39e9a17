"""The checks of the arguments every entry point shares: speeds, single speeds and thread
counts, one rule each (numbers by :func:`bikestab.loading.is_real`: ``int``, ``float`` or
a NumPy number, never a ``bool`` or a string), before the compiled core sees them.

Each raises ``TypeError`` for a wrong type and :class:`~bikestab.errors.InvalidParameterError`
(a ``ValueError``) for a bad value, naming the argument, the value (shortened) and what
is allowed.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from bikestab.errors import invalid, shorten
from bikestab.limits import MAX_SPEED, MAX_THREADS
from bikestab.loading import is_real, real_number

__all__ = ["frequencies_array", "speed_value", "speeds_array", "threads_value"]


def speeds_array(value: Any, name: str = "speeds", empty: bool = True) -> np.ndarray:
    """``value`` (a number or a 1-D sequence or array of numbers) as a contiguous 1-D
    float array of speeds, each finite with ``|v| <= 1e6`` m/s.

    Parameters
    ----------
    value : Any
        The speeds [m/s].
    name : str, default "speeds"
        The argument, for messages.
    empty : bool, default True
        Whether no speeds at all are allowed.

    Returns
    -------
    ndarray of float, shape (n_speeds,)
        The speeds [m/s].

    Raises
    ------
    TypeError
        A string, a bool or anything that is not numbers.
    InvalidParameterError
        More than one dimension, an empty array (unless allowed), a non-finite speed or
        ``|v| > 1e6`` m/s.

    Examples
    --------
    >>> speeds_array([0, 2.5]).tolist()
    [0.0, 2.5]
    >>> speeds_array(True)
    Traceback (most recent call last):
    ...
    TypeError: speeds must be a number or a 1-D array of numbers [m/s], got bool: True
    """
    return _numbers(value, name, "m/s", empty)


def _numbers(value: Any, name: str, unit: str, empty: bool) -> np.ndarray:
    if isinstance(value, (str, bytes, bool, np.bool_)) or value is None:
        raise _type(name, value, unit)
    if is_real(value):
        arr = np.array([real_number(name, value)])
    else:
        try:
            arr = np.asarray(value)
        except (ValueError, TypeError, OverflowError):
            raise _type(name, value, unit) from None
        if arr.dtype.kind == "O":
            flat = arr.ravel().tolist()
            if not all(is_real(x) for x in flat):
                raise _type(name, value, unit)
            arr = np.array([real_number(name, x) for x in flat]).reshape(arr.shape)
        elif arr.dtype.kind not in "iuf":
            raise _type(name, value, unit)
        if arr.ndim > 1:
            raise invalid(name, value, "must be a number or a 1-D array",
                          f"{name}: must be a number or a 1-D array, got shape {arr.shape}")  # fmt: skip
        arr = np.ascontiguousarray(np.atleast_1d(arr), dtype=float)
    if arr.size == 0 and not empty:
        raise invalid(name, value, "at least one value", f"{name}: needs at least one value, got none")
    bad = ~(np.abs(arr) <= MAX_SPEED)
    if bad.any():
        v = float(arr[np.argmax(bad)])
        raise invalid(name, v, f"every value finite with |x| <= 1e6 {unit}",
                      f"{name} = {shorten(v)}: every value must be finite with |x| <= 1e6 {unit}")  # fmt: skip
    return arr


def frequencies_array(value: Any, name: str = "freqs") -> np.ndarray:
    """``value`` (a number or a 1-D sequence or array of numbers) as a 1-D float array of
    frequencies [Hz], each finite and ``|f| <= 1e6`` Hz.

    Parameters
    ----------
    value : Any
        The frequencies [Hz].
    name : str, default "freqs"
        The argument, for messages.

    Returns
    -------
    ndarray of float, shape (n_freqs,)

    Raises
    ------
    TypeError, InvalidParameterError
        As :func:`speeds_array`.

    Examples
    --------
    >>> frequencies_array(1).tolist()
    [1.0]
    """
    return _numbers(value, name, "Hz", empty=True)


def speed_value(value: Any, name: str) -> float:
    """One speed [m/s]: a real number, finite, ``|v| <= 1e6`` m/s.

    Parameters
    ----------
    value : Any
        The speed.
    name : str
        The argument (``"v_min"``, ``"v"``), for messages.

    Returns
    -------
    float

    Raises
    ------
    TypeError
        Not a real number (a string, a bool).
    InvalidParameterError
        Not finite or beyond 1e6 m/s.

    Examples
    --------
    >>> speed_value(5, "v")
    5.0
    >>> speed_value(1e26, "v_max")
    Traceback (most recent call last):
    ...
    bikestab._core.InvalidParameterError: v_max = 1e+26: must be finite with |v| <= 1e6 m/s
    """
    v = real_number(name, value)
    if not abs(v) <= MAX_SPEED:
        raise invalid(name, v, "finite with |v| <= 1e6 m/s", f"{name} = {shorten(v)}: must be finite with |v| <= 1e6 m/s")
    return v


def threads_value(value: Any) -> int | None:
    """A thread count: None (all cores) or an integer in ``[1, 1024]``.

    Parameters
    ----------
    value : Any
        The ``threads`` argument.

    Returns
    -------
    int or None

    Raises
    ------
    TypeError
        Not None and not an integer (``1.5``, ``"2"``, ``True``).
    InvalidParameterError
        Outside ``[1, 1024]``.

    Examples
    --------
    >>> threads_value(None), threads_value(np.int64(2))
    (None, 2)
    >>> threads_value(1.5)
    Traceback (most recent call last):
    ...
    TypeError: threads must be None or an integer in [1, 1024], got float: 1.5
    """
    if value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise TypeError(f"threads must be None or an integer in [1, {MAX_THREADS}], got {type(value).__name__}: "
                        f"{shorten(value)}")  # fmt: skip
    if not 1 <= value <= MAX_THREADS:
        raise invalid("threads", value, f"None or an integer in [1, {MAX_THREADS}]",
                      f"threads = {shorten(value)}: must be None (all cores) or an integer in [1, {MAX_THREADS}]")  # fmt: skip
    return int(value)


def _type(name: str, value: Any, unit: str) -> TypeError:
    return TypeError(f"{name} must be a number or a 1-D array of numbers [{unit}], got {type(value).__name__}: "
                     f"{shorten(value)}")  # fmt: skip

