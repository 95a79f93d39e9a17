"""The extended model: tyre slip with relaxation and front-frame twist compliance.

Same bodies as the Whipple model, hands off, constant forward speed v; the lateral no-slip
constraints are replaced by linear tyres with relaxation (Doria & Roa 2017,
doi:10.1080/00423114.2017.1403032), and a twist joint lets the front wheel rotate about an
axis perpendicular to the steer axis, ``h_beta`` above the front wheel centre. The
mechanics are derived symbolically in ``tools/derive_extended.py`` (every axis and sign is
documented there) and closed in Rust as ``x' = A(v) x + B u`` with
``A(v) = A0 + v A1 + v^2 A2`` and the states

``phi, delta, beta, v_y, r, phidot, deltadot, betadot, alpha_r, alpha_f, gamma_r, gamma_f``

(without ``beta`` and ``betadot`` when ``rigid_front=True``).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from bikestab import _core
from bikestab.bicycle import Bicycle
from bikestab.modes import ModalAnalysis
from bikestab.tyres import Compliance, Tyre


def _speeds(speeds: Any) -> np.ndarray:
    v = np.ascontiguousarray(np.atleast_1d(np.asarray(speeds, dtype=float)))
    if v.ndim != 1:
        raise ValueError(f"speeds must be a scalar or a 1-D array, got shape {v.shape}")
    return v


class Extended(ModalAnalysis):
    """The linear extended model of one bicycle with tyres and compliance.

    ``tyre``: one :class:`Tyre` for both wheels, or ``(front, rear)``; default nominal.
    ``compliance``: default nominal, ignored (and must be None) with ``rigid_front=True``.
    ``c_delta``: steering damper [N m s/rad].

    Examples
    --------
    >>> model = Extended(Bicycle.benchmark())
    >>> model.state_names[:5]
    ('phi', 'delta', 'beta', 'v_y', 'r')
    >>> ev = model.eigenvalues([10.0])[0]
    >>> bool(np.all(ev.real < 0))
    True
    """

    input_names: tuple[str, ...] = ("Tphi", "Tdelta")

    def __init__(
        self,
        bike: Bicycle,
        tyre: Tyre | tuple[Tyre, Tyre] | None = None,
        compliance: Compliance | None = None,
        rigid_front: bool = False,
        c_delta: float = 0.0,
    ) -> None:
        if not isinstance(bike, Bicycle):
            raise TypeError(f"Extended needs a Bicycle, got {type(bike).__name__}")
        if tyre is None:
            tyre = Tyre.nominal()
        if isinstance(tyre, Tyre):
            front, rear = tyre, tyre
        else:
            try:
                front, rear = tyre
            except (TypeError, ValueError):
                raise TypeError("tyre must be a Tyre or a (front, rear) pair of Tyre") from None
        if not (isinstance(front, Tyre) and isinstance(rear, Tyre)):
            raise TypeError("tyre must be a Tyre or a (front, rear) pair of Tyre")
        if rigid_front and compliance is not None:
            raise ValueError("rigid_front=True has no twist joint: pass compliance=None")
        if not rigid_front and compliance is None:
            compliance = Compliance.nominal()
        if compliance is not None and not isinstance(compliance, Compliance):
            raise TypeError(f"compliance must be a Compliance, got {type(compliance).__name__}")
        if isinstance(c_delta, bool) or not isinstance(c_delta, (int, float)):
            raise TypeError(f"c_delta must be a real number, got {c_delta!r}")
        self.bike = bike
        self.front_tyre = front
        self.rear_tyre = rear
        self.compliance = compliance
        self.rigid_front = bool(rigid_front)
        self.c_delta = float(c_delta)
        # Built and validated once (ValueError naming the field), before any computation.
        self._model = _core.ExtendedModel(
            bike.values,
            front.values,
            rear.values,
            None if compliance is None else compliance.values,
            self.c_delta,
        )
        self.state_names: tuple[str, ...] = tuple(self._model.state_names)

    @property
    def n_states(self) -> int:
        """12, or 10 with a rigid front frame."""
        return len(self.state_names)

    def state_matrix(self, v: float | Any) -> np.ndarray:
        """``A(v)``: shape (n, n) for a scalar speed, (k, n, n) for an array."""
        a = self._model.state_matrices(_speeds(v))
        return a[0] if np.ndim(v) == 0 else a

    def input_matrix(self) -> np.ndarray:
        """``B`` (n x 2) for ``[Tphi, Tdelta]`` [N m]."""
        return self._model.input_matrix()

    def lateral_force_input(self, x: float, z: float) -> np.ndarray:
        """Input column (n,) of a lateral force [N] (positive right) on the rear frame at
        ``(x, z)`` [m], e.g. the saddle."""
        return self._model.lateral_force_input(float(x), float(z))

    def mass_matrix(self) -> np.ndarray:
        """Mechanical mass matrix on the speeds ``v_y, r, phidot, deltadot[, betadot]``."""
        return self._model.mechanics()[0]

    def gravity_stiffness(self) -> np.ndarray:
        """Gravity stiffness ``g K0`` on ``phi, delta[, beta]``."""
        return self._model.mechanics()[1]

    def eigenvalues(self, speeds: Any, threads: int | None = None) -> np.ndarray:
        """Eigenvalues of ``A(v)``, shape (n_speeds, n), each row sorted by real part
        (a complex pair with ``+im`` first) [1/s]."""
        return self._model.eigenvalues(_speeds(speeds), threads)

    def _core_state_space(self) -> Any:
        """The model as a ``bikestab._core.StateSpace`` (for sweeps, indexes, responses)."""
        return self._model.state_space()

    def simulate(self, t_end: float, dt_out: float = 0.001, **kw: Any) -> Any:
        """Time response: see :func:`bikestab.sim.simulate` (``speed=`` is required;
        ``disturbance``, ``tyres``, ``x0``, ``saturation``, ``method``, ``rtol``, ``atol``)."""
        from bikestab.sim import simulate

        return simulate(self, t_end, dt_out, **kw)

    def __repr__(self) -> str:
        front = "rigid front" if self.rigid_front else f"{self.compliance}"
        return f"Extended({self.bike.name!r}, {front}, c_delta={self.c_delta})"
