//! Stability table of the extended model (tyres + twist compliance, nominal values of
//! Doria & Roa 2017) for the bicycles in `tests/reference/`:
//!
//! ```text
//! cargo run --example extended_table -p bikecore
//! ```
//!
//! Prints the weave critical speeds over 0-25 m/s, whether capsize stays stable, and the
//! wobble frequency [Hz] and real part [1/s] at 5, 10, 15, 20 and 25 m/s, next to the
//! Whipple speeds (the no-slip limit of the same model: C_alpha = 1e6, sigma = 1e-5 m,
//! other tyre coefficients 0, rigid front).
//!
//! Mode picking here is deliberately simple (the mode tracker lives elsewhere): weave is
//! the least damped complex pair below 30 rad/s (at low speed, before it becomes
//! oscillatory, the two largest real roots); capsize the largest other real root; wobble
//! the 5-15 Hz complex pair whose eigenvector is most steer-dominated.

use bikecore::{Bicycle, Compliance, Extended, Result, Tyre};
use nalgebra::{Complex, DMatrix};

type C64 = Complex<f64>;

fn load(name: &str) -> Bicycle {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/reference")
        .join(format!("{name}.toml"));
    let text = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
    let mut bike = Bicycle::benchmark();
    let mut body = "";
    for raw in text.lines() {
        let line = raw.split('#').next().unwrap_or("").trim();
        if line.starts_with('[') {
            body = match line {
                "[rear_wheel]" => "R",
                "[rear_frame]" => "B",
                "[front_frame]" => "H",
                "[front_wheel]" => "F",
                other => panic!("unknown section {other}"),
            };
            continue;
        }
        let Some((key, value)) = line.split_once('=') else {
            continue;
        };
        let (key, value) = (key.trim(), value.trim());
        if key == "name" {
            continue;
        }
        let field = match (body, key) {
            ("", k) => k.to_string(),
            (b, k) if k.starts_with('I') => format!("I{b}{}", &k[1..]),
            (b, k) => format!("{k}{b}"),
        };
        bike.set(&field, value.parse().expect("a number"))
            .expect("a benchmark parameter");
    }
    bike.validate().expect("valid bicycle");
    bike
}

fn eig(a: &DMatrix<f64>) -> Vec<C64> {
    a.complex_eigenvalues().iter().copied().collect()
}

