//! The weights of a run of adjacent pixels of one triangle in a row, kept as a structure
//! of arrays (one array per corner), so that a shader's fragment stage can blend its
//! varyings and shade eight of the run's pixels at a time ([`super::Pipeline::fragment_run`]).
//! The shading pass takes this road for long runs, where a triangle covers many pixels of
//! a row, except those it shades into the 8-bit image in one call on AVX2
//! (`raster::run_rgb8`, with `group_weights`, the same weights a group at a time);
//! short runs go one pixel at a time.

use fearless_simd::prelude::*;
use fearless_simd::{Level, f32x8, i32x8};

use super::edge_lanes::{self, edge_lanes, lane_numbers, split};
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

    /// Replaces the run with the `edges.len` pixels of a triangle's row whose edge
    /// functions `edges` gives, and turns their screen-space weights into the weights the
    /// varyings are blended with, eight pixels at a time: the same weights, to the last
    /// bit, as [`RunWeights::push`] of each pixel's screen weights (`e as f32 *
    /// inv_area`) and then [`RunWeights::finish`]. The edge functions must be ones that
    /// [`edge_lanes`] converts exactly ([`edge_lanes::fit`]; `TriangleSetup::run_weights`
    /// goes one pixel at a time where they are not).
    pub(super) fn fill(&mut self, level: Level, edges: &RunEdges, interpolation: Interpolation) {
        debug_assert!(edge_lanes::fit(edges.e, edges.step, edges.len));
        let padded = edges.len.next_multiple_of(8);
        for w in &mut self.w {
            // Every element is written below: only the ones the buffer lacks are zeroed.
            w.truncate(padded);
            w.resize(padded, 0.0);
        }
        self.len = edges.len;
        let perspective = interpolation == Interpolation::Perspective;
        fearless_simd::dispatch!(level, simd => fill_lanes(simd, &mut self.w, edges, perspective));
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

/// A run of a triangle's pixels in a row, for [`RunWeights::fill`]: the edge functions at
/// its first pixel, their steps from pixel to pixel, and the triangle's constants.
#[derive(Clone, Copy, Debug)]
pub(super) struct RunEdges {
    pub e: [i64; 3],
    pub step: [i64; 3],
    /// The number of pixels.
    pub len: usize,
    /// The inverse of twice the triangle's area in fixed point.
    pub inv_area: f32,
    /// 1/w of each corner.
    pub inv_w: [f32; 3],
}

/// [`RunWeights::fill`]'s weights, eight pixels at a time, into `w` (already the padded
/// length): [`group_weights`] of each group. Lanes past the run's last pixel repeat its
/// weights.
#[inline(always)]
fn fill_lanes<S: Simd>(simd: S, w: &mut [Vec<f32>; 3], edges: &RunEdges, perspective: bool) {
    let steps = GroupSteps::new(simd, edges);
    let [w0, w1, w2] = w;
    for (group, ((g0, g1), g2)) in w0
        .chunks_exact_mut(8)
        .zip(w1.chunks_exact_mut(8))
        .zip(w2.chunks_exact_mut(8))
        .enumerate()
    {
        let [b0, b1, b2] = group_weights(simd, edges, &steps, 8 * group, perspective);
        b0.store_slice(g0);
        b1.store_slice(g1);
        b2.store_slice(g2);
    }
}

/// What [`group_weights`] needs of a run beyond its edges, made once per run: each
/// edge's step split for [`edge_lanes`], and the lane numbers.
pub(super) struct GroupSteps<S: Simd> {
    step_split: [(i32, i32); 3],
    lane: i32x8<S>,
}

impl<S: Simd> GroupSteps<S> {
    #[inline(always)]
    pub(super) fn new(simd: S, edges: &RunEdges) -> Self {
        Self {
            step_split: edges.step.map(split),
            lane: lane_numbers(simd),
        }
    }
}

/// The varying weights of the eight pixels of run `edges` from pixel `first` on: each
/// pixel's `e as f32 * inv_area`, then, for perspective-correct interpolation, the
/// operations of [`perspective_correct`]. Lanes past the run's last pixel repeat its
/// weights.
#[inline(always)]
pub(super) fn group_weights<S: Simd>(
    simd: S,
    edges: &RunEdges,
    steps: &GroupSteps<S>,
    first: usize,
    perspective: bool,
) -> [f32x8<S>; 3] {
    let RunEdges {
        e,
        step,
        len,
        inv_area,
        inv_w,
    } = *edges;
    let last_lane = (len - first - 1).min(7) as i32;
    let j = steps.lane.min(i32x8::splat(simd, last_lane));
    let at = first as i64;
    let b0 = edge_lanes(simd, e[0] + at * step[0], steps.step_split[0], j) * inv_area;
    let b1 = edge_lanes(simd, e[1] + at * step[1], steps.step_split[1], j) * inv_area;
    let b2 = edge_lanes(simd, e[2] + at * step[2], steps.step_split[2], j) * inv_area;
    if perspective {
        let pw0 = b0 * inv_w[0];
        let pw1 = b1 * inv_w[1];
        let pw2 = b2 * inv_w[2];
        let inv_sum = 1.0 / (pw0 + pw1 + pw2);
        [pw0 * inv_sum, pw1 * inv_sum, pw2 * inv_sum]
    } else {
        [b0, b1, b2]
    }
}
