//! The extended model: tyre slip with relaxation and front-frame twist compliance.
//!
//! Same four bodies as the Whipple-Carvallo benchmark (Meijaard, Papadopoulos, Ruina &
//! Schwab 2007, doi:10.1098/rspa.2007.1857), hands off, constant forward speed `v`; tyre
//! and compliance model of Doria & Roa (2017), doi:10.1080/00423114.2017.1403032.
//! The lateral no-slip constraints are replaced by linear tyres with relaxation; the
//! lateral velocity `v_y` of the rear contact point and the yaw rate `r` become
//! independent speeds; a twist joint (angle `beta`, spring `k_beta`, damper `c_beta`)
//! lets the front wheel rotate relative to the front frame about an axis in the plane of
//! symmetry, perpendicular to the steer axis, `h_beta` above the front wheel centre.
//!
//! The mechanics were derived symbolically (Kane's method, `tools/derive_extended.py`,
//! which documents every axis and sign) and generated as `extended_generated.rs`:
//!
//! ```text
//! M du/dt + v C1 u + (g K0 + v^2 K2) q = B f,        dq/dt = [phidot, deltadot, betadot]
//! u = [v_y, r, phidot, deltadot, betadot],  q = [phi, delta, beta],
//! f = [Fy_r, Fy_f, Mz_r, Mz_f, Mx_r, Mx_f, T_delta, T_beta],
//! s = (S0 + v S1) u + (Q0 + v Q1) q   (lateral sliding velocities, rear and front),
//! gamma = G q                          (camber angles, rear and front).
//! ```
//!
//! Here the tyre law and relaxation are closed around it (per tyre, static load `Fz`):
//!
//! ```text
//! Fy = Fz (C_alpha a' + C_gamma g'),  Mz = Fz (-C_Malpha a' + C_Mgamma g'),  Mx = -Fz C_Mx gamma,
//! d(a')/dt = -s / sigma_alpha - (v / sigma_alpha) a',   d(g')/dt = (v / sigma_gamma) (gamma - g'),
//! T_delta = -c_delta deltadot,   T_beta = -k_beta beta - c_beta betadot,
//! ```
//!
//! giving `dx/dt = A(v) x` with `A(v) = A0 + v A1 + v^2 A2`, state
//! `x = [phi, delta, beta, v_y, r, phidot, deltadot, betadot, alpha_r, alpha_f, gamma_r,
//! gamma_f]` (without `beta`, `betadot` for a rigid front frame). The polynomial
//! coefficients are computed once per parameter set, so a new speed costs one assembly.
//!
//! Either tyre may instead be a no-lag (quasi-static) tyre ([`Lag::None`], built by
//! [`Extended::with_lags`]; the closure is in the `nolag` submodule): its slip and camber
//! states are eliminated, `alpha = -s / v` and `gamma = G q`, and the state matrix gains a
//! term `A_{-1} / v` (defined for `v >=` [`NO_LAG_MIN_SPEED`]).
//! Optional aerodynamics ([`aero`], [`Extended::with_aero`]: drag of body and windshield,
//! lift, pitching moment, drive thrust; `tools/derive_aero.py`) add `v C1a u + v^2 K2a q`
//! to the mechanics and make the normal loads `Fz0 + v^2 Fz2`, so `A1` and `A2` change.

use nalgebra::DMatrix;

use crate::error::{BikestabError, Result};
use crate::extended_generated::{mechanics, Mechanics};
use crate::model::StateSpace;
use crate::params::{Bicycle, Compliance, Tyre};

mod nolag;
pub use nolag::{Lag, NO_LAG_MIN_SPEED};
pub mod aero;
use aero::Aero;

/// SHA-256 of `tools/derive_extended.py`, the derivation that generated the mechanics.
pub use crate::extended_generated::SCRIPT_SHA256 as DERIVATION_SHA256;

/// State names of the compliant model (12 states), in state order.
pub const STATE_NAMES: [&str; 12] = [
    "phi", "delta", "beta", "v_y", "r", "phidot", "deltadot", "betadot", "alpha_r", "alpha_f",
    "gamma_r", "gamma_f",
];

