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
//! [`Extended::with_lags`]; the `nolag` submodule): its slip and camber
//! states are eliminated, `alpha = -s / v` and `gamma = G q`, and the state matrix gains a
//! term `A_{-1} / v` (defined for `v >=` [`NO_LAG_MIN_SPEED`]).
//! Optional aerodynamics ([`aero`], [`Extended::with_aero`]: drag of body and windshield,
//! lift, pitching moment, drive thrust; `tools/derive_aero.py`) add `v C1a u + v^2 K2a q`
//! to the mechanics and make the normal loads `Fz0 + v^2 Fz2`, so `A1` and `A2` change.
//! The rider may lean relative to the rear frame ([`rider`], [`ExtendedOptions::rider`];
//! `tools/derive_rider.py`): the state gains `phi_rider` and `phi_riderdot`.
//! Every option goes through one closure (the `closure` submodule, [`Extended::with_options`]).

use nalgebra::DMatrix;

use crate::error::{BikestabError, Result};
use crate::extended_generated::mechanics;
use crate::model::StateSpace;
use crate::params::{Bicycle, Compliance, Tyre};
use crate::rider_generated::rider_mechanics;

mod closure;
mod derivatives;
mod nolag;
pub use nolag::{Lag, NO_LAG_MIN_SPEED};
pub mod aero;
use aero::Aero;
pub mod rider;
use closure::{Layout, Mech};
use rider::RiderLean;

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
    /// The rider's lean hinge, if any ([`ExtendedOptions::rider`]).
    rider: Option<RiderLean>,
    /// The coordinates, speeds and tyre states kept.
    layout: Layout,
}

/// The options of the extended model beyond the bicycle, tyres, compliance and damper:
/// the lag of each tyre, aerodynamics with load transfer and the rider's lean hinge.
/// `ExtendedOptions::default()` (two relaxed tyres, no aerodynamics, a rigid rider) is
/// [`Extended::new`]'s model.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ExtendedOptions {
    /// `[rear, front]` lag of the tyres ([`Extended::with_lags`]).
    pub lags: [Lag; 2],
    /// Aerodynamics and load transfer ([`Extended::with_aero`]).
    pub aero: Option<Aero>,
    /// The rider's lean relative to the rear frame ([`rider`]); None: a rigid rider.
    pub rider: Option<RiderLean>,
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
        Self::with_options(
            bike,
            front,
            rear,
            compliance,
            c_delta,
            &ExtendedOptions::default(),
        )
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
        let options = ExtendedOptions {
            lags,
            ..ExtendedOptions::default()
        };
        Self::with_options(bike, front, rear, compliance, c_delta, &options)
    }

    /// The extended model with every option ([`ExtendedOptions`]): the inputs are
    /// validated first (a no-lag tyre's relaxation lengths are not used and not
    /// validated; the aerodynamics; the rider's lean hinge against the rear frame that
    /// holds it), then the mechanics (with the rider's row and column when it leans) are
    /// closed by the load law (`closure`), and the aerodynamics added.
    pub fn with_options(
        bike: &Bicycle,
        front: &Tyre,
        rear: &Tyre,
        compliance: Option<&Compliance>,
        c_delta: f64,
        options: &ExtendedOptions,
    ) -> Result<Self> {
        let lags = options.lags;
        // A no-lag tyre's relaxation lengths are not part of it: validated as 1 m.
        let checked = |t: &Tyre, lag: Lag| match lag {
            Lag::Relaxation => *t,
            Lag::None => Tyre {
                sigma_alpha: 1.0,
                sigma_gamma: 1.0,
                ..*t
            },
        };
        if let Some(a) = &options.aero {
            a.validate()?;
        }
        validate_inputs(
            bike,
            &checked(front, lags[1]),
            &checked(rear, lags[0]),
            compliance,
            c_delta,
        )?;
        if let Some(r) = &options.rider {
            r.validate(bike)?;
        }
        let h_beta = compliance.map_or(0.0, |k| k.h_beta);
        let mut mech = Mech::new(&mechanics(bike, h_beta));
        if let Some(r) = &options.rider {
            mech.add_rider(&rider_mechanics(bike, h_beta, &r.body()));
        }
        let rider = options.rider.as_ref();
        let mut model =
            closure::assemble(bike, &mech, [rear, front], lags, compliance, c_delta, rider)?;
        if let Some(a) = &options.aero {
            aero::apply(&mut model, bike, h_beta, a);
        }
        Ok(model)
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
        let options = ExtendedOptions {
            lags,
            aero: aero.copied(),
            rider: None,
        };
        Self::with_options(bike, front, rear, compliance, c_delta, &options)
    }

    /// The rider's lean hinge of the model, if any (None: a rigid rider).
    pub fn rider(&self) -> Option<&RiderLean> {
        self.rider.as_ref()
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
    /// Number of generalized coordinates (`phi, delta[, beta][, phi_rider]`).
    fn nq(&self) -> usize {
        self.layout.qi.len()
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
            speed_limit: self.aero.as_ref().map(|_| self.speed_limit()),
        }
    }
}

#[cfg(test)]
mod tests;
