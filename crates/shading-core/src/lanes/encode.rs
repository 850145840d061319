//! The 8-bit sRGB encode of a run of linear colours, eight pixels at a time, with no table
//! read per lane (no gather): the codes [`crate::color::Rgb8Encoder`] gives, to the last
//! bit.
//!
//! The sRGB curve `1.055 c^(1/2.4) - 0.055` is computed by a polynomial and a table of
//! ten powers: `c = 2^e m` with `m` in [1, 2), `c^(5/12) = m^(5/12) 2^(5e/12)`;
//! `m^(5/12)` by a degree-5 polynomial in `m - 1`, and `2^(5e/12)` read from the ten
//! values it takes on the curve (`e` from -9 to 0) with two permutations of eight lanes,
//! not a gather. The result `v` is the code plus one half, so that the code is `v`'s
//! integer part, as [`crate::color::quantize`] rounds.
//!
//! Error bound: `v` is within 0.001 of `255 (1.055 c^(1/2.4) - 0.055) + 1/2` over
//! [0.0031308, 1] (0.00089 measured with a rounding after every operation, less with
//! fused multiply-adds). A lane whose `v` lies within [`NEAR_A_CODE_BOUNDARY`] (0.002) of
//! an integer may round either way; such a lane (about one in 250) is flagged, and its
//! code is taken from the table. Every other lane's code is the table's: tested on every
//! f32 in [0, 1] (all 1,065,353,217). The linear
//! segment (`c <= 0.0031308`: `12.92 c`) is a product, flagged near a boundary the same
//! way.
//!
//! The codes leave the lanes packed: each pixel's three codes in one 32-bit lane, then a
//! byte shuffle and a permutation put eight pixels' 24 bytes side by side for one store.
//! That shuffle and the permutations are AVX2's (`fearless_simd` has them for no other
//! instruction set), so the lanes encode runs with AVX2; with other instruction sets, and
//! for `Gamma::None`, a run is encoded pixel by pixel with the table.

// Off x86 no run takes the lanes' road (there is no byte shuffle to write their codes
// with, nor a permutation to read the powers with).
#![cfg_attr(
    not(any(target_arch = "x86", target_arch = "x86_64")),
    allow(dead_code, unused_imports)
)]

use fearless_simd::prelude::*;
use fearless_simd::{Level, f32x8, i32x8, mask32x8};

use crate::color::{Gamma, Rgb8Encoder};
use crate::lanes::illumination::Vec3x8;
use crate::raster::RunColors;

/// How close to an integer a lane's code plus one half may come before the lane is
/// flagged for the table: twice the polynomials' error bound.
pub const NEAR_A_CODE_BOUNDARY: f32 = 0.002;

/// Where the sRGB curve takes over from its linear segment (`linear_to_srgb`'s constant).
const LINEAR_SEGMENT_END: f32 = 0.003_130_8;

/// `255 * 1.055 * (1 + u)^(5/12)` for `u` in [0, 1), lowest power first (a Chebyshev fit
/// turned into powers of `u`).
const MANTISSA: [f32; 6] = [
    269.025_93,
    112.052_46,
    -32.244_858,
    15.206_518,
    -6.329_373,
    1.395_310_6,
];

/// `2^(5e/12)` for the exponents `e` of the curve's values, -9 to 0, at `e + 9` (each the
/// f32 nearest the power), then zeros: two groups of eight for the permutations.
const TWO_POW_FIVE_E_TWELFTHS: [f32; 16] = [
    0.074_325_44,
    0.099_212_565,
    0.132_432_9,
    0.176_776_69,
    0.235_968_57,
    0.314_980_27,
    0.420_448_2,
    0.561_231,
    0.749_153_55,
    1.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
];

/// `c`, clamped to [0, 1] with the comparisons of [`crate::color::saturate`] (NaN to 0).
#[inline(always)]
fn saturate<S: Simd>(simd: S, x: f32x8<S>) -> f32x8<S> {
    let x = x.simd_gt(0.0).select(x, f32x8::splat(simd, 0.0));
    x.simd_lt(1.0).select(x, f32x8::splat(simd, 1.0))
}