/// State names of the rigid-front model (10 states), in state order.
pub const STATE_NAMES_RIGID: [&str; 10] = [
    "phi", "delta", "v_y", "r", "phidot", "deltadot", "alpha_r", "alpha_f", "gamma_r", "gamma_f",
];

/// Number of load inputs of the generated mechanics.
const N_LOADS: usize = 8;
const FY: usize = 0; // + tyre (0 rear, 1 front)
const MZ: usize = 2;
const MX: usize = 4;
const T_DELTA: usize = 6;
const T_BETA: usize = 7;

/// The extended model's state matrix as a polynomial in speed.
///
/// `dx/dt = A(v) x`, `A(v) = A0 + v A1 + v^2 A2` (see the module documentation for the
/// equations and the state order).
#[derive(Debug, Clone, PartialEq)]
pub struct Extended {
    n: usize,
    rigid: bool,
    a0: Vec<f64>,
    a1: Vec<f64>,
    a2: Vec<f64>,
    /// `A_{-1}` of a model with a no-lag tyre (None: both tyres relaxed).
    a_inv: Option<Vec<f64>>,
    /// State names in state order.
    names: Vec<&'static str>,
    /// `[rear, front]` lag of each tyre.
    lags: [Lag; 2],
    mass: DMatrix<f64>,
    gravity: DMatrix<f64>,
    /// `M^-1` on the speeds, for generalized-force inputs.
    minv: DMatrix<f64>,
    /// The mechanics without tyre, damper and twist loads (see [`LoadSplit`]).
    split: LoadSplit,
    /// The aerodynamics, if any ([`Extended::with_aero`]).
    aero: Option<Aero>,
}

/// The state matrix split into mechanics and loads: `A(v) = A_m(v) + Bl Lx`.
///
/// `A_m(v) = Am0 + v A1 + v^2 A2` is the state matrix with every load
/// `f = [Fy_r, Fy_f, Mz_r, Mz_f, Mx_r, Mx_f, T_delta, T_beta]` removed (only `Am0` differs
/// from `A0`, the loads do not depend on `v`); `Bl = [0; M^-1 B; 0]` (n x 8) enters the
/// loads into the speed equations; `Lx` (8 x n) is the linear load law of the module
/// documentation, `f = Lx x`. A saturating tyre replaces the `Fy` and `Mz` rows of `Lx x`
/// by nonlinear functions of the same normalised quantities (see `crate::sim`).
/// With aerodynamics ([`Extended::with_aero`]) `Lx` and `fz` are those of the static
/// loads (v = 0) and `A2` holds the load transfer `Bl Lx2` besides the mechanics: at speed
/// `v` the tyre rows of the load law are `Lx (fz + v^2 fz2) / fz`.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadSplit {
    /// Number of states n.
    pub n: usize,
    /// `Am0`, the speed-independent part of the load-free state matrix (row-major n x n).
    pub a0_mechanics: Vec<f64>,
    /// `Bl` (row-major n x 8).
    pub bl: Vec<f64>,
    /// `Lx` (row-major 8 x n).
    pub lx: Vec<f64>,
    /// Static vertical loads `[Fz_r, Fz_f]` \[N\] that normalise the tyre law.
    pub fz: [f64; 2],
    /// The `1/v` part `L_{-1}` of the load law `f = (L_{-1} / v + Lx) x` (8 x n), present
    /// when a tyre has no lag (its slip angle is `-s / v`); None otherwise.
    pub lx_inv: Option<Vec<f64>>,
    /// `[rear, front]` rows (length n) of the slip angle, `alpha_t = (slip_inv_t / v +
    /// slip_t) x`: the unit row of the state `alpha_t` for a relaxed tyre (the transient
    /// slip `a'`), `-[S1, Q1]` for a no-lag tyre. Used by the cubic tyre law.
    pub slip: [Vec<f64>; 2],
    /// The `1/v` parts of the slip rows (`-[S0, Q0]` for a no-lag tyre, zero for a
    /// relaxed one); None when both tyres are relaxed.
    pub slip_inv: Option<[Vec<f64>; 2]>,
    /// `Fz2` of the steady normal loads `fz + v^2 fz2` \[N s^2/m^2\] (aerodynamic load
    /// transfer, [`Extended::with_aero`]; zero without aerodynamics).
    pub fz2: [f64; 2],
}

