use super::qr::francis_shifts;
use super::sweep::francis_sweep;
use super::*;

/// The independent reference: nalgebra's real Schur form, sorted alike (what
/// `eig::eigenvalues_dense` computes, without depending on `eig`, which sits above this
/// module).
fn eigenvalues_dense(a: &[f64], n: usize) -> Result<Vec<Complex64>> {
    if a.iter().any(|x| !x.is_finite()) {
        return Err(BikestabError::Numerical("non-finite entries".into()));
    }
    let m = nalgebra::DMatrix::from_row_slice(n, n, a);
    let schur = nalgebra::linalg::Schur::try_new(m, f64::EPSILON, 10_000)
        .ok_or_else(|| BikestabError::Numerical("Schur iteration did not converge".into()))?;
    let mut ev: Vec<Complex64> = schur.complex_eigenvalues().iter().copied().collect();
    sort_roots(&mut ev);
    Ok(ev)
}

thread_local! {
    pub(super) static SWEEPS: std::cell::Cell<usize> = const { std::cell::Cell::new(0) };
    /// Lockstep groups split, by width (index 2: pairs, 4: quads).
    pub(super) static SPLITS: std::cell::Cell<[usize; 5]> = const { std::cell::Cell::new([0; 5]) };
}

#[test]
#[ignore = "timing probe, run with --release --ignored --nocapture"]
fn timing_probe() {
    use std::time::Instant;
    let ss = synthetic::extended_like(1);
    let vs: Vec<f64> = (0..1000).map(|k| 5.0 + 20.0 * k as f64 / 999.0).collect();
    let mats: Vec<[[f64; 12]; 12]> = vs
        .iter()
        .map(|&v| {
            let a = ss.state_matrix(v);
            let mut m = [[0.0; 12]; 12];
            for i in 0..12 {
                m[i].copy_from_slice(&a[i * 12..i * 12 + 12]);
            }
            m
        })
        .collect();
    let reps = 60;
    let time = |name: &str, f: &mut dyn FnMut(&[[f64; 12]; 12])| {
        let mut best = f64::INFINITY;
        for _ in 0..reps {
            let t = Instant::now();
            for m in &mats {
                f(std::hint::black_box(m));
            }
            best = best.min(t.elapsed().as_secs_f64());
        }
        println!("{name:>24}: {:.3} us", best / mats.len() as f64 * 1e6);
    };
    time("copy", &mut |m| {
        std::hint::black_box(*m);
    });
    time("balance", &mut |m| {
        let mut h = *m;
        std::hint::black_box(balance(&mut h, None));
    });
    time("balance+hess", &mut |m| {
        let mut h = *m;
        let (lo, hi) = balance(&mut h, None);
        hessenberg(&mut h, lo, hi);
        std::hint::black_box(h);
    });
    time("full", &mut |m| {
        std::hint::black_box(eigenvalues_fixed(m).unwrap());
    });
    {
        let mut h0 = mats[500];
        let (lo, hi) = balance(&mut h0, None);
        hessenberg(&mut h0, lo, hi);
        let rt = francis_shifts(h0[10][10], h0[10][11], h0[11][10], h0[11][11]);
        let rt = [rt.0, rt.1, rt.2, rt.3];
        let mut best = f64::INFINITY;
        for _ in 0..reps {
            let t = Instant::now();
            for _ in 0..1000 {
                let mut h = std::hint::black_box(h0);
                francis_sweep(&mut h, 0, 11, rt);
                std::hint::black_box(&h);
            }
            best = best.min(t.elapsed().as_secs_f64());
        }
        println!("{:>24}: {:.3} us", "one 12x12 sweep", best / 1000.0 * 1e6);
    }
    let real = crate::extended::Extended::new(
        &crate::Bicycle::benchmark(),
        &crate::Tyre::nominal(),
        &crate::Tyre::nominal(),
        Some(&crate::Compliance::nominal()),
        0.0,
    )
    .unwrap()
    .state_space();
    let mut out = vec![Complex64::new(0.0, 0.0); 12 * 1000];
    for warm in [false, true] {
        let mut best = f64::INFINITY;
        for _ in 0..reps {
            let t = Instant::now();
            eigenvalues_sweep(&real, std::hint::black_box(&vs), warm, &mut out).unwrap();
            best = best.min(t.elapsed().as_secs_f64());
        }
        println!(
            "{:>24}: {:.3} us",
            format!("real model warm={warm}"),
            best / 1000.0 * 1e6
        );
    }
    for (name, model) in [("batch synthetic", &ss), ("batch real model", &real)] {
        let mut best = f64::INFINITY;
        for _ in 0..reps {
            let t = Instant::now();
            eigenvalues_batch(model, std::hint::black_box(&vs), &mut out).unwrap();
            best = best.min(t.elapsed().as_secs_f64());
        }
        println!("{name:>24}: {:.3} us", best / 1000.0 * 1e6);
    }
    for warm in [false, true] {
        let mut best = f64::INFINITY;
        for _ in 0..reps {
            let t = Instant::now();
            eigenvalues_sweep(&ss, std::hint::black_box(&vs), warm, &mut out).unwrap();
            best = best.min(t.elapsed().as_secs_f64());
        }
        println!(
            "{:>24}: {:.3} us",
            format!("sweep warm={warm}"),
            best / 1000.0 * 1e6
        );
    }
    SWEEPS.with(|c| c.set(0));
    for m in &mats {
        eigenvalues_fixed(m).unwrap();
    }
    println!(
        "sweeps per matrix cold: {}",
        SWEEPS.with(|c| c.get()) as f64 / 1000.0
    );
    SWEEPS.with(|c| c.set(0));
    let mut out = vec![Complex64::new(0.0, 0.0); 12 * 1000];
    eigenvalues_sweep(&ss, &vs, true, &mut out).unwrap();
    println!(
        "sweeps per matrix warm: {}",
        SWEEPS.with(|c| c.get()) as f64 / 1000.0
    );
}

