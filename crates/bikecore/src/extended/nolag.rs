//! The tyre closure with a per-tyre choice of lag: relaxation (the states `alpha_t`,
//! `gamma_t` of the module documentation of [`crate::extended`]) or none (a quasi-static
//! tyre whose forces follow the slip instantly).
//!
//! A no-lag tyre `t` has no slip or camber state; its slip and camber angles are the
//! algebraic functions of the mechanical state
//!
//! ```text
//! alpha_t = -s_t / v = -((S0 + v S1) u + (Q0 + v Q1) q)_t / v,      gamma_t = (G q)_t,
//! Fy_t = Fz_t (C_alpha alpha_t + C_gamma gamma_t),  Mz_t = Fz_t (-C_Malpha alpha_t + C_Mgamma gamma_t),
//! ```
//!
//! (Pacejka, *Tire and Vehicle Dynamics*, 3rd ed. 2012, sec. 1.2 and 7.2: the
//! steady-state slip angle of a tyre rolling at speed `v` with lateral sliding velocity
//! `s` is `-s / v`; the relaxation equation `sigma da'/dt + v a' = -s` with `sigma -> 0`).
//! The load law is then `f = (L_{-1} / v + L_0) x`, and
//!
//! ```text
//! dx/dt = A(v) x,   A(v) = A_{-1} / v + A0 + v A1 + v^2 A2,   A_{-1} = Bl L_{-1},
//! ```
//!
//! the state vector shrinks by two per no-lag tyre (rigid front, both tyres no-lag:
//! `phi, delta, v_y, r, phidot, deltadot`). `A_{-1}` makes the model singular at `v = 0`
//! (the tyre forces become the no-slip constraint of the Whipple model there): it is
//! defined for `v >= NO_LAG_MIN_SPEED` only.
//!
//! The normal loads enter as one input `fz = [Fz_r, Fz_f]` of [`load_law`], which is
//! linear in them, so a speed-dependent load `Fz(v) = Fz0 + v^2 Fz2` is the sum of two
//! calls (the `v^2` part then shifts every power of `v` of the law up by two).

use nalgebra::DMatrix;

use super::{Extended, LoadSplit, FY, MX, MZ, N_LOADS, T_BETA, T_DELTA};
use crate::error::{BikestabError, Result};
use crate::extended_generated::Mechanics;
use crate::params::{Bicycle, Compliance, Tyre};

/// The lag of one tyre's force and moment.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Lag {
    /// First-order relaxation of slip and camber (`sigma_alpha`, `sigma_gamma`): the
    /// states `alpha_t`, `gamma_t` (Doria & Roa 2017).
    #[default]
    Relaxation,
    /// No lag: the forces follow the slip `alpha = -s / v` and camber `gamma = G q`
    /// instantly; the tyre has no states and its relaxation lengths are not used.
    None,
}

impl Lag {
    /// The names of the choices, as the Python layer spells them.
    pub const NAMES: [&'static str; 2] = ["relaxation", "none"];

    /// The lag called `name` (`relaxation` or `none`).
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "relaxation" => Some(Self::Relaxation),
            "none" => Some(Self::None),
            _ => None,
        }
    }

    /// The name of this choice.
    pub fn name(self) -> &'static str {
        match self {
            Self::Relaxation => "relaxation",
            Self::None => "none",
        }
    }
}

/// Smallest speed [m/s] of a model with a no-lag tyre: 0.1 m/s.
///
/// The no-lag slip angle `-s / v` puts `1 / v` in the state matrix; its fast tyre-damped
/// roots grow like `-C_alpha Fz / (m v)` (about -1300 1/s for the benchmark bicycle at
/// 0.1 m/s), and at `v = 0` the model degenerates into the no-slip constraint. A steady
/// slip angle at walking pace below 0.1 m/s is no tyre model anyway (the tyre has not
/// rolled a relaxation length in the time of a motion), so the range stops there; every
/// face refuses lower speeds, and negative ones, with an error naming this bound.
pub const NO_LAG_MIN_SPEED: f64 = 0.1;

/// The layout of the states of a model with lags `lags = [rear, front]`.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Layout {
    /// Generalized coordinates kept (indices into the generated q).
    pub qi: Vec<usize>,
    /// Speeds kept (indices into the generated u).
    pub ui: Vec<usize>,
    /// State index of `alpha_t` (None for a no-lag tyre).
    pub alpha: [Option<usize>; 2],
    /// State index of `gamma_t` (None for a no-lag tyre).
    pub gamma: [Option<usize>; 2],
    /// Number of states.
    pub n: usize,
}

