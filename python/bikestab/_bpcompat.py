"""BicycleParameters (BP) interoperability: ufloats, BP's YAML layouts, BP objects, and the
measured-inertia triangle check with its uncertainty tolerance.

Kept out of :mod:`bikestab.bicycle` (which calls it) so that module stays small; nothing
here imports :mod:`bikestab.bicycle`. ``uncertainties`` and ``bicycleparameters`` are
never imported here at module level: ufloats are recognised by duck typing
(``.nominal_value`` and ``.std_dev``), and ``bicycleparameters`` is imported only to convert
its ``principal`` parameterization, which needs its own conversion code.
"""

from __future__ import annotations

import math
import re
import warnings
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from bikestab.errors import InvalidParameterError, ParameterFileWarning, invalid
from bikestab.loading import parse_real

#: Keys of BP's YAML files that describe the file, not the bicycle (ignored silently).
BP_METADATA = frozenset({"parameterization", "parameters", "rider", "description"})
#: Keys only BP's ``principal`` (Moore 2019) parameterization has.
_PRINCIPAL_MARKERS = frozenset({"alphaD", "alphaH", "alphaP", "kDaa", "mD", "mP"})
#: k of the triangle tolerance: a violation within k combined standard uncertainties
#: counts as measurement error.
TRIANGLE_K = 3.0
#: Inertia parameters of each body, as (Ixx, Iyy, Izz, Ixz); the wheels are axisymmetric
#: (Izz = Ixx) with no product of inertia.
_BODY_INERTIA = {
    "rear wheel": ("IRxx", "IRyy", "IRxx", None),
    "rear frame": ("IBxx", "IByy", "IBzz", "IBxz"),
    "front frame": ("IHxx", "IHyy", "IHzz", "IHxz"),
    "front wheel": ("IFxx", "IFyy", "IFxx", None),
}


#: A value as the ``uncertainties`` package prints it: ``0.5+/-0.1``, ``0.5 +/- 0.1``,
#: ``0.5``, or with a shared exponent ``(1.20+/-0.10)e-05``.
_UFLOAT = re.compile(r"^\(\s*([^()]+?)\s*\+/-\s*[^()]+\)\s*([eE][-+]?\d+)$|^([^()]+?)(?:\s*\+/-.*)?$")


def txt_value(text: str) -> tuple[float, float | None]:
    """The nominal value and standard uncertainty (None if not given) of one
    BicycleParameters text value; several comma-separated values are averaged, as
    ``bicycleparameters.io.load_parameter_text_file`` does (the uncertainty of the mean
    of uncorrelated values: ``sqrt(sum u_i^2) / n``)."""
    values, stds = [], []
    for item in text.split(","):
        item = item.strip()
        m = _UFLOAT.match(item)
        if m is None:
            raise ValueError(item)
        values.append(parse_real(m[1] + m[2] if m[1] is not None else m[3], "value"))
        if "+/-" in item:
            std = item.split("+/-", 1)[1].strip()
            if m[1] is not None:
                std = std.split(")")[0] + m[2]
            stds.append(parse_real(std, "uncertainty"))
    if stds and len(stds) != len(values):
        raise ValueError(text)
    std = float(np.sqrt(np.sum(np.square(stds))) / len(stds)) if stds else None
    return float(np.mean(values)), std


def parse_benchmark_txt(text: str, where: str) -> tuple[dict[str, float], dict[str, float]]:
    """The values and standard uncertainties of a BP ``*Benchmark.txt`` file's text
    (``name = value`` or ``name = value+/-u`` lines, ``#`` comments); ``where`` names the file
    in errors."""
    values: dict[str, float] = {}
    stds: dict[str, float] = {}
    for lineno, raw in enumerate(text.splitlines(), start=1):
        line = raw.split("#", 1)[0].strip()
        if not line:
            continue
        key, sep, rest = line.partition("=")
        key, rest = key.strip(), rest.strip()
        try:
            if not sep or not key:
                raise ValueError
            value, std = txt_value(rest)
        except ValueError:
            raise ValueError(
                f"{where}, line {lineno}: expected 'name = value' or 'name = value+/-uncertainty', got {raw!r}"
            ) from None
        if key in values:
            raise ValueError(f"{where}, line {lineno}: {key} given twice")
        values[key] = value
        if std is not None:
            stds[key] = std
    return values, stds


