//! Bindings of the Whipple model: parameter names and validation, canonical matrices,
//! state matrices, batched eigenvalues and critical speeds.

use crate::boundary::{attached, detached};
use crate::convert::{bicycles, mat, one_bicycle};
use bikecore::critical::CriticalSpeed;
use bikecore::eig::whipple_eigenvalues_batch;
use bikecore::whipple::{Canonical, CharPoly};
use bikecore::Bicycle;
use num_complex::Complex64;
use numpy::ndarray::{Array2, Array3};
use numpy::{IntoPyArray, PyArray2, PyArray3, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::borrow::Cow;

/// Benchmark parameter names in the order every parameter array uses.
#[pyfunction]
fn bicycle_names() -> Vec<&'static str> {
    Bicycle::NAMES.to_vec()
}

/// Names of every parameter family: `{"bicycle": [...], "tyre": [...], "compliance": [...]}`.
#[pyfunction]
fn parameter_names(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("bicycle", Bicycle::NAMES.to_vec())?;
    d.set_item("tyre", bikecore::Tyre::NAMES.to_vec())?;
    d.set_item("compliance", bikecore::Compliance::NAMES.to_vec())?;
    Ok(d)
}

/// Validate rows of tyre coefficients (order `parameter_names()["tyre"]`).
#[pyfunction]
fn validate_tyres(params: PyReadonlyArray2<'_, f64>) -> PyResult<()> {
    attached(|| {
        let a = params.as_array();
        a.rows()
            .into_iter()
            .try_for_each(|r| bikecore::Tyre::from_slice(&r.to_vec()).map(|_| ()))
    })
}

/// Validate rows of compliance parameters (order `parameter_names()["compliance"]`).
#[pyfunction]
fn validate_compliances(params: PyReadonlyArray2<'_, f64>) -> PyResult<()> {
    attached(|| {
        let a = params.as_array();
        a.rows()
            .into_iter()
            .try_for_each(|r| bikecore::Compliance::from_slice(&r.to_vec()).map(|_| ()))
    })
}

/// Validate a `(n, 26)` array of bicycles; raises ValueError naming the first bad field.
#[pyfunction]
fn validate_bicycles(params: PyReadonlyArray2<'_, f64>) -> PyResult<()> {
    attached(|| bicycles(&params).map(|_| ()))
}

/// The canonical matrices `(M, C1, K0, K2)` of one bicycle (`params` of shape (1, 26)).
#[pyfunction]
#[allow(clippy::type_complexity)]
fn whipple_canonical<'py>(
    py: Python<'py>,
    params: PyReadonlyArray2<'py, f64>,
) -> PyResult<(
    Bound<'py, PyArray2<f64>>,
    Bound<'py, PyArray2<f64>>,
    Bound<'py, PyArray2<f64>>,
    Bound<'py, PyArray2<f64>>,
)> {
    let c = attached(|| Canonical::new(&one_bicycle(&params)?))?;
    Ok((
        mat(&c.m).into_pyarray(py),
        mat(&c.c1).into_pyarray(py),
        mat(&c.k0).into_pyarray(py),
        mat(&c.k2).into_pyarray(py),
    ))
}

/// State matrices `A(v)` of one bicycle at each speed: shape (n_speeds, 4, 4).
#[pyfunction]
fn whipple_state_matrices<'py>(
    py: Python<'py>,
    params: PyReadonlyArray2<'py, f64>,
    speeds: PyReadonlyArray1<'py, f64>,
) -> PyResult<Bound<'py, PyArray3<f64>>> {
    let c = attached(|| Canonical::new(&one_bicycle(&params)?))?;
    let v = speeds.as_array();
    attached(|| {
        let ns = v.len() as f64;
        bikecore::checks::allocation("number of speeds", ns, ns, 128.0, "speeds")?;
        bikecore::checks::finite_speeds("speeds", v.as_slice().unwrap_or(&v.to_vec()))
    })?;
    let out = Array3::from_shape_fn((v.len(), 4, 4), |(k, i, j)| c.state_matrix(v[k])[i][j]);
    Ok(out.into_pyarray(py))
}

/// Input matrix B (4 x 2) for the inputs `[Tphi, Tdelta]`.
#[pyfunction]
fn whipple_input_matrix<'py>(
    py: Python<'py>,
    params: PyReadonlyArray2<'py, f64>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let c = attached(|| Canonical::new(&one_bicycle(&params)?))?;
    Ok(mat(&c.input_matrix()).into_pyarray(py))
}

/// Eigenvalues for every bicycle (rows of `params`) and speed: complex array of shape
/// (n_bikes, n_speeds, 4), each row sorted by real part. GIL released; `threads=None`
/// uses all cores (RAYON_NUM_THREADS), the result is identical for any thread count.
///
/// The output is a `numpy.zeros` array (calloc: its pages are zeroed lazily by the OS)
/// that the workers write in place, and contiguous speeds are read in place: no serial
/// zeroing pass over a Rust buffer (64 MB for 1e6 speeds) before the solving starts, and
/// no copies.
#[pyfunction]
#[pyo3(signature = (params, speeds, threads=None))]
fn whipple_eigenvalues<'py>(
    py: Python<'py>,
    params: PyReadonlyArray2<'py, f64>,
    speeds: PyReadonlyArray1<'py, f64>,
    threads: Option<i64>,
) -> PyResult<Bound<'py, PyArray3<Complex64>>> {
    let bikes = attached(|| bicycles(&params))?;
    let v: Cow<'_, [f64]> = match speeds.as_slice() {
        Ok(s) => Cow::Borrowed(s),
        Err(_) => Cow::Owned(speeds.as_array().to_vec()),
    };
    let (nb, ns) = (bikes.len() as f64, v.len() as f64);
    attached(|| {
        bikecore::checks::allocation("number of speeds", ns, nb * ns, 64.0, "bikes x speeds")
    })?;
    let out = PyArray3::<Complex64>::zeros(py, [bikes.len(), v.len(), 4], false);
    {
        let mut rw = out.try_readwrite()?;
        let slice = rw.as_slice_mut()?;
        detached(py, threads, move || {
            let polys = bikes
                .iter()
                .map(|b| Canonical::new(b).map(|c| CharPoly::new(&c)))
                .collect::<bikecore::Result<Vec<_>>>()?;
            whipple_eigenvalues_batch(&polys, &v, slice)
        })?;
    }
    Ok(out)
}

