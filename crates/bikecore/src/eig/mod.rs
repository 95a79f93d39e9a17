//! Eigenvalues, batched over speeds and parameter sets.
//!
//! Three paths:
//! - [`quartic_roots`] (in `quartic`): the 4x4 Whipple state matrix through its
//!   characteristic quartic `s^4 + a3 s^3 + a2 s^2 + a1 s + a0` (coefficients polynomial in
//!   v, see [`crate::whipple::CharPoly`]): Ferrari's factorisation into two real
//!   quadratics, refined by a Newton step on the factorisation (closed form, one
//!   division), then the roots of the quadratics; Newton-Maehly polishing of the roots
//!   where the factors share a root. Real coefficients give an exactly conjugate-closed
//!   result. [`quartic_roots_lanes`] solves consecutive speeds together (bit-identical to
//!   one at a time) so that their serial chains of square roots and divisions overlap;
//!   [`whipple_eigenvalues_batch`] runs it over bicycles and speeds.
//! - [`eigenvalues_dense`]: any square matrix, by nalgebra's real Schur decomposition
//!   (Hessenberg reduction + Francis double-shift QR), the cross-check for the quartic
//!   and the general path for models larger than 12 states.
//! - [`state_space_eigenvalues_batch`]: state-space models over speeds; up to 12 states
//!   (the extended model) by the fixed-size kernel [`crate::hqr::eigenvalues_batch`].
//!
//! Every path sorts by [`sort_roots`] (defined in the leaf [`crate::roots`]). Every
//! batched routine evaluates each (parameter set, speed) point independently (no warm
//! start from a neighbouring speed), so the result is bit-identical for any thread
//! count, speed order and batch split. Measurements are in `docs/performance.md`
//! ("Eigenvalue kernels").

mod quartic;

pub use crate::roots::sort_roots;
pub use quartic::{quartic_roots, quartic_roots_lanes};

use crate::error::{BikestabError, Result};
use crate::whipple::CharPoly;
use nalgebra::DMatrix;
use num_complex::Complex64;
use rayon::prelude::*;

/// Eigenvalues of a general square matrix (row-major `n x n` slice) by nalgebra's real
/// Schur form, sorted like [`quartic_roots`].
pub fn eigenvalues_dense(a: &[f64], n: usize) -> Result<Vec<Complex64>> {
    crate::checks::square_finite(a, n)?;
    let m = DMatrix::from_row_slice(n, n, a);
    let schur = nalgebra::linalg::Schur::try_new(m, f64::EPSILON, 10_000)
        .ok_or_else(|| BikestabError::Numerical("Schur iteration did not converge".into()))?;
    let mut ev: Vec<Complex64> = schur.complex_eigenvalues().iter().copied().collect();
    sort_roots(&mut ev);
    Ok(ev)
}

/// Whipple eigenvalues for every (bicycle, speed) pair, written into `out`
/// (`n_bikes x n_speeds x 4`, row-major), computed in parallel with rayon over fixed
/// chunks of 256 speeds, two consecutive speeds at a time ([`quartic_roots_lanes`], the
/// same arithmetic per speed as [`quartic_roots`]). Each point is independent, so the
/// output does not depend on the number of threads, the order of the speeds or how a
/// batch is split.
pub fn whipple_eigenvalues_batch(
    polys: &[CharPoly],
    speeds: &[f64],
    out: &mut [Complex64],
) -> Result<()> {
    let ns = speeds.len();
    if out.len() != polys.len() * ns * 4 {
        return Err(BikestabError::Shape(format!(
            "output holds {} values, expected {} bikes x {ns} speeds x 4",
            out.len(),
            polys.len()
        )));
    }
    crate::checks::finite_speeds("speeds", speeds)?;
    // Fixed, thread-independent chunking: 256 speeds (1024 roots) per task.
    const CHUNK: usize = 256;
    // Speeds solved together by quartic_roots_lanes (a divisor of CHUNK).
    const LANES: usize = 2;
    if ns == 0 {
        return Ok(());
    }
    out.par_chunks_mut(4 * ns)
        .zip(polys.par_iter())
        .for_each(|(bike_out, poly)| {
            bike_out
                .par_chunks_mut(4 * CHUNK)
                .zip(speeds.par_chunks(CHUNK))
                .for_each(|(o, vs)| {
                    // Consecutive speeds in groups of LANES (bit-identical to one at a
                    // time).
                    let mut groups = o.chunks_exact_mut(4 * LANES);
                    let mut vg = vs.chunks_exact(LANES);
                    for (slot, v) in (&mut groups).zip(&mut vg) {
                        let a: [[f64; 4]; LANES] = std::array::from_fn(|k| poly.at(v[k]));
                        for (s, z) in slot.chunks_exact_mut(4).zip(quartic_roots_lanes(&a)) {
                            s.copy_from_slice(&z);
                        }
                    }
                    let rest = groups.into_remainder().chunks_exact_mut(4);
                    for (slot, &v) in rest.zip(vg.remainder()) {
                        slot.copy_from_slice(&quartic_roots(&poly.at(v)));
                    }
                });
        });
    Ok(())
}

