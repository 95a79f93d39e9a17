//! The Whipple-Carvallo bicycle in the canonical form of Meijaard, Papadopoulos, Ruina &
//! Schwab (2007), doi:10.1098/rspa.2007.1857, appendix A:
//!
//! `M q'' + v C1 q' + (g K0 + v^2 K2) q = f`, `q = [phi, delta]`, `f = [Tphi, Tdelta]`,
//!
//! and its state matrix for `x = [phi, delta, phidot, deltadot]`.

use crate::error::{BikestabError, Result};
use crate::params::Bicycle;

mod derivatives;
pub use derivatives::{coefficients, state_matrix_derivatives};

/// A 2x2 matrix, row-major.
pub type Mat2 = [[f64; 2]; 2];

/// The canonical matrices M, C1, K0, K2 of the benchmark equations.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Canonical {
    /// Mass matrix M.
    pub m: Mat2,
    /// Velocity-proportional damping-like matrix C1 (multiplied by v).
    pub c1: Mat2,
    /// Gravity-proportional stiffness K0 (multiplied by g).
    pub k0: Mat2,
    /// Velocity-squared stiffness K2 (multiplied by v^2).
    pub k2: Mat2,
    /// Gravity g the matrices are to be combined with.
    pub g: f64,
}

/// State names of the Whipple model, in state order.
pub const STATE_NAMES: [&str; 4] = ["phi", "delta", "phidot", "deltadot"];
/// Input names of the Whipple model (roll and steer torques).
pub const INPUT_NAMES: [&str; 2] = ["Tphi", "Tdelta"];

impl Canonical {
    /// Assemble M, C1, K0, K2 from the benchmark parameters (Meijaard et al. 2007,
    /// equations (A 1)-(A 27)); validates the bicycle first, and the mass matrix after
    /// ([`check_mass_matrix`]: inertias that need not be a rigid body's can make it
    /// singular).
    pub fn new(b: &Bicycle) -> Result<Self> {
        b.validate()?;
        let (sl, cl) = b.lam.sin_cos();
        let m_t = b.total_mass();
        let (x_t, z_t) = b.centre_of_mass();
        // (A 6)-(A 8): total inertia about the rear contact point.
        let it_xx = b.IRxx
            + b.IBxx
            + b.IHxx
            + b.IFxx
            + b.mR * b.rR * b.rR
            + b.mB * b.zB * b.zB
            + b.mH * b.zH * b.zH
            + b.mF * b.rF * b.rF;
        let it_xz = b.IBxz + b.IHxz - b.mB * b.xB * b.zB - b.mH * b.xH * b.zH + b.mF * b.w * b.rF;
        let (ir_zz, if_zz) = (b.IRxx, b.IFxx);
        let it_zz = ir_zz
            + b.IBzz
            + b.IHzz
            + if_zz
            + b.mB * b.xB * b.xB
            + b.mH * b.xH * b.xH
            + b.mF * b.w * b.w;
        // (A 9)-(A 14): front assembly A = H + F.
        let m_a = b.mH + b.mF;
        let x_a = (b.xH * b.mH + b.w * b.mF) / m_a;
        let z_a = (b.zH * b.mH - b.rF * b.mF) / m_a;
        let ia_xx = b.IHxx + b.IFxx + b.mH * (b.zH - z_a).powi(2) + b.mF * (b.rF + z_a).powi(2);
        let ia_xz = b.IHxz - b.mH * (b.xH - x_a) * (b.zH - z_a) + b.mF * (b.w - x_a) * (b.rF + z_a);
        let ia_zz = b.IHzz + if_zz + b.mH * (b.xH - x_a).powi(2) + b.mF * (b.w - x_a).powi(2);
        // (A 15)-(A 18): front assembly about the steer axis.
        let u_a = (x_a - b.w - b.c) * cl - z_a * sl;
        let ia_ll = m_a * u_a * u_a + ia_xx * sl * sl + 2.0 * ia_xz * sl * cl + ia_zz * cl * cl;
        let ia_lx = -m_a * u_a * z_a + ia_xx * sl + ia_xz * cl;
        let ia_lz = m_a * u_a * x_a + ia_xz * sl + ia_zz * cl;
        // (A 19)-(A 21).
        let mu = b.c / b.w * cl;
        let s_r = b.IRyy / b.rR;
        let s_f = b.IFyy / b.rF;
        let s_t = s_r + s_f;
        let s_a = m_a * u_a + mu * m_t * x_t;
        // (A 22)-(A 27).
        let m = [
            [it_xx, ia_lx + mu * it_xz],
            [
                ia_lx + mu * it_xz,
                ia_ll + 2.0 * mu * ia_lz + mu * mu * it_zz,
            ],
        ];
        let k0 = [[m_t * z_t, -s_a], [-s_a, -s_a * sl]];
        let k2 = [
            [0.0, (s_t - m_t * z_t) / b.w * cl],
            [0.0, (s_a + s_f * sl) / b.w * cl],
        ];
        let c1 = [
            [0.0, mu * s_t + s_f * cl + it_xz / b.w * cl - mu * m_t * z_t],
            [
                -(mu * s_t + s_f * cl),
                ia_lz / b.w * cl + mu * (s_a + it_zz / b.w * cl),
            ],
        ];
        check_mass_matrix(&m)?;
        Ok(Self {
            m,
            c1,
            k0,
            k2,
            g: b.g,
        })
    }

