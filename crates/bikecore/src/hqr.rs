//! Fast eigenvalues (no eigenvectors) of small dense real nonsymmetric matrices, n <= 12.
//!
//! The kernel behind the extended model's 10x10 and 12x12 state matrices, solved once per
//! speed over thousands of speeds. It is the LAPACK `dgeev` path without eigenvectors,
//! written for fixed sizes on stack arrays (const generic `N`, no allocation; the one
//! `unsafe` is the call into the AVX2 build of the batch path, after checking the CPU):
//!
//! 1. an exact power-of-two prescaling when the entries are near overflow or underflow;
//! 2. balancing as LAPACK `dgebal` (job `B`): permutations that isolate eigenvalues sitting
//!    on the diagonal, then diagonal scaling by powers of 2 (exact) that equalises row and
//!    column 2-norms of the remaining window (Parlett & Reinsch 1969; the norms of LAPACK
//!    3.5+, James, Langou & Lowery 2014);
//! 3. Householder reduction of the window to upper Hessenberg form (Golub & Van Loan,
//!    "Matrix Computations", 4th ed., Alg. 7.4.2; LAPACK `dgehd2`), with fixed-width row
//!    operations that the compiler unrolls and vectorises;
//! 4. Francis double-shift QR iteration on the active block only (eigenvalues only), as
//!    LAPACK `dlahqr` with `wantt = wantz = false` (Golub & Van Loan Alg. 7.5.1/7.5.2):
//!    the Ahues & Tisseur deflation criterion, the search for two consecutive small
//!    subdiagonals to start the bulge, ad hoc exceptional shifts after 10 and 20
//!    iterations without deflation, and an iteration limit of `30 max(10, n)` sweeps per
//!    deflation, beyond which [`BikestabError::Numerical`] is returned. The 3x3
//!    reflectors are dlarfg's, kept unnormalised (`I - (g u) u^T`) so that the divisions
//!    leave the critical path of the bulge chase, and each step updates the 4x3 block that
//!    feeds the next reflector in registers first;
//! 5. each converged 2x2 block is brought to standard form as LAPACK `dlanv2`, so a
//!    complex pair is `a +- i b` with exactly equal real parts and exactly negated
//!    imaginary parts, and real eigenvalues have an imaginary part of exactly zero.
//!
//! The result is sorted with [`crate::eig::sort_roots`] (real part ascending, `+im` first
//! within a pair). The algorithm is backward stable: the computed eigenvalues are exact
//! for `A + E` with `||E||` a modest multiple of `eps ||A||`.
//!
//! [`eigenvalues_small_with_shifts`] takes the eigenvalues of a nearby matrix (the previous
//! speed of a sweep) as first shifts: a new bottom window whose last subdiagonals are not
//! yet small starts with the previous eigenvalue nearest its Francis shift instead of the
//! Francis shift itself. On the extended-model sweep of `benches/hqr.rs` (1000 speeds,
//! 5..25 m/s) this cuts the double-shift sweeps from 15.1 to 13.4 per 12x12 matrix.
//! [`eigenvalues_sweep`] runs a whole speed sweep of a [`StateSpace`] this way, and also
//! starts each balancing from the previous speed's scaling (one checking sweep instead
//! of two or three).
//!
//! [`eigenvalues_batch`] is the batch path (behind
//! [`crate::eig::state_space_eigenvalues_batch`], hence `Extended.eigenvalues`): every
//! value is a function of (model, speed) alone, with no warm start, so it is bit-identical
//! for any thread count, split or order of the speeds. It balances once per model (the
//! `dgebal` scaling of `A(10 m/s)` applied exactly to `A0, A1, A2`), and solves the speeds
//! in lockstep groups (`F`: four `f64` lanes in one 256-bit AVX2 register where the CPU
//! has AVX2, detected at run time; else pairs in SSE2 registers): `A(v)` is assembled with
//! the group's speeds in the lanes, and one packed instruction does each operation of
//! the Hessenberg reduction and of the QR iteration for all of them. While the lanes
//! agree, one iteration state serves the group and the deflation scan, the shifts and the
//! start-row search run lane-wise too (on one lane at a time they cost as much as the
//! bulge chase). Where they disagree: a lane that has deflated less sweeps alone (up to
//! `CATCH_UP` sweeps) until all plan the same sweep; a sweep whose start rows or
//! reflector kinds differ is finished lane by lane and the group goes on together; only
//! then does a group split (quad into pairs into interleaved singles, `Regroup`). Each
//! lane performs exactly the scalar operations of a call with its speed alone (Rust never
//! contracts to fused multiply-adds, so AVX2 changes no bit), which the tests check over
//! calls of 1, 2, 3, 5, 7 and all speeds, reversed and shuffled.
//!
//! Measured on the 2-core machine, one thread, the real extended model over 1000 speeds
//! (5..25 m/s): 2.7 us per 12x12 (`HQR_BEST_OF=1 cargo bench -p bikecore --bench hqr`),
//! 32.5k instructions per matrix under callgrind; through Python
//! (`benches/hqr_numpy.py`, assembly and call included) 2.86-2.92 us against 15.4-15.7 us
//! for `numpy.linalg.eigvals` on the same stack, 5.3-5.5x (10x10: 2.03 against 11.5 us,
//! 5.5-5.7x), four runs. The steps there: the pair path alone was 4.4 us; four lanes with
//! the control still lane by lane 4.2 us; with lane-wise control 3.0 us; re-synchronising
//! instead of splitting 2.85 us; `align(32)` lanes 2.72 us (with 8-byte alignment the
//! vectors straddled cache lines depending on where the stack began, so runs were
//! bimodal, 2.7 or 3.3-4.4 us). Tried and dropped: eight lanes (AVX-512, or two AVX2
//! registers: 3.6-3.7 us, register pressure and more splits), and lanes that sit a sweep
//! out with their matrices restored afterwards (more instructions than it saved). The
//! rest is the QR iteration itself (about 14.5 double-shift sweeps per 12x12) and the
//! Hessenberg reduction (0.48 us, at its flop count). A fixed permutation of the
//! extended model's states before the Hessenberg reduction (simulated on its sparsity
//! pattern) would save at most 28% of the reduction's flops because of fill-in, and was
//! not implemented.
//!
//! Where the time goes in the single-matrix path (12x12, one core of the 2-core machine,
//! `timing_probe` test, measured before the batch path existed):
//! balancing 0.6 us, Hessenberg 0.9 us, QR 4.4 us (15 sweeps; one full 12x12 sweep
//! alone 0.37 us, about 100 cycles per bulge step). Each step needs a square root and
//! two divisions and feeds the next, so wider SIMD hardly helps (`-C target-cpu=native`,
//! AVX-512 + FMA: 5.5 instead of 5.9 us). A second bulge (shifts from the 2x2 block above
//! the trailing one) chased 3, 4 or 5 rows behind the first took 12.4 instead of 15.1
//! sweeps but was 25% slower overall, so it was dropped.

use crate::error::{BikestabError, Result};
use crate::model::StateSpace;
use num_complex::Complex64;

/// Largest order handled by [`eigenvalues_small`].
pub const MAX_N: usize = 12;

const ULP: f64 = f64::EPSILON;
const WARM_TOL: f64 = 1e-3;
const WARM_ITS: usize = 1;
const SAFMIN: f64 = f64::MIN_POSITIVE;

/// Eigenvalues of the `N x N` matrix `a` (rows of `a` are rows of the matrix), sorted by
/// [`crate::eig::sort_roots`].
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
    crate::eig::sort_roots(&mut out);
    Ok(out)
}

/// Eigenvalues of the row-major `n x n` matrix `a`, `n <= 12`, written sorted (by
/// [`crate::eig::sort_roots`]) into `out[..n]`; returns `n`.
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

/// Eigenvalues of `A(v) = A0 + v A1 + v^2 A2` for every speed of `speeds`, in order,
/// written into `out` (`speeds.len() x n`, row-major, each row sorted by
/// [`crate::eig::sort_roots`]); `n = ss.n <= 12`.
///
/// Each matrix is assembled on the stack and solved by the fixed-size kernel
/// ([`eigenvalues_fixed`]). With `warm_start`, the eigenvalues of the previous speed are
/// the first shifts of the next solve ([`eigenvalues_fixed_with_shifts`]) and its
/// balancing starts from the previous speed's scaling, so the result depends on the order
/// of `speeds` within this call (run it on fixed chunks for results independent of the
/// thread count) but agrees with the cold solve to rounding level (1.7e-15 relative to
/// `||A||_F` in the tests). On the bench sweep: 5.0 us per 12x12 warm, 5.9 us cold.
///
/// # Errors
/// [`BikestabError::Shape`] when `n > 12` or `out` has the wrong length;
/// [`BikestabError::Numerical`] as [`eigenvalues_fixed`].
pub fn eigenvalues_sweep(
    ss: &StateSpace,
    speeds: &[f64],
    warm_start: bool,
    out: &mut [Complex64],
) -> Result<()> {
    let n = ss.n;
    check_sweep_shape("eigenvalues_sweep", n, speeds.len(), out.len())?;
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
        let shifts: &[Complex64] = match (&prev, warm_start) {
            (Some(p), true) => p,
            _ => &[],
        };
        let mut ev = [Complex64::new(0.0, 0.0); N];
        eigen_core(&mut a, shifts, warm_start.then_some(&mut scaling), &mut ev)?;
        crate::eig::sort_roots(&mut ev);
        slot.copy_from_slice(&ev);
        prev = Some(ev);
    }
    Ok(())
}

/// Speed (m/s) at which [`eigenvalues_batch`] balances a model once, for all speeds.
pub const BALANCE_SPEED: f64 = 10.0;

