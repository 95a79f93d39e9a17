//! One assignment step of the tracking: the eigenvalues at a new speed matched to the
//! curves by a minimum-cost assignment (Hungarian, or its greedy shortcut when that
//! provably gives the same result) on folded distances, the ambiguity test, and the
//! eigenvector checks and fallback (see the [module documentation](super)).

use super::lu::mac;
use super::solver::{Scratch, Solver};
use crate::roots::spectrum_scale;
use num_complex::Complex64 as C;

/// Minimum-cost assignment (Hungarian method, O(n^3)) of a row-major `n x n` cost
/// matrix: returns `perm` with row `i` assigned to column `perm[i]`, minimising
/// `sum_i cost[i][perm[i]]`.
pub fn hungarian(cost: &[f64], n: usize) -> Vec<usize> {
    // Potentials formulation (1-based with a virtual column 0).
    let inf = f64::INFINITY;
    let mut u = vec![0.0; n + 1];
    let mut w = vec![0.0; n + 1];
    let mut p = vec![0usize; n + 1];
    let mut way = vec![0usize; n + 1];
    let mut minv = vec![inf; n + 1];
    let mut used = vec![false; n + 1];
    for i in 1..=n {
        p[0] = i;
        let mut j0 = 0;
        minv.fill(inf);
        used.fill(false);
        loop {
            used[j0] = true;
            let i0 = p[j0];
            let mut delta = inf;
            let mut j1 = 0;
            for j in 1..=n {
                if !used[j] {
                    let cur = cost[(i0 - 1) * n + (j - 1)] - u[i0] - w[j];
                    if cur < minv[j] {
                        minv[j] = cur;
                        way[j] = j0;
                    }
                    if minv[j] < delta {
                        delta = minv[j];
                        j1 = j;
                    }
                }
            }
            if j1 == 0 {
                // Non-finite costs: keep the identity for the rest.
                break;
            }
            for j in 0..=n {
                if used[j] {
                    u[p[j]] += delta;
                    w[j] -= delta;
                } else {
                    minv[j] -= delta;
                }
            }
            j0 = j1;
            if p[j0] == 0 {
                break;
            }
        }
        loop {
            let j1 = way[j0];
            p[j0] = p[j1];
            j0 = j1;
            if j0 == 0 {
                break;
            }
        }
    }
    let mut perm = vec![usize::MAX; n];
    for j in 1..=n {
        if p[j] > 0 {
            perm[p[j] - 1] = j - 1;
        }
    }
    // Complete a partial assignment deterministically (only with non-finite costs).
    let mut free: Vec<usize> = (0..n).filter(|j| !perm.contains(j)).collect();
    for x in perm.iter_mut() {
        if *x == usize::MAX {
            *x = free.remove(0);
        }
    }
    perm
}

/// Distance of `a` and `b` folded onto the upper half plane, `|(a.re, |a.im|) - (b.re, |b.im|)|`.
#[inline]
fn fold_dist(a: C, b: C) -> f64 {
    fold_sq(a, b).sqrt()
}

/// The square of [`fold_dist`].
#[inline]
fn fold_sq(a: C, b: C) -> f64 {
    let dr = a.re - b.re;
    let di = a.im.abs() - b.im.abs();
    dr * dr + di * di
}

/// Index of the conjugate of `z[j]` in `z` (None for a real `z[j]`): the first `k != j`
/// nearest to `conj(z[j])` in squared distance. The eigenvalue kernels return exact
/// conjugate pairs, so the scan usually stops at a distance of exactly 0, which is the
/// minimum (distances are sums of squares of finite numbers, `+0.0` at least) and, being
/// the first one, the same index a full first-minimum search returns.
pub(super) fn conj_index(z: &[C], j: usize) -> Option<usize> {
    if z[j].im == 0.0 {
        return None;
    }
    let (cr, ci) = (z[j].re, -z[j].im);
    // `(z_k - c).norm_sqr()` spelled out; a sum of two squares is never NaN or -0.0, so
    // `<` orders it as `total_cmp` does (the first minimum kept)
    let mut best: Option<(usize, f64)> = None;
    for (k, zk) in z.iter().enumerate() {
        let (dr, di) = (zk.re - cr, zk.im - ci);
        let d = dr * dr + di * di;
        if k == j {
            continue;
        }
        if d == 0.0 {
            return Some(k);
        }
        match best {
            Some((_, bd)) if d >= bd => {}
            _ => best = Some((k, d)),
        }
    }
    best.map(|(k, _)| k)
}

