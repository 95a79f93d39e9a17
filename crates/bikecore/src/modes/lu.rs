//! LU factorisation (real or complex), inverse iteration for right eigenvectors, their
//! normalisation and their similarity (the modal assurance criterion).

use num_complex::Complex64 as C;
use std::ops::{Div, Mul, Sub, SubAssign};

/// The arithmetic of [`lu_in_place`] and [`lu_solve`]: `f64` (a real shift, a real
/// matrix) or `Complex64`.
pub(super) trait Field:
    Copy + PartialEq + Sub<Output = Self> + Mul<Output = Self> + Div<Output = Self> + SubAssign
{
    /// The zero of the field.
    const ZERO: Self;
    /// `|x|^2`.
    fn modulus_sq(self) -> f64;
    /// The real number `x` in the field.
    fn real(x: f64) -> Self;
    /// `1 / x` (for `Complex64`, `num_complex`'s `inv`).
    fn recip(self) -> Self;
}

impl Field for f64 {
    const ZERO: Self = 0.0;
    fn modulus_sq(self) -> f64 {
        self * self
    }
    fn real(x: f64) -> Self {
        x
    }
    fn recip(self) -> Self {
        1.0 / self
    }
}

impl Field for C {
    const ZERO: Self = C::new(0.0, 0.0);
    fn modulus_sq(self) -> f64 {
        self.norm_sqr()
    }
    fn real(x: f64) -> Self {
        C::new(x, 0.0)
    }
    fn recip(self) -> Self {
        self.inv()
    }
}

/// LU factorisation with partial pivoting of a row-major `n x n` matrix, in place (unit
/// lower L below the diagonal, U on and above); pivots smaller than `tiny` are replaced by
/// `tiny` (so a singular matrix gives a usable inverse-iteration solve).
pub(super) fn lu_in_place<T: Field>(m: &mut [T], n: usize, piv: &mut [usize], tiny: f64) {
    let m = &mut m[..n * n];
    for k in 0..n {
        let mut p = k;
        let mut best = m[k * n + k].modulus_sq();
        for i in k + 1..n {
            let x = m[i * n + k].modulus_sq();
            if x > best {
                best = x;
                p = i;
            }
        }
        piv[k] = p;
        // the pivot row and the rows below it as slices, so that the updates need no
        // bounds checks (the same operations in the same order as indexing)
        let (top, below) = m.split_at_mut((k + 1) * n);
        let row_k = &mut top[k * n..];
        if p != k {
            row_k.swap_with_slice(&mut below[(p - k - 1) * n..(p - k) * n]);
        }
        if row_k[k].modulus_sq().sqrt() < tiny {
            row_k[k] = T::real(tiny);
        }
        let inv = row_k[k].recip();
        let u = &row_k[k + 1..];
        for row_i in below.chunks_exact_mut(n) {
            let f = row_i[k] * inv;
            row_i[k] = f;
            if f != T::ZERO {
                for (x, &u) in row_i[k + 1..].iter_mut().zip(u) {
                    *x -= f * u;
                }
            }
        }
    }
}

/// Solve `L U x = P b` in place after [`lu_in_place`].
pub(super) fn lu_solve<T: Field>(m: &[T], n: usize, piv: &[usize], x: &mut [T]) {
    let x = &mut x[..n];
    for k in 0..n {
        x.swap(k, piv[k]);
    }
    for (i, row) in m.chunks_exact(n).take(n).enumerate() {
        let mut s = x[i];
        for (l, &xj) in row[..i].iter().zip(&x[..i]) {
            s -= *l * xj;
        }
        x[i] = s;
    }
    for (i, row) in m.chunks_exact(n).take(n).enumerate().rev() {
        let mut s = x[i];
        for (u, &xj) in row[i + 1..].iter().zip(&x[i + 1..]) {
            s -= *u * xj;
        }
        x[i] = s / row[i];
    }
}

/// Right eigenvector `x` of `A x = lambda x` (A row-major `n x n`) by two steps of
/// inverse iteration `(A - lambda I) x_{k+1} = x_k` on one LU factorisation (near-zero
/// pivots replaced by `eps ||A||`), from a fixed complex start vector. A real `lambda` is
/// factorised in real arithmetic, the start vector's real and imaginary parts solved as two
/// real right-hand sides (the same iteration at a quarter of the complex arithmetic).
/// Normalised so that its largest component is exactly 1. For `n <= 12` the matrix is a
/// fixed-size array on the stack (`lu_fixed`, `solve_fixed`): the same operations in
/// the same order, so the same bits, with constant loop bounds and no allocation but the
/// result's.
pub fn eigenvector(a: &[f64], n: usize, lambda: C) -> Vec<C> {
    let tiny = pivot_floor(a, lambda);
    macro_rules! fixed {
        ($($k:literal)*) => {
            match n {
                $($k if lambda.im == 0.0 => return real_fixed::<$k>(a, lambda.re, tiny),)*
                $($k => return complex_fixed::<$k>(a, lambda, tiny),)*
                _ => {}
            }
        };
    }
    fixed!(1 2 3 4 5 6 7 8 9 10 11 12);
    if lambda.im == 0.0 {
        real_iteration(a, n, lambda.re, tiny)
    } else {
        complex_iteration(a, n, lambda, tiny)
    }
}

