//! A triangle's edge functions along a row, eight pixels at a time, as `f32`: exactly the
//! per-pixel `e as f32`, so that what is computed from them on lanes (a long run's
//! weights, [`super::RunWeights::fill`]) is the per-pixel result to the bit.
//!
//! The edge functions are exact 64-bit integers, which have no conversion to `f32` on
//! lanes. Each is split into a high part, `e >> 24`, and a low part, `e & 0xff_ffff`, both
//! held in 32-bit lanes and both exact `f32`s while `|e| < 2^47` ([`LIMIT`]), so
//! `high * 2^24 + low` is one correctly rounded addition of the exact value: `e as f32`.

use fearless_simd::prelude::*;
use fearless_simd::{f32x8, i32x8};

/// The edge functions from which [`edge_lanes`] is exact: below it, in magnitude, an edge
/// function's high part `e >> 24` is an exact `f32`.
pub(super) const LIMIT: i64 = 1 << 47;

/// The bits of an edge function's low part.
const LOW_BITS: u32 = 24;

/// Whether [`edge_lanes`] converts the edge functions `e + i * step` of the `len` pixels
/// `i = 0..len` of a row exactly (they are linear in `i`: the two ends bound them).
#[inline]
pub(super) fn fit(e: [i64; 3], step: [i64; 3], len: usize) -> bool {
    let last = len.saturating_sub(1) as i64;
    (0..3).all(|k| e[k].abs() < LIMIT && (e[k] + last * step[k]).abs() < LIMIT)
}

/// `e` split into its high part, `e >> 24`, and its low part, `e & 0xff_ffff`
/// (`e = high * 2^24 + low`, `0 <= low < 2^24`).
#[inline(always)]
pub(super) fn split(e: i64) -> (i32, i32) {
    ((e >> LOW_BITS) as i32, (e & ((1 << LOW_BITS) - 1)) as i32)
}

/// The edge functions `base + j * step` of lanes `j` (`j` counts pixels from `base`'s,
/// each below 8), as `f32`: exactly `e as f32`, where [`fit`] holds. `step` comes split by
/// [`split`], and so is `j * step` here: its high part `j * step_high` and its low part
/// `j * step_low`, below `2^27`, whose carry into the high part is taken with `base`'s.
#[inline(always)]
pub(super) fn edge_lanes<S: Simd>(simd: S, base: i64, step: (i32, i32), j: i32x8<S>) -> f32x8<S> {
    let (high, low) = split(base);
    let low = i32x8::splat(simd, low) + j * step.1;
    let carry = simd.shr_i32x8(low, LOW_BITS);
    let low = low & i32x8::splat(simd, (1 << LOW_BITS) - 1);
    let high = i32x8::splat(simd, high) + j * step.0 + carry;
    simd.cvt_f32_i32x8(high) * (1u32 << LOW_BITS) as f32 + simd.cvt_f32_i32x8(low)
}

/// The lane numbers, 0 to 7: each lane's pixel from the first of its group.
#[inline(always)]
pub(super) fn lane_numbers<S: Simd>(simd: S) -> i32x8<S> {
    i32x8::from_slice(simd, &[0, 1, 2, 3, 4, 5, 6, 7])
}
