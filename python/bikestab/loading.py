"""What every reader of files and arguments in the package shares, written once.

- :data:`tomllib`: the standard library's TOML parser (the package needs Python 3.11+);
- :func:`parse_toml` and :func:`read_toml`: a TOML document, or a ValueError that names the
  file (``PATH: malformed TOML: ...``, ``no such WHAT: PATH``);
- :func:`is_real` and :func:`real_number`: the check that a value (read from a file or
  passed by a caller) is a real number: an ``int``, ``float`` or NumPy scalar of either,
  not a ``bool`` (which Python counts as an ``int``) and not a string.

A leaf: it imports nothing from ``bikestab``, so every module can use it.
"""

from __future__ import annotations

import tomllib
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["is_real", "parse_toml", "read_toml", "real_number", "tomllib"]

#: The types :func:`is_real` accepts (``bool`` is excluded separately: it is an ``int``).
_REAL_TYPES = (int, float, np.integer, np.floating)


def is_real(value: Any) -> bool:
    """Whether ``value`` is a real number: ``int``, ``float`` or a NumPy integer or float
    scalar, and not a ``bool``. Finiteness is not checked.

    Parameters
    ----------
    value : object
        Anything.

    Returns
    -------
    bool

    Examples
    --------
    >>> is_real(1), is_real(2.5), is_real(np.float32(1)), is_real(True), is_real("1")
    (True, True, True, False, False)
    """
    return isinstance(value, _REAL_TYPES) and not isinstance(value, bool)


def real_number(name: str, value: Any) -> float:
    """``value`` as a float, or TypeError naming ``name`` if it is not a real number
    (:func:`is_real`).

    Parameters
    ----------
    name : str
        What the value is (a parameter or argument name), for the message.
    value : object
        The value to check.

    Returns
    -------
    float

    Raises
    ------
    TypeError
        ``"NAME must be a real number, got TYPE: VALUE"``.

    Examples
    --------
    >>> real_number("c", 1)
    1.0
    >>> real_number("c", "0.08")
    Traceback (most recent call last):
    ...
    TypeError: c must be a real number, got str: '0.08'
    """
    if not is_real(value):
        raise TypeError(f"{name} must be a real number, got {type(value).__name__}: {value!r}")
    return float(value)


def parse_toml(text: str, where: str) -> dict[str, Any]:
    """The TOML document ``text``; ``where`` (a file name) prefixes the message of a
    malformed document.

    Parameters
    ----------
    text : str
        TOML source.
    where : str
        Where the text came from (a path), for the message.

    Returns
    -------
    dict
        The document.

    Raises
    ------
    ValueError
        ``"WHERE: malformed TOML: ..."`` (the parser's message, with line and column).

    Examples
    --------
    >>> parse_toml("c = 0.08", "mine.toml")
    {'c': 0.08}
    >>> parse_toml("c = ", "mine.toml")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    ValueError: mine.toml: malformed TOML: ...
    """
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise ValueError(f"{where}: malformed TOML: {e}") from None


def read_toml(path: str | Path, what: str) -> dict[str, Any]:
    """The TOML document in the file ``path``.

    Parameters
    ----------
    path : str or Path
        The file.
    what : str
        What the file is (``"factor file"``, ``"grid spec"``), for the message of a
        missing file.

    Returns
    -------
    dict
        The document.

    Raises
    ------
    ValueError
        ``"no such WHAT: PATH"``, or as :func:`parse_toml`.

    Examples
    --------
    >>> read_toml("no/such.toml", "grid spec")
    Traceback (most recent call last):
    ...
    ValueError: no such grid spec: no/such.toml
    """
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ValueError(f"no such {what}: {p}") from None
    return parse_toml(text, str(p))
