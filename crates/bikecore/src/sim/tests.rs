//! Tests of the time-domain integrators against independent references: the matrix
//! exponential at one time (no stepping), the eigenvalues of the dominant mode, the linear
//! model at tiny amplitude, and thread-count independence.

use super::*;
use crate::extended::Extended;
use crate::params::{Bicycle, Compliance, Tyre};
use nalgebra::Complex;
use nalgebra::DMatrix;

fn extended(rigid: bool) -> Extended {
    let t = Tyre::nominal();
    let c = Compliance::nominal();
    Extended::new(&Bicycle::benchmark(), &t, &t, (!rigid).then_some(&c), 0.0).unwrap()
}

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0_f64, |m, x| m.max(x.abs()))
}

fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()))
}

#[test]
fn magic_formula_has_unit_slope_and_peak_d() {
    let mf = MagicFormula { d: 0.9, c: 1.3 };
    let h = 1e-6;
    let slope = (mf.y(h) - mf.y(-h)) / (2.0 * h);
    assert!((slope - 1.0).abs() < 1e-10, "{slope}");
    let s_peak = mf.c * mf.d * (std::f64::consts::PI / (2.0 * mf.c)).tan();
    assert!((mf.y(s_peak) - 0.9).abs() < 1e-12);
    assert!(mf.y(s_peak * 1.01) < 0.9 && mf.y(s_peak * 0.99) < 0.9);
    assert!(MagicFormula { d: 0.0, c: 1.0 }.validate("x").is_err());
}

#[test]
fn exact_free_response_equals_the_matrix_exponential() {
    // No stepping in the reference: x(t) = exp(A t) x0 at t = 2.5 s, one exponential.
    let m = SimModel::extended(&extended(false));
    let n = m.n_states();
    let x0: Vec<f64> = (0..n).map(|i| 0.01 * (i as f64 + 1.0).sin()).collect();
    let mut setup = SimSetup::new(
        2.5,
        0.001,
        Input::SteerTorque,
        Signal::Zero,
        Speed::Constant(6.0),
    );
    setup.x0 = Some(x0.clone());
    let r = simulate(&m, &setup).unwrap();
    assert!(r.exact);
    let a = DMatrix::from_row_slice(n, n, &m.state_space().state_matrix(6.0));
    let want = (a * 2.5).exp() * nalgebra::DVector::from_vec(x0);
    let got = &r.x[(r.t.len() - 1) * n..];
    assert!(max_diff(got, want.as_slice()) < 1e-11 * max_abs(want.as_slice()));
}

#[test]
fn exact_path_is_linear_in_the_amplitude_and_causal() {
    // Superposition to round-off, and nothing moves before the sine starts (the adaptive
    // comparison below checks the values themselves).
    let m = SimModel::whipple(&Bicycle::benchmark()).unwrap();
    let sig = |a: f64| Signal::Sine {
        amplitude: a,
        frequency: 2.0,
        start: 0.25,
        cycles: 1.0,
    };
    let s1 = SimSetup::new(
        3.0,
        0.01,
        Input::LateralForce { x: 0.3, z: -0.9 },
        sig(1.0),
        Speed::Constant(5.0),
    );
    let s3 = SimSetup {
        signal: sig(3.0),
        ..s1.clone()
    };
    let (r1, r3) = (simulate(&m, &s1).unwrap(), simulate(&m, &s3).unwrap());
    let scaled: Vec<f64> = r1.x.iter().map(|x| 3.0 * x).collect();
    assert!(max_diff(&scaled, &r3.x) < 1e-13 * max_abs(&r3.x));
    // before the sine starts nothing moves
    assert_eq!(max_abs(&r1.x[..25 * 4]), 0.0);
}

fn adaptive_vs_exact(model: &SimModel, signal: Signal, input: Input, v: f64) {
    let mut setup = SimSetup::new(4.0, 0.001, input, signal, Speed::Constant(v));
    setup.rtol = 1e-11;
    setup.atol = 1e-13;
    let exact = simulate(model, &setup).unwrap();
    setup.method = Method::Adaptive;
    let rk = simulate(model, &setup).unwrap();
    assert!(exact.exact && !rk.exact);
    let scale = max_abs(&exact.x);
    let d = max_diff(&exact.x, &rk.x);
    assert!(d < 1e-8 * scale, "adaptive vs exact: {d:e} of {scale:e}");
}

