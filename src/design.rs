//! Bindings of the design changes (added masses, hub motors).

use crate::boundary::attached;
use crate::convert::one_bicycle;
use crate::options::Wrap;
use bikecore::design::{Frame, LumpedMass, Wheel};
use numpy::{IntoPyArray, PyArray1, PyReadonlyArray2};
use pyo3::prelude::*;

/// The 26 parameters after attaching a lumped mass to `frame` (`"rear_frame"` or
/// `"front_frame"`); `inertia = (Ixx, Iyy, Izz, Ixz)` about the mass's own centre.
#[pyfunction]
#[allow(clippy::too_many_arguments)]
fn design_add_mass<'py>(
    py: Python<'py>,
    params: PyReadonlyArray2<'py, f64>,
    frame: Wrap<Frame>,
    m: f64,
    x: f64,
    z: f64,
    inertia: (f64, f64, f64, f64),
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let out = attached(|| {
        let (ixx, iyy, izz, ixz) = inertia;
        let add = LumpedMass {
            m,
            x,
            z,
            ixx,
            iyy,
            izz,
            ixz,
        };
        one_bicycle(&params)?.with_mass(frame.0, &add)
    })?;
    Ok(out.to_vec().into_pyarray(py))
}

/// The 26 parameters after adding a hub motor (`m`, diametral `Ixx`, polar `Iyy`) centred
/// on the axle of `wheel` (`"front"` or `"rear"`).
#[pyfunction]
fn design_add_hub_motor<'py>(
    py: Python<'py>,
    params: PyReadonlyArray2<'py, f64>,
    wheel: Wrap<Wheel>,
    m: f64,
    ixx: f64,
    iyy: f64,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let out = attached(|| one_bicycle(&params)?.with_hub_motor(wheel.0, m, ixx, iyy))?;
    Ok(out.to_vec().into_pyarray(py))
}

/// Inertia `(Ixx, Iyy, Izz, Ixz)` about its centre of a uniform box of mass `m` and edges
/// `lx, ly, lz`, pitched by `pitch` [rad] about y (see `LumpedMass::pitched_box`).
#[pyfunction]
fn design_box_inertia(m: f64, lx: f64, ly: f64, lz: f64, pitch: f64) -> (f64, f64, f64, f64) {
    let b = LumpedMass::pitched_box(m, 0.0, 0.0, lx, ly, lz, pitch);
    (b.ixx, b.iyy, b.izz, b.ixz)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(design_add_mass, m)?)?;
    m.add_function(wrap_pyfunction!(design_add_hub_motor, m)?)?;
    m.add_function(wrap_pyfunction!(design_box_inertia, m)?)?;
    Ok(())
}