/// [`conj_index`] of every `j`, into `out`. When `z` is sorted by real part (the kernels'
/// order) the entries at squared real distance 0 from `z[j]` (the only ones that can be
/// at distance 0 from its conjugate) are contiguous about `j`, so the first of them at
/// distance 0 is found there without a scan of the whole slice; the full search runs for
/// an unsorted `z` or where none is.
pub(super) fn conj_indices(z: &[C], out: &mut Vec<Option<usize>>) {
    out.clear();
    let sorted = z.windows(2).all(|w| w[0].re <= w[1].re);
    for j in 0..z.len() {
        if !sorted || z[j].im == 0.0 {
            out.push(conj_index(z, j));
            continue;
        }
        let (cr, ci) = (z[j].re, -z[j].im);
        let re0 = |k: usize| {
            let dr = z[k].re - cr;
            dr * dr == 0.0
        };
        let mut lo = j;
        while lo > 0 && re0(lo - 1) {
            lo -= 1;
        }
        let mut found = None;
        for k in lo..z.len() {
            let dr = z[k].re - cr;
            if dr * dr != 0.0 {
                break;
            }
            let di = z[k].im - ci;
            if k != j && dr * dr + di * di == 0.0 {
                found = Some(k);
                break;
            }
        }
        out.push(found.or_else(|| conj_index(z, j)));
    }
}

/// The Hungarian assignment of [`hungarian`], found without it when every row's minimum
/// is attained by at most two columns and the rows, taken in order, can each take one of
/// them; None otherwise (then [`hungarian`] must run).
///
/// **Same result by construction.** Let `S_i` be the columns attaining row `i`'s minimum
/// `m_i` exactly (finite costs only). [`hungarian`] processes the rows in order; suppose
/// that before row `i` every earlier row `r` holds a column of `S_r`, the column
/// potentials `w[1..]` are all `0.0` and `u[r] = m_r`. Row `i` starts with `u[i] = 0`, so
/// its first pass scans `cost[i][j] - 0 - 0 = cost[i][j]` and picks `j1 = min S_i`, the
/// first minimum (strict `<`). If `j1` is free the row takes it and only `u[i] += m_i`,
/// `w[0]` change: the invariant holds. If `j1` is held by row `r` and `S_i = {j1, j2}` with
/// `j2` free and `S_r = {j1, j2}`, the second pass (from row `r`) scans
/// `cost[r][k] - m_r`, exactly 0 at `j2` and > 0 at every column outside `S_i` and `S_r`
/// (a rounded difference `a - b` of floats `a > b` is positive), as is the remaining
/// `minv[k] = cost[i][k] - m_i`; so `delta = 0` (no potential changes) and `j1 = j2`, which
/// is free: row `i` takes `j2`, row `r` keeps `j1`. Any other case returns None. The
/// typical case of two columns is a conjugate pair of targets: their folded distances to
/// every prediction are bit-identical.
fn greedy_assignment(
    cost: &[f64],
    n: usize,
    perm: &mut Vec<usize>,
    owner: &mut Vec<usize>,
) -> bool {
    // Per row, the minimum set S_i as (first, second or usize::MAX).
    let mut sets: [(usize, usize); 16] = [(0, usize::MAX); 16];
    if n > sets.len() || cost.len() != n * n {
        return false;
    }
    perm.clear();
    owner.clear();
    owner.resize(n, usize::MAX);
    for i in 0..n {
        let row = &cost[i * n..(i + 1) * n];
        let mut m = f64::INFINITY;
        let (mut a, mut b, mut count) = (usize::MAX, usize::MAX, 0);
        for (j, &c) in row.iter().enumerate() {
            if !c.is_finite() {
                return false;
            }
            if c < m {
                m = c;
                a = j;
                b = usize::MAX;
                count = 1;
            } else if c == m {
                if count == 1 {
                    b = j;
                }
                count += 1;
            }
        }
        if count == 0 || count > 2 {
            return false;
        }
        sets[i] = (a, b);
        let j = if owner[a] == usize::MAX {
            a
        } else if b != usize::MAX && owner[b] == usize::MAX {
            let r = owner[a];
            if sets[r] != (a, b) {
                return false;
            }
            b
        } else {
            return false;
        };
        owner[j] = i;
        perm.push(j);
    }
    true
}

