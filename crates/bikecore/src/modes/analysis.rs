//! [`Analysis`]: the tracked skeleton of one model with its modes, and the evaluation
//! of any speed inside it (one solve assigned against the interpolated end values of its
//! skeleton interval, or a local refinement of the skeleton).

use super::assign::{assign, resolve_step};
use super::label::{is_pair, label_modes, order_pair, representative, Mode};
use super::march::{march, march_from, Track};
use super::solver::Solver;
use super::{Label, ModeOptions};
use crate::checks;
use crate::error::{BikestabError, Result};
use crate::model::StateSpace;
use crate::roots::spectrum_scale;
use num_complex::Complex64 as C;

/// Tracked curves with their modes: the basis of sweeps, critical speeds and indexes.
#[derive(Debug, Clone)]
pub struct Analysis<'a> {
    /// Eigenvalue solver (counts solves).
    pub solver: Solver<'a>,
    /// Skeleton with the tracked curves.
    pub track: Track,
    /// The modes, in a fixed order (by label, then by mean real part).
    pub modes: Vec<Mode>,
    /// `curve_mode[i]`: index into `modes` of curve `i`.
    pub curve_mode: Vec<usize>,
    /// Curves constant over the whole skeleton (e.g. the zero root of an ignorable
    /// coordinate): within a skeleton interval they keep the root at their value.
    pub frozen: Vec<bool>,
    /// Per skeleton interval and curve, the linear-interpolation error estimate
    /// `|lambda''| h^2 / 8` (second divided differences at the interval's ends).
    pub interp_err: Vec<Vec<f64>>,
    /// The last few interpolated evaluations `(v, values)` of [`Analysis::eval`] on the
    /// current skeleton (cleared when a refinement changes it): a repeated speed, e.g. a
    /// root returned by Brent's method and evaluated again, costs no second solve.
    recent: Vec<(f64, Vec<C>)>,
    /// Sorted eigenvalues solved ahead by [`Analysis::prefetch`], keyed by the speed's
    /// bits; [`Analysis::eval`] takes its solve from here (once) instead of the solver.
    prefetched: Vec<(u64, Vec<C>)>,
    /// [`Analysis::eval`]'s buffer of the interpolated prediction.
    pred: Vec<C>,
    /// [`Analysis::eval`]'s buffer of the prediction's error bounds.
    err: Vec<f64>,
}

/// Size of [`Analysis::eval`]'s cache of recent evaluations.
const RECENT: usize = 8;

