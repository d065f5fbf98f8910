//! The numbers the contact law computes with: one `f64`, or four of them in one AVX2
//! register ([`avx2::F64x4`]).
//!
//! The law (`contact/model.rs`) is written once, generic over [`Real`]. Every operation of
//! the trait is an IEEE operation that gives the same bits in a vector lane as in a scalar
//! register (`+ − × ÷ sqrt`, comparisons, sign-bit operations and selects; no fused
//! multiply-add, no approximate reciprocal), so the law on four lanes is the law on each
//! lane, bit for bit. The scalar callers (the wall, the pair law of the tests and the
//! validation suite) use `f64`; the pair pass uses `F64x4` where the CPU has AVX2.

use std::ops::{Add, BitAnd, BitOr, Div, Mul, Neg, Not, Sub};

/// A number, or a group of numbers computed lane by lane.
pub trait Real:
    Copy
    + std::fmt::Debug
    + PartialEq
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    /// The result of a comparison: `bool` for one number, one flag per lane for a group.
    type Mask: Copy
        + std::fmt::Debug
        + PartialEq
        + BitAnd<Output = Self::Mask>
        + BitOr<Output = Self::Mask>
        + Not<Output = Self::Mask>;

    /// Every lane `x`.
    fn splat(x: f64) -> Self;
    fn sqrt(self) -> Self;
    /// The sign bit cleared, as [`f64::abs`].
    fn abs(self) -> Self;
    /// The magnitude of `self` with the sign bit of `sign`, as [`f64::copysign`].
    fn copysign(self, sign: Self) -> Self;
    /// `a` where the mask is set, `b` elsewhere.
    fn select(mask: Self::Mask, a: Self, b: Self) -> Self;
    /// Ordered comparisons: false where either side is NaN, as `<`, `<=`, `>`, `==` on `f64`.
    fn lt(self, other: Self) -> Self::Mask;
    fn le(self, other: Self) -> Self::Mask;
    fn gt(self, other: Self) -> Self::Mask;
    fn eq(self, other: Self) -> Self::Mask;
    /// A mask with every lane `flag`.
    fn mask(flag: bool) -> Self::Mask;
    /// Some lane of the mask is set: lets a group skip work (a division) that none of its
    /// lanes selects, without changing any lane's result.
    fn any(mask: Self::Mask) -> bool;

    /// `self` where it is greater than zero, else `+0` (NaN gives `+0`): the clamp of the
    /// normal force, written as a comparison and a select so that it is the same in every
    /// lane.
    #[inline(always)]
    fn positive_part(self) -> Self {
        Self::select(self.gt(Self::splat(0.0)), self, Self::splat(0.0))
    }
}

impl Real for f64 {
    type Mask = bool;

    #[inline(always)]
    fn splat(x: f64) -> f64 {
        x
    }
    #[inline(always)]
    fn sqrt(self) -> f64 {
        f64::sqrt(self)
    }
    #[inline(always)]
    fn abs(self) -> f64 {
        f64::abs(self)
    }
    #[inline(always)]
    fn copysign(self, sign: f64) -> f64 {
        f64::copysign(self, sign)
    }
    #[inline(always)]
    fn select(mask: bool, a: f64, b: f64) -> f64 {
        if mask {
            a
        } else {
            b
        }
    }
    #[inline(always)]
    fn lt(self, other: f64) -> bool {
        self < other
    }
    #[inline(always)]
    fn le(self, other: f64) -> bool {
        self <= other
    }
    #[inline(always)]
    fn gt(self, other: f64) -> bool {
        self > other
    }
    #[inline(always)]
    fn eq(self, other: f64) -> bool {
        self == other
    }
    #[inline(always)]
    fn mask(flag: bool) -> bool {
        flag
    }
    #[inline(always)]
    fn any(mask: bool) -> bool {
        mask
    }
}

#[cfg(target_arch = "x86_64")]
pub mod avx2 {
    //! Four `f64` lanes in one AVX2 register. Only code compiled with
    //! `#[target_feature(enable = "avx2")]`, after the CPU was checked for it, may create
    //! or use these values: their operations are AVX intrinsics, inlined into that code.

    use super::Real;
    use std::arch::x86_64::*;
    use std::ops::{Add, BitAnd, BitOr, Div, Mul, Neg, Not, Sub};

