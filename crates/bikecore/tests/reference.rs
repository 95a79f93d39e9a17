//! The Whipple model against the 40-digit reference files in `tests/reference/`
//! (Meijaard et al. 2007 benchmark): matrices and eigenvalues to 1e-12 relative to
//! max(1, |value|), weave and capsize speeds to 1e-10 m/s.

use bikecore::critical::Crossing;
use bikecore::eig::{eigenvalues_dense, quartic_roots};
use bikecore::whipple::{Canonical, CharPoly};
use bikecore::Bicycle;
use std::path::PathBuf;

fn reference_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/reference")
}

fn close(got: f64, want: f64, tol: f64) -> bool {
    (got - want).abs() <= tol * want.abs().max(1.0)
}

#[test]
fn canonical_matrices_match_40_digit_reference() {
    let text = std::fs::read_to_string(reference_dir().join("benchmark_matrices.toml")).unwrap();
    let doc: toml::Table = text.parse().unwrap();
    let c = Canonical::new(&Bicycle::benchmark()).unwrap();
    for (name, got) in [("M", c.m), ("C1", c.c1), ("K0", c.k0), ("K2", c.k2)] {
        let rows = doc[name].as_array().unwrap();
        for i in 0..2 {
            for j in 0..2 {
                let want = rows[i].as_array().unwrap()[j]
                    .as_float()
                    .or_else(|| rows[i][j].as_integer().map(|x| x as f64))
                    .unwrap();
                assert!(
                    close(got[i][j], want, 1e-12),
                    "{name}[{i}][{j}] = {} vs {want}",
                    got[i][j]
                );
            }
        }
    }
    let cp = CharPoly::new(&c);
    let crit = cp.critical_speeds(0.0, 10.0).unwrap();
    let weave = doc["weave_speed"].as_float().unwrap();
    let capsize = doc["capsize_speed"].as_float().unwrap();
    assert_eq!(crit.hopf.len(), 1);
    assert!(
        (crit.hopf[0].speed - weave).abs() < 1e-10,
        "{} vs {weave}",
        crit.hopf[0].speed
    );
    assert_eq!(crit.hopf[0].crossing, Crossing::Stabilises);
    assert_eq!(crit.real_crossings.len(), 1);
    assert!((crit.real_crossings[0].speed - capsize).abs() < 1e-10);
}

#[test]
fn eigenvalues_match_40_digit_reference() {
    let text = std::fs::read_to_string(reference_dir().join("benchmark_eigenvalues.csv")).unwrap();
    let cp = CharPoly::new(&Canonical::new(&Bicycle::benchmark()).unwrap());
    let c = Canonical::new(&Bicycle::benchmark()).unwrap();
    let mut rows = 0;
    for line in text
        .lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with('v'))
    {
        let x: Vec<f64> = line.split(',').map(|t| t.trim().parse().unwrap()).collect();
        let v = x[0];
        let mut want: Vec<(f64, f64)> = (0..4).map(|k| (x[1 + 2 * k], x[2 + 2 * k])).collect();
        want.sort_by(|a, b| a.0.total_cmp(&b.0).then(b.1.total_cmp(&a.1)));
        let got = quartic_roots(&cp.at(v));
        let a = c.state_matrix(v);
        let flat: Vec<f64> = a.iter().flatten().copied().collect();
        let dense = eigenvalues_dense(&flat, 4).unwrap();
        for k in 0..4 {
            assert!(
                close(got[k].re, want[k].0, 1e-12),
                "v={v} re[{k}] {} vs {}",
                got[k].re,
                want[k].0
            );
            assert!(
                close(got[k].im, want[k].1, 1e-12),
                "v={v} im[{k}] {} vs {}",
                got[k].im,
                want[k].1
            );
            // The dense Schur path is an independent second method (looser: LAPACK-like).
            assert!(
                (dense[k] - got[k]).norm() < 1e-10 * got[k].norm().max(1.0),
                "v={v}"
            );
        }
        rows += 1;
    }
    assert!(rows >= 20);
}
