//! The tyre closure with a per-tyre choice of lag: relaxation (the states `alpha_t`,
//! `gamma_t` of the module documentation of [`crate::extended`]) or none (a quasi-static
//! tyre whose forces follow the slip instantly).
//!
//! A no-lag tyre `t` has no slip or camber state; its slip and camber angles are the
//! algebraic functions of the mechanical state
//!
//! ```text
//! alpha_t = -s_t / v = -((S0 + v S1) u + (Q0 + v Q1) q)_t / v,      gamma_t = (G q)_t,
//! Fy_t = Fz_t (C_alpha alpha_t + C_gamma gamma_t),  Mz_t = Fz_t (-C_Malpha alpha_t + C_Mgamma gamma_t),
//! ```
//!
//! (Pacejka, *Tire and Vehicle Dynamics*, 3rd ed. 2012, sec. 1.2 and 7.2: the
//! steady-state slip angle of a tyre rolling at speed `v` with lateral sliding velocity
//! `s` is `-s / v`; the relaxation equation `sigma da'/dt + v a' = -s` with `sigma -> 0`).
//! The load law is then `f = (L_{-1} / v + L_0) x`, and
//!
//! ```text
//! dx/dt = A(v) x,   A(v) = A_{-1} / v + A0 + v A1 + v^2 A2,   A_{-1} = Bl L_{-1},
//! ```
//!
//! the state vector shrinks by two per no-lag tyre (rigid front, both tyres no-lag:
//! `phi, delta, v_y, r, phidot, deltadot`). `A_{-1}` makes the model singular at `v = 0`
//! (the tyre forces become the no-slip constraint of the Whipple model there): it is
//! defined for `v >= NO_LAG_MIN_SPEED` only.
//!
//! The normal loads enter as one input `fz = [Fz_r, Fz_f]` of the load law (`closure::load_law`), which is
//! linear in them, so a speed-dependent load `Fz(v) = Fz0 + v^2 Fz2` is the sum of two
//! calls (the `v^2` part then shifts every power of `v` of the law up by two).

//! The closure itself (the slip rows, the load law and the assembly) is the one of every
//! model, in the `closure` module.

/// The lag of one tyre's force and moment.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Lag {
    /// First-order relaxation of slip and camber (`sigma_alpha`, `sigma_gamma`): the
    /// states `alpha_t`, `gamma_t` (Doria & Roa 2017).
    #[default]
    Relaxation,
    /// No lag: the forces follow the slip `alpha = -s / v` and camber `gamma = G q`
    /// instantly; the tyre has no states and its relaxation lengths are not used.
    None,
}

impl Lag {
    /// The names of the choices, as the Python layer spells them.
    pub const NAMES: [&'static str; 2] = ["relaxation", "none"];

    /// The lag called `name` (`relaxation` or `none`).
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "relaxation" => Some(Self::Relaxation),
            "none" => Some(Self::None),
            _ => None,
        }
    }

    /// The name of this choice.
    pub fn name(self) -> &'static str {
        match self {
            Self::Relaxation => "relaxation",
            Self::None => "none",
        }
    }
}

/// Smallest speed [m/s] of a model with a no-lag tyre: 0.1 m/s.
///
/// The no-lag slip angle `-s / v` puts `1 / v` in the state matrix; its fast tyre-damped
/// roots grow like `-C_alpha Fz / (m v)` (about -1300 1/s for the benchmark bicycle at
/// 0.1 m/s), and at `v = 0` the model degenerates into the no-slip constraint. A steady
/// slip angle at walking pace below 0.1 m/s is no tyre model anyway (the tyre has not
/// rolled a relaxation length in the time of a motion), so the range stops there; every
/// face refuses lower speeds, and negative ones, with an error naming this bound.
pub const NO_LAG_MIN_SPEED: f64 = 0.1;

#[cfg(test)]
mod tests;
