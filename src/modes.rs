//! Bindings of mode tracking, critical speeds, indexes, mode shapes and frequency
//! responses for any state space `x' = (A0 + v A1 + v^2 A2) x + B u`: conversion and
//! error mapping only.

use crate::boundary::{attached, detached};
use crate::convert::ParameterSets;
use crate::options::Wrap;
use bikecore::indexes::{indexes, indexes_batch, IndexOptions, Indexes, ModeEvent};
use bikecore::model::StateSpace;
use bikecore::modes::{frequency_response, mode_shape, sweep, ModeOptions};
use bikecore::study::{ModelKind, StudyTable, INDEX_COLUMNS, STUDY_COLUMNS};
use bikecore::whipple::Canonical;
use bikecore::BikestabError;
use num_complex::Complex64;
use numpy::ndarray::{Array1, Array2};
use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyTuple};
use std::collections::HashMap;
use std::sync::{Mutex, OnceLock};

/// State and input names live as `&'static str` in bikecore: each distinct name is
/// interned once for the life of the process.
fn intern(name: &str) -> &'static str {
    static TABLE: OnceLock<Mutex<HashMap<String, &'static str>>> = OnceLock::new();
    let mut t = TABLE
        .get_or_init(|| Mutex::new(HashMap::new()))
        .lock()
        .unwrap_or_else(|e| e.into_inner());
    if let Some(s) = t.get(name) {
        return s;
    }
    let s: &'static str = Box::leak(name.to_string().into_boxed_str());
    t.insert(name.to_string(), s);
    s
}

fn flat(a: &PyReadonlyArray2<'_, f64>) -> Vec<f64> {
    a.as_array().iter().copied().collect()
}

fn events<'py>(py: Python<'py>, ev: &[ModeEvent]) -> PyResult<Bound<'py, PyList>> {
    let l = PyList::empty(py);
    for e in ev {
        l.append((e.name.as_str(), e.speed, e.crossing.as_str(), e.eigenvalue))?;
    }
    Ok(l)
}

fn indexes_dict<'py>(py: Python<'py>, ix: &Indexes) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("weave_area", ix.weave_area)?;
    d.set_item("capsize_area", ix.capsize_area)?;
    d.set_item("wobble_area", ix.wobble_area)?;
    d.set_item("self_stability_area", ix.self_stability_area)?;
    d.set_item("self_stability_range", ix.self_stability_range)?;
    d.set_item("self_stable_intervals", ix.self_stable_intervals.clone())?;
    d.set_item("weave_unstable", ix.weave_unstable)?;
    d.set_item("capsize_unstable", ix.capsize_unstable)?;
    d.set_item("wobble_unstable", ix.wobble_unstable)?;
    d.set_item("critical", events(py, &ix.critical)?)?;
    d.set_item("tolerance", ix.tolerance)?;
    d.set_item("n_solves", ix.solves)?;
    d.set_item("segments", ix.segments)?;
    Ok(d)
}

fn index_options(v_min: f64, v_max: f64, rtol: f64) -> IndexOptions {
    IndexOptions {
        v_min,
        v_max,
        rtol,
        ..Default::default()
    }
}

/// A linear model `x' = (A0 + v A1 + v^2 A2) x + B u` with named states and inputs.
#[pyclass(name = "StateSpace", module = "bikestab._core", frozen)]
pub struct PyStateSpace {
    pub(crate) inner: StateSpace,
}

#[pymethods]
impl PyStateSpace {
    #[new]
    fn new(
        a0: PyReadonlyArray2<'_, f64>,
        a1: PyReadonlyArray2<'_, f64>,
        a2: PyReadonlyArray2<'_, f64>,
        b: PyReadonlyArray2<'_, f64>,
        state_names: Vec<String>,
        input_names: Vec<String>,
    ) -> PyResult<Self> {
        attached(|| {
            let inner = StateSpace::new(
                state_names.iter().map(|s| intern(s)).collect(),
                input_names.iter().map(|s| intern(s)).collect(),
                [flat(&a0), flat(&a1), flat(&a2)],
                flat(&b),
            )?;
            if inner
                .a
                .iter()
                .chain([&inner.b])
                .flatten()
                .any(|x| !x.is_finite())
            {
                return Err(BikestabError::invalid(
                    "state space",
                    f64::NAN,
                    "every matrix entry must be finite",
                ));
            }
            Ok(Self { inner })
        })
    }

