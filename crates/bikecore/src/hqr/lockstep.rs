//! The QR iteration of a lockstep group of `W` matrices (2 or 4 lanes of [`F`]) while
//! their decisions agree: one [`Qr`] state serves the group, and the deflation scan
//! ([`negligible_lanes`]), the Francis shifts ([`francis_shifts_lanes`]), the start-row
//! search ([`start_row_lanes`]) and the bulge chase all run lane-wise, one packed
//! instruction per operation. Where the lanes disagree: lanes that have deflated less
//! sweep alone (up to [`CATCH_UP`] sweeps) until all plan the same sweep; a sweep whose
//! start rows or reflector kinds differ is finished lane by lane and the group goes on
//! together; only then does the group split (below).
//!
//! Invariant: each lane decides and computes exactly what [`super::qr::francis_qr`]
//! would on its matrix alone (the same scalar operations, lane by lane).
//!
//! The split (the second half of this file): once its lanes need different sweeps, each half of the
//! group goes on in lockstep when its lanes agree, else splits further (a quad into two
//! pairs, a pair into its two matrices); two lone matrices have their sweeps interleaved
//! step by step ([`pair_loop`], [`francis_sweep_pair`]), two independent dependency
//! chains that overlap in the out-of-order core. One [`Regroup`] impl per width, so that
//! nothing is recursive and everything inlines into the caller (and its target
//! features).

use super::lanes::{abs_lanes, all_lanes, lane, mask, merge, put_lane, LaneAt, Real, F};
use super::qr::{write_converged, Qr};
use super::sweep::{chase_step, column_vector, francis_sweep, start_row, start_vector, Step};
use super::ULP;
use crate::error::Result;
use num_complex::Complex64;

