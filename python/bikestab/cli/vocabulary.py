"""The options every ``bikestab`` command spells the same way: ``--tyres`` (a Doria & Roa
level and, for ``simulate``, the force law), its deprecated alias ``--tyre``, ``--tyre-lag``
(``relaxation`` or ``none``: the no-lag tyre), and speed ranges that are only a range
(``start:stop``: a step is rejected, never ignored).

>>> parse_tyres("low,saturating")
('low', 'saturating')
>>> parse_tyres("linear")
(None, 'linear')
"""

from __future__ import annotations

import argparse
import sys
from typing import Any

from bikestab.errors import invalid

#: Tyre and compliance levels of the Doria & Roa (2017) table the options accept.
LEVELS = ("nominal", "low", "high")
#: Tyre force laws (``simulate`` only; eigenvalues are of the linear model): ``cubic`` is
#: the Calspan cubic cornering law with each tyre's ``C_alpha3``.
LAWS = ("linear", "saturating", "cubic")
#: Tyre lags of ``--tyre-lag``: first-order relaxation, or none (quasi-static tyres).
TYRE_LAGS = ("relaxation", "none")


def parse_tyres(text: str) -> tuple[str | None, str | None]:
    """The value of ``--tyres``: a level, a force law, or both, comma-separated.

    Parameters
    ----------
    text : str
        E.g. ``"low"``, ``"saturating"``, ``"high,saturating"``.

    Returns
    -------
    (str or None, str or None)
        The level (one of :data:`LEVELS`) and the law (one of :data:`LAWS`), None where
        not given.

    Raises
    ------
    InvalidParameterError
        On another word, or two levels or two laws.

    Examples
    --------
    >>> parse_tyres("high")
    ('high', None)
    >>> parse_tyres("soft")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    bikestab.InvalidParameterError: --tyres = 'soft': expected a level (nominal, low, high), a law ...
    """
    level = law = None
    allowed = (*LEVELS, *LAWS)
    for word in (w.strip() for w in str(text).split(",")):
        if word in LEVELS and level is None:
            level = word
        elif word in LAWS and law is None:
            law = word
        else:
            raise invalid("--tyres", text, allowed,
                          f"--tyres = {text!r}: expected a level ({', '.join(LEVELS)}), a law "
                          f"({', '.join(LAWS)}) or LEVEL,LAW")  # fmt: skip
    return level, law


class DeprecatedAlias(argparse.Action):
    """An old spelling of an option: stores into the new option's ``dest`` and says so in
    one line on stderr (``bikestab: warning: --tyre is deprecated: use --tyres``)."""

    def __init__(self, option_strings: list[str], dest: str, new: str = "", **kwargs: Any) -> None:
        self.new = new
        super().__init__(option_strings, dest, **kwargs)

    def __call__(self, parser: argparse.ArgumentParser, namespace: argparse.Namespace, values: Any,
                 option_string: str | None = None) -> None:  # fmt: skip
        print(f"bikestab: warning: {option_string} is deprecated: use {self.new}", file=sys.stderr)
        setattr(namespace, self.dest, values)  # argparse has applied ``type`` already


def _tyres_argument(text: str) -> tuple[str | None, str | None]:
    try:
        return parse_tyres(text)
    except ValueError as e:  # argparse shows an ArgumentTypeError's own message
        raise argparse.ArgumentTypeError(str(e)) from None


