//! The lane type of the lockstep batch path: [`F<W>`](F), `W` independent `f64` (one per
//! matrix of a group: two in SSE2 registers, four in one 256-bit AVX2 register), the
//! [`Real`] arithmetic that the Hessenberg reduction and the bulge chase are generic
//! over, and [`MatView`], the entry access that lets the scalar decisions of the QR
//! iteration run on a plain matrix or on one lane of a group.
//!
//! Invariant: every operation of [`F`] is lane-wise and IEEE-identical to the scalar one
//! (Rust never contracts `a * b + c` into a fused multiply-add), so a lane computes
//! exactly the bits its matrix would get alone.

/// The arithmetic of the Hessenberg reduction and the bulge chase, for `f64` and for
/// [`F`] (`W` independent matrices in the `W` lanes, every operation lane by lane, so
/// each lane computes exactly what the `f64` code computes on its matrix).
pub(super) trait Real:
    Copy
    + std::ops::Add<Output = Self>
    + std::ops::Sub<Output = Self>
    + std::ops::Mul<Output = Self>
    + std::ops::Div<Output = Self>
    + std::ops::Neg<Output = Self>
    + std::ops::AddAssign
    + std::ops::SubAssign
    + std::ops::MulAssign
{
    const ZERO: Self;
    const ONE: Self;
    fn sqrt(self) -> Self;
    fn copysign(self, sign: Self) -> Self;
    /// Whether the value is zero; [`Mixed`] when the lanes disagree.
    fn is_zero(self) -> std::result::Result<bool, Mixed>;
}

/// The lanes of an [`F`] took different branches: the caller goes on lane by lane.
#[derive(Debug)]
pub(super) struct Mixed;

impl Real for f64 {
    const ZERO: Self = 0.0;
    const ONE: Self = 1.0;
    #[inline(always)]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    #[inline(always)]
    fn copysign(self, sign: Self) -> Self {
        f64::copysign(self, sign)
    }
    #[inline(always)]
    fn is_zero(self) -> std::result::Result<bool, Mixed> {
        Ok(self == 0.0)
    }
}

/// `W` independent `f64`, one per matrix of a lockstep group (`W` = 2: a pair in SSE2
/// registers; `W` = 4: a quad in AVX2 registers); every operation is lane-wise, and the
/// compiler maps it to one packed instruction, IEEE-identical lane by lane to the scalar
/// one (Rust never contracts `a * b + c` into a fused multiply-add, so enabling AVX2/FMA
/// does not change a single bit).
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C, align(32))]
pub(super) struct F<const W: usize>(pub(super) [f64; W]);

macro_rules! lanes_op {
    ($tr:ident, $f:ident, $op:tt, $tra:ident, $fa:ident) => {
        impl<const W: usize> std::ops::$tr for F<W> {
            type Output = F<W>;
            #[inline(always)]
            fn $f(self, o: F<W>) -> F<W> {
                F(std::array::from_fn(|q| self.0[q] $op o.0[q]))
            }
        }
        impl<const W: usize> std::ops::$tra for F<W> {
            #[inline(always)]
            fn $fa(&mut self, o: F<W>) {
                *self = *self $op o;
            }
        }
    };
}
lanes_op!(Add, add, +, AddAssign, add_assign);
lanes_op!(Sub, sub, -, SubAssign, sub_assign);
lanes_op!(Mul, mul, *, MulAssign, mul_assign);
lanes_op!(Div, div, /, DivAssign, div_assign);

impl<const W: usize> std::ops::Neg for F<W> {
    type Output = F<W>;
    #[inline(always)]
    fn neg(self) -> F<W> {
        F(self.0.map(|x| -x))
    }
}

impl<const W: usize> Real for F<W> {
    const ZERO: Self = F([0.0; W]);
    const ONE: Self = F([1.0; W]);
    #[inline(always)]
    fn sqrt(self) -> Self {
        F(self.0.map(f64::sqrt))
    }
    #[inline(always)]
    fn copysign(self, sign: Self) -> Self {
        F(std::array::from_fn(|q| self.0[q].copysign(sign.0[q])))
    }
    #[inline(always)]
    fn is_zero(self) -> std::result::Result<bool, Mixed> {
        let first = self.0[0] == 0.0;
        if self.0.iter().all(|&x| (x == 0.0) == first) {
            Ok(first)
        } else {
            Err(Mixed)
        }
    }
}

/// Interleave `W` matrices lane-wise.
#[inline(always)]
pub(super) fn merge<const N: usize, const W: usize>(m: [&[[f64; N]; N]; W]) -> [[F<W>; N]; N] {
    std::array::from_fn(|r| std::array::from_fn(|c| F(std::array::from_fn(|q| m[q][r][c]))))
}

/// Lane `q` of a lockstep group's matrix.
#[inline(always)]
pub(super) fn lane<const N: usize, const W: usize>(h: &[[F<W>; N]; N], q: usize) -> [[f64; N]; N] {
    std::array::from_fn(|r| std::array::from_fn(|c| h[r][c].0[q]))
}

/// Write matrix `m` into lane `q` of `h`.
#[inline(always)]
pub(super) fn put_lane<const N: usize, const W: usize>(
    h: &mut [[F<W>; N]; N],
    q: usize,
    m: &[[f64; N]; N],
) {
    for (row, src) in h.iter_mut().zip(m) {
        for (x, &v) in row.iter_mut().zip(src) {
            x.0[q] = v;
        }
    }
}

/// Entry access for the scalar parts of the QR iteration (deflation tests, shifts, start
/// row), so that they run unchanged on a plain matrix and on one lane of an [`F`]
/// matrix.
pub(super) trait MatView<const N: usize> {
    fn at(&self, r: usize, c: usize) -> f64;
    fn put(&mut self, r: usize, c: usize, x: f64);
}

impl<const N: usize> MatView<N> for [[f64; N]; N] {
    #[inline(always)]
    fn at(&self, r: usize, c: usize) -> f64 {
        self[r][c]
    }
    #[inline(always)]
    fn put(&mut self, r: usize, c: usize, x: f64) {
        self[r][c] = x;
    }
}

/// Lane `q` of a matrix of [`F`] lanes.
pub(super) struct LaneAt<'a, const N: usize, const W: usize> {
    pub(super) h: &'a mut [[F<W>; N]; N],
    pub(super) q: usize,
}

impl<const N: usize, const W: usize> MatView<N> for LaneAt<'_, N, W> {
    #[inline(always)]
    fn at(&self, r: usize, c: usize) -> f64 {
        self.h[r][c].0[self.q]
    }
    #[inline(always)]
    fn put(&mut self, r: usize, c: usize, x: f64) {
        self.h[r][c].0[self.q] = x;
    }
}

/// Lane-wise `|x|`.
#[inline(always)]
pub(super) fn abs_lanes<const W: usize>(x: F<W>) -> F<W> {
    F(x.0.map(f64::abs))
}

/// The lanes of a comparison as a bit mask (bit `q` for lane `q`).
#[inline(always)]
pub(super) fn mask<const W: usize>(f: impl Fn(usize) -> bool) -> u8 {
    (0..W).fold(0, |m, q| m | (u8::from(f(q)) << q))
}

/// The mask with every lane's bit set.
pub(super) const fn all_lanes(w: usize) -> u8 {
    ((1u16 << w) - 1) as u8
}
