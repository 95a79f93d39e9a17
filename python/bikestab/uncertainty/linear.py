"""First derivatives of the outputs with respect to the parameters (the linear method).

- Eigenvalue at a speed: ``d lambda / dp = w^H (dA/dp) x / (w^H x)`` with the left and right
  eigenvectors ``w``, ``x`` of ``A(v)`` (first-order perturbation of a simple eigenvalue).
- Critical speed ``v*`` (``Re lambda(v*, p) = 0``): implicit differentiation,
  ``dv*/dp = -Re(d lambda/dp) / Re(d lambda/dv)``, with the analytic
  ``dA/dv = A1 + 2 v A2 - A_{-1} / v^2`` of ``A(v) = A_{-1} / v + A0 + v A1 + v^2 A2``.
- ``dA/dp``: exact, computed in the core by the complex step through the whole model
  (``dA/dp = Im A(p + i h e_p) / h``, ``h = 1e-30``: no subtractive cancellation;
  :func:`bikestab._core.extended_matrix_derivatives`,
  :func:`bikestab._core.whipple_matrix_derivatives`). It agrees with a two-level
  Richardson extrapolation of central differences to 4e-11 relative for the extended
  model and 3e-10 for the Whipple model (the extrapolation's own error; ``cargo test -p
  bikecore --release derivatives`` and ``tests/test_uncertainty_exact.py``), so the
  eigenvalue and critical-speed derivatives are exact to rounding.
- Self-stable range: exact, the sum of the derivatives of the critical speeds that end its
  intervals (:func:`range_derivative`).
- Areas: the quadrature differentiated (:func:`area_derivatives`): Gauss-Legendre over
  the eigenvalue derivatives, split at every critical speed, coalescence and change of
  the least stable mode.
- Any other output: a central difference of the core's indexes (relative step
  :data:`INDEX_STEP`, tolerance :data:`INDEX_RTOL`), labelled numerical in the results.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from bikestab import _core
from bikestab.studies.samples import SampleSpec, arrays_of

#: Relative step of the central difference of the indexes (areas, ranges).
INDEX_STEP = 1e-4
#: Tolerance of the indexes in that difference.
INDEX_RTOL = 1e-11


def steps(x0: np.ndarray, sigma: np.ndarray, rel: float) -> np.ndarray:
    """Central-difference steps ``rel * |x0|`` (``rel * sigma`` where ``x0 = 0``).

    Parameters
    ----------
    x0, sigma : numpy.ndarray
        Nominal values and standard uncertainties, shape ``(k,)``.
    rel : float
        Relative step.

    Returns
    -------
    numpy.ndarray
        Shape ``(k,)``, > 0.

    Examples
    --------
    >>> steps(np.array([2.0, 0.0]), np.array([0.1, 0.5]), 1e-3).tolist()
    [0.002, 0.0005]
    """
    scale = np.where(np.abs(x0) > 0, np.abs(x0), sigma)
    return rel * np.where(scale > 0, scale, 1.0)


def _model_arguments(spec: SampleSpec, x0: np.ndarray) -> dict[str, Any]:
    """The one parameter set of ``spec`` at ``x0``: the arrays of :func:`arrays_of`."""
    return arrays_of(spec, {nm: np.asarray(x0[j : j + 1], dtype=float) for j, nm in enumerate(spec.names)}, 1)


def _options(arrays: Mapping[str, Any]) -> dict[str, Any]:
    """The tyre lags, aerodynamics and rider lean of :func:`arrays_of`'s arrays as the keyword
    arguments of ``_core.ExtendedModel`` (and of ``_core.extended_matrix_derivatives``)."""
    front_lag, rear_lag = arrays.get("lags") or ("relaxation", "relaxation")
    aero, rider = arrays.get("aero"), arrays.get("rider")
    return {"front_lag": front_lag, "rear_lag": rear_lag,
            "aero": None if aero is None else np.ascontiguousarray(aero[0], dtype=float),
            "rider": None if rider is None else np.ascontiguousarray(rider[0], dtype=float)}  # fmt: skip


def _matrices(spec: SampleSpec, rows: np.ndarray, speeds: np.ndarray) -> np.ndarray:
    """``A(v)`` of every parameter row: shape ``(n_rows, n_speeds, N, N)`` (the spec's model
    with its tyre lags, aerodynamics and rider lean)."""
    arrays = arrays_of(spec, {nm: rows[:, j] for j, nm in enumerate(spec.names)}, len(rows))
    v = np.ascontiguousarray(speeds, dtype=float)
    out = []
    for i in range(len(rows)):
        if spec.model == "whipple":
            out.append(_core.whipple_state_matrices(np.ascontiguousarray(arrays["bikes"][i : i + 1]), v))
        else:
            comp = arrays["compliance"]
            m = _core.ExtendedModel(arrays["bikes"][i], arrays["front"][i], arrays["rear"][i],
                                    None if comp is None else comp[i], float(arrays["c_delta"][i]),
                                    **_options(arrays))  # fmt: skip
            out.append(m.state_matrices(v))
    return np.asarray(out)


def tangents(spec: SampleSpec) -> np.ndarray:
    """The directions in the core's inputs of the parameters ``spec.names``.

    Row ``j`` is ``d(inputs)/d(p_j)`` in the layout of
    :func:`bikestab._core.extended_matrix_derivatives` (26 bicycle, 7 front tyre, 7 rear
    tyre, 3 compliance values, ``c_delta``), as :func:`arrays_of` builds the inputs: a tyre
    parameter is shared by both tyres, and ``sigma_gamma`` follows a varied ``sigma_alpha``
    (``0.1 sigma_alpha``) on each tyre whose base said so.

    Parameters
    ----------
    spec : SampleSpec
        Base vehicle and the parameter names.

    Returns
    -------
    numpy.ndarray
        Shape ``(k, 44)``.

    Examples
    --------
    >>> from bikestab.studies.samples import sample_spec
    >>> spec = sample_spec("benchmark", ["c", "C_alpha"], np.array([[0.08, 12.0]]), model="extended")
    >>> t = tangents(spec)
    >>> t.shape, np.flatnonzero(t[0]).tolist(), np.flatnonzero(t[1]).tolist()
    ((2, 44), [1], [26, 33])
    """
    from bikestab.bicycle import PARAMETER_NAMES
    from bikestab.tyres import COMPLIANCE_NAMES, TYRE_NAMES

    nb, nt = len(PARAMETER_NAMES), len(TYRE_NAMES)
    follows = [bool(t.get("_sigma_gamma_default")) and "sigma_gamma" not in spec.names
               for t in (spec.front_tyre, spec.rear_tyre)]  # fmt: skip
    out = np.zeros((len(spec.names), nb + 2 * nt + len(COMPLIANCE_NAMES) + 1))
    for j, name in enumerate(spec.names):
        if name in PARAMETER_NAMES:
            out[j, PARAMETER_NAMES.index(name)] = 1.0
        elif name in TYRE_NAMES:
            for t, base in enumerate((nb, nb + nt)):
                out[j, base + TYRE_NAMES.index(name)] = 1.0
                if name == "sigma_alpha" and follows[t]:
                    out[j, base + TYRE_NAMES.index("sigma_gamma")] = 0.1
        elif name in COMPLIANCE_NAMES:
            out[j, nb + 2 * nt + COMPLIANCE_NAMES.index(name)] = 1.0
        elif name == "c_delta":
            out[j, -1] = 1.0
        else:
            raise ValueError(f"parameter {name!r} is not a bicycle, tyre or compliance parameter or c_delta")
    return out


def matrix_derivatives(spec: SampleSpec, x0: np.ndarray, speeds: Any) -> tuple[np.ndarray, ...]:
    """``A``, the exact ``dA/dp_j`` and ``dA/dv`` at the given speeds.

    ``dA/dp_j`` comes from the core's complex-step derivatives of the coefficients of
    ``A(v) = A_{-1} / v + A0 + v A1 + v^2 A2`` (exact to rounding), ``dA/dv = A1 + 2 v A2 -
    A_{-1} / v^2``. The model is the spec's, with its tyre lags, aerodynamics and rider lean.

    Parameters
    ----------
    spec : SampleSpec
        Base vehicle and the parameter names.
    x0 : numpy.ndarray
        Nominal values of ``spec.names``, shape ``(k,)``.
    speeds : array_like
        Speeds [m/s], shape ``(s,)``.

    Returns
    -------
    a : numpy.ndarray
        ``(s, N, N)``.
    da : numpy.ndarray
        ``(k, s, N, N)``, exact.
    dv : numpy.ndarray
        ``(s, N, N)``, ``dA/dv``.

    Examples
    --------
    >>> from bikestab.studies.samples import sample_spec
    >>> spec = sample_spec("benchmark", ["c"], np.array([[0.08]]))
    >>> a, da, dv = matrix_derivatives(spec, np.array([0.08]), [5.0])
    >>> a.shape, da.shape, dv.shape
    ((1, 4, 4), (1, 1, 4, 4), (1, 4, 4))
    """
    v = np.atleast_1d(np.asarray(speeds, dtype=float))
    arrays = _model_arguments(spec, x0)
    t = tangents(spec)
    bike = np.ascontiguousarray(arrays["bikes"][0], dtype=float)
    if spec.model == "whipple":
        coef, der, has_inverse = _core.whipple_matrix_derivatives(bike, t)
    else:
        comp = arrays["compliance"]
        coef, der, has_inverse = _core.extended_matrix_derivatives(
            bike, np.ascontiguousarray(arrays["front"][0]), np.ascontiguousarray(arrays["rear"][0]),
            None if comp is None else np.ascontiguousarray(comp[0]), float(arrays["c_delta"][0]), t,
            **_options(arrays))  # fmt: skip
    a = _matrices(spec, np.asarray(x0, dtype=float)[None, :], v)[0]
    s = v[:, None, None]
    da = der[:, None, 0] + s * der[:, None, 1] + s**2 * der[:, None, 2]
    dv = coef[1] + 2 * s * coef[2]
    if has_inverse:
        da = da + der[:, None, 3] / s
        dv = dv - coef[3] / s**2
    return a, da, dv


def eigen_derivative(a: np.ndarray, da: np.ndarray, target: complex) -> tuple[complex, np.ndarray]:
    """The eigenvalue of ``a`` nearest ``target`` and its derivatives.

    Parameters
    ----------
    a : numpy.ndarray
        ``(N, N)`` real matrix.
    da : numpy.ndarray
        ``(m, N, N)``: derivatives of ``a`` with respect to ``m`` quantities.
    target : complex
        Picks the eigenvalue (nearest).

    Returns
    -------
    lam : complex
        The eigenvalue.
    dlam : numpy.ndarray
        Complex, shape ``(m,)``: ``w^H da x / (w^H x)``.

    Examples
    --------
    >>> a = np.array([[1.0, 2.0], [0.0, 3.0]])
    >>> da = np.array([[[1.0, 0.0], [0.0, 0.0]]])  # d a[0, 0]
    >>> lam, d = eigen_derivative(a, da, 1.0)
    >>> round(lam.real, 12), round(float(d[0].real), 12)
    (1.0, 1.0)
    """
    import scipy.linalg

    lam, wl, xr = scipy.linalg.eig(a, left=True, right=True)
    i = int(np.argmin(np.abs(lam - target)))
    w, x = wl[:, i], xr[:, i]
    den = np.vdot(w, x)
    num = np.einsum("i,mij,j->m", w.conj(), da, x)
    return complex(lam[i]), num / den


def critical_speed_derivative(spec: SampleSpec, x0: np.ndarray, speed: float,
                              kind: str, target: complex | None = None) -> np.ndarray:  # fmt: skip
    """``dv*/dp`` of a critical speed by implicit differentiation of ``Re lambda(v*, p) = 0``.

    Parameters
    ----------
    spec : SampleSpec
        Base vehicle and names.
    x0 : numpy.ndarray
        Nominal values, shape ``(k,)``.
    speed : float
        The critical speed ``v*`` [m/s] at ``x0``.
    kind : {"oscillatory", "real"}
        A pair crossing (weave, wobble: the eigenvalue of smallest ``|Re|`` with
        ``Im > 0``) or a real root crossing zero (capsize).
    target : complex or None
        The crossing eigenvalue if known (the one nearest it is differentiated).

    Returns
    -------
    numpy.ndarray
        Shape ``(k,)`` [m/s per unit of each parameter]; NaN if the speed is NaN.

    Examples
    --------
    >>> from bikestab.studies.samples import sample_spec
    >>> spec = sample_spec("benchmark", ["c"], np.array([[0.08]]))
    >>> d = critical_speed_derivative(spec, np.array([0.08]), 4.2923825363, "oscillatory")
    >>> round(float(d[0]), 3)  # weave speed per metre of trail (about 11 m/s per m)
    11.48
    """
    k = len(x0)
    if not np.isfinite(speed):
        return np.full(k, np.nan)
    a, da, dv = matrix_derivatives(spec, x0, [speed])
    import scipy.linalg

    lam = scipy.linalg.eigvals(a[0])
    if kind == "real":
        cand = np.where(np.abs(lam.imag) < 1e-9, np.abs(lam), np.inf)
    else:
        cand = np.where(lam.imag > 1e-9, np.abs(lam.real), np.inf)
    if target is None:
        target = lam[int(np.argmin(cand))]
    _, d = eigen_derivative(a[0], np.concatenate([da[:, 0], dv[:1]]), target)
    return -d[:k].real / d[k].real


def range_derivative(spec: SampleSpec, x0: np.ndarray, v_min: float, v_max: float,
                     rtol: float = 1e-8) -> np.ndarray:  # fmt: skip
    """Exact derivative of the self-stable range: the sum over the self-stable intervals of
    ``d end/dp - d start/dp``, each end a critical speed differentiated implicitly with its
    crossing eigenvalue (ends at ``v_min`` or ``v_max`` do not move).

    Parameters
    ----------
    spec : SampleSpec
        Base vehicle and names.
    x0 : numpy.ndarray
        Nominal values, shape ``(k,)``.
    v_min, v_max : float
        The speed range [m/s].
    rtol : float
        Tolerance of the indexes that locate the intervals.

    Returns
    -------
    numpy.ndarray
        Shape ``(k,)`` [m/s per unit of each parameter].

    Examples
    --------
    >>> from bikestab.studies.samples import sample_spec
    >>> spec = sample_spec("benchmark", ["c"], np.array([[0.08]]))
    >>> d = range_derivative(spec, np.array([0.08]), 0.0, 10.0)
    >>> round(float(d[0]), 3)  # capsize minus weave speed derivative [m/s per m]
    17.409
    """
    from bikestab.studies.samples import base_vehicle

    ix = base_vehicle(spec).model(spec.model).indexes(v_min, v_max, rtol)
    crossings = [(speed, lam) for _, speed, c, lam in ix.critical if c in ("stabilises", "destabilises")]
    total = np.zeros(len(x0))
    for a, b in ix.self_stable_intervals:
        for v, sign in ((a, -1.0), (b, 1.0)):
            if abs(v - v_min) < 1e-12 or abs(v - v_max) < 1e-12 or not crossings:
                continue
            speed, lam = min(crossings, key=lambda c: abs(c[0] - v))
            kind = "real" if abs(lam.imag) < 1e-9 else "oscillatory"
            total += sign * critical_speed_derivative(spec, x0, float(v), kind, complex(lam))
    return total


#: Modes whose stability areas are indexes (as :class:`bikestab.Indexes`).
AREA_MODES = ("weave", "capsize", "wobble")


def area_derivatives(spec: SampleSpec, x0: np.ndarray, v_min: float, v_max: float,
                     nodes: int = 16, piece: float = 0.5, rtol: float = 1e-8) -> dict[str, np.ndarray]:  # fmt: skip
    """Derivatives of the stability areas by differentiating their quadrature.

    With ``g_m(v) = max Re lambda`` over mode ``m``'s curves, the area
    ``int max(0, -g_m) dv`` has ``d/dp = int_{g_m < 0} -Re(d lambda_m*/dp) dv`` (the
    integrand vanishes where the region ends, so its ends contribute nothing), and the
    self-stability area ``int max(0, min_m -g_m) dv`` the same with the least stable mode
    ``m*`` at each speed where all are stable. The eigenvalue derivatives come from
    :func:`eigen_derivative` at Gauss-Legendre nodes (``nodes`` per piece of at most
    ``piece`` m/s, the range split at every critical speed and coalescence); the modes at
    the nodes from a tracked sweep.

    Parameters
    ----------
    spec : SampleSpec
        Base vehicle and names.
    x0 : numpy.ndarray
        Nominal values, shape ``(k,)``.
    v_min, v_max : float
        The speed range [m/s].
    nodes : int, default 16
        Gauss-Legendre nodes per piece.
    piece : float, default 0.5
        Longest piece [m/s].
    rtol : float
        Tolerance of the indexes that give the breakpoints.

    Returns
    -------
    dict of str to numpy.ndarray
        ``weave_area``, ``capsize_area``, ``wobble_area`` (those of the model) and
        ``self_stability_area``, each shape ``(k,)`` [1/s * m/s per unit of the parameter].

    Examples
    --------
    >>> from bikestab.studies.samples import sample_spec
    >>> spec = sample_spec("benchmark", ["c"], np.array([[0.08]]))
    >>> d = area_derivatives(spec, np.array([0.08]), 0.0, 10.0)
    >>> round(float(d["self_stability_area"][0]), 4)
    3.4704
    """
    from bikestab.studies.samples import base_vehicle

    model = base_vehicle(spec).model(spec.model)
    ix = model.indexes(v_min, v_max, rtol)
    cuts = sorted({v_min, v_max, *(s for _, s, _, _ in ix.critical if v_min < s < v_max)})
    v, wt, g, best, modes = _area_nodes(model, cuts, nodes, piece)
    # where the least stable mode changes, the integrand of the self-stability area jumps:
    # split there too (bisection on the tracked sweep), then integrate again
    worst = np.argmax(g, axis=0)
    switch = np.flatnonzero((worst[1:] != worst[:-1]) & (g.max(axis=0)[1:] < 0) & (g.max(axis=0)[:-1] < 0))
    if switch.size:
        extra = [_switch_speed(model, modes, v[i], v[i + 1], worst[i]) for i in switch]
        cuts = sorted(set(cuts) | set(extra))
        v, wt, g, best, modes = _area_nodes(model, cuts, nodes, piece)
    a, da, _ = matrix_derivatives(spec, x0, v)
    k = len(x0)
    dg = np.empty((len(modes), len(v), k))
    for j in range(len(modes)):
        for i in range(len(v)):
            _, d = eigen_derivative(a[i], da[:, i], complex(best[j, i]))
            dg[j, i] = d.real
    out = {}
    for j, m in enumerate(modes):
        inside = g[j] < 0
        out[f"{m}_area"] = -(wt * inside) @ dg[j]
    worst = np.argmax(g, axis=0)
    stable = g.max(axis=0) < 0
    out["self_stability_area"] = -(wt * stable) @ dg[worst, np.arange(len(v))]
    return out


def _mode_real_parts(model: Any, v: np.ndarray) -> tuple[np.ndarray, np.ndarray, list[str]]:
    """``g_m(v)`` and the eigenvalue achieving it for the area modes, from a tracked sweep."""
    sweep = model.sweep(v)
    modes = [m for m in AREA_MODES if m in sweep.mode_curves]
    g = np.empty((len(modes), len(v)))
    best = np.empty((len(modes), len(v)), dtype=complex)
    for j, m in enumerate(modes):
        ev = sweep.eigenvalues[:, list(sweep.mode_curves[m])]
        best[j] = ev[np.arange(len(v)), np.argmax(ev.real, axis=1)]
        g[j] = best[j].real
    return g, best, modes


def _area_nodes(model: Any, cuts: list[float], nodes: int, piece: float) -> tuple[Any, ...]:
    t, w = np.polynomial.legendre.leggauss(nodes)
    vs, ws = [], []
    for a, b in zip(cuts[:-1], cuts[1:], strict=True):
        m = max(1, int(np.ceil((b - a) / piece)))
        edges = np.linspace(a, b, m + 1)
        for lo, hi in zip(edges[:-1], edges[1:], strict=True):
            vs.append(0.5 * (hi - lo) * t + 0.5 * (hi + lo))
            ws.append(0.5 * (hi - lo) * w)
    v, wt = np.concatenate(vs), np.concatenate(ws)
    g, best, modes = _mode_real_parts(model, v)
    return v, wt, g, best, modes


def _switch_speed(model: Any, modes: list[str], lo: float, hi: float, first: int) -> float:
    """Speed in ``(lo, hi)`` where the least stable mode stops being ``modes[first]``."""
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        g, _, here = _mode_real_parts(model, np.array([lo, mid, hi]))
        if here != modes:
            break
        if int(np.argmax(g[:, 1])) == first:
            lo = mid
        else:
            hi = mid
        if hi - lo < 1e-12:
            break
    return 0.5 * (lo + hi)