/// `c[0] + c[1] x + ... + c[5] x^5` in each lane, by Horner's rule with fused
/// multiply-adds.
#[inline(always)]
fn polynomial<S: Simd>(x: f32x8<S>, c: [f32; 6]) -> f32x8<S> {
    x.mul_add(c[5], c[4])
        .mul_add(x, c[3])
        .mul_add(x, c[2])
        .mul_add(x, c[1])
        .mul_add(x, c[0])
}

#[cfg(any(target_arch = "x86", target_arch = "x86_64"))]
type Avx2 = fearless_simd::Avx2;

/// Each lane's sRGB code plus one half, before the integer part is taken: `c` already in
/// [0, 1].
#[cfg(any(target_arch = "x86", target_arch = "x86_64"))]
#[inline(always)]
fn srgb_code_plus_half(avx2: Avx2, c: f32x8<Avx2>) -> f32x8<Avx2> {
    #[cfg(target_arch = "x86")]
    use core::arch::x86::{__m256, __m256i};
    #[cfg(target_arch = "x86_64")]
    use core::arch::x86_64::{__m256, __m256i};

    let simd = avx2;
    let bits: i32x8<Avx2> = c.bitcast();
    let m: f32x8<Avx2> = ((bits & 0x007f_ffff) | 0x3f80_0000).bitcast();
    let mantissa = polynomial(m - 1.0, MANTISSA);
    // 2^(5e/12) at e + 9 of the table: e is -9 to 0 on the curve (other lanes take the
    // segment, whatever they read). A permutation reads the lowest three bits of each
    // index, one of the table's two groups of eight; the fourth bit chooses the group.
    let at = simd.shr_i32x8(bits, 23) - (127 - 9);
    // Plain calls, not a closure: a closure is not compiled for the lanes' instruction
    // set unless it happens to be inlined.
    let index: __m256i = at.into();
    let low: __m256 = f32x8::from_slice(simd, &TWO_POW_FIVE_E_TWELFTHS[..8]).into();
    let high: __m256 = f32x8::from_slice(simd, &TWO_POW_FIVE_E_TWELFTHS[8..]).into();
    let from_low: f32x8<Avx2> = avx2
        .avx2
        ._mm256_permutevar8x32_ps(low, index)
        .simd_into(simd);
    let from_high: f32x8<Avx2> = avx2
        .avx2
        ._mm256_permutevar8x32_ps(high, index)
        .simd_into(simd);
    let power = at
        .simd_gt(i32x8::splat(simd, 7))
        .select(from_high, from_low);
    let curve = mantissa * power - (255.0 * 0.055 - 0.5);
    let segment = c.mul_add(f32x8::splat(simd, 12.92 * 255.0), f32x8::splat(simd, 0.5));
    c.simd_le(LINEAR_SEGMENT_END).select(segment, curve)
}

/// One channel of eight pixels, sRGB: the codes (0 to 255, one a lane), and which lanes
/// lie too near a code boundary for them (their codes must come from the table).
#[cfg(any(target_arch = "x86", target_arch = "x86_64"))]
#[inline(always)]
fn srgb_channel(simd: Avx2, linear: f32x8<Avx2>) -> (i32x8<Avx2>, mask32x8<Avx2>) {
    let v = srgb_code_plus_half(simd, saturate(simd, linear));
    let fraction = v - v.floor();
    let near =
        fraction.simd_lt(NEAR_A_CODE_BOUNDARY) | fraction.simd_gt(1.0 - NEAR_A_CODE_BOUNDARY);
    (simd.cvt_i32_f32x8(v).min(i32x8::splat(simd, 255)), near)
}

