//! The control of the Francis double-shift QR iteration, eigenvalues only, as LAPACK
//! `dlahqr` with `wantt = wantz = false` (Golub & Van Loan Alg. 7.5.1/7.5.2): the
//! iteration state between sweeps ([`Qr`]), the deflation test of Ahues & Tisseur
//! (LAWN 122, 1997), the Francis and exceptional shifts, the warm shifts of
//! [`super::eigenvalues_fixed_with_shifts`], the iteration limit `30 max(10, n)`, and the
//! standard form of converged 2x2 blocks (LAPACK `dlanv2`). The sweeps themselves are in
//! [`super::sweep`].
//!
//! [`Qr`] holds `dlahqr`'s loop variables so that the sweeps of independent matrices can
//! be interleaved ([`super::lockstep`], its regrouping half) or run in lockstep ([`super::lockstep`]) with each
//! matrix still taking exactly its own sequence of decisions.

use super::lanes::MatView;
use super::sweep::francis_sweep;
use super::{SAFMIN, ULP, WARM_ITS, WARM_TOL};
use crate::error::{BikestabError, Result};
use num_complex::Complex64;

/// The iteration state of [`francis_qr`] between sweeps (`dlahqr`'s loop variables), so
/// that sweeps of independent matrices can be interleaved.
#[derive(Clone, Copy, PartialEq)]
pub(super) struct Qr {
    pub(super) lo: usize,
    pub(super) hi: usize,
    /// Bottom of the active block.
    pub(super) i: usize,
    /// Top of the active block (only grows while `i` is fixed).
    pub(super) l: usize,
    /// Sweeps since the last deflation.
    pub(super) its: usize,
    /// Sweeps since the last deflation, for the exceptional shifts.
    pub(super) kdefl: usize,
    pub(super) itmax: usize,
    pub(super) smlnum: f64,
    pub(super) n_warm: usize,
    pub(super) done: bool,
}

impl Qr {
    pub(super) fn new(lo: usize, hi: usize, n_warm: usize) -> Self {
        let nh = (hi + 1).saturating_sub(lo);
        Qr {
            lo,
            hi,
            i: hi,
            l: lo,
            its: 0,
            kdefl: 0,
            itmax: 30 * nh.max(10),
            smlnum: SAFMIN * (nh as f64 / ULP),
            n_warm,
            done: lo > hi,
        }
    }

    /// Deflate what has converged (writing those eigenvalues to `out`) and return the next
    /// sweep `(l, i, shifts)` of the active block, or `None` when every eigenvalue of the
    /// window is found.
    #[inline(always)]
    pub(super) fn next<const N: usize, M: MatView<N>>(
        &mut self,
        h: &mut M,
        warm: &mut [Complex64],
        out: &mut [Complex64; N],
    ) -> Result<Option<(usize, usize, [f64; 4])>> {
        const DAT1: f64 = 0.75;
        const DAT2: f64 = -0.4375;
        const KEXSH: usize = 10;
        let (lo, hi) = (self.lo, self.hi);
        loop {
            if self.done {
                return Ok(None);
            }
            let i = self.i;
            // Look for a single small subdiagonal element.
            let mut k = i;
            while k > self.l {
                if negligible(h, k, lo, hi, self.smlnum) {
                    break;
                }
                k -= 1;
            }
            let l = k;
            self.l = l;
            if l > lo {
                h.put(l, l - 1, 0.0);
            }
            if l + 1 >= i {
                // One or two eigenvalues have converged.
                write_converged(h, l, i, out);
                if self.deflated(l) {
                    return Ok(None);
                }
                continue;
            }
            if self.its > self.itmax {
                return Err(BikestabError::Numerical(format!(
                    "QR iteration did not converge after {} sweeps (eigenvalue {i} of {N})",
                    self.its
                )));
            }
            self.kdefl += 1;
            let kdefl = self.kdefl;
            let (h11, h12, h21, h22) = if kdefl.is_multiple_of(2 * KEXSH) {
                let s = h.at(i, i - 1).abs() + h.at(i - 1, i - 2).abs();
                (DAT1 * s + h.at(i, i), DAT2 * s, s, DAT1 * s + h.at(i, i))
            } else if kdefl.is_multiple_of(KEXSH) {
                let s = h.at(l + 1, l).abs() + h.at(l + 2, l + 1).abs();
                (DAT1 * s + h.at(l, l), DAT2 * s, s, DAT1 * s + h.at(l, l))
            } else {
                (
                    h.at(i - 1, i - 1),
                    h.at(i - 1, i),
                    h.at(i, i - 1),
                    h.at(i, i),
                )
            };
            let (mut rt1r, mut rt1i, mut rt2r, mut rt2i) = francis_shifts(h11, h12, h21, h22);
            let converging = |r: usize| {
                h.at(r, r - 1).abs() <= WARM_TOL * (h.at(r, r).abs() + h.at(r - 1, r - 1).abs())
            };
            if self.its < WARM_ITS && self.n_warm > 0 && !converging(i) && !converging(i - 1) {
                // Replace by the nearest unused warm shift.
                let n_warm = self.n_warm;
                let target = Complex64::new(rt1r, rt1i.abs());
                let mut best = 0;
                let mut dbest = f64::INFINITY;
                for (q, w) in warm[..n_warm].iter().enumerate() {
                    let d = (w - target).norm_sqr();
                    if d < dbest {
                        dbest = d;
                        best = q;
                    }
                }
                let w = warm[best];
                warm.swap(best, n_warm - 1);
                self.n_warm -= 1;
                rt1r = w.re;
                rt2r = w.re;
                rt1i = w.im;
                rt2i = -w.im;
            }
            #[cfg(test)]
            super::tests::SWEEPS.with(|c| c.set(c.get() + 1));
            self.its += 1;
            return Ok(Some((l, i, [rt1r, rt1i, rt2r, rt2i])));
        }
    }
}

