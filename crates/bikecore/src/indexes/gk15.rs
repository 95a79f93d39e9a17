//! Globally adaptive Gauss-Kronrod (7, 15) quadrature of the four index integrands over
//! the smooth pieces (QUADPACK `qk15` nodes, weights and error estimate: Piessens, de
//! Doncker-Kapenga, Ueberhuber & Kahaner, *QUADPACK*, Springer 1983), with the
//! substitution `v = a + (b - a) u^2` (or its mirror) at a coalescence end and the
//! bend-steered split of the worst panel (see the [module documentation](super)).

use crate::error::Result;
use crate::modes::Analysis;

// Gauss-Kronrod (7, 15) nodes and weights (QUADPACK qk15).
const XGK: [f64; 8] = [
    0.991_455_371_120_812_6,
    0.949_107_912_342_758_5,
    0.864_864_423_359_769_1,
    0.741_531_185_599_394_4,
    0.586_087_235_467_691_1,
    0.405_845_151_377_397_2,
    0.207_784_955_007_898_5,
    0.0,
];
const WGK: [f64; 8] = [
    0.022_935_322_010_529_22,
    0.063_092_092_629_978_55,
    0.104_790_010_322_250_2,
    0.140_653_259_715_525_9,
    0.169_004_726_639_267_9,
    0.190_350_578_064_785_4,
    0.204_432_940_075_298_9,
    0.209_482_141_084_727_8,
];
const WG: [f64; 4] = [
    0.129_484_966_168_869_7,
    0.279_705_391_489_276_7,
    0.381_830_050_505_118_9,
    0.417_959_183_673_469_4,
];

/// A smooth piece `[a, b]` with the square-root singularity (if any) at one end.
#[derive(Debug, Clone, Copy)]
pub(super) struct Piece {
    pub(super) a: f64,
    pub(super) b: f64,
    /// 0 none, 1 at a, 2 at b.
    pub(super) sing: u8,
}

impl Piece {
    /// `(v(u), dv/du)` for `u` in `[0, 1]`.
    pub(super) fn map(&self, u: f64) -> (f64, f64) {
        let l = self.b - self.a;
        match self.sing {
            1 => (self.a + l * u * u, 2.0 * l * u),
            2 => (self.b - l * (1.0 - u) * (1.0 - u), 2.0 * l * (1.0 - u)),
            _ => (self.a + l * u, l),
        }
    }
}

/// Number of integrands: weave, capsize and wobble areas, self-stability area.
pub(super) const NI: usize = 4;

#[derive(Debug, Clone)]
pub(super) struct Segment {
    piece: usize,
    u0: f64,
    u1: f64,
    val: [f64; NI],
    err: [f64; NI],
    bend: Bend,
}

/// The four integrands at `v`: weave, capsize, wobble areas and self-stability, and
/// `max_m g_m` (the least damped real part); records the largest `g_m` met in
/// `[lo, hi]` (the "unstable in the range" test).
pub(super) struct Integrand {
    interest: [Option<usize>; 3],
    /// Largest `g_m` of weave, capsize, wobble at the speeds evaluated in `[lo, hi]`.
    pub(super) max_g: [f64; 3],
    lo: f64,
    hi: f64,
}

impl Integrand {
    /// The integrands of the modes `interest` (weave, capsize, wobble) over `[lo, hi]`.
    pub(super) fn new(interest: [Option<usize>; 3], lo: f64, hi: f64) -> Self {
        Self {
            interest,
            max_g: [f64::NEG_INFINITY; 3],
            lo,
            hi,
        }
    }

    /// The integrands and `max_m g_m` at `v` (one evaluation of `a`).
    pub(super) fn at(&mut self, a: &mut Analysis<'_>, v: f64) -> Result<([f64; NI], f64)> {
        let vals = a.eval(v)?;
        let mut out = [0.0; NI];
        let mut gmax = f64::NEG_INFINITY;
        for (k, m) in self.interest.iter().enumerate() {
            if let Some(m) = *m {
                let g = a.mode_real(m, &vals);
                if v >= self.lo && v <= self.hi {
                    self.max_g[k] = self.max_g[k].max(g);
                }
                out[k] = (-g).max(0.0);
                gmax = gmax.max(g);
            }
        }
        out[3] = if gmax.is_finite() {
            (-gmax).max(0.0)
        } else {
            0.0
        };
        Ok((out, gmax))
    }
}

