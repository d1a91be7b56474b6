//! Numbers that carry one trial ([`f64`]) or [`LANES`] independent trials side by side
//! ([`F64x4`]), so that one generic implementation of the equations of motion
//! ([`crate::dynamics`]) serves the scalar simulator and the batched one
//! ([`crate::lane_trials`]). Every operation is the same IEEE operation in every lane, so a lane
//! computes exactly what the scalar path computes for its trial.

use std::ops::{Add, AddAssign, BitAnd, Div, Mul, MulAssign, Neg, Sub, SubAssign};

/// Trials per batch: the lanes of [`F64x4`].
pub const LANES: usize = 4;

/// Four f64 lanes. Each operation is written lane by lane for the compiler to vectorize:
/// into one AVX instruction in code compiled for AVX2 (chosen at run time,
/// [`crate::lane_trials`]), into two SSE2 ones otherwise, into wasm's simd128 where enabled. (The
/// `wide` crate fixes its instruction set when compiled, so a portable binary would never
/// use AVX.) A mask lane is all ones (true) or all zeros (false).
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(C, align(32))]
pub struct F64x4([f64; LANES]);

macro_rules! lanewise {
    ($trait:ident, $method:ident, $op:tt) => {
        impl $trait for F64x4 {
            type Output = F64x4;
            #[inline(always)]
            fn $method(self, rhs: F64x4) -> F64x4 {
                let (a, b) = (self.0, rhs.0);
                F64x4([a[0] $op b[0], a[1] $op b[1], a[2] $op b[2], a[3] $op b[3]])
            }
        }
    };
}
lanewise!(Add, add, +);
lanewise!(Sub, sub, -);
lanewise!(Mul, mul, *);
lanewise!(Div, div, /);

macro_rules! lanewise_assign {
    ($trait:ident, $method:ident, $op:tt) => {
        impl $trait for F64x4 {
            #[inline(always)]
            fn $method(&mut self, rhs: F64x4) {
                *self = *self $op rhs;
            }
        }
    };
}
lanewise_assign!(AddAssign, add_assign, +);
lanewise_assign!(SubAssign, sub_assign, -);
lanewise_assign!(MulAssign, mul_assign, *);

impl Neg for F64x4 {
    type Output = F64x4;
    #[inline(always)]
    fn neg(self) -> F64x4 {
        F64x4(self.0.map(|v| -v))
    }
}

impl BitAnd for F64x4 {
    type Output = F64x4;
    /// Both masks.
    #[inline(always)]
    fn bitand(self, rhs: F64x4) -> F64x4 {
        let (a, b) = (self.0, rhs.0);
        F64x4([0, 1, 2, 3].map(|i| f64::from_bits(a[i].to_bits() & b[i].to_bits())))
    }
}

impl F64x4 {
    #[inline(always)]
    pub fn new(lanes: [f64; LANES]) -> Self {
        F64x4(lanes)
    }
    #[inline(always)]
    pub fn splat(v: f64) -> Self {
        F64x4([v; LANES])
    }
    #[inline(always)]
    pub fn to_array(self) -> [f64; LANES] {
        self.0
    }
    #[inline(always)]
    fn mask(m: [bool; LANES]) -> Self {
        F64x4(m.map(|b| f64::from_bits(if b { u64::MAX } else { 0 })))
    }
    #[inline(always)]
    fn compare(self, rhs: Self, f: impl Fn(f64, f64) -> bool) -> Self {
        let (a, b) = (self.0, rhs.0);
        Self::mask([f(a[0], b[0]), f(a[1], b[1]), f(a[2], b[2]), f(a[3], b[3])])
    }
    #[inline(always)]
    pub fn simd_lt(self, rhs: Self) -> Self {
        self.compare(rhs, |a, b| a < b)
    }
    #[inline(always)]
    pub fn simd_gt(self, rhs: Self) -> Self {
        self.compare(rhs, |a, b| a > b)
    }
    #[inline(always)]
    pub fn simd_le(self, rhs: Self) -> Self {
        self.compare(rhs, |a, b| a <= b)
    }
    #[inline(always)]
    pub fn simd_ge(self, rhs: Self) -> Self {
        self.compare(rhs, |a, b| a >= b)
    }
    #[inline(always)]
    pub fn simd_eq(self, rhs: Self) -> Self {
        self.compare(rhs, |a, b| a == b)
    }
    /// `if_true` where this mask holds, else `if_false`.
    #[inline(always)]
    pub fn select(self, if_true: Self, if_false: Self) -> Self {
        let m = self.0.map(f64::to_bits);
        let (t, f) = (if_true.0.map(f64::to_bits), if_false.0.map(f64::to_bits));
        F64x4([0, 1, 2, 3].map(|i| f64::from_bits((m[i] & t[i]) | (!m[i] & f[i]))))
    }
    /// Every lane of this mask holds.
    #[inline(always)]
    pub fn all(self) -> bool {
        self.0.iter().all(|v| v.to_bits() != 0)
    }
}