    /// Stiffness `K(v) = g K0 + v^2 K2`.
    pub fn stiffness(&self, v: f64) -> Mat2 {
        let mut k = [[0.0; 2]; 2];
        for i in 0..2 {
            for j in 0..2 {
                k[i][j] = self.g * self.k0[i][j] + v * v * self.k2[i][j];
            }
        }
        k
    }

    /// State matrix `A(v) = [[0, I], [-M^-1 K(v), -v M^-1 C1]]`, row-major 4x4, for the
    /// state `[phi, delta, phidot, deltadot]`.
    pub fn state_matrix(&self, v: f64) -> [[f64; 4]; 4] {
        let [[a, b], [c, d]] = self.m;
        let det = a * d - b * c;
        let minv = [[d / det, -b / det], [-c / det, a / det]];
        let k = self.stiffness(v);
        let mut out = [[0.0; 4]; 4];
        out[0][2] = 1.0;
        out[1][3] = 1.0;
        for i in 0..2 {
            for j in 0..2 {
                let (mut sk, mut sc) = (0.0, 0.0);
                for l in 0..2 {
                    sk += minv[i][l] * k[l][j];
                    sc += minv[i][l] * self.c1[l][j];
                }
                out[2 + i][j] = -sk;
                out[2 + i][2 + j] = -v * sc;
            }
        }
        out
    }

    /// Input matrix B of `x' = A x + B f` for `f = [Tphi, Tdelta]`: `[[0], [M^-1]]`.
    pub fn input_matrix(&self) -> [[f64; 2]; 4] {
        let [[a, b], [c, d]] = self.m;
        let det = a * d - b * c;
        [
            [0.0, 0.0],
            [0.0, 0.0],
            [d / det, -b / det],
            [-c / det, a / det],
        ]
    }

    /// Coefficients of the characteristic polynomial in `s` at speed `v`, highest power
    /// first and normalised to a monic quartic:
    /// `det(M s^2 + v C1 s + K(v)) / det(M) = s^4 + a3 s^3 + a2 s^2 + a1 s + a0`.
    pub fn char_poly(&self, v: f64) -> [f64; 4] {
        CharPoly::new(self).at(v)
    }
}

/// The characteristic quartic with its coefficients as polynomials in v, precomputed
/// once per bicycle so that a new speed costs a handful of multiplications:
/// `a3 = p3 v`, `a2 = p20 + p22 v^2`, `a1 = p11 v + p13 v^3`, `a0 = p00 + p02 v^2 + p04 v^4`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CharPoly {
    p3: f64,
    p20: f64,
    p22: f64,
    p11: f64,
    p13: f64,
    p00: f64,
    p02: f64,
    p04: f64,
}

impl CharPoly {
    /// Expand `det(M s^2 + v C1 s + g K0 + v^2 K2)` and divide by `det M`.
    pub fn new(c: &Canonical) -> Self {
        let (m, c1, k0, k2, g) = (c.m, c.c1, c.k0, c.k2, c.g);
        let det_m = m[0][0] * m[1][1] - m[0][1] * m[1][0];
        // det of [[a s^2 + b s + k]] entries: product rules below, each split by powers of v.
        let cross = |x: Mat2, y: Mat2| {
            x[0][0] * y[1][1] + y[0][0] * x[1][1] - x[0][1] * y[1][0] - y[0][1] * x[1][0]
        };
        let det = |x: Mat2| x[0][0] * x[1][1] - x[0][1] * x[1][0];
        let k0g = [[g * k0[0][0], g * k0[0][1]], [g * k0[1][0], g * k0[1][1]]];
        Self {
            p3: cross(m, c1) / det_m,
            p20: cross(m, k0g) / det_m,
            p22: (cross(m, k2) + det(c1)) / det_m,
            p11: cross(c1, k0g) / det_m,
            p13: cross(c1, k2) / det_m,
            p00: det(k0g) / det_m,
            p02: cross(k0g, k2) / det_m,
            p04: det(k2) / det_m,
        }
    }

