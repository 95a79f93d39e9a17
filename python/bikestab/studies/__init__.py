"""The applications built on the library: the studies and their figures.

- :mod:`bikestab.studies.batch`: indexes of many parameter sets in one call into the core
  (:func:`evaluate_points`, :func:`parameter_arrays`; re-exported here), the engine of
- :mod:`bikestab.studies.grid`: dense parameter grids, chunked and resumable;
- :mod:`bikestab.studies.doe` and :mod:`bikestab.studies.factorial`: the 2^k factorial
  study of tyre and compliance properties and its analysis;
- :mod:`bikestab.studies.ebike`: the e-bike design study (Whipple model);
- :mod:`bikestab.studies.motorcycle`: the Electra-Glide weave and wobble study;
- :mod:`bikestab.studies.figures`: the figures of these studies.

The modules depend on the library (``bikestab.vehicle``, ``bikestab.tables``, ...), never on
the command line (:mod:`bikestab.cli`) or the explorer.
"""

from bikestab.studies.batch import evaluate_points, parameter_arrays

__all__ = ["evaluate_points", "parameter_arrays"]
