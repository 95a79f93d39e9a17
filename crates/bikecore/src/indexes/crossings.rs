//! Avoided crossings and near-collisions of a mode's root with another root: where the
//! integrands bend sharply although they are analytic (branch points close to the real
//! axis), located from the skeleton and a few solves, and the pieces there cut into panels
//! of one width in the warped variable `t` of `v = v* + w sinh t` (see the [module
//! documentation](super)).

use super::breakpoints::split;
use super::gk15::{Piece, Warp};
use crate::error::Result;
use crate::modes::Analysis;
use num_complex::Complex64 as C;

/// Avoided crossings: `pieces` cut around each sharp bend of a real root of a mode of
/// `interest` ([`avoided_crossing`]) into panels of one width in the warped variable
/// ([`Warp`], [`warped`]); a piece holding several is first cut midway between
/// consecutive ones, each part warped about its own. Returns the pieces and, for each,
/// the index of the piece of `pieces` it lies in (same stability: no critical speed
/// inside).
pub(super) fn crossing_pieces(
    a: &mut Analysis<'_>,
    interest: &[Option<usize>; 3],
    pieces: &[Piece],
) -> Result<(Vec<Piece>, Vec<usize>)> {
    let mut out: Vec<Piece> = Vec::with_capacity(pieces.len());
    let mut parent: Vec<usize> = Vec::with_capacity(pieces.len());
    for (kp, p) in pieces.iter().enumerate() {
        let mut found: Vec<Warp> = vec![];
        let any = interest.iter().any(Option::is_some);
        if let Some(samples) = if any {
            skeleton_samples(a, p.a, p.b)?
        } else {
            None
        } {
            for m in interest.iter().flatten() {
                for (v, w) in avoided_crossing(a, *m, &samples)? {
                    found.push(Warp { v, w });
                }
                for (v, w) in complex_crossing(a, *m, &samples)? {
                    found.push(Warp { v, w });
                }
            }
        }
        // One warp per crossing (two modes of interest may both see it, or see a soft
        // and a sharp one there): the sharpest of those that overlap.
        found.sort_by(|x, y| x.w.total_cmp(&y.w).then(x.v.total_cmp(&y.v)));
        let mut kept: Vec<Warp> = vec![];
        for wp in found {
            if kept.iter().all(|k| (k.v - wp.v).abs() >= k.w + wp.w) {
                kept.push(wp);
            }
        }
        for q in warped_pieces(p, kept) {
            out.push(q);
            parent.push(kp);
        }
    }
    Ok((out, parent))
}

/// Piece `p` cut for the avoided crossings `found` inside it: midway between consecutive
/// crossings, then each part warped about its crossing and cut at [`warped`], its
/// outermost panels warped only near the crossing ([`plain_beyond`]); `p` itself when
/// there is none.
fn warped_pieces(p: &Piece, mut found: Vec<Warp>) -> Vec<Piece> {
    if found.is_empty() {
        return vec![*p];
    }
    found.sort_by(|x, y| x.v.total_cmp(&y.v));
    let mids: Vec<(f64, bool)> = found
        .windows(2)
        .map(|w| (0.5 * (w[0].v + w[1].v), false))
        .collect();
    let mut out = vec![];
    for (q, wp) in split(p, &mids).into_iter().zip(found) {
        let q = Piece {
            warp: Some(wp),
            ..q
        };
        let cuts: Vec<(f64, bool)> = warped(&wp, q.a, q.b)
            .into_iter()
            .map(|x| (x, false))
            .collect();
        for r in split(&q, &cuts) {
            out.extend(plain_beyond(&wp, &q, r));
        }
    }
    out
}