/// The pivots of [`eigenvector`]'s LU below `eps max(|lambda|, max |a_ij|)` are replaced by it.
fn pivot_floor(a: &[f64], lambda: C) -> f64 {
    let norm = a
        .iter()
        .fold(lambda.norm_sqr().sqrt(), |s, x| s.max(x.abs()))
        .max(1e-300);
    f64::EPSILON * norm
}

/// [`lu_in_place`] on a fixed-size matrix: the same operations in the same order (so the
/// same bits), with the loop bounds known at compile time and the matrix on the stack.
fn lu_fixed<T: Field, const N: usize>(m: &mut [[T; N]; N], piv: &mut [usize; N], tiny: f64) {
    for k in 0..N {
        let mut p = k;
        let mut best = m[k][k].modulus_sq();
        for i in k + 1..N {
            let x = m[i][k].modulus_sq();
            if x > best {
                best = x;
                p = i;
            }
        }
        piv[k] = p;
        m.swap(k, p);
        if m[k][k].modulus_sq().sqrt() < tiny {
            m[k][k] = T::real(tiny);
        }
        let inv = m[k][k].recip();
        let u = m[k];
        for row in &mut m[k + 1..] {
            let f = row[k] * inv;
            row[k] = f;
            if f != T::ZERO {
                for j in k + 1..N {
                    row[j] -= f * u[j];
                }
            }
        }
    }
}

/// [`lu_solve`] after [`lu_fixed`] for `R` right-hand sides at once, each with the
/// operations (and so the bits) of its own [`lu_solve`].
fn solve_fixed<T: Field, const N: usize, const R: usize>(
    m: &[[T; N]; N],
    piv: &[usize; N],
    x: &mut [[T; N]; R],
) {
    for xr in x.iter_mut() {
        for k in 0..N {
            xr.swap(k, piv[k]);
        }
    }
    for i in 0..N {
        for xr in x.iter_mut() {
            let mut s = xr[i];
            for j in 0..i {
                s -= m[i][j] * xr[j];
            }
            xr[i] = s;
        }
    }
    for i in (0..N).rev() {
        for xr in x.iter_mut() {
            let mut s = xr[i];
            for j in i + 1..N {
                s -= m[i][j] * xr[j];
            }
            xr[i] = s / m[i][i];
        }
    }
}

/// [`shifted_lu`] for `n = N` on the stack: the LU ([`lu_fixed`]) of `a - shift I` (`a`
/// row-major `N x N`) and its pivots.
fn shifted_lu_fixed<T: Field, const N: usize>(
    a: &[f64],
    shift: T,
    tiny: f64,
) -> ([[T; N]; N], [usize; N]) {
    let mut m: [[T; N]; N] =
        std::array::from_fn(|i| std::array::from_fn(|j| T::real(a[i * N + j])));
    for (i, row) in m.iter_mut().enumerate() {
        row[i] -= shift;
    }
    let mut piv = [0; N];
    lu_fixed(&mut m, &mut piv, tiny);
    (m, piv)
}

/// [`complex_iteration`] for `n = N` on the stack: the same bits.
fn complex_fixed<const N: usize>(a: &[f64], lambda: C, tiny: f64) -> Vec<C> {
    let (m, piv) = shifted_lu_fixed::<C, N>(a, lambda, tiny);
    let start = start_vector(N);
    let mut x = [std::array::from_fn(|i| start[i])];
    for _ in 0..2 {
        solve_fixed(&m, &piv, &mut x);
        normalise_max(&mut x[0]);
    }
    x[0].to_vec()
}

/// [`real_iteration`] for `n = N` on the stack, the two right-hand sides in one pass: the
/// same bits.
fn real_fixed<const N: usize>(a: &[f64], shift: f64, tiny: f64) -> Vec<C> {
    let (m, piv) = shifted_lu_fixed::<f64, N>(a, shift, tiny);
    let mut x: [C; N] = {
        let start = start_vector(N);
        std::array::from_fn(|i| start[i])
    };
    for _ in 0..2 {
        let mut ri = [x.map(|z| z.re), x.map(|z| z.im)];
        solve_fixed(&m, &piv, &mut ri);
        x = std::array::from_fn(|i| C::new(ri[0][i], ri[1][i]));
        normalise_max(&mut x);
    }
    x.to_vec()
}

