//! The weights of a run of adjacent pixels of one triangle in a row, kept as a structure
//! of arrays (one array per corner), so that a shader's fragment stage can blend its
//! varyings and shade eight of the run's pixels at a time ([`super::Pipeline::fragment_run`]).
//! The shading pass takes this road for long runs, where a triangle covers many pixels of
//! a row; short runs go one pixel at a time.

use fearless_simd::prelude::*;
use fearless_simd::{Level, f32x8};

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
