//! The march along the skeleton of speeds: linear prediction, one assignment step per
//! node, step halving where a step is ambiguous or reorders real roots without a
//! crossing (the refused speed's eigenvalues kept for when the march lands on it again,
//! or for a later step that can end there), and the eigenvector fallback below the minimum
//! step.

use super::assign::{assign, assign_by_vectors, resolve_step};
use super::solver::Solver;
use crate::error::{BikestabError, Result};
use num_complex::Complex64 as C;

/// Tracked eigenvalue curves on a skeleton of speeds.
#[derive(Debug, Clone, PartialEq)]
pub struct Track {
    /// Skeleton speeds, increasing.
    pub speeds: Vec<f64>,
    /// `values[k][i]`: eigenvalue of curve `i` at `speeds[k]`.
    pub values: Vec<Vec<C>>,
    /// Steps that needed the eigenvector fallback (degenerate points).
    pub fallbacks: usize,
}

/// Track every eigenvalue curve from `forced[0]` through all speeds of `forced`
/// (sorted, distinct), stepping at most `base_step` and halving ambiguous steps down to
/// `base_step * 2^-24`, where eigenvector similarity decides. The forced speeds are
/// solved together by the batch kernel ([`Solver::eigenvalues_batch`]: each row a function
/// of the model and its speed alone), and so are the first eight halvings of a refused
/// first step (near standstill, where the first step's constant prediction fails until
/// `base_step / 256`); the other speeds one by one.
pub fn march(solver: &mut Solver<'_>, forced: &[f64], base_step: f64) -> Result<Track> {
    march_with(solver, forced, base_step, FIRST_CHAIN)
}

/// [`march`] with `chain` halvings of a refused first step solved ahead (0: none).
fn march_with(
    solver: &mut Solver<'_>,
    forced: &[f64],
    base_step: f64,
    chain: u32,
) -> Result<Track> {
    let first = *forced
        .first()
        .ok_or_else(|| BikestabError::Shape("no speeds to track".into()))?;
    let mut steps = Steps::new(base_step, base_step);
    steps.chain = chain;
    // Every forced speed becomes a node whatever the march refuses on the way, so all of
    // them are solved up front in one call of the batch kernel (about half the cost of a
    // single solve each); the march takes them from `ahead` when it lands on them.
    let l0 = match solver.eigenvalues_batch(forced) {
        Some(mut rows) => {
            let rest = rows.split_off(1);
            steps.ahead = forced[1..].iter().map(|v| v.to_bits()).zip(rest).collect();
            rows.pop().expect("one row per forced speed")
        }
        None => solver.eigenvalues(first)?,
    };
    let mut t = Track {
        speeds: vec![first],
        values: vec![l0],
        fallbacks: 0,
    };
    for &target in &forced[1..] {
        advance(solver, &mut t, target, &mut steps)?;
    }
    Ok(t)
}

/// Continue `t` from its last node to `target` with initial step `h0` (doubling after
/// every accepted step, without a cap); the track with every accepted node (the last one
/// at `target`).
pub(super) fn march_from(
    solver: &mut Solver<'_>,
    mut t: Track,
    target: f64,
    h0: f64,
) -> Result<Track> {
    advance(solver, &mut t, target, &mut Steps::new(h0, f64::INFINITY))?;
    Ok(t)
}

/// Step control of a march on the scale `h0`: the step `h` (starting at `h0`, doubled
/// after an accepted step up to `h_max`, halved after a refused one; the first step
/// accepted after a refusal keeps its length, so the next attempt lands on the refused
/// speed and reuses its eigenvalues, `ahead`: a refused halving costs no solve when its
/// speed becomes a node, and the march never solves one speed twice), the minimum step
/// `h0 2^-24` below which eigenvector similarity decides, the flip step `h0 FLIP_STEP`
/// of [`checked_step`], and the snap to a target closer than `1e-9 h0`.
struct Steps {
    h: f64,
    h_max: f64,
    h_min: f64,
    h_flip: f64,
    snap: f64,
    /// Whether the last attempt was refused (the next accepted step keeps its length).
    refused: bool,
    /// How many halvings of a refused first step to solve ahead in one batch (0: none;
    /// see [`speculate_halvings`]).
    chain: u32,
    /// The eigenvalues solved at refused speeds ahead of the last node (the halved steps
    /// land on them again, or a later step ends on one: [`Steps::solved_within`]) and at
    /// the forced speeds not yet reached, keyed by the speed's bits.
    ahead: Vec<(u64, Vec<C>)>,
}

