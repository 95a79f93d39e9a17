//! Exact `dA/dp` of the Whipple-Carvallo model by the complex step
//! (`crate::complex_step`): a complex twin of [`Canonical::new`] (Meijaard et al. 2007,
//! appendix A, equations (A 1)-(A 27), the same expressions in the same order) and of
//! [`Canonical::state_matrix`]'s coefficients `A(v) = A0 + v A1 + v^2 A2`:
//! `A0 = [[0, I], [-g M^-1 K0, 0]]`, `A1 = [[0, 0], [0, -M^-1 C1]]`,
//! `A2 = [[0, 0], [-M^-1 K2, 0]]`.

use num_complex::Complex64;

use super::Canonical;
use crate::complex_step::{derivative_of, ComplexBicycle, MatrixDerivatives, Tangent};
use crate::error::Result;
use crate::params::Bicycle;

type C = Complex64;
type M2 = [[C; 2]; 2];

/// `(M, C1, K0, K2, g)` of the benchmark at complex parameters.
fn canonical(p: &ComplexBicycle) -> (M2, M2, M2, M2, C) {
    let b = |n: &str| p.get(n);
    let (w, c, lam) = (b("w"), b("c"), b("lam"));
    let (r_r, m_r, i_rxx, i_ryy) = (b("rR"), b("mR"), b("IRxx"), b("IRyy"));
    let (x_b, z_b, m_b) = (b("xB"), b("zB"), b("mB"));
    let (i_bxx, i_bzz, i_bxz) = (b("IBxx"), b("IBzz"), b("IBxz"));
    let (x_h, z_h, m_h) = (b("xH"), b("zH"), b("mH"));
    let (i_hxx, i_hzz, i_hxz) = (b("IHxx"), b("IHzz"), b("IHxz"));
    let (r_f, m_f, i_fxx, i_fyy) = (b("rF"), b("mF"), b("IFxx"), b("IFyy"));
    let (sl, cl) = (lam.sin(), lam.cos());
    let m_t = p.total_mass();
    let x_t = (x_b * m_b + x_h * m_h + w * m_f) / m_t;
    let z_t = (-r_r * m_r + z_b * m_b + z_h * m_h - r_f * m_f) / m_t;
    // (A 6)-(A 8)
    let it_xx = i_rxx
        + i_bxx
        + i_hxx
        + i_fxx
        + m_r * r_r * r_r
        + m_b * z_b * z_b
        + m_h * z_h * z_h
        + m_f * r_f * r_f;
    let it_xz = i_bxz + i_hxz - m_b * x_b * z_b - m_h * x_h * z_h + m_f * w * r_f;
    let (ir_zz, if_zz) = (i_rxx, i_fxx);
    let it_zz = ir_zz + i_bzz + i_hzz + if_zz + m_b * x_b * x_b + m_h * x_h * x_h + m_f * w * w;
    // (A 9)-(A 14)
    let m_a = m_h + m_f;
    let x_a = (x_h * m_h + w * m_f) / m_a;
    let z_a = (z_h * m_h - r_f * m_f) / m_a;
    let ia_xx = i_hxx + i_fxx + m_h * (z_h - z_a).powi(2) + m_f * (r_f + z_a).powi(2);
    let ia_xz = i_hxz - m_h * (x_h - x_a) * (z_h - z_a) + m_f * (w - x_a) * (r_f + z_a);
    let ia_zz = i_hzz + if_zz + m_h * (x_h - x_a).powi(2) + m_f * (w - x_a).powi(2);
    // (A 15)-(A 18)
    let u_a = (x_a - w - c) * cl - z_a * sl;
    let ia_ll = m_a * u_a * u_a + ia_xx * sl * sl + 2.0 * ia_xz * sl * cl + ia_zz * cl * cl;
    let ia_lx = -m_a * u_a * z_a + ia_xx * sl + ia_xz * cl;
    let ia_lz = m_a * u_a * x_a + ia_xz * sl + ia_zz * cl;
    // (A 19)-(A 21)
    let mu = c / w * cl;
    let s_f = i_fyy / r_f;
    let s_t = i_ryy / r_r + s_f;
    let s_a = m_a * u_a + mu * m_t * x_t;
    // (A 22)-(A 27)
    let zero = C::new(0.0, 0.0);
    let m = [
        [it_xx, ia_lx + mu * it_xz],
        [
            ia_lx + mu * it_xz,
            ia_ll + 2.0 * mu * ia_lz + mu * mu * it_zz,
        ],
    ];
    let k0 = [[m_t * z_t, -s_a], [-s_a, -s_a * sl]];
    let k2 = [
        [zero, (s_t - m_t * z_t) / w * cl],
        [zero, (s_a + s_f * sl) / w * cl],
    ];
    let c1 = [
        [zero, mu * s_t + s_f * cl + it_xz / w * cl - mu * m_t * z_t],
        [
            -(mu * s_t + s_f * cl),
            ia_lz / w * cl + mu * (s_a + it_zz / w * cl),
        ],
    ];
    (m, c1, k0, k2, b("g"))
}

