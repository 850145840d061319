//! The weights of a run of adjacent pixels of one triangle in a row, kept as a structure
//! of arrays (one array per corner), so that a shader's fragment stage can blend its
//! varyings and shade eight of the run's pixels at a time ([`super::Pipeline::fragment_run`]).
//! The shading pass takes this road for long runs, where a triangle covers many pixels of
//! a row; short runs go one pixel at a time.

use fearless_simd::prelude::*;
use fearless_simd::{Level, f32x8, i32x8};

use super::setup::TriangleSetup;
use crate::shading::Interpolation;

/// The varying weights of each pixel of a run, one array per corner. The arrays are
/// padded to a multiple of eight with copies of the last pixel's weights, so that lanes
/// read whole groups; [`RunWeights::len`] is the run's length.
#[derive(Clone, Debug, Default)]
pub struct RunWeights {
    /// Corner k's weight at each pixel, then the padding.
    pub w: [Vec<f32>; 3],
    len: usize,
}

impl RunWeights {
    /// The number of pixels in the run.
    #[must_use]
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether the run has no pixels.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Pixel `i`'s three weights.
    #[must_use]
    #[inline]
    pub fn at(&self, i: usize) -> [f32; 3] {
        [self.w[0][i], self.w[1][i], self.w[2][i]]
    }

    /// Starts a new run, with no pixels.
    pub(super) fn clear(&mut self) {
        self.w.iter_mut().for_each(Vec::clear);
        self.len = 0;
    }

    /// Appends a pixel's screen-space weights.
    #[inline]
    pub(super) fn push(&mut self, b: [f32; 3]) {
        for (w, b) in self.w.iter_mut().zip(b) {
            w.push(b);
        }
        self.len += 1;
    }

    /// Replaces the run with `len` pixels of `setup`'s triangle in a row, from the pixel
    /// whose edge functions are `e` rightwards, and turns their screen-space weights into
    /// the weights the varyings are blended with: the same weights, to the last bit, as
    /// [`RunWeights::push`] of each pixel's `setup.weights(e)` and then
    /// [`RunWeights::finish`], but computed eight pixels at a time.
    ///
    /// The edge functions are exact 64-bit integers, which have no conversion to `f32` on
    /// lanes. Each is split into a high part, `e >> 24`, and a low part, `e & 0xff_ffff`,
    /// both exact `f32`s while `|e| < 2^47`, so `high * 2^24 + low` is one correctly
    /// rounded addition of the exact value: `e as f32`. A run whose edge functions reach
    /// `2^47` goes one pixel at a time.
    pub(super) fn fill(
        &mut self,
        level: Level,
        setup: &TriangleSetup,
        e: [i64; 3],
        len: usize,
        interpolation: Interpolation,
    ) {
        let step = setup.edge_steps();
        let last = len.saturating_sub(1) as i64;
        let fits =
            (0..3).all(|k| e[k].abs() < SPLIT_LIMIT && (e[k] + last * step[k]).abs() < SPLIT_LIMIT);
        if !fits {
            self.clear();
            let mut e = e;
            for _ in 0..len {
                self.push(setup.weights(e));
                e = [0, 1, 2].map(|k| e[k] + step[k]);
            }
            self.finish(level, setup.inv_w, interpolation);
            return;
        }
        let padded = len.next_multiple_of(8);
        for w in &mut self.w {
            // Every element is written below: only the ones the buffer lacks are zeroed.
            w.truncate(padded);
            w.resize(padded, 0.0);
        }
        self.len = len;
        let edges = RunEdges {
            e,
            step,
            len,
            inv_area: setup.inv_area,
            inv_w: setup.inv_w,
            perspective: interpolation == Interpolation::Perspective,
        };
        fearless_simd::dispatch!(level, simd => fill_lanes(simd, &mut self.w, &edges));
    }

    /// Pads the arrays to a multiple of eight with the last pixel's weights and turns the
    /// screen-space weights into the weights the varyings are blended with, on lanes: the
    /// same steps as the per-pixel `varying_weights` of the triangle setup (for
    /// perspective-correct interpolation each divided by its corner's w, `inv_w`, then
    /// renormalized), so each pixel gets the same weights to the last bit.
    pub(super) fn finish(&mut self, level: Level, inv_w: [f32; 3], interpolation: Interpolation) {
        let Some(last) = self.len.checked_sub(1) else {
            return;
        };
        let padded = self.len.next_multiple_of(8);
        for w in &mut self.w {
            w.resize(padded, w[last]);
        }
        if interpolation == Interpolation::Perspective {
            fearless_simd::dispatch!(level, simd => perspective_correct(simd, &mut self.w, inv_w));
        }
    }
}

