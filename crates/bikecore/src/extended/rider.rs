//! The rider's lean relative to the rear frame: an optional degree of freedom.
//!
//! The eighth degree of freedom of the Calspan motorcycle simulation (Roland, "Simulation
//! study of motorcycle stability at high speed", Calspan 1973), which locked it for its
//! weave runs. Part of the rear frame B (whose benchmark parameters hold the whole rider),
//! the leaning body U, is hinged to the rest of B about the longitudinal axis B.x through
//! the point at height `hinge_height` above the ground, with a spring and damper in the
//! hinge (derived and cross-checked in `tools/derive_rider.py`):
//!
//! ```text
//! q gains phi_rider (U's lean relative to B, positive to the right), u gains phi_riderdot,
//! T_u = -stiffness phi_rider - damping phi_riderdot       (on U about B.x, reaction on B)
//! ```
//!
//! The mechanics of the other coordinates are unchanged (U's mass and inertia are already
//! part of B's); the hinge adds a row and a column. Without a [`RiderLean`] (the default,
//! a rigid rider) the model is exactly the one without this module.

use crate::error::{BikestabError, Result};
use crate::params::Bicycle;
use crate::rider_generated::RiderBody;

pub use crate::rider_generated::SCRIPT_SHA256 as DERIVATION_SHA256;

/// The rider's leaning body and its hinge (SI units, benchmark axes: x forward, z down,
/// origin at the rear contact point, upright).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RiderLean {
    /// Mass of the leaning body \[kg\] (`> 0`, less than the rear frame's `mB`, which holds it).
    pub mass: f64,
    /// Its mass centre's `x` \[m\].
    pub x: f64,
    /// Its mass centre's `z` \[m\] (negative: above the ground).
    pub z: f64,
    /// Its inertia about its mass centre \[kg m^2\], axes as the benchmark's upright.
    pub ixx: f64,
    /// See [`RiderLean::ixx`].
    pub iyy: f64,
    /// See [`RiderLean::ixx`].
    pub izz: f64,
    /// Product of inertia `Ixz` \[kg m^2\] (the benchmark's sign convention).
    pub ixz: f64,
    /// Height of the hinge axis above the ground \[m\] (`> 0`).
    pub hinge_height: f64,
    /// Lean stiffness of the hinge \[N m/rad\] (`>= 0`).
    pub stiffness: f64,
    /// Lean damping of the hinge \[N m s/rad\] (`>= 0`).
    pub damping: f64,
}

const MAX: f64 = 1e6;

impl RiderLean {
    /// Check every field (finite, of magnitude <= 1e6; mass > 0, inertias a positive
    /// semi-definite tensor, hinge above the ground, stiffness and damping >= 0), and that
    /// the leaning body is a part of the rear frame of `bike`: lighter than it, with a
    /// remainder whose inertia about its own mass centre is positive semi-definite
    /// (parallel-axis theorem). Errors name the field, `rider_lean.<field>`.
    pub fn validate(&self, bike: &Bicycle) -> Result<()> {
        self.validate_body()?;
        let bad = |name: &str, value: f64, allowed: &str| {
            Err(BikestabError::invalid(
                format!("rider_lean.{name}"),
                value,
                allowed,
            ))
        };
        if self.mass >= bike.mB {
            return bad(
                "mass",
                self.mass,
                &format!(
                    "must be > 0 and below the rear frame's mass mB = {} kg, which holds it",
                    bike.mB
                ),
            );
        }
        let [ixx, iyy, izz, ixz] = self.remainder_inertia(bike);
        let tol = 1e-9 * (bike.IBxx + bike.IByy + bike.IBzz).max(1.0);
        if ixx < -tol || iyy < -tol || izz < -tol || ixz * ixz > ixx.max(0.0) * izz.max(0.0) + tol {
            return bad(
                "mass",
                self.mass,
                &format!(
                    "the rear frame without the leaning body would have an impossible \
                     inertia (Ixx {ixx:.6}, Iyy {iyy:.6}, Izz {izz:.6}, Ixz {ixz:.6} kg m^2 about \
                     its mass centre): the leaning body must be a part of the rear frame"
                ),
            );
        }
        Ok(())
    }

