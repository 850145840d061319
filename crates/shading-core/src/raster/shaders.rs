//! The three shading modes as CPU shader programs. Read them beside `shaders/flat.wgsl`,
//! `shaders/gouraud.wgsl` and `shaders/phong.wgsl`: same names (`vs_main`, `fs_main`,
//! `clip_from_world`, `n_in_world`), same steps, same order.

use glam::{Mat4, Vec2, Vec3, Vec4};
use rayon::prelude::*;

use super::pipeline::{Fragment, Pipeline, Varying, fragment_row_scalar};
use crate::camera::Camera;
use crate::color::saturate_rgb;
use crate::illumination::{Lighting, Material, illuminate};
use crate::lanes::illumination::{PreparedLighting, Vec3x8};
use crate::lanes::{FragmentStage, illumination};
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

    fn fragment_row(&self, fragments: &[Fragment<PhongVarying>], y: u32, colors: &mut Vec<Vec3>) {
        match (self.u.fragment_stage, &self.lanes) {
            (FragmentStage::Lanes(level), Some(lighting)) => fearless_simd::dispatch!(
                level,
                simd => phong_fragment_lanes(simd, fragments, self.renormalize, lighting, colors)
            ),
            _ => fragment_row_scalar(self, fragments, y, colors),
        }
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
    colors: &mut Vec<Vec3>,
) {
    for group in fragments.chunks(8) {
        let lane = |i: usize| &group[i.min(group.len() - 1)].varying;
        let position_in_world =
            Vec3x8::from_vec3s(simd, &std::array::from_fn(|i| lane(i).position_in_world));
        let n_in_world = Vec3x8::from_vec3s(simd, &std::array::from_fn(|i| lane(i).n_in_world));
        let n_in_world = if renormalize {
            n_in_world.normalize_or_zero()
        } else {
            n_in_world
        };
        let color = illumination::illuminate(simd, position_in_world, n_in_world, lighting);
        colors.extend_from_slice(&color.to_vec3s()[..group.len()]);
    }
}
