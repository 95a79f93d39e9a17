"""Which model reproduces Calspan (issue 17, item 5): the standard Electra-Glide at 70, 80 and
87 mph, hands off, rigid front, with the tyre relaxation model or the no-lag tyre, each with
and without aerodynamics and load transfer, against what the Calspan study reports (Roland
1973, ``bikestab/data/calspan/electra_glide.toml``).

For each configuration (:data:`CONFIGURATIONS`) and speed: the weave eigenvalue (mode
tracking, :func:`~bikestab.studies.calspan_variations.weave_eigen`: real part, frequency,
T1/2 or T2, the weave onset speed) and the response to the standard saddle pulse (one cycle
of a 2 Hz, 100 lbf lateral force at the saddle) with linear tyres and with the data sheet's
cubic cornering term (:func:`~bikestab.studies.calspan_variations.evaluate`, the measurement
of the variation study).

The bundled vehicle is the relaxation model without aerodynamics (its results are those of
the rest of the motorcycle study); :func:`configure` builds the others from it:
``veh.with_tyre(veh.front_tyre.no_lag(), veh.rear_tyre.no_lag())`` and
``veh.with_aero(calspan.electra_glide_aero())`` (assumptions A13-A15).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

import pandas as pd

from bikestab import calspan
from bikestab.aero import Aero
from bikestab.studies.calspan_variations import evaluate
from bikestab.studies.calspan_variations_spec import vehicle_from_sheet
from bikestab.studies.motorcycle import CALSPAN, MARKS_MPH, MPH
from bikestab.vehicle import Vehicle

__all__ = ["CONFIGURATIONS", "LABELS", "configure", "builder", "compare", "summary", "write"]

#: Configuration name -> ``(no-lag tyres, aerodynamics)``.
CONFIGURATIONS: dict[str, tuple[bool, bool]] = {
    "relaxation": (False, False),
    "relaxation + aero": (False, True),
    "no lag": (True, False),
    "no lag + aero": (True, True),
}
#: Configuration name -> how a figure title says it.
LABELS: dict[str, str] = {
    "relaxation": "relaxation tyres, no aerodynamics",
    "relaxation + aero": "relaxation tyres, aerodynamics",
    "no lag": "no-lag tyres, no aerodynamics",
    "no lag + aero": "no-lag tyres, aerodynamics",
}
#: The time-domain tyre laws of the comparison (``tyres`` of :func:`bikestab.sim.simulate`).
LAWS: tuple[str, ...] = ("linear", "cubic")


def configure(veh: Vehicle, name: str) -> Vehicle:
    """The vehicle of one configuration of :data:`CONFIGURATIONS`.

    Parameters
    ----------
    veh : Vehicle
        The bundled (relaxation, no aerodynamics) vehicle.
    name : str
        A key of :data:`CONFIGURATIONS`.

    Returns
    -------
    Vehicle
        ``veh`` with no-lag tyres and/or the data sheet's aerodynamics.

    Raises
    ------
    ValueError
        ``name`` is not a configuration.

    Examples
    --------
    >>> v = configure(Vehicle.named("electra_glide"), "no lag + aero")
    >>> v.front_tyre.lag, v.aero is not None
    ('none', True)
    """
    if name not in CONFIGURATIONS:
        raise ValueError(f"configuration = {name!r}: allowed {', '.join(map(repr, CONFIGURATIONS))}")
    no_lag, aero = CONFIGURATIONS[name]
    if no_lag:
        veh = veh.with_tyre(veh.front_tyre.no_lag(), veh.rear_tyre.no_lag(), "from the data sheet, no lag")
    if aero:
        veh = veh.with_aero(calspan.electra_glide_aero(), "from the data sheet (A13-A15)")
    return veh


def builder(name: str) -> Callable[[Mapping[str, Any]], Vehicle]:
    """A data sheet -> vehicle conversion of one configuration, for the variation study.

    The sheet is converted as the bundled vehicle is
    (:func:`~bikestab.studies.calspan_variations_spec.vehicle_from_sheet`), then given no-lag
    tyres and/or the aerodynamics of *that* sheet (:func:`bikestab.calspan.convert_aero`,
    A13-A15), so that the frontal and windshield area variations change the model.

    Parameters
    ----------
    name : str
        A key of :data:`CONFIGURATIONS`.

    Returns
    -------
    callable
        ``build(sheet) -> Vehicle``, the ``build`` argument of
        :func:`bikestab.studies.calspan_variations.run`.

    Raises
    ------
    ValueError
        ``name`` is not a configuration.

    Examples
    --------
    >>> sheet = calspan.load_sheet()
    >>> big = builder("no lag + aero")({**sheet, "windshield_area_in2": 600.0})
    >>> round(big.aero.windshield_cd_area / builder("no lag + aero")(sheet).aero.windshield_cd_area, 6)
    1.2
    """
    if name not in CONFIGURATIONS:
        raise ValueError(f"configuration = {name!r}: allowed {', '.join(map(repr, CONFIGURATIONS))}")
    no_lag, aero = CONFIGURATIONS[name]

    def build(sheet: Mapping[str, Any]) -> Vehicle:
        veh = vehicle_from_sheet(sheet)
        if no_lag:
            veh = veh.with_tyre(veh.front_tyre.no_lag(), veh.rear_tyre.no_lag(), "from the data sheet, no lag")
        if aero:
            plain = {k: x for k, x in sheet.items() if not k.endswith("_cornering_coefficient_per_deg")}
            veh = veh.with_aero(Aero.from_dict(calspan.convert_aero(plain)), "from the data sheet (A13-A15)")
        return veh

    return build


def compare(
    veh: Vehicle | None = None,
    configurations: Sequence[str] = tuple(CONFIGURATIONS),
    speeds_mph: Sequence[float] = MARKS_MPH,
    laws: Sequence[str] | Mapping[str, Mapping[str, Any]] = LAWS,
) -> pd.DataFrame:
    """The weave of each configuration at each speed, beside Calspan's.

    Parameters
    ----------
    veh : Vehicle or None, default None
        The base vehicle; None: the bundled ``electra_glide``.
    configurations : sequence of str, default every key of :data:`CONFIGURATIONS`
        The configurations compared.
    speeds_mph : sequence of float, default :data:`~bikestab.studies.motorcycle.MARKS_MPH`
        Speeds [mph].
    laws : sequence of str or mapping, default :data:`LAWS`
        Time-domain tyre laws (each with extra :func:`bikestab.sim.simulate` keywords).

    Returns
    -------
    pandas.DataFrame
        One row per configuration and speed: ``configuration``, ``v_mph``, ``v_m_per_s``, the
        columns of :func:`~bikestab.studies.calspan_variations.evaluate` (``eig_*`` [1/s, Hz,
        s], ``weave_onset_mph``, ``LAW_*``), ``direction`` (``convergent`` or ``divergent``,
        from the eigenvalue), ``calspan_real_1_per_s`` (ln 2 / T, NaN where Calspan gives
        none) and ``calspan_note``.

    Examples
    --------
    >>> df = compare(configurations=["no lag"], speeds_mph=[70.0], laws=["linear"])
    >>> r = df.iloc[0]
    >>> r["direction"], round(float(r["eig_real_1_per_s"]), 3), round(float(r["weave_onset_mph"]), 1)
    ('convergent', -0.25, 79.0)
    """
    base = veh if veh is not None else Vehicle.named("electra_glide")
    law_kw = dict(laws) if isinstance(laws, Mapping) else {law: {} for law in laws}
    rows = []
    for name in configurations:
        v_conf = configure(base, name)
        for mph in speeds_mph:
            v = float(mph) * MPH
            row = evaluate(v_conf, v, law_kw)
            ref = CALSPAN.get(float(mph), {})
            real = ref.get("real")
            rows.append({"configuration": name, "v_mph": float(mph), "v_m_per_s": v, **row,
                         "direction": "divergent" if row["eig_real_1_per_s"] > 0 else "convergent",
                         "calspan_real_1_per_s": math.nan if real is None else float(real),
                         "calspan_note": ref.get("note", "")})  # fmt: skip
    return pd.DataFrame(rows)


def write(out: str | Path, df: pd.DataFrame | None = None) -> Path:
    """Write :func:`compare`'s table as ``calspan_models.csv`` in ``out``.

    Parameters
    ----------
    out : str or pathlib.Path
        Output directory (created if missing).
    df : pandas.DataFrame or None, default None
        The table; None: :func:`compare` with its defaults.

    Returns
    -------
    pathlib.Path
        The CSV file.

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     write(tmp, compare(configurations=["no lag"], speeds_mph=[80.0], laws=["linear"])).name
    'calspan_models.csv'
    """
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    path = out / "calspan_models.csv"
    (compare() if df is None else df).to_csv(path, index=False)
    return path


def summary(df: pd.DataFrame) -> str:
    """A few lines: each configuration's weave at each speed and its onset, and Calspan's.

    Parameters
    ----------
    df : pandas.DataFrame
        :func:`compare`'s table.

    Returns
    -------
    str

    Examples
    --------
    >>> print(summary(compare(configurations=["no lag"], speeds_mph=[70.0], laws=["linear"])))
    weave by model (eigenvalue; Calspan: convergent at 70, T1/2 21.3 s at 80, T2 28.2 s at 87 mph):
      no lag: 70 mph Re -0.250 1/s (T1/2 2.8 s); onset 79.0 mph
    """
    lines = ["weave by model (eigenvalue; Calspan: convergent at 70, T1/2 21.3 s at 80, T2 28.2 s at 87 mph):"]
    for name, g in df.groupby("configuration", sort=False):
        parts = []
        for _, r in g.iterrows():
            t = f"T1/2 {r['eig_t_half_s']:.1f} s" if r["eig_real_1_per_s"] < 0 else f"T2 {r['eig_t_double_s']:.1f} s"
            parts.append(f"{r['v_mph']:g} mph Re {r['eig_real_1_per_s']:+.3f} 1/s ({t})")
        lines.append(f"  {name}: {', '.join(parts)}; onset {g['weave_onset_mph'].iloc[0]:.1f} mph")
    return "\n".join(lines)
