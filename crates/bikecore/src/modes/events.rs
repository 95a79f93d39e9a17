//! Critical speeds of every mode of an [`Analysis`]: the zeros of its real part
//! `g_m(v) = max_i Re lambda_i(v)` (changes of stability) and the coalescences of two of
//! its real roots into a pair (or splits), each located by Brent's method to `2e-12` m/s
//! from the neighbouring skeleton nodes ([`crate::brent::brent_from`]).
//! At a coalescence the local discriminant `d(v) = Re (lambda_i - lambda_j)^2`
//! (`(r_1 - r_2)^2 > 0` on the real side, `-(2 Im lambda)^2 < 0` on the complex side) is
//! analytic with a simple zero, so it is the function bracketed.

use super::analysis::Analysis;
use super::Label;
use crate::brent::{brent, brent_from};
use crate::critical::Crossing;
use crate::error::Result;
use crate::roots::spectrum_scale;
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
/// `g_m` at two speeds, of opposite signs): the zero of `g_m` by Brent to [`ROOT_TOL`],
/// using its values `known` at other speeds (e.g. the neighbouring skeleton nodes;
/// [`brent_from`]).
pub(crate) fn stability_change(
    a: &mut Analysis<'_>,
    m: usize,
    (x0, g0): (f64, f64),
    (x1, g1): (f64, f64),
    known: &[(f64, f64)],
) -> Result<ModeEvent> {
    let v0 = brent_from(
        |x| {
            let vv = a.eval(x)?;
            Ok(a.mode_real(m, &vv))
        },
        (x0, g0),
        (x1, g1),
        known,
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

/// The coalescence of curves `i` and `j` in `(v0, v1)`, whose eigenvalues are `x0`
/// and `x1`: the zero of the local discriminant `Re (lambda_i - lambda_j)^2` (see the
/// module documentation) by Brent to [`ROOT_TOL`], using the discriminant at the speeds
/// `around` them too (e.g. the neighbouring skeleton nodes, with their eigenvalues;
/// [`brent_from`]); None if its end values do not bracket one (or one is NaN).
pub(crate) fn coalescence_speed(
    a: &mut Analysis<'_>,
    (i, j): (usize, usize),
    (v0, v1): (f64, f64),
    (x0, x1): (&[C], &[C]),
    around: &[(f64, &[C])],
) -> Result<Option<f64>> {
    let disc = |vv: &[C]| ((vv[i] - vv[j]) * (vv[i] - vv[j])).re;
    let (fa, fb) = (disc(x0), disc(x1));
    if fa * fb < 0.0 {
        let known: Vec<(f64, f64)> = around.iter().map(|(v, x)| (*v, disc(x))).collect();
        brent_from(
            |v| Ok(disc(&a.eval(v)?)),
            (v0, fa),
            (v1, fb),
            &known,
            ROOT_TOL,
        )
        .map(Some)
    } else {
        Ok(None)
    }
}

/// The event of mode `m`'s real roots forming a pair (`to_complex`) or a pair splitting
/// at `v`, with the eigenvalues `at` there: its eigenvalue is the real double root.
pub(crate) fn coalescence_event(
    a: &Analysis<'_>,
    m: usize,
    v: f64,
    to_complex: bool,
    at: &[C],
) -> ModeEvent {
    let crossing = if to_complex {
        Crossing::RealToComplex
    } else {
        Crossing::ComplexToReal
    };
    ModeEvent::of(a, m, v, crossing, C::new(a.mode_value(m, at).re, 0.0))
}

/// Dead band of a real part relative to the spectrum's scale
/// ([`crate::roots::spectrum_scale`]): `|g_m| <= ZERO_BAND * scale` is a numerical zero,
/// skipped by [`critical_events`] and by the quadrature's screen for missed changes of
/// stability, which must agree with it.
pub(crate) const ZERO_BAND: f64 = 1e-11;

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
        // Coalescences first: they split the real part into smooth pieces. Each point is
        // `(speed, g_m, the spectrum's scale, a coalescence)`.
        let point = |a: &Analysis<'_>, v: f64, vv: &[C], coalescence: bool| {
            (v, a.mode_real(m, vv), spectrum_scale(vv), coalescence)
        };
        let mut pts: Vec<(f64, f64, f64, bool)> = vec![];
        for k in 0..nodes.len() {
            if k > 0 {
                let (ca, cb) = (
                    a.mode_is_complex(m, &vals[k - 1]),
                    a.mode_is_complex(m, &vals[k]),
                );
                if ca != cb {
                    let side = if cb { &vals[k] } else { &vals[k - 1] };
                    if let Some((i, j)) = pair_curves(a, m, side) {
                        let (va, vb) = (nodes[k - 1], nodes[k]);
                        let ends = (&vals[k - 1][..], &vals[k][..]);
                        // The nodes beside the bracket, one on each side (the
                        // discriminant is analytic through the coalescence).
                        let around: Vec<(f64, &[C])> = [k.checked_sub(2), Some(k + 1)]
                            .into_iter()
                            .flatten()
                            .filter(|&n| n < nodes.len())
                            .map(|n| (nodes[n], &vals[n][..]))
                            .collect();
                        if let Some(v0) = coalescence_speed(a, (i, j), (va, vb), ends, &around)? {
                            let at = a.eval(v0)?;
                            out.push(coalescence_event(a, m, v0, cb, &at));
                            pts.push(point(a, v0, &at, true));
                        }
                    }
                }
            }
            pts.push(point(a, nodes[k], &vals[k], false));
        }
        pts.sort_by(|x, y| x.0.total_cmp(&y.0));
        // Zeros of g_m between signed points (a dead band skips numerical zeros), each
        // using g_m at the signed neighbours too, up to a coalescence of the mode (where
        // g_m is not smooth).
        let mut signed: Vec<(f64, f64, bool)> = vec![];
        for &(v, g, scale, coalescence) in &pts {
            if g.abs() > ZERO_BAND * scale {
                signed.push((v, g, coalescence));
            }
        }
        for k in 1..signed.len() {
            let ((vl, gl, cl), (v, g, c)) = (signed[k - 1], signed[k]);
            if gl * g < 0.0 {
                let mut known = vec![];
                if k >= 2 && !cl && !signed[k - 2].2 {
                    known.push((signed[k - 2].0, signed[k - 2].1));
                }
                if k + 1 < signed.len() && !c && !signed[k + 1].2 {
                    known.push((signed[k + 1].0, signed[k + 1].1));
                }
                out.push(stability_change(a, m, (vl, gl), (v, g), &known)?);
            }
        }
    }
    out.sort_by(|x, y| x.speed.total_cmp(&y.speed).then(x.mode.cmp(&y.mode)));
    Ok(out)
}

