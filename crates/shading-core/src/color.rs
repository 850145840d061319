//! Colour encoding: the one place where linear light becomes 8-bit pixel values.
//!
//! All lighting in shadelab is computed in linear light. Only when a value is written to a
//! pixel is it clamped to [0, 1] and encoded, either with the sRGB transfer function (what a
//! monitor expects) or, for `gamma = "none"`, written as-is (what older course material and
//! fixed-function OpenGL without an sRGB framebuffer did). `shaders/color.wgsl` holds the
//! same function with the same constants; a test checks the two agree.

use glam::Vec3;
use serde::{Deserialize, Serialize};

/// How linear values are encoded when written to a pixel.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Gamma {
    /// The sRGB transfer function (IEC 61966-2-1).
    #[default]
    Srgb,
    /// Linear values written directly.
    None,
}

/// Clamps to [0, 1], mapping NaN to 0 so that no pixel ever carries a NaN.
#[must_use]
#[inline]
pub fn saturate(x: f32) -> f32 {
    // `f32::clamp` passes NaN through; `x > 0.0` is false for NaN. Two plain comparisons
    // (not `f32::min`, whose NaN rule costs extra instructions): a max and a min.
    let x = if x > 0.0 { x } else { 0.0 };
    if x < 1.0 { x } else { 1.0 }
}

/// Clamps each channel to [0, 1] (NaN to 0).
#[must_use]
#[inline]
pub fn saturate_rgb(c: Vec3) -> Vec3 {
    Vec3::new(saturate(c.x), saturate(c.y), saturate(c.z))
}

/// The sRGB opto-electronic transfer function for one channel in [0, 1].
#[must_use]
#[inline]
pub fn linear_to_srgb(linear: f32) -> f32 {
    let c = saturate(linear);
    if c <= 0.003_130_8 {
        12.92 * c
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    }
}

/// The inverse of [`linear_to_srgb`].
#[must_use]
#[inline]
pub fn srgb_to_linear(encoded: f32) -> f32 {
    let c = saturate(encoded);
    if c <= 0.040_45 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// Encodes one linear channel to the value written to the pixel, in [0, 1].
#[must_use]
#[inline]
pub fn encode(linear: f32, gamma: Gamma) -> f32 {
    match gamma {
        Gamma::Srgb => linear_to_srgb(linear),
        Gamma::None => saturate(linear),
    }
}

/// Quantizes an encoded value in [0, 1] to an 8-bit code (round to nearest).
#[must_use]
#[inline]
pub fn quantize(encoded: f32) -> u8 {
    (saturate(encoded) * 255.0 + 0.5) as u8
}

/// For each 8-bit code k in 1..=255, the smallest linear value (as an f32) that
/// `quantize(linear_to_srgb(x))` maps to k or above. `quantize` and `linear_to_srgb` are
/// monotonic over [0, 1] (tested), so this table reproduces them bit for bit while
/// replacing a `powf` per channel with a binary search over 255 values.
fn srgb8_thresholds() -> &'static [f32; 255] {
    static TABLE: std::sync::OnceLock<[f32; 255]> = std::sync::OnceLock::new();
    TABLE.get_or_init(|| {
        let code_of = |bits: u32| quantize(linear_to_srgb(f32::from_bits(bits)));
        let mut table = [0.0f32; 255];
        for (k, threshold) in table.iter_mut().enumerate() {
            let code = k as u8 + 1;
            // Non-negative f32s are ordered like their bit patterns: bisect the bits.
            let (mut lo, mut hi) = (0u32, 1.0f32.to_bits());
            while lo < hi {
                let mid = lo + (hi - lo) / 2;
                if code_of(mid) >= code {
                    hi = mid;
                } else {
                    lo = mid + 1;
                }
            }
            *threshold = f32::from_bits(lo);
        }
        table
    })
}

/// Bits of an f32 dropped to find its bucket of [`srgb8_buckets`]: the exponent and the
/// top 6 bits of the mantissa remain, so a bucket spans at most about 2 codes.
const BUCKET_SHIFT: u32 = 17;

