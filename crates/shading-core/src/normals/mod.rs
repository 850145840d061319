//! Face normals and vertex normals with a selectable weighting, and the crease angle that
//! decides which faces share a vertex normal.
//!
//! The weightings, for a vertex with incident triangles whose edges from the vertex are
//! `e1`, `e2` and whose unit face normal is `n_f`:
//! - `Mean`: the unweighted mean of the incident polygons' normals (Gouraud 1971). Each
//!   polygon counts once, however it is triangulated.
//! - `Area`: `e1 x e2`, the face normal weighted by twice the triangle's area.
//! - `Angle`: `n_f` weighted by the corner angle (Thurmer and Wuthrich 1998); independent
//!   of how the one-ring is triangulated. Needle triangles (sine of the corner below 1e-6)
//!   are skipped, since their face normal is noise.
//! - `Max`: `(e1 x e2) / (|e1|^2 |e2|^2)`, the sine of the corner over the product of the
//!   edge lengths (Max 1999). Exact when the vertex and its neighbours lie on a sphere.
//!
//! Sums are accumulated in f64, so that very small (1e-5) or very large (1e5) meshes do
//! not underflow or overflow the squared lengths in Max's weights.

use glam::{DVec3, Vec3};
use rayon::prelude::*;

use crate::mesh::{Mesh, RenderMesh};
pub use crate::shading::NormalWeighting;
use crate::warning::MeshWarning;

mod split;
mod triangle;

use split::{one_vertex_per_position, split_by_first_use};
pub use triangle::{corner_weighted_normal, try_face_normal};
use triangle::{triangle_angle_weighted, triangle_max_weighted};

/// Per-position vertex normals of `mesh`, all faces shared (no crease), for measuring
/// weightings against an analytic surface. Positions used by no usable face get `None`.
#[must_use]
pub fn vertex_normals(mesh: &Mesh, weighting: NormalWeighting) -> Vec<Option<Vec3>> {
    let sums = corner_sums(mesh, weighting);
    let mut per_vertex = vec![DVec3::ZERO; mesh.positions.len()];
    for (c, sum) in sums.iter().enumerate() {
        per_vertex[mesh.corner_positions[c] as usize] += *sum;
    }
    per_vertex
        .iter()
        .map(|n| n.try_normalize().map(|n| n.as_vec3()))
        .collect()
}

/// The contribution of each polygon corner under `weighting`, from the polygon's own edges
/// at that corner (so a planar quad counts the same however it is triangulated). For a
/// triangle these are exactly the per-triangle weights of the papers; for Max's weights the
/// polygon form is still exact on a sphere, since the inversion argument only needs the
/// ring of edge neighbours.
fn corner_sums(mesh: &Mesh, weighting: NormalWeighting) -> Vec<DVec3> {
    let pos = |c: usize| mesh.positions[mesh.corner_positions[c] as usize].as_dvec3();
    per_polygon_corner(mesh, DVec3::ZERO, |p, out| {
        let corners = mesh.polygon_corners(p);
        // A triangle's corners share their work (and need no Newell sum).
        if corners.len() == 3 && matches!(weighting, NormalWeighting::Angle | NormalWeighting::Max)
        {
            let (a, b, c) = (
                pos(corners.start),
                pos(corners.start + 1),
                pos(corners.start + 2),
            );
            out.copy_from_slice(&if weighting == NormalWeighting::Angle {
                triangle_angle_weighted(a, b, c)
            } else {
                triangle_max_weighted(a, b, c)
            });
            return;
        }
        // The corners after and before corner c, around the polygon (compared, not `% n`:
        // an integer division per corner is slow next to the rest).
        let next = |c: usize| {
            if c + 1 == corners.end {
                corners.start
            } else {
                c + 1
            }
        };
        let prev = |c: usize| {
            if c == corners.start {
                corners.end - 1
            } else {
                c - 1
            }
        };
        // Newell's vector area: twice the area times the unit normal.
        let mut vector_area = DVec3::ZERO;
        for c in corners.clone() {
            vector_area += (pos(c) - pos(corners.start)).cross(pos(next(c)) - pos(corners.start));
        }
        let Some(unit) = vector_area.try_normalize() else {
            return;
        };
        for (i, sum) in out.iter_mut().enumerate() {
            let c = corners.start + i;
            let (next, prev) = (next(c), prev(c));
            *sum = match weighting {
                NormalWeighting::Mean => unit,
                NormalWeighting::Angle | NormalWeighting::Max => {
                    corner_weighted_normal(weighting, pos(c), pos(next), pos(prev))
                }
                _ => vector_area,
            };
        }
    })
}