impl LoadSplit {
    /// Number of loads (8), in the order of [`LOAD_NAMES`].
    pub const N_LOADS: usize = N_LOADS;
}

/// Names of the loads of [`LoadSplit`], in order.
pub const LOAD_NAMES: [&str; N_LOADS] = [
    "Fy_r", "Fy_f", "Mz_r", "Mz_f", "Mx_r", "Mx_f", "T_delta", "T_beta",
];

/// Validate the inputs of the extended model in the order its errors name them: the
/// bicycle, the front and rear tyre (errors prefixed `front tyre` / `rear tyre`), the
/// compliance and the steering damper (`c_delta >= 0`, finite).
fn validate_inputs(
    bike: &Bicycle,
    front: &Tyre,
    rear: &Tyre,
    compliance: Option<&Compliance>,
    c_delta: f64,
) -> Result<()> {
    bike.validate()?;
    front.validate().map_err(|e| e.prefixed("front tyre"))?;
    rear.validate().map_err(|e| e.prefixed("rear tyre"))?;
    if let Some(k) = compliance {
        k.validate()?;
    }
    if !(c_delta.is_finite() && c_delta >= 0.0) {
        return Err(BikestabError::invalid(
            "c_delta",
            c_delta,
            "steering damping must be a finite number >= 0",
        ));
    }
    Ok(())
}

impl Extended {
    /// Build the model for a bicycle, front and rear tyres, an optional front-frame
    /// compliance (`None`: rigid front frame, 10 states) and a steering damper
    /// `c_delta` [N m s/rad] (`T_delta = -c_delta deltadot`, `c_delta >= 0`).
    ///
    /// All inputs are validated first; errors name the offending field (tyre fields are
    /// prefixed `front tyre` / `rear tyre`).
    pub fn new(
        bike: &Bicycle,
        front: &Tyre,
        rear: &Tyre,
        compliance: Option<&Compliance>,
        c_delta: f64,
    ) -> Result<Self> {
        validate_inputs(bike, front, rear, compliance, c_delta)?;
        let h_beta = compliance.map_or(0.0, |k| k.h_beta);
        let mech = mechanics(bike, h_beta);
        Self::assemble(bike, &mech, front, rear, compliance, c_delta)
    }

    /// As [`Extended::new`], with the lag of each tyre chosen: `lags = [rear, front]`.
    ///
    /// Both [`Lag::Relaxation`]: exactly [`Extended::new`] (the same closure, the same
    /// bits). A [`Lag::None`] tyre has no slip and camber states (its relaxation lengths
    /// are not used and not validated) and the model a `1/v` term (see the `nolag`
    /// module): with a rigid front and both tyres no-lag the states are `phi, delta, v_y,
    /// r, phidot, deltadot`.
    pub fn with_lags(
        bike: &Bicycle,
        front: &Tyre,
        rear: &Tyre,
        compliance: Option<&Compliance>,
        c_delta: f64,
        lags: [Lag; 2],
    ) -> Result<Self> {
        if lags == [Lag::Relaxation; 2] {
            return Self::new(bike, front, rear, compliance, c_delta);
        }
        // A no-lag tyre's relaxation lengths are not part of it: validated as 1 m.
        let checked = |t: &Tyre, lag: Lag| match lag {
            Lag::Relaxation => *t,
            Lag::None => Tyre {
                sigma_alpha: 1.0,
                sigma_gamma: 1.0,
                ..*t
            },
        };
        validate_inputs(
            bike,
            &checked(front, lags[1]),
            &checked(rear, lags[0]),
            compliance,
            c_delta,
        )?;
        let h_beta = compliance.map_or(0.0, |k| k.h_beta);
        let mech = mechanics(bike, h_beta);
        nolag::assemble(bike, &mech, front, rear, lags, compliance, c_delta)
    }

