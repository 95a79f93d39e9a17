//! Complex LU factorisation, inverse iteration for right eigenvectors, their
//! normalisation and their similarity (the modal assurance criterion).

use num_complex::Complex64 as C;

/// Complex LU factorisation with partial pivoting of a row-major `n x n` matrix, in
/// place (unit lower L below the diagonal, U on and above); pivots smaller than `tiny`
/// are replaced by `tiny` (so a singular matrix gives a usable inverse-iteration solve).
pub(super) fn lu_in_place(m: &mut [C], n: usize, piv: &mut [usize], tiny: f64) {
    for k in 0..n {
        let mut p = k;
        let mut best = m[k * n + k].norm_sqr();
        for i in k + 1..n {
            let x = m[i * n + k].norm_sqr();
            if x > best {
                best = x;
                p = i;
            }
        }
        piv[k] = p;
        if p != k {
            for j in 0..n {
                m.swap(k * n + j, p * n + j);
            }
        }
        if m[k * n + k].norm_sqr().sqrt() < tiny {
            m[k * n + k] = C::new(tiny, 0.0);
        }
        let inv = m[k * n + k].inv();
        for i in k + 1..n {
            let f = m[i * n + k] * inv;
            m[i * n + k] = f;
            if f != C::new(0.0, 0.0) {
                for j in k + 1..n {
                    let u = m[k * n + j];
                    m[i * n + j] -= f * u;
                }
            }
        }
    }
}

/// Solve `L U x = P b` in place after [`lu_in_place`].
pub(super) fn lu_solve(m: &[C], n: usize, piv: &[usize], x: &mut [C]) {
    for k in 0..n {
        x.swap(k, piv[k]);
    }
    for i in 0..n {
        let mut s = x[i];
        for j in 0..i {
            s -= m[i * n + j] * x[j];
        }
        x[i] = s;
    }
    for i in (0..n).rev() {
        let mut s = x[i];
        for j in i + 1..n {
            s -= m[i * n + j] * x[j];
        }
        x[i] = s / m[i * n + i];
    }
}

/// Right eigenvector `x` of `A x = lambda x` (A row-major `n x n`) by two steps of
/// inverse iteration `(A - lambda I) x_{k+1} = x_k` on one complex LU factorisation
/// (near-zero pivots replaced by `eps ||A||`), from a fixed start vector. Normalised so
/// that its largest component is exactly 1.
pub fn eigenvector(a: &[f64], n: usize, lambda: C) -> Vec<C> {
    let mut m: Vec<C> = a.iter().map(|&x| C::new(x, 0.0)).collect();
    let norm = a
        .iter()
        .fold(lambda.norm_sqr().sqrt(), |s, x| s.max(x.abs()))
        .max(1e-300);
    for i in 0..n {
        m[i * n + i] -= lambda;
    }
    let mut piv = vec![0; n];
    lu_in_place(&mut m, n, &mut piv, f64::EPSILON * norm);
    let mut x: Vec<C> = (0..n)
        .map(|i| {
            C::new(
                1.0 + 0.31 * i as f64 / n as f64,
                0.17 * ((i % 3) as f64 - 1.0),
            )
        })
        .collect();
    for _ in 0..2 {
        lu_solve(&m, n, &piv, &mut x);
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
