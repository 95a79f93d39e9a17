"""Figures rendered beside the computation: a small pool of worker processes that build and
save matplotlib figures (matplotlib is not thread-safe, so processes, not threads).

The workers are forked once (Linux), best before the Rust core starts its thread pool (the
CLI creates the renderer before the first batch call), after this process has imported
pyplot and the figure modules: the workers inherit them instead of importing them twice
more (about 0.5 s of CPU each, which slowed the computation beside them). A worker only
draws: it never calls the core, so no lock of the parent's other threads (the core's pool,
OpenBLAS's, which re-arms itself with ``pthread_atfork``) is taken in the child. A job is a module-level function that
returns a figure, and its (picklable) arguments; the worker saves the figure and closes it.
Without ``fork`` (Windows; macOS, where forking is unsafe) or with one worker, the renderer
draws each figure in the calling process when it is submitted: the files are the same.
"""

from __future__ import annotations

import gc
import os
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

__all__ = ["FigureRenderer"]

#: Resolution of the saved PNG figures [dots per inch].
DPI = 120


def _warm_up() -> None:
    """Import pyplot (Agg) and the figure modules."""
    import bikestab.plots
    import bikestab.studies.factorial_plots  # noqa: F401

    bikestab.plots._pyplot()


def _render(path: Path, build: Callable[..., Any], args: tuple, kwargs: dict[str, Any]) -> Path:
    """Build one figure, save it as ``path`` and close it."""
    from bikestab._mpl import save_png
    from bikestab.plots import _pyplot

    fig = build(*args, **kwargs)
    try:
        save_png(fig, path, DPI)
    finally:
        _pyplot().close(fig)
    return path


class FigureRenderer:
    """Saves figures, in ``workers`` forked processes or in this one.

    Parameters
    ----------
    workers : int, default 2
        Worker processes; 1 (or a platform other than Linux) draws in this process at
        :meth:`submit`.

    Attributes
    ----------
    workers : int
        The worker processes actually used (0: figures drawn in this process).

    Raises
    ------
    ValueError
        ``workers`` is not an integer >= 1.

    Examples
    --------
    >>> import tempfile
    >>> from bikestab.studies.factorial_plots import plot_correlations
    >>> import pandas as pd
    >>> corr = pd.DataFrame({"weave_area": [0.5, -0.2]}, index=["C_alpha", "k_beta"])
    >>> with tempfile.TemporaryDirectory() as tmp, FigureRenderer(workers=1) as r:
    ...     r.submit(Path(tmp) / "c.png", plot_correlations, corr, ["weave_area"])
    ...     [p.name for p in r.wait()]
    ['c.png']
    """

    def __init__(self, workers: int = 2) -> None:
        if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
            raise ValueError(f"workers must be an integer >= 1 (1: draw in this process), got {workers!r}")
        self._pool: Any = None
        self._pending: list[Any] = []
        self.workers = 0
        if workers > 1 and hasattr(os, "fork") and sys.platform.startswith("linux"):
            import multiprocessing
            import warnings
            from concurrent.futures import ProcessPoolExecutor

            _warm_up()  # before the fork: the workers share the imported modules
            sys.stdout.flush()  # a forked child must not write the parent's buffered output again
            sys.stderr.flush()
            self._pool = ProcessPoolExecutor(workers, mp_context=multiprocessing.get_context("fork"))
            # the objects inherited stay out of the workers' garbage collections, which would
            # otherwise walk (and so copy, page by page) the whole inherited heap
            gc.freeze()
            try:
                with warnings.catch_warnings():  # Python >= 3.12 warns of any other thread (OpenBLAS's): see above
                    warnings.filterwarnings("ignore", "This process .* is multi-threaded", DeprecationWarning)
                    self._pending.append(self._pool.submit(int))  # forks the workers now
            finally:
                gc.unfreeze()  # this process collects as before
            self.workers = workers

    def submit(self, path: Path, build: Callable[..., Any], *args: Any, **kwargs: Any) -> None:
        """Draw ``build(*args, **kwargs)`` (a matplotlib figure) into ``path`` (PNG, :data:`DPI`).

        Parameters
        ----------
        path : pathlib.Path
            The file written.
        build : callable
            A module-level function returning a figure (a worker receives it pickled, so
            no lambda or closure).
        *args, **kwargs
            Its arguments (picklable).

        Examples
        --------
        >>> import tempfile
        >>> from bikestab.studies.factorial_plots import plot_correlations
        >>> import pandas as pd
        >>> corr = pd.DataFrame({"weave_area": [0.5, -0.2]}, index=["C_alpha", "k_beta"])
        >>> with tempfile.TemporaryDirectory() as tmp, FigureRenderer(workers=2) as r:
        ...     r.submit(Path(tmp) / "c.png", plot_correlations, corr, ["weave_area"], title="r")
        ...     [p.name for p in r.wait()]
        ['c.png']
        """
        if self._pool is None:
            self._pending.append(_render(path, build, args, kwargs))
        else:
            self._pending.append(self._pool.submit(_render, path, build, args, kwargs))

    def wait(self) -> list[Path]:
        """Wait for every figure submitted so far.

        Returns
        -------
        list of pathlib.Path
            The files written, in the order submitted.

        Raises
        ------
        Exception
            Whatever a figure's ``build`` or ``savefig`` raised (the first, in order).

        Examples
        --------
        >>> with FigureRenderer(workers=1) as r:
        ...     r.wait()
        []
        """
        done = [p if isinstance(p, Path) else p.result() for p in self._pending]
        self._pending = []
        return [p for p in done if isinstance(p, Path)]

    def close(self) -> None:
        """Stop the workers (after the figures submitted are done); ``with`` calls it on exit.

        Examples
        --------
        >>> r = FigureRenderer(workers=2)
        >>> r.close()
        >>> r.workers in (0, 2)
        True
        """
        if self._pool is not None:
            self._pool.shutdown(wait=True)
            self._pool = None

    def __enter__(self) -> FigureRenderer:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
