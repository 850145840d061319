//! The shading pass: the fragment stage once per pixel the visibility buffer says is
//! covered, into a [`Target`], from the nearest triangle's exact edge functions at that
//! pixel (the weights a forward renderer would use there).

use rayon::prelude::*;

use super::{NO_TRIANGLE, Visibility, ordered};
use crate::color::{Rgb8Encoder, saturate_rgb};
use crate::mesh::RenderMesh;
use crate::raster::clip::{ClipVertex, clip_polygon};
use crate::raster::pipeline::{Fragment, Pipeline, Varying};
use crate::raster::run_colors::RunColors;
use crate::raster::run_rgb8::{LongRun, RunScratch, shade_run_rgb8};
use crate::raster::run_weights::RunWeights;
use crate::raster::setup::TriangleSetup;
use crate::raster::target::{RowTarget, Target, framebuffer_rows, rgb8_rows};
use crate::shading::Interpolation;

impl Visibility {
    /// Runs the fragment stage of `pipeline` once per covered pixel into `target` (every
    /// pixel is written: uncovered ones are cleared, or get the background). `varyings`
    /// are the vertex stage's, one per vertex of `mesh`, whose clip-space positions this
    /// visibility was built from.
    pub fn shade<P: Pipeline>(
        &self,
        target: Target<'_>,
        mesh: &RenderMesh,
        pipeline: &P,
        varyings: &[P::Varying],
        interpolation: Interpolation,
    ) {
        assert_eq!(
            target.size(),
            (self.width, self.height),
            "the target is the size of the visibility it is shaded from"
        );
        if self.width == 0 || self.height == 0 {
            return;
        }
        match target {
            Target::Framebuffer(framebuffer) => self.shade_rows(
                framebuffer_rows(framebuffer),
                |color| color,
                mesh,
                pipeline,
                varyings,
                interpolation,
            ),
            Target::Rgb8 {
                image,
                gamma,
                background,
            } => {
                let encoder = Rgb8Encoder::new(gamma);
                self.shade_rows(
                    rgb8_rows(image, encoder, background),
                    move |color| encoder.encode(color),
                    mesh,
                    pipeline,
                    varyings,
                    interpolation,
                )
            }
        }
    }