/// Per component, the bending of the integrand in the left and the right half of a panel.
type Bend = [[f64; 2]; NI];

/// Gauss-Kronrod (7, 15) on `[u0, u1]` of piece `p`: the Kronrod values, QUADPACK's
/// error estimates (`asc min(1, (200 |K - G| / asc)^1.5)`, floor `50 eps` times the
/// integral of `|f|`) and where the integrands bend ([`curvature`]).
fn gk15(
    f: &mut Integrand,
    a: &mut Analysis<'_>,
    p: &Piece,
    u0: f64,
    u1: f64,
) -> Result<([f64; NI], [f64; NI], Bend)> {
    let c = 0.5 * (u0 + u1);
    let h = 0.5 * (u1 - u0);
    let mut fv = [[0.0; NI]; 15];
    let node = |k: usize| {
        let x = if k < 7 {
            -XGK[k]
        } else if k == 7 {
            0.0
        } else {
            XGK[14 - k]
        };
        p.map(c + h * x)
    };
    a.prefetch(&(0..15).map(|k| node(k).0).collect::<Vec<f64>>());
    for k in 0..15 {
        let (v, dv) = node(k);
        let (y, _) = f.at(a, v)?;
        for i in 0..NI {
            fv[k][i] = y[i] * dv;
        }
    }
    let mut res = [0.0; NI];
    let mut err = [0.0; NI];
    for i in 0..NI {
        let (mut rk, mut rg) = (WGK[7] * fv[7][i], WG[3] * fv[7][i]);
        let mut rabs = WGK[7] * fv[7][i].abs();
        for k in 0..7 {
            let pair = fv[k][i] + fv[14 - k][i];
            rk += WGK[k] * pair;
            rabs += WGK[k] * (fv[k][i].abs() + fv[14 - k][i].abs());
            if k % 2 == 1 {
                rg += WG[k / 2] * pair;
            }
        }
        let mean = 0.5 * rk;
        let mut asc = WGK[7] * (fv[7][i] - mean).abs();
        for k in 0..7 {
            asc += WGK[k] * ((fv[k][i] - mean).abs() + (fv[14 - k][i] - mean).abs());
        }
        let (rk, rabs, asc) = (rk * h, rabs * h.abs(), asc * h.abs());
        let mut e = ((rk - rg * h).abs()).max(0.0);
        if asc != 0.0 && e != 0.0 {
            e = asc * (1.0f64).min((200.0 * e / asc).powf(1.5));
        }
        if rabs > f64::MIN_POSITIVE / (50.0 * f64::EPSILON) {
            e = e.max(50.0 * f64::EPSILON * rabs);
        }
        res[i] = rk;
        err[i] = e;
    }
    Ok((res, err, curvature(&fv)))
}

/// Where the integrands bend, per component: the sums of `|f''|` (second divided
/// differences on the 15 nodes, in the panel's `x` in `[-1, 1]`) over the nodes of the
/// left and of the right half. Only steers where a panel is split, never the estimate.
fn curvature(fv: &[[f64; NI]; 15]) -> Bend {
    let x = |k: usize| match k {
        0..=6 => -XGK[k],
        7 => 0.0,
        _ => XGK[14 - k],
    };
    let mut out = [[0.0; 2]; NI];
    for (i, o) in out.iter_mut().enumerate() {
        for k in 1..14 {
            let (x0, x1, x2) = (x(k - 1), x(k), x(k + 1));
            let d1 = (fv[k][i] - fv[k - 1][i]) / (x1 - x0);
            let d2 = (fv[k + 1][i] - fv[k][i]) / (x2 - x1);
            let c = (2.0 * (d2 - d1) / (x2 - x0)).abs();
            match k.cmp(&7) {
                std::cmp::Ordering::Less => o[0] += c,
                std::cmp::Ordering::Greater => o[1] += c,
                std::cmp::Ordering::Equal => {
                    o[0] += 0.5 * c;
                    o[1] += 0.5 * c;
                }
            }
        }
    }
    out
}

