//! The Utah teapot from Newell's 32 bicubic Bezier patches (`teapot_data.rs`), tessellated
//! at any number of segments per patch side, with the exact surface normal of the patch at
//! every vertex.
//!
//! A patch is `p(u, v) = sum_i sum_j B_i(v) B_j(u) P_ij` with the cubic Bernstein
//! polynomials `B`, rows `i` of the control net along `v` and columns `j` along `u`. Its
//! exact normal is `dp/du x dp/dv`, normalized. Where that cross product vanishes (the lid
//! knob and the bottom centre, where a whole row of control points is one point, so
//! `dp/du = 0` along it) the normal is the limit from inside the patch, which is the axis
//! there: defined, never NaN.
//!
//! The data is z up; the mesh is y up (x stays, the spout points along +x).

use std::collections::HashMap;
use std::sync::OnceLock;

use glam::{DVec3, Vec3};

use super::Mesh;
use super::teapot_data::{CONTROL_POINTS, PATCHES};

/// How many patches the teapot has.
pub const PATCH_COUNT: usize = PATCHES.len();

/// The default segments per patch side (8: 2,048 quads before welding).
pub const DEFAULT_TESSELLATION: u32 = 8;

/// The segments per patch side the scene format allows.
pub const TESSELLATION_RANGE: std::ops::RangeInclusive<u32> = 1..=128;

/// Control point `k` (1-based, as in the data) in the mesh's frame: y up.
fn control_point(k: u16) -> DVec3 {
    let [x, y, z] = CONTROL_POINTS[usize::from(k) - 1];
    DVec3::new(x, z, -y)
}

/// The cubic Bernstein polynomials at `t` and their derivatives.
fn bernstein(t: f64) -> ([f64; 4], [f64; 4]) {
    let s = 1.0 - t;
    (
        [s * s * s, 3.0 * t * s * s, 3.0 * t * t * s, t * t * t],
        [
            -3.0 * s * s,
            3.0 * s * s - 6.0 * t * s,
            6.0 * t * s - 3.0 * t * t,
            3.0 * t * t,
        ],
    )
}

/// A point of the patch surface and its partial derivatives.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PatchPoint {
    /// The point, in the patches' frame (y up, unscaled).
    pub position: DVec3,
    /// The partial derivative of the position in `u`.
    pub d_du: DVec3,
    /// The partial derivative of the position in `v`.
    pub d_dv: DVec3,
}

/// Patch `patch` (0-based) at `(u, v)` in `[0, 1]^2`, in f64.
#[must_use]
pub fn patch_point(patch: usize, u: f64, v: f64) -> PatchPoint {
    let (bu, dbu) = bernstein(u);
    let (bv, dbv) = bernstein(v);
    let net = &PATCHES[patch];
    let mut point = PatchPoint {
        position: DVec3::ZERO,
        d_du: DVec3::ZERO,
        d_dv: DVec3::ZERO,
    };
    for i in 0..4 {
        for j in 0..4 {
            let c = control_point(net[4 * i + j]);
            point.position += bv[i] * bu[j] * c;
            point.d_du += bv[i] * dbu[j] * c;
            point.d_dv += dbv[i] * bu[j] * c;
        }
    }
    point
}

/// The exact outward unit normal of patch `patch` at `(u, v)`. At a degenerate point
/// (a collapsed row of control points) it is the limit from inside the patch; if even that
/// fails, the axis pointing away from the teapot's middle height.
#[must_use]
pub fn patch_normal(patch: usize, u: f64, v: f64) -> DVec3 {
    let at = |u: f64, v: f64| {
        let p = patch_point(patch, u, v);
        // The data's columns and rows run so that u x v points out of the teapot.
        p.d_du.cross(p.d_dv)
    };
    let n = at(u, v);
    if n.length_squared() > 1e-20 {
        return n.normalize();
    }
    // Step towards the patch centre: the normal there tends to the limit as the step goes
    // to zero, and 1e-7 is far below what any tessellation resolves.
    const STEP: f64 = 1e-7;
    let inward = |t: f64| t + STEP * (0.5 - t).signum();
    if let Some(n) = at(inward(u), inward(v)).try_normalize() {
        return n;
    }
    let y = patch_point(patch, u, v).position.y;
    if y > 1.5 { DVec3::Y } else { DVec3::NEG_Y }
}

