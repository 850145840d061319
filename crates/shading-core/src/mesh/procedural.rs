//! Built-in meshes, each with its parameters. All polygons wind counter-clockwise seen from
//! outside (right-handed), so that their normals point out of the surface.
//!
//! Parameters are clamped to the smallest mesh that still has the shape (a sphere has at
//! least 2 stacks and 3 slices); the scene parser rejects values outside the documented
//! ranges before they get here.

use std::collections::HashMap;
use std::f32::consts::{PI, TAU};

use glam::Vec3;

use super::{AnalyticSurface, Mesh};

/// A latitude-longitude sphere: `stacks` rings from pole to pole, `slices` around.
/// Quads in the body, triangles at the poles; every vertex lies on the sphere.
#[must_use]
pub fn uv_sphere(stacks: u32, slices: u32, radius: f32, center: Vec3) -> Mesh {
    let stacks = stacks.max(2);
    let slices = slices.max(3);
    let point = |theta: f32, phi: f32| {
        center
            + radius
                * Vec3::new(
                    theta.sin() * phi.cos(),
                    theta.cos(),
                    theta.sin() * phi.sin(),
                )
    };
    let mut positions = vec![point(0.0, 0.0)];
    for i in 1..stacks {
        let theta = PI * i as f32 / stacks as f32;
        for j in 0..slices {
            positions.push(point(theta, TAU * j as f32 / slices as f32));
        }
    }
    let south = positions.len() as u32;
    positions.push(point(PI, 0.0));
    let ring = |i: u32, j: u32| 1 + (i - 1) * slices + j % slices;
    let mut polygons = Vec::new();
    for j in 0..slices {
        polygons.push(vec![0, ring(1, j + 1), ring(1, j)]);
    }
    for i in 1..stacks - 1 {
        for j in 0..slices {
            polygons.push(vec![
                ring(i, j),
                ring(i, j + 1),
                ring(i + 1, j + 1),
                ring(i + 1, j),
            ]);
        }
    }
    for j in 0..slices {
        polygons.push(vec![ring(stacks - 1, j), ring(stacks - 1, j + 1), south]);
    }
    let mut mesh = Mesh::from_polygons(positions, &polygons, None);
    mesh.analytic = Some(AnalyticSurface::Sphere { center, radius });
    mesh
}

