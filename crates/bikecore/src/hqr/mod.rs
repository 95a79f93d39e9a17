//! Fast eigenvalues (no eigenvectors) of small dense real nonsymmetric matrices, n <= 12.
//!
//! The kernel behind the extended model's 10x10 and 12x12 state matrices, solved once per
//! speed over thousands of speeds. It is the LAPACK `dgeev` path without eigenvectors,
//! written for fixed sizes on stack arrays (const generic `N`, no allocation; the one
//! `unsafe` is the call into the AVX2 build of the batch path, after checking the CPU,
//! in `batch.rs`):
//!
//! 1. an exact power-of-two prescaling when the entries are near overflow or underflow
//!    (this file, `eigen_core`);
//! 2. balancing as LAPACK `dgebal` (job `B`): permutations that isolate eigenvalues sitting
//!    on the diagonal, then diagonal scaling by powers of 2 (exact) that equalises row and
//!    column 2-norms of the remaining window (Parlett & Reinsch 1969; the norms of LAPACK
//!    3.5+, James, Langou & Lowery 2014) (`balance.rs`);
//! 3. Householder reduction of the window to upper Hessenberg form (Golub & Van Loan,
//!    "Matrix Computations", 4th ed., Alg. 7.4.2; LAPACK `dgehd2`), with fixed-width row
//!    operations that the compiler unrolls and vectorises (`hessenberg.rs`);
//! 4. Francis double-shift QR iteration on the active block only (eigenvalues only), as
//!    LAPACK `dlahqr` with `wantt = wantz = false` (Golub & Van Loan Alg. 7.5.1/7.5.2):
//!    the Ahues & Tisseur deflation criterion, ad hoc exceptional shifts after 10 and 20
//!    iterations without deflation, and an iteration limit of `30 max(10, n)` sweeps per
//!    deflation, beyond which [`BikestabError::Numerical`] is returned (`qr.rs`); each
//!    sweep searches two consecutive small subdiagonals to start the bulge and chases it
//!    with 3x3 reflectors, dlarfg's kept unnormalised (`I - (g u) u^T`) so that the
//!    divisions leave the critical path, each step updating the 4x3 block that feeds the
//!    next reflector in registers first (`sweep.rs`);
//! 5. each converged 2x2 block is brought to standard form as LAPACK `dlanv2`, so a
//!    complex pair is `a +- i b` with exactly equal real parts and exactly negated
//!    imaginary parts, and real eigenvalues have an imaginary part of exactly zero.
//!
//! The result is sorted with [`crate::roots::sort_roots`] (real part ascending, `+im`
//! first within a pair). The algorithm is backward stable: the computed eigenvalues are
//! exact for `A + E` with `||E||` a modest multiple of `eps ||A||`.
//!
//! [`eigenvalues_small_with_shifts`] takes the eigenvalues of a nearby matrix (the previous
//! speed of a sweep) as first shifts: a new bottom window whose last subdiagonals are not
//! yet small starts with the previous eigenvalue nearest its Francis shift instead of the
//! Francis shift itself. [`eigenvalues_sweep`] runs a whole speed sweep of a
//! [`StateSpace`] this way, and also starts each balancing from the previous speed's
//! scaling.
//!
//! [`eigenvalues_batch`] is the batch path (behind
//! `eig::state_space_eigenvalues_batch`, hence `Extended.eigenvalues`), in
//! `batch.rs`: every value is a function of (model, speed) alone, with no warm start, so
//! it is bit-identical for any thread count, split or order of the speeds. It balances
//! once per model and solves the speeds in lockstep groups of four lanes in one 256-bit
//! AVX2 register where the CPU has AVX2 (detected at run time), else pairs in SSE2
//! registers (the lane type of `lanes.rs`). The Hessenberg reduction and the QR iteration
//! run on the group at once, the deflation scan, the shifts and the start-row search
//! lane-wise too (`lockstep.rs`); where the lanes disagree they catch up, finish a sweep
//! lane by lane, or the group splits (`lockstep.rs`, its second half).
//!
//! Invariants: each lane performs exactly the scalar operations of a call with its
//! speed alone (Rust never contracts `a * b + c` into a fused multiply-add, so AVX2
//! changes no bit), which the tests check over calls of 1, 2, 3, 5, 7 and all speeds,
//! reversed and shuffled; and the output of every entry point is sorted and exactly
//! conjugate-closed. Measurements and the variants tried and dropped are in
//! `docs/performance.md` ("Eigenvalue kernels").

