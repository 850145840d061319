//! The visibility buffer: which triangle is nearest at each pixel, found once for the
//! whole frame, and the shading of each visible pixel from it (deferred shading).
//!
//! The coverage pass rasterizes geometry only: edge functions, the top-left rule and the
//! depth test (each band of rows against a depth buffer of its own), writing a triangle
//! index per pixel. The shading pass then runs
//! the fragment stage once per covered pixel, recomputing that triangle's exact (integer)
//! edge functions at the pixel for its weights. The image is bit for bit the one a
//! depth-tested forward renderer draws (the same winner at every pixel: the nearest, the
//! first submitted on a tie; the same weights), but no fragment hidden by a nearer one is
//! shaded, and panels that differ only in shading (flat, Gouraud and Phong of one mesh from
//! one camera) share one coverage pass. The coverage pass is in `cover.rs` (its depth test in
//! `depth_test.rs`), the shading pass in `shade.rs`.

mod cover;
mod depth_test;
mod shade;

use glam::Vec4;
use rayon::prelude::*;

use cover::cover;

use super::clip::{ClipVertex, clip_polygon, inside_clip_volume};
use super::framebuffer::NO_TRIANGLE;
use super::setup::{TriangleSetup, setup};
use crate::mesh::RenderMesh;

/// Coverage and depth of one frame's geometry, and what they were computed from.
pub struct Visibility {
    /// The frame's width, in pixels.
    pub width: u32,
    /// The frame's height, in pixels.
    pub height: u32,
    /// The triangles after clipping and setup, in submission order.
    setups: Vec<TriangleSetup>,
    /// Indices into `setups` of the triangles the clipper cut, ascending.
    clipped: Vec<u32>,
    /// Per pixel, row by row: the index into `setups` of the nearest triangle, or
    /// [`NO_TRIANGLE`]. (The depth test's depths live only in each band's rows while the
    /// band is rasterized; a target that stores depth gets the nearest triangle's depth
    /// again from its setup, the same value: `shade.rs`'s `depths_along_row`.)
    nearest: Vec<u32>,
    /// What the geometry was computed from: clip-space vertices, triangles, culling.
    clip: Vec<Vec4>,
    triangles: Vec<[u32; 3]>,
    cull_back_faces: bool,
    /// Set by [`Visibility::forget`]: of no geometry.
    stale: bool,
}

impl Visibility {
    /// Clips, sets up and rasterizes the triangles of `mesh` with the clip-space vertex
    /// positions `clip` (the vertex stage's) into a `width` x `height` frame.
    #[must_use]
    pub fn new(
        mesh: &RenderMesh,
        clip: Vec<Vec4>,
        width: u32,
        height: u32,
        cull_back_faces: bool,
    ) -> Self {
        let mut visibility = Self {
            width,
            height,
            setups: Vec::new(),
            clipped: Vec::new(),
            nearest: Vec::new(),
            clip: Vec::new(),
            triangles: Vec::new(),
            cull_back_faces,
            stale: false,
        };
        visibility.rebuild(mesh, clip, width, height, cull_back_faces);
        visibility
    }

    /// [`Visibility::new`] in place: the same result, in this one's buffers (a frame at
    /// 1024x1024 needs 4 MB for the triangle indices alone, which fresh allocations pay for
    /// again in page faults every frame).
    pub fn rebuild(
        &mut self,
        mesh: &RenderMesh,
        clip: Vec<Vec4>,
        width: u32,
        height: u32,
        cull_back_faces: bool,
    ) {
        self.setups.clear();
        if width > 0 && height > 0 {
            self.setups
                .par_extend(
                    mesh.triangles
                        .par_iter()
                        .enumerate()
                        .flat_map_iter(|(t, tri)| {
                            let input = tri.map(|i| ClipVertex {
                                clip: clip[i as usize],
                                varying: (),
                            });
                            let t = t as u32;
                            // Most triangles need no clipping, and no polygon.
                            let (unclipped, polygon) = if inside_clip_volume(&input) {
                                (
                                    setup(&input, t, 0, width, height, cull_back_faces),
                                    Vec::new(),
                                )
                            } else {
                                (None, clip_polygon(&input, false))
                            };
                            let fan = (1..polygon.len().saturating_sub(1)).filter_map(move |k| {
                                let corners = [polygon[0], polygon[k], polygon[k + 1]];
                                setup(&corners, t, k as u8, width, height, cull_back_faces)
                            });
                            unclipped.into_iter().chain(fan)
                        }),
                );
        }
        self.clipped.clear();
        let setups = &self.setups;
        self.clipped
            .extend((0..setups.len() as u32).filter(|&i| setups[i as usize].fan > 0));
        cover(&self.setups, width, height, &mut self.nearest);
        self.width = width;
        self.height = height;
        self.clip = clip;
        self.triangles.clear();
        self.triangles.extend_from_slice(&mesh.triangles);
        self.cull_back_faces = cull_back_faces;
        self.stale = false;
    }