impl Steps {
    fn new(h0: f64, h_max: f64) -> Self {
        Self {
            h: h0,
            h_max,
            h_min: h0 * (0.5f64).powi(24),
            h_flip: h0 * FLIP_STEP,
            snap: 1e-9 * h0,
            refused: false,
            chain: 0,
            ahead: vec![],
        }
    }

    /// The farthest speed solved ahead (a refused step's end, or a speculated halving of
    /// the first step: [`speculate_halvings`]) in the second half of the step `(vc, vt]`,
    /// else `vt`. The doubling steps after a refusal land on the refused speeds only
    /// until a later refusal shifts them; a step shortened to one of them (by at most
    /// half, so no shorter than a halving) costs no solve. On the 2 x 512 factorial
    /// (`solves_probe`, issue 19's step 19 in `docs/performance.md`) the skeleton takes
    /// 50.6 solves per run instead of 53.1.
    fn solved_within(&self, vc: f64, vt: f64) -> f64 {
        let lo = vc + 0.5 * (vt - vc);
        self.ahead
            .iter()
            .map(|(x, _)| f64::from_bits(*x))
            .filter(|&x| x >= lo && x <= vt)
            .max_by(f64::total_cmp)
            .unwrap_or(vt)
    }
}

/// The step loop of every march: advance `t` from its last node to `target`.
fn advance(solver: &mut Solver<'_>, t: &mut Track, target: f64, st: &mut Steps) -> Result<()> {
    loop {
        let k = t.speeds.len() - 1;
        let vc = t.speeds[k];
        if vc >= target {
            return Ok(());
        }
        let mut vt = (vc + st.h).min(target);
        if target - vt < st.snap {
            vt = target;
        }
        vt = st.solved_within(vc, vt);
        let pred = predict(t, vt);
        let raw = match st.ahead.iter().position(|(x, _)| *x == vt.to_bits()) {
            Some(i) => st.ahead.swap_remove(i).1,
            None => solver.eigenvalues(vt)?,
        };
        let cur = t.values[k].clone();
        if let Some(values) = checked_step(solver, vc, &cur, vt, &pred, &raw, st.h_flip) {
            t.speeds.push(vt);
            t.values.push(values);
            st.ahead.retain(|(x, _)| f64::from_bits(*x) > vt);
            if st.refused {
                // The first step after a refusal keeps its length, so the next one lands
                // on the refused speed, whose eigenvalues are at hand.
                st.refused = false;
            } else {
                st.h = (2.0 * st.h).min(st.h_max);
            }
        } else if vt - vc <= st.h_min {
            let vals = assign_by_vectors(solver, vc, &cur, vt, &pred, &raw);
            t.speeds.push(vt);
            t.values.push(vals);
            t.fallbacks += 1;
            st.ahead.retain(|(x, _)| f64::from_bits(*x) > vt);
        } else {
            st.h = 0.5 * (vt - vc);
            st.refused = true;
            st.ahead.push((vt.to_bits(), raw));
            if k == 0 && st.chain > 0 {
                speculate_halvings(solver, vc, vt, st);
            }
        }
    }
}

