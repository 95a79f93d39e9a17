//! Mode tracking, labels, critical speeds and indexes on any StateSpace: the Whipple
//! benchmark against `critical.rs` and the 40-digit reference speeds, a Whipple model with
//! an ignorable (zero-eigenvalue) state, and a synthetic 12-state model with the extended
//! model's state names (twist oscillator, lateral/yaw lags, tyre relaxation).
#![allow(clippy::needless_range_loop)]

use bikecore::critical::Crossing;
use bikecore::eig::{eigenvalues_dense, sort_roots};
use bikecore::indexes::{indexes, indexes_batch, IndexOptions, Indexes};
use bikecore::model::StateSpace;
use bikecore::modes::{
    eigenvector, frequency_response, hungarian, mode_shape, sweep, Label, ModeOptions,
};
use bikecore::parallel::with_threads;
use bikecore::whipple::{Canonical, CharPoly};
use bikecore::Bicycle;
use num_complex::Complex64 as C;
use std::path::PathBuf;

fn reference(name: &str) -> f64 {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/reference");
    let text = std::fs::read_to_string(dir.join("benchmark_matrices.toml")).unwrap();
    let doc: toml::Table = text.parse().unwrap();
    doc[name].as_float().unwrap()
}

fn whipple() -> StateSpace {
    Canonical::new(&Bicycle::benchmark()).unwrap().state_space()
}

/// Whipple plus the yaw angle psi (psi' = (v cos(lam)/w) delta + (c cos(lam)/w) deltadot):
/// an ignorable coordinate, so one eigenvalue is exactly zero at every speed.
fn whipple_with_yaw() -> StateSpace {
    let w = whipple();
    let n = 5;
    let b = Bicycle::benchmark();
    let mut a = [vec![0.0; 25], vec![0.0; 25], vec![0.0; 25]];
    for k in 0..3 {
        for i in 0..4 {
            for j in 0..4 {
                a[k][i * n + j] = w.a[k][i * 4 + j];
            }
        }
    }
    a[1][4 * n + 1] = b.lam.cos() / b.w;
    a[0][4 * n + 3] = b.c * b.lam.cos() / b.w;
    let mut bb = vec![0.0; 10];
    bb[..8].copy_from_slice(&w.b);
    StateSpace::new(
        vec!["phi", "delta", "phidot", "deltadot", "psi"],
        vec!["Tphi", "Tdelta"],
        a,
        bb,
    )
    .unwrap()
}

/// A synthetic 12-state model with the extended model's state order: the Whipple block
/// on (phi, delta, phidot, deltadot); a twist oscillator beta (about 8 Hz) coupled to
/// steer whose damping falls with speed (`-4 + 0.5 v` 1/s, so it destabilises near
/// 8 m/s); first-order lags v_y, r; relaxation `alpha' = -(v/sigma) alpha + ...` of four
/// tyre states (all zero eigenvalues at v = 0).
fn synthetic12() -> StateSpace {
    let w = whipple();
    let n = 12;
    let mut a = [vec![0.0; n * n], vec![0.0; n * n], vec![0.0; n * n]];
    let map = [0usize, 1, 5, 6];
    for k in 0..3 {
        for i in 0..4 {
            for j in 0..4 {
                a[k][map[i] * n + map[j]] = w.a[k][i * 4 + j];
            }
        }
    }
    let mut set = |k: usize, i: usize, j: usize, x: f64| a[k][i * n + j] = x;
    set(0, 2, 7, 1.0);
    set(0, 7, 2, -2500.0);
    set(0, 7, 7, -4.0);
    set(1, 7, 7, 0.5);
    set(0, 7, 1, 800.0);
    set(0, 6, 2, 200.0);
    set(0, 3, 3, -6.0);
    set(1, 3, 3, -0.5);
    set(0, 3, 1, 0.3);
    set(0, 4, 4, -3.0);
    set(1, 4, 0, 0.05);
    set(1, 8, 8, -5.0);
    set(0, 8, 3, -0.5);
    set(1, 9, 9, -4.0);
    set(0, 9, 6, -0.2);
    set(1, 10, 10, -50.0);
    set(0, 10, 5, 0.1);
    set(1, 11, 11, -40.0);
    set(0, 11, 5, 0.1);
    set(0, 6, 9, -2.0);
    let mut b = vec![0.0; n * 2];
    for i in 0..4 {
        for j in 0..2 {
            b[map[i] * 2 + j] = w.b[i * 2 + j];
        }
    }
    StateSpace::new(
        vec![
            "phi", "delta", "beta", "v_y", "r", "phidot", "deltadot", "betadot", "alpha_r",
            "alpha_f", "gamma_r", "gamma_f",
        ],
        vec!["Tphi", "Tdelta"],
        a,
        b,
    )
    .unwrap()
}