    /// Marks this visibility as of no geometry: the next frame rasterizes its coverage
    /// again (in these buffers, with [`Visibility::rebuild`]).
    pub fn forget(&mut self) {
        self.stale = true;
    }

    /// Whether this is the visibility of `mesh` with these clip-space vertices, at this
    /// size, with this culling: then any pipeline with these vertices may shade from it.
    #[must_use]
    pub fn is_of(
        &self,
        mesh: &RenderMesh,
        clip: &[Vec4],
        width: u32,
        height: u32,
        cull_back_faces: bool,
    ) -> bool {
        self.width == width
            && self.height == height
            && self.cull_back_faces == cull_back_faces
            && !self.stale
            && self.clip == clip
            && self.triangles == mesh.triangles
    }

    /// Which pixels a triangle covers, row by row.
    #[must_use]
    pub fn coverage_mask(&self) -> Vec<bool> {
        self.nearest.par_iter().map(|&i| i != NO_TRIANGLE).collect()
    }
}

/// Corners (varyings, or vertex indices) in the order the setup put them in. Chosen by
/// index, not by a branch: whether the next run's triangle was swapped is as good as
/// random, and a branch mispredicted at every run cost about 5% of a Gouraud frame.
fn ordered<V: Copy>(corners: [V; 3], s: &TriangleSetup) -> [V; 3] {
    let swap = usize::from(s.swapped);
    [corners[0], corners[1 + swap], corners[2 - swap]]
}

#[cfg(test)]
mod tests {
    //! The deferred path against the forward renderer it replaced: the same pipeline
    //! stages and the same depth (`TriangleSetup::depth_along_span`, whose agreement with
    //! the weights' depth the setup's tests check), but each fragment shaded as soon as it
    //! passes the depth test. Equal framebuffers, bit for bit, prove that the visibility
    //! buffer changes no image.

    use glam::Vec2;

    use super::*;
    use crate::color::{Gamma, saturate_rgb};
    use crate::image::Rgb8Image;
    use crate::raster::pipeline::{Pipeline, Varying};
    use crate::raster::target::Target;
    use crate::raster::{FlatShader, FrameUniforms, GouraudShader, PhongShader, rasterize};
    use crate::raster::{Framebuffer, rasterize_shared};
    use crate::render::PreparedMesh;
    use crate::scene::Scene;
    use crate::shading::Interpolation;
    use crate::shading::ShadingOptions;

    /// The forward renderer: per triangle, per covered pixel, depth test then shade.
    fn forward<P: Pipeline>(
        mesh: &RenderMesh,
        pipeline: &P,
        options: &ShadingOptions,
        width: u32,
        height: u32,
    ) -> Framebuffer {
        let mut fb = Framebuffer::new(width, height);
        let vertices: Vec<ClipVertex<P::Varying>> = (0..mesh.vertex_count() as u32)
            .map(|i| {
                let (clip, varying) = pipeline.vertex(i);
                ClipVertex { clip, varying }
            })
            .collect();
        let affine = options.interpolation == Interpolation::Affine;
        for (t, tri) in mesh.triangles.iter().enumerate() {
            let input = tri.map(|i| vertices[i as usize]);
            let polygon = clip_polygon(&input, affine);
            for k in 1..polygon.len().saturating_sub(1) {
                let corners = [polygon[0], polygon[k], polygon[k + 1]];
                let Some(s) = setup(
                    &corners,
                    t as u32,
                    0,
                    width,
                    height,
                    options.cull_back_faces,
                ) else {
                    continue;
                };
                let varyings = ordered(corners.map(|c| c.varying), &s);
                let bias = s.biases();
                for y in s.min_y..=s.max_y {
                    // The depth test's depth: stepped from the first pixel of the row's
                    // span.
                    let first = s
                        .row_span(y, bias, s.edge_steps())
                        .map(|(x0, _, e)| (x0, s.depth(s.weights(e))));
                    for x in s.min_x..=s.max_x {
                        let e = s.edges_at(x, y);
                        if (0..3).any(|j| e[j] + bias[j] < 0) {
                            continue;
                        }
                        let b = s.weights(e);
                        let (x0, first) = first.expect("a covered pixel is in its row's span");
                        let z = s.depth_along_span(first, (x - x0) as f32);
                        let i = (y * width + x) as usize;
                        if z < fb.depth[i] {
                            let w = s.varying_weights(b, options.interpolation);
                            let v =
                                P::Varying::weighted(&varyings[0], &varyings[1], &varyings[2], w);
                            let frag = Vec2::new(x as f32 + 0.5, y as f32 + 0.5);
                            fb.depth[i] = z;
                            fb.color[i] = saturate_rgb(pipeline.fragment(&v, s.triangle, frag));
                            fb.triangle[i] = s.triangle;
                        }
                    }
                }
            }
        }
        fb
    }