/// Francis double-shift QR on `W` (2 or 4) independent Hessenberg matrices at once, all
/// in the iteration state `q` (full windows, no warm shifts, `Qr::new(0, N - 1, 0)` at
/// the start), with the same result for each as [`francis_qr`](super::qr::francis_qr) alone. `hs` is scratch
/// space for the lanes once they split; eigenvalues go to `outs`.
///
/// While the `W` agree (the same block, deflations and start row), one [`Qr`] state
/// serves all of them and everything runs on the lane-interleaved matrix ([`F`], one
/// packed instruction per operation): the bulge chase, and the deflation scan and the
/// start-row search too ([`Qr::next_lanes`], [`start_row_lanes`]), which on one lane at
/// a time cost as much as the chase itself. Each lane decides exactly what it would
/// decide alone (the same scalar operations, lane by lane). Where the lanes' decisions
/// differ, that step is redone lane by lane; if they then need different sweeps, the
/// group splits ([`Regroup`]): a quad into two pairs that go on in lockstep, a pair
/// into its two matrices with their sweeps interleaved ([`pair_loop`](pair_loop)).
#[inline(always)]
pub(super) fn francis_qr_lanes<const N: usize, const W: usize>(
    mut h: [[F<W>; N]; N],
    mut q: Qr,
    hs: &mut [[[f64; N]; N]; W],
    outs: &mut [[Complex64; N]; W],
) -> [Result<()>; W]
where
    F<W>: Regroup<N, W>,
{
    'outer: loop {
        let sweep = match q.next_lanes(&mut h, outs) {
            Lanes::Done => return std::array::from_fn(|_| Ok(())),
            Lanes::Sweep(l, i, rt) => match start_row_lanes(&h, l, i, rt) {
                Some(m) => Some((l, i, m, rt)),
                None => {
                    // The start rows differ: this sweep lane by lane, then on together
                    // (the iteration state is still the same for all).
                    for lq in 0..W {
                        let mut alone = lane(&h, lq);
                        francis_sweep(&mut alone, l, i, rt.map(|x| x.0[lq]));
                        put_lane(&mut h, lq, &alone);
                    }
                    continue;
                }
            },
            Lanes::Mixed => None,
        };
        let (l, i, m, rt) = match sweep {
            Some(s) => s,
            None => {
                // Redo this step lane by lane (`next_lanes` changed nothing). Where some
                // lanes have deflated further than others, the lanes behind sweep alone
                // (up to CATCH_UP sweeps each) until all plan the same sweep again:
                // each lane still does exactly its own sequence of sweeps.
                let mut qs = [q; W];
                let mut s: [Result<Option<SweepPlan>>; W] = std::array::from_fn(|lq| {
                    qs[lq].next(&mut LaneAt { h: &mut h, q: lq }, &mut [], &mut outs[lq])
                });
                let mut caught_up = 0;
                let step = loop {
                    let agree = qs.iter().all(|x| *x == qs[0]);
                    let common = match &s[0] {
                        Ok(Some((l, i, _))) if agree => Some((*l, *i)),
                        _ => None,
                    }
                    .filter(|&li| {
                        s.iter()
                            .all(|x| matches!(x, Ok(Some((l, i, _))) if (*l, *i) == li))
                    });
                    if let Some((l, i)) = common {
                        let rt: [F<W>; 4] = std::array::from_fn(|r| {
                            F(std::array::from_fn(|lq| plan_shifts(&s[lq])[r]))
                        });
                        if let Some(m) = start_row_lanes(&h, l, i, rt) {
                            break Some((l, i, m, rt));
                        }
                        // The start rows differ: this sweep lane by lane, then on.
                        for lq in 0..W {
                            let mut alone = lane(&h, lq);
                            francis_sweep(&mut alone, l, i, plan_shifts(&s[lq]));
                            put_lane(&mut h, lq, &alone);
                        }
                        q = qs[0];
                        continue 'outer;
                    }
                    let bottoms: Option<[usize; W]> = s
                        .iter()
                        .map(|p| match p {
                            Ok(Some((_, i, _))) => Some(*i),
                            _ => None,
                        })
                        .collect::<Option<Vec<_>>>()
                        .map(|v| std::array::from_fn(|lq| v[lq]));
                    let Some(bottoms) = bottoms.filter(|_| caught_up < CATCH_UP) else {
                        break None;
                    };
                    let ahead = bottoms.iter().copied().min().unwrap_or(0);
                    if bottoms.iter().all(|&i| i == ahead) {
                        break None; // the same block, other states or start rows
                    }
                    for lq in (0..W).filter(|&lq| bottoms[lq] > ahead) {
                        let Ok(Some((l, i, rt))) = s[lq] else {
                            unreachable!("planned")
                        };
                        let mut alone = lane(&h, lq);
                        francis_sweep(&mut alone, l, i, rt);
                        put_lane(&mut h, lq, &alone);
                        s[lq] =
                            qs[lq].next(&mut LaneAt { h: &mut h, q: lq }, &mut [], &mut outs[lq]);
                    }
                    caught_up += 1;
                };
                match step {
                    Some(st) => {
                        q = qs[0];
                        st
                    }
                    None => return split_planned(h, hs, qs, outs, s),
                }
            }
        };
        let mut carry = Some(start_vector_lanes(&h, m, rt));
        let mut k = m;
        while k < i {
            let vin = carry.unwrap_or_else(|| column_vector(&h, k, i));
            match chase_step(&mut h, l, m, k, i, vin) {
                Step::Next(v) => carry = Some(v),
                Step::Last => carry = None,
                Step::Mixed => break,
            }
            k += 1;
        }
        if k < i {
            // The lanes' reflectors differ in kind at step k: the rest of this sweep
            // lane by lane, then on together.
            let vin = carry.unwrap_or_else(|| column_vector(&h, k, i));
            for lq in 0..W {
                let mut alone = lane(&h, lq);
                let mut c = Some(vin.map(|x| x.0[lq]));
                for kk in k..i {
                    let v = c.unwrap_or_else(|| column_vector(&alone, kk, i));
                    c = chase_step(&mut alone, l, m, kk, i, v).carry();
                }
                put_lane(&mut h, lq, &alone);
            }
        }
    }
}

/// Sweeps a lane of [`francis_qr_lanes`] may do alone to catch up with the others.
pub(super) const CATCH_UP: usize = 3;

/// The shifts of a planned sweep (zeros for none).
#[inline(always)]
pub(super) fn plan_shifts(plan: &Result<Option<SweepPlan>>) -> [f64; 4] {
    match plan {
        Ok(Some((_, _, rt))) => *rt,
        _ => [0.0; 4],
    }
}

/// A sweep as [`Qr::next`] plans it: the block `l..=i` and the shifts
/// `[rt1r, rt1i, rt2r, rt2i]`.
pub(super) type SweepPlan = (usize, usize, [f64; 4]);

