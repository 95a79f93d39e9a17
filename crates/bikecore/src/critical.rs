//! Critical speeds of the Whipple model from its characteristic quartic
//! `p(s, v) = s^4 + a3 s^3 + a2 s^2 + a1 s + a0` (see [`crate::whipple::CharPoly`]),
//! without scanning a grid:
//!
//! - a real root crosses zero where `a0(v) = det K(v) / det M = 0`, a quadratic in `v^2`
//!   (the capsize speed of the benchmark);
//! - a complex pair crosses the imaginary axis (Hopf, the weave speed) where the Hurwitz
//!   determinant `D3 = a3 a2 a1 - a1^2 - a3^2 a0` vanishes with `omega^2 = a1/a3 > 0`;
//!   `D3 = v^2 Q(v^2)` with `Q` quadratic;
//! - two real roots coalesce into a complex pair where the discriminant (a polynomial of
//!   degree 6 in `v^2`) vanishes; each candidate is refined by Newton on the double-root
//!   system `p = dp/ds = 0` in `(s, v)`.
//!
//! Every root is polished by Newton's method to machine precision (far below the 1e-10 m/s
//! the benchmark asks for). The direction of each crossing follows from implicit
//! differentiation, `ds/dv = -(dp/dv)/(dp/ds)`, not from sampling.

use crate::eig::{eigenvalues_dense, quartic_roots};
use crate::error::Result;
use crate::whipple::CharPoly;
use num_complex::Complex64;

/// What happens to stability (or root structure) at a critical speed, as v increases.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Crossing {
    /// A real part goes from positive to negative.
    Stabilises,
    /// A real part goes from negative to positive.
    Destabilises,
    /// Two real roots merge into a complex pair.
    RealToComplex,
    /// A complex pair splits into two real roots.
    ComplexToReal,
}

impl Crossing {
    /// The name used in tables and the Python API: `stabilises`, `destabilises`,
    /// `real_to_complex`, `complex_to_real`.
    pub fn as_str(self) -> &'static str {
        match self {
            Crossing::Stabilises => "stabilises",
            Crossing::Destabilises => "destabilises",
            Crossing::RealToComplex => "real_to_complex",
            Crossing::ComplexToReal => "complex_to_real",
        }
    }
}

/// One critical speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CriticalSpeed {
    /// Speed [m/s].
    pub speed: f64,
    /// The eigenvalue at that speed (`i omega` at a Hopf point, `0` for a real crossing,
    /// the double root at a coalescence).
    pub eigenvalue: Complex64,
    /// What happens there.
    pub crossing: Crossing,
}

/// All critical speeds of one Whipple bicycle in `[v_min, v_max]`, each list sorted by speed.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct WhippleCritical {
    /// Hopf points: a complex pair crosses the imaginary axis (weave).
    pub hopf: Vec<CriticalSpeed>,
    /// A real root crosses zero (capsize, or a real weave root below coalescence).
    pub real_crossings: Vec<CriticalSpeed>,
    /// Two real roots coalesce into a complex pair, or a pair splits.
    pub coalescences: Vec<CriticalSpeed>,
}

/// Real roots of `c0 + c1 x + c2 x^2` (degenerate cases handled), without cancellation.
fn quadratic_real_roots(c0: f64, c1: f64, c2: f64) -> Vec<f64> {
    let scale = c0.abs().max(c1.abs()).max(c2.abs());
    if scale == 0.0 {
        return vec![];
    }
    if c2.abs() <= 1e-14 * scale {
        return if c1 != 0.0 { vec![-c0 / c1] } else { vec![] };
    }
    let disc = c1 * c1 - 4.0 * c2 * c0;
    if disc < 0.0 {
        return vec![];
    }
    let s = disc.sqrt();
    let qq = -0.5 * (c1 + if c1 >= 0.0 { s } else { -s });
    let mut r = vec![qq / c2];
    if qq != 0.0 {
        r.push(c0 / qq);
    }
    r
}

/// Newton on `f(v)` with derivative `df`, from `v0`; stops when the step is below an ulp.
fn newton(mut v: f64, f: impl Fn(f64) -> (f64, f64)) -> f64 {
    for _ in 0..20 {
        let (y, dy) = f(v);
        if dy == 0.0 || !dy.is_finite() {
            break;
        }
        let step = y / dy;
        v -= step;
        if step.abs() <= 2.0 * f64::EPSILON * v.abs().max(1e-300) {
            break;
        }
    }
    v
}