/// Where the outermost warped panel of a side turns plain: at `v* + (b - v*) / PLAIN_BEYOND`
/// on the right (its mirror on the left). The map `v = v* + w sinh t` is logarithmic far
/// from `v*`, so it brings every other singularity of the integrand near the real `t`
/// axis: one at speed `v*` + `r e^(i phi)` lands at `t` of about `ln(2 r / w) + i phi`.
/// For example, take the capsize root of factorial run 0 of the benchmark bicycle. Its
/// branch point nearest to `[0.29, 6.85]` m/s is at about `6.8 + 2.6i` m/s, at
/// `phi = 0.37` beside the end of that warped panel (79 solves). In speed, the
/// crossing's branch points `v* +- i w` (`w` far below `b - v*`) lie at `X - v*`, half the
/// plain part's length `b - X`, beyond its end. That puts them on the Bernstein ellipse
/// `rho = 2 + sqrt 3` of the part. The warped rest, `[t_a, t_X]`, is `ln 3` narrower in
/// `t`, clear of the singularities near its far end. Measured on the 2 x 512 factorial
/// (`solves_probe`, every area within 5.3e-11 of the rtol-1e-12 reference; issue 19's
/// step 18 in `docs/performance.md`): 215.8 -> 208.9 solves per run. Applied only to the
/// panels beyond `|t| = 6`, the divisors 2, 3, 4, 6 and 8 gave 213.1, 209.4, 209.9, 210.1
/// and 219.7; with the estimates of step 18, 2.5, 3 and 4 gave 201.0, 200.9 and 200.9.
const PLAIN_BEYOND: f64 = 3.0;

/// Part `r` of the piece `q` warped about `wp`: itself, or, if it is the outermost panel
/// of a side beyond the central one (`|t| >= WARP_STEP / 2` at its inner end), warped
/// up to `X` ([`PLAIN_BEYOND`]) and plain beyond (all plain if `X` lies inside).
fn plain_beyond(wp: &Warp, q: &Piece, r: Piece) -> Vec<Piece> {
    let inner = 0.5 * WARP_STEP * (1.0 - 1e-12);
    let plain = |x: Piece| Piece { warp: None, ..x };
    if r.b == q.b && wp.t(r.a) >= inner {
        let x = wp.v + (r.b - wp.v) / PLAIN_BEYOND;
        if x <= r.a {
            return vec![plain(r)];
        }
        match split(&r, &[(x, false)])[..] {
            [near, far] => vec![near, plain(far)],
            _ => vec![r],
        }
    } else if r.a == q.a && wp.t(r.b) <= -inner {
        let x = wp.v - (wp.v - r.a) / PLAIN_BEYOND;
        if x >= r.b {
            return vec![plain(r)];
        }
        match split(&r, &[(x, false)])[..] {
            [far, near] => vec![plain(far), near],
            _ => vec![r],
        }
    } else {
        vec![r]
    }
}

/// Speeds (increasing, the piece's ends first and last) and the eigenvalues there.
type Samples = (Vec<f64>, Vec<Vec<C>>);

/// The speeds of `(pa, pb)`'s skeleton nodes with its ends, and the eigenvalues there
/// (no solve at a node); None for fewer than three.
fn skeleton_samples(a: &mut Analysis<'_>, pa: f64, pb: f64) -> Result<Option<Samples>> {
    let mut xs: Vec<f64> = vec![pa];
    xs.extend(a.track.speeds.iter().copied().filter(|&v| v > pa && v < pb));
    xs.push(pb);
    if xs.len() < 3 {
        return Ok(None);
    }
    let mut vals = Vec::with_capacity(xs.len());
    for &x in &xs {
        vals.push(a.eval(x)?);
    }
    Ok(Some((xs, vals)))
}

/// Three samples with the one farthest from `v` replaced by `(v, d)`, sorted by speed;
/// false when two speeds coincide (no parabola through them).
fn replace_farthest<T: Copy>(p: &mut [(f64, T); 3], v: f64, d: T) -> bool {
    let far = (0..3)
        .max_by(|&x, &y| (p[x].0 - v).abs().total_cmp(&(p[y].0 - v).abs()))
        .expect("three points");
    p[far] = (v, d);
    p.sort_by(|x, y| x.0.total_cmp(&y.0));
    p[0].0 != p[1].0 && p[1].0 != p[2].0
}

/// Squared gap `(lambda_m - lambda_j)^2` between the real root of mode `m` (its largest)
/// and curve `j`; None where either is complex.
fn real_gap2(a: &Analysis<'_>, m: usize, j: usize, vals: &[C]) -> Option<f64> {
    let real = |z: C| z.im.abs() <= 1e-12 * (1.0 + z.re.abs());
    if a.mode_is_complex(m, vals) || !real(vals[j]) {
        return None;
    }
    let g = a.mode_real(m, vals);
    Some((vals[j].re - g) * (vals[j].re - g))
}

