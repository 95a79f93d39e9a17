//! Critical speeds, stability areas and the self-stability range of any [`StateSpace`],
//! on the tracked and labelled modes of [`crate::modes::Analysis`].
//!
//! With `g_m(v) = max_i Re lambda_i(v)` over the curves of mode `m` (a pair counted
//! once; below its coalescence the larger of its two real roots), over `[v_min, v_max]`:
//!
//! - critical speeds: every zero of `g_m` (a change of stability) and every coalescence
//!   of two real roots of `m` into a pair (or a split), each located by Brent's method to
//!   `2e-12` m/s ([`critical_events`]);
//! - stability area of a mode: `int max(0, -g_m(v)) dv`;
//! - self-stability area: `int max(0, min_m (-g_m(v))) dv` over weave, capsize and wobble
//!   (those present);
//! - self-stability range: the total length where `max_m g_m(v) < 0`, with its intervals;
//! - a mode is *unstable in the range* when `g_m > 1e-9` 1/s at any evaluated speed.
//!
//! The integrands are smooth between breakpoints: the ends, the critical speeds of the
//! three modes (but not a coalescence of a mode unstable there, where every integrand
//! that involves it is zero on both sides), and the speeds where the least-damped of
//! them changes (zeros of `g_a - g_b`, Brent again), each bracketed between neighbouring
//! skeleton nodes. Two
//! events between the same neighbouring skeleton nodes leave both nodes alike, so the
//! nodes of each piece's first quadrature panel are screened too: a least-damped switch,
//! a change of stability (a critical speed, added to the list) or a coalescence of a
//! mode's curve with another curve between neighbouring Kronrod nodes is located the same
//! way, the piece is cut there and its parts get first panels of their own. Each piece
//! is integrated by globally adaptive Gauss-Kronrod (7, 15) with QUADPACK's error
//! estimate (its exponent 1.5 raised to 2 on plain panels, to the asymptotic 23/14 on
//! warped and substituted ones), a panel refined in place to
//! Patterson's 31-point extension (its 15 values reused, 16 nodes added); at a
//! coalescence end the substitution `v = a + (b - a) u^2` (or its mirror) removes the
//! square-root singularity of the real branch. The worst panel (largest error relative to
//! its area's tolerance) is split at a quarter towards the half where that area's
//! integrand bends (the sum of its second divided differences on the 15 Kronrod nodes)
//! 16 times more than in the other, so that a feature lands in the small child and fewer
//! panels on the way to it are discarded (the split point never enters the error
//! estimate); a worst panel that bends evenly is refined to 31 points first (estimate
//! `|P31 - K15|^2 / |K15 - G7|` on a plain panel, the convergence extrapolated one rule
//! further; elsewhere `|P31 - K15|`, the Kronrod value's error, raised to QUADPACK's
//! transform of it where that is larger; both kept at the Gauss-Kronrod estimate where
//! `|P31 - K15|` exceeds `|K15 - G7| / 100`, i.e. where the panel does not converge like
//! an analytic integrand), and split at the middle only once refined (or at once where
//! the GK15 estimate exceeds `1e5` times the tolerance: the 15 nodes do not resolve it, and the
//! refinement would almost never meet it). Before that, a piece where the
//! real root of a mode passes another real root at an avoided crossing (a sharp bend of
//! `g_m`: the squared gap `d(v) = (lambda_m - lambda_j)^2` close to
//! `d* + c (v - v*)^2`, branch points at `v* +- i w`, `w = sqrt(d* / c)`, with `v*`
//! located from the skeleton and a few solves) is integrated in `t` with
//! `v = v* + w sinh t`, which takes the branch points to about `t = +- i pi / 2`: in `t`
//! the integrand is analytic in a strip of that half-width all along the piece, which is
//! cut into panels 4 wide in `t`, the first centred on `v*` (geometric panels in speed
//! away from it); the outermost panel of each side beyond the central one is warped
//! only up to a third of the way from `v*` to its end and plain beyond (far from `v*`
//! the logarithmic map would bring the integrand's other singularities near the real
//! `t` axis). A root of a mode that nears a complex root (a real root passing a pair,
//! or two pairs) is warped the same way about the zero `v_b` of their complex squared gap
//! fitted on three skeleton nodes, `v* = Re v_b`, `w = |Im v_b|`, when `w` is below a
//! quarter of the piece. Subdivision
//! stops when every area's summed error estimate is at most `rtol / 2` times its value
//! (absolute floor `1e-6 rtol (v_max - v_min)` 1/s m/s; the margin of 2 because the
//! estimates are empirical); the largest relative estimate reached is reported with the
//! number of eigenvalue solves, by phase ([`Indexes::phases`]) and per piece
//! ([`Indexes::piece_solves`]). The stability of each piece (the self-stable intervals)
//! is read off a quadrature node, at no solve. QUADPACK's estimate is empirical, not a
//! bound: `tests/modes_extended.rs` checks a hard case (a capsize area with an avoided
//! crossing) against a fine composite rule. Costs and the history of the method:
//! `docs/performance.md`.
//!
//! **Layout**: `breakpoints` (the breakpoints, least-damped switches and those the
//! skeleton missed: the smooth pieces), `crossings` (avoided crossings and near-collisions
//! of roots, and their warped panels) and `gk15` (the Gauss-Kronrod and Patterson rules,
//! the integrands and the globally adaptive subdivision); [`indexes`] runs the phases in
//! order. The critical speeds are [`crate::modes::critical_events`] (re-exported here),
//! shared with [`crate::modes::sweep`].