fn event(ix: &Indexes, name: &str, c: Crossing) -> Vec<f64> {
    ix.critical
        .iter()
        .filter(|e| e.name == name && e.crossing == c)
        .map(|e| e.speed)
        .collect()
}

#[test]
fn whipple_critical_speeds_agree_with_the_quartic_and_the_reference() {
    let ix = indexes(&whipple(), &IndexOptions::default()).unwrap();
    let cp = CharPoly::new(&Canonical::new(&Bicycle::benchmark()).unwrap());
    let exact = cp.critical_speeds(0.0, 25.0).unwrap();
    let weave = event(&ix, "weave", Crossing::Stabilises);
    let capsize = event(&ix, "capsize", Crossing::Destabilises);
    let coal = event(&ix, "weave", Crossing::RealToComplex);
    assert_eq!(
        (weave.len(), capsize.len(), coal.len()),
        (1, 1, 1),
        "{ix:?}"
    );
    assert_eq!(ix.critical.len(), 3, "{:?}", ix.critical);
    assert!((weave[0] - exact.hopf[0].speed).abs() < 1e-10);
    assert!((capsize[0] - exact.real_crossings[0].speed).abs() < 1e-10);
    assert!((coal[0] - exact.coalescences[0].speed).abs() < 1e-10);
    assert!((weave[0] - reference("weave_speed")).abs() < 1e-10);
    assert!((capsize[0] - reference("capsize_speed")).abs() < 1e-10);
    // Self-stable exactly between weave and capsize speeds.
    assert_eq!(ix.self_stable_intervals.len(), 1);
    let (a, b) = ix.self_stable_intervals[0];
    assert!((a - weave[0]).abs() < 1e-12 && (b - capsize[0]).abs() < 1e-12);
    assert!((ix.self_stability_range - (capsize[0] - weave[0])).abs() < 1e-12);
    assert_eq!(ix.weave_unstable, Some(true));
    assert_eq!(ix.capsize_unstable, Some(true));
    assert_eq!(ix.wobble_area, None);
    assert!(ix.tolerance <= 1e-8, "{}", ix.tolerance);
    assert!(ix.solves < 400, "{} solves", ix.solves);
}

#[test]
fn whipple_labels_follow_the_benchmark_modes() {
    let speeds: Vec<f64> = (0..=100).map(|k| 0.1 * k as f64).collect();
    let s = sweep(&whipple(), &speeds, &ModeOptions::default()).unwrap();
    let names: Vec<&str> = s.modes.iter().map(|m| m.name.as_str()).collect();
    assert_eq!(names, ["weave", "capsize", "castering"]);
    let weave = &s.modes[0];
    assert_eq!(weave.curves.len(), 2);
    for (k, &v) in speeds.iter().enumerate() {
        let e = &s.eigenvalues[k];
        let w: Vec<C> = weave.curves.iter().map(|&i| e[i]).collect();
        let cap = e[s.modes[1].curves[0]];
        let cas = e[s.modes[2].curves[0]];
        assert_eq!(cap.im, 0.0);
        assert_eq!(cas.im, 0.0);
        // Castering is the most negative root; weave is the pair above coalescence and
        // the two largest real roots below it.
        assert!(e.iter().all(|z| z.re >= cas.re), "v={v}");
        if v > 0.69 {
            assert!(w[0].im != 0.0 && w[0] == w[1].conj(), "v={v} {w:?}");
        } else if v < 0.68 {
            assert!(w.iter().all(|z| z.im == 0.0 && z.re > cap.re), "v={v}");
        }
    }
    // Sorting by real part (eigenvalues_batch order) swaps weave and capsize where
    // their real parts cross (between 3 and 5 m/s); the tracked capsize curve stays real.
    let at = |v: f64| {
        let mut e = eigenvalues_dense(&whipple().state_matrix(v), 4).unwrap();
        sort_roots(&mut e);
        e
    };
    assert_eq!(at(3.0)[1].im, 0.0); // sorted slot 1 is capsize at 3 m/s
    assert!(at(5.0)[1].im != 0.0); // ... and weave at 5 m/s
}

