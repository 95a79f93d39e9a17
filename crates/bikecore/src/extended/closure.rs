//! The one closure of the extended model: the generated mechanics, the tyre law of each
//! tyre (relaxed or no-lag), the steering damper, the twist joint and the rider's lean
//! hinge, assembled into the state matrix.
//!
//! The mechanics are held on the largest set of speeds and coordinates,
//! `u = [v_y, r, phidot, deltadot, betadot, phi_riderdot]`, `q = [phi, delta, beta,
//! phi_rider]` ([`Mech`]); a model keeps the ones its [`Layout`] lists (no `beta` for a
//! rigid front frame, no `phi_rider` for a locked rider). A locked rider's mechanics are
//! those of `extended_generated.rs` exactly (the rider parts of `rider_generated.rs` are
//! added only with a hinge), and every model assembles through [`assemble`].

use nalgebra::DMatrix;

use super::rider::RiderLean;
use super::{Extended, Lag, LoadSplit, FY, MX, MZ, N_LOADS, T_BETA, T_DELTA};
use crate::error::{BikestabError, Result};
use crate::extended_generated::Mechanics;
use crate::params::{Bicycle, Compliance, Tyre};
use crate::rider_generated::RiderMechanics;

/// Speeds of [`Mech`]: `v_y, r, phidot, deltadot, betadot, phi_riderdot`.
pub(super) const NU: usize = 6;
/// Coordinates of [`Mech`]: `phi, delta, beta, phi_rider`.
pub(super) const NQ: usize = 4;
/// Names of the coordinates of [`Mech`], in order.
const Q_NAMES: [&str; NQ] = ["phi", "delta", "beta", "phi_rider"];
/// Names of the speeds of [`Mech`], in order.
const U_NAMES: [&str; NU] = ["v_y", "r", "phidot", "deltadot", "betadot", "phi_riderdot"];

/// The linearized mechanics on every speed and coordinate (row-major): `m du/dt + v c1 u +
/// (g k0 + v^2 k2) q = b f`, `s = (s0 + v s1) u + (q0 + v q1) q`, `gamma = camber q`.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Mech {
    pub m: Vec<f64>,
    pub c1: Vec<f64>,
    pub k0: Vec<f64>,
    pub k2: Vec<f64>,
    pub b: Vec<f64>,
    pub s0: Vec<f64>,
    pub s1: Vec<f64>,
    pub q0: Vec<f64>,
    pub q1: Vec<f64>,
    pub camber: Vec<f64>,
}

/// `src` (row-major `rows x cols`) in the top-left corner of a zero `rows2 x cols2`.
pub(super) fn embed(src: &[f64], rows: usize, cols: usize, rows2: usize, cols2: usize) -> Vec<f64> {
    let mut out = vec![0.0; rows2 * cols2];
    for i in 0..rows {
        out[i * cols2..i * cols2 + cols].copy_from_slice(&src[i * cols..(i + 1) * cols]);
    }
    out
}

impl Mech {
    /// The generated mechanics (speeds 5, coordinates 3) with a zero rider row and column.
    pub(super) fn new(g: &Mechanics) -> Self {
        Self {
            m: embed(&g.m, 5, 5, NU, NU),
            c1: embed(&g.c1, 5, 5, NU, NU),
            k0: embed(&g.k0, 5, 3, NU, NQ),
            k2: embed(&g.k2, 5, 3, NU, NQ),
            b: embed(&g.b, 5, N_LOADS, NU, N_LOADS),
            s0: embed(&g.s0, 2, 5, 2, NU),
            s1: embed(&g.s1, 2, 5, 2, NU),
            q0: embed(&g.q0, 2, 3, 2, NQ),
            q1: embed(&g.q1, 2, 3, 2, NQ),
            camber: embed(&g.camber, 2, 3, 2, NQ),
        }
    }

    /// Add the rider parts (`tools/derive_rider.py`: zero on the 5 x 5 and 5 x 3 blocks,
    /// so the mechanics of the other coordinates keep their values).
    pub(super) fn add_rider(&mut self, r: &RiderMechanics) {
        let add = |dst: &mut Vec<f64>, src: &[f64]| {
            for (d, s) in dst.iter_mut().zip(src) {
                *d += s;
            }
        };
        add(&mut self.m, &r.m);
        add(&mut self.c1, &r.c1);
        add(&mut self.k0, &r.k0);
        add(&mut self.k2, &r.k2);
    }
}