/// Encodes the run `colors` into `out`, three bytes a pixel (`out` is exactly that long):
/// the codes `encoder` gives each pixel, each channel clamped to [0, 1] first. On lanes
/// where `level` has AVX2 and the gamma is sRGB; pixel by pixel with the table otherwise.
pub fn encode_rgb8_run(level: Level, encoder: Rgb8Encoder, colors: &RunColors, out: &mut [u8]) {
    assert_eq!(out.len(), 3 * colors.len(), "three bytes a pixel");
    #[cfg(any(target_arch = "x86", target_arch = "x86_64"))]
    if encoder.gamma() == Gamma::Srgb
        && let Some(avx2) = level.as_avx2()
    {
        return avx2.vectorize(
            #[inline(always)]
            || encode_srgb_avx2(avx2, encoder, colors, out),
        );
    }
    let _ = level;
    encode_with_table(encoder, colors, 0, out);
}

/// Encodes the colours of pixels scattered over a row (the pixels of its short runs, in
/// order), pixel `i`'s colour `colors.at(i)` to the three bytes of pixel `x_of(i)` of
/// `row`: the codes `encoder` gives, each channel clamped to [0, 1] first. Eight pixels at
/// a time on lanes where `level` has AVX2 and the gamma is sRGB (the last few, and every
/// pixel otherwise, with the table).
pub fn encode_rgb8_pixels(
    level: Level,
    encoder: Rgb8Encoder,
    colors: &RunColors,
    x_of: impl Fn(usize) -> usize,
    row: &mut [u8],
) {
    #[cfg(any(target_arch = "x86", target_arch = "x86_64"))]
    let encoded = if encoder.gamma() == Gamma::Srgb
        && let Some(avx2) = level.as_avx2()
    {
        avx2.vectorize(
            #[inline(always)]
            || encode_srgb_pixels_avx2(avx2, encoder, colors, &x_of, row),
        )
    } else {
        0
    };
    #[cfg(not(any(target_arch = "x86", target_arch = "x86_64")))]
    let encoded = {
        let _ = level;
        0
    };
    for i in encoded..colors.len() {
        let x = x_of(i);
        row[3 * x..3 * x + 3].copy_from_slice(&encoder.encode(colors.at(i)));
    }
}

/// [`encode_rgb8_pixels`] on AVX2 lanes, sRGB, for whole groups of eight: the number of
/// pixels encoded.
#[cfg(any(target_arch = "x86", target_arch = "x86_64"))]
#[inline(always)]
fn encode_srgb_pixels_avx2(
    avx2: fearless_simd::Avx2,
    encoder: Rgb8Encoder,
    colors: &RunColors,
    x_of: &impl Fn(usize) -> usize,
    row: &mut [u8],
) -> usize {
    let simd = avx2;
    let [r, g, b] = &colors.channels;
    let groups = colors.len() / 8;
    for group in 0..groups {
        let at = 8 * group;
        let (rc, r_near) = srgb_channel(simd, f32x8::from_slice(simd, &r[at..at + 8]));
        let (gc, g_near) = srgb_channel(simd, f32x8::from_slice(simd, &g[at..at + 8]));
        let (bc, b_near) = srgb_channel(simd, f32x8::from_slice(simd, &b[at..at + 8]));
        let packed = rc | simd.shl_i32x8(gc, 8) | simd.shl_i32x8(bc, 16);
        for (i, code) in packed.as_slice().iter().enumerate() {
            let x = x_of(at + i);
            row[3 * x..3 * x + 3].copy_from_slice(&code.to_le_bytes()[..3]);
        }
        let near = r_near | g_near | b_near;
        if near.any_true() {
            // The rare lanes near a code boundary: the table's codes.
            let flags = near.select(i32x8::splat(simd, 1), i32x8::splat(simd, 0));
            for (i, flag) in flags.as_slice().iter().enumerate() {
                if *flag != 0 {
                    let x = x_of(at + i);
                    row[3 * x..3 * x + 3].copy_from_slice(&encoder.encode(colors.at(at + i)));
                }
            }
        }
    }
    8 * groups
}

/// Pixels `from..` of `colors` encoded with the table into `out`, which holds the run's
/// pixels from pixel 0.
#[inline]
fn encode_with_table(encoder: Rgb8Encoder, colors: &RunColors, from: usize, out: &mut [u8]) {
    for (i, pixel) in out.chunks_exact_mut(3).enumerate().skip(from) {
        pixel.copy_from_slice(&encoder.encode(colors.at(i)));
    }
}