/// Deterministic uniform numbers in [-1, 1) (xorshift64).
struct Rng(u64);
impl Rng {
    fn new(seed: u64) -> Self {
        Rng(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1)
    }
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }
}

type Mat = nalgebra::DMatrix<f64>;

fn random(n: usize, rng: &mut Rng, scale: f64) -> Mat {
    Mat::from_fn(n, n, |_, _| scale * rng.next())
}

/// A random orthogonal matrix as a product of n Householder reflectors.
fn orthogonal(n: usize, rng: &mut Rng) -> Mat {
    let mut q = Mat::identity(n, n);
    for _ in 0..n {
        let u = nalgebra::DVector::from_fn(n, |_, _| rng.next());
        let uu = u.dot(&u);
        if uu > 0.0 {
            q -= (&q * &u) * (u.transpose() * (2.0 / uu));
        }
    }
    q
}

/// Q T Q^T with T block upper triangular: real eigenvalues and 2x2 blocks
/// [[a, b], [-c, a]] (b c > 0), magnitudes log-spaced over [lo, hi], plus a strictly
/// upper triangular coupling of relative size `coupling`. Returns the matrix and the
/// exact eigenvalues of T.
fn spectrum_matrix(
    n: usize,
    rng: &mut Rng,
    lo: f64,
    hi: f64,
    coupling: f64,
) -> (Mat, Vec<Complex64>) {
    let mut t = Mat::zeros(n, n);
    let mut ev = Vec::new();
    let mut k = 0;
    while k < n {
        let mag = lo * (hi / lo).powf(0.5 * (rng.next() + 1.0));
        let sign = if rng.next() < 0.3 { 1.0 } else { -1.0 };
        if k + 1 < n && rng.next() > 0.0 {
            let a = sign * mag * 0.5 * (rng.next() + 1.0);
            let (b, c) = (mag * (1.1 + rng.next()), mag * (1.1 + rng.next()));
            t[(k, k)] = a;
            t[(k + 1, k + 1)] = a;
            t[(k, k + 1)] = b;
            t[(k + 1, k)] = -c;
            let im = (b * c).sqrt();
            ev.push(Complex64::new(a, im));
            ev.push(Complex64::new(a, -im));
            k += 2;
        } else {
            t[(k, k)] = sign * mag;
            ev.push(Complex64::new(sign * mag, 0.0));
            k += 1;
        }
    }
    let tmax = t.amax();
    for i in 0..n {
        for j in i + 2..n {
            t[(i, j)] = coupling * tmax * rng.next();
        }
    }
    let q = orthogonal(n, rng);
    (&q * t * q.transpose(), ev)
}

