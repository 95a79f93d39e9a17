//! The smooth pieces of the index integrands: breakpoints at the ends and the critical
//! speeds of weave, capsize and wobble (singular at a coalescence), cuts where the
//! least-damped of them changes (zeros of `g_a - g_b` by Brent's method), and the
//! breakpoints the skeleton missed, found on the first panels (see the [module
//! documentation](super)); the warped panels are [`super::crossings`].

use super::gk15::{Piece, Segment};
use crate::brent::brent_from;
use crate::critical::Crossing;
use crate::error::Result;
use crate::modes::{coalescence_event, coalescence_speed, stability_change, Analysis, ModeEvent};
use num_complex::Complex64 as C;

/// The breakpoints of `[lo, hi]`: its ends and the critical speeds of the modes of
/// `interest`, sorted, with those closer than `1e-14 (1 + |v|)` merged; `true` marks a
/// coalescence (a square-root singularity of the real branch). A coalescence of a mode
/// that is unstable there (`Re lambda > 0`) is none: on both sides, up to the next
/// critical speed, its area's integrand `max(0, -g_m)` and the self-stability integrand
/// are zero, and the other modes' roots are analytic across it.
pub(super) fn breakpoints(
    critical: &[ModeEvent],
    interest: &[Option<usize>; 3],
    lo: f64,
    hi: f64,
) -> Vec<(f64, bool)> {
    let is_interest = |m: usize| interest.contains(&Some(m));
    let mut bps: Vec<(f64, bool)> = vec![(lo, false), (hi, false)];
    for e in critical {
        if is_interest(e.mode) {
            let sing = matches!(
                e.crossing,
                Crossing::RealToComplex | Crossing::ComplexToReal
            );
            if sing && e.eigenvalue.re > 0.0 {
                continue;
            }
            bps.push((e.speed, sing));
        }
    }
    bps.sort_by(|x, y| x.0.total_cmp(&y.0));
    let mut merged: Vec<(f64, bool)> = vec![];
    for (v, s) in bps {
        match merged.last_mut() {
            Some(last) if (v - last.0).abs() <= 1e-14 * (1.0 + v.abs()) => last.1 |= s,
            _ => merged.push((v, s)),
        }
    }
    merged
}

