//! The batch path [`eigenvalues_batch`]: many speeds of one model, each value a function
//! of (model, speed) alone. The model is balanced once (an exact power-of-2 similarity of
//! `A0, A1, A2`), and the speeds are solved in lockstep groups: four lanes ([`F<4>`](F))
//! in one AVX2 register where the CPU has it (detected at run time; the one `unsafe` of
//! the kernel is that call), else pairs in SSE2 registers, the odd last speed alone (three
//! left over go in one more group of four, the last speed in two lanes).
//! Matrices outside `[2^-100, 2^100]` take the full single-matrix path.

use super::balance::scale_window;
use super::hessenberg::{hessenberg_column, hessenberg_lanes};
use super::lanes::{lane, F};
use super::lockstep::francis_qr_lanes;
use super::lockstep::Regroup;
use super::qr::{francis_qr, Qr};
use super::{check_sweep_shape, eigen_core};
use crate::error::Result;
use crate::model::StateSpace;
use crate::roots::sort_roots;
use num_complex::Complex64;

/// Speed (m/s) at which [`eigenvalues_batch`] balances a model once, for all speeds.
pub const BALANCE_SPEED: f64 = 10.0;

/// Eigenvalues of `A(v) = A0 + v A1 + v^2 A2` for every speed of `speeds`, written into
/// `out` (`speeds.len() x n`, row-major, each row sorted by [`crate::roots::sort_roots`]);
/// `n = ss.n <= 12`. Each row is a function of `(ss, v)` alone: the same bits for any
/// order, split or chunking of `speeds` (no warm start).
///
/// The batch form of [`eigenvalues_fixed`](super::eigenvalues_fixed) for many speeds of one model:
/// 1. balancing once per model instead of once per speed: the power-of-2 scaling `D`
///    that `dgebal` finds for `A(v)` at [`BALANCE_SPEED`] is applied exactly to `A0`,
///    `A1` and `A2` (a similarity, so every `D^-1 A(v) D` has the eigenvalues of `A(v)`),
///    and each speed's assembled matrix goes straight to the Hessenberg reduction;
/// 2. speeds solved in lockstep groups: four at a time in the lanes of one 256-bit AVX2
///    register where the CPU has AVX2 (detected at run time), else pairs in SSE2
///    registers, the odd last speed alone (three left over take one more group of four,
///    the last speed in two of its lanes: a pair and a single matrix cost about 1.5 times
///    a group of four). `A(v)` is assembled with the group's speeds
///    in the lanes, and one packed instruction does each operation of the Hessenberg
///    reduction and of the QR iteration (the bulge chase, and also the deflation scan,
///    the shifts and the start-row search) for all of them, while they need the same
///    sweep; where they disagree, the lanes behind catch up alone, a sweep is finished
///    lane by lane, or the group splits (a quad into pairs, a pair into two matrices
///    whose sweeps are interleaved step by step). Each matrix gets exactly the
///    operations it would get alone.
///
/// A matrix with entries outside `[2^-100, 2^100]` in magnitude takes the full
/// single-matrix path (prescaling and its own balancing). Results agree with
/// [`eigenvalues_fixed`](super::eigenvalues_fixed) to rounding level (the tests: below `1e-13 ||A||_F`).
///
/// # Errors
/// [`BikestabError::Shape`](crate::BikestabError::Shape) when `n > 12` or `out` has the wrong length;
/// [`BikestabError::Numerical`](crate::BikestabError::Numerical) as [`eigenvalues_fixed`](super::eigenvalues_fixed) (non-finite entries, no
/// convergence).
///
/// A model with an `A_{-1} / v` term ([`InverseSpeed`](crate::model::InverseSpeed), no-lag
/// tyres) is solved speed by speed by the cold [`eigenvalues_sweep`](super::eigenvalues_sweep)
/// instead (balancing per speed, no lockstep groups); its speeds must lie in its domain.
pub fn eigenvalues_batch(ss: &StateSpace, speeds: &[f64], out: &mut [Complex64]) -> Result<()> {
    let n = ss.n;
    check_sweep_shape("eigenvalues_batch", n, speeds.len(), out.len())?;
    if ss.inverse.is_some() {
        // A model with a 1/v term (no-lag tyres) takes the cold single-matrix path of
        // `eigenvalues_sweep` (assembly, balancing, Hessenberg, QR per speed): each row
        // is still a function of (model, speed) alone. The lockstep kernel below keeps
        // the quadratic polynomial only, so every other model is solved as before.
        return super::eigenvalues_sweep(ss, speeds, false, out);
    }
    let mapped: Vec<f64>;
    let speeds = if speeds.iter().any(|v| v.abs() < crate::model::TINY_SPEED) {
        mapped = speeds.iter().map(|&v| ss.eigen_speed(v)).collect();
        &mapped[..]
    } else {
        speeds
    };
    macro_rules! dispatch {
        ($($k:literal)*) => {
            match n {
                0 => Ok(()),
                $($k => batch_fixed::<$k>(ss, speeds, out),)*
                _ => unreachable!("n <= MAX_N checked above"),
            }
        };
    }
    dispatch!(1 2 3 4 5 6 7 8 9 10 11 12)
}