/// Halvings of the skeleton's first step solved ahead in one batch call when that step is
/// refused (two groups of four lanes of the batch kernel).
///
/// From its first node the march predicts every curve constant (there is no earlier node
/// to extrapolate from), so near standstill, where the tyres' relaxation roots leave 0 at
/// `-v / sigma`, the first step of the extended model is refused down to
/// `base_step / 256` in every run of the 2 x 512 factorial (`solves_probe`): eight single
/// solves on the same speeds `base_step 2^-k`, k = 1..8. Solved in one batch they cost
/// about half, the march's decisions unchanged and the rows at rounding level of the
/// single solves (the figures: `docs/performance.md`, issue 19's step 12).
const FIRST_CHAIN: u32 = 8;

/// The first step of a march, from its first node `vc` to `vt`, was refused: solve the
/// speeds of the next `st.chain` halvings (those the march tries if it refuses them in
/// turn: the same arithmetic, so the same bits) in one batch call and keep them in
/// `st.ahead`, where the march takes them from when it lands on them. Once per march.
fn speculate_halvings(solver: &mut Solver<'_>, vc: f64, vt: f64, st: &mut Steps) {
    let mut speeds = Vec::with_capacity(st.chain as usize);
    let mut x = vt;
    for _ in 0..st.chain {
        x = vc + 0.5 * (x - vc);
        if x - vc <= st.h_min {
            break;
        }
        if !st.ahead.iter().any(|(b, _)| *b == x.to_bits()) {
            speeds.push(x);
        }
    }
    st.chain = 0;
    if let Some(rows) = solver.eigenvalues_batch(&speeds) {
        st.ahead
            .extend(speeds.iter().map(|v| v.to_bits()).zip(rows));
    }
}

/// Longest step, relative to the base step (`2^-16`, 19 um/s by default), that may
/// reorder two real curves whose predictions do not show a crossing (see
/// [`checked_step`]).
const FLIP_STEP: f64 = 1.0 / 65536.0;

/// Pairs of curves real in both `cur` and `next` that are in the opposite order.
fn real_order_flips(cur: &[C], next: &[C]) -> Vec<(usize, usize)> {
    let n = cur.len();
    let mut out = vec![];
    for i in 0..n {
        for o in i + 1..n {
            if cur[i].im == 0.0
                && cur[o].im == 0.0
                && next[i].im == 0.0
                && next[o].im == 0.0
                && (cur[i].re - cur[o].re) * (next[i].re - next[o].re) < 0.0
            {
                out.push((i, o));
            }
        }
    }
    out
}

/// One skeleton step (see [`assign`] and [`resolve_step`]) that keeps real roots in order unless they
/// genuinely cross. Real roots of a real one-parameter family coalesce or pass at a
/// distance (an avoided crossing) rather than cross, except in decoupled subsystems. A
/// step whose assignment reorders two real curves `i`, `o` is accepted when the
/// distance assignment does so with predictions that hold to `1e-3` of the change of
/// `lambda_i - lambda_o` over the step (a crossing of two smooth curves, e.g. a
/// decoupled root linear in v; the eigenvector test is not consulted there, as the
/// eigenvectors of a triangular system align at the crossing), or when the step is at
/// most `h_flip`. Otherwise the step is refused and halved: an avoided crossing is then
/// resolved (the order holds at every node) instead of being taken for a crossing, which
/// would make the curves jump between the two roots inside a skeleton interval.
fn checked_step(
    solver: &mut Solver<'_>,
    vc: f64,
    cur: &[C],
    vt: f64,
    pred: &[C],
    raw: &[C],
    h_flip: f64,
) -> Option<Vec<C>> {
    let by_distance = assign(&mut solver.scratch, cur, pred, raw, &[], None);
    let mut values = resolve_step(solver, vc, cur, vt, by_distance.clone())?;
    let predicted = |i: usize, o: usize, v: &[C]| {
        let change = ((cur[i] - cur[o]) - (v[i] - v[o])).norm_sqr().sqrt();
        (pred[i] - v[i]).norm_sqr().sqrt() + (pred[o] - v[o]).norm_sqr().sqrt() <= 1e-3 * change
    };
    let mut crossings = vec![];
    if by_distance.clear {
        for (i, o) in real_order_flips(cur, &by_distance.values) {
            if vt - vc <= h_flip || predicted(i, o, &by_distance.values) {
                crossings.push((i, o));
                if (values[i] - by_distance.values[i]).norm_sqr().sqrt() > 0.0
                    && values[i] == by_distance.values[o]
                    && values[o] == by_distance.values[i]
                {
                    values.swap(i, o);
                }
            }
        }
    }
    if vt - vc > h_flip
        && real_order_flips(cur, &values)
            .iter()
            .chain(&real_order_flips(cur, &by_distance.values))
            .any(|p| !crossings.contains(p))
    {
        return None;
    }
    Some(values)
}

