//! The model side of a response: [`SimModel`] (a state space with its input columns
//! and, for the extended model, the load split), the right-hand side
//! `A(v) x + b u + saturation correction` and the sampled [`Response`].

use super::inputs::{Input, SimSetup};
use super::tyres::{Cubic, MagicFormula, Saturation, Tyres};
use crate::error::{BikestabError, Result};
use crate::extended::{Extended, LoadSplit};
use crate::model::StateSpace;
use crate::params::Bicycle;
use crate::whipple::Canonical;

/// A model ready for time responses: its state space and, for the extended model, the
/// load split that saturating tyres need.
#[derive(Debug, Clone, PartialEq)]
pub struct SimModel {
    pub(super) ss: StateSpace,
    loads: Option<LoadSplit>,
    kind: Kind,
}

#[derive(Debug, Clone, PartialEq)]
enum Kind {
    Whipple { yaw_per_steer_rate: f64 },
    Extended(Box<Extended>),
}

impl SimModel {
    /// The Whipple model of a bicycle (linear tyres only).
    pub fn whipple(bike: &Bicycle) -> Result<Self> {
        let c = Canonical::new(bike)?;
        Ok(Self {
            ss: c.state_space(),
            loads: None,
            kind: Kind::Whipple {
                yaw_per_steer_rate: bike.c * bike.lam.cos() / bike.w,
            },
        })
    }

    /// The extended model (its [`LoadSplit`] enables saturating tyres).
    pub fn extended(model: &Extended) -> Self {
        Self {
            ss: model.state_space(),
            loads: Some(model.load_split().clone()),
            kind: Kind::Extended(Box::new(model.clone())),
        }
    }

    /// The state space `x' = A(v) x + B u`.
    pub fn state_space(&self) -> &StateSpace {
        &self.ss
    }

    /// Number of states.
    pub fn n_states(&self) -> usize {
        self.ss.n
    }

    /// Whether the model has tyre loads (the extended model).
    pub fn has_tyres(&self) -> bool {
        self.loads.is_some()
    }

    /// The input column `b` of a disturbance.
    ///
    /// A lateral force `F` at `(x, z)` on the rear frame has the generalized force
    /// `F dv_P/du_j` (Kane): in the extended model `[1, x, -z, 0, 0]` on
    /// `[v_y, r, phidot, deltadot, betadot]` ([`Extended::lateral_force_input`]); in the
    /// Whipple model, where the yaw rate is `r = (v delta + c deltadot) cos(lam) / w`,
    /// `[-z, x c cos(lam) / w]` on `[phidot, deltadot]`.
    pub fn input_column(&self, input: &Input) -> Vec<f64> {
        let n = self.ss.n;
        let col = |j: usize| (0..n).map(|i| self.ss.b[i * 2 + j]).collect::<Vec<f64>>();
        match (*input, &self.kind) {
            (Input::RollTorque, _) => col(0),
            (Input::SteerTorque, _) => col(1),
            (Input::LateralForce { x, z }, Kind::Extended(m)) => m.lateral_force_input(x, z),
            (Input::LateralForce { x, z }, Kind::Whipple { yaw_per_steer_rate }) => {
                let q = [-z, x * yaw_per_steer_rate];
                (0..n)
                    .map(|i| self.ss.b[2 * i] * q[0] + self.ss.b[2 * i + 1] * q[1])
                    .collect()
            }
        }
    }
}

/// A sampled response.
#[derive(Debug, Clone, PartialEq)]
pub struct Response {
    /// Number of states n.
    pub n: usize,
    /// Sample times `k dt_out` \[s\].
    pub t: Vec<f64>,
    /// States, row-major (samples x n).
    pub x: Vec<f64>,
    /// Tyre loads `Fy_r, Fy_f, Mz_r, Mz_f` [N, N m] (samples x 4, row-major; empty for
    /// the Whipple model), saturated when the tyres are.
    pub tyre_loads: Vec<f64>,
    /// The disturbance `u(t)` at the samples (an impulse reads 0).
    pub input: Vec<f64>,
    /// The speed at the samples [m/s].
    pub speed: Vec<f64>,
    /// Accepted steps (adaptive) or matrix-exponential steps (exact).
    pub steps: usize,
    /// Rejected steps (adaptive).
    pub rejected: usize,
    /// Whether the exact (matrix exponential) path was used.
    pub exact: bool,
}

