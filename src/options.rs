//! Option strings from Python as enums, each converted in exactly one place.
//!
//! The pattern of polars' `Wrap<T>: FromPyObject`: a type lists its choices once
//! ([`Choice`]), and the one generic `impl FromPyObject for Wrap<T>` turns a string into
//! the enum or raises one `InvalidParameterError` (a `ValueError`) naming the option, the
//! value given and the allowed names (`.allowed`, a tuple). A non-string is a `TypeError`.

use crate::error::invalid_choice;
use bikecore::design::{Frame, Wheel};
use bikecore::sim::Method;
use bikecore::study::ModelKind;
use pyo3::prelude::*;
use pyo3::pybacked::PyBackedStr;

/// An enum whose values Python names by strings.
pub trait Choice: Sized + Copy + 'static {
    /// The option's name in error messages (`InvalidParameterError.field`).
    const FIELD: &'static str;
    /// Every value, in the order the allowed names are listed.
    const ALL: &'static [Self];
    /// The string that names `self`.
    fn name(self) -> &'static str;

    /// The allowed names, in the order of [`Choice::ALL`].
    fn names() -> Vec<&'static str> {
        Self::ALL.iter().map(|c| c.name()).collect()
    }
}

/// A Python string converted to the option `T` (see [`Choice`]).
#[derive(Debug, Clone, Copy)]
pub struct Wrap<T>(pub T);

impl<'a, 'py, T: Choice> FromPyObject<'a, 'py> for Wrap<T> {
    type Error = PyErr;

    fn extract(obj: Borrowed<'a, 'py, PyAny>) -> PyResult<Self> {
        let s: PyBackedStr = obj.extract()?;
        let s: &str = &s;
        T::ALL
            .iter()
            .find(|c| c.name() == s)
            .map(|&c| Wrap(c))
            .ok_or_else(|| invalid_choice(obj.py(), T::FIELD, s, &T::names()))
    }
}

impl Choice for ModelKind {
    const FIELD: &'static str = "model";
    const ALL: &'static [Self] = &ModelKind::ALL;
    fn name(self) -> &'static str {
        ModelKind::name(self)
    }
}

/// The input a disturbance enters through (`bikecore::sim::Input` without its point).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum InputKind {
    /// `Tphi`: a roll torque on the rear frame [N m].
    RollTorque,
    /// `Tdelta`: a steer torque between the frames [N m].
    SteerTorque,
    /// `lateral`: a lateral force on the rear frame at a point [N].
    LateralForce,
}

impl Choice for InputKind {
    const FIELD: &'static str = "input";
    const ALL: &'static [Self] = &[
        InputKind::RollTorque,
        InputKind::SteerTorque,
        InputKind::LateralForce,
    ];
    fn name(self) -> &'static str {
        match self {
            InputKind::RollTorque => "Tphi",
            InputKind::SteerTorque => "Tdelta",
            InputKind::LateralForce => "lateral",
        }
    }
}

/// The shape of a disturbance signal (`bikecore::sim::Signal` without its values).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SignalKind {
    /// `none`: no disturbance (a free response from `x0`).
    Zero,
    /// `sine`: a whole number of sine cycles.
    Sine,
    /// `impulse`: an impulse.
    Impulse,
    /// `pulse`: a rectangular pulse.
    Pulse,
    /// `table`: a piecewise linear table.
    Table,
}

impl Choice for SignalKind {
    const FIELD: &'static str = "disturbance";
    const ALL: &'static [Self] = &[
        SignalKind::Zero,
        SignalKind::Sine,
        SignalKind::Impulse,
        SignalKind::Pulse,
        SignalKind::Table,
    ];
    fn name(self) -> &'static str {
        match self {
            SignalKind::Zero => "none",
            SignalKind::Sine => "sine",
            SignalKind::Impulse => "impulse",
            SignalKind::Pulse => "pulse",
            SignalKind::Table => "table",
        }
    }
}

/// The tyre law of a response (`bikecore::sim::Tyres` without its saturation factors).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TyreLaw {
    /// `linear`: the linear tyres of the model.
    Linear,
    /// `saturating`: Magic-Formula saturation of the lateral force and yaw moment.
    Saturating,
    /// `cubic`: the Calspan cubic cornering law `Fy/Fz = C_alpha a + C3 a^3 + C_gamma g`.
    Cubic,
}

impl Choice for TyreLaw {
    const FIELD: &'static str = "tyres";
    const ALL: &'static [Self] = &[TyreLaw::Linear, TyreLaw::Saturating, TyreLaw::Cubic];
    fn name(self) -> &'static str {
        match self {
            TyreLaw::Linear => "linear",
            TyreLaw::Saturating => "saturating",
            TyreLaw::Cubic => "cubic",
        }
    }
}

impl Choice for bikecore::extended::Lag {
    const FIELD: &'static str = "lag";
    const ALL: &'static [Self] = &[
        bikecore::extended::Lag::Relaxation,
        bikecore::extended::Lag::None,
    ];
    fn name(self) -> &'static str {
        bikecore::extended::Lag::name(self)
    }
}

impl Choice for Method {
    const FIELD: &'static str = "method";
    const ALL: &'static [Self] = &[Method::Auto, Method::Exact, Method::Adaptive];
    fn name(self) -> &'static str {
        match self {
            Method::Auto => "auto",
            Method::Exact => "exact",
            Method::Adaptive => "adaptive",
        }
    }
}

impl Choice for Frame {
    const FIELD: &'static str = "frame";
    const ALL: &'static [Self] = &[Frame::Rear, Frame::Front];
    fn name(self) -> &'static str {
        match self {
            Frame::Rear => "rear_frame",
            Frame::Front => "front_frame",
        }
    }
}

impl Choice for Wheel {
    const FIELD: &'static str = "wheel";
    const ALL: &'static [Self] = &[Wheel::Front, Wheel::Rear];
    fn name(self) -> &'static str {
        match self {
            Wheel::Front => "front",
            Wheel::Rear => "rear",
        }
    }
}