fn row_major(a: &Mat) -> Vec<f64> {
    let n = a.nrows();
    (0..n * n).map(|k| a[(k / n, k % n)]).collect()
}

fn solve(a: &Mat) -> Vec<Complex64> {
    let n = a.nrows();
    let mut out = [Complex64::new(0.0, 0.0); MAX_N];
    assert_eq!(eigenvalues_small(&row_major(a), n, &mut out).unwrap(), n);
    out[..n].to_vec()
}

/// Largest distance from each `want` to its greedily matched `got`.
fn match_error(got: &[Complex64], want: &[Complex64]) -> f64 {
    assert!(
        got.iter()
            .chain(want)
            .all(|z| z.re.is_finite() && z.im.is_finite()),
        "{got:?} {want:?}"
    );
    let mut used = vec![false; got.len()];
    let mut worst = 0.0f64;
    for w in want {
        let (k, d) = got
            .iter()
            .enumerate()
            .filter(|(k, _)| !used[*k])
            .map(|(k, g)| (k, (g - w).norm()))
            .fold(
                (usize::MAX, f64::INFINITY),
                |b, x| if x.1 < b.1 { x } else { b },
            );
        used[k] = true;
        worst = worst.max(d);
    }
    worst
}

/// Smallest singular value of (A - z I) over ||A||_F: the backward error of z.
fn backward_error(a: &Mat, z: Complex64) -> f64 {
    let n = a.nrows();
    let m = nalgebra::DMatrix::<Complex64>::from_fn(n, n, |i, j| {
        Complex64::new(a[(i, j)], 0.0) - if i == j { z } else { Complex64::new(0.0, 0.0) }
    });
    m.singular_values().min() / a.norm()
}

#[derive(Default, Debug)]
struct Errors {
    count: usize,
    nalgebra_failed: usize,
    vs_nalgebra: f64,
    backward: f64,
    trace: f64,
}

/// The structural checks (sorted, conjugate pairs exact, trace = sum) and the errors
/// relative to ||A||_F: against nalgebra's Schur and the backward error of each value.
fn check(a: &Mat, errs: &mut Errors, with_backward: bool) -> Vec<Complex64> {
    let n = a.nrows();
    let got = solve(a);
    let norm = a.norm().max(f64::MIN_POSITIVE);
    for w in got.windows(2) {
        assert!(
            w[0].re < w[1].re || (w[0].re == w[1].re && w[0].im >= w[1].im),
            "not sorted: {got:?}"
        );
    }
    for z in &got {
        if z.im != 0.0 {
            assert!(got.iter().any(|w| w.re == z.re && w.im == -z.im), "{got:?}");
        }
    }
    let npos = got.iter().filter(|z| z.im > 0.0).count();
    assert_eq!(npos, got.iter().filter(|z| z.im < 0.0).count());
    let sum: f64 = got.iter().map(|z| z.re).sum();
    errs.trace = errs.trace.max((sum - a.trace()).abs() / norm);
    match eigenvalues_dense(&row_major(a), n) {
        Ok(want) => errs.vs_nalgebra = errs.vs_nalgebra.max(match_error(&got, &want) / norm),
        Err(_) => errs.nalgebra_failed += 1,
    }
    if with_backward {
        for z in &got {
            errs.backward = errs.backward.max(backward_error(a, *z));
        }
    }
    errs.count += 1;
    got
}