impl Layout {
    pub(super) fn new(rigid: bool, lags: [Lag; 2]) -> Self {
        let qi: Vec<usize> = if rigid { vec![0, 1] } else { vec![0, 1, 2] };
        let ui: Vec<usize> = if rigid {
            vec![0, 1, 2, 3]
        } else {
            vec![0, 1, 2, 3, 4]
        };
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

    /// State names in state order: those of [`super::STATE_NAMES`] that this layout keeps.
    pub(super) fn names(&self) -> Vec<&'static str> {
        let mut names: Vec<&'static str> = Vec::with_capacity(self.n);
        let q = ["phi", "delta", "beta"];
        let u = ["v_y", "r", "phidot", "deltadot", "betadot"];
        names.extend(self.qi.iter().map(|&i| q[i]));
        names.extend(self.ui.iter().map(|&i| u[i]));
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
pub(super) fn slip_rows(mech: &Mechanics, lay: &Layout, t: usize) -> (Vec<f64>, Vec<f64>) {
    let (mut inv, mut zero) = (vec![0.0; lay.n], vec![0.0; lay.n]);
    let nq = lay.qi.len();
    match lay.alpha[t] {
        Some(i) => zero[i] = 1.0,
        None => {
            for (k, &u) in lay.ui.iter().enumerate() {
                inv[nq + k] = -mech.s0[t * 5 + u];
                zero[nq + k] = -mech.s1[t * 5 + u];
            }
            for (j, &q) in lay.qi.iter().enumerate() {
                inv[j] = -mech.q0[t * 3 + q];
                zero[j] = -mech.q1[t * 3 + q];
            }
        }
    }
    (inv, zero)
}

/// The load law `f = (L_{-1} / v + L_0) x` (8 x n each) of the tyres, steering damper and
/// twist joint, for the normal loads `fz = [Fz_r, Fz_f]` \[N\]: linear in `fz`, so a law
/// whose loads change with speed is a sum of such laws (see the module documentation).
pub(super) fn load_law(
    mech: &Mechanics,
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
        let camber = |j: usize| mech.camber[t * 3 + lay.qi[j]];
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

/// The extended model with lags `lags = [rear, front]` (the general closure: any lag of
/// either tyre; [`Extended::new`] keeps its own closure for two relaxed tyres, so its
/// results stay bit-identical, and this one agrees with it to rounding there).
#[allow(clippy::too_many_arguments)]
pub(super) fn assemble(
    bike: &Bicycle,
    mech: &Mechanics,
    front: &Tyre,
    rear: &Tyre,
    lags: [Lag; 2],
    compliance: Option<&Compliance>,
    c_delta: f64,
) -> Result<Extended> {
    let rigid = compliance.is_none();
    let lay = Layout::new(rigid, lags);
    let (qi, ui, n) = (&lay.qi, &lay.ui, lay.n);
    let (nq, nu) = (qi.len(), ui.len());
    let at = |m: &[f64], cols: usize, i: usize, j: usize| m[i * cols + j];
    let mass = DMatrix::from_fn(nu, nu, |i, j| at(&mech.m, 5, ui[i], ui[j]));
    let minv = mass
        .clone()
        .cholesky()
        .map(|ch| ch.inverse())
        .ok_or_else(|| {
            BikestabError::Numerical("mechanical mass matrix is not positive definite".into())
        })?;
    let g = bike.g;
    let gravity = DMatrix::from_fn(nq, nq, |i, j| g * at(&mech.k0, 3, ui[2 + i], qi[j]));
    let (fz_r, fz_f) = bike.static_loads();
    let (linv, l0) = load_law(mech, &lay, [rear, front], [fz_r, fz_f], compliance, c_delta);
    let bred = DMatrix::from_fn(nu, N_LOADS, |i, j| at(&mech.b, N_LOADS, ui[i], j));
    let minv_b = &minv * bred;
    let (rows_inv, rows0) = (&minv_b * &linv, &minv_b * &l0);
    let mut bl = DMatrix::<f64>::zeros(n, N_LOADS);
    bl.rows_mut(nq, nu).copy_from(&minv_b);

    let mut am1 = DMatrix::<f64>::zeros(n, n);
    let mut a0m = DMatrix::<f64>::zeros(n, n);
    let mut a1 = DMatrix::<f64>::zeros(n, n);
    let mut a2 = DMatrix::<f64>::zeros(n, n);
    for j in 0..nq {
        a0m[(j, nq + 2 + j)] = 1.0;
    }
    for i in 0..nu {
        for k in 0..nu {
            let s1: f64 = (0..nu)
                .map(|l| minv[(i, l)] * at(&mech.c1, 5, ui[l], ui[k]))
                .sum();
            a1[(nq + i, nq + k)] = -s1;
        }
        for (j, &q) in qi.iter().enumerate() {
            let s0: f64 = (0..nu)
                .map(|l| minv[(i, l)] * g * at(&mech.k0, 3, ui[l], q))
                .sum();
            let s2: f64 = (0..nu)
                .map(|l| minv[(i, l)] * at(&mech.k2, 3, ui[l], q))
                .sum();
            a0m[(nq + i, j)] = -s0;
            a2[(nq + i, j)] = -s2;
        }
        for j in 0..n {
            am1[(nq + i, j)] = rows_inv[(i, j)];
        }
    }
    // relaxation rows of the relaxed tyres (as in `Extended::new`)
    for t in 0..2 {
        let (Some(ra), Some(rg)) = (lay.alpha[t], lay.gamma[t]) else {
            continue;
        };
        let tyre = [rear, front][t];
        let (sa, sg) = (tyre.sigma_alpha, tyre.sigma_gamma);
        for (k, &u) in ui.iter().enumerate() {
            a0m[(ra, nq + k)] = -at(&mech.s0, 5, t, u) / sa;
            a1[(ra, nq + k)] = -at(&mech.s1, 5, t, u) / sa;
        }
        for (j, &q) in qi.iter().enumerate() {
            a0m[(ra, j)] = -at(&mech.q0, 3, t, q) / sa;
            a1[(ra, j)] = -at(&mech.q1, 3, t, q) / sa;
            a1[(rg, j)] = at(&mech.camber, 3, t, q) / sg;
        }
        a1[(ra, ra)] = -1.0 / sa;
        a1[(rg, rg)] = -1.0 / sg;
    }
    let mut a0 = a0m.clone();
    for i in 0..nu {
        for j in 0..n {
            a0[(nq + i, j)] += rows0[(i, j)];
        }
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
            lx: row_major(&l0),
            lx_inv: any_none.then(|| row_major(&linv)),
            fz: [fz_r, fz_f],
            slip: [slips[0].1.clone(), slips[1].1.clone()],
            slip_inv: any_none.then(|| [slips[0].0.clone(), slips[1].0.clone()]),
            fz2: [0.0; 2],
        },
        aero: None,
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

#[cfg(test)]
mod tests;
