"""Batched evaluation of stability indexes for many parameter sets (the engine of grids
and factorial studies). Each call is one Rust call, parallel over its parameter sets."""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from bikestab import _core
from bikestab.arguments import speed_value, threads_value
from bikestab.bicycle import PARAMETER_NAMES, Bicycle
from bikestab.kinds import check_kind
from bikestab.tyres import COMPLIANCE_NAMES, TYRE_NAMES


def parameter_arrays(
    model: str,
    bike: Mapping[str, float],
    front: Mapping[str, float],
    rear: Mapping[str, float],
    compliance: Mapping[str, float],
    c_delta: float,
    overrides: Mapping[str, np.ndarray],
    n: int,
    sigma_gamma_follows: bool | tuple[bool, bool] = True,
    aero: Mapping[str, float] | None = None,
    rider_lean: Mapping[str, float] | None = None,
    triangle_tolerance: float = 0.0,
) -> dict[str, np.ndarray | None]:
    """Stacked arguments of :func:`evaluate_points` for ``n`` parameter sets.

    The base values (bicycle, ``front`` and ``rear`` tyre, compliance, damper) fill every
    row; every parameter named in ``overrides`` is replaced by its array (a tyre parameter
    on both tyres). When ``sigma_alpha`` varies and ``sigma_gamma`` does not,
    ``sigma_gamma = 0.1 sigma_alpha`` (DESIGN.md) on each tyre whose
    ``sigma_gamma_follows`` (one flag, or ``(front, rear)``).

    Parameters
    ----------
    model : {"whipple", "extended", "rigid"}
        Model kind (:mod:`bikestab.kinds`); the compliance table is built only for
        ``"extended"``.
    bike : Mapping[str, float]
        Benchmark parameters by name (:data:`bikestab.bicycle.PARAMETER_NAMES`, SI units:
        [m], [kg], [kg m^2], [rad], g [m/s^2]), e.g. ``Bicycle.to_dict()``.
    front, rear : Mapping[str, float]
        Front and rear tyre parameters by name (:data:`bikestab.tyres.TYRE_NAMES`:
        ``C_alpha``, ``C_gamma`` [1/rad], ``C_Malpha``, ``C_Mgamma``, ``C_Mx`` [m/rad, m],
        ``sigma_alpha``, ``sigma_gamma`` [m]), e.g. ``Tyre.to_dict()``.
    compliance : Mapping[str, float]
        Frame compliance by name (``k_beta`` [N m/rad], ``c_beta`` [N m s/rad],
        ``h_beta`` [m]); read only for ``"extended"`` (may be ``{}`` otherwise).
    c_delta : float
        Steering damper [N m s/rad], used unless ``"c_delta"`` is in ``overrides``.
    overrides : Mapping[str, numpy.ndarray]
        Parameter name -> array of shape ``(n,)`` (any bicycle, tyre or compliance name,
        ``"c_delta"``, or ``"rider_lean.<name>"`` of a value of ``rider_lean``), in the
        units above.
    n : int
        Number of parameter sets (rows).
    sigma_gamma_follows : bool or tuple of (bool, bool), default True
        Whether ``sigma_gamma`` follows a varied ``sigma_alpha`` (both tyres, or
        ``(front, rear)``).
    aero : Mapping[str, float] or None, default None
        Aerodynamics of every set by name (:data:`bikestab.aero.AERO_NAMES`, SI units), e.g.
        ``Aero.to_dict()``; None: none. Read by the tyre models only.
    rider_lean : Mapping[str, float] or None, default None
        The rider's lean hinge of every set by name
        (:data:`bikestab.rider_lean.RIDER_LEAN_NAMES`, SI units), e.g. ``RiderLean.to_dict()``;
        None: a rigid rider. Read by the tyre models only.
    triangle_tolerance : float, default 0.0
        The excess over a triangle inequality the inertias may have [kg m^2]
        (:attr:`bikestab.Bicycle.triangle_tolerance` of a bicycle loaded with ``strict``
        other than True; ``inf``: any); nonzero adds it as a last column of ``bikes``.

    Returns
    -------
    dict of str to numpy.ndarray or None
        ``bikes`` ``(n, 26)`` (``(n, 27)`` with a nonzero ``triangle_tolerance``), ``front``
        and ``rear`` ``(n, 7)``, ``compliance``
        ``(n, 3)`` (``None`` unless ``model == "extended"``) and ``c_delta`` ``(n,)``,
        columns in the order of the name lists, and ``lags``, the ``(front, rear)`` tyre
        lag of every set (``"relaxation"`` or ``"none"``, from the tyres' ``lag``): the
        keyword arguments of :func:`evaluate_points`, with ``aero`` ``(1, 9)`` and ``rider``
        ``(1, 10)``, or None.

    Raises
    ------
    InvalidParameterError
        ``model`` is not a model kind.

    Examples
    --------
    >>> import numpy as np
    >>> from bikestab import Vehicle
    >>> veh = Vehicle.named("benchmark")
    >>> a = parameter_arrays("whipple", veh.bike.to_dict(), veh.front_tyre.to_dict(),
    ...                      veh.rear_tyre.to_dict(), {}, 0.0, {"c": np.array([0.06, 0.08, 0.10])}, 3)
    >>> a["bikes"].shape, a["front"].shape, a["compliance"]
    ((3, 26), (3, 7), None)
    >>> a = parameter_arrays("extended", veh.bike.to_dict(), veh.front_tyre.to_dict(),
    ...                      veh.rear_tyre.to_dict(), veh.compliance.to_dict(), 0.0,
    ...                      {"sigma_alpha": np.array([0.1, 0.2])}, 2)
    >>> a["front"][:, 5:].round(4).tolist()  # sigma_alpha, sigma_gamma [m]
    [[0.1, 0.01], [0.2, 0.02]]
    """
    check_kind(model, "model")

    def table(names: Sequence[str], base: Mapping[str, float], absent: tuple[str, ...] = ()) -> np.ndarray:
        out = np.empty((n, len(names)))
        for j, name in enumerate(names):
            out[:, j] = overrides[name] if name in overrides else base.get(name, np.nan) if name in absent \
                else base[name]  # fmt: skip
        return out

    follows = (sigma_gamma_follows, sigma_gamma_follows) if isinstance(sigma_gamma_follows, bool) \
        else sigma_gamma_follows  # fmt: skip
    tyres = []
    for base, follow in zip((front, rear), follows, strict=True):
        # a no-lag tyre has no relaxation lengths (NaN: the core does not read them)
        t = table(TYRE_NAMES, base, ("sigma_alpha", "sigma_gamma") if base.get("lag") == "none" else ())
        if follow and "sigma_alpha" in overrides and "sigma_gamma" not in overrides:
            t[:, TYRE_NAMES.index("sigma_gamma")] = 0.1 * t[:, TYRE_NAMES.index("sigma_alpha")]
        tyres.append(t)
    c = overrides["c_delta"] if "c_delta" in overrides else np.full(n, float(c_delta))
    return {
        "bikes": _with_tolerance(table(PARAMETER_NAMES, bike), triangle_tolerance),
        "front": tyres[0],
        "rear": tyres[1],
        "compliance": table(COMPLIANCE_NAMES, compliance) if model == "extended" else None,
        "c_delta": np.ascontiguousarray(c, dtype=float),
        "lags": (str(front.get("lag", "relaxation")), str(rear.get("lag", "relaxation"))),
        "aero": None if aero is None or model == "whipple" else _aero_row(aero),
        "rider": None if rider_lean is None or model == "whipple" else _rider_rows(rider_lean, overrides, n),
    }


