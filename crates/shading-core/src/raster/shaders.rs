//! The three shading modes as CPU shader programs. Read them beside `shaders/flat.wgsl`,
//! `shaders/gouraud.wgsl` and `shaders/phong.wgsl`: same names (`vs_main`, `fs_main`,
//! `clip_from_world`, `n_in_world`), same steps, same order.

use glam::{Mat4, Vec2, Vec3, Vec4};
use rayon::prelude::*;

use super::pipeline::{Fragment, Pipeline, Varying, fragment_row_scalar, fragment_run_scalar};
use super::run_colors::RunColors;
use super::run_weights::RunWeights;
use crate::camera::Camera;
use crate::color::saturate_rgb;
use crate::illumination::{Lighting, Material, illuminate};
use crate::lanes::illumination::{PreparedLighting, Vec3x8};
use crate::lanes::{FragmentStage, Level, illumination};
use crate::mesh::RenderMesh;

/// What every shader reads besides the mesh: the WGSL `FrameUniforms`.
#[derive(Clone, Copy, Debug)]
pub struct FrameUniforms<'a> {
    /// World to clip space.
    pub clip_from_world: Mat4,
    /// The eye position, in world space.
    pub eye_in_world: Vec3,
    /// The surface's reflectance.
    pub material: &'a Material,
    /// The illumination model, the ambient and the lights.
    pub lighting: &'a Lighting,
    /// How the CPU runs the fragment stage: eight lanes on this machine's SIMD unless set
    /// to [`FragmentStage::Scalar`] (not a WGSL uniform: a GPU runs many fragments at
    /// once by itself).
    pub fragment_stage: FragmentStage,
}

impl<'a> FrameUniforms<'a> {
    /// The uniforms of `camera` for an image `aspect` (width over height) wide.
    #[must_use]
    pub fn new(
        camera: &Camera,
        aspect: f32,
        material: &'a Material,
        lighting: &'a Lighting,
    ) -> Self {
        Self {
            clip_from_world: camera.clip_from_world(aspect),
            eye_in_world: camera.eye,
            material,
            lighting,
            fragment_stage: FragmentStage::detect(),
        }
    }
}

/// Flat shading: the colour is computed once per polygon, at its centroid with its face
/// normal, and every pixel of the polygon gets it.
pub struct FlatShader<'a> {
    mesh: &'a RenderMesh,
    clip_from_world: Mat4,
    /// One colour per polygon (the WGSL version reads the same from a storage buffer).
    face_color: Vec<Vec3>,
}

impl<'a> FlatShader<'a> {
    /// The shader for `mesh`, each polygon's colour lit once, at its centroid with its face
    /// normal.
    #[must_use]
    pub fn new(mesh: &'a RenderMesh, u: &FrameUniforms<'_>) -> Self {
        let face_color = mesh
            .polygon_centroids
            .par_iter()
            .zip(&mesh.polygon_normals)
            .map(|(&centroid_in_world, &n_in_world)| {
                illuminate(
                    centroid_in_world,
                    n_in_world,
                    u.eye_in_world,
                    u.material,
                    u.lighting,
                )
            })
            .collect();
        Self {
            mesh,
            clip_from_world: u.clip_from_world,
            face_color,
        }
    }
}

impl Pipeline for FlatShader<'_> {
    type Varying = ();
    const ONE_COLOR_PER_TRIANGLE: bool = true;

    fn vertex(&self, index: u32) -> (Vec4, ()) {
        let position_in_world = self.mesh.positions[index as usize];
        (self.clip_from_world * position_in_world.extend(1.0), ())
    }

    fn fragment(&self, _: &(), triangle: u32, _: Vec2) -> Vec3 {
        self.face_color[self.mesh.triangle_polygon[triangle as usize] as usize]
    }
}