    /// State names in state order.
    #[getter]
    fn state_names(&self) -> Vec<&'static str> {
        self.inner.state_names.clone()
    }

    /// Input names in input order.
    #[getter]
    fn input_names(&self) -> Vec<&'static str> {
        self.inner.input_names.clone()
    }

    /// `A_{-1}` of a model with a `1/v` term (no-lag tyres: `A(v) = A_{-1}/v + A0 + v A1 +
    /// v^2 A2`, speeds `>= v_min`), else None.
    fn inverse_matrix<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyArray2<f64>>>> {
        let n = self.inner.n;
        match &self.inner.inverse {
            None => Ok(None),
            Some(t) => {
                let a = attached(|| {
                    Array2::from_shape_vec((n, n), t.a.clone())
                        .map_err(|e| BikestabError::Shape(e.to_string()))
                })?;
                Ok(Some(a.into_pyarray(py)))
            }
        }
    }

    /// The smallest speed [m/s] the model accepts (with a `1/v` term), else None.
    #[getter]
    fn v_min(&self) -> Option<f64> {
        self.inner.speed_floor()
    }

    /// `(A0, A1, A2, B)` (a model with a `1/v` term has `inverse_matrix()` besides).
    #[allow(clippy::type_complexity)]
    fn matrices<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(
        Bound<'py, PyArray2<f64>>,
        Bound<'py, PyArray2<f64>>,
        Bound<'py, PyArray2<f64>>,
        Bound<'py, PyArray2<f64>>,
    )> {
        let n = self.inner.n;
        let m = self.inner.n_inputs();
        let mk = |v: &Vec<f64>, r: usize, c: usize| {
            Array2::from_shape_vec((r, c), v.clone())
                .map_err(|e| BikestabError::Shape(e.to_string()))
        };
        let [a0, a1, a2] = &self.inner.a;
        let (a0, a1, a2, b) = attached(|| {
            Ok((
                mk(a0, n, n)?,
                mk(a1, n, n)?,
                mk(a2, n, n)?,
                mk(&self.inner.b, n, m)?,
            ))
        })?;
        Ok((
            a0.into_pyarray(py),
            a1.into_pyarray(py),
            a2.into_pyarray(py),
            b.into_pyarray(py),
        ))
    }

    /// Tracked, labelled eigenvalues at `speeds` and every critical speed between the
    /// smallest and largest of them: a dict (see `bikestab.modes.Sweep`).
    fn sweep<'py>(
        &self,
        py: Python<'py>,
        speeds: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let ns = speeds.as_array().len() as f64;
        let per_speed = 64.0 * self.inner.n as f64; // eigenvalues, labels and tracking
        attached(|| bikecore::checks::allocation("number of speeds", ns, ns, per_speed, "speeds"))?;
        let v = speeds.as_array().to_vec();
        let ss = &self.inner;
        let s = detached(py, None, || sweep(ss, &v, &ModeOptions::default()))?;
        let n = ss.n;
        let ev = Array2::from_shape_fn((s.speeds.len(), n), |(k, i)| s.eigenvalues[k][i]);
        let d = PyDict::new(py);
        d.set_item("eigenvalues", ev.into_pyarray(py))?;
        let modes = PyList::empty(py);
        for m in &s.modes {
            let md = PyDict::new(py);
            md.set_item("name", m.name.as_str())?;
            md.set_item("label", m.label.name())?;
            md.set_item("curves", m.curves.clone())?;
            md.set_item("composition", m.composition.to_vec())?;
            md.set_item("oscillatory", m.oscillatory)?;
            modes.append(md)?;
        }
        d.set_item("modes", modes)?;
        d.set_item("curve_mode", s.curve_mode.clone())?;
        d.set_item("critical", events(py, &s.critical)?)?;
        d.set_item("n_solves", s.solves)?;
        Ok(d)
    }

    /// Stability indexes over `[v_min, v_max]` to relative tolerance `rtol` (a dict).
    #[pyo3(signature = (v_min=0.0, v_max=25.0, rtol=1e-8))]
    fn indexes<'py>(
        &self,
        py: Python<'py>,
        v_min: f64,
        v_max: f64,
        rtol: f64,
    ) -> PyResult<Bound<'py, PyDict>> {
        let ss = &self.inner;
        let ix = detached(py, None, || indexes(ss, &index_options(v_min, v_max, rtol)))?;
        indexes_dict(py, &ix)
    }

    /// `(eigenvalue, eigenvector)` of the mode called `name` at speed `v`, the vector
    /// normalised on its largest component.
    fn mode_shape<'py>(
        &self,
        py: Python<'py>,
        name: &str,
        v: f64,
    ) -> PyResult<(Complex64, Bound<'py, PyArray1<Complex64>>)> {
        let ss = &self.inner;
        let m = attached(|| mode_shape(ss, name, v, &ModeOptions::default()))?;
        Ok((m.eigenvalue, Array1::from(m.vector).into_pyarray(py)))
    }

    /// `e_out^T (i 2 pi f I - A(v))^-1 B e_in` for each frequency `f` [Hz] (complex).
    fn frequency_response<'py>(
        &self,
        py: Python<'py>,
        v: f64,
        input: usize,
        output: usize,
        freqs: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray1<Complex64>>> {
        let f = freqs.as_array().to_vec();
        let ss = &self.inner;
        let g = attached(|| frequency_response(ss, v, input, output, &f))?;
        Ok(Array1::from(g).into_pyarray(py))
    }
}

