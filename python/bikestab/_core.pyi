"""Type stubs of the compiled core (``src/``): conversion and error mapping only.

Parameter arrays have shape ``(n, 26)`` in the order of :func:`bicycle_names`, or
``(n, 27)`` with each set's triangle tolerance [kg m^2] last (``Bicycle::triangle_tolerance``:
the excess over a triangle inequality accepted as measurement error; ``inf``: inertias that
need not be a rigid body's, only positive semidefinite). Invalid
values and option strings raise :class:`InvalidParameterError` (a ``ValueError``) naming
the field, its value and what is allowed; bad shapes raise ``ValueError``; solver
failures and internal errors raise ``RuntimeError``. ``threads=None`` uses all cores
(``RAYON_NUM_THREADS``); results do not depend on the thread count.

Batches of parameter sets (``sets``) are a dict of stacked arrays, row ``i`` being set
``i``: ``bikes`` (n, 26) and, for the models with tyres, ``front`` and ``rear`` (n, 7),
``compliance`` (n, 3) or None (rigid front) and ``c_delta`` (n,).
"""

from typing import Any, final

import numpy as np
import numpy.typing as npt

_F = npt.NDArray[np.float64]
_C = npt.NDArray[np.complex128]
_Sets = dict[str, npt.NDArray[np.float64] | None]

__all__ = [
    "__version__",
    "aero_names",
    "bicycle_names",
    "design_add_hub_motor",
    "design_add_mass",
    "design_box_inertia",
    "doe_analyse",
    "doe_correlations",
    "doe_design_matrix",
    "doe_term_orders",
    "extended_eigenvalues",
    "extended_matrix_derivatives",
    "extended_simulate_metrics",
    "extended_state_names",
    "ExtendedModel",
    "InvalidParameterError",
    "MODEL_KINDS",
    "parameter_names",
    "rider_names",
    "rider_remainder_inertia",
    "sim_envelope_metrics",
    "sim_metric_names",
    "sim_saturation_defaults",
    "state_space_indexes",
    "StateSpace",
    "STUDY_COLUMNS",
    "STUDY_INDEX_COLUMNS",
    "study_indexes",
    "validate_aero",
    "validate_bicycles",
    "validate_compliances",
    "validate_rider",
    "validate_tyres",
    "whipple_canonical",
    "whipple_char_poly",
    "whipple_critical_batch",
    "whipple_critical_speeds",
    "whipple_eigenvalues",
    "whipple_input_matrix",
    "whipple_matrix_derivatives",
    "whipple_simulate",
    "whipple_state_matrices",
    "whipple_state_space",
]

__version__: str
#: The model kinds, in order (``bikecore::study::ModelKind``).
MODEL_KINDS: tuple[str, ...]
#: Every numeric column of :func:`study_indexes`, in order.
STUDY_COLUMNS: tuple[str, ...]
#: The index columns of a study row (the leading part of ``STUDY_COLUMNS``).
STUDY_INDEX_COLUMNS: tuple[str, ...]

class InvalidParameterError(ValueError):
    """A parameter or option with a value outside what is allowed (a ValueError)."""

    #: The parameter's or option's name.
    field: str | None
    #: The value given (None if unknown).
    value: Any
    #: A statement of the allowed range, or the tuple of allowed names.
    allowed: str | tuple[str, ...] | None

# --- parameters (src/whipple.rs) ---

def bicycle_names() -> list[str]:
    """Benchmark parameter names in array order."""

def parameter_names() -> dict[str, list[str]]:
    """Names of every parameter family: ``bicycle``, ``tyre`` and ``compliance``."""

def validate_bicycles(params: _F) -> None:
    """Raise InvalidParameterError naming the first invalid field of any row."""

def validate_tyres(params: _F) -> None:
    """Raise InvalidParameterError naming the first invalid tyre coefficient of any row."""

def validate_compliances(params: _F) -> None:
    """Raise InvalidParameterError naming the first invalid compliance field of any row."""

# --- the Whipple model (src/whipple.rs) ---

def whipple_canonical(params: _F) -> tuple[_F, _F, _F, _F]:
    """``(M, C1, K0, K2)`` of one bicycle (params of shape (1, 26))."""

def whipple_state_matrices(params: _F, speeds: _F) -> _F:
    """``A(v)`` for each speed: shape (n_speeds, 4, 4)."""

def whipple_input_matrix(params: _F) -> _F:
    """``B`` (4 x 2) for the inputs ``[Tphi, Tdelta]``."""

def whipple_eigenvalues(params: _F, speeds: _F, threads: int | None = None) -> _C:
    """Eigenvalues, shape (n_bikes, n_speeds, 4), each row sorted by real part."""

def whipple_critical_speeds(params: _F, v_min: float, v_max: float) -> dict[str, list[tuple[float, complex, str]]]:
    """``hopf``, ``real_crossings`` and ``coalescences`` as (speed, eigenvalue, crossing)."""

def whipple_critical_batch(params: _F, v_min: float, v_max: float, threads: int | None = None) -> dict[str, Any]:
    """Exact stability summary per bicycle: weave/capsize speed, self-stable range and first interval."""

