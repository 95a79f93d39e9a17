//! The fixed-size eigenvalue kernel (`bikecore::hqr`) against nalgebra's Schur on the
//! extended model's 12x12 (and 10x10 rigid-front) state matrices:
//! `cargo bench -p bikecore --bench hqr` (then `python benches/hqr_numpy.py` prints
//! these medians beside its own comparison of `Extended.eigenvalues` with numpy).
//!
//! Every benchmark solves the same 1000 speeds 5..25 m/s of
//! [`bikecore::hqr::synthetic::extended_like`] (assembly `A0 + v A1 + v^2 A2` included),
//! so the per-matrix time is the median divided by 1000:
//! - `hqr12/batch`: [`eigenvalues_batch`], the path of `Extended.eigenvalues` (balanced
//!   once per model, four speeds in lockstep (AVX2) or two; each value independent of
//!   the others);
//! - `hqr12/cold`: [`eigenvalues_sweep`] without warm start;
//! - `hqr12/warm`: the same sweep, each solve shifted by the previous speed's eigenvalues;
//! - `hqr12/small_dyn`: the dynamic-size entry point `eigenvalues_small` per speed;
//! - `nalgebra12/static`: `SMatrix<f64, 12, 12>::complex_eigenvalues` (Schur, no
//!   allocation); `nalgebra12/dense`: `eig::eigenvalues_dense` (DMatrix + sort);
//! - `*10/...`: the same on the 10x10 obtained by dropping beta and betadot;
//! - `*12real/...`: the real extended model (`bikecore::extended::Extended`, benchmark
//!   bicycle, nominal tyres and compliance) at the same speeds.
//!
//! With `HQR_BEST_OF=1` it skips criterion and prints best-of-31 per-matrix times.
//! `python benches/hqr_numpy.py` compares the Python path with numpy in one process.
//!
//! Before timing, the bench writes `target/hqr_bench/{a_stack.npy, speeds.npy,
//! eig_hqr.npy}` (the 1000 synthetic matrices, the speeds, the kernel's eigenvalues as
//! re/im pairs) for checks outside Rust.
use bikecore::eig::eigenvalues_dense;
use bikecore::extended::Extended;
use bikecore::hqr::{eigenvalues_batch, eigenvalues_small, eigenvalues_sweep, synthetic};
use bikecore::model::StateSpace;
use bikecore::{Bicycle, Compliance, Tyre};
use criterion::{criterion_group, Criterion};
use num_complex::Complex64;
use std::hint::black_box;
use std::io::Write;
use std::path::PathBuf;

const N_SPEEDS: usize = 1000;

fn speeds() -> Vec<f64> {
    (0..N_SPEEDS)
        .map(|k| 5.0 + 20.0 * k as f64 / (N_SPEEDS - 1) as f64)
        .collect()
}

/// The 10-state rigid-front version: drop beta (2) and betadot (7).
fn rigid_front(ss: &StateSpace) -> StateSpace {
    let keep: Vec<usize> = (0..12).filter(|&k| k != 2 && k != 7).collect();
    let pick = |m: &Vec<f64>| {
        let mut out = Vec::with_capacity(100);
        for &i in &keep {
            for &j in &keep {
                out.push(m[i * 12 + j]);
            }
        }
        out
    };
    let names = keep.iter().map(|&k| ss.state_names[k]).collect();
    StateSpace::new(
        names,
        vec![],
        [pick(&ss.a[0]), pick(&ss.a[1]), pick(&ss.a[2])],
        vec![],
    )
    .unwrap()
}

/// Minimal .npy (v1.0) writer for little-endian f64 arrays.
fn write_npy(path: &PathBuf, shape: &[usize], data: &[f64]) {
    let shape_s = match shape.len() {
        1 => format!("({},)", shape[0]),
        _ => format!(
            "({})",
            shape
                .iter()
                .map(|s| s.to_string())
                .collect::<Vec<_>>()
                .join(", ")
        ),
    };
    let mut header = format!("{{'descr': '<f8', 'fortran_order': False, 'shape': {shape_s}, }}");
    while (10 + header.len() + 1) % 64 != 0 {
        header.push(' ');
    }
    header.push('\n');
    let mut f = std::fs::File::create(path).unwrap();
    f.write_all(b"\x93NUMPY\x01\x00").unwrap();
    f.write_all(&(header.len() as u16).to_le_bytes()).unwrap();
    f.write_all(header.as_bytes()).unwrap();
    for x in data {
        f.write_all(&x.to_le_bytes()).unwrap();
    }
}

fn export(ss: &StateSpace, vs: &[f64]) {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../target/hqr_bench");
    std::fs::create_dir_all(&dir).unwrap();
    let mut stack = Vec::with_capacity(vs.len() * 144);
    for &v in vs {
        stack.extend(ss.state_matrix(v));
    }
    write_npy(&dir.join("a_stack.npy"), &[vs.len(), 12, 12], &stack);
    write_npy(&dir.join("speeds.npy"), &[vs.len()], vs);
    let mut ev = vec![Complex64::new(0.0, 0.0); vs.len() * 12];
    eigenvalues_sweep(ss, vs, false, &mut ev).unwrap();
    let flat: Vec<f64> = ev.iter().flat_map(|z| [z.re, z.im]).collect();
    write_npy(&dir.join("eig_hqr.npy"), &[vs.len(), 12, 2], &flat);
}

