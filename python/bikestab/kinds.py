"""The model kinds, defined once: ``whipple``, ``extended`` (tyres and twist compliance)
and ``rigid`` (the extended model with a rigid front frame).

>>> check_kind("rigid")
'rigid'
>>> check_kind("bicycle", "model")
Traceback (most recent call last):
...
bikestab.InvalidParameterError: model = 'bicycle': expected one of whipple, extended, rigid
"""

from __future__ import annotations

from bikestab import _core
from bikestab.errors import invalid

#: The model kinds, as the core defines them (``bikecore::study::ModelKind``).
MODEL_KINDS: tuple[str, ...] = tuple(_core.MODEL_KINDS)
#: The kinds with tyres (what the factorial study of tyre and compliance factors accepts).
TYRE_KINDS: tuple[str, ...] = tuple(k for k in MODEL_KINDS if k != "whipple")


def check_kind(value: object, argument: str = "kind", allowed: tuple[str, ...] = MODEL_KINDS) -> str:
    """Check a model kind.

    Parameters
    ----------
    value : object
        The kind given.
    argument : str, default "kind"
        The name of the argument (or option) that gave it, for the message.
    allowed : tuple of str, default MODEL_KINDS
        The kinds accepted here.

    Returns
    -------
    str
        ``value``.

    Raises
    ------
    ValueError
        ``value`` is not one of ``allowed``: ``"{argument} = {value!r}: expected one of ..."``.

    Examples
    --------
    >>> check_kind("whipple", "model")
    'whipple'
    """
    if not isinstance(value, str) or value not in allowed:
        raise invalid(argument, value, allowed, f"{argument} = {value!r}: expected one of {', '.join(allowed)}")
    return value
