"""Bicycle parameter sets: loading, validation and changes.

A :class:`Bicycle` holds the 25 benchmark parameters of Meijaard, Papadopoulos, Ruina &
Schwab (2007), "Linearized dynamics equations for the balance and steer of a bicycle: a
benchmark and review", Proc. R. Soc. A 463, doi:10.1098/rspa.2007.1857, Table 1, plus
gravity ``g``. SI units, angles in rad; x forward, y right, z down, origin at the rear
contact point; bodies R (rear wheel), B (rear frame + rider), H (front frame), F (front
wheel).

Validation (in the Rust core, before any computation): all values finite, ``w``, radii
and masses > 0, ``g >= 0``, ``|lam| < pi/2``, every inertia tensor positive definite with
principal moments satisfying the triangle inequalities.
"""

from __future__ import annotations

import warnings
from collections.abc import Mapping
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np

from bikestab import _bpcompat as _bp
from bikestab import _core, _html
from bikestab.arguments import check_mass_arguments, parameter_columns
from bikestab.errors import InvalidParameterError, ParameterFileWarning, invalid
from bikestab.loading import load_yaml, parse_toml, read_text
from bikestab.loading import real_number as _as_float
from bikestab.rider import add_rider as _add_rider

#: Benchmark parameter names, in the order of every parameter array.
PARAMETER_NAMES: tuple[str, ...] = tuple(_core.bicycle_names())
"""The 26 benchmark parameter names (Meijaard et al. 2007, doi:10.1098/rspa.2007.1857,
Table 1, plus ``g``), in the order of every parameter array: ``w, c, lam, g, rR, mR,
IRxx, IRyy, xB, zB, mB, IBxx, IByy, IBzz, IBxz, xH, zH, mH, IHxx, IHyy, IHzz, IHxz, rF,
mF, IFxx, IFyy``."""

#: Body tables of the TOML layout and the benchmark letter of each.
_BODIES = {"rear_wheel": "R", "rear_frame": "B", "front_frame": "H", "front_wheel": "F"}
#: Keys allowed in each body table, mapped to the benchmark name pattern.
_BODY_KEYS = {
    "R": {"r": "rR", "m": "mR", "Ixx": "IRxx", "Iyy": "IRyy"},
    "F": {"r": "rF", "m": "mF", "Ixx": "IFxx", "Iyy": "IFyy"},
    "B": {
        k: v
        for k, v in zip(
            ("x", "z", "m", "Ixx", "Iyy", "Izz", "Ixz"),
            ("xB", "zB", "mB", "IBxx", "IByy", "IBzz", "IBxz"),
            strict=True,
        )
    },
    "H": {
        k: v
        for k, v in zip(
            ("x", "z", "m", "Ixx", "Iyy", "Izz", "Ixz"),
            ("xH", "zH", "mH", "IHxx", "IHyy", "IHzz", "IHxz"),
            strict=True,
        )
    },
}
_K = _bp.TRIANGLE_K  # the default strict: triangle violations within 3 standard uncertainties load
#: Keys tolerated in files and ignored: metadata, and the speed BicycleParameters stores.
_IGNORED_KEYS = {"name", "v", "units", "description", "source"}
#: Tables of a vehicle file that describe more than the bicycle (read by
#: :class:`bikestab.vehicle.Vehicle`, skipped here); any other table still raises.
VEHICLE_TABLES = ("tyre", "front_tyre", "rear_tyre", "compliance", "steering", "saddle", "aero", "rider_lean")


def _unknown(unknown: list[str], given: Mapping[str, Any], allowed: tuple[str, ...]) -> ValueError:
    """The error of unknown parameter names (the first one is the field)."""
    message = f"unknown parameter(s) {', '.join(map(repr, unknown))}; allowed names: {', '.join(allowed)}"
    return invalid(unknown[0], given[unknown[0]], allowed, message)