def is_ufloat(x: Any) -> bool:
    """Whether ``x`` looks like an ``uncertainties`` number (``.nominal_value``, ``.std_dev``)."""
    return hasattr(x, "nominal_value") and hasattr(x, "std_dev")


def split_ufloats(values: Mapping[str, Any]) -> tuple[dict[str, Any], dict[str, float]]:
    """Nominal values and standard uncertainties of a mapping whose values may be ufloats."""
    nominal: dict[str, Any] = {}
    std: dict[str, float] = {}
    for k, v in values.items():
        if is_ufloat(v):
            nominal[k] = v.nominal_value
            std[k] = float(v.std_dev)
        else:
            nominal[k] = v
    return nominal, std


def is_principal(values: Mapping[str, Any]) -> bool:
    """Whether a flat parameter mapping is BP's ``principal`` (Moore 2019) parameterization."""
    return bool(_PRINCIPAL_MARKERS & set(values))


def principal_to_benchmark(values: Mapping[str, Any], where: str) -> dict[str, Any]:
    """Convert BP's ``principal`` parameterization to benchmark names with BP's own code."""
    try:
        from bicycleparameters.parameter_sets import Moore2019ParameterSet
    except ImportError:
        raise ValueError(
            f"{where}: the 'principal' (Moore 2019) parameterization is converted to benchmark "
            "parameters by bicycleparameters, which is not installed (pip install bicycleparameters)"
        ) from None
    return dict(Moore2019ParameterSet(dict(values)).to_parameterization("Meijaard2007").parameters)


def unwrap_bp_yaml(doc: Mapping[str, Any], where: str) -> dict[str, Any]:
    """The flat parameter mapping of a BP YAML document, flat or ``parameterization:`` /
    ``values:``; the ``principal`` parameterization is converted to benchmark names."""
    if "values" in doc and isinstance(doc["values"], Mapping):
        kind = str(doc.get("parameterization", "benchmark")).lower()
        values = dict(doc["values"])
        extra = sorted(set(doc) - BP_METADATA - {"values", "name"})
        if extra:
            raise ValueError(f"{where}: unexpected top-level keys {extra} next to 'values:'")
    else:
        values = {k: v for k, v in doc.items() if k not in BP_METADATA}
        kind = "principal" if is_principal(values) else "benchmark"
    if kind == "principal":
        return principal_to_benchmark(values, where)
    if kind != "benchmark":
        raise ValueError(f"{where}: parameterization {kind!r} is not supported; allowed: 'benchmark', 'principal'")
    return values


@dataclass(frozen=True)
class TriangleViolation:
    """One violated triangle inequality of a body's principal moments.

    ``margin = I_big - (I_a + I_b)`` [kg m^2] (> 0), ``std``: its first-order combined
    standard uncertainty [kg m^2] from the stated uncertainties of the body's inertias;
    ``within``: ``margin <= TRIANGLE_K * std``.
    """

    body: str
    names: tuple[str, ...]
    moments: tuple[float, float, float]
    inequality: str
    margin: float
    std: float

    @property
    def sigmas(self) -> float:
        """The margin in combined standard uncertainties (inf without an uncertainty)."""
        return self.margin / self.std if self.std > 0 else math.inf

    def within(self, k: float = TRIANGLE_K) -> bool:
        """Whether the margin is at most ``k`` combined standard uncertainties (any margin
        when ``k`` is infinite, the tolerance of ``strict=False``)."""
        return k == math.inf or (self.std > 0 and self.margin <= k * self.std)

    def describe(self, k: float = TRIANGLE_K) -> str:
        """The body, its principal moments, the inequality and its margin, in one line
        (``k``: the tolerance in standard uncertainties, infinite for ``strict=False``)."""
        if self.std > 0:
            sigmas = f"{self.sigmas:.3g} x its combined standard uncertainty {self.std:.4g} kg m^2"
        else:
            sigmas = "no uncertainty stated"
        tolerance = f" (k = {k:g})" if k < math.inf else ""
        return (
            f"{self.body} ({', '.join(self.names)}): principal moments "
            f"({', '.join(f'{m:.6g}' for m in self.moments)}) violate {self.inequality} by "
            f"{self.margin:.4g} kg m^2, {sigmas}{tolerance}"
        )


