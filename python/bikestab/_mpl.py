"""matplotlib's pyplot on the Agg backend, imported only when a figure is drawn (the numerics
never need matplotlib); for the figure modules that :mod:`bikestab.plots` re-exports."""

from __future__ import annotations

from typing import Any


def pyplot() -> Any:
    """``matplotlib.pyplot``, with the non-interactive Agg backend unless one is chosen."""
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    return plt