/// Gouraud shading: lighting in the vertex stage, colour interpolated.
///
/// The vertex colour is clamped to [0, 1] before interpolation, as fixed-function OpenGL
/// did (its per-vertex colour was clamped before rasterization); a highlight brighter than
/// white at one vertex therefore cannot bleed further into the triangle.
pub struct GouraudShader<'a> {
    mesh: &'a RenderMesh,
    u: FrameUniforms<'a>,
}

impl<'a> GouraudShader<'a> {
    /// The shader for `mesh` under `u`.
    #[must_use]
    pub fn new(mesh: &'a RenderMesh, u: &FrameUniforms<'a>) -> Self {
        Self { mesh, u: *u }
    }
}

impl Pipeline for GouraudShader<'_> {
    /// The vertex colour.
    type Varying = Vec3;

    fn vertex(&self, index: u32) -> (Vec4, Vec3) {
        let position_in_world = self.mesh.positions[index as usize];
        let n_in_world = self.mesh.normals[index as usize];
        let color = illuminate(
            position_in_world,
            n_in_world,
            self.u.eye_in_world,
            self.u.material,
            self.u.lighting,
        );
        (
            self.u.clip_from_world * position_in_world.extend(1.0),
            saturate_rgb(color),
        )
    }

    fn fragment(&self, color: &Vec3, _: u32, _: Vec2) -> Vec3 {
        *color
    }

    /// The interpolated colours as they are ([`GouraudShader::fragment`] of each), a
    /// channel at a time: three copies the compiler sizes once, not three pushes a pixel.
    fn fragment_row(&self, fragments: &[Fragment<Vec3>], _: u32, colors: &mut RunColors) {
        for (k, channel) in colors.channels.iter_mut().enumerate() {
            channel.extend(fragments.iter().map(|f| f.varying[k]));
        }
    }

    fn run_lanes(&self) -> Option<Level> {
        self.u.fragment_stage.level()
    }

    fn fragment_run(
        &self,
        corners: &[Vec3; 3],
        triangle: u32,
        weights: &RunWeights,
        start: (u32, u32),
        colors: &mut RunColors,
    ) {
        match self.run_lanes() {
            Some(level) => fearless_simd::dispatch!(
                level,
                simd => gouraud_run_lanes(simd, corners, weights, colors)
            ),
            None => fragment_run_scalar(self, corners, triangle, weights, start, colors),
        }
    }

    #[inline(always)]
    fn fragment_lanes<S: fearless_simd::Simd>(
        &self,
        _: S,
        corners: &[Vec3; 3],
        weights: [fearless_simd::f32x8<S>; 3],
    ) -> Option<Vec3x8<S>> {
        Some(blend(corners, weights))
    }
}

/// Gouraud's run of pixels on lanes: each pixel's colour `c0 w0 + c1 w1 + c2 w2`, blended
/// as [`Varying::weighted`] blends it (the same products, summed in the same order), eight
/// pixels at a time.
#[inline(always)]
fn gouraud_run_lanes<S: fearless_simd::Simd>(
    simd: S,
    corners: &[Vec3; 3],
    weights: &RunWeights,
    colors: &mut RunColors,
) {
    for start in (0..weights.len()).step_by(8) {
        let color = blend_lanes(simd, corners, weights, start);
        let n = (weights.len() - start).min(8);
        colors.push_lanes(&color, n);
    }
}

/// The three corner vectors `c` blended with the weights of pixels `start..start + 8` of
/// a run: `c0 w0 + c1 w1 + c2 w2` in each lane, the products and sums of
/// [`Varying::weighted`].
#[inline(always)]
fn blend_lanes<S: fearless_simd::Simd>(
    simd: S,
    c: &[Vec3; 3],
    weights: &RunWeights,
    start: usize,
) -> Vec3x8<S> {
    use fearless_simd::{SimdBase, f32x8};
    // Plain loads, not a closure: a closure is not compiled for the lanes' instruction set
    // unless it happens to be inlined.
    let w0 = f32x8::from_slice(simd, &weights.w[0][start..start + 8]);
    let w1 = f32x8::from_slice(simd, &weights.w[1][start..start + 8]);
    let w2 = f32x8::from_slice(simd, &weights.w[2][start..start + 8]);
    blend(c, [w0, w1, w2])
}

