//! Exact `dA/dp` of the extended model by the complex step (`crate::complex_step`).
//!
//! A twin of the closure (`closure::assemble`, `aero::apply`) on `Complex64`: the
//! generated mechanics' complex twins (`mechanics_complex`, `aero_mechanics_complex`,
//! `rider_mechanics_complex`, the same expressions as the f64 functions), the same load
//! law, relaxation, rider hinge, aerodynamics and load transfer, with `M^-1` by LU (the
//! f64 closure's Cholesky would conjugate). Evaluated at `p + i h d` it gives
//! `dA_k/dp . d = Im A_k / h` for every coefficient `A_{-1}, A0, A1, A2`. The f64 model is
//! built first (it validates the inputs and is unchanged).

use nalgebra::DMatrix;
use num_complex::Complex64;

use super::closure::{Layout, NQ, NU};
use super::{Extended, ExtendedOptions, Lag, FY, MX, MZ, N_LOADS, T_BETA, T_DELTA};
use crate::aero_generated::aero_mechanics_complex;
use crate::complex_step::{
    derivative_of, stepped, ComplexBicycle, ComplexCompliance, ComplexTyre, MatrixDerivatives,
    Tangent,
};
use crate::error::{BikestabError, Result};
use crate::extended_generated::mechanics_complex;
use crate::params::{Bicycle, Compliance, Tyre};
use crate::rider_generated::rider_mechanics_complex;

type C = Complex64;
type Cm = DMatrix<C>;

const ZERO: C = C::new(0.0, 0.0);
const ONE: C = C::new(1.0, 0.0);

/// `src` (row-major `rows x cols`) in the top-left corner of a zero `rows2 x cols2`.
fn embed(src: &[C], rows: usize, cols: usize, rows2: usize, cols2: usize) -> Vec<C> {
    let mut out = vec![ZERO; rows2 * cols2];
    for i in 0..rows {
        out[i * cols2..i * cols2 + cols].copy_from_slice(&src[i * cols..(i + 1) * cols]);
    }
    out
}

/// The complex twin of `closure::Mech`.
struct CMech {
    m: Vec<C>,
    c1: Vec<C>,
    k0: Vec<C>,
    k2: Vec<C>,
    b: Vec<C>,
    s0: Vec<C>,
    s1: Vec<C>,
    q0: Vec<C>,
    q1: Vec<C>,
    camber: Vec<C>,
}

impl CMech {
    fn new(p: &ComplexBicycle, h_beta: C, options: &ExtendedOptions) -> Self {
        let g = mechanics_complex(p, h_beta);
        let mut out = Self {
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
        };
        if let Some(r) = &options.rider {
            let r = rider_mechanics_complex(p, h_beta, &r.body());
            for (dst, src) in [
                (&mut out.m, &r.m[..]),
                (&mut out.c1, &r.c1[..]),
                (&mut out.k0, &r.k0[..]),
                (&mut out.k2, &r.k2[..]),
            ] {
                for (d, s) in dst.iter_mut().zip(src) {
                    *d += s;
                }
            }
        }
        out
    }

    /// `closure::slip_rows` on complex values.
    fn slip_rows(&self, lay: &Layout, t: usize) -> (Vec<C>, Vec<C>) {
        let (mut inv, mut zero) = (vec![ZERO; lay.n], vec![ZERO; lay.n]);
        let nq = lay.qi.len();
        match lay.alpha[t] {
            Some(i) => zero[i] = ONE,
            None => {
                for (k, &u) in lay.ui.iter().enumerate() {
                    inv[nq + k] = -self.s0[t * NU + u];
                    zero[nq + k] = -self.s1[t * NU + u];
                }
                for (j, &q) in lay.qi.iter().enumerate() {
                    inv[j] = -self.q0[t * NQ + q];
                    zero[j] = -self.q1[t * NQ + q];
                }
            }
        }
        (inv, zero)
    }