    fn assert_same<P: Pipeline>(
        label: &str,
        mesh: &RenderMesh,
        pipeline: &P,
        options: &ShadingOptions,
        [width, height]: [u32; 2],
    ) -> usize {
        let expected = forward(mesh, pipeline, options, width, height);
        let mut deferred = Framebuffer::new(width, height);
        rasterize(&mut deferred, mesh, pipeline, options);
        assert!(expected == deferred, "{label}: the deferred image differs");
        // The 8-bit target writes exactly what the framebuffer encodes to, background and
        // all, and the visibility's coverage is the framebuffer's.
        for gamma in [Gamma::Srgb, Gamma::None] {
            let background = glam::Vec3::new(0.05, 0.4, 0.9);
            let mut image = Rgb8Image::new(width, height, [7, 7, 7]);
            let target = Target::Rgb8 {
                image: &mut image,
                gamma,
                background,
            };
            let mut shared = None;
            rasterize_shared(target, mesh, pipeline, options, &mut shared);
            assert!(
                image == expected.to_rgb8(gamma, background),
                "{label} {gamma:?}: the 8-bit image differs from the framebuffer's encoding"
            );
            assert_eq!(
                shared.unwrap().coverage_mask(),
                expected.coverage_mask(),
                "{label}: coverage"
            );
        }
        expected
            .triangle
            .iter()
            .filter(|&&t| t != NO_TRIANGLE)
            .count()
    }

    fn scene(name: &str) -> Scene {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../assets/scenes")
            .join(name);
        Scene::load(&path).unwrap().in_render_space()
    }