def whipple_char_poly(params: _F, speeds: _F) -> _F:
    """Monic characteristic-polynomial coefficients ``[a3, a2, a1, a0]`` per speed."""

def whipple_state_space(params: _F) -> StateSpace:
    """The Whipple model of one bicycle (params (1, 26)) as a StateSpace."""

# --- the extended model (src/extended.rs) ---

def extended_state_names(rigid_front: bool) -> list[str]:
    """State names of the extended model (12, or 10 with a rigid front)."""

def aero_names() -> list[str]:
    """Names of the aerodynamic values, in the order ``ExtendedModel(..., aero=...)`` reads them."""

def validate_aero(values: list[float]) -> None:
    """Validate aerodynamic values (order ``aero_names()``); ValueError naming the field."""

def rider_names() -> list[str]:
    """Names of the rider-lean values, in the order ``ExtendedModel(..., rider=...)`` reads them."""

def validate_rider(values: list[float], bike: list[float] | None = None) -> None:
    """Validate rider-lean values (order ``rider_names()``), alone or against the bicycle's 26
    values (the rear frame holds the leaning body); ValueError naming the field."""

def rider_remainder_inertia(values: list[float], bike: list[float]) -> list[float]:
    """``(Ixx, Iyy, Izz, Ixz)`` [kg m^2] of the rear frame without the leaning body, about its
    own mass centre."""

@final
class ExtendedModel:
    """The extended model of one parameter set, built and validated once."""

    def __new__(
        cls,
        bike: _F,
        front: _F,
        rear: _F,
        compliance: _F | None,
        c_delta: float,
        front_lag: str = ...,
        rear_lag: str = ...,
        aero: _F | None = None,
        rider: _F | None = None,
    ) -> ExtendedModel:
        """From the bicycle's 26 values, each tyre's 7, the compliance's 3 (or None), ``c_delta``,
        each tyre's lag (``"relaxation"`` or ``"none"``), the aerodynamics' 9 (order
        ``aero_names()``, or None) and the rider-lean hinge's 10 (order ``rider_names()``, or
        None)."""
    @property
    def speed_limit(self) -> float:
        """Speed [m/s] at which a normal load reaches zero (inf without aerodynamics)."""
    def normal_loads(self, v: float) -> tuple[float, float]:
        """Steady normal loads ``(Fz_r, Fz_f)`` [N] at a speed; ValueError when one is <= 0."""
    @property
    def n_states(self) -> int:
        """Number of states: 12, or 10 with a rigid front (two fewer per no-lag tyre)."""
    @property
    def lags(self) -> tuple[str, str]:
        """``(rear, front)`` lag of the tyres."""
    @property
    def v_min(self) -> float | None:
        """Smallest accepted speed [m/s] (0.1 with a no-lag tyre), or None."""
    @property
    def rigid_front(self) -> bool:
        """Whether the front frame is rigid (no twist joint)."""
    @property
    def state_names(self) -> list[str]:
        """State names in state order."""
    def state_matrices(self, speeds: _F) -> _F:
        """``A(v)`` for each speed: shape (n_speeds, n, n)."""
    def input_matrix(self) -> _F:
        """``B`` (n x 2) for ``[Tphi, Tdelta]``."""
    def lateral_force_input(self, x: float, z: float) -> _F:
        """Input column (n,) of a lateral force at ``(x, z)`` on the rear frame."""
    def mechanics(self) -> tuple[_F, _F]:
        """``(mass_matrix, gravity_stiffness)`` of the mechanics."""
    def eigenvalues(self, speeds: _F, threads: int | None = None) -> _C:
        """Eigenvalues, shape (n_speeds, n), each row sorted by real part."""
    def state_space(self) -> StateSpace:
        """The model as a StateSpace (inputs ``Tphi``, ``Tdelta``)."""
    def simulate(self, spec: dict[str, Any]) -> dict[str, Any]:
        """One response: ``t, x, tyre_loads (n, 4), input, speed, steps, rejected, exact``."""

def extended_eigenvalues(sets: _Sets, speeds: _F, threads: int | None = None) -> _C:
    """Eigenvalues of every parameter set's extended model: (n_sets, n_speeds, n_states)."""

# --- exact state-matrix derivatives by the complex step (src/derivatives.rs) ---

def extended_matrix_derivatives(
    bike: _F,
    front: _F,
    rear: _F,
    compliance: _F | None,
    c_delta: float,
    tangents: _F,
    front_lag: str = ...,
    rear_lag: str = ...,
    aero: _F | None = None,
    rider: _F | None = None,
) -> tuple[_F, _F, bool]:
    """``(coefficients (4, n, n), derivatives (m, 4, n, n), has_inverse)`` of
    ``A(v) = A0 + v A1 + v**2 A2 + A_{-1} / v`` (order ``[A0, A1, A2, A_{-1}]``) of the model of
    ``ExtendedModel(...)``, the derivatives along each row of ``tangents`` (m, 44): 26 bicycle,
    7 front tyre, 7 rear tyre, 3 compliance values and ``c_delta``. Exact (complex step)."""