class Bicycle:
    """An immutable, validated set of benchmark parameters.

    The 25 parameters of Meijaard et al. (2007), doi:10.1098/rspa.2007.1857, Table 1, plus
    gravity ``g``, in the order of :data:`PARAMETER_NAMES`. Validated in the Rust core on
    construction: all finite, ``w``, radii and masses > 0, ``g >= 0``, ``|lam| < pi/2``,
    inertia tensors positive definite with the triangle inequalities.

    Parameters
    ----------
    values : Mapping[str, float]
        Every name of :data:`PARAMETER_NAMES` to its value: lengths [m], masses [kg],
        inertias [kg m^2], ``lam`` [rad], ``g`` [m/s^2].
    name : str, optional
        A label used in tables, titles and files (default ``"bicycle"``).
    uncertainty : Mapping[str, float], optional
        Standard uncertainties of some parameters (same units as the values, >= 0). A value
        that is an ``uncertainties`` number (``.nominal_value``, ``.std_dev``) gives its
        own. Kept, not used in any computation: :attr:`uncertainty`, ``to_dict(uncertainty=True)``.
    strict : bool or float, optional
        Inertias that are not a rigid body's (a principal moment above the sum of the other
        two), never changed: a number ``k > 0`` (default 3) loads a violation within ``k``
        combined standard uncertainties of its margin (first-order, from the stated
        uncertainties) as measurement error, with a
        :class:`~bikestab.errors.ParameterFileWarning` naming the body, the inequality and
        its margin, and raises on a larger one or one without uncertainties (saying how to
        load it); ``False`` loads any violation, and a zero principal moment, with that
        warning (each model then checks that its mass matrix is positive definite);
        ``True`` loads none. The accepted excess (:attr:`triangle_tolerance`) goes into
        every validation of the core, and changed copies (:meth:`replace`, ...) keep ``strict``.

    Raises
    ------
    ValueError
        On a missing or unknown name, or a value outside its range (the message names it).
    TypeError
        On a value that is not a real number.

    Examples
    --------
    >>> bike = Bicycle.benchmark()
    >>> bike["mB"], round(bike["lam"], 6)
    (85.0, 0.314159)
    >>> bike.replace(c=0.06)["c"]
    0.06
    """

    __slots__ = ("_strict", "_triangle_tolerance", "_uncertainty", "_values", "name")

    def __init__(
        self,
        values: Mapping[str, Any],
        name: str = "bicycle",
        uncertainty: Mapping[str, float] | None = None,
        strict: bool | float = _K,
    ) -> None:
        values, stds = _bp.split_ufloats(values)
        missing = [k for k in PARAMETER_NAMES if k not in values]
        unknown = [k for k in values if k not in PARAMETER_NAMES]
        if unknown:
            raise _unknown(unknown, values, PARAMETER_NAMES)
        if missing:
            raise invalid(missing[0], None, "required", f"missing parameter(s): {', '.join(missing)}")
        vals = np.array([_as_float(k, values[k]) for k in PARAMETER_NAMES], dtype=float)
        stds.update({k: _as_float(f"uncertainty[{k!r}]", v) for k, v in (uncertainty or {}).items()})
        bad = [k for k in stds if k not in PARAMETER_NAMES]
        if bad:
            raise invalid(
                f"uncertainty[{bad[0]!r}]", stds[bad[0]], PARAMETER_NAMES, f"uncertainty of unknown parameter(s) {bad}"
            )
        neg = [k for k, v in stds.items() if not (v >= 0 and np.isfinite(v))]
        if neg:
            raise invalid(f"uncertainty[{neg[0]!r}]", stds[neg[0]], "a finite standard uncertainty >= 0")
        named = dict(zip(PARAMETER_NAMES, vals, strict=True))
        self._triangle_tolerance, self._values = _bp.triangle_tolerance(named, stds, strict, name), vals
        _bp.validate(self.core_row, named, stds, strict)
        self._strict = strict
        vals.flags.writeable = False
        self._uncertainty = {k: stds[k] for k in PARAMETER_NAMES if k in stds}
        self.name = name

    # -- construction -------------------------------------------------------------
    @classmethod
    def from_dict(
        cls,
        params: Mapping[str, Any],
        name: str | None = None,
        *,
        uncertainty: Mapping[str, float] | None = None,
        strict: bool | float = _K,
        extra: str = "error",
    ) -> Bicycle:
        """Build from flat benchmark names or the nested TOML layout.

        Parameters
        ----------
        params : Mapping[str, Any]
            Flat benchmark names (``w, c, lam, g, rR, mR, ...``) or the nested TOML layout
            (``rear_wheel.r``, ``rear_frame.Ixz``, ...), in SI units; the metadata keys
            ``name, v, units, description, source`` and the vehicle tables ``tyre,
            compliance, steering, saddle`` are ignored. Values may be ``uncertainties``
            numbers (their ``std_dev`` is kept); an ``uncertainty`` key maps names to
            standard uncertainties (as :meth:`to_dict` writes it).
        name : str, optional
            The bicycle's name (default ``params["name"]`` or ``"bicycle"``).
        uncertainty : Mapping[str, float], optional
            Standard uncertainties by name (override those of the values).
        strict : bool or float, optional
            See :class:`Bicycle` (triangle violations: ``k`` standard uncertainties, default 3; False: any).
        extra : {"error", "warn"}, optional
            Unknown flat names: an error (default), or ignored with a
            :class:`~bikestab.errors.ParameterFileWarning` naming them.

        Returns
        -------
        Bicycle
            The validated parameter set.

        Raises
        ------
        ValueError
            On an unknown, missing or out-of-range parameter.
        TypeError
            On a value that is not a real number.

        Examples
        --------
        >>> d = Bicycle.benchmark().to_dict()
        >>> Bicycle.from_dict({**d, "c": 0.06}, name="short trail")["c"]
        0.06
        >>> Bicycle.from_dict({"rear_wheel": {"r": 0.3, "x": 1.0}})
        Traceback (most recent call last):
        ...
        bikestab.InvalidParameterError: unknown parameter rear_wheel.x; allowed in [rear_wheel]: r, m, Ixx, Iyy
        >>> Bicycle.from_dict(d, uncertainty={"w": 0.002}).uncertainty
        {'w': 0.002}
        """
        if extra not in ("error", "warn"):
            raise invalid("extra", extra, ("error", "warn"))
        params = dict(params)
        stds = dict(params.pop("uncertainty", None) or {})
        stds.update(uncertainty or {})
        flat = _flatten(params)
        if extra == "warn":
            flat = _drop_extra(flat, "parameter dict")
        return cls(flat, name=name or str(params.get("name", "bicycle")), uncertainty=stds, strict=strict)

    @classmethod
    def from_bicycleparameters(cls, obj: Any, name: str | None = None, *, strict: bool | float = _K) -> Bicycle:
        """Build from a BicycleParameters object or parameter dict.

        Parameters
        ----------
        obj : bicycleparameters.Bicycle, ParameterSet or Mapping
            A BP ``Bicycle`` (its benchmark parameters, ``uncertainties`` numbers whose
            ``std_dev`` is kept), a ``Meijaard2007ParameterSet`` (or a parameter set that
            converts itself to ``Meijaard2007``, e.g. ``Moore2019ParameterSet``), or a dict
            of benchmark names to floats or ufloats. BP's extra names (``v``, ``IRzz``,
            ``yB``, ...) are ignored with a :class:`~bikestab.errors.ParameterFileWarning`.
        name : str, optional
            The name (default the BP bicycle's name, else ``"bicycle"``).
        strict : bool or float, optional
            See :class:`Bicycle` (triangle violations: ``k`` standard uncertainties, default 3; False: any).

        Returns
        -------
        Bicycle
            The validated parameter set, with the uncertainties the source gives.

        Raises
        ------
        TypeError
            On an object of another kind.
        ValueError
            On a missing or invalid parameter.

        Examples
        --------
        >>> d = Bicycle.benchmark().to_dict()
        >>> Bicycle.from_bicycleparameters(d) == Bicycle.benchmark()
        True
        """
        values, bp_name = _bp.bp_object_values(obj)
        flat = _drop_extra({k: v for k, v in values.items() if k != "v"}, "bicycleparameters input")
        return cls(flat, name=name or bp_name or "bicycle", strict=strict)

    @classmethod
    def benchmark(cls) -> Bicycle:
        """The benchmark bicycle of Meijaard et al. (2007), doi:10.1098/rspa.2007.1857, Table 1.

        Returns
        -------
        Bicycle
            Named ``"benchmark"``: wheelbase ``w = 1.02`` m, trail ``c = 0.08`` m, steer
            axis tilt ``lam = pi/10`` rad.

        Examples
        --------
        >>> bike = Bicycle.benchmark()
        >>> bike["w"], bike["c"], bike["mB"]
        (1.02, 0.08, 85.0)
        """
        return cls.named("benchmark")

    @classmethod
    def named(cls, name: str) -> Bicycle:
        """The bicycle of a bundled vehicle.

        Parameters
        ----------
        name : str
            One of :func:`bundled_names`.

        Returns
        -------
        Bicycle
            Its benchmark parameters (the vehicle file's tyre, compliance and damper
            tables are not part of a Bicycle: see :class:`bikestab.Vehicle`).

        Raises
        ------
        ValueError
            If no bundled vehicle has this name.

        Examples
        --------
        >>> bike = Bicycle.named("electra_glide")
        >>> bike.name, bike["w"], round(bike["lam"], 6)
        ('electra_glide', 1.5621, 0.535816)
        """
        names = bundled_names()
        if name not in names:
            raise ValueError(f"no bundled bicycle {name!r}; bundled: {', '.join(names)}")
        path = resources.files("bikestab") / "data" / "vehicles" / f"{name}.toml"
        return cls._from_toml_text(path.read_text(encoding="utf-8"), f"bundled {name}", name)

    @classmethod
    def from_file(cls, path: str | Path, *, strict: bool | float = _K) -> Bicycle:
        """Read a parameter file.

        Parameters
        ----------
        path : str or pathlib.Path
            The file. Formats, by extension: ``.toml`` (the layout of the bundled vehicle files
            and of :meth:`to_toml`, or flat benchmark names), ``.yml``/``.yaml``
            (BicycleParameters' flat parameter sets), ``.txt`` (BicycleParameters'
            ``*Benchmark.txt``: ``name = value+/-uncertainty``). SI units.
        strict : bool or float, optional
            See :class:`Bicycle` (triangle violations: ``k`` standard uncertainties, default 3; False: any).

        Returns
        -------
        Bicycle
            Named after the file's ``name`` key, else the file stem (without
            ``Benchmark`` for ``.txt``). The ``+/-`` uncertainties of a ``.txt`` file are
            kept (:attr:`uncertainty`). BicycleParameters' files (``.txt``, ``.yml``: flat,
            or ``parameterization:`` / ``values:`` with ``benchmark`` or ``principal``, the
            latter converted by ``bicycleparameters``) may carry names bikestab does not
            use (``IRzz``, ``yB``, ...): they are ignored with a
            :class:`~bikestab.errors.ParameterFileWarning` naming them.

        Raises
        ------
        ValueError
            If the file does not exist, has an unknown extension, is malformed (the
            message names the file and line) or holds an invalid parameter set.

        Examples
        --------
        >>> import tempfile, pathlib
        >>> with tempfile.TemporaryDirectory() as d:
        ...     p = pathlib.Path(d) / "mine.toml"
        ...     _ = p.write_text(Bicycle.benchmark().replace(c=0.06).to_toml())
        ...     bike = Bicycle.from_file(p)
        >>> bike.name, bike["c"]
        ('benchmark', 0.06)
        """
        p = Path(path)
        text = read_text(p, "parameter file")
        suffix = p.suffix.lower()
        stem = p.stem
        if suffix == ".toml":
            return cls._from_toml_text(text, str(p), stem, strict)
        if suffix in (".yml", ".yaml"):
            return cls._from_yaml_text(text, str(p), stem, strict)
        if suffix == ".txt":
            return cls._from_benchmark_txt(text, str(p), stem.removesuffix("Benchmark") or stem, strict)
        raise ValueError(f"{p}: unknown parameter file type {suffix!r} (use .toml, .yml or .txt)")

    @classmethod
    def _from_toml_text(cls, text: str, where: str, default_name: str, strict: bool | float = _K) -> Bicycle:
        doc = parse_toml(text, where)
        try:
            return cls.from_dict(doc, name=str(doc.get("name", default_name)), strict=strict)
        except (ValueError, TypeError) as e:
            raise _located(e, where) from None

    @classmethod
    def _from_yaml_text(cls, text: str, where: str, default_name: str, strict: bool | float = _K) -> Bicycle:
        doc = load_yaml(text, where)
        if not isinstance(doc, dict):
            raise ValueError(f"{where}: expected a mapping of parameter names to values")
        try:
            values = _bp.unwrap_bp_yaml(doc, where)
            flat = _drop_extra({k: v for k, v in _flatten(values).items() if k not in _IGNORED_KEYS}, where)
            return cls(flat, name=str(doc.get("name", default_name)), strict=strict)
        except (ValueError, TypeError) as e:
            raise _located(e, where) from None

    @classmethod
    def _from_benchmark_txt(cls, text: str, where: str, default_name: str, strict: bool | float = _K) -> Bicycle:
        values, stds = _bp.parse_benchmark_txt(text, where)
        try:
            flat = _drop_extra({k: v for k, v in values.items() if k not in _IGNORED_KEYS}, where)
            return cls(flat, name=default_name, uncertainty={k: v for k, v in stds.items() if k in flat}, strict=strict)
        except (ValueError, TypeError) as e:
            raise _located(e, where) from None

    # -- access -------------------------------------------------------------------
    def __getitem__(self, key: str) -> float:
        try:
            return float(self._values[PARAMETER_NAMES.index(key)])
        except ValueError:
            raise KeyError(key) from None

    @property
    def values(self) -> np.ndarray:
        """The 26 values in the order of :data:`PARAMETER_NAMES` [SI units].

        ndarray of float, shape (26,), read-only.
        """
        return self._values

    @property
    def triangle_tolerance(self) -> float:
        """The excess over a triangle inequality [kg m^2] accepted (0: none; inf: any, ``strict=False``)."""
        return self._triangle_tolerance

    @property
    def core_row(self) -> np.ndarray:
        """The parameter row of the core: ``(1, 26)``, or ``(1, 27)`` with :attr:`triangle_tolerance` last."""
        t = self._triangle_tolerance
        return self._values.reshape(1, -1) if t == 0 else np.append(self._values, t).reshape(1, -1)

    @property
    def uncertainty(self) -> dict[str, float]:
        """Standard uncertainties the source gave, by parameter name [SI units].

        dict[str, float]: only the names that have one (a copy). Read from ``+/-`` in
        ``.txt`` files, ``uncertainties`` numbers, or ``uncertainty=``; :meth:`replace`
        drops the uncertainty of each parameter it changes.
        """
        return dict(self._uncertainty)

    def to_dict(self, uncertainty: bool = False) -> dict[str, Any]:
        """The parameters as a plain dictionary.

        Parameters
        ----------
        uncertainty : bool, optional
            If True, add the key ``"uncertainty"``: the dict of :attr:`uncertainty`
            (:meth:`from_dict` reads it back).

        Returns
        -------
        dict[str, float]
            The 26 flat benchmark names of :data:`PARAMETER_NAMES` to their values [SI units]
            (and ``"uncertainty"`` if asked for).

        Examples
        --------
        >>> d = Bicycle.benchmark().to_dict()
        >>> len(d), d["rF"], d["IBxz"]
        (26, 0.35, 2.4)
        >>> Bicycle.from_dict(d, uncertainty={"c": 0.001}).to_dict(uncertainty=True)["uncertainty"]
        {'c': 0.001}
        """
        out: dict[str, Any] = {k: float(v) for k, v in zip(PARAMETER_NAMES, self._values, strict=True)}
        if uncertainty:
            out["uncertainty"] = self.uncertainty
        return out

    def replace(self, **changes: float) -> Bicycle:
        """A copy with some parameters changed (validated).

        Parameters
        ----------
        **changes : float
            Benchmark names to new values [SI units], e.g. ``c=0.06`` (trail [m]).

        Returns
        -------
        Bicycle
            The changed copy, with the same name; a changed parameter loses its
            uncertainty, the others keep theirs.

        Raises
        ------
        ValueError
            On an unknown name or an invalid resulting parameter set.

        Examples
        --------
        >>> bike = Bicycle.benchmark().replace(c=0.06, mB=70.0)
        >>> bike["c"], bike["mB"]
        (0.06, 70.0)
        """
        d = self.to_dict()
        unknown = [k for k in changes if k not in d]
        if unknown:
            raise _unknown(unknown, changes, PARAMETER_NAMES)
        d.update(changes)
        kept = {k: u for k, u in self._uncertainty.items() if k not in changes}
        return Bicycle(d, name=self.name, uncertainty=kept, strict=self._strict)

    def add_mass(
        self,
        body: str = "rear_frame",
        m: float = 0.0,
        x: float = 0.0,
        z: float = 0.0,
        inertia: tuple[float, float, float, float] | Mapping[str, Any] | None = None,
    ) -> Bicycle:
        """A copy with a rigid lumped mass attached to a frame.

        The body's mass, centre of mass and inertia tensor are recomputed exactly by the
        parallel-axis theorem (in the Rust core): ``m' = m_b + m``, ``x' = (m_b x_b + m x)
        / m'`` (likewise z), and both inertia tensors are moved to the new centre and
        added. A negative ``m`` with negated inertia removes a mass added before.

        Parameters
        ----------
        body : {"rear_frame", "front_frame"}
            The body the mass is fixed to (B or H of the benchmark).
        m : float
            The mass [kg]; negative removes a mass (the body's mass must stay > 0).
        x, z : float
            Position of the mass's centre [m] (x forward, z down, from the rear contact).
        inertia : tuple of 4 float, mapping or None, optional
            None (point mass), ``(Ixx, Iyy, Izz, Ixz)`` about the mass's own centre
            [kg m^2], or ``{"box": (lx, ly, lz)}`` for a uniform box with edges [m] >= 0
            (add ``"pitch": angle`` [rad] to tilt its ``lx`` edge nose up about y, e.g.
            along a frame tube).

        Returns
        -------
        Bicycle
            The changed copy, with the same name.

        Raises
        ------
        ValueError
            On an unknown body, a malformed ``inertia``, a negative box edge or an
            invalid resulting body.
        TypeError
            On a value that is not a real number.

        Examples
        --------
        >>> bike = Bicycle.benchmark()
        >>> ebike = bike.add_mass("rear_frame", m=4.0, x=0.6, z=-0.5)
        >>> round(ebike["mB"], 3), round(ebike["xB"], 4)
        (89.0, 0.3135)
        >>> back = ebike.add_mass("rear_frame", m=-4.0, x=0.6, z=-0.5)
        >>> bool(np.allclose(back.values, bike.values, rtol=1e-13, atol=0))
        True
        """
        check_mass_arguments(body, inertia)
        if inertia is None:
            tensor = (0.0, 0.0, 0.0, 0.0)
        elif isinstance(inertia, Mapping):
            if "box" not in inertia or not set(inertia) <= {"box", "pitch"}:
                raise ValueError(
                    f"inertia mapping must be {{'box': (lx, ly, lz)[, 'pitch': rad]}}, got keys {list(inertia)}"
                )
            lx, ly, lz = (_as_float("box edge", e) for e in inertia["box"])
            if min(lx, ly, lz) < 0:
                raise ValueError(f"box edges {(lx, ly, lz)}: must be >= 0 m")
            pitch = _as_float("pitch", inertia.get("pitch", 0.0))
            tensor = _core.design_box_inertia(_as_float("m", m), lx, ly, lz, pitch)
        else:
            tensor = tuple(_as_float("inertia", t) for t in inertia)  # type: ignore[assignment]
            if len(tensor) != 4:
                raise ValueError("inertia must be (Ixx, Iyy, Izz, Ixz)")
        values = _core.design_add_mass(
            self.core_row, body, _as_float("m", m), _as_float("x", x), _as_float("z", z), tensor
        )
        return self._changed(values)

    def add_rider(self, rider: Any) -> Bicycle:
        """A copy with a rider (a :class:`bikestab.rider.Rider`) attached to the rear frame.

        Parameters
        ----------
        rider : Rider
            Mass, centre of mass and inertia: numbers, :meth:`Rider.from_yeadon
            <bikestab.rider.Rider.from_yeadon>` or :meth:`Rider.seated <bikestab.rider.Rider.seated>`.

        Returns
        -------
        Bicycle
            The rear frame combined exactly with the rider (:func:`bikestab.rider.add_rider`).

        Examples
        --------
        >>> from bikestab.rider import Rider
        >>> Bicycle.benchmark().add_rider(Rider(15.0, 0.3, -0.9, (0.0, 0.0, 0.0, 0.0)))["mB"]
        100.0
        """
        return _add_rider(self, rider)  # type: ignore[no-any-return]

    def add_hub_motor(self, wheel: str = "rear", m: float = 0.0, Ixx: float = 0.0, Iyy: float = 0.0) -> Bicycle:  # noqa: N803
        """A copy with a hub motor in a wheel.

        The motor sits on the axle: ``m``, ``Ixx`` and ``Iyy`` add to the wheel's mass and
        inertias (``mF' = mF + m``, ``IFxx' = IFxx + Ixx``, ``IFyy' = IFyy + Iyy`` for the
        front wheel); the wheel stays axisymmetric.

        Parameters
        ----------
        wheel : {"rear", "front"}
            The wheel (R or F of the benchmark).
        m : float
            Motor mass [kg].
        Ixx : float
            Diametral inertia about the axle centre [kg m^2].
        Iyy : float
            Polar inertia about the axle [kg m^2].

        Returns
        -------
        Bicycle
            The changed copy, with the same name.

        Raises
        ------
        ValueError
            On an unknown wheel or an invalid resulting wheel.
        TypeError
            On a value that is not a real number.

        Examples
        --------
        >>> Bicycle.benchmark().add_hub_motor("front", m=3.0, Ixx=0.02, Iyy=0.03)["mF"]
        6.0
        """
        values = _core.design_add_hub_motor(
            self.core_row,
            wheel,
            _as_float("m", m),
            _as_float("Ixx", Ixx),
            _as_float("Iyy", Iyy),
        )
        return self._changed(values)

    def _changed(self, values: Any) -> Bicycle:
        """A copy with new values; uncertainties kept for the values that did not change."""
        new = dict(zip(PARAMETER_NAMES, (float(v) for v in values), strict=True))
        kept = {k: u for k, u in self._uncertainty.items() if new[k] == self[k]}
        return Bicycle(new, name=self.name, uncertainty=kept, strict=self._strict)

    def to_toml(self) -> str:
        """The parameter set as text in the nested TOML layout that :meth:`from_file` reads.

        Returns
        -------
        str
            ``name``, ``w, c, lam, g`` and the tables ``[rear_wheel]``, ``[rear_frame]``,
            ``[front_frame]``, ``[front_wheel]`` [SI units], and ``[uncertainty]`` (name =
            standard uncertainty) if the bicycle has any; values round-trip exactly.

        Examples
        --------
        >>> for line in Bicycle.benchmark().to_toml().splitlines()[:4]:
        ...     print(line)
        name = "benchmark"
        w = 1.02
        c = 0.08
        lam = 0.3141592653589793
        """
        lines = [f'name = "{self.name}"']
        lines += [f"{k} = {self[k]!r}" for k in ("w", "c", "lam", "g")]
        for table, letter in _BODIES.items():
            lines.append(f"[{table}]")
            lines += [f"{k} = {self[v]!r}" for k, v in _BODY_KEYS[letter].items()]
        if self._uncertainty:
            lines.append("[uncertainty]")
            lines += [f"{k} = {u!r}" for k, u in self._uncertainty.items()]
        return "\n".join(lines) + "\n"

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Bicycle) and bool(np.array_equal(self._values, other._values))

    def __hash__(self) -> int:
        return hash(self._values.tobytes())

    def __repr__(self) -> str:
        def show(k: str) -> str:
            u = self._uncertainty.get(k)
            return f"{k}={self[k]:.6g}" + (f"+/-{u:.2g}" if u is not None else "")

        more = f", {len(self._uncertainty)} with uncertainty" if self._uncertainty else ""
        return f"Bicycle({self.name!r}, {show('w')}, {show('c')}, {show('lam')}, ...{more})"

    def _repr_html_(self) -> str:
        return _html.bicycle(self)