impl<'a> Analysis<'a> {
    /// Track `ss` over the skeleton made of the smallest and largest of `speeds`, 0 (for
    /// a model with a 1/v term, its smallest speed `v_min` instead), the label speeds and the base grid (multiples of `base_step` between the smallest and
    /// largest of them), group the curves into modes and label them. The other speeds of
    /// `speeds` are not nodes: evaluate them with [`Analysis::eval`].
    pub fn new(ss: &'a StateSpace, speeds: &[f64], opts: &ModeOptions) -> Result<Self> {
        checks::positive("base_step", opts.base_step)?;
        checks::finite_speeds("speeds", speeds)?;
        checks::tracking_speeds("speeds", speeds)?;
        checks::finite_speeds("label_speeds", &opts.label_speeds)?;
        ss.check_speeds("speeds", speeds)?;
        ss.check_speeds("label_speeds", &opts.label_speeds)?;
        if speeds.is_empty() {
            return Err(BikestabError::Shape("no speeds given".into()));
        }
        // Skeleton: the label speeds and the base grid from standstill (or below, for
        // negative speeds) to the first multiple of the base step at or beyond the
        // caller's speeds, so that it depends on the model and the range only through the
        // number of base steps, and the march is the same on the common part of any two
        // ranges (it runs forward from the lowest node).
        // A model with a 1/v term (no-lag tyres) starts its skeleton at its smallest speed
        // v_min instead of standstill, with the base grid's multiples above it.
        let h = opts.base_step;
        let floor = ss.speed_floor();
        let lo = speeds
            .iter()
            .chain(&opts.label_speeds)
            .copied()
            .fold(floor.unwrap_or(0.0), f64::min);
        let hi = speeds
            .iter()
            .chain(&opts.label_speeds)
            .copied()
            .fold(0.0, f64::max);
        let (k0, k1) = match floor {
            None => ((lo / h).floor(), (hi / h).ceil()),
            Some(_) => ((lo / h).ceil(), (hi / h).ceil()),
        };
        if k1 - k0 > 1e7 {
            return Err(BikestabError::invalid(
                "speeds",
                hi,
                "range too large for the base step",
            ));
        }
        let mut forced: Vec<f64> = opts.label_speeds.clone();
        forced.extend((k0 as i64..=k1 as i64).map(|k| k as f64 * h));
        if let Some(v_min) = floor {
            forced.push(v_min);
        }
        forced.sort_by(f64::total_cmp);
        forced.dedup();
        let mut solver = Solver::with(ss, opts.solver);
        let mut track = march(&mut solver, &forced, h)?;
        let n = ss.n;
        let scale = track
            .values
            .iter()
            .map(|v| spectrum_scale(v))
            .fold(1.0_f64, f64::max);
        let mut frozen: Vec<bool> = (0..n)
            .map(|i| {
                let z0 = track.values[0][i];
                track
                    .values
                    .iter()
                    .all(|vals| (vals[i] - z0).norm_sqr().sqrt() <= 1e-10 * scale)
            })
            .collect();
        let (modes, curve_mode) =
            label_modes(&mut solver, &mut track, &mut frozen, &opts.label_speeds);
        let interp_err = interpolation_errors(&track);
        Ok(Self {
            solver,
            track,
            modes,
            curve_mode,
            frozen,
            interp_err,
            recent: vec![],
            prefetched: vec![],
            pred: vec![],
            err: vec![],
        })
    }

    /// The mode with this label (the first one of that label), if any.
    pub fn mode(&self, label: Label) -> Option<usize> {
        self.modes.iter().position(|m| m.label == label)
    }

    /// The mode with this name (`weave`, `tyre_2`, ...), if any.
    pub fn mode_named(&self, name: &str) -> Option<usize> {
        self.modes.iter().position(|m| m.name == name)
    }

    /// Eigenvalues at speed `v` in curve order (one solve, or none at a skeleton node;
    /// a local refinement where the assignment is ambiguous). `v` must lie within the
    /// skeleton.
    pub fn eval(&mut self, v: f64) -> Result<Vec<C>> {
        let s = &self.track.speeds;
        let (lo, hi) = (s[0], s[s.len() - 1]);
        if !(v >= lo && v <= hi) {
            return Err(BikestabError::invalid(
                "speed",
                v,
                format!("must lie in the tracked range [{lo}, {hi}]"),
            ));
        }
        let k = s.partition_point(|&x| x <= v).saturating_sub(1);
        if s[k] == v {
            return Ok(self.track.values[k].clone());
        }
        if let Some((_, vals)) = self.recent.iter().find(|(x, _)| x.to_bits() == v.to_bits()) {
            return Ok(vals.clone());
        }
        let (va, vb) = (s[k], s[k + 1]);
        let r = (v - va) / (vb - va);
        let raw = match self.prefetched.iter().position(|(x, _)| *x == v.to_bits()) {
            Some(i) => self.prefetched.swap_remove(i).1,
            None => self.solver.eigenvalues(v)?,
        };
        // the interval's end values borrowed, the prediction and its error bounds in
        // buffers of their own (no allocation per evaluation)
        let (a, b) = (&self.track.values[k], &self.track.values[k + 1]);
        self.pred.clear();
        self.pred
            .extend(a.iter().zip(b).map(|(x, y)| x + (y - x) * r));
        self.err.clear();
        self.err
            .extend(self.interp_err[k].iter().map(|x| x * 4.0 * r * (1.0 - r)));
        let mut step = assign(
            &mut self.solver.scratch,
            a,
            &self.pred,
            &raw,
            &self.frozen,
            Some(&self.err),
        );
        // A close pair of roots real at both nodes in one order is put in that order by
        // `keep_real_order` whatever its eigenvectors say: they are not computed.
        step.close_real.retain(|&(i, o)| !ordered_real(a, b, i, o));
        if let Some(mut values) = resolve_step(&mut self.solver, va, a, v, step) {
            keep_real_order(a, b, &mut values);
            self.canonical(&mut values);
            if self.recent.len() == RECENT {
                self.recent.remove(0);
            }
            self.recent.push((v, values.clone()));
            return Ok(values);
        }
        self.recent.clear();
        let (a, b) = (
            self.track.values[k].clone(),
            self.track.values[k + 1].clone(),
        );
        // Refinement: march from the left node to v and keep every node of that march in
        // the skeleton, so later evaluations nearby are single-solve interpolations
        // instead of a new refinement each.
        let sub = Track {
            speeds: vec![va],
            values: vec![a.clone()],
            fallbacks: 0,
        };
        let t = march_from(&mut self.solver, sub, v, (v - va) * 0.5)?;
        self.track.fallbacks += t.fallbacks;
        for (j, (s, mut vals)) in t.speeds.into_iter().zip(t.values).enumerate().skip(1) {
            keep_real_order(&a, &b, &mut vals);
            self.canonical(&mut vals);
            self.track.speeds.insert(k + j, s);
            self.track.values.insert(k + j, vals);
        }
        self.interp_err = interpolation_errors(&self.track);
        let j = self.track.speeds.partition_point(|&x| x < v);
        Ok(self.track.values[j].clone())
    }