/// An icosahedron subdivided `subdivisions` times (each level splits every triangle into
/// four), with every vertex projected onto the sphere. Level 0 has 20 triangles, level n
/// has 20 * 4^n.
#[must_use]
pub fn icosphere(subdivisions: u32, radius: f32, center: Vec3) -> Mesh {
    let t = (1.0 + 5.0f32.sqrt()) / 2.0;
    let mut unit: Vec<Vec3> = [
        [-1.0, t, 0.0],
        [1.0, t, 0.0],
        [-1.0, -t, 0.0],
        [1.0, -t, 0.0],
        [0.0, -1.0, t],
        [0.0, 1.0, t],
        [0.0, -1.0, -t],
        [0.0, 1.0, -t],
        [t, 0.0, -1.0],
        [t, 0.0, 1.0],
        [-t, 0.0, -1.0],
        [-t, 0.0, 1.0],
    ]
    .iter()
    .map(|p| Vec3::from_array(*p).normalize())
    .collect();
    let mut triangles: Vec<[u32; 3]> = vec![
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    for _ in 0..subdivisions.min(10) {
        let mut midpoints: HashMap<(u32, u32), u32> = HashMap::new();
        let mut midpoint = |a: u32, b: u32, unit: &mut Vec<Vec3>| {
            *midpoints.entry((a.min(b), a.max(b))).or_insert_with(|| {
                unit.push(((unit[a as usize] + unit[b as usize]) * 0.5).normalize());
                unit.len() as u32 - 1
            })
        };
        let mut next = Vec::with_capacity(triangles.len() * 4);
        for [a, b, c] in triangles {
            let ab = midpoint(a, b, &mut unit);
            let bc = midpoint(b, c, &mut unit);
            let ca = midpoint(c, a, &mut unit);
            next.extend([[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]);
        }
        triangles = next;
    }
    let positions = unit.iter().map(|u| center + radius * *u).collect();
    let polygons: Vec<Vec<u32>> = triangles.iter().map(|t| t.to_vec()).collect();
    let mut mesh = Mesh::from_polygons(positions, &polygons, None);
    mesh.analytic = Some(AnalyticSurface::Sphere { center, radius });
    mesh
}

/// An icosphere whose vertices are moved *along* the sphere by up to `jitter` times the
/// edge length, in a direction fixed by `seed`: an irregular triangulation whose vertices
/// still lie exactly on the sphere (where Max's weights are exact and the others are not).
#[must_use]
pub fn irregular_sphere(subdivisions: u32, jitter: f32, seed: u64, radius: f32) -> Mesh {
    let mut mesh = icosphere(subdivisions, 1.0, Vec3::ZERO);
    let edge = 1.1 / 2.0f32.powi(subdivisions.min(10) as i32);
    let mut state = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
    let mut next = move || {
        // xorshift64*: deterministic, dependency-free.
        state ^= state >> 12;
        state ^= state << 25;
        state ^= state >> 27;
        (state.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 40) as f32 / (1u64 << 24) as f32 * 2.0 - 1.0
    };
    for p in &mut mesh.positions {
        let offset = Vec3::new(next(), next(), next()) * jitter * edge;
        let tangent = offset - p.dot(offset) * *p;
        *p = ((*p + tangent).normalize()) * radius;
    }
    mesh.analytic = Some(AnalyticSurface::Sphere {
        center: Vec3::ZERO,
        radius,
    });
    mesh
}

/// A torus around the y axis: `major_segments` around the ring, `minor_segments` around
/// the tube. Quads; every vertex lies on the torus.
#[must_use]
pub fn torus(
    major_radius: f32,
    minor_radius: f32,
    major_segments: u32,
    minor_segments: u32,
    center: Vec3,
) -> Mesh {
    let nu = major_segments.max(3);
    let nv = minor_segments.max(3);
    let mut positions = Vec::with_capacity((nu * nv) as usize);
    for i in 0..nu {
        let u = TAU * i as f32 / nu as f32;
        for j in 0..nv {
            let v = TAU * j as f32 / nv as f32;
            let ring = major_radius + minor_radius * v.cos();
            positions
                .push(center + Vec3::new(ring * u.cos(), minor_radius * v.sin(), ring * u.sin()));
        }
    }
    let index = |i: u32, j: u32| (i % nu) * nv + j % nv;
    let mut polygons = Vec::with_capacity((nu * nv) as usize);
    for i in 0..nu {
        for j in 0..nv {
            polygons.push(vec![
                index(i, j),
                index(i, j + 1),
                index(i + 1, j + 1),
                index(i + 1, j),
            ]);
        }
    }
    let mut mesh = Mesh::from_polygons(positions, &polygons, None);
    mesh.analytic = Some(AnalyticSurface::Torus {
        center,
        major_radius,
        minor_radius,
    });
    mesh
}

/// A cylinder around the y axis from `-height/2` to `height/2`, with `segments` side quads
/// and, if `caps`, one n-gon at each end (kept as an n-gon, as authored).
#[must_use]
pub fn cylinder(segments: u32, radius: f32, height: f32, caps: bool) -> Mesh {
    let n = segments.max(3);
    let mut positions = Vec::with_capacity(2 * n as usize);
    for y in [-0.5 * height, 0.5 * height] {
        for j in 0..n {
            let phi = TAU * j as f32 / n as f32;
            positions.push(Vec3::new(radius * phi.cos(), y, radius * phi.sin()));
        }
    }
    let bottom = |j: u32| j % n;
    let top = |j: u32| n + j % n;
    let mut polygons: Vec<Vec<u32>> = (0..n)
        .map(|j| vec![bottom(j), top(j), top(j + 1), bottom(j + 1)])
        .collect();
    if caps {
        polygons.push((0..n).rev().map(top).collect());
        polygons.push((0..n).map(bottom).collect());
    }
    Mesh::from_polygons(positions, &polygons, None)
}

/// An axis-aligned cube of edge `size` centred at the origin: 8 vertices, 6 quads.
#[must_use]
pub fn cube(size: f32) -> Mesh {
    let h = 0.5 * size;
    let positions = (0..8)
        .map(|i| {
            let s = |bit: u32| if i & (1 << bit) != 0 { h } else { -h };
            Vec3::new(s(0), s(1), s(2))
        })
        .collect();
    let polygons = [
        vec![1, 3, 7, 5],
        vec![0, 4, 6, 2],
        vec![2, 6, 7, 3],
        vec![0, 1, 5, 4],
        vec![4, 5, 7, 6],
        vec![0, 2, 3, 1],
    ];
    Mesh::from_polygons(positions, &polygons, None)
}

/// A square floor in the xz-plane at y = 0, facing up, of edge `size`, split into
/// `subdivisions` x `subdivisions` quads (few and large to show perspective distortion).
#[must_use]
pub fn plane(size: f32, subdivisions: u32) -> Mesh {
    let n = subdivisions.max(1);
    let step = size / n as f32;
    let mut positions = Vec::with_capacity(((n + 1) * (n + 1)) as usize);
    for i in 0..=n {
        for j in 0..=n {
            positions.push(Vec3::new(
                -0.5 * size + i as f32 * step,
                0.0,
                -0.5 * size + j as f32 * step,
            ));
        }
    }
    let index = |i: u32, j: u32| i * (n + 1) + j;
    let mut polygons = Vec::with_capacity((n * n) as usize);
    for i in 0..n {
        for j in 0..n {
            polygons.push(vec![
                index(i, j),
                index(i, j + 1),
                index(i + 1, j + 1),
                index(i + 1, j),
            ]);
        }
    }
    Mesh::from_polygons(positions, &polygons, None)
}

/// The lecture's "erroneous mean of normals": a zig-zag strip along x of `folds` equal
/// slanted quads, alternately rising and falling by `fold_height`. At every interior
/// vertex the two faces are mirror images, so their averaged normal is straight up (+y)
/// and Gouraud and Phong shade the corrugations as if the strip were flat.
#[must_use]
pub fn corrugated(folds: u32, fold_width: f32, fold_height: f32, depth: f32) -> Mesh {
    let n = folds.max(2);
    let length = n as f32 * fold_width;
    let mut positions = Vec::with_capacity(2 * (n + 1) as usize);
    for i in 0..=n {
        let x = -0.5 * length + i as f32 * fold_width;
        let y = if i % 2 == 1 { fold_height } else { 0.0 } - 0.5 * fold_height;
        positions.push(Vec3::new(x, y, -0.5 * depth));
        positions.push(Vec3::new(x, y, 0.5 * depth));
    }
    let polygons: Vec<Vec<u32>> = (0..n)
        .map(|i| vec![2 * i, 2 * i + 1, 2 * i + 3, 2 * i + 2])
        .collect();
    Mesh::from_polygons(positions, &polygons, None)
}

/// The lecture's shared-vertex problem: a panel in the xy-plane (facing +z) made of one
/// tall quad on the left beside two half-height quads on the right. The right quads share
/// the vertex B in the middle of the common edge; the left quad does not (a T-junction).
///
/// The authored normals follow a bump that tilts towards +x at mid-height, so B's normal
/// differs from what the left quad interpolates along the same edge: the shading steps
/// across the edge. `weld` makes B a corner of the left polygon too (a pentagon), which
/// removes the step.
#[must_use]
pub fn t_junction(weld: bool) -> Mesh {
    let grid = [
        (0.0, 0.0),
        (1.0, 0.0),
        (2.0, 0.0),
        (1.0, 1.0),
        (2.0, 1.0),
        (0.0, 2.0),
        (1.0, 2.0),
        (2.0, 2.0),
    ];
    let positions: Vec<Vec3> = grid
        .iter()
        .map(|&(x, y)| Vec3::new(x - 1.0, y - 1.0, 0.0))
        .collect();
    let normal_at = |y: f32| Vec3::new(1.2 * (1.0 - (y - 1.0).abs()), 0.0, 1.0).normalize();
    let left = if weld {
        vec![0, 1, 3, 6, 5]
    } else {
        vec![0, 1, 6, 5]
    };
    let polygons = [left, vec![1, 2, 4, 3], vec![3, 4, 7, 6]];
    let normals = polygons
        .iter()
        .flatten()
        .map(|&i| normal_at(grid[i as usize].1))
        .collect::<Vec<_>>();
    Mesh::from_polygons(positions, &polygons, Some(normals))
}

/// One quadrilateral in the xy-plane facing +z, for the lecture's orientation dependence.
/// Its authored normals tilt at two opposite corners, so that the four vertex shades form
/// a saddle (bright, dark, bright, dark): interpolation inside the quad then depends on
/// how it is split or scanned. `diagonal` (0 or 1) picks the triangulation.
#[must_use]
pub fn quad(diagonal: u32) -> Mesh {
    // A general convex quadrilateral: on an axis-aligned rectangle scanline interpolation
    // equals bilinear interpolation, which does not depend on orientation.
    let positions = vec![
        Vec3::new(-0.5, -0.5, 0.0),
        Vec3::new(0.6, -0.35, 0.0),
        Vec3::new(0.4, 0.55, 0.0),
        Vec3::new(-0.45, 0.4, 0.0),
    ];
    let normals = vec![
        Vec3::Z,
        Vec3::new(0.95, 0.0, 0.3).normalize(),
        Vec3::Z,
        Vec3::new(-0.95, 0.0, 0.3).normalize(),
    ];
    let mut mesh = Mesh::from_polygons(positions, &[vec![0, 1, 2, 3]], Some(normals));
    mesh.triangulate(diagonal as usize % 2);
    mesh
}

#[cfg(test)]
mod tests {
    use super::*;

    fn assert_outward(mesh: &Mesh, name: &str) {
        let (center, _) = mesh.bounding_sphere();
        for p in 0..mesh.polygon_count() {
            let n = mesh
                .try_polygon_normal(p)
                .unwrap_or_else(|| panic!("{name}: polygon {p} degenerate"));
            let c = mesh.polygon_centroid(p);
            assert!(n.dot(c - center) > 0.0, "{name}: polygon {p} points inward");
        }
    }

    #[test]
    fn closed_meshes_face_outward() {
        assert_outward(&uv_sphere(8, 12, 1.0, Vec3::ZERO), "uv-sphere");
        assert_outward(&icosphere(2, 1.0, Vec3::ZERO), "icosphere");
        assert_outward(&irregular_sphere(2, 0.3, 7, 1.0), "irregular sphere");
        assert_outward(&cube(2.0), "cube");
        assert_outward(&cylinder(16, 1.0, 2.0, true), "cylinder");
        // The torus is not star-shaped about its centre: check against the tube's circle.
        let t = torus(1.0, 0.3, 24, 12, Vec3::ZERO);
        let surface = t.analytic.unwrap();
        for p in 0..t.polygon_count() {
            let c = t.polygon_centroid(p);
            assert!(t.try_polygon_normal(p).unwrap().dot(surface.normal_at(c)) > 0.9);
        }
    }

    #[test]
    fn counts() {
        assert_eq!(icosphere(0, 1.0, Vec3::ZERO).triangle_count(), 20);
        assert_eq!(icosphere(3, 1.0, Vec3::ZERO).triangle_count(), 1280);
        assert_eq!(icosphere(3, 1.0, Vec3::ZERO).positions.len(), 642);
        let s = uv_sphere(8, 12, 1.0, Vec3::ZERO);
        assert_eq!(s.polygon_count(), 8 * 12);
        assert_eq!(s.triangle_count(), 2 * 12 + 6 * 12 * 2);
        assert_eq!(cube(1.0).triangle_count(), 12);
        assert_eq!(plane(10.0, 2).polygon_count(), 4);
        assert_eq!(cylinder(8, 1.0, 1.0, true).polygon_count(), 10);
        assert_eq!(t_junction(false).triangle_count(), 6);
        assert_eq!(t_junction(true).triangle_count(), 7);
    }

    #[test]
    fn sphere_vertices_lie_on_the_sphere() {
        let c = Vec3::new(1.0, 2.0, 3.0);
        for mesh in [uv_sphere(7, 9, 2.0, c), icosphere(2, 2.0, c)] {
            for p in &mesh.positions {
                assert!((p.distance(c) - 2.0).abs() < 1e-5);
            }
        }
        for p in &irregular_sphere(3, 0.3, 1, 1.5).positions {
            assert!((p.length() - 1.5).abs() < 1e-5);
        }
    }

    #[test]
    fn floor_and_strip_face_up() {
        for mesh in [plane(4.0, 3), corrugated(6, 0.5, 0.3, 2.0)] {
            for p in 0..mesh.polygon_count() {
                assert!(mesh.try_polygon_normal(p).unwrap().y > 0.0);
            }
        }
        for mesh in [t_junction(false), t_junction(true), quad(0), quad(1)] {
            for p in 0..mesh.polygon_count() {
                assert!(
                    mesh.try_polygon_normal(p)
                        .unwrap()
                        .abs_diff_eq(Vec3::Z, 1e-6)
                );
            }
        }
    }
}