mod balance;
mod batch;
mod hessenberg;
mod lanes;
mod lockstep;
mod qr;
mod sweep;
pub mod synthetic;
#[cfg(test)]
mod tests;

pub use batch::{eigenvalues_batch, BALANCE_SPEED};

use crate::error::{BikestabError, Result};
use crate::model::StateSpace;
use crate::roots::sort_roots;
use balance::balance;
use hessenberg::hessenberg;
use num_complex::Complex64;
use qr::francis_qr;

/// Largest order handled by [`eigenvalues_small`].
pub const MAX_N: usize = 12;

/// The unit roundoff of `dlahqr`'s tests (`ulp = eps`, base 2).
const ULP: f64 = f64::EPSILON;
/// A warm shift is used while the last subdiagonals are above `WARM_TOL` of their
/// diagonal neighbours ([`eigenvalues_fixed_with_shifts`]).
const WARM_TOL: f64 = 1e-3;
/// Sweeps per deflation that may take a warm shift.
const WARM_ITS: usize = 1;
/// `dlamch('S')`: the smallest normal number.
const SAFMIN: f64 = f64::MIN_POSITIVE;

/// Eigenvalues of the `N x N` matrix `a` (rows of `a` are rows of the matrix), sorted by
/// [`crate::roots::sort_roots`].
///
/// Balancing (`dgebal`), Householder-Hessenberg reduction and Francis double-shift QR
/// (`dlahqr`, eigenvalues only) on stack arrays; see the module documentation.
///
/// # Errors
/// [`BikestabError::Numerical`] for non-finite entries or when the QR iteration does not
/// converge within `30 max(10, N)` sweeps for one deflation.
pub fn eigenvalues_fixed<const N: usize>(a: &[[f64; N]; N]) -> Result<[Complex64; N]> {
    eigenvalues_fixed_with_shifts(a, &[])
}

/// As [`eigenvalues_fixed`], with the eigenvalues of a nearby matrix as first shifts.
///
/// `shifts` are approximations of the eigenvalues (typically those of the previous speed
/// in a sweep; of a conjugate pair only the member with positive imaginary part is used,
/// non-finite ones are ignored, the order does not matter). Each time a new bottom window
/// starts iterating and its last two subdiagonals are not yet below `1e-3` of their
/// diagonal neighbours (then the Francis shift is already the better one), the unused
/// shift nearest to its Francis shift replaces that shift for one double-shift sweep (a
/// complex shift as the pair `s, conj(s)`, a real one doubled). Good shifts deflate their
/// eigenvalue in fewer sweeps; bad ones cost at most one sweep each, and the result has
/// the same accuracy as without shifts (it may differ from it in the last bits).
///
/// # Errors
/// As [`eigenvalues_fixed`].
pub fn eigenvalues_fixed_with_shifts<const N: usize>(
    a: &[[f64; N]; N],
    shifts: &[Complex64],
) -> Result<[Complex64; N]> {
    let mut h = *a;
    let mut out = [Complex64::new(0.0, 0.0); N];
    eigen_core(&mut h, shifts, None, &mut out)?;
    sort_roots(&mut out);
    Ok(out)
}

/// Eigenvalues of the row-major `n x n` matrix `a`, `n <= 12`, written sorted (by
/// [`crate::roots::sort_roots`]) into `out[..n]`; returns `n`.
///
/// Dispatches to [`eigenvalues_fixed`] with `N = n`, so every size runs the fixed-size
/// kernel (balancing, Householder-Hessenberg, Francis double-shift QR as LAPACK `dlahqr`).
///
/// # Errors
/// [`BikestabError::Shape`] when `n > 12`, `a.len() != n * n` or `out.len() < n`;
/// [`BikestabError::Numerical`] for non-finite entries or a QR iteration that does not
/// converge.
pub fn eigenvalues_small(a: &[f64], n: usize, out: &mut [Complex64]) -> Result<usize> {
    eigenvalues_small_with_shifts(a, n, &[], out)
}

