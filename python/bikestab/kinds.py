"""The model kinds, defined once: ``whipple``, ``extended`` (tyres and twist compliance)
and ``rigid`` (the extended model with a rigid front frame).

>>> check_kind("rigid")
'rigid'
>>> check_kind("bicycle", "model")
Traceback (most recent call last):
...
ValueError: model = 'bicycle': expected one of whipple, extended, rigid
"""

from __future__ import annotations

MODEL_KINDS: tuple[str, ...] = ("whipple", "extended", "rigid")
#: The kinds with tyres (what the factorial study of tyre and compliance factors accepts).
TYRE_KINDS: tuple[str, ...] = tuple(k for k in MODEL_KINDS if k != "whipple")


def check_kind(value: object, argument: str = "kind", allowed: tuple[str, ...] = MODEL_KINDS) -> str:
    """``value`` if it is one of ``allowed`` (default :data:`MODEL_KINDS`), else
    ValueError naming ``argument``, the value and the allowed kinds."""
    if not isinstance(value, str) or value not in allowed:
        raise ValueError(f"{argument} = {value!r}: expected one of {', '.join(allowed)}")
    return value
