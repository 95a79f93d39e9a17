//! Tests of the rider's lean hinge against independent references: a free hinge of a body
//! spinning only about the hinge axis (the frame then rolls without that inertia: the
//! model of a bicycle whose rear frame lacks it), a stiff hinge (the rigid rider, error
//! O(1/stiffness)), and the validation of the leaning body as a part of the rear frame.

use super::super::*;
use super::*;
use nalgebra::Complex;

type C64 = Complex<f64>;

fn eig(m: &Extended, v: f64) -> Vec<C64> {
    m.state_matrix(v)
        .complex_eigenvalues()
        .iter()
        .copied()
        .collect()
}

use crate::extended::tests::nearest;

/// An upper body of the benchmark rider (check values: 40 kg, 0.2 m above a hinge at
/// 0.9 m; the rest of the benchmark's rear frame keeps a valid inertia).
pub(crate) fn torso(stiffness: f64, damping: f64) -> RiderLean {
    RiderLean {
        mass: 40.0,
        x: 0.3,
        z: -1.1,
        ixx: 1.5,
        iyy: 1.4,
        izz: 0.5,
        ixz: 0.2,
        hinge_height: 0.9,
        stiffness,
        damping,
    }
}

fn model(bike: &Bicycle, comp: Option<&Compliance>, rider: Option<RiderLean>) -> Extended {
    let t = Tyre::nominal();
    let options = ExtendedOptions {
        rider,
        ..ExtendedOptions::default()
    };
    Extended::with_options(bike, &t, &t, comp, 0.0, &options).unwrap()
}

#[test]
fn generated_file_is_fresh() {
    let script =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tools/derive_rider.py");
    let bytes = std::fs::read(&script).expect("tools/derive_rider.py");
    assert_eq!(
        crate::extended::tests::sha256(&bytes),
        crate::rider_generated::SCRIPT_SHA256,
        "rider_generated.rs is stale: run python3 tools/derive_extended.py"
    );
}

#[test]
fn the_rider_adds_two_states_named_after_it() {
    let bike = Bicycle::benchmark();
    let c = Compliance::nominal();
    let m = model(&bike, Some(&c), Some(torso(800.0, 40.0)));
    assert_eq!(
        m.state_names(),
        [
            "phi",
            "delta",
            "beta",
            "phi_rider",
            "v_y",
            "r",
            "phidot",
            "deltadot",
            "betadot",
            "phi_riderdot",
            "alpha_r",
            "alpha_f",
            "gamma_r",
            "gamma_f"
        ]
    );
    let r = model(&bike, None, Some(torso(800.0, 40.0)));
    assert_eq!(r.n_states(), 12);
    assert_eq!(r.state_names()[2], "phi_rider");
    assert_eq!(r.rider(), Some(&torso(800.0, 40.0)));
    assert!(model(&bike, None, None).rider().is_none());
}

#[test]
fn a_free_hinge_of_a_body_spinning_about_it_takes_its_roll_inertia_off_the_frame() {
    // Mass centre on the hinge axis, inertia only about it, no spring or damper: the body
    // keeps its absolute roll angle (a double zero root), and the rest rolls as a rear
    // frame whose IBxx lacks the body's ixx (the mass stays in place, on the axis).
    let bike = Bicycle::benchmark();
    let ixx = 0.5;
    let body = RiderLean {
        mass: 20.0,
        x: 0.4,
        z: -0.9,
        ixx,
        iyy: 0.0,
        izz: 0.0,
        ixz: 0.0,
        hinge_height: 0.9,
        stiffness: 0.0,
        damping: 0.0,
    };
    let lighter = Bicycle {
        IBxx: bike.IBxx - ixx,
        ..bike
    };
    for comp in [Some(Compliance::nominal()), None] {
        let hinged = model(&bike, comp.as_ref(), Some(body));
        let reference = model(&lighter, comp.as_ref(), None);
        for v in [0.5, 3.0, 6.0, 12.0] {
            let mut want = eig(&reference, v);
            want.extend([C64::new(0.0, 0.0); 2]);
            let got = eig(&hinged, v);
            let scale = want.iter().map(|z| z.norm()).fold(1.0, f64::max);
            let d = nearest(&got, &want);
            assert!(d < 1e-6 * scale.sqrt(), "v = {v}: {d:e}");
        }
    }
}

#[test]
fn a_stiff_hinge_tends_to_the_rigid_rider() {
    let bike = Bicycle::benchmark();
    let c = Compliance::nominal();
    let locked = model(&bike, Some(&c), None);
    let mut errors = vec![];
    for k in [1e4, 1e5, 1e6] {
        let hinged = model(&bike, Some(&c), Some(torso(k, 0.0)));
        let mut worst: f64 = 0.0;
        for v in [2.0, 5.0, 9.0] {
            // each locked root has its counterpart; the two left over are the hinge's
            // (|lambda| ~ sqrt(k / I)); the gap relative to the root's size
            let got = eig(&hinged, v);
            for w in eig(&locked, v) {
                let d = got
                    .iter()
                    .map(|z| (z - w).norm())
                    .fold(f64::INFINITY, f64::min);
                worst = worst.max(d / w.norm().max(1.0));
            }
        }
        errors.push(worst);
    }
    // O(1/k): each tenfold stiffness divides the gap by about ten
    assert!(errors[2] < 1e-2, "{errors:?}");
    for w in errors.windows(2) {
        let ratio = w[1] / w[0];
        assert!((0.05..0.2).contains(&ratio), "{errors:?}");
    }
}

