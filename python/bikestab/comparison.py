"""Figures that compare: the eigenvalues of several bicycles or vehicles in one figure
(:func:`compare`) and Bode plots of steer torque to roll and steer angle (:func:`bode`).

Both take what a model is made of (a :class:`~bikestab.Bicycle`: its Whipple model; a
:class:`~bikestab.Vehicle`: ``vehicle.model()``; or a model itself) and draw numbers the
core computes: tracked, labelled eigenvalues (``model.sweep``) and frequency responses
``G(i 2 pi f) = e_out^T (i 2 pi f I - A(v))^-1 B e_in`` (``model.frequency_response``).
Mode colours come from :mod:`bikestab.style`; re-exported as ``bikestab.plots.compare`` and
``bikestab.plots.bode``.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from bikestab._mpl import pyplot
from bikestab.style import mode_style

#: Line styles that tell the compared vehicles apart (the colour is the mode's).
VEHICLE_LINESTYLES = ("-", "--", ":", "-.")


def as_model(item: Any) -> Any:
    """The model of a Bicycle (Whipple), a Vehicle (``vehicle.model()``) or a model (as is).

    Parameters
    ----------
    item : Bicycle, Vehicle or model
        What to analyse.

    Returns
    -------
    Whipple or Extended

    Examples
    --------
    >>> from bikestab import Bicycle
    >>> type(as_model(Bicycle.benchmark())).__name__
    'Whipple'
    """
    # Through the package's public names, at call time: plots re-exports this module, and
    # the model modules import plots (for their .plot methods), so a module-level import of
    # whipple or vehicle here would close a cycle plots -> comparison -> whipple -> plots.
    import bikestab

    if isinstance(item, bikestab.Bicycle):
        return bikestab.Whipple(item)
    if isinstance(item, bikestab.Vehicle):
        return item.model()
    if hasattr(item, "sweep") and hasattr(item, "frequency_response"):
        return item
    raise TypeError(f"expected a Bicycle, a Vehicle or a model, got {type(item).__name__}")


def _label(item: Any, model: Any) -> str:
    bike = getattr(item, "bike", item if hasattr(item, "name") else getattr(model, "bike", None))
    name = getattr(bike, "name", type(item).__name__)
    return f"{name} ({type(model).__name__})"


def compare(items: Sequence[Any], speeds: Any, labels: Sequence[str] | None = None, title: str = "") -> Any:
    """Real parts and frequencies of the modes of several bicycles or vehicles against speed.

    Parameters
    ----------
    items : sequence of Bicycle, Vehicle or model
        What to compare (up to 4 are told apart by line style; more repeat the styles).
    speeds : array_like of float, shape (n_speeds,)
        Speeds [m/s].
    labels : sequence of str, optional
        One label per item (default: the bicycle's name and the model).
    title : str, optional
        Figure title.

    Returns
    -------
    matplotlib.figure.Figure
        Two axes sharing the speed axis [m/s]: the real part of each mode's eigenvalue [1/s]
        (zero line: stability boundary) and its frequency ``|Im| / (2 pi)`` [Hz]; colour:
        the mode (:func:`bikestab.style.mode_style`), line style: the item.

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> from bikestab import Bicycle
    >>> bikes = [Bicycle.benchmark(), Bicycle.named("browser_jason")]
    >>> fig = compare(bikes, np.linspace(0.0, 10.0, 51))
    >>> [ax.get_ylabel() for ax in fig.axes]
    ['real part [1/s]', 'frequency [Hz]']
    >>> plt.close(fig)
    """
    items = list(items)
    if not items:
        raise ValueError("compare needs at least one bicycle, vehicle or model")
    if labels is not None and len(labels) != len(items):
        raise ValueError(f"labels: {len(labels)} given for {len(items)} items")
    v = np.asarray(speeds, dtype=float)
    plt = pyplot()
    fig, (ax_re, ax_f) = plt.subplots(2, 1, sharex=True, figsize=(8, 7), constrained_layout=True)
    for n, item in enumerate(items):
        model = as_model(item)
        sweep = model.sweep(v)
        ls = VEHICLE_LINESTYLES[n % len(VEHICLE_LINESTYLES)]
        name = labels[n] if labels is not None else _label(item, model)
        for mode, ev in sweep.modes.items():
            colour = mode_style(mode).colour
            ax_re.plot(sweep.speeds, ev.real, color=colour, ls=ls, lw=1.6, label=f"{name}: {mode}")
            ax_f.plot(sweep.speeds, sweep.frequencies[mode], color=colour, ls=ls, lw=1.6)
    ax_re.axhline(0.0, color="0.5", lw=0.8)
    ax_re.set_ylabel("real part [1/s]")
    ax_f.set_ylabel("frequency [Hz]")
    ax_f.set_xlabel("speed [m/s]")
    ax_re.set_ylim(-10.0, 10.0)
    ax_f.legend(*ax_re.get_legend_handles_labels(), fontsize=7, ncol=2, loc="upper left")
    fig.suptitle(title or "Eigenvalues compared (colour: mode, line style: vehicle)")
    return fig


def bode(
    item: Any,
    speeds: Sequence[float],
    freqs: Any = None,
    outputs: Sequence[str] = ("phi", "delta"),
    input: str = "Tdelta",  # noqa: A002  (the input's name, as in model.frequency_response)
    title: str = "",
) -> Any:
    """Bode plot: magnitude [dB] and phase [deg] of ``input`` to each output against frequency.

    Parameters
    ----------
    item : Bicycle, Vehicle or model
        What to analyse.
    speeds : sequence of float
        Speeds [m/s], one curve each.
    freqs : array_like of float, optional
        Frequencies [Hz] (default 200 log-spaced from 0.01 to 100 Hz).
    outputs : sequence of str, optional
        Output states (default roll ``"phi"`` and steer ``"delta"`` angle [rad]).
    input : str, optional
        The input (default steer torque ``"Tdelta"`` [N m]).
    title : str, optional
        Figure title.

    Returns
    -------
    matplotlib.figure.Figure
        Two rows (magnitude ``20 log10 |G|`` [dB re 1 rad/(N m)], unwrapped phase [deg])
        by one column per output, log frequency axis [Hz].

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> from bikestab import Bicycle
    >>> fig = bode(Bicycle.benchmark(), [3.0, 5.0, 8.0])
    >>> len(fig.axes), fig.axes[0].get_ylabel()
    (4, 'magnitude [dB]')
    >>> plt.close(fig)
    """
    model = as_model(item)
    f = np.logspace(-2, 2, 200) if freqs is None else np.asarray(freqs, dtype=float)
    speeds = [float(s) for s in speeds]
    if not speeds:
        raise ValueError("bode needs at least one speed")
    plt = pyplot()
    fig, axes = plt.subplots(
        2, len(outputs), sharex=True, figsize=(5 * len(outputs), 6), constrained_layout=True, squeeze=False
    )
    cmap = plt.get_cmap("viridis")
    for j, out in enumerate(outputs):
        for k, v in enumerate(speeds):
            fr = model.frequency_response(v, input, out, f)
            colour = cmap(k / max(1, len(speeds) - 1) * 0.9)
            axes[0, j].semilogx(f, fr.magnitude_db, color=colour, label=f"{v:g} m/s")
            axes[1, j].semilogx(f, fr.phase, color=colour)
        axes[0, j].set_title(f"{input} -> {out}")
        axes[0, j].set_ylabel("magnitude [dB]")
        axes[1, j].set_ylabel("phase [deg]")
        axes[1, j].set_xlabel("frequency [Hz]")
        for ax in axes[:, j]:
            ax.grid(True, which="both", lw=0.3)
    axes[0, 0].legend(fontsize=8)
    fig.suptitle(title or f"{_label(item, model)}: frequency response")
    return fig
