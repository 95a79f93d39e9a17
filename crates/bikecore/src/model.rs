//! The common linear state-space form of every model:
//!
//! `x' = A(v) x + B u`, `A(v) = A0 + v A1 + v^2 A2` (+ `A_{-1} / v` when the model has an
//! [`InverseSpeed`] term),
//!
//! with the state and input names of the model. The optional `A_{-1} / v` term comes from
//! no-lag (quasi-static) tyres, whose slip angle is `alpha = -s / v`
//! ([`crate::extended::Lag::None`]); such a model is defined for `v >= v_min > 0` only
//! ([`StateSpace::check_speeds`]). Both the Whipple model (where
//! `A0 = [[0, I], [-g M^-1 K0, 0]]`, `A1 = [[0, 0], [0, -M^-1 C1]]`,
//! `A2 = [[0, 0], [-M^-1 K2, 0]]`) and the extended model have this form, so every
//! downstream layer (eigenvalues, mode tracking, indexes, time responses) works on a
//! [`StateSpace`] and a new speed costs one assembly.

use crate::error::{BikestabError, Result};
use crate::whipple::{Canonical, INPUT_NAMES, STATE_NAMES};

/// Below this speed magnitude [m/s] the eigenvalue solvers may use the exact `v = 0`
/// limit ([`StateSpace::eigen_speed`]): `1e-30`.
pub const TINY_SPEED: f64 = 1e-30;

/// The `A_{-1} / v` term of a state matrix and the smallest speed where it is valid.
///
/// `A(v) = A_{-1} / v + A0 + v A1 + v^2 A2` for `v >= v_min`; the model is singular at
/// `v = 0` (for no-lag tyres the tyre forces become the no-slip constraint there).
#[derive(Debug, Clone, PartialEq)]
pub struct InverseSpeed {
    /// `A_{-1}`, row-major n x n.
    pub a: Vec<f64>,
    /// Smallest speed [m/s] the model accepts (> 0); every face refuses speeds below it.
    pub v_min: f64,
}

/// A linear model whose state matrix is a quadratic polynomial in the forward speed,
/// optionally plus a term in `1 / v` ([`InverseSpeed`]).
#[derive(Debug, Clone, PartialEq)]
pub struct StateSpace {
    /// Number of states n.
    pub n: usize,
    /// State names in state order.
    pub state_names: Vec<&'static str>,
    /// Input names in input order.
    pub input_names: Vec<&'static str>,
    /// `[A0, A1, A2]`, each row-major n x n.
    pub a: [Vec<f64>; 3],
    /// Input matrix B, row-major n x m (m = number of inputs).
    pub b: Vec<f64>,
    /// The `A_{-1} / v` term (None for every model without no-lag tyres: then `A(v)` is
    /// the quadratic polynomial alone, evaluated by the same expression as before).
    pub inverse: Option<InverseSpeed>,
    /// The speed \[m/s\] from which the model does not hold (with aerodynamics: where the
    /// load transfer leaves a normal load at zero, `Extended::speed_limit`); speeds must be
    /// `>= 0` and below it. None: no such limit.
    pub speed_limit: Option<f64>,
}

impl StateSpace {
    /// Build and check the shapes.
    pub fn new(
        state_names: Vec<&'static str>,
        input_names: Vec<&'static str>,
        a: [Vec<f64>; 3],
        b: Vec<f64>,
    ) -> Result<Self> {
        let n = state_names.len();
        if a.iter().any(|m| m.len() != n * n) || b.len() != n * input_names.len() {
            return Err(BikestabError::Shape(format!(
                "state space with {n} states and {} inputs needs {n}x{n} A matrices and an {n}x{} B",
                input_names.len(),
                input_names.len()
            )));
        }
        Ok(Self {
            n,
            state_names,
            input_names,
            a,
            b,
            inverse: None,
            speed_limit: None,
        })
    }

