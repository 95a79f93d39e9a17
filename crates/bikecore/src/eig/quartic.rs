//! The 4x4 Whipple eigenvalues through the characteristic quartic
//! `s^4 + a3 s^3 + a2 s^2 + a1 s + a0` (coefficients polynomial in v, see
//! [`crate::whipple::CharPoly`]): Ferrari's factorisation into two real quadratics (the
//! largest real root of the resolvent cubic), refined by a Newton step on the
//! factorisation (closed form, one division), then the roots of the quadratics;
//! Newton-Maehly polishing of the roots where the factors share a root. Real
//! coefficients give an exactly conjugate-closed result, sorted by
//! [`crate::roots::sort_roots`]. [`quartic_roots_lanes`] solves consecutive speeds
//! together, bit-identical to one at a time, so that their serial chains of square roots
//! and divisions overlap.

use crate::roots::sort4;
use num_complex::Complex64;

/// Cube root to about 1e-12 relative: an exponent-dividing bit estimate (a few per cent)
/// refined by two Halley steps `y <- y (y^3 + 2x) / (2 y^3 + x)`. Exactness is not needed:
/// the resolvent root it gives seeds a factorisation that Newton steps refine
/// (`refine_factors`).
#[inline]
fn cbrt_approx(x: f64) -> f64 {
    if x == 0.0 || !x.is_finite() {
        return x.cbrt();
    }
    let ax = x.abs();
    // Dividing the biased exponent by three: bits/3 + (2/3) * bias.
    let mut y = f64::from_bits(ax.to_bits() / 3 + 0x2A9F_7893_782D_A1CE);
    for _ in 0..2 {
        let y3 = y * y * y;
        y *= (y3 + 2.0 * ax) / (2.0 * y3 + ax);
    }
    y.copysign(x)
}

/// Largest real root of the monic cubic `t^3 + a t^2 + b t + c` (one always exists).
///
/// Depressed to `s^3 + P s + Q` (`t = s - a/3`): with one real root, Cardano's form
/// `u - P/(3u)`, `u = cbrt(-Q/2 - sign(Q) sqrt(Q^2/4 + P^3/27))`; with three, the largest
/// lies in `[r, 2r]`, `r = sqrt(-P/3)`, and is reached by Halley steps from `2r` (the
/// cubic is convex there, so the iteration decreases monotonically). No polishing step
/// on the cubic: the quartic's factorisation is refined by Newton steps afterwards
/// (`refine_factors`), which absorbs the error of this estimate (about 1e-12 relative
/// through the cube root).
fn largest_real_cubic_root(a: f64, b: f64, c: f64) -> f64 {
    const THIRD: f64 = 1.0 / 3.0;
    let p = b - a * a * THIRD;
    let q = (2.0 / 27.0) * a * a * a - a * b * THIRD + c;
    let disc = 0.25 * q * q + p * p * p * (1.0 / 27.0);
    let s = if disc > 0.0 {
        let u = cbrt_approx(-0.5 * q - q.signum() * disc.sqrt());
        if u == 0.0 {
            0.0
        } else {
            u - p * THIRD / u
        }
    } else if p < 0.0 {
        let r = (-p * THIRD).sqrt();
        let mut s = 2.0 * r;
        for _ in 0..8 {
            let f = (s * s + p) * s + q;
            let df = 3.0 * s * s + p;
            let ddf = 6.0 * s;
            let den = 2.0 * df * df - f * ddf;
            if den <= 0.0 {
                break;
            }
            let step = 2.0 * f * df / den;
            s -= step;
            if step.abs() <= 1e-9 * r {
                break;
            }
        }
        s.max(r)
    } else {
        0.0
    };
    s - a * THIRD
}

/// Roots of `y^2 + e y + f` with real coefficients, written into `out`, computed without
/// cancellation; returns whether they are real.
fn quadratic_roots(e: f64, f: f64, out: &mut [Complex64]) -> bool {
    let disc = e * e - 4.0 * f;
    if disc >= 0.0 {
        let s = disc.sqrt();
        let y1 = -0.5 * (e + if e >= 0.0 { s } else { -s });
        let y2 = if y1 != 0.0 { f / y1 } else { -e - y1 };
        out[0] = Complex64::new(y1, 0.0);
        out[1] = Complex64::new(y2, 0.0);
        true
    } else {
        let im = 0.5 * (-disc).sqrt();
        out[0] = Complex64::new(-0.5 * e, im);
        out[1] = Complex64::new(-0.5 * e, -im);
        false
    }
}