/// The three corner vectors `c` blended with eight pixels' weights `w`: `c0 w0 + c1 w1 +
/// c2 w2` in each lane, the products and sums of [`Varying::weighted`].
#[inline(always)]
fn blend<S: fearless_simd::Simd>(c: &[Vec3; 3], w: [fearless_simd::f32x8<S>; 3]) -> Vec3x8<S> {
    let [w0, w1, w2] = w;
    Vec3x8::of_scalar(c[0], w0) + Vec3x8::of_scalar(c[1], w1) + Vec3x8::of_scalar(c[2], w2)
}

/// Phong shading's varyings: the interpolated world position and normal.
#[derive(Clone, Copy, Debug)]
pub struct PhongVarying {
    /// The interpolated position, in world space.
    pub position_in_world: Vec3,
    /// The interpolated normal, in world space (not renormalized).
    pub n_in_world: Vec3,
}

impl Varying for PhongVarying {
    #[inline]
    fn weighted(a: &Self, b: &Self, c: &Self, w: [f32; 3]) -> Self {
        Self {
            position_in_world: Vec3::weighted(
                &a.position_in_world,
                &b.position_in_world,
                &c.position_in_world,
                w,
            ),
            n_in_world: Vec3::weighted(&a.n_in_world, &b.n_in_world, &c.n_in_world, w),
        }
    }
}

/// Phong shading: position and normal interpolated, the normal renormalized per pixel
/// (interpolating unit vectors does not preserve length), lighting per pixel.
pub struct PhongShader<'a> {
    mesh: &'a RenderMesh,
    u: FrameUniforms<'a>,
    renormalize: bool,
    /// The lighting prepared for the lanes, when they run the fragment stage.
    lanes: Option<PreparedLighting>,
}

impl<'a> PhongShader<'a> {
    /// The shader for `mesh` under `u`; with `renormalize`, each pixel's interpolated normal
    /// is made unit length before lighting.
    #[must_use]
    pub fn new(mesh: &'a RenderMesh, u: &FrameUniforms<'a>, renormalize: bool) -> Self {
        let lanes = match u.fragment_stage {
            FragmentStage::Lanes(_) => Some(PreparedLighting::new(
                u.eye_in_world,
                u.material,
                u.lighting,
            )),
            FragmentStage::Scalar => None,
        };
        Self {
            mesh,
            u: *u,
            renormalize,
            lanes,
        }
    }
}

impl Pipeline for PhongShader<'_> {
    type Varying = PhongVarying;

    fn vertex(&self, index: u32) -> (Vec4, PhongVarying) {
        let position_in_world = self.mesh.positions[index as usize];
        let n_in_world = self.mesh.normals[index as usize];
        (
            self.u.clip_from_world * position_in_world.extend(1.0),
            PhongVarying {
                position_in_world,
                n_in_world,
            },
        )
    }

    fn fragment(&self, v: &PhongVarying, _: u32, _: Vec2) -> Vec3 {
        let n_in_world = if self.renormalize {
            v.n_in_world.normalize_or_zero()
        } else {
            v.n_in_world
        };
        illuminate(
            v.position_in_world,
            n_in_world,
            self.u.eye_in_world,
            self.u.material,
            self.u.lighting,
        )
    }

    fn fragment_row(&self, fragments: &[Fragment<PhongVarying>], y: u32, colors: &mut RunColors) {
        match (self.u.fragment_stage, &self.lanes) {
            (FragmentStage::Lanes(level), Some(lighting)) => fearless_simd::dispatch!(
                level,
                simd => phong_fragment_lanes(simd, fragments, self.renormalize, lighting, colors)
            ),
            _ => fragment_row_scalar(self, fragments, y, colors),
        }
    }

    fn run_lanes(&self) -> Option<Level> {
        self.lanes.as_ref().and(self.u.fragment_stage.level())
    }

    fn fragment_run(
        &self,
        corners: &[PhongVarying; 3],
        triangle: u32,
        weights: &RunWeights,
        start: (u32, u32),
        colors: &mut RunColors,
    ) {
        match (self.u.fragment_stage, &self.lanes) {
            (FragmentStage::Lanes(level), Some(lighting)) => fearless_simd::dispatch!(
                level,
                simd => phong_run_lanes(simd, corners, weights, self.renormalize, lighting, colors)
            ),
            _ => fragment_run_scalar(self, corners, triangle, weights, start, colors),
        }
    }

    #[inline(always)]
    fn fragment_lanes<S: fearless_simd::Simd>(
        &self,
        simd: S,
        corners: &[PhongVarying; 3],
        weights: [fearless_simd::f32x8<S>; 3],
    ) -> Option<Vec3x8<S>> {
        let lighting = self.lanes.as_ref()?;
        let position_in_world = blend(&corners.map(|c| c.position_in_world), weights);
        let n_in_world = blend(&corners.map(|c| c.n_in_world), weights);
        Some(phong_lanes(
            simd,
            position_in_world,
            n_in_world,
            self.renormalize,
            lighting,
        ))
    }
}

