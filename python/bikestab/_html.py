"""Compact HTML tables for notebooks (``_repr_html_`` of Bicycle, Vehicle, Sweep, Indexes and
Response) and the matching one-line summaries of their ``__repr__``.

Each table shows a few scalars per row (names, units, ranges, counts, critical speeds),
never an array. Objects are read by their attributes; nothing here imports the classes, so
every module can import this one.
"""

from __future__ import annotations

import html
from collections.abc import Iterable, Sequence
from typing import Any

#: The benchmark parameters of each body, in table order (Meijaard et al. 2007, Table 1).
BICYCLE_ROWS: tuple[tuple[str, tuple[str, ...]], ...] = (
    ("geometry", ("w", "c", "lam", "g")),
    ("rear wheel R", ("rR", "mR", "IRxx", "IRyy")),
    ("rear frame B", ("xB", "zB", "mB", "IBxx", "IByy", "IBzz", "IBxz")),
    ("front frame H", ("xH", "zH", "mH", "IHxx", "IHyy", "IHzz", "IHxz")),
    ("front wheel F", ("rF", "mF", "IFxx", "IFyy")),
)


def table(title: str, rows: Iterable[tuple[str, str]]) -> str:
    """A two-column HTML table with a caption; every cell is escaped."""
    body = "".join(
        f"<tr><th style='text-align:left'>{html.escape(k)}</th><td style='text-align:left'>{html.escape(v)}</td></tr>"
        for k, v in rows
    )
    return f"<table><caption style='text-align:left'><b>{html.escape(title)}</b></caption>{body}</table>"


def _g(x: float | None, digits: int = 6) -> str:
    return "-" if x is None else f"{x:.{digits}g}"


def _speeds(v: Sequence[float]) -> str:
    return f"{len(v)} speeds, {min(v):g} to {max(v):g} m/s"


def bicycle_rows(bike: Any) -> list[tuple[str, str]]:
    """One row per body: ``name=value`` (``+/-u`` where the source gave an uncertainty)."""
    unc = bike.uncertainty

    def show(k: str) -> str:
        return f"{k}={bike[k]:.6g}" + (f"+/-{unc[k]:.2g}" if k in unc else "")

    rows = [(body, ", ".join(show(k) for k in names)) for body, names in BICYCLE_ROWS]
    if bike.triangle_tolerance:
        rows.append(("triangle tolerance", f"{bike.triangle_tolerance:.3g} kg m^2 (measurement error)"))
    return rows


def bicycle(bike: Any) -> str:
    """The HTML table of a :class:`~bikestab.Bicycle`."""
    return table(f"Bicycle {bike.name!r} (SI units, lam in rad)", bicycle_rows(bike))


def vehicle(v: Any) -> str:
    """The HTML table of a :class:`~bikestab.Vehicle`: its parts and where each came from."""
    k = v.compliance
    rows = [
        ("bicycle", f"{v.bike.name} ({v.sources.get('bike', '')})"),
        ("model kind", v.kind),
        ("front tyre", f"C_alpha={v.front_tyre.C_alpha:.4g} 1/rad, sigma_alpha={v.front_tyre.sigma_alpha:.4g} m"),
        ("rear tyre", f"C_alpha={v.rear_tyre.C_alpha:.4g} 1/rad, sigma_alpha={v.rear_tyre.sigma_alpha:.4g} m"),
        (
            "compliance",
            "none (rigid front)" if k is None else f"k_beta={k.k_beta:.4g} N m/rad, h_beta={k.h_beta:.4g} m",
        ),
        ("steering damper", f"c_delta={v.c_delta:.4g} N m s/rad"),
        ("saddle", "-" if v.saddle is None else f"x={v.saddle[0]:.4g} m, z={v.saddle[1]:.4g} m"),
        ("parts used", v.describe()),
    ]
    return table(f"Vehicle {v.bike.name!r}", rows)


def _events(events: dict[str, list[tuple[float, str]]]) -> str:
    return "; ".join(f"{m} {c} at {s:.6g} m/s" for m, ev in events.items() for s, c in ev) or "none"


def sweep_summary(s: Any) -> str:
    """The one-line ``__repr__`` of a :class:`~bikestab.modes.Sweep`."""
    return f"Sweep({_speeds(s.speeds)}, modes {', '.join(s.mode_curves)}, critical: {_events(s.critical_speeds)})"


def sweep(s: Any) -> str:
    """The HTML table of a :class:`~bikestab.modes.Sweep`."""
    rows = [
        ("speeds", _speeds(s.speeds)),
        ("states", str(s.eigenvalues.shape[1])),
        (
            "modes",
            ", ".join(
                f"{m} ({s.mode_labels[m]}, {len(c)} curve{'s' * (len(c) > 1)})" for m, c in s.mode_curves.items()
            ),
        ),
        ("critical speeds", _events(s.critical_speeds)),
        ("coalescences", _events(s.coalescences)),
        ("eigenvalue solves", str(s.n_solves)),
    ]
    return table("Sweep (eigenvalues tracked over speed)", rows)


def _intervals(ix: Any) -> str:
    return ", ".join(f"[{a:.6g}, {b:.6g}]" for a, b in ix.self_stable_intervals) or "none"


def indexes_summary(ix: Any) -> str:
    """The one-line ``__repr__`` of a :class:`~bikestab.modes.Indexes`."""
    return (
        f"Indexes({ix.v_min:g} to {ix.v_max:g} m/s, self-stable {_intervals(ix)} m/s, "
        f"weave_area={_g(ix.weave_area)}, capsize_area={_g(ix.capsize_area)}, wobble_area={_g(ix.wobble_area)}, "
        f"self_stability_area={_g(ix.self_stability_area)})"
    )


def indexes(ix: Any) -> str:
    """The HTML table of a :class:`~bikestab.modes.Indexes`."""

    def unstable(flag: bool | None) -> str:
        return "" if flag is None else (" (unstable somewhere)" if flag else " (stable throughout)")

    rows = [
        ("speed range", f"{ix.v_min:g} to {ix.v_max:g} m/s"),
        ("self-stable", f"{_intervals(ix)} m/s (total {ix.self_stability_range:.6g} m/s)"),
        ("self-stability area", f"{ix.self_stability_area:.6g} 1/s m/s"),
        ("weave area", _g(ix.weave_area) + unstable(ix.weave_unstable)),
        ("capsize area", _g(ix.capsize_area) + unstable(ix.capsize_unstable)),
        ("wobble area", _g(ix.wobble_area) + unstable(ix.wobble_unstable)),
        ("critical speeds", "; ".join(f"{m} {c} at {s:.6g} m/s" for m, s, c, _ in ix.critical) or "none"),
        ("solves, tolerance", f"{ix.n_solves}, {ix.tolerance:.2g}"),
    ]
    return table("Stability indexes", rows)


def response(r: Any) -> str:
    """The HTML table of a :class:`~bikestab.sim.Response`: setup and peak of each state."""
    f = r.frame
    peaks = ", ".join(f"{s}={abs(f[s]).max():.4g}" for s in r.state_names if s in f)
    rows = [
        ("samples", f"{len(f)}, t = {f.index[0]:g} to {f.index[-1]:g} s"),
        ("disturbance", f"{r.disturbance.kind} on {r.disturbance.input}"),
        ("tyres", r.tyres),
        ("states", ", ".join(r.state_names)),
        ("peak |state|", peaks),
        ("integrator", ", ".join(f"{k}={v}" for k, v in r.info.items())),
    ]
    return table(f"Response{': ' + r.title if r.title else ''}", rows)