    /// `[rear, front]` lag of the tyres.
    pub fn lags(&self) -> [Lag; 2] {
        self.lags
    }

    /// `A_{-1}` (row-major) when a tyre has no lag, None otherwise.
    pub fn inverse_term(&self) -> Option<&[f64]> {
        self.a_inv.as_deref()
    }

    /// The smallest speed [m/s] of the model: [`NO_LAG_MIN_SPEED`] with a no-lag tyre,
    /// None (any finite speed) with two relaxed tyres.
    pub fn speed_floor(&self) -> Option<f64> {
        self.a_inv.as_ref().map(|_| NO_LAG_MIN_SPEED)
    }

    /// As [`Extended::new`], with aerodynamics and load transfer ([`aero`]): `None` gives
    /// exactly [`Extended::new`]'s model. With `Some`, `A1` gains `-M^-1 C1a`, `A2` gains
    /// `-M^-1 K2a` and the load transfer `Bl Lx2` (`A0` is unchanged), valid for
    /// `0 < v <` [`Extended::speed_limit`].
    pub fn with_aero(
        bike: &Bicycle,
        front: &Tyre,
        rear: &Tyre,
        compliance: Option<&Compliance>,
        c_delta: f64,
        aero: Option<&Aero>,
    ) -> Result<Self> {
        Self::with_lags_and_aero(
            bike,
            front,
            rear,
            compliance,
            c_delta,
            [Lag::Relaxation; 2],
            aero,
        )
    }

    /// The extended model with both options: the lag of each tyre (`lags = [rear, front]`,
    /// [`Extended::with_lags`]) and aerodynamics with load transfer (`aero`,
    /// [`Extended::with_aero`]). `[Lag::Relaxation; 2]` and `None` give exactly
    /// [`Extended::new`]'s model. With a no-lag tyre the load transfer also scales its
    /// `1/v` load law, `Fz2 v^2 L_{-1} / v`, which adds to `A1`.
    pub fn with_lags_and_aero(
        bike: &Bicycle,
        front: &Tyre,
        rear: &Tyre,
        compliance: Option<&Compliance>,
        c_delta: f64,
        lags: [Lag; 2],
        aero: Option<&Aero>,
    ) -> Result<Self> {
        if let Some(a) = aero {
            a.validate()?;
        }
        let mut model = Self::with_lags(bike, front, rear, compliance, c_delta, lags)?;
        if let Some(a) = aero {
            let h_beta = compliance.map_or(0.0, |k| k.h_beta);
            aero::apply(&mut model, bike, h_beta, a);
        }
        Ok(model)
    }

    /// The aerodynamics of the model, if any.
    pub fn aero(&self) -> Option<&Aero> {
        self.aero.as_ref()
    }

    /// The speed \[m/s\] at which a normal load reaches zero through the aerodynamic load
    /// transfer ([`Aero::speed_limit`]); infinity without aerodynamics.
    pub fn speed_limit(&self) -> f64 {
        aero::speed_limit(self.split.fz, self.split.fz2)
    }

    /// The steady normal loads `[Fz_r, Fz_f]` \[N\] at speed `v`, `Fz0 + v^2 Fz2` (the
    /// static loads without aerodynamics); an error naming the speed when one is <= 0.
    pub fn normal_loads(&self, v: f64) -> Result<[f64; 2]> {
        aero::normal_loads(self.split.fz, self.split.fz2, v)
    }

