"""Speed ranges: ``start:stop:step`` strings that include their stop value."""

from __future__ import annotations

import numpy as np

from bikestab.arguments import speeds_array
from bikestab.errors import invalid, shorten
from bikestab.limits import check_allocation
from bikestab.loading import is_real, real_number


def speed_range(start: float, stop: float, step: float) -> np.ndarray:
    """Speeds from ``start`` to ``stop`` inclusive in steps of ``step``.

    ``start + step * k`` for ``k = 0, 1, ...`` while ``<= stop`` (1e-9 relative slack),
    with ``stop`` itself appended (or snapped to) when the steps do not land on it.

    Parameters
    ----------
    start : float
        First speed [m/s], finite.
    stop : float
        Last speed [m/s], finite, ``>= start``; always included.
    step : float
        Spacing [m/s], finite, > 0.

    Returns
    -------
    ndarray of float, shape (n_speeds,)
        Increasing speeds [m/s].

    Raises
    ------
    ValueError
        On a value that is not finite, ``step <= 0``, ``stop < start`` or more speeds than
        fit in :data:`bikestab.limits.MAX_BYTES` (the message says how much they would
        need).

    Examples
    --------
    >>> speed_range(0, 1, 0.25).tolist()
    [0.0, 0.25, 0.5, 0.75, 1.0]
    >>> speed_range(0, 1, 0.3).round(12).tolist()
    [0.0, 0.3, 0.6, 0.9, 1.0]
    """
    names = ("start", "stop", "step")
    start, stop, step = (real_number(f"speed range {n}", x) for n, x in zip(names, (start, stop, step), strict=True))
    for name, value in (("start", start), ("stop", stop), ("step", step)):
        if not np.isfinite(value):
            field = f"speed range {name}"
            raise invalid(field, value, "must be finite", f"{field} = {value}: must be finite")
    if step <= 0:
        raise invalid("speed range step", step, "must be > 0", f"speed range step = {step}: must be > 0")
    if stop < start:
        raise invalid("speed range stop", stop, f"must be >= start = {start}",
                      f"speed range stop = {stop}: must be >= start = {start}")  # fmt: skip
    count = np.floor((stop - start) / step + 1e-9) + 1
    n = check_allocation("speeds", f"{start}:{stop}:{step}", count, 8, "speeds")
    v = start + step * np.arange(n)
    if abs(v[-1] - stop) <= 1e-9 * max(1.0, abs(stop)):
        v[-1] = stop
    elif v[-1] < stop:
        v = np.append(v, stop)
    return v


def parse_speeds(spec: str | float | np.ndarray) -> np.ndarray:
    """Parse a speed specification into an array of speeds.

    Parameters
    ----------
    spec : str, float or ndarray
        ``"start:stop:step"`` (stop included, see :func:`speed_range`), ``"start:stop"``
        (step 0.01), a single number, or an array of speeds [m/s].

    Returns
    -------
    ndarray of float, shape (n_speeds,)
        The speeds [m/s].

    Raises
    ------
    ValueError
        On a malformed string, a speed that is not finite or beyond 1e6 m/s, or a range of
        more speeds than fit in :data:`bikestab.limits.MAX_BYTES`.
    TypeError
        Anything else than a string, a real number or an array (e.g. a bool).

    Examples
    --------
    >>> parse_speeds("0:10:2.5").tolist()
    [0.0, 2.5, 5.0, 7.5, 10.0]
    """
    if isinstance(spec, np.ndarray):
        return _finite(speeds_array(spec.ravel()), spec)
    if is_real(spec):
        return _finite(speeds_array(spec), spec)
    if not isinstance(spec, str):
        raise TypeError(f"speeds must be a 'start:stop:step' string, a number or an array [m/s], got "
                        f"{type(spec).__name__}: {shorten(spec)}")  # fmt: skip
    parts = spec.split(":")
    try:
        nums = [float(p) for p in parts]
    except ValueError:
        raise _malformed(spec) from None
    if len(nums) == 1:
        return _finite(np.array(nums), spec)
    if len(nums) == 2:
        return speed_range(nums[0], nums[1], 0.01)
    if len(nums) == 3:
        return speed_range(*nums)
    raise _malformed(spec)


def _finite(v: np.ndarray, spec: object) -> np.ndarray:
    if not np.all(np.isfinite(v)):
        allowed = "every speed must be a finite number in m/s"
        raise invalid("speeds", spec, allowed, f"speeds {shorten(spec)}: {allowed}")
    return v


def _malformed(spec: str) -> ValueError:
    allowed = "expected 'start:stop:step' in m/s, e.g. 0:10:0.01"
    return invalid("speeds", spec, allowed, f"speeds {shorten(spec)}: {allowed}")
