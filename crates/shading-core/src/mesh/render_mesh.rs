//! What the rasterizers (CPU and GPU) draw: vertices split where the shading normal is not
//! shared, one unit normal per vertex, and each triangle's polygon with its face normal
//! and centroid (for flat shading). Built by [`crate::normals::build_render_mesh`], once per
//! change of mesh, weighting or crease angle, never per frame.

use glam::Vec3;

use super::AnalyticSurface;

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
    /// The polygons on the two sides of each polygon edge (`u32::MAX`: none).
    pub edge_polygons: Vec<[u32; 2]>,
    /// The analytic surface approximated, if any.
    pub analytic: Option<AnalyticSurface>,
}

impl RenderMesh {
    #[must_use]
    pub fn triangle_count(&self) -> usize {
        self.triangles.len()
    }

    #[must_use]
    pub fn vertex_count(&self) -> usize {
        self.positions.len()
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
                let facing = |p: u32| p != u32::MAX && self.polygon_faces_eye(p, eye_in_world);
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
