//! The shading pass: the fragment stage once per pixel the visibility buffer says is
//! covered, into a [`Target`], from the nearest triangle's exact edge functions at that
//! pixel (the weights a forward renderer would use there).

use rayon::prelude::*;

use super::{NO_TRIANGLE, Visibility, ordered};
use crate::color::saturate_rgb;
use crate::mesh::RenderMesh;
use crate::raster::clip::{ClipVertex, clip_polygon};
use crate::raster::pipeline::{Fragment, Pipeline, Varying};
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
                mesh,
                pipeline,
                varyings,
                interpolation,
            ),
            Target::Rgb8 {
                image,
                gamma,
                background,
            } => self.shade_rows(
                rgb8_rows(image, gamma, background),
                mesh,
                pipeline,
                varyings,
                interpolation,
            ),
        }
    }

    /// The shading pass over `rows`, one per row of the frame, top to bottom.
    fn shade_rows<P: Pipeline, R: RowTarget>(
        &self,
        rows: impl IndexedParallelIterator<Item = R>,
        mesh: &RenderMesh,
        pipeline: &P,
        varyings: &[P::Varying],
        interpolation: Interpolation,
    ) {
        let width = self.width as usize;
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
                let tri = mesh.triangles[s.triangle as usize];
                ordered(tri.map(|v| varyings[v as usize]), s)
            }
        };
        rows.zip(self.nearest.par_chunks(width))
            .zip(self.depth.par_chunks(width))
            .enumerate()
            .for_each_init(
                || (Vec::with_capacity(width), Vec::with_capacity(width)),
                |(fragments, colors), (y, ((mut row, nearest), nearest_depth))| {
                    if P::ONE_COLOR_PER_TRIANGLE {
                        // One fragment per run of a triangle's pixels, the run written at
                        // once.
                        let mut x = 0;
                        while x < width {
                            let index = nearest[x];
                            let end = x + nearest[x..].iter().take_while(|&&i| i == index).count();
                            if index == NO_TRIANGLE {
                                row.uncovered(x..end);
                            } else {
                                let triangle = self.setups[index as usize].triangle;
                                let corners = corners_of(index);
                                let frag_coord = glam::Vec2::new(x as f32 + 0.5, y as f32 + 0.5);
                                let color = saturate_rgb(pipeline.fragment(
                                    &corners[0],
                                    triangle,
                                    frag_coord,
                                ));
                                row.covered_run(x..end, color, &nearest_depth[x..end], triangle);
                            }
                            x = end;
                        }
                        return;
                    }
                    // The row in two steps. First the varyings of its covered pixels. The
                    // run of pixels of one triangle being interpolated keeps its corner
                    // varyings, and its edge functions at the next pixel, stepped as the
                    // coverage pass steps them (exact integers: the values `edges_at`
                    // gives).
                    fragments.clear();
                    let mut run: Option<Run<P::Varying>> = None;
                    for (x, &index) in nearest.iter().enumerate() {
                        if index == NO_TRIANGLE {
                            run = None;
                            continue;
                        }
                        let s = &self.setups[index as usize];
                        let current = match &mut run {
                            Some(current) if current.index == index => current,
                            _ => run.insert(Run {
                                index,
                                corners: corners_of(index),
                                edges: s.edges_at(x as u32, y as u32),
                                step: s.edge_steps(),
                            }),
                        };
                        let e = current.edges;
                        current.edges = [0, 1, 2].map(|k| e[k] + current.step[k]);
                        let w = s.varying_weights(s.weights(e), interpolation);
                        let [c0, c1, c2] = &current.corners;
                        let varying = P::Varying::weighted(c0, c1, c2, w);
                        fragments.push(Fragment {
                            x: x as u32,
                            triangle: s.triangle,
                            varying,
                        });
                    }
                    // Then the fragment stage over all of them (one pixel's does not
                    // wait on the last one's: the processor overlaps them, or the shader
                    // runs several at once), and the row written.
                    colors.clear();
                    pipeline.fragment_row(fragments, y as u32, colors);
                    let mut next = 0;
                    for (fragment, &color) in fragments.iter().zip(colors.iter()) {
                        let x = fragment.x as usize;
                        if next < x {
                            row.uncovered(next..x);
                        }
                        let color = saturate_rgb(color);
                        row.covered(x, color, nearest_depth[x], fragment.triangle);
                        next = x + 1;
                    }
                    row.uncovered(next..width);
                },
            );
    }
}

/// A run of adjacent pixels of one triangle in a row of the shading pass.
struct Run<V> {
    index: u32,
    corners: [V; 3],
    /// The edge functions at the next pixel of the row.
    edges: [i64; 3],
    /// Their change from one pixel to the next.
    step: [i64; 3],
}
