//! The split into render vertices: one per (position, shading normal) pair that a
//! triangle uses, from the unit normals that [`super::build_render_mesh`] computed.

use glam::Vec3;
use rayon::prelude::*;

use super::triangle::try_face_normal;
use crate::mesh::Mesh;

/// The render vertices: one per (position, shading normal) pair that a triangle uses.
pub(super) struct Split {
    pub positions: Vec<Vec3>,
    pub normals: Vec<Vec3>,
    pub source_vertex: Vec<u32>,
    pub triangles: Vec<[u32; 3]>,
    /// Triangle corners that had no normal and took their triangle's (see
    /// [`build_render_mesh`]).
    pub fallbacks: usize,
}

/// The general split, in the order of first use: `units` holds a unit normal per corner
/// (or per position, `per_position`), NaN where there is none, and a corner without one
/// takes its triangle's face normal, else the direction from `mesh_center`, else +z.
pub(super) fn split_by_first_use(
    mesh: &Mesh,
    units: &[Vec3],
    per_position: bool,
    mesh_center: Vec3,
) -> Split {
    // The render vertices made so far for each position, as linked lists (most positions
    // have one or two): a render vertex is found by its position and normal bits.
    let mut first_vertex_of = vec![u32::MAX; mesh.positions.len()];
    // One vertex per corner is the usual most (face normals split every corner): reserved
    // once, so that the arrays are not copied as they grow.
    let most = units.len();
    let mut next_same_position: Vec<u32> = Vec::with_capacity(most);
    let mut split = Split {
        positions: Vec::with_capacity(most),
        normals: Vec::with_capacity(most),
        source_vertex: Vec::with_capacity(most),
        triangles: Vec::with_capacity(mesh.triangle_count()),
        fallbacks: 0,
    };
    for (t, corners) in mesh.triangle_corners.iter().enumerate() {
        let mut triangle = [0u32; 3];
        for k in 0..3 {
            let corner = corners[k] as usize;
            let position_index = mesh.corner_positions[corner];
            let mut n = units[if per_position {
                position_index as usize
            } else {
                corner
            }];
            if n.is_nan() {
                split.fallbacks += 1;
                let p = mesh.positions[position_index as usize];
                let [pa, pb, pc] = mesh.triangle_positions(t);
                n = try_face_normal(pa, pb, pc)
                    .or_else(|| (p - mesh_center).try_normalize())
                    .unwrap_or(Vec3::Z);
            }
            let bits = |n: Vec3| [n.x.to_bits(), n.y.to_bits(), n.z.to_bits()];
            let mut found = first_vertex_of[position_index as usize];
            while found != u32::MAX && bits(split.normals[found as usize]) != bits(n) {
                found = next_same_position[found as usize];
            }
            if found == u32::MAX {
                found = split.positions.len() as u32;
                split
                    .positions
                    .push(mesh.positions[position_index as usize]);
                split.normals.push(n);
                split.source_vertex.push(position_index);
                next_same_position.push(first_vertex_of[position_index as usize]);
                first_vertex_of[position_index as usize] = found;
            }
            triangle[k] = found;
        }
        split.triangles.push(triangle);
    }
    split
}

/// The split when every position has one normal (no crease) and every position a
/// triangle uses has one (no fallback): one render vertex per used position, in position
/// order, all in parallel (the first-use split is serial). `None` when some used position
/// has no normal: the triangle's fallback then decides per corner.
pub(super) fn one_vertex_per_position(mesh: &Mesh, units: &[Vec3]) -> Option<Split> {
    use std::sync::atomic::{AtomicBool, Ordering};
    let used: Vec<AtomicBool> = (0..mesh.positions.len())
        .map(|_| AtomicBool::new(false))
        .collect();
    mesh.triangle_corners.par_iter().for_each(|corners| {
        for &c in corners {
            used[mesh.corner_positions[c as usize] as usize].store(true, Ordering::Relaxed);
        }
    });
    let used: Vec<bool> = used.into_iter().map(AtomicBool::into_inner).collect();
    if (0..units.len())
        .into_par_iter()
        .any(|p| used[p] && units[p].is_nan())
    {
        return None;
    }
    let mut vertex_of = vec![u32::MAX; mesh.positions.len()];
    let mut count = 0u32;
    for (p, vertex) in vertex_of.iter_mut().enumerate() {
        if used[p] {
            *vertex = count;
            count += 1;
        }
    }
    let kept = || {
        (0..mesh.positions.len())
            .into_par_iter()
            .filter(|&p| used[p])
    };
    Some(Split {
        positions: kept().map(|p| mesh.positions[p]).collect(),
        normals: kept().map(|p| units[p]).collect(),
        source_vertex: kept().map(|p| p as u32).collect(),
        triangles: mesh
            .triangle_corners
            .par_iter()
            .map(|corners| corners.map(|c| vertex_of[mesh.corner_positions[c as usize] as usize]))
            .collect(),
        fallbacks: 0,
    })
}

