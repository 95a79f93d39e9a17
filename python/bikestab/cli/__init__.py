"""The ``bikestab`` command line.

- :mod:`bikestab.cli.commands`: the parser, ``eig``, ``simulate``, ``list``, ``serve`` and
  ``docs``, :func:`main` and :func:`run` (the ``bikestab`` entry point), both re-exported
  here;
- :mod:`bikestab.cli.study`: ``bikestab study factorial|grid|ebike|motorcycle``;
- :mod:`bikestab.cli.docs`: ``bikestab docs build``, which needs a source checkout
  (``mkdocs.yml``, ``examples/``).

The library never imports this package.
"""

from bikestab.cli.commands import LEVELS, build_parser, main, run, vehicle_from_args
from bikestab.vehicle import load_bike  # kept: benches and scripts of today import it from here

__all__ = ["LEVELS", "build_parser", "load_bike", "main", "run", "vehicle_from_args"]