impl Qr {
    /// The block `l..=i` has converged: go on with the block above it. Returns whether
    /// every eigenvalue of the window is found.
    #[inline(always)]
    pub(super) fn deflated(&mut self, l: usize) -> bool {
        self.kdefl = 0;
        if l <= self.lo {
            self.done = true;
            return true;
        }
        self.i = l - 1;
        self.l = self.lo;
        self.its = 0;
        false
    }
}

/// Is the subdiagonal `h[k][k-1]` negligible? The test of LAPACK `dlahqr`: below
/// `smlnum`, or below `ulp` times the neighbouring diagonal and then by the conservative
/// criterion of Ahues & Tisseur (LAWN 122, 1997).
#[inline(always)]
pub(super) fn negligible<const N: usize, M: MatView<N>>(
    h: &M,
    k: usize,
    lo: usize,
    hi: usize,
    smlnum: f64,
) -> bool {
    let hkk1 = h.at(k, k - 1).abs();
    if hkk1 <= smlnum {
        return true;
    }
    let mut tst = h.at(k - 1, k - 1).abs() + h.at(k, k).abs();
    if tst == 0.0 {
        if k >= lo + 2 {
            tst += h.at(k - 1, k - 2).abs();
        }
        if k < hi {
            tst += h.at(k + 1, k).abs();
        }
    }
    if hkk1 > ULP * tst {
        return false;
    }
    let hk1k = h.at(k - 1, k).abs();
    let ab = hkk1.max(hk1k);
    let ba = hkk1.min(hk1k);
    let d = (h.at(k - 1, k - 1) - h.at(k, k)).abs();
    let hkk = h.at(k, k).abs();
    let aa = hkk.max(d);
    let bb = hkk.min(d);
    let s = aa + ab;
    ba * (ab / s) <= smlnum.max(ULP * (bb * (aa / s)))
}

/// Francis double-shift QR on the Hessenberg window `lo..=hi` of `h`, eigenvalues only
/// (LAPACK `dlahqr` with `wantt = wantz = false`): only the active block `l..=i` is
/// transformed. Eigenvalues go to `out[lo..=hi]`.
pub(super) fn francis_qr<const N: usize>(
    h: &mut [[f64; N]; N],
    lo: usize,
    hi: usize,
    warm: &mut [Complex64],
    out: &mut [Complex64; N],
) -> Result<()> {
    let mut qr = Qr::new(lo, hi, warm.len());
    while let Some((l, i, rt)) = qr.next(h, warm, out)? {
        francis_sweep(h, l, i, rt);
    }
    Ok(())
}

/// The eigenvalues of the converged block `l..=i` (`l == i`: one real; `l + 1 == i`: the
/// 2x2 block in standard form, [`lanv2`]) into `out[l..=i]`.
#[inline(always)]
pub(super) fn write_converged<const N: usize, M: MatView<N>>(
    h: &M,
    l: usize,
    i: usize,
    out: &mut [Complex64; N],
) {
    if l == i {
        out[i] = Complex64::new(h.at(i, i), 0.0);
    } else {
        let (a, b, c, d) = lanv2(
            h.at(i - 1, i - 1),
            h.at(i - 1, i),
            h.at(i, i - 1),
            h.at(i, i),
        );
        let (z1, z2) = pair_from_lanv2(a, b, c, d);
        out[i - 1] = z1;
        out[i] = z2;
    }
}

