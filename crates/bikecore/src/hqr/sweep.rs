//! One Francis double-shift sweep (`dlahqr`'s loops 50-130, eigenvalues only): the
//! start row from two consecutive small subdiagonals, the first column of
//! `(H - s1)(H - s2)`, and the bulge chase by 3x3 (last 2x2) Householder reflectors.
//! [`chase_step`] is generic over [`Real`], so a lockstep group of lanes runs the same
//! code with one packed instruction per operation.
//!
//! The reflectors are `dlarfg`'s in the unnormalised form `I - (g u) u^T`, so the
//! divisions run beside the products instead of before them, and within a step the 4x3
//! block that feeds the next reflector is updated first, in registers: both shorten the
//! step-to-step dependency chain of the chase.

use super::lanes::{MatView, Real};
use super::ULP;

/// One double-shift sweep on the active block `l..=i` (`i >= l + 2`) with the shifts
/// `[rt1r, rt1i, rt2r, rt2i]`: find the start row `m` from two consecutive small
/// subdiagonals, then chase the bulge with 3x3 (last 2x2) Householder reflectors
/// (`dlahqr`'s loops 50-130, eigenvalues only).
///
/// Within a step the entries the next reflector needs (column `k`, rows `k+1..=k+3`) are
/// updated first, so the long dependency chain of the chase (reflector, update, next
/// reflector) is not queued behind the bulk of the row updates.
#[inline(always)]
pub(super) fn francis_sweep<const N: usize>(
    h: &mut [[f64; N]; N],
    l: usize,
    i: usize,
    rt: [f64; 4],
) {
    let m = start_row(h, l, i, rt);
    let mut carry = Some(start_vector(h, m, rt));
    for k in m..i {
        let vin = carry.unwrap_or_else(|| column_vector(h, k, i));
        carry = chase_step(h, l, m, k, i, vin).carry();
    }
}

/// The start row `m` of a sweep on the block `l..=i`: the lowest `m` where two
/// consecutive subdiagonals are small enough for the bulge to start there (dlahqr's
/// loop 50).
#[inline(always)]
pub(super) fn start_row<const N: usize, M: MatView<N>>(
    h: &M,
    l: usize,
    i: usize,
    rt: [f64; 4],
) -> usize {
    // The test is homogeneous in v, so it runs on the unscaled first column (no
    // divisions); only the chosen start is computed with dlahqr's scaling. Where the
    // unscaled products could have underflowed, the scaled form decides.
    let [rt1r, rt1i, rt2r, rt2i] = rt;
    let mut m = i - 2;
    while m > l {
        let (hmm, h21, h11) = (h.at(m, m), h.at(m + 1, m), h.at(m + 1, m + 1));
        let mut v = [
            h21 * h.at(m, m + 1) + (hmm - rt1r) * (hmm - rt2r) - rt1i * rt2i,
            h21 * (hmm + h11 - rt1r - rt2r),
            h21 * h.at(m + 2, m + 1),
        ];
        if v[0].abs().max(v[1].abs()).max(v[2].abs()) < 2f64.powi(-600) {
            v = start_vector(h, m, rt);
        }
        let h00 = h.at(m, m - 1).abs() * (v[1].abs() + v[2].abs());
        let h01 = ULP * v[0].abs() * (h.at(m - 1, m - 1).abs() + hmm.abs() + h11.abs());
        if h00 <= h01 {
            break;
        }
        m -= 1;
    }
    m
}

/// First column of `(H - s1)(H - s2)` at rows `m..m+3` (dlahqr's loop 50), scaled to
/// unit 1-norm.
#[inline(always)]
pub(super) fn start_vector<const N: usize, M: MatView<N>>(
    h: &M,
    m: usize,
    rt: [f64; 4],
) -> [f64; 3] {
    let [rt1r, rt1i, rt2r, rt2i] = rt;
    let h21s = h.at(m + 1, m);
    let s = (h.at(m, m) - rt2r).abs() + rt2i.abs() + h21s.abs();
    let h21s = h21s / s;
    let v0 =
        h21s * h.at(m, m + 1) + (h.at(m, m) - rt1r) * ((h.at(m, m) - rt2r) / s) - rt1i * (rt2i / s);
    let v1 = h21s * (h.at(m, m) + h.at(m + 1, m + 1) - rt1r - rt2r);
    let v2 = h21s * h.at(m + 2, m + 1);
    let s = v0.abs() + v1.abs() + v2.abs();
    [v0 / s, v1 / s, v2 / s]
}

/// Column `k - 1`, rows `k..=k+2` (only two rows at the bottom): a reflector's input.
#[inline(always)]
pub(super) fn column_vector<T: Real, const N: usize>(
    h: &[[T; N]; N],
    k: usize,
    i: usize,
) -> [T; 3] {
    [
        h[k][k - 1],
        h[k + 1][k - 1],
        if k + 2 <= i { h[k + 2][k - 1] } else { T::ZERO },
    ]
}

/// What a [`chase_step`] leaves for the next step.
pub(super) enum Step<T> {
    /// The next reflector's input, already in registers.
    Next([T; 3]),
    /// The next step reads its input from the matrix (or this was the last step).
    Last,
    /// The lanes of an [`F`](super::lanes::F) group need different branches; nothing was changed.
    Mixed,
}