/// Whether curve `i` and the curve `o` it pairs with pass the ambiguity test as a pair:
/// two real curves assigned a conjugate pair (a coalescence inside the step), a pair
/// assigned two real targets (a split), or a pair assigned a pair. The mean of two roots
/// is analytic through their branch point, where each root's own linear prediction
/// misses the square-root growth of their gap (the march halved its steps around every
/// coalescence down to a few `1e-5` m/s before). With `m` the predicted mean
/// `(p_i + p_o) / 2` and `t` the targets' mean, clear when every other target `z` and the
/// mean `(p_x + p_q) / 2` of every other pairing (`x` one of `i`, `o`; `q` any other curve)
/// are farther from `m` and `t` respectively than `|m - t| / 0.3` (folded distances, the
/// test of [`assign`]). The members of the pair keep the convention of [`assign`] (`+Im`
/// to the curve predicted higher).
#[allow(clippy::too_many_arguments)]
fn pair_step_clear(
    cur: &[C],
    pred: &[C],
    raw: &[C],
    perm: &[usize],
    owner: &[usize],
    jc: Option<usize>,
    partner: Option<usize>,
    i: usize,
) -> bool {
    let j = perm[i];
    let (o, k) = match (cur[i].im == 0.0, raw[j].im == 0.0, jc, partner) {
        // coalescence: i and o real, their targets a conjugate pair
        (true, false, Some(jc), _) if cur[owner[jc]].im == 0.0 => (owner[jc], jc),
        // split: i and o a pair, their targets real
        (false, true, _, Some(o)) if raw[perm[o]].im == 0.0 => (o, perm[o]),
        // a pair onto a pair (just past a coalescence, where the members' linear
        // predictions miss the square-root growth of their imaginary parts)
        (false, false, Some(jc), Some(o)) if owner[jc] == o => (o, jc),
        _ => return false,
    };
    let pm = 0.5 * (pred[i] + pred[o]);
    let tm = 0.5 * (raw[j] + raw[k]);
    let miss = fold_sq(pm, tm);
    for (t, &z) in raw.iter().enumerate() {
        if t != j && t != k && 0.09 * fold_sq(pm, z) < miss {
            return false;
        }
    }
    for q in 0..cur.len() {
        if q != i && q != o {
            for x in [i, o] {
                if 0.09 * fold_sq(0.5 * (pred[x] + pred[q]), tm) < miss {
                    return false;
                }
            }
        }
    }
    true
}

/// Outcome of one tracking step.
#[derive(Debug, Clone)]
pub(super) struct Step {
    /// Eigenvalues at the target, in curve order.
    pub(super) values: Vec<C>,
    /// Whether the assignment passed the ambiguity test.
    pub(super) clear: bool,
    /// Pairs of real curves whose real targets are too close to tell apart by distance
    /// (a coalescence about to happen, or two decoupled real roots crossing).
    pub(super) close_real: Vec<(usize, usize)>,
}