def _located(e: Exception, where: str) -> Exception:
    """``e`` with ``where`` (the file) in front of its message; an InvalidParameterError
    keeps its field, value and allowed range."""
    if isinstance(e, InvalidParameterError):
        return invalid(e.field, e.value, e.allowed, f"{where}: {e}")
    return type(e)(f"{where}: {e}")


def _drop_extra(flat: Mapping[str, Any], where: str) -> dict[str, Any]:
    """``flat`` without names bikestab does not use, with a ParameterFileWarning naming them."""
    extra = [k for k in flat if k not in PARAMETER_NAMES]
    if extra:
        warnings.warn(
            f"{where}: ignored parameter(s) bikestab does not use: {', '.join(extra)}",
            ParameterFileWarning,
            stacklevel=3,
        )
    return {k: v for k, v in flat.items() if k in PARAMETER_NAMES}


def _flatten(params: Mapping[str, Any]) -> dict[str, Any]:
    flat: dict[str, Any] = {}
    for key, value in params.items():
        if key in _BODIES:
            if not isinstance(value, Mapping):
                raise ValueError(f"[{key}] must be a table of body parameters")
            allowed = _BODY_KEYS[_BODIES[key]]
            for sub, v in value.items():
                if sub not in allowed:
                    raise invalid(
                        f"{key}.{sub}",
                        v,
                        tuple(allowed),
                        f"unknown parameter {key}.{sub}; allowed in [{key}]: {', '.join(allowed)}",
                    )
                flat[allowed[sub]] = v
        elif key in _IGNORED_KEYS or (key in VEHICLE_TABLES and isinstance(value, Mapping)):
            continue
        else:
            flat[key] = value
    return flat