#: The key of a base bicycle's triangle tolerance in the ``extra`` of a grid's or a
#: sample's specification (:func:`tolerance_setting`).
TOLERANCE_KEY = "triangle_tolerance"


def tolerance_setting(bike: Bicycle) -> dict[str, float]:
    """What a grid or sample specification records of its base bicycle's inertia rule.

    Parameters
    ----------
    bike : Bicycle
        The base bicycle.

    Returns
    -------
    dict of str to float
        ``{TOLERANCE_KEY: bike.triangle_tolerance}`` [kg m^2] when the bicycle was loaded
        accepting inertias that are no rigid body's, else empty (so the specification of a
        rigid-body bicycle, and the digest that identifies its checkpoint, are unchanged).

    Examples
    --------
    >>> from bikestab import Bicycle
    >>> tolerance_setting(Bicycle.benchmark())
    {}
    """
    return {TOLERANCE_KEY: bike.triangle_tolerance} if bike.triangle_tolerance else {}


def recorded_tolerance(extra: Sequence[tuple[str, object]]) -> float:
    """The triangle tolerance a specification's ``extra`` records (:func:`tolerance_setting`).

    Parameters
    ----------
    extra : sequence of (str, object)
        The ``extra`` of a ``GridSpec`` or ``SampleSpec``.

    Returns
    -------
    float
        The tolerance [kg m^2], 0.0 where none is recorded (a rigid-body bicycle).

    Examples
    --------
    >>> recorded_tolerance(()), recorded_tolerance((("triangle_tolerance", 0.5),))
    (0.0, 0.5)
    """
    return float(dict(extra).get(TOLERANCE_KEY, 0.0))