/// The pieces between consecutive `breakpoints`, each stable one cut again where the
/// least-damped mode of `interest` changes; a piece between two coalescences is halved
/// so that each half has its singularity at one end. The lead at an end of a stable
/// piece: at a change of stability of one mode (one of the `critical` speeds), that mode
/// (its `g_m` is 0 there, every other one negative), no solve; at a skeleton node (the
/// range's ends), its values, no solve; else (a coalescence end, where two modes may tie)
/// probed just inside. Costs those probes, the root finding, and one solve for the
/// stability of a piece without a skeleton node well inside it.
pub(super) fn switch_pieces(
    a: &mut Analysis<'_>,
    interest: &[Option<usize>; 3],
    breakpoints: &[(f64, bool)],
    critical: &[ModeEvent],
) -> Result<Vec<Piece>> {
    // The one mode of interest changing stability at a (non-singular) breakpoint `v`.
    let changes_at = |v: f64| {
        let mut hits = critical.iter().filter(|e| {
            interest.contains(&Some(e.mode))
                && matches!(e.crossing, Crossing::Stabilises | Crossing::Destabilises)
                && (e.speed - v).abs() <= 1e-14 * (1.0 + v.abs())
        });
        match (hits.next(), hits.next()) {
            (Some(e), None) => Some(e.mode),
            _ => None,
        }
    };
    let mut pieces: Vec<Piece> = vec![];
    for w in breakpoints.windows(2) {
        let ((pa, sa), (pb, sb)) = (w[0], w[1]);
        let mut pts: Vec<f64> = vec![pa];
        pts.extend(a.track.speeds.iter().copied().filter(|&v| v > pa && v < pb));
        pts.push(pb);
        // Whether the piece is stable (it holds no critical speed, so any speed inside
        // decides): at the skeleton node nearest its middle if one lies in its central
        // 98% (no solve), else at its middle.
        let vm = 0.5 * (pa + pb);
        let inner = pts[1..pts.len() - 1]
            .iter()
            .copied()
            .filter(|&v| (v - vm).abs() <= 0.49 * (pb - pa))
            .min_by(|x, y| (x - vm).abs().total_cmp(&(y - vm).abs()));
        let mid = a.eval(inner.unwrap_or(vm))?;
        let mut cuts: Vec<f64> = vec![];
        if least_damped(a, interest, &mid).0 < 0.0 {
            // Least-damped switches inside a stable piece: zeros of g_a - g_b, probed at
            // the skeleton nodes (the ends just inside: a coalescence end may be a tie).
            let mut prev: Option<(f64, usize)> = None;
            let last = pts.len() - 1;
            for (k, &v) in pts.iter().enumerate() {
                let end = (k == 0 && !sa) || (k == last && !sb);
                let known = if end { changes_at(v) } else { None };
                let probe = if known.is_some() || (end && a.track.speeds.contains(&v)) {
                    v
                } else if k == 0 {
                    pa + 1e-6 * (pb - pa)
                } else if k == last {
                    pb - 1e-6 * (pb - pa)
                } else {
                    v
                };
                let lead = match known {
                    Some(m) => Some(m),
                    None => {
                        let vals = a.eval(probe)?;
                        least_damped(a, interest, &vals).1
                    }
                };
                let Some(m) = lead else {
                    break;
                };
                if let Some((vp, mp)) = prev {
                    if mp != m {
                        // The skeleton nodes on either side (free: no solve).
                        let near: Vec<f64> = [k.checked_sub(2), Some(k + 1)]
                            .into_iter()
                            .flatten()
                            .filter(|&n| n >= 1 && n + 1 < pts.len())
                            .map(|n| pts[n])
                            .collect();
                        switches(a, interest, (vp, mp), (probe, m), &near, 8, &mut cuts)?;
                    }
                }
                prev = Some((probe, m));
            }
        }
        cuts.sort_by(f64::total_cmp);
        let mut ends = vec![(pa, sa)];
        ends.extend(cuts.iter().map(|&c| (c, false)));
        ends.push((pb, sb));
        pieces.extend(pieces_between(&ends));
    }
    Ok(pieces)
}

/// Cuts inside one piece: `(speed, singular)`, sorted (`true` at a coalescence).
pub(super) type Cuts = Vec<(f64, bool)>;

/// Breakpoints inside the pieces that the skeleton's probes missed, found from the first
/// quadrature panel of each piece flagged in `check` (two events between neighbouring
/// skeleton nodes, so both nodes look alike):
///
/// - least-damped switches: the lead changes between two neighbouring Kronrod nodes with
///   every mode stable ([`Segment::lead_changes`]), located by [`switches`] (Brent);
/// - coalescences of a curve of a mode of interest with another curve (a pair that
///   forms and splits again): a curve turns complex or real between two neighbouring
///   nodes ([`Segment::complex_changes`]), located by [`coalescence`]; marked `true`
///   (a square-root singularity of the real side), and a critical speed of the mode
///   when the other curve is its own;
/// - changes of stability: `g_m` changes sign between two neighbouring nodes
///   ([`Segment::sign_changes`]), located by Brent to `ROOT_TOL` (`modes/events.rs`);
///   a critical speed.
///
/// Returns, per piece, the sorted cuts strictly inside it (empty where none), and the
/// critical speeds found.
pub(super) fn missed_breakpoints(
    a: &mut Analysis<'_>,
    interest: &[Option<usize>; 3],
    pieces: &[Piece],
    first: &[(Segment, usize)],
    check: &[bool],
) -> Result<(Vec<Cuts>, Vec<ModeEvent>)> {
    let mut out = Vec::with_capacity(pieces.len());
    let mut events = vec![];
    for ((p, (s, _)), &c) in pieces.iter().zip(first).zip(check) {
        let mut cuts: Vec<(f64, bool)> = vec![];
        if c {
            for (v0, g0, v1, g1, m) in s.sign_changes(p, interest) {
                let e = stability_change(a, m, (v0, g0), (v1, g1), &[])?;
                cuts.push((e.speed, false));
                events.push(e);
            }
            let mut found = vec![];
            for (v0, m0, v1, m1) in s.lead_changes(p) {
                switches(a, interest, (v0, m0), (v1, m1), &[], 8, &mut found)?;
            }
            cuts.extend(found.into_iter().map(|x| (x, false)));
            for (v0, v1, m) in s.complex_changes(p, interest) {
                if let Some((x, own, to_complex)) = coalescence(a, m, v0, v1)? {
                    cuts.push((x, true));
                    if own {
                        let at = a.eval(x)?;
                        events.push(coalescence_event(a, m, x, to_complex, &at));
                    }
                }
            }
        }
        // Far enough inside that both parts keep a width (the merge distance of the
        // breakpoints), and merged like them.
        let gap = |x: f64| 1e-14 * (1.0 + x.abs());
        cuts.retain(|&(x, _)| x - p.a > gap(x) && p.b - x > gap(x));
        cuts.sort_by(|x, y| x.0.total_cmp(&y.0));
        let mut merged: Vec<(f64, bool)> = vec![];
        for (x, sing) in cuts {
            match merged.last_mut() {
                Some(last) if x - last.0 <= gap(x) => last.1 |= sing,
                _ => merged.push((x, sing)),
            }
        }
        out.push(merged);
    }
    Ok((out, events))
}

