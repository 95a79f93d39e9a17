"""Tables every face writes the same way: the eigenvalue CSV of ``bikestab eig --out``
(and the explorer's download) and the critical speeds of a model.

>>> import numpy as np
>>> print(eigen_table(np.array([1.0]), np.array([[-1 + 2j, -1 - 2j]])), end="")
v,re1,im1,re2,im2
1.0,-1,2,-1,-2
"""

from __future__ import annotations

from typing import Any

import numpy as np

from bikestab.extended import Extended
from bikestab.whipple import Whipple


def eigen_table(speeds: np.ndarray, ev: np.ndarray) -> str:
    """The eigenvalue CSV of ``bikestab eig --out`` (columns as in the reference files).

    Parameters
    ----------
    speeds : ndarray, shape (n_speeds,)
        Speeds [m/s].
    ev : ndarray of complex, shape (n_speeds, n)
        Eigenvalues [1/s], one row per speed.

    Returns
    -------
    str
        ``v, re1, im1, ..., reN, imN``, 17 significant digits.

    Examples
    --------
    >>> eigen_table(np.array([0.0]), np.array([[-2.0 + 0j]])).splitlines()
    ['v,re1,im1', '0.0,-2,0']
    """
    n = ev.shape[1]
    head = "v," + ",".join(f"re{k},im{k}" for k in range(1, n + 1))
    rows = [
        ",".join([repr(float(v))] + [f"{x:.17g}" for z in row for x in (z.real, z.imag)])
        for v, row in zip(speeds, ev, strict=True)
    ]
    return "\n".join([head, *rows]) + "\n"


def critical_speeds(model: Whipple | Extended, v_min: float, v_max: float, indexes: Any = None) -> dict[str, Any]:
    """The critical speeds every face reports on ``[v_min, v_max]`` [m/s]: ``weave_speed``
    (first speed where weave stabilises), ``capsize_speed`` (first where capsize
    destabilises), ``coalescence_speed`` (first where the weave pair is born from two real
    roots), NaN when absent, and ``events``, a list of ``(mode, speed, crossing)``.

    Whipple: the exact speeds of the characteristic quartic
    (:meth:`Whipple.critical_speeds`; the events' modes are ``weave``/``capsize``);
    extended models: the tracked, labelled speeds of the modes layer (``indexes.critical``
    of ``model.indexes(v_min, v_max)``; pass ``indexes`` to reuse one).

    Parameters
    ----------
    model : Whipple or Extended
        The model (from :meth:`bikestab.Vehicle.model`).
    v_min, v_max : float
        The speed range [m/s]; ``v_max <= v_min`` gives NaN and no events.
    indexes : Indexes or None, default None
        ``model.indexes(v_min, v_max)`` if already computed (extended models).

    Returns
    -------
    dict
        ``weave_speed``, ``capsize_speed``, ``coalescence_speed`` [m/s] and ``events``.

    Examples
    --------
    >>> from bikestab import Vehicle
    >>> c = critical_speeds(Vehicle.named("benchmark").model("whipple"), 0.0, 10.0)
    >>> round(c["weave_speed"], 9), round(c["capsize_speed"], 9), [m for m, _, _ in c["events"]]
    (4.292382536, 6.024262015, ['weave', 'weave', 'capsize'])
    """
    nan = float("nan")
    if not v_max > v_min:  # a single speed: no range to search
        return {"weave_speed": nan, "capsize_speed": nan, "coalescence_speed": nan, "events": []}
    if isinstance(model, Whipple):
        crit = model.critical_speeds(v_min, v_max)
        names = {"hopf": "weave", "real_crossings": "capsize", "coalescences": "weave"}
        events = [(names.get(e.kind, e.kind), e.speed, e.crossing) for e in crit.events]
        return {"weave_speed": crit.weave_speed, "capsize_speed": crit.capsize_speed,
                "coalescence_speed": crit.coalescence_speed, "events": events}  # fmt: skip
    ix = model.indexes(v_min, v_max) if indexes is None else indexes
    events = [(m, s, c) for m, s, c, _ in ix.critical]

    def first(mode: str, crossing: str) -> float:
        return next((s for m, s, c in events if m == mode and c == crossing), nan)

    return {"weave_speed": first("weave", "stabilises"), "capsize_speed": first("capsize", "destabilises"),
            "coalescence_speed": first("weave", "real_to_complex"), "events": events}  # fmt: skip


def critical_table(crit: dict[str, Any]) -> str:
    """The critical-speed CSV of ``bikestab eig --critical``.

    Parameters
    ----------
    crit : dict
        A result of :func:`critical_speeds`.

    Returns
    -------
    str
        ``mode,speed,crossing``, one row per event, speeds in full precision [m/s].

    Examples
    --------
    >>> critical_table({"events": [("weave", 4.5, "stabilises")]}).splitlines()
    ['mode,speed,crossing', 'weave,4.5,stabilises']
    """
    rows = [f"{m},{s!r},{c}" for m, s, c in crit["events"]]
    return "\n".join(["mode,speed,crossing", *rows]) + "\n"
