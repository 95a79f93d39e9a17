//! Globally adaptive Gauss-Kronrod (7, 15) quadrature of the four index integrands over
//! the smooth pieces (QUADPACK `qk15` nodes, weights and error estimate: Piessens, de
//! Doncker-Kapenga, Ueberhuber & Kahaner, *QUADPACK*, Springer 1983), a panel refined in
//! place to Patterson's 31-point extension of the Kronrod rule (T. N. L. Patterson, "The
//! optimum addition of points to quadrature formulae", *Math. Comp.* 22, 1968), with the
//! substitution `v = a + (b - a) u^2` (or its mirror) at a coalescence end, the warp
//! `v = v* + w sinh t` about an avoided crossing ([`Warp`]) and the bend-steered split of
//! the worst panel (see the [module documentation](super)).

use crate::error::Result;
use crate::modes::{Analysis, ZERO_BAND};
use crate::roots::spectrum_scale;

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

// Patterson's (1968) 31-point extension of the Kronrod 15 rule: the 16 added nodes are the
// zeros of the degree-16 polynomial orthogonal to every lower degree with the weight
// `prod (x - x_k)` over the 15 Kronrod nodes (degree of exactness 47). Computed for this
// crate at 60 digits (mpmath: Legendre-basis moments by an 80-point Gauss rule, roots and
// interpolatory weights; all nodes real in (-1, 1), all weights positive; every monomial
// up to degree 47 integrated to 1e-60), rounded to f64.
/// The positive added nodes, decreasing (the others are their negatives).
const XP: [f64; 8] = [
    0.998_687_109_678_466_7,
    0.975_383_588_208_893_4,
    0.912_204_882_783_262_8,
    0.807_688_939_172_437_6,
    0.667_348_098_104_300_2,
    0.498_636_786_552_832,
    0.308_579_247_910_587_8,
    0.104_528_273_810_780_71,
];
/// Weights of the added nodes `XP`.
const WPX: [f64; 8] = [
    0.003_634_931_195_049_884,
    0.021_039_446_258_726_797,
    0.042_193_500_584_546_594,
    0.061_821_985_645_449_856,
    0.077_875_347_115_245_99,
    0.090_261_802_146_558_6,
    0.099_196_857_667_432_91,
    0.104_099_955_472_697_36,
];
/// Weights of the 31-point rule at the Kronrod nodes `XGK` (same order, centre last).
const WPK: [f64; 8] = [
    0.011_319_468_444_683_435,
    0.031_577_706_217_045_86,
    0.052_384_370_820_982_69,
    0.070_332_046_410_400_65,
    0.084_498_765_301_243_02,
    0.095_178_029_931_830_68,
    0.102_214_180_005_702_75,
    0.104_743_213_564_805_84,
];

/// Kronrod node `k` of 15 on `[-1, 1]`, in increasing order (`XGK` holds the positive
/// ones, decreasing, and the centre).
fn kronrod_x(k: usize) -> f64 {
    match k {
        0..=6 => -XGK[k],
        7 => 0.0,
        _ => XGK[14 - k],
    }
}

/// A smooth piece `[a, b]` with the square-root singularity (if any) at one end, and
/// optionally warped about an avoided crossing ([`Warp`]).
#[derive(Debug, Clone, Copy)]
pub(super) struct Piece {
    pub(super) a: f64,
    pub(super) b: f64,
    /// 0 none, 1 at a, 2 at b.
    pub(super) sing: u8,
    /// The substitution `v = v* + w sinh t` of an avoided crossing at `v*`.
    pub(super) warp: Option<Warp>,
}

/// An avoided crossing at `v` whose branch points are `v +- i w`: the substitution
/// `v + w sinh t` maps them to `t = +- i pi / 2` (to first order), so in `t` the integrand
/// is analytic in a strip of half-width about `pi / 2` all along the piece, and panels of
/// one width in `t` (geometric ones in speed away from `v`) see the same convergence.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Warp {
    pub(super) v: f64,
    pub(super) w: f64,
}

