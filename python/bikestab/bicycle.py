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

import re
import tomllib
from collections.abc import Mapping
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np

from bikestab import _core

#: Benchmark parameter names, in the order of every parameter array.
PARAMETER_NAMES: tuple[str, ...] = tuple(_core.bicycle_names())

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
#: Keys tolerated in files and ignored: metadata, and the speed BicycleParameters stores.
_IGNORED_KEYS = {"name", "v", "units", "description", "source"}
#: Tables of a vehicle file that describe more than the bicycle (read by
#: :class:`bikestab.vehicle.Vehicle`, skipped here); any other table still raises.
VEHICLE_TABLES = ("tyre", "compliance", "steering", "saddle")


def _as_float(name: str, value: Any) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.floating, np.integer)):
        raise TypeError(f"{name} must be a real number, got {type(value).__name__}: {value!r}")
    return float(value)


class Bicycle:
    """An immutable, validated set of benchmark parameters.

    Examples
    --------
    >>> bike = Bicycle.benchmark()
    >>> bike["mB"], round(bike["lam"], 6)
    (85.0, 0.314159)
    >>> bike.replace(c=0.06)["c"]
    0.06
    """

    __slots__ = ("_values", "name")

    def __init__(self, values: Mapping[str, float], name: str = "bicycle") -> None:
        missing = [k for k in PARAMETER_NAMES if k not in values]
        unknown = [k for k in values if k not in PARAMETER_NAMES]
        if unknown:
            raise ValueError(
                f"unknown parameter(s) {', '.join(map(repr, unknown))}; allowed names: {', '.join(PARAMETER_NAMES)}"
            )
        if missing:
            raise ValueError(f"missing parameter(s): {', '.join(missing)}")
        vals = np.array([_as_float(k, values[k]) for k in PARAMETER_NAMES], dtype=float)
        _core.validate_bicycles(vals.reshape(1, -1))
        vals.flags.writeable = False
        self._values = vals
        self.name = name

    # -- construction -------------------------------------------------------------
    @classmethod
    def from_dict(cls, params: Mapping[str, Any], name: str | None = None) -> Bicycle:
        """Build from flat benchmark names (``w, c, lam, g, rR, mR, ...``) or the nested
        TOML layout (``rear_wheel.r``, ``rear_frame.Ixz``, ...). Unknown names raise."""
        flat = _flatten(params)
        return cls(flat, name=name or str(params.get("name", "bicycle")))

    @classmethod
    def benchmark(cls) -> Bicycle:
        """The benchmark bicycle of Meijaard et al. (2007), Table 1."""
        return cls.named("benchmark")

    @classmethod
    def named(cls, name: str) -> Bicycle:
        """A bundled vehicle by name: see :func:`bundled_names`."""
        names = bundled_names()
        if name not in names:
            raise ValueError(f"no bundled bicycle {name!r}; bundled: {', '.join(names)}")
        path = resources.files("bikestab") / "data" / "vehicles" / f"{name}.toml"
        return cls._from_toml_text(path.read_text(encoding="utf-8"), f"bundled {name}", name)

    @classmethod
    def from_file(cls, path: str | Path) -> Bicycle:
        """Read a parameter file.

        Formats, by extension: ``.toml`` (the layout of the bundled vehicle files, or flat
        benchmark names), ``.yml``/``.yaml`` (BicycleParameters' flat parameter sets),
        ``.txt`` (BicycleParameters' ``*Benchmark.txt``: ``name = value+/-uncertainty``).
        Malformed files raise ValueError naming the file and line.
        """
        p = Path(path)
        if not p.is_file():
            raise ValueError(f"no such parameter file: {p}")
        text = p.read_text(encoding="utf-8")
        suffix = p.suffix.lower()
        stem = p.stem
        if suffix == ".toml":
            return cls._from_toml_text(text, str(p), stem)
        if suffix in (".yml", ".yaml"):
            return cls._from_yaml_text(text, str(p), stem)
        if suffix == ".txt":
            return cls._from_benchmark_txt(text, str(p), stem.removesuffix("Benchmark") or stem)
        raise ValueError(f"{p}: unknown parameter file type {suffix!r} (use .toml, .yml or .txt)")

    @classmethod
    def _from_toml_text(cls, text: str, where: str, default_name: str) -> Bicycle:
        try:
            doc = tomllib.loads(text)
        except tomllib.TOMLDecodeError as e:
            raise ValueError(f"{where}: malformed TOML: {e}") from None
        try:
            return cls.from_dict(doc, name=str(doc.get("name", default_name)))
        except (ValueError, TypeError) as e:
            raise type(e)(f"{where}: {e}") from None

    @classmethod
    def _from_yaml_text(cls, text: str, where: str, default_name: str) -> Bicycle:
        import yaml

        try:
            doc = yaml.safe_load(text)
        except yaml.YAMLError as e:
            raise ValueError(f"{where}: malformed YAML: {e}") from None
        if not isinstance(doc, dict):
            raise ValueError(f"{where}: expected a mapping of parameter names to values")
        try:
            return cls.from_dict(doc, name=str(doc.get("name", default_name)))
        except (ValueError, TypeError) as e:
            raise type(e)(f"{where}: {e}") from None

    @classmethod
    def _from_benchmark_txt(cls, text: str, where: str, default_name: str) -> Bicycle:
        values: dict[str, float] = {}
        for lineno, raw in enumerate(text.splitlines(), start=1):
            line = raw.split("#", 1)[0].strip()
            if not line:
                continue
            key, sep, rest = line.partition("=")
            key, rest = key.strip(), rest.strip()
            try:
                if not sep or not key:
                    raise ValueError
                value = _txt_value(rest)
            except ValueError:
                raise ValueError(
                    f"{where}, line {lineno}: expected 'name = value' or 'name = value+/-uncertainty', got {raw!r}"
                ) from None
            if key in values:
                raise ValueError(f"{where}, line {lineno}: {key} given twice")
            values[key] = value
        try:
            return cls.from_dict(values, name=default_name)
        except (ValueError, TypeError) as e:
            raise type(e)(f"{where}: {e}") from None

    # -- access -------------------------------------------------------------------
    def __getitem__(self, key: str) -> float:
        try:
            return float(self._values[PARAMETER_NAMES.index(key)])
        except ValueError:
            raise KeyError(key) from None

    @property
    def values(self) -> np.ndarray:
        """The 26 values in the order of :data:`PARAMETER_NAMES` (read-only array)."""
        return self._values

    def to_dict(self) -> dict[str, float]:
        """Flat benchmark names to values."""
        return {k: float(v) for k, v in zip(PARAMETER_NAMES, self._values, strict=True)}

    def replace(self, **changes: float) -> Bicycle:
        """A copy with some parameters changed (validated), e.g. ``bike.replace(c=0.06)``."""
        d = self.to_dict()
        unknown = [k for k in changes if k not in d]
        if unknown:
            raise ValueError(
                f"unknown parameter(s) {', '.join(map(repr, unknown))}; allowed names: {', '.join(PARAMETER_NAMES)}"
            )
        d.update(changes)
        return Bicycle(d, name=self.name)

    def add_mass(
        self,
        body: str = "rear_frame",
        m: float = 0.0,
        x: float = 0.0,
        z: float = 0.0,
        inertia: tuple[float, float, float, float] | Mapping[str, Any] | None = None,
    ) -> Bicycle:
        """A copy with a rigid lumped mass attached to ``body`` (``"rear_frame"`` or
        ``"front_frame"``) at ``(x, z)`` [m]: the body's mass, centre of mass and inertia
        tensor are recomputed exactly by the parallel-axis theorem (in the Rust core).

        ``inertia``: None (point mass), ``(Ixx, Iyy, Izz, Ixz)`` about the mass's own
        centre [kg m^2], or ``{"box": (lx, ly, lz)}`` for a uniform box [m] (add ``"pitch": angle`` [rad] to
        tilt its ``lx`` edge nose up about y, e.g. along a frame tube). A negative
        ``m`` with negated inertia removes a mass added before.

        >>> bike = Bicycle.benchmark()
        >>> ebike = bike.add_mass("rear_frame", m=4.0, x=0.6, z=-0.5)
        >>> round(ebike["mB"], 3), round(ebike["xB"], 4)
        (89.0, 0.3135)
        >>> back = ebike.add_mass("rear_frame", m=-4.0, x=0.6, z=-0.5)
        >>> bool(np.allclose(back.values, bike.values, rtol=1e-13, atol=0))
        True
        """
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
            self._values.reshape(1, -1), body, _as_float("m", m), _as_float("x", x), _as_float("z", z), tensor
        )
        return Bicycle(dict(zip(PARAMETER_NAMES, values, strict=True)), name=self.name)

    def add_hub_motor(self, wheel: str = "rear", m: float = 0.0, Ixx: float = 0.0, Iyy: float = 0.0) -> Bicycle:  # noqa: N803
        """A copy with a hub motor of mass ``m`` [kg], diametral inertia ``Ixx`` and polar
        inertia ``Iyy`` [kg m^2] (about the axle) in the ``"front"`` or ``"rear"`` wheel.

        >>> Bicycle.benchmark().add_hub_motor("front", m=3.0, Ixx=0.02, Iyy=0.03)["mF"]
        6.0
        """
        values = _core.design_add_hub_motor(
            self._values.reshape(1, -1),
            wheel,
            _as_float("m", m),
            _as_float("Ixx", Ixx),
            _as_float("Iyy", Iyy),
        )
        return Bicycle(dict(zip(PARAMETER_NAMES, values, strict=True)), name=self.name)

    def to_toml(self) -> str:
        """The parameter set in the nested TOML layout that :meth:`from_file` reads."""
        lines = [f'name = "{self.name}"']
        lines += [f"{k} = {self[k]!r}" for k in ("w", "c", "lam", "g")]
        for table, letter in _BODIES.items():
            lines.append(f"[{table}]")
            lines += [f"{k} = {self[v]!r}" for k, v in _BODY_KEYS[letter].items()]
        return "\n".join(lines) + "\n"

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Bicycle) and bool(np.array_equal(self._values, other._values))

    def __hash__(self) -> int:
        return hash(self._values.tobytes())

    def __repr__(self) -> str:
        return f"Bicycle({self.name!r}, w={self['w']}, c={self['c']}, lam={self['lam']:.6g}, ...)"