/// `b_k / w_k`, renormalized, in place, eight pixels at a time: the per-pixel weights'
/// perspective correction with the same operations in the same order.
#[inline(always)]
fn perspective_correct<S: Simd>(simd: S, w: &mut [Vec<f32>; 3], inv_w: [f32; 3]) {
    let [w0, w1, w2] = w;
    for ((g0, g1), g2) in w0
        .chunks_exact_mut(8)
        .zip(w1.chunks_exact_mut(8))
        .zip(w2.chunks_exact_mut(8))
    {
        let pw0 = f32x8::from_slice(simd, g0) * inv_w[0];
        let pw1 = f32x8::from_slice(simd, g1) * inv_w[1];
        let pw2 = f32x8::from_slice(simd, g2) * inv_w[2];
        let inv_sum = 1.0 / (pw0 + pw1 + pw2);
        (pw0 * inv_sum).store_slice(g0);
        (pw1 * inv_sum).store_slice(g1);
        (pw2 * inv_sum).store_slice(g2);
    }
}

/// The edge functions past which [`RunWeights::fill`] goes one pixel at a time: below it,
/// an edge function's high part `e >> 24` is an exact `f32`.
const SPLIT_LIMIT: i64 = 1 << 47;

/// The bits of an edge function's low part.
const LOW_BITS: u32 = 24;

/// A run's edge functions and the triangle's constants, for [`fill_lanes`].
struct RunEdges {
    e: [i64; 3],
    step: [i64; 3],
    len: usize,
    inv_area: f32,
    inv_w: [f32; 3],
    perspective: bool,
}

/// `e` split into its high part, `e >> 24`, and its low part, `e & 0xff_ffff`
/// (`e = high * 2^24 + low`, `0 <= low < 2^24`).
#[inline(always)]
fn split(e: i64) -> (i32, i32) {
    ((e >> LOW_BITS) as i32, (e & ((1 << LOW_BITS) - 1)) as i32)
}

/// The edge functions `base + j * step` of lanes `j` (where `j` counts the pixels from
/// `base`'s, below `2^3`), as `f32`: exactly `e as f32` (see [`RunWeights::fill`]).
/// `step` is split as `split` splits, and so is `j * step` here: its high part
/// `j * step_high` and its low part `j * step_low`, below `2^27`, whose carry into the
/// high part is taken with `base`'s.
#[inline(always)]
fn edge_lanes<S: Simd>(simd: S, base: i64, step: (i32, i32), j: i32x8<S>) -> f32x8<S> {
    let (high, low) = split(base);
    let low = i32x8::splat(simd, low) + j * step.1;
    let carry = simd.shr_i32x8(low, LOW_BITS);
    let low = low & i32x8::splat(simd, (1 << LOW_BITS) - 1);
    let high = i32x8::splat(simd, high) + j * step.0 + carry;
    simd.cvt_f32_i32x8(high) * (1u32 << LOW_BITS) as f32 + simd.cvt_f32_i32x8(low)
}

/// [`RunWeights::fill`]'s weights, eight pixels at a time, into `w` (already the padded
/// length): each pixel's `e as f32 * inv_area`, then, for perspective-correct
/// interpolation, the operations of [`perspective_correct`]. Lanes past the run's last
/// pixel repeat its weights.
#[inline(always)]
fn fill_lanes<S: Simd>(simd: S, w: &mut [Vec<f32>; 3], edges: &RunEdges) {
    let RunEdges {
        e,
        step,
        len,
        inv_area,
        inv_w,
        perspective,
    } = *edges;
    let [w0, w1, w2] = w;
    let step_split = step.map(split);
    let lane = i32x8::from_slice(simd, &[0, 1, 2, 3, 4, 5, 6, 7]);
    for (group, ((g0, g1), g2)) in w0
        .chunks_exact_mut(8)
        .zip(w1.chunks_exact_mut(8))
        .zip(w2.chunks_exact_mut(8))
        .enumerate()
    {
        let first = group * 8;
        let last_lane = (len - first - 1).min(7) as i32;
        let j = lane.min(i32x8::splat(simd, last_lane));
        let at = first as i64;
        let b0 = edge_lanes(simd, e[0] + at * step[0], step_split[0], j) * inv_area;
        let b1 = edge_lanes(simd, e[1] + at * step[1], step_split[1], j) * inv_area;
        let b2 = edge_lanes(simd, e[2] + at * step[2], step_split[2], j) * inv_area;
        if perspective {
            let pw0 = b0 * inv_w[0];
            let pw1 = b1 * inv_w[1];
            let pw2 = b2 * inv_w[2];
            let inv_sum = 1.0 / (pw0 + pw1 + pw2);
            (pw0 * inv_sum).store_slice(g0);
            (pw1 * inv_sum).store_slice(g1);
            (pw2 * inv_sum).store_slice(g2);
        } else {
            b0.store_slice(g0);
            b1.store_slice(g1);
            b2.store_slice(g2);
        }
    }
}

