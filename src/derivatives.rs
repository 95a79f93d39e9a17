//! Bindings of the exact state-matrix derivatives (`bikecore::complex_step`): the model's
//! coefficients and their derivatives along tangents, as numpy arrays.

use crate::boundary::attached;
use crate::convert::{bicycle_row, extended_parts};
use crate::options::Wrap;
use bikecore::complex_step::{MatrixDerivatives, Tangent};
use bikecore::extended::{ExtendedOptions, Lag};
use bikecore::whipple::Canonical;
use bikecore::{BikestabError, Extended};
use numpy::ndarray::{Array3, Array4};
use numpy::{IntoPyArray, PyArray3, PyArray4, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::prelude::*;

type Out<'py> = (Bound<'py, PyArray3<f64>>, Bound<'py, PyArray4<f64>>, bool);

fn tangents_of(t: &PyReadonlyArray2<'_, f64>) -> bikecore::Result<Vec<Tangent>> {
    let a = t.as_array();
    if a.ncols() != Tangent::LEN {
        return Err(BikestabError::Shape(format!(
            "tangents must have shape (m, {}) (26 bicycle, 7 front tyre, 7 rear tyre, 3 \
             compliance, c_delta), got {:?}",
            Tangent::LEN,
            a.shape()
        )));
    }
    a.rows()
        .into_iter()
        .map(|r| Tangent::from_slice(&r.to_vec()))
        .collect()
}

/// `(coefficients, derivatives, has_inverse)`: `(4, n, n)` `[A0, A1, A2, A_{-1}]` and
/// `(m, 4, n, n)` their derivatives (`A_{-1}` zero when the model has none).
fn arrays<'py>(
    py: Python<'py>,
    n: usize,
    coeffs: [Vec<f64>; 4],
    ders: Vec<MatrixDerivatives>,
    has_inverse: bool,
) -> PyResult<Out<'py>> {
    let zero = vec![0.0; n * n];
    let c = Array3::from_shape_vec((4, n, n), coeffs.concat())
        .map_err(|e| crate::error::to_py(BikestabError::Shape(e.to_string())))?;
    let flat: Vec<f64> = ders
        .into_iter()
        .flat_map(|d| [d.a0, d.a1, d.a2, d.a_inv.unwrap_or_else(|| zero.clone())].concat())
        .collect();
    let m = flat.len() / (4 * n * n).max(1);
    let d = Array4::from_shape_vec((m, 4, n, n), flat)
        .map_err(|e| crate::error::to_py(BikestabError::Shape(e.to_string())))?;
    Ok((c.into_pyarray(py), d.into_pyarray(py), has_inverse))
}

/// Exact derivatives of the extended model's state matrix by the complex step: for the
/// inputs of `ExtendedModel(...)` and tangents `(m, 44)` (26 bicycle, 7 front tyre, 7 rear
/// tyre, 3 compliance values, c_delta), `(coefficients (4, n, n), derivatives (m, 4, n, n),
/// has_inverse)` with `A(v) = A0 + v A1 + v^2 A2 + A_{-1} / v` in the order
/// `[A0, A1, A2, A_{-1}]` (`A_{-1}` zero and `has_inverse` False with two relaxed tyres).
#[pyfunction]
#[pyo3(signature = (bike, front, rear, compliance, c_delta, tangents, front_lag=Wrap(Lag::Relaxation), rear_lag=Wrap(Lag::Relaxation), aero=None, rider=None))]
#[allow(clippy::too_many_arguments)]
fn extended_matrix_derivatives<'py>(
    py: Python<'py>,
    bike: PyReadonlyArray1<'py, f64>,
    front: PyReadonlyArray1<'py, f64>,
    rear: PyReadonlyArray1<'py, f64>,
    compliance: Option<PyReadonlyArray1<'py, f64>>,
    c_delta: f64,
    tangents: PyReadonlyArray2<'py, f64>,
    front_lag: Wrap<Lag>,
    rear_lag: Wrap<Lag>,
    aero: Option<PyReadonlyArray1<'py, f64>>,
    rider: Option<PyReadonlyArray1<'py, f64>>,
) -> PyResult<Out<'py>> {
    let vec = |a: &PyReadonlyArray1<'_, f64>| a.as_array().to_vec();
    let (bike, front, rear) = (vec(&bike), vec(&front), vec(&rear));
    let compliance = compliance.as_ref().map(vec);
    let aero = aero.as_ref().map(vec);
    let rider = rider.as_ref().map(vec);
    let (n, coeffs, ders, inv) = attached(|| {
        let b = bicycle_row(&bike)?;
        let lags = [rear_lag.0, front_lag.0];
        let (f, r, k) = extended_parts(&front, &rear, compliance.as_deref(), lags)?;
        let options = ExtendedOptions {
            lags,
            aero: aero.as_deref().map(crate::convert::aero_row).transpose()?,
            rider: rider
                .as_deref()
                .map(crate::convert::rider_row)
                .transpose()?,
        };
        let t = tangents_of(&tangents)?;
        let model = Extended::with_options(&b, &f, &r, k.as_ref(), c_delta, &options)?;
        let ders =
            Extended::state_matrix_derivatives(&b, &f, &r, k.as_ref(), c_delta, &options, &t)?;
        let n = model.n_states();
        let (a0, a1, a2) = model.polynomial();
        let inv = model.inverse_term();
        let a_inv = inv.map_or(vec![0.0; n * n], <[f64]>::to_vec);
        Ok((
            n,
            [a0.to_vec(), a1.to_vec(), a2.to_vec(), a_inv],
            ders,
            inv.is_some(),
        ))
    })?;
    arrays(py, n, coeffs, ders, inv)
}

/// Exact derivatives of the Whipple model's state matrix by the complex step: for one
/// bicycle (26 values, order `bicycle_names()`, or 27 with the triangle tolerance) and
/// tangents `(m, 44)` (only the first 26 columns are read), `(coefficients (4, 4, 4),
/// derivatives (m, 4, 4, 4), False)` in the layout of `extended_matrix_derivatives`.
#[pyfunction]
fn whipple_matrix_derivatives<'py>(
    py: Python<'py>,
    bike: PyReadonlyArray1<'py, f64>,
    tangents: PyReadonlyArray2<'py, f64>,
) -> PyResult<Out<'py>> {
    let bike = bike.as_array().to_vec();
    let (coeffs, ders) = attached(|| {
        let b = bicycle_row(&bike)?;
        let t = tangents_of(&tangents)?;
        let [a0, a1, a2] = bikecore::whipple::coefficients(&Canonical::new(&b)?);
        let ders = bikecore::whipple::state_matrix_derivatives(&b, &t)?;
        Ok(([a0.to_vec(), a1.to_vec(), a2.to_vec(), vec![0.0; 16]], ders))
    })?;
    arrays(py, 4, coeffs, ders, false)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(extended_matrix_derivatives, m)?)?;
    m.add_function(wrap_pyfunction!(whipple_matrix_derivatives, m)?)?;
    Ok(())
}