def bundled_names() -> list[str]:
    """Names of the vehicles shipped with bikestab.

    Returns
    -------
    list of str
        Sorted names, each accepted by :meth:`Bicycle.named` and :meth:`bikestab.Vehicle.named`.

    Examples
    --------
    >>> bundled_names()
    ['benchmark', 'browser_jason', 'electra_glide', 'pista_rider']
    """
    data = resources.files("bikestab") / "data" / "vehicles"
    return sorted(p.name[:-5] for p in data.iterdir() if p.name.endswith(".toml"))


def as_parameter_array(bikes: Any) -> np.ndarray:
    """Stack bicycles into one parameter array.

    Parameters
    ----------
    bikes : Bicycle, sequence of Bicycle, ndarray or mapping
        A :class:`Bicycle`, a sequence of them, a ``(n, 26)`` (or ``(26,)``) array in the
        order of :data:`PARAMETER_NAMES`, or a mapping of parameter names to arrays
        (broadcast together; missing names are taken from the benchmark bicycle).

    Returns
    -------
    ndarray of float, shape (n_bikes, 26) or (n_bikes, 27)
        C-contiguous parameters [SI units] (not validated here); 27 columns when a
        bicycle carries a :attr:`Bicycle.triangle_tolerance` (its last column).

    Raises
    ------
    ValueError
        On an unknown name in a mapping.
    TypeError
        On a sequence that does not hold only Bicycle objects.

    Examples
    --------
    >>> as_parameter_array({"c": [0.06, 0.08], "mB": 85.0})[:, :3].round(4).tolist()
    [[1.02, 0.06, 0.3142], [1.02, 0.08, 0.3142]]
    """
    if isinstance(bikes, Bicycle):
        return bikes.core_row
    if isinstance(bikes, Mapping):
        unknown = [k for k in bikes if k not in PARAMETER_NAMES]
        if unknown:
            raise invalid(
                unknown[0],
                bikes[unknown[0]],
                PARAMETER_NAMES,
                f"unknown parameter(s) {unknown}; allowed: {', '.join(PARAMETER_NAMES)}",
            )
        base = Bicycle.benchmark().to_dict()
        cols = parameter_columns({k: bikes.get(k, base[k]) for k in PARAMETER_NAMES})
        return np.ascontiguousarray(np.stack([c.ravel() for c in cols], axis=1))
    if isinstance(bikes, np.ndarray):
        arr = np.ascontiguousarray(bikes, dtype=float)
        if arr.ndim == 1:
            arr = arr.reshape(1, -1)
        return arr
    items = list(bikes)
    if not all(isinstance(b, Bicycle) for b in items):
        raise TypeError("expected Bicycle objects, a (n, 26) array or a mapping of arrays")
    if not items:
        return np.empty((0, len(PARAMETER_NAMES)))
    rows, tol = np.stack([b.values for b in items]), [b.triangle_tolerance for b in items]
    return np.ascontiguousarray(np.column_stack([rows, tol])) if any(tol) else rows
