"""The checks of the arguments every entry point shares: speeds, single speeds and thread
counts, one rule each (numbers by :func:`bikestab.loading.is_real`: ``int``, ``float`` or
a NumPy number, never a ``bool`` or a string), before the compiled core sees them.

Each raises ``TypeError`` for a wrong type and :class:`~bikestab.errors.InvalidParameterError`
(a ``ValueError``) for a bad value, naming the argument, the value (shortened) and what
is allowed.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from bikestab.errors import invalid, shorten
from bikestab.limits import MAX_SPEED, MAX_THREADS
from bikestab.loading import is_real, real_number

__all__ = [
    "check_mass_arguments", "frequencies_array", "parameter_columns", "speed_value", "speeds_array", "threads_value",
]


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
    >>> try:
    ...     speed_value(1e26, "v_max")
    ... except ValueError as e:
    ...     print(e)
    v_max = 1e+26: must be finite with |v| <= 1e6 m/s
    """
    v = real_number(name, value)
    if not abs(v) <= MAX_SPEED:
        allowed = "must be finite with |v| <= 1e6 m/s"
        raise invalid(name, v, allowed, f"{name} = {shorten(v)}: {allowed}")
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
        allowed = f"must be >= 1 and <= {MAX_THREADS} (an integer, or None for all cores)"
        raise invalid("threads", value, allowed, f"threads = {shorten(value)}: {allowed}")
    return int(value)


def check_mass_arguments(body: Any, inertia: Any) -> None:
    """The types of :meth:`bikestab.Bicycle.add_mass`'s ``body`` and ``inertia``.

    Parameters
    ----------
    body : Any
        Must be a string (the core checks it is ``"rear_frame"`` or ``"front_frame"``).
    inertia : Any
        Must be None, a sequence ``(Ixx, Iyy, Izz, Ixz)`` or a mapping whose ``"box"`` is
        three edges.

    Raises
    ------
    TypeError
        ``body`` not a string, ``inertia`` (or its box) of another type.

    Examples
    --------
    >>> check_mass_arguments("rear_frame", None)
    >>> check_mass_arguments(None, None)
    Traceback (most recent call last):
    ...
    TypeError: body must be 'rear_frame' or 'front_frame', got NoneType: None
    """
    if not isinstance(body, str):
        raise TypeError(f"body must be 'rear_frame' or 'front_frame', got {type(body).__name__}: {shorten(body)}")
    sequence = (tuple, list, np.ndarray)
    if inertia is not None and not isinstance(inertia, (Mapping, *sequence)):
        raise TypeError("inertia must be None, (Ixx, Iyy, Izz, Ixz) [kg m^2] or {'box': (lx, ly, lz)}, got "
                        f"{type(inertia).__name__}: {shorten(inertia)}")  # fmt: skip
    if isinstance(inertia, Mapping) and "box" in inertia:
        box = inertia["box"]
        if not isinstance(box, sequence) or len(box) != 3:
            raise TypeError(f"inertia box must be three edges (lx, ly, lz) [m], got {shorten(box)}")


def parameter_columns(columns: Mapping[str, Any]) -> list[np.ndarray]:
    """Parameter name -> a number or an array of numbers, as float arrays broadcast to one
    shape (for :func:`bikestab.bicycle.as_parameter_array`).

    Parameters
    ----------
    columns : Mapping[str, Any]
        The values of each parameter (SI units).

    Returns
    -------
    list of ndarray of float
        One array per parameter, in the mapping's order, all of one shape.

    Raises
    ------
    TypeError
        A value that is not numbers (names the parameter).
    InvalidParameterError
        Shapes that do not broadcast.

    Examples
    --------
    >>> [c.tolist() for c in parameter_columns({"c": [0.06, 0.08], "w": 1.02})]
    [[0.06, 0.08], [1.02, 1.02]]
    """
    arrays = []
    for name, value in columns.items():
        if isinstance(value, (str, bytes, bool, np.bool_)) or value is None:
            raise TypeError(f"{name} must be a number or an array of numbers, got {type(value).__name__}: "
                            f"{shorten(value)}")  # fmt: skip
        try:
            arr = np.asarray(value)
            if arr.dtype.kind == "O" and all(is_real(x) for x in arr.ravel().tolist()):
                arr = np.array([real_number(name, x) for x in arr.ravel().tolist()]).reshape(arr.shape)
            if arr.dtype.kind not in "iuf":
                raise TypeError
        except (TypeError, ValueError, OverflowError):
            raise TypeError(f"{name} must be a number or an array of numbers, got {shorten(value)}") from None
        arrays.append(arr.astype(float))
    try:
        return list(np.broadcast_arrays(*arrays))
    except ValueError:
        shapes = {n: a.shape for n, a in zip(columns, arrays, strict=True) if a.ndim}
        raise invalid("bikes", shapes, "arrays of one shape", f"bikes: the parameter arrays do not broadcast: "
                      f"{shorten(shapes)}") from None  # fmt: skip


def _type(name: str, value: Any, unit: str) -> TypeError:
    return TypeError(f"{name} must be a number or a 1-D array of numbers [{unit}], got {type(value).__name__}: "
                     f"{shorten(value)}")  # fmt: skip