/// One value per polygon corner, `fill(p, corners of p)` for each polygon `p`, with the
/// polygons in parallel blocks (each block's corners are one contiguous run): the result
/// is the same on any number of threads.
fn per_polygon_corner<T: Copy + Send + Sync>(
    mesh: &Mesh,
    initial: T,
    fill: impl Fn(usize, &mut [T]) + Sync,
) -> Vec<T> {
    const BLOCK: usize = 4096;
    let mut out = vec![initial; mesh.corner_positions.len()];
    let mut blocks = Vec::with_capacity(mesh.polygon_count() / BLOCK + 1);
    let mut rest = out.as_mut_slice();
    for first in (0..mesh.polygon_count()).step_by(BLOCK) {
        let last = (first + BLOCK).min(mesh.polygon_count());
        let len = (mesh.polygon_offsets[last] - mesh.polygon_offsets[first]) as usize;
        let (block, tail) = rest.split_at_mut(len);
        blocks.push((first..last, block));
        rest = tail;
    }
    blocks.into_par_iter().for_each(|(polygons, block)| {
        let base = mesh.polygon_offsets[polygons.start] as usize;
        for p in polygons {
            let corners = mesh.polygon_corners(p);
            fill(p, &mut block[corners.start - base..corners.end - base]);
        }
    });
    out
}

/// Builds what the rasterizers draw: shading normals under `weighting`, with vertices split
/// wherever two polygons meet at more than `crease_angle_deg` (180 shares every normal;
/// 0 splits at every edge between non-coplanar polygons).
///
/// Degenerate faces contribute nothing. A vertex left with no usable face gets the face
/// normal of its triangle if there is one, else the direction from the mesh centre, else
/// +z, and a warning counts such vertices: never NaN.
#[must_use]
pub fn build_render_mesh(
    mesh: &Mesh,
    weighting: NormalWeighting,
    crease_angle_deg: f32,
) -> (RenderMesh, Vec<MeshWarning>) {
    // The edges need none of the normals: they are found beside them (both have serial
    // parts, so the two overlap on two cores).
    let (normals, (polygon_edges, edge_polygons)) = rayon::join(
        || shading_normals(mesh, weighting, crease_angle_deg),
        || -> (Vec<[Vec3; 2]>, Vec<[u32; 2]>) {
            mesh.polygon_edges_with_faces()
                .into_par_iter()
                .map(|(e, faces)| {
                    let ends = [mesh.positions[e[0] as usize], mesh.positions[e[1] as usize]];
                    (ends, faces)
                })
                .unzip()
        },
    );
    let ShadingNormals {
        polygon_normals,
        polygon_centroids,
        mesh_center,
        units,
        per_position,
        mut warnings,
    } = normals;

    // Split: one vertex per (position, normal) pair.
    let mut render = RenderMesh {
        triangle_polygon: mesh.triangle_polygon.clone(),
        polygon_normals,
        polygon_centroids,
        polygon_edges,
        edge_polygons,
        analytic: mesh.analytic,
        ..RenderMesh::default()
    };
    let split = if per_position {
        one_vertex_per_position(mesh, &units)
    } else {
        None
    }
    .unwrap_or_else(|| split_by_first_use(mesh, &units, per_position, mesh_center));
    if split.fallbacks > 0 {
        warnings.push(MeshWarning::VerticesWithoutNormal(split.fallbacks));
    }
    (render.positions, render.normals) = (split.positions, split.normals);
    (render.source_vertex, render.triangles) = (split.source_vertex, split.triangles);
    (render, warnings)
}

/// What the split needs of the normals: the polygons' unit normals and centroids, the
/// mesh's centre (for the fallback), and each corner's (or, `per_position`, each
/// position's) unit shading normal in f32, NaN where it has none.
struct ShadingNormals {
    polygon_normals: Vec<Vec3>,
    polygon_centroids: Vec<Vec3>,
    mesh_center: Vec3,
    units: Vec<Vec3>,
    per_position: bool,
    warnings: Vec<MeshWarning>,
}

