"""Every public entry point has a numpydoc docstring, and the API reference lists every export.

Walks ``bikestab.__all__`` and the public names of the library modules, and the public
methods and properties of every class among them. A callable that takes arguments needs a
``Parameters`` (or, for result classes, ``Attributes``) section naming each argument; one
that returns something needs ``Returns``; every function, method and class needs an
``Examples`` section with a doctest (the doctests themselves run through
``--doctest-modules``). Properties need a summary (with units where they have any).
"""

from __future__ import annotations

import importlib
import inspect
import re
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import pytest

import bikestab

#: Library modules whose public names must all be documented (besides ``bikestab.__all__``).
MODULES = (
    "bicycle", "whipple", "tyres", "speeds", "modes", "sim", "disturbance", "extended", "plots", "vehicle", "kinds",
    "tables", "loading", "calspan", "errors", "style", "free_modes", "quantities", "rider", "geometry", "comparison",
    "limits", "arguments", "aero",
    "studies.batch", "studies.doe", "studies.factorial", "studies.grid",
    "studies.checkpoint", "studies.ebike", "studies.motorcycle",
    "studies.figures", "studies.factorial_plots", "studies.factorial_report", "studies.render",
    "studies.samples", "studies.sensitivity", "studies.sensitivity_spec",
    "studies.sensitivity_figures", "uncertainty", "uncertainty.propagate", "uncertainty.linear",
    "uncertainty.bands",
    "explorer.compute", "explorer.controls", "explorer.formatting", "explorer.outline", "explorer.options",
    "explorer.source",
)


_HEADER = re.compile(r"^[ \t]*([A-Z][A-Za-z ]+)[ \t]*\n[ \t]*-{3,}[ \t]*$", re.M)
#: A parameter line of a numpydoc section: ``name : type``, ``a, b : type``, ``**kw``.
_ENTRY = re.compile(r"^[ \t]*(\*{0,2}\w+(?:[ \t]*,[ \t]*\*{0,2}\w+)*)[ \t]*(?::|$)", re.M)


def sections(doc: str | None) -> dict[str, str]:
    """The numpydoc sections of a docstring: header (``Parameters``, ...) to its body."""
    doc = inspect.cleandoc(doc or "")
    heads = list(_HEADER.finditer(doc))
    out = {}
    for k, m in enumerate(heads):
        end = heads[k + 1].start() if k + 1 < len(heads) else len(doc)
        out[m[1].strip()] = doc[m.end() : end]
    return out


def documented_names(body: str) -> set[str]:
    """Names a Parameters/Attributes section documents (without ``*``)."""
    names = set()
    for line in body.splitlines():
        # Entries sit at the section's own indentation; descriptions are indented further.
        if line[:1].isspace():
            continue
        m = _ENTRY.match(line)
        if m:
            names.update(n.strip().lstrip("*") for n in m[1].split(","))
    return names


def _arguments(obj: Any) -> list[str]:
    try:
        sig = inspect.signature(obj)
    except (TypeError, ValueError):  # pragma: no cover - builtins without a signature
        return []
    # Private arguments (``_on_chunk``: a test hook) are not part of the public signature.
    return [p for p in sig.parameters if p not in ("self", "cls") and not p.startswith("_")]


def _returns_something(func: Callable[..., Any]) -> bool:
    ann = inspect.signature(func).return_annotation
    return ann not in (inspect.Signature.empty, None, "None")


def problems(obj: Any, kind: str) -> list[str]:
    """What the docstring of ``obj`` lacks; ``kind`` is 'function', 'class' or 'property'."""
    doc = obj.__doc__ if kind != "property" else obj.fget.__doc__
    if not doc or not doc.strip():
        return ["no docstring"]
    summary = inspect.cleandoc(doc).splitlines()[0].strip()
    if not summary:
        return ["no one-line summary"]
    if kind == "property":
        return []
    found = sections(doc)
    out = []
    args = _arguments(obj)
    if args:
        given = set()
        for name in ("Parameters", "Attributes") if kind == "class" else ("Parameters",):
            given |= documented_names(found.get(name, ""))
        if not given:
            out.append("no Parameters section" + (" (or Attributes)" if kind == "class" else ""))
        missing = [a for a in args if a not in given]
        if given and missing:
            out.append(f"arguments not documented: {missing}")
    if kind == "function" and _returns_something(obj) and "Returns" not in found:
        out.append("no Returns section")
    if ">>>" not in found.get("Examples", ""):
        out.append("no Examples section with a doctest")
    return out


def _is_public_class_of_bikestab(cls: type) -> bool:
    return cls.__module__.startswith("bikestab")


def _members(cls: type) -> Iterator[tuple[str, Any, str]]:
    """Public methods and properties of ``cls`` defined in bikestab (inherited ones too)."""
    seen = set()
    for base in cls.__mro__:
        if base is object or not _is_public_class_of_bikestab(base):
            continue
        for name, attr in vars(base).items():
            if name.startswith("_") or name in seen:
                continue
            seen.add(name)
            if isinstance(attr, property):
                yield name, attr, "property"
            elif isinstance(attr, (classmethod, staticmethod)):
                yield name, attr.__func__, "function"
            elif inspect.isfunction(attr):
                yield name, attr, "function"


