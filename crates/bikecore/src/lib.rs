//! bikecore: linearized lateral dynamics of bicycles and motorcycles.
//!
//! Everything numeric of bikestab lives here, free of Python; the pyo3 layer in the root
//! package only converts arrays and maps [`BikestabError`] to Python exceptions. The
//! modules in layers, leaves first (a module uses modules of its own or a lower layer,
//! never one above it):
//!
//! - leaves
//!   - [`error`]: the one error type [`BikestabError`] and [`Result`].
//!   - [`checks`]: argument checks shared by the analyses, one wording per rule.
//!   - [`brent`]: Brent's method for a bracketed root of a real function.
//!   - [`roots`]: sorting and conjugate-pair helpers shared by eig and hqr.
//!   - [`parallel`]: explicit thread counts for the batched routines.
//!   - [`params`]: bicycle, tyre and compliance parameters, validated.
//!   - [`design`]: consistent design changes (lumped masses, hub motors).
//! - models
//!   - [`whipple`]: the Whipple-Carvallo matrices `M, C1, K0, K2` (Meijaard et al. 2007).
//!   - [`model`]: the common state-space form `x' = A(v) x + B u` of every model.
//!   - [`extended`]: tyre slip, relaxation and front-frame twist compliance.
//! - eigenvalues
//!   - [`hqr`]: fixed-size Francis QR for `n <= 12`, single and batched over speeds.
//!   - [`eig`]: eigenvalues batched over speeds and parameter sets.
//!   - [`critical`]: exact critical speeds of the Whipple model from its quartic.
//! - tracking
//!   - [`modes`]: mode tracking across speed, labels, critical speeds of every mode.
//! - indexes and responses
//!   - [`indexes`]: stability areas, self-stability range, critical speeds over a range.
//!   - [`sim`]: time-domain responses with linear or saturating tyres.
//! - studies
//!   - [`doe`]: two-level factorial designs, effects, ANOVA, correlations.
//!   - [`study`]: the model kinds and the study table (index columns of a run).
#![deny(unsafe_code)]
#![warn(missing_docs)]
// Index loops mirror the matrix formulas they implement.
#![allow(clippy::needless_range_loop)]

mod aero_generated;
pub mod brent;
pub mod checks;
pub mod complex_step;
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
mod rider_generated;
pub mod roots;
pub mod sim;
pub mod study;
pub mod whipple;

pub use error::{BikestabError, Result};
pub use extended::aero::Aero;
pub use extended::Extended;
pub use model::StateSpace;
pub use params::{Bicycle, Compliance, Tyre};