    fn assemble(
        bike: &Bicycle,
        mech: &Mechanics,
        front: &Tyre,
        rear: &Tyre,
        compliance: Option<&Compliance>,
        c_delta: f64,
    ) -> Result<Self> {
        let rigid = compliance.is_none();
        // indices into the generated q (3) and u (5)
        let qi: &[usize] = if rigid { &[0, 1] } else { &[0, 1, 2] };
        let ui: &[usize] = if rigid {
            &[0, 1, 2, 3]
        } else {
            &[0, 1, 2, 3, 4]
        };
        let (nq, nu) = (qi.len(), ui.len());
        let n = nq + nu + 4;
        let ia = nq + nu; // alpha_r, alpha_f, gamma_r, gamma_f follow
        let at = |m: &[f64], cols: usize, i: usize, j: usize| m[i * cols + j];

        let mass = DMatrix::from_fn(nu, nu, |i, j| at(&mech.m, 5, ui[i], ui[j]));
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
        // gravity stiffness g K0 on the rows (phidot, deltadot[, betadot]) = u indices 2..
        let gravity = DMatrix::from_fn(nq, nq, |i, j| g * at(&mech.k0, 3, ui[2 + i], qi[j]));

        // loads as linear functions of the state: f = L x
        let (fz_r, fz_f) = bike.static_loads();
        let mut lx = DMatrix::<f64>::zeros(N_LOADS, n);
        for (t, (tyre, fz)) in [(rear, fz_r), (front, fz_f)].into_iter().enumerate() {
            lx[(FY + t, ia + t)] = fz * tyre.C_alpha;
            lx[(FY + t, ia + 2 + t)] = fz * tyre.C_gamma;
            lx[(MZ + t, ia + t)] = -fz * tyre.C_Malpha;
            lx[(MZ + t, ia + 2 + t)] = fz * tyre.C_Mgamma;
            for (j, &q) in qi.iter().enumerate() {
                lx[(MX + t, j)] = -fz * tyre.C_Mx * at(&mech.camber, 3, t, q);
            }
        }
        lx[(T_DELTA, nq + 3)] = -c_delta;
        if let Some(k) = compliance {
            lx[(T_BETA, 2)] = -k.k_beta;
            lx[(T_BETA, nq + 4)] = -k.c_beta;
        }
        let bred = DMatrix::from_fn(nu, N_LOADS, |i, j| at(&mech.b, N_LOADS, ui[i], j));
        let minv_b = &minv * bred; // nu x 8
        let load_rows = &minv_b * &lx; // nu x n
        let mut bl = DMatrix::<f64>::zeros(n, N_LOADS);
        bl.rows_mut(nq, nu).copy_from(&minv_b);

        let mut a0 = DMatrix::<f64>::zeros(n, n);
        let mut a1 = DMatrix::<f64>::zeros(n, n);
        let mut a2 = DMatrix::<f64>::zeros(n, n);
        // the same without loads: only the v^0 coefficient differs
        let mut a0m = DMatrix::<f64>::zeros(n, n);
        // kinematics: dq/dt = (phidot, deltadot[, betadot]) = u[2..]
        for j in 0..nq {
            a0[(j, nq + 2 + j)] = 1.0;
            a0m[(j, nq + 2 + j)] = 1.0;
        }
        // mechanics: du/dt = Minv (B L x - v C1 u - (g K0 + v^2 K2) q)
        for i in 0..nu {
            for j in 0..n {
                a0[(nq + i, j)] = load_rows[(i, j)];
            }
            for k in 0..nu {
                let mut s1 = 0.0;
                for l in 0..nu {
                    s1 += minv[(i, l)] * at(&mech.c1, 5, ui[l], ui[k]);
                }
                a1[(nq + i, nq + k)] -= s1;
            }
            for (j, &q) in qi.iter().enumerate() {
                let (mut s0, mut s2) = (0.0, 0.0);
                for l in 0..nu {
                    s0 += minv[(i, l)] * g * at(&mech.k0, 3, ui[l], q);
                    s2 += minv[(i, l)] * at(&mech.k2, 3, ui[l], q);
                }
                a0[(nq + i, j)] -= s0;
                a0m[(nq + i, j)] -= s0;
                a2[(nq + i, j)] -= s2;
            }
        }
        // relaxation of slip and camber, rows alpha_t, gamma_t
        for (t, tyre) in [rear, front].into_iter().enumerate() {
            let (sa, sg) = (tyre.sigma_alpha, tyre.sigma_gamma);
            let ra = ia + t;
            let rg = ia + 2 + t;
            for (k, &u) in ui.iter().enumerate() {
                a0m[(ra, nq + k)] = -at(&mech.s0, 5, t, u) / sa;
                a0[(ra, nq + k)] = -at(&mech.s0, 5, t, u) / sa;
                a1[(ra, nq + k)] = -at(&mech.s1, 5, t, u) / sa;
            }
            for (j, &q) in qi.iter().enumerate() {
                a0[(ra, j)] = -at(&mech.q0, 3, t, q) / sa;
                a0m[(ra, j)] = -at(&mech.q0, 3, t, q) / sa;
                a1[(ra, j)] = -at(&mech.q1, 3, t, q) / sa;
                a1[(rg, j)] = at(&mech.camber, 3, t, q) / sg;
            }
            a1[(ra, ra)] = -1.0 / sa;
            a1[(rg, rg)] = -1.0 / sg;
        }
        let row_major = |m: &DMatrix<f64>| m.transpose().as_slice().to_vec();
        let out = Self {
            n,
            rigid,
            a0: row_major(&a0),
            a1: row_major(&a1),
            a2: row_major(&a2),
            mass,
            gravity,
            minv,
            a_inv: None,
            names: if rigid {
                STATE_NAMES_RIGID.to_vec()
            } else {
                STATE_NAMES.to_vec()
            },
            lags: [Lag::Relaxation; 2],
            split: LoadSplit {
                n,
                a0_mechanics: row_major(&a0m),
                bl: row_major(&bl),
                lx: row_major(&lx),
                fz: [fz_r, fz_f],
                lx_inv: None,
                slip: std::array::from_fn(|t| {
                    let mut row = vec![0.0; n];
                    row[ia + t] = 1.0;
                    row
                }),
                slip_inv: None,
                fz2: [0.0; 2],
            },
            aero: None,
        };
        if out
            .a0
            .iter()
            .chain(&out.a1)
            .chain(&out.a2)
            .all(|x| x.is_finite())
        {
            Ok(out)
        } else {
            Err(BikestabError::Numerical(
                "state matrix has non-finite entries".to_string(),
            ))
        }
    }

