//! Mode tracking across speed and mode labels, for any state space
//! ([`StateSpace`](crate::model::StateSpace)) `x' = A(v) x + B u`,
//! `A(v) = A0 + v A1 + v^2 A2`.
//!
//! **Tracking.** The eigenvalues `lambda_i(v)` of `A(v)` are followed along a *skeleton*
//! of speeds by continuity: from node `v_c` to `v_t` each curve is predicted by linear
//! extrapolation `p_i = lambda_i(v_c) + (lambda_i(v_c) - lambda_i(v_p)) (v_t - v_c) /
//! (v_c - v_p)` and the new eigenvalues are assigned by a minimum-cost (Hungarian)
//! assignment on the squared distances, each in units of its curve's predicted motion,
//! between the points *folded* into the upper half plane,
//! `fold(z) = (Re z, |Im z|)` (a conjugate pair is one point, so the coalescence of two
//! real roots into a pair is an ordinary step). The step is accepted only when it is
//! unambiguous: for every curve the assigned eigenvalue is at most 0.3 of the distance
//! of any competitor (a conjugate partner, or a real root competing with a real root —
//! real roots of a real one-parameter family coalesce rather than cross — is not a
//! competitor). Two curves that coalesce into a pair in the step, split from one, or
//! stay a pair are also accepted when their *mean* is predicted unambiguously (the mean
//! of two roots is analytic through their branch point, where each root's own linear
//! prediction misses the square-root growth of the gap): every other eigenvalue is
//! farther from the predicted mean, and the mean of every other pairing of either curve
//! farther from the pair's, than `1 / 0.3` times the miss. Otherwise the step is
//! halved. Below a minimum step (a genuine
//! degeneracy) the assignment falls back to eigenvector similarity, the modal assurance
//! criterion `MAC(x, y) = |x^H y|^2 / (|x|^2 |y|^2)`. The skeleton nodes are the label
//! speeds and a fixed base grid (multiples of 1.25 m/s) from standstill (or the lowest
//! negative speed) to the first multiple at or beyond the highest speed asked for; the
//! caller's speeds are not nodes. The march runs forward from the lowest node, so two
//! ranges have the same skeleton, the same curves and the same labels on their common
//! part, whatever the grid. Within a skeleton interval any speed is evaluated with one
//! eigenvalue solve, assigned against the linear interpolation of the interval's end
//! values (with the same ambiguity test and a local refinement); [`sweep`] evaluates the
//! caller's speeds in increasing order. Eigenvalues come from the fixed-size Francis
//! kernel of [`crate::hqr`] (`n <= 12`; [`ModeOptions::solver`] selects nalgebra's Schur
//! form instead, for checks that nothing depends on the kernel's rounding); speeds known
//! in advance (the 15 Gauss-Kronrod nodes of a quadrature piece) can be solved ahead in
//! one call of its batch kernel, which runs them in lockstep groups of four lanes (AVX2;
//! pairs otherwise) ([`Analysis::prefetch`]; same values to rounding level, and each a
//! function of the model and its speed alone). The Hungarian assignment is skipped when
//! the rows' nearest targets already give its result (proved at `greedy_assignment`).
//!
//! **Modes.** A *mode* is a conjugate pair of curves seen at the label speeds (with the
//! real roots the pair is born from or dies into), or a single curve. Pairs are taken at
//! the label speeds only: a pair that exists only between them (tyre and castering roots
//! below 0.3 m/s on the extended models) would join two modes or not depending on whether
//! some node falls inside it. A curve paired with different partners at different label
//! speeds (the Electra-Glide's capsize root forms a pair with a weave root at 0.3-3.1
//! m/s, below the weave's own coalescence at 6.1 m/s) belongs to the pair seen at the
//! most label speeds (tie: the one seen at the highest label speed, then the lower curve
//! indices). A mode is *complex* at a speed when its own two curves are conjugates there;
//! a curve momentarily paired with another mode's curve is one of its real-part roots.
//! The real part of a mode is `g(v) = max_i Re lambda_i(v)` over its curves: the common
//! real part of a pair, the larger of its two roots otherwise.
//!
//! **Labels** (from eigenvector composition and continuity, not frequency bands). The
//! label speeds (default 2.5, 5, ..., 25 m/s) are fixed per model, not per range, and
//! every input of the rules below is taken at them, so a label does not depend on the
//! grid, the range or the kernel (`tests/labels.rs`: 11 models, 7-9 grids and ranges
//! each, both kernels). At the label speeds each mode's eigenvector `x` gives the
//! weights `|x_k|^2` of the coordinates roll `phi`, steer `delta`, twist `beta`, tyre
//! states `alpha_*`, `gamma_*` (the velocity states of roll, steer and twist are left
//! out: they are `lambda` times the angles), averaged over the label speeds: the
//! mechanical fractions of roll, steer and twist among these three, and the tyre share
//! among all four (slip angles in a weave or wobble are as large as the steer angle, so
//! the mechanical coordinates decide, and a mode is a tyre mode only when the tyre
//! states carry over 0.9 of the weight). A mode whose vector has less than 1e-3 of its
//! weight in them, or less than in the lateral states `v_y`, `r` (divided by
//! `max(|lambda|, 1 1/s)`), is *other* (as are modes of any other state, e.g. an
//! ignorable yaw angle). Then: *tyre* if the tyre share exceeds 0.9 and the tyre
//! states outweigh the lateral ones; among oscillatory modes (complex at half or more
//! of the label speeds; their composition and frequency are averaged over the label
//! speeds where they are complex) the lowest-frequency one with at least 0.1 roll fraction is *weave* (the
//! low-frequency roll-steer oscillation: on a motorcycle a roll-heavy pair that is complex
//! at low speed and dies into real roots is faster and not the weave), the remaining one
//! with steer + twist exceeding roll and the largest steer fraction is *wobble* (a stiff
//! frame's twist oscillation is not; its steer share is small); among real modes the most
//! roll-dominated (roll above steer + twist) is *capsize*, steer-dominated real modes with
//! negative real part are *castering*; everything else is *other*. Before the weave, in a
//! model with the rider's lean hinge, the mode whose eigenvector weighs most in the
//! rider's lean `phi_rider`, among those where it weighs more than roll, steer and twist
//! together (weights averaged over the label speeds), is *rider*. A mode's label holds
//! along the whole curve. The representative eigenvalue of a mode is the `+Im` member of
//! its pair, else its root with the largest real part (in the upper half plane): no rule
//! depends on which member of a pair a curve happens to carry (at the split of a pair
//! into two real roots the two members are exact mirror images, so which one continues
//! into which root is an exact tie of the assignment).
//!
//! **Layout** (one idea per file, arrows one way): `solver` (the eigenvalue kernel and
//! the solve count) and `lu` (complex LU, inverse iteration, MAC) at the bottom;
//! `assign` (one assignment step: Hungarian, its greedy shortcut, the ambiguity test)
//! above them; `march` (the skeleton march) above that; `label` (pairing curves into
//! modes and labelling them) and `analysis` ([`Analysis`]: skeleton, modes, evaluation
//! between nodes) next; `events` (critical speeds of every mode, [`critical_events`])
//! and `sweep` ([`sweep`], [`mode_shape`], [`frequency_response`]) on top.