/// Vertex `(v, d, c)` of the parabola through three points: `d + c (x - v)^2`.
fn vertex(p: &[(f64, f64); 3]) -> Option<(f64, f64, f64)> {
    let [(x0, d0), (x1, d1), (x2, d2)] = *p;
    let f01 = (d1 - d0) / (x1 - x0);
    let f12 = (d2 - d1) / (x2 - x1);
    let c = (f12 - f01) / (x2 - x0);
    if !(c > 0.0 && c.is_finite()) {
        return None;
    }
    let v = 0.5 * (x0 + x1) - f01 / (2.0 * c);
    let d = d0 + f01 * (v - x0) + c * (v - x0) * (v - x1);
    Some((v, d, c))
}

/// An avoided crossing of the real root of mode `m` with another real root inside the
/// piece `(pa, pb)` of `samples` ([`skeleton_samples`]): there the squared gap `d(v) = (lambda_m - lambda_j)^2` of a locally
/// 2 x 2 coupling is analytic and close to `d* + c (v - v*)^2`, so the roots (and
/// `g_m`) have branch points at `v* +- i w`, `w = sqrt(d* / c)` (the gap over the
/// slope difference). Candidates are the skeleton nodes where `d` to some other real
/// curve `j` has a local minimum and `g_m`'s slope changes across by at least
/// `0.1 sqrt(c)` (the pair's slope difference); `v*` is the vertex of the parabola
/// through the three nodes, refined by replacing the farthest point with the vertex
/// (one solve each, at most 6, until it moves less than `w / 10`). Returns each
/// `(v*, w)` with `w < (pb - pa) / 64`, i.e. a bend sharp on the piece's scale; the
/// skeleton screen costs no solve.
fn avoided_crossing(a: &mut Analysis<'_>, m: usize, samples: &Samples) -> Result<Vec<(f64, f64)>> {
    let (xs, vals) = samples;
    let (pa, pb) = (xs[0], xs[xs.len() - 1]);
    let mut out = vec![];
    let n = vals[0].len();
    let small = |d: f64, c: f64| (d.max(0.0) / c).sqrt() < (pb - pa) / 64.0;
    let others: Vec<usize> = (0..n).filter(|j| !a.modes[m].curves.contains(j)).collect();
    for j in others {
        let ds: Vec<Option<f64>> = vals.iter().map(|vv| real_gap2(a, m, j, vv)).collect();
        for k in 1..xs.len() - 1 {
            let (Some(d0), Some(d1), Some(d2)) = (ds[k - 1], ds[k], ds[k + 1]) else {
                continue;
            };
            if !(d1 < d0 && d1 <= d2) {
                continue;
            }
            let mut p = [(xs[k - 1], d0), (xs[k], d1), (xs[k + 1], d2)];
            let Some((mut v, d, c)) = vertex(&p) else {
                continue;
            };
            // g_m itself must bend by about the pair's slope difference `sqrt(c)`.
            let g = |i: usize| a.mode_real(m, &vals[i]);
            let sl = (g(k) - g(k - 1)) / (xs[k] - xs[k - 1]);
            let sr = (g(k + 1) - g(k)) / (xs[k + 1] - xs[k]);
            if !small(d, c) || v <= pa || v >= pb || (sr - sl).abs() < 0.1 * c.sqrt() {
                continue;
            }
            for _ in 0..6 {
                let vv = a.eval(v)?;
                let Some(dv) = real_gap2(a, m, j, &vv) else {
                    break;
                };
                if !replace_farthest(&mut p, v, dv) {
                    break;
                }
                let Some((vn, dn, cn)) = vertex(&p) else {
                    break;
                };
                if dn.is_nan() || dn <= 0.0 || vn <= pa || vn >= pb {
                    break;
                }
                let w = (dn / cn).sqrt();
                let moved = (vn - v).abs();
                v = vn;
                if moved < 0.1 * w {
                    if small(dn, cn) {
                        out.push((v, w));
                    }
                    break;
                }
            }
        }
    }
    Ok(out)
}