/// The fixed start vector of [`eigenvector`]'s inverse iteration.
fn start_vector(n: usize) -> Vec<C> {
    (0..n)
        .map(|i| {
            C::new(
                1.0 + 0.31 * i as f64 / n as f64,
                0.17 * ((i % 3) as f64 - 1.0),
            )
        })
        .collect()
}

/// The LU factorisation ([`lu_in_place`], pivots below `tiny` replaced) of `m - shift I`
/// (`m` row-major `n x n`) and its pivots.
fn shifted_lu<T: Field>(mut m: Vec<T>, n: usize, shift: T, tiny: f64) -> (Vec<T>, Vec<usize>) {
    for i in 0..n {
        m[i * n + i] -= shift;
    }
    let mut piv = vec![0; n];
    lu_in_place(&mut m, n, &mut piv, tiny);
    (m, piv)
}

/// [`eigenvector`]'s two steps on the complex LU of `A - lambda I` (pivots below `tiny`
/// replaced).
fn complex_iteration(a: &[f64], n: usize, lambda: C, tiny: f64) -> Vec<C> {
    let (m, piv) = shifted_lu(a.iter().map(|&x| C::new(x, 0.0)).collect(), n, lambda, tiny);
    let mut x = start_vector(n);
    for _ in 0..2 {
        lu_solve(&m, n, &piv, &mut x);
        normalise_max(&mut x);
    }
    x
}

/// [`eigenvector`]'s two steps for a real `shift`: the real LU of `A - shift I`, the start
/// vector's real and imaginary parts solved as two real right-hand sides.
fn real_iteration(a: &[f64], n: usize, shift: f64, tiny: f64) -> Vec<C> {
    let (m, piv) = shifted_lu(a.to_vec(), n, shift, tiny);
    let mut x = start_vector(n);
    let (mut re, mut im) = (vec![0.0; n], vec![0.0; n]);
    for _ in 0..2 {
        for (z, (r, i)) in x.iter().zip(re.iter_mut().zip(im.iter_mut())) {
            (*r, *i) = (z.re, z.im);
        }
        lu_solve(&m, n, &piv, &mut re);
        lu_solve(&m, n, &piv, &mut im);
        for (z, (&r, &i)) in x.iter_mut().zip(re.iter().zip(&im)) {
            *z = C::new(r, i);
        }
        normalise_max(&mut x);
    }
    x
}

/// Divide by the component of largest modulus (the first of equal ones).
pub fn normalise_max(x: &mut [C]) {
    let mut k = 0;
    for i in 1..x.len() {
        if x[i].norm_sqr() > x[k].norm_sqr() {
            k = i;
        }
    }
    let s = x[k];
    if s.norm_sqr() > 0.0 && s.is_finite() {
        let inv = s.inv();
        for xi in x.iter_mut() {
            *xi *= inv;
        }
        x[k] = C::new(1.0, 0.0);
    }
}

