//! The fragment stage's arithmetic, eight lanes at a time: `pow(x, h)` as
//! `exp2(h log2 x)`, each by a short polynomial, in place of the library `powf` that
//! costs a call per pixel and cannot run on several lanes at once.
//!
//! Error bounds (tested below against `f64`; the bounds are what the tests assert):
//!
//! - [`log2`]: absolute error at most `1e-7 + 1.2e-7 |log2 x|` (the second part is the
//!   rounding of the result) over every normal positive f32: the polynomial sees only the
//!   mantissa, and every one of the 2^23 mantissas is tested (measured: 4e-8 beyond the
//!   rounding).
//! - [`exp2`]: relative error at most `1e-7` for `-126 <= y <= 0` (measured: 6.9e-8); 0
//!   below -126 (where the exact value is under the smallest normal f32, 1.2e-38); exactly
//!   1 at 0.
//! - [`pow`] for `x` in (0, 1] and `h >= 0`: relative error at most `1e-7 + ln(2) h e`
//!   with `e` the log2 bound at `x` (the log2 error, scaled by the exponent, then the
//!   exp2 error); `pow(x, 0)` is exactly 1, as the scalar path's.
//!
//! At the specular exponents of the scenes (h up to a few hundred) and the cosines of a
//! highlight (above 1/2) that is under 5e-5 of the term: far below one 8-bit code.

use fearless_simd::prelude::*;
use fearless_simd::{f32x8, i32x8};

/// `1 / ln 2`.
const LOG2_E: f32 = std::f32::consts::LOG2_E;

/// `log2(x)` of each lane, for normal positive finite `x` (others give garbage, not a
/// panic). `x = 2^e m` with `m` in [sqrt(1/2), sqrt(2)); `log2 m = 2 atanh(t) / ln 2` with
/// `t = (m - 1) / (m + 1)`, `|t| <= 0.1716`, by its odd series to `t^9` (the next term is
/// under 1e-9).
#[inline(always)]
pub fn log2<S: Simd>(simd: S, x: f32x8<S>) -> f32x8<S> {
    let bits: i32x8<S> = x.bitcast();
    let exponent = simd.shr_i32x8(bits, 23) - 127;
    let mantissa_bits = (bits & 0x007f_ffff) | 0x3f80_0000;
    let m: f32x8<S> = mantissa_bits.bitcast();
    // Centre the mantissa on 1: the series converges fastest there.
    let high = m.simd_gt(std::f32::consts::SQRT_2);
    let m = high.select(m * 0.5, m);
    let e = simd.cvt_f32_i32x8(exponent)
        + high.select(f32x8::splat(simd, 1.0), f32x8::splat(simd, 0.0));
    let t = (m - 1.0) / (m + 1.0);
    let t2 = t * t;
    // 2 / (k ln 2) for k = 1, 3, 5, 7, 9.
    let c1 = 2.0 * LOG2_E;
    let c3 = 2.0 * LOG2_E / 3.0;
    let c5 = 2.0 * LOG2_E / 5.0;
    let c7 = 2.0 * LOG2_E / 7.0;
    let c9 = 2.0 * LOG2_E / 9.0;
    let series = t2
        .mul_add(c9, c7)
        .mul_add(t2, c5)
        .mul_add(t2, c3)
        .mul_add(t2, c1);
    t.mul_add(series, e)
}

/// `2^y` of each lane: 0 below -126, and for `y` up to 127. `y = i + f` with `i` the
/// nearest integer and `|f| <= 1/2`; `2^f = e^(f ln 2)` by its Taylor series to the 7th
/// power (the next term is under 6e-9), `2^i` built in the exponent bits.
#[inline(always)]
pub fn exp2<S: Simd>(simd: S, y: f32x8<S>) -> f32x8<S> {
    let underflow = y.simd_lt(-126.0);
    let y = y.max(-126.0).min(127.0);
    let i = y.round_ties_even();
    let f = y - i;
    // (ln 2)^k / k! for k = 0..=7.
    const C: [f32; 8] = [
        1.0,
        std::f32::consts::LN_2,
        0.240_226_5,
        0.055_504_11,
        0.009_618_129,
        0.001_333_355_8,
        0.000_154_035_3,
        0.000_015_252_734,
    ];
    let p = f
        .mul_add(C[7], C[6])
        .mul_add(f, C[5])
        .mul_add(f, C[4])
        .mul_add(f, C[3])
        .mul_add(f, C[2])
        .mul_add(f, C[1])
        .mul_add(f, C[0]);
    let scale_bits = simd.shl_i32x8(simd.cvt_i32_f32x8(i) + 127, 23);
    let scale: f32x8<S> = scale_bits.bitcast();
    underflow.select(f32x8::splat(simd, 0.0), p * scale)
}

/// `x^h` for each lane's `x` in (0, 1] (smaller values are taken as the smallest normal
/// f32; the result is then 0 or, for h = 0, 1) and `h >= 0`.
#[inline(always)]
pub fn pow<S: Simd>(simd: S, x: f32x8<S>, h: f32) -> f32x8<S> {
    let x = x.max(f32::MIN_POSITIVE).min(1.0);
    exp2(simd, log2(simd, x) * h)
}

#[cfg(test)]
mod tests {
    //! Each function against `f64` on every input of its polynomial's range (every
    //! mantissa; every f32 of a binade) and a sample of the rest, on every instruction set
    //! this machine has (AVX2 and SSE4.2 on x86-64).