/// As [`eigenvalues_small`], with the eigenvalues of a nearby matrix as first shifts (see
/// [`eigenvalues_fixed_with_shifts`]); `shifts` may have any length (an empty slice gives
/// [`eigenvalues_small`]).
///
/// # Errors
/// As [`eigenvalues_small`].
pub fn eigenvalues_small_with_shifts(
    a: &[f64],
    n: usize,
    shifts: &[Complex64],
    out: &mut [Complex64],
) -> Result<usize> {
    if n > MAX_N || a.len() != n * n || out.len() < n {
        return Err(BikestabError::Shape(format!(
            "eigenvalues_small needs an n x n matrix with n <= {MAX_N} and room for n \
             eigenvalues; got n = {n}, {} entries, output of {}",
            a.len(),
            out.len()
        )));
    }
    macro_rules! dispatch {
        ($($k:literal)*) => {
            match n {
                0 => {}
                $($k => {
                    let mut m = [[0.0; $k]; $k];
                    for (row, src) in m.iter_mut().zip(a.chunks_exact($k)) {
                        row.copy_from_slice(src);
                    }
                    let ev = eigenvalues_fixed_with_shifts::<$k>(&m, shifts)?;
                    out[..$k].copy_from_slice(&ev);
                })*
                _ => unreachable!("n <= MAX_N checked above"),
            }
        };
    }
    dispatch!(1 2 3 4 5 6 7 8 9 10 11 12);
    Ok(n)
}

/// The order and output length a sweep of `n_speeds` speeds of an order-`n` model needs:
/// `n <= MAX_N` and `out_len = n * n_speeds`, else [`BikestabError::Shape`].
fn check_sweep_shape(what: &str, n: usize, n_speeds: usize, out_len: usize) -> Result<()> {
    if n > MAX_N || out_len != n * n_speeds {
        return Err(BikestabError::Shape(format!(
            "{what} needs n <= {MAX_N} and an output of {n_speeds} x {n}; got n = {n}, \
             output of {out_len}"
        )));
    }
    Ok(())
}

/// Eigenvalues of `A(v) = A0 + v A1 + v^2 A2` (`+ A_{-1} / v` with an
/// [`InverseSpeed`](crate::model::InverseSpeed) term) for every speed of `speeds`, in
/// order, written into `out` (`speeds.len() x n`, row-major, each row sorted by
/// [`crate::roots::sort_roots`]); `n = ss.n <= 12`.
///
/// Each matrix is assembled on the stack and solved by the fixed-size kernel
/// ([`eigenvalues_fixed`]). With `warm_start`, the eigenvalues of the previous speed are
/// the first shifts of the next solve ([`eigenvalues_fixed_with_shifts`]) and its
/// balancing starts from the previous speed's scaling, so the result depends on the order
/// of `speeds` within this call (run it on fixed chunks for results independent of the
/// thread count) but agrees with the cold solve to rounding level (1.7e-15 relative to
/// `||A||_F` in the tests).
///
/// # Errors
/// [`BikestabError::Shape`] when `n > 12` or `out` has the wrong length;
/// [`BikestabError::InvalidParameter`] for a speed outside the model's domain
/// ([`StateSpace::check_speeds`]); [`BikestabError::Numerical`] as [`eigenvalues_fixed`].
pub fn eigenvalues_sweep(
    ss: &StateSpace,
    speeds: &[f64],
    warm_start: bool,
    out: &mut [Complex64],
) -> Result<()> {
    let n = ss.n;
    check_sweep_shape("eigenvalues_sweep", n, speeds.len(), out.len())?;
    ss.check_speeds("speeds", speeds)?;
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
                $($k => sweep_fixed::<$k>(ss, speeds, warm_start, out),)*
                _ => unreachable!("n <= MAX_N checked above"),
            }
        };
    }
    dispatch!(1 2 3 4 5 6 7 8 9 10 11 12)
}