def _with_tolerance(bikes: np.ndarray, tolerance: float) -> np.ndarray:
    """``bikes`` with the triangle tolerance as a last column (the core's ``(n, 27)`` form), if nonzero."""
    if tolerance == 0.0:
        return bikes
    return np.hstack([bikes, np.full((len(bikes), 1), float(tolerance))])


def _aero_row(aero: Mapping[str, float]) -> np.ndarray:
    """The one ``(1, 9)`` row of an aerodynamics mapping, in the order of ``AERO_NAMES``."""
    from bikestab.aero import AERO_NAMES, Aero

    return Aero.from_dict(aero).values.reshape(1, len(AERO_NAMES))


def _rider_rows(rider_lean: Mapping[str, float], overrides: Mapping[str, np.ndarray], n: int) -> np.ndarray:
    """The ``(1, 10)`` row of a rider-lean mapping, in the order of ``RIDER_LEAN_NAMES``, or
    ``(n, 10)`` rows when ``overrides`` vary some of its values (keys ``rider_lean.<name>``;
    the core checks every row)."""
    from bikestab.rider_lean import RIDER_LEAN_NAMES, RiderLean

    base = RiderLean.from_dict(rider_lean).values.reshape(1, len(RIDER_LEAN_NAMES))
    varied = {k.split(".", 1)[1]: v for k, v in overrides.items() if k.startswith("rider_lean.")}
    if not varied:
        return base
    rows = np.repeat(base, n, axis=0)
    for name, values in varied.items():
        rows[:, RIDER_LEAN_NAMES.index(name)] = values
    return rows