/// Phong's fragment stage on eight pixels at a time: the same steps as
/// [`PhongShader::fragment`] (the normal renormalized, then the equation), on lanes. The
/// last group of a row is filled up with copies of its first pixel, whose colours are
/// dropped.
#[inline(always)]
fn phong_fragment_lanes<S: fearless_simd::Simd>(
    simd: S,
    fragments: &[Fragment<PhongVarying>],
    renormalize: bool,
    lighting: &PreparedLighting,
    colors: &mut RunColors,
) {
    for group in fragments.chunks(8) {
        let lane = |i: usize| &group[i.min(group.len() - 1)].varying;
        let position_in_world =
            Vec3x8::from_vec3s(simd, &std::array::from_fn(|i| lane(i).position_in_world));
        let n_in_world = Vec3x8::from_vec3s(simd, &std::array::from_fn(|i| lane(i).n_in_world));
        let color = phong_lanes(simd, position_in_world, n_in_world, renormalize, lighting);
        colors.push_lanes(&color, group.len());
    }
}

/// Phong's run of pixels on lanes: position and normal blended from the corners as
/// [`PhongVarying::weighted`] blends them, then shaded as [`phong_fragment_lanes`] shades,
/// eight pixels at a time.
#[inline(always)]
fn phong_run_lanes<S: fearless_simd::Simd>(
    simd: S,
    corners: &[PhongVarying; 3],
    weights: &RunWeights,
    renormalize: bool,
    lighting: &PreparedLighting,
    colors: &mut RunColors,
) {
    let positions = corners.map(|c| c.position_in_world);
    let normals = corners.map(|c| c.n_in_world);
    for start in (0..weights.len()).step_by(8) {
        let position_in_world = blend_lanes(simd, &positions, weights, start);
        let n_in_world = blend_lanes(simd, &normals, weights, start);
        let color = phong_lanes(simd, position_in_world, n_in_world, renormalize, lighting);
        let n = (weights.len() - start).min(8);
        colors.push_lanes(&color, n);
    }
}

/// [`PhongShader::fragment`] on eight pixels: the normal renormalized (when asked), then
/// the illumination equation.
#[inline(always)]
fn phong_lanes<S: fearless_simd::Simd>(
    simd: S,
    position_in_world: Vec3x8<S>,
    n_in_world: Vec3x8<S>,
    renormalize: bool,
    lighting: &PreparedLighting,
) -> Vec3x8<S> {
    let n_in_world = if renormalize {
        n_in_world.normalize_or_zero()
    } else {
        n_in_world
    };
    illumination::illuminate(simd, position_in_world, n_in_world, lighting)
}

