//! Shared by the Rust tests, examples and benches (included with `#[path]` where it is not
//! a test): the bundled vehicle files and the 512 runs of the reference factorial, read
//! from the repository's data and `tests/reference`.
#![allow(dead_code)]

use bikecore::extended::Extended;
use bikecore::model::StateSpace;
use bikecore::{Bicycle, Compliance, Tyre};
use std::path::PathBuf;

/// The reference data of the tests (`tests/reference` of the repository, shared with pytest).
pub fn reference_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/reference")
}

/// A TOML number (float or integer) as f64, None when absent.
fn num(t: &toml::Table, k: &str) -> Option<f64> {
    t.get(k)
        .and_then(|x| x.as_float().or_else(|| x.as_integer().map(|i| i as f64)))
}

/// The bicycle of a file in the reference layout (`w`, `c`, `lam`, `g` at the top, one
/// table per body: `rear_wheel`, `rear_frame`, `front_frame`, `front_wheel`).
pub fn bicycle_from(doc: &toml::Table) -> Bicycle {
    let mut b = Bicycle::benchmark();
    for k in ["w", "c", "lam", "g"] {
        b.set(k, num(doc, k).unwrap()).unwrap();
    }
    for (tab, pre, fields) in [
        ("rear_wheel", "R", &["r", "m", "Ixx", "Iyy"][..]),
        (
            "rear_frame",
            "B",
            &["x", "z", "m", "Ixx", "Iyy", "Izz", "Ixz"][..],
        ),
        (
            "front_frame",
            "H",
            &["x", "z", "m", "Ixx", "Iyy", "Izz", "Ixz"][..],
        ),
        ("front_wheel", "F", &["r", "m", "Ixx", "Iyy"][..]),
    ] {
        let t = doc[tab].as_table().unwrap();
        for k in fields {
            let name = match k.strip_prefix('I') {
                Some(ax) => format!("I{pre}{ax}"),
                None => format!("{k}{pre}"),
            };
            b.set(&name, num(t, k).unwrap()).unwrap();
        }
    }
    b
}

/// A reference bicycle (`tests/reference/NAME.toml`, e.g. `pista_rider`).
pub fn reference_bicycle(name: &str) -> Bicycle {
    let text = std::fs::read_to_string(reference_dir().join(format!("{name}.toml"))).unwrap();
    bicycle_from(&text.parse().unwrap())
}

/// A bundled vehicle file (`python/bikestab/data/vehicles/NAME.toml`): the bicycle, its
/// tyre and compliance sections if present, and the steering damper `c_delta` (0 if absent).
pub fn vehicle(name: &str) -> (Bicycle, Option<Tyre>, Option<Compliance>, f64) {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../python/bikestab/data/vehicles")
        .join(format!("{name}.toml"));
    let doc: toml::Table = std::fs::read_to_string(p).unwrap().parse().unwrap();
    let b = bicycle_from(&doc);
    let tyre = doc.get("tyre").map(|t| {
        let t = t.as_table().unwrap();
        let mut y = Tyre::nominal();
        for k in Tyre::NAMES {
            if let Some(x) = num(t, k) {
                y.set(k, x).unwrap();
            }
        }
        if num(t, "sigma_gamma").is_none() {
            y.sigma_gamma = 0.1 * y.sigma_alpha;
        }
        y
    });
    let comp = doc.get("compliance").map(|t| {
        let t = t.as_table().unwrap();
        let mut y = Compliance::nominal();
        for k in Compliance::NAMES {
            y.set(k, num(t, k).unwrap()).unwrap();
        }
        y
    });
    let cd = doc
        .get("steering")
        .and_then(|t| num(t.as_table().unwrap(), "c_delta"))
        .unwrap_or(0.0);
    (b, tyre, comp, cd)
}

/// The factor names of `doria2017_factors.toml`, in file (Yates) order.
pub const FACTORS: [&str; 9] = [
    "C_alpha",
    "C_gamma",
    "C_Malpha",
    "C_Mgamma",
    "C_Mx",
    "sigma_alpha",
    "k_beta",
    "c_beta",
    "h_beta",
];

/// The low and high levels of every factor of `doria2017_factors.toml`.
pub fn factor_levels() -> Vec<(f64, f64)> {
    let text = std::fs::read_to_string(reference_dir().join("doria2017_factors.toml")).unwrap();
    let doc: toml::Table = text.parse().unwrap();
    let f = doc["factors"].as_table().unwrap();
    FACTORS
        .iter()
        .map(|n| {
            let t = f[*n].as_table().unwrap();
            (num(t, "low").unwrap(), num(t, "high").unwrap())
        })
        .collect()
}

/// Run `r` of the 2^9 factorial on `b` (Yates order: factor j at its high level when bit
/// j of r is set; `sigma_gamma = 0.1 sigma_alpha`, the same tyre front and rear).
pub fn factorial_run(b: &Bicycle, levels: &[(f64, f64)], r: usize) -> StateSpace {
    let x: Vec<f64> = (0..9)
        .map(|j| {
            if r >> j & 1 == 1 {
                levels[j].1
            } else {
                levels[j].0
            }
        })
        .collect();
    let t = Tyre {
        C_alpha: x[0],
        C_gamma: x[1],
        C_Malpha: x[2],
        C_Mgamma: x[3],
        C_Mx: x[4],
        sigma_alpha: x[5],
        sigma_gamma: 0.1 * x[5],
    };
    let k = Compliance {
        k_beta: x[6],
        c_beta: x[7],
        h_beta: x[8],
    };
    Extended::new(b, &t, &t, Some(&k), 0.0)
        .unwrap()
        .state_space()
}

/// The 512 compliant models of the 2^9 factorial on `b`, in Yates order.
pub fn factorial512(b: &Bicycle) -> Vec<StateSpace> {
    let levels = factor_levels();
    (0..512).map(|r| factorial_run(b, &levels, r)).collect()
}