/// [`encode_rgb8_run`] on AVX2 lanes, sRGB.
#[cfg(any(target_arch = "x86", target_arch = "x86_64"))]
#[inline(always)]
fn encode_srgb_avx2(
    avx2: fearless_simd::Avx2,
    encoder: Rgb8Encoder,
    colors: &RunColors,
    out: &mut [u8],
) {
    let [r, g, b] = &colors.channels;
    let groups = colors.len() / 8;
    for (group, pixels) in out.chunks_exact_mut(24).enumerate().take(groups) {
        let at = 8 * group;
        let color = Vec3x8 {
            x: f32x8::from_slice(avx2, &r[at..at + 8]),
            y: f32x8::from_slice(avx2, &g[at..at + 8]),
            z: f32x8::from_slice(avx2, &b[at..at + 8]),
        };
        let (bytes, near) = srgb_group(avx2, &color);
        pixels.copy_from_slice(&bytes.as_slice()[..24]);
        table_where_near(avx2, encoder, &color, near, pixels);
    }
    encode_with_table(encoder, colors, 8 * groups, out);
}

/// The codes of eight linear colours (each channel clamped to [0, 1] first), three bytes a
/// pixel side by side in the first 24 bytes, and the lanes too near a code boundary for
/// them ([`table_where_near`] mends those).
#[cfg(any(target_arch = "x86", target_arch = "x86_64"))]
#[inline(always)]
pub(crate) fn srgb_group(
    avx2: Avx2,
    color: &Vec3x8<Avx2>,
) -> (fearless_simd::u8x32<Avx2>, mask32x8<Avx2>) {
    #[cfg(target_arch = "x86")]
    use core::arch::x86::__m256i;
    #[cfg(target_arch = "x86_64")]
    use core::arch::x86_64::__m256i;

    let simd = avx2;
    // Within each 128-bit half: bytes 0 to 2 of each of its four lanes, then four zeros.
    let half: [i32; 4] = [0x0402_0100, 0x0908_0605, 0x0e0d_0c0a, -1];
    let compact: __m256i = i32x8::from_fn(simd, |i| half[i % 4]).into();
    // The halves' first three words side by side: 24 bytes, then 8 unused.
    let words: __m256i = i32x8::from_slice(simd, &[0, 1, 2, 4, 5, 6, 3, 7]).into();
    let (rc, r_near) = srgb_channel(simd, color.x);
    let (gc, g_near) = srgb_channel(simd, color.y);
    let (bc, b_near) = srgb_channel(simd, color.z);
    let packed: __m256i = (rc | simd.shl_i32x8(gc, 8) | simd.shl_i32x8(bc, 16)).into();
    let packed = avx2.avx2._mm256_shuffle_epi8(packed, compact);
    let packed = avx2.avx2._mm256_permutevar8x32_epi32(packed, words);
    (packed.simd_into(simd), r_near | g_near | b_near)
}

/// The table's codes for the rare lanes `near` a code boundary ([`srgb_group`]) among the
/// pixels of `pixels` (three bytes each, the first of them lane 0's; lanes past its end
/// are not stored).
#[cfg(any(target_arch = "x86", target_arch = "x86_64"))]
#[inline(always)]
pub(crate) fn table_where_near(
    simd: Avx2,
    encoder: Rgb8Encoder,
    color: &Vec3x8<Avx2>,
    near: mask32x8<Avx2>,
    pixels: &mut [u8],
) {
    if near.any_true() {
        let flags = near.select(i32x8::splat(simd, 1), i32x8::splat(simd, 0));
        for (i, pixel) in pixels.chunks_exact_mut(3).enumerate() {
            if flags.as_slice()[i] != 0 {
                let lane = glam::Vec3::new(
                    color.x.as_slice()[i],
                    color.y.as_slice()[i],
                    color.z.as_slice()[i],
                );
                pixel.copy_from_slice(&encoder.encode(lane));
            }
        }
    }
}