/// For each bucket of f32 bit patterns in [0, 1], the code of its smallest value: the
/// number of `srgb8_thresholds` at or below it. The code of any value in the bucket is
/// that plus the thresholds between, which [`Srgb8::encode`] counts (at most
/// `BUCKET_STEPS`).
fn srgb8_buckets() -> &'static [u8] {
    static TABLE: std::sync::OnceLock<Vec<u8>> = std::sync::OnceLock::new();
    TABLE.get_or_init(|| {
        let thresholds = srgb8_thresholds();
        (0..=(1.0f32.to_bits() >> BUCKET_SHIFT))
            .map(|bucket| {
                let smallest = f32::from_bits(bucket << BUCKET_SHIFT);
                thresholds.partition_point(|t| *t <= smallest) as u8
            })
            .collect()
    })
}

/// The most thresholds that lie inside one bucket (every bucket is tested): the encode
/// compares exactly this many, without a branch to mispredict.
const BUCKET_STEPS: usize = 2;

/// The 8-bit sRGB encode's two tables, fetched once (see [`Srgb8::encode`]).
#[derive(Clone, Copy, Debug)]
pub struct Srgb8 {
    buckets: &'static [u8],
    /// `srgb8_thresholds`, then `BUCKET_STEPS` times +inf, so that the thresholds after
    /// code 255 stay in the table and are never reached.
    thresholds: &'static [f32; 255 + BUCKET_STEPS],
}

impl Srgb8 {
    /// The encoder, its tables built on first use and shared after.
    #[must_use]
    pub fn get() -> Self {
        static PADDED: std::sync::OnceLock<[f32; 255 + BUCKET_STEPS]> = std::sync::OnceLock::new();
        let thresholds = PADDED.get_or_init(|| {
            let mut padded = [f32::INFINITY; 255 + BUCKET_STEPS];
            padded[..255].copy_from_slice(srgb8_thresholds());
            padded
        });
        Self {
            buckets: srgb8_buckets(),
            thresholds,
        }
    }

    /// `quantize(linear_to_srgb(linear))`, exactly: the number of `srgb8_thresholds` at
    /// or below the clamped value, counted from its bucket's first code
    /// (`srgb8_buckets`) plus the thresholds within the bucket that it reaches. The
    /// thresholds ascend, so those are the first few after the bucket's code: they are
    /// compared all at once (independent loads, not a chain of steps).
    #[must_use]
    #[inline(always)]
    pub fn encode(self, linear: f32) -> u8 {
        let c = saturate(linear);
        let first = usize::from(self.buckets[(c.to_bits() >> BUCKET_SHIFT) as usize]);
        let within: &[f32; BUCKET_STEPS] = self.thresholds[first..first + BUCKET_STEPS]
            .try_into()
            .expect("the table is padded by BUCKET_STEPS");
        let reached: usize = within.iter().map(|t| usize::from(*t <= c)).sum();
        (first + reached) as u8
    }
}

/// `quantize(linear_to_srgb(linear))`, exactly (see [`Srgb8::encode`]).
#[must_use]
#[inline]
pub fn linear_to_srgb8(linear: f32) -> u8 {
    Srgb8::get().encode(linear)
}

/// Encodes linear RGB colours to 8-bit codes, with the tables fetched once.
#[derive(Clone, Copy, Debug)]
pub struct Rgb8Encoder {
    gamma: Gamma,
    srgb: Srgb8,
}

impl Rgb8Encoder {
    /// An encoder for `gamma`.
    #[must_use]
    pub fn new(gamma: Gamma) -> Self {
        Self {
            gamma,
            srgb: Srgb8::get(),
        }
    }

    /// The gamma the encoder encodes with.
    #[must_use]
    pub fn gamma(self) -> Gamma {
        self.gamma
    }

    /// The 8-bit codes of a linear colour, each channel clamped to [0, 1] and encoded with the
    /// encoder's gamma.
    #[must_use]
    #[inline(always)]
    pub fn encode(self, linear: Vec3) -> [u8; 3] {
        match self.gamma {
            Gamma::Srgb => [
                self.srgb.encode(linear.x),
                self.srgb.encode(linear.y),
                self.srgb.encode(linear.z),
            ],
            Gamma::None => [
                quantize(saturate(linear.x)),
                quantize(saturate(linear.y)),
                quantize(saturate(linear.z)),
            ],
        }
    }
}

/// Encodes a linear RGB colour to 8-bit codes.
#[must_use]
#[inline]
pub fn encode_rgb8(linear: Vec3, gamma: Gamma) -> [u8; 3] {
    Rgb8Encoder::new(gamma).encode(linear)
}

