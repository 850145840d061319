//! Polygon meshes as authored (quads and n-gons kept), their triangulation, and the
//! analytic surface a procedural mesh approximates, if any.
//!
//! - [`procedural`]: the built-in meshes (spheres, torus, the lecture's problem meshes).
//! - [`obj`]: Wavefront OBJ loading through tobj, wrapped and validated.
//! - [`render_mesh`]: what the rasterizers draw: split vertices with shading normals.
//! - [`teapot`]: the Utah teapot from Newell's Bezier patches, at any tessellation.

pub mod obj;
pub mod procedural;
pub mod render_mesh;
pub mod teapot;
mod teapot_data;

use glam::{DVec3, Vec3};
use rayon::prelude::*;

pub use render_mesh::RenderMesh;

/// Marks "no polygon" on the far side of a boundary edge.
pub const NO_POLYGON: u32 = u32::MAX;

/// The exact surface a mesh approximates, for the analytic reference and normal errors.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum AnalyticSurface {
    /// A sphere of `radius` around `center`.
    Sphere {
        /// The sphere's centre.
        center: Vec3,
        /// The sphere's radius.
        radius: f32,
    },
    /// A torus around the y axis through `center`.
    Torus {
        /// The torus's centre.
        center: Vec3,
        /// Distance from `center` to the middle of the tube.
        major_radius: f32,
        /// The tube's radius.
        minor_radius: f32,
    },
}

impl AnalyticSurface {
    /// The exact outward unit normal at the surface point nearest to `point`.
    #[must_use]
    pub fn normal_at(&self, point: Vec3) -> Vec3 {
        match *self {
            Self::Sphere { center, .. } => (point - center).normalize_or(Vec3::Y),
            Self::Torus {
                center,
                major_radius,
                ..
            } => {
                let p = point - center;
                let ring = Vec3::new(p.x, 0.0, p.z).normalize_or(Vec3::X) * major_radius;
                (p - ring).normalize_or(Vec3::Y)
            }
        }
    }
}

/// A polygon mesh: positions, polygons as authored, optional authored normals and a
/// triangulation of the polygons.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    /// Vertex positions, in object space (before `[mesh] scale`).
    pub positions: Vec<Vec3>,
    /// Polygon `p` has corners `polygon_offsets[p]..polygon_offsets[p + 1]`.
    pub polygon_offsets: Vec<u32>,
    /// The position index of each polygon corner.
    pub corner_positions: Vec<u32>,
    /// Authored normals, one per polygon corner (parallel to `corner_positions`).
    pub authored_normals: Option<Vec<Vec3>>,
    /// Triangles as three corner indices (into `corner_positions`).
    pub triangle_corners: Vec<[u32; 3]>,
    /// The polygon each triangle came from.
    pub triangle_polygon: Vec<u32>,
    /// The analytic surface this mesh approximates, if any.
    pub analytic: Option<AnalyticSurface>,
    /// The authored normals are the exact normals of the surface the mesh samples (the
    /// teapot's patch normals), so `normals = "analytic"` may use them.
    pub exact_normals: bool,
}

impl Mesh {
    /// Builds a mesh from polygons (lists of position indices) and triangulates each as a
    /// fan from its first corner. Indices must be valid (the OBJ loader checks first).
    #[must_use]
    pub fn from_polygons(
        positions: Vec<Vec3>,
        polygons: &[Vec<u32>],
        authored_normals: Option<Vec<Vec3>>,
    ) -> Self {
        let mut polygon_offsets = Vec::with_capacity(polygons.len() + 1);
        let mut corner_positions = Vec::new();
        polygon_offsets.push(0);
        for polygon in polygons {
            corner_positions.extend_from_slice(polygon);
            polygon_offsets.push(corner_positions.len() as u32);
        }
        Self::from_corner_list(
            positions,
            polygon_offsets,
            corner_positions,
            authored_normals,
        )
    }

    /// [`Mesh::from_polygons`] with the polygons already flat: polygon `p`'s corners are
    /// `corner_positions[polygon_offsets[p]..polygon_offsets[p + 1]]`.
    #[must_use]
    pub fn from_corner_list(
        positions: Vec<Vec3>,
        polygon_offsets: Vec<u32>,
        corner_positions: Vec<u32>,
        authored_normals: Option<Vec<Vec3>>,
    ) -> Self {
        let mut mesh = Self {
            positions,
            polygon_offsets,
            corner_positions,
            authored_normals,
            ..Self::default()
        };
        mesh.triangulate(0);
        mesh
    }