/// The speeds `v > 0` where `c0 + c1 v^2 + c2 v^4 = 0`: the positive real roots `V` of the
/// quadratic in `V = v^2`, each `sqrt(V)` polished by Newton's method on the quartic in v.
fn speeds_of_quadratic_in_v2(c0: f64, c1: f64, c2: f64) -> Vec<f64> {
    quadratic_real_roots(c0, c1, c2)
        .into_iter()
        .filter(|&vv| vv > 0.0)
        .map(|vv| {
            newton(vv.sqrt(), |v| {
                let x = v * v;
                (c0 + x * (c1 + c2 * x), 2.0 * v * (c1 + 2.0 * c2 * x))
            })
        })
        .collect()
}

/// Partial derivatives of the monic quartic: `(p, p_s, p_v, p_ss, p_sv)` at `(s, v)`.
fn partials(cp: &CharPoly, s: Complex64, v: f64) -> [Complex64; 5] {
    let a = cp.at(v);
    let da = cp.d_dv(v);
    let p = (((s + a[0]) * s + a[1]) * s + a[2]) * s + a[3];
    let ps = ((s * 4.0 + 3.0 * a[0]) * s + 2.0 * a[1]) * s + a[2];
    let pv = ((s * da[0] + da[1]) * s + da[2]) * s + da[3];
    let pss = (s * 12.0 + 6.0 * a[0]) * s + 2.0 * a[1];
    let psv = (s * 3.0 * da[0] + 2.0 * da[1]) * s + da[2];
    [p, ps, pv, pss, psv]
}

fn direction(cp: &CharPoly, s: Complex64, v: f64) -> Crossing {
    let [_, ps, pv, _, _] = partials(cp, s, v);
    let dsdv = -pv / ps;
    if dsdv.re < 0.0 {
        Crossing::Stabilises
    } else {
        Crossing::Destabilises
    }
}

/// Multiply two polynomials (coefficients lowest power first).
fn pmul(a: &[f64], b: &[f64]) -> Vec<f64> {
    let mut out = vec![0.0; a.len() + b.len() - 1];
    for (i, x) in a.iter().enumerate() {
        for (j, y) in b.iter().enumerate() {
            out[i + j] += x * y;
        }
    }
    out
}

fn padd(terms: &[(f64, Vec<f64>)]) -> Vec<f64> {
    let n = terms.iter().map(|t| t.1.len()).max().unwrap_or(0);
    let mut out = vec![0.0; n];
    for (k, p) in terms {
        for (i, x) in p.iter().enumerate() {
            out[i] += k * x;
        }
    }
    out
}

fn prod(fs: &[&[f64]]) -> Vec<f64> {
    fs.iter().fold(vec![1.0], |acc, f| pmul(&acc, f))
}

/// Discriminant of the monic quartic `s^4 + b s^3 + c s^2 + d s + e` (the standard
/// 16-term formula), for coefficient polynomials in v; returns a polynomial in v.
fn discriminant_poly(b: &[f64], c: &[f64], d: &[f64], e: &[f64]) -> Vec<f64> {
    padd(&[
        (256.0, prod(&[e, e, e])),
        (-192.0, prod(&[b, d, e, e])),
        (-128.0, prod(&[c, c, e, e])),
        (144.0, prod(&[c, d, d, e])),
        (-27.0, prod(&[d, d, d, d])),
        (144.0, prod(&[b, b, c, e, e])),
        (-6.0, prod(&[b, b, d, d, e])),
        (-80.0, prod(&[b, c, c, d, e])),
        (18.0, prod(&[b, c, d, d, d])),
        (16.0, prod(&[c, c, c, c, e])),
        (-4.0, prod(&[c, c, c, d, d])),
        (-27.0, prod(&[b, b, b, b, e, e])),
        (18.0, prod(&[b, b, b, c, d, e])),
        (-4.0, prod(&[b, b, b, d, d, d])),
        (-4.0, prod(&[b, b, c, c, c, e])),
        (1.0, prod(&[b, b, c, c, d, d])),
    ])
}