#[test]
fn the_hinge_spring_and_damper_act_on_the_lean_only() {
    // Raising the stiffness by dk changes A0 only in the rider-lean column of the speed
    // rows, by -M^-1 e_u dk (the hinge torque -k phi_rider on phi_riderdot's equation).
    let bike = Bicycle::benchmark();
    let (a, b) = (
        model(&bike, None, Some(torso(500.0, 30.0))),
        model(&bike, None, Some(torso(600.0, 30.0))),
    );
    let n = a.n_states();
    let (jq, nq, nu) = (2, 3, 5);
    let minv = a.mass_matrix().try_inverse().unwrap();
    let (a0, b0) = (a.polynomial().0, b.polynomial().0);
    for i in 0..n {
        for j in 0..n {
            let d = b0[i * n + j] - a0[i * n + j];
            let want = if j == jq && (nq..nq + nu).contains(&i) {
                -minv[(i - nq, nu - 1)] * 100.0
            } else {
                0.0
            };
            assert!(
                (d - want).abs() < 1e-9 * (1.0 + want.abs()),
                "({i}, {j}): {d} {want}"
            );
        }
    }
    assert_eq!(a.polynomial().1, b.polynomial().1);
}

#[test]
fn the_leaning_body_must_be_a_part_of_the_rear_frame() {
    let bike = Bicycle::benchmark();
    let t = Tyre::nominal();
    let build = |r: RiderLean| {
        let options = ExtendedOptions {
            rider: Some(r),
            ..ExtendedOptions::default()
        };
        Extended::with_options(&bike, &t, &t, None, 0.0, &options)
    };
    let msg = |r: RiderLean| build(r).unwrap_err().to_string();
    let ok = torso(800.0, 40.0);
    assert!(build(ok).is_ok());
    assert!(msg(RiderLean { mass: 85.0, ..ok }).contains("rider_lean.mass"));
    assert!(msg(RiderLean { mass: 0.0, ..ok }).contains("rider_lean.mass"));
    assert!(msg(RiderLean {
        stiffness: -1.0,
        ..ok
    })
    .contains("rider_lean.stiffness"));
    assert!(msg(RiderLean {
        damping: f64::NAN,
        ..ok
    })
    .contains("rider_lean.damping"));
    assert!(msg(RiderLean {
        hinge_height: 0.0,
        ..ok
    })
    .contains("rider_lean.hinge_height"));
    assert!(msg(RiderLean { ixz: 2.0, ..ok }).contains("rider_lean.ixz"));
    // a body inside the mass but with more roll inertia than the whole rear frame
    let e = msg(RiderLean { ixx: 20.0, ..ok });
    assert!(e.contains("impossible inertia"), "{e}");
    // the remainder of the benchmark frame without this torso, by hand (parallel axes)
    let [ixx, _, izz, ixz] = ok.remainder_inertia(&bike);
    // same x: the remainder (45 kg) lies below B's mass centre, on its vertical
    let zr: f64 = (85.0 * -0.9 - 40.0 * -1.1) / 45.0;
    let ixx_hand = 9.2 + 85.0 * (-0.9 - zr).powi(2) - 1.5 - 40.0 * (-1.1 - zr).powi(2);
    let (izz_hand, ixz_hand) = (2.8 - 0.5, 2.4 - 0.2);
    assert!((ixx - ixx_hand).abs() < 1e-12 && (izz - izz_hand).abs() < 1e-12);
    assert!((ixz - ixz_hand).abs() < 1e-12);
}

#[test]
fn the_lean_mode_is_labelled_rider_and_the_others_keep_their_labels() {
    use crate::modes::{sweep, Label, ModeOptions};
    let bike = Bicycle::benchmark();
    let c = Compliance::nominal();
    let v: Vec<f64> = (0..=50).map(|k| 0.5 * k as f64).collect();
    let labels = |m: &Extended| {
        let s = sweep(&m.state_space(), &v, &ModeOptions::default()).unwrap();
        s.modes.iter().map(|m| m.label).collect::<Vec<_>>()
    };
    let locked = labels(&model(&bike, Some(&c), None));
    assert!(!locked.contains(&Label::Rider));
    let hinged = labels(&model(&bike, Some(&c), Some(torso(800.0, 40.0))));
    assert_eq!(
        hinged.iter().filter(|&&l| l == Label::Rider).count(),
        1,
        "{hinged:?}"
    );
    for l in [
        Label::Weave,
        Label::Capsize,
        Label::Castering,
        Label::Wobble,
    ] {
        assert_eq!(
            locked.contains(&l),
            hinged.contains(&l),
            "{l:?}: {locked:?} / {hinged:?}"
        );
    }
}