/// The coalescence in `(v0, v1)` of a curve of mode `m` with another curve: one side has
/// a complex curve `i` of `m`, paired with the curve `j` nearest its conjugate, and the
/// local discriminant `Re (lambda_i - lambda_j)^2` (positive where both are real,
/// negative where they are a pair) changes sign; its zero as for the critical speeds
/// ([`coalescence_speed`]). Returns the speed,
/// whether the other curve is one of `m`'s own (a critical speed of `m`) and whether the
/// pair forms (rather than splits) as the speed increases; None if the curves involved do
/// not bracket a zero.
fn coalescence(
    a: &mut Analysis<'_>,
    m: usize,
    v0: f64,
    v1: f64,
) -> Result<Option<(f64, bool, bool)>> {
    let (x0, x1) = (a.eval(v0)?, a.eval(v1)?);
    let curves = a.modes[m].curves.clone();
    let to_complex = curves.iter().any(|&i| x1[i].im != 0.0);
    let side = if to_complex { &x1 } else { &x0 };
    let Some(i) = curves.iter().copied().find(|&i| side[i].im != 0.0) else {
        return Ok(None);
    };
    let Some(j) = (0..side.len()).filter(|&j| j != i).min_by(|&x, &y| {
        (side[x] - side[i].conj())
            .norm_sqr()
            .total_cmp(&(side[y] - side[i].conj()).norm_sqr())
    }) else {
        return Ok(None);
    };
    let x = coalescence_speed(a, (i, j), (v0, v1), (&x0, &x1), &[])?;
    Ok(x.map(|x| (x, curves.contains(&j), to_complex)))
}

/// Piece `p` cut at the sorted `cuts` strictly inside it, `true` marking a coalescence
/// (the parts on both sides get the substitution at that end); a singular end of `p`
/// stays with the part that holds it, and a part singular at both ends is halved (as in
/// [`switch_pieces`]).
pub(super) fn split(p: &Piece, cuts: &[(f64, bool)]) -> Vec<Piece> {
    let mut ends = vec![(p.a, p.sing == 1)];
    ends.extend_from_slice(cuts);
    ends.push((p.b, p.sing == 2));
    let mut out = pieces_between(&ends);
    for q in &mut out {
        q.warp = p.warp;
    }
    out
}

/// The pieces between consecutive `ends` (`true`: a coalescence, where the substitution
/// goes), skipping empty ones; a piece singular at both ends is halved, so that each half
/// has its singularity at one end.
fn pieces_between(ends: &[(f64, bool)]) -> Vec<Piece> {
    let mut out = vec![];
    for e in ends.windows(2) {
        let ((x0, s0), (x1, s1)) = (e[0], e[1]);
        if x1 <= x0 {
            continue;
        }
        if s0 && s1 {
            let xm = 0.5 * (x0 + x1);
            out.push(Piece::new(x0, xm, 1));
            out.push(Piece::new(xm, x1, 2));
        } else {
            let sing = if s0 {
                1
            } else if s1 {
                2
            } else {
                0
            };
            out.push(Piece::new(x0, x1, sing));
        }
    }
    out
}

