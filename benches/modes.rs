//! Criterion benchmarks of the modes/indexes layer (`cargo bench -p bikecore --bench modes`):
//!
//! - `indexes/whipple`: all indexes of the benchmark bicycle over 0-25 m/s at rtol 1e-8
//!   (generic StateSpace path, the fixed-size hqr kernel per 4x4 solve);
//! - `indexes/synthetic12`: the same on a 12-state StateSpace (Whipple block plus a twist
//!   oscillator, lateral lags and tyre relaxation states, as in `tests/modes.rs`);
//! - `indexes/extended/{benchmark,pista_rider}_{rigid,compliant}`: the extended model
//!   (nominal Doria & Roa tyres and compliance) over 0-25 m/s at rtol 1e-8;
//! - `indexes/extended/factorial512`: all 512 runs of the benchmark's 2^9 tyre/compliance
//!   factorial (`tests/reference/doria2017_factors.toml`, Yates order), one run per
//!   iteration in turn; solves and time per run (mean, max) are printed first (the
//!   2 x 512 runs with pista_rider and the solves by phase and per quadrature piece:
//!   `cargo run --release -p bikecore --example solves_probe`);
//! - `eigvec/lu_12x12`: one right eigenvector by inverse iteration on a complex LU;
//! - `eigvals/schur_12x12`: one 12x12 eigenvalue solve by `modes::eigenvalues_of` (the
//!   unit cost of the indexes: the hqr kernel); `eigvals/nalgebra_12x12` the same matrix by
//!   nalgebra's Schur form (`EigenSolver::Nalgebra`), the kernel it replaced.
//!
//! Solves per run (deterministic; `cargo run --release -p bikecore --example
//! solves_probe` also gives the phases and the 2 x 512 factorial): Whipple 223; extended
//! benchmark compliant 360 (skeleton 103, critical 18, switches 23, stable 6, quadrature
//! 210, of which 105 in [0, 0.81] m/s: seven graded panels around the avoided crossing),
//! rigid 387 (quadrature 270); factorial 2 x 512 mean 404, max 1,027 (before the
//! avoided-crossing cuts: 220, 413, 444, 445; midpoint bisection: 280, 503, 504, 533).
//! Instructions per run (callgrind, `PROBE_ONLY=benchmark_compliant` minus
//! `PROBE_ONLY=none`): compliant 46M (51M before the avoided-crossing cuts; 80M
//! before the quadrature nodes were batched, the Hungarian assignment skipped where
//! greedy gives its result and the panels split towards the bend).
//!
use bikecore::extended::Extended;
use bikecore::indexes::{indexes, IndexOptions};
use bikecore::model::StateSpace;
use bikecore::modes::{eigenvalues_of, eigenvalues_with, eigenvector, EigenSolver};
use bikecore::whipple::Canonical;
use bikecore::{Bicycle, Compliance, Tyre};
use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;

#[path = "../crates/bikecore/tests/support/mod.rs"]
mod support;
use support::{factorial512, reference_bicycle};

fn synthetic12() -> StateSpace {
    let w = Canonical::new(&Bicycle::benchmark()).unwrap().state_space();
    let n = 12;
    let mut a = [vec![0.0; n * n], vec![0.0; n * n], vec![0.0; n * n]];
    let map = [0usize, 1, 5, 6];
    for (k, ak) in a.iter_mut().enumerate() {
        for i in 0..4 {
            for j in 0..4 {
                ak[map[i] * n + map[j]] = w.a[k][i * 4 + j];
            }
        }
    }
    for (k, i, j, x) in [
        (0, 2, 7, 1.0),
        (0, 7, 2, -2500.0),
        (0, 7, 7, -4.0),
        (1, 7, 7, 0.5),
        (0, 7, 1, 800.0),
        (0, 6, 2, 200.0),
        (0, 3, 3, -6.0),
        (1, 3, 3, -0.5),
        (0, 3, 1, 0.3),
        (0, 4, 4, -3.0),
        (1, 4, 0, 0.05),
        (1, 8, 8, -5.0),
        (0, 8, 3, -0.5),
        (1, 9, 9, -4.0),
        (0, 9, 6, -0.2),
        (1, 10, 10, -50.0),
        (0, 10, 5, 0.1),
        (1, 11, 11, -40.0),
        (0, 11, 5, 0.1),
        (0, 6, 9, -2.0),
    ] {
        a[k][i * n + j] = x;
    }
    StateSpace::new(
        vec![
            "phi", "delta", "beta", "v_y", "r", "phidot", "deltadot", "betadot", "alpha_r",
            "alpha_f", "gamma_r", "gamma_f",
        ],
        vec!["Tphi", "Tdelta"],
        a,
        vec![0.0; 24],
    )
    .unwrap()
}

