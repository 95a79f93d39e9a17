//! Speed sweeps ([`sweep`]), mode shapes ([`mode_shape`]) and frequency responses
//! ([`frequency_response`]) of one model.

use super::analysis::Analysis;
use super::events::{critical_events, critical_events_seen, ModeEvent};
use super::label::Mode;
use super::lu::{lu_in_place, lu_solve};
use super::ModeOptions;
use crate::checks;
use crate::error::{BikestabError, Result};
use crate::model::StateSpace;
use num_complex::Complex64 as C;

/// A tracked, labelled sweep at the caller's speeds.
#[derive(Debug, Clone, PartialEq)]
pub struct Sweep {
    /// The speeds as given [m/s].
    pub speeds: Vec<f64>,
    /// `eigenvalues[k][i]`: curve `i` at `speeds[k]`; columns are continuous curves.
    pub eigenvalues: Vec<Vec<C>>,
    /// The modes (labels, names, curve indices).
    pub modes: Vec<Mode>,
    /// `curve_mode[i]`: mode of curve `i`.
    pub curve_mode: Vec<usize>,
    /// Every critical speed of every mode between the smallest and largest speed.
    pub critical: Vec<ModeEvent>,
    /// Eigenvalue solves used.
    pub solves: usize,
}

/// Track and label `ss` at `speeds` (any order; repeated speeds allowed), with the
/// critical speeds of every mode between the smallest and largest of them: those the
/// skeleton brackets ([`critical_events`]) and those that only `speeds` show, a pair
/// between two neighbouring skeleton nodes ([`critical_events_seen`]).
pub fn sweep(ss: &StateSpace, speeds: &[f64], opts: &ModeOptions) -> Result<Sweep> {
    let mut a = Analysis::new(ss, speeds, opts)?;
    // Evaluated in increasing order of speed (a refinement depends on what was evaluated
    // before it), whatever the order given.
    let mut order: Vec<usize> = (0..speeds.len()).collect();
    order.sort_by(|&i, &j| speeds[i].total_cmp(&speeds[j]));
    let mut eigenvalues = vec![vec![]; speeds.len()];
    for &i in &order {
        eigenvalues[i] = a.eval(speeds[i])?;
    }
    let lo = speeds.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = speeds.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let critical = if lo < hi {
        let mut events = critical_events(&mut a, lo, hi)?;
        let more = critical_events_seen(&mut a, lo, hi, speeds, &eigenvalues)?;
        if !more.is_empty() {
            events.extend(more);
            events.sort_by(|x, y| x.speed.total_cmp(&y.speed).then(x.mode.cmp(&y.mode)));
        }
        events
    } else {
        vec![]
    };
    Ok(Sweep {
        speeds: speeds.to_vec(),
        eigenvalues,
        modes: a.modes.clone(),
        curve_mode: a.curve_mode.clone(),
        critical,
        solves: a.solver.solves,
    })
}

/// A mode shape: the right eigenvector of one mode at one speed.
#[derive(Debug, Clone, PartialEq)]
pub struct ModeShape {
    /// The eigenvalue [1/s].
    pub eigenvalue: C,
    /// Eigenvector in state order, normalised so that its largest component is 1.
    pub vector: Vec<C>,
}

/// The shape of the mode called `name` (e.g. `weave`) at speed `v`: `A(v) x = lambda x`,
/// `x` normalised on its largest component (so `arg x_k` is the phase of state k
/// relative to it, e.g. how far steer leads roll in weave).
pub fn mode_shape(ss: &StateSpace, name: &str, v: f64, opts: &ModeOptions) -> Result<ModeShape> {
    let mut a = Analysis::new(ss, &[v], opts)?;
    let m = a
        .mode_named(name)
        .ok_or_else(|| BikestabError::UnknownParameter {
            name: name.to_string(),
            allowed: a
                .modes
                .iter()
                .map(|m| m.name.as_str())
                .collect::<Vec<_>>()
                .join(", "),
        })?;
    let vals = a.eval(v)?;
    let lam = a.mode_value(m, &vals);
    let vector = a.solver.eigenvectors(v, &[lam]).remove(0);
    Ok(ModeShape {
        eigenvalue: lam,
        vector,
    })
}

/// Frequency response `G(i w) = e_out^T (i w I - A(v))^-1 B e_in` of state `output` to
/// input `input` at each angular frequency `w = 2 pi f` (`freqs` in Hz), by one complex
/// LU solve per frequency. Returns the complex values.
pub fn frequency_response(
    ss: &StateSpace,
    v: f64,
    input: usize,
    output: usize,
    freqs: &[f64],
) -> Result<Vec<C>> {
    let n = ss.n;
    let m = ss.n_inputs();
    if input >= m || output >= n {
        return Err(BikestabError::Shape(format!(
            "input {input} of {m} / output {output} of {n} out of range"
        )));
    }
    checks::speed("v", v)?;
    ss.check_speeds("v", &[v])?;
    let a = ss.state_matrix(v);
    let norm = a.iter().fold(1.0_f64, |s, x| s.max(x.abs()));
    let mut out = Vec::with_capacity(freqs.len());
    let mut lu = vec![C::new(0.0, 0.0); n * n];
    let mut piv = vec![0; n];
    let mut x = vec![C::new(0.0, 0.0); n];
    for &f in freqs {
        checks::finite("freqs", f)?;
        let w = 2.0 * std::f64::consts::PI * f;
        for k in 0..n * n {
            lu[k] = C::new(-a[k], 0.0);
        }
        for i in 0..n {
            lu[i * n + i] += C::new(0.0, w);
        }
        lu_in_place(&mut lu, n, &mut piv, 1e-300 * norm);
        for i in 0..n {
            x[i] = C::new(ss.b[i * m + input], 0.0);
        }
        lu_solve(&lu, n, &piv, &mut x);
        out.push(x[output]);
    }
    Ok(out)
}