fn assert_errors(name: &str, e: &Errors, vs_nalgebra: f64, backward: f64) {
    println!("{name:>28}: {e:?}");
    assert!(e.vs_nalgebra <= vs_nalgebra, "{name}: {e:?}");
    assert!(e.backward <= backward, "{name}: {e:?}");
    assert!(e.trace <= 1e-13, "{name}: {e:?}");
}

#[test]
fn random_dense_matrices() {
    let mut rng = Rng::new(1);
    let mut e = Errors::default();
    for n in 1..=MAX_N {
        for k in 0..150 {
            let a = random(n, &mut rng, 10f64.powi(k % 7 - 3));
            check(&a, &mut e, k % 10 == 0);
        }
    }
    assert_errors("random dense", &e, 1e-11, 1e-14);
}

#[test]
fn eigenvalue_spreads() {
    let mut rng = Rng::new(2);
    let mut e = Errors::default();
    let mut known = 0.0f64;
    for n in 2..=MAX_N {
        for k in 0..100 {
            // Coupling 0: the 2x2 blocks are the only non-normality, so the exact
            // spectrum is a fair reference; with coupling 0.1 the small eigenvalues
            // are ill conditioned and only nalgebra and the backward error are.
            let (a, ev) = spectrum_matrix(n, &mut rng, 1e-2, 3e3, 0.0);
            let got = check(&a, &mut e, k % 10 == 0);
            known = known.max(match_error(&got, &ev) / a.norm());
        }
    }
    println!("spread: worst error against the exact spectrum {known:e}");
    assert!(known < 1e-13);
    assert_errors("spread 1e-2..3e3", &e, 1e-13, 1e-14);
    let mut e = Errors::default();
    for n in 2..=MAX_N {
        for k in 0..100 {
            let (a, _) = spectrum_matrix(n, &mut rng, 1e-2, 3e3, 0.1);
            check(&a, &mut e, k % 10 == 0);
        }
    }
    // Ill-conditioned small eigenvalues (both solvers backward stable, they differ by
    // up to cond * eps).
    assert_errors("spread, coupled", &e, 1e-3, 1e-14);
}

#[test]
fn repeated_and_defective_eigenvalues() {
    let mut rng = Rng::new(3);
    let mut e = Errors::default();
    for n in 2..=MAX_N {
        for k in 0..40 {
            // Normal with repeated eigenvalues: well conditioned.
            let vals = [2.0, -1.0, 2.0, 0.5, -1.0, 2.0];
            let d = Mat::from_fn(n, n, |i, j| if i == j { vals[i % 6] } else { 0.0 });
            let q = orthogonal(n, &mut rng);
            let a = &q * d * q.transpose();
            check(&a, &mut e, k % 8 == 0);
        }
    }
    assert_errors("repeated (normal)", &e, 1e-13, 1e-14);
    // Jordan blocks: eigenvalues only to eps^(1/k), but backward stable.
    let mut e = Errors::default();
    for n in 2..=MAX_N {
        for _ in 0..20 {
            let j = Mat::from_fn(n, n, |r, c| {
                if r == c {
                    1.5
                } else if c == r + 1 {
                    1.0
                } else {
                    0.0
                }
            });
            let q = orthogonal(n, &mut rng);
            check(&(&q * j * q.transpose()), &mut e, true);
        }
    }
    assert_errors("Jordan block", &e, 0.2, 1e-14);
}