    /// The shading pass over `rows`, one per row of the frame, top to bottom; `store`
    /// converts a clamped linear colour to what the rows store.
    fn shade_rows<P: Pipeline, R: RowTarget>(
        &self,
        rows: impl IndexedParallelIterator<Item = R>,
        store: impl Fn(glam::Vec3) -> R::Stored + Sync,
        mesh: &RenderMesh,
        pipeline: &P,
        varyings: &[P::Varying],
        interpolation: Interpolation,
    ) {
        let width = self.width as usize;
        let run_lanes = pipeline.run_lanes();
        let affine = interpolation == Interpolation::Affine;
        // Corner varyings of the clipped triangles: the clipper run again, with varyings.
        let clipped: Vec<[P::Varying; 3]> = self
            .clipped
            .par_iter()
            .map(|&i| {
                let s = &self.setups[i as usize];
                let input = mesh.triangles[s.triangle as usize].map(|v| ClipVertex {
                    clip: self.clip[v as usize],
                    varying: varyings[v as usize],
                });
                let polygon = clip_polygon(&input, affine);
                let k = usize::from(s.fan);
                ordered(
                    [polygon[0], polygon[k], polygon[k + 1]].map(|c| c.varying),
                    s,
                )
            })
            .collect();
        let corners_of = |index: u32| -> [P::Varying; 3] {
            let s = &self.setups[index as usize];
            if s.fan > 0 {
                let slot = self.clipped.partition_point(|&c| c < index);
                clipped[slot]
            } else {
                // The vertex indices put in order, then their varyings read.
                ordered(mesh.triangles[s.triangle as usize], s).map(|v| varyings[v as usize])
            }
        };
        // The corner varyings of every set-up triangle, gathered once before the pass, for
        // a shader with a fragment per pixel: a run reads its triangle's from one place
        // instead of following its setup to the mesh's triangle and on to the vertices'
        // varyings, a chain of loads each run waited on (about 5% of a Gouraud frame).
        let corners: Vec<[P::Varying; 3]> = if P::ONE_COLOR_PER_TRIANGLE {
            Vec::new()
        } else {
            (0..self.setups.len() as u32)
                .into_par_iter()
                .map(corners_of)
                .collect()
        };
        // A flat shader's colour of each set-up triangle, as the rows store it, and its
        // render-mesh triangle: all a run of its pixels needs.
        let flat: Vec<(R::Stored, u32)> = if P::ONE_COLOR_PER_TRIANGLE {
            self.setups
                .par_iter()
                .enumerate()
                .map(|(index, s)| {
                    let corners = corners_of(index as u32);
                    let frag_coord = glam::Vec2::new(s.min_x as f32 + 0.5, s.min_y as f32 + 0.5);
                    let color =
                        saturate_rgb(pipeline.fragment(&corners[0], s.triangle, frag_coord));
                    (store(color), s.triangle)
                })
                .collect()
        } else {
            Vec::new()
        };
        // The depths of a row's covered pixels, for a target that stores them: the depth
        // test's, from each run's triangle.
        let row_depths = |y: usize, x: usize, end: usize, s: &TriangleSetup, depths: &mut [f32]| {
            if R::STORES_DEPTH {
                depths_along_row(s, y as u32, x as u32, &mut depths[x..end]);
            }
        };
        rows.zip(self.nearest.par_chunks(width))
            .enumerate()
            .for_each_init(
                || {
                    (
                        Vec::with_capacity(width),
                        RunColors::default(),
                        RunWeights::default(),
                        RunColors::default(),
                        vec![1.0f32; width],
                        RunScratch::default(),
                    )
                },
                |(fragments, colors, weights, run_colors, nearest_depth, scratch),
                 (y, (mut row, nearest))| {
                    if P::ONE_COLOR_PER_TRIANGLE {
                        // Each run of a triangle's pixels written at once, in the colour
                        // its one fragment gave (into 8-bit codes, sixteen pixels at a
                        // time: what spills past a run's end the runs after it overwrite).
                        let mut x = 0;
                        while x < width {
                            let index = nearest[x];
                            let end = run_end(nearest, x);
                            if index == NO_TRIANGLE {
                                row.uncovered(x..end);
                            } else {
                                let (color, triangle) = flat[index as usize];
                                row_depths(y, x, end, &self.setups[index as usize], nearest_depth);
                                row.covered_run(x..end, color, &nearest_depth[x..end], triangle);
                            }
                            x = end;
                        }
                        return;
                    }
                    // The row run by run. Long runs of one triangle's pixels are shaded
                    // at once on lanes, if the shader has them; the pixels of short ones
                    // are interpolated one at a time, kept, and shaded together at the
                    // end of the row (one pixel's fragment stage does not wait on the
                    // last one's: the processor overlaps them, or the shader runs several
                    // at once). A run's edge functions are stepped from pixel to pixel
                    // (exact integers: the values `edges_at` gives).
                    fragments.clear();
                    let mut x = 0;
                    while x < width {
                        let index = nearest[x];
                        let end = run_end(nearest, x);
                        if index == NO_TRIANGLE {
                            row.uncovered(x..end);
                            x = end;
                            continue;
                        }
                        let s = &self.setups[index as usize];
                        row_depths(y, x, end, s, nearest_depth);
                        let corners = &corners[index as usize];
                        let step = s.edge_steps();
                        let mut e = s.edges_at(x as u32, y as u32);
                        match run_lanes {
                            Some(level) if end - x >= LONG_RUN => {
                                // Into 8-bit codes straight from the lanes, where it can.
                                // This may write up to seven pixels past the run: every
                                // later pixel of the row is written after it, below.
                                if let (Some(edges), Some((pixels, encoder))) =
                                    (s.run_edges(e, end - x), row.rgb8())
                                    && shade_run_rgb8(
                                        level,
                                        &LongRun {
                                            pipeline,
                                            corners,
                                            edges,
                                            perspective: !affine,
                                        },
                                        (&mut pixels[3 * x..], encoder),
                                        scratch,
                                    )
                                {
                                    x = end;
                                    continue;
                                }
                                s.run_weights(level, e, end - x, interpolation, weights);
                                run_colors.clear();
                                pipeline.fragment_run(
                                    corners,
                                    s.triangle,
                                    weights,
                                    (x as u32, y as u32),
                                    run_colors,
                                );
                                row.covered_span(
                                    level,
                                    x,
                                    run_colors,
                                    &nearest_depth[x..end],
                                    s.triangle,
                                );
                            }
                            _ => {
                                let [c0, c1, c2] = corners;
                                for px in x..end {
                                    let w = s.varying_weights(s.weights(e), interpolation);
                                    e = [0, 1, 2].map(|k| e[k] + step[k]);
                                    fragments.push(Fragment {
                                        x: px as u32,
                                        triangle: s.triangle,
                                        varying: P::Varying::weighted(c0, c1, c2, w),
                                    });
                                }
                            }
                        }
                        x = end;
                    }
                    colors.clear();
                    pipeline.fragment_row(fragments, y as u32, colors);
                    row.covered_pixels(run_lanes, fragments, colors, nearest_depth);
                },
            );
    }
}