/// Real roots of a polynomial (lowest power first) via the eigenvalues of its companion
/// matrix; only roots with a negligible imaginary part are returned (unpolished).
fn real_poly_roots(coeffs: &[f64]) -> Result<Vec<f64>> {
    let mut c = coeffs.to_vec();
    let top = c.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    while c.len() > 1 && c.last().is_some_and(|x| x.abs() <= 1e-14 * top) {
        c.pop();
    }
    let n = c.len() - 1;
    if n == 0 {
        return Ok(vec![]);
    }
    let lead = c[n];
    let mut comp = vec![0.0; n * n];
    for j in 0..n {
        comp[j] = -c[n - 1 - j] / lead;
    }
    for i in 1..n {
        comp[i * n + i - 1] = 1.0;
    }
    Ok(eigenvalues_dense(&comp, n)?
        .into_iter()
        .filter(|z| z.im.abs() <= 1e-6 * (1.0 + z.re.abs()))
        .map(|z| z.re)
        .collect())
}

impl CharPoly {
    /// Derivatives `d[a3, a2, a1, a0]/dv` at speed v.
    pub fn d_dv(&self, v: f64) -> [f64; 4] {
        let (p3, p20, p22, p11, p13, p00, p02, p04) = self.raw();
        let _ = (p20, p00);
        let v2 = v * v;
        [
            p3,
            2.0 * p22 * v,
            p11 + 3.0 * p13 * v2,
            v * (2.0 * p02 + 4.0 * p04 * v2),
        ]
    }

    /// Hopf (weave) speeds in `[v_min, v_max]`: roots of `Q(v^2)`, `D3 = v^2 Q(v^2)`,
    /// where `omega^2 = a1/a3 > 0`.
    pub fn hopf_speeds(&self, v_min: f64, v_max: f64) -> Vec<CriticalSpeed> {
        let (p3, p20, p22, p11, p13, p00, p02, p04) = self.raw();
        let q0 = p3 * p20 * p11 - p11 * p11 - p3 * p3 * p00;
        let q1 = p3 * (p20 * p13 + p22 * p11) - 2.0 * p11 * p13 - p3 * p3 * p02;
        let q2 = p3 * p22 * p13 - p13 * p13 - p3 * p3 * p04;
        let mut out = vec![];
        for v in speeds_of_quadratic_in_v2(q0, q1, q2) {
            if !(v >= v_min && v <= v_max) || p3 == 0.0 {
                continue;
            }
            let w2 = (p11 + p13 * v * v) / p3;
            if w2 <= 0.0 {
                continue; // a pair of real roots +-mu, not a stability change
            }
            let s = Complex64::new(0.0, w2.sqrt());
            out.push(CriticalSpeed {
                speed: v,
                eigenvalue: s,
                crossing: direction(self, s, v),
            });
        }
        out.sort_by(|a, b| a.speed.total_cmp(&b.speed));
        out
    }

    /// Speeds in `[v_min, v_max]` where a real root crosses zero: `a0(v) = 0`.
    pub fn real_crossing_speeds(&self, v_min: f64, v_max: f64) -> Vec<CriticalSpeed> {
        let (p00, p02, p04) = self.a0_in_v2();
        let mut out = vec![];
        for v in speeds_of_quadratic_in_v2(p00, p02, p04) {
            if v >= v_min && v <= v_max {
                let s = Complex64::new(0.0, 0.0);
                out.push(CriticalSpeed {
                    speed: v,
                    eigenvalue: s,
                    crossing: direction(self, s, v),
                });
            }
        }
        out.sort_by(|a, b| a.speed.total_cmp(&b.speed));
        out
    }

