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

#[cfg(all(test, any(target_arch = "x86", target_arch = "x86_64")))]
mod tests {
    //! A run shaded into the 8-bit row in one call against the road of arrays (the run's
    //! weights, its fragment stage and its encode one after the other), for Gouraud and
    //! Phong, both interpolations, runs of 8 to 40 pixels from every column of a row, so
    //! that runs end in every lane, in the middle of the row and at its very end.

    use glam::Vec3;

    use super::*;
    use crate::color::Rgb8Encoder;
    use crate::lanes::FragmentStage;
    use crate::lanes::encode::encode_rgb8_run;
    use crate::raster::run_colors::RunColors;
    use crate::raster::run_weights::RunWeights;
    use crate::raster::shaders::{FrameUniforms, GouraudShader, PhongShader};
    use crate::render::PreparedMesh;
    use crate::scene::Scene;
    use crate::shading::Interpolation;

    /// The pixels of a row; the bytes the run must leave alone hold this.
    const ROW: usize = 50;
    const UNTOUCHED: u8 = 0xab;

    /// A run of `len` pixels across a triangle whose corners are at different depths:
    /// edge functions that sum to twice its area, as a row of its pixels sees them.
    fn edges(len: usize) -> RunEdges {
        RunEdges {
            e: [700_000, 150_000, 198_576],
            step: [-9_000, 6_500, 2_500],
            len,
            inv_area: 1.0 / 1_048_576.0,
            inv_w: [1.3, 0.4, 2.1],
        }
    }

    /// The run through the road of arrays: its three bytes a pixel.
    fn through_arrays<P: Pipeline>(
        level: Level,
        pipeline: &P,
        corners: &[P::Varying; 3],
        edges: &RunEdges,
        interpolation: Interpolation,
    ) -> Vec<u8> {
        let mut weights = RunWeights::default();
        weights.fill(level, edges, interpolation);
        let mut colors = RunColors::default();
        pipeline.fragment_run(corners, 0, &weights, (0, 0), &mut colors);
        let mut out = vec![0; 3 * edges.len];

        encode_rgb8_run(level, Rgb8Encoder::new(Gamma::Srgb), &colors, &mut out);
        out
    }

    fn assert_one_call_encodes_what_the_arrays_do<P: Pipeline>(
        label: &str,
        level: Level,
        pipeline: &P,
        corners: &[P::Varying; 3],
    ) {
        for interpolation in [Interpolation::Perspective, Interpolation::Affine] {
            for len in 8..=40 {
                let edges = edges(len);
                let expected = through_arrays(level, pipeline, corners, &edges, interpolation);
                for x in 0..=ROW - len {
                    let mut row = [UNTOUCHED; 3 * ROW];
                    let run = LongRun {
                        pipeline,
                        corners,
                        edges,
                        perspective: interpolation == Interpolation::Perspective,
                    };
                    let encoder = Rgb8Encoder::new(Gamma::Srgb);
                    let mut scratch = RunScratch::default();
                    assert!(
                        shade_run_rgb8(level, &run, (&mut row[3 * x..], encoder), &mut scratch),
                        "{label}: AVX2 and sRGB take the one call"
                    );
                    let at = 3 * x..3 * (x + len);
                    assert_eq!(
                        row[at.clone()],
                        expected[..],
                        "{label} {interpolation:?}: a run of {len} from column {x}"
                    );
                    assert!(
                        row[..at.start].iter().all(|&b| b == UNTOUCHED),
                        "{label}: the pixels before the run are left alone"
                    );
                }
            }
        }
    }

    #[test]
    fn one_call_encodes_the_codes_of_the_road_of_arrays() {
        let Some(level) = FragmentStage::detect()
            .level()
            .filter(|l| l.as_avx2().is_some())
        else {
            eprintln!("no AVX2 on this machine: no run takes the one call");
            return;
        };
        let scene = Scene::default().in_render_space();
        let prepared = PreparedMesh::new(&scene).unwrap();
        let mesh = &prepared.render_mesh;
        let lighting = scene.lighting();
        let u = FrameUniforms::new(&scene.camera, 1.0, &scene.material, &lighting);
        // Colours past both ends of [0, 1] too, which the encode clamps.
        let colors = [
            Vec3::new(1.4, 0.1, -0.2),
            Vec3::new(0.2, 0.8, 0.05),
            Vec3::new(0.0031, 0.5, 1.0),
        ];
        let gouraud = GouraudShader::new(mesh, &u);
        assert_one_call_encodes_what_the_arrays_do("Gouraud", level, &gouraud, &colors);
        for renormalize in [true, false] {
            let phong = PhongShader::new(mesh, &u, renormalize);
            let corners = [0, 1, 2].map(|k| phong.vertex(mesh.triangles[0][k]).1);
            assert_one_call_encodes_what_the_arrays_do("Phong", level, &phong, &corners);
        }
    }
}
