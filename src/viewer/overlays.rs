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
        // NaN-aware: a NaN w is rejected too.
        if c.w.partial_cmp(&1e-5) != Some(std::cmp::Ordering::Greater) {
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

/// One overlay line in panel coordinates (points), with its colour and width.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Segment {
    pub a: Pos2,
    pub b: Pos2,
    pub color: Color32,
    pub width: f32,
}

/// The enabled overlays for one panel, as line segments: drawn by egui on screen and
/// rasterized into exported images.
#[must_use]
pub fn segments(
    projector: &Projector,
    mesh: &RenderMesh,
    eye: Vec3,
    overlays: &Overlays,
) -> Vec<Segment> {
    // Only the normal overlays need the mesh's size (a pass over every vertex).
    let radius = if overlays.face_normals || overlays.vertex_normals {
        mesh.bounding_sphere().1
    } else {
        0.0
    };
    let too_many = mesh.polygon_edges.len() > MAX_OVERLAY_EDGES;
    let mut out = Vec::new();
    let mut segment = |a: Vec3, b: Vec3, color: Color32, width: f32| {
        if let (Some(a), Some(b)) = (projector.project(a), projector.project(b)) {
            out.push(Segment { a, b, color, width });
        }
    };
    if overlays.wireframe && !too_many {
        let color = Color32::from_rgba_unmultiplied(235, 235, 245, 150);
        for (edge, faces) in mesh.polygon_edges.iter().zip(&mesh.edge_polygons) {
            let visible = faces
                .iter()
                .any(|&p| p != u32::MAX && mesh.polygon_faces_eye(p, eye));
            if visible {
                segment(edge[0], edge[1], color, 1.0);
            }
        }
    }
    if overlays.face_normals && !too_many {
        let color = Color32::from_rgb(250, 210, 60);
        for p in 0..mesh.polygon_normals.len() {
            if mesh.polygon_faces_eye(p as u32, eye) {
                let c = mesh.polygon_centroids[p];
                segment(c, c + mesh.polygon_normals[p] * radius * 0.12, color, 1.5);
            }
        }
    }
    if overlays.vertex_normals && !too_many {
        let color = Color32::from_rgb(70, 220, 240);
        for (p, n) in mesh.positions.iter().zip(&mesh.normals) {
            if n.dot(eye - *p) > 0.0 {
                segment(*p, *p + *n * radius * 0.12, color, 1.5);
            }
        }
    }
    if overlays.exact_outline
        && let Some(shading_core::mesh::AnalyticSurface::Sphere { center, radius }) = mesh.analytic
    {
        // The exact outline: the circle where the cone from the eye touches the sphere.
        let to_eye = eye - center;
        let d = to_eye.length();
        if d > radius {
            let axis = to_eye / d;
            let circle_center = center + axis * (radius * radius / d);
            let circle_radius = radius * (1.0 - (radius / d).powi(2)).sqrt();
            let u = axis.any_orthonormal_vector();
            let v = axis.cross(u);
            let color = Color32::from_rgb(60, 230, 255);
            let n = 128;
            let point = |k: usize| {
                let a = std::f32::consts::TAU * k as f32 / n as f32;
                circle_center + circle_radius * (u * a.cos() + v * a.sin())
            };
            for k in 0..n {
                segment(point(k), point(k + 1), color, 2.0);
            }
        }
    }
    if overlays.silhouette {
        let color = Color32::from_rgb(255, 120, 40);
        for i in mesh.silhouette_edges(eye) {
            let [a, b] = mesh.polygon_edges[i];
            segment(a, b, color, 2.5);
        }
    }
    out
}

/// Draws the enabled overlays for one panel with egui's painter.
pub fn draw(
    painter: &egui::Painter,
    projector: &Projector,
    mesh: &RenderMesh,
    eye: Vec3,
    overlays: &Overlays,
) {
    for s in segments(projector, mesh, eye, overlays) {
        painter.line_segment([s.a, s.b], Stroke::new(s.width, s.color));
    }
}

/// Rasterizes overlay segments (given in panel points, `scale` pixels per point) into an
/// exported panel image, anti-aliased by distance to the segment.
pub fn rasterize(
    image: &mut shading_core::image::Rgb8Image,
    segments: &[Segment],
    origin: Pos2,
    scale: f32,
) {
    for s in segments {
        let a = (s.a - origin) * scale;
        let b = (s.b - origin) * scale;
        let half = 0.5 * s.width * scale;
        let alpha = f32::from(s.color.a()) / 255.0;
        let [r, g, bl] = [s.color.r(), s.color.g(), s.color.b()];
        // Unmultiply the colour (egui stores premultiplied alpha).
        let un = |c: u8| {
            if alpha > 0.0 {
                (f32::from(c) / alpha).min(255.0)
            } else {
                0.0
            }
        };
        let color = [un(r), un(g), un(bl)];
        let (x0, x1) = (
            (a.x.min(b.x) - half - 1.0).floor().max(0.0) as u32,
            (a.x.max(b.x) + half + 1.0).ceil().min(image.width as f32) as u32,
        );
        let (y0, y1) = (
            (a.y.min(b.y) - half - 1.0).floor().max(0.0) as u32,
            (a.y.max(b.y) + half + 1.0).ceil().min(image.height as f32) as u32,
        );
        let d = b - a;
        let length_squared = d.length_sq().max(1e-12);
        for y in y0..y1 {
            for x in x0..x1 {
                let p = egui::vec2(x as f32 + 0.5, y as f32 + 0.5);
                let t = ((p - a).dot(d) / length_squared).clamp(0.0, 1.0);
                let distance = (p - (a + d * t)).length();
                let coverage = (half + 0.5 - distance).clamp(0.0, 1.0) * alpha;
                if coverage > 0.0 {
                    let old = image.get(x, y);
                    let mix = |o: u8, n: f32| {
                        (f32::from(o) * (1.0 - coverage) + n * coverage).round() as u8
                    };
                    image.set(
                        x,
                        y,
                        [
                            mix(old[0], color[0]),
                            mix(old[1], color[1]),
                            mix(old[2], color[2]),
                        ],
                    );
                }
            }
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
