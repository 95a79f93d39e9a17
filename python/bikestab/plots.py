"""Figures (matplotlib, imported lazily so that the numerics never need it)."""

from __future__ import annotations

from typing import Any

import numpy as np


def _pyplot() -> Any:
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    return plt


def plot_eigenvalues(
    speeds: np.ndarray,
    eigenvalues: np.ndarray,
    marks: dict[str, float] | None = None,
    title: str = "",
    ax: Any = None,
    uncertainty: Any = None,
) -> Any:
    """Real and imaginary parts of the eigenvalues against speed.

    In the style of Meijaard et al. (2007), doi:10.1098/rspa.2007.1857, Figure 3: real
    parts as solid dots, |imaginary| parts as thin grey points; vertical lines at the speeds
    in ``marks`` (e.g. weave and capsize, in the mode's colour of :mod:`bikestab.style`);
    the legend outside the data.

    Parameters
    ----------
    speeds : ndarray of float, shape (n_speeds,)
        Increasing speeds [m/s].
    eigenvalues : ndarray of complex, shape (n_speeds, n_states)
        Eigenvalues at each speed [1/s] (e.g. :meth:`Whipple.eigenvalues`).
    marks : dict[str, float] or None, optional
        Label to speed [m/s] of vertical lines; NaN speeds are skipped.
    title : str, optional
        Axes title.
    ax : matplotlib.axes.Axes or None, optional
        Axes to draw into (None: a new figure).
    uncertainty : bikestab.uncertainty.EigenvalueBands or None, optional
        Shade each mode's ``+/- 2 std`` band (:func:`bikestab.uncertainty.eigenvalue_bands`,
        its :meth:`~bikestab.uncertainty.EigenvalueBands.draw`).

    Returns
    -------
    matplotlib.figure.Figure
        The figure: eigenvalue [1/s] against speed [m/s].

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> from bikestab import Bicycle, Whipple
    >>> model = Whipple(Bicycle.benchmark())
    >>> v = np.linspace(0.0, 10.0, 101)
    >>> cs = model.critical_speeds()
    >>> fig = plot_eigenvalues(v, model.eigenvalues(v), {"weave": cs.weave_speed, "capsize": cs.capsize_speed})
    >>> [t.get_text() for t in fig.axes[0].get_legend().get_texts()][2:]
    ['weave 4.292 m/s', 'capsize 6.024 m/s']
    >>> plt.close(fig)
    """
    from bikestab.style import MODE_STYLES, mode_style

    plt = _pyplot()
    if ax is None:
        fig, ax = plt.subplots(figsize=(8.5, 4.5))
    else:
        fig = ax.figure
    ev = np.asarray(eigenvalues)
    v = np.repeat(np.asarray(speeds)[:, None], ev.shape[1], axis=1)
    ax.plot(v.ravel(), ev.real.ravel(), ".", ms=2.0, color="k", label="real part")
    im = np.abs(ev.imag)
    sel = im > 0
    ax.plot(v[sel], im[sel], ".", ms=1.0, color="0.55", label="|imaginary part|")
    ax.axhline(0.0, color="0.5", lw=0.8)
    if uncertainty is not None:  # bands drawn by their own object: plots imports no numerics
        if not callable(getattr(uncertainty, "draw", None)):
            raise TypeError(f"uncertainty must be an EigenvalueBands, got {type(uncertainty).__name__}")
        uncertainty.draw(ax)
    for label, speed in (marks or {}).items():
        if np.isfinite(speed):
            colour = mode_style(label).colour if label in MODE_STYLES else "0.3"
            ax.axvline(speed, ls="--", lw=1.0, color=colour, label=f"{label} {speed:.3f} m/s", gid=f"mode:{label}")
    lo = max(-20.0, float(np.nanmin(ev.real)) - 1.0)
    hi = min(20.0, float(np.nanmax(np.concatenate([ev.real.ravel(), im.ravel()]))) + 1.0)
    ax.set_ylim(lo, hi)
    ax.set_xlim(float(speeds[0]), float(speeds[-1]))
    ax.set_xlabel("speed v [m/s]")
    ax.set_ylabel("eigenvalue [1/s]")
    if title:
        ax.set_title(title)
    _outside_legend(fig, ax, markerscale=4)
    fig.tight_layout()
    return fig