/// Linear extrapolation from the last two nodes (constant from a single node); the
/// extrapolation ratio is capped at 2.
fn predict(t: &Track, vt: f64) -> Vec<C> {
    let k = t.speeds.len() - 1;
    if k == 0 {
        return t.values[0].clone();
    }
    let (vp, vc) = (t.speeds[k - 1], t.speeds[k]);
    let r = ((vt - vc) / (vc - vp)).min(2.0);
    t.values[k]
        .iter()
        .zip(&t.values[k - 1])
        .map(|(c, p)| c + (c - p) * r)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::extended::Extended;
    use crate::{Bicycle, Tyre};

    /// The speculated halvings are the speeds the march tries: on the nominal rigid
    /// benchmark the same nodes, values at rounding level of the single solves, and the
    /// eight rows used (at most one solve more in all than without them; eight more if
    /// their bits missed the march's).
    #[test]
    fn the_first_steps_halvings_solved_ahead_are_the_marchs_own() {
        let t = Tyre::nominal();
        let rigid = Extended::new(&Bicycle::benchmark(), &t, &t, None, 0.0).unwrap();
        let ss = rigid.state_space();
        let forced: Vec<f64> = (0..=20).map(|k| 1.25 * k as f64).collect();
        let run = |chain: u32| {
            let mut solver = Solver::new(&ss);
            let track = march_with(&mut solver, &forced, 1.25, chain).unwrap();
            (track, solver.solves)
        };
        let ((plain, n_plain), (ahead, n_ahead)) = (run(0), run(FIRST_CHAIN));
        assert_eq!(plain.speeds, ahead.speeds);
        // the first step is refused down to 1.25 / 256 (the case the chain is for)
        assert_eq!(plain.speeds[1], 1.25 / 256.0);
        assert!(n_ahead <= n_plain + 1, "{n_ahead} solves against {n_plain}");
        // relative to each speed's spectral scale, as the kernels' backward errors are
        let mut worst = 0.0f64;
        for (p, a) in plain.values.iter().zip(&ahead.values) {
            let scale = p.iter().map(|z| z.norm()).fold(1.0, f64::max);
            for (x, y) in p.iter().zip(a) {
                assert_eq!(x.im == 0.0, y.im == 0.0, "{x} vs {y}");
                worst = worst.max((x - y).norm() / scale);
            }
        }
        assert!(worst < 1e-12, "values differ by {worst:e}");
    }

    /// The farthest speed solved ahead in the second half of the step, else the step's
    /// own end.
    #[test]
    fn solved_within_takes_the_farthest_in_the_second_half() {
        let mut st = Steps::new(1.0, 1.0);
        assert_eq!(st.solved_within(1.0, 2.0), 2.0);
        for x in [1.25, 1.5, 1.75, 2.5] {
            st.ahead.push((f64::to_bits(x), vec![]));
        }
        assert_eq!(st.solved_within(1.0, 2.0), 1.75);
        assert_eq!(st.solved_within(1.0, 1.6), 1.5);
        assert_eq!(st.solved_within(1.0, 1.4), 1.25);
        assert_eq!(st.solved_within(1.5, 2.0), 1.75);
        assert_eq!(st.solved_within(1.8, 2.2), 2.2);
    }
}
