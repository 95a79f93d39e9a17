//! What a lockstep group does once its lanes need different sweeps: each half of the
//! group goes on in lockstep when its lanes agree, else splits further (a quad into two
//! pairs, a pair into its two matrices); two lone matrices have their sweeps interleaved
//! step by step ([`pair_loop`], [`francis_sweep_pair`]), two independent dependency
//! chains that overlap in the out-of-order core. One [`Regroup`] impl per width, so that
//! nothing is recursive and everything inlines into the caller (and its target
//! features).

use super::lanes::{lane, merge, F};
use super::lockstep::{francis_qr_lanes, SweepPlan};
use super::qr::Qr;
use super::sweep::{chase_step, column_vector, francis_sweep, start_row, start_vector};
use crate::error::Result;
use num_complex::Complex64;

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
