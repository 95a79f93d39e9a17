//! The complex-step `dA/dp` against Richardson-extrapolated central differences of the f64
//! model (an independent method: only f64 evaluations of `Extended::with_options`), and
//! the complex twin's real part against the f64 closure.

use super::{complex_coefficients, Inputs};
use crate::complex_step::Tangent;
use crate::extended::{Extended, ExtendedOptions, Lag};
use crate::params::{Bicycle, Compliance, Tyre};

#[derive(Clone)]
struct Case {
    bike: Bicycle,
    front: Tyre,
    rear: Tyre,
    comp: Option<Compliance>,
    c_delta: f64,
    options: ExtendedOptions,
}

impl Case {
    fn inputs(&self) -> Inputs<'_> {
        Inputs {
            bike: &self.bike,
            front: &self.front,
            rear: &self.rear,
            compliance: self.comp.as_ref(),
            c_delta: self.c_delta,
            options: &self.options,
        }
    }

    /// `p + s d`.
    fn shifted(&self, d: &Tangent, s: f64) -> Self {
        let add = |x: Vec<f64>, t: &[f64]| -> Vec<f64> {
            x.iter().zip(t).map(|(a, b)| a + s * b).collect()
        };
        Self {
            bike: Bicycle::from_slice(&add(self.bike.to_vec(), &d.bike)).unwrap(),
            front: Tyre::from_slice(&add(self.front.to_vec(), &d.front)).unwrap(),
            rear: Tyre::from_slice(&add(self.rear.to_vec(), &d.rear)).unwrap(),
            comp: self
                .comp
                .map(|k| Compliance::from_slice(&add(k.to_vec(), &d.compliance)).unwrap()),
            c_delta: self.c_delta + s * d.c_delta,
            options: self.options,
        }
    }

    fn model(&self) -> Extended {
        Extended::with_options(
            &self.bike,
            &self.front,
            &self.rear,
            self.comp.as_ref(),
            self.c_delta,
            &self.options,
        )
        .unwrap()
    }

    /// `[A_{-1} (zero if none), A0, A1, A2]` of the f64 model, concatenated.
    fn coefficients(&self) -> Vec<f64> {
        let m = self.model();
        let (a0, a1, a2) = m.polynomial();
        let inv = m
            .inverse_term()
            .map_or(vec![0.0; a0.len()], <[f64]>::to_vec);
        [inv, a0.to_vec(), a1.to_vec(), a2.to_vec()].concat()
    }

    /// The exact derivative, laid out as [`Case::coefficients`].
    fn exact(&self, d: &Tangent) -> Vec<f64> {
        let o = &self.options;
        let out = Extended::state_matrix_derivatives(
            &self.bike,
            &self.front,
            &self.rear,
            self.comp.as_ref(),
            self.c_delta,
            o,
            std::slice::from_ref(d),
        )
        .unwrap()
        .remove(0);
        let inv = out.a_inv.clone().unwrap_or(vec![0.0; out.a0.len()]);
        [inv, out.a0, out.a1, out.a2].concat()
    }

    /// Central difference with step `h` along `d`.
    fn central(&self, d: &Tangent, h: f64) -> Vec<f64> {
        let (p, m) = (
            self.shifted(d, h).coefficients(),
            self.shifted(d, -h).coefficients(),
        );
        p.iter().zip(&m).map(|(a, b)| (a - b) / (2.0 * h)).collect()
    }

    /// Two Richardson levels over central differences at `h, h/2, h/4`: `O(h^6)`.
    fn richardson(&self, d: &Tangent, h: f64) -> Vec<f64> {
        let (d1, d2, d4) = (
            self.central(d, h),
            self.central(d, h / 2.0),
            self.central(d, h / 4.0),
        );
        (0..d1.len())
            .map(|i| {
                let r1 = (4.0 * d2[i] - d1[i]) / 3.0;
                let r2 = (4.0 * d4[i] - d2[i]) / 3.0;
                (16.0 * r2 - r1) / 15.0
            })
            .collect()
    }
}

fn benchmark_case() -> Case {
    Case {
        bike: Bicycle::benchmark(),
        front: Tyre::nominal(),
        rear: Tyre::nominal(),
        comp: Some(Compliance::nominal()),
        c_delta: 0.7,
        options: ExtendedOptions::default(),
    }
}

fn aero_nolag_case() -> Case {
    let aero = crate::extended::aero::tests::sample();
    Case {
        options: ExtendedOptions {
            lags: [Lag::None, Lag::Relaxation],
            aero: Some(aero),
            rider: None,
        },
        ..benchmark_case()
    }
}

fn rider_case() -> Case {
    let rider = crate::extended::rider::tests::torso(300.0, 30.0);
    Case {
        options: ExtendedOptions {
            rider: Some(rider),
            ..ExtendedOptions::default()
        },
        ..benchmark_case()
    }
}