/// Warp about a near-collision with a complex root whose branch point lies within the
/// piece's width over this of the real axis ([`complex_crossing`]). A real root passing a
/// pair bends both roots softly: on pista_rider's factorial run 470 the capsize root
/// passes the weave pair (-7.56 +- 3.31i 1/s) at 19.5 m/s, branch points about 0.7 m/s
/// off the axis, and the piece `[11.14, 21.75]` m/s took 183 solves, 62 warped. Measured
/// on the 2 x 512 factorial (`solves_probe`): 64, 16, 8, 4 and 2 gave 232.2, 230.8,
/// 228.8, 227.1 and 226.8 solves per run, every area within the same 5.9e-11 of the
/// rtol-1e-12 reference.
const COMPLEX_NEAR: f64 = 4.0;

/// The squared gap `(lambda_m - lambda_j)^2` of mode `m` (its upper member, or its real
/// root) and curve `j` (skipped below the real axis, so that a pair counts once) where
/// one of them is complex: analytic in `v` near a near-collision of the two.
fn complex_gap2(a: &Analysis<'_>, m: usize, j: usize, vals: &[C]) -> Option<C> {
    let lm = if a.mode_is_complex(m, vals) {
        a.modes[m]
            .curves
            .iter()
            .map(|&i| vals[i])
            .find(|z| z.im > 0.0)?
    } else {
        C::new(a.mode_real(m, vals), 0.0)
    };
    let lj = vals[j];
    if lj.im < 0.0 || (lm.im == 0.0 && lj.im == 0.0) {
        return None;
    }
    Some((lm - lj) * (lm - lj))
}

/// The zero nearest the real axis of the quadratic through three complex samples
/// `(x_k, d_k)` (Newton form), if any, and its second-order coefficient `c`.
fn complex_zero(p: &[(f64, C); 3]) -> Option<(C, C)> {
    let [(x0, d0), (x1, d1), (x2, d2)] = *p;
    let f01 = (d1 - d0) / (x1 - x0);
    let f12 = (d2 - d1) / (x2 - x1);
    let c = (f12 - f01) / (x2 - x0);
    // d0 + f01 (x - x0) + c (x - x0)(x - x1) = c y^2 + b y + d0, y = x - x0
    let b = f01 - c * (x1 - x0);
    if c.norm() == 0.0 || !c.re.is_finite() || !c.im.is_finite() {
        return None;
    }
    let disc = (b * b - 4.0 * c * d0).sqrt();
    let roots = [(-b + disc) / (2.0 * c), (-b - disc) / (2.0 * c)];
    roots
        .into_iter()
        .map(|y| y + x0)
        .filter(|z| z.re.is_finite() && z.im.is_finite())
        .min_by(|u, v| u.im.abs().total_cmp(&v.im.abs()))
        .map(|z| (z, c))
}