impl Warp {
    /// `t` of speed `x`.
    pub(super) fn t(&self, x: f64) -> f64 {
        ((x - self.v) / self.w).asinh()
    }
}

impl Piece {
    /// A piece without warp.
    pub(super) fn new(a: f64, b: f64, sing: u8) -> Self {
        Self {
            a,
            b,
            sing,
            warp: None,
        }
    }

    /// Whether the piece is integrated in speed itself: no warp and no square-root
    /// substitution ([`estimate_exponent`]).
    pub(super) fn plain(&self) -> bool {
        self.warp.is_none() && self.sing == 0
    }

    /// `(v(u), dv/du)` for `u` in `[0, 1]`: the square-root substitution `s(u)` (`u^2`
    /// at a singular `a`, its mirror at `b`, else `u`), then `v = a + (b - a) s` or,
    /// warped, `v = v* + w sinh(t_a + (t_b - t_a) s)`.
    pub(super) fn map(&self, u: f64) -> (f64, f64) {
        let (s, ds) = match self.sing {
            1 => (u * u, 2.0 * u),
            2 => (1.0 - (1.0 - u) * (1.0 - u), 2.0 * (1.0 - u)),
            _ => (u, 1.0),
        };
        match self.warp {
            // Unwarped: the arithmetic of the plain map (`b - l (1 - u)^2` at a singular
            // `b`), so that such pieces give the same bits as before the warp existed.
            None => {
                let l = self.b - self.a;
                match self.sing {
                    2 => (self.b - l * (1.0 - u) * (1.0 - u), l * ds),
                    _ => (self.a + l * s, l * ds),
                }
            }
            Some(wp) => {
                let (ta, tb) = (wp.t(self.a), wp.t(self.b));
                let t = ta + (tb - ta) * s;
                (wp.v + wp.w * t.sinh(), wp.w * t.cosh() * (tb - ta) * ds)
            }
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
    /// The integrand times `dv/du` at the 15 Kronrod nodes (kept for [`patterson`]).
    fv: Nodes,
    /// Whether the value is Patterson's 31-point one (else Gauss-Kronrod 15).
    refined: bool,
    /// `|K15 - G7|` per component (the convergence test of [`patterson`]).
    kg: [f64; NI],
    /// `max_m g_m` at the panel's centre node.
    centre: f64,
    /// What the speed-ordered Kronrod nodes show of the modes ([`Node`]).
    nodes: [Node; 15],
}

/// The modes of interest at one quadrature node: the least-damped one, whether all are
/// stable (`max_m g_m < 0`), and, per mode of interest (weave, capsize, wobble), its
/// real part `g_m` and whether one of its curves is complex; the largest eigenvalue
/// modulus (the scale of the dead band of [`Segment::sign_changes`]).
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct Node {
    lead: Option<usize>,
    stable: bool,
    g: [f64; 3],
    complex: [bool; 3],
    scale: f64,
}

/// The integrands (times `dv/du`) at the 15 Kronrod nodes of a panel.
type Nodes = [[f64; NI]; 15];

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

    /// The integrands, `max_m g_m` and what the node shows of the modes ([`Node`]) at
    /// `v` (one evaluation of `a`).
    pub(super) fn at(&mut self, a: &mut Analysis<'_>, v: f64) -> Result<([f64; NI], f64, Node)> {
        let vals = a.eval(v)?;
        let mut out = [0.0; NI];
        let mut gmax = f64::NEG_INFINITY;
        let mut node = Node::default();
        for (k, m) in self.interest.iter().enumerate() {
            if let Some(m) = *m {
                let g = a.mode_real(m, &vals);
                if v >= self.lo && v <= self.hi {
                    self.max_g[k] = self.max_g[k].max(g);
                }
                out[k] = (-g).max(0.0);
                if g > gmax {
                    (gmax, node.lead) = (g, Some(m));
                }
                node.g[k] = g;
                node.complex[k] = a.modes[m].curves.iter().any(|&i| vals[i].im != 0.0);
            }
        }
        node.scale = spectrum_scale(&vals);
        out[3] = if gmax.is_finite() {
            (-gmax).max(0.0)
        } else {
            0.0
        };
        node.stable = gmax < 0.0;
        Ok((out, gmax, node))
    }
}

/// Per component, the bending of the integrand in the left and the right half of a panel.
type Bend = [[f64; 2]; NI];

/// Exponent `p` of QUADPACK's transform `asc min(1, (200 |K - G| / asc)^p)` of a GK15
/// panel of `piece` (QUADPACK: 1.5). Analytic in the Bernstein ellipse `rho` about the
/// panel, G7 errs by about `rho^-14` and K15 by `rho^-23`: `|K15 - I| ~ |K15 - G7|^(23/14)`.
/// A warped or substituted panel, slow to converge by design (the central warped one to
/// about `2.06^-23`), takes that rate; a plain panel of a smooth piece takes 2. On the
/// 2 x 512 factorial against the rtol-1e-12 reference (`solves_probe compare`, issue 19's
/// step 18 in `docs/performance.md`) no run's true error exceeds its reported tolerance,
/// the largest is 0.107 of it (0.026 with 1.5 everywhere, at 208.9 solves per run against
/// 200.9). Before the plain outer panels, a plain 2.5 left 0.91 of it, and 3 left five
/// runs above it (up to 58 times, one area 1.9e-7 off).
fn estimate_exponent(piece: &Piece) -> f64 {
    if piece.plain() {
        2.0
    } else {
        23.0 / 14.0
    }
}

/// QUADPACK's error estimate of a rule's value (`qk15`): `|K - G|` (`kg`) raised by
/// the transform `asc min(1, (200 |K - G| / asc)^p)` where `asc` (the integral of `|f -
/// mean|`) and `kg` are not zero, with the floor `50 eps rabs` (`rabs` the integral of
/// `|f|`).
fn quadpack_estimate(kg: f64, asc: f64, rabs: f64, p: f64) -> f64 {
    let mut e = kg;
    if asc != 0.0 && e != 0.0 {
        e = asc * (1.0f64).min((200.0 * e / asc).powf(p));
    }
    if rabs > f64::MIN_POSITIVE / (50.0 * f64::EPSILON) {
        e = e.max(50.0 * f64::EPSILON * rabs);
    }
    e
}

/// Gauss-Kronrod (7, 15) on `[u0, u1]` of piece `p`: the Kronrod values, QUADPACK's
/// error estimates ([`quadpack_estimate`] with the exponent of [`estimate_exponent`]) and
/// where the integrands bend ([`curvature`]).
fn gk15(f: &mut Integrand, a: &mut Analysis<'_>, p: &Piece, u0: f64, u1: f64) -> Result<Segment> {
    let c = 0.5 * (u0 + u1);
    let h = 0.5 * (u1 - u0);
    let mut fv = [[0.0; NI]; 15];
    let node = |k: usize| p.map(c + h * kronrod_x(k));
    a.prefetch(&(0..15).map(|k| node(k).0).collect::<Vec<f64>>());
    let mut centre = 0.0;
    let exponent = estimate_exponent(p);
    let mut nodes = [Node::default(); 15];
    for k in 0..15 {
        let (v, dv) = node(k);
        let (y, gmax, info) = f.at(a, v)?;
        nodes[k] = info;
        if k == 7 {
            centre = gmax;
        }
        for i in 0..NI {
            fv[k][i] = y[i] * dv;
        }
    }
    let mut res = [0.0; NI];
    let mut err = [0.0; NI];
    let mut kg = [0.0; NI];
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
        kg[i] = ((rk - rg * h).abs()).max(0.0);
        res[i] = rk;
        err[i] = quadpack_estimate(kg[i], asc, rabs, exponent);
    }
    Ok(Segment {
        piece: 0,
        u0,
        u1,
        val: res,
        err,
        bend: curvature(&fv),
        fv,
        refined: false,
        kg,
        centre,
        nodes,
    })
}