/// Assign sorted eigenvalues `raw` to the curves with current values `cur` and
/// predictions `pred` (see the module documentation).
pub(super) fn assign(
    sc: &mut Scratch,
    cur: &[C],
    pred: &[C],
    raw: &[C],
    frozen: &[bool],
    err: Option<&[f64]>,
) -> Step {
    let n = raw.len();
    // Each curve's distances are measured in units of its prediction uncertainty
    // `sigma_i = max(e_i, 1e-3 mean_k e_k) + 1e-12 scale`, with `e_i` the predicted motion
    // `|p_i - c_i|` when marching or the interpolation error estimate within a skeleton
    // interval, so a curve that is predicted well (a root linear in v, an exactly zero
    // root) keeps its root where another one crosses it.
    // (`max` commutes with the correctly rounded, monotone square root: the same bits as
    // the largest modulus)
    let scale_sq = raw.iter().fold(1.0_f64, |s, z| s.max(z.norm_sqr()));
    let scale0 = scale_sq.sqrt();
    sc.motion.clear();
    match err {
        Some(e) => sc.motion.extend_from_slice(e),
        None => sc
            .motion
            .extend(pred.iter().zip(cur).map(|(p, c)| fold_dist(*p, *c))),
    }
    let motion = &sc.motion;
    let mean = motion.iter().sum::<f64>() / n as f64;
    // the squared folded distances of predictions (rows) and targets (columns); the cost
    // is `(d / sigma_i)^2`
    sc.dist_sq.clear();
    sc.dist_sq.resize(n * n, 0.0);
    sc.cost.clear();
    sc.cost.resize(n * n, 0.0);
    let cost = &mut sc.cost;
    for (i, &p) in pred.iter().enumerate().take(n) {
        let sigma = if frozen.get(i) == Some(&true) {
            1e-12 * scale0
        } else {
            motion[i].max(1e-3 * mean) + 1e-12 * scale0
        };
        let w = 1.0 / (sigma * sigma);
        let (drow, crow) = (
            &mut sc.dist_sq[i * n..(i + 1) * n],
            &mut cost[i * n..(i + 1) * n],
        );
        for ((d, c), &z) in drow.iter_mut().zip(crow.iter_mut()).zip(raw) {
            *d = fold_sq(p, z);
            *c = *d * w;
        }
    }
    if !greedy_assignment(cost, n, &mut sc.perm, &mut sc.owner) {
        sc.perm = hungarian(cost, n);
    }
    let perm = &mut sc.perm;
    conj_indices(raw, &mut sc.raw_conj);
    conj_indices(cur, &mut sc.cur_conj);
    let owner = &mut sc.owner;
    owner.clear();
    owner.resize(n, 0);
    for (i, &j) in perm.iter().enumerate() {
        owner[j] = i;
    }
    // Within a conjugate pair of targets, +Im goes to the curve predicted higher.
    for i in 0..n {
        let j = perm[i];
        if let Some(jc) = sc.raw_conj[j] {
            // `owner` is the inverse of `perm` throughout (each fix-up writes a pair of
            // columns back to the same pair of rows), so this is the first row holding jc.
            let i2 = owner[jc];
            let (hi, lo) = if raw[j].im > 0.0 { (j, jc) } else { (jc, j) };
            let (a, b) = (i.min(i2), i.max(i2));
            let a_higher = (pred[a].im, pred[a].re) >= (pred[b].im, pred[b].re);
            let (top, bottom) = if a_higher { (a, b) } else { (b, a) };
            perm[top] = hi;
            perm[bottom] = lo;
            owner[hi] = top;
            owner[lo] = bottom;
        }
    }
    // the ambiguity test in squares: `d(p_i, t_k) < d1 / 0.3` and `|t_j - t_k| < |c_i - c_o| / 2`
    let floor_sq = 1e-20 * scale_sq;
    let dist_sq = &sc.dist_sq;
    let mut clear = true;
    let mut close_real = vec![];
    'outer: for i in 0..n {
        let j = perm[i];
        let d1 = dist_sq[i * n + j];
        if d1 <= floor_sq {
            continue;
        }
        let jc = sc.raw_conj[j];
        let partner = sc.cur_conj[i];
        let row = &dist_sq[i * n..(i + 1) * n];
        if cur[i].im != 0.0 || raw[j].im != 0.0 {
            // No real pair with this curve: only a close competitor matters (the loop
            // below with its real-root branch never taken, the cheap test first), unless
            // the curve and its partner pass as a pair ([`pair_step_clear`]).
            for (k, &dk) in row.iter().enumerate() {
                if 0.09 * dk < d1 && k != j && Some(k) != jc && Some(owner[k]) != partner {
                    if pair_step_clear(cur, pred, raw, perm, owner, jc, partner, i) {
                        break;
                    }
                    clear = false;
                    break 'outer;
                }
            }
            continue;
        }
        for k in 0..n {
            if k == j || Some(k) == jc {
                continue;
            }
            let o = owner[k];
            if Some(o) == partner {
                continue;
            }
            let close = 0.09 * row[k] < d1;
            if cur[o].im == 0.0 && raw[k].im == 0.0 {
                // Real roots: kept in order unless their eigenvectors say otherwise;
                // checked when close or closing in (a crossing hides from distances
                // when it falls between the nodes of a prediction).
                let closing = (raw[j] - raw[k]).norm_sqr() < 0.25 * (cur[i] - cur[o]).norm_sqr();
                if (close || closing) && !close_real.contains(&(i.min(o), i.max(o))) {
                    close_real.push((i.min(o), i.max(o)));
                }
                continue;
            }
            if close {
                clear = false;
                break 'outer;
            }
        }
    }
    let values = perm.iter().map(|&j| raw[j]).collect();
    Step {
        values,
        clear,
        close_real,
    }
}