#[test]
fn labels_do_not_depend_on_the_grid() {
    let ss = synthetic12();
    let grids: Vec<Vec<f64>> = vec![
        (0..=25).map(|k| k as f64).collect(),
        (0..=250).map(|k| 0.1 * k as f64 + 0.037).collect(),
        vec![13.3, 0.2, 7.77, 24.9],
        (0..=40)
            .map(|k| 0.31 * k as f64 * (1.0 + 0.01 * (k % 3) as f64))
            .collect(),
    ];
    let base = sweep(&ss, &[0.5, 3.0, 8.0, 20.0], &ModeOptions::default()).unwrap();
    let names = |s: &bikecore::modes::Sweep| -> Vec<String> {
        s.modes.iter().map(|m| m.name.clone()).collect()
    };
    for g in &grids {
        let s = sweep(&ss, g, &ModeOptions::default()).unwrap();
        assert_eq!(names(&s), names(&base));
        for (m, mb) in s.modes.iter().zip(&base.modes) {
            assert_eq!(m.curves, mb.curves, "{}", m.name);
        }
        // The same speed gives the same eigenvalue in the same mode, whatever the grid.
        let s2 = sweep(&ss, &[g[1]], &ModeOptions::default()).unwrap();
        for i in 0..12 {
            assert_eq!(
                s.eigenvalues[1][i], s2.eigenvalues[0][i],
                "curve {i} mode {} v {} {:?} {:?}",
                s.modes[s.curve_mode[i]].name, g[1], s.eigenvalues[1], s2.eigenvalues[0]
            );
        }
    }
}

#[test]
fn synthetic_extended_model_wobble_weave_tyre() {
    let ss = synthetic12();
    let speeds: Vec<f64> = (0..=250).map(|k| 0.1 * k as f64).collect();
    let s = sweep(&ss, &speeds, &ModeOptions::default()).unwrap();
    let names: Vec<&str> = s.modes.iter().map(|m| m.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "weave",
            "capsize",
            "castering",
            "wobble",
            "tyre",
            "tyre_2",
            "tyre_3",
            "tyre_4",
            "other",
            "other_2"
        ],
        "{:#?}",
        s.modes
    );
    let wob = s.modes.iter().find(|m| m.label == Label::Wobble).unwrap();
    for (k, e) in s.eigenvalues.iter().enumerate() {
        // Wobble: the 7-9 Hz pair at every speed, the highest frequency of the model.
        let f = e[wob.curves[0]].im.abs() / (2.0 * std::f64::consts::PI);
        assert!(f > 7.0 && f < 9.0, "v={} f={f}", speeds[k]);
        assert!(e.iter().all(|z| z.im.abs() <= e[wob.curves[0]].im.abs()));
    }
    // Wobble destabilises where its real part crosses zero: compare with bisection on
    // the highest-frequency pair of the dense eigenvalues (independent of the tracking).
    let re_wobble = |v: f64| {
        let e = eigenvalues_dense(&ss.state_matrix(v), 12).unwrap();
        e.iter().max_by(|a, b| a.im.total_cmp(&b.im)).unwrap().re
    };
    let (mut lo, mut hi) = (1.0, 20.0);
    assert!(re_wobble(lo) < 0.0 && re_wobble(hi) > 0.0);
    for _ in 0..60 {
        let m = 0.5 * (lo + hi);
        if re_wobble(m) < 0.0 {
            lo = m
        } else {
            hi = m
        }
    }
    let ix = indexes(&ss, &IndexOptions::default()).unwrap();
    let w = event(&ix, "wobble", Crossing::Destabilises);
    assert_eq!(w.len(), 1, "{:?}", ix.critical);
    assert!((w[0] - lo).abs() < 1e-10, "{} vs {lo}", w[0]);
    assert!(event(&ix, "weave", Crossing::RealToComplex).len() == 1);
    assert!(ix.wobble_area.unwrap() > 0.0);
    assert_eq!(ix.wobble_unstable, Some(true));
    assert!(ix.tolerance <= 1e-8);
    // Self-stable only where weave, capsize and wobble are all stable.
    for &(a, b) in &ix.self_stable_intervals {
        assert!(a >= event(&ix, "weave", Crossing::Stabilises)[0] - 1e-12);
        assert!(b <= w[0] + 1e-12);
    }
    eprintln!(
        "synthetic 12-state: {} solves, {} segments, tolerance {:e}",
        ix.solves, ix.segments, ix.tolerance
    );
}

#[test]
fn an_identically_zero_eigenvalue_is_tracked_and_left_out() {
    let ix0 = indexes(&whipple(), &IndexOptions::default()).unwrap();
    let ss = whipple_with_yaw();
    let s = sweep(&ss, &[0.0, 1.0, 5.0], &ModeOptions::default()).unwrap();
    let names: Vec<&str> = s.modes.iter().map(|m| m.name.as_str()).collect();
    assert_eq!(names, ["weave", "capsize", "castering", "other"]);
    let zero = s.modes[3].curves[0];
    for e in &s.eigenvalues {
        assert!(e[zero].norm() < 1e-12, "{e:?}");
    }
    let ix = indexes(&ss, &IndexOptions::default()).unwrap();
    for (a, b) in [
        (ix.weave_area.unwrap(), ix0.weave_area.unwrap()),
        (ix.capsize_area.unwrap(), ix0.capsize_area.unwrap()),
        (ix.self_stability_area, ix0.self_stability_area),
        (ix.self_stability_range, ix0.self_stability_range),
    ] {
        assert!((a - b).abs() <= 1e-8 * b.abs(), "{a} vs {b}");
    }
}

