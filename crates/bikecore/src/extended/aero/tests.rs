//! Tests of the aerodynamics: bit-identity without it, hand derivations of the damping and
//! the yaw moments, the load transfer's pitch balance, validation and the generated file's
//! freshness.

use super::*;
use crate::params::{Compliance, Tyre};

/// A motorcycle-like aerodynamics with every term nonzero (also the derivative tests').
pub(crate) fn sample() -> Aero {
    Aero {
        rho: 1.225,
        cd_area: 0.6,
        x: 0.5,
        z: -0.8,
        windshield_cd_area: 0.3,
        windshield_x: 1.25,
        windshield_z: -1.05,
        cl_area: 0.05,
        cm_volume: 0.02,
    }
}

#[test]
fn without_aero_the_model_is_bit_identical() {
    let bike = Bicycle::benchmark();
    let t = Tyre::nominal();
    for k in [Some(Compliance::nominal()), None] {
        let old = Extended::new(&bike, &t, &t, k.as_ref(), 0.7).unwrap();
        let new = Extended::with_aero(&bike, &t, &t, k.as_ref(), 0.7, None).unwrap();
        assert!(old.polynomial() == new.polynomial());
        assert!(old == new);
        // zero coefficients: A0, A1, A2 equal (== on f64: -0.0 == 0.0)
        let zero = Aero {
            cd_area: 0.0,
            windshield_cd_area: 0.0,
            cl_area: 0.0,
            cm_volume: 0.0,
            ..sample()
        };
        let z = Extended::with_aero(&bike, &t, &t, k.as_ref(), 0.7, Some(&zero)).unwrap();
        assert!(old.polynomial() == z.polynomial());
    }
}

#[test]
fn damping_and_yaw_moments_match_hand_derivations() {
    let bike = Bicycle::benchmark();
    let a = sample();
    let l = a.loads();
    let h_beta = 0.32;
    let m = aero_mechanics(&bike, h_beta, &l);
    // distance of W ahead of the steer axis (perpendicular, in the plane of symmetry)
    let lam = bike.lam;
    let d = (l.x_w - bike.w - bike.c) * lam.cos() - l.z_w * lam.sin();
    // zeroth-order lateral partial velocities of A (rear frame) and W (front frame)
    let ja = [1.0, l.x_a, -l.z_a, 0.0, 0.0];
    let jw = [1.0, l.x_w, -l.z_w, d, 0.0];
    for i in 0..5 {
        for j in 0..5 {
            let want = l.k_a * ja[i] * ja[j] + l.k_w * jw[i] * jw[j];
            assert!((m.c1[i * 5 + j] - want).abs() < 1e-12, "C1a[{i}][{j}]");
        }
    }
    // v_y row: no stiffness; yaw row: the drag/thrust couple's moment about the vertical,
    // k h phi per unit v^2 (h = -z), and the windshield's lateral offset d delta; plus the
    // tilted pitching moment c_m phi
    for j in 0..3 {
        assert_eq!(m.k2[j], 0.0);
    }
    let want_phi = l.k_a * l.z_a + l.k_w * l.z_w - l.c_m;
    assert!(
        (m.k2[3] - want_phi).abs() < 1e-12,
        "{} vs {want_phi}",
        m.k2[3]
    );
    assert!((m.k2[4] + l.k_w * d).abs() < 1e-12);
    assert!(m.k2[5].abs() < 1e-12);
}

#[test]
fn load_transfer_is_the_pitch_balance() {
    let bike = Bicycle::benchmark();
    let a = sample();
    let v = 12.0;
    let fz = a.normal_loads(&bike, v).unwrap();
    let (xg, _) = bike.centre_of_mass();
    let mg = bike.total_mass() * bike.g;
    let q = 0.5 * a.rho * v * v;
    let (da, dw, lift, mp) = (
        q * a.cd_area,
        q * a.windshield_cd_area,
        q * a.cl_area,
        q * a.cm_volume,
    );
    // vertical balance and moments about the rear contact (nose-up positive)
    assert!((fz[0] + fz[1] + lift - mg).abs() < 1e-9 * mg);
    let moment = fz[1] * bike.w - mg * xg + da * -a.z + dw * -a.windshield_z + lift * a.x + mp;
    assert!(moment.abs() < 1e-9 * mg, "{moment}");
    // the front load vanishes at the speed limit; beyond it the speed is refused
    let vmax = a.speed_limit(&bike);
    let at = a.load_coefficients(&bike);
    assert!((at.0[1] + vmax * vmax * at.1[1]).abs() < 1e-9 * mg);
    let e = a.normal_loads(&bike, vmax * 1.001).unwrap_err().to_string();
    assert!(e.contains("speed") && e.contains("normal load"), "{e}");
}

