//! Time-domain responses: disturbances, speed profiles, linear and saturating tyres.
//!
//! Every model is `dx/dt = A(v) x + b u(t)` ([`StateSpace`](crate::model::StateSpace),
//! `A(v) = A0 + v A1 + v^2 A2`) with one disturbance input column `b` (a roll torque, a
//! steer torque or a lateral force at a point of the rear frame, see [`Input`]) and a
//! scalar signal `u(t)` ([`Signal`]).
//!
//! **Exact path** (constant speed, linear tyres, [`Method::Exact`]): between consecutive
//! output samples and signal breakpoints the input is either piecewise linear (first-order
//! hold, exact for tabulated inputs) or one piece of a sine; both are autonomous once the
//! state is augmented, so each step is one product with a matrix exponential
//! (Van Loan 1978, doi:10.1109/TAC.1978.1101743):
//!
//! ```text
//! d/dt [x; u; u'] = [[A, b, 0]; [0, 0, 1]; [0, 0, 0]] [x; u; u']          (linear piece)
//! d/dt [x; s; c]  = [[A, a b, 0]; [0, 0, w]; [0, -w, 0]] [x; s; c]          (a sin(w t) piece)
//! ```
//!
//! with `exp(G h)` from nalgebra's Pade scaling-and-squaring `DMatrix::exp`, computed once
//! per distinct step length. **Adaptive path** ([`Method::Adaptive`], required for a speed
//! profile or saturating tyres): the Dormand-Prince 5(4) pair with Hairer's PI step
//! control and 4th-order dense output (Dormand & Prince 1980,
//! doi:10.1016/0771-050X(80)90013-3; Hairer, Norsett & Wanner, *Solving ODEs I*, 2nd ed.,
//! Springer 1993, sec. II.4-II.6), restarted at every breakpoint of the signal and the
//! speed profile so each step sees a smooth right-hand side. A speed profile is
//! quasi-static: `A(v(t))`, no terms in `dv/dt`, static loads held.
//!
//! **Saturating tyres** ([`Tyres::Saturating`], extended model only): with the split
//! `A(v) = A_m(v) + Bl Lx` ([`LoadSplit`](crate::extended::LoadSplit)), the lateral force
//! and aligning moment of each tyre become `Fy = Fz Y_F(s)`, `Mz = Fz Y_M(m)` of the
//! normalised linear force `s = C_alpha a' + C_gamma g'` and moment
//! `m = -C_Malpha a' + C_Mgamma g'`, with `Y(s) = D sin(C atan(s / (C D)))`
//! ([`MagicFormula`]); the right-hand side is evaluated as
//! `A(v) x + b u + sum_k Bl[:, k] (Fz Y(l_k / Fz) - l_k)`, `l = Lx x`, so it equals the
//! linear one exactly when the correction vanishes.
//!
//! **Metrics** ([`envelope_metrics`]): roll half time `T_1/2`, doubling time `T_2`, the
//! fitted exponent, frequency and damping ratio from the peaks of the free response.

//!
//! **Layout**: `tyres` (the saturation laws) and `inputs` (disturbance, signal, speed
//! profile, [`SimSetup`]) at the bottom; `model` ([`SimModel`], the right-hand side,
//! [`Response`]) above them; `exact` (matrix-exponential propagation) and `dp5`
//! (adaptive Dormand-Prince) above that; `metrics` ([`envelope_metrics`]) on its own;
//! [`simulate`] and [`metrics_batch`] here.

mod dp5;
mod exact;
mod inputs;
mod metrics;
mod model;
mod tyres;

pub use inputs::{disturbance_end, Input, Method, Signal, SimSetup, Speed};
pub use metrics::{envelope_metrics, EnvelopeMetrics};
pub use model::{Response, SimModel};
pub use tyres::{MagicFormula, Saturation, Tyres};

use crate::checks;
use crate::error::{BikestabError, Result};
use dp5::run_adaptive;
use exact::run_exact;
use model::Rhs;
use rayon::prelude::*;

/// Names of the tyre loads in a [`Response`] of the extended model, in order.
pub const TYRE_LOAD_NAMES: [&str; 4] = ["Fy_r", "Fy_f", "Mz_r", "Mz_f"];

/// Largest number of output samples of one response (10^8 samples); the memory they
/// need is also held to [`checks::MAX_ALLOCATION_BYTES`] (1 GiB: t, the states, tyre
/// loads, input and speed, 8 bytes each per sample).
pub const MAX_SAMPLES: usize = 100_000_000;