/// The states of a model: the coordinates and speeds kept, then `alpha_t` of each relaxed
/// tyre, then `gamma_t` of each relaxed tyre.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Layout {
    /// Coordinates kept (indices into [`Mech`]'s q).
    pub qi: Vec<usize>,
    /// Speeds kept (indices into [`Mech`]'s u); `ui[2 + j]` is the rate of `qi[j]`.
    pub ui: Vec<usize>,
    /// State index of `alpha_t` (None for a no-lag tyre).
    pub alpha: [Option<usize>; 2],
    /// State index of `gamma_t` (None for a no-lag tyre).
    pub gamma: [Option<usize>; 2],
    /// Number of states.
    pub n: usize,
}

impl Layout {
    pub(super) fn new(rigid: bool, rider: bool, lags: [Lag; 2]) -> Self {
        let mut qi = vec![0, 1];
        let mut ui = vec![0, 1, 2, 3];
        if !rigid {
            qi.push(2);
            ui.push(4);
        }
        if rider {
            qi.push(3);
            ui.push(5);
        }
        let mut n = qi.len() + ui.len();
        let relaxed: Vec<usize> = (0..2).filter(|&t| lags[t] == Lag::Relaxation).collect();
        let (mut alpha, mut gamma) = ([None; 2], [None; 2]);
        for &t in &relaxed {
            alpha[t] = Some(n);
            n += 1;
        }
        for &t in &relaxed {
            gamma[t] = Some(n);
            n += 1;
        }
        Self {
            qi,
            ui,
            alpha,
            gamma,
            n,
        }
    }

    /// State names in state order.
    pub(super) fn names(&self) -> Vec<&'static str> {
        let mut names: Vec<&'static str> = Vec::with_capacity(self.n);
        names.extend(self.qi.iter().map(|&i| Q_NAMES[i]));
        names.extend(self.ui.iter().map(|&i| U_NAMES[i]));
        for (t, name) in ["alpha_r", "alpha_f"].into_iter().enumerate() {
            if self.alpha[t].is_some() {
                names.push(name);
            }
        }
        for (t, name) in ["gamma_r", "gamma_f"].into_iter().enumerate() {
            if self.gamma[t].is_some() {
                names.push(name);
            }
        }
        names
    }
}

/// Rows `(slip_inv, slip0)` (each of length n) with `alpha_t = (slip_inv / v + slip0) x`:
/// for a no-lag tyre `slip_inv = -[S0 on u, Q0 on q]`, `slip0 = -[S1 on u, Q1 on q]`;
/// for a relaxed tyre `alpha_t` is its state (`slip_inv = 0`, `slip0` the unit row).
pub(super) fn slip_rows(mech: &Mech, lay: &Layout, t: usize) -> (Vec<f64>, Vec<f64>) {
    let (mut inv, mut zero) = (vec![0.0; lay.n], vec![0.0; lay.n]);
    let nq = lay.qi.len();
    match lay.alpha[t] {
        Some(i) => zero[i] = 1.0,
        None => {
            for (k, &u) in lay.ui.iter().enumerate() {
                inv[nq + k] = -mech.s0[t * NU + u];
                zero[nq + k] = -mech.s1[t * NU + u];
            }
            for (j, &q) in lay.qi.iter().enumerate() {
                inv[j] = -mech.q0[t * NQ + q];
                zero[j] = -mech.q1[t * NQ + q];
            }
        }
    }
    (inv, zero)
}