def plot_real_and_frequency(
    speeds: np.ndarray,
    eigenvalues: np.ndarray,
    title: str = "",
    real_limits: tuple[float, float] = (-30.0, 10.0),
) -> Any:
    """Two panels against speed: real parts and damped natural frequencies.

    The real parts of all eigenvalues [1/s] (clipped to ``real_limits``: the fast tyre
    modes lie far below) and the frequencies ``|Im lambda| / 2 pi`` [Hz] of the
    oscillatory ones.

    Parameters
    ----------
    speeds : ndarray of float, shape (n_speeds,)
        Increasing speeds [m/s].
    eigenvalues : ndarray of complex, shape (n_speeds, n_states)
        Eigenvalues at each speed [1/s].
    title : str, optional
        Title of the upper panel.
    real_limits : (float, float), optional
        y limits of the real-part panel [1/s] (default -30 to 10).

    Returns
    -------
    matplotlib.figure.Figure
        Two panels sharing the speed axis [m/s].

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> from bikestab import Bicycle, Extended
    >>> v = np.linspace(1.0, 10.0, 10)
    >>> fig = plot_real_and_frequency(v, Extended(Bicycle.benchmark()).eigenvalues(v))
    >>> [ax.get_ylabel() for ax in fig.axes], [float(y) for y in fig.axes[0].get_ylim()]
    (['real part [1/s]', 'frequency [Hz]'], [-30.0, 10.0])
    >>> plt.close(fig)
    """
    plt = _pyplot()
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(7, 7), sharex=True)
    ev = np.asarray(eigenvalues)
    v = np.repeat(np.asarray(speeds)[:, None], ev.shape[1], axis=1)
    ax1.plot(v.ravel(), ev.real.ravel(), ".", ms=1.5, color="k")
    ax1.axhline(0.0, color="0.5", lw=0.8)
    ax1.set_ylim(*real_limits)
    ax1.set_ylabel("real part [1/s]")
    osc = ev.imag > 1e-9
    ax2.plot(v[osc], ev.imag[osc] / (2 * np.pi), ".", ms=1.5, color="0.3")
    ax2.set_ylim(0.0, min(30.0, float(np.nanmax(ev.imag[osc] / (2 * np.pi), initial=1.0)) * 1.05))
    ax2.set_ylabel("frequency [Hz]")
    ax2.set_xlabel("speed v [m/s]")
    ax2.set_xlim(float(speeds[0]), float(speeds[-1]))
    if title:
        ax1.set_title(title)
    fig.tight_layout()
    return fig


def _outside_legend(fig: Any, ax: Any, handles: list[Any] | None = None, **kw: Any) -> Any:
    """A legend to the right of ``ax``, outside its data area (the figure keeps room for it)."""
    if handles is None:
        handles, labels = ax.get_legend_handles_labels()
    else:
        labels = [h.get_label() for h in handles]
    return ax.legend(handles, labels, loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0,
                     fontsize=8, frameon=False, **kw)  # fmt: skip


