//! One triangle's part in the normals: its unit face normal, and its weighted
//! contribution to the normal at a corner under each weighting (see the weightings in
//! [`super`]).

use glam::{DVec3, Vec3};

use super::NormalWeighting;

/// The unit normal of triangle `a b c` (counter-clockwise), or `None` when it has no area.
#[must_use]
pub fn try_face_normal(a: Vec3, b: Vec3, c: Vec3) -> Option<Vec3> {
    try_face_normal_f64(a.as_dvec3(), b.as_dvec3(), c.as_dvec3()).map(|n| n.as_vec3())
}

fn try_face_normal_f64(a: DVec3, b: DVec3, c: DVec3) -> Option<DVec3> {
    let e1 = b - a;
    let e2 = c - a;
    let cross = e1.cross(e2);
    // Relative test: scale-free, so a tiny but well-shaped triangle still has a normal.
    let scale = e1.length() * e2.length();
    if !(cross.length() > 1e-12 * scale) {
        return None;
    }
    cross.try_normalize()
}

/// The weighted contribution of one triangle to the normal at its corner `a` (with the
/// other corners `b`, `c` in counter-clockwise order). `Mean`, `Face` and `Authored` are
/// not corner weightings and fall back to `Area` here.
#[must_use]
pub fn corner_weighted_normal(weighting: NormalWeighting, a: DVec3, b: DVec3, c: DVec3) -> DVec3 {
    let e1 = b - a;
    let e2 = c - a;
    let cross = e1.cross(e2);
    let l1 = e1.length_squared();
    let l2 = e2.length_squared();
    if !(l1 > 0.0 && l2 > 0.0) {
        return DVec3::ZERO;
    }
    match weighting {
        NormalWeighting::Angle => {
            let area = cross.length();
            let sin = area / (l1 * l2).sqrt();
            if !(sin > 1e-6) {
                return DVec3::ZERO;
            }
            let angle = area.atan2(e1.dot(e2));
            // The unit normal cross / |cross|, times the corner's angle.
            cross * (angle / area)
        }
        NormalWeighting::Max => cross / (l1 * l2),
        _ => cross,
    }
}