/// `[A0, A1, A2]` of `ss` as fixed-size arrays, balanced by the power-of-2 scaling that
/// [`scale_window`] finds for `A(BALANCE_SPEED)` (identity when that matrix is not
/// finite or the exponents leave `[-300, 300]`).
pub(super) fn balanced_model<const N: usize>(ss: &StateSpace) -> [[[f64; N]; N]; 3] {
    let fixed = |m: &[f64]| {
        let mut f = [[0.0; N]; N];
        for (row, src) in f.iter_mut().zip(m.chunks_exact(N)) {
            row.copy_from_slice(src);
        }
        f
    };
    let mut a = [fixed(&ss.a[0]), fixed(&ss.a[1]), fixed(&ss.a[2])];
    let v = BALANCE_SPEED;
    let mut h = [[0.0; N]; N];
    for i in 0..N {
        for j in 0..N {
            h[i][j] = a[0][i][j] + v * (a[1][i][j] + v * a[2][i][j]);
        }
    }
    let mut total = [0i32; N];
    if N >= 2 && h.iter().flatten().all(|x| x.is_finite()) {
        scale_window(&mut h, 0, N - 1, &mut total);
    }
    if total.iter().any(|e| e.abs() > 300) {
        total = [0; N];
    }
    let pow2 = |e: i32| f64::from_bits(((e + 1023) as u64) << 52);
    for m in a.iter_mut() {
        for (row, &ei) in m.iter_mut().zip(&total) {
            for (x, &ej) in row.iter_mut().zip(&total) {
                *x = (*x * pow2(-ei)) * pow2(ej);
            }
        }
    }
    a
}

pub(super) fn batch_fixed<const N: usize>(
    ss: &StateSpace,
    speeds: &[f64],
    out: &mut [Complex64],
) -> Result<()> {
    let a = balanced_model::<N>(ss);
    let (mut speeds, mut out) = (speeds, out);
    let quads = speeds.len() / 4 * 4;
    if quads > 0 {
        if let Some(r) = batch_quads_detected(&a, &speeds[..quads], &mut out[..quads * N]) {
            r?;
            (speeds, out) = (&speeds[quads..], &mut out[quads * N..]);
        }
    }
    if let &[v0, v1, v2] = speeds {
        // Three left: one quad with the last speed twice costs less than a pair and a
        // single matrix (a GK15 panel is 15 speeds); the lanes are independent, so the
        // three rows are the bits they get in any other group.
        let mut four = [Complex64::new(0.0, 0.0); 4 * super::MAX_N];
        if let Some(r) = batch_quads_detected(&a, &[v0, v1, v2, v2], &mut four[..4 * N]) {
            r?;
            out.copy_from_slice(&four[..3 * N]);
            return Ok(());
        }
    }
    let pairs = speeds.len() / 2 * 2;
    batch_lanes::<N, 2>(&a, &speeds[..pairs], &mut out[..pairs * N])?;
    if let (Some(&v), Some(slot)) = (speeds.get(pairs), out.get_mut(pairs * N..)) {
        let mut h = assemble(&a, v);
        let mut e = [Complex64::new(0.0, 0.0); N];
        solve_one(&mut h, &mut e)?;
        sort_roots(&mut e);
        slot.copy_from_slice(&e);
    }
    Ok(())
}

/// `A0 + v (A1 + v A2)` of the balanced model `a`.
#[inline(always)]
pub(super) fn assemble<const N: usize>(a: &[[[f64; N]; N]; 3], v: f64) -> [[f64; N]; N] {
    std::array::from_fn(|i| std::array::from_fn(|j| a[0][i][j] + v * (a[1][i][j] + v * a[2][i][j])))
}

/// [`batch_lanes`] with four lanes, compiled for AVX2 when this CPU has it (`None` when
/// it has not, or on other architectures: the caller then uses pairs). Four `f64` lanes
/// fill a 256-bit register, so one instruction does the work of four matrices; the
/// results are bit-identical to the pair and single paths (Rust never contracts
/// `a * b + c` into a fused multiply-add).
#[allow(unsafe_code)]
pub(super) fn batch_quads_detected<const N: usize>(
    a: &[[[f64; N]; N]; 3],
    speeds: &[f64],
    out: &mut [Complex64],
) -> Option<Result<()>> {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the CPU supports AVX2, checked on the line above.
        return Some(unsafe { batch_quads_avx2(a, speeds, out) });
    }
    let _ = (a, speeds, out);
    None
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
pub(super) fn batch_quads_avx2<const N: usize>(
    a: &[[[f64; N]; N]; 3],
    speeds: &[f64],
    out: &mut [Complex64],
) -> Result<()> {
    batch_lanes::<N, 4>(a, speeds, out)
}