def entry_points() -> Iterator[tuple[str, Any, str]]:
    """``(dotted name, object, kind)`` of every public entry point to check."""
    seen: set[int] = set()
    tops: list[tuple[str, Any]] = [(f"bikestab.{n}", getattr(bikestab, n)) for n in bikestab.__all__]
    for mod_name in MODULES:
        mod = importlib.import_module(f"bikestab.{mod_name}")
        for name, obj in vars(mod).items():
            if not name.startswith("_") and getattr(obj, "__module__", None) == mod.__name__:
                tops.append((f"bikestab.{mod_name}.{name}", obj))
    for dotted, obj in tops:
        if id(obj) in seen or not callable(obj):
            continue  # data (PARAMETER_NAMES, __version__): covered by test_api_reference_*
        seen.add(id(obj))
        if inspect.isclass(obj):
            yield dotted, obj, "class"
            for name, member, kind in _members(obj):
                yield f"{dotted}.{name}", member, kind
        else:
            yield dotted, obj, "function"


def _params() -> list[Any]:
    out = []
    for dotted, obj, kind in entry_points():
        out.append(pytest.param(obj, kind, id=dotted))
    return out


@pytest.mark.parametrize(("obj", "kind"), _params())
def test_numpydoc_sections(obj: Any, kind: str) -> None:
    assert problems(obj, kind) == []


def test_walk_finds_the_entry_points() -> None:
    names = {d for d, _, _ in entry_points()}
    # A sample across modules, classes, classmethods, inherited methods and properties.
    for expected in (
        "bikestab.Whipple.critical_speeds",
        "bikestab.Whipple.sweep",
        "bikestab.Extended.indexes",
        "bikestab.Bicycle.from_file",
        "bikestab.Sweep.modes",
        "bikestab.Response.metrics",
        "bikestab.simulate",
        "bikestab.studies.doe.analyse",
        "bikestab.plots.plot_sweep",
        # Submodules of the studies and explorer wings, and the leaves calspan and errors.
        "bikestab.studies.grid.grid",
        "bikestab.studies.grid.GridSpec.chunk_points",
        "bikestab.studies.factorial.FactorialStudy",
        "bikestab.studies.ebike.battery_map",
        "bikestab.explorer.compute.compute",
        "bikestab.calspan.convert",
        "bikestab.errors.invalid",
    ):
        assert expected in names
    assert len(names) >= 120


def _example(x: float, y: int = 1) -> float:
    """Add.

    Parameters
    ----------
    x : float
        A value [m].

    Examples
    --------
    >>> _example(1.0)
    2.0
    """
    return x + y


def _hooked(x: float, _hook: object = None) -> None:
    """Do nothing.

    Parameters
    ----------
    x : float
        A value [m].

    Examples
    --------
    >>> _hooked(1.0)
    """


def test_private_arguments_need_no_entry() -> None:
    """An underscore argument (a test hook such as ``grid(_on_chunk=...)``) is not public."""
    assert problems(_hooked, "function") == []


def test_checker_flags_a_lost_section() -> None:
    """The check fails when a section or an argument goes missing."""
    assert problems(_example, "function") == ["arguments not documented: ['y']", "no Returns section"]
    doc = _example.__doc__
    try:
        _example.__doc__ = doc.replace("Examples\n    --------\n    >>> _example(1.0)\n    2.0\n", "")  # type: ignore[union-attr]
        assert "no Examples section with a doctest" in problems(_example, "function")
        _example.__doc__ = "Add."
        assert problems(_example, "function")[0] == "no Parameters section"
        _example.__doc__ = None
        assert problems(_example, "function") == ["no docstring"]
    finally:
        _example.__doc__ = doc


def test_sections_parser() -> None:
    doc = """Summary.

    Parameters
    ----------
    a, b : float
        Lengths [m].
    **kw
        Passed on.

    Returns
    -------
    float
        Sum.
    """
    s = sections(doc)
    assert list(s) == ["Parameters", "Returns"]
    assert documented_names(s["Parameters"]) == {"a", "b", "kw"}


def test_api_reference_covers_every_export() -> None:
    """docs/api.md has a ``::: bikestab.NAME`` entry for every exported name."""
    text = (Path(__file__).resolve().parent.parent / "docs" / "api.md").read_text(encoding="utf-8")
    targets = set(re.findall(r"^::: *(\S+)", text, re.M))
    missing = [n for n in bikestab.__all__ if f"bikestab.{n}" not in targets]
    assert missing == []


def test_api_reference_targets_import() -> None:
    """Every ``:::`` target of docs/api.md resolves to an object."""
    text = (Path(__file__).resolve().parent.parent / "docs" / "api.md").read_text(encoding="utf-8")
    for target in re.findall(r"^::: *(\S+)", text, re.M):
        parts = target.split(".")
        for k in range(len(parts), 0, -1):
            try:
                obj: Any = importlib.import_module(".".join(parts[:k]))
            except ImportError:
                continue
            for attr in parts[k:]:
                obj = getattr(obj, attr)
            break
        else:  # pragma: no cover
            pytest.fail(f"{target} does not import")
