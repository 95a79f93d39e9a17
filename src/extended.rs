//! Bindings of the extended model (tyre slip, relaxation, twist compliance): one handle,
//! [`PyExtendedModel`], built and validated once, whose methods are every per-model call,
//! and the batched eigenvalues of stacked parameter sets ([`ParameterSets`]).

use crate::boundary::{attached, detached};
use crate::convert::{extended_model, ParameterSets};
use crate::modes::PyStateSpace;
use crate::options::Wrap;
use bikecore::eig::state_space_eigenvalues_batch;
use bikecore::extended::Lag;
use bikecore::model::StateSpace;
use bikecore::{BikestabError, Extended};
use num_complex::Complex64;
use numpy::ndarray::{Array1, Array2, Array3};
use numpy::{IntoPyArray, PyArray1, PyArray2, PyArray3, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;

type Pair<'py> = (Bound<'py, PyArray2<f64>>, Bound<'py, PyArray2<f64>>);

/// State names of the extended model (12, or 10 with a rigid front).
#[pyfunction]
fn extended_state_names(rigid_front: bool) -> Vec<&'static str> {
    if rigid_front {
        bikecore::extended::STATE_NAMES_RIGID.to_vec()
    } else {
        bikecore::extended::STATE_NAMES.to_vec()
    }
}

/// Eigenvalues of state spaces at speeds: (n_models, n_speeds, n_states), GIL released.
fn eigenvalues_of<'py>(
    py: Python<'py>,
    ss: Vec<StateSpace>,
    v: Vec<f64>,
    threads: Option<i64>,
) -> PyResult<Array3<Complex64>> {
    detached(py, threads, move || {
        let n = ss.first().map_or(0, |s| s.n);
        let (nm, ns) = (ss.len() as f64, v.len() as f64);
        bikecore::checks::allocation(
            "number of speeds",
            ns,
            nm * ns,
            16.0 * n as f64,
            "models x speeds",
        )?;
        let mut out = vec![Complex64::new(0.0, 0.0); ss.len() * v.len() * n];
        state_space_eigenvalues_batch(&ss, &v, &mut out)?;
        Array3::from_shape_vec((ss.len(), v.len(), n), out)
            .map_err(|e| BikestabError::Shape(e.to_string()))
    })
}

/// The extended model of one parameter set, validated once when built.
///
/// Built from the bicycle's 26 values (order `bicycle_names()`), the front and rear
/// tyre's 7 (`parameter_names()["tyre"]`), the compliance's 3 or None (rigid front) and
/// the steering damper `c_delta` [N m s/rad], and the lag of each tyre (`"relaxation"` or
/// `"none"`; a no-lag tyre's relaxation lengths are not used).
#[pyclass(name = "ExtendedModel", module = "bikestab._core", frozen)]
pub struct PyExtendedModel {
    pub(crate) inner: Extended,
}