/// What [`Qr::next_lanes`] found.
pub(super) enum Lanes<const W: usize> {
    /// Every eigenvalue of every lane is found.
    Done,
    /// Every lane needs a sweep of the block `l..=i`, with these shifts lane by lane
    /// (`[rt1r, rt1i, rt2r, rt2i]`).
    Sweep(usize, usize, [F<W>; 4]),
    /// The lanes decide differently (or a rare case: a zero diagonal in the deflation
    /// test, exceptional shifts, the iteration limit); nothing was changed.
    Mixed,
}

impl Qr {
    /// [`Qr::next`] for `W` lane-interleaved matrices whose iteration states are all
    /// `self`, every test on all lanes at once. Returns [`Lanes::Mixed`] (and changes
    /// nothing) as soon as the lanes would decide differently, or in a rare case that
    /// [`Qr::next`] handles alone.
    #[inline(always)]
    fn next_lanes<const N: usize, const W: usize>(
        &mut self,
        h: &mut [[F<W>; N]; N],
        outs: &mut [[Complex64; N]; W],
    ) -> Lanes<W> {
        const KEXSH: usize = 10;
        let lo = self.lo;
        let every = all_lanes(W);
        loop {
            if self.done {
                return Lanes::Done;
            }
            let i = self.i;
            let mut k = i;
            while k > self.l {
                match negligible_lanes(h, k, self.smlnum) {
                    Some(0) => k -= 1,
                    Some(x) if x == every => break,
                    _ => return Lanes::Mixed,
                }
            }
            let l = k;
            let next_kdefl = self.kdefl + 1;
            if l + 1 < i && (self.its > self.itmax || next_kdefl.is_multiple_of(KEXSH)) {
                return Lanes::Mixed; // the error, or exceptional shifts: lane by lane
            }
            self.l = l;
            if l > lo {
                h[l][l - 1] = F([0.0; W]);
            }
            if l + 1 >= i {
                // One or two eigenvalues have converged in every lane.
                for (q, out) in outs.iter_mut().enumerate() {
                    write_converged(&LaneAt { h: &mut *h, q }, l, i, out);
                }
                if self.deflated(l) {
                    return Lanes::Done;
                }
                continue;
            }
            self.kdefl = next_kdefl;
            let rt = francis_shifts_lanes(h[i - 1][i - 1], h[i - 1][i], h[i][i - 1], h[i][i]);
            #[cfg(test)]
            super::tests::SWEEPS.with(|c| c.set(c.get() + W));
            self.its += 1;
            return Lanes::Sweep(l, i, rt);
        }
    }
}

/// [`negligible`](super::qr::negligible) for every lane of `h` at once (without `dlahqr`'s special case of a
/// zero diagonal: `None` when a lane has it): bit `q` of the mask is lane `q`'s answer.
#[inline(always)]
pub(super) fn negligible_lanes<const N: usize, const W: usize>(
    h: &[[F<W>; N]; N],
    k: usize,
    smlnum: f64,
) -> Option<u8> {
    let hkk1 = abs_lanes(h[k][k - 1]);
    let tst = abs_lanes(h[k - 1][k - 1]) + abs_lanes(h[k][k]);
    if mask::<W>(|q| tst.0[q] == 0.0) != 0 {
        return None;
    }
    let tiny = mask::<W>(|q| hkk1.0[q] <= smlnum);
    let doubt = mask::<W>(|q| hkk1.0[q] <= ULP * tst.0[q]);
    if (tiny | doubt) == 0 {
        return Some(0); // the common case: no lane negligible, no lane in doubt
    }
    let hk1k = abs_lanes(h[k - 1][k]);
    let d = abs_lanes(h[k - 1][k - 1] - h[k][k]);
    let hkk = abs_lanes(h[k][k]);
    let at = mask::<W>(|q| {
        let ab = hkk1.0[q].max(hk1k.0[q]);
        let ba = hkk1.0[q].min(hk1k.0[q]);
        let aa = hkk.0[q].max(d.0[q]);
        let bb = hkk.0[q].min(d.0[q]);
        let s = aa + ab;
        ba * (ab / s) <= smlnum.max(ULP * (bb * (aa / s)))
    });
    Some(tiny | (doubt & at))
}

