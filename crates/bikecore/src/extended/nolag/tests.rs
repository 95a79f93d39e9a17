//! Tests of the no-lag closure against independent references: the relaxation model in the limit
//! `sigma -> 0` (error O(sigma)), the Whipple benchmark in the nonholonomic limit, and the
//! structural identities (trace, finite-difference `dA/dv`).

use super::super::*;
use super::*;
use nalgebra::Complex;

type C64 = Complex<f64>;

fn eig(a: &DMatrix<f64>) -> Vec<C64> {
    a.complex_eigenvalues().iter().copied().collect()
}

use crate::extended::tests::nearest;

const NONE2: [Lag; 2] = [Lag::None, Lag::None];

#[test]
fn with_lags_of_relaxed_tyres_is_bit_identical_to_new() {
    let bike = Bicycle::benchmark();
    let t = Tyre::nominal();
    let c = Compliance::nominal();
    let a = Extended::new(&bike, &t, &t, Some(&c), 0.0).unwrap();
    let b = Extended::with_lags(&bike, &t, &t, Some(&c), 0.0, [Lag::Relaxation; 2]).unwrap();
    assert_eq!(a, b);
    assert_eq!(a.state_space(), b.state_space());
    assert!(a.state_space().inverse.is_none());
}

#[test]
fn state_names_shrink_by_the_no_lag_tyres() {
    let bike = Bicycle::benchmark();
    let t = Tyre::nominal();
    let c = Compliance::nominal();
    let names = |comp: Option<&Compliance>, lags| {
        Extended::with_lags(&bike, &t, &t, comp, 0.0, lags)
            .unwrap()
            .state_names()
            .to_vec()
    };
    assert_eq!(
        names(None, NONE2),
        ["phi", "delta", "v_y", "r", "phidot", "deltadot"]
    );
    assert_eq!(names(Some(&c), NONE2).len(), 8);
    assert_eq!(
        names(None, [Lag::Relaxation, Lag::None]),
        ["phi", "delta", "v_y", "r", "phidot", "deltadot", "alpha_r", "gamma_r"]
    );
    assert_eq!(
        names(Some(&c), [Lag::None, Lag::Relaxation])[8..],
        ["alpha_f", "gamma_f"]
    );
    // a no-lag tyre needs no valid relaxation length
    let bad = Tyre {
        sigma_alpha: f64::NAN,
        ..t
    };
    assert!(Extended::with_lags(&bike, &bad, &bad, None, 0.0, NONE2).is_ok());
    assert!(
        Extended::with_lags(&bike, &bad, &t, None, 0.0, [Lag::None, Lag::Relaxation])
            .unwrap_err()
            .to_string()
            .contains("front tyre")
    );
}

/// The relaxation model with `sigma_alpha = sigma`, `sigma_gamma = 0.1 sigma` against the
/// no-lag model: the largest distance of the four slowest no-lag eigenvalues (weave,
/// capsize, castering: the slow modes) to their nearest relaxed ones, at speed v.
fn relaxation_gap(bike: &Bicycle, t: &Tyre, lags: [Lag; 2], sigma: f64, v: f64) -> f64 {
    let relaxed = Tyre {
        sigma_alpha: sigma,
        sigma_gamma: 0.1 * sigma,
        ..*t
    };
    let r = Extended::new(bike, &relaxed, &relaxed, None, 0.0).unwrap();
    let nl = Extended::with_lags(bike, &relaxed, &relaxed, None, 0.0, lags).unwrap();
    let mut slow = eig(&nl.state_matrix(v));
    slow.sort_by(|a, b| a.norm().total_cmp(&b.norm()));
    nearest(&eig(&r.state_matrix(v)), &slow[..4])
}

#[test]
fn relaxation_with_vanishing_sigma_converges_to_no_lag_at_first_order() {
    let bike = Bicycle::benchmark();
    let t = Tyre::nominal();
    for v in [3.0, 6.0, 10.0] {
        let errs: Vec<f64> = [1e-3, 1e-4, 1e-5]
            .iter()
            .map(|&s| relaxation_gap(&bike, &t, NONE2, s, v))
            .collect();
        println!("v = {v}: gaps {errs:?}");
        for w in errs.windows(2) {
            let ratio = w[1] / w[0];
            // O(sigma): a tenth of sigma, a tenth of the error
            assert!((0.07..0.13).contains(&ratio), "v = {v}: {errs:?}");
        }
        assert!(errs[2] < 1e-2, "v = {v}: {errs:?}");
    }
}

#[test]
fn a_mixed_model_converges_too() {
    // only the front tyre without lag: the rear relaxed with sigma -> 0 approaches it
    let bike = Bicycle::benchmark();
    let t = Tyre::nominal();
    let nl = Extended::with_lags(&bike, &t, &t, None, 0.0, NONE2).unwrap();
    let gap = |s: f64| {
        let rt = Tyre {
            sigma_alpha: s,
            sigma_gamma: 0.1 * s,
            ..t
        };
        let m =
            Extended::with_lags(&bike, &t, &rt, None, 0.0, [Lag::Relaxation, Lag::None]).unwrap();
        nearest(&eig(&m.state_matrix(5.0)), &eig(&nl.state_matrix(5.0)))
    };
    let (a, b) = (gap(1e-4), gap(1e-5));
    assert!((0.07..0.13).contains(&(b / a)), "{a:e} {b:e}");
}