fn sweep_fixed<const N: usize>(
    ss: &StateSpace,
    speeds: &[f64],
    warm_start: bool,
    out: &mut [Complex64],
) -> Result<()> {
    let fixed = |m: &[f64]| {
        let mut f = [[0.0; N]; N];
        for (row, src) in f.iter_mut().zip(m.chunks_exact(N)) {
            row.copy_from_slice(src);
        }
        f
    };
    let (a0, a1, a2) = (fixed(&ss.a[0]), fixed(&ss.a[1]), fixed(&ss.a[2]));
    let mut prev: Option<[Complex64; N]> = None;
    let mut scaling = [0i32; N];
    for (&v, slot) in speeds.iter().zip(out.chunks_exact_mut(N)) {
        let mut a = [[0.0; N]; N];
        for i in 0..N {
            for j in 0..N {
                a[i][j] = a0[i][j] + v * (a1[i][j] + v * a2[i][j]);
            }
        }
        if let Some(t) = &ss.inverse {
            for (row, src) in a.iter_mut().zip(t.a.chunks_exact(N)) {
                for (x, am1) in row.iter_mut().zip(src) {
                    *x += am1 / v;
                }
            }
        }
        let shifts: &[Complex64] = match (&prev, warm_start) {
            (Some(p), true) => p,
            _ => &[],
        };
        let mut ev = [Complex64::new(0.0, 0.0); N];
        eigen_core(&mut a, shifts, warm_start.then_some(&mut scaling), &mut ev)?;
        sort_roots(&mut ev);
        slot.copy_from_slice(&ev);
        prev = Some(ev);
    }
    Ok(())
}

/// The whole pipeline on `h` (destroyed), eigenvalues unsorted into `out`. With
/// `scaling`, balancing starts from that diagonal scaling (exponents of 2, e.g. the
/// previous speed's) and returns its own there.
fn eigen_core<const N: usize>(
    h: &mut [[f64; N]; N],
    shifts: &[Complex64],
    scaling: Option<&mut [i32; N]>,
    out: &mut [Complex64; N],
) -> Result<()> {
    if N == 0 {
        return Ok(());
    }
    // Finite check and the largest magnitude in one pass.
    let mut amax = 0.0f64;
    let mut finite = true;
    for row in h.iter() {
        for &x in row {
            finite &= x.is_finite();
            amax = amax.max(x.abs());
        }
    }
    if !finite {
        return Err(BikestabError::Numerical(
            "matrix has non-finite entries".into(),
        ));
    }
    if amax == 0.0 {
        return Ok(()); // out is all zeros already
    }
    // Exact power-of-two prescaling away from overflow and underflow: by 2^-e in two
    // factors, so that subnormal and huge `amax` both work.
    let mut scale = [1.0f64; 2];
    if !(2f64.powi(-100)..=2f64.powi(100)).contains(&amax) {
        let e = amax.log2().round() as i32;
        scale = [2f64.powi(e / 2), 2f64.powi(e - e / 2)];
        let inv = [2f64.powi(-(e / 2)), 2f64.powi(-(e - e / 2))];
        for row in h.iter_mut() {
            for x in row.iter_mut() {
                *x = *x * inv[0] * inv[1];
            }
        }
    }
    let mut warm = [Complex64::new(0.0, 0.0); N];
    let mut n_warm = 0;
    for s in shifts {
        if n_warm < N && s.im >= 0.0 && s.re.is_finite() && s.im.is_finite() {
            warm[n_warm] = *s / scale[0] / scale[1];
            n_warm += 1;
        }
    }
    let (lo, hi) = balance(h, scaling);
    for j in (0..lo).chain(hi + 1..N) {
        out[j] = Complex64::new(h[j][j], 0.0);
    }
    hessenberg(h, lo, hi);
    francis_qr(h, lo, hi, &mut warm[..n_warm], out)?;
    if scale != [1.0, 1.0] {
        for z in out.iter_mut() {
            *z = *z * scale[0] * scale[1];
        }
    }
    Ok(())
}
