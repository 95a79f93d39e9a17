//! Solves and time per stability-index run (0-25 m/s, rtol 1e-8) on the reference runs:
//! the Whipple benchmark, the extended benchmark bicycle with nominal tyres (rigid and
//! compliant front), and the 2 x 512 runs of the tyre/compliance factorial
//! (`tests/reference/doria2017_factors.toml`, benchmark and pista_rider, Yates order).
//!
//! `cargo run --release -p bikecore --example solves_probe -- [dump FILE | compare FILE]`
//! prints the solves by phase; `dump` writes every index of every run to FILE,
//! `compare` checks the current results against such a file (areas within 1e-8
//! relative, identical labels and events, critical speeds within 1e-10 m/s) and prints
//! the largest ratio of a run's area difference to the tolerance the run reports.
//! `PROBE_RTOL=1e-12` runs at that tolerance instead (up to 4,000 segments), for a
//! reference dump of the areas to compare the default tolerance against.
//! `PROBE_BIKES=browser_jason` (comma-separated `tests/reference` bicycles) runs the
//! factorial on those bicycles instead of benchmark and pista_rider: a set the quadrature's
//! constants were not tuned on.
use bikecore::extended::Extended;
use bikecore::indexes::{indexes, IndexOptions, Indexes};
use bikecore::model::StateSpace;
use bikecore::whipple::Canonical;
use bikecore::{Bicycle, Compliance, Tyre};
use std::time::Instant;

#[path = "../tests/support/mod.rs"]
mod support;
use support::{factorial512, reference_bicycle};

fn extended(b: &Bicycle, t: &Tyre, k: Option<&Compliance>) -> StateSpace {
    Extended::new(b, t, t, k, 0.0).unwrap().state_space()
}

fn line(name: &str, ix: &Indexes) -> String {
    let o = |x: Option<f64>| x.map_or("none".to_string(), |x| format!("{x:.17e}"));
    let b = |x: Option<bool>| x.map_or("none".to_string(), |x| x.to_string());
    let mut s = format!(
        "{name} | {} {} {} {:.17e} {:.17e} | {} {} {} |",
        o(ix.weave_area),
        o(ix.capsize_area),
        o(ix.wobble_area),
        ix.self_stability_area,
        ix.self_stability_range,
        b(ix.weave_unstable),
        b(ix.capsize_unstable),
        b(ix.wobble_unstable)
    );
    for (a, c) in &ix.self_stable_intervals {
        s += &format!(" {a:.17e}:{c:.17e}");
    }
    s += " |";
    for e in &ix.critical {
        s += &format!(" {}:{}:{:.17e}", e.name, e.crossing.as_str(), e.speed);
    }
    s
}

/// The differences of `new` from `old` beyond the contract, and the largest relative
/// difference of the four areas (the range is compared in absolute terms).
fn compare(old: &str, new: &str) -> (Vec<String>, f64) {
    let mut bad = vec![];
    let mut worst = 0.0f64;
    let so: Vec<&str> = old.split('|').map(str::trim).collect();
    let sn: Vec<&str> = new.split('|').map(str::trim).collect();
    let parse = |t: &str| t.parse::<f64>().ok();
    // Areas (relative 1e-8 of each, with the range's absolute floor 1e-13 m/s).
    for (k, (a, b)) in so[1].split(' ').zip(sn[1].split(' ')).enumerate() {
        match (parse(a), parse(b)) {
            (Some(x), Some(y)) => {
                if k != 4 && x != 0.0 {
                    worst = worst.max((x - y).abs() / x.abs());
                }
                let tol = if k == 4 {
                    1e-10
                } else {
                    1e-8 * x.abs().max(1e-12)
                };
                if (x - y).abs() > tol {
                    bad.push(format!(
                        "area {k}: {x} vs {y} (rel {:.2e})",
                        (x - y).abs() / x.abs()
                    ));
                }
            }
            _ if a != b => bad.push(format!("area {k}: {a} vs {b}")),
            _ => {}
        }
    }
    if so[2] != sn[2] {
        bad.push(format!("unstable flags {} vs {}", so[2], sn[2]));
    }
    for (i, (a, b)) in [(3, 3), (4, 4)]
        .iter()
        .map(|&(i, j)| (so[i], sn[j]))
        .enumerate()
    {
        let ta: Vec<&str> = a.split(' ').filter(|t| !t.is_empty()).collect();
        let tb: Vec<&str> = b.split(' ').filter(|t| !t.is_empty()).collect();
        if ta.len() != tb.len() {
            bad.push(format!(
                "{}: {} vs {} items",
                ["intervals", "events"][i],
                ta.len(),
                tb.len()
            ));
            continue;
        }
        for (x, y) in ta.iter().zip(&tb) {
            let (px, py): (Vec<&str>, Vec<&str>) = (x.split(':').collect(), y.split(':').collect());
            let nx = px.len() - 1;
            if px[..nx] != py[..nx] && i == 1 {
                bad.push(format!("event {x} vs {y}"));
            }
            for (u, w) in px.iter().zip(&py) {
                if let (Some(u), Some(w)) = (parse(u), parse(w)) {
                    if (u - w).abs() > 1e-10 {
                        bad.push(format!("{} {u} vs {w}", ["interval", "speed"][i]));
                    }
                }
            }
        }
    }
    (bad, worst)
}

