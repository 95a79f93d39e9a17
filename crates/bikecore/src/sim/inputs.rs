//! What defines one response apart from the model: where the disturbance enters
//! ([`Input`]), its signal `u(t)` ([`Signal`], in smooth pieces between breakpoints), the
//! speed profile ([`Speed`]), the method and tolerances ([`SimSetup`]).

use super::tyres::Tyres;
use super::MAX_SAMPLES;
use crate::checks;
use crate::error::{BikestabError, Result};

/// Where a disturbance enters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Input {
    /// Roll torque `Tphi` [N m] on the rear frame.
    RollTorque,
    /// Steer torque `Tdelta` [N m] between front and rear frame.
    SteerTorque,
    /// Lateral force \[N\], positive to the right, on the rear frame at `(x, z)` \[m\]
    /// (benchmark axes, e.g. the saddle).
    LateralForce {
        /// Forward coordinate \[m\].
        x: f64,
        /// Vertical coordinate \[m\] (down positive: above the ground is negative).
        z: f64,
    },
}

/// A scalar disturbance signal `u(t)`.
#[derive(Debug, Clone, PartialEq)]
pub enum Signal {
    /// No disturbance.
    Zero,
    /// Piecewise linear through `(t[i], u[i])`, zero outside `[t[0], t[last]]`; times
    /// non-decreasing, a repeated time is a jump (so a rectangular pulse is
    /// `[t0, t0, t1, t1] -> [0, a, a, 0]`).
    Table {
        /// Times \[s\], non-decreasing.
        t: Vec<f64>,
        /// Values at those times.
        u: Vec<f64>,
    },
    /// `amplitude sin(2 pi frequency (t - start))` for `start <= t <= start + cycles /
    /// frequency`, zero otherwise.
    Sine {
        /// Amplitude.
        amplitude: f64,
        /// Frequency \[Hz\] (> 0).
        frequency: f64,
        /// Start time \[s\] (>= 0).
        start: f64,
        /// Number of cycles (> 0).
        cycles: f64,
    },
    /// A Dirac impulse of `magnitude` (input units times s) at `time`: the state jumps by
    /// `b magnitude`; samples at `time` show the state just after.
    Impulse {
        /// Integral of the input [input units s].
        magnitude: f64,
        /// Time \[s\] (>= 0).
        time: f64,
    },
}

impl Signal {
    /// A rectangular pulse of `amplitude` from `start` for `duration` seconds.
    pub fn pulse(amplitude: f64, start: f64, duration: f64) -> Self {
        Self::Table {
            t: vec![start, start, start + duration, start + duration],
            u: vec![0.0, amplitude, amplitude, 0.0],
        }
    }

    /// Check the values; errors name the field and the allowed range.
    pub fn validate(&self) -> Result<()> {
        match self {
            Self::Zero => Ok(()),
            Self::Table { t, u } => {
                if t.len() != u.len() || t.is_empty() {
                    return Err(BikestabError::Shape(format!(
                        "a tabulated disturbance needs as many times as values (at least one), got {} and {}",
                        t.len(),
                        u.len()
                    )));
                }
                for &x in u {
                    checks::finite("disturbance value", x)?;
                }
                for (k, &x) in t.iter().enumerate() {
                    checks::non_negative("disturbance time", x)?;
                    if k > 0 && x < t[k - 1] {
                        return Err(BikestabError::invalid(
                            "disturbance time",
                            x,
                            "times must be non-decreasing",
                        ));
                    }
                }
                Ok(())
            }
            Self::Sine {
                amplitude,
                frequency,
                start,
                cycles,
            } => {
                checks::finite("amplitude", *amplitude)?;
                checks::positive("frequency", *frequency)?;
                checks::positive("cycles", *cycles)?;
                checks::non_negative("start", *start)
            }
            Self::Impulse { magnitude, time } => {
                checks::finite("amplitude", *magnitude)?;
                checks::non_negative("start", *time)
            }
        }
    }

    /// The time after which the signal is zero for good (0 for [`Signal::Zero`]).
    pub fn end(&self) -> f64 {
        match self {
            Self::Zero => 0.0,
            Self::Table { t, .. } => t.last().copied().unwrap_or(0.0),
            Self::Sine {
                frequency,
                start,
                cycles,
                ..
            } => start + cycles / frequency,
            Self::Impulse { time, .. } => *time,
        }
    }

    /// Times where the signal or its slope may jump (sorted, may repeat).
    pub(super) fn breakpoints(&self) -> Vec<f64> {
        match self {
            Self::Zero => vec![],
            Self::Table { t, .. } => t.clone(),
            Self::Sine { start, .. } => vec![*start, self.end()],
            Self::Impulse { time, .. } => vec![*time],
        }
    }