/// Unit tangents of one parameter of each kind: `(label, tangent, value)`.
fn tangents() -> Vec<(&'static str, Tangent, f64)> {
    let c = benchmark_case();
    let mut out = vec![];
    for name in ["lam", "c", "w", "mH", "IBxx", "IBxz", "rF", "xB", "g"] {
        out.push((
            name,
            Tangent::bicycle(name).unwrap(),
            c.bike.get(name).unwrap(),
        ));
    }
    let tyre = |i: usize, front: bool, label| {
        let mut t = Tangent::default();
        if front {
            t.front[i] = 1.0;
        } else {
            t.rear[i] = 1.0;
        }
        (label, t, Tyre::nominal().to_vec()[i])
    };
    out.push(tyre(0, true, "front C_alpha"));
    out.push(tyre(1, false, "rear C_gamma"));
    out.push(tyre(2, true, "front C_Malpha"));
    out.push(tyre(4, false, "rear C_Mx"));
    out.push(tyre(5, true, "front sigma_alpha"));
    out.push(tyre(6, false, "rear sigma_gamma"));
    let both = Tangent {
        front: [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        rear: [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        ..Tangent::default()
    };
    out.push(("C_alpha of both tyres", both, 12.753));
    for (i, name) in ["k_beta", "c_beta", "h_beta"].into_iter().enumerate() {
        let mut t = Tangent::default();
        t.compliance[i] = 1.0;
        out.push((name, t, Compliance::nominal().to_vec()[i]));
    }
    let t = Tangent {
        c_delta: 1.0,
        ..Tangent::default()
    };
    out.push(("c_delta", t, 0.7));
    out
}

/// Worst `max |exact - richardson| / max |exact|` over the tangents (each must move `A`).
fn worst_error(case: &Case, skip_sigma: bool) -> f64 {
    let mut worst = 0.0_f64;
    for (label, d, x) in tangents() {
        if skip_sigma && label == "rear sigma_gamma" {
            continue;
        }
        let exact = case.exact(&d);
        let fd = case.richardson(&d, 5e-3 * x.abs());
        let scale = exact.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        let err = exact
            .iter()
            .zip(&fd)
            .fold(0.0_f64, |m, (a, b)| m.max((a - b).abs()));
        assert!(scale > 0.0, "{label}: the derivative is zero");
        assert!(
            err <= 1e-9 * scale,
            "{label}: |exact - FD| = {err:.3e}, scale {scale:.3e}"
        );
        worst = worst.max(err / scale);
    }
    worst
}

#[test]
fn exact_derivatives_match_richardson_benchmark() {
    let w = worst_error(&benchmark_case(), false);
    println!("benchmark + nominal tyres + compliance: worst relative |exact - FD| = {w:.2e}");
}

#[test]
fn exact_derivatives_match_richardson_nolag_aero_rider() {
    // rear tyre without lag: its relaxation lengths do not enter the model
    let w = worst_error(&aero_nolag_case(), true);
    println!("rear no-lag + aero: worst relative |exact - FD| = {w:.2e}");
    let w = worst_error(&rider_case(), false);
    println!("rider lean: worst relative |exact - FD| = {w:.2e}");
}

#[test]
fn nolag_tyre_relaxation_lengths_do_not_enter() {
    let case = aero_nolag_case();
    let mut d = Tangent::default();
    d.rear[5] = 1.0;
    d.rear[6] = 1.0;
    assert!(case.exact(&d).iter().all(|&x| x == 0.0));
    // and the 1/v term is there and moves with the rear cornering stiffness
    d.rear = [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
    let e = case.exact(&d);
    let n2 = e.len() / 4;
    assert!(e[..n2].iter().any(|&x| x != 0.0));
}

#[test]
fn complex_twin_real_part_is_the_f64_model() {
    for case in [benchmark_case(), aero_nolag_case(), rider_case()] {
        let f = case.coefficients();
        let z = complex_coefficients(&case.inputs(), &Tangent::default()).unwrap();
        let re: Vec<f64> = z
            .iter()
            .flat_map(|m| m.transpose().as_slice().to_vec())
            .map(|c| c.re)
            .collect();
        let scale = f.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        let err = f
            .iter()
            .zip(&re)
            .fold(0.0_f64, |m, (a, b)| m.max((a - b).abs()));
        assert!(err <= 1e-13 * scale, "{err:.3e} of {scale:.3e}");
        assert!(z.iter().all(|m| m.iter().all(|c| c.im == 0.0)));
    }
}

#[test]
fn invalid_inputs_are_rejected_like_the_model() {
    let c = benchmark_case();
    let bad = Tyre {
        sigma_alpha: -1.0,
        ..c.front
    };
    let err = Extended::state_matrix_derivatives(
        &c.bike,
        &bad,
        &c.rear,
        c.comp.as_ref(),
        c.c_delta,
        &c.options,
        &[Tangent::default()],
    )
    .unwrap_err();
    assert!(err.to_string().contains("front tyre"), "{err}");
    assert!(Tangent::from_slice(&[0.0; 43]).is_err());
    assert!(Tangent::bicycle("nope").is_err());
}

#[test]
fn tangent_layout_matches_the_parameter_lists() {
    let len = Bicycle::NAMES.len() + 2 * Tyre::NAMES.len() + Compliance::NAMES.len() + 1;
    assert_eq!(Tangent::LEN, len);
    let flat: Vec<f64> = (0..Tangent::LEN).map(|i| i as f64).collect();
    let t = Tangent::from_slice(&flat).unwrap();
    assert_eq!((t.bike[25], t.front[0], t.rear[6]), (25.0, 26.0, 39.0));
    assert_eq!((t.compliance[2], t.c_delta), (42.0, 43.0));
    let mut bad = flat.clone();
    bad[3] = f64::NAN;
    assert!(Tangent::from_slice(&bad).is_err());
}
