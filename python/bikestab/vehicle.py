"""A vehicle: everything a model needs, and the one place every face builds its model.

A :class:`Vehicle` holds the bicycle (benchmark parameters), the front and rear tyre, the
front-frame twist compliance (None: a rigid front), the steering damper ``c_delta``, the
saddle point, the model kind (:data:`bikestab.kinds.MODEL_KINDS`) and where each part came
from (:attr:`Vehicle.sources`). The Python API, ``bikestab eig``/``simulate``, the studies,
grids and the explorer all load it with :meth:`Vehicle.load` and build the model with
:meth:`Vehicle.model`; their options are overrides (:meth:`Vehicle.with_tyre`, ...).

A vehicle file is a bicycle TOML file (the layout :meth:`Bicycle.from_file` reads) with
optional extra tables::

    [tyre]        C_alpha, C_gamma, C_Malpha, C_Mgamma, C_Mx, sigma_alpha[, sigma_gamma]
                  [, lag = "relaxation" | "none"][, C_alpha3]   # no sigma with lag = "none"
    [front_tyre]  the same, front only (instead of [tyre]); [rear_tyre] likewise
    [compliance]  k_beta, c_beta, h_beta
    [steering]    c_delta            # steering damper [N m s/rad]
    [saddle]      x, z               # where a saddle force acts [m]
    [aero]        cd_area, x, z[, windshield_cd_area, windshield_x, windshield_z, cl_area,
                  cm_volume, rho]    # aerodynamics (bikestab.aero.Aero), SI units
    [rider_lean]  mass, x, z, ixx, iyy, izz, hinge_height[, ixz, stiffness, damping]
                                     # the rider's lean hinge (bikestab.rider_lean.RiderLean)

Any other table, and unknown keys inside these, raise ValueError. What a file does not
give is nominal: the tyre and compliance of Doria & Roa (2017, Table 4,
doi:10.1080/00423114.2017.1403032; ``Tyre.nominal()``, ``Compliance.nominal()``), no
steering damper (``c_delta = 0``), no saddle point, no aerodynamics, a rigid rider; :attr:`Vehicle.sources` then says
``"nominal (Doria & Roa 2017)"``. YAML and ``*Benchmark.txt`` files hold a bicycle only.
"""

from __future__ import annotations

import functools
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field, replace
from importlib import resources
from pathlib import Path
from types import MappingProxyType
from typing import Any

from bikestab import _html
from bikestab._bpcompat import TRIANGLE_K
from bikestab.aero import Aero
from bikestab.bicycle import Bicycle, bundled_names
from bikestab.errors import not_a_bicycle, shorten
from bikestab.extended import Extended
from bikestab.kinds import check_kind
from bikestab.loading import parse_toml, read_text, real_number
from bikestab.rider_lean import RiderLean
from bikestab.tyres import Compliance, Tyre
from bikestab.whipple import Whipple

#: What :attr:`Vehicle.sources` says of a part the file does not give.
NOMINAL = "nominal (Doria & Roa 2017)"
#: The parts :attr:`Vehicle.sources` names.
PARTS = ("bike", "tyres", "compliance", "c_delta", "saddle", "aero", "rider_lean")


