//! The Alt-hover inspector: n, l, v, r, h, n.l and each panel's colour at the surface
//! point under the pointer.

use eframe::egui;
use shading_core::glam::Vec3;
use shading_core::illumination::{illuminate, reflect};
use shading_core::shading::ShadingMode;

use super::super::view::{ViewContext, aspect_of};

/// The values at the surface point under the pointer in `panel`, for every panel's mode.
/// Computed in render space; the point is shown in world coordinates.
#[must_use]
pub fn inspector_text(
    view: &ViewContext<'_>,
    panel: usize,
    pointer: egui::Pos2,
    viewport: egui::Rect,
) -> Option<String> {
    let world_scene = view.panel_scene(panel, aspect_of(viewport));
    let scene = world_scene.in_render_space();
    let (prepared, _) = view.meshes.for_scene(&world_scene);
    let mesh = &prepared.render_mesh;
    let (w, h) = (
        viewport.width().max(1.0) as u32,
        viewport.height().max(1.0) as u32,
    );
    let (origin, dir) = scene.camera.ray_through_pixel(
        pointer.x - viewport.left(),
        pointer.y - viewport.top(),
        w,
        h,
    );
    let (triangle, weights, _) = mesh.pick(origin, dir)?;
    let (point, n) = mesh.interpolate(triangle, weights);
    let fmt = |v: Vec3| format!("({:+.2}, {:+.2}, {:+.2})", v.x, v.y, v.z);
    let mut text = format!(
        "point {}\nn {}",
        fmt(world_scene.point_in_world(point)),
        fmt(n)
    );
    let v = (scene.camera.eye - point).normalize_or_zero();
    text.push_str(&format!("\nv {}", fmt(v)));
    if let Some(light) = scene.lights.first() {
        let l = light.l_in_world(point);
        let r = reflect(-l, n);
        let half = (l + v).normalize_or_zero();
        text.push_str(&format!(
            "\nl {} (light 1)\nn.l {:+.3}\nr {}  v.r {:+.3}\nh {}  n.h {:+.3}",
            fmt(l),
            n.dot(l),
            fmt(r),
            v.dot(r),
            fmt(half),
            n.dot(half)
        ));
    }
    for i in 0..3 {
        let s = view.panel_scene(i, aspect_of(viewport)).in_render_space();
        let lighting = s.lighting();
        let t = mesh.triangles[triangle];
        let color = match s.shading.mode {
            ShadingMode::Flat => {
                let p = mesh.triangle_polygon[triangle] as usize;
                illuminate(
                    mesh.polygon_centroids[p],
                    mesh.polygon_normals[p],
                    s.camera.eye,
                    &s.material,
                    &lighting,
                )
            }
            ShadingMode::Gouraud => (0..3)
                .map(|k| {
                    let vi = t[k] as usize;
                    let c = illuminate(
                        mesh.positions[vi],
                        mesh.normals[vi],
                        s.camera.eye,
                        &s.material,
                        &lighting,
                    );
                    shading_core::color::saturate_rgb(c) * weights[k]
                })
                .sum(),
            _ => illuminate(point, n, s.camera.eye, &s.material, &lighting),
        };
        text.push_str(&format!(
            "\npanel {} {}: colour {} (linear)",
            i + 1,
            s.shading.mode.label(),
            fmt(shading_core::color::saturate_rgb(color))
        ));
    }
    Some(text)
}