fn bench_size(c: &mut Criterion, ss: &StateSpace, tag: &str) {
    let vs = speeds();
    let n = ss.n;
    let mut out = vec![Complex64::new(0.0, 0.0); n * vs.len()];
    let mut g = c.benchmark_group(format!("hqr{tag}"));
    g.bench_function("batch", |b| {
        b.iter(|| eigenvalues_batch(black_box(ss), black_box(&vs), &mut out).unwrap())
    });
    g.bench_function("cold", |b| {
        b.iter(|| eigenvalues_sweep(black_box(ss), black_box(&vs), false, &mut out).unwrap())
    });
    g.bench_function("warm", |b| {
        b.iter(|| eigenvalues_sweep(black_box(ss), black_box(&vs), true, &mut out).unwrap())
    });
    g.bench_function("small_dyn", |b| {
        let mut a = vec![0.0; n * n];
        let mut ev = [Complex64::new(0.0, 0.0); 12];
        b.iter(|| {
            for &v in &vs {
                ss.state_matrix_into(black_box(v), &mut a);
                eigenvalues_small(&a, n, &mut ev).unwrap();
                black_box(&ev);
            }
        })
    });
    g.finish();
    let mut g = c.benchmark_group(format!("nalgebra{tag}"));
    g.bench_function("dense", |b| {
        let mut a = vec![0.0; n * n];
        b.iter(|| {
            for &v in &vs {
                ss.state_matrix_into(black_box(v), &mut a);
                black_box(eigenvalues_dense(&a, n).unwrap());
            }
        })
    });
    g.finish();
}

fn static12(c: &mut Criterion, ss: &StateSpace) {
    let vs = speeds();
    let mut g = c.benchmark_group("nalgebra12");
    g.bench_function("static", |b| {
        let mut a = vec![0.0; 144];
        b.iter(|| {
            for &v in &vs {
                ss.state_matrix_into(black_box(v), &mut a);
                let m = nalgebra::SMatrix::<f64, 12, 12>::from_row_slice(&a);
                black_box(m.complex_eigenvalues());
            }
        })
    });
    g.finish();
}

/// The real extended model: benchmark bicycle, nominal tyres and front-frame compliance.
fn real_model() -> StateSpace {
    let (bike, tyre) = (Bicycle::benchmark(), Tyre::nominal());
    Extended::new(&bike, &tyre, &tyre, Some(&Compliance::nominal()), 0.0)
        .unwrap()
        .state_space()
}

fn benches(c: &mut Criterion) {
    let ss = synthetic::extended_like(1);
    export(&ss, &speeds());
    bench_size(c, &ss, "12");
    static12(c, &ss);
    bench_size(c, &rigid_front(&ss), "10");
    bench_size(c, &real_model(), "12real");
}

/// `HQR_BEST_OF=1`: no criterion; best of 31 passes over the 1000 matrices for each
/// path, one machine-readable line each (quick A/B runs on a loaded machine).
fn best_of() {
    let ss = synthetic::extended_like(1);
    let vs = speeds();
    export(&ss, &vs);
    let mut out = vec![Complex64::new(0.0, 0.0); 12 * vs.len()];
    let mut a = vec![0.0; 144];
    let time = |name: &str, f: &mut dyn FnMut()| {
        let mut best = f64::INFINITY;
        for _ in 0..31 {
            let t = std::time::Instant::now();
            f();
            best = best.min(t.elapsed().as_secs_f64());
        }
        println!("best_of {name} {:.4}", best / vs.len() as f64 * 1e6);
    };
    time("hqr12_batch", &mut || {
        eigenvalues_batch(black_box(&ss), black_box(&vs), &mut out).unwrap()
    });
    time("hqr12_cold", &mut || {
        eigenvalues_sweep(black_box(&ss), black_box(&vs), false, &mut out).unwrap()
    });
    time("hqr12_warm", &mut || {
        eigenvalues_sweep(black_box(&ss), black_box(&vs), true, &mut out).unwrap()
    });
    let real = real_model();
    time("hqr12real_batch", &mut || {
        eigenvalues_batch(black_box(&real), black_box(&vs), &mut out).unwrap()
    });
    time("hqr12real_cold", &mut || {
        eigenvalues_sweep(black_box(&real), black_box(&vs), false, &mut out).unwrap()
    });
    time("hqr12real_warm", &mut || {
        eigenvalues_sweep(black_box(&real), black_box(&vs), true, &mut out).unwrap()
    });
    time("nalgebra12_static", &mut || {
        for &v in &vs {
            ss.state_matrix_into(black_box(v), &mut a);
            let m = nalgebra::SMatrix::<f64, 12, 12>::from_row_slice(&a);
            black_box(m.complex_eigenvalues());
        }
    });
}

criterion_group!(hqr, benches);

fn main() {
    if std::env::var_os("HQR_BEST_OF").is_some() {
        best_of();
        return;
    }
    hqr();
    Criterion::default().configure_from_args().final_summary();
}
