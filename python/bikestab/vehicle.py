"""A vehicle file: the bicycle (benchmark parameters) plus what the extended model needs.

A vehicle file is a bicycle TOML file (the layout :meth:`Bicycle.from_file` reads) with
optional extra tables::

    [tyre]        C_alpha, C_gamma, C_Malpha, C_Mgamma, C_Mx, sigma_alpha[, sigma_gamma]
    [compliance]  k_beta, c_beta, h_beta
    [steering]    c_delta            # steering damper [N m s/rad]
    [saddle]      x, z               # where a saddle force acts [m]

Any other table, and unknown keys inside these, raise ValueError.
"""

from __future__ import annotations

import tomllib
from importlib import resources
from pathlib import Path
from typing import Any, NamedTuple

from bikestab.bicycle import Bicycle, bundled_names
from bikestab.extended import Extended
from bikestab.tyres import Compliance, Tyre


class Vehicle(NamedTuple):
    """A bicycle with its tyre, compliance, steering damper and saddle point; unpacks as
    ``bike, tyre, compliance, c_delta = vehicle(name)[:4]``.

    >>> v = Vehicle.named("electra_glide")
    >>> round(v.bike["lam"] * 180 / 3.141592653589793, 2), round(v.c_delta, 4)
    (30.7, 3.8194)
    >>> Vehicle.named("benchmark").tyre is None
    True
    """

    bike: Bicycle
    tyre: Tyre | None
    compliance: Compliance | None
    c_delta: float
    saddle: tuple[float, float] | None

    @classmethod
    def named(cls, name: str) -> Vehicle:
        """A bundled vehicle (see :func:`bikestab.bundled_names`)."""
        if name not in bundled_names():
            raise ValueError(f"no bundled vehicle {name!r}; bundled: {', '.join(bundled_names())}")
        path = resources.files("bikestab") / "data" / "vehicles" / f"{name}.toml"
        return cls._from_text(path.read_text(encoding="utf-8"), f"bundled {name}", name)

    @classmethod
    def from_file(cls, path: str | Path) -> Vehicle:
        """Read a vehicle (or plain bicycle) TOML file."""
        p = Path(path)
        if not p.is_file():
            raise ValueError(f"no such vehicle file: {p}")
        return cls._from_text(p.read_text(encoding="utf-8"), str(p), p.stem)

    @classmethod
    def _from_text(cls, text: str, where: str, default_name: str) -> Vehicle:
        bike = Bicycle._from_toml_text(text, where, default_name)
        doc = tomllib.loads(text)
        try:
            tyre = Tyre.from_dict(_table(doc, "tyre")) if "tyre" in doc else None
            compliance = Compliance.from_dict(_table(doc, "compliance")) if "compliance" in doc else None
            steering = _table(doc, "steering") if "steering" in doc else {"c_delta": 0.0}
            _only(steering, "steering", ("c_delta",))
            c_delta = float(steering.get("c_delta", 0.0))
            saddle = None
            if "saddle" in doc:
                s = _table(doc, "saddle")
                _only(s, "saddle", ("x", "z"))
                saddle = (float(s["x"]), float(s["z"]))
        except (ValueError, TypeError, KeyError) as e:
            raise ValueError(f"{where}: {e}") from None
        if c_delta < 0:
            raise ValueError(f"{where}: steering.c_delta = {c_delta} must be >= 0 N m s/rad")
        return cls(bike, tyre, compliance, c_delta, saddle)

    def extended(self, rigid_front: bool = False) -> Extended:
        """The extended model of this vehicle (its own tyre, compliance and damper; the
        nominal Doria & Roa values for whatever the file does not give)."""
        return Extended(
            self.bike,
            tyre=self.tyre,
            compliance=None if rigid_front else self.compliance,
            rigid_front=rigid_front,
            c_delta=self.c_delta,
        )


def _table(doc: dict[str, Any], name: str) -> dict[str, Any]:
    t = doc[name]
    if not isinstance(t, dict):
        raise ValueError(f"[{name}] must be a table")
    return t


def _only(t: dict[str, Any], name: str, allowed: tuple[str, ...]) -> None:
    unknown = [k for k in t if k not in allowed]
    if unknown:
        raise ValueError(f"unknown key(s) {unknown} in [{name}]; allowed: {', '.join(allowed)}")


def vehicle(name: str) -> Vehicle:
    """``Vehicle.named(name)``: bicycle, tyre, compliance, c_delta and saddle point of a
    bundled vehicle."""
    return Vehicle.named(name)