/// [`francis_shifts`](super::qr::francis_shifts) lane by lane without branches: both cases computed, the lane's
/// one selected (the same operations per lane, so the same values).
#[inline(always)]
pub(super) fn francis_shifts_lanes<const W: usize>(
    h11: F<W>,
    h12: F<W>,
    h21: F<W>,
    h22: F<W>,
) -> [F<W>; 4] {
    let s = abs_lanes(h11) + abs_lanes(h12) + abs_lanes(h21) + abs_lanes(h22);
    let (h11, h12, h21, h22) = (h11 / s, h12 / s, h21 / s, h22 / s);
    let tr = (h11 + h22) / F([2.0; W]);
    let det = (h11 - tr) * (h22 - tr) - h12 * h21;
    let rtdisc = abs_lanes(det).sqrt();
    let (r1, r2) = (tr + rtdisc, tr - rtdisc);
    let (r1s, r2s, trs, rds) = (r1 * s, r2 * s, tr * s, rtdisc * s);
    let (d1, d2) = (abs_lanes(r1 - h22), abs_lanes(r2 - h22));
    let mut rt = [F([0.0; W]); 4];
    for q in 0..W {
        let lane = if s.0[q] == 0.0 {
            [0.0; 4]
        } else if det.0[q] >= 0.0 {
            [trs.0[q], rds.0[q], trs.0[q], -rtdisc.0[q] * s.0[q]]
        } else {
            let r = if d1.0[q] <= d2.0[q] {
                r1s.0[q]
            } else {
                r2s.0[q]
            };
            [r, 0.0, r, 0.0]
        };
        for (x, v) in rt.iter_mut().zip(lane) {
            x.0[q] = v;
        }
    }
    rt
}

/// [`start_row`](super::sweep::start_row) for every lane of `h` at once: the common start row, or `None` when the
/// lanes' start rows differ (or the unscaled first column could have underflowed in a
/// lane, the rare case [`start_row`](super::sweep::start_row) decides alone).
#[inline(always)]
pub(super) fn start_row_lanes<const N: usize, const W: usize>(
    h: &[[F<W>; N]; N],
    l: usize,
    i: usize,
    rt: [F<W>; 4],
) -> Option<usize> {
    let [rt1r, rt1i, rt2r, rt2i] = rt;
    let mut m = i - 2;
    while m > l {
        let (hmm, h21, h11) = (h[m][m], h[m + 1][m], h[m + 1][m + 1]);
        let v0 = h21 * h[m][m + 1] + (hmm - rt1r) * (hmm - rt2r) - rt1i * rt2i;
        let v1 = h21 * (hmm + h11 - rt1r - rt2r);
        let v2 = h21 * h[m + 2][m + 1];
        let tiny = 2f64.powi(-600);
        if mask::<W>(|q| v0.0[q].abs().max(v1.0[q].abs()).max(v2.0[q].abs()) < tiny) != 0 {
            return None;
        }
        let h00 = abs_lanes(h[m][m - 1]) * (abs_lanes(v1) + abs_lanes(v2));
        let ulp_v0 = F(abs_lanes(v0).0.map(|x| ULP * x));
        let h01 = ulp_v0 * (abs_lanes(h[m - 1][m - 1]) + abs_lanes(hmm) + abs_lanes(h11));
        match mask::<W>(|q| h00.0[q] <= h01.0[q]) {
            0 => m -= 1,
            x if x == all_lanes(W) => break,
            _ => return None,
        }
    }
    Some(m)
}

/// [`start_vector`](super::sweep::start_vector) for every lane of `h` at once: the first reflector's input.
#[inline(always)]
pub(super) fn start_vector_lanes<const N: usize, const W: usize>(
    h: &[[F<W>; N]; N],
    m: usize,
    rt: [F<W>; 4],
) -> [F<W>; 3] {
    let [rt1r, rt1i, rt2r, rt2i] = rt;
    let h21s = h[m + 1][m];
    let s = abs_lanes(h[m][m] - rt2r) + abs_lanes(rt2i) + abs_lanes(h21s);
    let h21s = h21s / s;
    let v0 = h21s * h[m][m + 1] + (h[m][m] - rt1r) * ((h[m][m] - rt2r) / s) - rt1i * (rt2i / s);
    let v1 = h21s * (h[m][m] + h[m + 1][m + 1] - rt1r - rt2r);
    let v2 = h21s * h[m + 2][m + 1];
    let s = abs_lanes(v0) + abs_lanes(v1) + abs_lanes(v2);
    [v0 / s, v1 / s, v2 / s]
}

