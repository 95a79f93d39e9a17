//! Tests of the eigenvalues of the extended and rigid models at tiny speeds
//! (`1e-300 <= |v| < 1e-30`): every one is finite and equals the `v = 0` limit, which
//! `bikecore::model::StateSpace::eigen_speed` uses there, to within `ULP^2 ||A||`.

use bikecore::eig::state_space_eigenvalues_batch;
use bikecore::extended::Extended;
use bikecore::indexes::{indexes, IndexOptions};
use bikecore::model::StateSpace;
use bikecore::params::{Bicycle, Compliance, Tyre};
use num_complex::Complex64;

fn models() -> Vec<StateSpace> {
    let bike = Bicycle::benchmark();
    let t = Tyre::nominal();
    let compliant = Extended::new(&bike, &t, &t, Some(&Compliance::nominal()), 0.0).unwrap();
    let rigid = Extended::new(&bike, &t, &t, None, 0.0).unwrap();
    vec![compliant.state_space(), rigid.state_space()]
}

/// The speeds of issue 15 where the QR iteration did not converge, both signs, and the
/// ends of the tiny range.
const TINY: [f64; 10] = [
    1e-300, 1e-291, 1e-250, 1e-200, -1e-200, 1e-149, 1e-100, -1e-60, 5e-31, 1e-31,
];

#[test]
fn eigenvalues_at_tiny_speeds_are_the_zero_speed_limit() {
    for ss in models() {
        let n = ss.n;
        let mut zero = vec![Complex64::new(0.0, 0.0); n];
        state_space_eigenvalues_batch(std::slice::from_ref(&ss), &[0.0], &mut zero).unwrap();
        // one speed at a time (the single path) and all at once (the lanes)
        let mut all = vec![Complex64::new(0.0, 0.0); n * TINY.len()];
        state_space_eigenvalues_batch(std::slice::from_ref(&ss), &TINY, &mut all).unwrap();
        for (k, &v) in TINY.iter().enumerate() {
            let mut one = vec![Complex64::new(0.0, 0.0); n];
            state_space_eigenvalues_batch(std::slice::from_ref(&ss), &[v], &mut one).unwrap();
            assert_eq!(one, zero, "n = {n}, v = {v}");
            assert_eq!(&all[k * n..(k + 1) * n], &zero[..], "n = {n}, v = {v}");
        }
        // the v = 0 limit is the exact eigenvalue set of A0 (trace identity)
        let trace: f64 = (0..n).map(|i| ss.a[0][i * n + i]).sum();
        let sum: Complex64 = zero.iter().sum();
        let size: f64 = zero.iter().map(|z| z.norm()).sum();
        assert!((sum.re - trace).abs() <= 1e-10 * size && sum.im.abs() <= 1e-10 * size);
    }
}

#[test]
fn ordinary_and_small_speeds_are_not_mapped() {
    let ss = &models()[0];
    for v in [1e-30, 1e-12, 1e-3, 4.0, -2.0, 1e6] {
        assert_eq!(ss.eigen_speed(v).to_bits(), v.to_bits());
    }
    for v in TINY {
        assert_eq!(ss.eigen_speed(v), 0.0);
    }
}

#[test]
fn indexes_over_a_range_starting_at_a_tiny_speed() {
    for ss in models() {
        let opts = |v_min: f64| IndexOptions {
            v_min,
            v_max: 10.0,
            ..IndexOptions::default()
        };
        let tiny = indexes(&ss, &opts(-1e-200)).unwrap();
        let zero = indexes(&ss, &opts(0.0)).unwrap();
        let (a, b) = (tiny.self_stability_range, zero.self_stability_range);
        assert!(
            a.is_finite() && (a - b).abs() <= 1e-9 * (1.0 + b.abs()),
            "{a} vs {b}"
        );
    }
}
