//! Brent's method (zeroin) for a bracketed root of a real function: inverse quadratic
//! interpolation and secant steps, safeguarded by bisection, so it converges whenever
//! `f(a) f(b) < 0` (R. P. Brent, *Algorithms for Minimization without Derivatives*,
//! Prentice-Hall 1973, ch. 4; the `zeroin` of Forsythe, Malcolm & Moler 1977). Two
//! additions spare evaluations of a dear `f` (an eigenvalue solve each): the first
//! iterates by inverse interpolation through points already known ([`inverse_guess`],
//! [`brent_from`]), and a stop once an interpolation step is below the tolerance, instead
//! of a last step of the tolerance itself only to shrink the bracket.

use crate::error::Result;

/// A root of `f` in `[a, b]` with `fa = f(a)`, `fb = f(b)`, `fa fb < 0`: [`brent_from`]
/// without other known points.
pub fn brent(
    f: impl FnMut(f64) -> Result<f64>,
    a: f64,
    b: f64,
    fa: f64,
    fb: f64,
    tol: f64,
) -> Result<f64> {
    brent_from(f, (a, fa), (b, fb), &[], tol)
}

/// Most steps of inverse interpolation through the known points before zeroin takes over
/// in [`brent_from`].
pub const GUIDED: usize = 3;

/// Most points in one inverse interpolation of [`brent_from`].
pub const WINDOW: usize = 6;

