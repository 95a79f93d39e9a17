"""Uncertainty bands of the eigenvalues against speed (linear propagation per speed), and
their drawing into the eigenvalue figure (:func:`bikestab.plots.plot_eigenvalues` with
``uncertainty=``)."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from bikestab.uncertainty import linear


@dataclass(frozen=True)
class EigenvalueBands:
    """Mode eigenvalues against speed with their standard uncertainties (linear).

    Attributes
    ----------
    speeds : numpy.ndarray
        Shape ``(s,)`` [m/s].
    modes : dict of str to numpy.ndarray
        Mode -> representative eigenvalue (:attr:`bikestab.Sweep.modes`), complex ``(s,)`` [1/s].
    std_real, std_imag : dict of str to numpy.ndarray
        Mode -> standard uncertainty of its real and imaginary part, ``(s,)`` [1/s].
    names : tuple of str
        The uncertain parameters.

    Examples
    --------
    >>> from bikestab import Bicycle
    >>> bike = Bicycle.from_dict(Bicycle.benchmark().to_dict(), uncertainty={"c": 0.002})
    >>> b = eigenvalue_bands(bike, [3.0, 5.0])
    >>> b.std_real["weave"].round(4).tolist()
    [0.0208, 0.0244]
    """

    speeds: np.ndarray
    modes: dict[str, np.ndarray]
    std_real: dict[str, np.ndarray]
    std_imag: dict[str, np.ndarray]
    names: tuple[str, ...]

    def draw(self, ax: Any, k: float = 2.0) -> None:
        """Shade the bands into ``ax`` (:func:`draw_bands`).

        Parameters
        ----------
        ax : matplotlib.axes.Axes
        k : float, default 2.0
            Coverage factor.

        Examples
        --------
        >>> import matplotlib
        >>> matplotlib.use("Agg")
        >>> import matplotlib.pyplot as plt
        >>> from bikestab import Bicycle
        >>> bike = Bicycle.from_dict(Bicycle.benchmark().to_dict(), uncertainty={"c": 0.002})
        >>> fig, ax = plt.subplots()
        >>> eigenvalue_bands(bike, [3.0, 5.0]).draw(ax)
        >>> plt.close(fig)
        """
        draw_bands(ax, self, k)


def eigenvalue_bands(
    model_or_vehicle: Any,
    speeds: Any,
    sigma: Mapping[str, float] | None = None,
    correlation: Any = None,
    model: str | None = None,
) -> EigenvalueBands:
    """Linear standard uncertainties of every mode's eigenvalue at each speed.

    ``d lambda/dp`` from the left and right eigenvectors (:func:`linear.eigen_derivative`),
    ``var = g S g^T`` with the parameter covariance ``S``. Near a coalescence of two
    real roots (a double eigenvalue) the first-order derivative is unbounded: the band
    is widest there and not meaningful at that speed.

    Parameters
    ----------
    model_or_vehicle : Vehicle, Bicycle, str, Whipple or Extended
        As :func:`bikestab.uncertainty.propagate`.
    speeds : array_like
        Speeds [m/s], shape ``(s,)``.
    sigma, correlation, model
        As :func:`bikestab.uncertainty.propagate`.

    Returns
    -------
    EigenvalueBands

    Examples
    --------
    >>> from bikestab import Bicycle
    >>> bike = Bicycle.from_dict(Bicycle.benchmark().to_dict(), uncertainty={"c": 0.002})
    >>> sorted(eigenvalue_bands(bike, [5.0]).modes)
    ['capsize', 'castering', 'weave']
    """
    from bikestab.studies.samples import base_vehicle, nominal_values, sample_spec
    from bikestab.uncertainty.propagate import _correlation, _uncertain, _vehicle_of

    veh = _vehicle_of(model_or_vehicle)
    v = np.atleast_1d(np.asarray(speeds, dtype=float))
    spec0 = sample_spec(veh, [], np.zeros((1, 0)), model)
    names, sd = _uncertain(spec0, veh, sigma)
    corr = _correlation(correlation, names)
    x0 = nominal_values(spec0, names)
    spec = sample_spec(veh, names, x0[None, :], spec0.model)
    modes = base_vehicle(spec).model(spec.model).sweep(v).modes
    a, da, _ = linear.matrix_derivatives(spec, x0, v)
    cov = np.outer(sd, sd) * corr
    sr: dict[str, np.ndarray] = {m: np.empty(len(v)) for m in modes}
    si: dict[str, np.ndarray] = {m: np.empty(len(v)) for m in modes}
    for i in range(len(v)):
        for m, lam in modes.items():
            _, d = linear.eigen_derivative(a[i], da[:, i], complex(lam[i]))
            sr[m][i] = np.sqrt(max(d.real @ cov @ d.real, 0.0))
            si[m][i] = np.sqrt(max(d.imag @ cov @ d.imag, 0.0))
    return EigenvalueBands(speeds=v, modes=dict(modes), std_real=sr, std_imag=si, names=names)


def draw_bands(ax: Any, bands: EigenvalueBands, k: float = 2.0) -> None:
    """Shade ``Re lambda +/- k std`` (and ``|Im lambda| +/- k std``) of every mode.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        The axes of the eigenvalue figure.
    bands : EigenvalueBands
        From :func:`eigenvalue_bands`.
    k : float, default 2.0
        Coverage factor (2: about 95 % for a normal output).

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> import matplotlib.pyplot as plt
    >>> from bikestab import Bicycle
    >>> bike = Bicycle.from_dict(Bicycle.benchmark().to_dict(), uncertainty={"c": 0.002})
    >>> fig, ax = plt.subplots()
    >>> draw_bands(ax, eigenvalue_bands(bike, [3.0, 5.0]))
    >>> len(ax.collections) >= 3
    True
    >>> plt.close(fig)
    """
    from bikestab.style import mode_style

    if not isinstance(bands, EigenvalueBands):
        raise TypeError(f"uncertainty must be an EigenvalueBands (bikestab.uncertainty.eigenvalue_bands), got "
                        f"{type(bands).__name__}")  # fmt: skip
    for m, lam in bands.modes.items():
        colour = mode_style(m).colour
        lo, hi = lam.real - k * bands.std_real[m], lam.real + k * bands.std_real[m]
        ax.fill_between(bands.speeds, lo, hi, color=colour, alpha=0.3, lw=0,
                        label=f"{m} Re \u00b1 {k:g} std")  # fmt: skip
        im = np.abs(lam.imag)
        if np.any(im > 0):
            sel = im > 0
            lo, hi = im - k * bands.std_imag[m], im + k * bands.std_imag[m]
            ax.fill_between(bands.speeds, np.where(sel, lo, np.nan), np.where(sel, hi, np.nan), color=colour,
                            alpha=0.15, lw=0)  # fmt: skip