#[cfg(test)]
mod tests {
    use glam::DVec3;

    use super::super::{CornerNormals, NormalWeighting, build_render_mesh, shared_corner_normals};
    use super::*;
    use crate::mesh::procedural;
    use crate::warning::MeshWarning;

    /// Each position's unit normal under `weighting` with no crease (NaN where it has none),
    /// as `build_render_mesh` hands it to the split.
    fn units_without_crease(
        mesh: &Mesh,
        weighting: NormalWeighting,
        polygon_normals: &[Vec3],
    ) -> Vec<Vec3> {
        let CornerNormals::PerPosition(sums) =
            shared_corner_normals(mesh, weighting, 180.0, polygon_normals)
        else {
            panic!("no crease gives one normal per position");
        };
        sums.iter()
            .map(|n| n.try_normalize().map_or(Vec3::NAN, DVec3::as_vec3))
            .collect()
    }

    /// The parallel split (one vertex per position, for meshes without creases) draws
    /// exactly what the first-use split draws: as many vertices, and every triangle corner
    /// at the same position with the same normal, bit for bit; only the numbering differs.
    /// The cases include positions no triangle uses (dropped by both), and a position
    /// without a normal, for which the parallel split declines (the triangle's fallback
    /// decides per corner).
    #[test]
    fn one_vertex_per_position_draws_what_the_first_use_split_draws() {
        let mut unused = procedural::icosphere(2, 1.0, Vec3::ZERO);
        unused.positions.push(Vec3::splat(5.0));
        let lone = Mesh::from_polygons(
            vec![
                Vec3::ZERO,
                Vec3::X,
                Vec3::Y,
                Vec3::ZERO,
                Vec3::X,
                Vec3::X * 2.0,
            ],
            &[vec![0, 1, 2], vec![3, 4, 5]],
            None,
        );
        let cases = [
            ("icosphere", procedural::icosphere(3, 1.0, Vec3::ZERO)),
            ("uv sphere", procedural::uv_sphere(12, 24, 1.0, Vec3::ZERO)),
            (
                "irregular sphere",
                procedural::irregular_sphere(3, 0.3, 7, 1.0),
            ),
            ("quads", procedural::plane(2.0, 6)),
            ("unused position", unused),
        ];
        for (name, mesh) in &cases {
            let polygon_normals: Vec<Vec3> = (0..mesh.polygon_count())
                .map(|p| mesh.try_polygon_normal(p).unwrap_or(Vec3::ZERO))
                .collect();
            for weighting in [
                NormalWeighting::Mean,
                NormalWeighting::Area,
                NormalWeighting::Max,
            ] {
                let units = units_without_crease(mesh, weighting, &polygon_normals);
                let parallel = one_vertex_per_position(mesh, &units)
                    .unwrap_or_else(|| panic!("{name}: every used position has a normal"));
                let serial = split_by_first_use(mesh, &units, true, Vec3::ZERO);
                assert_eq!(parallel.positions.len(), serial.positions.len(), "{name}");
                assert_eq!(parallel.triangles.len(), serial.triangles.len(), "{name}");
                assert_eq!(parallel.fallbacks + serial.fallbacks, 0, "{name}");
                let corner = |split: &Split, t: usize, k: usize| {
                    let v = split.triangles[t][k] as usize;
                    let (p, n) = (split.positions[v], split.normals[v]);
                    (
                        split.source_vertex[v],
                        p.to_array().map(f32::to_bits),
                        n.to_array().map(f32::to_bits),
                    )
                };
                for t in 0..serial.triangles.len() {
                    for k in 0..3 {
                        assert_eq!(
                            corner(&parallel, t, k),
                            corner(&serial, t, k),
                            "{name} {t} {k}"
                        );
                    }
                }
            }
        }
        // Positions 3 and 5 are used only by a degenerate triangle: no normal there.
        let units = units_without_crease(&lone, NormalWeighting::Area, &[Vec3::Z, Vec3::ZERO]);
        assert!(one_vertex_per_position(&lone, &units).is_none());
        let (render, warnings) = build_render_mesh(&lone, NormalWeighting::Area, 180.0);
        assert!(render.normals.iter().all(|n| n.is_finite()));
        assert!(
            warnings
                .iter()
                .any(|w| matches!(w, MeshWarning::VerticesWithoutNormal(_))),
            "{warnings:?}"
        );
    }
}