    /// Monic coefficients `[a3, a2, a1, a0]` at speed v.
    #[inline]
    pub fn at(&self, v: f64) -> [f64; 4] {
        let v2 = v * v;
        [
            self.p3 * v,
            self.p20 + self.p22 * v2,
            v * (self.p11 + self.p13 * v2),
            self.p00 + v2 * (self.p02 + self.p04 * v2),
        ]
    }

    /// The eight coefficients `(p3, p20, p22, p11, p13, p00, p02, p04)`.
    pub fn raw(&self) -> (f64, f64, f64, f64, f64, f64, f64, f64) {
        (
            self.p3, self.p20, self.p22, self.p11, self.p13, self.p00, self.p02, self.p04,
        )
    }

    /// `a0(v) = det K(v) / det M` as a quadratic in `v^2`: `(p00, p02, p04)`.
    pub fn a0_in_v2(&self) -> (f64, f64, f64) {
        (self.p00, self.p02, self.p04)
    }
}

/// Check that the 2x2 mass matrix `M` of `M q'' + ... = f` is positive definite
/// (`M11 > 0` and `det M > 0`, Sylvester's criterion), as the kinetic energy
/// `q'.M q' / 2` of rigid bodies makes it; bodies whose inertia tensors are only positive
/// semidefinite (accepted with an infinite [`Bicycle::triangle_tolerance`]) can make it
/// singular, and the state matrix would then not exist.
pub fn check_mass_matrix(m: &Mat2) -> Result<()> {
    let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
    if m[0][0] > 0.0 && det > 0.0 {
        return Ok(());
    }
    Err(BikestabError::invalid(
        "mass matrix",
        det,
        format!(
            "the Whipple mass matrix M = [[{:.6e}, {:.6e}], [{:.6e}, {:.6e}]] must be positive \
             definite (M11 > 0, det M > 0; value shown: det M): the inertias give no kinetic \
             energy to some roll-steer motion",
            m[0][0], m[0][1], m[1][0], m[1][1]
        ),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn char_poly_matches_state_matrix_trace_and_det() {
        let c = Canonical::new(&Bicycle::benchmark()).unwrap();
        for v in [0.0, 1.3, 4.0, 9.0] {
            let a = c.state_matrix(v);
            let p = c.char_poly(v);
            let trace: f64 = (0..4).map(|i| a[i][i]).sum();
            assert!((p[0] + trace).abs() < 1e-12 * (1.0 + trace.abs()));
            let am = nalgebra::Matrix4::from_fn(|i, j| a[i][j]);
            let det = am.determinant();
            assert!((p[3] - det).abs() < 1e-10 * (1.0 + det.abs()));
        }
    }

    #[test]
    fn a_singular_mass_matrix_is_refused() {
        // lam = 0, c = 0, the front frame's and wheel's centres on the (vertical) steer
        // axis, no front inertia about it: M22 = 0 exactly (Meijaard et al. 2007, (A 15)-(A 27)).
        let mut b = Bicycle {
            lam: 0.0,
            c: 0.0,
            w: 1.0,
            xH: 1.0,
            mH: 1.0,
            mF: 1.0,
            IHzz: 0.0,
            IHxz: 0.0,
            IFxx: 0.0,
            triangle_tolerance: f64::INFINITY,
            ..Bicycle::benchmark()
        };
        b.validate().unwrap();
        let e = Canonical::new(&b).unwrap_err().to_string();
        assert!(
            e.contains("must be positive definite") && e.contains("det M"),
            "{e}"
        );
        // A small steer inertia about the axis makes it positive definite again.
        b.IHzz = 1e-3;
        let c = Canonical::new(&b).unwrap();
        assert!((c.m[1][1] - 1e-3).abs() < 1e-15, "{:?}", c.m);
        assert!(check_mass_matrix(&[[1.0, 2.0], [2.0, 1.0]]).is_err());
        assert!(check_mass_matrix(&[[-1.0, 0.0], [0.0, -1.0]]).is_err());
        assert!(check_mass_matrix(&Canonical::new(&Bicycle::benchmark()).unwrap().m).is_ok());
    }

    #[test]
    fn the_model_revalidates_with_the_bicycles_triangle_tolerance() {
        let mut v = Bicycle::benchmark().to_vec();
        v[7] = 0.5; // IRyy exceeds 2 IRxx by 0.3794 kg m^2
        let b = Bicycle::from_slice_with_tolerance(&v, 0.38).unwrap();
        assert!(Canonical::new(&b).is_ok());
        let strict = Bicycle {
            triangle_tolerance: 0.0,
            ..b
        };
        assert!(Canonical::new(&strict).is_err());
    }
}
