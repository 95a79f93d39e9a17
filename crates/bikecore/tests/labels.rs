//! Issue #4: mode labels are a property of the model, not of the eigenvalue kernel's
//! rounding, the caller's grid or the speed range. Models: the benchmark, pista_rider and
//! browser_jason bicycles (Whipple; extended rigid and compliant, nominal Doria & Roa
//! tyres), and the Electra-Glide motorcycle (`python/bikestab/data/vehicles`).
#![allow(clippy::needless_range_loop)]

use bikecore::critical::Crossing;
use bikecore::eig::eigenvalues_dense;
use bikecore::extended::Extended;
use bikecore::model::StateSpace;
use bikecore::modes::{sweep, Analysis, EigenSolver, Label, ModeOptions, Sweep};
use bikecore::whipple::Canonical;
use bikecore::{Bicycle, Compliance, Tyre};
use num_complex::Complex64 as C;

mod support;
use support::vehicle;

/// The bicycles: (name, Whipple, extended rigid, extended compliant), nominal tyres.
fn bicycles() -> Vec<(String, StateSpace)> {
    let (t, k) = (Tyre::nominal(), Compliance::nominal());
    let mut out = vec![];
    for name in ["benchmark", "pista_rider", "browser_jason"] {
        let (b, _, _, _) = vehicle(name);
        out.push((
            format!("{name} whipple"),
            Canonical::new(&b).unwrap().state_space(),
        ));
        for (kn, c) in [("rigid", None), ("compliant", Some(&k))] {
            let ss = Extended::new(&b, &t, &t, c, 0.0).unwrap().state_space();
            out.push((format!("{name} {kn}"), ss));
        }
    }
    out
}

fn electra_glide(rigid: bool) -> StateSpace {
    let (b, t, c, cd) = vehicle("electra_glide");
    let t = t.unwrap();
    let c = if rigid { None } else { c };
    Extended::new(&b, &t, &t, c.as_ref(), cd)
        .unwrap()
        .state_space()
}

fn grid(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|k| (lo + (hi - lo) * k as f64 / (n - 1) as f64).min(hi))
        .collect()
}

fn with_solver(solver: EigenSolver) -> ModeOptions {
    ModeOptions {
        solver,
        ..Default::default()
    }
}

/// Mode `name`'s values (every curve, folded into the upper half plane, sorted) at `k`.
fn mode_values(s: &Sweep, name: &str, k: usize) -> Vec<C> {
    let m = s.modes.iter().find(|m| m.name == name).unwrap();
    let mut z: Vec<C> = m
        .curves
        .iter()
        .map(|&i| C::new(s.eigenvalues[k][i].re, s.eigenvalues[k][i].im.abs()))
        .collect();
    z.sort_by(|a, b| a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im)));
    z
}

fn names(s: &Sweep) -> Vec<(String, Label, usize)> {
    s.modes
        .iter()
        .map(|m| (m.name.clone(), m.label, m.curves.len()))
        .collect()
}

#[test]
fn labels_do_not_depend_on_the_eigenvalue_kernel() {
    let speeds = grid(0.0, 25.0, 101);
    let mut models = bicycles();
    models.push(("electra_glide rigid".into(), electra_glide(true)));
    models.push(("electra_glide compliant".into(), electra_glide(false)));
    for (name, ss) in &models {
        let h = sweep(ss, &speeds, &with_solver(EigenSolver::Hqr)).unwrap();
        let n = sweep(ss, &speeds, &with_solver(EigenSolver::Nalgebra)).unwrap();
        assert_eq!(names(&h), names(&n), "{name}");
        assert_eq!(h.curve_mode, n.curve_mode, "{name}");
        for (mh, mn) in h.modes.iter().zip(&n.modes) {
            for c in 0..6 {
                let d = (mh.composition[c] - mn.composition[c]).abs();
                assert!(d < 1e-8, "{name} {}: {:?} vs {:?}", mh.name, mh, mn);
            }
        }
        // The same curves: the two kernels' eigenvalues agree to rounding at every speed.
        for k in 0..speeds.len() {
            let scale = h.eigenvalues[k]
                .iter()
                .fold(1.0_f64, |s, z| s.max(z.norm()));
            for (a, b) in h.eigenvalues[k].iter().zip(&n.eigenvalues[k]) {
                assert!(
                    (a - b).norm() < 1e-9 * scale,
                    "{name} v {}: {a} vs {b}",
                    speeds[k]
                );
            }
        }
    }
    // Critical speeds of the benchmark with either kernel: the 40-digit reference values
    // (Meijaard et al. 2007; tests/reference/benchmark_matrices.toml).
    let w = Canonical::new(&Bicycle::benchmark()).unwrap().state_space();
    for solver in [EigenSolver::Hqr, EigenSolver::Nalgebra] {
        let s = sweep(&w, &speeds, &with_solver(solver)).unwrap();
        let at = |name: &str, crossing: Crossing| {
            s.critical
                .iter()
                .find(|e| e.name == name && e.crossing == crossing)
                .unwrap()
                .speed
        };
        assert!(
            (at("weave", Crossing::Stabilises) - 4.292382536341104).abs() < 1e-10,
            "{solver:?}"
        );
        assert!(
            (at("capsize", Crossing::Destabilises) - 6.024_262_015_388_359).abs() < 1e-10,
            "{solver:?}"
        );
    }
}