fn shading_normals(
    mesh: &Mesh,
    weighting: NormalWeighting,
    crease_angle_deg: f32,
) -> ShadingNormals {
    let mut warnings = Vec::new();
    let polygon_count = mesh.polygon_count();
    let (polygon_normals, polygon_centroids): (Vec<Vec3>, Vec<Vec3>) = (0..polygon_count)
        .into_par_iter()
        .map(|p| {
            (
                mesh.try_polygon_normal(p).unwrap_or(Vec3::ZERO),
                mesh.polygon_centroid(p),
            )
        })
        .unzip();
    let (mesh_center, _) = mesh.bounding_sphere();

    // The candidate normal of every polygon corner, before splitting into vertices.
    let corner_normals = match weighting {
        NormalWeighting::Face => {
            CornerNormals::PerCorner(per_polygon_corner(mesh, DVec3::ZERO, |p, out| {
                out.fill(polygon_normals[p].as_dvec3());
            }))
        }
        NormalWeighting::Analytic if mesh.analytic.is_some() || mesh.exact_normals => {
            CornerNormals::PerCorner(exact_corner_normals(mesh))
        }
        NormalWeighting::Authored if mesh.authored_normals.is_some() => {
            let authored = mesh.authored_normals.as_deref().unwrap_or_default();
            CornerNormals::PerCorner(
                (0..mesh.corner_positions.len())
                    .into_par_iter()
                    .map(|c| {
                        authored
                            .get(c)
                            .map_or(DVec3::ZERO, |n| n.as_dvec3().normalize_or_zero())
                    })
                    .collect(),
            )
        }
        _ => {
            let weighting = match weighting {
                NormalWeighting::Authored => {
                    warnings.push(MeshWarning::NormalsMissing {
                        computed_with: NormalWeighting::Area,
                    });
                    NormalWeighting::Area
                }
                NormalWeighting::Analytic => {
                    warnings.push(MeshWarning::NoExactNormals {
                        computed_with: NormalWeighting::Area,
                    });
                    NormalWeighting::Area
                }
                _ => weighting,
            };
            shared_corner_normals(mesh, weighting, crease_angle_deg, &polygon_normals)
        }
    };

    // Each corner's (or each position's) unit normal in f32, NaN where it has none: the
    // triangle decides then.
    let unit = |n: &DVec3| n.try_normalize().map_or(Vec3::NAN, DVec3::as_vec3);
    let (units, per_position) = match &corner_normals {
        CornerNormals::PerCorner(n) => (n.par_iter().map(unit).collect::<Vec<_>>(), false),
        CornerNormals::PerPosition(n) => (n.par_iter().map(unit).collect(), true),
    };
    drop(corner_normals);
    ShadingNormals {
        polygon_normals,
        polygon_centroids,
        mesh_center,
        units,
        per_position,
        warnings,
    }
}

/// Unnormalized vertex normals before the split: one per polygon corner, or one per
/// position where every corner at a position shares it (no crease).
enum CornerNormals {
    PerCorner(Vec<DVec3>),
    PerPosition(Vec<DVec3>),
}

/// The exact surface normal at every polygon corner: the analytic surface's at the
/// corner's position, or the mesh's exact authored normals (the teapot's patch normals).
fn exact_corner_normals(mesh: &Mesh) -> Vec<DVec3> {
    match (&mesh.analytic, &mesh.authored_normals) {
        (Some(surface), _) => mesh
            .corner_positions
            .par_iter()
            .map(|&v| surface.normal_at(mesh.positions[v as usize]).as_dvec3())
            .collect(),
        (None, Some(exact)) => exact.par_iter().map(|n| n.as_dvec3()).collect(),
        (None, None) => vec![DVec3::ZERO; mesh.corner_positions.len()],
    }
}