    /// For each set of kept lanes (bit `l` for lane `l`), the 32-bit halves of the four
    /// `f64` lanes in compacted order (kept lanes first); unused places repeat lane 0.
    static COMPRESS_64: [[u32; 8]; 16] = {
        let mut table = [[0u32; 8]; 16];
        let mut keep = 0;
        while keep < 16 {
            let (mut l, mut at) = (0, 0);
            while l < 4 {
                if keep >> l & 1 == 1 {
                    table[keep][2 * at] = 2 * l as u32;
                    table[keep][2 * at + 1] = 2 * l as u32 + 1;
                    at += 1;
                }
                l += 1;
            }
            while at < 4 {
                table[keep][2 * at] = 0;
                table[keep][2 * at + 1] = 1;
                at += 1;
            }
            keep += 1;
        }
        table
    };

    /// [`COMPRESS_64`] for four 32-bit lanes.
    static COMPRESS_32: [[u32; 4]; 16] = {
        let mut table = [[0u32; 4]; 16];
        let mut keep = 0;
        while keep < 16 {
            let (mut l, mut at) = (0, 0);
            while l < 4 {
                if keep >> l & 1 == 1 {
                    table[keep][at] = l as u32;
                    at += 1;
                }
                l += 1;
            }
            keep += 1;
        }
        table
    };

    /// Four lanes of `f64`.
    #[derive(Clone, Copy, Debug)]
    pub struct F64x4(pub __m256d);

    /// Four lane flags: all bits set (true) or clear (false), as AVX comparisons give them.
    #[derive(Clone, Copy, Debug)]
    pub struct Mask4(pub __m256d);

    impl PartialEq for F64x4 {
        /// Lane by lane, as `f64`'s `==`.
        fn eq(&self, other: &F64x4) -> bool {
            self.to_array() == other.to_array()
        }
    }

    impl PartialEq for Mask4 {
        fn eq(&self, other: &Mask4) -> bool {
            self.bits() == other.bits()
        }
    }

    impl F64x4 {
        /// The lanes `[a0, a1, a2, a3]`.
        #[inline(always)]
        pub fn from_array(a: [f64; 4]) -> F64x4 {
            // SAFETY: only called where AVX2 is enabled (module doc).
            F64x4(unsafe { _mm256_setr_pd(a[0], a[1], a[2], a[3]) })
        }

        /// The lanes of `x` and of `y` of four differences `a[l] − b[l]` of `(x, y)` pairs,
        /// each subtracted as a pair (the same bits as two scalar subtractions) and read
        /// straight from where the pairs are stored.
        #[inline(always)]
        pub fn pair_differences(a: [&[f64; 2]; 4], b: [&[f64; 2]; 4]) -> (F64x4, F64x4) {
            // SAFETY: reads the pairs `a[l]`, `b[l]`; AVX2 is enabled (module doc).
            unsafe {
                let d0 = _mm_sub_pd(_mm_loadu_pd(a[0].as_ptr()), _mm_loadu_pd(b[0].as_ptr()));
                let d1 = _mm_sub_pd(_mm_loadu_pd(a[1].as_ptr()), _mm_loadu_pd(b[1].as_ptr()));
                let d2 = _mm_sub_pd(_mm_loadu_pd(a[2].as_ptr()), _mm_loadu_pd(b[2].as_ptr()));
                let d3 = _mm_sub_pd(_mm_loadu_pd(a[3].as_ptr()), _mm_loadu_pd(b[3].as_ptr()));
                // [x0 y0 | x2 y2] and [x1 y1 | x3 y3]
                let even = _mm256_set_m128d(d2, d0);
                let odd = _mm256_set_m128d(d3, d1);
                (
                    F64x4(_mm256_unpacklo_pd(even, odd)),
                    F64x4(_mm256_unpackhi_pd(even, odd)),
                )
            }
        }

        /// The lanes of `x` and `y` as four `(x, y)` pairs.
        #[inline(always)]
        pub fn to_pairs(x: F64x4, y: F64x4) -> [[f64; 2]; 4] {
            let mut out = [[0.0; 2]; 4];
            // SAFETY: writes the eight numbers of `out`; AVX2 is enabled (module doc).
            unsafe {
                // [x0 y0 | x2 y2] and [x1 y1 | x3 y3]
                let even = _mm256_unpacklo_pd(x.0, y.0);
                let odd = _mm256_unpackhi_pd(x.0, y.0);
                let p = out.as_mut_ptr().cast::<f64>();
                _mm256_storeu_pd(p, _mm256_permute2f128_pd::<0x20>(even, odd));
                _mm256_storeu_pd(p.add(4), _mm256_permute2f128_pd::<0x31>(even, odd));
            }
            out
        }