/// Horner evaluation of the monic quartic and its derivative at `z`.
#[inline]
fn quartic_and_derivative(a: &[f64; 4], z: Complex64) -> (Complex64, Complex64) {
    let mut p = z + a[0];
    let mut dp = Complex64::new(1.0, 0.0);
    for &ai in &a[1..] {
        dp = dp * z + p;
        p = p * z + ai;
    }
    (p, dp)
}

/// Roots of the monic quartic `s^4 + a[0] s^3 + a[1] s^2 + a[2] s + a[3]`, sorted by real
/// part (ascending), a complex pair with positive imaginary part first. The set is
/// exactly closed under conjugation: real roots have zero imaginary part.
///
/// Method: depress (`s = y - a3/4`), factor `y^4 + p y^2 + q y + r` into two real
/// quadratics with the largest root `m` of Ferrari's resolvent
/// `m^3 + p m^2 + (p^2/4 - r) m - q^2/8 = 0`, refine the factorisation of the undepressed
/// quartic by Newton steps (`refine_factors`, usually one) and take the roots of the two
/// quadratics. Where the factors share a root (their resultant vanishes), do not refine,
/// or `m` is negligible (a biquadratic), each root is polished instead by Newton-Maehly
/// steps `z -= P/(P' - P sum_{j != k} 1/(z - z_j))` on the quartic (`polish`; the sum
/// keeps close roots from collapsing onto one). Accuracy for simple roots is a few ulps
/// of the root's condition (measured against 60-digit roots of the same coefficients:
/// 3e-15 relative over the benchmark's 0-10 m/s, 1e-14 on random quartics); near a double
/// root it is limited to about `eps / separation`, as for any method in double precision
/// (4e-13 on a 1e-7 m/s grid around the weave coalescence; `tests/test_whipple_quartic.py`).
pub fn quartic_roots(a: &[f64; 4]) -> [Complex64; 4] {
    let start = ferrari(a);
    let mut fac = start.fac;
    if start.factored && refine_factors(a, &mut fac) {
        return factor_roots(&fac);
    }
    polished_roots(a, &start)
}

/// [`quartic_roots`] of `L` quartics at once, bit-identical to `L` separate calls: the
/// same operations, ordered stage by stage (all Ferrari starts, all refinements, all root
/// extractions) so that the independent dependency chains (square roots and divisions
/// in series) overlap in the out-of-order window instead of running back to back. The
/// batched Whipple path feeds it consecutive speeds.
#[inline(always)]
pub fn quartic_roots_lanes<const L: usize>(a: &[[f64; 4]; L]) -> [[Complex64; 4]; L] {
    let st: [Ferrari; L] = std::array::from_fn(|k| ferrari(&a[k]));
    let mut fac: [[f64; 4]; L] = std::array::from_fn(|k| st[k].fac);
    let mut ok = [false; L];
    for k in 0..L {
        ok[k] = st[k].factored && refine_factors(&a[k], &mut fac[k]);
    }
    std::array::from_fn(|k| {
        if ok[k] {
            factor_roots(&fac[k])
        } else {
            polished_roots(&a[k], &st[k])
        }
    })
}

/// Ferrari's start for [`quartic_roots`]: the depressed quartic `y^4 + p y^2 + q y + r`
/// (`x = y - sh`) and, when the resolvent root `m` is not negligible, its two real
/// quadratic factors.
#[derive(Clone, Copy)]
struct Ferrari {
    sh: f64,
    p: f64,
    r: f64,
    /// Whether `m > 1e-12 (|p| + sqrt|r|)`, so that the factors below exist.
    factored: bool,
    /// Factors `[al1, be1, al2, be2]` of the quartic in x.
    fac: [f64; 4],
    /// The same factors `[e1, f1, e2, f2]` of the depressed quartic in y.
    dep: [f64; 4],
}

