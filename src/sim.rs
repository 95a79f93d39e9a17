//! Bindings of the time-domain responses (the spec dict: `sim_spec`). No numerics here.

use crate::boundary::{attached, detached};
use crate::extended::PyExtendedModel;
use crate::sim_spec::{run, setup_from};
use bikecore::sim::{envelope_metrics, metrics_batch, EnvelopeMetrics, Saturation, SimModel};
use bikecore::BikestabError;
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray2, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;

type P<'py> = PyReadonlyArray2<'py, f64>;

/// One response of the Whipple model (linear only); returns a dict of arrays.
#[pyfunction]
fn whipple_simulate<'py>(
    py: Python<'py>,
    params: P<'py>,
    spec: Bound<'py, PyDict>,
) -> PyResult<Bound<'py, PyDict>> {
    let model = attached(|| SimModel::whipple(&crate::convert::one_bicycle(&params)?))?;
    run(py, model, &spec)
}

/// Column names of the metrics arrays, in order.
pub const METRIC_NAMES: [&str; 8] = [
    "t_half",
    "t_double",
    "exponent",
    "frequency",
    "damping_ratio",
    "initial_amplitude",
    "initial_time",
    "peaks",
];

fn metric_row(m: &EnvelopeMetrics) -> [f64; 8] {
    [
        m.t_half,
        m.t_double,
        m.exponent,
        m.frequency,
        m.damping_ratio,
        m.initial_amplitude,
        m.initial_time,
        m.peaks as f64,
    ]
}

/// Default saturation `[D_F, C_F, D_M, C_M]` (bikecore `Saturation::FORCE`, `MOMENT`).
#[pyfunction]
fn sim_saturation_defaults() -> [f64; 4] {
    let (f, m) = (Saturation::FORCE, Saturation::MOMENT);
    [f.d, f.c, m.d, m.c]
}

/// Names of the envelope metrics (columns of the metrics arrays).
#[pyfunction]
fn sim_metric_names() -> Vec<&'static str> {
    METRIC_NAMES.to_vec()
}

/// Envelope metrics of a sampled signal `y(t)` whose disturbance ends at `t_free`,
/// as a vector in the order of `sim_metric_names()`.
#[pyfunction]
fn sim_envelope_metrics(
    t: PyReadonlyArray1<'_, f64>,
    y: PyReadonlyArray1<'_, f64>,
    t_free: f64,
) -> PyResult<Vec<f64>> {
    attached(|| {
        let (t, y) = (t.as_array().to_vec(), y.as_array().to_vec());
        Ok(metric_row(&envelope_metrics(&t, &y, t_free)?).to_vec())
    })
}

/// Envelope metrics of state `state` of the responses of many extended models (same
/// spec), in parallel (GIL released; identical for any thread count): shape (n_models, 8).
#[pyfunction]
#[pyo3(signature = (models, spec, state, threads=None))]
fn extended_simulate_metrics<'py>(
    py: Python<'py>,
    models: Vec<PyRef<'py, PyExtendedModel>>,
    spec: Bound<'py, PyDict>,
    state: usize,
    threads: Option<i64>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let models: Vec<SimModel> = attached(|| {
        Ok(models
            .iter()
            .map(|m| SimModel::extended(&m.inner))
            .collect())
    })?;
    let setup = setup_from(&spec)?;
    let out = detached(py, threads, move || {
        let ms = metrics_batch(&models, &setup?, state)?;
        let flat: Vec<f64> = ms.iter().flat_map(metric_row).collect();
        Array2::from_shape_vec((ms.len(), 8), flat).map_err(|e| BikestabError::Shape(e.to_string()))
    })?;
    Ok(out.into_pyarray(py))
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(whipple_simulate, m)?)?;
    m.add_function(wrap_pyfunction!(extended_simulate_metrics, m)?)?;
    m.add_function(wrap_pyfunction!(sim_envelope_metrics, m)?)?;
    m.add_function(wrap_pyfunction!(sim_metric_names, m)?)?;
    m.add_function(wrap_pyfunction!(sim_saturation_defaults, m)?)?;
    Ok(())
}