#[test]
fn companion_matrices() {
    let mut rng = Rng::new(4);
    let mut e = Errors::default();
    for n in 2..=MAX_N {
        for _ in 0..60 {
            // Monic polynomial from random roots of magnitude 0.1..10.
            let mut c = vec![Complex64::new(1.0, 0.0)];
            let mut k = 0;
            while k < n {
                let r = Complex64::new(
                    10f64.powf(rng.next()) * rng.next().signum(),
                    if k + 1 < n && rng.next() > 0.0 {
                        3.0 * rng.next()
                    } else {
                        0.0
                    },
                );
                let roots: &[Complex64] = if r.im != 0.0 { &[r, r.conj()] } else { &[r] };
                for rt in roots {
                    c.push(Complex64::new(0.0, 0.0));
                    for i in (1..c.len()).rev() {
                        let prev = c[i - 1];
                        c[i] -= rt * prev;
                    }
                    k += 1;
                }
            }
            let a = Mat::from_fn(n, n, |i, j| {
                if i == 0 {
                    -c[j + 1].re
                } else if j + 1 == i {
                    1.0
                } else {
                    0.0
                }
            });
            check(&a, &mut e, true);
        }
    }
    assert_errors("companion", &e, 1e-6, 1e-14);
}

#[test]
fn block_triangular_and_isolated_rows() {
    let mut rng = Rng::new(5);
    let mut e = Errors::default();
    for n in 2..=MAX_N {
        for k in 0..60 {
            let mut a = random(n, &mut rng, 1.0);
            let split = 1 + (k % (n - 1).max(1));
            for i in split..n {
                for j in 0..split {
                    a[(i, j)] = 0.0;
                }
            }
            if k % 3 == 0 {
                // Isolated rows and columns for the permutation step.
                let r = k % n;
                for j in 0..n {
                    if j != r {
                        a[(r, j)] = 0.0;
                    }
                }
                let c = (k / 3) % n;
                for i in 0..n {
                    if i != c {
                        a[(i, c)] = 0.0;
                    }
                }
            }
            if k % 5 == 0 {
                // Upper triangular: everything isolated.
                a = a.upper_triangle();
            }
            check(&a, &mut e, k % 10 == 0);
        }
    }
    assert_errors("block triangular", &e, 1e-12, 1e-14);
}

#[test]
fn state_space_structure() {
    let mut rng = Rng::new(6);
    let mut e = Errors::default();
    // [[0, I], [X, Y]], entries of X, Y spread over 1e-1..1e3.
    for h in 1..=MAX_N / 2 {
        let n = 2 * h;
        for k in 0..80 {
            let mut a = Mat::zeros(n, n);
            for i in 0..h {
                a[(i, h + i)] = 1.0;
                for j in 0..n {
                    a[(h + i, j)] = rng.next() * 10f64.powf(2.0 * rng.next() + 1.0);
                }
            }
            check(&a, &mut e, k % 10 == 0);
        }
    }
    assert_errors("[[0, I], [X, Y]]", &e, 1e-12, 1e-14);
    // The extended-model-like 12x12 (and its 10x10 rigid-front cut) along speed.
    let mut e = Errors::default();
    for seed in 1..=4 {
        let ss = synthetic::extended_like(seed);
        for k in 0..=100 {
            let v = 0.25 * k as f64;
            let a12 = Mat::from_row_slice(12, 12, &ss.state_matrix(v));
            check(&a12, &mut e, k % 10 == 0);
            let keep: Vec<usize> = (0..12).filter(|&q| q != 2 && q != 7).collect();
            let a10 = Mat::from_fn(10, 10, |i, j| a12[(keep[i], keep[j])]);
            check(&a10, &mut e, k % 10 == 0);
        }
    }
    assert_errors("extended-like 12/10", &e, 1e-12, 1e-14);
    // The real extended model (benchmark bicycle, nominal tyres and compliance),
    // compliant (12 states) and rigid front (10 states), 0..25 m/s.
    let mut e = Errors::default();
    let (bike, tyre) = (crate::Bicycle::benchmark(), crate::Tyre::nominal());
    let comp = crate::Compliance::nominal();
    for compliance in [Some(&comp), None] {
        let model = crate::extended::Extended::new(&bike, &tyre, &tyre, compliance, 0.0)
            .unwrap()
            .state_space();
        for k in 0..=250 {
            let a = Mat::from_row_slice(model.n, model.n, &model.state_matrix(0.1 * k as f64));
            check(&a, &mut e, k % 25 == 0);
        }
    }
    assert_errors("extended model 12/10", &e, 1e-12, 1e-14);
}

