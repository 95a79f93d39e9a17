//! The simulation spec of the bindings: a spec dict becomes a `bikecore::sim::SimSetup`,
//! a `Response` becomes a dict of numpy arrays (shared by `sim` and the model handle in
//! `extended`, so neither imports the other).
//!
//! Spec keys (all required, Python fills the defaults): `t_end, dt_out` (float);
//! `input` ("Tphi" | "Tdelta" | "lateral"), `x, z` (force point); `signal` ("none" |
//! "sine" | "impulse" | "pulse" | "table"), `amplitude, frequency, start, cycles,
//! duration` (float), `table_t, table_u` (lists); `speed_t, speed_v` (lists; one value:
//! constant); `tyres` ("linear" | "saturating" | "cubic"), `saturation` (`[D_F, C_F, D_M,
//! C_M]`), `cubic` (`[C3_rear, C3_front]` [1/rad^3], optional: zero);
//! `x0` (list or None); `method` ("auto" | "exact" | "adaptive"); `rtol, atol`.

use crate::boundary::{attached, detached};
use crate::options::{InputKind, SignalKind, TyreLaw, Wrap};
use bikecore::sim::{
    simulate, Cubic, Input, MagicFormula, Method, Response, Saturation, Signal, SimModel, SimSetup,
    Speed, Tyres,
};
use bikecore::BikestabError;
use numpy::ndarray::Array2;
use numpy::IntoPyArray;
use pyo3::prelude::*;
use pyo3::types::PyDict;

pub(crate) fn get<'py, T: FromPyObjectOwned<'py>>(
    spec: &Bound<'py, PyDict>,
    key: &str,
) -> PyResult<T> {
    match spec.get_item(key)? {
        Some(v) => v.extract::<T>().map_err(Into::into),
        None => Err(pyo3::exceptions::PyKeyError::new_err(format!(
            "simulation spec lacks {key:?}"
        ))),
    }
}

/// The `SimSetup` of a spec dict (the option strings become enums on extraction, the
/// values are checked in bikecore).
pub(crate) fn setup_from(spec: &Bound<'_, PyDict>) -> PyResult<bikecore::Result<SimSetup>> {
    let Wrap(input): Wrap<InputKind> = get(spec, "input")?;
    let Wrap(signal): Wrap<SignalKind> = get(spec, "signal")?;
    let Wrap(tyres): Wrap<TyreLaw> = get(spec, "tyres")?;
    let Wrap(method): Wrap<Method> = get(spec, "method")?;
    let (x, z): (f64, f64) = (get(spec, "x")?, get(spec, "z")?);
    let (amplitude, frequency): (f64, f64) = (get(spec, "amplitude")?, get(spec, "frequency")?);
    let (start, cycles, duration): (f64, f64, f64) = (
        get(spec, "start")?,
        get(spec, "cycles")?,
        get(spec, "duration")?,
    );
    let (table_t, table_u): (Vec<f64>, Vec<f64>) = (get(spec, "table_t")?, get(spec, "table_u")?);
    let (speed_t, speed_v): (Vec<f64>, Vec<f64>) = (get(spec, "speed_t")?, get(spec, "speed_v")?);
    let sat: [f64; 4] = get(spec, "saturation")?;
    let c3: [f64; 2] = match spec.get_item("cubic")? {
        Some(v) => v.extract()?,
        None => [0.0; 2],
    };
    let x0: Option<Vec<f64>> = get(spec, "x0")?;
    let (t_end, dt_out, rtol, atol): (f64, f64, f64, f64) = (
        get(spec, "t_end")?,
        get(spec, "dt_out")?,
        get(spec, "rtol")?,
        get(spec, "atol")?,
    );
    Ok((|| {
        let input = match input {
            InputKind::RollTorque => Input::RollTorque,
            InputKind::SteerTorque => Input::SteerTorque,
            InputKind::LateralForce => Input::LateralForce { x, z },
        };
        let signal = match signal {
            SignalKind::Zero => Signal::Zero,
            SignalKind::Sine => Signal::Sine {
                amplitude,
                frequency,
                start,
                cycles,
            },
            SignalKind::Impulse => Signal::Impulse {
                magnitude: amplitude,
                time: start,
            },
            SignalKind::Pulse => {
                if !(duration.is_finite() && duration > 0.0) {
                    return Err(BikestabError::invalid(
                        "duration",
                        duration,
                        "must be a finite number > 0",
                    ));
                }
                Signal::pulse(amplitude, start, duration)
            }
            SignalKind::Table => Signal::Table {
                t: table_t,
                u: table_u,
            },
        };
        let speed = match speed_v.len() {
            1 if speed_t.len() <= 1 => Speed::Constant(speed_v[0]),
            _ => Speed::Table {
                t: speed_t,
                v: speed_v,
            },
        };
        let tyres = match tyres {
            TyreLaw::Linear => Tyres::Linear,
            TyreLaw::Saturating => {
                let f = MagicFormula {
                    d: sat[0],
                    c: sat[1],
                };
                let m = MagicFormula {
                    d: sat[2],
                    c: sat[3],
                };
                Tyres::Saturating(Saturation {
                    force: [f; 2],
                    moment: [m; 2],
                })
            }
            TyreLaw::Cubic => Tyres::Cubic(Cubic { c3 }),
        };
        Ok(SimSetup {
            t_end,
            dt_out,
            input,
            signal,
            speed,
            tyres,
            x0,
            method,
            rtol,
            atol,
        })
    })())
}

pub(crate) fn to_dict<'py>(py: Python<'py>, r: Response) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let ns = r.t.len();
    let shape = |v: Vec<f64>, cols: usize| {
        Array2::from_shape_vec((ns, cols), v).map_err(|e| BikestabError::Shape(e.to_string()))
    };
    let has_tyres = !r.tyre_loads.is_empty();
    let x = attached(|| shape(r.x, r.n))?;
    d.set_item("t", r.t.into_pyarray(py))?;
    d.set_item("x", x.into_pyarray(py))?;
    if has_tyres {
        let tl = attached(|| shape(r.tyre_loads, 4))?;
        d.set_item("tyre_loads", tl.into_pyarray(py))?;
    } else {
        d.set_item("tyre_loads", py.None())?;
    }
    d.set_item("input", r.input.into_pyarray(py))?;
    d.set_item("speed", r.speed.into_pyarray(py))?;
    d.set_item("steps", r.steps)?;
    d.set_item("rejected", r.rejected)?;
    d.set_item("exact", r.exact)?;
    Ok(d)
}

pub(crate) fn run<'py>(
    py: Python<'py>,
    model: SimModel,
    spec: &Bound<'py, PyDict>,
) -> PyResult<Bound<'py, PyDict>> {
    let setup = setup_from(spec)?;
    let r = detached(py, None, move || simulate(&model, &setup?))?;
    to_dict(py, r)
}