    /// The same model with an `A_{-1} / v` term valid for `v >= v_min`.
    ///
    /// # Errors
    /// [`BikestabError::Shape`] unless `a_inv` is n x n; [`BikestabError::InvalidParameter`]
    /// unless `v_min` is finite and > 0.
    pub fn with_inverse(mut self, a_inv: Vec<f64>, v_min: f64) -> Result<Self> {
        if a_inv.len() != self.n * self.n {
            return Err(BikestabError::Shape(format!(
                "the 1/v term of a state space with {} states needs {} entries, got {}",
                self.n,
                self.n * self.n,
                a_inv.len()
            )));
        }
        if !(v_min.is_finite() && v_min > 0.0) {
            return Err(BikestabError::invalid(
                "v_min",
                v_min,
                "the smallest speed of a model with a 1/v term must be finite and > 0",
            ));
        }
        self.inverse = Some(InverseSpeed { a: a_inv, v_min });
        Ok(self)
    }

    /// The smallest speed [m/s] this model accepts: `Some(v_min)` with a `1/v` term,
    /// `None` (every finite speed, negative ones included) without.
    pub fn speed_floor(&self) -> Option<f64> {
        self.inverse.as_ref().map(|t| t.v_min)
    }

    /// Every speed of `speeds` lies in the model's domain: `v >= v_min` for a model with
    /// a `1/v` term (negative speeds are refused: the slip angle `-s/v` of a no-lag tyre
    /// is defined for forward rolling), `0 <= v <` [`StateSpace::speed_limit`] for a model
    /// with such a limit, anything otherwise. The error names `name`, the
    /// first speed outside and the allowed range, so that every face refuses it before
    /// any computation.
    pub fn check_speeds(&self, name: &str, speeds: &[f64]) -> Result<()> {
        if let Some(limit) = self.speed_limit {
            if let Some(&v) = speeds
                .iter()
                .find(|&&v| v.is_nan() || !(0.0..limit).contains(&v))
            {
                return Err(BikestabError::invalid(
                    name,
                    v,
                    format!(
                        "with aerodynamics speeds must be >= 0 (the drag is -k v |v|) and below \
                         {} m/s, where the load transfer leaves a normal load at zero",
                        crate::error::short(limit)
                    ),
                ));
            }
        }
        let Some(v_min) = self.speed_floor() else {
            return Ok(());
        };
        match speeds.iter().find(|&&v| v.is_nan() || v < v_min) {
            None => Ok(()),
            Some(&v) => Err(BikestabError::invalid(
                name,
                v,
                format!(
                    "this model has no-lag tyres (slip angle -s/v, singular at v = 0): speeds \
                     must be >= v_min = {} m/s (forward rolling; negative speeds and the \
                     no-slip limit v -> 0 are not part of it)",
                    crate::error::short(v_min)
                ),
            )),
        }
    }

    /// Number of inputs m.
    pub fn n_inputs(&self) -> usize {
        self.input_names.len()
    }

    /// `A(v) = A0 + v A1 + v^2 A2` (`+ A_{-1} / v` with an [`InverseSpeed`] term) into
    /// `out` (row-major, n x n), without allocating.
    #[inline]
    pub fn state_matrix_into(&self, v: f64, out: &mut [f64]) {
        let [a0, a1, a2] = &self.a;
        for (k, o) in out.iter_mut().enumerate().take(self.n * self.n) {
            *o = a0[k] + v * (a1[k] + v * a2[k]);
        }
        if let Some(t) = &self.inverse {
            for (o, am1) in out.iter_mut().zip(&t.a) {
                *o += am1 / v;
            }
        }
    }

    /// The speed at which the eigenvalues of `A(v)` are computed: `v` itself, or exactly
    /// `0` when `|v| <` [`TINY_SPEED`] and `||v A1 + v^2 A2||_max <= ULP^2 ||A0||_max`
    /// (`ULP = 2^-52`).
    ///
    /// Replacing `A(v)` by `A(0)` is then a perturbation `||E|| <= ULP^2 ||A||`, far below
    /// the backward error `~ULP ||A||` of the QR iteration itself, so the eigenvalues are
    /// as right as at any other speed (Golub & Van Loan, *Matrix Computations*, 4th ed.,
    /// sec. 7.2 and 7.5.6); computed at the tiny speed instead, the entries `~v` of the
    /// relaxation rows (1e-291 <= |v| <= 1e-149) are too small for the deflation test and
    /// too large for its absolute floor, and the QR iteration did not converge. Speeds
    /// `|v| >= 1e-30` are returned unchanged (bit-identical results there).
    pub fn eigen_speed(&self, v: f64) -> f64 {
        if v.is_nan() || v.abs() >= TINY_SPEED || v == 0.0 || self.inverse.is_some() {
            return v;
        }
        let max = |m: &[f64]| m.iter().fold(0.0_f64, |s, x| s.max(x.abs()));
        let [a0, a1, a2] = &self.a;
        let ulp = f64::EPSILON;
        if v.abs() * (max(a1) + v.abs() * max(a2)) <= ulp * ulp * max(a0) {
            0.0
        } else {
            v
        }
    }

