//! The one place where bikecore errors become Python exceptions.
//!
//! `InvalidParameter` and `UnknownParameter` become [`InvalidParameterError`], a
//! `ValueError` subclass that carries which field failed (`.field`), the value it had
//! (`.value`) and what is allowed (`.allowed`: a statement of the range, or the tuple of
//! known names), after pydantic-core's `ValidationError`; the message names the same three.
//! `Shape` becomes `ValueError`; `Numerical` becomes `RuntimeError` (a solver failure is
//! not the caller's fault).

use bikecore::BikestabError;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyFloat, PyString, PyTuple};
use pyo3::PyErr;

pyo3::create_exception!(
    bikestab,
    InvalidParameterError,
    PyValueError,
    "A parameter or option with a value outside what is allowed (a ``ValueError``).\n\n\
     Raised by the core for every invalid or unknown parameter and option, and by the\n\
     Python layer through ``bikestab.errors.invalid``; the message names the parameter,\n\
     its value and what is allowed (after pydantic-core's ``ValidationError``).\n\n\
     Parameters\n\
     ----------\n\
     message : str\n\
     \x20   The message (``\"{field} = {value}: {allowed}\"``).\n\n\
     Attributes\n\
     ----------\n\
     field : str\n\
     \x20   The parameter's or option's name, e.g. ``\"mB\"`` or ``\"front tyre C_alpha\"``.\n\
     value : float, str or None\n\
     \x20   The value given (None for an unknown name).\n\
     allowed : str or tuple of str\n\
     \x20   A statement of the allowed range, or the allowed names.\n\n\
     Examples\n\
     --------\n\
     >>> import bikestab\n\
     >>> try:\n\
     ...     bikestab.Bicycle.benchmark().replace(mB=-1.0)\n\
     ... except bikestab.InvalidParameterError as e:\n\
     ...     print(e.field, e.value, isinstance(e, ValueError))\n\
     mB -1.0 True\n"
);

/// An [`InvalidParameterError`] with message `message` and its three attributes set.
pub fn invalid_error<'py>(
    py: Python<'py>,
    message: String,
    field: &str,
    value: Bound<'py, PyAny>,
    allowed: Bound<'py, PyAny>,
) -> PyErr {
    let err = InvalidParameterError::new_err(message);
    let e = err.value(py);
    let set = e
        .setattr("field", field)
        .and_then(|_| e.setattr("value", value))
        .and_then(|_| e.setattr("allowed", allowed));
    match set {
        Ok(()) => err,
        Err(other) => other,
    }
}

/// The error of an option string that is not one of `allowed` (`field = 'value': allowed
/// 'a', 'b'`), the allowed names as a tuple.
pub fn invalid_choice(py: Python<'_>, field: &str, value: &str, allowed: &[&str]) -> PyErr {
    let names: Vec<String> = allowed.iter().map(|a| format!("'{a}'")).collect();
    // At most 60 characters of the value, as `bikestab.errors.shorten` shows Python values.
    let shown = if value.chars().count() <= 58 {
        format!("'{value}'")
    } else {
        format!("'{}...", value.chars().take(54).collect::<String>())
    };
    let message = format!("{field} = {shown}: allowed {}", names.join(", "));
    let value = PyString::new(py, value).into_any();
    match PyTuple::new(py, allowed) {
        Ok(a) => invalid_error(py, message, field, value, a.into_any()),
        Err(e) => e,
    }
}

/// `message` with every decimal number longer than 20 characters (`1e300` printed as 301
/// digits by Rust's `Display` of `f64`) rewritten in scientific notation (`1e300`), so no
/// message is long because of one number.
fn compact_numbers(message: &str) -> String {
    fn flush(run: &mut String, out: &mut String) {
        match run.parse::<f64>() {
            Ok(x) if run.len() > 20 => out.push_str(&bikecore::error::short(x)),
            _ => out.push_str(run),
        }
        run.clear();
    }
    let mut out = String::with_capacity(message.len());
    let mut run = String::new();
    for c in message.chars() {
        if c.is_ascii_digit() || (c == '.' && !run.is_empty() && !run.contains('.')) {
            run.push(c);
        } else {
            flush(&mut run, &mut out);
            out.push(c);
        }
    }
    flush(&mut run, &mut out);
    out
}

/// Convert a bikecore error into the matching Python exception.
pub fn to_py(e: BikestabError) -> PyErr {
    let message = compact_numbers(&e.to_string());
    match e {
        BikestabError::Numerical(_) => PyRuntimeError::new_err(message),
        BikestabError::Shape(_) => PyValueError::new_err(message),
        BikestabError::InvalidParameter {
            name,
            value,
            allowed,
        } => Python::attach(|py| {
            let value = PyFloat::new(py, value).into_any();
            let allowed = PyString::new(py, &allowed).into_any();
            invalid_error(py, message, &name, value, allowed)
        }),
        BikestabError::UnknownParameter { name, allowed } => Python::attach(|py| {
            let names: Vec<&str> = allowed.split(", ").collect();
            match PyTuple::new(py, names) {
                Ok(t) => invalid_error(py, message, &name, py.None().into_bound(py), t.into_any()),
                Err(e) => e,
            }
        }),
    }
}