fn events(list: &[CriticalSpeed]) -> Vec<(f64, Complex64, &'static str)> {
    list.iter()
        .map(|c| (c.speed, c.eigenvalue, c.crossing.as_str()))
        .collect()
}

/// Critical speeds of one bicycle in `[v_min, v_max]`: a dict with lists of
/// `(speed, eigenvalue, crossing)` under `hopf`, `real_crossings` and `coalescences`.
#[pyfunction]
fn whipple_critical_speeds<'py>(
    py: Python<'py>,
    params: PyReadonlyArray2<'py, f64>,
    v_min: f64,
    v_max: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let crit = attached(|| {
        bikecore::checks::speed_range(v_min, v_max)?;
        CharPoly::new(&Canonical::new(&one_bicycle(&params)?)?).critical_speeds(v_min, v_max)
    })?;
    let d = PyDict::new(py);
    d.set_item("hopf", events(&crit.hopf))?;
    d.set_item("real_crossings", events(&crit.real_crossings))?;
    d.set_item("coalescences", events(&crit.coalescences))?;
    Ok(d)
}

/// Exact Whipple stability summary of many bicycles over `[v_min, v_max]`, in parallel:
/// a dict of arrays `weave_speed` (first speed where a complex pair stabilises, NaN if
/// none), `capsize_speed` (first speed where a real root destabilises), `self_stability_range`
/// (total length of the self-stable intervals), `self_stable_start`, `self_stable_end`
/// (first interval, NaN if none) and `n_intervals`.
#[pyfunction]
#[pyo3(signature = (params, v_min, v_max, threads=None))]
fn whipple_critical_batch<'py>(
    py: Python<'py>,
    params: PyReadonlyArray2<'py, f64>,
    v_min: f64,
    v_max: f64,
    threads: Option<i64>,
) -> PyResult<Bound<'py, PyDict>> {
    let bikes = attached(|| bicycles(&params))?;
    let rows = detached(py, threads, move || {
        bikecore::critical::whipple_summaries(&bikes, v_min, v_max)
    })?;
    let col = |f: &dyn Fn(&bikecore::critical::WhippleSummary) -> f64| {
        rows.iter().map(f).collect::<Vec<f64>>()
    };
    let nan = (f64::NAN, f64::NAN);
    let columns: [(&str, Vec<f64>); 5] = [
        ("weave_speed", col(&|r| r.weave_speed)),
        ("capsize_speed", col(&|r| r.capsize_speed)),
        ("self_stability_range", col(&|r| r.self_stability_range())),
        (
            "self_stable_start",
            col(&|r| r.intervals.first().unwrap_or(&nan).0),
        ),
        (
            "self_stable_end",
            col(&|r| r.intervals.first().unwrap_or(&nan).1),
        ),
    ];
    let d = PyDict::new(py);
    for (name, values) in columns {
        d.set_item(name, values.into_pyarray(py))?;
    }
    let counts: Vec<i64> = rows.iter().map(|r| r.intervals.len() as i64).collect();
    d.set_item("n_intervals", counts.into_pyarray(py))?;
    Ok(d)
}

/// Monic characteristic-polynomial coefficients `[a3, a2, a1, a0]` at each speed:
/// shape (n_speeds, 4).
#[pyfunction]
fn whipple_char_poly<'py>(
    py: Python<'py>,
    params: PyReadonlyArray2<'py, f64>,
    speeds: PyReadonlyArray1<'py, f64>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let cp = attached(|| Ok(CharPoly::new(&Canonical::new(&one_bicycle(&params)?)?)))?;
    let v = speeds.as_array();
    attached(|| {
        let ns = v.len() as f64;
        bikecore::checks::allocation("number of speeds", ns, ns, 32.0, "speeds")?;
        bikecore::checks::finite_speeds("speeds", v.as_slice().unwrap_or(&v.to_vec()))
    })?;
    Ok(Array2::from_shape_fn((v.len(), 4), |(k, i)| cp.at(v[k])[i]).into_pyarray(py))
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(bicycle_names, m)?)?;
    m.add_function(wrap_pyfunction!(parameter_names, m)?)?;
    m.add_function(wrap_pyfunction!(validate_tyres, m)?)?;
    m.add_function(wrap_pyfunction!(validate_compliances, m)?)?;
    m.add_function(wrap_pyfunction!(validate_bicycles, m)?)?;
    m.add_function(wrap_pyfunction!(whipple_canonical, m)?)?;
    m.add_function(wrap_pyfunction!(whipple_state_matrices, m)?)?;
    m.add_function(wrap_pyfunction!(whipple_input_matrix, m)?)?;
    m.add_function(wrap_pyfunction!(whipple_eigenvalues, m)?)?;
    m.add_function(wrap_pyfunction!(whipple_critical_speeds, m)?)?;
    m.add_function(wrap_pyfunction!(whipple_char_poly, m)?)?;
    m.add_function(wrap_pyfunction!(whipple_critical_batch, m)?)?;
    Ok(())
}