def whipple_matrix_derivatives(bike: _F, tangents: _F) -> tuple[_F, _F, bool]:
    """As :func:`extended_matrix_derivatives` for the Whipple model of one bicycle (26 values);
    only the first 26 columns of ``tangents`` (m, 44) are read; ``A_{-1}`` is zero."""

# --- any state space: modes, indexes, responses (src/modes.rs) ---

@final
class StateSpace:
    """``x' = (A0 + v A1 + v**2 A2) x + B u`` with named states and inputs."""

    def __new__(
        cls,
        a0: _F,
        a1: _F,
        a2: _F,
        b: _F,
        state_names: list[str],
        input_names: list[str],
    ) -> StateSpace:
        """From the matrices and the state and input names (every entry finite)."""
    @property
    def state_names(self) -> list[str]:
        """State names in state order."""
    @property
    def input_names(self) -> list[str]:
        """Input names in input order."""
    def matrices(self) -> tuple[_F, _F, _F, _F]:
        """``(A0, A1, A2, B)``."""
    def inverse_matrix(self) -> _F | None:
        """``A_{-1}`` of a model with a ``1/v`` term (no-lag tyres), else None."""
    @property
    def v_min(self) -> float | None:
        """Smallest accepted speed [m/s] with a ``1/v`` term, else None."""
    def sweep(self, speeds: _F) -> dict[str, Any]:
        """Tracked eigenvalues (n_speeds, n), modes, curve_mode, critical, n_solves."""
    def indexes(self, v_min: float = 0.0, v_max: float = 25.0, rtol: float = 1e-8) -> dict[str, Any]:
        """Stability areas, self-stability range and intervals, critical speeds, tolerance, n_solves."""
    def mode_shape(self, name: str, v: float) -> tuple[complex, _C]:
        """Eigenvalue and eigenvector (largest component 1) of a named mode."""
    def frequency_response(self, v: float, input: int, output: int, freqs: _F) -> _C:
        """``e_out^T (i 2 pi f I - A(v))^-1 B e_in`` per frequency [Hz]."""

def state_space_indexes(
    models: list[StateSpace],
    v_min: float = 0.0,
    v_max: float = 25.0,
    rtol: float = 1e-8,
    threads: int | None = None,
) -> list[dict[str, Any]]:
    """Indexes of many models in parallel; identical for any thread count."""

def study_indexes(
    kind: str,
    sets: _Sets,
    v_min: float,
    v_max: float,
    rtol: float,
    threads: int | None = None,
) -> dict[str, Any]:
    """Study table of many parameter sets of one kind: STUDY_COLUMNS, ``error`` and ``event_*``."""

# --- time-domain responses (src/sim.rs; spec keys documented there) ---

def whipple_simulate(params: _F, spec: dict[str, Any]) -> dict[str, Any]:
    """One Whipple response: ``t, x, tyre_loads (None), input, speed, steps, rejected, exact``."""

def extended_simulate_metrics(
    models: list[ExtendedModel],
    spec: dict[str, Any],
    state: int,
    threads: int | None = None,
) -> _F:
    """Envelope metrics of state ``state`` per model: shape (n_models, 8)."""

def sim_envelope_metrics(t: _F, y: _F, t_free: float) -> list[float]:
    """Envelope metrics of ``y(t)`` in the order of :func:`sim_metric_names`."""

def sim_metric_names() -> list[str]:
    """``t_half, t_double, exponent, frequency, damping_ratio, initial_amplitude, initial_time, peaks``."""

def sim_saturation_defaults() -> list[float]:
    """Default saturation ``[D_F, C_F, D_M, C_M]``."""

# --- design changes (src/design.rs) ---

def design_add_mass(
    params: _F,
    frame: str,
    m: float,
    x: float,
    z: float,
    inertia: tuple[float, float, float, float],
) -> _F:
    """The 26 parameters after attaching a lumped mass to ``rear_frame`` or ``front_frame``."""

def design_add_hub_motor(params: _F, wheel: str, m: float, ixx: float, iyy: float) -> _F:
    """The 26 parameters after adding a hub motor to the ``front`` or ``rear`` wheel."""

def design_box_inertia(m: float, lx: float, ly: float, lz: float, pitch: float) -> tuple[float, float, float, float]:
    """``(Ixx, Iyy, Izz, Ixz)`` of a uniform box about its centre, pitched about y."""

# --- factorial analysis (src/doe.rs) ---

def doe_design_matrix(k: int) -> _F:
    """Coded design matrix (2^k x k, entries -1/+1) in Yates standard order."""

def doe_analyse(y: _F) -> tuple[_F, _F, _F]:
    """``(effects, sum_squares, summary)`` of responses ``y`` (runs x responses)."""

def doe_correlations(x: _F, y: _F) -> _F:
    """Pearson correlation of every factor column with every response column."""

def doe_term_orders(k: int) -> npt.NDArray[np.uint32]:
    """The interaction order of every term mask in Yates order: shape (2^k,)."""