#[test]
fn labels_do_not_depend_on_refined_or_shifted_grids() {
    let coarse = grid(0.0, 25.0, 101);
    let fine = grid(0.0, 25.0, 401);
    let shifted: Vec<f64> = coarse.iter().map(|v| v + 0.1).collect();
    let odd = grid(0.37, 24.9, 77);
    for (name, ss) in bicycles() {
        let c = sweep(&ss, &coarse, &ModeOptions::default()).unwrap();
        let f = sweep(&ss, &fine, &ModeOptions::default()).unwrap();
        // Same modes (labels, curves, compositions, bit for bit: the skeleton and the label
        // speeds are the same for every grid).
        for (gname, g) in [("fine", &fine), ("shifted", &shifted), ("odd", &odd)] {
            let s = sweep(&ss, g, &ModeOptions::default()).unwrap();
            assert_eq!(c.modes, s.modes, "{name}: {gname} grid");
            assert_eq!(c.curve_mode, s.curve_mode, "{name}: {gname} grid");
        }
        // The same eigenvalue under the same name at the common speeds (every 4th fine).
        for k in 0..coarse.len() {
            assert_eq!(f.speeds[4 * k], coarse[k]);
            for m in &c.modes {
                assert_eq!(
                    mode_values(&c, &m.name, k),
                    mode_values(&f, &m.name, 4 * k),
                    "{name}: {} at {} m/s",
                    m.name,
                    coarse[k]
                );
            }
        }
        // Critical speeds of the shifted grid's range are those of the coarse one there.
        let s = sweep(&ss, &shifted, &ModeOptions::default()).unwrap();
        for e in c.critical.iter().filter(|e| e.speed > 0.1 + 1e-6) {
            assert!(
                s.critical.iter().any(|x| x.name == e.name
                    && x.crossing == e.crossing
                    && (x.speed - e.speed).abs() < 1e-9),
                "{name}: {} {:?} at {} missing on the shifted grid",
                e.name,
                e.crossing,
                e.speed
            );
        }
    }
}

#[test]
fn motorcycle_labels_do_not_depend_on_the_range() {
    for rigid in [true, false] {
        let ss = electra_glide(rigid);
        let common = grid(20.0, 39.0, 20);
        let with = |g: Vec<f64>| {
            let mut v: Vec<f64> = g.into_iter().chain(common.iter().copied()).collect();
            v.sort_by(f64::total_cmp);
            v.dedup();
            let s = sweep(&ss, &v, &ModeOptions::default()).unwrap();
            let ks: Vec<usize> = common
                .iter()
                .map(|c| v.iter().position(|x| x == c).unwrap())
                .collect();
            (s, ks)
        };
        let (r, rk) = with(grid(0.0, 45.0, 91));
        let labels: Vec<Label> = r.modes.iter().map(|m| m.label).collect();
        for l in [
            Label::Weave,
            Label::Wobble,
            Label::Capsize,
            Label::Castering,
        ] {
            assert_eq!(labels.iter().filter(|&&x| x == l).count(), 1, "{labels:?}");
        }
        assert!(r.modes.iter().all(|m| m.curves.len() <= 2));
        for g in [
            grid(5.0, 45.0, 81),
            grid(20.0, 45.0, 26),
            grid(20.0, 45.0, 251),
            grid(0.0, 60.0, 121),
            grid(0.0, 39.0, 79),
        ] {
            let (s, sk) = with(g.clone());
            assert_eq!(
                names(&r),
                names(&s),
                "rigid {rigid}, [{}, {}]",
                g[0],
                g[g.len() - 1]
            );
            for m in &r.modes {
                for (&a, &b) in rk.iter().zip(&sk) {
                    assert_eq!(mode_values(&r, &m.name, a), mode_values(&s, &m.name, b));
                }
            }
        }
        // Independent check of the weave's birth (nalgebra's dense Schur form, not the
        // tracking): no complex pair below 10 rad/s just before the coalescence, one just
        // after; the weave's frequency at 80 mph (35.8 m/s) is near the 2 Hz Calspan saw.
        let e = r
            .critical
            .iter()
            .find(|e| e.name == "weave" && e.crossing == Crossing::RealToComplex && e.speed > 5.0)
            .expect("weave coalescence");
        assert!((5.5..7.0).contains(&e.speed), "{}", e.speed);
        let slow_pairs = |v: f64| {
            eigenvalues_dense(&ss.state_matrix(v), ss.n)
                .unwrap()
                .iter()
                .filter(|z| z.im > 0.0 && z.im < 10.0)
                .count()
        };
        assert_eq!(slow_pairs(e.speed - 1e-6), 0);
        assert_eq!(slow_pairs(e.speed + 1e-6), 1);
        let mut a = Analysis::new(&ss, &[35.76], &ModeOptions::default()).unwrap();
        let vals = a.eval(35.76).unwrap();
        let w = a.mode_value(a.mode(Label::Weave).unwrap(), &vals);
        let f = w.im / (2.0 * std::f64::consts::PI);
        assert!((1.6..2.1).contains(&f), "weave {f} Hz at 80 mph");
    }
}