impl Response {
    /// The time history of state `j`.
    pub fn state(&self, j: usize) -> Vec<f64> {
        self.x.iter().skip(j).step_by(self.n).copied().collect()
    }
}

/// The right-hand side `A(v) x + b u + saturation correction` and its pieces.
pub(super) struct Rhs<'a> {
    pub(super) model: &'a SimModel,
    pub(super) b: Vec<f64>,
    sat: Option<SatRows>,
    cubic: Option<CubicRows>,
    pub(super) a: Vec<f64>,
    v_now: f64,
}

/// The four saturated load rows: `Lx` rows (and their `1/v` parts with a no-lag tyre),
/// `Bl` columns, loads, laws.
struct SatRows {
    lrow: [Vec<f64>; 4],
    lrow_inv: Option<[Vec<f64>; 4]>,
    bcol: [Vec<f64>; 4],
    fz: [f64; 4],
    /// `Fz2` of the normal loads `fz + v^2 fz2` (aerodynamic load transfer; else 0).
    fz2: [f64; 4],
    law: [MagicFormula; 4],
}

/// The cubic slip term `Fz(v) C3 alpha^3` of each tyre's lateral force: the slip rows
/// (`alpha_t = (slip_inv / v + slip) x`), the `Bl` columns of `Fy_r, Fy_f`, `Fz0 C3` and
/// `Fz2 / Fz0` (the aerodynamic load transfer `Fz(v) = Fz0 + v^2 Fz2`; 0 without it).
struct CubicRows {
    slip: [Vec<f64>; 2],
    slip_inv: Option<[Vec<f64>; 2]>,
    bcol: [Vec<f64>; 2],
    coef: [f64; 2],
    transfer: [f64; 2],
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(a, b)| a * b).sum()
}

impl CubicRows {
    fn new(split: &LoadSplit, law: &Cubic) -> Self {
        let (n, nl) = (split.n, LoadSplit::N_LOADS);
        Self {
            slip: split.slip.clone(),
            slip_inv: split.slip_inv.clone(),
            bcol: std::array::from_fn(|k| (0..n).map(|i| split.bl[i * nl + k]).collect()),
            coef: [split.fz[0] * law.c3[0], split.fz[1] * law.c3[1]],
            transfer: [split.fz2[0] / split.fz[0], split.fz2[1] / split.fz[1]],
        }
    }

    /// The cubic part `Fz(v) C3 alpha^3` of tyre `t`'s lateral force at speed `v`, state `x`.
    #[inline]
    fn force(&self, t: usize, v: f64, x: &[f64]) -> f64 {
        let mut alpha = dot(&self.slip[t], x);
        if let Some(inv) = &self.slip_inv {
            alpha += dot(&inv[t], x) / v;
        }
        let c = self.coef[t] * alpha * alpha * alpha;
        if self.transfer[t] == 0.0 {
            c // without aerodynamics: the expression of the static loads, bit for bit
        } else {
            c * (1.0 + v * v * self.transfer[t])
        }
    }
}

impl SatRows {
    fn new(split: &LoadSplit, sat: &Saturation) -> Self {
        let n = split.n;
        let nl = LoadSplit::N_LOADS;
        // rows 0, 1: Fy_r, Fy_f; 2, 3: Mz_r, Mz_f
        let lrow = std::array::from_fn(|k| split.lx[k * n..(k + 1) * n].to_vec());
        let lrow_inv = split
            .lx_inv
            .as_ref()
            .map(|l| std::array::from_fn(|k| l[k * n..(k + 1) * n].to_vec()));
        let bcol = std::array::from_fn(|k| (0..n).map(|i| split.bl[i * nl + k]).collect());
        let fz = [split.fz[0], split.fz[1], split.fz[0], split.fz[1]];
        let fz2 = [split.fz2[0], split.fz2[1], split.fz2[0], split.fz2[1]];
        let law = [sat.force[0], sat.force[1], sat.moment[0], sat.moment[1]];
        Self {
            lrow,
            lrow_inv,
            bcol,
            fz,
            fz2,
            law,
        }
    }