/// The Whipple model of one bicycle (`params` of shape (1, 26)) as a StateSpace.
#[pyfunction]
fn whipple_state_space(params: PyReadonlyArray2<'_, f64>) -> PyResult<PyStateSpace> {
    attached(|| {
        Ok(PyStateSpace {
            inner: Canonical::new(&crate::convert::one_bicycle(&params)?)?.state_space(),
        })
    })
}

/// Indexes of many state spaces in parallel (identical for any thread count).
#[pyfunction]
#[pyo3(signature = (models, v_min=0.0, v_max=25.0, rtol=1e-8, threads=None))]
fn state_space_indexes<'py>(
    py: Python<'py>,
    models: Vec<PyRef<'py, PyStateSpace>>,
    v_min: f64,
    v_max: f64,
    rtol: f64,
    threads: Option<i64>,
) -> PyResult<Bound<'py, PyList>> {
    let ss: Vec<StateSpace> = models.iter().map(|m| m.inner.clone()).collect();
    let res = detached(py, threads, || {
        indexes_batch(&ss, &index_options(v_min, v_max, rtol))
            .into_iter()
            .collect::<bikecore::Result<Vec<_>>>()
    })?;
    let l = PyList::empty(py);
    for ix in &res {
        l.append(indexes_dict(py, ix)?)?;
    }
    Ok(l)
}

/// Indexes of many parameter sets (see `ParameterSets`) of one model kind (an element of
/// `MODEL_KINDS`), evaluated in parallel: a dict of 1-D arrays, one per name of
/// `STUDY_COLUMNS` (see `bikecore::study`), `error` (message or empty) and the critical
/// speeds in long form (`event_run`, `event_mode`, `event_speed`, `event_direction`).
#[pyfunction]
#[pyo3(signature = (kind, sets, v_min, v_max, rtol, threads=None))]
fn study_indexes<'py>(
    py: Python<'py>,
    kind: Wrap<ModelKind>,
    sets: ParameterSets<'py>,
    v_min: f64,
    v_max: f64,
    rtol: f64,
    threads: Option<i64>,
) -> PyResult<Bound<'py, PyDict>> {
    let models = attached(|| sets.state_spaces(kind.0))?;
    let opts = attached(|| {
        bikecore::checks::speed_range(v_min, v_max)?;
        if !(rtol > 0.0 && rtol < 1.0) {
            return Err(BikestabError::invalid("rtol", rtol, "must lie in (0, 1)"));
        }
        Ok(index_options(v_min, v_max, rtol))
    })?;
    let table = detached(py, threads, move || {
        Ok(StudyTable::new(&indexes_batch(&models, &opts)))
    })?;
    let d = PyDict::new(py);
    for (name, c) in STUDY_COLUMNS.iter().zip(table.columns) {
        d.set_item(name, c.into_pyarray(py))?;
    }
    d.set_item("error", table.errors)?;
    let ev = table.events;
    d.set_item("event_run", ev.run.into_pyarray(py))?;
    d.set_item("event_mode", ev.mode)?;
    d.set_item("event_speed", ev.speed.into_pyarray(py))?;
    d.set_item("event_direction", ev.direction)?;
    Ok(d)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyStateSpace>()?;
    m.add("MODEL_KINDS", PyTuple::new(m.py(), ModelKind::NAMES)?)?;
    m.add("STUDY_COLUMNS", PyTuple::new(m.py(), STUDY_COLUMNS)?)?;
    m.add("STUDY_INDEX_COLUMNS", PyTuple::new(m.py(), INDEX_COLUMNS)?)?;
    m.add_function(wrap_pyfunction!(study_indexes, m)?)?;
    m.add_function(wrap_pyfunction!(whipple_state_space, m)?)?;
    m.add_function(wrap_pyfunction!(state_space_indexes, m)?)?;
    Ok(())
}
