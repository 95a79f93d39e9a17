//! Aerodynamics and load transfer of the extended model.
//!
//! Loads (derived and cross-checked in `tools/derive_aero.py`; benchmark axes, x forward,
//! z down, origin at the rear contact; `k = rho Cd A / 2`):
//!
//! ```text
//! body drag        F_a = -k_a |V_a| V_a  at A = (x, 0, z) on the rear frame B
//! windshield drag  F_w = -k_w |V_w| V_w  at W = (windshield_x, 0, windshield_z), fixed in
//!                                         the front frame H (it turns with the fork)
//! lift             L = rho C_L A v^2 / 2, up, at A
//! pitching moment  M_p = rho C_M A l v^2 / 2 about B.y on B, positive nose up
//! drive thrust     T0 = (k_a + k_w) v^2 at the rear contact (rear-wheel drive torque rR T0)
//! ```
//!
//! `V` is the velocity of the point relative to still air. Linearized about upright
//! running at `v > 0` they add `v C1a u + v^2 K2a q` to the mechanics
//! `M du/dt + v C1 u + (g K0 + v^2 K2) q = B f` (generated in `aero_generated.rs`).
//!
//! Load transfer: the steady normal loads from the pitch balance about the rear contact
//! (weight `m g` at the mass centre `x_G`; drags at their heights `h = -z` with the thrust
//! at the ground; lift at `x`; pitching moment):
//!
//! ```text
//! Fz_f(v) = Fz_f0 - v^2 (k_a h_a + k_w h_w + k_l x + c_m) / w
//! Fz_r(v) = Fz_r0 - v^2 k_l - (Fz_f(v) - Fz_f0)
//! ```
//!
//! (`Fz0` = [`Bicycle::static_loads`], `k_l = rho C_L A / 2`, `c_m = rho C_M A l / 2`).
//! The tyre forces, per unit load, scale with them, so the tyre rows of the load law
//! become `Lx (Fz0 + v^2 Fz2) / Fz0` and `A2` gains `Bl Lx2` (with a no-lag tyre, whose load
//! law has a `1/v` part `L_{-1}`, `A1` also gains `Bl L_{-1} Fz2 / Fz0`).

use crate::aero_generated::{aero_mechanics, AeroLoads};
use crate::error::{BikestabError, Result};
use crate::params::Bicycle;

use super::closure::{embed, NQ, NU};
use super::{Extended, FY, MX, MZ, N_LOADS};

/// SHA-256 of `tools/derive_aero.py`, the derivation that generated the aerodynamic parts.
pub use crate::aero_generated::SCRIPT_SHA256 as DERIVATION_SHA256;

/// Aerodynamic parameters of a vehicle (SI units, benchmark axes: x forward, z down,
/// origin at the rear contact point, upright).
///
/// See the module documentation for the loads and the load transfer they give.
#[derive(Debug, Clone, Copy, PartialEq)]
#[allow(non_snake_case)]
pub struct Aero {
    /// Air density `rho` \[kg/m^3\], > 0 (ISA sea level: 1.225).
    pub rho: f64,
    /// Body drag area `Cd A` \[m^2\], >= 0 (acts on the rear frame).
    pub cd_area: f64,
    /// Body centre of pressure, x \[m\].
    pub x: f64,
    /// Body centre of pressure, z \[m\] (negative: above the ground).
    pub z: f64,
    /// Windshield drag area `Cd A` \[m^2\], >= 0 (acts on the front frame).
    pub windshield_cd_area: f64,
    /// Windshield centre of pressure, x \[m\], upright.
    pub windshield_x: f64,
    /// Windshield centre of pressure, z \[m\], upright.
    pub windshield_z: f64,
    /// Lift area `C_L A` \[m^2\] (positive: lift up), at the body centre of pressure.
    pub cl_area: f64,
    /// Pitching-moment volume `C_M A l` \[m^3\] (positive: nose up), on the rear frame.
    pub cm_volume: f64,
}

/// Largest magnitude accepted for any aerodynamic parameter.
const MAX: f64 = 1e6;

impl Aero {
    /// Validate: every field finite and of magnitude <= 1e6; `rho > 0`; drag areas >= 0.
    /// Errors name the field (`aero.NAME`).
    pub fn validate(&self) -> Result<()> {
        let fields = [
            ("rho", self.rho),
            ("cd_area", self.cd_area),
            ("x", self.x),
            ("z", self.z),
            ("windshield_cd_area", self.windshield_cd_area),
            ("windshield_x", self.windshield_x),
            ("windshield_z", self.windshield_z),
            ("cl_area", self.cl_area),
            ("cm_volume", self.cm_volume),
        ];
        for (name, value) in fields {
            if !(value.is_finite() && value.abs() <= MAX) {
                return Err(BikestabError::invalid(
                    format!("aero.{name}"),
                    value,
                    "must be finite, of magnitude <= 1e6",
                ));
            }
        }
        if self.rho <= 0.0 {
            return Err(BikestabError::invalid(
                "aero.rho",
                self.rho,
                "air density must be > 0 kg/m^3",
            ));
        }
        for (name, value) in [
            ("cd_area", self.cd_area),
            ("windshield_cd_area", self.windshield_cd_area),
        ] {
            if value < 0.0 {
                return Err(BikestabError::invalid(
                    format!("aero.{name}"),
                    value,
                    "a drag area must be >= 0 m^2",
                ));
            }
        }
        Ok(())
    }