/// `[A0, A1, A2]` (row-major 4 x 4) at complex parameters.
pub(super) fn complex_coefficients(p: &ComplexBicycle) -> [[C; 16]; 3] {
    let (m, c1, k0, k2, g) = canonical(p);
    let [[a, b], [c, d]] = m;
    let det = a * d - b * c;
    let minv = [[d / det, -b / det], [-c / det, a / det]];
    let prod = |x: &M2, i: usize, j: usize| minv[i][0] * x[0][j] + minv[i][1] * x[1][j];
    let mut out = [[C::new(0.0, 0.0); 16]; 3];
    out[0][2] = C::new(1.0, 0.0);
    out[0][4 + 3] = C::new(1.0, 0.0);
    for i in 0..2 {
        for j in 0..2 {
            out[0][(2 + i) * 4 + j] = -g * prod(&k0, i, j);
            out[1][(2 + i) * 4 + 2 + j] = -prod(&c1, i, j);
            out[2][(2 + i) * 4 + j] = -prod(&k2, i, j);
        }
    }
    out
}

/// The coefficients `[A0, A1, A2]` (row-major 4 x 4) of [`Canonical::state_matrix`]
/// `= A0 + v A1 + v^2 A2`, with its `M^-1` and sums (so `A0` is `state_matrix(0)` to the
/// bit): `A0 = [[0, I], [-M^-1 (g K0), 0]]`, `A1 = [[0, 0], [0, -M^-1 C1]]`,
/// `A2 = [[0, 0], [-M^-1 K2, 0]]`.
pub fn coefficients(c: &Canonical) -> [[f64; 16]; 3] {
    let [[a, b], [cc, d]] = c.m;
    let det = a * d - b * cc;
    let minv = [[d / det, -b / det], [-cc / det, a / det]];
    let mut out = [[0.0; 16]; 3];
    out[0] = *c
        .state_matrix(0.0)
        .as_flattened()
        .first_chunk()
        .unwrap_or(&[0.0; 16]);
    for i in 0..2 {
        for j in 0..2 {
            let (mut sc, mut sk) = (0.0, 0.0);
            for l in 0..2 {
                sc += minv[i][l] * c.c1[l][j];
                sk += minv[i][l] * c.k2[l][j];
            }
            out[1][(2 + i) * 4 + 2 + j] = -sc;
            out[2][(2 + i) * 4 + j] = -sk;
        }
    }
    out
}

/// Exact derivatives `dA_k/dp . d` of the Whipple model's `A(v) = A0 + v A1 + v^2 A2`
/// (state `[phi, delta, phidot, deltadot]`) along each [`Tangent`] (only its `bike` part
/// is read), by the complex step (Squire & Trapp 1998, doi:10.1137/S003614459631241X).
/// The bicycle is validated as for [`Canonical::new`]; `a_inv` is None.
pub fn state_matrix_derivatives(
    bike: &Bicycle,
    tangents: &[Tangent],
) -> Result<Vec<MatrixDerivatives>> {
    Canonical::new(bike)?;
    Ok(tangents
        .iter()
        .map(|d| {
            let [a0, a1, a2] = complex_coefficients(&ComplexBicycle::new(bike, &d.bike));
            MatrixDerivatives {
                n: 4,
                a0: derivative_of(&a0),
                a1: derivative_of(&a1),
                a2: derivative_of(&a2),
                a_inv: None,
            }
        })
        .collect())
}

#[cfg(test)]
mod tests;