/// The translation and scale that put the exact teapot in the unit sphere (the centre of
/// its bounding box at the origin, the farthest surface point at distance 1), measured on
/// a fine sampling so that it is the same for every tessellation.
#[must_use]
pub fn unit_sphere_fit() -> (DVec3, f64) {
    static FIT: OnceLock<(DVec3, f64)> = OnceLock::new();
    *FIT.get_or_init(|| {
        const SAMPLES: u32 = 64;
        let points: Vec<DVec3> = (0..PATCH_COUNT)
            .flat_map(|patch| {
                (0..=SAMPLES).flat_map(move |i| {
                    (0..=SAMPLES).map(move |j| {
                        let t = |k: u32| f64::from(k) / f64::from(SAMPLES);
                        patch_point(patch, t(j), t(i)).position
                    })
                })
            })
            .collect();
        let (min, max) = points
            .iter()
            .fold((DVec3::INFINITY, DVec3::NEG_INFINITY), |(lo, hi), p| {
                (lo.min(*p), hi.max(*p))
            });
        let center = 0.5 * (min + max);
        let radius = points
            .iter()
            .map(|p| p.distance(center))
            .fold(0.0, f64::max);
        (center, 1.0 / radius)
    })
}

/// Where a tessellation's triangles lie on the patches: for triangle `t` (of
/// `Mesh::triangle_corners`), its patch and each corner's `(u, v)` there.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PatchParameters {
    /// The patch (0-based) of each triangle.
    pub triangle_patch: Vec<u16>,
    /// The `(u, v)` on its patch of each triangle's three corners.
    pub triangle_uv: Vec<[[f64; 2]; 3]>,
}

impl PatchParameters {
    /// The patch and `(u, v)` at barycentric `weights` of triangle `t`.
    #[must_use]
    pub fn at(&self, t: usize, weights: [f64; 3]) -> (usize, f64, f64) {
        let uv = &self.triangle_uv[t];
        let (mut u, mut v) = (0.0, 0.0);
        for k in 0..3 {
            u += weights[k] * uv[k][0];
            v += weights[k] * uv[k][1];
        }
        (usize::from(self.triangle_patch[t]), u, v)
    }
}

/// The teapot tessellated at `tessellation` segments per patch side (clamped to
/// [`TESSELLATION_RANGE`]): one quad per grid cell, vertices on the exact surface, shared
/// across patch borders (the patches store each border twice), and every corner's authored
/// normal the exact normal of its patch there (`Mesh::exact_normals` is set). Cells that
/// collapse at the lid knob and the bottom centre become triangles. With `fit_unit_sphere`
/// the mesh is moved and scaled by [`unit_sphere_fit`], the same for every tessellation.
/// Without `weld` each patch keeps its own border vertices (the lecture's "shared
/// vertices" problem: smooth normals then stop at every patch border).
#[must_use]
pub fn teapot(tessellation: u32, fit_unit_sphere: bool, weld: bool) -> Mesh {
    tessellate(tessellation, fit_unit_sphere, weld).0
}