mod breakpoints;
mod crossings;
mod gk15;

pub use crate::modes::{critical_events, ModeEvent};

use crate::checks;
use crate::error::Result;
use crate::model::StateSpace;
use crate::modes::{Analysis, Label, ModeOptions};
use gk15::{Integrand, Piece, NI};
use rayon::prelude::*;

/// Threshold of "unstable in the range" [1/s].
pub const UNSTABLE_THRESHOLD: f64 = 1e-9;

/// Options of [`indexes`].
#[derive(Debug, Clone, PartialEq)]
pub struct IndexOptions {
    /// Lower end of the speed range [m/s].
    pub v_min: f64,
    /// Upper end of the speed range [m/s].
    pub v_max: f64,
    /// Relative tolerance of the areas.
    pub rtol: f64,
    /// Most quadrature segments before giving up on the tolerance.
    pub max_segments: usize,
    /// Tracking and labelling options.
    pub modes: ModeOptions,
}

impl Default for IndexOptions {
    fn default() -> Self {
        Self {
            v_min: 0.0,
            v_max: 25.0,
            rtol: 1e-8,
            max_segments: 400,
            modes: ModeOptions::default(),
        }
    }
}

/// Stability indexes of one model over `[v_min, v_max]`.
#[derive(Debug, Clone, PartialEq)]
pub struct Indexes {
    /// `int max(0, -g_weave) dv` [1/s m/s]; None without a weave mode.
    pub weave_area: Option<f64>,
    /// `int max(0, -g_capsize) dv`; None without a capsize mode.
    pub capsize_area: Option<f64>,
    /// `int max(0, -g_wobble) dv`; None without a wobble mode (e.g. Whipple).
    pub wobble_area: Option<f64>,
    /// `int max(0, min_m -g_m) dv` over the modes present among weave, capsize, wobble.
    pub self_stability_area: f64,
    /// Total length [m/s] where those modes are all stable.
    pub self_stability_range: f64,
    /// The self-stable intervals `(start, end)`.
    pub self_stable_intervals: Vec<(f64, f64)>,
    /// Whether weave / capsize / wobble exceed 1e-9 1/s somewhere in the range.
    pub weave_unstable: Option<bool>,
    /// See `weave_unstable`.
    pub capsize_unstable: Option<bool>,
    /// See `weave_unstable`.
    pub wobble_unstable: Option<bool>,
    /// Every critical speed of every mode in the range.
    pub critical: Vec<ModeEvent>,
    /// Largest relative error estimate of the areas reached.
    pub tolerance: f64,
    /// Eigenvalue solves used (tracking, root finding and quadrature).
    pub solves: usize,
    /// Eigenvectors computed (labels and tracking checks; one complex LU each).
    pub vectors: usize,
    /// Quadrature segments used.
    pub segments: usize,
    /// Eigenvalue solves by phase, in order: `skeleton` (tracking and labels),
    /// `critical` (critical speeds and coalescences), `switches` (least-damped changes
    /// and avoided crossings), `quadrature`, `stable` (stability of each piece, read off
    /// the quadrature nodes: no solve), `unstable` (the final check).
    pub phases: Vec<(&'static str, usize)>,
    /// Quadrature pieces `(start, end, solves)` in speed order.
    pub piece_solves: Vec<(f64, f64, usize)>,
}

/// Eigenvalue solves by phase ([`Indexes::phases`]).
#[derive(Default)]
struct Phases {
    list: Vec<(&'static str, usize)>,
    mark: usize,
}

impl Phases {
    /// Close phase `name`: the solves of `a` since the previous phase.
    fn end(&mut self, name: &'static str, a: &Analysis<'_>) {
        self.list.push((name, a.solver.solves - self.mark));
        self.mark = a.solver.solves;
    }