/// Largest ratio `|P31 - K15| / |K15 - G7|` of a panel that [`patterson`] takes as
/// converging: an integrand analytic in the ellipse of parameter `rho` about the panel has
/// errors of about `rho^-14` (G7), `rho^-23` (K15) and `rho^-48` (P31), so the ratio is
/// about `rho^-9`; 1e-2 asks for `rho >= 1.67`.
const CONVERGED: f64 = 1e-2;

/// Refine a Gauss-Kronrod 15 panel `s` of piece `p` in place to Patterson's 31-point rule
/// (its 15 values reused, 16 new nodes). Where the panel converges (`|P31 - K15|` at most
/// [`CONVERGED`] times `|K15 - G7|`):
/// - on a plain piece ([`Piece::plain`]) the estimate is `|P31 - K15|^2 / |K15 - G7|`, the
///   convergence from G7 to K15 extrapolated geometrically one rule further. Asymptotically
///   the errors go like `rho^-14`, `rho^-23` and `rho^-48`, so the P31 error is smaller
///   still;
/// - elsewhere it is `|P31 - K15|`, the error of the Kronrod value the panel held, raised to
///   QUADPACK's transform of it (exponent 1.5) where that is larger.
///
/// Where the panel does not converge, it keeps its Gauss-Kronrod estimate where that is
/// larger. The floor is `50 eps` times the integral of `|f|`.
fn patterson(f: &mut Integrand, a: &mut Analysis<'_>, p: &Piece, s: &mut Segment) -> Result<()> {
    let c = 0.5 * (s.u0 + s.u1);
    let h = 0.5 * (s.u1 - s.u0);
    let node = |k: usize| p.map(c + h * if k < 8 { -XP[k] } else { XP[15 - k] });
    a.prefetch(&(0..16).map(|k| node(k).0).collect::<Vec<f64>>());
    let mut gv = [[0.0; NI]; 16];
    for (k, g) in gv.iter_mut().enumerate() {
        let (v, dv) = node(k);
        let (y, _, _) = f.at(a, v)?;
        for i in 0..NI {
            g[i] = y[i] * dv;
        }
    }
    for i in 0..NI {
        let fv = &s.fv;
        let mut r = WPK[7] * fv[7][i];
        let mut rabs = WPK[7] * fv[7][i].abs();
        for k in 0..7 {
            r += WPK[k] * (fv[k][i] + fv[14 - k][i]);
            rabs += WPK[k] * (fv[k][i].abs() + fv[14 - k][i].abs());
        }
        for k in 0..8 {
            r += WPX[k] * (gv[k][i] + gv[15 - k][i]);
            rabs += WPX[k] * (gv[k][i].abs() + gv[15 - k][i].abs());
        }
        let mean = 0.5 * r;
        let mut asc = WPK[7] * (fv[7][i] - mean).abs();
        for k in 0..7 {
            asc += WPK[k] * ((fv[k][i] - mean).abs() + (fv[14 - k][i] - mean).abs());
        }
        for k in 0..8 {
            asc += WPX[k] * ((gv[k][i] - mean).abs() + (gv[15 - k][i] - mean).abs());
        }
        let (r, rabs, asc) = (r * h, rabs * h.abs(), asc * h.abs());
        let mut e = (r - s.val[i]).abs();
        if p.plain() && e <= CONVERGED * s.kg[i] && s.kg[i] != 0.0 {
            e = e * e / s.kg[i];
        } else if e > CONVERGED * s.kg[i] {
            // Not converging at the rate of an analytic integrand (a feature too close for
            // either rule): keep the Gauss-Kronrod estimate, so the panel is split next.
            e = e.max(s.err[i]);
        } else {
            e = e.max(quadpack_estimate(e, asc, rabs, 1.5));
        }
        if rabs > f64::MIN_POSITIVE / (50.0 * f64::EPSILON) {
            e = e.max(50.0 * f64::EPSILON * rabs);
        }
        s.val[i] = r;
        s.err[i] = e;
    }
    s.refined = true;
    Ok(())
}