/// A near-collision of mode `m` with another curve `j` where one of them is complex (a
/// real root passing a pair, or two pairs), inside the piece `(pa, pb)` of `samples`: the squared gap `D(v)` ([`complex_gap2`]) is
/// analytic there and close to a quadratic, whose zero `v_b` is a branch point of both
/// roots, and `g_m` is singular at `v_b` and its conjugate. Candidates are the skeleton
/// nodes where `|D|` has a local minimum and `g_m`'s slope changes across by at least
/// `0.1 sqrt(|c|)`; `v_b` is the zero of the quadratic through the three nodes, refined
/// like [`avoided_crossing`]'s vertex (one solve at `Re v_b` each, at most 6, until it
/// moves less than `|Im v_b| / 10`). Returns `(Re v_b, |Im v_b|)` where
/// `|Im v_b| < (pb - pa) /` [`COMPLEX_NEAR`].
fn complex_crossing(a: &mut Analysis<'_>, m: usize, samples: &Samples) -> Result<Vec<(f64, f64)>> {
    let (xs, vals) = samples;
    let (pa, pb) = (xs[0], xs[xs.len() - 1]);
    let mut out = vec![];
    let n = vals[0].len();
    let others: Vec<usize> = (0..n).filter(|j| !a.modes[m].curves.contains(j)).collect();
    for j in others {
        // each sample's gap with its modulus (one hypot per sample, not per comparison)
        let ds: Vec<Option<(C, f64)>> = vals
            .iter()
            .map(|vv| complex_gap2(a, m, j, vv).map(|d| (d, d.norm())))
            .collect();
        for k in 1..xs.len() - 1 {
            let (Some((d0, n0)), Some((d1, n1)), Some((d2, n2))) = (ds[k - 1], ds[k], ds[k + 1])
            else {
                continue;
            };
            if !(n1 < n0 && n1 <= n2) {
                continue;
            }
            let mut p = [(xs[k - 1], d0), (xs[k], d1), (xs[k + 1], d2)];
            let Some((z, c)) = complex_zero(&p) else {
                continue;
            };
            // g_m itself must bend by about the pair's slope difference `sqrt(|c|)`.
            let g = |i: usize| a.mode_real(m, &vals[i]);
            let sl = (g(k) - g(k - 1)) / (xs[k] - xs[k - 1]);
            let sr = (g(k + 1) - g(k)) / (xs[k + 1] - xs[k]);
            let small = |z: C| z.im.abs() < (pb - pa) / COMPLEX_NEAR && z.re > pa && z.re < pb;
            if !small(z) || (sr - sl).abs() < 0.1 * c.norm().sqrt() {
                continue;
            }
            let mut v = z.re;
            for _ in 0..6 {
                let vv = a.eval(v)?;
                let Some(dv) = complex_gap2(a, m, j, &vv) else {
                    break;
                };
                if !replace_farthest(&mut p, v, dv) {
                    break;
                }
                let Some((zn, _)) = complex_zero(&p) else {
                    break;
                };
                if !small(zn) {
                    break;
                }
                let moved = (zn.re - v).abs();
                v = zn.re;
                if moved < 0.1 * zn.im.abs() {
                    out.push((v, zn.im.abs()));
                    break;
                }
            }
        }
    }
    Ok(out)
}

/// Width in `t` of the panels around an avoided crossing ([`warped`]). The nearest
/// branch points are at about `t = +- i pi / 2`, so the central panel (half-width 2) lies
/// in a Bernstein ellipse of parameter about 2.06: Gauss-Kronrod 15 alone converges to
/// about `2.06^-23 = 6e-8` of the panel, Patterson 31 far below the tolerance. Measured
/// on the factorial (`solves_probe`, `docs/performance.md`): 3 and 5 cost more solves.
const WARP_STEP: f64 = 4.0;