/// Eigenvalues of `A(v)` for every (model, speed) pair of a batch of state-space models
/// of equal size n, written into `out` (`n_models x n_speeds x n`, row-major, each row
/// sorted like [`quartic_roots`]), in parallel over fixed chunks of 64 speeds.
///
/// For `n <= 12` (the extended model: 12 states, 10 with a rigid front) each chunk runs
/// [`crate::hqr::eigenvalues_batch`]: balancing once per model, Householder-Hessenberg
/// and Francis double-shift QR on stack arrays, four speeds in lockstep in AVX2 registers
/// (pairs without AVX2); every value is a
/// function of its (model, speed) alone, so the output is bit-identical for any thread
/// count, batch split and order. Larger models take nalgebra's real Schur form
/// ([`eigenvalues_dense`]).
pub fn state_space_eigenvalues_batch(
    models: &[crate::model::StateSpace],
    speeds: &[f64],
    out: &mut [Complex64],
) -> Result<()> {
    let n = models.first().map_or(0, |m| m.n);
    let ns = speeds.len();
    if models.iter().any(|m| m.n != n) || out.len() != models.len() * ns * n {
        return Err(BikestabError::Shape(format!(
            "output holds {} values, expected {} models x {ns} speeds x {n} (all models of equal size)",
            out.len(),
            models.len()
        )));
    }
    crate::checks::finite_speeds("speeds", speeds)?;
    for m in models {
        m.check_speeds("speeds", speeds)?;
    }
    if ns == 0 || n == 0 {
        return Ok(());
    }
    const CHUNK: usize = 64;
    out.par_chunks_mut(n * ns)
        .zip(models.par_iter())
        .try_for_each(|(model_out, model)| {
            model_out
                .par_chunks_mut(n * CHUNK)
                .zip(speeds.par_chunks(CHUNK))
                .try_for_each(|(o, vs)| {
                    if n <= crate::hqr::MAX_N {
                        return crate::hqr::eigenvalues_batch(model, vs, o);
                    }
                    let mut a = vec![0.0; n * n];
                    for (slot, &v) in o.chunks_exact_mut(n).zip(vs) {
                        model.state_matrix_into(v, &mut a);
                        slot.copy_from_slice(&eigenvalues_dense(&a, n)?);
                    }
                    Ok(())
                })
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn state_space_batch_matches_nalgebra_for_any_threads_and_split() {
        use crate::extended::Extended;
        use crate::{Bicycle, Compliance, Tyre};
        let tyre = Tyre::nominal();
        let comp = Compliance::nominal();
        let mut models = Vec::new();
        for (c, m_b) in [(0.08, 85.0), (0.02, 120.0)] {
            let mut bike = Bicycle::benchmark();
            bike.set("c", c).unwrap();
            bike.set("mB", m_b).unwrap();
            for c_delta in [0.0, 0.5] {
                models.push(
                    Extended::new(&bike, &tyre, &tyre, Some(&comp), c_delta)
                        .unwrap()
                        .state_space(),
                );
            }
        }
        // 0..30 m/s, 301 speeds: several chunks of 64, an odd tail.
        let vs: Vec<f64> = (0..=300).map(|k| 0.1 * k as f64).collect();
        let n = 12;
        let zero = Complex64::new(0.0, 0.0);
        let mut one = vec![zero; models.len() * vs.len() * n];
        crate::parallel::with_threads(Some(1), || {
            state_space_eigenvalues_batch(&models, &vs, &mut one)
        })
        .unwrap()
        .unwrap();
        let mut two = vec![zero; one.len()];
        crate::parallel::with_threads(Some(2), || {
            state_space_eigenvalues_batch(&models, &vs, &mut two)
        })
        .unwrap()
        .unwrap();
        assert_eq!(one, two, "thread count changed the result");
        // Another split of the speeds (the second model alone, speeds from 37 on).
        let mut part = vec![zero; (vs.len() - 37) * n];
        state_space_eigenvalues_batch(&models[1..2], &vs[37..], &mut part).unwrap();
        assert_eq!(part[..], one[(vs.len() + 37) * n..2 * vs.len() * n]);
        // Against nalgebra's Schur form, relative to ||A(v)||_F, and the trace.
        let mut worst = 0.0f64;
        for (m, model) in models.iter().enumerate() {
            for (k, &v) in vs.iter().enumerate() {
                let a = model.state_matrix(v);
                let norm = a.iter().map(|x| x * x).sum::<f64>().sqrt();
                let got = &one[(m * vs.len() + k) * n..(m * vs.len() + k + 1) * n];
                let want = eigenvalues_dense(&a, n).unwrap();
                let mut used = [false; 12];
                for w in &want {
                    let (j, d) = (0..n)
                        .filter(|&j| !used[j])
                        .map(|j| (j, (got[j] - w).norm()))
                        .fold((0, f64::INFINITY), |b, x| if x.1 < b.1 { x } else { b });
                    used[j] = true;
                    worst = worst.max(d / norm);
                }
                let trace: f64 = (0..n).map(|i| a[i * n + i]).sum();
                let sum: f64 = got.iter().map(|z| z.re).sum();
                assert!((sum - trace).abs() <= 1e-13 * norm, "trace, v = {v}");
            }
        }
        println!("state-space batch vs nalgebra: {worst:e}");
        assert!(worst < 1e-13, "{worst:e}");
    }
}