impl<T> Step<T> {
    #[inline(always)]
    pub(super) fn carry(self) -> Option<[T; 3]> {
        match self {
            Step::Next(v) => Some(v),
            _ => None,
        }
    }
}

/// One step `k` of the bulge chase of a sweep started at row `m` on the block `l..=i`,
/// with reflector input `v`; returns the next step's input when it is already in
/// registers.
#[inline(always)]
pub(super) fn chase_step<T: Real, const N: usize>(
    h: &mut [[T; N]; N],
    l: usize,
    m: usize,
    k: usize,
    i: usize,
    v: [T; 3],
) -> Step<T> {
    if i >= N || l > m || m > k || k >= i {
        return Step::Last; // never taken (l <= m <= k < i < N); lets the bounds checks go
    }
    let nr3 = k + 2 <= i;
    // The reflector of dlarfg, P = I - tau w w^T (w = (1, x / (alpha - beta))), kept in
    // the unnormalised form P = I - (g u) u^T, u = (alpha - beta, x), g = 1 / (beta (beta -
    // alpha)): the divisions then run beside the products u . column instead of before
    // them, which shortens the step-to-step dependency chain of the chase.
    let alpha = v[0];
    let xnorm2 = v[1] * v[1] + v[2] * v[2];
    let Ok(zero) = xnorm2.is_zero() else {
        return Step::Mixed;
    };
    if zero {
        // P = I; the bulge entries are already zero.
        if k > m {
            h[k + 1][k - 1] = T::ZERO;
            if nr3 {
                h[k + 2][k - 1] = T::ZERO;
            }
        }
        return Step::Last;
    }
    let beta = -(alpha * alpha + xnorm2).sqrt().copysign(alpha);
    let (u0, u1, u2) = (alpha - beta, v[1], v[2]);
    // g u = (-1/beta, (x / (beta - alpha)) / beta): every factor at most 1/|beta| in
    // size, so nothing overflows where dlarfg's form does not.
    let (rb, rd) = (T::ONE / beta, T::ONE / (beta - alpha));
    let (w0, w1, w2) = (-rb, (u1 * rd) * rb, (u2 * rd) * rb);
    if k > m {
        h[k][k - 1] = beta;
        h[k + 1][k - 1] = T::ZERO;
        if nr3 {
            h[k + 2][k - 1] = T::ZERO;
        }
    } else if m > l {
        h[k][k - 1] *= T::ONE - w0 * u0;
    }
    if nr3 {
        // The 4x3 block rows k..=k+3, columns k..=k+2 in registers: left reflector
        // on rows k..=k+2, then right reflector on all four rows. Its first column
        // (rows k+1..=k+3) is the next reflector's input and stays in registers.
        let has4 = k + 3 <= i;
        let mut b = [[T::ZERO; 3]; 4];
        for r in 0..3 {
            b[r] = [h[k + r][k], h[k + r][k + 1], h[k + r][k + 2]];
        }
        if has4 {
            b[3] = [h[k + 3][k], h[k + 3][k + 1], h[k + 3][k + 2]];
        }
        for j in 0..3 {
            let sum = u0 * b[0][j] + u1 * b[1][j] + u2 * b[2][j];
            b[0][j] -= sum * w0;
            b[1][j] -= sum * w1;
            b[2][j] -= sum * w2;
        }
        for row in b.iter_mut() {
            let sum = u0 * row[0] + u1 * row[1] + u2 * row[2];
            row[0] -= sum * w0;
            row[1] -= sum * w1;
            row[2] -= sum * w2;
        }
        let next = Step::Next([b[1][0], b[2][0], b[3][0]]);
        for r in 0..3 {
            h[k + r][k..k + 3].copy_from_slice(&b[r]);
        }
        if has4 {
            h[k + 3][k..k + 3].copy_from_slice(&b[3]);
        }
        // The rest of the left reflector (columns k+3..=i) and of the right one
        // (rows l..k).
        let (top, rest) = h.split_at_mut(k + 1);
        let (mid, low) = rest.split_at_mut(1);
        let (r0, r1, r2) = (&mut top[k], &mut mid[0], &mut low[0]);
        let cols = k + 3..i + 1;
        for ((x0, x1), x2) in r0[cols.clone()]
            .iter_mut()
            .zip(&mut r1[cols.clone()])
            .zip(&mut r2[cols])
        {
            let sum = u0 * *x0 + u1 * *x1 + u2 * *x2;
            *x0 -= sum * w0;
            *x1 -= sum * w1;
            *x2 -= sum * w2;
        }
        for row in &mut top[l..k] {
            let sum = u0 * row[k] + u1 * row[k + 1] + u2 * row[k + 2];
            row[k] -= sum * w0;
            row[k + 1] -= sum * w1;
            row[k + 2] -= sum * w2;
        }
        next
    } else {
        for j in k..=i {
            let sum = u0 * h[k][j] + u1 * h[k + 1][j];
            h[k][j] -= sum * w0;
            h[k + 1][j] -= sum * w1;
        }
        for row in h[l..=i].iter_mut() {
            let sum = u0 * row[k] + u1 * row[k + 1];
            row[k] -= sum * w0;
            row[k + 1] -= sum * w1;
        }
        Step::Last
    }
}