/// Depress the quartic (`x = y - a3/4`), take the largest root `m` of Ferrari's
/// resolvent ([`largest_real_cubic_root`]) and split `y^4 + p y^2 + q y + r` into
/// `(y^2 + sqrt(2m) y + p/2 + m - t)(y^2 - sqrt(2m) y + p/2 + m + t)`,
/// `t = q / (2 sqrt(2m))`, shifted back to x. Branch-free apart from the cubic, so two
/// calls interleave well; the factors are meaningless (NaN or inf) when not `factored`.
#[inline(always)]
fn ferrari(a: &[f64; 4]) -> Ferrari {
    let [a3, a2, a1, a0] = *a;
    let sh = 0.25 * a3;
    let p = a2 - 6.0 * sh * sh;
    let q = a1 - 2.0 * a2 * sh + 8.0 * sh * sh * sh;
    let r = a0 - a1 * sh + a2 * sh * sh - 3.0 * sh * sh * sh * sh;
    let m = largest_real_cubic_root(p, 0.25 * p * p - r, -0.125 * q * q);
    // m has the dimension of a squared root, like p and sqrt(r).
    let scale = p.abs() + r.abs().sqrt();
    let factored = m > 1e-12 * scale;
    let s2m = (2.0 * m).sqrt();
    let t = q / (2.0 * s2m);
    // The factors y^2 + e y + f in the unshifted variable x = y - sh.
    let (e1, f1, e2, f2) = (s2m, 0.5 * p + m - t, -s2m, 0.5 * p + m + t);
    Ferrari {
        sh,
        p,
        r,
        factored,
        fac: [
            e1 + 2.0 * sh,
            f1 + sh * (e1 + sh),
            e2 + 2.0 * sh,
            f2 + sh * (e2 + sh),
        ],
        dep: [e1, f1, e2, f2],
    }
}

/// Roots of a refined factorisation: each real quadratic gives a real pair or a
/// conjugate pair (+im first), then [`sort4`].
#[inline(always)]
fn factor_roots(fac: &[f64; 4]) -> [Complex64; 4] {
    let mut z = [Complex64::new(0.0, 0.0); 4];
    quadratic_roots(fac[0], fac[1], &mut z[0..2]);
    quadratic_roots(fac[2], fac[3], &mut z[2..4]);
    sort4(&mut z);
    z
}

/// The slow path of [`quartic_roots`] (a biquadratic, or factors that did not refine):
/// roots from Ferrari's start or the biquadratic formula, polished by `polish`.
#[inline(never)]
fn polished_roots(a: &[f64; 4], st: &Ferrari) -> [Complex64; 4] {
    let Ferrari { sh, p, r, .. } = *st;
    let mut z = [Complex64::new(0.0, 0.0); 4];
    let mut real = [true; 4];
    if st.factored {
        let [e1, f1, e2, f2] = st.dep;
        let r1 = quadratic_roots(e1, f1, &mut z[0..2]);
        let r2 = quadratic_roots(e2, f2, &mut z[2..4]);
        real = [r1, r1, r2, r2];
    } else {
        // Biquadratic: y^2 = w with w = (-p +- sqrt(p^2 - 4 r)) / 2.
        let d = p * p - 4.0 * r;
        if d >= 0.0 {
            let sd = d.sqrt();
            let w1 = -0.5 * (p + if p >= 0.0 { sd } else { -sd });
            let w2 = if w1 != 0.0 { r / w1 } else { -p - w1 };
            for (k, w) in [(0, w1), (2, w2)] {
                if w >= 0.0 {
                    let s = w.sqrt();
                    z[k] = Complex64::new(s, 0.0);
                    z[k + 1] = Complex64::new(-s, 0.0);
                } else {
                    let s = (-w).sqrt();
                    z[k] = Complex64::new(0.0, s);
                    z[k + 1] = Complex64::new(0.0, -s);
                    real[k] = false;
                    real[k + 1] = false;
                }
            }
        } else {
            // w1 = conj(w2): roots s, conj(s), -s, -conj(s) with s = sqrt(w1).
            let s = Complex64::new(-0.5 * p, 0.5 * (-d).sqrt()).sqrt();
            let up = Complex64::new(s.re, s.im.abs());
            let down = Complex64::new(-s.re, s.im.abs());
            z = [up, up.conj(), down, down.conj()];
            real = [false; 4];
        }
    }
    for zk in z.iter_mut() {
        *zk -= sh;
    }
    polish(a, &mut z, &real);
    sort4(&mut z);
    z
}