        /// The lanes whose bit is set in `keep`, moved to the front in lane order (the
        /// others follow in no stated order): the compaction of a lane list.
        #[inline(always)]
        pub fn compress(self, keep: u32) -> F64x4 {
            // SAFETY: AVX2 is enabled (module doc).
            unsafe {
                let order = _mm256_loadu_si256(COMPRESS_64[(keep & 0xf) as usize].as_ptr().cast());
                F64x4(_mm256_castps_pd(_mm256_permutevar8x32_ps(
                    _mm256_castpd_ps(self.0),
                    order,
                )))
            }
        }

        /// [`F64x4::compress`] for four `u32`.
        #[inline(always)]
        pub fn compress_u32(v: [u32; 4], keep: u32) -> [u32; 4] {
            let mut out = [0u32; 4];
            // SAFETY: reads `v`, writes `out`; AVX2 is enabled (module doc).
            unsafe {
                let order = _mm_loadu_si128(COMPRESS_32[(keep & 0xf) as usize].as_ptr().cast());
                let moved = _mm_permutevar_ps(_mm_loadu_ps(v.as_ptr().cast()), order);
                _mm_storeu_ps(out.as_mut_ptr().cast(), moved);
            }
            out
        }

        /// Four consecutive numbers.
        #[inline(always)]
        pub fn load(a: &[f64; 4]) -> F64x4 {
            // SAFETY: reads the four numbers of `a`; AVX2 is enabled (module doc).
            F64x4(unsafe { _mm256_loadu_pd(a.as_ptr()) })
        }

        #[inline(always)]
        pub fn to_array(self) -> [f64; 4] {
            let mut out = [0.0; 4];
            // SAFETY: writes the four numbers of `out`; AVX2 is enabled (module doc).
            unsafe { _mm256_storeu_pd(out.as_mut_ptr(), self.0) };
            out
        }

        /// Lane-wise `max(self, other)` where `self` may be NaN and `other` is not: a NaN
        /// lane of `self` keeps `other`, as [`f64::max`] does.
        #[inline(always)]
        pub fn max_ignoring_nan(self, other: F64x4) -> F64x4 {
            // `vmaxpd a, b` gives `b` where either is NaN.
            // SAFETY: AVX2 is enabled (module doc).
            F64x4(unsafe { _mm256_max_pd(self.0, other.0) })
        }
    }

    impl Mask4 {
        /// One bit per lane, lane 0 in bit 0.
        #[inline(always)]
        pub fn bits(self) -> u32 {
            // SAFETY: AVX2 is enabled (module doc).
            unsafe { _mm256_movemask_pd(self.0) as u32 }
        }

        /// The mask whose lane `l` is bit `l` of `bits`.
        #[inline(always)]
        pub fn from_bits(bits: u32) -> Mask4 {
            /// The 16 masks of four lanes, lane `l` set where bit `l` of the index is.
            static MASKS: [[i64; 4]; 16] = {
                let mut table = [[0i64; 4]; 16];
                let mut bits = 0;
                while bits < 16 {
                    let mut l = 0;
                    while l < 4 {
                        table[bits][l] = if bits >> l & 1 == 1 { -1 } else { 0 };
                        l += 1;
                    }
                    bits += 1;
                }
                table
            };
            let lanes = &MASKS[(bits & 0xf) as usize];
            // SAFETY: reads the four lanes of one table row; AVX2 is enabled (module doc).
            Mask4(unsafe { _mm256_loadu_pd(lanes.as_ptr().cast::<f64>()) })
        }
    }

    macro_rules! lane_op {
        ($trait:ident, $method:ident, $intrinsic:ident) => {
            impl $trait for F64x4 {
                type Output = F64x4;
                #[inline(always)]
                fn $method(self, other: F64x4) -> F64x4 {
                    // SAFETY: AVX2 is enabled (module doc).
                    F64x4(unsafe { $intrinsic(self.0, other.0) })
                }
            }
        };
    }
    lane_op!(Add, add, _mm256_add_pd);
    lane_op!(Sub, sub, _mm256_sub_pd);
    lane_op!(Mul, mul, _mm256_mul_pd);
    lane_op!(Div, div, _mm256_div_pd);