def evaluate_points(
    model: str,
    bikes: np.ndarray,
    front: np.ndarray,
    rear: np.ndarray,
    compliance: np.ndarray | None,
    c_delta: np.ndarray,
    v_min: float,
    v_max: float,
    rtol: float = 1e-8,
    threads: int | None = None,
    full: bool = False,
    strict: bool = True,
    lags: tuple[str, str] | None = None,
    aero: np.ndarray | None = None,
    rider: np.ndarray | None = None,
) -> dict[str, np.ndarray]:
    """Indexes and critical speeds of every parameter set (rows of the arrays).

    One Rust call, parallel over the rows. For the Whipple model (Meijaard et al. 2007,
    doi:10.1098/rspa.2007.1857) the default is the exact summary from the characteristic
    quartic (critical speeds and self-stable intervals, no areas); ``full=True`` computes
    every index by the modes layer as for the other models (Doria & Roa 2017,
    doi:10.1080/00423114.2017.1403032): areas, tolerance, solve count, and the critical
    speeds as ``event_*`` arrays.

    Parameters
    ----------
    model : {"whipple", "extended", "rigid"}
        ``"whipple"`` (bicycle parameters only), ``"extended"`` (tyres, compliance and
        damper) or ``"rigid"`` (extended with a rigid front).
    bikes : numpy.ndarray
        Benchmark parameters, shape ``(n, 26)``, columns in the order of
        :data:`bikestab.bicycle.PARAMETER_NAMES` (SI units).
    front, rear : numpy.ndarray
        Tyre parameters, shape ``(n, 7)``, columns of :data:`bikestab.tyres.TYRE_NAMES`;
        not read by the Whipple model.
    compliance : numpy.ndarray or None
        Compliance ``(n, 3)`` (``k_beta`` [N m/rad], ``c_beta`` [N m s/rad], ``h_beta``
        [m]) for ``"extended"``, else ``None``.
    c_delta : numpy.ndarray
        Steering damper [N m s/rad], shape ``(n,)``.
    v_min, v_max : float
        Speed range searched [m/s].
    rtol : float, default 1e-8
        Relative tolerance of the indexes (modes layer only).
    threads : int or None, default None
        Worker threads; ``None`` uses the default pool (results do not depend on it).
    full : bool, default False
        Whipple model: every index by the modes layer instead of the quartic summary.
    strict : bool, default True
        Raise if any parameter set failed; otherwise its row is NaN with the message in
        ``error``.
    lags : tuple of (str, str) or None, default None
        ``(front, rear)`` tyre lag of every set, ``"relaxation"`` or ``"none"`` (no-lag
        tyres: ``v_min`` must be at least :data:`bikestab.tyres.NO_LAG_MIN_SPEED`); None:
        both relaxation. Not read by the Whipple model.
    aero : numpy.ndarray or None, default None
        Aerodynamics, shape ``(1, 9)`` (every set) or ``(n, 9)``, columns of
        :data:`bikestab.aero.AERO_NAMES`; None: none. Not read by the Whipple model.
    rider : numpy.ndarray or None, default None
        The rider's lean hinge, shape ``(1, 10)`` (every set) or ``(n, 10)``, columns of
        :data:`bikestab.rider_lean.RIDER_LEAN_NAMES`; None: a rigid rider. Not read by the
        Whipple model.

    Returns
    -------
    dict of str to numpy.ndarray
        1-D arrays of length ``n`` keyed by field name. Whipple summary:
        ``weave_speed``, ``capsize_speed``, ``self_stable_start``, ``self_stable_end``,
        ``self_stability_range`` [m/s] and ``n_intervals``. Modes layer: ``weave_speed``
        [m/s], ``self_stability_range`` [m/s], ``weave_area``, ``capsize_area``,
        ``wobble_area``, ``self_stability_area`` [1/s * m/s] (as in
        :class:`bikestab.Indexes`), ``wobble_unstable``, ``tolerance``, ``n_solves``,
        ``error`` (str) and the flattened events ``event_run``, ``event_speed`` [m/s],
        ``event_mode``, ``event_direction``.

    Raises
    ------
    InvalidParameterError
        ``model`` is not a model kind, or a parameter is out of range.
    RuntimeError
        ``strict`` and at least one parameter set failed (the message gives the first).

    Examples
    --------
    >>> import numpy as np
    >>> from bikestab import Vehicle
    >>> veh = Vehicle.named("benchmark")
    >>> a = parameter_arrays("whipple", veh.bike.to_dict(), veh.front_tyre.to_dict(),
    ...                      veh.rear_tyre.to_dict(), {}, 0.0, {"c": np.array([0.06, 0.08, 0.10])}, 3)
    >>> out = evaluate_points("whipple", **a, v_min=0.0, v_max=10.0)
    >>> out["weave_speed"].round(4).tolist(), out["capsize_speed"].round(4).tolist()  # [m/s]
    ([4.0449, 4.2924, 4.5071], [5.4243, 6.0243, 6.5842])
    """
    check_kind(model, "model")
    threads = threads_value(threads)
    v_min, v_max = speed_value(v_min, "v_min"), speed_value(v_max, "v_max")
    bikes = np.ascontiguousarray(bikes, dtype=float)
    if model == "whipple" and not full:
        out = _core.whipple_critical_batch(bikes, v_min, v_max, threads)
        return {k: np.asarray(v) for k, v in out.items()}
    sets = {"bikes": bikes} | {
        k: None if a is None else np.ascontiguousarray(a, dtype=float)
        for k, a in (("front", front), ("rear", rear), ("compliance", compliance), ("c_delta", c_delta))
    }
    if lags is not None:
        sets["lags"] = (str(lags[0]), str(lags[1]))
    if aero is not None:
        sets["aero"] = np.ascontiguousarray(np.atleast_2d(aero), dtype=float)
    if rider is not None:
        sets["rider"] = np.ascontiguousarray(np.atleast_2d(rider), dtype=float)
    raw = _core.study_indexes(model, sets, float(v_min), float(v_max), float(rtol), threads)
    out = {k: (np.asarray(v, dtype=str) if isinstance(v, list) else np.asarray(v)) for k, v in raw.items()}
    failed = [(i, e) for i, e in enumerate(raw["error"]) if e]
    if failed and strict:
        i, e = failed[0]
        raise RuntimeError(f"{len(failed)} of {len(raw['error'])} parameter sets failed; the first (row {i}): {e}")
    return out