/// Largest magnitude of any state (SI units: rad, rad/s, m, m/s) a response may reach:
/// `1e100`. The model is linear, so a response scales with its input and no smaller bound
/// holds for every input; but beyond 1e100 it is a hundred orders of magnitude outside
/// the range where the linearisation means anything, and close enough to overflow (the
/// tyre loads multiply the states by up to ~1e12; an unstable mode overflows to inf and
/// then NaN) that it is never a result. A response that grows past it (an unstable model
/// over a long time, a huge input) stops with [`BikestabError::InvalidParameter`] on
/// `t_end` naming the time it left the range (`check_state`), instead of returning
/// inf/NaN.
pub const MAX_STATE: f64 = 1e100;

/// The state `x` at time `t` lies within [`MAX_STATE`]; the error names the first state
/// `k` beyond it, its value and the time, and says which `t_end` is still valid.
pub(crate) fn check_state(x: &[f64], t: f64, t_end: f64) -> Result<()> {
    match x.iter().position(|v| v.is_nan() || v.abs() > MAX_STATE) {
        None => Ok(()),
        Some(k) if t == 0.0 => Err(BikestabError::invalid(
            "x0",
            x[k],
            format!(
                "the initial state (x0 plus an impulse at t = 0) has state {k} beyond |x| <= \
                 1e100 in SI units, far outside the linear range"
            ),
        )),
        Some(k) => Err(BikestabError::invalid(
            "t_end",
            t_end,
            format!(
                "the response leaves the linear range at t = {t} s (state {k} = {}, beyond \
                 |x| <= 1e100 in SI units, on its way to overflow: the model is unstable or \
                 the input too large); choose t_end < {t} s",
                crate::error::short(x[k])
            ),
        )),
    }
}

/// Simulate one response.
///
/// Errors: [`BikestabError::InvalidParameter`] for bad values (naming the argument and
/// its range), [`BikestabError::Shape`] for a wrong `x0` length or table shapes,
/// [`BikestabError::UnknownParameter`] for saturating tyres on the Whipple model or
/// `Method::Exact` where it does not apply, [`BikestabError::Numerical`] when the
/// adaptive step size collapses.
pub fn simulate(model: &SimModel, setup: &SimSetup) -> Result<Response> {
    let n = model.ss.n;
    let ns = setup.validate(n)?;
    let linear_const = matches!(setup.tyres, Tyres::Linear) && setup.speed.constant().is_some();
    let exact = match setup.method {
        Method::Auto => linear_const,
        Method::Adaptive => false,
        Method::Exact if linear_const => true,
        Method::Exact => return Err(BikestabError::UnknownParameter {
            name: "exact".to_string(),
            allowed:
                "method = auto or adaptive (the exact path needs a constant speed and linear tyres)"
                    .to_string(),
        }),
    };
    let mut rhs = Rhs::new(model, setup)?;
    let mut t = checks::try_vec("samples", ns)?;
    t.extend((0..ns).map(|k| k as f64 * setup.dt_out));
    let mut out = Response {
        n,
        t,
        x: checks::try_vec("samples", ns * n)?,
        tyre_loads: checks::try_vec("samples", if model.has_tyres() { ns * 4 } else { 0 })?,
        input: checks::try_vec("samples", ns)?,
        speed: checks::try_vec("samples", ns)?,
        steps: 0,
        rejected: 0,
        exact,
    };
    let mut x = setup.x0.clone().unwrap_or_else(|| vec![0.0; n]);
    if exact {
        run_exact(&mut rhs, setup, &mut x, &mut out)?;
    } else {
        run_adaptive(&mut rhs, setup, &mut x, &mut out)?;
    }
    for &t in &out.t {
        out.input.push(setup.signal.value(t));
        out.speed.push(setup.speed.at(t));
    }
    for k in 0..ns {
        let xk = out.x[k * n..(k + 1) * n].to_vec();
        rhs.tyre_loads(out.speed[k], &xk, &mut out.tyre_loads);
    }
    Ok(out)
}

/// Simulate many models with one setup and return the envelope metrics of state `state`,
/// in parallel over fixed chunks of 8 models (results are identical for any thread
/// count: each response is computed independently and deterministically).
pub fn metrics_batch(
    models: &[SimModel],
    setup: &SimSetup,
    state: usize,
) -> Result<Vec<EnvelopeMetrics>> {
    const CHUNK: usize = 8;
    if let Some(m) = models.iter().find(|m| state >= m.n_states()) {
        return Err(BikestabError::invalid(
            "state",
            state as f64,
            format!("state index must be < {}", m.n_states()),
        ));
    }
    let t_free = disturbance_end(setup);
    let chunks: Vec<Result<Vec<EnvelopeMetrics>>> = models
        .par_chunks(CHUNK)
        .map(|ms| {
            ms.iter()
                .map(|m| {
                    let r = simulate(m, setup)?;
                    envelope_metrics(&r.t, &r.state(state), t_free)
                })
                .collect()
        })
        .collect();
    let mut out = Vec::with_capacity(models.len());
    for c in chunks {
        out.extend(c?);
    }
    Ok(out)
}

#[cfg(test)]
mod limit_tests;
#[cfg(test)]
mod tests;