def plot_sweep(sweep: Any, indexes: Any, title: str = "") -> Any:
    """Two panels over speed: the modes' real parts with their areas, and frequencies.

    (1) The real part ``g(v) = max Re lambda`` of every mode in its colour and line style
    (:func:`bikestab.style.mode_style`), the stability area ``max(0, -g)`` of weave,
    capsize and wobble shaded in the mode's colour, and the self-stable intervals as a
    band along the top of the panel with their ends as dotted lines (so that the shaded
    areas stay readable); (2) the frequencies ``|Im lambda| / (2 pi)`` [Hz] of the
    oscillatory modes. One legend, outside the data, names the curves of both panels; the
    areas are given in 1/s x m/s. Each line's ``gid`` is ``"mode:NAME"``.

    Parameters
    ----------
    sweep : Sweep
        Tracked, labelled eigenvalues (:meth:`Whipple.sweep`, :meth:`Extended.sweep`).
    indexes : Indexes
        Areas (shown in the legend) and self-stable intervals.
    title : str, optional
        Title of the upper panel.

    Returns
    -------
    matplotlib.figure.Figure
        Real parts [1/s] and frequencies [Hz] against speed [m/s].

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> from bikestab import Bicycle, Whipple
    >>> model = Whipple(Bicycle.benchmark())
    >>> fig = plot_sweep(model.sweep(np.linspace(0.0, 10.0, 41)), model.indexes(0.0, 10.0))
    >>> [t.get_text() for t in fig.axes[0].get_legend().get_texts()]  # doctest: +NORMALIZE_WHITESPACE
    ['weave', 'weave area 12.15 (1/s x m/s)', 'capsize', 'capsize area 12.16 (1/s x m/s)', 'castering',
     'self-stable 4.29-6.02 m/s']
    >>> plt.close(fig)
    """
    from matplotlib.patches import Patch

    from bikestab.style import SELF_STABLE, mode_style

    plt = _pyplot()
    fig, (ax, axf) = plt.subplots(2, 1, figsize=(9, 7), sharex=True)
    v = np.asarray(sweep.speeds)
    order = np.argsort(v)
    v = v[order]
    real = sweep.real_parts()
    handles = []
    for name, g in real.items():
        g = g[order]
        st = mode_style(name)
        (line,) = ax.plot(v, g, lw=1.5, color=st.colour, ls=st.linestyle, label=name, gid=f"mode:{name}")
        handles.append(line)
        if sweep.mode_labels[name] in ("weave", "capsize", "wobble") and name == sweep.mode_labels[name]:
            area = getattr(indexes, f"{name}_area", None)
            ax.fill_between(v, g, 0.0, where=g < 0, color=st.colour, alpha=0.15, lw=0)
            if area is not None:
                handles.append(Patch(color=st.colour, alpha=0.3, lw=0, label=f"{name} area {area:.4g} (1/s x m/s)"))
    intervals = list(indexes.self_stable_intervals)
    for a, b in intervals:
        ax.axvspan(a, b, ymin=0.94, ymax=1.0, color=SELF_STABLE, lw=0, zorder=3)
        ax.text(0.5 * (a + b), 0.97, "self-stable", transform=ax.get_xaxis_transform(), ha="center", va="center",
                fontsize=7, color="white", zorder=4, clip_on=True)  # fmt: skip
        for x in (a, b):
            for axis in (ax, axf):
                axis.axvline(x, color=SELF_STABLE, lw=0.9, ls=":", zorder=1)
    if intervals:
        text = ", ".join(f"{a:.3g}-{b:.3g}" for a, b in intervals)
        handles.append(Patch(color=SELF_STABLE, lw=0, label=f"self-stable {text} m/s"))
    ax.axhline(0.0, color="0.4", lw=0.8)
    allg = np.concatenate([g for g in real.values()])
    lo = max(-15.0, float(np.nanmin(allg)) - 0.5)
    hi = min(15.0, float(np.nanmax(allg)) + 0.5)
    ax.set_ylim(lo, hi + 0.08 * (hi - lo))  # room for the self-stable band above the curves
    ax.set_ylabel("real part [1/s]")
    _outside_legend(fig, ax, handles)
    if title:
        ax.set_title(title)
    for name, f in sweep.frequencies.items():
        f = f[order]
        if np.any(f > 0):
            st = mode_style(name)
            axf.plot(v, np.where(f > 0, f, np.nan), lw=1.5, color=st.colour, ls=st.linestyle, label=name,
                     gid=f"mode:{name}")  # fmt: skip
    axf.set_xlabel("speed v [m/s]")
    axf.set_ylabel("frequency [Hz]")
    axf.set_xlim(float(v[0]), float(v[-1]))
    axf.text(1.02, 1.0, "curves as in the\nlegend above", transform=axf.transAxes, fontsize=8, va="top")
    fig.tight_layout()
    return fig


_UNITS = {
    "phi": ("roll phi", "rad"),
    "delta": ("steer delta", "rad"),
    "beta": ("twist beta", "rad"),
    "r": ("yaw rate r", "rad/s"),
    "v_y": ("lateral velocity v_y", "m/s"),
    "phidot": ("roll rate", "rad/s"),
    "deltadot": ("steer rate", "rad/s"),
    "betadot": ("twist rate", "rad/s"),
}


