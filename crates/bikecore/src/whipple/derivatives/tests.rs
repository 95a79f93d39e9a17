//! The Whipple model's complex-step `dA/dp` against Richardson-extrapolated central
//! differences of `Canonical::state_matrix` and the benchmark's analytic structure.

use super::{complex_coefficients, state_matrix_derivatives};
use crate::complex_step::{ComplexBicycle, Tangent};
use crate::params::Bicycle;
use crate::whipple::Canonical;

/// `[A0, A1, A2]` of the f64 model from its state matrices at v = 0, 1, -1.
fn coefficients(b: &Bicycle) -> Vec<f64> {
    let c = Canonical::new(b).unwrap();
    let flat = |v: f64| -> Vec<f64> { c.state_matrix(v).iter().flatten().copied().collect() };
    let (a, p, m) = (flat(0.0), flat(1.0), flat(-1.0));
    let a1: Vec<f64> = (0..16).map(|i| (p[i] - m[i]) / 2.0).collect();
    let a2: Vec<f64> = (0..16).map(|i| (p[i] + m[i]) / 2.0 - a[i]).collect();
    [a, a1, a2].concat()
}

/// `b` with parameter `i` moved by `s`; the wheels are thin discs (`IRyy = 2 IRxx`), so
/// the differences step off the triangle inequality: any positive semidefinite inertia.
fn shifted(b: &Bicycle, i: usize, s: f64) -> Bicycle {
    let mut v = b.to_vec();
    v[i] += s;
    Bicycle::from_slice_with_tolerance(&v, f64::INFINITY).unwrap()
}

fn richardson(b: &Bicycle, i: usize, h: f64) -> Vec<f64> {
    let central = |h: f64| -> Vec<f64> {
        let (p, m) = (
            coefficients(&shifted(b, i, h)),
            coefficients(&shifted(b, i, -h)),
        );
        p.iter().zip(&m).map(|(x, y)| (x - y) / (2.0 * h)).collect()
    };
    let (d1, d2, d4) = (central(h), central(h / 2.0), central(h / 4.0));
    (0..d1.len())
        .map(|k| {
            let r1 = (4.0 * d2[k] - d1[k]) / 3.0;
            let r2 = (4.0 * d4[k] - d2[k]) / 3.0;
            (16.0 * r2 - r1) / 15.0
        })
        .collect()
}

#[test]
fn every_parameter_matches_richardson() {
    let b = Bicycle::benchmark();
    let mut worst = 0.0_f64;
    for (i, name) in Bicycle::NAMES.iter().enumerate() {
        let d = state_matrix_derivatives(&b, &[Tangent::bicycle(name).unwrap()]).unwrap();
        let exact = [d[0].a0.clone(), d[0].a1.clone(), d[0].a2.clone()].concat();
        let x = b.to_vec()[i];
        let fd = richardson(&b, i, 5e-3 * x.abs());
        let scale = exact.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        let err = exact
            .iter()
            .zip(&fd)
            .fold(0.0_f64, |m, (a, c)| m.max((a - c).abs()));
        if ["IByy", "IHyy"].contains(name) {
            // not in the benchmark's equations (Meijaard et al. 2007, A 6-A 27)
            assert!(scale == 0.0 && err == 0.0, "{name}");
            continue;
        }
        assert!(scale > 0.0, "{name}: zero derivative");
        assert!(err <= 1e-9 * scale, "{name}: {err:.3e} of {scale:.3e}");
        worst = worst.max(err / scale);
    }
    println!("Whipple, 26 parameters: worst relative |exact - FD| = {worst:.2e}");
}

#[test]
fn gravity_derivative_is_the_analytic_one() {
    // A0 = [[0, I], [-g M^-1 K0, 0]], A1 and A2 do not hold g: dA0/dg = (A0 - [[0, I], 0]) / g
    let b = Bicycle::benchmark();
    let d = state_matrix_derivatives(&b, &[Tangent::bicycle("g").unwrap()]).unwrap();
    let a0 = Canonical::new(&b).unwrap().state_matrix(0.0);
    for i in 0..4 {
        for j in 0..4 {
            let want = if i >= 2 && j < 2 { a0[i][j] / b.g } else { 0.0 };
            let got = d[0].a0[i * 4 + j];
            assert!(
                (got - want).abs() <= 1e-15 * (1.0 + want.abs()),
                "{i},{j}: {got} vs {want}"
            );
        }
    }
    assert!(d[0].a1.iter().chain(&d[0].a2).all(|&x| x == 0.0));
    assert!(d[0].a_inv.is_none());
}

#[test]
fn coefficients_give_the_state_matrix() {
    let c = Canonical::new(&Bicycle::benchmark()).unwrap();
    let [a0, a1, a2] = super::coefficients(&c);
    for v in [0.0, 1.5, 4.0, -3.0] {
        let a = c.state_matrix(v);
        for k in 0..16 {
            let want = a[k / 4][k % 4];
            let got = a0[k] + v * a1[k] + v * v * a2[k];
            assert!(
                (got - want).abs() <= 1e-13 * (1.0 + want.abs()),
                "{v}: {got} vs {want}"
            );
        }
    }
    assert_eq!(a0[..], *c.state_matrix(0.0).as_flattened());
}

#[test]
fn real_part_is_the_f64_model() {
    let b = Bicycle::benchmark();
    let z = complex_coefficients(&ComplexBicycle::new(&b, &[0.0; 26]));
    let re: Vec<f64> = z.iter().flatten().map(|c| c.re).collect();
    let f = coefficients(&b);
    for (x, y) in re.iter().zip(&f) {
        assert!((x - y).abs() <= 1e-12 * (1.0 + y.abs()), "{x} vs {y}");
    }
}