    /// The smooth piece active on the open interval `(ta, tb)` (no breakpoint inside).
    pub(super) fn piece(&self, ta: f64, tb: f64) -> Piece {
        let tm = 0.5 * (ta + tb);
        match self {
            Self::Zero | Self::Impulse { .. } => Piece::Linear {
                u0: 0.0,
                slope: 0.0,
            },
            Self::Table { t, u } => {
                let last = t.len() - 1;
                if tm < t[0] || tm > t[last] {
                    return Piece::Linear {
                        u0: 0.0,
                        slope: 0.0,
                    };
                }
                // k: last index with t[k] <= tm, then t[k] < tm < t[k+1]
                let k = t.partition_point(|&x| x <= tm).saturating_sub(1).min(last);
                if k == last {
                    return Piece::Linear {
                        u0: u[last],
                        slope: 0.0,
                    };
                }
                let slope = (u[k + 1] - u[k]) / (t[k + 1] - t[k]);
                Piece::Linear {
                    u0: u[k] + slope * (ta - t[k]),
                    slope,
                }
            }
            Self::Sine {
                amplitude,
                frequency,
                start,
                ..
            } => {
                if tm < *start || tm > self.end() {
                    Piece::Linear {
                        u0: 0.0,
                        slope: 0.0,
                    }
                } else {
                    let w = 2.0 * std::f64::consts::PI * frequency;
                    let ph = w * (ta - start);
                    Piece::Sine {
                        amplitude: *amplitude,
                        w,
                        s0: ph.sin(),
                        c0: ph.cos(),
                    }
                }
            }
        }
    }

    /// `u(t)` (right-continuous; an impulse reads 0).
    pub fn value(&self, t: f64) -> f64 {
        let eps = 1e-12 * (1.0 + t.abs());
        self.piece(t, t + eps).at(0.0)
    }

    pub(super) fn impulse(&self) -> Option<(f64, f64)> {
        match self {
            Self::Impulse { magnitude, time } => Some((*time, *magnitude)),
            _ => None,
        }
    }
}

/// A smooth piece of a signal, parametrised from the start of its interval.
#[derive(Debug, Clone, Copy)]
pub(super) enum Piece {
    Linear {
        u0: f64,
        slope: f64,
    },
    Sine {
        amplitude: f64,
        w: f64,
        s0: f64,
        c0: f64,
    },
}

impl Piece {
    /// Value at `tau` after the start of the interval.
    #[inline]
    pub(super) fn at(&self, tau: f64) -> f64 {
        match *self {
            Piece::Linear { u0, slope } => u0 + slope * tau,
            Piece::Sine {
                amplitude,
                w,
                s0,
                c0,
            } => {
                let (s, c) = (w * tau).sin_cos();
                amplitude * (s0 * c + c0 * s)
            }
        }
    }
}

/// Forward speed over time.
#[derive(Debug, Clone, PartialEq)]
pub enum Speed {
    /// Constant speed [m/s].
    Constant(f64),
    /// Piecewise linear through `(t[i], v[i])` (times strictly increasing), held at the
    /// end values outside the table; e.g. a ramp `t = [0, 40], v = [10, 20]`.
    Table {
        /// Times \[s\].
        t: Vec<f64>,
        /// Speeds [m/s].
        v: Vec<f64>,
    },
}

impl Speed {
    /// Check the values.
    pub fn validate(&self) -> Result<()> {
        match self {
            Self::Constant(v) => checks::speed("speed", *v),
            Self::Table { t, v } => {
                if t.len() != v.len() || t.is_empty() {
                    return Err(BikestabError::Shape(format!(
                        "a speed profile needs as many times as speeds (at least one), got {} and {}",
                        t.len(),
                        v.len()
                    )));
                }
                for &x in v {
                    checks::speed("speed", x)?;
                }
                for (k, &x) in t.iter().enumerate() {
                    checks::finite("speed time", x)?;
                    if k > 0 && x <= t[k - 1] {
                        return Err(BikestabError::invalid(
                            "speed time",
                            x,
                            "speed profile times must be strictly increasing",
                        ));
                    }
                }
                Ok(())
            }
        }
    }

    /// `v(t)`.
    pub fn at(&self, time: f64) -> f64 {
        match self {
            Self::Constant(v) => *v,
            Self::Table { t, v } => {
                let last = t.len() - 1;
                if time <= t[0] {
                    return v[0];
                }
                if time >= t[last] {
                    return v[last];
                }
                let k = t.partition_point(|&x| x <= time) - 1;
                v[k] + (v[k + 1] - v[k]) * (time - t[k]) / (t[k + 1] - t[k])
            }
        }
    }

    /// The speed when it is one number over the whole run.
    pub(super) fn constant(&self) -> Option<f64> {
        match self {
            Self::Constant(v) => Some(*v),
            Self::Table { v, .. } => v.iter().all(|x| *x == v[0]).then_some(v[0]),
        }
    }