/// The speeds of [`batch_fixed`] (a multiple of `W` of them) in lockstep groups of `W`:
/// `A(v)` assembled lane by lane (the speeds of a group in the lanes of one [`F`]), the
/// Hessenberg reduction ([`hessenberg_lanes`]) and the QR iteration
/// ([`francis_qr_lanes`]) of the group at once. A group with a matrix that is not
/// [`plain`] is solved matrix by matrix ([`solve_one`]).
#[inline(always)]
pub(super) fn batch_lanes<const N: usize, const W: usize>(
    a: &[[[f64; N]; N]; 3],
    speeds: &[f64],
    out: &mut [Complex64],
) -> Result<()>
where
    F<W>: Regroup<N, W>,
{
    // Scratch, reused by every group: the lanes' matrices once a group splits, and the
    // eigenvalues (every slot is written before it is read).
    let mut hs = [[[0.0; N]; N]; W];
    let mut es = [[Complex64::new(0.0, 0.0); N]; W];
    for (vs, slots) in speeds.chunks_exact(W).zip(out.chunks_exact_mut(W * N)) {
        let v = F::<W>(std::array::from_fn(|q| vs[q]));
        let splat = |x: f64| F::<W>([x; W]);
        let mut h: [[F<W>; N]; N] = std::array::from_fn(|i| {
            std::array::from_fn(|j| {
                splat(a[0][i][j]) + v * (splat(a[1][i][j]) + v * splat(a[2][i][j]))
            })
        });
        if plain_lanes(&h) {
            hessenberg_lanes(&mut h);
            for r in francis_qr_lanes(h, Qr::new(0, N - 1, 0), &mut hs, &mut es) {
                r?;
            }
        } else {
            for (q, e) in es.iter_mut().enumerate() {
                solve_one(&mut lane(&h, q), e)?;
            }
        }
        for (e, slot) in es.iter_mut().zip(slots.chunks_exact_mut(N)) {
            sort_roots(e);
            slot.copy_from_slice(e);
        }
    }
    Ok(())
}

/// One matrix of [`batch_fixed`], unsorted: Hessenberg + QR when [`plain`], else the
/// whole pipeline of [`eigen_core`].
pub(super) fn solve_one<const N: usize>(
    h: &mut [[f64; N]; N],
    out: &mut [Complex64; N],
) -> Result<()> {
    if plain(h) {
        for k in 0..(N - 1).saturating_sub(1) {
            hessenberg_column::<f64, N, true>(h, k, 0, N - 1);
        }
        francis_qr(h, 0, N - 1, &mut [], out)
    } else {
        eigen_core(h, &[], None, out)
    }
}

/// Can `h` skip prescaling and balancing? Finite, not zero, entries within
/// `[2^-100, 2^100]` in magnitude (the range where [`eigen_core`] does not prescale).
#[inline(always)]
pub(super) fn plain<const N: usize>(h: &[[f64; N]; N]) -> bool {
    // One running maximum per column (no serial chain across the matrix).
    let mut top = [0u64; N];
    for row in h {
        for (t, &x) in top.iter_mut().zip(row) {
            *t = (*t).max(abs_bits(x));
        }
    }
    plain_bits(top.into_iter().fold(0, u64::max))
}

/// The bits of `|x|`. Non-negative floats order as their bits, and NaN's bits lie above
/// infinity's, so the largest `|x|` bits of a matrix decide [`plain`] ([`plain_bits`]).
#[inline(always)]
pub(super) fn abs_bits(x: f64) -> u64 {
    x.to_bits() & !(1 << 63)
}

/// Are these the bits of a largest `|x|` within `[2^-100, 2^100]`?
#[inline(always)]
pub(super) fn plain_bits(top: u64) -> bool {
    (2f64.powi(-100).to_bits()..=2f64.powi(100).to_bits()).contains(&top)
}

/// [`plain`] for every lane of `h`.
#[inline(always)]
pub(super) fn plain_lanes<const N: usize, const W: usize>(h: &[[F<W>; N]; N]) -> bool {
    // One running maximum per column and lane (no serial chain across the matrix).
    let mut top = [[0u64; W]; N];
    for row in h {
        for (t, x) in top.iter_mut().zip(row) {
            for q in 0..W {
                t[q] = t[q].max(abs_bits(x.0[q]));
            }
        }
    }
    (0..W).all(|q| plain_bits(top.iter().map(|t| t[q]).fold(0, u64::max)))
}