#[pymethods]
impl PyExtendedModel {
    #[new]
    #[pyo3(signature = (bike, front, rear, compliance, c_delta, front_lag=Wrap(Lag::Relaxation), rear_lag=Wrap(Lag::Relaxation), aero=None, rider=None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        bike: PyReadonlyArray1<'_, f64>,
        front: PyReadonlyArray1<'_, f64>,
        rear: PyReadonlyArray1<'_, f64>,
        compliance: Option<PyReadonlyArray1<'_, f64>>,
        c_delta: f64,
        front_lag: Wrap<Lag>,
        rear_lag: Wrap<Lag>,
        aero: Option<PyReadonlyArray1<'_, f64>>,
        rider: Option<PyReadonlyArray1<'_, f64>>,
    ) -> PyResult<Self> {
        let vec = |a: &PyReadonlyArray1<'_, f64>| a.as_array().to_vec();
        let (bike, front, rear) = (vec(&bike), vec(&front), vec(&rear));
        let compliance = compliance.as_ref().map(vec);
        let aero = aero.as_ref().map(vec);
        let rider = rider.as_ref().map(vec);
        attached(|| {
            let b = crate::convert::bicycle_row(&bike)?;
            let lags = [rear_lag.0, front_lag.0];
            let a = aero.as_deref().map(crate::convert::aero_row).transpose()?;
            let r = rider
                .as_deref()
                .map(crate::convert::rider_row)
                .transpose()?;
            let inner = extended_model(
                &b,
                &front,
                &rear,
                compliance.as_deref(),
                c_delta,
                &bikecore::extended::ExtendedOptions {
                    lags,
                    aero: a,
                    rider: r,
                },
            )?;
            Ok(Self { inner })
        })
    }

    /// Speed [m/s] at which a normal load reaches zero (aerodynamic load transfer);
    /// infinity without aerodynamics.
    #[getter]
    fn speed_limit(&self) -> f64 {
        self.inner.speed_limit()
    }

    /// Steady normal loads `[Fz_r, Fz_f]` [N] at a speed (static without aerodynamics);
    /// ValueError when one is <= 0.
    fn normal_loads(&self, v: f64) -> PyResult<(f64, f64)> {
        attached(|| {
            let [r, f] = self.inner.normal_loads(v)?;
            Ok((r, f))
        })
    }

    /// Number of states: 12, or 10 with a rigid front.
    #[getter]
    fn n_states(&self) -> usize {
        self.inner.n_states()
    }

    /// Whether the front frame is rigid (no twist joint).
    #[getter]
    fn rigid_front(&self) -> bool {
        self.inner.is_rigid_front()
    }

    /// State names in state order.
    #[getter]
    fn state_names(&self) -> Vec<&'static str> {
        self.inner.state_names().to_vec()
    }

    /// `(rear, front)` lag of the tyres: `"relaxation"` or `"none"`.
    #[getter]
    fn lags(&self) -> (&'static str, &'static str) {
        let [r, f] = self.inner.lags();
        (r.name(), f.name())
    }

    /// The smallest speed [m/s] the model accepts (0.1 with a no-lag tyre), or None.
    #[getter]
    fn v_min(&self) -> Option<f64> {
        self.inner.speed_floor()
    }

    /// State matrices `A(v)` at each speed: shape (n_speeds, n, n).
    fn state_matrices<'py>(
        &self,
        py: Python<'py>,
        speeds: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray3<f64>>> {
        let v = speeds.as_array().to_vec();
        let model = &self.inner;
        let n = model.n_states();
        let out = attached(|| {
            bikecore::checks::finite_speeds("speeds", &v)?;
            if let Some(v_min) = model.speed_floor() {
                if let Some(&bad) = v.iter().find(|&&s| s < v_min) {
                    return Err(BikestabError::invalid(
                        "speeds",
                        bad,
                        format!(
                            "this model has no-lag tyres: speeds must be >= v_min = {v_min} m/s"
                        ),
                    ));
                }
            }
            let ns = v.len() as f64;
            bikecore::checks::allocation(
                "number of speeds",
                ns,
                ns,
                8.0 * (n * n) as f64,
                "speeds",
            )?;
            let mut buf = vec![0.0; v.len() * n * n];
            for (k, &s) in v.iter().enumerate() {
                model.state_matrix_into(s, &mut buf[k * n * n..(k + 1) * n * n]);
            }
            Array3::from_shape_vec((v.len(), n, n), buf)
                .map_err(|e| BikestabError::Shape(e.to_string()))
        })?;
        Ok(out.into_pyarray(py))
    }

    /// Input matrix `B` (n x 2) for `[Tphi, Tdelta]`.
    fn input_matrix<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let ss = attached(|| Ok(self.inner.state_space()))?;
        Ok(Array2::from_shape_fn((ss.n, 2), |(i, j)| ss.b[2 * i + j]).into_pyarray(py))
    }

    /// Input column (n,) of a lateral force at `(x, z)` [m] on the rear frame.
    fn lateral_force_input<'py>(
        &self,
        py: Python<'py>,
        x: f64,
        z: f64,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let col = attached(|| {
            if !(x.is_finite() && z.is_finite()) {
                return Err(BikestabError::invalid(
                    "force point",
                    if x.is_finite() { z } else { x },
                    "x and z must be finite",
                ));
            }
            Ok(self.inner.lateral_force_input(x, z))
        })?;
        Ok(Array1::from(col).into_pyarray(py))
    }

    /// `(mass_matrix, gravity_stiffness)` of the mechanics.
    fn mechanics<'py>(&self, py: Python<'py>) -> PyResult<Pair<'py>> {
        let (m, g) = attached(|| Ok((self.inner.mass_matrix(), self.inner.gravity_stiffness())))?;
        let to = |d: &nalgebra::DMatrix<f64>| {
            Array2::from_shape_fn((d.nrows(), d.ncols()), |(i, j)| d[(i, j)])
        };
        Ok((to(&m).into_pyarray(py), to(&g).into_pyarray(py)))
    }

    /// Eigenvalues at each speed: (n_speeds, n), each row sorted by real part. GIL
    /// released; identical for any thread count.
    #[pyo3(signature = (speeds, threads=None))]
    fn eigenvalues<'py>(
        &self,
        py: Python<'py>,
        speeds: PyReadonlyArray1<'py, f64>,
        threads: Option<i64>,
    ) -> PyResult<Bound<'py, PyArray2<Complex64>>> {
        let v = speeds.as_array().to_vec();
        let ss = attached(|| Ok(vec![self.inner.state_space()]))?;
        let out = eigenvalues_of(py, ss, v, threads)?;
        let (_, k, n) = out.dim();
        let out = attached(|| {
            out.into_shape_with_order((k, n))
                .map_err(|e| BikestabError::Shape(e.to_string()))
        })?;
        Ok(out.into_pyarray(py))
    }

    /// The model as a `StateSpace` (inputs `Tphi`, `Tdelta`).
    fn state_space(&self) -> PyResult<PyStateSpace> {
        attached(|| {
            Ok(PyStateSpace {
                inner: self.inner.state_space(),
            })
        })
    }

    /// One time response (spec keys: `src/sim.rs`); returns a dict of arrays.
    fn simulate<'py>(
        &self,
        py: Python<'py>,
        spec: Bound<'py, PyDict>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let model = attached(|| Ok(bikecore::sim::SimModel::extended(&self.inner)))?;
        crate::sim_spec::run(py, model, &spec)
    }

    fn __repr__(&self) -> String {
        format!(
            "ExtendedModel({} states{})",
            self.inner.n_states(),
            if self.inner.is_rigid_front() {
                ", rigid front"
            } else {
                ""
            }
        )
    }
}