/// The shifts of `dlahqr` from the 2x2 block `[[h11, h12], [h21, h22]]`: its eigenvalues
/// when complex, else the real eigenvalue nearer `h22` twice. Returns
/// `(rt1r, rt1i, rt2r, rt2i)`.
#[inline(always)]
pub(super) fn francis_shifts(h11: f64, h12: f64, h21: f64, h22: f64) -> (f64, f64, f64, f64) {
    let s = h11.abs() + h12.abs() + h21.abs() + h22.abs();
    if s == 0.0 {
        return (0.0, 0.0, 0.0, 0.0);
    }
    let (h11, h12, h21, h22) = (h11 / s, h12 / s, h21 / s, h22 / s);
    let tr = (h11 + h22) / 2.0;
    let det = (h11 - tr) * (h22 - tr) - h12 * h21;
    let rtdisc = det.abs().sqrt();
    if det >= 0.0 {
        (tr * s, rtdisc * s, tr * s, -rtdisc * s)
    } else {
        let r1 = tr + rtdisc;
        let r2 = tr - rtdisc;
        let r = if (r1 - h22).abs() <= (r2 - h22).abs() {
            r1 * s
        } else {
            r2 * s
        };
        (r, 0.0, r, 0.0)
    }
}

/// LAPACK `dlanv2` without the rotation: the Schur factorisation of the real 2x2 block
/// `[[a, b], [c, d]]`; returns the standardised `(a, b, c, d)` (either `c = 0`, two real
/// eigenvalues `a`, `d`, or `a = d` and `b c < 0`, the pair `a +- sqrt(-b c)`).
pub(super) fn lanv2(mut a: f64, mut b: f64, mut c: f64, mut d: f64) -> (f64, f64, f64, f64) {
    const MULTPL: f64 = 4.0;
    // 2^-485: base^(int(log_base(safmin / eps) / 2)).
    let safmn2 = 2f64.powi(-485);
    let safmx2 = 1.0 / safmn2;
    if c == 0.0 {
    } else if b == 0.0 {
        std::mem::swap(&mut a, &mut d);
        b = -c;
        c = 0.0;
    } else if a - d == 0.0 && b.signum() != c.signum() {
    } else {
        let temp = a - d;
        let mut p = 0.5 * temp;
        let bcmax = b.abs().max(c.abs());
        let bcmis = b.abs().min(c.abs()) * b.signum() * c.signum();
        let scale = p.abs().max(bcmax);
        let mut z = (p / scale) * p + (bcmax / scale) * bcmis;
        if z >= MULTPL * ULP {
            // Real eigenvalues.
            z = p + (scale.sqrt() * z.sqrt()).copysign(p);
            a = d + z;
            d -= (bcmax / z) * bcmis;
            b -= c;
            c = 0.0;
        } else {
            // Complex or nearly equal real eigenvalues: make the diagonal equal.
            let mut sigma = b + c;
            let mut temp = temp;
            for _ in 0..=20 {
                let scale = temp.abs().max(sigma.abs());
                if scale >= safmx2 {
                    sigma *= safmn2;
                    temp *= safmn2;
                } else if scale <= safmn2 {
                    sigma *= safmx2;
                    temp *= safmx2;
                } else {
                    break;
                }
            }
            p = 0.5 * temp;
            let tau = sigma.hypot(temp);
            let cs = (0.5 * (1.0 + sigma.abs() / tau)).sqrt();
            let sn = -(p / (tau * cs)) * sigma.signum();
            // [aa bb; cc dd] = [a b; c d] [cs -sn; sn cs]
            let aa = a * cs + b * sn;
            let bb = -a * sn + b * cs;
            let cc = c * cs + d * sn;
            let dd = -c * sn + d * cs;
            // [a b; c d] = [cs sn; -sn cs] [aa bb; cc dd]
            b = bb * cs + dd * sn;
            c = -aa * sn + cc * cs;
            let temp = 0.5 * ((aa * cs + cc * sn) + (-bb * sn + dd * cs));
            a = temp;
            d = temp;
            if c != 0.0 {
                if b != 0.0 {
                    if b.signum() == c.signum() {
                        // Real eigenvalues: reduce to upper triangular form.
                        let sab = b.abs().sqrt();
                        let sac = c.abs().sqrt();
                        let p = (sab * sac).copysign(c);
                        a = temp + p;
                        d = temp - p;
                        b -= c;
                        c = 0.0;
                    }
                } else {
                    b = -c;
                    c = 0.0;
                }
            }
        }
    }
    (a, b, c, d)
}

/// Eigenvalues of the standardised 2x2 block from [`lanv2`].
#[inline]
pub(super) fn pair_from_lanv2(a: f64, b: f64, c: f64, d: f64) -> (Complex64, Complex64) {
    if c == 0.0 {
        (Complex64::new(a, 0.0), Complex64::new(d, 0.0))
    } else {
        let im = b.abs().sqrt() * c.abs().sqrt();
        (Complex64::new(a, im), Complex64::new(a, -im))
    }
}