/// A root of `f` in `[a, b]` with `fa = f(a)`, `fb = f(b)`, `fa fb < 0` (at most 200
/// evaluations; errors of `f` are passed on), using the points `known` (`(x, f(x))`
/// already evaluated, e.g. at the neighbouring skeleton nodes; any order). With
/// `tol1 = 2 eps |x| + tol / 2`:
///
/// 1. up to [`GUIDED`] steps of inverse interpolation ([`inverse_guess`]) through the
///    ends of the innermost bracket and the points of smallest `|f|` (the known points,
///    the ends and the steps taken; up to [`WINDOW`] in all, the largest `|f|` dropped
///    until they are monotone), each only where the zero lies inside that bracket; the
///    search ends where the secant correction from the previous step,
///    `f(x) (x - x') / (f(x) - f(x'))`, is at most `tol1 / 2`;
/// 2. zeroin's iteration on the innermost bracket, its best end and the nearest other
///    point of its sign as the previous iterate. It returns the best iterate `x` once the
///    bracket is at most `2 tol1` wide, or once an interpolation step from `x` (the
///    secant or inverse quadratic correction, `-f(x) / f'` to first order) is at most
///    `tol1 / 2`, where zeroin would spend one more evaluation on a step of `tol1` only to
///    shrink the bracket. Near a simple root the interpolation converges superlinearly,
///    so the error of `x` is then about that step: `tol1 / 2` or less.
pub fn brent_from(
    mut f: impl FnMut(f64) -> Result<f64>,
    (a0, fa0): (f64, f64),
    (b0, fb0): (f64, f64),
    known: &[(f64, f64)],
    tol: f64,
) -> Result<f64> {
    for (x, fx) in [(a0, fa0), (b0, fb0)] {
        if fx == 0.0 {
            return Ok(x);
        }
    }
    let (lo, hi) = (a0.min(b0), a0.max(b0));
    let mut pts: Vec<(f64, f64)> = known
        .iter()
        .copied()
        .filter(|p| p.1.is_finite())
        .chain([(a0, fa0), (b0, fb0)])
        .collect();
    pts.sort_by(|p, q| p.0.total_cmp(&q.0));
    pts.dedup_by(|p, q| p.0 == q.0);
    // The innermost bracket: the sign change inside [lo, hi] (the ends' signs differ).
    let inner = |pts: &[(f64, f64)]| {
        pts.windows(2)
            .position(|w| w[0].0 >= lo && w[1].0 <= hi && (w[0].1 > 0.0) != (w[1].1 > 0.0))
    };
    let mut best: Option<(f64, f64)> = None;
    for _ in 0..GUIDED {
        let Some(k) = inner(&pts) else { break };
        // The bracket's ends and the points of smallest |f| (the nearest the root, for
        // the interpolation's error is of the order of the product of their f), up to
        // WINDOW; the largest |f| dropped until they are monotone.
        let mut near: Vec<usize> = (0..pts.len()).filter(|&i| i != k && i != k + 1).collect();
        near.sort_by(|&i, &j| pts[i].1.abs().total_cmp(&pts[j].1.abs()));
        near.truncate(WINDOW - 2);
        let x = loop {
            let mut idx: Vec<usize> = near.iter().copied().chain([k, k + 1]).collect();
            idx.sort_unstable();
            let win: Vec<(f64, f64)> = idx.iter().map(|&i| pts[i]).collect();
            let x = inverse_guess(&win);
            if x.is_some() || near.pop().is_none() {
                break x;
            }
        };
        let Some(x) = x else { break };
        let fx = f(x)?;
        if fx == 0.0 {
            return Ok(x);
        }
        if !fx.is_finite() {
            break;
        }
        let tol1 = 2.0 * f64::EPSILON * x.abs() + 0.5 * tol;
        let pos = pts.partition_point(|p| p.0 < x);
        pts.insert(pos, (x, fx));
        // The secant correction from the previous step: the error of x to first order.
        if let Some((xb, fb)) = best {
            if fb != fx && (fx * (x - xb) / (fx - fb)).abs() <= 0.5 * tol1 {
                return Ok(x);
            }
        }
        best = Some((x, fx));
    }
    // The innermost bracket (the ends themselves if the known points show none, e.g.
    // where an end is a root or a value is not finite).
    let (p, q) = match inner(&pts) {
        Some(k) => (pts[k], pts[k + 1]),
        None => ((a0, fa0), (b0, fb0)),
    };
    let ((mut b, mut fb), (mut c, mut fc)) = if p.1.abs() <= q.1.abs() {
        (p, q)
    } else {
        (q, p)
    };
    // The previous iterate: the nearest other point of the best end's sign, else the
    // contrapoint (zeroin's start).
    let prev = pts
        .iter()
        .filter(|r| r.0 != b && (r.1 > 0.0) == (fb > 0.0))
        .min_by(|r, s| (r.0 - b).abs().total_cmp(&(s.0 - b).abs()))
        .copied();
    let (mut a, mut fa) = prev.unwrap_or((c, fc));
    let mut d = c - b;
    let mut e = d;
    for _ in 0..200 {
        if (fb > 0.0) == (fc > 0.0) {
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol1 = 2.0 * f64::EPSILON * b.abs() + 0.5 * tol;
        let xm = 0.5 * (c - b);
        if xm.abs() <= tol1 || fb == 0.0 {
            return Ok(b);
        }
        if e.abs() >= tol1 && fa.abs() > fb.abs() {
            let s = fb / fa;
            let (mut p, mut q);
            if a == c {
                p = 2.0 * xm * s;
                q = 1.0 - s;
            } else {
                let q0 = fa / fc;
                let r = fb / fc;
                p = s * (2.0 * xm * q0 * (q0 - r) - (b - a) * (r - 1.0));
                q = (q0 - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if p > 0.0 {
                q = -q;
            } else {
                p = -p;
            }
            if 2.0 * p < (3.0 * xm * q - (tol1 * q).abs()).min((e * q).abs()) {
                e = d;
                d = p / q;
                if d.abs() <= 0.5 * tol1 {
                    return Ok(b);
                }
            } else {
                d = xm;
                e = d;
            }
        } else {
            d = xm;
            e = d;
        }
        a = b;
        fa = fb;
        b += if d.abs() > tol1 { d } else { tol1.copysign(xm) };
        fb = f(b)?;
    }
    Ok(b)
}

/// The zero of the polynomial `x(y)` through the points `(x_k, y_k)` (inverse Lagrange
/// interpolation at `y = 0`), the first iterates of [`brent_from`] from points already
/// evaluated around a bracket; None unless the `x_k` increase and the `y_k` are strictly
/// monotone (the inverse is then single-valued on them), and the zero lies strictly
/// between the two points where `y` changes sign. With four points `h` apart about a
/// simple root, the error is of order `h^4` times the fourth derivative of the inverse.
pub fn inverse_guess(pts: &[(f64, f64)]) -> Option<f64> {
    let up = pts.windows(2).all(|w| w[0].0 < w[1].0 && w[0].1 < w[1].1);
    let down = pts.windows(2).all(|w| w[0].0 < w[1].0 && w[0].1 > w[1].1);
    if pts.len() < 2 || !(up || down) {
        return None;
    }
    let k = pts
        .windows(2)
        .position(|w| (w[0].1 > 0.0) != (w[1].1 > 0.0))?;
    let mut x = 0.0;
    for (i, &(xi, yi)) in pts.iter().enumerate() {
        let mut l = 1.0;
        for (j, &(_, yj)) in pts.iter().enumerate() {
            if j != i {
                l *= yj / (yj - yi);
            }
        }
        x += xi * l;
    }
    (x > pts[k].0 && x < pts[k + 1].0).then_some(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The root of `f` in `[a, b]` by [`brent_from`] with the values of `f` at `known`,
    /// and the evaluations it took.
    fn counted(f: impl Fn(f64) -> f64, a: f64, b: f64, known: &[f64], tol: f64) -> (f64, usize) {
        let mut n = 0;
        let known: Vec<(f64, f64)> = known.iter().map(|&x| (x, f(x))).collect();
        let r = brent_from(
            |x| {
                n += 1;
                Ok(f(x))
            },
            (a, f(a)),
            (b, f(b)),
            &known,
            tol,
        )
        .unwrap();
        (r, n)
    }

    /// The root of `cos x - x` (the Dottie number, 0.739085133215160641655...) within
    /// the tolerance 2e-12 on brackets of both orientations, whatever points are known
    /// (none, near the root, on one side, outside the bracket), and in fewer evaluations
    /// from the neighbouring points of a grid 0.3 apart than from the bracket alone.
    #[test]
    fn roots_to_tolerance_from_known_points() {
        let f = |x: f64| x.cos() - x;
        let root = 0.739_085_133_215_160_6;
        for (a, b) in [(0.0, 1.25), (1.25, 0.0)] {
            for known in [
                &[][..],
                &[0.74],
                &[0.2, 0.1],
                &[3.0, -1.0],
                &[0.7, 0.75, 0.8],
            ] {
                let (r, _) = counted(f, a, b, known, 2e-12);
                assert!((r - root).abs() < 2e-12, "{a} {b} {known:?}: {r}");
            }
        }
        let (r0, plain) = counted(f, 0.6, 0.9, &[], 2e-12);
        let (r1, guided) = counted(f, 0.6, 0.9, &[0.3, 1.2], 2e-12);
        assert!(
            (r0 - root).abs() < 2e-12 && (r1 - root).abs() < 2e-12,
            "{r0} {r1}"
        );
        assert!(
            guided < plain,
            "{guided} evaluations from the grid, {plain} without"
        );
    }

    /// A triple root (`x^3` at 0), which interpolation approaches only linearly, is still
    /// found to the tolerance (the bisection safeguard, and a stop only where the step is
    /// below the tolerance), and so is a root at an end of the bracket's sign change.
    #[test]
    fn slow_roots_to_tolerance() {
        let (r, _) = counted(|x| x * x * x, -1.0, 0.7, &[], 1e-10);
        assert!(r.abs() < 1e-9, "{r}");
        let (r, _) = counted(|x| x * x * x, -1.0, 0.7, &[-0.5, 0.5], 1e-10);
        assert!(r.abs() < 1e-9, "{r}");
        let (r, n) = counted(|x| x - 0.5, 0.0, 0.5, &[], 1e-12);
        assert_eq!((r, n), (0.5, 0));
    }

    /// The inverse interpolation: the secant point through two points, the zero of a
    /// cubic inverse exactly (`x = y^3 + y + 1`, so `x(0) = 1`), and no point where the
    /// values are not monotone or do not change sign.
    #[test]
    fn inverse_interpolation() {
        assert_eq!(inverse_guess(&[(0.0, -1.0), (2.0, 1.0)]), Some(1.0));
        let pts: Vec<(f64, f64)> = [-1.5, -0.5, 0.25, 1.0]
            .iter()
            .map(|&y: &f64| (y * y * y + y + 1.0, y))
            .collect();
        let x = inverse_guess(&pts).unwrap();
        assert!((x - 1.0).abs() < 1e-14, "{x}");
        assert!(inverse_guess(&[(0.0, -1.0), (1.0, 2.0), (2.0, 1.0)]).is_none());
        assert!(inverse_guess(&[(0.0, 1.0), (1.0, 2.0)]).is_none());
    }
}