    /// Solve ahead, in one call of the batch kernel [`crate::hqr::eigenvalues_batch`]
    /// (lockstep groups of four lanes with AVX2, pairs otherwise), the eigenvalues of the
    /// speeds of `speeds` that
    /// [`Analysis::eval`] would solve now (inside the skeleton, not a node, not in its
    /// recent evaluations); the next evaluations of these speeds take them from there
    /// (each once) and are otherwise unchanged: same order, same assignment, same
    /// refinement. Each batch row is a function of the model and its speed alone
    /// ([`crate::hqr::eigenvalues_batch`]), so the results do not depend on which other
    /// speeds are solved with it, on threads or on the order of runs; they differ from
    /// [`Solver::eigenvalues`] at rounding level only (the batch kernel balances once per
    /// model), and labels, which are taken at skeleton nodes, not at all. The solves are
    /// counted here. A no-op for [`EigenSolver::Nalgebra`](super::EigenSolver::Nalgebra)
    /// and `n > 12`, and for a speed whose batch solve fails (`eval` then solves it, and
    /// reports errors, as without it).
    /// Replaces the speeds solved ahead by any earlier call.
    pub fn prefetch(&mut self, speeds: &[f64]) {
        self.prefetched.clear();
        if !self.solver.batches(0) {
            return;
        }
        let s = &self.track.speeds;
        let (lo, hi) = (s[0], s[s.len() - 1]);
        let mut need: Vec<f64> = vec![];
        for &v in speeds {
            if !(v > lo && v < hi)
                || s.binary_search_by(|x| x.total_cmp(&v)).is_ok()
                || self.recent.iter().any(|(x, _)| x.to_bits() == v.to_bits())
                || need.iter().any(|x| x.to_bits() == v.to_bits())
            {
                continue;
            }
            need.push(v);
        }
        if need.is_empty() || !self.solver.batches(need.len()) {
            return;
        }
        if let Some(rows) = self.solver.eigenvalues_batch(&need) {
            self.prefetched = need.iter().map(|v| v.to_bits()).zip(rows).collect();
            return;
        }
        // One failing row fails the batch: solve the speeds one by one, so that whether a
        // speed is solved ahead does not depend on the others.
        for v in need {
            if let Some(mut row) = self.solver.eigenvalues_batch(&[v]) {
                self.prefetched
                    .push((v.to_bits(), row.pop().expect("one row")));
            }
        }
    }