#[cfg(test)]
mod tests {
    //! The lanes' codes against the table's, on every f32 in [0, 1] and on values outside
    //! it (with AVX2, the only instruction set that encodes on lanes); whole runs against
    //! the per-pixel encode, on every instruction set this machine has.

    use glam::Vec3;
    use rayon::prelude::*;

    use super::*;
    use crate::color::{linear_to_srgb8, srgb_to_linear};
    use crate::lanes::levels_to_test;

    /// The AVX2 levels among the instruction sets to test (the best this machine has):
    /// none, and the curve's tests say so, where it lacks AVX2 and never encodes on lanes.
    #[cfg(any(target_arch = "x86", target_arch = "x86_64"))]
    fn avx2_levels() -> Vec<Avx2> {
        let levels: Vec<Avx2> = levels_to_test()
            .iter()
            .filter_map(|l| l.as_avx2())
            .collect();
        if levels.is_empty() {
            eprintln!("no AVX2 on this machine: its runs are encoded with the table alone");
        }
        levels
    }

    /// The codes and flags of eight values on AVX2's lanes.
    #[cfg(any(target_arch = "x86", target_arch = "x86_64"))]
    fn channel(avx2: Avx2, x: &[f32; 8]) -> ([i32; 8], [bool; 8]) {
        avx2.vectorize(
            #[inline(always)]
            || channel_with(avx2, x),
        )
    }

    #[cfg(any(target_arch = "x86", target_arch = "x86_64"))]
    #[inline(always)]
    fn channel_with(simd: Avx2, x: &[f32; 8]) -> ([i32; 8], [bool; 8]) {
        let (codes, near) = srgb_channel(simd, f32x8::from_slice(simd, x));
        let flags = near.select(i32x8::splat(simd, 1), i32x8::splat(simd, 0));
        let flags: [i32; 8] = flags.as_slice().try_into().unwrap();
        (codes.as_slice().try_into().unwrap(), flags.map(|f| f == 1))
    }

    /// Every f32 in [0, 1]: each lane not flagged has the table's code, and few are
    /// flagged.
    #[cfg(any(target_arch = "x86", target_arch = "x86_64"))]
    #[test]
    fn unflagged_lanes_have_the_tables_code_for_every_f32_in_0_1() {
        let one = 1.0f32.to_bits();
        for level in avx2_levels() {
            let blocks = (one >> 20) + 1;
            let flagged: u64 = (0..blocks)
                .into_par_iter()
                .map(|block| {
                    let first = block << 20;
                    let last = (first + (1 << 20) - 1).min(one);
                    let mut flagged = 0u64;
                    let mut bits = first;
                    while bits <= last {
                        let x: [f32; 8] =
                            std::array::from_fn(|i| f32::from_bits((bits + i as u32).min(last)));
                        let (codes, near) = channel(level, &x);
                        for i in 0..8 {
                            if near[i] {
                                flagged += 1;
                            } else {
                                assert_eq!(
                                    codes[i],
                                    i32::from(linear_to_srgb8(x[i])),
                                    "at {:e}",
                                    x[i]
                                );
                            }
                        }
                        bits += 8;
                    }
                    flagged
                })
                .sum();
            // Most f32s in [0, 1] are tiny (the linear segment, far from a boundary).
            assert!(flagged < u64::from(one) / 1000, "{flagged} flagged");
        }
    }

    /// Values outside [0, 1], NaN and the infinities are clamped as the table clamps
    /// them.
    #[cfg(any(target_arch = "x86", target_arch = "x86_64"))]
    #[test]
    fn out_of_range_values_are_clamped_like_the_table() {
        let specials = [
            -1.0,
            -0.0,
            f32::NAN,
            f32::INFINITY,
            f32::NEG_INFINITY,
            1.5,
            1.0,
            f32::MIN_POSITIVE,
        ];
        for level in avx2_levels() {
            let (codes, near) = channel(level, &specials);
            for i in 0..8 {
                if !near[i] {
                    assert_eq!(
                        codes[i],
                        i32::from(linear_to_srgb8(specials[i])),
                        "{}",
                        specials[i]
                    );
                }
            }
        }
    }