def tyre_options(p: argparse.ArgumentParser, laws: bool) -> None:
    """Add ``--tyres`` (and the deprecated ``--tyre LEVEL``) to ``p``.

    Parameters
    ----------
    p : argparse.ArgumentParser
        The command's parser.
    laws : bool
        Whether the command takes a force law too (``simulate``).

    Returns
    -------
    None

    Examples
    --------
    >>> p = argparse.ArgumentParser()
    >>> tyre_options(p, laws=False)
    >>> p.parse_args(["--tyres", "low"]).tyres
    ('low', None)
    """
    what = "LEVEL[,LAW]" if laws else "LEVEL"
    law = (f"; LAW: {' or '.join(LAWS)} (Magic-Formula saturation of the extended model's tyres, or the "
           "Calspan cubic cornering term C_alpha3 of the vehicle's tyres)") if laws else ""
    p.add_argument("--tyres", type=_tyres_argument, default=None, metavar=what,
                   help=f"LEVEL: both tyres at this Doria & Roa (2017) level, {', '.join(LEVELS)}{law} "
                   "(default: the vehicle's own tyres, linear)")  # fmt: skip
    p.add_argument("--tyre", dest="tyres", action=DeprecatedAlias, new="--tyres", type=_tyres_argument, metavar="LEVEL",
                   help="deprecated spelling of --tyres (default: none)")  # fmt: skip
    p.add_argument("--tyre-lag", choices=TYRE_LAGS, default=None,
                   help="lag of both tyres: relaxation (first-order, the relaxation lengths) or none (no-lag, "
                   "quasi-static tyres: the slip states are eliminated and speeds below 0.1 m/s are refused; "
                   "default: the vehicle's own)")  # fmt: skip


def speed_range(text: str, option: str = "--speeds") -> tuple[float, float]:
    """A speed range ``start:stop`` [m/s] for a command whose indexes integrate over it
    (no grid): a step is rejected, not ignored.

    Parameters
    ----------
    text : str
        ``"start:stop"``.
    option : str, default "--speeds"
        The option, for the message.

    Returns
    -------
    (float, float)
        ``(start, stop)``, ``start < stop``.

    Raises
    ------
    InvalidParameterError
        On a step, a single number or a range that is empty or not finite.

    Examples
    --------
    >>> speed_range("0:25")
    (0.0, 25.0)
    >>> speed_range("0:25:0.1")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    bikestab.InvalidParameterError: --speeds = '0:25:0.1': the indexes integrate adaptively ... give start:stop
    """
    import math

    parts = str(text).split(":")
    if len(parts) == 3:
        raise invalid(option, text, ("start:stop",),
                      f"{option} = {text!r}: the indexes integrate adaptively over the range, so a step "
                      "has no meaning here; give start:stop")  # fmt: skip
    try:
        lo, hi = (float(x) for x in parts) if len(parts) == 2 else (math.nan, math.nan)
    except ValueError:
        lo = hi = math.nan
    if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi):
        raise invalid(option, text, ("start:stop",),
                      f"{option} = {text!r}: expected a range start:stop in m/s with start < stop")  # fmt: skip
    return lo, hi


def parse_strict(text: str) -> bool | float:
    """The ``--strict`` option: how a parameter file's inertias that are not a rigid body's
    load (the ``strict=`` of :meth:`bikestab.Bicycle.from_file`).

    Parameters
    ----------
    text : str
        ``true`` (no triangle violation accepted), ``false`` (any, with a warning), or a
        number ``k > 0`` of standard uncertainties (the default is 3).

    Returns
    -------
    bool or float

    Raises
    ------
    argparse.ArgumentTypeError
        On anything else (argparse shows the message).

    Examples
    --------
    >>> parse_strict("false"), parse_strict("True"), parse_strict("5.3")
    (False, True, 5.3)
    """
    import math

    low = str(text).strip().lower()
    if low in ("true", "false"):
        return low == "true"
    try:
        k = float(low)
    except ValueError:
        k = math.nan
    if not (0 < k < math.inf):
        raise argparse.ArgumentTypeError(
            f"--strict = {text!r}: expected true, false or a number k > 0 of standard uncertainties"
        )
    return k


def strict_option(p: argparse.ArgumentParser) -> None:
    """Add ``--strict`` (:func:`parse_strict`) to ``p``, default 3 standard uncertainties."""
    p.add_argument("--strict", type=parse_strict, default=3.0, metavar="true|false|K",
                   help="inertias of a parameter file that violate a triangle inequality: K standard "
                        "uncertainties accepted, false: any (with a warning), true: none (default: 3.0)")  # fmt: skip