    pub(crate) fn loads(&self) -> AeroLoads {
        let q = 0.5 * self.rho;
        AeroLoads {
            k_a: q * self.cd_area,
            x_a: self.x,
            z_a: self.z,
            k_w: q * self.windshield_cd_area,
            x_w: self.windshield_x,
            z_w: self.windshield_z,
            k_l: q * self.cl_area,
            c_m: q * self.cm_volume,
        }
    }

    /// `(Fz0, Fz2)`: the steady normal loads `[rear, front]` \[N\] are `Fz0 + v^2 Fz2`
    /// (pitch balance about the rear contact, module documentation).
    pub fn load_coefficients(&self, bike: &Bicycle) -> ([f64; 2], [f64; 2]) {
        let (r0, f0) = bike.static_loads();
        let a = self.loads();
        let f2 = -(a.k_a * -a.z_a + a.k_w * -a.z_w + a.k_l * a.x_a + a.c_m) / bike.w;
        ([r0, f0], [-a.k_l - f2, f2])
    }

    /// The lowest speed `v > 0` \[m/s\] at which a normal load reaches zero (infinity if
    /// none does): above it the tyre forces would change sign.
    pub fn speed_limit(&self, bike: &Bicycle) -> f64 {
        let (f0, f2) = self.load_coefficients(bike);
        speed_limit(f0, f2)
    }

    /// The steady normal loads `[Fz_r, Fz_f]` \[N\] at speed `v` \[m/s\]; an error when
    /// either is <= 0 (the tyre law, per unit load, has no meaning there).
    pub fn normal_loads(&self, bike: &Bicycle, v: f64) -> Result<[f64; 2]> {
        let (f0, f2) = self.load_coefficients(bike);
        normal_loads(f0, f2, v)
    }
}

/// The lowest speed at which `f0 + v^2 f2` has a component <= 0 (infinity if none).
pub(super) fn speed_limit(f0: [f64; 2], f2: [f64; 2]) -> f64 {
    (0..2)
        .filter(|&t| f2[t] < 0.0)
        .map(|t| (f0[t] / -f2[t]).sqrt())
        .fold(f64::INFINITY, f64::min)
}

/// `f0 + v^2 f2`, or an error naming the speed when a component is <= 0.
pub(super) fn normal_loads(f0: [f64; 2], f2: [f64; 2], v: f64) -> Result<[f64; 2]> {
    let fz = [f0[0] + v * v * f2[0], f0[1] + v * v * f2[1]];
    if fz.iter().all(|&f| f > 0.0) && v.is_finite() {
        Ok(fz)
    } else {
        Err(BikestabError::invalid(
            "speed",
            v,
            format!(
                "the aerodynamic load transfer leaves a normal load <= 0 (Fz_r = {:.6} N, \
                 Fz_f = {:.6} N); speeds must be below {:.6} m/s",
                fz[0],
                fz[1],
                speed_limit(f0, f2)
            ),
        ))
    }
}

/// Add the aerodynamic damping `v C1a`, stiffness `v^2 K2a` and the load transfer
/// `v^2 Bl Lx2` to a built model (A0 untouched; without aero this is never called).
pub(super) fn apply(model: &mut Extended, bike: &Bicycle, h_beta: f64, aero: &Aero) {
    let mech = aero_mechanics(bike, h_beta, &aero.loads());
    // on the closure's speeds and coordinates (the aero loads do not act on the rider)
    let c1 = embed(&mech.c1, 5, 5, NU, NU);
    let k2 = embed(&mech.k2, 5, 3, NU, NQ);
    let n = model.n;
    let (qi, ui) = (&model.layout.qi, &model.layout.ui);
    let (nq, nu) = (qi.len(), ui.len());
    let minv = &model.minv;
    for i in 0..nu {
        for k in 0..nu {
            let s: f64 = (0..nu).map(|l| minv[(i, l)] * c1[ui[l] * NU + ui[k]]).sum();
            model.a1[(nq + i) * n + nq + k] -= s;
        }
        for (j, &q) in qi.iter().enumerate() {
            let s: f64 = (0..nu).map(|l| minv[(i, l)] * k2[ui[l] * NQ + q]).sum();
            model.a2[(nq + i) * n + j] -= s;
        }
    }
    // load transfer: the tyre rows of Lx scale with the normal load of their tyre
    let (f0, f2) = aero.load_coefficients(bike);
    let mut ratio = [0.0; N_LOADS];
    for t in 0..2 {
        for row in [FY + t, MZ + t, MX + t] {
            ratio[row] = f2[t] / f0[t];
        }
    }
    let split = &model.split;
    for i in 0..n {
        for j in 0..n {
            let s: f64 = (0..N_LOADS)
                .map(|k| split.bl[i * N_LOADS + k] * ratio[k] * split.lx[k * n + j])
                .sum();
            model.a2[i * n + j] += s;
        }
    }
    // a no-lag tyre's load law has a 1/v part: (Fz2 v^2)(L_{-1} / v) = v Fz2 L_{-1}
    if let Some(linv) = &split.lx_inv {
        for i in 0..n {
            for j in 0..n {
                let s: f64 = (0..N_LOADS)
                    .map(|k| split.bl[i * N_LOADS + k] * ratio[k] * linv[k * n + j])
                    .sum();
                model.a1[i * n + j] += s;
            }
        }
    }
    model.aero = Some(*aero);
    model.split.fz2 = f2;
}

#[cfg(test)]
pub(crate) mod tests;