/// Eigenvalues of `A(v) = A0 + v A1 + v^2 A2` for every speed of `speeds`, written into
/// `out` (`speeds.len() x n`, row-major, each row sorted by [`crate::eig::sort_roots`]);
/// `n = ss.n <= 12`. Each row is a function of `(ss, v)` alone: the same bits for any
/// order, split or chunking of `speeds` (no warm start).
///
/// The batch form of [`eigenvalues_fixed`] for many speeds of one model:
/// 1. balancing once per model instead of once per speed: the power-of-2 scaling `D`
///    that `dgebal` finds for `A(v)` at [`BALANCE_SPEED`] is applied exactly to `A0`,
///    `A1` and `A2` (a similarity, so every `D^-1 A(v) D` has the eigenvalues of `A(v)`),
///    and each speed's assembled matrix goes straight to the Hessenberg reduction;
/// 2. speeds solved two at a time in lockstep: the two matrices interleaved lane by lane,
///    so each packed instruction of the Hessenberg reduction and of the Francis bulge
///    chase works on both, while they need the same sweep (same active block and start
///    row); from the first difference on, each continues alone, its sweeps interleaved
///    step by step with the other's (two independent dependency chains). Each matrix
///    gets exactly the operations it would get alone.
///
/// A matrix with entries outside `[2^-100, 2^100]` in magnitude takes the full
/// single-matrix path (prescaling and its own balancing). Results agree with
/// [`eigenvalues_fixed`] to rounding level (the tests: below `1e-13 ||A||_F`).
///
/// # Errors
/// [`BikestabError::Shape`] when `n > 12` or `out` has the wrong length;
/// [`BikestabError::Numerical`] as [`eigenvalues_fixed`] (non-finite entries, no
/// convergence).
pub fn eigenvalues_batch(ss: &StateSpace, speeds: &[f64], out: &mut [Complex64]) -> Result<()> {
    let n = ss.n;
    check_sweep_shape("eigenvalues_batch", n, speeds.len(), out.len())?;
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
fn balanced_model<const N: usize>(ss: &StateSpace) -> [[[f64; N]; N]; 3] {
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

/// Can `h` skip prescaling and balancing? Finite, not zero, entries within
/// `[2^-100, 2^100]` in magnitude (the range where [`eigen_core`] does not prescale).
#[inline(always)]
fn plain<const N: usize>(h: &[[f64; N]; N]) -> bool {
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
fn abs_bits(x: f64) -> u64 {
    x.to_bits() & !(1 << 63)
}

/// Are these the bits of a largest `|x|` within `[2^-100, 2^100]`?
#[inline(always)]
fn plain_bits(top: u64) -> bool {
    (2f64.powi(-100).to_bits()..=2f64.powi(100).to_bits()).contains(&top)
}

/// [`plain`] for every lane of `h`.
#[inline(always)]
fn plain_lanes<const N: usize, const W: usize>(h: &[[F<W>; N]; N]) -> bool {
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

fn batch_fixed<const N: usize>(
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
    let pairs = speeds.len() / 2 * 2;
    batch_lanes::<N, 2>(&a, &speeds[..pairs], &mut out[..pairs * N])?;
    if let (Some(&v), Some(slot)) = (speeds.get(pairs), out.get_mut(pairs * N..)) {
        let mut h = assemble(&a, v);
        let mut e = [Complex64::new(0.0, 0.0); N];
        solve_one(&mut h, &mut e)?;
        crate::eig::sort_roots(&mut e);
        slot.copy_from_slice(&e);
    }
    Ok(())
}

/// `A0 + v (A1 + v A2)` of the balanced model `a`.
#[inline(always)]
fn assemble<const N: usize>(a: &[[[f64; N]; N]; 3], v: f64) -> [[f64; N]; N] {
    std::array::from_fn(|i| std::array::from_fn(|j| a[0][i][j] + v * (a[1][i][j] + v * a[2][i][j])))
}

/// [`batch_lanes`] with four lanes, compiled for AVX2 when this CPU has it (`None` when
/// it has not, or on other architectures: the caller then uses pairs). Four `f64` lanes
/// fill a 256-bit register, so one instruction does the work of four matrices; the
/// results are bit-identical to the pair and single paths (Rust never contracts
/// `a * b + c` into a fused multiply-add).
#[allow(unsafe_code)]
fn batch_quads_detected<const N: usize>(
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
fn batch_quads_avx2<const N: usize>(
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
fn batch_lanes<const N: usize, const W: usize>(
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
            crate::eig::sort_roots(e);
            slot.copy_from_slice(e);
        }
    }
    Ok(())
}

/// One matrix of [`batch_fixed`], unsorted: Hessenberg + QR when [`plain`], else the
/// whole pipeline of [`eigen_core`].
fn solve_one<const N: usize>(h: &mut [[f64; N]; N], out: &mut [Complex64; N]) -> Result<()> {
    if plain(h) {
        for k in 0..(N - 1).saturating_sub(1) {
            hessenberg_column::<f64, N, true>(h, k, 0, N - 1);
        }
        francis_qr(h, 0, N - 1, &mut [], out)
    } else {
        eigen_core(h, &[], None, out)
    }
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
fn balance<const N: usize>(h: &mut [[f64; N]; N], warm: Option<&mut [i32; N]>) -> (usize, usize) {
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
fn scale_window<const N: usize>(h: &mut [[f64; N]; N], lo: usize, hi: usize, total: &mut [i32; N]) {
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
fn swap_sym<const N: usize>(h: &mut [[f64; N]; N], i: usize, j: usize) {
    if i != j {
        h.swap(i, j);
        for row in h.iter_mut() {
            row.swap(i, j);
        }
    }
}

/// Householder reduction of the window `lo..=hi` to upper Hessenberg form (Golub & Van
/// Loan Alg. 7.4.2, LAPACK `dgehd2` with reflectors from `dlarfg`). Entries below the
/// subdiagonal are set to zero.
///
/// For speed every row operation runs over the full fixed width `N` with the reflector
/// zero-padded (fixed-length loops unroll and vectorise): outside the window this only
/// touches the coupling blocks of the block-triangular balanced matrix (or adds exact
/// zeros), which do not affect the eigenvalues.
#[inline(always)]
fn hessenberg<const N: usize>(h: &mut [[f64; N]; N], lo: usize, hi: usize) {
    if lo == 0 && hi + 1 == N {
        hessenberg_window(h, 0, N - 1); // constant bounds: the common, unpermuted case
    } else {
        hessenberg_window(h, lo, hi);
    }
}

#[inline(always)]
fn hessenberg_window<const N: usize>(h: &mut [[f64; N]; N], lo: usize, hi: usize) {
    for k in lo..hi.saturating_sub(1) {
        hessenberg_column::<f64, N, false>(h, k, lo, hi);
    }
}

/// The Hessenberg reduction of `W` independent matrices (full windows) in lockstep,
/// lane-interleaved ([`F`]); a column where some but not all lanes' reflectors are the
/// identity is done on each matrix alone. Each lane gets exactly the operations of
/// [`hessenberg_column`] with exact column bounds on its matrix (as [`solve_one`]).
#[inline(always)]
fn hessenberg_lanes<const N: usize, const W: usize>(h: &mut [[F<W>; N]; N]) {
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
fn hessenberg_column<T: Real, const N: usize, const EXACT: bool>(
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
        return false; // lanes of a pair disagree; nothing changed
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
fn axpy_from<T: Real, const N: usize>(y: &mut [T; N], a: T, x: &[T; N], c0: usize) {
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
fn dot_from<T: Real, const N: usize>(a: &[T; N], b: &[T; N], c0: usize) -> T {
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

/// `a . b` with four interleaved partial sums (so the fixed-length loop vectorises).
#[inline(always)]
fn dot<const N: usize>(a: &[f64; N], b: &[f64; N]) -> f64 {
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

/// LAPACK `dlanv2` without the rotation: the Schur factorisation of the real 2x2 block
/// `[[a, b], [c, d]]`; returns the standardised `(a, b, c, d)` (either `c = 0`, two real
/// eigenvalues `a`, `d`, or `a = d` and `b c < 0`, the pair `a +- sqrt(-b c)`).
fn lanv2(mut a: f64, mut b: f64, mut c: f64, mut d: f64) -> (f64, f64, f64, f64) {
    const MULTPL: f64 = 4.0;
    // 2^-485: base^(int(log_base(safmin / eps) / 2)).
    let safmn2 = 2f64.powi(-485);
    let safmx2 = 1.0 / safmn2;
    if c == 0.0 {
    } else if b == 0.0 {
        std::mem::swap(&mut a, &mut d);
        b = -c;
        c = 0.0;
    } else if a - d == 0.0 && b.signum() != c.signum() {
    } else {
        let temp = a - d;
        let mut p = 0.5 * temp;
        let bcmax = b.abs().max(c.abs());
        let bcmis = b.abs().min(c.abs()) * b.signum() * c.signum();
        let scale = p.abs().max(bcmax);
        let mut z = (p / scale) * p + (bcmax / scale) * bcmis;
        if z >= MULTPL * ULP {
            // Real eigenvalues.
            z = p + (scale.sqrt() * z.sqrt()).copysign(p);
            a = d + z;
            d -= (bcmax / z) * bcmis;
            b -= c;
            c = 0.0;
        } else {
            // Complex or nearly equal real eigenvalues: make the diagonal equal.
            let mut sigma = b + c;
            let mut temp = temp;
            for _ in 0..=20 {
                let scale = temp.abs().max(sigma.abs());
                if scale >= safmx2 {
                    sigma *= safmn2;
                    temp *= safmn2;
                } else if scale <= safmn2 {
                    sigma *= safmx2;
                    temp *= safmx2;
                } else {
                    break;
                }
            }
            p = 0.5 * temp;
            let tau = sigma.hypot(temp);
            let cs = (0.5 * (1.0 + sigma.abs() / tau)).sqrt();
            let sn = -(p / (tau * cs)) * sigma.signum();
            // [aa bb; cc dd] = [a b; c d] [cs -sn; sn cs]
            let aa = a * cs + b * sn;
            let bb = -a * sn + b * cs;
            let cc = c * cs + d * sn;
            let dd = -c * sn + d * cs;
            // [a b; c d] = [cs sn; -sn cs] [aa bb; cc dd]
            b = bb * cs + dd * sn;
            c = -aa * sn + cc * cs;
            let temp = 0.5 * ((aa * cs + cc * sn) + (-bb * sn + dd * cs));
            a = temp;
            d = temp;
            if c != 0.0 {
                if b != 0.0 {
                    if b.signum() == c.signum() {
                        // Real eigenvalues: reduce to upper triangular form.
                        let sab = b.abs().sqrt();
                        let sac = c.abs().sqrt();
                        let p = (sab * sac).copysign(c);
                        a = temp + p;
                        d = temp - p;
                        b -= c;
                        c = 0.0;
                    }
                } else {
                    b = -c;
                    c = 0.0;
                }
            }
        }
    }
    (a, b, c, d)
}

/// Eigenvalues of the standardised 2x2 block from [`lanv2`].
#[inline]
fn pair_from_lanv2(a: f64, b: f64, c: f64, d: f64) -> (Complex64, Complex64) {
    if c == 0.0 {
        (Complex64::new(a, 0.0), Complex64::new(d, 0.0))
    } else {
        let im = b.abs().sqrt() * c.abs().sqrt();
        (Complex64::new(a, im), Complex64::new(a, -im))
    }
}

/// The arithmetic of the bulge chase, for `f64` and for [`F2`] (two independent matrices
/// in the two lanes, every operation lane by lane, so each lane computes exactly what the
/// `f64` code computes on its matrix).
trait Real:
    Copy
    + std::ops::Add<Output = Self>
    + std::ops::Sub<Output = Self>
    + std::ops::Mul<Output = Self>
    + std::ops::Div<Output = Self>
    + std::ops::Neg<Output = Self>
    + std::ops::AddAssign
    + std::ops::SubAssign
    + std::ops::MulAssign
{
    const ZERO: Self;
    const ONE: Self;
    fn sqrt(self) -> Self;
    fn copysign(self, sign: Self) -> Self;
    /// Whether the value is zero; [`Mixed`] when the lanes disagree.
    fn is_zero(self) -> std::result::Result<bool, Mixed>;
}

/// The lanes of an [`F2`] took different branches: the caller splits the pair.
#[derive(Debug)]
struct Mixed;

impl Real for f64 {
    const ZERO: Self = 0.0;
    const ONE: Self = 1.0;
    #[inline(always)]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    #[inline(always)]
    fn copysign(self, sign: Self) -> Self {
        f64::copysign(self, sign)
    }
    #[inline(always)]
    fn is_zero(self) -> std::result::Result<bool, Mixed> {
        Ok(self == 0.0)
    }
}

/// `W` independent `f64`, one per matrix of a lockstep group (`W` = 2: a pair in SSE2
/// registers; `W` = 4: a quad in AVX2 registers); every operation is lane-wise, and the
/// compiler maps it to one packed instruction, IEEE-identical lane by lane to the scalar
/// one (Rust never contracts `a * b + c` into a fused multiply-add, so enabling AVX2/FMA
/// does not change a single bit).
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C, align(32))]
struct F<const W: usize>([f64; W]);

macro_rules! lanes_op {
    ($tr:ident, $f:ident, $op:tt, $tra:ident, $fa:ident) => {
        impl<const W: usize> std::ops::$tr for F<W> {
            type Output = F<W>;
            #[inline(always)]
            fn $f(self, o: F<W>) -> F<W> {
                F(std::array::from_fn(|q| self.0[q] $op o.0[q]))
            }
        }
        impl<const W: usize> std::ops::$tra for F<W> {
            #[inline(always)]
            fn $fa(&mut self, o: F<W>) {
                *self = *self $op o;
            }
        }
    };
}
lanes_op!(Add, add, +, AddAssign, add_assign);
lanes_op!(Sub, sub, -, SubAssign, sub_assign);
lanes_op!(Mul, mul, *, MulAssign, mul_assign);
lanes_op!(Div, div, /, DivAssign, div_assign);

impl<const W: usize> std::ops::Neg for F<W> {
    type Output = F<W>;
    #[inline(always)]
    fn neg(self) -> F<W> {
        F(self.0.map(|x| -x))
    }
}

impl<const W: usize> Real for F<W> {
    const ZERO: Self = F([0.0; W]);
    const ONE: Self = F([1.0; W]);
    #[inline(always)]
    fn sqrt(self) -> Self {
        F(self.0.map(f64::sqrt))
    }
    #[inline(always)]
    fn copysign(self, sign: Self) -> Self {
        F(std::array::from_fn(|q| self.0[q].copysign(sign.0[q])))
    }
    #[inline(always)]
    fn is_zero(self) -> std::result::Result<bool, Mixed> {
        let first = self.0[0] == 0.0;
        if self.0.iter().all(|&x| (x == 0.0) == first) {
            Ok(first)
        } else {
            Err(Mixed)
        }
    }
}

/// Interleave `W` matrices lane-wise.
#[inline(always)]
fn merge<const N: usize, const W: usize>(m: [&[[f64; N]; N]; W]) -> [[F<W>; N]; N] {
    std::array::from_fn(|r| std::array::from_fn(|c| F(std::array::from_fn(|q| m[q][r][c]))))
}

/// Lane `q` of a lockstep group's matrix.
#[inline(always)]
fn lane<const N: usize, const W: usize>(h: &[[F<W>; N]; N], q: usize) -> [[f64; N]; N] {
    std::array::from_fn(|r| std::array::from_fn(|c| h[r][c].0[q]))
}

/// Entry access for the scalar parts of the QR iteration (deflation tests, shifts, start
/// row), so that they run unchanged on a plain matrix and on one lane of a [`F2`]
/// matrix.
trait MatView<const N: usize> {
    fn at(&self, r: usize, c: usize) -> f64;
    fn put(&mut self, r: usize, c: usize, x: f64);
}

impl<const N: usize> MatView<N> for [[f64; N]; N] {
    #[inline(always)]
    fn at(&self, r: usize, c: usize) -> f64 {
        self[r][c]
    }
    #[inline(always)]
    fn put(&mut self, r: usize, c: usize, x: f64) {
        self[r][c] = x;
    }
}

/// Lane `q` of a matrix of [`F`] lanes.
struct LaneAt<'a, const N: usize, const W: usize> {
    h: &'a mut [[F<W>; N]; N],
    q: usize,
}

impl<const N: usize, const W: usize> MatView<N> for LaneAt<'_, N, W> {
    #[inline(always)]
    fn at(&self, r: usize, c: usize) -> f64 {
        self.h[r][c].0[self.q]
    }
    #[inline(always)]
    fn put(&mut self, r: usize, c: usize, x: f64) {
        self.h[r][c].0[self.q] = x;
    }
}

/// Is the subdiagonal `h[k][k-1]` negligible? The test of LAPACK `dlahqr`: below
/// `smlnum`, or below `ulp` times the neighbouring diagonal and then by the conservative
/// criterion of Ahues & Tisseur (LAWN 122, 1997).
#[inline(always)]
fn negligible<const N: usize, M: MatView<N>>(
    h: &M,
    k: usize,
    lo: usize,
    hi: usize,
    smlnum: f64,
) -> bool {
    let hkk1 = h.at(k, k - 1).abs();
    if hkk1 <= smlnum {
        return true;
    }
    let mut tst = h.at(k - 1, k - 1).abs() + h.at(k, k).abs();
    if tst == 0.0 {
        if k >= lo + 2 {
            tst += h.at(k - 1, k - 2).abs();
        }
        if k < hi {
            tst += h.at(k + 1, k).abs();
        }
    }
    if hkk1 > ULP * tst {
        return false;
    }
    let hk1k = h.at(k - 1, k).abs();
    let ab = hkk1.max(hk1k);
    let ba = hkk1.min(hk1k);
    let d = (h.at(k - 1, k - 1) - h.at(k, k)).abs();
    let hkk = h.at(k, k).abs();
    let aa = hkk.max(d);
    let bb = hkk.min(d);
    let s = aa + ab;
    ba * (ab / s) <= smlnum.max(ULP * (bb * (aa / s)))
}

/// Francis double-shift QR on the Hessenberg window `lo..=hi` of `h`, eigenvalues only
/// (LAPACK `dlahqr` with `wantt = wantz = false`): only the active block `l..=i` is
/// transformed. Eigenvalues go to `out[lo..=hi]`.
fn francis_qr<const N: usize>(
    h: &mut [[f64; N]; N],
    lo: usize,
    hi: usize,
    warm: &mut [Complex64],
    out: &mut [Complex64; N],
) -> Result<()> {
    let mut qr = Qr::new(lo, hi, warm.len());
    while let Some((l, i, rt)) = qr.next(h, warm, out)? {
        francis_sweep(h, l, i, rt);
    }
    Ok(())
}

/// Francis double-shift QR on `W` (2 or 4) independent Hessenberg matrices at once, all
/// in the iteration state `q` (full windows, no warm shifts, `Qr::new(0, N - 1, 0)` at
/// the start), with the same result for each as [`francis_qr`] alone. `hs` is scratch
/// space for the lanes once they split; eigenvalues go to `outs`.
///
/// While the `W` agree (the same block, deflations and start row), one [`Qr`] state
/// serves all of them and everything runs on the lane-interleaved matrix ([`F`], one
/// packed instruction per operation): the bulge chase, and the deflation scan and the
/// start-row search too ([`Qr::next_lanes`], [`start_row_lanes`]), which on one lane at
/// a time cost as much as the chase itself. Each lane decides exactly what it would
/// decide alone (the same scalar operations, lane by lane). Where the lanes' decisions
/// differ, that step is redone lane by lane; if they then need different sweeps, the
/// group splits ([`Regroup`]): a quad into two pairs that go on in lockstep, a pair
/// into its two matrices with their sweeps interleaved ([`pair_loop`]).
#[inline(always)]
fn francis_qr_lanes<const N: usize, const W: usize>(
    mut h: [[F<W>; N]; N],
    mut q: Qr,
    hs: &mut [[[f64; N]; N]; W],
    outs: &mut [[Complex64; N]; W],
) -> [Result<()>; W]
where
    F<W>: Regroup<N, W>,
{
    'outer: loop {
        let sweep = match q.next_lanes(&mut h, outs) {
            Lanes::Done => return std::array::from_fn(|_| Ok(())),
            Lanes::Sweep(l, i, rt) => match start_row_lanes(&h, l, i, rt) {
                Some(m) => Some((l, i, m, rt)),
                None => {
                    // The start rows differ: this sweep lane by lane, then on together
                    // (the iteration state is still the same for all).
                    for lq in 0..W {
                        let mut alone = lane(&h, lq);
                        francis_sweep(&mut alone, l, i, rt.map(|x| x.0[lq]));
                        put_lane(&mut h, lq, &alone);
                    }
                    continue;
                }
            },
            Lanes::Mixed => None,
        };
        let (l, i, m, rt) = match sweep {
            Some(s) => s,
            None => {
                // Redo this step lane by lane (`next_lanes` changed nothing). Where some
                // lanes have deflated further than others, the lanes behind sweep alone
                // (up to CATCH_UP sweeps each) until all plan the same sweep again:
                // each lane still does exactly its own sequence of sweeps.
                let mut qs = [q; W];
                let mut s: [Result<Option<SweepPlan>>; W] = std::array::from_fn(|lq| {
                    qs[lq].next(&mut LaneAt { h: &mut h, q: lq }, &mut [], &mut outs[lq])
                });
                let mut caught_up = 0;
                let step = loop {
                    let agree = qs.iter().all(|x| *x == qs[0]);
                    let common = match &s[0] {
                        Ok(Some((l, i, _))) if agree => Some((*l, *i)),
                        _ => None,
                    }
                    .filter(|&li| {
                        s.iter()
                            .all(|x| matches!(x, Ok(Some((l, i, _))) if (*l, *i) == li))
                    });
                    if let Some((l, i)) = common {
                        let rt: [F<W>; 4] = std::array::from_fn(|r| {
                            F(std::array::from_fn(|lq| plan_shifts(&s[lq])[r]))
                        });
                        if let Some(m) = start_row_lanes(&h, l, i, rt) {
                            break Some((l, i, m, rt));
                        }
                        // The start rows differ: this sweep lane by lane, then on.
                        for lq in 0..W {
                            let mut alone = lane(&h, lq);
                            francis_sweep(&mut alone, l, i, plan_shifts(&s[lq]));
                            put_lane(&mut h, lq, &alone);
                        }
                        q = qs[0];
                        continue 'outer;
                    }
                    let bottoms: Option<[usize; W]> = s
                        .iter()
                        .map(|p| match p {
                            Ok(Some((_, i, _))) => Some(*i),
                            _ => None,
                        })
                        .collect::<Option<Vec<_>>>()
                        .map(|v| std::array::from_fn(|lq| v[lq]));
                    let Some(bottoms) = bottoms.filter(|_| caught_up < CATCH_UP) else {
                        break None;
                    };
                    let ahead = bottoms.iter().copied().min().unwrap_or(0);
                    if bottoms.iter().all(|&i| i == ahead) {
                        break None; // the same block, other states or start rows
                    }
                    for lq in (0..W).filter(|&lq| bottoms[lq] > ahead) {
                        let Ok(Some((l, i, rt))) = s[lq] else {
                            unreachable!("planned")
                        };
                        let mut alone = lane(&h, lq);
                        francis_sweep(&mut alone, l, i, rt);
                        put_lane(&mut h, lq, &alone);
                        s[lq] =
                            qs[lq].next(&mut LaneAt { h: &mut h, q: lq }, &mut [], &mut outs[lq]);
                    }
                    caught_up += 1;
                };
                match step {
                    Some(st) => {
                        q = qs[0];
                        st
                    }
                    None => return split_planned(h, hs, qs, outs, s),
                }
            }
        };
        let mut carry = Some(start_vector_lanes(&h, m, rt));
        let mut k = m;
        while k < i {
            let vin = carry.unwrap_or_else(|| column_vector(&h, k, i));
            match chase_step(&mut h, l, m, k, i, vin) {
                Step::Next(v) => carry = Some(v),
                Step::Last => carry = None,
                Step::Mixed => break,
            }
            k += 1;
        }
        if k < i {
            // The lanes' reflectors differ in kind at step k: the rest of this sweep
            // lane by lane, then on together.
            let vin = carry.unwrap_or_else(|| column_vector(&h, k, i));
            for lq in 0..W {
                let mut alone = lane(&h, lq);
                let mut c = Some(vin.map(|x| x.0[lq]));
                for kk in k..i {
                    let v = c.unwrap_or_else(|| column_vector(&alone, kk, i));
                    c = chase_step(&mut alone, l, m, kk, i, v).carry();
                }
                put_lane(&mut h, lq, &alone);
            }
        }
    }
}

/// Sweeps a lane of [`francis_qr_lanes`] may do alone to catch up with the others.
const CATCH_UP: usize = 3;

/// The shifts of a planned sweep (zeros for none).
#[inline(always)]
fn plan_shifts(plan: &Result<Option<SweepPlan>>) -> [f64; 4] {
    match plan {
        Ok(Some((_, _, rt))) => *rt,
        _ => [0.0; 4],
    }
}

/// Write matrix `m` into lane `q` of `h`.
#[inline(always)]
fn put_lane<const N: usize, const W: usize>(h: &mut [[F<W>; N]; N], q: usize, m: &[[f64; N]; N]) {
    for (row, src) in h.iter_mut().zip(m) {
        for (x, &v) in row.iter_mut().zip(src) {
            x.0[q] = v;
        }
    }
}

/// Split a group whose lanes have planned (and counted) their next sweeps: each lane does
/// its sweep alone, then [`split_group`].
#[inline(always)]
fn split_planned<const N: usize, const W: usize>(
    h: [[F<W>; N]; N],
    hs: &mut [[[f64; N]; N]; W],
    qs: [Qr; W],
    outs: &mut [[Complex64; N]; W],
    plans: [Result<Option<SweepPlan>>; W],
) -> [Result<()>; W]
where
    F<W>: Regroup<N, W>,
{
    let mut rs: [Result<()>; W] = std::array::from_fn(|_| Ok(()));
    for (lq, (plan, hq)) in plans.into_iter().zip(hs.iter_mut()).enumerate() {
        *hq = lane(&h, lq);
        match plan {
            Ok(Some((l, i, rt))) => francis_sweep(hq, l, i, rt),
            Ok(None) => {}
            Err(e) => rs[lq] = Err(e),
        }
    }
    split_group(hs, qs, outs, rs)
}

/// The rest of [`francis_qr_lanes`] once its `W` lanes need different sweeps: each half
/// of the group goes on in lockstep when its lanes agree, else splits further; a pair
/// that disagrees goes on as its two matrices with their sweeps interleaved
/// ([`pair_loop`]). One impl per width, so that nothing is recursive and everything
/// inlines into the caller (and its target features).
trait Regroup<const N: usize, const W: usize> {
    /// `hs`: the lanes' matrices; `qs`, `rs`: their iteration states and results so far.
    fn regroup(
        hs: &mut [[[f64; N]; N]; W],
        qs: [Qr; W],
        outs: &mut [[Complex64; N]; W],
        rs: [Result<()>; W],
    ) -> [Result<()>; W];
}

/// A lockstep group of `W` splits: [`Regroup::regroup`] (counted in tests).
#[inline(always)]
fn split_group<const N: usize, const W: usize>(
    hs: &mut [[[f64; N]; N]; W],
    qs: [Qr; W],
    outs: &mut [[Complex64; N]; W],
    rs: [Result<()>; W],
) -> [Result<()>; W]
where
    F<W>: Regroup<N, W>,
{
    #[cfg(test)]
    tests::SPLITS.with(|c| {
        let mut v = c.get();
        v[W.min(4)] += 1;
        c.set(v);
    });
    <F<W> as Regroup<N, W>>::regroup(hs, qs, outs, rs)
}

/// Do these lanes agree (the same iteration state, no error), so that they can go on
/// in lockstep?
#[inline(always)]
fn agree(qs: &[Qr], rs: &[&Result<()>]) -> bool {
    qs.iter().all(|q| *q == qs[0]) && rs.iter().all(|r| r.is_ok())
}

impl<const N: usize> Regroup<N, 2> for F<2> {
    #[inline(always)]
    fn regroup(
        hs: &mut [[[f64; N]; N]; 2],
        qs: [Qr; 2],
        outs: &mut [[Complex64; N]; 2],
        rs: [Result<()>; 2],
    ) -> [Result<()>; 2] {
        let [ha, hb] = hs;
        let [oa, ob] = outs;
        let [ra, rb] = rs;
        let (ra, rb) = pair_loop(ha, hb, qs[0], qs[1], oa, ob, ra, rb);
        [ra, rb]
    }
}

impl<const N: usize> Regroup<N, 4> for F<4> {
    #[inline(always)]
    fn regroup(
        hs: &mut [[[f64; N]; N]; 4],
        qs: [Qr; 4],
        outs: &mut [[Complex64; N]; 4],
        rs: [Result<()>; 4],
    ) -> [Result<()>; 4] {
        let [h0, h1, h2, h3] = hs;
        let [o0, o1, o2, o3] = outs;
        let [r0, r1, r2, r3] = rs;
        let (r0, r1) = regroup_pair(h0, h1, qs[0], qs[1], o0, o1, r0, r1);
        let (r2, r3) = regroup_pair(h2, h3, qs[2], qs[3], o2, o3, r2, r3);
        [r0, r1, r2, r3]
    }
}

/// One pair of a quad after the split: in lockstep again when its two lanes agree, else
/// [`pair_loop`].
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn regroup_pair<const N: usize>(
    ha: &mut [[f64; N]; N],
    hb: &mut [[f64; N]; N],
    qa: Qr,
    qb: Qr,
    oa: &mut [Complex64; N],
    ob: &mut [Complex64; N],
    ra: Result<()>,
    rb: Result<()>,
) -> (Result<()>, Result<()>) {
    if agree(&[qa, qb], &[&ra, &rb]) {
        let h = merge([&*ha, &*hb]);
        let mut os = [*oa, *ob];
        let [ra, rb] = francis_qr_lanes(h, qa, &mut [*ha, *hb], &mut os);
        [*oa, *ob] = os;
        (ra, rb)
    } else {
        pair_loop(ha, hb, qa, qb, oa, ob, ra, rb)
    }
}

/// A sweep as [`Qr::next`] plans it: the block `l..=i` and the shifts
/// `[rt1r, rt1i, rt2r, rt2i]`.
type SweepPlan = (usize, usize, [f64; 4]);

/// What [`Qr::next_lanes`] found.
enum Lanes<const W: usize> {
    /// Every eigenvalue of every lane is found.
    Done,
    /// Every lane needs a sweep of the block `l..=i`, with these shifts lane by lane
    /// (`[rt1r, rt1i, rt2r, rt2i]`).
    Sweep(usize, usize, [F<W>; 4]),
    /// The lanes decide differently (or a rare case: a zero diagonal in the deflation
    /// test, exceptional shifts, the iteration limit); nothing was changed.
    Mixed,
}

/// Lane-wise `|x|`.
#[inline(always)]
fn abs_lanes<const W: usize>(x: F<W>) -> F<W> {
    F(x.0.map(f64::abs))
}

/// The lanes of a comparison as a bit mask (bit `q` for lane `q`).
#[inline(always)]
fn mask<const W: usize>(f: impl Fn(usize) -> bool) -> u8 {
    (0..W).fold(0, |m, q| m | (u8::from(f(q)) << q))
}

/// The mask with every lane's bit set.
const fn all_lanes(w: usize) -> u8 {
    ((1u16 << w) - 1) as u8
}

/// [`negligible`] for every lane of `h` at once (without `dlahqr`'s special case of a
/// zero diagonal: `None` when a lane has it): bit `q` of the mask is lane `q`'s answer.
#[inline(always)]
fn negligible_lanes<const N: usize, const W: usize>(
    h: &[[F<W>; N]; N],
    k: usize,
    smlnum: f64,
) -> Option<u8> {
    let hkk1 = abs_lanes(h[k][k - 1]);
    let tst = abs_lanes(h[k - 1][k - 1]) + abs_lanes(h[k][k]);
    if mask::<W>(|q| tst.0[q] == 0.0) != 0 {
        return None;
    }
    let tiny = mask::<W>(|q| hkk1.0[q] <= smlnum);
    let doubt = mask::<W>(|q| hkk1.0[q] <= ULP * tst.0[q]);
    if (tiny | doubt) == 0 {
        return Some(0); // the common case: no lane negligible, no lane in doubt
    }
    let hk1k = abs_lanes(h[k - 1][k]);
    let d = abs_lanes(h[k - 1][k - 1] - h[k][k]);
    let hkk = abs_lanes(h[k][k]);
    let at = mask::<W>(|q| {
        let ab = hkk1.0[q].max(hk1k.0[q]);
        let ba = hkk1.0[q].min(hk1k.0[q]);
        let aa = hkk.0[q].max(d.0[q]);
        let bb = hkk.0[q].min(d.0[q]);
        let s = aa + ab;
        ba * (ab / s) <= smlnum.max(ULP * (bb * (aa / s)))
    });
    Some(tiny | (doubt & at))
}

impl Qr {
    /// [`Qr::next`] for `W` lane-interleaved matrices whose iteration states are all
    /// `self`, every test on all lanes at once. Returns [`Lanes::Mixed`] (and changes
    /// nothing) as soon as the lanes would decide differently, or in a rare case that
    /// [`Qr::next`] handles alone.
    #[inline(always)]
    fn next_lanes<const N: usize, const W: usize>(
        &mut self,
        h: &mut [[F<W>; N]; N],
        outs: &mut [[Complex64; N]; W],
    ) -> Lanes<W> {
        const KEXSH: usize = 10;
        let lo = self.lo;
        let every = all_lanes(W);
        loop {
            if self.done {
                return Lanes::Done;
            }
            let i = self.i;
            let mut k = i;
            while k > self.l {
                match negligible_lanes(h, k, self.smlnum) {
                    Some(0) => k -= 1,
                    Some(x) if x == every => break,
                    _ => return Lanes::Mixed,
                }
            }
            let l = k;
            let next_kdefl = self.kdefl + 1;
            if l + 1 < i && (self.its > self.itmax || next_kdefl.is_multiple_of(KEXSH)) {
                return Lanes::Mixed; // the error, or exceptional shifts: lane by lane
            }
            self.l = l;
            if l > lo {
                h[l][l - 1] = F([0.0; W]);
            }
            if l + 1 >= i {
                // One or two eigenvalues have converged in every lane.
                for (q, out) in outs.iter_mut().enumerate() {
                    write_converged(&LaneAt { h: &mut *h, q }, l, i, out);
                }
                if self.deflated(l) {
                    return Lanes::Done;
                }
                continue;
            }
            self.kdefl = next_kdefl;
            let rt = francis_shifts_lanes(h[i - 1][i - 1], h[i - 1][i], h[i][i - 1], h[i][i]);
            #[cfg(test)]
            tests::SWEEPS.with(|c| c.set(c.get() + W));
            self.its += 1;
            return Lanes::Sweep(l, i, rt);
        }
    }
}

/// [`start_row`] for every lane of `h` at once: the common start row, or `None` when the
/// lanes' start rows differ (or the unscaled first column could have underflowed in a
/// lane, the rare case [`start_row`] decides alone).
#[inline(always)]
fn start_row_lanes<const N: usize, const W: usize>(
    h: &[[F<W>; N]; N],
    l: usize,
    i: usize,
    rt: [F<W>; 4],
) -> Option<usize> {
    let [rt1r, rt1i, rt2r, rt2i] = rt;
    let mut m = i - 2;
    while m > l {
        let (hmm, h21, h11) = (h[m][m], h[m + 1][m], h[m + 1][m + 1]);
        let v0 = h21 * h[m][m + 1] + (hmm - rt1r) * (hmm - rt2r) - rt1i * rt2i;
        let v1 = h21 * (hmm + h11 - rt1r - rt2r);
        let v2 = h21 * h[m + 2][m + 1];
        let tiny = 2f64.powi(-600);
        if mask::<W>(|q| v0.0[q].abs().max(v1.0[q].abs()).max(v2.0[q].abs()) < tiny) != 0 {
            return None;
        }
        let h00 = abs_lanes(h[m][m - 1]) * (abs_lanes(v1) + abs_lanes(v2));
        let ulp_v0 = F(abs_lanes(v0).0.map(|x| ULP * x));
        let h01 = ulp_v0 * (abs_lanes(h[m - 1][m - 1]) + abs_lanes(hmm) + abs_lanes(h11));
        match mask::<W>(|q| h00.0[q] <= h01.0[q]) {
            0 => m -= 1,
            x if x == all_lanes(W) => break,
            _ => return None,
        }
    }
    Some(m)
}

/// [`start_vector`] for every lane of `h` at once: the first reflector's input.
#[inline(always)]
fn start_vector_lanes<const N: usize, const W: usize>(
    h: &[[F<W>; N]; N],
    m: usize,
    rt: [F<W>; 4],
) -> [F<W>; 3] {
    let [rt1r, rt1i, rt2r, rt2i] = rt;
    let h21s = h[m + 1][m];
    let s = abs_lanes(h[m][m] - rt2r) + abs_lanes(rt2i) + abs_lanes(h21s);
    let h21s = h21s / s;
    let v0 = h21s * h[m][m + 1] + (h[m][m] - rt1r) * ((h[m][m] - rt2r) / s) - rt1i * (rt2i / s);
    let v1 = h21s * (h[m][m] + h[m + 1][m + 1] - rt1r - rt2r);
    let v2 = h21s * h[m + 2][m + 1];
    let s = abs_lanes(v0) + abs_lanes(v1) + abs_lanes(v2);
    [v0 / s, v1 / s, v2 / s]
}

/// Two matrices after their lockstep group split ([`Regroup`]): their sweeps
/// interleaved step by step ([`francis_sweep_pair`]) while both need one, then alone.
/// `ra`, `rb` are the results so far (an `Err` stops that matrix).
#[allow(clippy::too_many_arguments)]
fn pair_loop<const N: usize>(
    ha: &mut [[f64; N]; N],
    hb: &mut [[f64; N]; N],
    mut qa: Qr,
    mut qb: Qr,
    outa: &mut [Complex64; N],
    outb: &mut [Complex64; N],
    mut ra: Result<()>,
    mut rb: Result<()>,
) -> (Result<()>, Result<()>) {
    loop {
        let sa = if ra.is_ok() {
            qa.next(ha, &mut [], outa).unwrap_or_else(|e| {
                ra = Err(e);
                None
            })
        } else {
            None
        };
        let sb = if rb.is_ok() {
            qb.next(hb, &mut [], outb).unwrap_or_else(|e| {
                rb = Err(e);
                None
            })
        } else {
            None
        };
        match (sa, sb) {
            (Some(a), Some(b)) => francis_sweep_pair(ha, a, hb, b),
            (Some((l, i, rt)), None) => francis_sweep(ha, l, i, rt),
            (None, Some((l, i, rt))) => francis_sweep(hb, l, i, rt),
            (None, None) => return (ra, rb),
        }
    }
}

/// The iteration state of [`francis_qr`] between sweeps (`dlahqr`'s loop variables), so
/// that sweeps of independent matrices can be interleaved.
#[derive(Clone, Copy, PartialEq)]
struct Qr {
    lo: usize,
    hi: usize,
    /// Bottom of the active block.
    i: usize,
    /// Top of the active block (only grows while `i` is fixed).
    l: usize,
    /// Sweeps since the last deflation.
    its: usize,
    /// Sweeps since the last deflation, for the exceptional shifts.
    kdefl: usize,
    itmax: usize,
    smlnum: f64,
    n_warm: usize,
    done: bool,
}

impl Qr {
    fn new(lo: usize, hi: usize, n_warm: usize) -> Self {
        let nh = (hi + 1).saturating_sub(lo);
        Qr {
            lo,
            hi,
            i: hi,
            l: lo,
            its: 0,
            kdefl: 0,
            itmax: 30 * nh.max(10),
            smlnum: SAFMIN * (nh as f64 / ULP),
            n_warm,
            done: lo > hi,
        }
    }

    /// Deflate what has converged (writing those eigenvalues to `out`) and return the next
    /// sweep `(l, i, shifts)` of the active block, or `None` when every eigenvalue of the
    /// window is found.
    #[inline(always)]
    fn next<const N: usize, M: MatView<N>>(
        &mut self,
        h: &mut M,
        warm: &mut [Complex64],
        out: &mut [Complex64; N],
    ) -> Result<Option<(usize, usize, [f64; 4])>> {
        const DAT1: f64 = 0.75;
        const DAT2: f64 = -0.4375;
        const KEXSH: usize = 10;
        let (lo, hi) = (self.lo, self.hi);
        loop {
            if self.done {
                return Ok(None);
            }
            let i = self.i;
            // Look for a single small subdiagonal element.
            let mut k = i;
            while k > self.l {
                if negligible(h, k, lo, hi, self.smlnum) {
                    break;
                }
                k -= 1;
            }
            let l = k;
            self.l = l;
            if l > lo {
                h.put(l, l - 1, 0.0);
            }
            if l + 1 >= i {
                // One or two eigenvalues have converged.
                write_converged(h, l, i, out);
                if self.deflated(l) {
                    return Ok(None);
                }
                continue;
            }
            if self.its > self.itmax {
                return Err(BikestabError::Numerical(format!(
                    "QR iteration did not converge after {} sweeps (eigenvalue {i} of {N})",
                    self.its
                )));
            }
            self.kdefl += 1;
            let kdefl = self.kdefl;
            let (h11, h12, h21, h22) = if kdefl.is_multiple_of(2 * KEXSH) {
                let s = h.at(i, i - 1).abs() + h.at(i - 1, i - 2).abs();
                (DAT1 * s + h.at(i, i), DAT2 * s, s, DAT1 * s + h.at(i, i))
            } else if kdefl.is_multiple_of(KEXSH) {
                let s = h.at(l + 1, l).abs() + h.at(l + 2, l + 1).abs();
                (DAT1 * s + h.at(l, l), DAT2 * s, s, DAT1 * s + h.at(l, l))
            } else {
                (
                    h.at(i - 1, i - 1),
                    h.at(i - 1, i),
                    h.at(i, i - 1),
                    h.at(i, i),
                )
            };
            let (mut rt1r, mut rt1i, mut rt2r, mut rt2i) = francis_shifts(h11, h12, h21, h22);
            let converging = |r: usize| {
                h.at(r, r - 1).abs() <= WARM_TOL * (h.at(r, r).abs() + h.at(r - 1, r - 1).abs())
            };
            if self.its < WARM_ITS && self.n_warm > 0 && !converging(i) && !converging(i - 1) {
                // Replace by the nearest unused warm shift.
                let n_warm = self.n_warm;
                let target = Complex64::new(rt1r, rt1i.abs());
                let mut best = 0;
                let mut dbest = f64::INFINITY;
                for (q, w) in warm[..n_warm].iter().enumerate() {
                    let d = (w - target).norm_sqr();
                    if d < dbest {
                        dbest = d;
                        best = q;
                    }
                }
                let w = warm[best];
                warm.swap(best, n_warm - 1);
                self.n_warm -= 1;
                rt1r = w.re;
                rt2r = w.re;
                rt1i = w.im;
                rt2i = -w.im;
            }
            #[cfg(test)]
            tests::SWEEPS.with(|c| c.set(c.get() + 1));
            self.its += 1;
            return Ok(Some((l, i, [rt1r, rt1i, rt2r, rt2i])));
        }
    }
}

/// The eigenvalues of the converged block `l..=i` (`l == i`: one real; `l + 1 == i`: the
/// 2x2 block in standard form, [`lanv2`]) into `out[l..=i]`.
#[inline(always)]
fn write_converged<const N: usize, M: MatView<N>>(
    h: &M,
    l: usize,
    i: usize,
    out: &mut [Complex64; N],
) {
    if l == i {
        out[i] = Complex64::new(h.at(i, i), 0.0);
    } else {
        let (a, b, c, d) = lanv2(
            h.at(i - 1, i - 1),
            h.at(i - 1, i),
            h.at(i, i - 1),
            h.at(i, i),
        );
        let (z1, z2) = pair_from_lanv2(a, b, c, d);
        out[i - 1] = z1;
        out[i] = z2;
    }
}

impl Qr {
    /// The block `l..=i` has converged: go on with the block above it. Returns whether
    /// every eigenvalue of the window is found.
    #[inline(always)]
    fn deflated(&mut self, l: usize) -> bool {
        self.kdefl = 0;
        if l <= self.lo {
            self.done = true;
            return true;
        }
        self.i = l - 1;
        self.l = self.lo;
        self.its = 0;
        false
    }
}

/// [`francis_shifts`] lane by lane without branches: both cases computed, the lane's
/// one selected (the same operations per lane, so the same values).
#[inline(always)]
fn francis_shifts_lanes<const W: usize>(h11: F<W>, h12: F<W>, h21: F<W>, h22: F<W>) -> [F<W>; 4] {
    let s = abs_lanes(h11) + abs_lanes(h12) + abs_lanes(h21) + abs_lanes(h22);
    let (h11, h12, h21, h22) = (h11 / s, h12 / s, h21 / s, h22 / s);
    let tr = (h11 + h22) / F([2.0; W]);
    let det = (h11 - tr) * (h22 - tr) - h12 * h21;
    let rtdisc = abs_lanes(det).sqrt();
    let (r1, r2) = (tr + rtdisc, tr - rtdisc);
    let (r1s, r2s, trs, rds) = (r1 * s, r2 * s, tr * s, rtdisc * s);
    let (d1, d2) = (abs_lanes(r1 - h22), abs_lanes(r2 - h22));
    let mut rt = [F([0.0; W]); 4];
    for q in 0..W {
        let lane = if s.0[q] == 0.0 {
            [0.0; 4]
        } else if det.0[q] >= 0.0 {
            [trs.0[q], rds.0[q], trs.0[q], -rtdisc.0[q] * s.0[q]]
        } else {
            let r = if d1.0[q] <= d2.0[q] {
                r1s.0[q]
            } else {
                r2s.0[q]
            };
            [r, 0.0, r, 0.0]
        };
        for (x, v) in rt.iter_mut().zip(lane) {
            x.0[q] = v;
        }
    }
    rt
}

/// The shifts of `dlahqr` from the 2x2 block `[[h11, h12], [h21, h22]]`: its eigenvalues
/// when complex, else the real eigenvalue nearer `h22` twice. Returns
/// `(rt1r, rt1i, rt2r, rt2i)`.
#[inline(always)]
fn francis_shifts(h11: f64, h12: f64, h21: f64, h22: f64) -> (f64, f64, f64, f64) {
    let s = h11.abs() + h12.abs() + h21.abs() + h22.abs();
    if s == 0.0 {
        return (0.0, 0.0, 0.0, 0.0);
    }
    let (h11, h12, h21, h22) = (h11 / s, h12 / s, h21 / s, h22 / s);
    let tr = (h11 + h22) / 2.0;
    let det = (h11 - tr) * (h22 - tr) - h12 * h21;
    let rtdisc = det.abs().sqrt();
    if det >= 0.0 {
        (tr * s, rtdisc * s, tr * s, -rtdisc * s)
    } else {
        let r1 = tr + rtdisc;
        let r2 = tr - rtdisc;
        let r = if (r1 - h22).abs() <= (r2 - h22).abs() {
            r1 * s
        } else {
            r2 * s
        };
        (r, 0.0, r, 0.0)
    }
}

/// One double-shift sweep on the active block `l..=i` (`i >= l + 2`) with the shifts
/// `[rt1r, rt1i, rt2r, rt2i]`: find the start row `m` from two consecutive small
/// subdiagonals, then chase the bulge with 3x3 (last 2x2) Householder reflectors
/// (`dlahqr`'s loops 50-130, eigenvalues only).
///
/// Within a step the entries the next reflector needs (column `k`, rows `k+1..=k+3`) are
/// updated first, so the long dependency chain of the chase (reflector, update, next
/// reflector) is not queued behind the bulk of the row updates.
#[inline(always)]
fn francis_sweep<const N: usize>(h: &mut [[f64; N]; N], l: usize, i: usize, rt: [f64; 4]) {
    let m = start_row(h, l, i, rt);
    let mut carry = Some(start_vector(h, m, rt));
    for k in m..i {
        let vin = carry.unwrap_or_else(|| column_vector(h, k, i));
        carry = chase_step(h, l, m, k, i, vin).carry();
    }
}

/// [`francis_sweep`] on two independent matrices, `a = (l, i, shifts)` on `ha` and `b` on
/// `hb`, their bulge-chase steps alternating: each matrix sees exactly the operations of
/// its own [`francis_sweep`], but the two step-to-step dependency chains (square root,
/// divisions, the 4x3 block) are independent and overlap in the out-of-order core.
#[inline(always)]
fn francis_sweep_pair<const N: usize>(
    ha: &mut [[f64; N]; N],
    a: (usize, usize, [f64; 4]),
    hb: &mut [[f64; N]; N],
    b: (usize, usize, [f64; 4]),
) {
    let (la, ia, rta) = a;
    let (lb, ib, rtb) = b;
    let ma = start_row(ha, la, ia, rta);
    let mb = start_row(hb, lb, ib, rtb);
    let mut ca = Some(start_vector(ha, ma, rta));
    let mut cb = Some(start_vector(hb, mb, rtb));
    let (mut ka, mut kb) = (ma, mb);
    while ka < ia && kb < ib {
        let va = ca.unwrap_or_else(|| column_vector(ha, ka, ia));
        let vb = cb.unwrap_or_else(|| column_vector(hb, kb, ib));
        ca = chase_step(ha, la, ma, ka, ia, va).carry();
        cb = chase_step(hb, lb, mb, kb, ib, vb).carry();
        ka += 1;
        kb += 1;
    }
    for k in ka..ia {
        let va = ca.unwrap_or_else(|| column_vector(ha, k, ia));
        ca = chase_step(ha, la, ma, k, ia, va).carry();
    }
    for k in kb..ib {
        let vb = cb.unwrap_or_else(|| column_vector(hb, k, ib));
        cb = chase_step(hb, lb, mb, k, ib, vb).carry();
    }
}

/// The start row `m` of a sweep on the block `l..=i`: the lowest `m` where two
/// consecutive subdiagonals are small enough for the bulge to start there (dlahqr's
/// loop 50).
#[inline(always)]
fn start_row<const N: usize, M: MatView<N>>(h: &M, l: usize, i: usize, rt: [f64; 4]) -> usize {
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

/// Column `k - 1`, rows `k..=k+2` (only two rows at the bottom): a reflector's input.
#[inline(always)]
fn column_vector<T: Real, const N: usize>(h: &[[T; N]; N], k: usize, i: usize) -> [T; 3] {
    [
        h[k][k - 1],
        h[k + 1][k - 1],
        if k + 2 <= i { h[k + 2][k - 1] } else { T::ZERO },
    ]
}

/// What a [`chase_step`] leaves for the next step.
enum Step<T> {
    /// The next reflector's input, already in registers.
    Next([T; 3]),
    /// The next step reads its input from the matrix (or this was the last step).
    Last,
    /// The lanes of an [`F2`] pair need different branches; nothing was changed.
    Mixed,
}

impl<T> Step<T> {
    #[inline(always)]
    fn carry(self) -> Option<[T; 3]> {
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
fn chase_step<T: Real, const N: usize>(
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

/// First column of `(H - s1)(H - s2)` at rows `m..m+3` (dlahqr's loop 50), scaled to
/// unit 1-norm.
#[inline(always)]
fn start_vector<const N: usize, M: MatView<N>>(h: &M, m: usize, rt: [f64; 4]) -> [f64; 3] {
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

/// Synthetic state spaces with the structure of the extended model, for tests and
/// benchmarks of the dense eigenvalue kernels (no physics: fixed pseudo-random couplings
/// of realistic size).
pub mod synthetic {
    use crate::model::StateSpace;

    /// Rear and front relaxation length of the synthetic tyre rows, in m
    /// (`sigma_gamma = 0.1 sigma_alpha`).
    pub const SIGMA_ALPHA: f64 = 0.075;
    /// Camber relaxation length, in m.
    pub const SIGMA_GAMMA: f64 = 0.0075;

    /// A 12-state `A(v) = A0 + v A1 + v^2 A2` shaped like the extended model: states
    /// `q = (phi, delta, beta)`, `u = (v_y, r, phidot, deltadot, betadot)` and the tyre
    /// states `(alpha_r, alpha_f, gamma_r, gamma_f)`, so that
    /// `A = [[0, [0 I], 0], [K, C, T], [S, R, D]]` (`q' = (phidot, deltadot, betadot)`).
    /// The mechanical block has a gravity-unstable roll, a steer and a stiff twist
    /// (`k_beta / I` about 3000 1/s^2, a 5-15 Hz wobble-like pair), gyroscopic terms
    /// proportional to v and a v^2 steer stiffness; the tyre rows relax as
    /// `a' = -(sliding velocity) / sigma - (v / sigma) a'`, so their diagonal runs from
    /// -67 to -3333 1/s over 5-25 m/s, with couplings up to `v / sigma_gamma`. The
    /// off-structure couplings are pseudo-random (xorshift seeded by `seed`), of 10 to 30
    /// per cent of the structural entries.
    pub fn extended_like(seed: u64) -> StateSpace {
        let mut s = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
        let mut rnd = move || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        const N: usize = 12;
        let mut a = [vec![0.0; N * N], vec![0.0; N * N], vec![0.0; N * N]];
        let mut set = |p: usize, i: usize, j: usize, x: f64| a[p][i * N + j] += x;
        // q' = (phidot, deltadot, betadot).
        for k in 0..3 {
            set(0, k, 5 + k, 1.0);
        }
        // u' = K q + C u + T t, rows 3..8 (v_y, r, phidot, deltadot, betadot).
        let k0 = [
            [0.0, 5.0, 20.0],
            [0.0, 2.0, 30.0],
            [6.0, -8.0, 60.0],
            [25.0, -30.0, 400.0],
            [40.0, 300.0, -3000.0],
        ];
        let k2 = [0.0, 0.0, -0.8, -3.0, 2.0]; // v^2 terms on the delta column
        let c0 = [
            [-0.5, 0.0, 0.0, 0.3, 0.5],
            [0.0, -0.8, 0.0, 0.5, 0.8],
            [0.0, 0.0, -0.1, 0.2, 0.3],
            [0.0, 0.0, 0.5, -4.0, 5.0],
            [0.0, 0.0, 1.0, 20.0, -8.0],
        ];
        let c1 = [
            [0.0, -1.0, 0.0, 0.0, 0.0],
            [0.2, 0.0, 0.1, 0.1, 0.0],
            [0.0, 0.3, 0.0, -0.35, 0.2],
            [0.0, 1.0, 2.0, -0.8, 1.0],
            [0.0, 2.0, -5.0, 3.0, -1.0],
        ];
        let t0 = [
            [150.0, 150.0, 15.0, 15.0],
            [-50.0, 160.0, -5.0, 20.0],
            [-8.0, -10.0, 2.0, 3.0],
            [0.0, 90.0, 0.0, -30.0],
            [0.0, 900.0, 0.0, -400.0],
        ];
        for r in 0..5 {
            for c in 0..3 {
                set(0, 3 + r, c, k0[r][c] * (1.0 + 0.2 * rnd()));
            }
            set(2, 3 + r, 1, k2[r] * (1.0 + 0.2 * rnd()));
            for c in 0..5 {
                set(0, 3 + r, 3 + c, c0[r][c] * (1.0 + 0.2 * rnd()));
                set(1, 3 + r, 3 + c, c1[r][c] * (1.0 + 0.2 * rnd()));
            }
            for c in 0..4 {
                set(0, 3 + r, 8 + c, t0[r][c] * (1.0 + 0.2 * rnd()));
            }
        }
        // Tyre rows 8..12: alpha_r, alpha_f (sigma_alpha), gamma_r, gamma_f (sigma_gamma).
        let isa = 1.0 / SIGMA_ALPHA;
        let isg = 1.0 / SIGMA_GAMMA;
        // alpha_r' = -v_y / sigma - (v / sigma) alpha_r
        set(0, 8, 3, -isa);
        set(1, 8, 8, -isa);
        // alpha_f' = -(v_y + w r - c deltadot + ...) / sigma + (v / sigma) delta cos(lam)
        //            - (v / sigma) alpha_f
        set(0, 9, 3, -isa);
        set(0, 9, 4, -1.02 * isa);
        set(0, 9, 6, 0.08 * isa * (1.0 + 0.3 * rnd()));
        set(0, 9, 7, -0.3 * isa * (1.0 + 0.3 * rnd()));
        set(1, 9, 1, 0.94 * isa);
        set(1, 9, 2, 0.9 * isa * (1.0 + 0.3 * rnd()));
        set(1, 9, 9, -isa);
        // gamma' = (v / sigma) (camber - gamma'), camber = phi (+ delta sin(lam), beta)
        set(1, 10, 0, isg);
        set(1, 10, 10, -isg);
        set(1, 11, 0, isg);
        set(1, 11, 1, 0.31 * isg * (1.0 + 0.3 * rnd()));
        set(1, 11, 2, 0.95 * isg * (1.0 + 0.3 * rnd()));
        set(1, 11, 11, -isg);
        let names = vec![
            "phi", "delta", "beta", "v_y", "r", "phidot", "deltadot", "betadot", "alpha_r",
            "alpha_f", "gamma_r", "gamma_f",
        ];
        StateSpace::new(names, vec![], a, vec![]).expect("12 states, 12x12 matrices, no inputs")
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::eig::eigenvalues_dense;

    thread_local! {
        pub(super) static SWEEPS: std::cell::Cell<usize> = const { std::cell::Cell::new(0) };
        /// Lockstep groups split, by width (index 2: pairs, 4: quads).
        pub(super) static SPLITS: std::cell::Cell<[usize; 5]> = const { std::cell::Cell::new([0; 5]) };
    }

    #[test]
    #[ignore = "timing probe, run with --release --ignored --nocapture"]
    fn timing_probe() {
        use std::time::Instant;
        let ss = synthetic::extended_like(1);
        let vs: Vec<f64> = (0..1000).map(|k| 5.0 + 20.0 * k as f64 / 999.0).collect();
        let mats: Vec<[[f64; 12]; 12]> = vs
            .iter()
            .map(|&v| {
                let a = ss.state_matrix(v);
                let mut m = [[0.0; 12]; 12];
                for i in 0..12 {
                    m[i].copy_from_slice(&a[i * 12..i * 12 + 12]);
                }
                m
            })
            .collect();
        let reps = 60;
        let time = |name: &str, f: &mut dyn FnMut(&[[f64; 12]; 12])| {
            let mut best = f64::INFINITY;
            for _ in 0..reps {
                let t = Instant::now();
                for m in &mats {
                    f(std::hint::black_box(m));
                }
                best = best.min(t.elapsed().as_secs_f64());
            }
            println!("{name:>24}: {:.3} us", best / mats.len() as f64 * 1e6);
        };
        time("copy", &mut |m| {
            std::hint::black_box(*m);
        });
        time("balance", &mut |m| {
            let mut h = *m;
            std::hint::black_box(balance(&mut h, None));
        });
        time("balance+hess", &mut |m| {
            let mut h = *m;
            let (lo, hi) = balance(&mut h, None);
            hessenberg(&mut h, lo, hi);
            std::hint::black_box(h);
        });
        time("full", &mut |m| {
            std::hint::black_box(eigenvalues_fixed(m).unwrap());
        });
        {
            let mut h0 = mats[500];
            let (lo, hi) = balance(&mut h0, None);
            hessenberg(&mut h0, lo, hi);
            let rt = francis_shifts(h0[10][10], h0[10][11], h0[11][10], h0[11][11]);
            let rt = [rt.0, rt.1, rt.2, rt.3];
            let mut best = f64::INFINITY;
            for _ in 0..reps {
                let t = Instant::now();
                for _ in 0..1000 {
                    let mut h = std::hint::black_box(h0);
                    francis_sweep(&mut h, 0, 11, rt);
                    std::hint::black_box(&h);
                }
                best = best.min(t.elapsed().as_secs_f64());
            }
            println!("{:>24}: {:.3} us", "one 12x12 sweep", best / 1000.0 * 1e6);
        }
        let real = crate::extended::Extended::new(
            &crate::Bicycle::benchmark(),
            &crate::Tyre::nominal(),
            &crate::Tyre::nominal(),
            Some(&crate::Compliance::nominal()),
            0.0,
        )
        .unwrap()
        .state_space();
        let mut out = vec![Complex64::new(0.0, 0.0); 12 * 1000];
        for warm in [false, true] {
            let mut best = f64::INFINITY;
            for _ in 0..reps {
                let t = Instant::now();
                eigenvalues_sweep(&real, std::hint::black_box(&vs), warm, &mut out).unwrap();
                best = best.min(t.elapsed().as_secs_f64());
            }
            println!(
                "{:>24}: {:.3} us",
                format!("real model warm={warm}"),
                best / 1000.0 * 1e6
            );
        }
        for (name, model) in [("batch synthetic", &ss), ("batch real model", &real)] {
            let mut best = f64::INFINITY;
            for _ in 0..reps {
                let t = Instant::now();
                eigenvalues_batch(model, std::hint::black_box(&vs), &mut out).unwrap();
                best = best.min(t.elapsed().as_secs_f64());
            }
            println!("{name:>24}: {:.3} us", best / 1000.0 * 1e6);
        }
        for warm in [false, true] {
            let mut best = f64::INFINITY;
            for _ in 0..reps {
                let t = Instant::now();
                eigenvalues_sweep(&ss, std::hint::black_box(&vs), warm, &mut out).unwrap();
                best = best.min(t.elapsed().as_secs_f64());
            }
            println!(
                "{:>24}: {:.3} us",
                format!("sweep warm={warm}"),
                best / 1000.0 * 1e6
            );
        }
        SWEEPS.with(|c| c.set(0));
        for m in &mats {
            eigenvalues_fixed(m).unwrap();
        }
        println!(
            "sweeps per matrix cold: {}",
            SWEEPS.with(|c| c.get()) as f64 / 1000.0
        );
        SWEEPS.with(|c| c.set(0));
        let mut out = vec![Complex64::new(0.0, 0.0); 12 * 1000];
        eigenvalues_sweep(&ss, &vs, true, &mut out).unwrap();
        println!(
            "sweeps per matrix warm: {}",
            SWEEPS.with(|c| c.get()) as f64 / 1000.0
        );
    }

    /// Deterministic uniform numbers in [-1, 1) (xorshift64).
    struct Rng(u64);
    impl Rng {
        fn new(seed: u64) -> Self {
            Rng(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1)
        }
        fn next(&mut self) -> f64 {
            self.0 ^= self.0 << 13;
            self.0 ^= self.0 >> 7;
            self.0 ^= self.0 << 17;
            (self.0 >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        }
    }

    type Mat = nalgebra::DMatrix<f64>;

    fn random(n: usize, rng: &mut Rng, scale: f64) -> Mat {
        Mat::from_fn(n, n, |_, _| scale * rng.next())
    }

    /// A random orthogonal matrix as a product of n Householder reflectors.
    fn orthogonal(n: usize, rng: &mut Rng) -> Mat {
        let mut q = Mat::identity(n, n);
        for _ in 0..n {
            let u = nalgebra::DVector::from_fn(n, |_, _| rng.next());
            let uu = u.dot(&u);
            if uu > 0.0 {
                q -= (&q * &u) * (u.transpose() * (2.0 / uu));
            }
        }
        q
    }

    /// Q T Q^T with T block upper triangular: real eigenvalues and 2x2 blocks
    /// [[a, b], [-c, a]] (b c > 0), magnitudes log-spaced over [lo, hi], plus a strictly
    /// upper triangular coupling of relative size `coupling`. Returns the matrix and the
    /// exact eigenvalues of T.
    fn spectrum_matrix(
        n: usize,
        rng: &mut Rng,
        lo: f64,
        hi: f64,
        coupling: f64,
    ) -> (Mat, Vec<Complex64>) {
        let mut t = Mat::zeros(n, n);
        let mut ev = Vec::new();
        let mut k = 0;
        while k < n {
            let mag = lo * (hi / lo).powf(0.5 * (rng.next() + 1.0));
            let sign = if rng.next() < 0.3 { 1.0 } else { -1.0 };
            if k + 1 < n && rng.next() > 0.0 {
                let a = sign * mag * 0.5 * (rng.next() + 1.0);
                let (b, c) = (mag * (1.1 + rng.next()), mag * (1.1 + rng.next()));
                t[(k, k)] = a;
                t[(k + 1, k + 1)] = a;
                t[(k, k + 1)] = b;
                t[(k + 1, k)] = -c;
                let im = (b * c).sqrt();
                ev.push(Complex64::new(a, im));
                ev.push(Complex64::new(a, -im));
                k += 2;
            } else {
                t[(k, k)] = sign * mag;
                ev.push(Complex64::new(sign * mag, 0.0));
                k += 1;
            }
        }
        let tmax = t.amax();
        for i in 0..n {
            for j in i + 2..n {
                t[(i, j)] = coupling * tmax * rng.next();
            }
        }
        let q = orthogonal(n, rng);
        (&q * t * q.transpose(), ev)
    }

    fn row_major(a: &Mat) -> Vec<f64> {
        let n = a.nrows();
        (0..n * n).map(|k| a[(k / n, k % n)]).collect()
    }

    fn solve(a: &Mat) -> Vec<Complex64> {
        let n = a.nrows();
        let mut out = [Complex64::new(0.0, 0.0); MAX_N];
        assert_eq!(eigenvalues_small(&row_major(a), n, &mut out).unwrap(), n);
        out[..n].to_vec()
    }

    /// Largest distance from each `want` to its greedily matched `got`.
    fn match_error(got: &[Complex64], want: &[Complex64]) -> f64 {
        assert!(
            got.iter()
                .chain(want)
                .all(|z| z.re.is_finite() && z.im.is_finite()),
            "{got:?} {want:?}"
        );
        let mut used = vec![false; got.len()];
        let mut worst = 0.0f64;
        for w in want {
            let (k, d) = got
                .iter()
                .enumerate()
                .filter(|(k, _)| !used[*k])
                .map(|(k, g)| (k, (g - w).norm()))
                .fold(
                    (usize::MAX, f64::INFINITY),
                    |b, x| if x.1 < b.1 { x } else { b },
                );
            used[k] = true;
            worst = worst.max(d);
        }
        worst
    }

    /// Smallest singular value of (A - z I) over ||A||_F: the backward error of z.
    fn backward_error(a: &Mat, z: Complex64) -> f64 {
        let n = a.nrows();
        let m = nalgebra::DMatrix::<Complex64>::from_fn(n, n, |i, j| {
            Complex64::new(a[(i, j)], 0.0) - if i == j { z } else { Complex64::new(0.0, 0.0) }
        });
        m.singular_values().min() / a.norm()
    }

    #[derive(Default, Debug)]
    struct Errors {
        count: usize,
        nalgebra_failed: usize,
        vs_nalgebra: f64,
        backward: f64,
        trace: f64,
    }

    /// The structural checks (sorted, conjugate pairs exact, trace = sum) and the errors
    /// relative to ||A||_F: against nalgebra's Schur and the backward error of each value.
    fn check(a: &Mat, errs: &mut Errors, with_backward: bool) -> Vec<Complex64> {
        let n = a.nrows();
        let got = solve(a);
        let norm = a.norm().max(f64::MIN_POSITIVE);
        for w in got.windows(2) {
            assert!(
                w[0].re < w[1].re || (w[0].re == w[1].re && w[0].im >= w[1].im),
                "not sorted: {got:?}"
            );
        }
        for z in &got {
            if z.im != 0.0 {
                assert!(got.iter().any(|w| w.re == z.re && w.im == -z.im), "{got:?}");
            }
        }
        let npos = got.iter().filter(|z| z.im > 0.0).count();
        assert_eq!(npos, got.iter().filter(|z| z.im < 0.0).count());
        let sum: f64 = got.iter().map(|z| z.re).sum();
        errs.trace = errs.trace.max((sum - a.trace()).abs() / norm);
        match eigenvalues_dense(&row_major(a), n) {
            Ok(want) => errs.vs_nalgebra = errs.vs_nalgebra.max(match_error(&got, &want) / norm),
            Err(_) => errs.nalgebra_failed += 1,
        }
        if with_backward {
            for z in &got {
                errs.backward = errs.backward.max(backward_error(a, *z));
            }
        }
        errs.count += 1;
        got
    }

    fn assert_errors(name: &str, e: &Errors, vs_nalgebra: f64, backward: f64) {
        println!("{name:>28}: {e:?}");
        assert!(e.vs_nalgebra <= vs_nalgebra, "{name}: {e:?}");
        assert!(e.backward <= backward, "{name}: {e:?}");
        assert!(e.trace <= 1e-13, "{name}: {e:?}");
    }

    #[test]
    fn random_dense_matrices() {
        let mut rng = Rng::new(1);
        let mut e = Errors::default();
        for n in 1..=MAX_N {
            for k in 0..150 {
                let a = random(n, &mut rng, 10f64.powi(k % 7 - 3));
                check(&a, &mut e, k % 10 == 0);
            }
        }
        assert_errors("random dense", &e, 1e-11, 1e-14);
    }

    #[test]
    fn eigenvalue_spreads() {
        let mut rng = Rng::new(2);
        let mut e = Errors::default();
        let mut known = 0.0f64;
        for n in 2..=MAX_N {
            for k in 0..100 {
                // Coupling 0: the 2x2 blocks are the only non-normality, so the exact
                // spectrum is a fair reference; with coupling 0.1 the small eigenvalues
                // are ill conditioned and only nalgebra and the backward error are.
                let (a, ev) = spectrum_matrix(n, &mut rng, 1e-2, 3e3, 0.0);
                let got = check(&a, &mut e, k % 10 == 0);
                known = known.max(match_error(&got, &ev) / a.norm());
            }
        }
        println!("spread: worst error against the exact spectrum {known:e}");
        assert!(known < 1e-13);
        assert_errors("spread 1e-2..3e3", &e, 1e-13, 1e-14);
        let mut e = Errors::default();
        for n in 2..=MAX_N {
            for k in 0..100 {
                let (a, _) = spectrum_matrix(n, &mut rng, 1e-2, 3e3, 0.1);
                check(&a, &mut e, k % 10 == 0);
            }
        }
        // Ill-conditioned small eigenvalues (both solvers backward stable, they differ by
        // up to cond * eps).
        assert_errors("spread, coupled", &e, 1e-3, 1e-14);
    }

    #[test]
    fn repeated_and_defective_eigenvalues() {
        let mut rng = Rng::new(3);
        let mut e = Errors::default();
        for n in 2..=MAX_N {
            for k in 0..40 {
                // Normal with repeated eigenvalues: well conditioned.
                let vals = [2.0, -1.0, 2.0, 0.5, -1.0, 2.0];
                let d = Mat::from_fn(n, n, |i, j| if i == j { vals[i % 6] } else { 0.0 });
                let q = orthogonal(n, &mut rng);
                let a = &q * d * q.transpose();
                check(&a, &mut e, k % 8 == 0);
            }
        }
        assert_errors("repeated (normal)", &e, 1e-13, 1e-14);
        // Jordan blocks: eigenvalues only to eps^(1/k), but backward stable.
        let mut e = Errors::default();
        for n in 2..=MAX_N {
            for _ in 0..20 {
                let j = Mat::from_fn(n, n, |r, c| {
                    if r == c {
                        1.5
                    } else if c == r + 1 {
                        1.0
                    } else {
                        0.0
                    }
                });
                let q = orthogonal(n, &mut rng);
                check(&(&q * j * q.transpose()), &mut e, true);
            }
        }
        assert_errors("Jordan block", &e, 0.2, 1e-14);
    }

    #[test]
    fn companion_matrices() {
        let mut rng = Rng::new(4);
        let mut e = Errors::default();
        for n in 2..=MAX_N {
            for _ in 0..60 {
                // Monic polynomial from random roots of magnitude 0.1..10.
                let mut c = vec![Complex64::new(1.0, 0.0)];
                let mut k = 0;
                while k < n {
                    let r = Complex64::new(
                        10f64.powf(rng.next()) * rng.next().signum(),
                        if k + 1 < n && rng.next() > 0.0 {
                            3.0 * rng.next()
                        } else {
                            0.0
                        },
                    );
                    let roots: &[Complex64] = if r.im != 0.0 { &[r, r.conj()] } else { &[r] };
                    for rt in roots {
                        c.push(Complex64::new(0.0, 0.0));
                        for i in (1..c.len()).rev() {
                            let prev = c[i - 1];
                            c[i] -= rt * prev;
                        }
                        k += 1;
                    }
                }
                let a = Mat::from_fn(n, n, |i, j| {
                    if i == 0 {
                        -c[j + 1].re
                    } else if j + 1 == i {
                        1.0
                    } else {
                        0.0
                    }
                });
                check(&a, &mut e, true);
            }
        }
        assert_errors("companion", &e, 1e-6, 1e-14);
    }

    #[test]
    fn block_triangular_and_isolated_rows() {
        let mut rng = Rng::new(5);
        let mut e = Errors::default();
        for n in 2..=MAX_N {
            for k in 0..60 {
                let mut a = random(n, &mut rng, 1.0);
                let split = 1 + (k % (n - 1).max(1));
                for i in split..n {
                    for j in 0..split {
                        a[(i, j)] = 0.0;
                    }
                }
                if k % 3 == 0 {
                    // Isolated rows and columns for the permutation step.
                    let r = k % n;
                    for j in 0..n {
                        if j != r {
                            a[(r, j)] = 0.0;
                        }
                    }
                    let c = (k / 3) % n;
                    for i in 0..n {
                        if i != c {
                            a[(i, c)] = 0.0;
                        }
                    }
                }
                if k % 5 == 0 {
                    // Upper triangular: everything isolated.
                    a = a.upper_triangle();
                }
                check(&a, &mut e, k % 10 == 0);
            }
        }
        assert_errors("block triangular", &e, 1e-12, 1e-14);
    }

    #[test]
    fn state_space_structure() {
        let mut rng = Rng::new(6);
        let mut e = Errors::default();
        // [[0, I], [X, Y]], entries of X, Y spread over 1e-1..1e3.
        for h in 1..=MAX_N / 2 {
            let n = 2 * h;
            for k in 0..80 {
                let mut a = Mat::zeros(n, n);
                for i in 0..h {
                    a[(i, h + i)] = 1.0;
                    for j in 0..n {
                        a[(h + i, j)] = rng.next() * 10f64.powf(2.0 * rng.next() + 1.0);
                    }
                }
                check(&a, &mut e, k % 10 == 0);
            }
        }
        assert_errors("[[0, I], [X, Y]]", &e, 1e-12, 1e-14);
        // The extended-model-like 12x12 (and its 10x10 rigid-front cut) along speed.
        let mut e = Errors::default();
        for seed in 1..=4 {
            let ss = synthetic::extended_like(seed);
            for k in 0..=100 {
                let v = 0.25 * k as f64;
                let a12 = Mat::from_row_slice(12, 12, &ss.state_matrix(v));
                check(&a12, &mut e, k % 10 == 0);
                let keep: Vec<usize> = (0..12).filter(|&q| q != 2 && q != 7).collect();
                let a10 = Mat::from_fn(10, 10, |i, j| a12[(keep[i], keep[j])]);
                check(&a10, &mut e, k % 10 == 0);
            }
        }
        assert_errors("extended-like 12/10", &e, 1e-12, 1e-14);
        // The real extended model (benchmark bicycle, nominal tyres and compliance),
        // compliant (12 states) and rigid front (10 states), 0..25 m/s.
        let mut e = Errors::default();
        let (bike, tyre) = (crate::Bicycle::benchmark(), crate::Tyre::nominal());
        let comp = crate::Compliance::nominal();
        for compliance in [Some(&comp), None] {
            let model = crate::extended::Extended::new(&bike, &tyre, &tyre, compliance, 0.0)
                .unwrap()
                .state_space();
            for k in 0..=250 {
                let a = Mat::from_row_slice(model.n, model.n, &model.state_matrix(0.1 * k as f64));
                check(&a, &mut e, k % 25 == 0);
            }
        }
        assert_errors("extended model 12/10", &e, 1e-12, 1e-14);
    }

    #[test]
    fn special_matrices() {
        let mut e = Errors::default();
        for n in 1..=MAX_N {
            check(&Mat::zeros(n, n), &mut e, true);
            check(&Mat::identity(n, n), &mut e, true);
            check(
                &Mat::from_fn(n, n, |i, j| if i == j { i as f64 - 3.0 } else { 0.0 }),
                &mut e,
                true,
            );
            // Cyclic shift: eigenvalues the n-th roots of unity; the Francis shifts are
            // all zero, only the exceptional shifts make progress.
            let p = Mat::from_fn(n, n, |i, j| if i == (j + 1) % n { 1.0 } else { 0.0 });
            let got = check(&p, &mut e, true);
            for z in &got {
                assert!((z.norm() - 1.0).abs() < 1e-13, "{got:?}");
            }
            // Extreme but finite scales, exactly rescaled.
            let mut rng = Rng::new(n as u64);
            let a = random(n, &mut rng, 1.0);
            let base = solve(&a);
            for s in [1e-300, 1e-200, 1e200, 1e300] {
                let got = solve(&(&a * s));
                for (g, b) in got.iter().zip(&base) {
                    assert!((g / s - b).norm() <= 1e-12 * a.norm(), "{s}: {got:?}");
                }
            }
            // Subnormal entries.
            let mut a = random(n, &mut rng, 1.0);
            a[(n - 1, 0)] = 1e-310;
            check(&a, &mut e, true);
        }
        assert_errors("special", &e, 1e-12, 1e-14);
    }

    #[test]
    fn errors_and_stress_never_panic() {
        let mut out = [Complex64::new(0.0, 0.0); MAX_N];
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let mut a = [1.0; 9];
            a[4] = bad;
            assert!(matches!(
                eigenvalues_small(&a, 3, &mut out),
                Err(BikestabError::Numerical(_))
            ));
        }
        assert!(matches!(
            eigenvalues_small(&[0.0; 169], 13, &mut out),
            Err(BikestabError::Shape(_))
        ));
        assert!(matches!(
            eigenvalues_small(&[0.0; 8], 3, &mut out),
            Err(BikestabError::Shape(_))
        ));
        assert!(matches!(
            eigenvalues_small(&[0.0; 16], 4, &mut out[..3]),
            Err(BikestabError::Shape(_))
        ));
        assert_eq!(eigenvalues_small(&[], 0, &mut out), Ok(0));
        // Wild dynamic ranges inside one matrix: Ok with finite values, or Err.
        let mut rng = Rng::new(7);
        let mut n_err = 0;
        for k in 0..3000 {
            let n = 1 + k % MAX_N;
            let a: Vec<f64> = (0..n * n)
                .map(|_| {
                    let x = rng.next();
                    if x.abs() < 0.3 {
                        0.0
                    } else {
                        x * 10f64.powi((300.0 * rng.next()) as i32)
                    }
                })
                .collect();
            match eigenvalues_small(&a, n, &mut out) {
                Ok(_) => assert!(out[..n]
                    .iter()
                    .all(|z| z.re.is_finite() && z.im.is_finite())),
                Err(BikestabError::Numerical(_)) => n_err += 1,
                Err(e) => panic!("{e}"),
            }
        }
        // Entries spread over 1e-300..1e300 underflow after any scaling; a few such
        // matrices exhaust the iteration limit, which must surface as an Err.
        println!("wild ranges: {n_err} of 3000 returned Err");
        assert!(n_err < 100);
    }

    #[test]
    fn warm_start_matches_cold() {
        let mut worst = 0.0f64;
        for seed in 1..=3 {
            let ss = synthetic::extended_like(seed);
            let vs: Vec<f64> = (0..=500).map(|k| 0.05 * k as f64).collect();
            let mut cold = vec![Complex64::new(0.0, 0.0); 12 * vs.len()];
            let mut warm = cold.clone();
            eigenvalues_sweep(&ss, &vs, false, &mut cold).unwrap();
            eigenvalues_sweep(&ss, &vs, true, &mut warm).unwrap();
            for (k, &v) in vs.iter().enumerate() {
                let norm = Mat::from_row_slice(12, 12, &ss.state_matrix(v)).norm();
                let (c, w) = (&cold[12 * k..12 * k + 12], &warm[12 * k..12 * k + 12]);
                worst = worst.max(match_error(w, c) / norm);
                let mut one = [Complex64::new(0.0, 0.0); 12];
                eigenvalues_small(&ss.state_matrix(v), 12, &mut one).unwrap();
                assert_eq!(&one[..], c, "sweep and single solve agree exactly");
            }
        }
        println!("warm vs cold: {worst:e}");
        assert!(worst < 1e-13);
        // Bad, partial, non-finite or too many shifts still give accurate results.
        let mut rng = Rng::new(8);
        let mut e = Errors::default();
        for n in 1..=MAX_N {
            for k in 0..50 {
                let a = random(n, &mut rng, 1.0);
                let shifts: Vec<Complex64> = (0..(k % 20))
                    .map(|q| match q % 4 {
                        0 => Complex64::new(f64::NAN, 0.0),
                        1 => Complex64::new(1e6 * rng.next(), 0.0),
                        _ => Complex64::new(rng.next(), rng.next()),
                    })
                    .collect();
                let mut out = [Complex64::new(0.0, 0.0); MAX_N];
                eigenvalues_small_with_shifts(&row_major(&a), n, &shifts, &mut out).unwrap();
                let want = eigenvalues_dense(&row_major(&a), n).unwrap();
                e.vs_nalgebra = e.vs_nalgebra.max(match_error(&out[..n], &want) / a.norm());
                e.count += 1;
            }
        }
        assert_errors("bad warm shifts", &e, 1e-11, 1.0);
    }

    #[test]
    fn batch_matches_single_solves_and_nalgebra() {
        let (bike, tyre) = (crate::Bicycle::benchmark(), crate::Tyre::nominal());
        let comp = crate::Compliance::nominal();
        let mut models: Vec<StateSpace> = (1..=4).map(synthetic::extended_like).collect();
        for compliance in [Some(&comp), None] {
            models.push(
                crate::extended::Extended::new(&bike, &tyre, &tyre, compliance, 0.3)
                    .unwrap()
                    .state_space(),
            );
        }
        // 0..30 m/s in 0.1 steps, an odd count (the last speed is solved alone).
        let vs: Vec<f64> = (0..=300).map(|k| 0.1 * k as f64).collect();
        let (mut vs_single, mut vs_nalgebra) = (0.0f64, 0.0f64);
        for ss in &models {
            let n = ss.n;
            let mut out = vec![Complex64::new(0.0, 0.0); n * vs.len()];
            eigenvalues_batch(ss, &vs, &mut out).unwrap();
            for (k, &v) in vs.iter().enumerate() {
                let a = ss.state_matrix(v);
                let norm = Mat::from_row_slice(n, n, &a).norm();
                let got = &out[n * k..n * (k + 1)];
                for w in got.windows(2) {
                    assert!(w[0].re < w[1].re || (w[0].re == w[1].re && w[0].im >= w[1].im));
                }
                for z in got.iter().filter(|z| z.im != 0.0) {
                    assert!(got.iter().any(|w| w.re == z.re && w.im == -z.im), "{got:?}");
                }
                let sum: f64 = got.iter().map(|z| z.re).sum();
                let trace: f64 = (0..n).map(|i| a[i * n + i]).sum();
                assert!((sum - trace).abs() <= 1e-13 * norm, "trace at {v}");
                let mut one = [Complex64::new(0.0, 0.0); MAX_N];
                eigenvalues_small(&a, n, &mut one).unwrap();
                vs_single = vs_single.max(match_error(got, &one[..n]) / norm);
                let want = eigenvalues_dense(&a, n).unwrap();
                vs_nalgebra = vs_nalgebra.max(match_error(got, &want) / norm);
            }
            // Bit-identical for any order and split: reversed, and one speed per call.
            let rev: Vec<f64> = vs.iter().rev().copied().collect();
            let mut out_rev = vec![Complex64::new(0.0, 0.0); n * vs.len()];
            eigenvalues_batch(ss, &rev, &mut out_rev).unwrap();
            for k in 0..vs.len() {
                let j = vs.len() - 1 - k;
                assert_eq!(out[n * k..n * (k + 1)], out_rev[n * j..n * (j + 1)]);
                let mut single = vec![Complex64::new(0.0, 0.0); n];
                eigenvalues_batch(ss, &vs[k..=k], &mut single).unwrap();
                assert_eq!(out[n * k..n * (k + 1)], single[..]);
            }
            // Calls of 2, 3, 5 and 7 speeds (pairs and singles only, one quad and the
            // rest), and a shuffled order (other quads, pairs, splits): the same bits.
            for size in [2, 3, 5, 7] {
                let mut part = vec![Complex64::new(0.0, 0.0); n * vs.len()];
                for (c, o) in vs.chunks(size).zip(part.chunks_mut(n * size)) {
                    eigenvalues_batch(ss, c, o).unwrap();
                }
                assert_eq!(out, part, "calls of {size} speeds");
            }
            let perm: Vec<usize> = (0..vs.len()).map(|k| (k * 97) % vs.len()).collect();
            let shuffled: Vec<f64> = perm.iter().map(|&k| vs[k]).collect();
            let mut out_sh = vec![Complex64::new(0.0, 0.0); n * vs.len()];
            eigenvalues_batch(ss, &shuffled, &mut out_sh).unwrap();
            for (j, &k) in perm.iter().enumerate() {
                assert_eq!(out[n * k..n * (k + 1)], out_sh[n * j..n * (j + 1)]);
            }
        }
        // The comparisons above went through group splits (quads only where the CPU has
        // AVX2), so the regrouping paths were checked too.
        let splits = SPLITS.with(|c| c.get());
        println!("group splits (pairs, quads): {}, {}", splits[2], splits[4]);
        assert!(splits[2] > 0, "{splits:?}");
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            assert!(splits[4] > 0, "{splits:?}");
        }
        println!("batch vs single solves {vs_single:e}, vs nalgebra {vs_nalgebra:e}");
        assert!(vs_single < 1e-13, "{vs_single:e}");
        assert!(vs_nalgebra < 1e-12, "{vs_nalgebra:e}");
        // Wrong output size, non-finite speeds.
        let ss = &models[0];
        assert!(matches!(
            eigenvalues_batch(ss, &[1.0], &mut [Complex64::new(0.0, 0.0); 11]),
            Err(BikestabError::Shape(_))
        ));
        let mut out = vec![Complex64::new(0.0, 0.0); 24];
        assert!(matches!(
            eigenvalues_batch(ss, &[1.0, f64::NAN], &mut out),
            Err(BikestabError::Numerical(_))
        ));
    }

    #[test]
    fn fixed_and_dynamic_agree() {
        let ss = synthetic::extended_like(9);
        let a = ss.state_matrix(7.0);
        let mut m = [[0.0; 12]; 12];
        for i in 0..12 {
            m[i].copy_from_slice(&a[12 * i..12 * i + 12]);
        }
        let mut out = [Complex64::new(0.0, 0.0); 12];
        eigenvalues_small(&a, 12, &mut out).unwrap();
        assert_eq!(eigenvalues_fixed(&m).unwrap(), out);
    }
}