    /// Move `n` solves counted in phase `from` to phase `to`.
    fn shift(&mut self, from: &'static str, to: &'static str, n: usize) {
        for (name, count) in self.list.iter_mut() {
            if *name == from {
                *count -= n;
            } else if *name == to {
                *count += n;
            }
        }
    }
}

/// Most rounds of [`late_breakpoints`] (each looks at the pieces the previous one cut).
const LATE_ROUNDS: usize = 4;

/// Breakpoints that the skeleton missed (least-damped switches, coalescences with another
/// curve, changes of stability), found on the `first` quadrature panels
/// ([`breakpoints::missed_breakpoints`]): each piece holding one is cut there and gets
/// new first panels (its old one is discarded, its solves counted with the first part),
/// and the new pieces are looked at again. Each part of a cut piece is a piece of its own
/// for the stability decision (a new `parent`, counted in `parents`): a cut at a change of
/// stability separates a stable part from an unstable one. A kink or a square-root
/// singularity inside a panel would otherwise be resolved by subdivision alone (hundreds
/// of solves, and an error estimate that does not hold there). Returns the solves spent
/// locating them (Brent), which belong to the `switches` phase, and the critical speeds
/// found.
fn late_breakpoints(
    f: &mut Integrand,
    a: &mut Analysis<'_>,
    interest: &[Option<usize>; 3],
    pieces: &mut Vec<Piece>,
    parent: &mut Vec<usize>,
    parents: &mut usize,
    first: &mut Vec<(gk15::Segment, usize)>,
) -> Result<(usize, Vec<ModeEvent>)> {
    let mut check = vec![true; pieces.len()];
    let mut located = 0;
    let mut events = vec![];
    for _ in 0..LATE_ROUNDS {
        let s0 = a.solver.solves;
        let (cuts, found) = breakpoints::missed_breakpoints(a, interest, pieces, first, &check)?;
        located += a.solver.solves - s0;
        events.extend(found);
        if cuts.iter().all(Vec::is_empty) {
            break;
        }
        let (mut np, mut npar, mut nfirst, mut ncheck) = (vec![], vec![], vec![], vec![]);
        for (k, (cut, (seg, solves))) in cuts.into_iter().zip(first.drain(..)).enumerate() {
            if cut.is_empty() {
                nfirst.push((seg.of_piece(np.len()), solves));
                np.push(pieces[k]);
                npar.push(parent[k]);
                ncheck.push(false);
                continue;
            }
            for (j, sub) in breakpoints::split(&pieces[k], &cut).into_iter().enumerate() {
                let (s, n) = gk15::first_panel(f, a, &sub, np.len())?;
                nfirst.push((s, n + if j == 0 { solves } else { 0 }));
                np.push(sub);
                npar.push(*parents);
                *parents += 1;
                ncheck.push(true);
            }
        }
        (*pieces, *parent, *first, check) = (np, npar, nfirst, ncheck);
    }
    Ok((located, events))
}

/// Stability indexes of `ss` (see the module documentation), in phases: `skeleton`
/// (tracking and labels), `critical` (critical speeds), `switches` (breakpoints,
/// least-damped switches, avoided crossings), `quadrature` (adaptive GK15 / Patterson
/// 31), `stable` (stability of each piece, from the quadrature), `unstable` (the final
/// check).
///
/// # Errors
/// [`crate::BikestabError::InvalidParameter`] for a speed range that is not finite with
/// `v_min < v_max` or `rtol` outside `(0, 1)`, and for `v_min` below the smallest speed of
/// a model with no-lag tyres ([`StateSpace::check_speeds`]: the range is refused, not
/// clipped, and the message names the smallest allowed `v_min`); the errors of
/// [`Analysis::new`] and of the tracking.
pub fn indexes(ss: &StateSpace, opts: &IndexOptions) -> Result<Indexes> {
    let (lo, hi) = (opts.v_min, opts.v_max);
    checks::speed_range(lo, hi)?;
    checks::tracking_speeds("v_min", &[lo])?;
    checks::tracking_speeds("v_max", &[hi])?;
    checks::tolerance("rtol", opts.rtol)?;
    // A model with no-lag tyres is refused below its v_min (the default range starts at
    // standstill, where it is singular): the message says to start at v_min.
    ss.check_speeds("v_min", &[lo])?;
    ss.check_speeds("v_max", &[hi])?;
    let mut a = Analysis::new(ss, &[lo, hi], &opts.modes)?;
    let mut phases = Phases::default();
    phases.end("skeleton", &a);
    let critical = critical_events(&mut a, lo, hi)?;
    phases.end("critical", &a);
    let interest = [
        a.mode(Label::Weave),
        a.mode(Label::Capsize),
        a.mode(Label::Wobble),
    ];
    let ends = breakpoints::breakpoints(&critical, &interest, lo, hi);
    let whole = breakpoints::switch_pieces(&mut a, &interest, &ends, &critical)?;
    // Graded pieces' solves are counted in the `switches` phase.
    let (mut pieces, mut parent) = crossings::crossing_pieces(&mut a, &interest, &whole)?;
    phases.end("switches", &a);
    let mut f = Integrand::new(interest, lo, hi);
    let mut first = Vec::with_capacity(pieces.len());
    for (k, p) in pieces.iter().enumerate() {
        first.push(gk15::first_panel(&mut f, &mut a, p, k)?);
    }
    let mut parents = whole.len();
    let (late, found) = late_breakpoints(
        &mut f,
        &mut a,
        &interest,
        &mut pieces,
        &mut parent,
        &mut parents,
        &mut first,
    )?;
    let mut critical = critical;
    if !found.is_empty() {
        critical.extend(found);
        critical.sort_by(|x, y| x.speed.total_cmp(&y.speed).then(x.mode.cmp(&y.mode)));
    }
    let atol = 1e-6 * opts.rtol * (hi - lo);
    let quad = gk15::integrate(
        &mut f,
        &mut a,
        &pieces,
        first,
        opts.rtol,
        atol,
        opts.max_segments,
    )?;
    phases.end("quadrature", &a);
    phases.shift("quadrature", "switches", late);
    let intervals = stable_intervals(parents, &pieces, &parent, &quad.centre);
    phases.end("stable", &a);
    let (total, errs) = quad.totals();
    let mut tolerance = 0.0_f64;
    for k in 0..NI {
        if total[k] != 0.0 {
            tolerance = tolerance.max(errs[k] / total[k].abs());
        }
    }
    unstable_check(&mut f, &mut a, lo, hi)?;
    phases.end("unstable", &a);
    let unstable = |k: usize| interest[k].map(|_| f.max_g[k] > UNSTABLE_THRESHOLD);
    let area = |k: usize| interest[k].map(|_| total[k]);
    Ok(Indexes {
        weave_area: area(0),
        capsize_area: area(1),
        wobble_area: area(2),
        self_stability_area: total[3],
        // fold from +0.0: `Sum for f64` starts at -0.0, which an empty range would print.
        self_stability_range: intervals.iter().fold(0.0, |s, (x, y)| s + (y - x)),
        self_stable_intervals: intervals,
        weave_unstable: unstable(0),
        capsize_unstable: unstable(1),
        wobble_unstable: unstable(2),
        critical,
        tolerance,
        solves: a.solver.solves,
        vectors: a.solver.vectors,
        segments: quad.segs.len(),
        phases: phases.list,
        piece_solves: pieces
            .iter()
            .zip(&quad.piece_solves)
            .map(|(p, &s)| (p.a, p.b, s))
            .collect(),
    })
}

/// The self-stable intervals: the `pieces` (a piece of `whole` cut at its avoided
/// crossings) whose parent piece (one of `parents`) is stable, merged where they touch. A
/// piece of `whole` holds no critical speed, so the sign of the least-damped real part
/// `max_m g_m` at one speed inside decides it for all its parts: the centre (in its own
/// variable `u`, i.e. away from a coalescence end) of its widest part, the centre node of
/// that part's first quadrature panel (`centre`), so the decision costs no solve.
fn stable_intervals(
    parents: usize,
    pieces: &[Piece],
    parent: &[usize],
    centre: &[f64],
) -> Vec<(f64, f64)> {
    let mut widest: Vec<Option<usize>> = vec![None; parents];
    for (k, (p, &kp)) in pieces.iter().zip(parent).enumerate() {
        match widest[kp] {
            Some(j) if pieces[j].b - pieces[j].a >= p.b - p.a => {}
            _ => widest[kp] = Some(k),
        }
    }
    let mut intervals: Vec<(f64, f64)> = vec![];
    for (p, &kp) in pieces.iter().zip(parent) {
        let k = widest[kp].expect("every whole piece has a part");
        if centre[k] < 0.0 {
            match intervals.last_mut() {
                Some(last) if last.1 == p.a => last.1 = p.b,
                _ => intervals.push((p.a, p.b)),
            }
        }
    }
    intervals
}

/// The final "unstable in the range" check: `f` has recorded `g_m` at every quadrature
/// node and critical speed evaluated; add the skeleton nodes in `[lo, hi]`.
fn unstable_check(f: &mut Integrand, a: &mut Analysis<'_>, lo: f64, hi: f64) -> Result<()> {
    for v in a.track.speeds.clone() {
        if v >= lo && v <= hi {
            f.at(a, v)?;
        }
    }
    Ok(())
}

/// [`indexes`] of many models in parallel (one task per model, no shared state), so the
/// result is identical for any thread count.
pub fn indexes_batch(models: &[StateSpace], opts: &IndexOptions) -> Vec<Result<Indexes>> {
    models.par_iter().map(|m| indexes(m, opts)).collect()
}