#[test]
fn special_matrices() {
    let mut e = Errors::default();
    for n in 1..=MAX_N {
        check(&Mat::zeros(n, n), &mut e, true);
        check(&Mat::identity(n, n), &mut e, true);
        check(
            &Mat::from_fn(n, n, |i, j| if i == j { i as f64 - 3.0 } else { 0.0 }),
            &mut e,
            true,
        );
        // Cyclic shift: eigenvalues the n-th roots of unity; the Francis shifts are
        // all zero, only the exceptional shifts make progress.
        let p = Mat::from_fn(n, n, |i, j| if i == (j + 1) % n { 1.0 } else { 0.0 });
        let got = check(&p, &mut e, true);
        for z in &got {
            assert!((z.norm() - 1.0).abs() < 1e-13, "{got:?}");
        }
        // Extreme but finite scales, exactly rescaled.
        let mut rng = Rng::new(n as u64);
        let a = random(n, &mut rng, 1.0);
        let base = solve(&a);
        for s in [1e-300, 1e-200, 1e200, 1e300] {
            let got = solve(&(&a * s));
            for (g, b) in got.iter().zip(&base) {
                assert!((g / s - b).norm() <= 1e-12 * a.norm(), "{s}: {got:?}");
            }
        }
        // Subnormal entries.
        let mut a = random(n, &mut rng, 1.0);
        a[(n - 1, 0)] = 1e-310;
        check(&a, &mut e, true);
    }
    assert_errors("special", &e, 1e-12, 1e-14);
}

#[test]
fn errors_and_stress_never_panic() {
    let mut out = [Complex64::new(0.0, 0.0); MAX_N];
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let mut a = [1.0; 9];
        a[4] = bad;
        assert!(matches!(
            eigenvalues_small(&a, 3, &mut out),
            Err(BikestabError::Numerical(_))
        ));
    }
    assert!(matches!(
        eigenvalues_small(&[0.0; 169], 13, &mut out),
        Err(BikestabError::Shape(_))
    ));
    assert!(matches!(
        eigenvalues_small(&[0.0; 8], 3, &mut out),
        Err(BikestabError::Shape(_))
    ));
    assert!(matches!(
        eigenvalues_small(&[0.0; 16], 4, &mut out[..3]),
        Err(BikestabError::Shape(_))
    ));
    assert_eq!(eigenvalues_small(&[], 0, &mut out), Ok(0));
    // Wild dynamic ranges inside one matrix: Ok with finite values, or Err.
    let mut rng = Rng::new(7);
    let mut n_err = 0;
    for k in 0..3000 {
        let n = 1 + k % MAX_N;
        let a: Vec<f64> = (0..n * n)
            .map(|_| {
                let x = rng.next();
                if x.abs() < 0.3 {
                    0.0
                } else {
                    x * 10f64.powi((300.0 * rng.next()) as i32)
                }
            })
            .collect();
        match eigenvalues_small(&a, n, &mut out) {
            Ok(_) => assert!(out[..n]
                .iter()
                .all(|z| z.re.is_finite() && z.im.is_finite())),
            Err(BikestabError::Numerical(_)) => n_err += 1,
            Err(e) => panic!("{e}"),
        }
    }
    // Entries spread over 1e-300..1e300 underflow after any scaling; a few such
    // matrices exhaust the iteration limit, which must surface as an Err.
    println!("wild ranges: {n_err} of 3000 returned Err");
    assert!(n_err < 100);
}