/// Eigenvalues of the extended model of every parameter set (see `ParameterSets`) and
/// speed: (n_sets, n_speeds, n_states), each row sorted by real part. GIL released;
/// identical for any thread count.
#[pyfunction]
#[pyo3(signature = (sets, speeds, threads=None))]
fn extended_eigenvalues<'py>(
    py: Python<'py>,
    sets: ParameterSets<'py>,
    speeds: PyReadonlyArray1<'py, f64>,
    threads: Option<i64>,
) -> PyResult<Bound<'py, PyArray3<Complex64>>> {
    let ss = attached(|| Ok(sets.extended()?.iter().map(|m| m.state_space()).collect()))?;
    let v = speeds.as_array().to_vec();
    Ok(eigenvalues_of(py, ss, v, threads)?.into_pyarray(py))
}

/// Names of the aerodynamic values, in the order `ExtendedModel(..., aero=...)` reads them.
#[pyfunction]
fn aero_names() -> Vec<&'static str> {
    crate::convert::AERO_NAMES.to_vec()
}

/// Validate aerodynamic values (order `aero_names()`); ValueError naming the field.
#[pyfunction]
fn validate_aero(values: Vec<f64>) -> PyResult<()> {
    attached(|| crate::convert::aero_row(&values)?.validate())
}

/// Names of the rider-lean values, in the order `ExtendedModel(..., rider=...)` reads them.
#[pyfunction]
fn rider_names() -> Vec<&'static str> {
    crate::convert::RIDER_NAMES.to_vec()
}

/// Validate rider-lean values (order `rider_names()`), alone (`bike` None) or against the
/// bicycle (26 values, order `bicycle_names()`) whose rear frame holds the leaning body;
/// ValueError naming the field.
#[pyfunction]
#[pyo3(signature = (values, bike=None))]
fn validate_rider(values: Vec<f64>, bike: Option<Vec<f64>>) -> PyResult<()> {
    attached(|| {
        let r = crate::convert::rider_row(&values)?;
        match bike {
            None => r.validate_body(),
            Some(b) => r.validate(&crate::convert::bicycle_row(&b)?),
        }
    })
}

/// The remainder of the rear frame without the leaning body: `[Ixx, Iyy, Izz, Ixz]`
/// [kg m^2] about its own mass centre (values as for `validate_rider`).
#[pyfunction]
fn rider_remainder_inertia(values: Vec<f64>, bike: Vec<f64>) -> PyResult<[f64; 4]> {
    attached(|| {
        let b = crate::convert::bicycle_row(&bike)?;
        Ok(crate::convert::rider_row(&values)?.remainder_inertia(&b))
    })
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyExtendedModel>()?;
    m.add_function(wrap_pyfunction!(aero_names, m)?)?;
    m.add_function(wrap_pyfunction!(validate_aero, m)?)?;
    m.add_function(wrap_pyfunction!(rider_names, m)?)?;
    m.add_function(wrap_pyfunction!(validate_rider, m)?)?;
    m.add_function(wrap_pyfunction!(rider_remainder_inertia, m)?)?;
    m.add_function(wrap_pyfunction!(extended_state_names, m)?)?;
    m.add_function(wrap_pyfunction!(extended_eigenvalues, m)?)?;
    Ok(())
}