#[test]
fn areas_converge_and_add_up() {
    let ss = whipple();
    let ix = indexes(&ss, &IndexOptions::default()).unwrap();
    let tight = indexes(
        &ss,
        &IndexOptions {
            rtol: 1e-12,
            ..Default::default()
        },
    )
    .unwrap();
    let split: Vec<Indexes> = [(0.0, 5.1), (5.1, 25.0)]
        .iter()
        .map(|&(a, b)| {
            indexes(
                &ss,
                &IndexOptions {
                    v_min: a,
                    v_max: b,
                    ..Default::default()
                },
            )
            .unwrap()
        })
        .collect();
    let get = |i: &Indexes| {
        [
            i.weave_area.unwrap(),
            i.capsize_area.unwrap(),
            i.self_stability_area,
        ]
    };
    for k in 0..3 {
        let (a, t) = (get(&ix)[k], get(&tight)[k]);
        let s = get(&split[0])[k] + get(&split[1])[k];
        assert!((a - t).abs() <= 1e-8 * t, "{k}: {a} vs {t}");
        assert!((s - t).abs() <= 2e-8 * t, "{k}: {s} vs {t}");
    }
}

#[test]
fn batch_is_identical_for_any_thread_count() {
    let models = vec![whipple(), synthetic12(), whipple_with_yaw(), whipple()];
    let opts = IndexOptions::default();
    let one = with_threads(Some(1), || indexes_batch(&models, &opts)).unwrap();
    let two = with_threads(Some(2), || indexes_batch(&models, &opts)).unwrap();
    assert_eq!(one, two);
    assert_eq!(one[0], one[3]);
}

#[test]
fn eigenvectors_and_mode_shapes() {
    let ss = synthetic12();
    let a = ss.state_matrix(6.0);
    for lam in eigenvalues_dense(&a, 12).unwrap() {
        let x = eigenvector(&a, 12, lam);
        let norm = a.iter().fold(0.0_f64, |s, v| s.max(v.abs()));
        for i in 0..12 {
            let ax: C = (0..12).map(|j| x[j] * a[i * 12 + j]).sum();
            assert!((ax - lam * x[i]).norm() < 1e-10 * norm, "{lam}");
        }
    }
    let w = mode_shape(&whipple(), "weave", 5.0, &ModeOptions::default()).unwrap();
    assert!((w.eigenvalue.re + 0.775_341_882).abs() < 1e-8);
    assert!(w.eigenvalue.im > 0.0);
    assert!(w.vector.iter().any(|z| *z == C::new(1.0, 0.0)));
    assert!(mode_shape(&whipple(), "wobble", 5.0, &ModeOptions::default()).is_err());
}

#[test]
fn hungarian_is_optimal_on_small_problems() {
    let mut s: u64 = 0x9E3779B97F4A7C15;
    let mut rnd = || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    for n in 1..=5 {
        for _ in 0..20 {
            let c: Vec<f64> = (0..n * n).map(|_| rnd()).collect();
            let p = hungarian(&c, n);
            let got: f64 = (0..n).map(|i| c[i * n + p[i]]).sum();
            // Brute force over all permutations.
            let mut best = f64::INFINITY;
            let mut perm: Vec<usize> = (0..n).collect();
            permute(&mut perm, 0, &mut |q| {
                best = best.min((0..n).map(|i| c[i * n + q[i]]).sum());
            });
            assert!((got - best).abs() < 1e-12, "n={n}");
        }
    }
}

fn permute(p: &mut Vec<usize>, k: usize, f: &mut impl FnMut(&[usize])) {
    if k == p.len() {
        f(p);
        return;
    }
    for i in k..p.len() {
        p.swap(k, i);
        permute(p, k + 1, f);
        p.swap(k, i);
    }
}

#[test]
fn frequency_response_solves_the_resolvent() {
    let ss = whipple();
    let v = 4.0;
    let a = ss.state_matrix(v);
    let freqs = [0.01, 0.5, 1.0, 3.3];
    for input in 0..2 {
        let g = frequency_response(&ss, v, input, 0, &freqs).unwrap();
        for (k, &f) in freqs.iter().enumerate() {
            let w = 2.0 * std::f64::consts::PI * f;
            let m = nalgebra::DMatrix::from_fn(4, 4, |i, j| {
                C::new(0.0, if i == j { w } else { 0.0 }) - C::new(a[i * 4 + j], 0.0)
            });
            let inv = m.try_inverse().unwrap();
            let want: C = (0..4).map(|j| inv[(0, j)] * ss.b[j * 2 + input]).sum();
            assert!((g[k] - want).norm() < 1e-12 * want.norm().max(1e-12));
        }
    }
    assert!(frequency_response(&ss, v, 2, 0, &freqs).is_err());
}