    /// Number of states: 12, or 10 with a rigid front frame (two fewer per no-lag tyre).
    pub fn n_states(&self) -> usize {
        self.n
    }

    /// Whether the front frame is rigid (no twist coordinate).
    pub fn is_rigid_front(&self) -> bool {
        self.rigid
    }

    /// State names in state order ([`STATE_NAMES`] or [`STATE_NAMES_RIGID`], without the
    /// `alpha_t`, `gamma_t` of a no-lag tyre).
    pub fn state_names(&self) -> &[&'static str] {
        &self.names
    }

    /// Write `A(v) = A0 + v A1 + v^2 A2` (`+ A_{-1} / v` with a no-lag tyre) row-major
    /// into `out` without allocating.
    ///
    /// `out` should hold `n_states()^2` values; only that many are written (a shorter
    /// slice receives the leading entries). Use [`Extended::try_state_matrix_into`] to
    /// have the length checked.
    pub fn state_matrix_into(&self, v: f64, out: &mut [f64]) {
        for (o, ((a0, a1), a2)) in out
            .iter_mut()
            .zip(self.a0.iter().zip(&self.a1).zip(&self.a2))
        {
            *o = a0 + v * (a1 + v * a2);
        }
        if let Some(am1) = &self.a_inv {
            for (o, x) in out.iter_mut().zip(am1) {
                *o += x / v;
            }
        }
    }

    /// As [`Extended::state_matrix_into`], but returns [`BikestabError::Shape`] unless
    /// `out.len() == n_states()^2`.
    pub fn try_state_matrix_into(&self, v: f64, out: &mut [f64]) -> Result<()> {
        if out.len() != self.n * self.n {
            return Err(BikestabError::Shape(format!(
                "state matrix needs {} values ({} x {}), got {}",
                self.n * self.n,
                self.n,
                self.n,
                out.len()
            )));
        }
        self.state_matrix_into(v, out);
        Ok(())
    }

    /// The state matrix `A(v) = A0 + v A1 + v^2 A2` of `dx/dt = A(v) x`.
    pub fn state_matrix(&self, v: f64) -> DMatrix<f64> {
        let mut buf = vec![0.0; self.n * self.n];
        self.state_matrix_into(v, &mut buf);
        DMatrix::from_row_slice(self.n, self.n, &buf)
    }