/// [`teapot`], and where each of its triangles lies on the patches.
#[must_use]
pub fn tessellate(tessellation: u32, fit_unit_sphere: bool, weld: bool) -> (Mesh, PatchParameters) {
    let n = tessellation.clamp(*TESSELLATION_RANGE.start(), *TESSELLATION_RANGE.end());
    let (center, scale) = if fit_unit_sphere {
        unit_sphere_fit()
    } else {
        (DVec3::ZERO, 1.0)
    };
    let side = n as usize + 1;
    let mut positions: Vec<Vec3> = Vec::new();
    let mut index_of: HashMap<[u32; 4], u32> = HashMap::new();
    let mut polygon_offsets = vec![0u32];
    let mut corner_positions = Vec::new();
    let mut normals = Vec::new();
    let mut corner_uv: Vec<[f64; 2]> = Vec::new();
    let mut polygon_patch: Vec<u16> = Vec::new();
    for patch in 0..PATCH_COUNT {
        let t = |k: usize| k as f64 / f64::from(n);
        // The grid of this patch: welded position indices, exact normals, parameters.
        let mut grid = Vec::with_capacity(side * side);
        for i in 0..side {
            for j in 0..side {
                let (u, v) = (t(j), t(i));
                let position = ((patch_point(patch, u, v).position - center) * scale).as_vec3();
                let [x, y, z] = [position.x, position.y, position.z].map(f32::to_bits);
                let key = [x, y, z, if weld { 0 } else { patch as u32 }];
                let index = *index_of.entry(key).or_insert_with(|| {
                    positions.push(position);
                    positions.len() as u32 - 1
                });
                grid.push((index, patch_normal(patch, u, v).as_vec3(), [u, v]));
            }
        }
        for i in 0..n as usize {
            for j in 0..n as usize {
                // Counter-clockwise seen from outside (the normal is du x dv).
                let cell = [
                    grid[i * side + j],
                    grid[i * side + j + 1],
                    grid[(i + 1) * side + j + 1],
                    grid[(i + 1) * side + j],
                ];
                let start = corner_positions.len();
                for (k, &(index, normal, uv)) in cell.iter().enumerate() {
                    let repeats = (k > 0 && corner_positions[corner_positions.len() - 1] == index)
                        || (k == 3 && corner_positions[start] == index);
                    if !repeats {
                        corner_positions.push(index);
                        normals.push(normal);
                        corner_uv.push(uv);
                    }
                }
                if corner_positions.len() - start < 3 {
                    corner_positions.truncate(start);
                    normals.truncate(start);
                    corner_uv.truncate(start);
                } else {
                    polygon_offsets.push(corner_positions.len() as u32);
                    polygon_patch.push(patch as u16);
                }
            }
        }
    }
    let mut mesh =
        Mesh::from_corner_list(positions, polygon_offsets, corner_positions, Some(normals));
    mesh.exact_normals = true;
    let parameters = PatchParameters {
        triangle_patch: mesh
            .triangle_polygon
            .iter()
            .map(|&p| polygon_patch[p as usize])
            .collect(),
        triangle_uv: mesh
            .triangle_corners
            .iter()
            .map(|corners| corners.map(|c| corner_uv[c as usize]))
            .collect(),
    };
    (mesh, parameters)
}

/// Where the ray `origin + t dir` meets patch `patch`, by Newton's method on
/// `p(u, v) - (origin + t dir) = 0` from the guess `(u, v)` (a tessellation's
/// interpolated parameters), with the patch mapped by `to_world` (a point of the data's
/// frame, y up, to the world). Returns `(u, v, t)` once the step is below 1e-12, or `None`
/// if it does not converge or leaves the patch.
#[must_use]
pub fn intersect_patch(
    patch: usize,
    guess: (f64, f64),
    origin: DVec3,
    dir: DVec3,
    to_world: &PatchToWorld,
) -> Option<(f64, f64, f64)> {
    let (mut u, mut v) = guess;
    let mut t = (to_world.point(patch_point(patch, u, v).position) - origin).dot(dir)
        / dir.length_squared();
    for _ in 0..16 {
        let p = patch_point(patch, u, v);
        let residual = to_world.point(p.position) - (origin + t * dir);
        let jacobian =
            glam::DMat3::from_cols(to_world.vector(p.d_du), to_world.vector(p.d_dv), -dir);
        if jacobian.determinant().abs() < 1e-300 {
            return None;
        }
        let step = jacobian.inverse() * residual;
        u -= step.x;
        v -= step.y;
        t -= step.z;
        const SLACK: f64 = 1e-9;
        if !(-SLACK..=1.0 + SLACK).contains(&u) || !(-SLACK..=1.0 + SLACK).contains(&v) {
            return None;
        }
        if step.x.abs().max(step.y.abs()) < 1e-12 && step.z.abs() < 1e-12 * t.abs().max(1.0) {
            return Some((u.clamp(0.0, 1.0), v.clamp(0.0, 1.0), t));
        }
    }
    None
}

/// The map from the patches' frame (y up, unscaled) to the world: the unit-sphere fit,
/// then the scene's per-axis `scale`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PatchToWorld {
    /// The point of the patches' frame that the fit moves to the origin (zero without the fit).
    pub center: DVec3,
    /// The fit's uniform scale (1 without the fit).
    pub fit_scale: f64,
    /// The scene's per-axis scale, applied after the fit.
    pub scale: DVec3,
}