/// The largest real part among the modes of interest and its mode.
fn least_damped(
    a: &Analysis<'_>,
    interest: &[Option<usize>; 3],
    vals: &[C],
) -> (f64, Option<usize>) {
    let mut best = (f64::NEG_INFINITY, None);
    for m in interest.iter().flatten() {
        let g = a.mode_real(*m, vals);
        if g > best.0 {
            best = (g, Some(*m));
        }
    }
    best
}

/// Bracket width [m/s] to which a least-damped switch is located. A switch is a kink of
/// the self-stability integrand only (no critical speed is reported there), so a cut `d`
/// off the kink leaves a panel with a kink `d` inside its end, an area error of at most
/// `|jump of slope| d^2 / 2`: 5e-13 1/s m/s even for a jump of 1e6 1/s per m/s, far
/// inside the tolerance of any area. Against `ROOT_TOL` (2e-12, `modes/events.rs`) it
/// saves about one Brent step per switch (the solves measured: `docs/performance.md`,
/// issue 19's step 11).
const SWITCH_TOL: f64 = 1e-9;

/// Speeds in `(x0, x1)` where the least-damped mode changes from `m0` (at x0) to `m1`
/// (at x1): the zero of `g_m0 - g_m1` by Brent to [`SWITCH_TOL`], using its values at the
/// speeds `near` too ([`brent_from`]; speeds already evaluated, such as skeleton nodes);
/// if a third mode leads there, the two halves are searched again (at most `depth`
/// levels).
fn switches(
    a: &mut Analysis<'_>,
    interest: &[Option<usize>; 3],
    (x0, m0): (f64, usize),
    (x1, m1): (f64, usize),
    near: &[f64],
    depth: u32,
    out: &mut Vec<f64>,
) -> Result<()> {
    let d = |a: &Analysis<'_>, vv: &[C]| a.mode_real(m0, vv) - a.mode_real(m1, vv);
    let (v0, v1) = (a.eval(x0)?, a.eval(x1)?);
    let (fa, fb) = (d(a, &v0), d(a, &v1));
    if fa * fb >= 0.0 {
        return Ok(());
    }
    let mut known = Vec::with_capacity(near.len());
    for &x in near {
        let vv = a.eval(x)?;
        known.push((x, d(a, &vv)));
    }
    let r = brent_from(
        |x| {
            let vv = a.eval(x)?;
            Ok(d(a, &vv))
        },
        (x0, fa),
        (x1, fb),
        &known,
        SWITCH_TOL,
    )?;
    let vr = a.eval(r)?;
    let (gmax, mr) = least_damped(a, interest, &vr);
    let gr = a.mode_real(m0, &vr).max(a.mode_real(m1, &vr));
    match mr {
        Some(mr) if depth > 0 && gr < gmax - 1e-12 * (1.0 + gmax.abs()) => {
            switches(a, interest, (x0, m0), (r, mr), &[], depth - 1, out)?;
            switches(a, interest, (r, mr), (x1, m1), &[], depth - 1, out)
        }
        _ => {
            out.push(r);
            Ok(())
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A coalescence is a singular breakpoint where its mode is stable (`Re lambda < 0`:
    /// the area's integrand has the real branch's square root) and no breakpoint where it
    /// is unstable (every integrand that involves the mode is zero on both sides); changes
    /// of stability are plain breakpoints, and events of modes of no interest none.
    #[test]
    fn unstable_coalescence_is_no_breakpoint() {
        let ev = |mode: usize, speed: f64, crossing: Crossing, re: f64| ModeEvent {
            mode,
            name: String::new(),
            label: crate::modes::Label::Weave,
            speed,
            crossing,
            eigenvalue: C::new(re, 0.0),
        };
        let critical = [
            ev(0, 0.81, Crossing::RealToComplex, 4.7),
            ev(0, 7.7, Crossing::Stabilises, 0.0),
            ev(1, 10.0, Crossing::ComplexToReal, -3.0),
            ev(1, 12.0, Crossing::RealToComplex, 0.0),
            ev(3, 14.0, Crossing::RealToComplex, -1.0),
        ];
        let interest = [Some(0), Some(1), Some(2)];
        assert_eq!(
            breakpoints(&critical, &interest, 0.0, 25.0),
            vec![
                (0.0, false),
                (7.7, false),
                (10.0, true),
                (12.0, true),
                (25.0, false)
            ]
        );
    }
}