/// Refine a factorisation `x^4 + a3 x^3 + a2 x^2 + a1 x + a0 = Q1 Q2`,
/// `Q1 = x^2 + al1 x + be1`, `Q2 = x^2 + al2 x + be2`, `fac = [al1, be1, al2, be2]`, by
/// Newton steps on the four coefficient equations `al1 + al2 = a3`,
/// `be1 + be2 + al1 al2 = a2`, `al1 be2 + al2 be1 = a1`, `be1 be2 = a0` (the approach of
/// Strobach 2010 and Orellana & De Michele 2020). The Newton correction solves
/// `Q1 dQ2 + Q2 dQ1 = R` for the residual cubic `R = P - Q1 Q2`; it is written in closed
/// form as `dQ1 = R Q2^-1 mod Q1`, `dQ2 = R Q1^-1 mod Q2`, where the inverse of the linear
/// remainder `g1 x + g0` of one factor modulo the other is `(-g1 x + g0 - al g1) / N` and
/// `N = g0^2 - al g0 g1 + be g1^2` is the resultant of the two factors (the Jacobian's
/// determinant, the same for both). That is one division per step instead of the four
/// 3x3 determinants of Cramer's rule. A step is kept only when it lowers the scaled
/// residual. Returns false when the factorisation cannot be trusted (the resultant is
/// near zero against its terms or the residual stays above rounding level), so the caller
/// falls back to polishing the roots.
fn refine_factors(a: &[f64; 4], fac: &mut [f64; 4]) -> bool {
    // Reciprocal scales of the four equations (computed once: the loop only multiplies;
    // the tiny offset keeps an all-zero equation finite).
    let inv_scale = [
        1.0 / (a[0].abs() + fac[0].abs() + fac[2].abs() + f64::MIN_POSITIVE),
        1.0 / (a[1].abs()
            + fac[1].abs()
            + fac[3].abs()
            + (fac[0] * fac[2]).abs()
            + f64::MIN_POSITIVE),
        1.0 / (a[2].abs() + (fac[0] * fac[3]).abs() + (fac[2] * fac[1]).abs() + f64::MIN_POSITIVE),
        1.0 / (a[3].abs() + (fac[1] * fac[3]).abs() + f64::MIN_POSITIVE),
    ];
    // Residual coefficients [r3, r2, r1, r0] of R = P - Q1 Q2 and their scaled size, a
    // sum (not a max: a sum propagates NaN and needs no NaN-aware max).
    let resid = |f: &[f64; 4]| {
        let [al1, be1, al2, be2] = *f;
        let r = [
            a[0] - (al1 + al2),
            a[1] - (be1 + be2 + al1 * al2),
            a[2] - (al1 * be2 + al2 * be1),
            a[3] - be1 * be2,
        ];
        let e = (r[0].abs() * inv_scale[0] + r[1].abs() * inv_scale[1])
            + (r[2].abs() * inv_scale[2] + r[3].abs() * inv_scale[3]);
        (r, e)
    };
    let (mut r, mut err) = resid(fac);
    for _ in 0..3 {
        if err <= 4.0 * f64::EPSILON {
            return true;
        }
        let Some(next) = factor_step(fac, &r) else {
            return false;
        };
        let (rn, en) = resid(&next);
        // Not lower (or NaN): keep the previous iterate.
        if en >= err || en.is_nan() {
            return err <= 64.0 * f64::EPSILON;
        }
        *fac = next;
        r = rn;
        err = en;
    }
    err <= 64.0 * f64::EPSILON
}

