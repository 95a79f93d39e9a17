//! Tests of the extended model against independent references: the 40-digit benchmark
//! (Whipple) eigenvalues in the nonholonomic limit, structural identities, the rigid
//! front as the stiff limit, and the Doria & Roa (2017) sanity anchor.

use super::*;
use nalgebra::Complex;
use proptest::prelude::*;

type C64 = Complex<f64>;

fn reference_dir() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/reference")
}

fn eig(a: &DMatrix<f64>) -> Vec<C64> {
    a.complex_eigenvalues().iter().copied().collect()
}

/// Greedy one-to-one matching of equally many values; returns the largest distance.
fn match_sets(got: &[C64], want: &[C64]) -> f64 {
    assert_eq!(got.len(), want.len());
    nearest(got, want)
}

/// Each of `want` matched to its nearest unused value of `got`; the largest distance
/// (shared by the tests of the no-lag closure and of the rider's hinge).
pub(super) fn nearest(got: &[C64], want: &[C64]) -> f64 {
    let mut pool: Vec<C64> = got.to_vec();
    let mut worst: f64 = 0.0;
    for w in want {
        let (k, d) = pool
            .iter()
            .enumerate()
            .map(|(k, z)| (k, (z - w).norm()))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .unwrap();
        worst = worst.max(d);
        pool.swap_remove(k);
    }
    worst
}

fn nonholonomic_tyre() -> Tyre {
    Tyre {
        C_alpha: 1e6,
        C_gamma: 0.0,
        C_Malpha: 0.0,
        C_Mgamma: 0.0,
        C_Mx: 0.0,
        sigma_alpha: 1e-5,
        sigma_gamma: 1e-6,
    }
}

/// Benchmark eigenvalues from `benchmark_eigenvalues.csv` at speed `v`.
fn whipple_reference(v: f64) -> Vec<C64> {
    let text = std::fs::read_to_string(reference_dir().join("benchmark_eigenvalues.csv"))
        .expect("tests/reference/benchmark_eigenvalues.csv");
    for line in text.lines() {
        if line.starts_with('#') || line.starts_with('v') || line.trim().is_empty() {
            continue;
        }
        let x: Vec<f64> = line.split(',').map(|s| s.trim().parse().unwrap()).collect();
        if (x[0] - v).abs() < 1e-12 {
            return (0..4)
                .map(|k| C64::new(x[1 + 2 * k], x[2 + 2 * k]))
                .collect();
        }
    }
    panic!("speed {v} not in the reference file");
}

#[test]
fn nonholonomic_limit_gives_the_benchmark_eigenvalues() {
    let bike = Bicycle::benchmark();
    let tyre = nonholonomic_tyre();
    let stiff = Compliance {
        k_beta: 1e9,
        c_beta: 0.0,
        h_beta: 0.32,
    };
    for compliance in [Some(&stiff), None] {
        let model = Extended::new(&bike, &tyre, &tyre, compliance, 0.0).unwrap();
        for v in [2.0, 4.0, 6.0, 8.0] {
            let mut ev = eig(&model.state_matrix(v));
            ev.sort_by(|a, b| a.norm().total_cmp(&b.norm()));
            let want = whipple_reference(v);
            let err = match_sets(&ev[..4], &want);
            assert!(
                err < 1e-4,
                "v = {v}: slow eigenvalues {:?} vs {want:?}",
                &ev[..4]
            );
            assert!(ev[4..].iter().all(|z| z.norm() > 100.0), "v = {v}: {ev:?}");
        }
    }
}

#[test]
fn mass_and_gravity_of_the_benchmark() {
    let m = Extended::new(
        &Bicycle::benchmark(),
        &Tyre::nominal(),
        &Tyre::nominal(),
        Some(&Compliance::nominal()),
        0.0,
    )
    .unwrap();
    let g = m.gravity_stiffness();
    // roll/steer block of g K0 is the benchmark's (Meijaard et al. 2007, eq. (A 22)):
    // K0 = [[-80.95, -2.5995168524987164], [-2.5995168524987164, -0.80329488458617688]]
    let k0 = [
        [-80.95, -2.5995168524987164],
        [-2.5995168524987164, -0.8032948845861769],
    ];
    for i in 0..2 {
        for j in 0..2 {
            assert!((g[(i, j)] - 9.81 * k0[i][j]).abs() < 1e-10, "{g}");
        }
    }
    let mm = m.mass_matrix();
    // rear-contact lateral translation carries the whole mass
    assert!((mm[(0, 0)] - 94.0).abs() < 1e-12);
}

