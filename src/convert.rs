//! Array conversion between numpy and bikecore's parameter types.
//!
//! One extended model is built from its parts in [`extended_model`]; a batch of parameter
//! sets arrives as one [`ParameterSets`] (a dict of stacked arrays) instead of five loose
//! arguments, and becomes bicycles, extended models or the state spaces of a
//! [`ModelKind`] here.

use crate::options::Wrap;
use bikecore::extended::rider::RiderLean;
use bikecore::extended::ExtendedOptions;
use bikecore::model::StateSpace;
use bikecore::study::ModelKind;
use bikecore::whipple::Canonical;
use bikecore::{Aero, Bicycle, BikestabError, Compliance, Extended, Tyre};
use numpy::ndarray::{Array2, ArrayView2};
use numpy::{PyReadonlyArray1, PyReadonlyArray2};
use pyo3::exceptions::{PyKeyError, PyTypeError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// Bicycles from a `(n, 26)` float array in the order of `Bicycle::NAMES`, validated; a
/// `(n, 27)` array carries each set's `Bicycle::triangle_tolerance` \[kg m^2\] in its last
/// column (measured inertias accepted within measurement error; `inf`: inertias that need
/// not be a rigid body's; 26 columns: 0).
pub fn bicycles(params: &PyReadonlyArray2<'_, f64>) -> bikecore::Result<Vec<Bicycle>> {
    bicycles_of(params.as_array())
}

fn bicycles_of(a: ArrayView2<'_, f64>) -> bikecore::Result<Vec<Bicycle>> {
    let n = Bicycle::NAMES.len();
    if a.ncols() != n && a.ncols() != n + 1 {
        return Err(BikestabError::Shape(format!(
            "bicycle parameters must have shape (n, {n}) in the order {}, or (n, {}) with the \
             triangle tolerance last, got {:?}",
            Bicycle::NAMES.join(", "),
            n + 1,
            a.shape()
        )));
    }
    a.rows()
        .into_iter()
        .map(|r| bicycle_row(&r.to_vec()))
        .collect()
}

/// One bicycle from its 26 values, or 26 values and its triangle tolerance; validated.
pub fn bicycle_row(row: &[f64]) -> bikecore::Result<Bicycle> {
    match row.split_at_checked(Bicycle::NAMES.len()) {
        Some((values, [tol])) => Bicycle::from_slice_with_tolerance(values, *tol),
        _ => Bicycle::from_slice(row),
    }
}

/// A `[[f64; C]; R]` as an ndarray.
pub fn mat<const R: usize, const C: usize>(m: &[[f64; C]; R]) -> Array2<f64> {
    Array2::from_shape_fn((R, C), |(i, j)| m[i][j])
}

/// The extended model of a validated bicycle, front and rear tyre values (order
/// `Tyre::NAMES`), compliance values (order `Compliance::NAMES`, None: rigid front), a
/// steering damper and the options (the lag of each tyre `[rear, front]`, optional
/// aerodynamics and an optional rider-lean hinge: [`Extended::with_options`]); tyre
/// errors are prefixed `front tyre` / `rear tyre`.
/// A no-lag tyre's relaxation lengths are not used (any finite or NaN value is accepted
/// there).
pub fn extended_model(
    bike: &Bicycle,
    front: &[f64],
    rear: &[f64],
    compliance: Option<&[f64]>,
    c_delta: f64,
    options: &ExtendedOptions,
) -> bikecore::Result<Extended> {
    let (front, rear, comp) = extended_parts(front, rear, compliance, options.lags)?;
    Extended::with_options(bike, &front, &rear, comp.as_ref(), c_delta, options)
}

/// The front and rear tyre and the compliance of [`extended_model`] from their values
/// (a no-lag tyre's relaxation lengths read as 1 m: not used); tyre errors prefixed.
pub fn extended_parts(
    front: &[f64],
    rear: &[f64],
    compliance: Option<&[f64]>,
    lags: [bikecore::extended::Lag; 2],
) -> bikecore::Result<(Tyre, Tyre, Option<Compliance>)> {
    let tyre = |v: &[f64], lag, which: &str| {
        let mut v = v.to_vec();
        if lag == bikecore::extended::Lag::None && v.len() == Tyre::NAMES.len() {
            // sigma_alpha, sigma_gamma: not part of a no-lag tyre
            let n = v.len();
            v[n - 2] = 1.0;
            v[n - 1] = 1.0;
        }
        Tyre::from_slice(&v).map_err(|e| e.prefixed(which))
    };
    let front = tyre(front, lags[1], "front tyre")?;
    let rear = tyre(rear, lags[0], "rear tyre")?;
    let comp = compliance.map(Compliance::from_slice).transpose()?;
    Ok((front, rear, comp))
}

/// The names of the rider-lean values in the order [`rider_row`] reads them.
pub const RIDER_NAMES: [&str; 10] = [
    "mass",
    "x",
    "z",
    "ixx",
    "iyy",
    "izz",
    "ixz",
    "hinge_height",
    "stiffness",
    "damping",
];

/// A [`RiderLean`] from its 10 values in the order [`RIDER_NAMES`] (validated by the model).
pub fn rider_row(row: &[f64]) -> bikecore::Result<RiderLean> {
    match *row {
        [mass, x, z, ixx, iyy, izz, ixz, hinge_height, stiffness, damping] => Ok(RiderLean {
            mass,
            x,
            z,
            ixx,
            iyy,
            izz,
            ixz,
            hinge_height,
            stiffness,
            damping,
        }),
        _ => Err(BikestabError::Shape(format!(
            "rider_lean needs {} values ({}), got {}",
            RIDER_NAMES.len(),
            RIDER_NAMES.join(", "),
            row.len()
        ))),
    }
}

/// The names of the aerodynamic values in the order [`aero_row`] reads them.
pub const AERO_NAMES: [&str; 9] = [
    "rho",
    "cd_area",
    "x",
    "z",
    "windshield_cd_area",
    "windshield_x",
    "windshield_z",
    "cl_area",
    "cm_volume",
];

/// An [`Aero`] from its 9 values in the order [`AERO_NAMES`] (validated by the model).
pub fn aero_row(row: &[f64]) -> bikecore::Result<Aero> {
    match *row {
        [rho, cd_area, x, z, windshield_cd_area, windshield_x, windshield_z, cl_area, cm_volume] => {
            Ok(Aero {
                rho,
                cd_area,
                x,
                z,
                windshield_cd_area,
                windshield_x,
                windshield_z,
                cl_area,
                cm_volume,
            })
        }
        _ => Err(BikestabError::Shape(format!(
            "aero needs {} values ({}), got {}",
            AERO_NAMES.len(),
            AERO_NAMES.join(", "),
            row.len()
        ))),
    }
}

/// The single element of a batch that must hold exactly one (`what` names it in the error).
fn exactly_one<T>(mut v: Vec<T>, what: &str) -> bikecore::Result<T> {
    match v.len() {
        1 => Ok(v.remove(0)),
        n => Err(BikestabError::Shape(format!(
            "expected one {what}, got {n}"
        ))),
    }
}

/// The one bicycle of a `(1, 26)` parameter array.
pub fn one_bicycle(params: &PyReadonlyArray2<'_, f64>) -> bikecore::Result<Bicycle> {
    exactly_one(bicycles(params)?, "bicycle")
}

/// The keys of a [`ParameterSets`] dict.
pub const PARAMETER_SET_KEYS: [&str; 8] = [
    "bikes",
    "front",
    "rear",
    "compliance",
    "c_delta",
    "lags",
    "aero",
    "rider",
];

/// Stacked parameter sets, row `i` of every array being set `i`: a dict with `bikes`
/// `(n, 26)` and, for the models with tyres, `front` and `rear` `(n, 7)`, `compliance`
/// `(n, 3)` or None (rigid front) and `c_delta` `(n,)` (the dict of
/// `bikestab.studies.parameter_arrays`), `lags`, the `(front, rear)` lag of the tyres
/// of every set (`"relaxation"` or `"none"`; None: both relaxation), and `aero`, `(1, 9)`
/// (the same for every set) or `(n, 9)` aerodynamic values ([`AERO_NAMES`]; None: no
/// aerodynamics), and `rider`, `(1, 10)` or `(n, 10)` rider-lean values ([`RIDER_NAMES`];
/// None: a rigid rider). Absent keys count as None.
pub struct ParameterSets<'py> {
    bikes: PyReadonlyArray2<'py, f64>,
    front: Option<PyReadonlyArray2<'py, f64>>,
    rear: Option<PyReadonlyArray2<'py, f64>>,
    compliance: Option<PyReadonlyArray2<'py, f64>>,
    c_delta: Option<PyReadonlyArray1<'py, f64>>,
    /// `[rear, front]`, the order of [`extended_model`].
    lags: [bikecore::extended::Lag; 2],
    /// The aerodynamics of every set: `(1, 9)` or `(n, 9)` values in the order
    /// [`AERO_NAMES`], or None.
    aero: Option<PyReadonlyArray2<'py, f64>>,
    /// The rider's lean hinge of every set: `(1, 10)` or `(n, 10)` values in the order
    /// [`RIDER_NAMES`], or None.
    rider: Option<PyReadonlyArray2<'py, f64>>,
}

