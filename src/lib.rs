//! pyo3 bindings of bikecore: conversion and error mapping only, no physics.
//!
//! Every function takes validated-on-entry parameter arrays (order: `bicycle_names()`),
//! hands them to bikecore, and returns numpy arrays. A model is one handle built and
//! validated once (`ExtendedModel`, `StateSpace`); batches of parameter sets arrive as one
//! `ParameterSets` ([`convert`]); option strings become enums in one place each
//! ([`options`]); errors become exceptions in one place ([`error`]). Long calls release the
//! GIL, and every call turns a panic into `RuntimeError`, through [`boundary`].

mod boundary;
mod convert;
mod derivatives;
mod design;
mod doe;
mod error;
mod extended;
mod modes;
mod options;
mod sim;
mod sim_spec;
mod whipple;

use pyo3::prelude::*;

/// The compiled core of bikestab.
#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    let invalid = m.py().get_type::<error::InvalidParameterError>();
    // Class-level defaults: every instance raised by bikestab sets all three.
    for attr in ["field", "value", "allowed"] {
        invalid.setattr(attr, m.py().None())?;
    }
    m.add("InvalidParameterError", invalid)?;
    whipple::register(m)?;
    design::register(m)?;
    doe::register(m)?;
    extended::register(m)?;
    derivatives::register(m)?;
    modes::register(m)?;
    sim::register(m)?;
    Ok(())
}