#[test]
fn warm_start_matches_cold() {
    let mut worst = 0.0f64;
    for seed in 1..=3 {
        let ss = synthetic::extended_like(seed);
        let vs: Vec<f64> = (0..=500).map(|k| 0.05 * k as f64).collect();
        let mut cold = vec![Complex64::new(0.0, 0.0); 12 * vs.len()];
        let mut warm = cold.clone();
        eigenvalues_sweep(&ss, &vs, false, &mut cold).unwrap();
        eigenvalues_sweep(&ss, &vs, true, &mut warm).unwrap();
        for (k, &v) in vs.iter().enumerate() {
            let norm = Mat::from_row_slice(12, 12, &ss.state_matrix(v)).norm();
            let (c, w) = (&cold[12 * k..12 * k + 12], &warm[12 * k..12 * k + 12]);
            worst = worst.max(match_error(w, c) / norm);
            let mut one = [Complex64::new(0.0, 0.0); 12];
            eigenvalues_small(&ss.state_matrix(v), 12, &mut one).unwrap();
            assert_eq!(&one[..], c, "sweep and single solve agree exactly");
        }
    }
    println!("warm vs cold: {worst:e}");
    assert!(worst < 1e-13);
    // Bad, partial, non-finite or too many shifts still give accurate results.
    let mut rng = Rng::new(8);
    let mut e = Errors::default();
    for n in 1..=MAX_N {
        for k in 0..50 {
            let a = random(n, &mut rng, 1.0);
            let shifts: Vec<Complex64> = (0..(k % 20))
                .map(|q| match q % 4 {
                    0 => Complex64::new(f64::NAN, 0.0),
                    1 => Complex64::new(1e6 * rng.next(), 0.0),
                    _ => Complex64::new(rng.next(), rng.next()),
                })
                .collect();
            let mut out = [Complex64::new(0.0, 0.0); MAX_N];
            eigenvalues_small_with_shifts(&row_major(&a), n, &shifts, &mut out).unwrap();
            let want = eigenvalues_dense(&row_major(&a), n).unwrap();
            e.vs_nalgebra = e.vs_nalgebra.max(match_error(&out[..n], &want) / a.norm());
            e.count += 1;
        }
    }
    assert_errors("bad warm shifts", &e, 1e-11, 1.0);
}

