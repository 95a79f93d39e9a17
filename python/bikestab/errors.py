"""Structured errors: :class:`InvalidParameterError` and the helper that builds it.

The class is created in the compiled core (``src/error.rs``), which raises it for every
invalid or unknown parameter and option; Python-side validation raises the same class
through :func:`invalid`, so a caller can read which field failed without parsing the
message (after pydantic-core's ``ValidationError``). It subclasses ``ValueError``.

Examples
--------
>>> from bikestab import Bicycle
>>> try:
...     Bicycle.benchmark().replace(mB=-1.0)
... except InvalidParameterError as e:
...     print(e.field, e.value)
mB -1.0
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from typing import Any

from bikestab._core import InvalidParameterError

__all__ = ["InvalidParameterError", "ParameterFileWarning", "invalid", "not_a_bicycle", "shorten"]


class ParameterFileWarning(UserWarning):
    """A parameter source was read with something left out: names bikestab does not use
    (e.g. BicycleParameters' ``IRzz``, ``yB``) are ignored, and the message names them.

    Examples
    --------
    >>> issubclass(ParameterFileWarning, UserWarning)
    True
    """


def shorten(value: Any, limit: int = 60) -> str:
    """``repr(value)``, cut to ``limit`` characters (ending in ``...``) for a message.

    Parameters
    ----------
    value : Any
        The value to show.
    limit : int, optional
        Most characters of the result (default 60).

    Returns
    -------
    str
        The representation, at most ``limit`` characters.

    Examples
    --------
    >>> shorten(list(range(100)), 20)
    '[0, 1, 2, 3, 4, 5...'
    """
    if isinstance(value, int) and value.bit_length() > 200:  # repr of a huge int is slow or refused
        return f"<int of about {int(value.bit_length() * 0.30103)} digits>"
    text = repr(value)
    return text if len(text) <= limit else text[: limit - 3] + "..."


def invalid(
    field: str,
    value: Any,
    allowed: str | Iterable[str],
    message: str | None = None,
) -> InvalidParameterError:
    """An :class:`InvalidParameterError` for ``field`` with ``value``, to raise.

    Parameters
    ----------
    field : str
        Name of the argument or parameter that failed, stored as ``.field``.
    value : Any
        The value given, stored as ``.value``.
    allowed : str or Iterable[str]
        A statement of the allowed range (a str, e.g. ``"finite and > 0 [m]"``) or the
        allowed names (any other iterable of str, stored as a tuple), as ``.allowed``.
    message : str or None, default None
        The message; defaults to ``"{field} = {value!r}: {allowed}"`` (the names quoted,
        comma-separated and preceded by ``allowed``).

    Returns
    -------
    InvalidParameterError
        A ``ValueError`` subclass carrying ``.field``, ``.value`` and ``.allowed``.

    Examples
    --------
    >>> print(invalid("w", -1.0, "finite and > 0 [m]"))
    w = -1.0: finite and > 0 [m]
    >>> e = invalid("tyres", "sticky", ("linear", "saturating"))
    >>> str(e), e.allowed
    ("tyres = 'sticky': allowed 'linear', 'saturating'", ('linear', 'saturating'))
    """
    if not isinstance(allowed, str):
        allowed = tuple(allowed)
    if message is None:
        what = allowed if isinstance(allowed, str) else "allowed " + ", ".join(repr(a) for a in allowed)
        message = f"{field} = {shorten(value)}: {what}"
    err = InvalidParameterError(message)
    err.field = field
    err.value = value
    err.allowed = allowed
    return err


def not_a_bicycle(what: str, obj: Any) -> TypeError:
    """The TypeError for ``obj`` given where a :class:`Bicycle` is needed.

    Parameters
    ----------
    what : str
        What needs the bicycle, e.g. ``"Whipple"``, ``"bike"``.
    obj : Any
        The object given; for a BicycleParameters object or a mapping the message says
        how to convert it (:meth:`Bicycle.from_bicycleparameters`, :meth:`Bicycle.from_dict`).

    Returns
    -------
    TypeError
        To raise.

    Examples
    --------
    >>> print(not_a_bicycle("Whipple", {"w": 1.0}))
    Whipple needs a bikestab.Bicycle, got dict: convert it with bikestab.Bicycle.from_dict(...)
    """
    kind = type(obj)
    message = f"{what} needs a bikestab.Bicycle, got {kind.__name__}"
    if kind.__module__.split(".")[0] == "bicycleparameters":
        message += f" from {kind.__module__}: convert it with bikestab.Bicycle.from_bicycleparameters(...)"
    elif isinstance(obj, Mapping):
        message += ": convert it with bikestab.Bicycle.from_dict(...)"
    return TypeError(message)