/// Into `depths`, the depth test's depth ([`TriangleSetup::depth_along_span`]) at each
/// pixel of triangle `s`'s row `y` from column `x` on, one per entry: what the coverage
/// pass compared there, for a target that stores the depth (the coverage pass keeps no
/// depth buffer for the frame). Every pixel must lie in the row's span of covered pixels.
fn depths_along_row(s: &TriangleSetup, y: u32, x: u32, depths: &mut [f32]) {
    let (x0, _, e) = s
        .row_span(y, s.biases(), s.edge_steps())
        .expect("a covered pixel lies in its row's span");
    let first = s.depth(s.weights(e));
    for (i, depth) in depths.iter_mut().enumerate() {
        *depth = s.depth_along_span(first, (x - x0 + i as u32) as f32);
    }
}

/// The end of the run of pixels from `x` on that show what pixel `x` shows: the first
/// pixel after `x` in `nearest` (a row of the visibility buffer) with another triangle (or
/// none), or the row's end. Eight pixels are compared at a time, into a mask whose
/// first set bit is the run's end, instead of one comparison and branch per pixel.
#[inline]
fn run_end(nearest: &[u32], x: usize) -> usize {
    let index = nearest[x];
    let mut end = x + 1;
    while let Some(eight) = nearest.get(end..end + 8) {
        let other = eight
            .iter()
            .enumerate()
            .fold(0u32, |mask, (k, &i)| mask | (u32::from(i != index) << k));
        if other != 0 {
            return end + other.trailing_zeros() as usize;
        }
        end += 8;
    }
    end + nearest[end..].iter().take_while(|&&i| i == index).count()
}

/// The shortest run of one triangle's pixels in a row that the shading pass shades on
/// lanes (into the 8-bit image in one call, `raster::run_rgb8`, where it can, else with
/// [`Pipeline::fragment_run`]) rather than one pixel at a time.
const LONG_RUN: usize = 8;

#[cfg(test)]
mod tests {
    use super::run_end;

    /// `run_end` finds the end a pixel-by-pixel scan finds, from every start, in rows of
    /// every length to 40 whose runs have every length from 1 to 20 (so that runs end in
    /// each lane of the eight compared at once, in the tail, and at the row's end).
    #[test]
    fn run_end_is_where_the_pixel_by_pixel_scan_ends() {
        let mut state = 0x9e37_79b9_u32;
        let mut random = move |below: u32| {
            state ^= state << 13;
            state ^= state >> 17;
            state ^= state << 5;
            state % below
        };
        for len in 1..=40 {
            for _ in 0..200 {
                let mut row = Vec::with_capacity(len);
                while row.len() < len {
                    let value = random(4);
                    let run = 1 + random(20) as usize;
                    row.extend(std::iter::repeat_n(value, run.min(len - row.len())));
                }
                for x in 0..len {
                    let scanned = x + row[x..].iter().take_while(|&&i| i == row[x]).count();
                    assert_eq!(run_end(&row, x), scanned, "row {row:?}, from {x}");
                }
            }
        }
    }
}
