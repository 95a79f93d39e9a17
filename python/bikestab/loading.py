"""What every reader of files and arguments in the package shares, written once.

- :data:`tomllib`: the standard library's TOML parser (the package needs Python 3.11+);
- :func:`parse_toml` and :func:`read_toml`: a TOML document, or a ValueError that names the
  file (``PATH: malformed TOML: ...``, ``no such WHAT: PATH``);
- :func:`is_real` and :func:`real_number`: the check that a value (read from a file or
  passed by a caller) is a real number: an ``int``, ``float`` or NumPy scalar of either,
  not a ``bool`` (which Python counts as an ``int``) and not a string.
- :func:`parse_real`: a number written as text (a ``*Benchmark.txt`` value): a decimal
  literal as TOML and YAML 1.2 write them (``85``, ``-0.5``, ``8.5e1``, ``.5E-3``), nothing
  else (no ``1_0``, ``0x10``, ``garbage``, trailing text).
- :func:`load_yaml`: a YAML document with PyYAML's safe loader, except that every plain
  scalar that is a decimal literal (:func:`parse_real`) is a number, as YAML 1.2 says
  (PyYAML follows YAML 1.1, which reads ``8.5e1`` and ``1e3`` as strings), and nesting
  deeper than 100 levels is refused.

A leaf: it imports nothing from ``bikestab``, so every module can use it.
"""

from __future__ import annotations

import re
import tomllib
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["is_real", "load_yaml", "parse_real", "parse_toml", "read_text", "read_toml", "real_number", "tomllib"]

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
    ValueError
        An ``int`` beyond the float range (``10**400``).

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
        raise TypeError(f"{name} must be a real number, got {type(value).__name__}: {_short(value)}")
    try:
        return float(value)
    except OverflowError:  # an int beyond the float range (1e308)
        raise ValueError(f"{name} = {_short(value)}: must be a finite number (|x| < 1.8e308)") from None


def _short(value: Any, limit: int = 60) -> str:
    # as bikestab.errors.shorten (which this leaf cannot import)
    if isinstance(value, int) and value.bit_length() > 200:  # repr of a huge int is slow or refused
        return f"<int of about {int(value.bit_length() * 0.30103)} digits>"
    text = repr(value)
    return text if len(text) <= limit else text[: limit - 3] + "..."


#: A decimal literal (YAML 1.2 core schema float/int, TOML without underscores).
DECIMAL = re.compile(r"^[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?$")


def parse_real(text: str, name: str) -> float:
    """The number written as the decimal literal ``text``, or ValueError naming ``name``.

    Parameters
    ----------
    text : str
        E.g. ``"85"``, ``"-0.5"``, ``"8.5e1"`` (surrounding blanks are ignored).
    name : str
        What the value is, for the message.

    Returns
    -------
    float

    Raises
    ------
    ValueError
        ``"NAME = 'TEXT': not a decimal number"``.

    Examples
    --------
    >>> parse_real(" 8.5e1 ", "w"), parse_real(".5", "w")
    (85.0, 0.5)
    >>> parse_real("1_0", "w")
    Traceback (most recent call last):
    ...
    ValueError: w = '1_0': not a decimal number (e.g. 0.08, -1.5e-3)
    """
    t = text.strip()
    if not DECIMAL.match(t):
        raise ValueError(f"{name} = {_short(text)}: not a decimal number (e.g. 0.08, -1.5e-3)")
    return float(t)


#: Deepest nesting :func:`load_yaml` reads.
MAX_YAML_DEPTH = 100


def load_yaml(text: str, where: str) -> Any:
    """The YAML document ``text`` (safe loader, YAML 1.2 numbers); ``where`` (a file name)
    prefixes the message of a malformed document.

    Parameters
    ----------
    text : str
        YAML source.
    where : str
        Where the text came from, for the message.

    Returns
    -------
    Any
        The document.

    Raises
    ------
    ValueError
        ``"WHERE: malformed YAML: ..."``, or nesting deeper than 100 levels.

    Examples
    --------
    >>> load_yaml("w: 8.5e1", "bike.yml")
    {'w': 85.0}
    >>> load_yaml("[" * 200, "bike.yml")
    Traceback (most recent call last):
    ...
    ValueError: bike.yml: malformed YAML: nested deeper than 100 levels
    """
    import yaml

    class Loader(yaml.SafeLoader):
        pass

    def number(loader: Any, node: Any) -> float:
        value = loader.construct_scalar(node)
        if DECIMAL.match(value):
            return float(value)
        return yaml.SafeLoader.construct_yaml_float(loader, node)  # .inf, .nan, 1_000.5

    Loader.add_implicit_resolver("tag:yaml.org,2002:float", DECIMAL, list("-+0123456789."))
    Loader.add_constructor("tag:yaml.org,2002:float", number)
    depth = 0
    for ch in text:  # a cheap bound on the depth before the (recursive) composer runs
        if ch in "[{":
            depth += 1
            if depth > MAX_YAML_DEPTH:
                raise ValueError(f"{where}: malformed YAML: nested deeper than {MAX_YAML_DEPTH} levels")
        elif ch in "]}":
            depth = max(depth - 1, 0)
    try:
        return yaml.load(text, Loader=Loader)  # noqa: S506 (a SafeLoader subclass)
    except RecursionError:
        raise ValueError(f"{where}: malformed YAML: nested too deeply") from None
    except yaml.YAMLError as e:  # PyYAML's messages span lines: one line, shortened
        raise ValueError(f"{where}: malformed YAML: {' '.join(str(e).split())[:160]}") from None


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
    return parse_toml(read_text(p, what), str(p))


def read_text(path: str | Path, what: str) -> str:
    """The UTF-8 text of the file ``path``, or a ValueError naming the file and what it is.

    Parameters
    ----------
    path : str or Path
        The file.
    what : str
        What the file is (``"bicycle file"``), for the message.

    Returns
    -------
    str

    Raises
    ------
    ValueError
        ``"no such WHAT: PATH"``, ``"PATH: not UTF-8 text ..."`` or ``"cannot read WHAT
        PATH: REASON"`` (a directory, a path too long, no permission).

    Examples
    --------
    >>> read_text("x" * 5000, "bicycle file")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    ValueError: cannot read bicycle file ...xxxx: File name too long
    """
    p = Path(path)
    name = str(p) if len(str(p)) <= 80 else "..." + str(p)[-77:]  # the end names the file
    try:
        return p.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ValueError(f"no such {what}: {p}") from None
    except UnicodeDecodeError as e:
        raise ValueError(f"{name}: not UTF-8 text (byte {e.start}: {e.reason}); save the {what} as UTF-8") from None
    except OSError as e:
        raise ValueError(f"cannot read {what} {name}: {e.strerror or e}") from None
