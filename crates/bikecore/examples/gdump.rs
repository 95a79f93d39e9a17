//! Temporary: dump g_m of weave, capsize, wobble on a grid for one factorial run.
use bikecore::modes::{Analysis, Label, ModeOptions};
#[path = "../tests/support/mod.rs"]
mod support;
use support::{factorial512, reference_bicycle};
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let bike = &args[1];
    let run: usize = args[2].parse().unwrap();
    let (lo, hi, n): (f64, f64, usize) = (
        args[3].parse().unwrap(),
        args[4].parse().unwrap(),
        args[5].parse().unwrap(),
    );
    let b = if bike == "benchmark" {
        bikecore::Bicycle::benchmark()
    } else {
        reference_bicycle(bike)
    };
    let ss = &factorial512(&b)[run];
    let mut a = Analysis::new(ss, &[0.0, 25.0], &ModeOptions::default()).unwrap();
    let ms = [
        a.mode(Label::Weave),
        a.mode(Label::Capsize),
        a.mode(Label::Wobble),
    ];
    for k in 0..=n {
        let v = lo + (hi - lo) * k as f64 / n as f64;
        let vals = a.eval(v).unwrap();
        let g: Vec<String> = ms
            .iter()
            .map(|m| m.map_or("nan".into(), |m| format!("{:.10}", a.mode_real(m, &vals))))
            .collect();
        let all: Vec<String> = vals
            .iter()
            .map(|z| format!("{:.4}{:+.4}i", z.re, z.im))
            .collect();
        println!("{v:.5} {} | {}", g.join(" "), all.join(" "));
    }
}