    /// `closure::load_law` on complex values: `(L_{-1}, L_0)`, 8 x n each.
    fn load_law(
        &self,
        lay: &Layout,
        tyres: &[ComplexTyre; 2],
        fz: [C; 2],
        compliance: Option<&ComplexCompliance>,
        c_delta: C,
    ) -> (Cm, Cm) {
        let (n, nq) = (lay.n, lay.qi.len());
        let mut linv = Cm::zeros(N_LOADS, n);
        let mut l0 = Cm::zeros(N_LOADS, n);
        for t in 0..2 {
            let (ty, fz) = (&tyres[t], fz[t]);
            let camber = |j: usize| self.camber[t * NQ + lay.qi[j]];
            match (lay.alpha[t], lay.gamma[t]) {
                (Some(ia), Some(ig)) => {
                    l0[(FY + t, ia)] = fz * ty.C_alpha;
                    l0[(FY + t, ig)] = fz * ty.C_gamma;
                    l0[(MZ + t, ia)] = -fz * ty.C_Malpha;
                    l0[(MZ + t, ig)] = fz * ty.C_Mgamma;
                }
                _ => {
                    let (inv, zero) = self.slip_rows(lay, t);
                    for j in 0..n {
                        linv[(FY + t, j)] = fz * ty.C_alpha * inv[j];
                        linv[(MZ + t, j)] = -fz * ty.C_Malpha * inv[j];
                        l0[(FY + t, j)] = fz * ty.C_alpha * zero[j];
                        l0[(MZ + t, j)] = -fz * ty.C_Malpha * zero[j];
                    }
                    for j in 0..nq {
                        l0[(FY + t, j)] += fz * ty.C_gamma * camber(j);
                        l0[(MZ + t, j)] += fz * ty.C_Mgamma * camber(j);
                    }
                }
            }
            for j in 0..nq {
                l0[(MX + t, j)] = -fz * ty.C_Mx * camber(j);
            }
        }
        l0[(T_DELTA, nq + 3)] = -c_delta;
        if let Some(k) = compliance {
            l0[(T_BETA, 2)] = -k.k_beta;
            l0[(T_BETA, nq + 4)] = -k.c_beta;
        }
        (linv, l0)
    }
}

/// The inputs of [`Extended::with_options`], one parameter set.
#[derive(Debug, Clone, Copy)]
pub(super) struct Inputs<'a> {
    pub bike: &'a Bicycle,
    pub front: &'a Tyre,
    pub rear: &'a Tyre,
    pub compliance: Option<&'a Compliance>,
    pub c_delta: f64,
    pub options: &'a ExtendedOptions,
}

/// `[A_{-1}, A0, A1, A2]` of the model at the complex inputs `p + i h d`.
pub(super) fn complex_coefficients(x: &Inputs<'_>, d: &Tangent) -> Result<[Cm; 4]> {
    let options = x.options;
    let p = ComplexBicycle::new(x.bike, &d.bike);
    let comp = x
        .compliance
        .map(|k| ComplexCompliance::new(k, &d.compliance));
    let h_beta = comp.map_or(ZERO, |k| k.h_beta);
    let tyres = [
        ComplexTyre::new(x.rear, &d.rear),
        ComplexTyre::new(x.front, &d.front),
    ];
    let c_delta = stepped(x.c_delta, d.c_delta);
    let mech = CMech::new(&p, h_beta, options);
    let lay = Layout::new(comp.is_none(), options.rider.is_some(), options.lags);
    let (qi, ui, n) = (&lay.qi, &lay.ui, lay.n);
    let (nq, nu) = (qi.len(), ui.len());
    let at = |m: &[C], cols: usize, i: usize, j: usize| m[i * cols + j];

    let mass = Cm::from_fn(nu, nu, |i, j| at(&mech.m, NU, ui[i], ui[j]));
    let minv = mass.lu().try_inverse().ok_or_else(|| {
        BikestabError::Numerical("the complex-step mass matrix is singular".to_string())
    })?;
    let g = p.get("g");
    let (fz_r, fz_f) = p.static_loads();
    let (linv, lx) = mech.load_law(&lay, &tyres, [fz_r, fz_f], comp.as_ref(), c_delta);
    let bred = Cm::from_fn(nu, N_LOADS, |i, j| at(&mech.b, N_LOADS, ui[i], j));
    let minv_b = &minv * bred;
    let load_rows = &minv_b * &lx;
    let rows_inv = &minv_b * &linv;

    let (mut am1, mut a0) = (Cm::zeros(n, n), Cm::zeros(n, n));
    let (mut a1, mut a2) = (Cm::zeros(n, n), Cm::zeros(n, n));
    for j in 0..nq {
        a0[(j, nq + 2 + j)] = ONE;
    }
    for i in 0..nu {
        for j in 0..n {
            a0[(nq + i, j)] = load_rows[(i, j)];
            am1[(nq + i, j)] = rows_inv[(i, j)];
        }
        for k in 0..nu {
            let s1: C = (0..nu)
                .map(|l| minv[(i, l)] * at(&mech.c1, NU, ui[l], ui[k]))
                .sum();
            a1[(nq + i, nq + k)] -= s1;
        }
        for (j, &q) in qi.iter().enumerate() {
            let s0: C = (0..nu)
                .map(|l| minv[(i, l)] * g * at(&mech.k0, NQ, ui[l], q))
                .sum();
            let s2: C = (0..nu)
                .map(|l| minv[(i, l)] * at(&mech.k2, NQ, ui[l], q))
                .sum();
            a0[(nq + i, j)] -= s0;
            a2[(nq + i, j)] -= s2;
        }
    }
    if let Some(r) = &options.rider {
        let (jq, ju) = (nq - 1, nq + nu - 1);
        for i in 0..nu {
            let w = minv[(i, nu - 1)];
            a0[(nq + i, jq)] -= w * r.stiffness;
            a0[(nq + i, ju)] -= w * r.damping;
        }
    }
    for t in 0..2 {
        let (Some(ra), Some(rg)) = (lay.alpha[t], lay.gamma[t]) else {
            continue;
        };
        let (sa, sg) = (tyres[t].sigma_alpha, tyres[t].sigma_gamma);
        for (k, &u) in ui.iter().enumerate() {
            a0[(ra, nq + k)] = -at(&mech.s0, NU, t, u) / sa;
            a1[(ra, nq + k)] = -at(&mech.s1, NU, t, u) / sa;
        }
        for (j, &q) in qi.iter().enumerate() {
            a0[(ra, j)] = -at(&mech.q0, NQ, t, q) / sa;
            a1[(ra, j)] = -at(&mech.q1, NQ, t, q) / sa;
            a1[(rg, j)] = at(&mech.camber, NQ, t, q) / sg;
        }
        a1[(ra, ra)] = -ONE / sa;
        a1[(rg, rg)] = -ONE / sg;
    }
    if let Some(aero) = &options.aero {
        // aero::apply: damping v C1a, stiffness v^2 K2a, load transfer Bl Lx (Fz2 / Fz0)
        let loads = aero.loads();
        let am = aero_mechanics_complex(&p, h_beta, &loads);
        let c1 = embed(&am.c1, 5, 5, NU, NU);
        let k2 = embed(&am.k2, 5, 3, NU, NQ);
        for i in 0..nu {
            for k in 0..nu {
                let s: C = (0..nu).map(|l| minv[(i, l)] * c1[ui[l] * NU + ui[k]]).sum();
                a1[(nq + i, nq + k)] -= s;
            }
            for (j, &q) in qi.iter().enumerate() {
                let s: C = (0..nu).map(|l| minv[(i, l)] * k2[ui[l] * NQ + q]).sum();
                a2[(nq + i, j)] -= s;
            }
        }
        // Aero::load_coefficients with a complex wheelbase and static loads
        let a = &loads;
        let f2f = -(a.k_a * -a.z_a + a.k_w * -a.z_w + a.k_l * a.x_a + a.c_m) / p.get("w");
        let (f0, f2) = ([fz_r, fz_f], [-a.k_l - f2f, f2f]);
        let mut ratio = [ZERO; N_LOADS];
        for t in 0..2 {
            for row in [FY + t, MZ + t, MX + t] {
                ratio[row] = f2[t] / f0[t];
            }
        }
        let scaled = Cm::from_fn(nu, N_LOADS, |i, k| minv_b[(i, k)] * ratio[k]);
        let (d2, d1) = (&scaled * &lx, &scaled * &linv);
        for i in 0..nu {
            for j in 0..n {
                a2[(nq + i, j)] += d2[(i, j)];
                a1[(nq + i, j)] += d1[(i, j)];
            }
        }
    }
    Ok([am1, a0, a1, a2])
}

