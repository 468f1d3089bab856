//! SIMD lanes for the fluid's first pass (`pressure::local_fields`): four f64 in an AVX2 register
//! where the CPU has one (detected at run time, so one build runs everywhere), else one plain f64.
//! Both do every operation as one IEEE-rounded add, multiply, divide or square root, in the same
//! order and never fused, so they give the same bits (`pressure`'s tests compare them).

use std::ops::{Add, Div, Mul, Sub};

/// Numbers the kernel's formulas take: one f64 or lanes of them.
pub trait Real: Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + Div<Output = Self> {
    /// `x` in every lane.
    fn splat(x: f64) -> Self;
}

impl Real for f64 {
    #[inline(always)]
    fn splat(x: f64) -> Self {
        x
    }
}

/// `N` f64 values and the operations the first pass needs; lane masks are the low `N` bits of a u32.
pub trait Lanes<const N: usize>: Real {
    /// The six f64 of `base[rows[l]..rows[l] + 6]` (a `Site`: x, y, vx, vy, p, volume), field by
    /// field, lane l from row l.
    ///
    /// # Safety
    /// Every `rows[l] + 6` must be at most `base.len()`.
    unsafe fn load_sites(base: &[f64], rows: [usize; N]) -> [Self; 6];
    fn sqrt(self) -> Self;
    /// Bit l set where lane l of `self` is below that of `other`.
    fn below(self, other: Self) -> u32;
    /// +0 in the lanes whose bit is clear in `mask`.
    fn keep(self, mask: u32) -> Self;
    fn to_array(self) -> [f64; N];
}

impl Lanes<1> for f64 {
    #[inline(always)]
    unsafe fn load_sites(base: &[f64], rows: [usize; 1]) -> [Self; 6] {
        let site: &[f64; 6] = base[rows[0]..rows[0] + 6].try_into().expect("six f64");
        *site
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    #[inline(always)]
    fn below(self, other: Self) -> u32 {
        (self < other) as u32
    }
    #[inline(always)]
    fn keep(self, mask: u32) -> Self {
        if mask & 1 == 1 {
            self
        } else {
            0.0
        }
    }
    #[inline(always)]
    fn to_array(self) -> [f64; 1] {
        [self]
    }
}

#[cfg(target_arch = "x86_64")]
pub use avx2::Avx2;

#[cfg(target_arch = "x86_64")]
mod avx2 {
    //! Every function here is inlined into callers compiled with AVX2 enabled (`#[target_feature]`),
    //! which only run once the CPU has been found to have it.
    use super::{Lanes, Real};
    use std::arch::x86_64::*;
    use std::ops::{Add, Div, Mul, Sub};

    #[derive(Clone, Copy, Debug)]
    pub struct Avx2(__m256d);

    macro_rules! avx_op {
        ($trait:ident, $method:ident, $intrinsic:ident) => {
            impl $trait for Avx2 {
                type Output = Avx2;
                #[inline(always)]
                fn $method(self, o: Avx2) -> Avx2 {
                    // SAFETY: reached only from code compiled for and run on AVX2 CPUs.
                    Avx2(unsafe { $intrinsic(self.0, o.0) })
                }
            }
        };
    }
    avx_op!(Add, add, _mm256_add_pd);
    avx_op!(Sub, sub, _mm256_sub_pd);
    avx_op!(Mul, mul, _mm256_mul_pd);
    avx_op!(Div, div, _mm256_div_pd);

    impl Real for Avx2 {
        #[inline(always)]
        fn splat(x: f64) -> Self {
            // SAFETY: as above.
            Avx2(unsafe { _mm256_set1_pd(x) })
        }
    }

    impl Lanes<4> for Avx2 {
        #[inline(always)]
        unsafe fn load_sites(base: &[f64], rows: [usize; 4]) -> [Self; 6] {
            // SAFETY: the caller keeps rows[l] + 6 inside `base`; AVX2 as above. Four rows of
            // (x, y, vx, vy) are transposed into four fields, two pairs of (p, volume) into two:
            // plain loads and shuffles, faster than six gathers.
            unsafe {
                let at = |l: usize| base.as_ptr().add(rows[l]);
                let (a0, a1, a2, a3) = (_mm256_loadu_pd(at(0)), _mm256_loadu_pd(at(1)), _mm256_loadu_pd(at(2)), _mm256_loadu_pd(at(3)));
                let (t0, t1) = (_mm256_unpacklo_pd(a0, a1), _mm256_unpackhi_pd(a0, a1));
                let (t2, t3) = (_mm256_unpacklo_pd(a2, a3), _mm256_unpackhi_pd(a2, a3));
                let c02 = _mm256_set_m128d(_mm_loadu_pd(at(2).add(4)), _mm_loadu_pd(at(0).add(4)));
                let c13 = _mm256_set_m128d(_mm_loadu_pd(at(3).add(4)), _mm_loadu_pd(at(1).add(4)));
                [
                    Avx2(_mm256_permute2f128_pd::<0x20>(t0, t2)),
                    Avx2(_mm256_permute2f128_pd::<0x20>(t1, t3)),
                    Avx2(_mm256_permute2f128_pd::<0x31>(t0, t2)),
                    Avx2(_mm256_permute2f128_pd::<0x31>(t1, t3)),
                    Avx2(_mm256_unpacklo_pd(c02, c13)),
                    Avx2(_mm256_unpackhi_pd(c02, c13)),
                ]
            }
        }
        #[inline(always)]
        fn sqrt(self) -> Self {
            // SAFETY: as above.
            Avx2(unsafe { _mm256_sqrt_pd(self.0) })
        }
        #[inline(always)]
        fn below(self, other: Self) -> u32 {
            // SAFETY: as above.
            unsafe { _mm256_movemask_pd(_mm256_cmp_pd::<_CMP_LT_OQ>(self.0, other.0)) as u32 }
        }
        #[inline(always)]
        fn keep(self, mask: u32) -> Self {
            // SAFETY: as above.
            unsafe {
                let lanes = _mm256_set_epi64x(8, 4, 2, 1);
                let on = _mm256_cmpeq_epi64(_mm256_and_si256(_mm256_set1_epi64x(mask as i64), lanes), lanes);
                Avx2(_mm256_and_pd(self.0, _mm256_castsi256_pd(on)))
            }
        }
        #[inline(always)]
        fn to_array(self) -> [f64; 4] {
            let mut out = [0.0; 4];
            // SAFETY: `out` holds four f64; AVX as above.
            unsafe { _mm256_storeu_pd(out.as_mut_ptr(), self.0) };
            out
        }
    }
}