/// The end of one tracking step from `(vc, cur)` to `vt`, from the outcome of [`assign`]:
/// None when ambiguous, else the curve-ordered values. Close real roots keep their order
/// (generic real roots coalesce, they do not cross) unless the eigenvectors show a
/// crossing: the pair is swapped when
/// `MAC(x_i, y_o) + MAC(x_o, y_i) > MAC(x_i, y_i) + MAC(x_o, y_o) + 0.2`.
pub(super) fn resolve_step(
    solver: &mut Solver<'_>,
    vc: f64,
    cur: &[C],
    vt: f64,
    step: Step,
) -> Option<Vec<C>> {
    if !step.clear {
        return None;
    }
    let mut values = step.values;
    for (i, o) in step.close_real {
        if cur[i] == cur[o] {
            continue; // a multiple root: no eigenvector tells them apart
        }
        let x = solver.eigenvectors(vc, &[cur[i], cur[o]]);
        let y = solver.eigenvectors(vt, &[values[i], values[o]]);
        let keep = mac(&x[0], &y[0]) + mac(&x[1], &y[1]);
        let swap = mac(&x[0], &y[1]) + mac(&x[1], &y[0]);
        if swap > keep + 0.2 {
            values.swap(i, o);
        }
    }
    Some(values)
}