    /// The checks of the body and hinge alone (every check of [`RiderLean::validate`]
    /// except those against the rear frame).
    pub fn validate_body(&self) -> Result<()> {
        let fields = [
            ("mass", self.mass),
            ("x", self.x),
            ("z", self.z),
            ("ixx", self.ixx),
            ("iyy", self.iyy),
            ("izz", self.izz),
            ("ixz", self.ixz),
            ("hinge_height", self.hinge_height),
            ("stiffness", self.stiffness),
            ("damping", self.damping),
        ];
        for (name, value) in fields {
            if !(value.is_finite() && value.abs() <= MAX) {
                return Err(BikestabError::invalid(
                    format!("rider_lean.{name}"),
                    value,
                    "must be finite, of magnitude <= 1e6",
                ));
            }
        }
        let bad = |name: &str, value: f64, allowed: &str| {
            Err(BikestabError::invalid(
                format!("rider_lean.{name}"),
                value,
                allowed,
            ))
        };
        if self.mass <= 0.0 {
            return bad("mass", self.mass, "must be > 0 kg");
        }
        for (name, value) in [("ixx", self.ixx), ("iyy", self.iyy), ("izz", self.izz)] {
            if value < 0.0 {
                return bad(name, value, "a moment of inertia must be >= 0 kg m^2");
            }
        }
        if self.ixz * self.ixz > self.ixx * self.izz {
            return bad(
                "ixz",
                self.ixz,
                "the inertia must be positive semi-definite: ixz^2 <= ixx izz",
            );
        }
        if self.hinge_height <= 0.0 {
            return bad(
                "hinge_height",
                self.hinge_height,
                "must be > 0 m (above the ground)",
            );
        }
        for (name, value) in [("stiffness", self.stiffness), ("damping", self.damping)] {
            if value < 0.0 {
                return bad(name, value, "must be >= 0");
            }
        }
        Ok(())
    }

    /// `[Ixx, Iyy, Izz, Ixz]` \[kg m^2\] of the rear frame without the leaning body, about
    /// the remainder's mass centre (parallel-axis theorem, benchmark sign of `Ixz`).
    pub fn remainder_inertia(&self, bike: &Bicycle) -> [f64; 4] {
        let (mb, m) = (bike.mB, self.mass);
        let mr = mb - m;
        let (xr, zr) = (
            (mb * bike.xB - m * self.x) / mr,
            (mb * bike.zB - m * self.z) / mr,
        );
        // about the remainder's mass centre: I_B(about it) - I_U(about it)
        let shift = |mass: f64, x: f64, z: f64| {
            let (dx, dz) = (x - xr, z - zr);
            [
                mass * dz * dz,
                mass * (dx * dx + dz * dz),
                mass * dx * dx,
                -mass * dx * dz,
            ]
        };
        let sb = shift(mb, bike.xB, bike.zB);
        let su = shift(m, self.x, self.z);
        [
            bike.IBxx + sb[0] - self.ixx - su[0],
            bike.IByy + sb[1] - self.iyy - su[1],
            bike.IBzz + sb[2] - self.izz - su[2],
            bike.IBxz + sb[3] - self.ixz - su[3],
        ]
    }

    pub(crate) fn body(&self) -> RiderBody {
        RiderBody {
            m_u: self.mass,
            x_u: self.x,
            z_u: self.z,
            Iuxx: self.ixx,
            Iuyy: self.iyy,
            Iuzz: self.izz,
            Iuxz: self.ixz,
            h_u: self.hinge_height,
        }
    }
}

#[cfg(test)]
pub(crate) mod tests;