impl PatchToWorld {
    /// The map with the unit-sphere fit if `fit_unit_sphere`, then `scale`.
    #[must_use]
    pub fn new(fit_unit_sphere: bool, scale: Vec3) -> Self {
        let (center, fit_scale) = if fit_unit_sphere {
            unit_sphere_fit()
        } else {
            (DVec3::ZERO, 1.0)
        };
        Self {
            center,
            fit_scale,
            scale: scale.as_dvec3(),
        }
    }

    /// A point of the patches' frame, in the world.
    #[must_use]
    pub fn point(&self, p: DVec3) -> DVec3 {
        self.scale * ((p - self.center) * self.fit_scale)
    }

    /// A tangent vector (a derivative of the patch).
    #[must_use]
    pub fn vector(&self, d: DVec3) -> DVec3 {
        self.scale * (d * self.fit_scale)
    }

    /// A unit normal, by the inverse transpose.
    #[must_use]
    pub fn normal(&self, n: DVec3) -> DVec3 {
        (n / self.scale).normalize_or(n)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The rim, body, lid and bottom are surfaces of revolution made of four quarter
    /// patches; the handle and spout are symmetric about the plane z = 0 (the data's y = 0).
    /// A mistyped control point breaks one of these.
    #[test]
    fn the_data_has_the_teapots_symmetries() {
        let key = |p: DVec3| [p.x, p.y, p.z].map(|c| (c * 1e4).round() as i64);
        let nets = |range: std::ops::Range<usize>| -> Vec<Vec<[i64; 3]>> {
            range
                .map(|patch| {
                    let mut net: Vec<[i64; 3]> = PATCHES[patch]
                        .iter()
                        .map(|&k| key(control_point(k)))
                        .collect();
                    net.sort_unstable();
                    net
                })
                .collect()
        };
        // A quarter turn about the axis maps each group of four onto itself.
        for group in [0..4, 4..8, 8..12, 20..24, 24..28, 28..32] {
            for patch in group.clone() {
                let turned: Vec<[i64; 3]> = {
                    let mut net: Vec<[i64; 3]> = PATCHES[patch]
                        .iter()
                        .map(|&k| {
                            let p = control_point(k);
                            key(DVec3::new(-p.z, p.y, p.x))
                        })
                        .collect();
                    net.sort_unstable();
                    net
                };
                assert!(
                    nets(group.clone()).contains(&turned),
                    "patch {} is not a quarter turn of its group",
                    patch + 1
                );
            }
        }
        // Handle and spout: the mirror image of patch 2k is patch 2k + 1.
        for pair in [[12, 13], [14, 15], [16, 17], [18, 19]] {
            let mirrored: Vec<[i64; 3]> = {
                let mut net: Vec<[i64; 3]> = PATCHES[pair[0]]
                    .iter()
                    .map(|&k| {
                        let p = control_point(k);
                        key(DVec3::new(p.x, p.y, -p.z))
                    })
                    .collect();
                net.sort_unstable();
                net
            };
            assert_eq!(nets(pair[1]..pair[1] + 1)[0], mirrored, "patches {pair:?}");
        }
    }

    #[test]
    fn neighbouring_patches_share_their_borders() {
        // Every edge of the welded mesh is used by at most two polygons, and the only
        // open borders are the spout's tip, the rim's top edge and the lid's bottom
        // edge (where the lid rests in the pot), and the handle's and spout's ends, which
        // meet the body without sharing its vertices.
        let mesh = teapot(6, false, true);
        let mut uses: HashMap<[u32; 2], u32> = HashMap::new();
        for p in 0..mesh.polygon_count() {
            let corners = mesh.polygon_corners(p);
            let k = corners.len();
            for i in 0..k {
                let a = mesh.corner_positions[corners.start + i];
                let b = mesh.corner_positions[corners.start + (i + 1) % k];
                *uses.entry([a.min(b), a.max(b)]).or_default() += 1;
            }
        }
        assert!(uses.values().all(|&n| n <= 2), "an edge with 3 polygons");
        let open = uses.values().filter(|&&n| n == 1).count();
        // 6 segments per side: rim top (4 patches) and lid rim (4), spout tip (2) and
        // spout base (2), handle ends (2 + 2): 16 patch sides.
        assert_eq!(open, 16 * 6, "open border edges");
    }

    #[test]
    fn normals_point_out_and_the_poles_have_the_axis() {
        // Out of the body: away from the axis.
        for patch in 4..12 {
            let p = patch_point(patch, 0.5, 0.5).position;
            let radial = DVec3::new(p.x, 0.0, p.z);
            assert!(
                patch_normal(patch, 0.5, 0.5).dot(radial) > 0.5,
                "patch {patch}"
            );
        }
        // The lid's knob and the bottom's centre: the axis, not NaN.
        for patch in 20..24 {
            for u in [0.0, 0.3, 1.0] {
                let n = patch_normal(patch, u, 0.0);
                assert!(n.abs_diff_eq(DVec3::Y, 1e-3), "lid {patch}: {n}");
            }
        }
        for patch in 28..32 {
            let n = patch_normal(patch, 0.5, 0.0);
            assert!(n.abs_diff_eq(DVec3::NEG_Y, 1e-3), "bottom {patch}: {n}");
        }
        // Every polygon of a fine tessellation faces the way its exact normals do (a coarse
        // one may not: a quad across the spout's tight lip spans a fold).
        let mesh = teapot(32, true, true);
        let normals = mesh.authored_normals.as_ref().unwrap();
        assert!(
            normals
                .iter()
                .all(|n| n.is_finite() && (n.length() - 1.0).abs() < 1e-5)
        );
        for p in 0..mesh.polygon_count() {
            let Some(face) = mesh.try_polygon_normal(p) else {
                continue;
            };
            for c in mesh.polygon_corners(p) {
                assert!(
                    face.dot(normals[c]) > 0.0,
                    "polygon {p}: {face} {}",
                    normals[c]
                );
            }
        }
    }

    #[test]
    fn tessellations_share_one_fit_and_lie_on_the_surface() {
        let (coarse, fine) = (teapot(2, true, true), teapot(16, true, true));
        let (c, r) = fine.bounding_sphere();
        assert!(c.length() < 0.02 && (r - 1.0).abs() < 0.02, "{c} {r}");
        // Grid points of the coarse one are grid points of the fine one.
        let fine_points: std::collections::HashSet<[u32; 3]> = fine
            .positions
            .iter()
            .map(|p| [p.x, p.y, p.z].map(f32::to_bits))
            .collect();
        let shared = coarse
            .positions
            .iter()
            .filter(|p| fine_points.contains(&[p.x, p.y, p.z].map(f32::to_bits)))
            .count();
        assert!(shared * 10 >= coarse.positions.len() * 9, "{shared}");
        assert_eq!(
            teapot(8, true, true).polygon_count(),
            teapot(8, true, true).polygon_count()
        );
    }

    #[test]
    fn newton_puts_a_ray_hit_on_the_patch() {
        let to_world = PatchToWorld::new(false, Vec3::ONE);
        // A ray from the axis at height 1.2, out between the spout and the handle, meets the
        // body where its radius is near 2.
        let (origin, dir) = (
            DVec3::new(0.0, 1.2, 0.0),
            DVec3::new(1.0, 0.0, 1.0).normalize(),
        );
        let hits: Vec<(usize, f64, f64, f64)> = (4..12)
            .filter_map(|patch| {
                intersect_patch(patch, (0.5, 0.5), origin, dir, &to_world)
                    .map(|(u, v, t)| (patch, u, v, t))
            })
            .collect();
        assert!(!hits.is_empty());
        for (patch, u, v, t) in hits {
            let p = patch_point(patch, u, v).position;
            assert!(p.distance(origin + t * dir) < 1e-9, "patch {patch}: {p}");
            assert!(
                (DVec3::new(p.x, 0.0, p.z).length() - 2.0).abs() < 0.05,
                "{p}"
            );
        }
        // A ray that misses the teapot finds nothing.
        let up = DVec3::new(0.0, 1.0, 0.0);
        assert!((0..PATCH_COUNT).all(|patch| {
            intersect_patch(patch, (0.5, 0.5), DVec3::new(9.0, 0.0, 9.0), up, &to_world).is_none()
        }));
    }
}