/// Critical speeds that [`critical_events`] cannot see, found at speeds already evaluated
/// (`speeds` with their curve-ordered `values`, e.g. a sweep's; read in place, not
/// copied): where a mode's real part or
/// root structure is the same at two neighbouring skeleton nodes (or `lo`, `hi`) but
/// changes at the speeds between them, an even number of events lies there (e.g. a mode
/// that destabilises and stabilises again within one base step). Each change between two
/// neighbouring speeds is located as in [`critical_events`] (Brent on the real part, or
/// on the local discriminant of the mode's pair). Intervals whose ends differ are left to
/// [`critical_events`], so its events are never found twice.
pub fn critical_events_seen(
    a: &mut Analysis<'_>,
    lo: f64,
    hi: f64,
    speeds: &[f64],
    values: &[Vec<C>],
) -> Result<Vec<ModeEvent>> {
    // The skeleton nodes inside (lo, hi), with their (tracked) values.
    let inner: Vec<f64> = a
        .track
        .speeds
        .iter()
        .copied()
        .filter(|&v| v > lo && v < hi)
        .collect();
    let mut skeleton = Vec::with_capacity(inner.len());
    for &v in &inner {
        skeleton.push((v, a.eval(v)?));
    }
    // Every point `(speed, values, is a node)` in speed order, one per speed (a node
    // where the sweep has the same speed).
    let mut pts: Vec<(f64, &[C], bool)> = speeds
        .iter()
        .zip(values)
        .filter(|(v, _)| **v >= lo && **v <= hi)
        .map(|(&v, x)| (v, &x[..], v == lo || v == hi))
        .chain(skeleton.iter().map(|(v, x)| (*v, &x[..], true)))
        .collect();
    pts.sort_by(|x, y| x.0.total_cmp(&y.0).then(y.2.cmp(&x.2)));
    pts.dedup_by(|later, first| {
        let same = later.0 == first.0;
        first.2 |= same && later.2;
        same
    });
    let mut out = vec![];
    for m in 0..a.modes.len() {
        let state = |a: &Analysis<'_>, vv: &[C]| {
            let g = a.mode_real(m, vv);
            let sign = if g.abs() <= ZERO_BAND * spectrum_scale(vv) {
                0
            } else if g > 0.0 {
                1
            } else {
                -1
            };
            (sign, a.mode_is_complex(m, vv))
        };
        let mut k0 = 0;
        while k0 + 1 < pts.len() {
            let mut k1 = k0 + 1;
            while k1 < pts.len() - 1 && !pts[k1].2 {
                k1 += 1;
            }
            if k1 > k0 + 1 && state(a, pts[k0].1) == state(a, pts[k1].1) {
                for k in k0..k1 {
                    let ((v0, x0, _), (v1, x1, _)) = (pts[k], pts[k + 1]);
                    let (s0, s1) = (state(a, x0), state(a, x1));
                    if s0.1 != s1.1 {
                        let side = if s1.1 { x1 } else { x0 };
                        if let Some((i, j)) = pair_curves(a, m, side) {
                            let disc = |vv: &[C]| ((vv[i] - vv[j]) * (vv[i] - vv[j])).re;
                            let (fa, fb) = (disc(x0), disc(x1));
                            if fa * fb < 0.0 {
                                let r = brent(|v| Ok(disc(&a.eval(v)?)), v0, v1, fa, fb, ROOT_TOL)?;
                                let at = a.eval(r)?;
                                let crossing = if s1.1 {
                                    Crossing::RealToComplex
                                } else {
                                    Crossing::ComplexToReal
                                };
                                let z = C::new(a.mode_value(m, &at).re, 0.0);
                                out.push(ModeEvent::of(a, m, r, crossing, z));
                            }
                        }
                    }
                    if s0.0 * s1.0 < 0 {
                        let (g0, g1) = (a.mode_real(m, x0), a.mode_real(m, x1));
                        out.push(stability_change(a, m, (v0, g0), (v1, g1), &[])?);
                    }
                }
            }
            k0 = k1;
        }
    }
    Ok(out)
}