#: A value as the ``uncertainties`` package prints it: ``0.5+/-0.1``, ``0.5 +/- 0.1``,
#: ``0.5``, or with a shared exponent ``(1.20+/-0.10)e-05``.
_UFLOAT = re.compile(r"^\(\s*([^()]+?)\s*\+/-\s*[^()]+\)\s*([eE][-+]?\d+)$|^([^()]+?)(?:\s*\+/-.*)?$")


def _txt_value(text: str) -> float:
    """The nominal value of one BicycleParameters text value; several comma-separated
    values are averaged, as ``bicycleparameters.io.load_parameter_text_file`` does."""
    values = []
    for item in text.split(","):
        m = _UFLOAT.match(item.strip())
        if m is None:
            raise ValueError(item)
        values.append(float(m[1] + m[2]) if m[1] is not None else float(m[3]))
    return float(np.mean(values))


def _flatten(params: Mapping[str, Any]) -> dict[str, Any]:
    flat: dict[str, Any] = {}
    for key, value in params.items():
        if key in _BODIES:
            if not isinstance(value, Mapping):
                raise ValueError(f"[{key}] must be a table of body parameters")
            allowed = _BODY_KEYS[_BODIES[key]]
            for sub, v in value.items():
                if sub not in allowed:
                    raise ValueError(f"unknown parameter {key}.{sub}; allowed in [{key}]: {', '.join(allowed)}")
                flat[allowed[sub]] = v
        elif key in _IGNORED_KEYS or (key in VEHICLE_TABLES and isinstance(value, Mapping)):
            continue
        else:
            flat[key] = value
    return flat


def bundled_names() -> list[str]:
    """Names of the vehicles shipped with bikestab."""
    data = resources.files("bikestab") / "data" / "vehicles"
    return sorted(p.name[:-5] for p in data.iterdir() if p.name.endswith(".toml"))


def as_parameter_array(bikes: Any) -> np.ndarray:
    """Stack bicycles into a ``(n, 26)`` array.

    Accepts a :class:`Bicycle`, a sequence of them, a ``(n, 26)`` array in the order of
    :data:`PARAMETER_NAMES`, or a mapping of parameter names to arrays (broadcast together;
    missing names are taken from the benchmark bicycle).
    """
    if isinstance(bikes, Bicycle):
        return bikes.values.reshape(1, -1)
    if isinstance(bikes, Mapping):
        unknown = [k for k in bikes if k not in PARAMETER_NAMES]
        if unknown:
            raise ValueError(f"unknown parameter(s) {unknown}; allowed: {', '.join(PARAMETER_NAMES)}")
        base = Bicycle.benchmark().to_dict()
        cols = np.broadcast_arrays(*[np.asarray(bikes.get(k, base[k]), float) for k in PARAMETER_NAMES])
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
    return np.stack([b.values for b in items])