/// A number of one trial, or of several trials lane by lane.
pub trait Real:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + AddAssign
    + SubAssign
    + MulAssign
{
    /// A comparison's outcome, lane by lane.
    type Mask: Copy;
    /// `v` in every lane.
    fn splat(v: f64) -> Self;
    /// The larger of the two, as [`f64::max`] gives it when `other` is not NaN.
    fn max(self, other: Self) -> Self;
    fn abs(self) -> Self;
    fn lt(self, other: Self) -> Self::Mask;
    fn gt(self, other: Self) -> Self::Mask;
    fn equals(self, other: Self) -> Self::Mask;
    /// `if_true` where `mask` holds, else `if_false`.
    fn select(mask: Self::Mask, if_true: Self, if_false: Self) -> Self;
    /// `f` applied lane by lane.
    fn map(self, f: impl Fn(f64) -> f64) -> Self;
    /// (sin x, cos x) as `libm::sincos` gives them, lane by lane.
    fn sin_cos(self) -> (Self, Self);
    /// [`Real::sin_cos`] of four numbers, with the same bits as four calls.
    fn sin_cos_of_four(x: [Self; 4]) -> [(Self, Self); 4];
}

impl Real for f64 {
    type Mask = bool;
    #[inline(always)]
    fn splat(v: f64) -> Self {
        v
    }
    #[inline(always)]
    fn max(self, other: Self) -> Self {
        f64::max(self, other)
    }
    #[inline(always)]
    fn abs(self) -> Self {
        f64::abs(self)
    }
    #[inline(always)]
    fn lt(self, other: Self) -> bool {
        self < other
    }
    #[inline(always)]
    fn gt(self, other: Self) -> bool {
        self > other
    }
    #[inline(always)]
    fn equals(self, other: Self) -> bool {
        self == other
    }
    #[inline(always)]
    fn select(mask: bool, if_true: Self, if_false: Self) -> Self {
        if mask {
            if_true
        } else {
            if_false
        }
    }
    #[inline(always)]
    fn map(self, f: impl Fn(f64) -> f64) -> Self {
        f(self)
    }
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        libm::sincos(self)
    }
    /// In wasm (simd128) one [`F64x4`] evaluation, which made a step 10 % faster in
    /// Chromium; elsewhere four libm calls, 15 % faster than the F64x4 in SSE2 code. The
    /// same bits either way.
    #[inline(always)]
    fn sin_cos_of_four(x: [Self; 4]) -> [(Self, Self); 4] {
        if cfg!(target_arch = "wasm32") {
            let (s, c) = Real::sin_cos(F64x4::new(x));
            let (s, c) = (s.to_array(), c.to_array());
            [(s[0], c[0]), (s[1], c[1]), (s[2], c[2]), (s[3], c[3])]
        } else {
            x.map(libm::sincos)
        }
    }
}

impl Real for F64x4 {
    type Mask = F64x4;
    #[inline(always)]
    fn splat(v: f64) -> Self {
        F64x4::splat(v)
    }
    /// Lane by lane `if a > b { a } else { b }`: `other` where `self` is NaN, as
    /// [`f64::max`] gives it (callers pass no NaN as `other`).
    #[inline(always)]
    fn max(self, other: Self) -> Self {
        let (a, b) = (self.0, other.0);
        F64x4([0, 1, 2, 3].map(|i| if a[i] > b[i] { a[i] } else { b[i] }))
    }
    #[inline(always)]
    fn abs(self) -> Self {
        F64x4(self.0.map(f64::abs))
    }
    #[inline(always)]
    fn lt(self, other: Self) -> F64x4 {
        self.simd_lt(other)
    }
    #[inline(always)]
    fn gt(self, other: Self) -> F64x4 {
        self.simd_gt(other)
    }
    #[inline(always)]
    fn equals(self, other: Self) -> F64x4 {
        self.simd_eq(other)
    }
    #[inline(always)]
    fn select(mask: F64x4, if_true: Self, if_false: Self) -> Self {
        mask.select(if_true, if_false)
    }
    #[inline(always)]
    fn map(self, f: impl Fn(f64) -> f64) -> Self {
        F64x4::new(self.to_array().map(f))
    }
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        let a = self.abs();
        let in_kernel = a.simd_ge(F64x4::splat(KERNEL_LOW)) & a.simd_le(F64x4::splat(KERNEL_HIGH));
        let (mut s, mut c) = (kernel_sin(self), kernel_cos(self));
        if !in_kernel.all() {
            let (x, inside) = (self.to_array(), in_kernel.to_array());
            for i in 0..LANES {
                if inside[i].to_bits() == 0 {
                    (s.0[i], c.0[i]) = libm::sincos(x[i]);
                }
            }
        }
        (s, c)
    }
    #[inline(always)]
    fn sin_cos_of_four(x: [Self; 4]) -> [(Self, Self); 4] {
        // Written out: `array::map` may stay out of line, outside the AVX2 code.
        [
            x[0].sin_cos(),
            x[1].sin_cos(),
            x[2].sin_cos(),
            x[3].sin_cos(),
        ]
    }
}

