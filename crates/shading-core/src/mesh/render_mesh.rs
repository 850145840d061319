//! What the rasterizers (CPU and GPU) draw: vertices split where the shading normal is not
//! shared, one unit normal per vertex, and each triangle's polygon with its face normal
//! and centroid (for flat shading). Built by [`crate::normals::build_render_mesh`], once per
//! change of mesh, weighting or crease angle, never per frame.

use glam::Vec3;

use super::AnalyticSurface;

/// A mesh as the rasterizers draw it: one unit shading normal per vertex, and each
/// triangle's polygon with its face normal and centroid.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RenderMesh {
    /// Vertex positions (a mesh position appears once per distinct shading normal).
    pub positions: Vec<Vec3>,
    /// Unit shading normals, one per vertex.
    pub normals: Vec<Vec3>,
    /// The mesh position each vertex came from.
    pub source_vertex: Vec<u32>,
    /// Triangles as vertex indices, counter-clockwise seen from the front.
    pub triangles: Vec<[u32; 3]>,
    /// The polygon of each triangle.
    pub triangle_polygon: Vec<u32>,
    /// Unit face normal of each polygon (zero for a polygon without area).
    pub polygon_normals: Vec<Vec3>,
    /// Centroid of each polygon: where flat shading evaluates the illumination.
    pub polygon_centroids: Vec<Vec3>,
    /// Polygon edges (not triangulation diagonals) as pairs of positions, for overlays and
    /// edge-crossing markers.
    pub polygon_edges: Vec<[Vec3; 2]>,
    /// The polygons on the two sides of each polygon edge ([`super::NO_POLYGON`]: none).
    pub edge_polygons: Vec<[u32; 2]>,
    /// The analytic surface approximated, if any.
    pub analytic: Option<AnalyticSurface>,
    /// The scale [`RenderMesh::apply_scale`] applied, if any: positions were multiplied by
    /// `.0` (world_from_object) and normals by `.1` before renormalizing. The shader lab
    /// divides them out again to give shaders the mesh in object space.
    pub object_scale: Option<(Vec3, Vec3)>,
}

impl RenderMesh {
    /// Vertex `v` in object space (before [`RenderMesh::apply_scale`]): its position, and
    /// its unit normal.
    #[must_use]
    pub fn in_object_space(&self, v: usize) -> (Vec3, Vec3) {
        let (position, normal) = (self.positions[v], self.normals[v]);
        match self.object_scale {
            Some((scale, normal_factor)) => (
                position / scale,
                (normal / normal_factor).normalize_or(normal),
            ),
            None => (position, normal),
        }
    }

    /// The number of triangles.
    #[must_use]
    pub fn triangle_count(&self) -> usize {
        self.triangles.len()
    }

    /// The number of vertices (after splitting).
    #[must_use]
    pub fn vertex_count(&self) -> usize {
        self.positions.len()
    }

    /// The nearest triangle hit by the ray `origin + t dir` (t > 0): its index, the
    /// barycentric weights of its three vertices, and t (Moller-Trumbore, both sides).
    #[must_use]
    pub fn pick(&self, origin: Vec3, dir: Vec3) -> Option<(usize, [f32; 3], f32)> {
        let mut best: Option<(usize, [f32; 3], f32)> = None;
        for (i, t) in self.triangles.iter().enumerate() {
            let [a, b, c] = t.map(|v| self.positions[v as usize]);
            let (e1, e2) = (b - a, c - a);
            let p = dir.cross(e2);
            let det = e1.dot(p);
            if det.abs() < 1e-12 {
                continue;
            }
            let inv = 1.0 / det;
            let s = origin - a;
            let u = s.dot(p) * inv;
            let q = s.cross(e1);
            let v = dir.dot(q) * inv;
            let distance = e2.dot(q) * inv;
            if u >= 0.0
                && v >= 0.0
                && u + v <= 1.0
                && distance > 0.0
                && best.is_none_or(|(_, _, d)| distance < d)
            {
                best = Some((i, [1.0 - u - v, u, v], distance));
            }
        }
        best
    }