def plot_response(frame: Any, states: list[str], title: str = "") -> Any:
    """Time histories of some states, one panel each, in degrees for angles and deg/s for rates.

    Parameters
    ----------
    frame : pandas.DataFrame
        A response frame indexed by time [s] (:attr:`Response.frame`).
    states : list of str
        Columns to draw.
    title : str, optional
        Title of the top panel.

    Returns
    -------
    matplotlib.figure.Figure
        ``len(states)`` panels sharing the time axis [s].

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> from bikestab import Bicycle, Whipple
    >>> r = Whipple(Bicycle.benchmark()).simulate(2.0, 0.01, speed=5.0)
    >>> fig = plot_response(r.frame, ["phi", "deltadot"])
    >>> [ax.get_ylabel() for ax in fig.axes]
    ['roll phi [deg]', 'steer rate [deg/s]']
    >>> plt.close(fig)
    """
    plt = _pyplot()
    fig, axes = plt.subplots(len(states), 1, figsize=(7, 1.9 * len(states) + 0.8), sharex=True, squeeze=False)
    t = frame.index.to_numpy()
    for ax, s in zip(axes[:, 0], states, strict=True):
        label, unit = _UNITS.get(s, (s, ""))
        y = frame[s].to_numpy()
        if unit.startswith("rad"):
            y, unit = np.degrees(y), unit.replace("rad", "deg")
        ax.plot(t, y, lw=0.9)
        ax.axhline(0.0, color="0.6", lw=0.6)
        ax.set_ylabel(f"{label} [{unit}]", fontsize=8)
    axes[-1, 0].set_xlabel("time t [s]")
    axes[-1, 0].set_xlim(float(t[0]), float(t[-1]))
    if title:
        axes[0, 0].set_title(title, fontsize=9)
    fig.tight_layout()
    return fig


def plot_spectrogram(spec: Any, speed: Any = None, title: str = "", f_max: float | None = None) -> Any:
    """A spectrogram as log10 power over time and frequency.

    Parameters
    ----------
    spec : bikestab.sim.Spectrogram
        The spectrogram (:meth:`Response.spectrogram`).
    speed : pandas.Series or None, optional
        Speed [m/s] indexed by time [s]; drawn on a second axis when it varies.
    title : str, optional
        Axes title.
    f_max : float or None, optional
        Upper frequency limit [Hz] (None: all).

    Returns
    -------
    matplotlib.figure.Figure
        Log10 PSD (6 decades shown) over time [s] and frequency [Hz], with a colour bar.

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> from bikestab import Bicycle, Whipple
    >>> r = Whipple(Bicycle.benchmark()).simulate(6.0, 0.01, speed=5.0)
    >>> fig = plot_spectrogram(r.spectrogram("delta", window_s=1.0), f_max=5.0)
    >>> [float(y) for y in fig.axes[0].get_ylim()]
    [0.0, 5.0]
    >>> plt.close(fig)
    """
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(7, 4.2))
    p = np.log10(np.maximum(spec.power, 1e-30))
    top = float(np.nanmax(p))
    mesh = ax.pcolormesh(spec.times, spec.frequencies, p, shading="auto", vmin=top - 6.0, vmax=top, cmap="magma")
    fig.colorbar(mesh, ax=ax, label=f"log10 PSD of {spec.state}", pad=0.14)
    ax.set_xlabel("time t [s]")
    ax.set_ylabel("frequency [Hz]")
    if f_max is not None:
        ax.set_ylim(0.0, f_max)
    if speed is not None and float(np.ptp(speed.to_numpy())) > 0.0:
        ax2 = ax.twinx()
        ax2.plot(speed.index.to_numpy(), speed.to_numpy(), color="c", lw=1.0)
        ax2.set_ylabel("speed [m/s]", color="c")
    if title:
        ax.set_title(title, fontsize=9)
    fig.tight_layout()
    return fig


# The geometry, comparison and Bode figures (issue 16) live in their own modules.
from bikestab.comparison import bode as bode  # noqa: E402
from bikestab.comparison import compare as compare  # noqa: E402
from bikestab.geometry import geometry as geometry  # noqa: E402