#[test]
fn adaptive_equals_exact_for_pulse_sine_impulse_and_table() {
    let m12 = SimModel::extended(&extended(false));
    let m10 = SimModel::extended(&extended(true));
    let w = SimModel::whipple(&Bicycle::benchmark()).unwrap();
    adaptive_vs_exact(
        &m12,
        Signal::pulse(5.0, 0.1003, 0.05),
        Input::SteerTorque,
        8.0,
    );
    adaptive_vs_exact(
        &m12,
        Signal::Sine {
            amplitude: 444.8,
            frequency: 2.0,
            start: 0.2,
            cycles: 1.0,
        },
        Input::LateralForce { x: 0.3, z: -1.0 },
        13.0,
    );
    adaptive_vs_exact(
        &m10,
        Signal::Impulse {
            magnitude: 0.5,
            time: 0.0,
        },
        Input::SteerTorque,
        13.0,
    );
    adaptive_vs_exact(
        &w,
        Signal::Table {
            t: vec![0.0, 0.3, 0.5, 1.2345],
            u: vec![0.0, 2.0, -1.0, 0.0],
        },
        Input::RollTorque,
        5.0,
    );
}

/// Eigenvector of `a` for eigenvalue `lam` by one solve of inverse iteration.
fn eigvec(a: &DMatrix<f64>, lam: Complex<f64>) -> Vec<Complex<f64>> {
    let n = a.nrows();
    let shift = lam + Complex::new(1e-9, 1e-9);
    let m = DMatrix::from_fn(n, n, |i, j| {
        Complex::new(a[(i, j)], 0.0)
            - if i == j {
                shift
            } else {
                Complex::new(0.0, 0.0)
            }
    });
    let lu = m.lu();
    let mut z = nalgebra::DVector::from_element(n, Complex::new(1.0, 0.3));
    for _ in 0..3 {
        z = lu.solve(&z).unwrap();
        let nz = z.norm();
        z /= Complex::new(nz, 0.0);
    }
    z.iter().copied().collect()
}

#[test]
fn fitted_decay_and_frequency_equal_the_mode_eigenvalue() {
    // Whipple benchmark at 3 m/s: weave unstable (T_2); at 5 m/s stable (T_1/2).
    // A pure-mode initial state makes phi(t) = |v_phi| exp(sigma t) cos(w t + theta).
    let m = SimModel::whipple(&Bicycle::benchmark()).unwrap();
    for v in [3.0, 5.0] {
        let a = DMatrix::from_row_slice(4, 4, &m.state_space().state_matrix(v));
        let lam = a
            .complex_eigenvalues()
            .iter()
            .copied()
            .filter(|z| z.im > 0.0)
            .max_by(|p, q| p.re.total_cmp(&q.re))
            .unwrap();
        let z = eigvec(&a, lam);
        let mut setup = SimSetup::new(
            12.0,
            0.001,
            Input::SteerTorque,
            Signal::Zero,
            Speed::Constant(v),
        );
        setup.x0 = Some(z.iter().map(|c| 0.01 * c.re).collect());
        let r = simulate(&m, &setup).unwrap();
        let mt = envelope_metrics(&r.t, &r.state(0), 0.0).unwrap();
        let f = lam.im / (2.0 * std::f64::consts::PI);
        assert!(mt.peaks >= 3);
        assert!(
            (mt.exponent - lam.re).abs() < 0.01 * lam.re.abs(),
            "v={v} {mt:?} vs {lam}"
        );
        assert!((mt.frequency - f).abs() < 0.01 * f, "v={v} {mt:?} vs {f}");
        if lam.re < 0.0 {
            assert!((mt.t_half - std::f64::consts::LN_2 / -lam.re).abs() < 0.01 * mt.t_half);
            assert!(mt.t_double.is_nan());
        } else {
            assert!((mt.t_double - std::f64::consts::LN_2 / lam.re).abs() < 0.01 * mt.t_double);
            assert!(mt.t_half.is_nan());
        }
    }
}

#[test]
fn non_oscillating_response_gives_nan_times_and_the_exponent() {
    let t: Vec<f64> = (0..1000).map(|k| k as f64 * 0.01).collect();
    let y: Vec<f64> = t.iter().map(|s| 0.1 * (-0.7 * s).exp()).collect();
    let m = envelope_metrics(&t, &y, 0.0).unwrap();
    assert!(m.t_half.is_nan() && m.t_double.is_nan() && m.frequency.is_nan());
    assert!((m.exponent + 0.7).abs() < 1e-9, "{m:?}");
}

#[test]
fn saturating_tyres_at_tiny_amplitude_equal_the_linear_run() {
    for rigid in [false, true] {
        let m = SimModel::extended(&extended(rigid));
        let mut setup = SimSetup::new(
            3.0,
            0.001,
            Input::SteerTorque,
            Signal::Impulse {
                magnitude: 1e-6,
                time: 0.0,
            },
            Speed::Constant(13.0),
        );
        setup.method = Method::Adaptive;
        let lin = simulate(&m, &setup).unwrap();
        setup.tyres = Tyres::Saturating(Saturation::literature());
        let sat = simulate(&m, &setup).unwrap();
        let d = max_diff(&lin.x, &sat.x);
        assert!(d < 1e-9 * max_abs(&lin.x), "rigid={rigid}: {d:e}");
        let dl = max_diff(&lin.tyre_loads, &sat.tyre_loads);
        assert!(dl < 1e-9 * max_abs(&lin.tyre_loads));
        // and a large impulse does saturate
        setup.signal = Signal::Impulse {
            magnitude: 20.0,
            time: 0.0,
        };
        let big = simulate(&m, &setup).unwrap();
        setup.tyres = Tyres::Linear;
        let big_lin = simulate(&m, &setup).unwrap();
        assert!(max_diff(&big.x, &big_lin.x) > 1e-3 * max_abs(&big_lin.x));
    }
}

