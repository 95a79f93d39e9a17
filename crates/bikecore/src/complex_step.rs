//! Exact first derivatives of the state matrices by the complex step.
//!
//! For a real-analytic `A(p)`, `dA/dp . d = Im A(p + i h d) / h + O(h^2)` (Squire & Trapp
//! 1998, doi:10.1137/S003614459631241X; Martins, Sturdza & Alonso 2003,
//! doi:10.1145/838250.838251): no difference of two evaluations is taken, so there is no
//! subtractive cancellation and with `h =` [`STEP`] `= 1e-30` the truncation error
//! `O(h^2)` is far below rounding. The derivative is exact to machine precision.
//!
//! The model is evaluated on `Complex64` by twins of the f64 code that share its
//! expressions (the generated mechanics print both, `tools/derive_extended.py`); the f64
//! code is not touched, so every f64 result keeps its bits. Only operations that are
//! complex-analytic appear in the twins (`+ - * /`, integer powers, `sqrt`, `sin`, `cos`,
//! and an LU inverse: a Cholesky factorisation conjugates and would break the step).

use num_complex::Complex64;

use crate::error::{BikestabError, Result};
use crate::params::{Bicycle, Compliance, Tyre};

/// The complex step `h` of `dA/dp . d = Im A(p + i h d) / h`.
pub const STEP: f64 = 1e-30;

/// A direction `d` in the inputs of a model: the derivative computed is `dA/dp . d`.
///
/// Entries in the order of [`Bicycle::NAMES`] (26), [`Tyre::NAMES`] (7, front and rear),
/// [`Compliance::NAMES`] (3) and the steering damper `c_delta`; e.g. the unit vector of one
/// parameter gives its partial derivative, and `1` on `C_alpha` of both tyres the
/// derivative with respect to a `C_alpha` shared by both. The Whipple model reads only
/// `bike`; a rigid front frame does not read `compliance`, a no-lag tyre not its
/// relaxation lengths.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Tangent {
    /// Bicycle parameters, order [`Bicycle::NAMES`].
    pub bike: [f64; 26],
    /// Front tyre, order [`Tyre::NAMES`].
    pub front: [f64; 7],
    /// Rear tyre, order [`Tyre::NAMES`].
    pub rear: [f64; 7],
    /// Compliance `k_beta, c_beta, h_beta`, order [`Compliance::NAMES`].
    pub compliance: [f64; 3],
    /// Steering damper `c_delta`.
    pub c_delta: f64,
}

impl Tangent {
    /// Number of entries of a flat tangent ([`Tangent::from_slice`]): 26 + 7 + 7 + 3 + 1.
    pub const LEN: usize = 44;

    /// From the flat layout of the type documentation (length [`Tangent::LEN`], finite).
    pub fn from_slice(values: &[f64]) -> Result<Self> {
        if values.len() != Self::LEN {
            return Err(BikestabError::Shape(format!(
                "a tangent needs {} values (26 bicycle, 7 front tyre, 7 rear tyre, 3 \
                 compliance, c_delta), got {}",
                Self::LEN,
                values.len()
            )));
        }
        if let Some(bad) = values.iter().find(|x| !x.is_finite()) {
            return Err(BikestabError::invalid(
                "tangent",
                *bad,
                "every entry of a tangent must be finite",
            ));
        }
        let mut t = Self::default();
        t.bike.copy_from_slice(&values[..26]);
        t.front.copy_from_slice(&values[26..33]);
        t.rear.copy_from_slice(&values[33..40]);
        t.compliance.copy_from_slice(&values[40..43]);
        t.c_delta = values[43];
        Ok(t)
    }

    /// The unit tangent of the bicycle parameter `name` (an error naming it if unknown).
    pub fn bicycle(name: &str) -> Result<Self> {
        let mut t = Self::default();
        t.bike[index(Bicycle::NAMES, name)?] = 1.0;
        Ok(t)
    }
}

fn index(names: &[&str], name: &str) -> Result<usize> {
    names
        .iter()
        .position(|n| *n == name)
        .ok_or_else(|| BikestabError::UnknownParameter {
            name: name.to_string(),
            allowed: names.join(", "),
        })
}