#[test]
fn stiff_no_lag_tyres_approach_the_whipple_model() {
    // nonholonomic limit: C_alpha large, no moments, rigid front
    let bike = Bicycle::benchmark();
    let w = crate::whipple::Canonical::new(&bike).unwrap();
    let mut errs = vec![];
    for c_alpha in [1e3, 1e4, 1e5] {
        let t = Tyre {
            C_alpha: c_alpha,
            C_gamma: 0.0,
            C_Malpha: 0.0,
            C_Mgamma: 0.0,
            C_Mx: 0.0,
            ..Tyre::nominal()
        };
        let m = Extended::with_lags(&bike, &t, &t, None, 0.0, NONE2).unwrap();
        let mut worst: f64 = 0.0;
        for v in [2.0, 4.0, 6.0, 8.0] {
            let want = eig(&DMatrix::from_row_slice(
                4,
                4,
                &w.state_space().state_matrix(v),
            ));
            let mut ev = eig(&m.state_matrix(v));
            ev.sort_by(|a, b| a.norm().total_cmp(&b.norm()));
            worst = worst.max(nearest(&ev[..4], &want));
            assert!(ev[4..]
                .iter()
                .all(|z| z.norm() > 10.0 * want[0].norm().max(1.0)));
        }
        errs.push(worst);
    }
    println!("no-lag vs Whipple: {errs:?}");
    assert!(errs[2] < 1e-3 && errs[2] < 0.2 * errs[0], "{errs:?}");
}

#[test]
fn state_space_has_the_inverse_term_and_its_derivative() {
    let bike = Bicycle::benchmark();
    let t = Tyre::nominal();
    let m = Extended::with_lags(&bike, &t, &t, Some(&Compliance::nominal()), 0.0, NONE2).unwrap();
    let ss = m.state_space();
    assert_eq!(ss.speed_floor(), Some(NO_LAG_MIN_SPEED));
    for v in [0.5, 4.0, 11.0] {
        let a = ss.state_matrix(v);
        let want = m.state_matrix(v);
        assert!(a.iter().zip(want.transpose().iter()).all(|(x, y)| x == y));
        let h = 1e-5 * v;
        let (p, q) = (ss.state_matrix(v + h), ss.state_matrix(v - h));
        let d = ss.state_matrix_derivative(v);
        let scale = d.iter().fold(1.0_f64, |s, x| s.max(x.abs()));
        for k in 0..a.len() {
            let fd = (p[k] - q[k]) / (2.0 * h);
            assert!((fd - d[k]).abs() < 1e-6 * scale, "v = {v} k = {k}");
        }
        // trace = sum of eigenvalues (the batched solver)
        let n = ss.n;
        let mut out = vec![C64::new(0.0, 0.0); n];
        crate::hqr::eigenvalues_batch(&ss, &[v], &mut out).unwrap();
        let tr: f64 = (0..n).map(|i| a[i * n + i]).sum();
        let sum: f64 = out.iter().map(|z| z.re).sum();
        assert!((tr - sum).abs() < 1e-10 * tr.abs().max(1.0), "{tr} {sum}");
        let dense = eig(&DMatrix::from_row_slice(n, n, &a));
        let norm = a.iter().map(|x| x * x).sum::<f64>().sqrt();
        assert!(nearest(&out, &dense) < 1e-12 * norm);
    }
}

#[test]
fn speeds_below_the_minimum_are_refused_before_any_work() {
    let bike = Bicycle::benchmark();
    let t = Tyre::nominal();
    let m = Extended::with_lags(&bike, &t, &t, None, 0.0, NONE2).unwrap();
    let ss = m.state_space();
    for v in [0.0, -3.0, 0.05, f64::NAN] {
        let mut out = vec![C64::new(0.0, 0.0); ss.n * 2];
        let e = crate::eig::state_space_eigenvalues_batch(
            std::slice::from_ref(&ss),
            &[5.0, v],
            &mut out,
        );
        if v.is_nan() {
            assert!(e.is_err());
            continue;
        }
        let msg = e.unwrap_err().to_string();
        assert!(msg.contains("speeds") && msg.contains("0.1"), "{msg}");
        assert!(crate::hqr::eigenvalues_batch(&ss, &[v], &mut out[..ss.n]).is_err());
    }
    let opts = crate::indexes::IndexOptions::default();
    let msg = crate::indexes::indexes(&ss, &opts).unwrap_err().to_string();
    assert!(msg.contains("v_min") && msg.contains("no-lag"), "{msg}");
    let opts = crate::indexes::IndexOptions {
        v_min: NO_LAG_MIN_SPEED,
        ..Default::default()
    };
    assert!(crate::indexes::indexes(&ss, &opts).is_ok());
    let sweep = crate::modes::sweep(&ss, &[0.0, 5.0], &Default::default());
    assert!(sweep.unwrap_err().to_string().contains("speeds"));
}