// -- regrouping: a group whose lanes need different sweeps ------------------------------
/// Split a group whose lanes have planned (and counted) their next sweeps: each lane does
/// its sweep alone, then [`split_group`].
#[inline(always)]
pub(super) fn split_planned<const N: usize, const W: usize>(
    h: [[F<W>; N]; N],
    hs: &mut [[[f64; N]; N]; W],
    qs: [Qr; W],
    outs: &mut [[Complex64; N]; W],
    plans: [Result<Option<SweepPlan>>; W],
) -> [Result<()>; W]
where
    F<W>: Regroup<N, W>,
{
    let mut rs: [Result<()>; W] = std::array::from_fn(|_| Ok(()));
    for (lq, (plan, hq)) in plans.into_iter().zip(hs.iter_mut()).enumerate() {
        *hq = lane(&h, lq);
        match plan {
            Ok(Some((l, i, rt))) => francis_sweep(hq, l, i, rt),
            Ok(None) => {}
            Err(e) => rs[lq] = Err(e),
        }
    }
    split_group(hs, qs, outs, rs)
}

/// The rest of [`francis_qr_lanes`] once its `W` lanes need different sweeps: each half
/// of the group goes on in lockstep when its lanes agree, else splits further; a pair
/// that disagrees goes on as its two matrices with their sweeps interleaved
/// ([`pair_loop`]). One impl per width, so that nothing is recursive and everything
/// inlines into the caller (and its target features).
pub(super) trait Regroup<const N: usize, const W: usize> {
    /// `hs`: the lanes' matrices; `qs`, `rs`: their iteration states and results so far.
    fn regroup(
        hs: &mut [[[f64; N]; N]; W],
        qs: [Qr; W],
        outs: &mut [[Complex64; N]; W],
        rs: [Result<()>; W],
    ) -> [Result<()>; W];
}

/// A lockstep group of `W` splits: [`Regroup::regroup`] (counted in tests).
#[inline(always)]
pub(super) fn split_group<const N: usize, const W: usize>(
    hs: &mut [[[f64; N]; N]; W],
    qs: [Qr; W],
    outs: &mut [[Complex64; N]; W],
    rs: [Result<()>; W],
) -> [Result<()>; W]
where
    F<W>: Regroup<N, W>,
{
    #[cfg(test)]
    super::tests::SPLITS.with(|c| {
        let mut v = c.get();
        v[W.min(4)] += 1;
        c.set(v);
    });
    <F<W> as Regroup<N, W>>::regroup(hs, qs, outs, rs)
}

/// Do these lanes agree (the same iteration state, no error), so that they can go on
/// in lockstep?
#[inline(always)]
pub(super) fn agree(qs: &[Qr], rs: &[&Result<()>]) -> bool {
    qs.iter().all(|q| *q == qs[0]) && rs.iter().all(|r| r.is_ok())
}

impl<const N: usize> Regroup<N, 2> for F<2> {
    #[inline(always)]
    fn regroup(
        hs: &mut [[[f64; N]; N]; 2],
        qs: [Qr; 2],
        outs: &mut [[Complex64; N]; 2],
        rs: [Result<()>; 2],
    ) -> [Result<()>; 2] {
        let [ha, hb] = hs;
        let [oa, ob] = outs;
        let [ra, rb] = rs;
        let (ra, rb) = pair_loop(ha, hb, qs[0], qs[1], oa, ob, ra, rb);
        [ra, rb]
    }
}

impl<const N: usize> Regroup<N, 4> for F<4> {
    #[inline(always)]
    fn regroup(
        hs: &mut [[[f64; N]; N]; 4],
        qs: [Qr; 4],
        outs: &mut [[Complex64; N]; 4],
        rs: [Result<()>; 4],
    ) -> [Result<()>; 4] {
        let [h0, h1, h2, h3] = hs;
        let [o0, o1, o2, o3] = outs;
        let [r0, r1, r2, r3] = rs;
        let (r0, r1) = regroup_pair(h0, h1, qs[0], qs[1], o0, o1, r0, r1);
        let (r2, r3) = regroup_pair(h2, h3, qs[2], qs[3], o2, o3, r2, r3);
        [r0, r1, r2, r3]
    }
}