/// Split fraction of a panel whose worst component bends mostly on one side: a quarter
/// towards that side when one half's curvature exceeds the other's by `SKEW`, so the
/// feature lands in the small child and the large one is smooth; else the midpoint.
const SKEW: f64 = 16.0;

/// The outcome of [`integrate`]: the segments in a fixed order (by piece, then position)
/// and the solves spent per piece.
pub(super) struct Quadrature {
    /// Segments sorted by piece, then by their start.
    pub(super) segs: Vec<Segment>,
    /// Eigenvalue solves per piece, in the order of the pieces.
    pub(super) piece_solves: Vec<usize>,
}

impl Quadrature {
    /// Per component, the integral and its summed error estimate.
    pub(super) fn totals(&self) -> ([f64; NI], [f64; NI]) {
        totals(&self.segs)
    }
}

/// Per component, the sum of the segments' values and of their error estimates.
fn totals(segs: &[Segment]) -> ([f64; NI], [f64; NI]) {
    let mut i = [0.0; NI];
    let mut e = [0.0; NI];
    for s in segs {
        for k in 0..NI {
            i[k] += s.val[k];
            e[k] += s.err[k];
        }
    }
    (i, e)
}

/// Globally adaptive GK15 over all `pieces`: one panel per piece, then the panel with
/// the largest error relative to its component's tolerance `max(rtol |I_k|, atol)` is
/// split (at a quarter towards the half where that component bends [`SKEW`] times more,
/// else at the middle) until every component meets its tolerance or there are
/// `max_segments` panels.
pub(super) fn integrate(
    f: &mut Integrand,
    a: &mut Analysis<'_>,
    pieces: &[Piece],
    rtol: f64,
    atol: f64,
    max_segments: usize,
) -> Result<Quadrature> {
    let mut piece_solves = vec![0; pieces.len()];
    let mut segs: Vec<Segment> = vec![];
    for (k, p) in pieces.iter().enumerate() {
        let s0 = a.solver.solves;
        let (val, err, bend) = gk15(f, a, p, 0.0, 1.0)?;
        piece_solves[k] += a.solver.solves - s0;
        segs.push(Segment {
            piece: k,
            u0: 0.0,
            u1: 1.0,
            val,
            err,
            bend,
        });
    }
    loop {
        let (i, e) = totals(&segs);
        let tol: Vec<f64> = (0..NI).map(|k| (rtol * i[k].abs()).max(atol)).collect();
        if (0..NI).all(|k| e[k] <= tol[k]) || segs.len() >= max_segments {
            break;
        }
        // Bisect the segment with the largest error relative to its component's tolerance.
        let worst = (0..segs.len())
            .max_by(|&x, &y| {
                let sx = (0..NI).map(|k| segs[x].err[k] / tol[k]).fold(0.0, f64::max);
                let sy = (0..NI).map(|k| segs[y].err[k] / tol[k]).fold(0.0, f64::max);
                sx.total_cmp(&sy).then(y.cmp(&x))
            })
            .expect("at least one segment");
        let s = segs.swap_remove(worst);
        let kw = (0..NI)
            .max_by(|&x, &y| (s.err[x] / tol[x]).total_cmp(&(s.err[y] / tol[y])))
            .expect("NI > 0");
        let [bl, br] = s.bend[kw];
        let frac = if bl > SKEW * br {
            0.25
        } else if br > SKEW * bl {
            0.75
        } else {
            0.5
        };
        let um = s.u0 + frac * (s.u1 - s.u0);
        let p = pieces[s.piece];
        for (u0, u1) in [(s.u0, um), (um, s.u1)] {
            let s0 = a.solver.solves;
            let (val, err, bend) = gk15(f, a, &p, u0, u1)?;
            piece_solves[s.piece] += a.solver.solves - s0;
            segs.push(Segment {
                piece: s.piece,
                u0,
                u1,
                val,
                err,
                bend,
            });
        }
    }
    // Deterministic summation order: by piece, then position.
    segs.sort_by(|x, y| x.piece.cmp(&y.piece).then(x.u0.total_cmp(&y.u0)));
    Ok(Quadrature { segs, piece_solves })
}
