//! The ground truth the polygonal renders are measured against.
//!
//! - For meshes that approximate an analytic surface (the sphere kinds and the torus),
//!   every pixel's ray is intersected with that surface and shaded with its exact normal by
//!   the same illumination model ([`render_reference`]).
//! - For the teapot, the surface is its Bezier patches: [`PatchReference`] ray-casts them.
//!   A tessellation finds which patch each pixel sees and roughly where; Newton's method
//!   then solves for the exact hit, which is shaded with the patch's exact normal.

use std::sync::{Arc, OnceLock};

use glam::{DVec3, Vec2, Vec3};
use rayon::prelude::*;
use thiserror::Error;

use crate::camera::Camera;
use crate::color::saturate_rgb;
use crate::illumination::{Lighting, Material, illuminate};
use crate::mesh::{AnalyticSurface, RenderMesh, teapot};
use crate::normals::build_render_mesh;
use crate::raster::{self, FrameUniforms, Framebuffer, NO_TRIANGLE};
use crate::scene::{MeshKind, MeshSpec};
use crate::shading::{Interpolation, NormalWeighting, ShadingMode, ShadingOptions};

/// Why a reference cannot be rendered.
#[derive(Debug, Error, PartialEq, Eq)]
pub enum ReferenceError {
    /// The mesh has neither an analytic surface nor patches; the string is its kind's name.
    #[error(
        "the reference mode needs an exact surface (uv-sphere, icosphere, irregular-sphere, torus or teapot); mesh kind `{0}` has none"
    )]
    NoAnalyticSurface(String),
}

/// Segments per patch side of the tessellation that finds which patch, and roughly where,
/// each pixel of the teapot's reference sees. Newton's method then puts the point on the
/// patch exactly, so this sets only the silhouette (off by under 1e-4 units, far below a
/// pixel at any size the tool draws).
pub const PATCH_VISIBILITY_TESSELLATION: u32 = 32;

/// The teapot's reference surface: its patches, ray-cast per pixel. Built on first use
/// (most frames never need it) and shared by clones.
#[derive(Clone, Debug, Default)]
pub struct PatchReference {
    /// The scene's mesh settings; `None` for a mesh without patches.
    spec: Option<MeshSpec>,
    visibility: Arc<OnceLock<PatchVisibility>>,
}

/// The tessellation that finds each pixel's patch, with its triangles' patch parameters.
#[derive(Debug)]
struct PatchVisibility {
    render_mesh: RenderMesh,
    parameters: teapot::PatchParameters,
    to_world: teapot::PatchToWorld,
}

impl PatchReference {
    /// The reference of a scene's `[mesh]`: none unless it is the teapot.
    #[must_use]
    pub fn for_spec(spec: &MeshSpec) -> Self {
        Self {
            spec: (spec.kind == MeshKind::Teapot).then(|| spec.clone()),
            visibility: Arc::default(),
        }
    }

    /// Whether there are patches to render (the mesh is the teapot).
    #[must_use]
    pub fn exists(&self) -> bool {
        self.spec.is_some()
    }

    fn visibility(&self) -> Option<&PatchVisibility> {
        let spec = self.spec.as_ref()?;
        Some(self.visibility.get_or_init(|| {
            // Unwelded: every triangle's corners are its own patch's.
            let (mesh, parameters) =
                teapot::tessellate(PATCH_VISIBILITY_TESSELLATION, spec.fit_unit_sphere, false);
            let (mut render_mesh, _) = build_render_mesh(&mesh, NormalWeighting::Analytic, 180.0);
            render_mesh.apply_scale(spec.scale, true);
            PatchVisibility {
                render_mesh,
                parameters,
                to_world: teapot::PatchToWorld::new(spec.fit_unit_sphere, spec.scale),
            }
        }))
    }