/// Cuts of `(pa, pb)` warped about an avoided crossing (`v = v* + w sinh t`): panels of
/// width [`WARP_STEP`] in `t`, the first centred on `v*`; the last on each side between
/// half and one and a half of it.
fn warped(wp: &Warp, pa: f64, pb: f64) -> Vec<f64> {
    let (ta, tb) = (wp.t(pa), wp.t(pb));
    let mut ts = vec![];
    for (dir, end) in [(-1.0, ta), (1.0, tb)] {
        let mut x = 0.5 * WARP_STEP * dir;
        while (end - x) * dir > 0.5 * WARP_STEP {
            ts.push(x);
            x += WARP_STEP * dir;
        }
    }
    ts.sort_by(f64::total_cmp);
    ts.into_iter()
        .map(|t| wp.v + wp.w * t.sinh())
        .filter(|&x| x > pa && x < pb)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The vertex of `d* + c (x - v*)^2` from three samples is exact (the squared gap
    /// of a 2 x 2 avoided crossing of two straight lines is this parabola).
    #[test]
    fn vertex_of_squared_gap() {
        let (vs, ds, c) = (0.022_866, 0.074_45, 17_775.0);
        let d = |x: f64| ds + c * (x - vs) * (x - vs);
        let p = [(0.0, d(0.0)), (0.0195, d(0.0195)), (0.0244, d(0.0244))];
        let (v, dm, cm) = vertex(&p).unwrap();
        assert!((v - vs).abs() < 1e-12, "{v}");
        assert!((dm - ds).abs() < 1e-9 * ds, "{dm}");
        assert!((cm - c).abs() < 1e-9 * c, "{cm}");
        // A maximum is no avoided crossing.
        assert!(vertex(&[(0.0, 1.0), (1.0, 2.0), (2.0, 1.0)]).is_none());
    }

    /// The zero of the quadratic through three complex samples is exact, and the one
    /// nearest the real axis is returned (the squared gap of a real root and a pair's
    /// member: complex coefficients, zeros off the axis on either side).
    #[test]
    fn zero_of_complex_squared_gap() {
        let (z1, z2) = (C::new(23.1, 0.005), C::new(22.7, -0.3));
        let c = C::new(3.0, -40.0);
        let d = |x: f64| c * (x - z1) * (x - z2);
        let p = [(22.5, d(22.5)), (23.75, d(23.75)), (25.0, d(25.0))];
        let (z, cz) = complex_zero(&p).unwrap();
        assert!((z - z1).norm() < 1e-12, "{z}");
        assert!((cz - c).norm() < 1e-9 * c.norm(), "{cz}");
        // A constant has no zero.
        let k = C::new(1.0, 1.0);
        assert!(complex_zero(&[(0.0, k), (1.0, k), (2.0, k)]).is_none());
    }

    /// Warped cuts lie at `t = +- 2, +- 6, ...` (`WARP_STEP` 4, the first panel centred on
    /// `v*`), the last panel on each side between 2 and 6 wide in `t`.
    #[test]
    fn warped_cuts() {
        let wp = Warp {
            v: 0.0229,
            w: 0.002,
        };
        // [0, 0.8119] is t in [-3.13, 6.67]: no cut on the left (-2 leaves 1.13 < 2),
        // one at t = 2 (6 would leave 0.67).
        let cuts = warped(&wp, 0.0, 0.8119);
        assert_eq!(cuts.len(), 1, "{cuts:?}");
        assert!((cuts[0] - (0.0229 + 0.002 * 2.0f64.sinh())).abs() < 1e-15);
        // A wide symmetric piece, t in [-8.29, 8.29]: cuts at -6, -2, 2, 6; at +- 1000 w
        // (t in [-7.6, 7.6]) only at -2 and 2.
        let ts = |x: Vec<f64>| -> Vec<f64> { x.iter().map(|&x| wp.t(x)).collect() };
        assert_eq!(ts(warped(&wp, 0.0229 - 2.0, 0.0229 + 2.0)).len(), 2);
        let cuts = warped(&wp, 0.0229 - 4.0, 0.0229 + 4.0);
        let ts = ts(cuts);
        assert_eq!(ts.len(), 4, "{ts:?}");
        for (t, e) in ts.iter().zip([-6.0, -2.0, 2.0, 6.0]) {
            assert!((t - e).abs() < 1e-9, "{ts:?}");
        }
    }

    /// A warped piece maps `u` in `[0, 1]` onto `[a, b]` with the Jacobian `dv/du` (a
    /// composite 5-point Gauss rule of `dv/du` gives `b - a` for each kind of end), and at
    /// a singular end the square-root substitution's `dv/du` still vanishes.
    #[test]
    fn warped_map() {
        let wp = Warp {
            v: 0.0229,
            w: 0.002,
        };
        for sing in [0, 1, 2] {
            let p = Piece {
                warp: Some(wp),
                ..Piece::new(0.030_154, 0.8119, sing)
            };
            assert!((p.map(0.0).0 - p.a).abs() < 1e-15 && (p.map(1.0).0 - p.b).abs() < 1e-15);
            // Composite Gauss-Legendre (5 points on 64 panels) of dv/du.
            let (x, w) = (
                [0.0, 0.538_469_310_105_683, 0.906_179_845_938_664],
                [
                    0.568_888_888_888_889,
                    0.478_628_670_499_366,
                    0.236_926_885_056_189,
                ],
            );
            let mut sum = 0.0;
            for k in 0..64 {
                let (c, h) = ((k as f64 + 0.5) / 64.0, 0.5 / 64.0);
                for (xi, wi) in x.iter().zip(w) {
                    for s in [-1.0, 1.0] {
                        let f = p.map(c + s * h * xi).1;
                        sum += if *xi == 0.0 { 0.5 } else { 1.0 } * wi * h * f;
                    }
                }
            }
            assert!(
                (sum - (p.b - p.a)).abs() < 1e-10 * (p.b - p.a),
                "{sing}: {sum}"
            );
        }
        let p = Piece {
            warp: Some(wp),
            ..Piece::new(0.030_154, 0.8119, 2)
        };
        assert_eq!(p.map(1.0).1, 0.0);
    }

    /// The outermost panels of a wide warped piece are warped only up to a third of the
    /// way from the crossing to the piece's ends, plain beyond; the central panel keeps
    /// its warp, and a narrow piece (the central panel alone) is unchanged.
    #[test]
    fn plain_beyond_the_crossing() {
        let wp = Warp { v: 0.0, w: 1e-3 };
        let p = Piece::new(-10.0, 10.0, 0);
        let out = warped_pieces(&p, vec![wp]);
        // t in [-9.9, 9.9]: cuts at -6, -2, 2, 6, and the outer panels cut at +- 10 / 3.
        let ends: Vec<(f64, f64, bool)> =
            out.iter().map(|q| (q.a, q.b, q.warp.is_some())).collect();
        assert_eq!(out.len(), 7, "{ends:?}");
        assert!(out.windows(2).all(|q| q[0].b == q[1].a));
        assert_eq!((out[0].a, out[6].b), (-10.0, 10.0));
        assert!((out[0].b + 10.0 / 3.0).abs() < 1e-15 && (out[6].a - 10.0 / 3.0).abs() < 1e-15);
        assert!(out[0].warp.is_none() && out[6].warp.is_none());
        assert!(out[1..6].iter().all(|q| q.warp == Some(wp)));
        assert!((wp.t(out[2].a) + 6.0).abs() < 1e-9 && (wp.t(out[4].b) - 6.0).abs() < 1e-9);
        // A piece inside the central panel (t in [-1, 1]) stays warped, uncut.
        let q = Piece::new(-1e-3, 1e-3, 0);
        let out = warped_pieces(&q, vec![wp]);
        assert_eq!(out.len(), 1);
        assert_eq!(out[0].warp, Some(wp));
        // An outer panel whose X lies inside it is plain as a whole: [4, 10] about
        // v* = 0 is t in [9.0, 9.9], X = 10 / 3 < 4.
        let out = warped_pieces(&Piece::new(4.0, 10.0, 0), vec![wp]);
        assert_eq!(out.len(), 1);
        assert_eq!(out[0].warp, None);
    }

    /// Two avoided crossings in one piece: cut midway, each part warped about its own
    /// crossing, the piece's singular end kept.
    #[test]
    fn two_crossings() {
        let p = Piece::new(0.0, 10.0, 2);
        let (w1, w2) = (Warp { v: 1.0, w: 0.01 }, Warp { v: 5.0, w: 0.02 });
        let out = warped_pieces(&p, vec![w2, w1]);
        let mid = out.iter().position(|q| q.a == 3.0).expect("a cut at 3");
        // Each side's outermost panel is plain beyond a third of the way from its
        // crossing to its part's end ([`plain_beyond`]): [0, 1 - 1 / 3], [1 + 2 / 3, 3],
        // [3, 5 - 2 / 3] and [5 + 5 / 3, 10] (with the piece's singular end); the
        // others are warped about their own crossing.
        let plain: Vec<(f64, f64)> = out
            .iter()
            .filter(|q| q.warp.is_none())
            .map(|q| (q.a, q.b))
            .collect();
        let expect = [
            (0.0, 1.0 - 1.0 / 3.0),
            (1.0 + 2.0 / 3.0, 3.0),
            (3.0, 5.0 - 2.0 / 3.0),
            (5.0 + 5.0 / 3.0, 10.0),
        ];
        assert_eq!(plain.len(), 4, "{plain:?}");
        for ((a, b), (x, y)) in plain.iter().zip(expect) {
            assert!((a - x).abs() < 1e-15 && (b - y).abs() < 1e-15, "{plain:?}");
        }
        assert!(out[..mid]
            .iter()
            .all(|q| q.warp.is_none_or(|w| w == w1) && q.sing == 0));
        assert!(out[mid..].iter().all(|q| q.warp.is_none_or(|w| w == w2)));
        assert_eq!(out.last().unwrap().sing, 2);
        assert!(out.windows(2).all(|q| q[0].b == q[1].a));
        assert_eq!((out[0].a, out.last().unwrap().b), (0.0, 10.0));
        // No crossing: the piece itself.
        assert_eq!(warped_pieces(&p, vec![]).len(), 1);
    }
}
