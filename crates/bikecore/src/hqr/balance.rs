//! Balancing as LAPACK `dgebal` with job `B` (Parlett & Reinsch 1969; the row and column
//! 2-norms of LAPACK 3.5+, James, Langou & Lowery 2014): permutations that isolate
//! eigenvalues on the diagonal, then a diagonal similarity by powers of 2 (exact, so it
//! changes no eigenvalue by a single rounding) that equalises the norms of the rest.

/// Balancing as LAPACK `dgebal` with job `B`, returning the window `(lo, hi)` (inclusive)
/// that still needs the QR iteration; the eigenvalues outside it are the diagonal entries.
///
/// Permutation: a row whose off-diagonal entries in the active columns are zero is swapped
/// to the bottom of the window, a column whose off-diagonal entries in the active rows are
/// zero to its top. Scaling: row and column `i` of the window are scaled by `1/f` and `f`,
/// `f` the power of 2 nearest `sqrt(r / c)` (`c`, `r` the column and row 2-norms, diagonal
/// included, as dgebal since LAPACK 3.5; dgebal reaches the same `f` by doubling loops),
/// kept only when it reduces `c + r` below 0.95 of the old sum; sweeps repeat until no
/// scaling is kept.
///
/// With `warm` (and no permutation), the scaling starts from `diag(2^warm)` instead of the
/// identity, and the final exponents are written back: along a speed sweep the previous
/// speed's scaling is usually already balanced, so one checking sweep suffices.
pub(super) fn balance<const N: usize>(
    h: &mut [[f64; N]; N],
    warm: Option<&mut [i32; N]>,
) -> (usize, usize) {
    let mut lo = 0;
    let mut hi = N - 1;
    // Rows isolating an eigenvalue, pushed down.
    while let Some(i) = (0..=hi)
        .rev()
        .find(|&i| (0..=hi).all(|j| j == i || h[i][j] == 0.0))
    {
        swap_sym(h, i, hi);
        if hi == 0 {
            if let Some(w) = warm {
                *w = [0; N];
            }
            return (0, 0);
        }
        hi -= 1;
    }
    // Columns isolating an eigenvalue, pushed left (at least one row and column stay).
    while lo < hi {
        let Some(j) = (lo..=hi).find(|&j| (lo..=hi).all(|i| i == j || h[i][j] == 0.0)) else {
            break;
        };
        swap_sym(h, j, lo);
        lo += 1;
    }
    let full = lo == 0 && hi + 1 == N;
    let mut total = [0i32; N];
    if let Some(w) = &warm {
        if full && w.iter().all(|e| e.abs() <= 300) && w.iter().any(|&e| e != 0) {
            // D^-1 A D, exactly (powers of 2, within range).
            let pow2 = |e: i32| f64::from_bits(((e + 1023) as u64) << 52);
            let d: [f64; N] = std::array::from_fn(|j| pow2(w[j]));
            for (row, &ei) in h.iter_mut().zip(w.iter()) {
                let di = pow2(-ei);
                for (x, dj) in row.iter_mut().zip(&d) {
                    *x = (*x * di) * dj;
                }
            }
            total = **w;
        }
    }
    if lo < hi {
        if full {
            scale_window(h, 0, N - 1, &mut total); // constant bounds: the common case
        } else {
            scale_window(h, lo, hi, &mut total);
        }
    }
    if let Some(w) = warm {
        *w = if full { total } else { [0; N] };
    }
    (lo, hi)
}

/// The scaling sweeps of [`balance`] on the window `lo..=hi`.
#[inline(always)]
pub(super) fn scale_window<const N: usize>(
    h: &mut [[f64; N]; N],
    lo: usize,
    hi: usize,
    total: &mut [i32; N],
) {
    // total: exponent of the accumulated scaling of each row, kept within +-1000 (the
    // role of dgebal's sfmin1/sfmax1 guards).
    loop {
        let mut noconv = false;
        for i in lo..=hi {
            let (c2, r2) = if lo == 0 && hi + 1 == N {
                let mut col = [0.0f64; N];
                for j in 0..N {
                    col[j] = h[j][i];
                }
                (dot(&col, &col), dot(&h[i], &h[i]))
            } else {
                let (mut c2, mut r2) = (0.0, 0.0);
                for j in lo..=hi {
                    c2 += h[j][i] * h[j][i];
                    r2 += h[i][j] * h[i][j];
                }
                (c2, r2)
            };
            let c = c2.sqrt();
            let r = r2.sqrt();
            if c == 0.0 || r == 0.0 {
                continue;
            }
            // f = 2^k nearest sqrt(r / c) (dgebal's doubling loops, in one step): with
            // r / c in [2^e, 2^(e+1)), k = ceil(e / 2).
            let e = (((r / c).to_bits() >> 52) & 0x7ff) as i32 - 1023;
            let k = (e + 1).div_euclid(2);
            if k == 0 || (total[i] + k).abs() > 1000 {
                continue;
            }
            let f = f64::from_bits(((k + 1023) as u64) << 52);
            let g = f64::from_bits(((1023 - k) as u64) << 52);
            if c * f + r * g >= 0.95 * (c + r) {
                continue;
            }
            total[i] += k;
            noconv = true;
            for j in lo..=hi {
                h[i][j] *= g;
            }
            for j in lo..=hi {
                h[j][i] *= f;
            }
        }
        if !noconv {
            break;
        }
    }
}

/// Swap rows and columns `i` and `j` (a permutation similarity).
pub(super) fn swap_sym<const N: usize>(h: &mut [[f64; N]; N], i: usize, j: usize) {
    if i != j {
        h.swap(i, j);
        for row in h.iter_mut() {
            row.swap(i, j);
        }
    }
}

/// `a . b` with four interleaved partial sums (so the fixed-length loop vectorises).
#[inline(always)]
pub(super) fn dot<const N: usize>(a: &[f64; N], b: &[f64; N]) -> f64 {
    let mut acc = [0.0f64; 4];
    let full = N / 4 * 4;
    for c in (0..full).step_by(4) {
        for q in 0..4 {
            acc[q] += a[c + q] * b[c + q];
        }
    }
    for j in full..N {
        acc[j - full] += a[j] * b[j];
    }
    (acc[0] + acc[1]) + (acc[2] + acc[3])
}