    pub(super) fn breakpoints(&self) -> Vec<f64> {
        match self {
            Self::Constant(_) => vec![],
            Self::Table { t, .. } => t.clone(),
        }
    }
}

/// Integration method.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    /// [`Method::Exact`] when the speed is constant and the tyres linear, else adaptive.
    Auto,
    /// Matrix exponential of the augmented system (constant speed, linear tyres only).
    Exact,
    /// Dormand-Prince 5(4) with dense output.
    Adaptive,
}

/// Everything that defines one response except the model.
#[derive(Debug, Clone, PartialEq)]
pub struct SimSetup {
    /// End time \[s\] (> 0).
    pub t_end: f64,
    /// Output interval \[s\] (> 0, <= t_end); samples at `k dt_out <= t_end`.
    pub dt_out: f64,
    /// Where the disturbance enters.
    pub input: Input,
    /// The disturbance signal.
    pub signal: Signal,
    /// Forward speed.
    pub speed: Speed,
    /// Tyre law.
    pub tyres: Tyres,
    /// Initial state (None: zero), length n.
    pub x0: Option<Vec<f64>>,
    /// Method.
    pub method: Method,
    /// Relative tolerance of the adaptive path (> 0).
    pub rtol: f64,
    /// Absolute tolerance of the adaptive path (> 0).
    pub atol: f64,
}

impl SimSetup {
    /// A setup with default tolerances (`rtol = 1e-8`, `atol = 1e-10`), method `Auto`,
    /// linear tyres, zero initial state.
    pub fn new(t_end: f64, dt_out: f64, input: Input, signal: Signal, speed: Speed) -> Self {
        Self {
            t_end,
            dt_out,
            input,
            signal,
            speed,
            tyres: Tyres::Linear,
            x0: None,
            method: Method::Auto,
            rtol: 1e-8,
            atol: 1e-10,
        }
    }

    pub(super) fn validate(&self, n: usize) -> Result<usize> {
        checks::positive("t_end", self.t_end)?;
        checks::positive("dt_out", self.dt_out)?;
        if self.dt_out > self.t_end {
            return Err(BikestabError::invalid(
                "dt_out",
                self.dt_out,
                format!("must be <= t_end = {}", self.t_end),
            ));
        }
        let steps = (self.t_end / self.dt_out * (1.0 + 1e-12)).floor();
        if steps + 1.0 > MAX_SAMPLES as f64 {
            return Err(BikestabError::invalid(
                "dt_out",
                self.dt_out,
                format!("t_end / dt_out must give at most {MAX_SAMPLES} samples"),
            ));
        }
        // per sample: t, the n states, 4 tyre loads, input and speed (8 bytes each)
        checks::allocation(
            "dt_out",
            self.dt_out,
            steps + 1.0,
            8.0 * (n as f64 + 7.0),
            "samples (t_end / dt_out)",
        )?;
        if let Input::LateralForce { x, z } = self.input {
            checks::finite("force point x", x)?;
            checks::finite("force point z", z)?;
        }
        self.signal.validate()?;
        self.speed.validate()?;
        match &self.tyres {
            Tyres::Saturating(s) => s.validate()?,
            Tyres::Cubic(c) => c.validate()?,
            Tyres::Linear => {}
        }
        if let Some(x0) = &self.x0 {
            if x0.len() != n {
                return Err(BikestabError::Shape(format!(
                    "x0 needs {n} values (one per state), got {}",
                    x0.len()
                )));
            }
            for &x in x0 {
                checks::finite("x0", x)?;
            }
        }
        checks::positive("rtol", self.rtol)?;
        checks::positive("atol", self.atol)?;
        Ok(steps as usize + 1)
    }
}

/// Breakpoints in `(0, t_end)`, sorted and deduplicated within `tol`.
pub(super) fn breakpoints(setup: &SimSetup, tol: f64) -> Vec<f64> {
    let mut bp: Vec<f64> = setup
        .signal
        .breakpoints()
        .into_iter()
        .chain(setup.speed.breakpoints())
        .filter(|&t| t > tol && t < setup.t_end - tol)
        .collect();
    bp.sort_by(f64::total_cmp);
    bp.dedup_by(|a, b| (*a - *b).abs() <= tol);
    bp
}

pub(super) fn apply_impulse(setup: &SimSetup, b: &[f64], t: f64, tol: f64, x: &mut [f64]) {
    if let Some((ti, mag)) = setup.signal.impulse() {
        if (ti - t).abs() <= tol {
            for (xi, bi) in x.iter_mut().zip(b) {
                *xi += bi * mag;
            }
        }
    }
}

/// The time the disturbance of a setup ends (where the free response starts).
pub fn disturbance_end(setup: &SimSetup) -> f64 {
    setup.signal.end()
}