    /// Speeds in `[v_min, v_max]` where two real roots coalesce into a complex pair (or a
    /// pair splits): real roots of the discriminant, refined on `p = p_s = 0`.
    pub fn coalescence_speeds(&self, v_min: f64, v_max: f64) -> Result<Vec<CriticalSpeed>> {
        let (p3, p20, p22, p11, p13, p00, p02, p04) = self.raw();
        let disc = discriminant_poly(
            &[0.0, p3],
            &[p20, 0.0, p22],
            &[0.0, p11, 0.0, p13],
            &[p00, 0.0, p02, 0.0, p04],
        );
        // Even in v: keep the coefficients of v^0, v^2, ..., a polynomial in V = v^2.
        let in_v2: Vec<f64> = disc.iter().step_by(2).copied().collect();
        let mut out: Vec<CriticalSpeed> = vec![];
        for vv in real_poly_roots(&in_v2)? {
            if vv <= 0.0 {
                continue;
            }
            let v0 = vv.sqrt();
            if !(v0 >= v_min - 1e-3 * (1.0 + v_max) && v0 <= v_max + 1e-3 * (1.0 + v_max)) {
                continue;
            }
            // Start from the closest pair of roots at v0.
            let roots = quartic_roots(&self.at(v0));
            let mut best = (f64::INFINITY, 0.0);
            for i in 0..4 {
                for j in i + 1..4 {
                    let d = (roots[i] - roots[j]).norm();
                    if d < best.0 {
                        best = (d, 0.5 * (roots[i].re + roots[j].re));
                    }
                }
            }
            let (mut s, mut v) = (best.1, v0);
            let mut converged = false;
            for _ in 0..30 {
                let [p, ps, pv, pss, psv] = partials(self, Complex64::new(s, 0.0), v);
                let (p, ps, pv, pss, psv) = (p.re, ps.re, pv.re, pss.re, psv.re);
                // J = [[ps, pv], [pss, psv]] times (ds, dv) = -(p, ps).
                let det = ps * psv - pv * pss;
                if det == 0.0 || !det.is_finite() {
                    break;
                }
                let ds = (-p * psv + pv * ps) / det;
                let dv = (-ps * ps + pss * p) / det;
                s += ds;
                v += dv;
                if ds.abs() <= 4.0 * f64::EPSILON * (1.0 + s.abs())
                    && dv.abs() <= 4.0 * f64::EPSILON * (1.0 + v.abs())
                {
                    converged = true;
                    break;
                }
            }
            if !(converged && v >= v_min && v <= v_max) {
                continue;
            }
            if out.iter().any(|c| (c.speed - v).abs() < 1e-9) {
                continue;
            }
            let [_, _, pv, pss, _] = partials(self, Complex64::new(s, 0.0), v);
            // s - s0 ~ +-sqrt(-2 pv / pss (v - v0)): real above v0 when -pv/pss > 0.
            let crossing = if -pv.re / pss.re > 0.0 {
                Crossing::ComplexToReal
            } else {
                Crossing::RealToComplex
            };
            out.push(CriticalSpeed {
                speed: v,
                eigenvalue: Complex64::new(s, 0.0),
                crossing,
            });
        }
        out.sort_by(|a, b| a.speed.total_cmp(&b.speed));
        Ok(out)
    }

    /// The intervals of `[v_min, v_max]` where every root has a negative real part
    /// (self-stable), exactly: the stability changes of a quartic are its Hopf points and
    /// real zero crossings, so one solve at the midpoint of each piece between them decides
    /// it.
    pub fn stable_intervals(&self, v_min: f64, v_max: f64) -> Vec<(f64, f64)> {
        let mut cuts: Vec<f64> = self
            .hopf_speeds(v_min, v_max)
            .into_iter()
            .chain(self.real_crossing_speeds(v_min, v_max))
            .map(|c| c.speed)
            .collect();
        cuts.push(v_min);
        cuts.push(v_max);
        cuts.sort_by(f64::total_cmp);
        cuts.dedup();
        let mut out: Vec<(f64, f64)> = vec![];
        for w in cuts.windows(2) {
            let mid = 0.5 * (w[0] + w[1]);
            if quartic_roots(&self.at(mid)).iter().all(|z| z.re < 0.0) {
                match out.last_mut() {
                    Some(last) if last.1 == w[0] => last.1 = w[1],
                    _ => out.push((w[0], w[1])),
                }
            }
        }
        out
    }

    /// All critical speeds in `[v_min, v_max]`.
    pub fn critical_speeds(&self, v_min: f64, v_max: f64) -> Result<WhippleCritical> {
        Ok(WhippleCritical {
            hopf: self.hopf_speeds(v_min, v_max),
            real_crossings: self.real_crossing_speeds(v_min, v_max),
            coalescences: self.coalescence_speeds(v_min, v_max)?,
        })
    }
}