#[test]
fn batch_matches_single_solves_and_nalgebra() {
    let (bike, tyre) = (crate::Bicycle::benchmark(), crate::Tyre::nominal());
    let comp = crate::Compliance::nominal();
    let mut models: Vec<StateSpace> = (1..=4).map(synthetic::extended_like).collect();
    for compliance in [Some(&comp), None] {
        models.push(
            crate::extended::Extended::new(&bike, &tyre, &tyre, compliance, 0.3)
                .unwrap()
                .state_space(),
        );
    }
    // 0..30 m/s in 0.1 steps, an odd count (the last speed is solved alone).
    let vs: Vec<f64> = (0..=300).map(|k| 0.1 * k as f64).collect();
    let (mut vs_single, mut vs_nalgebra) = (0.0f64, 0.0f64);
    for ss in &models {
        let n = ss.n;
        let mut out = vec![Complex64::new(0.0, 0.0); n * vs.len()];
        eigenvalues_batch(ss, &vs, &mut out).unwrap();
        for (k, &v) in vs.iter().enumerate() {
            let a = ss.state_matrix(v);
            let norm = Mat::from_row_slice(n, n, &a).norm();
            let got = &out[n * k..n * (k + 1)];
            for w in got.windows(2) {
                assert!(w[0].re < w[1].re || (w[0].re == w[1].re && w[0].im >= w[1].im));
            }
            for z in got.iter().filter(|z| z.im != 0.0) {
                assert!(got.iter().any(|w| w.re == z.re && w.im == -z.im), "{got:?}");
            }
            let sum: f64 = got.iter().map(|z| z.re).sum();
            let trace: f64 = (0..n).map(|i| a[i * n + i]).sum();
            assert!((sum - trace).abs() <= 1e-13 * norm, "trace at {v}");
            let mut one = [Complex64::new(0.0, 0.0); MAX_N];
            eigenvalues_small(&a, n, &mut one).unwrap();
            vs_single = vs_single.max(match_error(got, &one[..n]) / norm);
            let want = eigenvalues_dense(&a, n).unwrap();
            vs_nalgebra = vs_nalgebra.max(match_error(got, &want) / norm);
        }
        // Bit-identical for any order and split: reversed, and one speed per call.
        let rev: Vec<f64> = vs.iter().rev().copied().collect();
        let mut out_rev = vec![Complex64::new(0.0, 0.0); n * vs.len()];
        eigenvalues_batch(ss, &rev, &mut out_rev).unwrap();
        for k in 0..vs.len() {
            let j = vs.len() - 1 - k;
            assert_eq!(out[n * k..n * (k + 1)], out_rev[n * j..n * (j + 1)]);
            let mut single = vec![Complex64::new(0.0, 0.0); n];
            eigenvalues_batch(ss, &vs[k..=k], &mut single).unwrap();
            assert_eq!(out[n * k..n * (k + 1)], single[..]);
        }
        // Calls of 2, 3, 5 and 7 speeds (a pair; three in one quad, the last speed in two
        // lanes; a quad and a single; a quad and three in a quad), and a shuffled order
        // (other quads, pairs, splits): the same bits.
        for size in [2, 3, 5, 7] {
            let mut part = vec![Complex64::new(0.0, 0.0); n * vs.len()];
            for (c, o) in vs.chunks(size).zip(part.chunks_mut(n * size)) {
                eigenvalues_batch(ss, c, o).unwrap();
            }
            assert_eq!(out, part, "calls of {size} speeds");
        }
        let perm: Vec<usize> = (0..vs.len()).map(|k| (k * 97) % vs.len()).collect();
        let shuffled: Vec<f64> = perm.iter().map(|&k| vs[k]).collect();
        let mut out_sh = vec![Complex64::new(0.0, 0.0); n * vs.len()];
        eigenvalues_batch(ss, &shuffled, &mut out_sh).unwrap();
        for (j, &k) in perm.iter().enumerate() {
            assert_eq!(out[n * k..n * (k + 1)], out_sh[n * j..n * (j + 1)]);
        }
    }
    // The comparisons above went through group splits (quads only where the CPU has
    // AVX2), so the regrouping paths were checked too.
    let splits = SPLITS.with(|c| c.get());
    println!("group splits (pairs, quads): {}, {}", splits[2], splits[4]);
    assert!(splits[2] > 0, "{splits:?}");
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        assert!(splits[4] > 0, "{splits:?}");
    }
    println!("batch vs single solves {vs_single:e}, vs nalgebra {vs_nalgebra:e}");
    assert!(vs_single < 1e-13, "{vs_single:e}");
    assert!(vs_nalgebra < 1e-12, "{vs_nalgebra:e}");
    // Wrong output size, non-finite speeds.
    let ss = &models[0];
    assert!(matches!(
        eigenvalues_batch(ss, &[1.0], &mut [Complex64::new(0.0, 0.0); 11]),
        Err(BikestabError::Shape(_))
    ));
    let mut out = vec![Complex64::new(0.0, 0.0); 24];
    assert!(matches!(
        eigenvalues_batch(ss, &[1.0, f64::NAN], &mut out),
        Err(BikestabError::Numerical(_))
    ));
}

#[test]
fn fixed_and_dynamic_agree() {
    let ss = synthetic::extended_like(9);
    let a = ss.state_matrix(7.0);
    let mut m = [[0.0; 12]; 12];
    for i in 0..12 {
        m[i].copy_from_slice(&a[12 * i..12 * i + 12]);
    }
    let mut out = [Complex64::new(0.0, 0.0); 12];
    eigenvalues_small(&a, 12, &mut out).unwrap();
    assert_eq!(eigenvalues_fixed(&m).unwrap(), out);
}