#[cfg(test)]
mod tests {
    //! The fragment stage on runs of one triangle's pixels against the per-pixel stages it
    //! stands in for: Gouraud's blend on lanes gives the scalar colours bit for bit, and
    //! Phong's run on lanes shades what its per-pixel lanes shade, bit for bit, for runs of
    //! every length from 1 to 20 (whole groups of eight and tails).

    use super::*;
    use crate::render::PreparedMesh;
    use crate::scene::Scene;
    use crate::shading::Interpolation;

    /// A run of `len` pixels' perspective-correct weights: screen weights moving across a
    /// triangle whose corners are at different depths, as a row of its pixels sees them.
    fn run(len: usize, level: Level) -> RunWeights {
        let mut weights = RunWeights::default();
        for i in 0..len {
            let t = (i as f32 + 0.5) / 20.0;
            weights.push([0.7 - 0.6 * t, 0.1 + 0.5 * t, 0.2 + 0.1 * t]);
        }
        weights.finish(level, [1.3, 0.4, 2.1], Interpolation::Perspective);
        weights
    }

    fn lanes() -> Level {
        FragmentStage::detect().level().expect("lanes are detected")
    }

    #[test]
    fn gouraud_runs_on_lanes_blend_the_scalar_colours_bit_for_bit() {
        let scene = Scene::default().in_render_space();
        let prepared = PreparedMesh::new(&scene).unwrap();
        let mesh = &prepared.render_mesh;
        let lighting = scene.lighting();
        let u = FrameUniforms::new(&scene.camera, 1.0, &scene.material, &lighting);
        let shader = GouraudShader::new(mesh, &u);
        assert!(shader.run_lanes().is_some());
        let corners = [
            Vec3::new(0.9, 0.1, 0.3),
            Vec3::new(0.2, 0.8, 0.05),
            Vec3::new(0.33, 0.5, 1.0),
        ];
        for len in 1..=20 {
            let weights = run(len, lanes());
            let (mut on_lanes, mut scalar) = (RunColors::default(), RunColors::default());
            shader.fragment_run(&corners, 0, &weights, (3, 5), &mut on_lanes);
            fragment_run_scalar(&shader, &corners, 0, &weights, (3, 5), &mut scalar);
            assert_eq!(on_lanes.len(), len);
            assert_eq!(on_lanes, scalar, "a run of {len}");
        }
    }

    #[test]
    fn phong_runs_on_lanes_shade_what_its_pixels_on_lanes_shade() {
        let scene = Scene::default().in_render_space();
        let prepared = PreparedMesh::new(&scene).unwrap();
        let mesh = &prepared.render_mesh;
        let lighting = scene.lighting();
        let u = FrameUniforms::new(&scene.camera, 1.0, &scene.material, &lighting);
        // The three vertices of the mesh's first triangle, through Phong's vertex stage.
        let vertex_stage = PhongShader::new(mesh, &u, true);
        let corners = [0, 1, 2].map(|k| vertex_stage.vertex(mesh.triangles[0][k]).1);
        for renormalize in [true, false] {
            let shader = PhongShader::new(mesh, &u, renormalize);
            assert!(shader.run_lanes().is_some());
            for len in 1..=20 {
                let weights = run(len, lanes());
                let mut on_run = RunColors::default();
                shader.fragment_run(&corners, 0, &weights, (3, 5), &mut on_run);
                let [c0, c1, c2] = &corners;
                let fragments: Vec<_> = (0..len)
                    .map(|i| Fragment {
                        x: 3 + i as u32,
                        triangle: 0,
                        varying: PhongVarying::weighted(c0, c1, c2, weights.at(i)),
                    })
                    .collect();
                let mut per_pixel = RunColors::default();
                shader.fragment_row(&fragments, 5, &mut per_pixel);
                assert_eq!(
                    on_run, per_pixel,
                    "a run of {len}, renormalize {renormalize}"
                );
                assert!(on_run.iter().any(|c| c.max_element() > 0.05), "lit");
            }
        }
    }
}