/// Assignment by eigenvector similarity (the fallback at degenerate points): cost
/// `1 - max(MAC(x_i, y_j), MAC(x_i, conj y_j))` plus the folded eigenvalue distance
/// relative to the spectrum's scale.
pub(super) fn assign_by_vectors(
    solver: &mut Solver<'_>,
    vc: f64,
    cur: &[C],
    vt: f64,
    pred: &[C],
    raw: &[C],
) -> Vec<C> {
    let n = raw.len();
    let xc = solver.eigenvectors(vc, cur);
    let xt = solver.eigenvectors(vt, raw);
    let scale = spectrum_scale(raw);
    let mut cost = vec![0.0; n * n];
    for i in 0..n {
        for j in 0..n {
            let yc: Vec<C> = xt[j].iter().map(|z| z.conj()).collect();
            let m = mac(&xc[i], &xt[j]).max(mac(&xc[i], &yc));
            cost[i * n + j] = (1.0 - m) + fold_dist(pred[i], raw[j]) / scale;
        }
    }
    let perm = hungarian(&cost, n);
    let mut out: Vec<C> = perm.iter().map(|&j| raw[j]).collect();
    // Keep conjugate members on the curves predicted higher / lower.
    for i in 0..n {
        if let Some(i2) = conj_index(&out, i) {
            if i2 > i && out[i].im != 0.0 {
                let i_higher = (pred[i].im, pred[i].re) >= (pred[i2].im, pred[i2].re);
                let hi = if out[i].im > 0.0 { out[i] } else { out[i2] };
                out[i] = if i_higher { hi } else { hi.conj() };
                out[i2] = out[i].conj();
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rng(mut s: u64) -> impl FnMut() -> f64 {
        move || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    /// The greedy shortcut returns exactly [`hungarian`]'s permutation whenever it returns
    /// one, on cost matrices built like [`assign`]'s: near-identity (a tracking step) with
    /// duplicated columns (a conjugate pair of targets), and with exact ties and
    /// non-finite entries where it must decline. Both of its branches are exercised.
    #[test]
    fn greedy_assignment_is_hungarians_result() {
        let mut rnd = rng(0x2545F4914F6CDD1D);
        let (mut taken, mut second, mut declined) = (0, 0, 0);
        for trial in 0..4000 {
            let n = 1 + trial % 12;
            let mut c: Vec<f64> = (0..n * n).map(|_| rnd()).collect();
            // A step: the true target of curve i is column perm0[i], much nearer.
            let mut perm0: Vec<usize> = (0..n).collect();
            for i in (1..n).rev() {
                let j = (rnd() * (i + 1) as f64) as usize;
                perm0.swap(i, j.min(i));
            }
            let near = trial % 3 != 0;
            if near {
                for i in 0..n {
                    c[i * n + perm0[i]] *= 1e-3;
                }
            }
            // Conjugate pairs of targets: identical columns.
            for p in 0..n / 2 {
                if rnd() < 0.5 {
                    let (j, k) = (2 * p, 2 * p + 1);
                    for i in 0..n {
                        c[i * n + k] = c[i * n + j];
                    }
                }
            }
            match trial % 7 {
                0 if n > 2 => c[n + 1] = c[n], // an exact tie outside a pair
                1 if n > 1 => c[n * n - 1] = f64::INFINITY,
                2 if n > 1 => c[0] = f64::NAN,
                _ => {}
            }
            let (mut perm, mut owner) = (vec![], vec![]);
            if greedy_assignment(&c, n, &mut perm, &mut owner) {
                assert_eq!(perm, hungarian(&c, n), "n = {n}, trial {trial}");
                taken += 1;
                let first_choice =
                    (0..n).all(|i| (0..n).all(|j| c[i * n + perm[i]] <= c[i * n + j]));
                assert!(first_choice);
                if (0..n).any(|i| (0..perm[i]).any(|j| c[i * n + j] == c[i * n + perm[i]])) {
                    second += 1;
                }
            } else {
                declined += 1;
            }
        }
        assert!(
            taken > 1000 && second > 100 && declined > 100,
            "{taken} {second} {declined}"
        );
    }

    /// `conj_index` is the first nearest `k != j` to `conj(z[j])` (the full search it
    /// replaces), also with repeated pairs and inexact partners; `conj_indices` gives the
    /// same on the slice and on it sorted by real part (its shortcut).
    #[test]
    fn conj_index_is_the_first_nearest() {
        let mut rnd = rng(0x9E3779B97F4A7C15);
        for trial in 0..2000 {
            let n = 1 + trial % 12;
            let mut z: Vec<C> = vec![];
            while z.len() < n {
                let w = C::new(rnd() - 0.5, rnd());
                let r = rnd();
                if r < 0.3 || z.len() + 1 == n {
                    z.push(C::new(w.re, 0.0));
                } else if r < 0.5 {
                    z.push(w);
                    z.push(C::new(w.re + 1e-9, -w.im)); // inexact partner
                } else {
                    z.push(w);
                    z.push(w.conj());
                }
            }
            z.truncate(n);
            if n > 4 && trial % 5 == 0 {
                z[n - 1] = z[1]; // a repeated root
            }
            let mut sorted = z.clone();
            sorted.sort_by(|a, b| a.re.total_cmp(&b.re));
            for zz in [&z, &sorted] {
                let mut all = vec![];
                conj_indices(zz, &mut all);
                let each: Vec<_> = (0..n).map(|j| conj_index(zz, j)).collect();
                assert_eq!(all, each, "{zz:?}");
            }
            for j in 0..n {
                let want = if z[j].im == 0.0 {
                    None
                } else {
                    (0..n).filter(|&k| k != j).min_by(|&a, &b| {
                        (z[a] - z[j].conj())
                            .norm_sqr()
                            .total_cmp(&(z[b] - z[j].conj()).norm_sqr())
                    })
                };
                assert_eq!(conj_index(&z, j), want, "{z:?} {j}");
            }
        }
    }

    /// Two real roots coalescing inside the step (the compliant benchmark's pair at
    /// 0.0093 m/s: its nodes at 0.0085 and 0.0092 m/s, the target 0.0095 m/s): each
    /// root's linear prediction misses by a third of the distance to the next root, so
    /// alone the step is ambiguous; the pair's predicted mean misses by 0.008 1/s and the
    /// step is clear, `+Im` on the curve predicted higher. With another root beside the
    /// pair's mean it is not.
    #[test]
    fn a_coalescence_is_clear_by_the_pairs_mean() {
        let r = |x: f64| C::new(x, 0.0);
        let cur = [r(-4.065), r(-3.455), r(-2.691)];
        let pred = [r(-3.94), r(-3.53), r(-2.82)];
        let raw = [C::new(-3.743, 0.144), C::new(-3.743, -0.144), r(-2.777)];
        let mut sc = Scratch::default();
        // each root alone: curve 1's competitor -2.777 lies within 1 / 0.3 of its miss
        let miss = fold_dist(pred[1], raw[0]);
        assert!(fold_dist(pred[1], raw[2]) < miss / 0.3, "{miss}");
        let step = assign(&mut sc, &cur, &pred, &raw, &[], None);
        assert!(step.clear);
        assert_eq!(step.values, vec![raw[1], raw[0], raw[2]]);
        // a fourth root next to the pair's mean (-3.735)
        let cur4 = [r(-4.065), r(-3.455), r(-2.691), r(-3.2)];
        let pred4 = [r(-3.94), r(-3.53), r(-2.82), r(-3.6)];
        let raw4 = [
            r(-3.77),
            C::new(-3.743, 0.144),
            C::new(-3.743, -0.144),
            r(-2.777),
        ];
        assert!(!assign(&mut sc, &cur4, &pred4, &raw4, &[], None).clear);
    }
}