#[test]
fn aero_enters_a1_and_a2_only() {
    let bike = Bicycle::benchmark();
    let t = Tyre::nominal();
    let old = Extended::new(&bike, &t, &t, None, 0.0).unwrap();
    let new = Extended::with_aero(&bike, &t, &t, None, 0.0, Some(&sample())).unwrap();
    let (a0, a1, a2) = old.polynomial();
    let (b0, b1, b2) = new.polynomial();
    assert!(a0 == b0);
    assert!(a1 != b1 && a2 != b2);
    assert_eq!(new.aero(), Some(&sample()));
    assert!(new.speed_limit().is_finite() && old.speed_limit().is_infinite());
    let (r, f) = bike.static_loads();
    assert!(old.normal_loads(30.0).unwrap() == [r, f]);
    assert!(new.normal_loads(10.0).unwrap() == sample().normal_loads(&bike, 10.0).unwrap());
    assert!(new.normal_loads(1.01 * new.speed_limit()).is_err());
}

#[test]
fn bad_aero_inputs_name_the_field() {
    let bike = Bicycle::benchmark();
    let t = Tyre::nominal();
    let cases = [
        (
            Aero {
                cd_area: -0.1,
                ..sample()
            },
            "aero.cd_area",
        ),
        (
            Aero {
                windshield_z: f64::NAN,
                ..sample()
            },
            "aero.windshield_z",
        ),
        (
            Aero {
                rho: 0.0,
                ..sample()
            },
            "aero.rho",
        ),
    ];
    for (a, name) in cases {
        let e = Extended::with_aero(&bike, &t, &t, None, 0.0, Some(&a))
            .unwrap_err()
            .to_string();
        assert!(e.contains(name), "{e}");
    }
}

#[test]
fn generated_aero_file_is_fresh() {
    let script =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tools/derive_aero.py");
    let bytes = std::fs::read(&script).expect("tools/derive_aero.py");
    assert_eq!(
        crate::extended::tests::sha256(&bytes),
        crate::aero_generated::SCRIPT_SHA256,
        "aero_generated.rs is stale: run python3 tools/derive_extended.py"
    );
}

#[test]
fn saturating_tyres_follow_the_speed_dependent_loads() {
    use crate::sim::{
        simulate, Input, Method, Saturation, Signal, SimModel, SimSetup, Speed, Tyres,
    };
    let bike = Bicycle::benchmark();
    let t = Tyre::nominal();
    let v = 13.0;
    let model = Extended::with_aero(&bike, &t, &t, None, 0.0, Some(&sample())).unwrap();
    let m = SimModel::extended(&model);
    let mut setup = SimSetup::new(
        3.0,
        0.001,
        Input::SteerTorque,
        Signal::Impulse {
            magnitude: 1e-6,
            time: 0.0,
        },
        Speed::Constant(v),
    );
    setup.method = Method::Adaptive;
    let lin = simulate(&m, &setup).unwrap();
    setup.tyres = Tyres::Saturating(Saturation::literature());
    let sat = simulate(&m, &setup).unwrap();
    let diff = |a: &[f64], b: &[f64]| {
        a.iter()
            .zip(b)
            .fold(0.0_f64, |s, (x, y)| s.max((x - y).abs()))
    };
    let amax = |a: &[f64]| a.iter().fold(0.0_f64, |s, x| s.max(x.abs()));
    // at tiny amplitude the saturating tyre is the linear one, load transfer included
    assert!(diff(&lin.x, &sat.x) < 1e-9 * amax(&lin.x));
    assert!(diff(&lin.tyre_loads, &sat.tyre_loads) < 1e-9 * amax(&lin.tyre_loads));
    // the reported linear loads are those of the loads at speed v: Lx x (Fz(v) / Fz0)
    let sp = model.load_split();
    let fz = model.normal_loads(v).unwrap();
    let n = sp.n;
    let k = lin.t.len() / 2;
    let x = &lin.x[k * n..(k + 1) * n];
    for load in 0..4 {
        let l: f64 = sp.lx[load * n..(load + 1) * n]
            .iter()
            .zip(x)
            .map(|(a, b)| a * b)
            .sum();
        let want = l * fz[load % 2] / sp.fz[load % 2];
        let got = lin.tyre_loads[k * 4 + load];
        assert!(
            (got - want).abs() <= 1e-12 * want.abs().max(1e-30),
            "{load}: {got} vs {want}"
        );
    }
}