    /// The coefficients `(A0, A1, A2)` of `A(v) = A0 + v A1 + v^2 A2`, row-major.
    ///
    /// `A2` is zero for this model without aerodynamics (the mechanics have no `v^2`
    /// stiffness once `v_y` and `r` are speeds); it is kept so that every model has the
    /// same polynomial form. With aerodynamics it holds the drag stiffness and the load
    /// transfer ([`Extended::with_aero`]).
    pub fn polynomial(&self) -> (&[f64], &[f64], &[f64]) {
        (&self.a0, &self.a1, &self.a2)
    }

    /// The state matrix split into mechanics and loads, `A(v) = A_m(v) + Bl Lx`
    /// (see [`LoadSplit`]); `A1` and `A2` are those of [`Extended::polynomial`].
    pub fn load_split(&self) -> &LoadSplit {
        &self.split
    }

    /// The mechanical generalized mass matrix `M` of `M du/dt + ... = B f`, on the speeds
    /// `u = [v_y, r, phidot, deltadot, betadot]` (without `betadot` for a rigid front).
    pub fn mass_matrix(&self) -> DMatrix<f64> {
        self.mass.clone()
    }

    /// The gravity stiffness `g K0` on `q = [phi, delta, beta]` (without `beta` for a
    /// rigid front): the `q`-block of `(g K0) q` in the roll, steer and twist equations
    /// (the `v_y` and `r` equations have no gravity stiffness).
    pub fn gravity_stiffness(&self) -> DMatrix<f64> {
        self.gravity.clone()
    }
}

impl Extended {
    /// Number of generalized coordinates (`phi, delta[, beta]`).
    fn nq(&self) -> usize {
        if self.rigid {
            2
        } else {
            3
        }
    }

    /// State-matrix column of a generalized force `Q` on the speeds
    /// `u = [v_y, r, phidot, deltadot(, betadot)]`: `[0; M^-1 Q; 0]`.
    fn force_column(&self, q: &[f64]) -> Vec<f64> {
        let (nq, nu) = (self.nq(), self.minv.nrows());
        let mut col = vec![0.0; self.n];
        for i in 0..nu {
            col[nq + i] = (0..nu)
                .map(|l| self.minv[(i, l)] * q.get(l).copied().unwrap_or(0.0))
                .sum();
        }
        col
    }

    /// Input column of a lateral force `F` \[N\] (positive to the right, along the yaw
    /// frame's y axis) applied to the rear frame at `(x, z)` \[m\] (e.g. the saddle). Its
    /// generalized force on `[v_y, r, phidot, ...]` is `F [1, x, -z, 0, 0]`: the zeroth-order
    /// partial velocities of that point of the rear frame (the yaw rate moves it `x` per
    /// rad/s to the right, the roll rate about the rear contact line `-z`).
    pub fn lateral_force_input(&self, x: f64, z: f64) -> Vec<f64> {
        self.force_column(&[1.0, x, -z])
    }

    /// The model as a [`StateSpace`] with inputs `Tphi` (roll torque on the rear frame,
    /// generalized force on `phidot`) and `Tdelta` (steer torque between front and rear
    /// frame, generalized force on `deltadot`), both in N m, like the benchmark's.
    pub fn state_space(&self) -> StateSpace {
        let tphi = self.force_column(&[0.0, 0.0, 1.0]);
        let tdelta = self.force_column(&[0.0, 0.0, 0.0, 1.0]);
        let b = (0..self.n).flat_map(|i| [tphi[i], tdelta[i]]).collect();
        StateSpace {
            n: self.n,
            state_names: self.state_names().to_vec(),
            input_names: vec!["Tphi", "Tdelta"],
            a: [self.a0.clone(), self.a1.clone(), self.a2.clone()],
            b,
            inverse: self.a_inv.as_ref().map(|a| crate::model::InverseSpeed {
                a: a.clone(),
                v_min: NO_LAG_MIN_SPEED,
            }),
        }
    }
}

#[cfg(test)]
mod tests;
