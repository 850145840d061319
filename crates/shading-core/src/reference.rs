//! The analytic ground truth: for meshes that approximate an exact surface (the sphere
//! kinds and the torus), every pixel's ray is intersected with that surface and shaded
//! with its exact normal by the same illumination model. The polygonal renders are
//! measured against this.

use glam::{Vec2, Vec3};
use rayon::prelude::*;
use thiserror::Error;

use crate::camera::Camera;
use crate::color::saturate_rgb;
use crate::illumination::{Lighting, Material, illuminate};
use crate::mesh::AnalyticSurface;
use crate::raster::Framebuffer;

#[derive(Debug, Error, PartialEq, Eq)]
pub enum ReferenceError {
    #[error(
        "the reference mode needs an analytic surface (uv-sphere, icosphere, irregular-sphere or torus); mesh kind `{0}` has none"
    )]
    NoAnalyticSurface(String),
}

/// The nearest intersection distance of the ray `origin + t dir` (`dir` unit) with the
/// surface, for `t > t_min`.
#[must_use]
pub fn intersect(
    surface: &AnalyticSurface,
    origin: Vec3,
    dir: Vec3,
    t_min: f32,
    t_max: f32,
) -> Option<f32> {
    match *surface {
        AnalyticSurface::Sphere { center, radius } => {
            let oc = origin - center;
            let b = oc.dot(dir);
            // The discriminant from the component of oc perpendicular to dir: no
            // cancellation when the sphere is small and far away.
            let perp = oc - b * dir;
            let disc = radius * radius - perp.length_squared();
            if disc < 0.0 {
                return None;
            }
            let h = disc.sqrt();
            let (near, far) = (-b - h, -b + h);
            [near, far].into_iter().find(|t| *t > t_min && *t < t_max)
        }
        AnalyticSurface::Torus {
            center,
            major_radius,
            minor_radius,
        } => {
            let sdf = |p: Vec3| {
                let q = p - center;
                Vec2::new(Vec2::new(q.x, q.z).length() - major_radius, q.y).length() - minor_radius
            };
            // Sphere tracing (the SDF is exact for a torus), then bisection to float precision.
            let mut t = t_min;
            let mut previous = t;
            for _ in 0..512 {
                let d = sdf(origin + t * dir);
                if d < 1e-4 * minor_radius {
                    // Bracket [previous, t] and bisect the sign change of the SDF.
                    let (mut lo, mut hi) = (previous, t + 1e-3 * minor_radius);
                    if sdf(origin + hi * dir) > 0.0 {
                        return Some(t);
                    }
                    for _ in 0..40 {
                        let mid = 0.5 * (lo + hi);
                        if sdf(origin + mid * dir) > 0.0 {
                            lo = mid
                        } else {
                            hi = mid
                        }
                    }
                    return Some(0.5 * (lo + hi));
                }
                previous = t;
                t += d;
                if t > t_max {
                    return None;
                }
            }
            None
        }
    }
}

/// Ray-casts `surface` into a framebuffer: pixel centres at (x + 0.5, y + 0.5), the triangle
/// buffer set to 0 where the surface is hit.
#[must_use]
pub fn render_reference(
    surface: &AnalyticSurface,
    camera: &Camera,
    material: &Material,
    lighting: &Lighting,
    width: u32,
    height: u32,
) -> Framebuffer {
    let mut framebuffer = Framebuffer::new(width, height);
    if width == 0 || height == 0 {
        return framebuffer;
    }
    let forward = camera.forward();
    let view_from_world = camera.view_from_world();
    let (near, far) = (camera.near, camera.far);
    let row_len = width as usize;
    framebuffer
        .color
        .par_chunks_mut(row_len)
        .zip(framebuffer.depth.par_chunks_mut(row_len))
        .zip(framebuffer.triangle.par_chunks_mut(row_len))
        .enumerate()
        .for_each(|(y, ((color, depth), ids))| {
            for x in 0..width as usize {
                let (origin, dir) =
                    camera.ray_through_pixel(x as f32 + 0.5, y as f32 + 0.5, width, height);
                // Only what lies between the near and far planes is visible, as for the mesh.
                let cos = dir.dot(forward).max(1e-6);
                let Some(t) = intersect(surface, origin, dir, near / cos, far / cos) else {
                    continue;
                };
                let point_in_world = origin + t * dir;
                let n_in_world = surface.normal_at(point_in_world);
                color[x] = saturate_rgb(illuminate(
                    point_in_world,
                    n_in_world,
                    camera.eye,
                    material,
                    lighting,
                ));
                let z_in_view = -(view_from_world * point_in_world.extend(1.0)).z;
                depth[x] = (far * (z_in_view - near) / (z_in_view * (far - near))).clamp(0.0, 1.0);
                ids[x] = 0;
            }
        });
    framebuffer
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sphere_and_torus_intersections_are_on_the_surface() {
        let sphere = AnalyticSurface::Sphere {
            center: Vec3::new(0.0, 0.0, -5.0),
            radius: 1.0,
        };
        let t = intersect(&sphere, Vec3::ZERO, Vec3::NEG_Z, 0.0, 100.0).unwrap();
        assert!((t - 4.0).abs() < 1e-5);
        assert!(intersect(&sphere, Vec3::ZERO, Vec3::Z, 0.0, 100.0).is_none());
        // From inside the sphere the far side is hit.
        let inside = intersect(&sphere, Vec3::new(0.0, 0.0, -5.0), Vec3::X, 0.0, 100.0).unwrap();
        assert!((inside - 1.0).abs() < 1e-5);

        let torus = AnalyticSurface::Torus {
            center: Vec3::ZERO,
            major_radius: 1.0,
            minor_radius: 0.25,
        };
        let t = intersect(&torus, Vec3::new(0.0, 0.0, 5.0), Vec3::NEG_Z, 0.0, 100.0).unwrap();
        assert!((t - 3.75).abs() < 1e-4, "{t}");
        // Through the hole: no hit.
        assert!(intersect(&torus, Vec3::new(0.0, 5.0, 0.0), Vec3::NEG_Y, 0.0, 100.0).is_none());
        let grazing = Vec3::new(0.3, 0.2, -1.0).normalize();
        if let Some(t) = intersect(&torus, Vec3::new(0.0, 0.0, 5.0), grazing, 0.0, 100.0) {
            let p = Vec3::new(0.0, 0.0, 5.0) + t * grazing;
            let d = Vec2::new(Vec2::new(p.x, p.z).length() - 1.0, p.y).length() - 0.25;
            assert!(d.abs() < 1e-4, "{d}");
        }
    }

    #[test]
    fn reference_sphere_is_a_disc_of_the_right_size() {
        let sphere = AnalyticSurface::Sphere {
            center: Vec3::ZERO,
            radius: 1.0,
        };
        let camera = Camera::default();
        let fb = render_reference(
            &sphere,
            &camera,
            &Material::default(),
            &Lighting::default(),
            101,
            101,
        );
        // Angular radius asin(1/3); the image half-height spans tan(22.5 deg).
        let expected_radius_px = (1.0f32 / 3.0).asin().tan() / 22.5f32.to_radians().tan() * 50.5;
        let covered = fb.triangle.iter().filter(|t| **t == 0).count() as f32;
        let expected = std::f32::consts::PI * expected_radius_px * expected_radius_px;
        assert!(
            (covered - expected).abs() / expected < 0.02,
            "{covered} vs {expected}"
        );
        assert!(fb.color.iter().all(|c| c.is_finite()));
    }
}