/// Modal assurance criterion `|x^H y|^2 / (|x|^2 |y|^2)` in [0, 1].
pub fn mac(x: &[C], y: &[C]) -> f64 {
    let (mut xy, mut xx, mut yy) = (C::new(0.0, 0.0), 0.0, 0.0);
    for (a, b) in x.iter().zip(y) {
        xy += a.conj() * b;
        xx += a.norm_sqr();
        yy += b.norm_sqr();
    }
    if xx == 0.0 || yy == 0.0 {
        0.0
    } else {
        xy.norm_sqr() / (xx * yy)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_real_shift_in_real_arithmetic_is_the_complex_iteration() {
        // A 4x4 with real eigenvalues 1, 2 (a Jordan-free pair near each other) and a
        // complex pair: the real path and the complex one give the same vector, and it is
        // an eigenvector.
        let a = [
            2.0, 1.0, 0.0, 0.5, //
            0.0, 1.0, 0.3, 0.0, //
            0.0, 0.0, 0.0, -3.0, //
            0.0, 0.0, 3.0, 0.0,
        ];
        for lam in [C::new(2.0, 0.0), C::new(1.0, 0.0), C::new(2.0 + 1e-9, 0.0)] {
            let x = eigenvector(&a, 4, lam);
            let tiny = f64::EPSILON * 3.0;
            let y = complex_iteration(&a, 4, lam, tiny);
            assert_eq!(x, real_iteration(&a, 4, lam.re, tiny));
            for (p, q) in x.iter().zip(&y) {
                assert!((p - q).norm() < 1e-13, "{lam}: {p} vs {q}");
            }
            for i in 0..4 {
                let ax: C = (0..4).map(|j| x[j] * a[i * 4 + j]).sum();
                assert!((ax - lam * x[i]).norm() < 1e-8, "{lam}");
            }
        }
        // a complex shift takes the complex path unchanged
        let lam = C::new(0.0, 3.0);
        assert_eq!(
            eigenvector(&a, 4, lam),
            complex_iteration(&a, 4, lam, f64::EPSILON * 3.0)
        );
    }

    #[test]
    fn the_stack_path_gives_the_bits_of_the_slice_path() {
        // `eigenvector` takes `real_fixed` / `complex_fixed` for n <= 12: on the extended
        // model (12 states, and 10 with a rigid front) at speeds from creep to fast, for
        // every eigenvalue, and on a dense 5x5 whose first column is zero (an exact zero
        // eigenvalue: a zero pivot, replaced by the floor), the vector is bit for bit the
        // one of `real_iteration` / `complex_iteration`.
        let (bike, tyre) = (crate::Bicycle::benchmark(), crate::Tyre::nominal());
        let comp = crate::Compliance::nominal();
        let mut cases: Vec<(Vec<f64>, usize)> = vec![];
        for compliance in [Some(&comp), None] {
            let ss = crate::extended::Extended::new(&bike, &tyre, &tyre, compliance, 0.0)
                .unwrap()
                .state_space();
            for v in [0.05, 0.8, 4.3, 12.0, 25.0] {
                cases.push((ss.state_matrix(v), ss.n));
            }
        }
        let dense: Vec<f64> = (0..25)
            .map(|k| {
                if k % 5 == 0 {
                    0.0
                } else {
                    ((k * 37 % 23) as f64 - 11.0) / 7.0
                }
            })
            .collect();
        cases.push((dense, 5));
        let (mut real, mut complex) = (0, 0);
        for (a, n) in &cases {
            for lam in crate::modes::eigenvalues_of(a, *n).unwrap() {
                let tiny = pivot_floor(a, lam);
                let want = if lam.im == 0.0 {
                    real += 1;
                    real_iteration(a, *n, lam.re, tiny)
                } else {
                    complex += 1;
                    complex_iteration(a, *n, lam, tiny)
                };
                let got = eigenvector(a, *n, lam);
                let same = got.iter().zip(&want).all(|(p, q)| {
                    p.re.to_bits() == q.re.to_bits() && p.im.to_bits() == q.im.to_bits()
                });
                assert!(same, "n = {n}, lambda = {lam}: {got:?} vs {want:?}");
            }
        }
        assert!(
            real >= 20 && complex >= 20,
            "{real} real, {complex} complex"
        );
    }

    #[test]
    fn lu_with_row_swaps_solves_real_and_complex_systems() {
        // Partial pivoting swaps rows 0 and 3, then 1 and 3, then 2 and 3 (non-adjacent
        // rows: the slices of `lu_in_place`); the solution of `A x = b` for a known `x` is
        // recovered to rounding, in real and in complex arithmetic.
        let a = [
            0.1, 2.0, -1.0, 0.5, //
            0.3, 0.2, 4.0, -1.0, //
            -0.2, 1.0, 0.5, 3.0, //
            5.0, -1.0, 0.7, 0.2,
        ];
        let x = [1.0, -2.0, 0.5, 3.0];
        let b: Vec<f64> = (0..4)
            .map(|i| (0..4).map(|j| a[i * 4 + j] * x[j]).sum())
            .collect();
        let (mut m, mut piv) = (a.to_vec(), vec![0; 4]);
        lu_in_place(&mut m, 4, &mut piv, 1e-300);
        assert_eq!(piv, vec![3, 3, 3, 3]); // LAPACK dgetrf (scipy.linalg.lu_factor) gives the same
        let mut y = b.clone();
        lu_solve(&m, 4, &piv, &mut y);
        for (p, q) in y.iter().zip(&x) {
            assert!((p - q).abs() < 1e-14, "{y:?}");
        }
        // the same system shifted by i: (A - i I) z = b - i x has the solution x
        let mut mc: Vec<C> = a.iter().map(|&v| C::new(v, 0.0)).collect();
        for i in 0..4 {
            mc[i * 4 + i] -= C::new(0.0, 1.0);
        }
        let mut zc: Vec<C> = (0..4).map(|i| C::new(b[i], -x[i])).collect();
        lu_in_place(&mut mc, 4, &mut piv, 1e-300);
        lu_solve(&mc, 4, &piv, &mut zc);
        for (p, q) in zc.iter().zip(&x) {
            assert!((p - C::new(*q, 0.0)).norm() < 1e-14, "{zc:?}");
        }
    }
}