/// Where the integrands bend, per component: the sums of `|f''|` (second divided
/// differences on the 15 nodes, in the panel's `x` in `[-1, 1]`) over the nodes of the
/// left and of the right half. Only steers where a panel is split, never the estimate.
fn curvature(fv: &[[f64; NI]; 15]) -> Bend {
    let x = kronrod_x;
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

/// Ratio of a GK15 panel's estimate to its component's tolerance above which the panel is
/// split rather than refined to 31 points: the 15 nodes do not resolve the integrand
/// there, and the refinement almost never meets the tolerance, its 31 values then lost
/// with the split. Measured on the 2 x 512 factorial (`solves_probe`): of the panels
/// refined at a ratio above `1e5`, 8 met the tolerance and 200 were split afterwards
/// (above `1e6` all 184 were); thresholds `1e4`, `3e4`, `1e5`, `2e5`, `1e6`, none gave
/// 254.0, 252.6, 248.9, 249.4, 250.7 and 253.5 solves per run, every area within the same
/// 5.2e-11 of the rtol-1e-12 reference.
const UNRESOLVED: f64 = 1e5;

/// Margin of the stopping test: the summed estimates must reach `rtol / SAFETY`. The
/// estimates are empirical: with the accurate estimates of the refined panels in the sum,
/// a rough Gauss-Kronrod panel's underestimate is no longer covered by the others'
/// pessimism (factorial run 350 of pista_rider stopped at an estimate of 9.7e-9 with its
/// capsize area 1.6e-8 off the rtol-1e-12 reference; with the margin every area of the
/// 1,029 reference runs is within 1.3e-10).
const SAFETY: f64 = 2.0;

/// The outcome of [`integrate`]: the segments in a fixed order (by piece, then position)
/// and the solves spent per piece.
pub(super) struct Quadrature {
    /// Segments sorted by piece, then by their start.
    pub(super) segs: Vec<Segment>,
    /// Eigenvalue solves per piece, in the order of the pieces.
    pub(super) piece_solves: Vec<usize>,
    /// Per piece, `max_m g_m` at its centre (`u = 1/2`, the first panel's centre node).
    pub(super) centre: Vec<f64>,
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

/// The first GK15 panel of piece `p` (index `k`), with the solves it cost.
pub(super) fn first_panel(
    f: &mut Integrand,
    a: &mut Analysis<'_>,
    p: &Piece,
    k: usize,
) -> Result<(Segment, usize)> {
    let s0 = a.solver.solves;
    let seg = gk15(f, a, p, 0.0, 1.0)?.of_piece(k);
    Ok((seg, a.solver.solves - s0))
}

impl Segment {
    /// The same panel as one of piece `k` (after the pieces were renumbered).
    pub(super) fn of_piece(self, k: usize) -> Self {
        Self { piece: k, ..self }
    }

    /// Speed of Kronrod node `k` (in speed order) of this panel of piece `p`.
    fn node_speed(&self, p: &Piece, k: usize) -> f64 {
        let (c, h) = (0.5 * (self.u0 + self.u1), 0.5 * (self.u1 - self.u0));
        p.map(c + h * kronrod_x(k)).0
    }

    /// Where the least-damped mode of interest changes between two neighbouring nodes of
    /// this panel of piece `p` while every mode is stable at both: `(v0, m0, v1, m1)`,
    /// the lead `m0` at `v0` and `m1` at `v1`. Such a change is a kink of the
    /// self-stability integrand that the skeleton's probes missed (two switches between
    /// neighbouring skeleton nodes).
    pub(super) fn lead_changes(&self, p: &Piece) -> Vec<(f64, usize, f64, usize)> {
        let mut out = vec![];
        for k in 0..14 {
            let (n0, n1) = (self.nodes[k], self.nodes[k + 1]);
            if let (Some(m0), Some(m1), true, true) = (n0.lead, n1.lead, n0.stable, n1.stable) {
                if m0 != m1 {
                    out.push((self.node_speed(p, k), m0, self.node_speed(p, k + 1), m1));
                }
            }
        }
        out
    }

    /// Where the real part `g_m` of a mode of `interest` changes sign between two
    /// neighbouring nodes of this panel of piece `p`: `(v0, g0, v1, g1, m)`. Inside a
    /// piece that is a pair of critical speeds that the skeleton missed (the mode
    /// destabilises and stabilises again between neighbouring skeleton nodes). Values
    /// within [`ZERO_BAND`] of the spectrum's scale of zero are skipped, as by
    /// [`crate::modes::critical_events`].
    pub(super) fn sign_changes(
        &self,
        p: &Piece,
        interest: &[Option<usize>; 3],
    ) -> Vec<(f64, f64, f64, f64, usize)> {
        let mut out = vec![];
        for (slot, m) in interest.iter().enumerate() {
            let Some(m) = *m else { continue };
            let mut last: Option<(f64, f64)> = None;
            for k in 0..15 {
                let n = self.nodes[k];
                if n.g[slot].abs() <= ZERO_BAND * n.scale {
                    continue;
                }
                let v = self.node_speed(p, k);
                if let Some((vl, gl)) = last {
                    if gl * n.g[slot] < 0.0 {
                        out.push((vl, gl, v, n.g[slot], m));
                    }
                }
                last = Some((v, n.g[slot]));
            }
        }
        out
    }

    /// Where a curve of a mode of `interest` turns complex or real between two
    /// neighbouring nodes of this panel of piece `p`: `(v0, v1, m)`. Inside a piece that
    /// is a coalescence with a curve of another mode (the mode's own coalescences are
    /// breakpoints already, or unstable ones), a square-root singularity of `g_m` that the
    /// skeleton missed (a pair that forms and splits again between neighbouring skeleton
    /// nodes). Not where `m` is unstable at both nodes (`g_m > 0`): its integrands are
    /// zero there, and the other curve's mode, if it is of interest, shows the change
    /// itself.
    pub(super) fn complex_changes(
        &self,
        p: &Piece,
        interest: &[Option<usize>; 3],
    ) -> Vec<(f64, f64, usize)> {
        let mut out = vec![];
        for k in 0..14 {
            for (slot, m) in interest.iter().enumerate() {
                if let Some(m) = *m {
                    let unstable = self.nodes[k].g[slot] > 0.0 && self.nodes[k + 1].g[slot] > 0.0;
                    if !unstable && self.nodes[k].complex[slot] != self.nodes[k + 1].complex[slot] {
                        out.push((self.node_speed(p, k), self.node_speed(p, k + 1), m));
                    }
                }
            }
        }
        out
    }
}

/// Globally adaptive GK15 over all `pieces`, from their `first` panels (one per piece,
/// in order, with their solves: [`first_panel`]): the panel with the largest error
/// relative to its component's tolerance `max(rtol |I_k| / SAFETY, atol)` is split at a
/// quarter towards the half where that component bends [`SKEW`] times more; one that
/// bends evenly is refined to 31 points ([`patterson`]) if it is still a GK15 panel whose
/// estimate is at most [`UNRESOLVED`] times the tolerance, else split at the middle;
/// until every component meets its tolerance or there are `max_segments` panels.
pub(super) fn integrate(
    f: &mut Integrand,
    a: &mut Analysis<'_>,
    pieces: &[Piece],
    first: Vec<(Segment, usize)>,
    rtol: f64,
    atol: f64,
    max_segments: usize,
) -> Result<Quadrature> {
    let mut piece_solves: Vec<usize> = first.iter().map(|(_, n)| *n).collect();
    let centre: Vec<f64> = first.iter().map(|(s, _)| s.centre).collect();
    let mut segs: Vec<Segment> = first.into_iter().map(|(s, _)| s).collect();
    loop {
        let (i, e) = totals(&segs);
        let tol: Vec<f64> = (0..NI)
            .map(|k| (rtol / SAFETY * i[k].abs()).max(atol))
            .collect();
        if (0..NI).all(|k| e[k] <= tol[k]) || segs.len() >= max_segments {
            break;
        }
        // The segment with the largest error relative to its component's tolerance:
        // refined to 31 points (once, if it bends evenly) or split.
        let worst = (0..segs.len())
            .max_by(|&x, &y| {
                let sx = (0..NI).map(|k| segs[x].err[k] / tol[k]).fold(0.0, f64::max);
                let sy = (0..NI).map(|k| segs[y].err[k] / tol[k]).fold(0.0, f64::max);
                sx.total_cmp(&sy).then(y.cmp(&x))
            })
            .expect("at least one segment");
        let p = pieces[segs[worst].piece];
        let kw = (0..NI)
            .max_by(|&x, &y| {
                (segs[worst].err[x] / tol[x]).total_cmp(&(segs[worst].err[y] / tol[y]))
            })
            .expect("NI > 0");
        let [bl, br] = segs[worst].bend[kw];
        let frac = if bl > SKEW * br {
            0.25
        } else if br > SKEW * bl {
            0.75
        } else {
            0.5
        };
        let unresolved = segs[worst].err[kw] > UNRESOLVED * tol[kw];
        if !segs[worst].refined && frac == 0.5 && !unresolved {
            let s0 = a.solver.solves;
            patterson(f, a, &p, &mut segs[worst])?;
            piece_solves[segs[worst].piece] += a.solver.solves - s0;
            continue;
        }
        let s = segs.swap_remove(worst);
        let um = s.u0 + frac * (s.u1 - s.u0);
        for (u0, u1) in [(s.u0, um), (um, s.u1)] {
            let s0 = a.solver.solves;
            let seg = gk15(f, a, &p, u0, u1)?;
            piece_solves[s.piece] += a.solver.solves - s0;
            segs.push(seg.of_piece(s.piece));
        }
    }
    // Deterministic summation order: by piece, then position.
    segs.sort_by(|x, y| x.piece.cmp(&y.piece).then(x.u0.total_cmp(&y.u0)));
    Ok(Quadrature {
        segs,
        piece_solves,
        centre,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The 31 nodes and weights of Patterson's rule on [-1, 1].
    fn p31() -> Vec<(f64, f64)> {
        let mut out = vec![(0.0, WPK[7])];
        for k in 0..7 {
            out.extend([(XGK[k], WPK[k]), (-XGK[k], WPK[k])]);
        }
        for k in 0..8 {
            out.extend([(XP[k], WPX[k]), (-XP[k], WPX[k])]);
        }
        out
    }

    /// The estimates of [`quadpack_estimate`] bound the true error of the Kronrod value on
    /// `[-1, 1]` for integrands analytic in ellipses from barely resolved to wide: poles at
    /// `+- i c` (`1 / (x^2 + c^2)`, integral `2 atan(1 / c) / c`) and at `x = d` beyond the
    /// interval (`1 / (d - x)`, integral `ln((d + 1) / (d - 1))`), and a branch point at
    /// `x = d` (`sqrt(d - x)`, integral `2/3 ((d + 1)^1.5 - (d - 1)^1.5)`), with the plain
    /// exponent 2 and the mapped one 23/14. Exponent 3 fails it: `sqrt(1.3 - x)` has a true
    /// error about 4 times its estimate.
    #[test]
    fn quadpack_estimate_bounds_the_kronrod_error() {
        let rule = |f: &dyn Fn(f64) -> f64| {
            let (mut k, mut g, mut rabs) = (WGK[7] * f(0.0), WG[3] * f(0.0), WGK[7] * f(0.0).abs());
            for j in 0..7 {
                let pair = f(XGK[j]) + f(-XGK[j]);
                k += WGK[j] * pair;
                rabs += WGK[j] * (f(XGK[j]).abs() + f(-XGK[j]).abs());
                if j % 2 == 1 {
                    g += WG[j / 2] * pair;
                }
            }
            let mean = 0.5 * k;
            let mut asc = WGK[7] * (f(0.0) - mean).abs();
            for j in 0..7 {
                asc += WGK[j] * ((f(XGK[j]) - mean).abs() + (f(-XGK[j]) - mean).abs());
            }
            (k, (k - g).abs(), asc, rabs)
        };
        type Case = (Box<dyn Fn(f64) -> f64>, f64);
        let mut cases: Vec<Case> = vec![];
        for c in [0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.7, 1.0, 1.5, 2.0] {
            cases.push((
                Box::new(move |x: f64| 1.0 / (x * x + c * c)),
                2.0 * (1.0 / c).atan() / c,
            ));
        }
        for d in [1.01, 1.05, 1.1, 1.3, 2.0_f64] {
            let exact = 2.0 / 3.0 * ((d + 1.0).powf(1.5) - (d - 1.0).powf(1.5));
            cases.push((Box::new(move |x: f64| (d - x).sqrt()), exact));
        }
        for d in [1.05, 1.1, 1.3, 1.6, 2.0, 3.0, 5.0] {
            cases.push((
                Box::new(move |x: f64| 1.0 / (d - x)),
                ((d + 1.0) / (d - 1.0)).ln(),
            ));
        }
        for p in [2.0, 23.0 / 14.0] {
            for (k, (f, exact)) in cases.iter().enumerate() {
                let (val, kg, asc, rabs) = rule(f.as_ref());
                let err = quadpack_estimate(kg, asc, rabs, p);
                let true_err = (val - exact).abs();
                assert!(
                    true_err <= err,
                    "case {k}, exponent {p}: true {true_err:e} estimate {err:e}"
                );
            }
        }
    }

    /// Patterson's rule integrates every monomial up to degree 47 on [-1, 1] (the exact
    /// moments `2 / (d + 1)`), so a wrong node or weight fails; the Kronrod weights
    /// integrate up to degree 23 (QUADPACK's values, the nodes shared).
    #[test]
    fn patterson_degree_of_exactness() {
        let moment = |d: i32| {
            if d % 2 == 0 {
                2.0 / f64::from(d + 1)
            } else {
                0.0
            }
        };
        let rule = p31();
        assert_eq!(rule.len(), 31);
        for d in 0..=47 {
            let q: f64 = rule.iter().map(|(x, w)| w * x.powi(d)).sum();
            assert!((q - moment(d)).abs() < 2e-15, "degree {d}: {q}");
        }
        let mut k15 = vec![(0.0, WGK[7])];
        for k in 0..7 {
            k15.extend([(XGK[k], WGK[k]), (-XGK[k], WGK[k])]);
        }
        for d in 0..=23 {
            let q: f64 = k15.iter().map(|(x, w)| w * x.powi(d)).sum();
            assert!((q - moment(d)).abs() < 2e-15, "degree {d}: {q}");
        }
        // An analytic integrand with a pole at distance 0.5 from the interval: the 31-point
        // value is far closer to the exact one than the 15-point one (the basis of the
        // conservative estimate |P31 - K15|).
        let f = |x: f64| 1.0 / (x * x + 0.25);
        let exact = 4.0 * 2.0_f64.atan();
        let q31: f64 = rule.iter().map(|(x, w)| w * f(*x)).sum();
        let q15: f64 = k15.iter().map(|(x, w)| w * f(*x)).sum();
        assert!(
            (q31 - exact).abs() < 1e-3 * (q15 - exact).abs(),
            "{q31} {q15}"
        );
        assert!((q31 - exact).abs() <= (q31 - q15).abs(), "{q31} {q15}");
    }
}