    /// `A(v)` as a new row-major vector.
    pub fn state_matrix(&self, v: f64) -> Vec<f64> {
        let mut out = vec![0.0; self.n * self.n];
        self.state_matrix_into(v, &mut out);
        out
    }

    /// `dA/dv = A1 + 2 v A2` (`- A_{-1} / v^2` with an [`InverseSpeed`] term; row-major),
    /// for eigenvalue derivatives and predictors.
    pub fn state_matrix_derivative(&self, v: f64) -> Vec<f64> {
        let mut d: Vec<f64> = self.a[1]
            .iter()
            .zip(&self.a[2])
            .map(|(a1, a2)| a1 + 2.0 * v * a2)
            .collect();
        if let Some(t) = &self.inverse {
            for (o, am1) in d.iter_mut().zip(&t.a) {
                *o -= am1 / (v * v);
            }
        }
        d
    }

    /// Index of a state by name.
    pub fn state_index(&self, name: &str) -> Option<usize> {
        self.state_names.iter().position(|s| *s == name)
    }
}

impl Canonical {
    /// The Whipple model as a [`StateSpace`] with states `phi, delta, phidot, deltadot`
    /// and inputs `Tphi, Tdelta`.
    pub fn state_space(&self) -> StateSpace {
        let a0m = self.state_matrix(0.0);
        let flat = |m: [[f64; 4]; 4]| m.iter().flatten().copied().collect::<Vec<f64>>();
        let a0 = flat(a0m);
        // A1 holds only the -M^-1 C1 block, A2 only the -M^-1 K2 block.
        let mut a1 = vec![0.0; 16];
        let mut a2 = vec![0.0; 16];
        let c = self.velocity_blocks();
        for i in 0..2 {
            for j in 0..2 {
                a1[(2 + i) * 4 + 2 + j] = c.0[i][j];
                a2[(2 + i) * 4 + j] = c.1[i][j];
            }
        }
        let b = self.input_matrix().iter().flatten().copied().collect();
        StateSpace {
            n: 4,
            state_names: STATE_NAMES.to_vec(),
            input_names: INPUT_NAMES.to_vec(),
            a: [a0, a1, a2],
            b,
            inverse: None,
            speed_limit: None,
        }
    }

    /// `(-M^-1 C1, -M^-1 K2)`: the blocks of A multiplying v and v^2.
    fn velocity_blocks(&self) -> ([[f64; 2]; 2], [[f64; 2]; 2]) {
        let [[a, b], [c, d]] = self.m;
        let det = a * d - b * c;
        let minv = [[d / det, -b / det], [-c / det, a / det]];
        let mut c1 = [[0.0; 2]; 2];
        let mut k2 = [[0.0; 2]; 2];
        for i in 0..2 {
            for j in 0..2 {
                for l in 0..2 {
                    c1[i][j] -= minv[i][l] * self.c1[l][j];
                    k2[i][j] -= minv[i][l] * self.k2[l][j];
                }
            }
        }
        (c1, k2)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::Bicycle;

    #[test]
    fn whipple_state_space_reassembles_the_state_matrix() {
        let c = Canonical::new(&Bicycle::benchmark()).unwrap();
        let ss = c.state_space();
        for v in [0.0, 0.7, 4.3, 9.0] {
            let want: Vec<f64> = c.state_matrix(v).iter().flatten().copied().collect();
            let got = ss.state_matrix(v);
            for k in 0..16 {
                assert!(
                    (got[k] - want[k]).abs() <= 1e-13 * (1.0 + want[k].abs()),
                    "v={v} k={k}"
                );
            }
        }
        assert_eq!(ss.state_index("deltadot"), Some(3));
    }
}