/// The derivatives `dA_k/dp . d` of the coefficients of `A(v) = A_{-1} / v + A0 + v A1 +
/// v^2 A2` along one [`Tangent`] (row-major `n x n`).
#[derive(Debug, Clone, PartialEq)]
pub struct MatrixDerivatives {
    /// Number of states.
    pub n: usize,
    /// `dA0`.
    pub a0: Vec<f64>,
    /// `dA1`.
    pub a1: Vec<f64>,
    /// `dA2`.
    pub a2: Vec<f64>,
    /// `dA_{-1}` (a model with a no-lag tyre), None otherwise.
    pub a_inv: Option<Vec<f64>>,
}

/// `Im z / h` of every entry: the derivative of the complex step.
pub(crate) fn derivative_of(z: &[Complex64]) -> Vec<f64> {
    z.iter().map(|c| c.im / STEP).collect()
}

/// `x + i h t`.
pub(crate) fn stepped(x: f64, t: f64) -> Complex64 {
    Complex64::new(x, STEP * t)
}

/// A bicycle with complex parameters `p + i h d` (the generated twins read it by name).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct ComplexBicycle {
    values: Vec<Complex64>,
}

impl ComplexBicycle {
    /// `bike + i h tangent` (order [`Bicycle::NAMES`]).
    pub(crate) fn new(bike: &Bicycle, tangent: &[f64; 26]) -> Self {
        let values = bike
            .to_vec()
            .iter()
            .zip(tangent)
            .map(|(&x, &t)| stepped(x, t))
            .collect();
        Self { values }
    }

    /// The parameter called `name` (one of [`Bicycle::NAMES`]; the generated code asks
    /// only for those).
    pub(crate) fn get(&self, name: &str) -> Complex64 {
        match Bicycle::NAMES.iter().position(|n| *n == name) {
            Some(i) => self.values[i],
            None => unreachable!("no bicycle parameter {name}"),
        }
    }

    /// [`Bicycle::total_mass`].
    pub(crate) fn total_mass(&self) -> Complex64 {
        self.get("mR") + self.get("mB") + self.get("mH") + self.get("mF")
    }

    /// [`Bicycle::static_loads`]: `(rear, front)` \[N\].
    pub(crate) fn static_loads(&self) -> (Complex64, Complex64) {
        let b = |n| self.get(n);
        let mt = self.total_mass();
        let xt = (b("xB") * b("mB") + b("xH") * b("mH") + b("w") * b("mF")) / mt;
        let front = mt * b("g") * xt / b("w");
        (mt * b("g") - front, front)
    }
}

/// A tyre `t + i h d` by field ([`Tyre::NAMES`]).
#[derive(Debug, Clone, Copy, PartialEq)]
#[allow(non_snake_case)]
pub(crate) struct ComplexTyre {
    pub C_alpha: Complex64,
    pub C_gamma: Complex64,
    pub C_Malpha: Complex64,
    pub C_Mgamma: Complex64,
    pub C_Mx: Complex64,
    pub sigma_alpha: Complex64,
    pub sigma_gamma: Complex64,
}

impl ComplexTyre {
    pub(crate) fn new(t: &Tyre, d: &[f64; 7]) -> Self {
        let v = t.to_vec();
        let at = |name: &str| {
            let i = Tyre::NAMES.iter().position(|n| *n == name).unwrap_or(0);
            stepped(v[i], d[i])
        };
        Self {
            C_alpha: at("C_alpha"),
            C_gamma: at("C_gamma"),
            C_Malpha: at("C_Malpha"),
            C_Mgamma: at("C_Mgamma"),
            C_Mx: at("C_Mx"),
            sigma_alpha: at("sigma_alpha"),
            sigma_gamma: at("sigma_gamma"),
        }
    }
}

/// A compliance `k + i h d` by field ([`Compliance::NAMES`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct ComplexCompliance {
    pub k_beta: Complex64,
    pub c_beta: Complex64,
    pub h_beta: Complex64,
}

impl ComplexCompliance {
    pub(crate) fn new(k: &Compliance, d: &[f64; 3]) -> Self {
        let v = k.to_vec();
        let at = |name: &str| {
            let i = Compliance::NAMES
                .iter()
                .position(|n| *n == name)
                .unwrap_or(0);
            stepped(v[i], d[i])
        };
        Self {
            k_beta: at("k_beta"),
            c_beta: at("c_beta"),
            h_beta: at("h_beta"),
        }
    }
}