def triangle_violations(
    values: Mapping[str, float], std: Mapping[str, float], semidefinite: bool = False
) -> list[TriangleViolation]:
    """The triangle inequalities the bodies' principal moments violate, as the core checks
    them (``I_i > I_j + I_k + 1e-9 (I_1 + I_2 + I_3)``), each with its margin and the
    first-order standard uncertainty of the margin.

    The margin of the inequality of principal moment ``i`` is ``2 I_i - tr(I)``; with
    ``v`` its unit eigenvector, ``d I_i / d I_ab = v_a v_b`` (twice for the off-diagonal
    ``Ixz``), so ``u(margin)^2 = sum_p (d margin / d p)^2 u(p)^2`` over the body's inertia
    parameters ``p`` (uncorrelated; a wheel's ``Ixx`` counts for ``Izz`` too).
    Tensors that are not positive definite are skipped (the core refuses them), unless
    ``semidefinite`` (``strict=False``), which checks those with a zero moment too.
    """
    if not all(abs(v) <= 1e6 for v in values.values()):
        return []  # beyond the parameter bound: the core's range check reports it
    out = []
    for body, (nxx, nyy, nzz, nxz) in _BODY_INERTIA.items():
        xx, yy, zz = values[nxx], values[nyy], values[nzz]
        xz = values[nxz] if nxz else 0.0
        tensor = np.array([[xx, 0.0, xz], [0.0, yy, 0.0], [xz, 0.0, zz]])
        if not np.all(np.isfinite(tensor)):
            continue
        moments, vecs = np.linalg.eigh(tensor)
        zero = abs(moments[0]) <= 1e-15 * moments.sum()  # a zero moment, to rounding
        if moments[0] < 0.0 and not (semidefinite and zero) or (moments[0] == 0.0 and not semidefinite):
            continue  # not positive definite: no tolerance applies, the core refuses it
        slack = 1e-9 * moments.sum()
        for i in range(3):
            others = moments.sum() - moments[i]
            if moments[i] <= others + slack:
                continue
            v = vecs[:, i]
            grad: dict[str, float] = {}
            for name, d in ((nxx, 2 * v[0] ** 2 - 1), (nyy, 2 * v[1] ** 2 - 1), (nzz, 2 * v[2] ** 2 - 1)):
                grad[name] = grad.get(name, 0.0) + d
            if nxz:
                grad[nxz] = 4 * v[0] * v[2]
            u = math.sqrt(sum((g * std.get(n, 0.0)) ** 2 for n, g in grad.items()))
            j, k = [m for m in range(3) if m != i]
            out.append(
                TriangleViolation(
                    body=body,
                    names=tuple(dict.fromkeys(n for n in (nxx, nyy, nzz, nxz) if n)),
                    moments=tuple(float(m) for m in moments),  # type: ignore[arg-type]
                    inequality=f"I{i + 1} <= I{j + 1} + I{k + 1}",
                    margin=float(moments[i] - others),
                    std=u,
                )
            )
    return out


def bp_object_values(obj: Any) -> tuple[Mapping[str, Any], str | None]:
    """The benchmark parameter mapping and name of a BP object or a parameter dict.

    Accepted: a BP ``Bicycle`` (its ``parameters["Benchmark"]``, ufloats), a BP parameter
    set (``Meijaard2007ParameterSet``, or any set that converts itself to ``Meijaard2007``),
    or a mapping. Raises TypeError for anything else.
    """
    if isinstance(obj, Mapping):
        return obj, None
    params = getattr(obj, "parameters", None)
    if isinstance(params, Mapping) and isinstance(params.get("Benchmark"), Mapping):
        return params["Benchmark"], getattr(obj, "bicycleName", None)
    convert = getattr(obj, "to_parameterization", None)
    if callable(convert) and isinstance(params, Mapping):
        if getattr(obj, "parameterization", None) != "Meijaard2007":
            obj = convert("Meijaard2007")
        return obj.parameters, None
    raise TypeError(
        "from_bicycleparameters needs a bicycleparameters Bicycle (with benchmark parameters), "
        f"a parameter set that converts to Meijaard2007, or a parameter dict; got {type(obj).__name__}"
    )