    /// Re-triangulates every polygon as a fan starting at corner `first_corner` (modulo
    /// the polygon's size). For a quad, 0 and 1 choose the two diagonals.
    pub fn triangulate(&mut self, first_corner: usize) {
        self.triangle_corners.clear();
        self.triangle_polygon.clear();
        for p in 0..self.polygon_count() {
            let start = self.polygon_offsets[p] as usize;
            let count = self.polygon_offsets[p + 1] as usize - start;
            if count < 3 {
                continue;
            }
            // Corner (first_corner + i) mod count, with one division per polygon.
            let first = first_corner % count;
            let corner = |i: usize| {
                let k = first + i;
                (start + if k < count { k } else { k - count }) as u32
            };
            for i in 1..count - 1 {
                self.triangle_corners
                    .push([corner(0), corner(i), corner(i + 1)]);
                self.triangle_polygon.push(p as u32);
            }
        }
    }

    /// The number of polygons.
    #[must_use]
    pub fn polygon_count(&self) -> usize {
        self.polygon_offsets.len().saturating_sub(1)
    }

    /// The number of triangles in the triangulation.
    #[must_use]
    pub fn triangle_count(&self) -> usize {
        self.triangle_corners.len()
    }

    /// The corner range of polygon `p`.
    #[must_use]
    pub fn polygon_corners(&self, p: usize) -> std::ops::Range<usize> {
        self.polygon_offsets[p] as usize..self.polygon_offsets[p + 1] as usize
    }

    /// The three positions of triangle `t`.
    #[must_use]
    pub fn triangle_positions(&self, t: usize) -> [Vec3; 3] {
        self.triangle_corners[t].map(|c| self.positions[self.corner_positions[c as usize] as usize])
    }

    /// The unit normal of polygon `p` by Newell's method (robust for non-planar
    /// polygons), or `None` when the polygon has no area.
    #[must_use]
    pub fn try_polygon_normal(&self, p: usize) -> Option<Vec3> {
        let corners = self.polygon_corners(p);
        let mut sum = DVec3::ZERO;
        let at = |c: usize| self.positions[self.corner_positions[c] as usize].as_dvec3();
        let origin = at(corners.start);
        if corners.len() == 3 {
            // The sum below for a triangle, whose other two terms are exactly zero.
            let c = corners.start;
            return (at(c + 1) - origin)
                .cross(at(c + 2) - origin)
                .try_normalize()
                .map(|v| v.as_vec3());
        }
        // Each edge (corner, next corner), the last one closing the polygon (compared, not
        // `% n`: an integer division per corner is slow next to the cross product).
        for c in corners.clone() {
            let next = if c + 1 == corners.end {
                corners.start
            } else {
                c + 1
            };
            sum += (at(c) - origin).cross(at(next) - origin);
        }
        sum.try_normalize().map(|v| v.as_vec3())
    }

    /// The centroid (vertex average) of polygon `p`: where flat shading evaluates it.
    #[must_use]
    pub fn polygon_centroid(&self, p: usize) -> Vec3 {
        let corners = self.polygon_corners(p);
        let n = corners.len().max(1) as f64;
        let sum: DVec3 = corners
            .map(|c| self.positions[self.corner_positions[c] as usize].as_dvec3())
            .sum();
        (sum / n).as_vec3()
    }

    /// Centre of the bounding box and the radius of the bounding sphere around it
    /// (computed in f64, so that meshes of 1e-30 units still have a radius).
    #[must_use]
    pub fn bounding_sphere(&self) -> (Vec3, f32) {
        let (center, radius) = self.bounding_sphere_f64();
        (center.as_vec3(), radius as f32)
    }

    fn bounding_sphere_f64(&self) -> (DVec3, f64) {
        if self.positions.is_empty() {
            return (DVec3::ZERO, 1.0);
        }
        let (min, max) = self
            .positions
            .iter()
            .fold((DVec3::INFINITY, DVec3::NEG_INFINITY), |(lo, hi), p| {
                (lo.min(p.as_dvec3()), hi.max(p.as_dvec3()))
            });
        let center = (min + max) * 0.5;
        let radius = self
            .positions
            .iter()
            .map(|p| p.as_dvec3().distance(center))
            .fold(0.0, f64::max);
        (center, if radius > 0.0 { radius } else { 1.0 })
    }