    /// The interpolated (renormalized) normal and position at a picked point.
    #[must_use]
    pub fn interpolate(&self, triangle: usize, weights: [f32; 3]) -> (Vec3, Vec3) {
        let t = self.triangles[triangle];
        let mut position = Vec3::ZERO;
        let mut normal = Vec3::ZERO;
        for k in 0..3 {
            position += self.positions[t[k] as usize] * weights[k];
            normal += self.normals[t[k] as usize] * weights[k];
        }
        (position, normal.normalize_or_zero())
    }

    /// True when polygon `p` faces the eye (its normal points towards it).
    #[must_use]
    pub fn polygon_faces_eye(&self, p: u32, eye_in_world: Vec3) -> bool {
        let p = p as usize;
        self.polygon_normals[p].dot(eye_in_world - self.polygon_centroids[p]) > 0.0
    }

    /// The indices of the silhouette edges seen from `eye_in_world`: edges between a
    /// polygon facing the eye and one facing away, and boundary edges of visible polygons.
    #[must_use]
    pub fn silhouette_edges(&self, eye_in_world: Vec3) -> Vec<usize> {
        self.edge_polygons
            .iter()
            .enumerate()
            .filter(|(_, [a, b])| {
                let facing =
                    |p: u32| p != super::NO_POLYGON && self.polygon_faces_eye(p, eye_in_world);
                facing(*a) != facing(*b)
            })
            .map(|(i, _)| i)
            .collect()
    }

    /// Scales the mesh by `scale` per axis (world_from_object). Normals are transformed by
    /// the inverse transpose (`correct_normals`) or, as the deliberate mistake, like the
    /// positions; then renormalized. A non-uniform scale drops the analytic surface.
    pub fn apply_scale(&mut self, scale: Vec3, correct_normals: bool) {
        if scale == Vec3::ONE {
            return;
        }
        let normal_matrix = if correct_normals {
            scale.recip()
        } else {
            scale
        };
        let (total, total_normal) = self.object_scale.unwrap_or((Vec3::ONE, Vec3::ONE));
        self.object_scale = Some((total * scale, total_normal * normal_matrix));
        for p in &mut self.positions {
            *p *= scale;
        }
        for n in &mut self.normals {
            *n = (*n * normal_matrix).normalize_or(*n);
        }
        for c in &mut self.polygon_centroids {
            *c *= scale;
        }
        for n in &mut self.polygon_normals {
            *n = (*n * normal_matrix).normalize_or_zero();
        }
        for e in &mut self.polygon_edges {
            e[0] *= scale;
            e[1] *= scale;
        }
        let uniform = scale.x == scale.y && scale.y == scale.z;
        self.analytic = if uniform {
            self.analytic.map(|surface| match surface {
                AnalyticSurface::Sphere { center, radius } => AnalyticSurface::Sphere {
                    center: center * scale,
                    radius: radius * scale.x,
                },
                AnalyticSurface::Torus {
                    center,
                    major_radius,
                    minor_radius,
                } => AnalyticSurface::Torus {
                    center: center * scale,
                    major_radius: major_radius * scale.x,
                    minor_radius: minor_radius * scale.x,
                },
            })
        } else {
            None
        };
    }

    /// Centre and radius of a sphere around every vertex.
    #[must_use]
    pub fn bounding_sphere(&self) -> (Vec3, f32) {
        if self.positions.is_empty() {
            return (Vec3::ZERO, 1.0);
        }
        let (min, max) = self
            .positions
            .iter()
            .fold((Vec3::INFINITY, Vec3::NEG_INFINITY), |(lo, hi), p| {
                (lo.min(*p), hi.max(*p))
            });
        let center = (min + max) * 0.5;
        let radius = self
            .positions
            .iter()
            .map(|p| p.distance(center))
            .fold(0.0, f32::max);
        (center, radius.max(1e-6))
    }
}