#: The end of the message of a triangle violation that a tolerance of ``k`` standard
#: uncertainties refuses: how to load the file anyway (never changing a value).
HOW_TO_ACCEPT = "strict=False (CLI: --strict false) loads it"


def triangle_tolerance(values: Mapping[str, float], std: Mapping[str, float], strict: bool | float, name: str) -> float:
    """The triangle tolerance [kg m^2] a bicycle carries into the core's validation.

    ``strict=True``: 0 (the core's check: no violation accepted). A number ``k > 0``
    (default ``TRIANGLE_K``): every violated inequality must lie within ``k`` combined
    standard uncertainties of its margin; each one warns (:class:`ParameterFileWarning`,
    naming the body, the inequality and its margin in kg m^2 and in standard
    uncertainties) and the tolerance is the largest ``k u(margin)``; a violation beyond it
    raises, saying which ``strict=`` would accept it (or, without a stated uncertainty,
    that ``strict=False`` does). Each tensor must be positive definite (the core's check).
    ``strict=False``: every violation is accepted whatever its margin, and a tensor with a
    zero principal moment too, each with a warning; the tolerance is then infinite (the
    core checks no triangle inequality, only that the tensors are positive semidefinite and
    each model's mass matrix positive definite). The values are never changed.
    """
    if strict is True:
        return 0.0
    if strict is False:
        k = math.inf
    else:
        if isinstance(strict, bool) or not isinstance(strict, (int, float)):
            raise TypeError(f"strict must be a bool or a number of standard uncertainties, got {strict!r}")
        k = float(strict)
        if not (0 < k < math.inf):
            raise invalid(
                "strict", strict, "True, False or a number k > 0", "strict: a tolerance of k > 0 standard uncertainties"
            )
    if k == math.inf:
        return _accept_any(values, std, name)
    found = triangle_violations(values, std)
    if not found:
        return 0.0
    for t in found:
        if not t.within(k):
            if t.std == 0:  # no uncertainty: leave the message to the core, which names the tensor
                return 0.0
            need = math.ceil(t.sigmas * 10) / 10
            raise invalid(
                t.body + " inertia",
                t.margin,
                f"a triangle violation within {k:g} standard uncertainties",
                f"{t.describe(k)}: beyond measurement error; strict={need:g} or False (CLI: --strict) loads it",
            )
    for t in found:
        warnings.warn(
            f"{name}: {t.describe(k)}: accepted as measurement error, values unchanged (strict=True refuses it)",
            ParameterFileWarning,
            stacklevel=4,
        )
    return max(k * t.std for t in found)


def _accept_any(values: Mapping[str, float], std: Mapping[str, float], name: str) -> float:
    """``strict=False``: a warning for each zero principal moment and each violated triangle
    inequality; the tolerance ``inf`` if there is any, else 0 (a rigid body's inertias)."""
    found = triangle_violations(values, std, semidefinite=True)
    zero = []
    if all(abs(v) <= 1e6 and math.isfinite(v) for v in values.values()):
        for body, names in _BODY_INERTIA.items():
            xx, yy, zz = (values[n] for n in names[:3])
            xz = values[names[3]] if names[3] else 0.0
            if yy == 0.0 or xx * zz - xz * xz == 0.0:  # as the core tests it
                zero.append(f"{body} ({', '.join(dict.fromkeys(n for n in names if n))}): a zero principal moment")
    for what in [*zero, *(t.describe(math.inf) for t in found)]:
        warnings.warn(
            f"{name}: {what}: not a rigid body's inertia, loaded unchanged as strict=False asks "
            "(each model checks that its mass matrix is positive definite)",
            ParameterFileWarning,
            stacklevel=5,
        )
    return math.inf if zero or found else 0.0


def validate(row: np.ndarray, named: Mapping[str, float], stds: Mapping[str, float], strict: bool | float) -> None:
    """The core's validation of a bicycle's parameter row; a triangle violation of positive
    definite tensors that ``strict=False`` would accept says so (the core's message names
    the tensor; the advice is added only where it applies)."""
    from bikestab import _core

    try:
        _core.validate_bicycles(row)
    except InvalidParameterError as e:
        if strict is True or strict is False or "triangle inequality" not in str(e):
            raise
        if not triangle_violations(named, stds):
            raise
        raise invalid(e.field, e.value, e.allowed, f"{e}; {HOW_TO_ACCEPT}") from None