@dataclass(frozen=True)
class Vehicle:
    """A bicycle with its tyres, compliance, steering damper, saddle point and model kind.

    Immutable; change a part with :meth:`with_tyre`, :meth:`with_compliance`,
    :meth:`with_c_delta`, :meth:`with_kind` or :meth:`replace`. For compatibility it
    unpacks as ``bike, tyre, compliance, c_delta, saddle`` (``tyre`` is the front tyre).
    Usually made by :meth:`load`; the constructor checks types, the core checks ranges
    when :meth:`model` builds the model.

    Parameters
    ----------
    bike : Bicycle
        The benchmark parameters.
    front_tyre, rear_tyre : Tyre
        The tyres (coefficients normalised by each tyre's static load, Doria & Roa 2017).
    compliance : Compliance or None
        The front-frame twist joint (``k_beta`` [N m/rad], ``c_beta`` [N m s/rad],
        ``h_beta`` [m]); None: a rigid front.
    c_delta : float, default 0.0
        Steering damper [N m s/rad], >= 0.
    saddle : (float, float) or None, default None
        ``(x, z)`` [m] where a saddle force acts (rear-contact origin, z down).
    kind : str, default "whipple"
        The model :meth:`model` builds without an argument: one of
        :data:`bikestab.kinds.MODEL_KINDS`.
    sources : mapping of str to str, default {}
        Where each part came from, for the parts ``bike``, ``tyres``, ``compliance``,
        ``c_delta``, ``saddle``, ``aero``, ``rider_lean`` (missing ones: ``"given"``); e.g. ``"from
        electra_glide"``, ``"nominal (Doria & Roa 2017)"``. Not compared by ``==``.
    aero : Aero or None, default None
        Aerodynamics and load transfer (:class:`bikestab.aero.Aero`) of the extended
        models; None: none.
    rider_lean : RiderLean or None, default None
        The rider's lean hinge (:class:`bikestab.rider_lean.RiderLean`) of the extended
        models; None: a rigid rider.

    Raises
    ------
    TypeError
        A part of the wrong type.
    ValueError
        An unknown ``kind`` or ``sources`` part.

    Examples
    --------
    >>> v = Vehicle.named("electra_glide")
    >>> round(v.bike["lam"] * 180 / 3.141592653589793, 2), round(v.c_delta, 4)
    (30.7, 3.8194)
    >>> v.sources["tyres"], Vehicle.named("benchmark").sources["tyres"]
    ('from electra_glide', 'nominal (Doria & Roa 2017)')
    >>> bike, tyre, compliance, c_delta = v[:4]
    >>> round(tyre.C_alpha, 4)
    5.7869
    >>> m = v.model("extended")
    >>> round(float(m.eigenvalues([20.0]).real.max()), 6)
    0.835374
    """

    bike: Bicycle
    front_tyre: Tyre
    rear_tyre: Tyre
    compliance: Compliance | None
    c_delta: float = 0.0
    saddle: tuple[float, float] | None = None
    kind: str = "whipple"
    sources: Mapping[str, str] = field(default_factory=dict, compare=False)
    aero: Aero | None = None
    rider_lean: RiderLean | None = None

    def __post_init__(self) -> None:
        if self.aero is not None and not isinstance(self.aero, Aero):
            raise TypeError(f"aero must be an Aero or None, got {type(self.aero).__name__}")
        if self.rider_lean is not None and not isinstance(self.rider_lean, RiderLean):
            raise TypeError(f"rider_lean must be a RiderLean or None, got {type(self.rider_lean).__name__}")
        if not isinstance(self.bike, Bicycle):
            raise not_a_bicycle("Vehicle.bike", self.bike)
        for name in ("front_tyre", "rear_tyre"):
            if not isinstance(getattr(self, name), Tyre):
                raise TypeError(f"{name} must be a Tyre, got {type(getattr(self, name)).__name__}")
        if self.compliance is not None and not isinstance(self.compliance, Compliance):
            raise TypeError(f"compliance must be a Compliance or None, got {type(self.compliance).__name__}")
        # c_delta's range is checked by the core when the model is built
        object.__setattr__(self, "c_delta", real_number("c_delta", self.c_delta))
        check_kind(self.kind, "kind")
        known = {p: "given" for p in PARTS}
        unknown = [k for k in self.sources if k not in PARTS]
        if unknown:
            raise ValueError(f"sources: unknown part(s) {unknown}; parts: {', '.join(PARTS)}")
        object.__setattr__(self, "sources", MappingProxyType({**known, **self.sources}))

    def __reduce__(self) -> tuple[Any, ...]:  # pickle / copy (the read-only sources mapping cannot be pickled)
        args = (self.bike, self.front_tyre, self.rear_tyre, self.compliance, self.c_delta, self.saddle, self.kind)
        return (type(self), (*args, dict(self.sources), self.aero, self.rider_lean))

    # -- the legacy tuple view -----------------------------------------------------------
    @property
    def tyre(self) -> Tyre:
        """The front tyre (both tyres unless the vehicle gives them separately): the field
        ``tyre`` of the former ``Vehicle`` tuple."""
        return self.front_tyre

    def _legacy(self) -> tuple[Any, ...]:
        return (self.bike, self.tyre, self.compliance, self.c_delta, self.saddle)

    def __iter__(self) -> Iterator[Any]:
        return iter(self._legacy())

    def __getitem__(self, i: int | slice) -> Any:
        return self._legacy()[i]

    def __len__(self) -> int:
        return 5

    # -- loading ---------------------------------------------------------------------
    @classmethod
    def load(cls, spec: str | Path | Vehicle | Bicycle, *, strict: bool | float = TRIANGLE_K) -> Vehicle:
        """The vehicle every face analyses: a bundled one or one read from a file.

        Parameters
        ----------
        spec : str, Path, Vehicle or Bicycle
            A bundled name (``bikestab.bundled_names()``), or a vehicle or bicycle file
            (``.toml`` with the optional tables of the module docstring, ``.yml``/``.yaml``,
            BicycleParameters ``*Benchmark.txt``). A :class:`Vehicle` is returned as is, a
            :class:`Bicycle` gets the nominal parts (:meth:`from_bicycle`).
        strict : bool or float, optional
            How a file's inertias that are not a rigid body's load (:class:`Bicycle`:
            within ``k`` standard uncertainties, default 3; ``False``: any, with a warning).

        Returns
        -------
        Vehicle
            With its own tyres, compliance and damper, or the nominal ones where the file
            gives none (:attr:`sources` says which).

        Raises
        ------
        ValueError
            Neither a bundled name nor an existing file, or a malformed file (the message
            names the file and the key).
        TypeError
            ``spec`` of another type.

        Examples
        --------
        >>> Vehicle.load("electra_glide").sources["tyres"]
        'from electra_glide'
        >>> Vehicle.load("pista_rider").describe("rigid")
        'tyres: nominal (Doria & Roa 2017); compliance: none (rigid front); c_delta: 0 N m s/rad (none)'
        """
        if isinstance(spec, Vehicle):
            return spec
        if isinstance(spec, Bicycle):
            return cls.from_bicycle(spec)
        if not isinstance(spec, (str, Path)):
            raise TypeError(f"vehicle must be a bundled name or a file path, got {type(spec).__name__}")
        if isinstance(spec, str) and spec in bundled_names():
            return cls.named(spec)
        try:
            is_file = Path(spec).exists()
        except (OSError, ValueError):  # a name too long, a NUL byte
            is_file = False
        if is_file:
            return cls.from_file(spec, strict=strict)
        names = ", ".join(bundled_names())
        raise ValueError(f"{shorten(str(spec))} is neither a bundled bicycle or vehicle ({names}) nor a file")

    @classmethod
    def named(cls, name: str) -> Vehicle:
        """A bundled vehicle (parsed once per process).

        Parameters
        ----------
        name : str
            One of :func:`bikestab.bundled_names`.

        Returns
        -------
        Vehicle

        Raises
        ------
        ValueError
            An unknown name (the message lists the bundled ones).

        Examples
        --------
        >>> Vehicle.named("benchmark").bike["w"]
        1.02
        """
        if name not in bundled_names():
            raise ValueError(f"no bundled bicycle {name!r}; bundled: {', '.join(bundled_names())}")
        veh = _bundled(name)  # immutable: one parse per process
        return veh if cls is Vehicle else cls(*veh.__reduce__()[1])

    @classmethod
    def from_file(cls, path: str | Path, *, strict: bool | float = TRIANGLE_K) -> Vehicle:
        """Read a vehicle (or plain bicycle) file.

        Parameters
        ----------
        path : str or Path
            TOML with the optional tables of the module docstring, or a YAML /
            ``*Benchmark.txt`` bicycle (which gets the nominal parts).
        strict : bool or float, optional
            See :meth:`load`.

        Returns
        -------
        Vehicle
            Its :attr:`sources` say ``"from PATH"`` for what the file gives.

        Raises
        ------
        ValueError
            No such file, or a malformed one (the message names the file and the key).

        Examples
        --------
        >>> import tempfile, pathlib
        >>> with tempfile.TemporaryDirectory() as d:
        ...     p = pathlib.Path(d) / "mine.toml"
        ...     _ = p.write_text(Bicycle.benchmark().to_toml() + "[steering]\\nc_delta = 0.5\\n")
        ...     v = Vehicle.from_file(p)
        >>> v.c_delta, v.sources["tyres"]
        (0.5, 'nominal (Doria & Roa 2017)')
        """
        p = Path(path)
        if p.suffix.lower() != ".toml":
            read_text(p, "vehicle file")  # the message of a missing or unreadable file
            return cls.from_bicycle(Bicycle.from_file(p, strict=strict), source=f"from {p}")
        return cls._from_text(read_text(p, "vehicle file"), str(p), p.stem, f"from {p}", strict)

    @classmethod
    def from_bicycle(cls, bike: Bicycle, source: str = "given") -> Vehicle:
        """``bike`` with the nominal tyres and compliance, no damper, no saddle point.

        Parameters
        ----------
        bike : Bicycle
            The bicycle.
        source : str, default "given"
            What :attr:`sources` says of the bicycle.

        Returns
        -------
        Vehicle
            Tyres and compliance ``Tyre.nominal()``, ``Compliance.nominal()`` (Doria & Roa
            2017, Table 4), ``c_delta = 0``, kind ``"whipple"``.

        Examples
        --------
        >>> Vehicle.from_bicycle(Bicycle.benchmark()) == Vehicle.named("benchmark")
        True
        """
        tyre = Tyre.nominal()
        return cls(bike, tyre, tyre, Compliance.nominal(), 0.0, None, "whipple",
                   {"bike": source, "tyres": NOMINAL, "compliance": NOMINAL, "c_delta": "none",
                    "saddle": "none", "aero": "none", "rider_lean": "none"})  # fmt: skip

    @classmethod
    def _from_text(
        cls, text: str, where: str, default_name: str, source: str, strict: bool | float = TRIANGLE_K
    ) -> Vehicle:
        bike = Bicycle._from_toml_text(text, where, default_name, strict)
        doc = parse_toml(text, where)  # already parsed by the bicycle: cannot fail here
        sources = {"bike": source}
        try:
            if "tyre" in doc and ("front_tyre" in doc or "rear_tyre" in doc):
                raise ValueError("give [tyre] (both wheels) or [front_tyre] and [rear_tyre], not both")
            both = Tyre.from_dict(_table(doc, "tyre")) if "tyre" in doc else None
            front = Tyre.from_dict(_table(doc, "front_tyre")) if "front_tyre" in doc else both
            rear = Tyre.from_dict(_table(doc, "rear_tyre")) if "rear_tyre" in doc else both
            if front is None and rear is None:
                sources["tyres"] = NOMINAL
            elif front is None or rear is None:
                sources["tyres"] = f"{'rear' if front is None else 'front'} {NOMINAL}, the other {source}"
            else:
                sources["tyres"] = source
            front = front or Tyre.nominal()
            rear = rear or Tyre.nominal()
            if "compliance" in doc:
                compliance = Compliance.from_dict(_table(doc, "compliance"))
                sources["compliance"] = source
            else:
                compliance = Compliance.nominal()
                sources["compliance"] = NOMINAL
            steering = _table(doc, "steering") if "steering" in doc else {}
            _only(steering, "steering", ("c_delta",))
            c_delta = steering.get("c_delta", 0.0)
            sources["c_delta"] = source if "c_delta" in steering else "none"
            real_number("steering.c_delta", c_delta)
            saddle = None
            sources["saddle"] = "none"
            if "saddle" in doc:
                s = _table(doc, "saddle")
                _only(s, "saddle", ("x", "z"))
                saddle = (float(s["x"]), float(s["z"]))
                sources["saddle"] = source
            aero = Aero.from_dict(_table(doc, "aero")) if "aero" in doc else None
            sources["aero"] = source if aero is not None else "none"
            lean = RiderLean.from_dict(_table(doc, "rider_lean")) if "rider_lean" in doc else None
            sources["rider_lean"] = source if lean is not None else "none"
        except (ValueError, TypeError, KeyError) as e:
            raise ValueError(f"{where}: {e}") from None
        if c_delta < 0:
            raise ValueError(f"{where}: steering.c_delta = {c_delta} must be >= 0 N m s/rad")
        return cls(bike, front, rear, compliance, float(c_delta), saddle, "whipple", sources, aero, lean)

    # -- overrides -------------------------------------------------------------------
    def replace(self, **changes: Any) -> Vehicle:
        """A copy with fields changed (``dataclasses.replace``).

        Parameters
        ----------
        **changes
            New values of fields (``bike``, ``front_tyre``, ``rear_tyre``, ``compliance``,
            ``c_delta``, ``saddle``, ``kind``, ``aero``, ``rider_lean``); the :attr:`sources` of the changed parts
            become ``"given"`` unless ``sources`` (a mapping of parts) is passed too.

        Returns
        -------
        Vehicle

        Examples
        --------
        >>> v = Vehicle.named("benchmark").replace(saddle=(0.3, -1.0))
        >>> v.saddle, v.sources["saddle"]
        ((0.3, -1.0), 'given')
        """
        part = {"bike": "bike", "front_tyre": "tyres", "rear_tyre": "tyres", "compliance": "compliance",
                "c_delta": "c_delta", "saddle": "saddle", "aero": "aero", "rider_lean": "rider_lean"}  # fmt: skip
        sources = dict(self.sources)
        for k in changes:
            if k in part:
                sources[part[k]] = "given"
        sources.update(changes.pop("sources", {}))
        return replace(self, **changes, sources=sources)

    def with_tyre(self, front: Tyre, rear: Tyre | None = None, source: str = "given") -> Vehicle:
        """The same vehicle on other tyres.

        Parameters
        ----------
        front : Tyre
            The front tyre (and the rear one unless ``rear`` is given).
        rear : Tyre or None, default None
            The rear tyre; None: ``front``.
        source : str, default "given"
            What :attr:`sources` says of the tyres.

        Returns
        -------
        Vehicle

        Examples
        --------
        >>> v = Vehicle.named("electra_glide").with_tyre(Tyre.level("low"), source="low level")
        >>> v.tyre.C_alpha, v.rear_tyre.C_alpha, v.sources["tyres"]
        (9.565, 9.565, 'low level')
        """
        return self.replace(front_tyre=front, rear_tyre=front if rear is None else rear, sources={"tyres": source})

    def with_compliance(self, compliance: Compliance | None, source: str = "given") -> Vehicle:
        """The same vehicle with another twist compliance.

        Parameters
        ----------
        compliance : Compliance or None
            The twist joint; None: a rigid front (``model("extended")`` then builds the
            rigid-front model).
        source : str, default "given"
            What :attr:`sources` says of the compliance.

        Returns
        -------
        Vehicle

        Examples
        --------
        >>> Vehicle.named("benchmark").with_compliance(None).model("extended").n_states
        10
        """
        said = source if compliance is not None else "none (rigid front)"
        return self.replace(compliance=compliance, sources={"compliance": said})

    def with_c_delta(self, c_delta: float, source: str = "given") -> Vehicle:
        """The same vehicle with another steering damper.

        Parameters
        ----------
        c_delta : float
            Steering damper [N m s/rad], >= 0 (checked by the core when the model is built).
        source : str, default "given"
            What :attr:`sources` says of the damper.

        Returns
        -------
        Vehicle

        Examples
        --------
        >>> Vehicle.named("electra_glide").with_c_delta(0.0).model("rigid").c_delta
        0.0
        """
        return self.replace(c_delta=c_delta, sources={"c_delta": source})

    def with_aero(self, aero: Aero | None, source: str = "given") -> Vehicle:
        """The same vehicle with other aerodynamics (or none).

        Parameters
        ----------
        aero : Aero or None
            Drag, lift, pitching moment and their load transfer (:mod:`bikestab.aero`);
            None: no aerodynamics.
        source : str, default "given"
            What :attr:`sources` says of the aerodynamics.

        Returns
        -------
        Vehicle

        Examples
        --------
        >>> from bikestab import calspan
        >>> eg = Vehicle.named("electra_glide").with_aero(calspan.electra_glide_aero(), "Calspan data")
        >>> round(eg.aero.cd_area, 4), eg.sources["aero"]
        (0.601, 'Calspan data')
        """
        return self.replace(aero=aero, sources={"aero": source if aero is not None else "none"})

    def with_rider_lean(self, rider_lean: RiderLean | None, source: str = "given") -> Vehicle:
        """The same vehicle with the rider leaning on a hinge (or rigid).

        Parameters
        ----------
        rider_lean : RiderLean or None
            The leaning part of the rear frame and its hinge (:mod:`bikestab.rider_lean`);
            None: a rigid rider.
        source : str, default "given"
            What :attr:`sources` says of the rider's lean.

        Returns
        -------
        Vehicle

        Examples
        --------
        >>> from bikestab import RiderLean
        >>> torso = RiderLean(mass=40.0, x=0.3, z=-1.1, ixx=1.5, iyy=1.4, izz=0.5,
        ...                   hinge_height=0.9, stiffness=800.0, damping=40.0)
        >>> v = Vehicle.named("benchmark").with_rider_lean(torso)
        >>> v.model("extended").state_names[3], v.sources["rider_lean"]
        ('phi_rider', 'given')
        """
        return self.replace(rider_lean=rider_lean,
                            sources={"rider_lean": source if rider_lean is not None else "none"})

    def with_kind(self, kind: str) -> Vehicle:
        """The same vehicle whose :meth:`model` builds another kind by default.

        Parameters
        ----------
        kind : str
            One of :data:`bikestab.kinds.MODEL_KINDS`.

        Returns
        -------
        Vehicle

        Raises
        ------
        ValueError
            An unknown kind.

        Examples
        --------
        >>> type(Vehicle.named("benchmark").with_kind("rigid").model()).__name__
        'Extended'
        """
        return replace(self, kind=check_kind(kind, "kind"))

    # -- the model -------------------------------------------------------------------
    def model(self, kind: str | None = None) -> Whipple | Extended:
        """The model of this vehicle: the one function every face builds its model with.

        Parameters
        ----------
        kind : str or None, default None
            ``"whipple"`` (the bicycle only), ``"extended"`` (both tyres, the twist
            compliance and the damper; a rigid front when :attr:`compliance` is None) or
            ``"rigid"`` (tyres and damper, rigid front); None: :attr:`kind`.

        Returns
        -------
        Whipple or Extended
            ``Whipple(bike)``, or ``Extended(bike, tyre=(front_tyre, rear_tyre),
            compliance=..., rigid_front=..., c_delta=c_delta, aero=aero,
            rider_lean=rider_lean)``.

        Raises
        ------
        ValueError
            An unknown kind, or a part out of range (the core's message naming it).

        Examples
        --------
        >>> eg = Vehicle.named("electra_glide")
        >>> round(float(eg.model("extended").eigenvalues([20.0]).real.max()), 6)
        0.835374
        >>> eg.model("rigid").n_states, type(eg.model()).__name__
        (10, 'Whipple')
        """
        kind = check_kind(self.kind if kind is None else kind, "kind")
        if kind == "whipple":
            return Whipple(self.bike)
        rigid = kind == "rigid" or self.compliance is None
        return Extended(
            self.bike,
            tyre=(self.front_tyre, self.rear_tyre),
            compliance=None if rigid else self.compliance,
            rigid_front=rigid,
            c_delta=self.c_delta,
            aero=self.aero,
            rider_lean=self.rider_lean,
        )

    def extended(self, rigid_front: bool = False) -> Extended:
        """The extended model: ``model("extended")``, or ``model("rigid")``.

        Parameters
        ----------
        rigid_front : bool, default False
            Without the twist joint.

        Returns
        -------
        Extended

        Examples
        --------
        >>> Vehicle.named("electra_glide").extended(rigid_front=True).n_states
        10
        """
        m = self.model("rigid" if rigid_front else "extended")
        assert isinstance(m, Extended)
        return m

    def describe(self, kind: str | None = None) -> str:
        """Which parts the model of ``kind`` uses and where they came from (every face
        prints it: the CLI on stderr, the explorer's page, report.md, grids' ``attrs``).

        Parameters
        ----------
        kind : str or None, default None
            The model kind; None: :attr:`kind`.

        Returns
        -------
        str

        Examples
        --------
        >>> Vehicle.named("electra_glide").describe("extended")
        'tyres: from electra_glide; compliance: from electra_glide; c_delta: 3.8194 N m s/rad (from electra_glide)'
        >>> Vehicle.named("benchmark").describe("whipple")
        'bike: from benchmark; Whipple model (no tyres, compliance or damper)'
        """
        kind = check_kind(self.kind if kind is None else kind, "kind")
        s = self.sources
        if kind == "whipple":
            return f"bike: {s['bike']}; Whipple model (no tyres, compliance or damper)"
        rigid = kind == "rigid" or self.compliance is None
        comp = "none (rigid front)" if rigid else s["compliance"]
        lags = (self.front_tyre.lag, self.rear_tyre.lag)
        lag = "" if lags == ("relaxation", "relaxation") else f" (lag: front {lags[0]}, rear {lags[1]})"
        out = f"tyres: {s['tyres']}{lag}; compliance: {comp}; c_delta: {self.c_delta:.5g} N m s/rad ({s['c_delta']})"
        if self.aero is not None:
            out += f"; aero: {s['aero']}"
        if self.rider_lean is not None:
            out += f"; rider lean: {s['rider_lean']}"
        return out

    def to_toml(self) -> str:
        """This vehicle as a vehicle file that :meth:`from_file` reads back.

        The bicycle (:meth:`Bicycle.to_toml`) followed by ``[tyre]`` (or ``[front_tyre]``
        and ``[rear_tyre]`` when they differ), ``[compliance]``, ``[steering]``,
        ``[saddle]``, ``[aero]`` and ``[rider_lean]``. A rigid front (compliance None) has no
        ``[compliance]`` table, so it reads back with the nominal one; the model kind is not stored.

        Returns
        -------
        str

        Examples
        --------
        >>> import tempfile, pathlib
        >>> eg = Vehicle.named("electra_glide")
        >>> with tempfile.TemporaryDirectory() as d:
        ...     p = pathlib.Path(d) / "eg.toml"
        ...     _ = p.write_text(eg.to_toml())
        ...     back = Vehicle.from_file(p)
        >>> back == eg, back.sources["tyres"] == "from " + str(p)
        (True, True)
        """

        def table(name: str, values: Mapping[str, Any]) -> str:
            text = {k: f'"{v}"' if isinstance(v, str) else repr(float(v)) for k, v in values.items()}
            return f"[{name}]\n" + "".join(f"{k} = {v}\n" for k, v in text.items())

        parts = [self.bike.to_toml()]
        if self.front_tyre == self.rear_tyre:
            parts.append(table("tyre", self.front_tyre.to_dict()))
        else:
            parts += [table("front_tyre", self.front_tyre.to_dict()), table("rear_tyre", self.rear_tyre.to_dict())]
        if self.compliance is not None:
            parts.append(table("compliance", self.compliance.to_dict()))
        parts.append(table("steering", {"c_delta": self.c_delta}))
        if self.saddle is not None:
            parts.append(table("saddle", {"x": self.saddle[0], "z": self.saddle[1]}))
        if self.aero is not None:
            parts.append(table("aero", self.aero.to_dict()))
        if self.rider_lean is not None:
            parts.append(table("rider_lean", self.rider_lean.to_dict()))
        return "".join(parts)

    def __repr__(self) -> str:
        return f"Vehicle({self.bike.name!r}, kind={self.kind!r}, {self.describe('extended')})"

    def _repr_html_(self) -> str:
        return _html.vehicle(self)


@functools.cache
def _bundled(name: str) -> Vehicle:
    path = resources.files("bikestab") / "data" / "vehicles" / f"{name}.toml"
    return Vehicle._from_text(path.read_text(encoding="utf-8"), f"bundled {name}", name, f"from {name}")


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
    """``Vehicle.load(name)``: a bundled vehicle or a vehicle file.

    Parameters
    ----------
    name : str
        A bundled name or a vehicle/bicycle file.

    Returns
    -------
    Vehicle

    Examples
    --------
    >>> bike, tyre, compliance, c_delta = vehicle("electra_glide")[:4]
    >>> round(tyre.C_alpha, 4), compliance.k_beta
    (5.7869, 100000.0)
    """
    return Vehicle.load(name)


def load_bike(spec: str) -> Bicycle:
    """The bicycle of ``Vehicle.load(spec)`` (kept for ``bikestab.cli.load_bike``).

    Parameters
    ----------
    spec : str
        A bundled name or a vehicle/bicycle file.

    Returns
    -------
    Bicycle

    Examples
    --------
    >>> load_bike("benchmark") == Bicycle.benchmark()
    True
    """
    return Vehicle.load(spec).bike