    /// Every mode, both interpolations, culling on and off, at a tall, a square and a wide
    /// size, on a sphere (overlapping layers when culling is off), the bunny, the
    /// perspective floor and a floor seen from so close that the clipper cuts triangles on
    /// every side.
    #[test]
    fn deferred_shading_draws_the_forward_renderers_image_bit_for_bit() {
        let mut close_floor = scene("lesson-04-perspective.toml");
        close_floor.camera.eye = close_floor.camera.target + glam::Vec3::new(0.3, 0.25, 0.4);
        close_floor.camera.fov_y_deg = 120.0;
        let cases = [
            ("sphere", scene("sphere.toml")),
            ("bunny", scene("bunny.toml")),
            ("floor", scene("lesson-04-perspective.toml")),
            ("close floor", close_floor),
        ];
        for (name, scene) in cases {
            let prepared = PreparedMesh::new(&scene).unwrap();
            let mesh = &prepared.render_mesh;
            let lighting = scene.lighting();
            for size in [[40u32, 96], [64, 64], [120, 48]] {
                let aspect = size[0] as f32 / size[1] as f32;
                let mut u = FrameUniforms::new(&scene.camera, aspect, &scene.material, &lighting);
                // The forward renderer runs the fragment stage one pixel at a time; so does
                // the deferred one here, but for Gouraud's, also run on lanes (Phong's lanes
                // are compared in tests/fragment_lanes.rs).
                u.fragment_stage = crate::lanes::FragmentStage::Scalar;
                for cull_back_faces in [true, false] {
                    for interpolation in [Interpolation::Perspective, Interpolation::Affine] {
                        let options = ShadingOptions {
                            cull_back_faces,
                            interpolation,
                            ..scene.shading
                        };
                        let label =
                            format!("{name} {size:?} cull {cull_back_faces} {interpolation:?}");
                        let covered =
                            assert_same(&label, mesh, &FlatShader::new(mesh, &u), &options, size);
                        assert!(
                            covered > size[0] as usize,
                            "{label}: the mesh is in view ({covered} px)"
                        );
                        assert_same(&label, mesh, &GouraudShader::new(mesh, &u), &options, size);
                        // Gouraud's long runs on lanes blend the same colours to the bit.
                        let lanes = FrameUniforms {
                            fragment_stage: crate::lanes::FragmentStage::detect(),
                            ..u
                        };
                        assert_same(
                            &format!("{label} lanes"),
                            mesh,
                            &GouraudShader::new(mesh, &lanes),
                            &options,
                            size,
                        );
                        assert_same(
                            &label,
                            mesh,
                            &PhongShader::new(mesh, &u, true),
                            &options,
                            size,
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn the_close_floor_is_cut_by_the_clipper() {
        let mut scene = scene("lesson-04-perspective.toml");
        scene.camera.eye = scene.camera.target + glam::Vec3::new(0.3, 0.25, 0.4);
        scene.camera.fov_y_deg = 120.0;
        let prepared = PreparedMesh::new(&scene).unwrap();
        let mesh = &prepared.render_mesh;
        let clip_from_world = scene.camera.clip_from_world(1.0);
        let clip = mesh
            .positions
            .iter()
            .map(|p| clip_from_world * p.extend(1.0))
            .collect();
        let visibility = Visibility::new(mesh, clip, 64, 64, true);
        assert!(
            !visibility.clipped.is_empty(),
            "no clipped triangle: the case tests nothing"
        );
        let covered = visibility
            .nearest
            .iter()
            .filter(|&&i| i != NO_TRIANGLE)
            .count();
        assert!(covered > 64 * 64 / 4, "the floor is in view ({covered} px)");
    }

    /// Flat, Gouraud and Phong (and a Phong with other lights) shaded from one coverage
    /// pass give the images each gives alone; a change of culling or of the camera builds
    /// a new pass.
    #[test]
    fn panels_sharing_one_visibility_draw_what_each_draws_alone() {
        use crate::raster::{render, render_shared};
        use crate::shading::ShadingMode;
        let scene = scene("bunny.toml");
        let prepared = PreparedMesh::new(&scene).unwrap();
        let mesh = &prepared.render_mesh;
        let lighting = scene.lighting();
        let mut dim = scene.clone();
        dim.lights[0].diffuse *= 0.5;
        let dim_lighting = dim.lighting();
        let u = FrameUniforms::new(&scene.camera, 1.5, &scene.material, &lighting);
        let u_dim = FrameUniforms::new(&scene.camera, 1.5, &scene.material, &dim_lighting);
        let mut shared = None;
        let kept = |shared: &Option<Visibility>| shared.as_ref().map(|v| v.nearest.as_ptr());
        let mut first = None;
        for (uniforms, mode, cull) in [
            (&u, ShadingMode::Flat, true),
            (&u, ShadingMode::Gouraud, true),
            (&u, ShadingMode::Phong, true),
            (&u_dim, ShadingMode::Phong, true),
        ] {
            let options = ShadingOptions {
                mode,
                cull_back_faces: cull,
                ..scene.shading
            };
            let mut fb = Framebuffer::new(90, 60);
            render_shared(&mut fb, mesh, uniforms, &options, &mut shared);
            assert!(
                fb == render(mesh, uniforms, &options, 90, 60),
                "{mode:?}: shared differs"
            );
            first = first.or(kept(&shared));
            assert_eq!(
                kept(&shared),
                first,
                "{mode:?}: the coverage pass was not reused"
            );
        }
        let options = ShadingOptions {
            cull_back_faces: false,
            ..scene.shading
        };
        let mut fb = Framebuffer::new(90, 60);
        render_shared(&mut fb, mesh, &u, &options, &mut shared);
        assert!(fb == render(mesh, &u, &options, 90, 60));
        assert!(shared.as_ref().unwrap().is_of(
            mesh,
            &shared.as_ref().unwrap().clip,
            90,
            60,
            false
        ));
        let mut turned = scene.camera;
        turned.eye.x += 0.3;
        let u_turned = FrameUniforms::new(&turned, 1.5, &scene.material, &lighting);
        render_shared(&mut fb, mesh, &u_turned, &options, &mut shared);
        assert!(
            fb == render(mesh, &u_turned, &options, 90, 60),
            "a moved camera: new coverage"
        );
    }
}