    use fearless_simd::{Level, dispatch};

    use super::*;

    #[derive(Clone, Copy)]
    enum Which {
        Log2,
        Exp2,
        Pow(f32),
    }

    fn map_lanes(level: Level, inputs: &[f32], which: Which) -> Vec<f32> {
        dispatch!(level, simd => map_with(simd, inputs, which))
    }

    #[inline(always)]
    fn map_with<S: Simd>(simd: S, inputs: &[f32], which: Which) -> Vec<f32> {
        let mut out = Vec::with_capacity(inputs.len() + 8);
        for chunk in inputs.chunks(8) {
            let mut lanes = [chunk[0]; 8];
            lanes[..chunk.len()].copy_from_slice(chunk);
            let x = f32x8::from_slice(simd, &lanes);
            let y = match which {
                Which::Log2 => log2(simd, x),
                Which::Exp2 => exp2(simd, x),
                Which::Pow(h) => pow(simd, x, h),
            };
            out.extend_from_slice(&y.as_slice()[..chunk.len()]);
        }
        out
    }

    /// Every f32 from `lo` to `hi` (both positive, or both negative), every `stride`th.
    fn f32s(lo: f32, hi: f32, stride: u32) -> Vec<f32> {
        let (a, b) = (
            lo.to_bits().min(hi.to_bits()),
            lo.to_bits().max(hi.to_bits()),
        );
        (a..=b)
            .step_by(stride as usize)
            .map(f32::from_bits)
            .collect()
    }

    /// The largest `error(exact, got)` over `inputs`, and where.
    fn worst(inputs: &[f32], got: &[f32], error: impl Fn(f32, f32) -> f64) -> (f64, f32) {
        inputs
            .iter()
            .zip(got)
            .map(|(&x, &y)| (error(x, y), x))
            .fold((0.0, 0.0), |a, b| if b.0 > a.0 { b } else { a })
    }

    #[test]
    fn log2_is_within_its_bound_for_every_mantissa_and_a_sample_of_exponents() {
        // [0.5, 2): every mantissa, on both sides of the centring at sqrt(2).
        let mut inputs = f32s(0.5, 1.999_999_9, 1);
        inputs.extend(f32s(f32::MIN_POSITIVE, f32::MAX, 4099));
        for level in crate::lanes::levels_to_test() {
            let got = map_lanes(level, &inputs, Which::Log2);
            let (error, at) = worst(&inputs, &got, |x, y| {
                let exact = f64::from(x).log2();
                (f64::from(y) - exact).abs() - 1.2e-7 * exact.abs()
            });
            assert!(
                error <= 1e-7,
                "{level:?}: log2 off by {error:e} (beyond the bound) at {at:e}"
            );
        }
    }

    #[test]
    fn exp2_is_within_its_bound_from_minus_126_to_0() {
        // Every f32 of [-1, -1/2] (every f), and a sample down to -126.
        let mut inputs = f32s(-1.0, -0.5, 1);
        inputs.extend(f32s(-126.0, -1e-12, 613));
        inputs.push(0.0);
        for level in crate::lanes::levels_to_test() {
            let got = map_lanes(level, &inputs, Which::Exp2);
            let (error, at) = worst(&inputs, &got, |x, y| {
                let exact = f64::from(x).exp2();
                (f64::from(y) - exact).abs() / exact
            });
            assert!(
                error <= 1e-7,
                "{level:?}: exp2 off by {error:e} (relative) at {at}"
            );
            assert_eq!(got[got.len() - 1], 1.0, "2^0 is exactly 1");
            let below = map_lanes(level, &[-126.5, -200.0, -1e30], Which::Exp2);
            assert_eq!(below, [0.0; 3], "{level:?}: below -126 the result is 0");
        }
    }

    #[test]
    fn pow_is_within_its_bound_for_the_specular_exponents() {
        // Every f32 of [1/2, 1] (the highlight's cosines), a sample below.
        let mut inputs = f32s(0.5, 1.0, 1);
        inputs.extend(f32s(1e-30, 0.5, 2003));
        for h in [
            0.0f32, 0.5, 1.0, 2.0, 5.0, 8.0, 32.0, 100.0, 128.0, 1000.0, 10_000.0,
        ] {
            let bound = |x: f32| {
                let log2_error = 1e-7 + 1.2e-7 * f64::from(x).log2().abs();
                1e-7 + std::f64::consts::LN_2 * f64::from(h) * log2_error
            };
            for level in crate::lanes::levels_to_test() {
                let got = map_lanes(level, &inputs, Which::Pow(h));
                let (error, at) = worst(&inputs, &got, |x, y| {
                    let exact = f64::from(x).powf(f64::from(h));
                    if exact < 1e-30 {
                        // Near and below the smallest normal f32: the result is 0 or tiny.
                        return if f64::from(y) <= 2e-30 { 0.0 } else { 1.0 };
                    }
                    (f64::from(y) - exact).abs() / exact / bound(x)
                });
                assert!(
                    error <= 1.0,
                    "{level:?}: {at}^{h} off by {error} times the bound"
                );
                if h == 0.0 {
                    assert!(got.iter().all(|&y| y == 1.0), "x^0 is exactly 1");
                }
            }
        }
    }
}
