//! Critical speeds of every mode of an [`Analysis`]: the zeros of its real part
//! `g_m(v) = max_i Re lambda_i(v)` (changes of stability) and the coalescences of two of
//! its real roots into a pair (or splits), each located by Brent's method to `2e-12` m/s.
//! At a coalescence the local discriminant `d(v) = Re (lambda_i - lambda_j)^2`
//! (`(r_1 - r_2)^2 > 0` on the real side, `-(2 Im lambda)^2 < 0` on the complex side) is
//! analytic with a simple zero, so it is the function bracketed.

use super::analysis::Analysis;
use super::Label;
use crate::brent::brent;
use crate::critical::Crossing;
use crate::error::Result;
use num_complex::Complex64 as C;

/// A speed where a mode changes stability or root structure.
#[derive(Debug, Clone, PartialEq)]
pub struct ModeEvent {
    /// Mode index into [`Analysis::modes`].
    pub mode: usize,
    /// Mode name (`weave`, `capsize`, ...).
    pub name: String,
    /// Mode label.
    pub label: Label,
    /// Speed [m/s].
    pub speed: f64,
    /// What happens as v increases.
    pub crossing: Crossing,
    /// The mode's eigenvalue there (representative member).
    pub eigenvalue: C,
}

impl ModeEvent {
    /// The event `crossing` of mode `m` of `a` at `speed`, with its eigenvalue there.
    pub(crate) fn of(
        a: &Analysis<'_>,
        m: usize,
        speed: f64,
        crossing: Crossing,
        eigenvalue: C,
    ) -> Self {
        Self {
            mode: m,
            name: a.modes[m].name.clone(),
            label: a.modes[m].label,
            speed,
            crossing,
            eigenvalue,
        }
    }
}

/// Root tolerance of the critical speeds [m/s] (Brent's `tol`).
pub(crate) const ROOT_TOL: f64 = 2e-12;

/// The two curves of mode `m` that are conjugates in `vals` (None if it is not a pair).
fn pair_curves(a: &Analysis<'_>, m: usize, vals: &[C]) -> Option<(usize, usize)> {
    let cs = &a.modes[m].curves;
    for &i in cs {
        if vals[i].im > 0.0 {
            let j = cs.iter().copied().filter(|&j| j != i).min_by(|&x, &y| {
                (vals[x] - vals[i].conj())
                    .norm_sqr()
                    .sqrt()
                    .total_cmp(&(vals[y] - vals[i].conj()).norm_sqr().sqrt())
            })?;
            return Some((i, j));
        }
    }
    None
}

/// The change of stability of mode `m` between `(x0, g0)` and `(x1, g1)` (its real part
/// `g_m` at two speeds, of opposite signs): the zero of `g_m` by Brent to [`ROOT_TOL`].
pub(crate) fn stability_change(
    a: &mut Analysis<'_>,
    m: usize,
    (x0, g0): (f64, f64),
    (x1, g1): (f64, f64),
) -> Result<ModeEvent> {
    let v0 = brent(
        |x| {
            let vv = a.eval(x)?;
            Ok(a.mode_real(m, &vv))
        },
        x0,
        x1,
        g0,
        g1,
        ROOT_TOL,
    )?;
    let at = a.eval(v0)?;
    let crossing = if g1 < 0.0 {
        Crossing::Stabilises
    } else {
        Crossing::Destabilises
    };
    Ok(ModeEvent::of(a, m, v0, crossing, a.mode_value(m, &at)))
}

/// Every critical speed of every mode in `[lo, hi]`, sorted by speed.
pub fn critical_events(a: &mut Analysis<'_>, lo: f64, hi: f64) -> Result<Vec<ModeEvent>> {
    let mut nodes: Vec<f64> = vec![lo];
    nodes.extend(a.track.speeds.iter().copied().filter(|&v| v > lo && v < hi));
    nodes.push(hi);
    nodes.dedup();
    let mut vals = Vec::with_capacity(nodes.len());
    for &v in &nodes {
        vals.push(a.eval(v)?);
    }
    let mut out = vec![];
    for m in 0..a.modes.len() {
        // Coalescences first: they split the real part into smooth pieces.
        let mut pts: Vec<(f64, Vec<C>)> = vec![];
        for k in 0..nodes.len() {
            if k > 0 {
                let (ca, cb) = (
                    a.mode_is_complex(m, &vals[k - 1]),
                    a.mode_is_complex(m, &vals[k]),
                );
                if ca != cb {
                    let side = if cb { &vals[k] } else { &vals[k - 1] };
                    if let Some((i, j)) = pair_curves(a, m, side) {
                        let disc = |vv: &[C]| ((vv[i] - vv[j]) * (vv[i] - vv[j])).re;
                        let (va, vb) = (nodes[k - 1], nodes[k]);
                        let (fa, fb) = (disc(&vals[k - 1]), disc(&vals[k]));
                        if fa * fb < 0.0 {
                            let v0 = brent(|v| Ok(disc(&a.eval(v)?)), va, vb, fa, fb, ROOT_TOL)?;
                            let at = a.eval(v0)?;
                            let crossing = if cb {
                                Crossing::RealToComplex
                            } else {
                                Crossing::ComplexToReal
                            };
                            let z = C::new(a.mode_value(m, &at).re, 0.0);
                            out.push(ModeEvent::of(a, m, v0, crossing, z));
                            pts.push((v0, at));
                        }
                    }
                }
            }
            pts.push((nodes[k], vals[k].clone()));
        }
        pts.sort_by(|x, y| x.0.total_cmp(&y.0));
        // Zeros of g_m between signed points (a dead band skips numerical zeros).
        let mut last: Option<(f64, f64)> = None;
        for (v, vv) in &pts {
            let g = a.mode_real(m, vv);
            let scale = vv.iter().fold(1.0_f64, |s, z| s.max(z.norm_sqr().sqrt()));
            if g.abs() <= 1e-11 * scale {
                continue;
            }
            if let Some((vl, gl)) = last {
                if gl * g < 0.0 {
                    out.push(stability_change(a, m, (vl, gl), (*v, g))?);
                }
            }
            last = Some((*v, g));
        }
    }
    out.sort_by(|x, y| x.speed.total_cmp(&y.speed).then(x.mode.cmp(&y.mode)));
    Ok(out)
}