mod analysis;
mod assign;
mod events;
mod label;
mod lu;
mod march;
mod solver;
mod sweep;

pub use analysis::Analysis;
pub use assign::hungarian;
pub(crate) use events::{coalescence_event, coalescence_speed, stability_change, ZERO_BAND};
pub use events::{critical_events, critical_events_seen, ModeEvent};
pub use label::Mode;
pub use lu::{eigenvector, mac, normalise_max};
pub use march::{march, Track};
pub use solver::{eigenvalues_of, eigenvalues_with, EigenSolver, Solver, MAX_SOLVES};
pub use sweep::{frequency_response, mode_shape, sweep, ModeShape, Sweep};

/// Mode labels.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Label {
    /// Low-frequency roll-steer oscillation (born from two real roots at low speed).
    Weave,
    /// Real, roll-dominated mode.
    Capsize,
    /// Real, strongly negative, steer-dominated mode.
    Castering,
    /// Steer (+ twist) oscillation above the weave frequency.
    Wobble,
    /// Tyre relaxation mode (transient slip / camber states dominate).
    Tyre,
    /// The rider's lean on its hinge (`phi_rider` outweighs roll, steer and twist in the
    /// eigenvector; `crate::extended::rider`).
    Rider,
    /// Anything else.
    Other,
}

impl Label {
    /// Lower-case name: `weave`, `capsize`, `castering`, `wobble`, `tyre`, `rider`, `other`.
    pub fn name(self) -> &'static str {
        match self {
            Label::Weave => "weave",
            Label::Capsize => "capsize",
            Label::Castering => "castering",
            Label::Wobble => "wobble",
            Label::Tyre => "tyre",
            Label::Rider => "rider",
            Label::Other => "other",
        }
    }
}

/// Options of the tracking and labelling.
#[derive(Debug, Clone, PartialEq)]
pub struct ModeOptions {
    /// Speeds [m/s] whose eigenvectors decide the labels (always skeleton nodes).
    pub label_speeds: Vec<f64>,
    /// Base spacing of the skeleton [m/s]; steps are halved where ambiguous.
    pub base_step: f64,
    /// Eigenvalue kernel.
    pub solver: EigenSolver,
}

impl Default for ModeOptions {
    fn default() -> Self {
        Self {
            label_speeds: (1..=10).map(|k| 2.5 * k as f64).collect(),
            base_step: 1.25,
            solver: EigenSolver::default(),
        }
    }
}