/// Solves, seconds, name and solves by phase of one factorial run.
type Run = (usize, f64, String, Vec<(&'static str, usize)>);

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let mut opts = IndexOptions::default();
    if let Ok(r) = std::env::var("PROBE_RTOL") {
        opts.rtol = r.parse().unwrap();
        opts.max_segments = 4000;
    }
    let tyre = Tyre::nominal();
    let comp = Compliance::nominal();
    let bench = Bicycle::benchmark();
    let mut runs: Vec<(String, StateSpace)> = vec![
        (
            "whipple".into(),
            Canonical::new(&bench).unwrap().state_space(),
        ),
        (
            "benchmark_compliant".into(),
            extended(&bench, &tyre, Some(&comp)),
        ),
        ("benchmark_rigid".into(), extended(&bench, &tyre, None)),
    ];
    let pista = reference_bicycle("pista_rider");
    runs.push((
        "pista_compliant".into(),
        extended(&pista, &tyre, Some(&comp)),
    ));
    runs.push(("pista_rigid".into(), extended(&pista, &tyre, None)));
    let bikes = std::env::var("PROBE_BIKES").unwrap_or("benchmark,pista_rider".into());
    let bikes: Vec<&str> = bikes.split(',').collect();
    for &bname in &bikes {
        let b = match bname {
            "benchmark" => bench,
            _ => reference_bicycle(bname),
        };
        for (r, ss) in factorial512(&b).into_iter().enumerate() {
            runs.push((format!("fact_{bname}_{r}"), ss));
        }
    }
    // PROBE_ONLY=name,name runs only those (e.g. for callgrind).
    if let Ok(only) = std::env::var("PROBE_ONLY") {
        runs.retain(|(name, _)| only.split(',').any(|w| w == name));
    }
    let mut lines = vec![];
    let mut tolerances = vec![];
    let mut fact: Vec<Run> = vec![];
    let mut worst_tol = 0.0f64;
    let t_fact = Instant::now();
    let mut t_fact_sum = 0.0;
    for (name, ss) in &runs {
        let t = Instant::now();
        let ix = indexes(ss, &opts).unwrap();
        let dt = t.elapsed().as_secs_f64();
        if name.starts_with("fact_") {
            fact.push((ix.solves, dt, name.clone(), ix.phases.clone()));
            t_fact_sum += dt;
            worst_tol = worst_tol.max(ix.tolerance);
        } else {
            println!(
                "{name}: {} solves, {} vectors, {:.2} ms, tolerance {:.2e}, segments {}; phases {:?}",
                ix.solves,
                ix.vectors,
                1e3 * dt,
                ix.tolerance,
                ix.segments,
                ix.phases
            );
        }
        if std::env::var("PROBE_PIECES").is_ok_and(|w| w.split(',').any(|w| w == name)) {
            for (a, b, n) in &ix.piece_solves {
                println!("  piece {name} [{a:.6}, {b:.6}] {n} solves");
            }
            for e in &ix.critical {
                println!(
                    "  event {name} {} {} {:.12}",
                    e.name,
                    e.crossing.as_str(),
                    e.speed
                );
            }
        }
        lines.push(line(name, &ix));
        tolerances.push(ix.tolerance);
    }
    let _ = t_fact;
    for &bname in &bikes {
        let sel: Vec<_> = fact.iter().filter(|f| f.2.contains(bname)).collect();
        if sel.is_empty() {
            continue;
        }
        let mean = sel.iter().map(|f| f.0).sum::<usize>() as f64 / sel.len() as f64;
        let max = sel.iter().max_by_key(|f| f.0).unwrap();
        let tmean = sel.iter().map(|f| f.1).sum::<f64>() / sel.len() as f64;
        println!(
            "factorial {bname}: solves per run mean {mean:.1} max {} ({}), time per run mean {:.2} ms",
            max.0,
            max.2,
            1e3 * tmean
        );
    }
    if fact.is_empty() {
        return;
    }
    let mean = fact.iter().map(|f| f.0).sum::<usize>() as f64 / fact.len() as f64;
    println!(
        "factorial 2 x 512: solves per run mean {mean:.1} max {}; time per run mean {:.2} ms (serial, one thread); worst tolerance {worst_tol:.2e}",
        fact.iter().map(|f| f.0).max().unwrap(),
        1e3 * t_fact_sum / fact.len() as f64
    );
    // Mean phase breakdown over the factorial and the five worst runs.
    let mut names: Vec<String> = vec![];
    let mut sums: Vec<f64> = vec![];
    for f in &fact {
        for (p, c) in &f.3 {
            match names.iter().position(|x| x == p) {
                Some(i) => sums[i] += *c as f64,
                None => {
                    names.push(p.to_string());
                    sums.push(*c as f64);
                }
            }
        }
    }
    let parts: Vec<String> = names
        .iter()
        .zip(&sums)
        .map(|(p, s)| format!("{p} {:.1}", s / fact.len() as f64))
        .collect();
    println!("factorial mean by phase: {}", parts.join(", "));
    let mut by: Vec<_> = fact.iter().collect();
    by.sort_by_key(|f| std::cmp::Reverse(f.0));
    for f in by.iter().take(5) {
        println!("  worst {} {} solves: {:?}", f.2, f.0, f.3);
    }
    match args.get(1).map(String::as_str) {
        Some("dump") => std::fs::write(&args[2], lines.join("\n") + "\n").unwrap(),
        Some("compare") => {
            let old = std::fs::read_to_string(&args[2]).unwrap();
            let mut n_bad = 0;
            let mut worst = (0.0f64, "");
            // Each run's difference from the reference against the tolerance it reports
            // (the largest summed error estimate relative to its area): an estimate that
            // holds keeps the ratio below 1.
            let (mut worst_ratio, mut n_above) = ((0.0f64, ""), 0);
            for ((o, n), &tol) in old.lines().zip(&lines).zip(&tolerances) {
                let (bad, rel) = compare(o, n);
                let name = o.split(" | ").next().unwrap();
                if rel > worst.0 {
                    worst = (rel, name);
                }
                let ratio = if rel == 0.0 { 0.0 } else { rel / tol };
                if ratio > worst_ratio.0 {
                    worst_ratio = (ratio, name);
                }
                n_above += usize::from(ratio > 1.0);
                if !bad.is_empty() {
                    n_bad += 1;
                    if n_bad <= 2000 {
                        println!(
                            "DIFF {}: {}",
                            o.split(" | ").next().unwrap(),
                            bad.join("; ")
                        );
                    }
                }
            }
            println!("compare: {n_bad} of {} runs differ", lines.len());
            println!(
                "compare: largest relative difference of an area {:.2e} ({})",
                worst.0, worst.1
            );
            println!(
                "compare: largest difference relative to the run's reported tolerance {:.3} ({}), {n_above} runs above 1",
                worst_ratio.0, worst_ratio.1
            );
        }
        _ => {}
    }
}
