//! Householder reduction to upper Hessenberg form (Golub & Van Loan, "Matrix
//! Computations", 4th ed., Alg. 7.4.2; LAPACK `dgehd2` with reflectors from `dlarfg`),
//! generic over the arithmetic ([`Real`]) so that one code serves a single matrix and a
//! lockstep group of lanes ([`F`]). Invariant: a lane of a group gets exactly the
//! operations of [`hessenberg_column`] with exact column bounds on its matrix alone.

use super::lanes::{lane, merge, Real, F};

/// Householder reduction of the window `lo..=hi` to upper Hessenberg form (Golub & Van
/// Loan Alg. 7.4.2, LAPACK `dgehd2` with reflectors from `dlarfg`). Entries below the
/// subdiagonal are set to zero.
///
/// For speed every row operation runs over the full fixed width `N` with the reflector
/// zero-padded (fixed-length loops unroll and vectorise): outside the window this only
/// touches the coupling blocks of the block-triangular balanced matrix (or adds exact
/// zeros), which do not affect the eigenvalues.
#[inline(always)]
pub(super) fn hessenberg<const N: usize>(h: &mut [[f64; N]; N], lo: usize, hi: usize) {
    if lo == 0 && hi + 1 == N {
        hessenberg_window(h, 0, N - 1); // constant bounds: the common, unpermuted case
    } else {
        hessenberg_window(h, lo, hi);
    }
}

#[inline(always)]
pub(super) fn hessenberg_window<const N: usize>(h: &mut [[f64; N]; N], lo: usize, hi: usize) {
    for k in lo..hi.saturating_sub(1) {
        hessenberg_column::<f64, N, false>(h, k, lo, hi);
    }
}

/// The Hessenberg reduction of `W` independent matrices (full windows) in lockstep,
/// lane-interleaved ([`F`]); a column where some but not all lanes' reflectors are the
/// identity is done on each matrix alone. Each lane gets exactly the operations of
/// [`hessenberg_column`] with exact column bounds on its matrix (as [`solve_one`](super::batch::solve_one)).
#[inline(always)]
pub(super) fn hessenberg_lanes<const N: usize, const W: usize>(h: &mut [[F<W>; N]; N]) {
    for k in 0..(N - 1).saturating_sub(1) {
        if !hessenberg_column::<F<W>, N, true>(h, k, 0, N - 1) {
            let mut alone: [[[f64; N]; N]; W] = std::array::from_fn(|q| lane(h, q));
            for a in alone.iter_mut() {
                hessenberg_column::<f64, N, true>(a, k, 0, N - 1);
            }
            *h = merge(std::array::from_fn(|q| &alone[q]));
        }
    }
}

/// Step `k` of [`hessenberg_window`]: the reflector that zeroes column `k` below the
/// subdiagonal, applied from both sides. The row operations start at column `k + 1`
/// with `EXACT` (where the reflector is not zero: for lanes, where every element is
/// already a vector), else at the 4-aligned column below it (so that `f64` rows
/// vectorise); the two differ in the order of the partial sums, so each path is used
/// consistently (`EXACT` by the batch path, lanes and single).
#[inline(always)]
pub(super) fn hessenberg_column<T: Real, const N: usize, const EXACT: bool>(
    h: &mut [[T; N]; N],
    k: usize,
    lo: usize,
    hi: usize,
) -> bool {
    let alpha = h[k + 1][k];
    let mut xnorm2 = T::ZERO;
    for row in &h[k + 2..=hi] {
        xnorm2 += row[k] * row[k];
    }
    let Ok(zero) = xnorm2.is_zero() else {
        return false; // the lanes of a group disagree; nothing changed
    };
    if zero {
        // H = I; entries whose squares underflow are below eps ||A|| and dropped.
        for row in &mut h[k + 2..=hi] {
            row[k] = T::ZERO;
        }
        return true;
    }
    let beta = -(alpha * alpha + xnorm2).sqrt().copysign(alpha);
    let tau = (beta - alpha) / beta;
    let sc = T::ONE / (alpha - beta);
    let mut v = [T::ZERO; N];
    v[k + 1] = T::ONE;
    for (vi, row) in v[k + 2..=hi].iter_mut().zip(&h[k + 2..=hi]) {
        *vi = row[k] * sc;
    }
    // Left: H <- H - v (tau v^T H) on rows k+1..=hi, columns from the 4-aligned
    // chunk holding k+1 on (to its left the rows are zero or column k, set below).
    let c0 = if EXACT { k + 1 } else { (k + 1) / 4 * 4 };
    let mut w = [T::ZERO; N];
    for (&vi, row) in v[k + 1..=hi].iter().zip(&h[k + 1..=hi]) {
        axpy_from(&mut w, -vi, row, c0);
    }
    for wj in w.iter_mut() {
        *wj *= tau;
    }
    for (&vi, row) in v[k + 1..=hi].iter().zip(&mut h[k + 1..=hi]) {
        axpy_from(row, vi, &w, c0);
    }
    // Right: H <- H - (tau H v) v^T on rows lo..=hi (v is zero left of k+1).
    for row in &mut h[lo..=hi] {
        let ts = tau * dot_from(row, &v, c0);
        axpy_from(row, ts, &v, c0);
    }
    h[k + 1][k] = beta;
    for row in &mut h[k + 2..=hi] {
        row[k] = T::ZERO;
    }
    true
}

/// `y[j] -= a x[j]` for `j >= c0`, in chunks of four.
#[inline(always)]
pub(super) fn axpy_from<T: Real, const N: usize>(y: &mut [T; N], a: T, x: &[T; N], c0: usize) {
    let mut yc = y[c0..].chunks_exact_mut(4);
    let mut xc = x[c0..].chunks_exact(4);
    for (yy, xx) in (&mut yc).zip(&mut xc) {
        for q in 0..4 {
            yy[q] -= a * xx[q];
        }
    }
    for (yy, xx) in yc.into_remainder().iter_mut().zip(xc.remainder()) {
        *yy -= a * *xx;
    }
}

/// `sum_{j >= c0} a[j] b[j]` with four partial sums (column `c0 + 4 r + q` in sum `q`).
#[inline(always)]
pub(super) fn dot_from<T: Real, const N: usize>(a: &[T; N], b: &[T; N], c0: usize) -> T {
    let mut acc = [T::ZERO; 4];
    let mut ac = a[c0..].chunks_exact(4);
    let mut bc = b[c0..].chunks_exact(4);
    for (aa, bb) in (&mut ac).zip(&mut bc) {
        for q in 0..4 {
            acc[q] += aa[q] * bb[q];
        }
    }
    for (q, (aa, bb)) in ac.remainder().iter().zip(bc.remainder()).enumerate() {
        acc[q] += *aa * *bb;
    }
    (acc[0] + acc[1]) + (acc[2] + acc[3])
}