/// One Newton step of `refine_factors` for the factors `fac = [al1, be1, al2, be2]`
/// and the residual `r = [r3, r2, r1, r0]` of `P - Q1 Q2`: `dQ1 = R Q2^-1 mod Q1`,
/// `dQ2 = R Q1^-1 mod Q2` (one division by the resultant `N`). None when `N` is zero
/// against its terms (relative 1e-10) or not finite: the two factors share a root.
#[inline(always)]
fn factor_step(fac: &[f64; 4], r: &[f64; 4]) -> Option<[f64; 4]> {
    let [al1, be1, al2, be2] = *fac;
    let [r3, r2, r1, r0] = *r;
    // Q2 mod Q1 = g1 x + g0 (and Q1 mod Q2 = -(g1 x + g0)); N = their resultant.
    let (g1, g0) = (al2 - al1, be2 - be1);
    let n = g0 * g0 - al1 * g0 * g1 + be1 * g1 * g1;
    let nscale = g0 * g0 + (al1 * g0 * g1).abs() + (be1 * g1 * g1).abs();
    if n.abs() <= 1e-10 * nscale || !n.is_finite() {
        return None;
    }
    let inv = 1.0 / n;
    // R mod Q: x^2 = -al x - be, x^3 = (al^2 - be) x + al be.
    let rem = |al: f64, be: f64| {
        (
            r3 * (al * al - be) - r2 * al + r1,
            r3 * al * be - r2 * be + r0,
        )
    };
    // (u1 x + u0)(h1 x + h0) / N mod (x^2 + al x + be).
    let mulmod = |(u1, u0): (f64, f64), h1: f64, h0: f64, al: f64, be: f64| {
        let w = u1 * h1;
        ((u1 * h0 + u0 * h1 - al * w) * inv, (u0 * h0 - be * w) * inv)
    };
    let (dal1, dbe1) = mulmod(rem(al1, be1), -g1, g0 - al1 * g1, al1, be1);
    let (dal2, dbe2) = mulmod(rem(al2, be2), g1, al2 * g1 - g0, al2, be2);
    Some([al1 + dal1, be1 + dbe1, al2 + dal2, be2 + dbe2])
}

/// Polishing in place by Newton steps `z_k -= P/P'` on the undepressed quartic; where a
/// step is not small against the distance to the nearest other root, the Newton-Maehly
/// form `z_k -= P / (P' - P sum_{j != k} 1/(z_k - z_j))` keeps close roots from
/// collapsing onto one. Real roots are polished in real arithmetic, the upper member of
/// each pair in complex arithmetic and mirrored. At most three sweeps; a non-finite step
/// is rejected.
fn polish(a: &[f64; 4], z: &mut [Complex64; 4], real: &[bool; 4]) {
    for _ in 0..3 {
        // Jacobi-style sweep: every step from the same iterate, so the four updates are
        // independent and overlap in the pipeline (a sequential sweep is latency bound).
        let z0 = *z;
        let mut moved = false;
        for k in 0..4 {
            if !real[k] && z0[k].im <= 0.0 {
                continue; // lower member of a pair: mirrored from the upper one
            }
            let step = polish_step(a, &z0, k, real[k]);
            if !(step.re.is_finite() && step.im.is_finite()) {
                continue;
            }
            z[k] = z0[k] - step;
            if !real[k] {
                let partner = if k % 2 == 0 { k + 1 } else { k - 1 };
                z[partner] = z[k].conj();
            }
            // Quadratic convergence: after a step below 1e-9 |z| the next is below an ulp.
            moved |= step.norm_sqr() > 1e-18 * z0[k].norm_sqr();
        }
        if !moved {
            break;
        }
    }
}