/// The load law `f = (L_{-1} / v + L_0) x` (8 x n each) of the tyres, steering damper and
/// twist joint, for the normal loads `fz = [Fz_r, Fz_f]` \[N\]: linear in `fz`, so a law
/// whose loads change with speed is a sum of such laws (the `nolag` module documentation).
/// A relaxed tyre's rows: `Fy = Fz (C_alpha a' + C_gamma g')`, `Mz = Fz (-C_Malpha a' +
/// C_Mgamma g')`; a no-lag tyre's: the same with `a' = -s / v`, `g' = G q`; both
/// `Mx = -Fz C_Mx G q`; `T_delta = -c_delta deltadot`, `T_beta = -k_beta beta - c_beta
/// betadot` (Doria & Roa 2017, doi:10.1080/00423114.2017.1403032).
pub(super) fn load_law(
    mech: &Mech,
    lay: &Layout,
    tyres: [&Tyre; 2],
    fz: [f64; 2],
    compliance: Option<&Compliance>,
    c_delta: f64,
) -> (DMatrix<f64>, DMatrix<f64>) {
    let n = lay.n;
    let nq = lay.qi.len();
    let mut linv = DMatrix::<f64>::zeros(N_LOADS, n);
    let mut l0 = DMatrix::<f64>::zeros(N_LOADS, n);
    for t in 0..2 {
        let (tyre, fz) = (tyres[t], fz[t]);
        let camber = |j: usize| mech.camber[t * NQ + lay.qi[j]];
        match (lay.alpha[t], lay.gamma[t]) {
            (Some(ia), Some(ig)) => {
                l0[(FY + t, ia)] = fz * tyre.C_alpha;
                l0[(FY + t, ig)] = fz * tyre.C_gamma;
                l0[(MZ + t, ia)] = -fz * tyre.C_Malpha;
                l0[(MZ + t, ig)] = fz * tyre.C_Mgamma;
            }
            _ => {
                let (inv, zero) = slip_rows(mech, lay, t);
                for j in 0..n {
                    linv[(FY + t, j)] = fz * tyre.C_alpha * inv[j];
                    linv[(MZ + t, j)] = -fz * tyre.C_Malpha * inv[j];
                    l0[(FY + t, j)] = fz * tyre.C_alpha * zero[j];
                    l0[(MZ + t, j)] = -fz * tyre.C_Malpha * zero[j];
                }
                for j in 0..nq {
                    l0[(FY + t, j)] += fz * tyre.C_gamma * camber(j);
                    l0[(MZ + t, j)] += fz * tyre.C_Mgamma * camber(j);
                }
            }
        }
        for j in 0..nq {
            l0[(MX + t, j)] = -fz * tyre.C_Mx * camber(j);
        }
    }
    l0[(T_DELTA, nq + 3)] = -c_delta;
    if let Some(k) = compliance {
        l0[(T_BETA, 2)] = -k.k_beta;
        l0[(T_BETA, nq + 4)] = -k.c_beta;
    }
    (linv, l0)
}

