//! The order of computed roots and eigenvalues: real part ascending, then imaginary
//! part descending, so that each conjugate pair lists `+im` first. One definition for
//! every eigenvalue path (the Whipple quartic and nalgebra's Schur form in `eig`, the
//! fixed-size kernel in `hqr`): a leaf module that both use, so neither depends on the
//! other for it.

use num_complex::Complex64;

/// The scale of a spectrum `z` [1/s]: its largest modulus, at least 1. The dead band of a
/// numerically zero real part (`|Re lambda| <= 1e-11` of it: `modes::ZERO_BAND`) and the
/// tracking's distance scales are relative to it.
pub(crate) fn spectrum_scale(z: &[Complex64]) -> f64 {
    z.iter().fold(1.0_f64, |s, z| s.max(z.norm_sqr().sqrt()))
}

/// The order of [`sort_roots`] for finite values: real part ascending, then imaginary
/// part descending (plain IEEE comparisons, so `-0.0` and `0.0` tie; either order is the
/// same number).
#[inline(always)]
pub(crate) fn root_less(x: Complex64, y: Complex64) -> bool {
    x.re < y.re || (x.re == y.re && x.im > y.im)
}

/// Sort by real part ascending, then imaginary part descending (pairs: `+im` first).
pub fn sort_roots(z: &mut [Complex64]) {
    z.sort_by(|x, y| x.re.total_cmp(&y.re).then(y.im.total_cmp(&x.im)));
}

/// [`sort_roots`] for four values by the optimal five-comparator sorting network
/// (Knuth, TAOCP vol. 3, 5.3.4): `(0,1) (2,3) (0,2) (1,3) (1,2)`: straight-line code
/// with no calls and well-predicted branches along a speed sweep. For finite values the
/// result is that of [`sort_roots`] (up to the order of `-0.0` and `0.0`).
#[inline(always)]
pub(crate) fn sort4(z: &mut [Complex64; 4]) {
    for (i, j) in [(0, 1), (2, 3), (0, 2), (1, 3), (1, 2)] {
        if root_less(z[j], z[i]) {
            z.swap(i, j);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sort4_matches_the_general_sort() {
        // Ties on the real part (conjugate pairs, repeated values) included.
        let vals = [-2.0, -0.5, 0.0, 0.5, 3.0];
        let mut n = 0;
        for i in 0..5usize.pow(8) {
            let mut k = i;
            let mut digit = || {
                let d = vals[k % 5];
                k /= 5;
                d
            };
            let mut z = [Complex64::new(0.0, 0.0); 4];
            for zk in z.iter_mut() {
                *zk = Complex64::new(digit(), digit());
            }
            let mut want = z;
            sort_roots(&mut want);
            sort4(&mut z);
            assert_eq!(z, want);
            n += 1;
        }
        assert_eq!(n, 390_625);
    }
}