fn item<'py, T: for<'a> FromPyObject<'a, 'py, Error = PyErr>>(
    d: &Bound<'py, PyDict>,
    key: &str,
) -> PyResult<Option<T>> {
    match d.get_item(key)? {
        Some(v) if !v.is_none() => v.extract::<T>().map(Some).map_err(|e| {
            PyTypeError::new_err(format!("parameter sets {key:?}: {}", e.value(d.py())))
        }),
        _ => Ok(None),
    }
}

impl<'a, 'py> FromPyObject<'a, 'py> for ParameterSets<'py> {
    type Error = PyErr;

    fn extract(obj: Borrowed<'a, 'py, PyAny>) -> PyResult<Self> {
        let d = obj.cast::<PyDict>().map_err(|_| {
            PyTypeError::new_err(format!(
                "parameter sets must be a dict with keys {}",
                PARAMETER_SET_KEYS.join(", ")
            ))
        })?;
        if let Some(k) = d.keys().iter().find(|k| {
            !k.extract::<&str>()
                .is_ok_and(|k| PARAMETER_SET_KEYS.contains(&k))
        }) {
            return Err(PyKeyError::new_err(format!(
                "parameter sets: unknown key {k}; allowed: {}",
                PARAMETER_SET_KEYS.join(", ")
            )));
        }
        let bikes = item(&d, "bikes")?
            .ok_or_else(|| PyKeyError::new_err("parameter sets need 'bikes' (n, 26)"))?;
        Ok(ParameterSets {
            bikes,
            front: item(&d, "front")?,
            rear: item(&d, "rear")?,
            compliance: item(&d, "compliance")?,
            c_delta: item(&d, "c_delta")?,
            lags: match item::<(Wrap<bikecore::extended::Lag>, Wrap<bikecore::extended::Lag>)>(
                &d, "lags",
            )? {
                Some((front, rear)) => [rear.0, front.0],
                None => [bikecore::extended::Lag::Relaxation; 2],
            },
            aero: item(&d, "aero")?,
            rider: item(&d, "rider")?,
        })
    }
}