    /// `Fz(v) / Fz0` of load k: the tyre loads at speed v are those of the static loads
    /// (normalised the same way) times it; exactly 1 without aerodynamics.
    #[inline]
    fn scale(&self, k: usize, v: f64) -> f64 {
        1.0 + v * v * self.fz2[k] / self.fz[k]
    }

    /// `(linear, saturated)` load k at speed v, state x.
    #[inline]
    fn load(&self, k: usize, v: f64, x: &[f64]) -> (f64, f64) {
        let mut l: f64 = self.lrow[k].iter().zip(x).map(|(a, b)| a * b).sum();
        if let Some(inv) = &self.lrow_inv {
            l += dot(&inv[k], x) / v;
        }
        (l, self.fz[k] * self.law[k].y(l / self.fz[k]))
    }
}

impl<'a> Rhs<'a> {
    pub(super) fn new(model: &'a SimModel, setup: &SimSetup) -> Result<Self> {
        let (sat, cubic) = match (&setup.tyres, &model.loads) {
            (Tyres::Linear, _) => (None, None),
            (Tyres::Saturating(s), Some(split)) => (Some(SatRows::new(split, s)), None),
            (Tyres::Cubic(c), Some(split)) => (None, Some(CubicRows::new(split, c))),
            (Tyres::Saturating(_) | Tyres::Cubic(_), None) => {
                return Err(BikestabError::UnknownParameter {
                    name: match setup.tyres {
                        Tyres::Cubic(_) => "cubic",
                        _ => "saturating",
                    }
                    .to_string(),
                    allowed: "tyres = linear (the Whipple model has no tyres)".to_string(),
                })
            }
        };
        let n = model.ss.n;
        let mut a = vec![0.0; n * n];
        let v0 = setup.speed.at(0.0);
        model.ss.state_matrix_into(v0, &mut a);
        Ok(Self {
            model,
            b: model.input_column(&setup.input),
            sat,
            cubic,
            a,
            v_now: v0,
        })
    }

    #[inline]
    pub(super) fn eval(&mut self, v: f64, u: f64, x: &[f64], dx: &mut [f64]) {
        let n = self.model.ss.n;
        if v != self.v_now {
            self.model.ss.state_matrix_into(v, &mut self.a);
            self.v_now = v;
        }
        for i in 0..n {
            let row = &self.a[i * n..(i + 1) * n];
            let mut s = self.b[i] * u;
            for j in 0..n {
                s += row[j] * x[j];
            }
            dx[i] = s;
        }
        if let Some(sat) = &self.sat {
            for k in 0..4 {
                let (l, y) = sat.load(k, v, x);
                let d = (y - l) * sat.scale(k, v);
                if d != 0.0 {
                    for (o, b) in dx.iter_mut().zip(&sat.bcol[k]) {
                        *o += b * d;
                    }
                }
            }
        }
        if let Some(cubic) = &self.cubic {
            for t in 0..2 {
                let d = cubic.force(t, v, x);
                for (o, b) in dx.iter_mut().zip(&cubic.bcol[t]) {
                    *o += b * d;
                }
            }
        }
    }

    /// The tyre loads `Fy_r, Fy_f, Mz_r, Mz_f` at speed `v`, state `x`, appended to `out`.
    pub(super) fn tyre_loads(&self, v: f64, x: &[f64], out: &mut Vec<f64>) {
        if let Some(split) = &self.model.loads {
            let n = split.n;
            for k in 0..4 {
                let mut l: f64 = split.lx[k * n..(k + 1) * n]
                    .iter()
                    .zip(x)
                    .map(|(a, b)| a * b)
                    .sum();
                if let Some(inv) = &split.lx_inv {
                    l += dot(&inv[k * n..(k + 1) * n], x) / v;
                }
                let scale = 1.0 + v * v * split.fz2[k % 2] / split.fz[k % 2];
                out.push(match (&self.sat, &self.cubic) {
                    (Some(s), _) => s.fz[k] * s.law[k].y(l / s.fz[k]) * scale,
                    (None, Some(c)) if k < 2 => l * scale + c.force(k, v, x),
                    _ => l * scale,
                });
            }
        }
    }
}