/// Row-major entries of a complex matrix (a transpose, not the conjugating adjoint).
fn row_major(m: &Cm) -> Vec<C> {
    m.transpose().as_slice().to_vec()
}

impl Extended {
    /// Exact derivatives `dA_k/dp . d` of the coefficients of `A(v) = A_{-1} / v + A0 +
    /// v A1 + v^2 A2` of [`Extended::with_options`]'s model along each [`Tangent`] `d`, by
    /// the complex step (`crate::complex_step`; Squire & Trapp 1998,
    /// doi:10.1137/S003614459631241X): exact to rounding, no step to choose.
    ///
    /// The inputs are validated as for [`Extended::with_options`]. The aerodynamic and
    /// rider-hinge values enter the model but are not differentiated (a tangent has no
    /// entries for them). `a_inv` is `Some` exactly when a tyre has no lag.
    pub fn state_matrix_derivatives(
        bike: &Bicycle,
        front: &Tyre,
        rear: &Tyre,
        compliance: Option<&Compliance>,
        c_delta: f64,
        options: &ExtendedOptions,
        tangents: &[Tangent],
    ) -> Result<Vec<MatrixDerivatives>> {
        let model = Self::with_options(bike, front, rear, compliance, c_delta, options)?;
        let inputs = Inputs {
            bike,
            front,
            rear,
            compliance,
            c_delta,
            options,
        };
        let no_lag = options.lags.contains(&Lag::None);
        tangents
            .iter()
            .map(|d| {
                let [am1, a0, a1, a2] = complex_coefficients(&inputs, d)?;
                let out = MatrixDerivatives {
                    n: model.n,
                    a0: derivative_of(&row_major(&a0)),
                    a1: derivative_of(&row_major(&a1)),
                    a2: derivative_of(&row_major(&a2)),
                    a_inv: no_lag.then(|| derivative_of(&row_major(&am1))),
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
                        "state matrix derivative has non-finite entries".to_string(),
                    ))
                }
            })
            .collect()
    }
}

#[cfg(test)]
mod tests;