    /// Renders the patch surface: the visibility tessellation rasterized (with Phong
    /// shading and exact vertex normals), then every covered pixel's ray intersected with
    /// its triangle's patch by Newton's method from the interpolated `(u, v)`, and shaded
    /// with the patch's exact normal there. A pixel whose hit lies just across a patch
    /// border (Newton leaves the patch) keeps the tessellation's Phong value; `None` for a
    /// mesh without patches.
    #[must_use]
    pub fn render(
        &self,
        camera: &Camera,
        material: &Material,
        lighting: &Lighting,
        options: &ShadingOptions,
        width: u32,
        height: u32,
    ) -> Option<Framebuffer> {
        let visibility = self.visibility()?;
        let aspect = width as f32 / height.max(1) as f32;
        let uniforms = FrameUniforms::new(camera, aspect, material, lighting);
        let phong = ShadingOptions {
            mode: ShadingMode::Phong,
            interpolation: Interpolation::Perspective,
            renormalize: true,
            ..*options
        };
        let mut framebuffer =
            raster::render(&visibility.render_mesh, &uniforms, &phong, width, height);
        let view_from_world = camera.view_from_world();
        let (near, far) = (camera.near, camera.far);
        let row_len = width as usize;
        let mesh = &visibility.render_mesh;
        let rays = camera.pixel_rays(width, height);
        framebuffer
            .color
            .par_chunks_mut(row_len.max(1))
            .zip(framebuffer.depth.par_chunks_mut(row_len.max(1)))
            .zip(framebuffer.triangle.par_chunks(row_len.max(1)))
            .enumerate()
            .for_each(|(y, ((color, depth), ids))| {
                for x in 0..row_len {
                    let t = ids[x];
                    if t == NO_TRIANGLE {
                        continue;
                    }
                    let (origin, dir) = rays.through(x as f32 + 0.5, y as f32 + 0.5);
                    let (origin, dir) = (origin.as_dvec3(), dir.as_dvec3());
                    let corners =
                        mesh.triangles[t as usize].map(|v| mesh.positions[v as usize].as_dvec3());
                    let weights = ray_weights(origin, dir, corners);
                    let (patch, u, v) = visibility.parameters.at(t as usize, weights);
                    let Some((u, v, _)) =
                        teapot::intersect_patch(patch, (u, v), origin, dir, &visibility.to_world)
                    else {
                        continue;
                    };
                    let point_in_world = visibility
                        .to_world
                        .point(teapot::patch_point(patch, u, v).position);
                    let n_in_world = visibility
                        .to_world
                        .normal(teapot::patch_normal(patch, u, v));
                    let point_in_world = point_in_world.as_vec3();
                    color[x] = saturate_rgb(illuminate(
                        point_in_world,
                        n_in_world.as_vec3(),
                        camera.eye,
                        material,
                        lighting,
                    ));
                    let z_in_view = -(view_from_world * point_in_world.extend(1.0)).z;
                    depth[x] =
                        (far * (z_in_view - near) / (z_in_view * (far - near))).clamp(0.0, 1.0);
                }
            });
        Some(framebuffer)
    }
}

/// The barycentric weights of where the ray meets the plane of the triangle `corners`
/// (clamped into the triangle: the pixel centre may lie just outside it).
fn ray_weights(origin: DVec3, dir: DVec3, corners: [DVec3; 3]) -> [f64; 3] {
    let (e1, e2) = (corners[1] - corners[0], corners[2] - corners[0]);
    let p = dir.cross(e2);
    let det = e1.dot(p);
    if det.abs() < 1e-300 {
        return [1.0 / 3.0; 3];
    }
    let s = origin - corners[0];
    let b1 = s.dot(p) / det;
    let b2 = dir.dot(s.cross(e1)) / det;
    let w = [1.0 - b1 - b2, b1, b2].map(|w| w.max(0.0));
    let sum = w[0] + w[1] + w[2];
    if sum > 0.0 {
        w.map(|w| w / sum)
    } else {
        [1.0 / 3.0; 3]
    }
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
    let rays = camera.pixel_rays(width, height);
    framebuffer
        .color
        .par_chunks_mut(row_len)
        .zip(framebuffer.depth.par_chunks_mut(row_len))
        .zip(framebuffer.triangle.par_chunks_mut(row_len))
        .enumerate()
        .for_each(|(y, ((color, depth), ids))| {
            for x in 0..width as usize {
                let (origin, dir) = rays.through(x as f32 + 0.5, y as f32 + 0.5);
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
