"""The modes in a simulated free response, fitted from the samples themselves.

A linear model's free response is a sum of modes, ``x(t) = sum_j b_j w_j exp(lambda_j t)``;
sampled every ``dt`` it obeys ``x_{k+1} = Phi x_k`` with ``Phi = exp(A dt)``. Fitting
``Phi`` to the sampled states by least squares and taking its eigenvalues ``mu_j`` gives
the poles ``lambda_j = ln(mu_j) / dt`` and, with the first sample, each mode's share of
each state: dynamic mode decomposition (Schmid 2010, doi:10.1017/S0022112010001217;
Tu et al. 2014, doi:10.3934/jcd.2014.1.391), here on the states scaled to unit RMS, each
snapshot pair scaled to unit norm (so a growing or decaying response weighs all its
samples alike) and a rank truncated at ``1e-10`` of the largest singular value. A mode's contribution to one
state can then be taken out of the signal (:func:`mode_signal`), so that its peaks, and
only its peaks, are measured: a roll angle that swings about a slowly decaying offset
has no zero crossings, but its weave component does.

Only frequencies below the Nyquist frequency ``1 / (2 dt)`` are resolved.

>>> import numpy as np
>>> t = np.arange(0.0, 5.0, 0.01)
>>> x = np.stack([np.exp(-0.5 * t) * np.cos(2 * np.pi * t) + np.exp(-0.1 * t),
...               np.exp(-0.5 * t) * np.sin(2 * np.pi * t)], axis=1)
>>> fit = fit_modes(t, x, 0.0, delays=2)  # 3 modes in 2 signals: one delay
>>> np.round(np.sort_complex(fit.poles), 6).tolist()
[(-0.5-6.283185j), (-0.5+6.283185j), (-0.1+0j)]
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = [
    "OSCILLATION_SHARE", "ModeFit", "fit_modes", "labelled_eigenvalues", "mode_signal", "name_poles", "select_pole",
]  # fmt: skip


@dataclass(frozen=True)
class ModeFit:
    """The modes of a free response (:func:`fit_modes`).

    Attributes
    ----------
    times : ndarray of float, shape (n_samples,)
        The fitted samples' times [s] (from the start of the free response on).
    poles : ndarray of complex, shape (n_modes,)
        Fitted eigenvalues ``lambda_j`` [1/s], conjugate pairs both present.
    amplitudes : ndarray of complex, shape (n_modes, n_states)
        ``b_j w_j``: mode ``j``'s complex amplitude in each state at ``times[0]`` [state unit].
    residual : ndarray of float, shape (n_samples, n_states)
        The samples minus the sum of all modes [state unit] (rounding for a linear
        response; what the modes do not explain for a nonlinear one).
    dt : float
        The sample interval [s].

    Examples
    --------
    >>> import numpy as np
    >>> t = np.arange(0.0, 2.0, 0.01)
    >>> fit = fit_modes(t, np.exp(-t)[:, None], 0.0)
    >>> fit.poles.round(8).tolist(), fit.amplitudes.shape
    ([(-1+0j)], (1, 1))
    """

    times: np.ndarray
    poles: np.ndarray
    amplitudes: np.ndarray
    residual: np.ndarray
    dt: float

    def component(self, j: int, state: int) -> np.ndarray:
        """Mode ``j``'s contribution to one state, with its conjugate's (a real signal).

        Parameters
        ----------
        j : int
            Index into :attr:`poles` (either member of a pair).
        state : int
            Column of the states.

        Returns
        -------
        ndarray of float, shape (n_samples,)
            ``2 Re(a exp(lambda (t - t0)))`` for a complex pole, ``Re(...)`` for a real
            one [state unit].

        Examples
        --------
        >>> import numpy as np
        >>> t = np.arange(0.0, 1.0, 0.1)
        >>> fit = fit_modes(t, (2.0 * np.exp(-t))[:, None], 0.0)
        >>> float(fit.component(0, 0)[0].round(10))
        2.0
        """
        k = np.arange(len(self.times))
        mu = np.exp(self.poles[j] * self.dt)
        wave = self.amplitudes[j, state] * mu**k
        return (2.0 if self.poles[j].imag != 0.0 else 1.0) * wave.real

    def rms(self, j: int, state: int) -> float:
        """Root mean square of :meth:`component` over the fitted samples [state unit].

        Parameters
        ----------
        j : int
            Index into :attr:`poles`.
        state : int
            Column of the states.

        Returns
        -------
        float
            The component's RMS [state unit].

        Examples
        --------
        >>> import numpy as np
        >>> t = np.arange(0.0, 1.0, 0.1)
        >>> fit = fit_modes(t, np.ones((10, 1)), 0.0)
        >>> round(fit.rms(0, 0), 10)
        1.0
        """
        return float(np.sqrt(np.mean(self.component(j, state) ** 2)))


def fit_modes(t: np.ndarray, x: np.ndarray, t_free: float, rank_tol: float = 1e-10, delays: int = 1) -> ModeFit:
    """Fit the modes of the free response ``x(t)`` for ``t >= t_free``.

    Parameters
    ----------
    t : ndarray of float, shape (n_samples,)
        Uniformly spaced times [s].
    x : ndarray of float, shape (n_samples, n_states)
        The states at those times [their units].
    t_free : float
        When the disturbance has ended [s]; earlier samples are not fitted.
    rank_tol : float, default 1e-10
        Singular values below ``rank_tol`` times the largest are dropped (modes that
        decay to rounding within a sample, or states that stay zero).
    delays : int, default 1
        Delay embedding: fit ``[x_k, ..., x_{k+delays-1}]``, so that fewer states than
        modes (one signal with several modes) can be fitted; 1 (no delays) suffices when
        ``x`` holds every state of a linear model.

    Returns
    -------
    ModeFit
        Poles [1/s], amplitudes and the residual; no modes (shape (0,)) for a response
        that stays zero.

    Raises
    ------
    ValueError
        On fewer than 3 free samples, times that are not uniform, or shapes that disagree.

    Examples
    --------
    >>> import numpy as np
    >>> t = np.arange(0.0, 4.0, 0.001)
    >>> fit = fit_modes(t, (np.exp(-0.3 * t) * np.cos(5.0 * t))[:, None], 0.0, delays=2)
    >>> np.round(fit.poles, 9).tolist()
    [(-0.3+5j), (-0.3-5j)]
    """
    t = np.asarray(t, dtype=float)
    x = np.asarray(x, dtype=float)
    if x.ndim != 2 or x.shape[0] != t.shape[0]:
        raise ValueError(f"fit_modes: x of shape {x.shape} does not match {t.shape[0]} times")
    start = int(np.searchsorted(t, t_free - 1e-9 * max(1.0, abs(t_free)), side="left"))
    t, x = t[start:], x[start:]
    if len(t) < 3:
        raise ValueError(f"fit_modes: {len(t)} samples after t_free = {t_free} s; need at least 3")
    dt = float(t[1] - t[0])
    if not np.allclose(np.diff(t), dt, rtol=1e-6, atol=0.0):
        raise ValueError("fit_modes: the times must be uniformly spaced")
    n = x.shape[1]
    scale = np.sqrt(np.mean(x**2, axis=0))
    scale = np.where(scale > 0.0, scale, 1.0)
    if delays < 1 or delays > len(t) - 2:
        raise ValueError(f"fit_modes: delays = {delays} must be in [1, {len(t) - 2}]")
    xs = x / scale
    m = len(t) - delays + 1
    z = np.concatenate([xs[d : d + m].T for d in range(delays)], axis=0)
    # each snapshot pair scaled by the same factor: x_{k+1} = Phi x_k still holds, and a
    # growing (or decaying) response weighs its early (late) samples as much as the rest
    norms = np.linalg.norm(z[:, :-1], axis=0)
    keep = norms > 0.0
    w = np.where(keep, 1.0 / np.where(keep, norms, 1.0), 0.0)
    z0, z1 = z[:, :-1][:, keep] * w[keep], z[:, 1:][:, keep] * w[keep]
    if z0.shape[1] == 0:
        empty = np.zeros(0, dtype=complex)
        return ModeFit(t, empty, np.zeros((0, n), dtype=complex), x.copy(), dt)
    u, s, vh = np.linalg.svd(z0, full_matrices=False)
    if s.size == 0 or s[0] == 0.0:
        empty = np.zeros(0, dtype=complex)
        return ModeFit(t, empty, np.zeros((0, n), dtype=complex), x.copy(), dt)
    r = int(np.sum(s > rank_tol * s[0]))
    u, s, v = u[:, :r], s[:r], vh[:r].T
    phi = u.T @ z1 @ v / s
    mu, w = np.linalg.eig(phi)
    modes = u @ w
    b, *_ = np.linalg.lstsq(modes, z[:, 0].astype(complex), rcond=None)
    amplitudes = (modes[:n] * b).T * scale
    poles = np.log(mu.astype(complex)) / dt
    k = np.arange(len(t))
    recon = np.real(np.exp(np.outer(k, np.log(mu.astype(complex)))) @ amplitudes)
    return ModeFit(t, poles, amplitudes, x - recon, dt)


def mode_signal(fit: ModeFit, j: int, state: int) -> tuple[np.ndarray, np.ndarray]:
    """One mode's part of one state: its component plus what no mode explains, where the
    mode stands out of that residual.

    Parameters
    ----------
    fit : ModeFit
        The fitted modes.
    j : int
        Index into ``fit.poles``.
    state : int
        Column of the states.

    Returns
    -------
    times : ndarray of float, shape (n_kept,)
        The samples kept [s]: the longest stretch where the mode's envelope is at least
        100 times the residual of that state within a period around each sample (the
        residual is rounding relative to the whole signal: a decaying mode sinks into it,
        and so does a mode that another one outgrows); empty if there is none.
    signal : ndarray of float, shape (n_kept,)
        ``fit.component(j, state) + fit.residual[:, state]`` there [state unit]: the signal
        with every other mode taken out.

    Examples
    --------
    >>> import numpy as np
    >>> t = np.arange(0.0, 3.0, 0.01)
    >>> y = np.exp(-0.2 * t) + np.exp(-t) * np.cos(8.0 * t)
    >>> fit = fit_modes(t, y[:, None], 0.0, delays=4)
    >>> j = int(np.argmax(fit.poles.imag))
    >>> tt, yy = mode_signal(fit, j, 0)
    >>> bool(np.allclose(yy, np.exp(-tt) * np.cos(8.0 * tt), atol=1e-8))
    True
    """
    pole = fit.poles[j]
    y = fit.component(j, state) + fit.residual[:, state]
    # the residual is rounding relative to the whole signal at each time: compare the mode
    # with its largest value within one period (at least 9 samples) around each sample
    half = max(4, int(np.pi / max(abs(pole.imag), 1e-12) / fit.dt) if pole.imag else 4)
    half = min(half, (len(y) - 1) // 2)
    padded = np.pad(np.abs(fit.residual[:, state]), half, mode="edge")
    local = np.lib.stride_tricks.sliding_window_view(padded, 2 * half + 1).max(axis=1)
    k = np.arange(len(y))
    envelope = (2.0 if pole.imag != 0.0 else 1.0) * abs(fit.amplitudes[j, state]) * np.exp(pole.real * fit.dt * k)
    ok = envelope >= 100.0 * local
    # the longest stretch where the mode stands out
    edges = np.diff(np.concatenate([[0], ok.astype(int), [0]]))
    starts, ends = np.nonzero(edges == 1)[0], np.nonzero(edges == -1)[0]
    if starts.size == 0:
        return fit.times[:0], y[:0]
    i = int(np.argmax(ends - starts))
    return fit.times[starts[i] : ends[i]], y[starts[i] : ends[i]]


#: An oscillatory mode is the dominant one when its RMS in the state is at least this
#: fraction of the largest mode's (so a visible oscillation about a decaying offset is
#: measured, not the offset).
OSCILLATION_SHARE = 0.05


def labelled_eigenvalues(model: object, speed: float, n_speeds: int = 101) -> list[tuple[str, complex]]:
    """The model's eigenvalues at ``speed``, each with its mode name from a tracked sweep.

    Parameters
    ----------
    model : Whipple or Extended
        The model (anything with ``sweep(speeds)``).
    speed : float
        Forward speed [m/s], >= 0.
    n_speeds : int, default 101
        Speeds of the sweep from 0 (or the model's ``v_min``, e.g. with no-lag tyres) to
        ``speed`` that track the labels.

    Returns
    -------
    list of (str, complex)
        ``(mode name, eigenvalue [1/s])`` for every eigenvalue (both members of a pair).

    Examples
    --------
    >>> from bikestab import Bicycle, Whipple
    >>> sorted({n for n, _ in labelled_eigenvalues(Whipple(Bicycle.benchmark()), 5.0)})
    ['capsize', 'castering', 'weave']
    """
    # from 0, or from the smallest speed of a model that has one (no-lag tyres)
    lo = min(float(getattr(model, "v_min", None) or 0.0), speed)
    speeds = np.linspace(lo, speed, n_speeds) if speed > lo else np.array([speed])
    sweep = model.sweep(speeds)  # type: ignore[attr-defined]
    return [(str(n), complex(e)) for n, e in zip(sweep.curve_labels, sweep.eigenvalues[-1], strict=True)]


def name_poles(fit: ModeFit, labelled: list[tuple[str, complex]]) -> list[str]:
    """The mode name of each fitted pole: that of the nearest model eigenvalue, compared as
    ``exp(lambda dt)`` (so an aliased pole still finds its mode).

    Parameters
    ----------
    fit : ModeFit
        The fitted modes.
    labelled : list of (str, complex)
        :func:`labelled_eigenvalues` of the model.

    Returns
    -------
    list of str
        One name per pole of ``fit``.

    Examples
    --------
    >>> import numpy as np
    >>> t = np.arange(0.0, 2.0, 0.01)
    >>> name_poles(fit_modes(t, np.exp(-t)[:, None], 0.0), [("capsize", -1.0 + 0j), ("weave", -3 + 4j)])
    ['capsize']
    """
    if not labelled:
        return ["" for _ in fit.poles]
    names = [n for n, _ in labelled]
    mu = np.exp(np.array([e for _, e in labelled]) * fit.dt)
    return [names[int(np.argmin(np.abs(mu - np.exp(p * fit.dt))))] for p in fit.poles]


def select_pole(
    fit: ModeFit, state: int, names: list[str], mode: str | None = None, band: tuple[float, float] | None = None
) -> int:
    """The pole whose metrics are reported: the largest (by RMS in ``state``) of those
    named ``mode`` or in the frequency ``band``; with neither, the dominant one (the
    largest oscillatory mode unless it is below :data:`OSCILLATION_SHARE` of the largest
    mode, then the largest).

    Parameters
    ----------
    fit : ModeFit
        The fitted modes (at least one).
    state : int
        Column of the state measured.
    names : list of str
        The poles' mode names (:func:`name_poles`).
    mode : str or None, default None
        A mode name.
    band : (float, float) or None, default None
        Frequencies ``|Im lambda| / 2 pi`` [Hz], both ends included.

    Returns
    -------
    int
        Index into ``fit.poles`` (the ``+Im`` member of a pair).

    Raises
    ------
    ValueError
        No pole of that name or in that band.

    Examples
    --------
    >>> import numpy as np
    >>> t = np.arange(0.0, 5.0, 0.01)
    >>> y = np.exp(-0.2 * t) + 0.3 * np.exp(-t) * np.cos(8.0 * t)
    >>> fit = fit_modes(t, y[:, None], 0.0, delays=4)
    >>> names = ["capsize" if p.imag == 0 else "weave" for p in fit.poles]
    >>> complex(fit.poles[select_pole(fit, 0, names)].round(6))
    (-1+8j)
    >>> complex(fit.poles[select_pole(fit, 0, names, mode="capsize")].round(6))
    (-0.2+0j)
    """
    cand = [j for j, p in enumerate(fit.poles) if p.imag >= 0.0]
    if mode is not None:
        cand = [j for j in cand if names[j] == mode]
        if not cand:
            found = ", ".join(sorted(set(names)))
            raise ValueError(f"mode {mode!r} is not in this free response (modes in it: {found})")
    if band is not None:
        lo, hi = band
        cand = [j for j in cand if lo <= abs(fit.poles[j].imag) / (2 * np.pi) <= hi]
        if not cand:
            raise ValueError(f"band {lo:g}-{hi:g} Hz: no mode of this free response oscillates there")
    rms = {j: fit.rms(j, state) for j in cand}
    best = max(cand, key=rms.__getitem__)
    if mode is None and band is None:
        osc = [j for j in cand if fit.poles[j].imag > 0.0]
        if osc:
            top = max(osc, key=rms.__getitem__)
            if rms[top] >= OSCILLATION_SHARE * rms[best]:
                best = top
    return best