    /// Apply the within-mode order of the skeleton (see [`Analysis::new`]) to values.
    fn canonical(&self, vals: &mut [C]) {
        for m in &self.modes {
            if let [c0, c1] = m.curves[..] {
                order_pair(vals, c0, c1);
            }
        }
    }

    /// `g(v) = max_i Re lambda_i` over the curves of mode `m`, from curve-ordered values.
    pub fn mode_real(&self, m: usize, vals: &[C]) -> f64 {
        self.modes[m]
            .curves
            .iter()
            .map(|&i| vals[i].re)
            .fold(f64::NEG_INFINITY, f64::max)
    }

    /// The representative eigenvalue of mode `m` from curve-ordered values: the `+Im`
    /// member of its pair, else the root with the largest real part (a root paired with a
    /// curve of another mode, e.g. the Electra-Glide's capsize root below 3.1 m/s, is
    /// given in the upper half plane).
    pub fn mode_value(&self, m: usize, vals: &[C]) -> C {
        let z = vals[representative(vals, &self.modes[m].curves)];
        C::new(z.re, z.im.abs())
    }

    /// Whether mode `m` is a pair (two curves that are conjugates) at these values.
    pub fn mode_is_complex(&self, m: usize, vals: &[C]) -> bool {
        is_pair(vals, &self.modes[m].curves)
    }
}

/// Whether curves `i` and `o` are real at both ends `a`, `b` of a skeleton interval, in
/// the same strict order.
fn ordered_real(a: &[C], b: &[C], i: usize, o: usize) -> bool {
    let real = |z: C| z.im == 0.0;
    real(a[i])
        && real(a[o])
        && real(b[i])
        && real(b[o])
        && (a[i].re - a[o].re) * (b[i].re - b[o].re) > 0.0
}

/// Within a skeleton interval with end values `a`, `b`: two curves that are real at both
/// ends in the same order keep that order at `vals` wherever both are real there (real
/// roots of a real one-parameter family coalesce rather than cross, and the skeleton has
/// already decided whether they cross in this interval). Without it the eigenvector test
/// of [`resolve_step`] compares against the left node only and can swap two real roots
/// across an avoided crossing inside the interval, which makes the curves jump at an
/// arbitrary speed that does not exist at the nodes.
fn keep_real_order(a: &[C], b: &[C], vals: &mut [C]) {
    let n = vals.len();
    let real = |z: C| z.im == 0.0;
    for _ in 0..n {
        let mut swapped = false;
        for i in 0..n {
            for o in i + 1..n {
                if !(ordered_real(a, b, i, o) && real(vals[i]) && real(vals[o])) {
                    continue;
                }
                let da = a[i].re - a[o].re;
                let dv = vals[i].re - vals[o].re;
                if dv * da < 0.0 {
                    vals.swap(i, o);
                    swapped = true;
                }
            }
        }
        if !swapped {
            break;
        }
    }
}

/// `|lambda''| h^2 / 8` per interval and curve from second divided differences (the
/// larger of those at the interval's two ends; one-sided at the skeleton's ends).
fn interpolation_errors(t: &Track) -> Vec<Vec<f64>> {
    let nk = t.speeds.len();
    let n = t.values.first().map_or(0, |v| v.len());
    let dd = |k: usize, i: usize| -> f64 {
        if nk < 3 {
            return 0.0;
        }
        let k = k.clamp(1, nk - 2);
        let (s, v) = (&t.speeds, &t.values);
        let d1 = (v[k + 1][i] - v[k][i]) / (s[k + 1] - s[k]);
        let d0 = (v[k][i] - v[k - 1][i]) / (s[k] - s[k - 1]);
        2.0 * (d1 - d0).norm_sqr().sqrt() / (s[k + 1] - s[k - 1])
    };
    (0..nk.saturating_sub(1))
        .map(|k| {
            let h = t.speeds[k + 1] - t.speeds[k];
            (0..n)
                .map(|i| dd(k, i).max(dd(k + 1, i)) * h * h / 8.0)
                .collect()
        })
        .collect()
}