fn extended(b: &Bicycle, t: &Tyre, k: Option<&Compliance>) -> StateSpace {
    Extended::new(b, t, t, k, 0.0).unwrap().state_space()
}

fn bench_extended(c: &mut Criterion) {
    let opts = IndexOptions::default();
    let tyre = Tyre::nominal();
    let comp = Compliance::nominal();
    for (bname, bike) in [
        ("benchmark", Bicycle::benchmark()),
        ("pista_rider", reference_bicycle("pista_rider")),
    ] {
        for (kname, k) in [("rigid", None), ("compliant", Some(&comp))] {
            let ss = extended(&bike, &tyre, k);
            let t = std::time::Instant::now();
            let ix = indexes(&ss, &opts).unwrap();
            eprintln!(
                "indexes/extended/{bname}_{kname}: {} solves, {} eigenvectors, tolerance {:.2e}, {:?} (one cold run); solves by phase {:?}",
                ix.solves,
                ix.vectors,
                ix.tolerance,
                t.elapsed(),
                ix.phases
            );
            c.bench_function(&format!("indexes/extended/{bname}_{kname}"), |b| {
                b.iter(|| black_box(indexes(black_box(&ss), &opts).unwrap()))
            });
        }
    }
    let runs = factorial512(&Bicycle::benchmark());
    let (mut sum, mut max, mut tmax, mut worst_tol) = (0usize, 0usize, 0.0f64, 0.0f64);
    let t_all = std::time::Instant::now();
    for ss in &runs {
        let t = std::time::Instant::now();
        let ix = indexes(ss, &opts).unwrap();
        tmax = tmax.max(t.elapsed().as_secs_f64());
        sum += ix.solves;
        max = max.max(ix.solves);
        worst_tol = worst_tol.max(ix.tolerance);
    }
    let dt = t_all.elapsed().as_secs_f64();
    eprintln!(
        "indexes/extended/factorial512: solves per run mean {:.1} max {max}; time per run mean {:.2} ms max {:.2} ms (serial); worst tolerance {worst_tol:.2e}",
        sum as f64 / runs.len() as f64,
        1e3 * dt / runs.len() as f64,
        1e3 * tmax
    );
    let mut i = 0;
    c.bench_function("indexes/extended/factorial512", |b| {
        b.iter(|| {
            i = (i + 1) % runs.len();
            black_box(indexes(black_box(&runs[i]), &opts).unwrap())
        })
    });
}

fn bench(c: &mut Criterion) {
    let whipple = Canonical::new(&Bicycle::benchmark()).unwrap().state_space();
    let s12 = synthetic12();
    let opts = IndexOptions::default();
    for (name, ss) in [("whipple", &whipple), ("synthetic12", &s12)] {
        let solves = indexes(ss, &opts).unwrap().solves;
        eprintln!("indexes/{name}: {solves} eigenvalue solves per run");
        c.bench_function(&format!("indexes/{name}"), |b| {
            b.iter(|| black_box(indexes(black_box(ss), &opts).unwrap()))
        });
    }
    let a = s12.state_matrix(6.0);
    let lams = eigenvalues_of(&a, 12).unwrap();
    c.bench_function("eigvals/schur_12x12", |b| {
        b.iter(|| black_box(eigenvalues_of(black_box(&a), 12).unwrap()))
    });
    c.bench_function("eigvals/nalgebra_12x12", |b| {
        b.iter(|| black_box(eigenvalues_with(black_box(&a), 12, EigenSolver::Nalgebra).unwrap()))
    });
    c.bench_function("eigvec/lu_12x12", |b| {
        b.iter(|| black_box(eigenvector(black_box(&a), 12, lams[3])))
    });
}

criterion_group!(benches, bench, bench_extended);
criterion_main!(benches);