#[test]
fn constant_speed_profile_equals_the_constant_speed_run() {
    let m = SimModel::extended(&extended(false));
    let sig = Signal::pulse(3.0, 0.0, 0.1);
    let mut c = SimSetup::new(3.0, 0.001, Input::SteerTorque, sig, Speed::Constant(13.0));
    c.method = Method::Adaptive;
    c.rtol = 1e-11;
    c.atol = 1e-13;
    let ramp = SimSetup {
        speed: Speed::Table {
            t: vec![0.0, 0.777, 1.5, 40.0],
            v: vec![13.0; 4],
        },
        ..c.clone()
    };
    let (a, b) = (simulate(&m, &c).unwrap(), simulate(&m, &ramp).unwrap());
    assert!(max_diff(&a.x, &b.x) < 1e-8 * max_abs(&a.x));
    // and the exact path agrees too
    c.method = Method::Auto;
    let e = simulate(&m, &c).unwrap();
    assert!(e.exact && max_diff(&a.x, &e.x) < 1e-8 * max_abs(&a.x));
}

#[test]
fn speed_ramp_runs_and_follows_the_profile() {
    let m = SimModel::extended(&extended(false));
    let mut s = SimSetup::new(
        40.0,
        0.01,
        Input::SteerTorque,
        Signal::pulse(2.0, 0.0, 0.05),
        Speed::Table {
            t: vec![0.0, 40.0],
            v: vec![10.0, 20.0],
        },
    );
    s.rtol = 1e-6;
    s.atol = 1e-9;
    let r = simulate(&m, &s).unwrap();
    assert!(!r.exact);
    assert!((r.speed[2000] - 15.0).abs() < 1e-12);
    assert!(r.x.iter().all(|x| x.is_finite()));
}

#[test]
fn batch_metrics_are_identical_for_any_thread_count() {
    let t = Tyre::nominal();
    let models: Vec<SimModel> = (0..20)
        .map(|i| {
            let c = Compliance {
                k_beta: 2000.0 + 100.0 * i as f64,
                ..Compliance::nominal()
            };
            SimModel::extended(
                &Extended::new(&Bicycle::benchmark(), &t, &t, Some(&c), 0.0).unwrap(),
            )
        })
        .collect();
    let setup = SimSetup::new(
        5.0,
        0.001,
        Input::SteerTorque,
        Signal::Impulse {
            magnitude: 0.5,
            time: 0.0,
        },
        Speed::Constant(13.0),
    );
    let one = crate::parallel::with_threads(Some(1), || metrics_batch(&models, &setup, 0))
        .unwrap()
        .unwrap();
    let two = crate::parallel::with_threads(Some(2), || metrics_batch(&models, &setup, 0))
        .unwrap()
        .unwrap();
    assert_eq!(one.len(), 20);
    for (a, b) in one.iter().zip(&two) {
        assert_eq!(a.exponent.to_bits(), b.exponent.to_bits());
        assert_eq!(a.frequency.to_bits(), b.frequency.to_bits());
    }
}

#[test]
fn bad_input_names_the_argument() {
    let m = SimModel::whipple(&Bicycle::benchmark()).unwrap();
    let ok = SimSetup::new(
        1.0,
        0.01,
        Input::SteerTorque,
        Signal::Zero,
        Speed::Constant(5.0),
    );
    let err = |s: SimSetup| simulate(&m, &s).unwrap_err().to_string();
    assert!(err(SimSetup {
        t_end: -1.0,
        ..ok.clone()
    })
    .starts_with("t_end = -1"));
    assert!(err(SimSetup {
        dt_out: 0.0,
        ..ok.clone()
    })
    .starts_with("dt_out = 0"));
    let nan = Signal::Sine {
        amplitude: f64::NAN,
        frequency: 2.0,
        start: 0.0,
        cycles: 1.0,
    };
    assert!(err(SimSetup {
        signal: nan,
        ..ok.clone()
    })
    .starts_with("amplitude = NaN"));
    let sat = SimSetup {
        tyres: Tyres::Saturating(Saturation::literature()),
        ..ok.clone()
    };
    assert!(err(sat).contains("saturating"));
    assert!(err(SimSetup {
        x0: Some(vec![0.0; 3]),
        ..ok
    })
    .contains("x0"));
}