/// Exact stability summary of one Whipple bicycle over a speed range.
#[derive(Debug, Clone, PartialEq)]
pub struct WhippleSummary {
    /// First speed where a complex pair (weave) stabilises; NaN if none.
    pub weave_speed: f64,
    /// First speed where a real root (capsize) destabilises; NaN if none.
    pub capsize_speed: f64,
    /// The self-stable intervals ([`CharPoly::stable_intervals`]).
    pub intervals: Vec<(f64, f64)>,
}

impl WhippleSummary {
    /// Total length of the self-stable intervals [m/s].
    pub fn self_stability_range(&self) -> f64 {
        // fold from +0.0: `Sum for f64` starts at -0.0, which an empty range would print.
        self.intervals.iter().fold(0.0, |s, (a, b)| s + (b - a))
    }
}

/// [`WhippleSummary`] of every bicycle over `[v_min, v_max]`, in parallel (each bicycle
/// independent, so the result does not depend on the thread count).
pub fn whipple_summaries(
    bikes: &[crate::Bicycle],
    v_min: f64,
    v_max: f64,
) -> Result<Vec<WhippleSummary>> {
    use rayon::prelude::*;
    crate::checks::speed_range(v_min, v_max)?;
    bikes
        .par_iter()
        .map(|b| {
            let cp = CharPoly::new(&crate::whipple::Canonical::new(b)?);
            let first = |list: Vec<CriticalSpeed>, kind: Crossing| {
                list.iter()
                    .find(|c| c.crossing == kind)
                    .map_or(f64::NAN, |c| c.speed)
            };
            Ok(WhippleSummary {
                weave_speed: first(cp.hopf_speeds(v_min, v_max), Crossing::Stabilises),
                capsize_speed: first(
                    cp.real_crossing_speeds(v_min, v_max),
                    Crossing::Destabilises,
                ),
                intervals: cp.stable_intervals(v_min, v_max),
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::Bicycle;
    use crate::whipple::Canonical;

    #[test]
    fn benchmark_self_stable_interval_is_weave_to_capsize() {
        let cp = CharPoly::new(&Canonical::new(&Bicycle::benchmark()).unwrap());
        let iv = cp.stable_intervals(0.0, 10.0);
        assert_eq!(iv.len(), 1);
        let c = cp.critical_speeds(0.0, 10.0).unwrap();
        assert_eq!(iv[0], (c.hopf[0].speed, c.real_crossings[0].speed));
    }

    #[test]
    fn discriminant_matches_root_products() {
        // (s+1)(s-2)(s^2+2s+5): roots -1, 2, -1+-2i.
        let r = [
            Complex64::new(-1.0, 0.0),
            Complex64::new(2.0, 0.0),
            Complex64::new(-1.0, 2.0),
            Complex64::new(-1.0, -2.0),
        ];
        let mut want = Complex64::new(1.0, 0.0);
        for i in 0..4 {
            for j in i + 1..4 {
                want *= (r[i] - r[j]) * (r[i] - r[j]);
            }
        }
        // Expand: (s^2 - s - 2)(s^2 + 2 s + 5) = s^4 + s^3 + s^2 - 9 s - 10.
        let d = discriminant_poly(&[1.0], &[1.0], &[-9.0], &[-10.0]);
        assert!(
            (d[0] - want.re).abs() < 1e-9 * want.norm(),
            "{} vs {}",
            d[0],
            want
        );
    }

    #[test]
    fn benchmark_coalescence_is_a_double_root() {
        let cp = CharPoly::new(&Canonical::new(&Bicycle::benchmark()).unwrap());
        let c = cp.critical_speeds(0.0, 10.0).unwrap();
        assert_eq!(c.coalescences.len(), 1, "{c:?}");
        let k = c.coalescences[0];
        assert_eq!(k.crossing, Crossing::RealToComplex);
        // Reference eigenvalues: four real roots at 0.5 m/s, a pair at 1.0 m/s.
        assert!(k.speed > 0.5 && k.speed < 1.0);
        let [p, ps, ..] = partials(&cp, k.eigenvalue, k.speed);
        assert!(p.norm() < 1e-10 && ps.norm() < 1e-10);
        assert_eq!(c.hopf.len(), 1);
        assert_eq!(c.hopf[0].crossing, Crossing::Stabilises);
        assert_eq!(c.real_crossings.len(), 1);
        assert_eq!(c.real_crossings[0].crossing, Crossing::Destabilises);
    }
}