fn check_structure(bike: &Bicycle) {
    for compliance in [Some(Compliance::nominal()), None] {
        let m = Extended::new(
            bike,
            &Tyre::nominal(),
            &Tyre::nominal(),
            compliance.as_ref(),
            0.0,
        )
        .unwrap();
        let mm = m.mass_matrix();
        let scale = mm.amax();
        assert!((&mm - mm.transpose()).amax() <= 1e-12 * scale, "{mm}");
        assert!(
            mm.clone().cholesky().is_some(),
            "not positive definite: {mm}"
        );
        let k = m.gravity_stiffness();
        assert!((&k - k.transpose()).amax() <= 1e-10 * k.amax(), "{k}");
    }
}

#[test]
fn structure_of_the_benchmark() {
    check_structure(&Bicycle::benchmark());
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, rng_seed: proptest::test_runner::RngSeed::Fixed(7), ..ProptestConfig::default() })]
    #[test]
    fn structure_of_perturbed_bicycles(f in proptest::collection::vec(0.8f64..1.2, 26)) {
        let mut b = Bicycle::benchmark();
        let mut vals = b.to_vec();
        for (x, s) in vals.iter_mut().zip(&f) {
            *x *= s;
        }
        // keep the product of inertia small enough for a valid tensor
        b = match Bicycle::from_slice(&vals) {
            Ok(b) => b,
            Err(_) => return Ok(()),
        };
        check_structure(&b);
    }
}

#[test]
fn rigid_front_is_the_stiff_limit() {
    let bike = Bicycle::benchmark();
    let t = Tyre::nominal();
    let rigid = Extended::new(&bike, &t, &t, None, 0.0).unwrap();
    assert_eq!(rigid.n_states(), 10);
    for v in [1.0, 5.0, 12.0] {
        let want = eig(&rigid.state_matrix(v));
        let mut last = f64::INFINITY;
        for k_beta in [1e8, 1e9, 1e10] {
            let k = Compliance {
                k_beta,
                ..Compliance::nominal()
            };
            let model = Extended::new(&bike, &t, &t, Some(&k), 0.0).unwrap();
            let mut ev = eig(&model.state_matrix(v));
            ev.sort_by(|a, b| a.norm().total_cmp(&b.norm()));
            // the two fastest are the twist pair, |lambda| ~ sqrt(k_beta / I)
            assert!(ev[10].norm() > 1e3 && ev[11].norm() > 1e3, "{ev:?}");
            let err = match_sets(&ev[..10], &want);
            let rel = err / want.iter().map(|z| z.norm()).fold(1.0, f64::max);
            assert!(rel < 1e-3 * 1e8 / k_beta, "v = {v}, k = {k_beta}: {rel}");
            assert!(err < last, "no convergence: {err} after {last}");
            last = err;
        }
    }
}

#[test]
fn conjugate_pairs_and_trace() {
    let bike = Bicycle::benchmark();
    let t = Tyre::nominal();
    for compliance in [Some(Compliance::nominal()), None] {
        let m = Extended::new(&bike, &t, &t, compliance.as_ref(), 3.0).unwrap();
        for v in [0.0, 0.7, 4.0, 9.0, 25.0] {
            let a = m.state_matrix(v);
            let ev = eig(&a);
            let total: C64 = ev.iter().sum();
            let size: f64 = ev.iter().map(|z| z.norm()).sum();
            assert!((total.re - a.trace()).abs() <= 1e-10 * size, "v = {v}");
            assert!(total.im.abs() <= 1e-10 * size);
            for z in &ev {
                let partner = ev
                    .iter()
                    .map(|w| (w - z.conj()).norm())
                    .fold(f64::INFINITY, f64::min);
                assert!(partner <= 1e-9 * (1.0 + z.norm()), "{z} has no conjugate");
            }
        }
    }
}

