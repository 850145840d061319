//! The normal-error view: each pixel coloured by the angle between the interpolated
//! shading normal and the exact normal of the surface the mesh approximates,
//! 0 black, [`NORMAL_ERROR_MAX_DEG`] and above white. WGSL twin: `shaders/normal_error.wgsl`.

use glam::{Mat4, Vec2, Vec3, Vec4};

use crate::camera::Camera;
use crate::color::Gamma;
use crate::heat::heat_color;
use crate::image::Rgb8Image;
use crate::mesh::{AnalyticSurface, RenderMesh};
use crate::raster::{Pipeline, Target, Varying, Visibility, rasterize_shared};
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

/// tan([`NORMAL_ERROR_MAX_DEG`]): an angle whose tangent is this or more is white.
pub const TAN_NORMAL_ERROR_MAX: f32 = 0.087_488_66;

/// Where the angle between `n` and `exact` falls on the ramp: [`angle_deg`] over
/// [`NORMAL_ERROR_MAX_DEG`], clamped to [0, 1], without an arctangent. At or past the
/// ramp's white (the angle's tangent at least [`TAN_NORMAL_ERROR_MAX`], or facing away) it
/// is 1; under it the tangent r = |n x exact| / (n . exact) is below 0.0875, where
/// r - r^3/3 + r^5/5 - r^7/7 is atan r to within r^9/9 < 4e-11 radians, far below f32's
/// resolution of the angle. Neither need be of unit length; parallel normals, and a zero `n`,
/// are 0 (as `atan2(0, 0)`).
#[must_use]
#[inline]
pub fn normal_error_ramp(n: Vec3, exact: Vec3) -> f32 {
    let sine = n.cross(exact).length();
    let cosine = n.dot(exact);
    if sine == 0.0 && cosine >= 0.0 {
        return 0.0;
    }
    // False for a NaN too: white.
    let under_white = sine < cosine * TAN_NORMAL_ERROR_MAX;
    if !under_white {
        return 1.0;
    }
    let r = sine / cosine;
    let r2 = r * r;
    let angle_rad = r * (1.0 - r2 * (1.0 / 3.0 - r2 * (1.0 / 5.0 - r2 / 7.0)));
    (angle_rad.to_degrees() / NORMAL_ERROR_MAX_DEG).min(1.0)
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
        // The ramp is of the angle alone: the interpolated normal need not be renormalized.
        let exact = self.surface.normal_at(v.position);
        let [r, g, b] = heat_color(normal_error_ramp(v.normal, exact));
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
    render_normal_error_shared(mesh, camera, options, width, height, &mut None)
}

/// [`render_normal_error`], reusing `visibility` when it is of the same geometry (panels
/// that differ only in their vertex normals, as the normal weightings do, share one
/// coverage pass) and leaving this frame's there for the next panel. The same image.
#[must_use]
pub fn render_normal_error_shared(
    mesh: &RenderMesh,
    camera: &Camera,
    options: &ShadingOptions,
    width: u32,
    height: u32,
    visibility: &mut Option<Visibility>,
) -> Option<Rgb8Image> {
    let surface = mesh.analytic?;
    let shader = NormalErrorShader {
        mesh,
        clip_from_world: camera.clip_from_world(width as f32 / height.max(1) as f32),
        surface,
    };
    let mut image = Rgb8Image {
        width,
        height,
        pixels: vec![0; width as usize * height as usize * 3],
    };
    let background = Vec3::from_array(NORMAL_ERROR_BACKGROUND.map(|c| f32::from(c) / 255.0));
    let target = Target::Rgb8 {
        image: &mut image,
        gamma: Gamma::None,
        background,
    };
    rasterize_shared(target, mesh, &shader, options, visibility);
    Some(image)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_tangent_of_the_white_is_that_of_the_max_angle() {
        let exact = f64::from(NORMAL_ERROR_MAX_DEG).to_radians().tan();
        assert!((f64::from(TAN_NORMAL_ERROR_MAX) - exact).abs() < 1e-8);
    }

    /// The ramp without an arctangent is `angle_deg` over the maximum, clamped, to within
    /// a few f32 steps of the angle, on every angle from 0 to 180 degrees (fine steps
    /// across the white's edge) and on normals of any length.
    #[test]
    fn the_ramp_is_the_clamped_angle_over_its_maximum() {
        let exact = Vec3::new(0.3, -0.5, 0.8).normalize();
        let across = exact.any_orthonormal_vector();
        let mut angles: Vec<f32> = (0..=18_000).map(|k| k as f32 * 0.01).collect();
        angles.extend((0..=2_000).map(|k| 4.99 + k as f32 * 1e-5));
        for angle in angles {
            let (sin, cos) = angle.to_radians().sin_cos();
            for length in [1.0, 1e-3, 37.0] {
                let n = (exact * cos + across * sin) * length;
                let want = (angle_deg(n, exact) / NORMAL_ERROR_MAX_DEG).clamp(0.0, 1.0);
                let got = normal_error_ramp(n, exact);
                assert!(
                    (got - want).abs() <= 2e-5,
                    "{angle} degrees, length {length}: {got} against {want}"
                );
            }
        }
        assert_eq!(normal_error_ramp(Vec3::ZERO, exact), 0.0);
        assert_eq!(normal_error_ramp(-exact, exact), 1.0);
        assert_eq!(normal_error_ramp(Vec3::NAN, exact), 1.0);
    }
}