    impl Neg for F64x4 {
        type Output = F64x4;
        #[inline(always)]
        fn neg(self) -> F64x4 {
            // The sign bit flipped, as `-x` on an `f64`.
            // SAFETY: AVX2 is enabled (module doc).
            F64x4(unsafe { _mm256_xor_pd(self.0, _mm256_set1_pd(-0.0)) })
        }
    }

    impl BitAnd for Mask4 {
        type Output = Mask4;
        #[inline(always)]
        fn bitand(self, other: Mask4) -> Mask4 {
            // SAFETY: AVX2 is enabled (module doc).
            Mask4(unsafe { _mm256_and_pd(self.0, other.0) })
        }
    }

    impl BitOr for Mask4 {
        type Output = Mask4;
        #[inline(always)]
        fn bitor(self, other: Mask4) -> Mask4 {
            // SAFETY: AVX2 is enabled (module doc).
            Mask4(unsafe { _mm256_or_pd(self.0, other.0) })
        }
    }

    impl Not for Mask4 {
        type Output = Mask4;
        #[inline(always)]
        fn not(self) -> Mask4 {
            // SAFETY: AVX2 is enabled (module doc).
            Mask4(unsafe { _mm256_xor_pd(self.0, _mm256_castsi256_pd(_mm256_set1_epi64x(-1))) })
        }
    }

    impl Real for F64x4 {
        type Mask = Mask4;

        #[inline(always)]
        fn splat(x: f64) -> F64x4 {
            // SAFETY: AVX2 is enabled (module doc).
            F64x4(unsafe { _mm256_set1_pd(x) })
        }
        #[inline(always)]
        fn sqrt(self) -> F64x4 {
            // SAFETY: AVX2 is enabled (module doc).
            F64x4(unsafe { _mm256_sqrt_pd(self.0) })
        }
        #[inline(always)]
        fn abs(self) -> F64x4 {
            // SAFETY: AVX2 is enabled (module doc).
            F64x4(unsafe { _mm256_andnot_pd(_mm256_set1_pd(-0.0), self.0) })
        }
        #[inline(always)]
        fn copysign(self, sign: F64x4) -> F64x4 {
            // SAFETY: AVX2 is enabled (module doc).
            F64x4(unsafe {
                let bit = _mm256_set1_pd(-0.0);
                _mm256_or_pd(_mm256_andnot_pd(bit, self.0), _mm256_and_pd(bit, sign.0))
            })
        }
        #[inline(always)]
        fn select(mask: Mask4, a: F64x4, b: F64x4) -> F64x4 {
            // SAFETY: AVX2 is enabled (module doc).
            F64x4(unsafe { _mm256_blendv_pd(b.0, a.0, mask.0) })
        }
        #[inline(always)]
        fn lt(self, other: F64x4) -> Mask4 {
            // SAFETY: AVX2 is enabled (module doc).
            Mask4(unsafe { _mm256_cmp_pd::<_CMP_LT_OQ>(self.0, other.0) })
        }
        #[inline(always)]
        fn le(self, other: F64x4) -> Mask4 {
            // SAFETY: AVX2 is enabled (module doc).
            Mask4(unsafe { _mm256_cmp_pd::<_CMP_LE_OQ>(self.0, other.0) })
        }
        #[inline(always)]
        fn gt(self, other: F64x4) -> Mask4 {
            // SAFETY: AVX2 is enabled (module doc).
            Mask4(unsafe { _mm256_cmp_pd::<_CMP_GT_OQ>(self.0, other.0) })
        }
        #[inline(always)]
        fn eq(self, other: F64x4) -> Mask4 {
            // SAFETY: AVX2 is enabled (module doc).
            Mask4(unsafe { _mm256_cmp_pd::<_CMP_EQ_OQ>(self.0, other.0) })
        }
        #[inline(always)]
        fn mask(flag: bool) -> Mask4 {
            Mask4::from_bits(if flag { 0xf } else { 0 })
        }
        #[inline(always)]
        fn any(mask: Mask4) -> bool {
            mask.bits() != 0
        }
    }
}