/// The extended model: the mechanics `mech` closed by the load law, the relaxation of
/// each relaxed tyre and, with a `rider`, the lean hinge's spring and damper
/// (`T_u = -k phi_rider - c phi_riderdot`, a mechanical term like gravity):
///
/// ```text
/// dq/dt = u[2..],   du/dt = M^-1 (B L x - v C1 u - (g K0 + v^2 K2) q - T_u e_u),
/// da'/dt = -s / sigma_alpha - (v / sigma_alpha) a',   dg'/dt = (v / sigma_gamma)(gamma - g').
/// ```
#[allow(clippy::too_many_arguments)]
pub(super) fn assemble(
    bike: &Bicycle,
    mech: &Mech,
    tyres: [&Tyre; 2],
    lags: [Lag; 2],
    compliance: Option<&Compliance>,
    c_delta: f64,
    rider: Option<&RiderLean>,
) -> Result<Extended> {
    let rigid = compliance.is_none();
    let lay = Layout::new(rigid, rider.is_some(), lags);
    let (qi, ui, n) = (&lay.qi, &lay.ui, lay.n);
    let (nq, nu) = (qi.len(), ui.len());
    let at = |m: &[f64], cols: usize, i: usize, j: usize| m[i * cols + j];

    let mass = DMatrix::from_fn(nu, nu, |i, j| at(&mech.m, NU, ui[i], ui[j]));
    let minv = mass
        .clone()
        .cholesky()
        .map(|ch| ch.inverse())
        .ok_or_else(|| {
            BikestabError::invalid(
                "mass matrix",
                mass.determinant(),
                "the extended model's mechanical mass matrix must be positive definite \
                 (Cholesky failed; value shown: its determinant): the inertias give no \
                 kinetic energy to some motion",
            )
        })?;
    let g = bike.g;
    // gravity stiffness g K0 on the rows of the coordinates' rates (u indices 2..)
    let gravity = DMatrix::from_fn(nq, nq, |i, j| g * at(&mech.k0, NQ, ui[2 + i], qi[j]));

    let (fz_r, fz_f) = bike.static_loads();
    let (linv, lx) = load_law(mech, &lay, tyres, [fz_r, fz_f], compliance, c_delta);
    let bred = DMatrix::from_fn(nu, N_LOADS, |i, j| at(&mech.b, N_LOADS, ui[i], j));
    let minv_b = &minv * bred; // nu x 8
    let load_rows = &minv_b * &lx; // nu x n
    let rows_inv = &minv_b * &linv;
    let mut bl = DMatrix::<f64>::zeros(n, N_LOADS);
    bl.rows_mut(nq, nu).copy_from(&minv_b);

    let mut am1 = DMatrix::<f64>::zeros(n, n);
    let mut a0 = DMatrix::<f64>::zeros(n, n);
    let mut a1 = DMatrix::<f64>::zeros(n, n);
    let mut a2 = DMatrix::<f64>::zeros(n, n);
    // the same without loads: only the v^0 coefficient differs
    let mut a0m = DMatrix::<f64>::zeros(n, n);
    // kinematics: dq/dt = u[2..]
    for j in 0..nq {
        a0[(j, nq + 2 + j)] = 1.0;
        a0m[(j, nq + 2 + j)] = 1.0;
    }
    // mechanics: du/dt = Minv (B L x - v C1 u - (g K0 + v^2 K2) q)
    for i in 0..nu {
        for j in 0..n {
            a0[(nq + i, j)] = load_rows[(i, j)];
            am1[(nq + i, j)] = rows_inv[(i, j)];
        }
        for k in 0..nu {
            let mut s1 = 0.0;
            for l in 0..nu {
                s1 += minv[(i, l)] * at(&mech.c1, NU, ui[l], ui[k]);
            }
            a1[(nq + i, nq + k)] -= s1;
        }
        for (j, &q) in qi.iter().enumerate() {
            let (mut s0, mut s2) = (0.0, 0.0);
            for l in 0..nu {
                s0 += minv[(i, l)] * g * at(&mech.k0, NQ, ui[l], q);
                s2 += minv[(i, l)] * at(&mech.k2, NQ, ui[l], q);
            }
            a0[(nq + i, j)] -= s0;
            a0m[(nq + i, j)] -= s0;
            a2[(nq + i, j)] -= s2;
        }
    }
    // the rider's hinge: spring on phi_rider (the last coordinate), damper on its rate
    if let Some(r) = rider {
        let (jq, ju) = (nq - 1, nq + nu - 1);
        for i in 0..nu {
            let w = minv[(i, nu - 1)];
            for a in [&mut a0, &mut a0m] {
                a[(nq + i, jq)] -= w * r.stiffness;
                a[(nq + i, ju)] -= w * r.damping;
            }
        }
    }
    // relaxation of slip and camber, rows alpha_t, gamma_t of the relaxed tyres
    for t in 0..2 {
        let (Some(ra), Some(rg)) = (lay.alpha[t], lay.gamma[t]) else {
            continue;
        };
        let (sa, sg) = (tyres[t].sigma_alpha, tyres[t].sigma_gamma);
        for (k, &u) in ui.iter().enumerate() {
            a0m[(ra, nq + k)] = -at(&mech.s0, NU, t, u) / sa;
            a0[(ra, nq + k)] = -at(&mech.s0, NU, t, u) / sa;
            a1[(ra, nq + k)] = -at(&mech.s1, NU, t, u) / sa;
        }
        for (j, &q) in qi.iter().enumerate() {
            a0[(ra, j)] = -at(&mech.q0, NQ, t, q) / sa;
            a0m[(ra, j)] = -at(&mech.q0, NQ, t, q) / sa;
            a1[(ra, j)] = -at(&mech.q1, NQ, t, q) / sa;
            a1[(rg, j)] = at(&mech.camber, NQ, t, q) / sg;
        }
        a1[(ra, ra)] = -1.0 / sa;
        a1[(rg, rg)] = -1.0 / sg;
    }
    let row_major = |m: &DMatrix<f64>| m.transpose().as_slice().to_vec();
    let any_none = lags.contains(&Lag::None);
    let slips = [slip_rows(mech, &lay, 0), slip_rows(mech, &lay, 1)];
    let out = Extended {
        n,
        rigid,
        a0: row_major(&a0),
        a1: row_major(&a1),
        a2: row_major(&a2),
        a_inv: any_none.then(|| row_major(&am1)),
        names: lay.names(),
        lags,
        mass,
        gravity,
        minv,
        split: LoadSplit {
            n,
            a0_mechanics: row_major(&a0m),
            bl: row_major(&bl),
            lx: row_major(&lx),
            lx_inv: any_none.then(|| row_major(&linv)),
            fz: [fz_r, fz_f],
            slip: [slips[0].1.clone(), slips[1].1.clone()],
            slip_inv: any_none.then(|| [slips[0].0.clone(), slips[1].0.clone()]),
            fz2: [0.0; 2],
        },
        aero: None,
        rider: rider.copied(),
        layout: lay,
    };
    let finite = out
        .a0
        .iter()
        .chain(&out.a1)
        .chain(&out.a2)
        .chain(out.a_inv.iter().flatten())
        .all(|x| x.is_finite());
    if finite {
        Ok(out)
    } else {
        Err(BikestabError::Numerical(
            "state matrix has non-finite entries".to_string(),
        ))
    }
}