#[cfg(test)]
mod tests {
    //! [`RunWeights::fill`] on lanes against the per-pixel weights it stands in for: each
    //! pixel's `setup.weights(e)` pushed one at a time and then finished, bit for bit, over
    //! edge functions of every size up to and past the split's limit, for runs of every
    //! length (whole groups of eight and tails) and both interpolations.

    use proptest::prelude::*;

    use super::*;
    use crate::lanes::levels_to_test;

    /// A triangle whose rows step its edge functions by `-256 * (y2 - y1)`,
    /// `-256 * (y0 - y2)` and `-256 * (y1 - y0)`.
    fn setup(y: [i64; 3], inv_area: f32, inv_w: [f32; 3]) -> TriangleSetup {
        TriangleSetup {
            x: [0; 3],
            y,
            z: [0.0; 3],
            inv_w,
            inv_area,
            triangle: 0,
            swapped: false,
            fan: 0,
            min_x: 0,
            max_x: 0,
            min_y: 0,
            max_y: 0,
        }
    }

    /// The weights of a run pushed pixel by pixel and finished: the reference.
    fn pushed(
        level: Level,
        s: &TriangleSetup,
        e: [i64; 3],
        len: usize,
        interpolation: Interpolation,
    ) -> RunWeights {
        let step = s.edge_steps();
        let mut weights = RunWeights::default();
        let mut e = e;
        for _ in 0..len {
            weights.push(s.weights(e));
            e = [0, 1, 2].map(|k| e[k] + step[k]);
        }
        weights.finish(level, s.inv_w, interpolation);
        weights
    }

    fn assert_fill_is_pushed(s: &TriangleSetup, e: [i64; 3], len: usize) {
        for level in levels_to_test() {
            for interpolation in [Interpolation::Perspective, Interpolation::Affine] {
                let expected = pushed(level, s, e, len, interpolation);
                // A used buffer, longer than the run, as the shading pass hands it over.
                let mut filled = pushed(level, s, e, len + 13, interpolation);
                filled.fill(level, s, e, len, interpolation);
                assert_eq!(filled.len(), len);
                for k in 0..3 {
                    let bits = |w: &[f32]| w.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
                    assert_eq!(
                        bits(&filled.w[k]),
                        bits(&expected.w[k]),
                        "corner {k}, e {e:?}, step {:?}, len {len}, {interpolation:?}, {level:?}",
                        s.edge_steps()
                    );
                }
            }
        }
    }

    proptest! {
        #[test]
        fn filled_weights_are_the_pushed_weights_bit_for_bit(
            y in prop::array::uniform3(-(1i64 << 22)..(1i64 << 22)),
            e in prop::array::uniform3(-(1i64 << 46)..(1i64 << 46)),
            len in 1usize..40,
            inv_area in 1e-14f32..1e-3,
            inv_w in prop::array::uniform3(0.01f32..10.0),
        ) {
            assert_fill_is_pushed(&setup(y, inv_area, inv_w), e, len);
        }
    }

    #[test]
    fn filled_weights_round_ties_and_large_edges_as_the_pushed_weights() {
        let s = setup([0, 1, 3], 1.0 / (1u64 << 40) as f32, [1.0, 0.5, 2.0]);
        // Steps of -512, -768 and +256: values crossing 2^24 and 2^25 (where f32 starts
        // rounding, and where its ties fall), crossing zero, near the split's limit, and
        // past it (the per-pixel road).
        for base in [
            (1 << 24) - 2000,
            (1 << 25) + 1,
            -(1 << 25) - 3,
            -700,
            SPLIT_LIMIT - 5000,
            -SPLIT_LIMIT + 5000,
            SPLIT_LIMIT + 1,
            i64::MAX / 4,
        ] {
            for len in [1, 7, 8, 9, 17] {
                assert_fill_is_pushed(&s, [base, -base, base / 3 + 1], len);
            }
        }
    }
}