/// One Newton (or, near another root, Newton-Maehly) step for root `k` of `z`.
#[inline(always)]
fn polish_step(a: &[f64; 4], z: &[Complex64; 4], k: usize, is_real: bool) -> Complex64 {
    let zk = z[k];
    let mut dmin2 = f64::INFINITY;
    for j in 0..4 {
        if j != k {
            dmin2 = dmin2.min((zk - z[j]).norm_sqr());
        }
    }
    if is_real {
        let x = zk.re;
        let mut p = x + a[0];
        let mut dp = 1.0;
        for &ai in &a[1..] {
            dp = dp * x + p;
            p = p * x + ai;
        }
        let newton = p / dp;
        if newton * newton < 1e-4 * dmin2 {
            return Complex64::new(newton, 0.0);
        }
        let mut sum = 0.0;
        for j in 0..4 {
            let (dr, di) = (x - z[j].re, z[j].im);
            let d2 = dr * dr + di * di;
            if j != k && d2 > 0.0 {
                sum += dr / d2; // Re 1/(x - z_j): a pair's imaginary parts cancel
            }
        }
        Complex64::new(p / (dp - p * sum), 0.0)
    } else {
        let (p, dp) = quartic_and_derivative(a, zk);
        let newton = p / dp;
        if newton.norm_sqr() < 1e-4 * dmin2 {
            return newton;
        }
        let mut sum = Complex64::new(0.0, 0.0);
        for j in 0..4 {
            let d = zk - z[j];
            if j != k && (d.re != 0.0 || d.im != 0.0) {
                sum += d.inv();
            }
        }
        p / (dp - p * sum)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::eig::eigenvalues_dense;
    use crate::roots::sort_roots;

    fn from_roots(r: &[Complex64; 4]) -> [f64; 4] {
        // Expand (s - r1)(s - r2)(s - r3)(s - r4).
        let mut c = [
            Complex64::new(1.0, 0.0),
            Complex64::new(0.0, 0.0),
            Complex64::new(0.0, 0.0),
            Complex64::new(0.0, 0.0),
            Complex64::new(0.0, 0.0),
        ];
        for (k, rk) in r.iter().enumerate() {
            for i in (1..=k + 1).rev() {
                c[i] -= *rk * c[i - 1];
            }
        }
        [c[1].re, c[2].re, c[3].re, c[4].re]
    }

    #[test]
    fn recovers_known_roots() {
        let cases = [
            [
                Complex64::new(-3.0, 0.0),
                Complex64::new(-1.0, 0.0),
                Complex64::new(2.0, 0.0),
                Complex64::new(5.0, 0.0),
            ],
            [
                Complex64::new(-20.0, 0.0),
                Complex64::new(-0.5, 0.0),
                Complex64::new(0.3, 4.0),
                Complex64::new(0.3, -4.0),
            ],
            [
                Complex64::new(-1.0, 2.0),
                Complex64::new(-1.0, -2.0),
                Complex64::new(0.5, 7.0),
                Complex64::new(0.5, -7.0),
            ],
            [
                Complex64::new(0.0, 0.0),
                Complex64::new(-14.0, 0.0),
                Complex64::new(-0.7, 5.0),
                Complex64::new(-0.7, -5.0),
            ],
            [
                Complex64::new(-2.0, 0.0),
                Complex64::new(2.0, 0.0),
                Complex64::new(-3.0, 0.0),
                Complex64::new(3.0, 0.0),
            ],
        ];
        for roots in cases {
            let a = from_roots(&roots);
            let got = quartic_roots(&a);
            let mut want = roots;
            sort_roots(&mut want);
            for (g, w) in got.iter().zip(&want) {
                assert!(
                    (g - w).norm() < 1e-12 * w.norm().max(1.0),
                    "{got:?} vs {want:?}"
                );
            }
        }
    }

    #[test]
    fn agrees_with_schur_on_random_quartics() {
        // Deterministic pseudo-random coefficients (xorshift), compared with nalgebra.
        let mut s: u64 = 0x9E3779B97F4A7C15;
        let mut next = || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 11) as f64 / (1u64 << 53) as f64 * 40.0 - 20.0
        };
        for _ in 0..2000 {
            let a = [next(), next(), next(), next()];
            let got = quartic_roots(&a);
            let comp = [
                -a[0], -a[1], -a[2], -a[3], 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0,
                0.0,
            ];
            let want = eigenvalues_dense(&comp, 4).unwrap();
            let scale = 1.0 + want.iter().map(|w| w.norm()).fold(0.0, f64::max);
            for w in &want {
                let best = got
                    .iter()
                    .map(|g| (g - w).norm())
                    .fold(f64::INFINITY, f64::min);
                assert!(best < 1e-6 * scale, "{a:?}: {got:?} vs {want:?}");
            }
            // conjugate closure
            for g in &got {
                assert!(got.iter().any(|h| *h == g.conj()));
            }
        }
    }

    /// Deterministic xorshift quartics with coefficients in [-20, 20].
    fn random_quartics(n: usize) -> Vec<[f64; 4]> {
        let mut s: u64 = 0x2545F4914F6CDD1D;
        let mut next = || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 11) as f64 / (1u64 << 53) as f64 * 40.0 - 20.0
        };
        (0..n).map(|_| [next(), next(), next(), next()]).collect()
    }

    #[test]
    fn lanes_are_bit_identical_to_single_calls() {
        // Random quartics, the Whipple sweep through the weave coalescence, and quartics
        // that take the slow path (biquadratic, double and quadruple roots).
        let cp = crate::whipple::CharPoly::new(
            &crate::whipple::Canonical::new(&crate::Bicycle::benchmark()).unwrap(),
        );
        let mut polys = random_quartics(600);
        polys.extend((0..600).map(|i| cp.at(0.6 + 0.0005 * i as f64)));
        polys.extend([
            [0.0, -13.0, 0.0, 36.0],
            [0.0, 5.0, 0.0, 4.0],
            [0.0, 0.0, 0.0, 1.0],
            from_roots(&[Complex64::new(1.5, 0.0); 4]),
            from_roots(&[
                Complex64::new(-2.0, 0.0),
                Complex64::new(-2.0, 0.0),
                Complex64::new(3.0, 1.0),
                Complex64::new(3.0, -1.0),
            ]),
            [0.0; 4],
        ]);
        let bits = |z: &[Complex64; 4]| z.map(|w| (w.re.to_bits(), w.im.to_bits()));
        for w in polys.chunks_exact(3) {
            let one = [w[0], w[1], w[2]].map(|a| quartic_roots(&a));
            let two = quartic_roots_lanes(&[w[0], w[1]]);
            let three = quartic_roots_lanes(&[w[0], w[1], w[2]]);
            for ((t, o), a) in two.iter().zip(&one).zip(w) {
                assert_eq!(bits(t), bits(o), "{a:?}");
            }
            for ((t, o), a) in three.iter().zip(&one).zip(w) {
                assert_eq!(bits(t), bits(o), "{a:?}");
            }
        }
    }

    #[test]
    fn factor_refinement_converges_quadratically() {
        // Exact factors (x^2 + 3x + 2.25)(x^2 - 0.4x + 16.04) (roots -1.5 double and
        // 0.2 +- 4i); perturbed by 1e-5 and 1e-3, one Newton step on the factorisation
        // must land within C * delta^2 of them, and the full refinement at rounding level.
        let exact = [3.0, 2.25, -0.4, 16.04];
        let [al1, be1, al2, be2] = exact;
        let a = [
            al1 + al2,
            be1 + be2 + al1 * al2,
            al1 * be2 + al2 * be1,
            be1 * be2,
        ];
        for delta in [1e-3, 1e-5] {
            let start = [
                al1 * (1.0 + delta),
                be1 * (1.0 - delta),
                al2 * (1.0 - delta),
                be2 * (1.0 + delta),
            ];
            let err = |f: &[f64; 4]| (0..4).map(|i| (f[i] - exact[i]).abs()).fold(0.0, f64::max);
            let mut fac = start;
            assert!(refine_factors(&a, &mut fac));
            assert!(err(&fac) < 1e-13, "{delta}: {fac:?}");
            // A single step: the residual after one step is O(delta^2).
            let mut one = start;
            let [p1, q1, p2, q2] = one;
            let r = [
                a[0] - (p1 + p2),
                a[1] - (q1 + q2 + p1 * p2),
                a[2] - (p1 * q2 + p2 * q1),
                a[3] - q1 * q2,
            ];
            // Solve the 4x4 Newton system directly (nalgebra) as the second method.
            let j = nalgebra::Matrix4::new(
                1.0, 0.0, 1.0, 0.0, //
                p2, 1.0, p1, 1.0, //
                q2, p2, q1, p1, //
                0.0, q2, 0.0, q1,
            );
            let d = j
                .lu()
                .solve(&nalgebra::Vector4::new(r[0], r[1], r[2], r[3]))
                .unwrap();
            for (o, di) in one.iter_mut().zip(d.iter()) {
                *o += di;
            }
            assert!(err(&one) < 50.0 * delta * delta, "{delta}: {}", err(&one));
            // The closed-form step (one division by the resultant) is the same Newton
            // step as the LU solution.
            let closed = factor_step(&start, &[r[0], r[1], r[2], r[3]]).unwrap();
            for (c, o) in closed.iter().zip(&one) {
                assert!(
                    (c - o).abs() < 1e-13 * (1.0 + o.abs()),
                    "{closed:?} vs {one:?}"
                );
            }
        }
        // Factors sharing a root: the resultant vanishes and the step is refused.
        let shared = [1.0, -2.0, 3.0, 2.0]; // (x + 2)(x - 1) and (x + 2)(x + 1)
        assert!(factor_step(&shared, &[1e-3, 0.0, 0.0, 0.0]).is_none());
    }
}