/// (weave real part, capsize real part) at one speed.
fn weave_capsize(m: &Extended, v: f64) -> (f64, f64) {
    let ev = eig(&m.state_matrix(v));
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

/// Speeds in [lo, hi] where f changes sign, refined by bisection to 1e-9.
fn crossings(f: impl Fn(f64) -> f64, lo: f64, hi: f64, step: f64) -> Vec<f64> {
    let mut out = Vec::new();
    let mut a = lo;
    let mut fa = f(a);
    while a < hi {
        let b = (a + step).min(hi);
        let fb = f(b);
        if fa.signum() != fb.signum() {
            let (mut x0, mut x1, f0) = (a, b, fa);
            while x1 - x0 > 1e-9 {
                let xm = 0.5 * (x0 + x1);
                if f(xm).signum() == f0.signum() {
                    x0 = xm;
                } else {
                    x1 = xm;
                }
            }
            out.push(0.5 * (x0 + x1));
        }
        a = b;
        fa = fb;
    }
    out
}

/// Steer share |delta| / (|phi| + |delta| + |beta|) of the eigenvector of eigenvalue z.
fn steer_share(a: &DMatrix<f64>, z: C64, has_beta: bool) -> f64 {
    let n = a.nrows();
    let shifted = DMatrix::from_fn(n, n, |i, j| {
        C64::new(a[(i, j)], 0.0) - if i == j { z } else { C64::new(0.0, 0.0) }
    });
    let svd = shifted.svd(false, true);
    let Some(vt) = svd.v_t else {
        return 0.0;
    };
    let k = svd
        .singular_values
        .iter()
        .enumerate()
        .min_by(|x, y| x.1.total_cmp(y.1))
        .map_or(0, |(k, _)| k);
    let x = |i: usize| vt[(k, i)].norm();
    let beta = if has_beta { x(2) } else { 0.0 };
    x(1) / (x(0) + x(1) + beta)
}

fn wobble(m: &Extended, v: f64) -> Option<C64> {
    let a = m.state_matrix(v);
    let two_pi = 2.0 * std::f64::consts::PI;
    eig(&a)
        .into_iter()
        .filter(|z| z.im > 5.0 * two_pi && z.im < 15.0 * two_pi)
        .map(|z| (z, steer_share(&a, z, !m.is_rigid_front())))
        .max_by(|x, y| x.1.total_cmp(&y.1))
        .map(|(z, _)| z)
}

fn fmt_speeds(v: &[f64]) -> String {
    if v.is_empty() {
        "none".to_string()
    } else {
        v.iter()
            .map(|x| format!("{x:.3}"))
            .collect::<Vec<_>>()
            .join(", ")
    }
}

fn main() -> Result<()> {
    let tyre = Tyre::nominal();
    let nh = Tyre {
        C_alpha: 1e6,
        C_gamma: 0.0,
        C_Malpha: 0.0,
        C_Mgamma: 0.0,
        C_Mx: 0.0,
        sigma_alpha: 1e-5,
        sigma_gamma: 1e-6,
    };
    println!("extended model, nominal tyres (Doria & Roa 2017, Table 4), 0.1-25 m/s");
    for name in ["benchmark_bicycle", "pista_rider"] {
        let bike = load(name);
        let whipple = Extended::new(&bike, &nh, &nh, None, 0.0)?;
        let w_weave = crossings(|v| weave_capsize(&whipple, v).0, 0.1, 10.0, 0.05);
        let w_caps = crossings(|v| weave_capsize(&whipple, v).1, 0.1, 10.0, 0.05);
        println!("\n== {name} ==");
        println!(
            "Whipple limit:  weave critical speeds {} m/s; capsize critical speeds {} m/s",
            fmt_speeds(&w_weave),
            fmt_speeds(&w_caps)
        );
        for (label, compliance) in [
            ("compliant front", Some(Compliance::nominal())),
            ("rigid front", None),
        ] {
            let m = Extended::new(&bike, &tyre, &tyre, compliance.as_ref(), 0.0)?;
            let weave = crossings(|v| weave_capsize(&m, v).0, 0.1, 25.0, 0.05);
            let capsize = crossings(|v| weave_capsize(&m, v).1, 0.1, 25.0, 0.05);
            let worst = (1..=250)
                .map(|k| weave_capsize(&m, 0.1 * k as f64).1)
                .fold(f64::NEG_INFINITY, f64::max);
            println!("{label}:");
            println!("  weave critical speeds: {} m/s", fmt_speeds(&weave));
            println!(
                "  capsize: critical speeds {}; max real part on 0.1..25 = {worst:.4} 1/s ({})",
                fmt_speeds(&capsize),
                if worst < 0.0 {
                    "stable"
                } else {
                    "UNSTABLE somewhere"
                }
            );
            let wob = crossings(|v| wobble(&m, v).map_or(-1.0, |z| z.re), 1.0, 25.0, 0.05);
            println!(
                "  wobble critical speeds (1-25 m/s): {} m/s",
                fmt_speeds(&wob)
            );
            println!("  v [m/s]   wobble [Hz]   Re [1/s]");
            for v in [5.0, 10.0, 15.0, 20.0, 25.0] {
                match wobble(&m, v) {
                    Some(z) => println!(
                        "  {v:6.1}   {:10.3}   {:9.3}",
                        z.im / (2.0 * std::f64::consts::PI),
                        z.re
                    ),
                    None => println!("  {v:6.1}   no 5-15 Hz pair"),
                }
            }
        }
    }
    Ok(())
}