impl ParameterSets<'_> {
    /// The validated bicycles.
    pub fn bicycles(&self) -> bikecore::Result<Vec<Bicycle>> {
        bicycles(&self.bikes)
    }

    /// The extended models (rigid front where `compliance` is None).
    pub fn extended(&self) -> bikecore::Result<Vec<Extended>> {
        self.extended_with(self.compliance.as_ref())
    }

    fn extended_with(
        &self,
        compliance: Option<&PyReadonlyArray2<'_, f64>>,
    ) -> bikecore::Result<Vec<Extended>> {
        let b = self.bicycles()?;
        let n = b.len();
        let shape_error = || {
            BikestabError::Shape(format!(
                "extended model batch of {n} bicycles needs front and rear tyres ({n}, {}), compliance ({n}, {}) \
                 or None and c_delta ({n},)",
                Tyre::NAMES.len(),
                Compliance::NAMES.len()
            ))
        };
        let (Some(f), Some(r), Some(c)) = (&self.front, &self.rear, &self.c_delta) else {
            return Err(shape_error());
        };
        let (f, r, c) = (f.as_array(), r.as_array(), c.as_array());
        let k = compliance.map(|k| k.as_array());
        let rows_ok = f.nrows() == n
            && r.nrows() == n
            && c.len() == n
            && k.as_ref().is_none_or(|k| k.nrows() == n);
        if !rows_ok || f.ncols() != Tyre::NAMES.len() || r.ncols() != Tyre::NAMES.len() {
            return Err(shape_error());
        }
        let rows = |a: &Option<PyReadonlyArray2<'_, f64>>, what: &str, m: usize| {
            let Some(a) = a else {
                return Ok(None);
            };
            let a = a.as_array();
            if a.ncols() != m || !(a.nrows() == 1 || a.nrows() == n) {
                return Err(BikestabError::Shape(format!(
                    "extended model batch of {n} sets needs {what} (1, {m}) or ({n}, {m}), got ({}, {})",
                    a.nrows(),
                    a.ncols(),
                )));
            }
            Ok(Some(
                a.rows().into_iter().map(|r| r.to_vec()).collect::<Vec<_>>(),
            ))
        };
        let aero: Vec<Aero> = rows(&self.aero, "aero", AERO_NAMES.len())?
            .unwrap_or_default()
            .iter()
            .map(|r| aero_row(r))
            .collect::<bikecore::Result<_>>()?;
        let rider: Vec<RiderLean> = rows(&self.rider, "rider", RIDER_NAMES.len())?
            .unwrap_or_default()
            .iter()
            .map(|r| rider_row(r))
            .collect::<bikecore::Result<_>>()?;
        (0..n)
            .map(|i| {
                let comp = k.as_ref().map(|k| k.row(i).to_vec());
                extended_model(
                    &b[i],
                    &f.row(i).to_vec(),
                    &r.row(i).to_vec(),
                    comp.as_deref(),
                    c[i],
                    &ExtendedOptions {
                        lags: self.lags,
                        aero: aero.get(i).or(aero.first()).copied(),
                        rider: rider.get(i).or(rider.first()).copied(),
                    },
                )
            })
            .collect()
    }

    /// The state spaces of every set under the model `kind`: the Whipple model of the
    /// bicycles, the extended model (which needs a compliance), or the extended model with
    /// a rigid front (any compliance is ignored).
    pub fn state_spaces(&self, kind: ModelKind) -> bikecore::Result<Vec<StateSpace>> {
        match kind {
            ModelKind::Whipple => self
                .bicycles()?
                .iter()
                .map(|b| Ok(Canonical::new(b)?.state_space()))
                .collect(),
            ModelKind::Extended | ModelKind::Rigid => {
                let comp = if kind.has_compliance() {
                    self.compliance.as_ref()
                } else {
                    None
                };
                if kind.has_compliance() && comp.is_none() {
                    return Err(BikestabError::Shape(
                        "the extended model needs a compliance array".into(),
                    ));
                }
                Ok(self
                    .extended_with(comp)?
                    .iter()
                    .map(|m| m.state_space())
                    .collect())
            }
        }
    }
}