    /// A xorshift generator of f32s in [0, 1).
    struct Random(u32);

    impl Random {
        fn next(&mut self) -> f32 {
            self.0 ^= self.0 << 13;
            self.0 ^= self.0 >> 17;
            self.0 ^= self.0 << 5;
            (self.0 >> 8) as f32 / (1 << 24) as f32
        }
    }

    /// `len` colours whose channels are, in turn, on a boundary between two codes (so
    /// flagged), in [-0.1, 1.1] (outside [0, 1] at times) and on the linear segment.
    fn test_colors(len: usize, random: &mut Random) -> RunColors {
        let mut colors = RunColors::default();
        for i in 0..len {
            let mut channel = |k: usize| match (i + k) % 3 {
                0 => srgb_to_linear(((random.next() * 255.0).floor() + 0.5) / 255.0),
                1 => random.next() * 1.2 - 0.1,
                _ => random.next() * 0.004,
            };
            colors.push(Vec3::new(channel(0), channel(1), channel(2)));
        }
        colors
    }

    /// Every instruction set this machine has, both gammas, 1 to 40 pixels (whole groups
    /// of eight and the last few).
    fn cases() -> impl Iterator<Item = (Level, Rgb8Encoder, usize)> {
        levels_to_test().into_iter().flat_map(|level| {
            [Gamma::Srgb, Gamma::None]
                .into_iter()
                .flat_map(move |gamma| {
                    (1..=40).map(move |len| (level, Rgb8Encoder::new(gamma), len))
                })
        })
    }

    /// Whole runs, the flagged lanes taken from the table: the bytes of the per-pixel
    /// encode.
    #[test]
    fn runs_are_encoded_to_the_bytes_of_the_per_pixel_encode() {
        let mut random = Random(0x2545_f491);
        for (level, encoder, len) in cases() {
            let colors = test_colors(len, &mut random);
            let mut out = vec![0u8; 3 * len];
            encode_rgb8_run(level, encoder, &colors, &mut out);
            for (i, color) in colors.iter().enumerate() {
                assert_eq!(
                    out[3 * i..3 * i + 3],
                    encoder.encode(color),
                    "pixel {i} of {len}, {color}, {encoder:?}, {level:?}"
                );
            }
        }
    }

    /// Pixels scattered over a row, as the short runs leave them: each written with the
    /// per-pixel encode's bytes at its own column, every other byte of the row left as it
    /// was.
    #[test]
    fn scattered_pixels_are_encoded_to_the_bytes_of_the_per_pixel_encode() {
        let mut random = Random(0x9e37_79b9);
        for (level, encoder, len) in cases() {
            // One to three columns apart, ascending, in a row of 130.
            let mut xs = Vec::new();
            let mut x = 0;
            while xs.len() < len {
                x += 1 + (random.next() * 3.0) as usize;
                xs.push(x);
            }
            let colors = test_colors(len, &mut random);
            let mut row = vec![7u8; 3 * 130];
            encode_rgb8_pixels(level, encoder, &colors, |i| xs[i], &mut row);
            let mut expected = vec![7u8; 3 * 130];
            for (i, &x) in xs.iter().enumerate() {
                expected[3 * x..3 * x + 3].copy_from_slice(&encoder.encode(colors.at(i)));
            }
            assert_eq!(
                row, expected,
                "{len} pixels at {xs:?}, {encoder:?}, {level:?}"
            );
        }
    }

    /// A value on the boundary between two codes is flagged, on the curve and on its
    /// linear segment: the runs above, which hold such values, take the table's road.
    #[cfg(any(target_arch = "x86", target_arch = "x86_64"))]
    #[test]
    fn values_on_a_code_boundary_are_flagged() {
        for level in avx2_levels() {
            for code in 0..255 {
                let x = srgb_to_linear((code as f32 + 0.5) / 255.0);
                assert!(
                    channel(level, &[x; 8]).1.iter().all(|&near| near),
                    "{x:e}, between codes {code} and {}",
                    code + 1
                );
            }
        }
    }
}
