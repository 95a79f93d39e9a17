"""Uncertainty propagation: what the parameters' standard uncertainties do to the critical
speeds, the stability indexes and the eigenvalues (:func:`propagate`, linear or Monte
Carlo), and eigenvalue bands for the eigenvalue-vs-speed figure (:func:`eigenvalue_bands`).
Global sensitivity (Sobol', Morris) is in :mod:`bikestab.studies.sensitivity`.
"""

from bikestab.uncertainty.bands import EigenvalueBands, eigenvalue_bands
from bikestab.uncertainty.propagate import PROPERTIES, Propagation, propagate

__all__ = ["PROPERTIES", "EigenvalueBands", "Propagation", "eigenvalue_bands", "propagate"]
