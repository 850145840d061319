//! A long run of one triangle's pixels in a row, shaded and encoded to 8-bit sRGB on
//! AVX2's lanes in one call: a chunk of up to 64 pixels at a time, its groups of eight
//! first weighted ([`group_weights`]), then shaded ([`Pipeline::fragment_lanes`]), then
//! encoded ([`srgb_group`]), through a small scratch that stays in the core's cache. The
//! same codes, to the bit, as the run's weights ([`super::RunWeights::fill`]), its fragment
//! stage ([`Pipeline::fragment_run`]) and its encode
//! ([`crate::lanes::encode::encode_rgb8_run`]) one after the other, which go through
//! growable arrays, three calls and a table encode of the last few pixels per run.
//!
//! The three passes over a chunk are loops of their own: one loop doing all three for each
//! group held too many constants for the registers (the lighting's, the curve's) and was
//! the slower. A run whose length is not a multiple of eight ends in a group of fewer
//! pixels: it is encoded on the lanes too, and its 24 bytes are stored whole where the row
//! has room for them. The bytes past the run belong to pixels the shading pass writes
//! later (it goes left to right, and the pixels of short runs last), so nothing shows them.

// Off x86 no run takes this road (the encode's lanes are AVX2's alone).
#![cfg_attr(
    not(any(target_arch = "x86", target_arch = "x86_64")),
    allow(dead_code, unused_imports, unused_variables)
)]

use fearless_simd::prelude::*;
use fearless_simd::{Level, f32x8};

use super::pipeline::Pipeline;
use super::run_weights::{GroupSteps, RunEdges, group_weights};
use crate::color::{Gamma, Rgb8Encoder};
#[cfg(any(target_arch = "x86", target_arch = "x86_64"))]
use crate::lanes::encode::{srgb_group, table_where_near};
use crate::lanes::illumination::Vec3x8;

/// Groups of eight shaded before they are encoded.
const CHUNK: usize = 8;

/// Where a chunk of a run's groups keep their weights and then their colours between
/// the passes over them, kept from run to run.
#[derive(Clone, Debug, Default)]
pub(super) struct RunScratch {
    weights: [[[f32; 8]; 3]; CHUNK],
    colors: [[[f32; 8]; 3]; CHUNK],
}

/// A long run of one triangle's pixels in a row, to shade.
pub(super) struct LongRun<'a, P: Pipeline> {
    /// The shader.
    pub pipeline: &'a P,
    /// The triangle's corner varyings.
    pub corners: &'a [P::Varying; 3],
    /// Its edge functions.
    pub edges: RunEdges,
    /// Whether the weights are perspective-correct.
    pub perspective: bool,
}

/// Shades `run` and encodes it with `row.1` into `row.0`, the row's bytes from the run's
/// first pixel to the row's end (three a pixel), bytes past the run included (see the
/// module's notes). Returns whether it did: only on AVX2, for sRGB, and for a shader with
/// a fragment stage on lanes (else the caller takes the road of arrays).
pub(super) fn shade_run_rgb8<P: Pipeline>(
    level: Level,
    run: &LongRun<'_, P>,
    (row, encoder): (&mut [u8], Rgb8Encoder),
    scratch: &mut RunScratch,
) -> bool {
    #[cfg(any(target_arch = "x86", target_arch = "x86_64"))]
    if encoder.gamma() == Gamma::Srgb
        && let Some(avx2) = level.as_avx2()
    {
        return avx2.vectorize(
            #[inline(always)]
            || shade_run_avx2(avx2, run, (row, encoder), scratch),
        );
    }
    false
}

/// [`shade_run_rgb8`] on AVX2.
#[cfg(any(target_arch = "x86", target_arch = "x86_64"))]
#[inline(always)]
fn shade_run_avx2<P: Pipeline>(
    avx2: fearless_simd::Avx2,
    run: &LongRun<'_, P>,
    (row, encoder): (&mut [u8], Rgb8Encoder),
    scratch: &mut RunScratch,
) -> bool {
    let LongRun {
        pipeline,
        corners,
        ref edges,
        perspective,
    } = *run;
    assert!(row.len() >= 3 * edges.len, "the row holds the run");
    let steps = GroupSteps::new(avx2, edges);
    let RunScratch { weights, colors } = scratch;
    for chunk in (0..edges.len).step_by(8 * CHUNK) {
        let groups = (edges.len - chunk).div_ceil(8).min(CHUNK);
        for (g, w) in weights.iter_mut().enumerate().take(groups) {
            let lanes = group_weights(avx2, edges, &steps, chunk + 8 * g, perspective);
            for (k, lane) in lanes.iter().enumerate() {
                lane.store_slice(&mut w[k]);
            }
        }
        for (color, w) in colors.iter_mut().zip(&*weights).take(groups) {
            // Plain loads, not a closure: a closure is not compiled for the lanes'
            // instruction set unless it happens to be inlined.
            let w = [
                f32x8::from_slice(avx2, &w[0]),
                f32x8::from_slice(avx2, &w[1]),
                f32x8::from_slice(avx2, &w[2]),
            ];
            let Some(c) = pipeline.fragment_lanes(avx2, corners, w) else {
                return false;
            };
            c.x.store_slice(&mut color[0]);
            c.y.store_slice(&mut color[1]);
            c.z.store_slice(&mut color[2]);
        }
        for (g, color) in colors.iter().enumerate().take(groups) {
            let first = chunk + 8 * g;
            let color = Vec3x8 {
                x: f32x8::from_slice(avx2, &color[0]),
                y: f32x8::from_slice(avx2, &color[1]),
                z: f32x8::from_slice(avx2, &color[2]),
            };
            let (bytes, near) = srgb_group(avx2, &color);
            let n = (edges.len - first).min(8);
            let at = 3 * first;
            if let Some(whole) = row.get_mut(at..at + 24) {
                whole.copy_from_slice(&bytes.as_slice()[..24]);
            } else {
                row[at..at + 3 * n].copy_from_slice(&bytes.as_slice()[..3 * n]);
            }
            table_where_near(avx2, encoder, &color, near, &mut row[at..at + 3 * n]);
        }
    }
    true
}
