//! bikecore: linearized lateral dynamics of bicycles and motorcycles.
//!
//! Everything numeric of bikestab lives here, free of Python: parameter validation
//! ([`params`]), the Whipple-Carvallo benchmark matrices ([`whipple`]), the extended model
//! with tyre slip, relaxation and front-frame twist compliance ([`extended`]), the common
//! state-space form ([`model`]), batched eigenvalues ([`eig`]), critical speeds
//! ([`critical`]), design changes ([`design`]) and factorial analysis ([`doe`]). The pyo3
//! layer in the root package only converts arrays and maps [`error::BikestabError`] to
//! Python exceptions.
#![deny(unsafe_code)]
#![warn(missing_docs)]
// Index loops mirror the matrix formulas they implement.
#![allow(clippy::needless_range_loop)]

pub mod brent;
pub mod checks;
pub mod critical;
pub mod design;
pub mod doe;
pub mod eig;
pub mod error;
pub mod extended;
mod extended_generated;
pub mod hqr;
pub mod indexes;
pub mod model;
pub mod modes;
pub mod parallel;
pub mod params;
pub mod sim;
pub mod whipple;

pub use error::{BikestabError, Result};
pub use extended::Extended;
pub use model::StateSpace;
pub use params::{Bicycle, Compliance, Tyre};
