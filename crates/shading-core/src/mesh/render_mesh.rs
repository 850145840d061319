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