#[test]
fn polynomial_assembly_and_speed_zero() {
    let bike = Bicycle::benchmark();
    let t = Tyre::nominal();
    let m = Extended::new(&bike, &t, &t, Some(&Compliance::nominal()), 0.0).unwrap();
    assert_eq!(m.n_states(), 12);
    assert_eq!(m.state_names().len(), 12);
    assert_eq!(m.state_names()[2], "beta");
    let a = m.state_matrix(0.0);
    assert!(a.iter().all(|x| x.is_finite()));
    let (a0, a1, a2) = m.polynomial();
    assert_eq!(a0, a.transpose().as_slice());
    assert!(a2.iter().all(|&x| x == 0.0));
    let v = 3.7;
    let mut buf = vec![0.0; 144];
    m.try_state_matrix_into(v, &mut buf).unwrap();
    for i in 0..144 {
        assert!((buf[i] - (a0[i] + v * a1[i])).abs() <= 1e-15 * (1.0 + buf[i].abs()));
    }
    assert!(m.try_state_matrix_into(v, &mut [0.0; 100]).is_err());
    let r = Extended::new(&bike, &t, &t, None, 0.0).unwrap();
    assert_eq!(r.state_names(), STATE_NAMES_RIGID);
    assert!(r.state_matrix(0.0).iter().all(|x| x.is_finite()));
}

#[test]
fn invalid_inputs_name_the_field() {
    let bike = Bicycle::benchmark();
    let t = Tyre::nominal();
    let k = Compliance::nominal();
    let msg = |r: Result<Extended>| r.unwrap_err().to_string();
    let e = msg(Extended::new(&bike, &t, &t, Some(&k), -1.0));
    assert!(e.contains("c_delta"), "{e}");
    let e = msg(Extended::new(&bike, &t, &t, Some(&k), f64::NAN));
    assert!(e.contains("c_delta"), "{e}");
    let mut bad = t;
    bad.sigma_alpha = 0.0;
    let e = msg(Extended::new(&bike, &bad, &t, Some(&k), 0.0));
    assert!(e.contains("front tyre sigma_alpha"), "{e}");
    let mut bad = t;
    bad.C_Mx = f64::INFINITY;
    let e = msg(Extended::new(&bike, &t, &bad, Some(&k), 0.0));
    assert!(e.contains("rear tyre C_Mx"), "{e}");
    let mut bad = k;
    bad.k_beta = 0.0;
    let e = msg(Extended::new(&bike, &t, &t, Some(&bad), 0.0));
    assert!(e.contains("k_beta"), "{e}");
    let mut b = bike;
    b.mH = -4.0;
    let e = msg(Extended::new(&b, &t, &t, None, 0.0));
    assert!(e.contains("mH"), "{e}");
}

/// Weave real part (largest real part of the complex pairs below 30 rad/s) and capsize
/// eigenvalue (largest real eigenvalue apart from the weave's two real roots at low speed).
fn weave_and_capsize(a: &DMatrix<f64>) -> (f64, f64) {
    let ev = eig(a);
    let weave = ev
        .iter()
        .filter(|z| z.im.abs() > 1e-7 && z.im.abs() < 30.0)
        .map(|z| z.re)
        .fold(f64::NEG_INFINITY, f64::max);
    let mut real: Vec<f64> = ev
        .iter()
        .filter(|z| z.im.abs() <= 1e-7)
        .map(|z| z.re)
        .collect();
    real.sort_by(|a, b| b.total_cmp(a));
    // Weave: the least damped complex pair below 30 rad/s, unless the speed is below its
    // coalescence, where it is the two largest real roots (then they exceed that pair).
    if weave.is_finite() && (real.len() < 2 || weave > real[1]) {
        (weave, real[0])
    } else {
        (real[0], real[2])
    }
}