/// Corner normals under a sharing weighting: each corner sums the contributions of the
/// corners at the same position whose polygon normal is within the crease angle of its own.
fn shared_corner_normals(
    mesh: &Mesh,
    weighting: NormalWeighting,
    crease_angle_deg: f32,
    polygon_normals: &[Vec3],
) -> CornerNormals {
    let sums = corner_sums(mesh, weighting);
    let vertex_count = mesh.positions.len();
    if crease_angle_deg >= 180.0 {
        let mut per_vertex = vec![DVec3::ZERO; vertex_count];
        for (c, sum) in sums.iter().enumerate() {
            per_vertex[mesh.corner_positions[c] as usize] += *sum;
        }
        // Every corner at a position has the same normal: keep one per position.
        return CornerNormals::PerPosition(per_vertex);
    }
    // The polygon of each corner, and vertex -> incident corners as compressed rows.
    let mut corner_polygon = vec![0u32; mesh.corner_positions.len()];
    for p in 0..mesh.polygon_count() {
        for c in mesh.polygon_corners(p) {
            corner_polygon[c] = p as u32;
        }
    }
    let mut starts = vec![0u32; vertex_count + 1];
    for &v in &mesh.corner_positions {
        starts[v as usize + 1] += 1;
    }
    for v in 0..vertex_count {
        starts[v + 1] += starts[v];
    }
    let mut fill = starts.clone();
    let mut incident = vec![0u32; mesh.corner_positions.len()];
    for (c, &v) in mesh.corner_positions.iter().enumerate() {
        incident[fill[v as usize] as usize] = c as u32;
        fill[v as usize] += 1;
    }
    let cos_crease = f64::from(crease_angle_deg.max(0.0).to_radians().cos());
    let per_corner = (0..mesh.corner_positions.len())
        .into_par_iter()
        .map(|c| {
            let own = polygon_normals[corner_polygon[c] as usize].as_dvec3();
            let v = mesh.corner_positions[c] as usize;
            let mut sum = DVec3::ZERO;
            for &other in &incident[starts[v] as usize..starts[v + 1] as usize] {
                let other_normal =
                    polygon_normals[corner_polygon[other as usize] as usize].as_dvec3();
                // 1e-9 slack: coplanar faces must always share despite rounding.
                if other as usize == c || own.dot(other_normal) >= cos_crease - 1e-9 {
                    sum += sums[other as usize];
                }
            }
            sum
        })
        .collect();
    CornerNormals::PerCorner(per_corner)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::procedural;

    fn angle_error_deg(mesh: &Mesh, weighting: NormalWeighting) -> (f64, f64) {
        let surface = mesh.analytic.expect("analytic mesh");
        let normals = vertex_normals(mesh, weighting);
        let (mut sum, mut max) = (0.0f64, 0.0f64);
        for (p, n) in mesh.positions.iter().zip(&normals) {
            let n = n.expect("every vertex has a normal").as_dvec3();
            let exact = surface.normal_at(*p).as_dvec3();
            // atan2 of |cross| and dot: acos near 1 would floor at ~3e-4 rad in f32.
            let angle = n.cross(exact).length().atan2(n.dot(exact)).to_degrees();
            sum += angle;
            max = max.max(angle);
        }
        (sum / normals.len() as f64, max)
    }

    #[test]
    fn face_normal_of_degenerate_triangle_is_none() {
        assert_eq!(try_face_normal(Vec3::ZERO, Vec3::X, Vec3::Y), Some(Vec3::Z));
        assert_eq!(try_face_normal(Vec3::ZERO, Vec3::X, Vec3::X * 3.0), None);
        assert_eq!(try_face_normal(Vec3::ONE, Vec3::ONE, Vec3::ONE), None);
        // Tiny but well-shaped triangles still have a normal (relative test).
        assert_eq!(
            try_face_normal(Vec3::ZERO, Vec3::X * 1e-6, Vec3::Y * 1e-6),
            Some(Vec3::Z)
        );
    }

    #[test]
    fn max_weights_are_exact_on_irregular_spheres() {
        // Every vertex of these meshes lies on the sphere, so Max's normal is exact; the
        // irregular one breaks the symmetry that makes the other weightings look good.
        // 1e-5 rad is 5.7e-4 degrees.
        for seed in 1..4 {
            let mesh = procedural::irregular_sphere(3, 0.35, seed, 1.0);
            let (mean, max) = angle_error_deg(&mesh, NormalWeighting::Max);
            assert!(
                max.to_radians() < 1e-5,
                "seed {seed}: Max mean {mean} max {max} degrees"
            );
            for other in [
                NormalWeighting::Mean,
                NormalWeighting::Area,
                NormalWeighting::Angle,
            ] {
                let (other_mean, _) = angle_error_deg(&mesh, other);
                assert!(
                    other_mean > 0.05,
                    "{other:?} is unexpectedly exact: {other_mean} degrees"
                );
            }
        }
        let (_, max) = angle_error_deg(
            &procedural::uv_sphere(9, 13, 2.0, Vec3::ONE),
            NormalWeighting::Max,
        );
        assert!(max.to_radians() < 1e-5, "uv sphere: {max} degrees");
    }

    #[test]
    fn every_weighting_converges_on_the_sphere() {
        for weighting in [
            NormalWeighting::Mean,
            NormalWeighting::Area,
            NormalWeighting::Angle,
            NormalWeighting::Max,
        ] {
            // Mean angular error at levels 1 to 5 (80 to 20480 triangles) falls at every level.
            let errors: Vec<f64> = (1..6)
                .map(|level| {
                    angle_error_deg(&procedural::irregular_sphere(level, 0.3, 5, 1.0), weighting).0
                })
                .collect();
            // Each level halves the edge length; the error must fall by at least 1.5x (or be
            // at float precision already, as Max's is).
            for w in errors.windows(2) {
                assert!(
                    w[1] * 1.5 < w[0] || w[1] < 1e-3,
                    "{weighting:?}: {errors:?}"
                );
            }
            assert!(errors[4] < 1.0, "{weighting:?}: {errors:?}");
        }
    }

    #[test]
    fn crease_angle_makes_a_cube_hard_or_smooth() {
        let cube = procedural::cube(2.0);
        let (hard, warnings) = build_render_mesh(&cube, NormalWeighting::Area, 60.0);
        assert!(warnings.is_empty());
        assert_eq!(hard.vertex_count(), 24, "3 normals at each of 8 corners");
        for (p, n) in hard.positions.iter().zip(&hard.normals) {
            // Each hard normal is an axis, on the side of the corner.
            assert!((n.abs().max_element() - 1.0).abs() < 1e-6);
            assert!(n.dot(*p) > 0.0);
        }
        let (smooth, _) = build_render_mesh(&cube, NormalWeighting::Area, 180.0);
        assert_eq!(smooth.vertex_count(), 8);
        for (p, n) in smooth.positions.iter().zip(&smooth.normals) {
            assert!(
                n.abs_diff_eq(p.normalize(), 1e-6),
                "corner normal along the diagonal"
            );
        }
        let (faceted, _) = build_render_mesh(&cube, NormalWeighting::Face, 180.0);
        assert_eq!(faceted.vertex_count(), 24);
        // Seen along a body diagonal, the silhouette is the 6 edges of a hexagon.
        assert_eq!(faceted.edge_polygons.len(), 12);
        assert_eq!(faceted.silhouette_edges(Vec3::new(5.0, 4.0, 3.0)).len(), 6);
        // Seen straight down the z axis, the 4 edges around the front face.
        assert_eq!(faceted.silhouette_edges(Vec3::new(0.0, 0.0, 5.0)).len(), 4);
    }

    #[test]
    fn mean_counts_each_polygon_once() {
        // At a cube corner, three quads meet; one corner is a triangulation diagonal end
        // for some quads. Mean over polygons gives exactly the diagonal direction.
        let (smooth, _) = build_render_mesh(&procedural::cube(2.0), NormalWeighting::Mean, 180.0);
        for (p, n) in smooth.positions.iter().zip(&smooth.normals) {
            assert!(n.abs_diff_eq(p.normalize(), 1e-6), "{p} {n}");
        }
    }

    #[test]
    fn corrugated_strip_averages_to_straight_up() {
        let strip = procedural::corrugated(6, 0.5, 0.4, 2.0);
        let (render, _) = build_render_mesh(&strip, NormalWeighting::Area, 180.0);
        let interior = render
            .positions
            .iter()
            .zip(&render.normals)
            .filter(|(p, _)| p.x.abs() < 1.4)
            .collect::<Vec<_>>();
        assert!(!interior.is_empty());
        for (_, n) in interior {
            assert!(n.abs_diff_eq(Vec3::Y, 1e-6), "{n}");
        }
    }

    #[test]
    fn degenerate_faces_give_fallback_not_nan() {
        // A mesh whose only face is degenerate: each corner falls back, with a warning.
        let mesh = Mesh::from_polygons(
            vec![Vec3::ZERO, Vec3::X, Vec3::X * 2.0],
            &[vec![0, 1, 2]],
            None,
        );
        for weighting in NormalWeighting::ALL {
            let (render, warnings) = build_render_mesh(&mesh, weighting, 30.0);
            assert!(
                render
                    .normals
                    .iter()
                    .all(|n| n.is_finite() && (n.length() - 1.0).abs() < 1e-5)
            );
            assert!(
                warnings
                    .iter()
                    .any(|w| matches!(w, MeshWarning::VerticesWithoutNormal(3))),
                "{weighting:?} {warnings:?}"
            );
        }
    }

    #[test]
    fn authored_normals_are_kept_and_missing_ones_are_reported() {
        let (render, warnings) =
            build_render_mesh(&procedural::quad(0), NormalWeighting::Authored, 180.0);
        assert!(warnings.is_empty());
        assert_eq!(render.vertex_count(), 4);
        assert!(render.normals[1].x > 0.8);
        let (_, warnings) =
            build_render_mesh(&procedural::cube(1.0), NormalWeighting::Authored, 180.0);
        assert_eq!(
            warnings,
            vec![MeshWarning::NormalsMissing {
                computed_with: NormalWeighting::Area
            }]
        );
    }
}
