"""The modules that moved into :mod:`bikestab.studies` and :mod:`bikestab.cli`, and the
deprecated aliases left at their old import paths.

Each old path (``bikestab.grid``, ...) is a three-line module that calls :func:`alias`.
"""

from __future__ import annotations

import importlib
import sys
import warnings
from types import FrameType

#: Old import path -> new import path.
MOVED: dict[str, str] = {
    "bikestab.doe": "bikestab.studies.doe",
    "bikestab.ebike": "bikestab.studies.ebike",
    "bikestab.factorial": "bikestab.studies.factorial",
    "bikestab.grid": "bikestab.studies.grid",
    "bikestab.motorcycle": "bikestab.studies.motorcycle",
    "bikestab.study_plots": "bikestab.studies.figures",
    "bikestab.study_cli": "bikestab.cli.study",
    "bikestab.docs": "bikestab.cli.docs",
}


#: Module names of the import machinery (``importlib.import_module`` and the frozen bootstrap).
_MACHINERY = ("importlib", "_frozen_importlib")


def _importer() -> FrameType | None:
    """The frame of the import statement (or ``import_module`` call) that reached the alias
    module, the frames of the import machinery skipped."""
    frame = sys._getframe(3)  # 0: here, 1: alias, 2: the alias module, 3: machinery or importer
    while frame is not None and frame.f_globals.get("__name__", "").startswith(_MACHINERY):
        frame = frame.f_back
    return frame


def alias(old: str) -> None:
    """Make the module ``old`` (a key of :data:`MOVED`) the module at its new path, with a
    :class:`DeprecationWarning` naming that path.

    Parameters
    ----------
    old : str
        The old import path, the ``__name__`` of the calling alias module.

    Examples
    --------
    >>> MOVED["bikestab.grid"]  # bikestab/grid.py calls alias("bikestab.grid")
    'bikestab.studies.grid'
    """
    new = MOVED[old]
    message = f"{old} is deprecated: it moved to {new}; import that instead"
    frame = _importer()
    if frame is None:  # pragma: no cover - imported with no Python frame outside importlib
        warnings.warn(message, DeprecationWarning, stacklevel=2)
    else:  # shown where the old path is written, as warnings.warn(stacklevel=...) would
        g = frame.f_globals
        registry = g.setdefault("__warningregistry__", {})
        module = g.get("__name__", "<string>")
        warnings.warn_explicit(message, DeprecationWarning, frame.f_code.co_filename, frame.f_lineno, module, registry)
    sys.modules[old] = importlib.import_module(new)