#[test]
fn doria_roa_2017_anchor() {
    // Doria & Roa (2017): benchmark bicycle with the nominal tyre and compliance values;
    // the weave becomes stable near 7.7 m/s and capsize stays stable over 0-25 m/s.
    let bike = Bicycle::benchmark();
    let t = Tyre::nominal();
    let m = Extended::new(&bike, &t, &t, Some(&Compliance::nominal()), 0.0).unwrap();
    for k in 1..=250 {
        let v = 0.1 * k as f64;
        let (_, capsize) = weave_and_capsize(&m.state_matrix(v));
        assert!(capsize < 0.0, "capsize unstable at {v} m/s: {capsize}");
    }
    let weave = |v: f64| weave_and_capsize(&m.state_matrix(v)).0;
    let (mut lo, mut hi) = (5.0, 10.0);
    assert!(weave(lo) > 0.0 && weave(hi) < 0.0);
    while hi - lo > 1e-8 {
        let mid = 0.5 * (lo + hi);
        if weave(mid) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    assert!((7.0..8.5).contains(&lo), "weave speed {lo}");
    // without the twisting moment the weave speed drops back towards the Whipple value
    let t0 = Tyre { C_Mgamma: 0.0, ..t };
    let m0 = Extended::new(&bike, &t0, &t0, Some(&Compliance::nominal()), 0.0).unwrap();
    let w0 = |v: f64| weave_and_capsize(&m0.state_matrix(v)).0;
    assert!(w0(5.5) < 0.0 && weave(5.5) > 0.0);
}

/// Minimal SHA-256 (FIPS 180-4), test-only, to detect a stale generated file.
pub(super) fn sha256(data: &[u8]) -> String {
    const K: [u32; 64] = [
        0x428a2f98, 0x71374491, 0xb5c0fbcf, 0xe9b5dba5, 0x3956c25b, 0x59f111f1, 0x923f82a4,
        0xab1c5ed5, 0xd807aa98, 0x12835b01, 0x243185be, 0x550c7dc3, 0x72be5d74, 0x80deb1fe,
        0x9bdc06a7, 0xc19bf174, 0xe49b69c1, 0xefbe4786, 0x0fc19dc6, 0x240ca1cc, 0x2de92c6f,
        0x4a7484aa, 0x5cb0a9dc, 0x76f988da, 0x983e5152, 0xa831c66d, 0xb00327c8, 0xbf597fc7,
        0xc6e00bf3, 0xd5a79147, 0x06ca6351, 0x14292967, 0x27b70a85, 0x2e1b2138, 0x4d2c6dfc,
        0x53380d13, 0x650a7354, 0x766a0abb, 0x81c2c92e, 0x92722c85, 0xa2bfe8a1, 0xa81a664b,
        0xc24b8b70, 0xc76c51a3, 0xd192e819, 0xd6990624, 0xf40e3585, 0x106aa070, 0x19a4c116,
        0x1e376c08, 0x2748774c, 0x34b0bcb5, 0x391c0cb3, 0x4ed8aa4a, 0x5b9cca4f, 0x682e6ff3,
        0x748f82ee, 0x78a5636f, 0x84c87814, 0x8cc70208, 0x90befffa, 0xa4506ceb, 0xbef9a3f7,
        0xc67178f2,
    ];
    let mut h: [u32; 8] = [
        0x6a09e667, 0xbb67ae85, 0x3c6ef372, 0xa54ff53a, 0x510e527f, 0x9b05688c, 0x1f83d9ab,
        0x5be0cd19,
    ];
    let mut msg = data.to_vec();
    let bits = (data.len() as u64).wrapping_mul(8);
    msg.push(0x80);
    while msg.len() % 64 != 56 {
        msg.push(0);
    }
    msg.extend_from_slice(&bits.to_be_bytes());
    for block in msg.chunks(64) {
        let mut w = [0u32; 64];
        for i in 0..16 {
            w[i] = u32::from_be_bytes([
                block[4 * i],
                block[4 * i + 1],
                block[4 * i + 2],
                block[4 * i + 3],
            ]);
        }
        for i in 16..64 {
            let s0 = w[i - 15].rotate_right(7) ^ w[i - 15].rotate_right(18) ^ (w[i - 15] >> 3);
            let s1 = w[i - 2].rotate_right(17) ^ w[i - 2].rotate_right(19) ^ (w[i - 2] >> 10);
            w[i] = w[i - 16]
                .wrapping_add(s0)
                .wrapping_add(w[i - 7])
                .wrapping_add(s1);
        }
        let mut s = h;
        for i in 0..64 {
            let s1 = s[4].rotate_right(6) ^ s[4].rotate_right(11) ^ s[4].rotate_right(25);
            let ch = (s[4] & s[5]) ^ (!s[4] & s[6]);
            let t1 = s[7]
                .wrapping_add(s1)
                .wrapping_add(ch)
                .wrapping_add(K[i])
                .wrapping_add(w[i]);
            let s0 = s[0].rotate_right(2) ^ s[0].rotate_right(13) ^ s[0].rotate_right(22);
            let maj = (s[0] & s[1]) ^ (s[0] & s[2]) ^ (s[1] & s[2]);
            let t2 = s0.wrapping_add(maj);
            s = [
                t1.wrapping_add(t2),
                s[0],
                s[1],
                s[2],
                s[3].wrapping_add(t1),
                s[4],
                s[5],
                s[6],
            ];
        }
        for (hi, si) in h.iter_mut().zip(s) {
            *hi = hi.wrapping_add(si);
        }
    }
    h.iter().map(|x| format!("{x:08x}")).collect()
}

#[test]
fn generated_file_is_fresh() {
    assert_eq!(
        sha256(b"abc"),
        "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
    );
    let script =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tools/derive_extended.py");
    let bytes = std::fs::read(&script).expect("tools/derive_extended.py");
    assert_eq!(
        sha256(&bytes),
        crate::extended_generated::SCRIPT_SHA256,
        "extended_generated.rs is stale: run python3 tools/derive_extended.py"
    );
}

/// Parse `NAME = [[a, b], [c, d]]` from `benchmark_matrices.toml`.
fn benchmark_matrix(name: &str) -> DMatrix<f64> {
    let text = std::fs::read_to_string(reference_dir().join("benchmark_matrices.toml"))
        .expect("tests/reference/benchmark_matrices.toml");
    let line = text
        .lines()
        .find(|l| l.split('=').next().map(str::trim) == Some(name))
        .expect("matrix in file");
    let values: Vec<f64> = line
        .split_once('=')
        .unwrap()
        .1
        .split(['[', ']', ','])
        .filter_map(|s| s.trim().parse().ok())
        .collect();
    DMatrix::from_row_slice(2, 2, &values)
}

#[test]
fn no_slip_reduction_gives_the_benchmark_matrices() {
    // Replace the tyres by the no-slip constraints s = 0 (s = S0 u + v Q1 q) and project
    // the rigid-front mechanics onto the admissible motions u = T qdot + v R q.
    let mech = mechanics(&Bicycle::benchmark(), 0.32);
    let at = |m: &[f64], cols: usize, i: usize, j: usize| m[i * cols + j];
    let m = DMatrix::from_fn(4, 4, |i, j| at(&mech.m, 5, i, j));
    let c1 = DMatrix::from_fn(4, 4, |i, j| at(&mech.c1, 5, i, j));
    let k0 = DMatrix::from_fn(4, 2, |i, j| at(&mech.k0, 3, i, j));
    let k2 = DMatrix::from_fn(4, 2, |i, j| at(&mech.k2, 3, i, j));
    let s_dep = DMatrix::from_fn(2, 2, |i, j| at(&mech.s0, 5, i, j));
    let s_ind = DMatrix::from_fn(2, 2, |i, j| at(&mech.s0, 5, i, 2 + j));
    let q1 = DMatrix::from_fn(2, 2, |i, j| at(&mech.q1, 3, i, j));
    assert!(mech.s1.iter().chain(&mech.q0).all(|&x| x == 0.0));
    let lu = s_dep.lu();
    let a = -lu.solve(&s_ind).unwrap();
    let r = -lu.solve(&q1).unwrap();
    let mut t = DMatrix::zeros(4, 2);
    let mut rr = DMatrix::zeros(4, 2);
    t.view_mut((0, 0), (2, 2)).copy_from(&a);
    t.view_mut((2, 0), (2, 2)).fill_with_identity();
    rr.view_mut((0, 0), (2, 2)).copy_from(&r);
    let got = [
        ("M", t.transpose() * &m * &t),
        ("C1", t.transpose() * (&m * &rr + &c1 * &t)),
        ("K0", t.transpose() * &k0),
        ("K2", t.transpose() * (&c1 * &rr + &k2)),
    ];
    for (name, mat) in got {
        let want = benchmark_matrix(name);
        let err = (&mat - &want).amax();
        assert!(
            err <= 1e-12 * want.amax().max(1.0),
            "{name}: {mat} vs {want}"
        );
    }
}

#[test]
fn input_columns_agree_with_the_derived_load_inputs() {
    // A lateral force on the rear frame at the rear contact point (x = z = 0) has the same
    // generalized force as the derivation's rear tyre force Fy_r (applied at the rear
    // wheel's contact point), and Tdelta the same as its steer torque T_delta.
    let bike = Bicycle::benchmark();
    let k = Compliance::nominal();
    let model = Extended::new(&bike, &Tyre::nominal(), &Tyre::nominal(), Some(&k), 0.0).unwrap();
    let mech = mechanics(&bike, k.h_beta);
    let col = |j: usize| -> Vec<f64> {
        let q: Vec<f64> = (0..5).map(|i| mech.b[i * N_LOADS + j]).collect();
        model.force_column(&q)
    };
    let fy = model.lateral_force_input(0.0, 0.0);
    let want = col(FY);
    for i in 0..12 {
        assert!(
            (fy[i] - want[i]).abs() <= 1e-12 * (1.0 + want[i].abs()),
            "row {i}: {} vs {}",
            fy[i],
            want[i]
        );
    }
    let ss = model.state_space();
    let want = col(T_DELTA);
    for i in 0..12 {
        assert!(
            (ss.b[2 * i + 1] - want[i]).abs() <= 1e-12 * (1.0 + want[i].abs()),
            "row {i}"
        );
    }
    // Roll torque: only the phidot equation is forced, so M B_u is e_phidot.
    let bu: Vec<f64> = (0..5).map(|i| ss.b[2 * (3 + i)]).collect();
    let m = model.mass_matrix();
    for i in 0..5 {
        let mb: f64 = (0..5).map(|l| m[(i, l)] * bu[l]).sum();
        assert!(
            (mb - if i == 2 { 1.0 } else { 0.0 }).abs() < 1e-12,
            "row {i}: {mb}"
        );
    }
    // The state-space form reassembles the state matrix.
    let a = model.state_matrix(7.0);
    let b = ss.state_matrix(7.0);
    for i in 0..12 {
        for j in 0..12 {
            assert_eq!(a[(i, j)], b[i * 12 + j]);
        }
    }
}

#[test]
fn load_split_reassembles_the_state_matrix() {
    // A(v) = Am0 + v A1 + v^2 A2 + Bl Lx, for both fronts, at several speeds.
    let bike = Bicycle::benchmark();
    let tyre = Tyre::nominal();
    for comp in [Some(Compliance::nominal()), None] {
        let model = Extended::new(&bike, &tyre, &tyre, comp.as_ref(), 3.0).unwrap();
        let sp = model.load_split();
        let n = sp.n;
        assert_eq!(n, model.n_states());
        let (_, a1, a2) = model.polynomial();
        for v in [0.0, 4.0, 13.0] {
            let a = model.state_matrix(v);
            for i in 0..n {
                for j in 0..n {
                    let bl_lx: f64 = (0..8).map(|k| sp.bl[i * 8 + k] * sp.lx[k * n + j]).sum();
                    let k = i * n + j;
                    let got = sp.a0_mechanics[k] + v * (a1[k] + v * a2[k]) + bl_lx;
                    assert!(
                        (got - a[(i, j)]).abs() <= 1e-12 * (1.0 + a[(i, j)].abs()),
                        "v={v} ({i},{j}): {got} vs {}",
                        a[(i, j)]
                    );
                }
            }
        }
        // The tyre force rows are Fz times the normalised force: Fy_r = Fz_r C_alpha a'_r + ...
        let ia = n - 4;
        assert!((sp.lx[ia] - sp.fz[0] * tyre.C_alpha).abs() < 1e-12 * sp.fz[0]);
        assert!((sp.lx[2 * n + ia] + sp.fz[0] * tyre.C_Malpha).abs() < 1e-12 * sp.fz[0]);
    }
}