    /// Moves and scales the mesh so that it sits in the unit sphere at the origin. The
    /// analytic surface, if any, moves with it.
    pub fn fit_unit_sphere(&mut self) {
        let (center_f64, radius_f64) = self.bounding_sphere_f64();
        for p in &mut self.positions {
            *p = ((p.as_dvec3() - center_f64) / radius_f64).as_vec3();
        }
        let (center, scale) = (center_f64.as_vec3(), (1.0 / radius_f64) as f32);
        self.analytic = self.analytic.map(|surface| match surface {
            AnalyticSurface::Sphere {
                center: c,
                radius: r,
            } => AnalyticSurface::Sphere {
                center: (c - center) * scale,
                radius: r * scale,
            },
            AnalyticSurface::Torus {
                center: c,
                major_radius,
                minor_radius,
            } => AnalyticSurface::Torus {
                center: (c - center) * scale,
                major_radius: major_radius * scale,
                minor_radius: minor_radius * scale,
            },
        });
    }

    /// Reverses every polygon's corner order (and so its facing), keeping the first corner.
    pub fn flip_winding(&mut self) {
        for p in 0..self.polygon_count() {
            let corners = self.polygon_corners(p);
            self.corner_positions[corners.start + 1..corners.end].reverse();
            if let Some(normals) = &mut self.authored_normals {
                normals[corners.start + 1..corners.end].reverse();
            }
        }
        self.triangulate(0);
    }

    /// Merges vertices with bit-identical positions (patch seams in files that store each
    /// patch's border twice), so that smooth normals are shared across them. Polygons that
    /// collapse are kept; the normals code ignores their zero area. Returns how many
    /// vertices were merged.
    pub fn weld_identical_positions(&mut self) -> usize {
        let mut first: std::collections::HashMap<[u32; 3], u32> = std::collections::HashMap::new();
        let remap: Vec<u32> = self
            .positions
            .iter()
            .enumerate()
            .map(|(i, p)| {
                *first
                    .entry([p.x.to_bits(), p.y.to_bits(), p.z.to_bits()])
                    .or_insert(i as u32)
            })
            .collect();
        let merged = self.positions.len() - first.len();
        for c in &mut self.corner_positions {
            *c = remap[*c as usize];
        }
        merged
    }

    /// The undirected edges of the polygons (not of the triangulation), each once.
    #[must_use]
    pub fn polygon_edges(&self) -> Vec<[u32; 2]> {
        self.polygon_edges_with_faces()
            .into_iter()
            .map(|(e, _)| e)
            .collect()
    }