// `libm::sincos` (FreeBSD msun's s_sincos.c) evaluates |x| in [KERNEL_LOW, KERNEL_HIGH]
// (2⁻²⁷·√2 to π/4, by the high word of x) by the kernels __kernel_sin and __kernel_cos of
// k_sin.c and k_cos.c with no reduction. Below are those kernels, lanes at once, with the
// same coefficients (Sun Microsystems' fdlibm, as bit patterns) and the same operations in the same order,
// so they round exactly as libm does; other arguments go to libm lane by lane.
const KERNEL_LOW: f64 = f64::from_bits(0x3e46_a09e_0000_0000);
const KERNEL_HIGH: f64 = f64::from_bits(0x3fe9_21fb_ffff_ffff);
const S1: f64 = f64::from_bits(0xbfc5_5555_5555_5549);
const S2: f64 = f64::from_bits(0x3f81_1111_1110_f8a6);
const S3: f64 = f64::from_bits(0xbf2a_01a0_19c1_61d5);
const S4: f64 = f64::from_bits(0x3ec7_1de3_57b1_fe7d);
const S5: f64 = f64::from_bits(0xbe5a_e5e6_8a2b_9ceb);
const S6: f64 = f64::from_bits(0x3de5_d93a_5acf_d57c);
const C1: f64 = f64::from_bits(0x3fa5_5555_5555_554c);
const C2: f64 = f64::from_bits(0xbf56_c16c_16c1_5177);
const C3: f64 = f64::from_bits(0x3efa_01a0_19cb_1590);
const C4: f64 = f64::from_bits(0xbe92_7e4f_809c_52ad);
const C5: f64 = f64::from_bits(0x3e21_ee9e_bdb4_b1c4);
const C6: f64 = f64::from_bits(0xbda8_fae9_be88_38d4);

/// __kernel_sin(x, 0, 0): sin x for |x| ≤ π/4.
#[inline(always)]
fn kernel_sin(x: F64x4) -> F64x4 {
    let s = F64x4::splat;
    let z = x * x;
    let w = z * z;
    let r = s(S2) + z * (s(S3) + z * s(S4)) + z * w * (s(S5) + z * s(S6));
    let v = z * x;
    x + v * (s(S1) + z * r)
}

/// __kernel_cos(x, 0): cos x for |x| ≤ π/4.
#[inline(always)]
fn kernel_cos(x: F64x4) -> F64x4 {
    let s = F64x4::splat;
    let z = x * x;
    let w = z * z;
    let r = z * (s(C1) + z * (s(C2) + z * s(C3))) + w * w * (s(C4) + z * (s(C5) + z * s(C6)));
    let hz = s(0.5) * z;
    let w = s(1.0) - hz;
    w + (((s(1.0) - w) - hz) + (z * r - x * s(0.0)))
}

/// Lane `i` of a mask as a bool.
#[inline(always)]
pub fn mask_lane(mask: F64x4, i: usize) -> bool {
    mask.to_array()[i].to_bits() != 0
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};

    /// The lanes' sin and cos equal libm's bit for bit: inside the kernels' range, at its
    /// edges, and beyond it (where lanes fall back to libm), mixed in one vector.
    #[test]
    fn lane_sin_cos_equals_libm_bit_for_bit() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        let edges = [
            KERNEL_LOW,
            KERNEL_HIGH,
            f64::from_bits(KERNEL_LOW.to_bits() - 1),
            f64::from_bits(KERNEL_HIGH.to_bits() + 1),
            0.0,
            -0.0,
            1e-300,
            std::f64::consts::FRAC_PI_4,
            3.0,
            -1e6,
            f64::NAN,
            f64::INFINITY,
        ];
        let mut values: Vec<f64> = edges.iter().flat_map(|&e| [e, -e]).collect();
        for _ in 0..40_000 {
            values.push(rng.random_range(-0.8..0.8));
        }
        for _ in 0..4_000 {
            values.push(rng.random_range(-4.0..4.0));
        }
        for chunk in values.chunks(LANES) {
            let mut lanes = [0.5; LANES];
            lanes[..chunk.len()].copy_from_slice(chunk);
            let (s, c) = Real::sin_cos(F64x4::new(lanes));
            for i in 0..LANES {
                let (ls, lc) = libm::sincos(lanes[i]);
                let same =
                    |a: f64, b: f64| a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan());
                assert!(
                    same(s.to_array()[i], ls),
                    "sin {:x?} lane {i}: {:x} vs {:x}",
                    lanes.map(f64::to_bits),
                    s.to_array()[i].to_bits(),
                    ls.to_bits()
                );
                assert!(same(c.to_array()[i], lc), "cos {}", lanes[i]);
            }
        }
    }
}