/// Luminance of a linear colour (Rec. 709 weights), used for scalar profiles.
#[must_use]
#[inline]
pub fn luminance(linear: Vec3) -> f32 {
    linear.dot(Vec3::new(0.2126, 0.7152, 0.0722))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn srgb_round_trips_every_code() {
        // Decoding then encoding each 8-bit code gives the same code back: the two
        // functions are inverses to within quantization.
        for code in 0..=255u8 {
            let lin = srgb_to_linear(code as f32 / 255.0);
            assert_eq!(quantize(linear_to_srgb(lin)), code, "code {code}");
        }
    }

    #[test]
    fn srgb_known_values() {
        // Code 128 is linear 0.21586; 18% grey encodes to 118; 1.0 to 255.
        assert_eq!(encode_rgb8(Vec3::splat(0.215_861), Gamma::Srgb), [128; 3]);
        assert_eq!(encode_rgb8(Vec3::ONE, Gamma::Srgb), [255; 3]);
        assert_eq!(encode_rgb8(Vec3::splat(0.18), Gamma::Srgb), [118; 3]);
        assert_eq!(encode_rgb8(Vec3::splat(0.5), Gamma::None), [128; 3]);
        // The linear segment and the curve meet continuously at the threshold.
        let below = 12.92 * 0.003_130_8_f32;
        let above = 1.055 * 0.003_130_8_f32.powf(1.0 / 2.4) - 0.055;
        assert!((below - above).abs() < 1e-5);
    }

    /// The table encode gives the formula's code for every f32 in [0, 1] (all
    /// 1,065,353,217 of them, in parallel) and for the values outside it. The table's
    /// codes count the thresholds at or below a value, so they ascend: equal everywhere,
    /// the formula is monotonic too, which the thresholds' bisection assumes.
    #[test]
    fn the_threshold_table_encodes_exactly_like_the_formula() {
        use rayon::prelude::*;
        let one = 1.0f32.to_bits();
        let slow = |x: f32| quantize(linear_to_srgb(x));
        let blocks = (one >> 20) + 1;
        (0..blocks).into_par_iter().for_each(|block| {
            let first = block << 20;
            let last = (first + (1 << 20) - 1).min(one);
            for bits in first..=last {
                let x = f32::from_bits(bits);
                assert_eq!(linear_to_srgb8(x), slow(x), "at {x:e}");
            }
        });
        for x in [-1.0, f32::NAN, f32::INFINITY, 2.0, 1.0, 0.0, -0.0] {
            assert_eq!(linear_to_srgb8(x), slow(x), "at {x}");
        }
    }

    /// At most `BUCKET_STEPS` thresholds lie after a bucket's first code within the
    /// bucket: checked for every bucket from its largest value (the encode is monotonic),
    /// so no value in [0, 1] needs more comparisons than the encode makes.
    #[test]
    fn no_bucket_holds_more_thresholds_than_the_encode_steps_over() {
        let slow = |x: f32| quantize(linear_to_srgb(x));
        let buckets = srgb8_buckets();
        let mut most = 0;
        for (bucket, &first_code) in buckets.iter().enumerate() {
            let largest = (((bucket as u32 + 1) << BUCKET_SHIFT) - 1).min(1.0f32.to_bits());
            let steps = usize::from(slow(f32::from_bits(largest)) - first_code);
            most = most.max(steps);
        }
        assert!(most <= BUCKET_STEPS, "a bucket holds {most} thresholds");
        assert!(most == BUCKET_STEPS, "{most} steps would do");
    }

    /// The comparisons `saturate` is written with give, bit for bit, the clamp it replaced,
    /// NaNs, infinities and negative zero included.
    #[test]
    fn saturate_is_the_nan_safe_clamp() {
        let clamp = |x: f32| if x > 0.0 { x.min(1.0) } else { 0.0 };
        for bits in (0..=u32::MAX).step_by(89) {
            let x = f32::from_bits(bits);
            assert_eq!(saturate(x).to_bits(), clamp(x).to_bits(), "at {x:e}");
        }
        for x in [0.0, -0.0, 1.0, f32::NAN, f32::INFINITY, f32::NEG_INFINITY] {
            assert_eq!(saturate(x).to_bits(), clamp(x).to_bits(), "at {x}");
        }
    }

    #[test]
    fn clamps_out_of_range_and_nan() {
        assert_eq!(
            encode_rgb8(Vec3::new(2.0, -1.0, f32::NAN), Gamma::Srgb),
            [255, 0, 0]
        );
        assert_eq!(
            encode_rgb8(Vec3::splat(f32::INFINITY), Gamma::None),
            [255; 3]
        );
    }
}
