//! Lines drawn over the shaded panels with egui's painter: the wireframe of the polygons
//! (edges of polygons facing the eye), vertex and face normals as short lines, the
//! silhouette edges, and the point lights (draggable).

use eframe::egui::{self, Color32, Pos2, Rect, Stroke};
use shading_core::glam::{Mat4, Vec3};
use shading_core::illumination::{Light, LightKind};
use shading_core::mesh::RenderMesh;

use super::settings::Overlays;

/// Meshes with more edges than this get no wireframe or normals overlay (it would be a
/// solid sheet of lines and slow to draw); the status line says so.
pub const MAX_OVERLAY_EDGES: usize = 300_000;

/// Projects world points into a panel.
#[derive(Clone, Copy)]
pub struct Projector {
    pub clip_from_world: Mat4,
    pub rect: Rect,
}

impl Projector {
    #[must_use]
    pub fn project(&self, p: Vec3) -> Option<Pos2> {
        let c = self.clip_from_world * p.extend(1.0);
        if !(c.w > 1e-5) {
            return None;
        }
        let (x, y) = (c.x / c.w, c.y / c.w);
        if !(x.is_finite() && y.is_finite()) || x.abs() > 50.0 || y.abs() > 50.0 {
            return None;
        }
        Some(Pos2::new(
            self.rect.left() + (x + 1.0) * 0.5 * self.rect.width(),
            self.rect.top() + (1.0 - y) * 0.5 * self.rect.height(),
        ))
    }
}

/// Draws the enabled overlays for one panel.
pub fn draw(
    painter: &egui::Painter,
    projector: &Projector,
    mesh: &RenderMesh,
    eye: Vec3,
    overlays: &Overlays,
) {
    let (_, radius) = mesh.bounding_sphere();
    let too_many = mesh.polygon_edges.len() > MAX_OVERLAY_EDGES;
    let segment = |a: Vec3, b: Vec3, stroke: Stroke| {
        if let (Some(pa), Some(pb)) = (projector.project(a), projector.project(b)) {
            painter.line_segment([pa, pb], stroke);
        }
    };
    if overlays.wireframe && !too_many {
        let stroke = Stroke::new(1.0, Color32::from_rgba_unmultiplied(235, 235, 245, 150));
        for (edge, faces) in mesh.polygon_edges.iter().zip(&mesh.edge_polygons) {
            let visible = faces
                .iter()
                .any(|&p| p != u32::MAX && mesh.polygon_faces_eye(p, eye));
            if visible {
                segment(edge[0], edge[1], stroke);
            }
        }
    }
    if overlays.face_normals && !too_many {
        let stroke = Stroke::new(1.5, Color32::from_rgb(250, 210, 60));
        for p in 0..mesh.polygon_normals.len() {
            if mesh.polygon_faces_eye(p as u32, eye) {
                let c = mesh.polygon_centroids[p];
                segment(c, c + mesh.polygon_normals[p] * radius * 0.12, stroke);
            }
        }
    }
    if overlays.vertex_normals && !too_many {
        let stroke = Stroke::new(1.5, Color32::from_rgb(70, 220, 240));
        for (p, n) in mesh.positions.iter().zip(&mesh.normals) {
            if n.dot(eye - *p) > 0.0 {
                segment(*p, *p + *n * radius * 0.12, stroke);
            }
        }
    }
    if overlays.silhouette {
        let stroke = Stroke::new(2.5, Color32::from_rgb(255, 120, 40));
        for i in mesh.silhouette_edges(eye) {
            let [a, b] = mesh.polygon_edges[i];
            segment(a, b, stroke);
        }
    }
}

/// Where each point light appears in the panel (for drawing and dragging).
#[must_use]
pub fn light_positions(projector: &Projector, lights: &[Light]) -> Vec<Option<Pos2>> {
    lights
        .iter()
        .map(|l| {
            let p = if l.kind == LightKind::Point {
                projector.project(l.position)
            } else {
                None
            };
            p.filter(|p| projector.rect.contains(*p))
        })
        .collect()
}

/// Draws the point lights as small suns in their own colour, numbered.
pub fn draw_lights(
    painter: &egui::Painter,
    projector: &Projector,
    lights: &[Light],
    selected: Option<usize>,
) {
    for (i, (light, position)) in lights
        .iter()
        .zip(light_positions(projector, lights))
        .enumerate()
    {
        let Some(p) = position else { continue };
        let c = light.diffuse.clamp(
            shading_core::glam::Vec3::ZERO,
            shading_core::glam::Vec3::ONE,
        );
        let fill = Color32::from_rgb(
            (c.x * 255.0) as u8,
            (c.y * 255.0) as u8,
            (c.z * 255.0) as u8,
        );
        let ring = if selected == Some(i) {
            Color32::WHITE
        } else {
            Color32::from_gray(30)
        };
        painter.circle(p, 7.0, fill, Stroke::new(2.0, ring));
        painter.text(
            p + egui::vec2(9.0, -9.0),
            egui::Align2::LEFT_BOTTOM,
            format!("{}", i + 1),
            egui::FontId::proportional(12.0),
            Color32::WHITE,
        );
    }
}