    /// Each undirected polygon edge with the polygons on its two sides (`NO_POLYGON` where
    /// there is none: a boundary edge). An edge shared by more than two polygons keeps the
    /// first two.
    #[must_use]
    pub fn polygon_edges_with_faces(&self) -> Vec<([u32; 2], [u32; 2])> {
        // Bucket the directed polygon edges by their smaller end (a counting sort, linear
        // in the number of edges), then sort each small bucket by (other end, polygon):
        // the order of a full sort of (edge, polygon), at a fraction of its cost.
        let each_edge = |f: &mut dyn FnMut(u32, u32, u32)| {
            for p in 0..self.polygon_count() {
                let corners = self.polygon_corners(p);
                for c in corners.clone() {
                    let next = if c + 1 == corners.end {
                        corners.start
                    } else {
                        c + 1
                    };
                    let (a, b) = (self.corner_positions[c], self.corner_positions[next]);
                    if a != b {
                        f(a.min(b), a.max(b), p as u32);
                    }
                }
            }
        };
        let mut starts = vec![0u32; self.positions.len() + 1];
        each_edge(&mut |low, _, _| starts[low as usize + 1] += 1);
        for v in 0..self.positions.len() {
            starts[v + 1] += starts[v];
        }
        let mut fill = starts.clone();
        let mut bucketed = vec![(0u32, 0u32); *starts.last().unwrap_or(&0) as usize];
        each_edge(&mut |low, high, p| {
            bucketed[fill[low as usize] as usize] = (high, p);
            fill[low as usize] += 1;
        });
        // Buckets in parallel blocks of vertices, each block's edges in order; the blocks
        // concatenated in order give the same list on any number of threads.
        const BLOCK: usize = 8192;
        let mut blocks = Vec::with_capacity(self.positions.len() / BLOCK + 1);
        let mut rest = bucketed.as_mut_slice();
        for first in (0..self.positions.len()).step_by(BLOCK) {
            let last = (first + BLOCK).min(self.positions.len());
            let (block, tail) = rest.split_at_mut((starts[last] - starts[first]) as usize);
            blocks.push((first..last, block));
            rest = tail;
        }
        let per_block: Vec<Vec<([u32; 2], [u32; 2])>> = blocks
            .into_par_iter()
            .map(|(vertices, block)| {
                let base = starts[vertices.start] as usize;
                let mut out: Vec<([u32; 2], [u32; 2])> = Vec::with_capacity(block.len() / 2 + 1);
                for low in vertices {
                    let bucket =
                        &mut block[starts[low] as usize - base..starts[low + 1] as usize - base];
                    bucket.sort_unstable();
                    for &(high, polygon) in bucket.iter() {
                        let edge = [low as u32, high];
                        match out.last_mut() {
                            Some((last, faces)) if *last == edge => {
                                if faces[1] == NO_POLYGON && faces[0] != polygon {
                                    faces[1] = polygon;
                                }
                            }
                            _ => out.push((edge, [polygon, NO_POLYGON])),
                        }
                    }
                }
                out
            })
            .collect();
        per_block.concat()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quad_triangulates_along_either_diagonal() {
        let positions = vec![Vec3::ZERO, Vec3::X, Vec3::new(1.0, 1.0, 0.0), Vec3::Y];
        let mut mesh = Mesh::from_polygons(positions, &[vec![0, 1, 2, 3]], None);
        assert_eq!(mesh.triangle_corners, vec![[0, 1, 2], [0, 2, 3]]);
        mesh.triangulate(1);
        assert_eq!(mesh.triangle_corners, vec![[1, 2, 3], [1, 3, 0]]);
        assert_eq!(mesh.polygon_count(), 1);
        assert_eq!(mesh.try_polygon_normal(0), Some(Vec3::Z));
        assert!(
            mesh.polygon_centroid(0)
                .abs_diff_eq(Vec3::new(0.5, 0.5, 0.0), 1e-6)
        );
        assert_eq!(mesh.polygon_edges().len(), 4);
    }

    #[test]
    fn edges_with_faces_match_a_full_sort() {
        // The bucketed edge list against the obvious implementation: sort every
        // (edge, polygon) pair, keep the first two distinct polygons per edge.
        let naive = |mesh: &Mesh| {
            let mut edges = Vec::new();
            for p in 0..mesh.polygon_count() {
                let c = mesh.polygon_corners(p);
                for i in 0..c.len() {
                    let a = mesh.corner_positions[c.start + i];
                    let b = mesh.corner_positions[c.start + (i + 1) % c.len()];
                    if a != b {
                        edges.push(([a.min(b), a.max(b)], p as u32));
                    }
                }
            }
            edges.sort_unstable();
            let mut out: Vec<([u32; 2], [u32; 2])> = Vec::new();
            for (edge, p) in edges {
                match out.last_mut() {
                    Some((last, faces)) if *last == edge => {
                        if faces[1] == NO_POLYGON && faces[0] != p {
                            faces[1] = p;
                        }
                    }
                    _ => out.push((edge, [p, NO_POLYGON])),
                }
            }
            out
        };
        let mut odd = Mesh::from_polygons(
            vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::ONE, Vec3::Z],
            // A quad, a triangle sharing an edge twice over, a polygon with a repeated
            // corner, and an edge shared by three polygons.
            &[
                vec![0, 1, 3, 2],
                vec![1, 0, 4],
                vec![2, 2, 3],
                vec![0, 1, 2],
                vec![4, 3, 1, 1],
            ],
            None,
        );
        odd.weld_identical_positions();
        for mesh in [
            procedural::icosphere(3, 1.0, Vec3::ZERO),
            procedural::irregular_sphere(2, 0.3, 7, 1.0),
            procedural::torus(1.0, 0.3, 12, 7, Vec3::ZERO),
            procedural::plane(2.0, 5),
            odd,
        ] {
            assert_eq!(mesh.polygon_edges_with_faces(), naive(&mesh));
        }
    }

    #[test]
    fn degenerate_polygon_has_no_normal() {
        let positions = vec![Vec3::ZERO, Vec3::X, Vec3::X * 2.0];
        let mesh = Mesh::from_polygons(positions, &[vec![0, 1, 2]], None);
        assert_eq!(mesh.try_polygon_normal(0), None);
    }
}