/// One pair of a quad after the split: in lockstep again when its two lanes agree, else
/// [`pair_loop`].
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub(super) fn regroup_pair<const N: usize>(
    ha: &mut [[f64; N]; N],
    hb: &mut [[f64; N]; N],
    qa: Qr,
    qb: Qr,
    oa: &mut [Complex64; N],
    ob: &mut [Complex64; N],
    ra: Result<()>,
    rb: Result<()>,
) -> (Result<()>, Result<()>) {
    if agree(&[qa, qb], &[&ra, &rb]) {
        let h = merge([&*ha, &*hb]);
        let mut os = [*oa, *ob];
        let [ra, rb] = francis_qr_lanes(h, qa, &mut [*ha, *hb], &mut os);
        [*oa, *ob] = os;
        (ra, rb)
    } else {
        pair_loop(ha, hb, qa, qb, oa, ob, ra, rb)
    }
}

/// Two matrices after their lockstep group split ([`Regroup`]): their sweeps
/// interleaved step by step ([`francis_sweep_pair`]) while both need one, then alone.
/// `ra`, `rb` are the results so far (an `Err` stops that matrix).
#[allow(clippy::too_many_arguments)]
pub(super) fn pair_loop<const N: usize>(
    ha: &mut [[f64; N]; N],
    hb: &mut [[f64; N]; N],
    mut qa: Qr,
    mut qb: Qr,
    outa: &mut [Complex64; N],
    outb: &mut [Complex64; N],
    mut ra: Result<()>,
    mut rb: Result<()>,
) -> (Result<()>, Result<()>) {
    loop {
        let sa = if ra.is_ok() {
            qa.next(ha, &mut [], outa).unwrap_or_else(|e| {
                ra = Err(e);
                None
            })
        } else {
            None
        };
        let sb = if rb.is_ok() {
            qb.next(hb, &mut [], outb).unwrap_or_else(|e| {
                rb = Err(e);
                None
            })
        } else {
            None
        };
        match (sa, sb) {
            (Some(a), Some(b)) => francis_sweep_pair(ha, a, hb, b),
            (Some((l, i, rt)), None) => francis_sweep(ha, l, i, rt),
            (None, Some((l, i, rt))) => francis_sweep(hb, l, i, rt),
            (None, None) => return (ra, rb),
        }
    }
}

/// [`francis_sweep`] on two independent matrices, `a = (l, i, shifts)` on `ha` and `b` on
/// `hb`, their bulge-chase steps alternating: each matrix sees exactly the operations of
/// its own [`francis_sweep`], but the two step-to-step dependency chains (square root,
/// divisions, the 4x3 block) are independent and overlap in the out-of-order core.
#[inline(always)]
pub(super) fn francis_sweep_pair<const N: usize>(
    ha: &mut [[f64; N]; N],
    a: (usize, usize, [f64; 4]),
    hb: &mut [[f64; N]; N],
    b: (usize, usize, [f64; 4]),
) {
    let (la, ia, rta) = a;
    let (lb, ib, rtb) = b;
    let ma = start_row(ha, la, ia, rta);
    let mb = start_row(hb, lb, ib, rtb);
    let mut ca = Some(start_vector(ha, ma, rta));
    let mut cb = Some(start_vector(hb, mb, rtb));
    let (mut ka, mut kb) = (ma, mb);
    while ka < ia && kb < ib {
        let va = ca.unwrap_or_else(|| column_vector(ha, ka, ia));
        let vb = cb.unwrap_or_else(|| column_vector(hb, kb, ib));
        ca = chase_step(ha, la, ma, ka, ia, va).carry();
        cb = chase_step(hb, lb, mb, kb, ib, vb).carry();
        ka += 1;
        kb += 1;
    }
    for k in ka..ia {
        let va = ca.unwrap_or_else(|| column_vector(ha, k, ia));
        ca = chase_step(ha, la, ma, k, ia, va).carry();
    }
    for k in kb..ib {
        let vb = cb.unwrap_or_else(|| column_vector(hb, k, ib));
        cb = chase_step(hb, lb, mb, k, ib, vb).carry();
    }
}
