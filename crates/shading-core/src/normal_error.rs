//! The normal-error view: each pixel coloured by the angle between the interpolated
//! (renormalized) shading normal and the exact normal of the surface the mesh approximates,
//! 0 black, [`NORMAL_ERROR_MAX_DEG`] and above white. WGSL twin: `shaders/normal_error.wgsl`.

use glam::{Mat4, Vec2, Vec3, Vec4};

use crate::camera::Camera;
use crate::color::Gamma;
use crate::heat::heat_color;
use crate::image::Rgb8Image;
use crate::mesh::{AnalyticSurface, RenderMesh};
use crate::raster::{Framebuffer, Pipeline, Varying, rasterize};
use crate::shading::ShadingOptions;

/// The angle (degrees) the ramp's white stands for.
pub const NORMAL_ERROR_MAX_DEG: f32 = 5.0;

/// The view's background (display values).
pub const NORMAL_ERROR_BACKGROUND: [u8; 3] = [10, 10, 10];

/// The angle between two normals in degrees (`n` need not be unit length).
#[must_use]
pub fn angle_deg(n: Vec3, exact: Vec3) -> f32 {
    n.cross(exact).length().atan2(n.dot(exact)).to_degrees()
}

/// The vertex normals' mean and largest angle to the exact normal (degrees).
#[must_use]
pub fn vertex_normal_errors(mesh: &RenderMesh, surface: &AnalyticSurface) -> (f32, f32) {
    let errors: Vec<f32> = mesh
        .positions
        .iter()
        .zip(&mesh.normals)
        .map(|(p, n)| angle_deg(*n, surface.normal_at(*p)))
        .collect();
    let mean = errors.iter().sum::<f32>() / errors.len().max(1) as f32;
    (mean, errors.iter().copied().fold(0.0f32, f32::max))
}

/// Varyings of the normal-error view: the interpolated position and normal.
#[derive(Clone, Copy)]
struct ErrorVarying {
    position: Vec3,
    normal: Vec3,
}

impl Varying for ErrorVarying {
    fn weighted(a: &Self, b: &Self, c: &Self, w: [f32; 3]) -> Self {
        Self {
            position: Vec3::weighted(&a.position, &b.position, &c.position, w),
            normal: Vec3::weighted(&a.normal, &b.normal, &c.normal, w),
        }
    }
}

struct NormalErrorShader<'a> {
    mesh: &'a RenderMesh,
    clip_from_world: Mat4,
    surface: AnalyticSurface,
}

impl Pipeline for NormalErrorShader<'_> {
    type Varying = ErrorVarying;

    fn vertex(&self, index: u32) -> (Vec4, ErrorVarying) {
        let position = self.mesh.positions[index as usize];
        let normal = self.mesh.normals[index as usize];
        (
            self.clip_from_world * position.extend(1.0),
            ErrorVarying { position, normal },
        )
    }

    fn fragment(&self, v: &ErrorVarying, _: u32, _: Vec2) -> Vec3 {
        let n = v.normal.normalize_or_zero();
        let exact = self.surface.normal_at(v.position);
        let [r, g, b] = heat_color(angle_deg(n, exact) / NORMAL_ERROR_MAX_DEG);
        // Written as display values; encoded with gamma "none" so the ramp shows as is.
        Vec3::new(f32::from(r), f32::from(g), f32::from(b)) / 255.0
    }
}

/// The normal-error view of `mesh` (in render space, as `camera`), or `None` when the mesh
/// approximates no exact surface.
#[must_use]
pub fn render_normal_error(
    mesh: &RenderMesh,
    camera: &Camera,
    options: &ShadingOptions,
    width: u32,
    height: u32,
) -> Option<Rgb8Image> {
    let surface = mesh.analytic?;
    let shader = NormalErrorShader {
        mesh,
        clip_from_world: camera.clip_from_world(width as f32 / height.max(1) as f32),
        surface,
    };
    let mut fb = Framebuffer::new(width, height);
    rasterize(&mut fb, mesh, &shader, options);
    let background = Vec3::from_array(NORMAL_ERROR_BACKGROUND.map(|c| f32::from(c) / 255.0));
    Some(fb.to_rgb8(Gamma::None, background))
}
