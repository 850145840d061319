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
            let angle = corner_angle(e1, e2, area);
            // The unit normal cross / |cross|, times the corner's angle.
            cross * (angle / area)
        }
        NormalWeighting::Max => cross / (l1 * l2),
        _ => cross,
    }
}

/// The angle-weighted contributions of triangle `a b c` (counter-clockwise) to the normals
/// at its corners `a`, `b` and `c`: what [`corner_weighted_normal`] gives at each corner
/// under [`NormalWeighting::Angle`], up to rounding, with the work shared: one cross
/// product and its length for all three corners, the edge lengths once, two angles by
/// `corner_angle` and the third as pi minus them. A corner whose sine is not above 1e-6
/// (the triangle is a sliver there) contributes nothing, as there.
#[must_use]
pub(super) fn triangle_angle_weighted(a: DVec3, b: DVec3, c: DVec3) -> [DVec3; 3] {
    let (ab, ac, bc) = (b - a, c - a, c - b);
    let cross = ab.cross(ac);
    let area = cross.length();
    let (l_ab, l_ac, l_bc) = (ab.length(), ac.length(), bc.length());
    let lengths = [l_ab * l_ac, l_ab * l_bc, l_ac * l_bc];
    if !(area > 0.0) {
        return [DVec3::ZERO; 3];
    }
    let at_a = half_angle_form(ab.dot(ac), lengths[0], area);
    let at_b = half_angle_form(-ab.dot(bc), lengths[1], area);
    let at_c = std::f64::consts::PI - at_a - at_b;
    let unit = cross / area;
    let weight = |angle: f64, lengths: f64| {
        // sin = area / lengths > 1e-6, without the division.
        if area > 1e-6 * lengths {
            unit * angle
        } else {
            DVec3::ZERO
        }
    };
    [
        weight(at_a, lengths[0]),
        weight(at_b, lengths[1]),
        weight(at_c, lengths[2]),
    ]
}

/// Max's weights at the corners of triangle `a b c` (counter-clockwise): what
/// [`corner_weighted_normal`] gives at each corner under [`NormalWeighting::Max`], up to
/// rounding, with one cross product for all three corners (each corner's is the same
/// vector) and each squared edge length once.
#[must_use]
pub(super) fn triangle_max_weighted(a: DVec3, b: DVec3, c: DVec3) -> [DVec3; 3] {
    let (ab, ac, bc) = (b - a, c - a, c - b);
    let cross = ab.cross(ac);
    let (s_ab, s_ac, s_bc) = (
        ab.length_squared(),
        ac.length_squared(),
        bc.length_squared(),
    );
    let weight = |s1: f64, s2: f64| {
        if s1 > 0.0 && s2 > 0.0 {
            cross / (s1 * s2)
        } else {
            DVec3::ZERO
        }
    };
    [weight(s_ab, s_ac), weight(s_ab, s_bc), weight(s_ac, s_bc)]
}

/// The angle between `e1` and `e2`, in [0, pi], given `cross_length` = |e1 x e2|; without
/// `atan2`. With L = |e1| |e2| and d = e1 . e2, the half angle's tangent is
/// |e1 x e2| / (L + d) when d >= 0 (an angle up to pi/2), and the supplement's is
/// |e1 x e2| / (L - d) otherwise: either is in [0, 1], where `atan_unit` holds, and
/// neither subtracts nearly equal numbers. Within 5e-8 rad of the exact angle (measured:
/// 2.7e-8 at most, tested).
#[must_use]
pub fn corner_angle(e1: DVec3, e2: DVec3, cross_length: f64) -> f64 {
    let lengths = (e1.length_squared() * e2.length_squared()).sqrt();
    half_angle_form(e1.dot(e2), lengths, cross_length)
}

/// [`corner_angle`] from the dot product, the product of the lengths and the cross
/// product's length.
fn half_angle_form(dot: f64, lengths: f64, cross_length: f64) -> f64 {
    // One path for both signs, chosen only at the end: a mesh's right angles have dots of
    // either sign, which a branch would mispredict.
    let twice = 2.0 * atan_unit(cross_length / (lengths + dot.abs()));
    if dot >= 0.0 {
        twice
    } else {
        std::f64::consts::PI - twice
    }
}

/// arctan(t) for t in [0, 1]: Abramowitz and Stegun's 4.4.49, t (1 + a2 t^2 + ... +
/// a16 t^16), whose error they bound by 2e-8 (measured here: 1.4e-8 at most, tested).
fn atan_unit(t: f64) -> f64 {
    const A: [f64; 8] = [
        -0.333_331_452_8,
        0.199_935_508_5,
        -0.142_088_994_4,
        0.106_562_639_3,
        -0.075_289_640_0,
        0.042_909_613_8,
        -0.016_165_736_7,
        0.002_866_225_7,
    ];
    // Plain products and sums (`mul_add` is a library call where the build has no FMA),
    // in Estrin's order: the terms in pairs, then the pairs, so that few steps wait on
    // each other.
    let z = t * t;
    let (z2, z4) = (z * z, z * z * (z * z));
    let pairs = [
        1.0 + A[0] * z,
        A[1] + A[2] * z,
        A[3] + A[4] * z,
        A[5] + A[6] * z,
    ];
    let p = (pairs[0] + pairs[1] * z2) + (pairs[2] + pairs[3] * z2) * z4 + A[7] * (z4 * z4);
    t * p
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn atan_unit_is_within_its_bound_on_all_of_zero_to_one() {
        let worst = (0..=1_000_000)
            .map(|k| {
                let t = f64::from(k) / 1e6;
                (atan_unit(t) - t.atan()).abs()
            })
            .fold(0.0, f64::max);
        assert!(worst < 2e-8, "worst error {worst:e}");
        assert!(
            worst > 1e-10,
            "worst error {worst:e}: the bound says nothing"
        );
        assert_eq!(atan_unit(0.0), 0.0);
    }

    #[test]
    fn corner_angle_matches_the_exact_angle_from_slivers_to_a_straight_line() {
        // Edge pairs at every angle from 1e-6 rad to pi - 1e-6, at lengths 1e-3 to 1e3, in
        // many directions.
        let mut worst = 0.0f64;
        let mut count = 0;
        for k in 0..=4000 {
            let f = f64::from(k) / 4000.0;
            for angle in [
                1e-6 + f * (std::f64::consts::PI - 2e-6),
                1e-6 * (1.0 + 1e4 * f),
            ] {
                for (j, (l1, l2)) in [(1.0, 1.0), (1e-3, 1e3), (2.5, 0.4)]
                    .into_iter()
                    .enumerate()
                {
                    let axis = DVec3::new(0.3 + j as f64, -0.7, 0.2 * f).normalize();
                    let u = axis.any_orthonormal_vector();
                    let w = axis.cross(u);
                    let e1 = u * l1;
                    let e2 = (u * angle.cos() + w * angle.sin()) * l2;
                    let exact = e1.cross(e2).length().atan2(e1.dot(e2));
                    let got = corner_angle(e1, e2, e1.cross(e2).length());
                    worst = worst.max((got - exact).abs());
                    count += 1;
                }
            }
        }
        assert!(
            worst < 5e-8,
            "worst error {worst:e} rad over {count} corners"
        );
        // Exactly 0 for parallel edges, and pi for opposite ones.
        let x = DVec3::X;
        assert_eq!(corner_angle(x, x * 2.0, 0.0), 0.0);
        assert_eq!(corner_angle(x, -x, 0.0), std::f64::consts::PI);
        assert!((corner_angle(x, DVec3::Y, 1.0) - std::f64::consts::FRAC_PI_2).abs() < 2e-8);
    }

    #[test]
    fn a_triangles_shared_weights_equal_each_corners_own() {
        // Well-shaped, obtuse, tiny, huge and sliver triangles (whose near-degenerate
        // corners contribute nothing either way).
        let triangles = [
            [DVec3::ZERO, DVec3::X, DVec3::Y],
            [
                DVec3::ZERO,
                DVec3::new(4.0, 0.0, 0.0),
                DVec3::new(2.0, 0.1, 0.3),
            ],
            [
                DVec3::splat(1e-4),
                DVec3::new(2e-4, 1e-4, 0.0),
                DVec3::new(1e-4, 3e-4, 5e-5),
            ],
            [
                DVec3::new(-300.0, 20.0, 7.0),
                DVec3::new(500.0, -40.0, 1.0),
                DVec3::new(3.0, 900.0, -2.0),
            ],
            [DVec3::ZERO, DVec3::X, DVec3::new(0.5, 1e-8, 0.0)],
            [DVec3::ZERO, DVec3::X, DVec3::new(2.0, 0.0, 0.0)],
        ];
        for [a, b, c] in triangles {
            for (weighting, shared) in [
                (NormalWeighting::Angle, triangle_angle_weighted(a, b, c)),
                (NormalWeighting::Max, triangle_max_weighted(a, b, c)),
            ] {
                let own = [
                    corner_weighted_normal(weighting, a, b, c),
                    corner_weighted_normal(weighting, b, c, a),
                    corner_weighted_normal(weighting, c, a, b),
                ];
                for (s, o) in shared.iter().zip(&own) {
                    assert!(
                        (*s - *o).length() <= 1e-7 * o.length()
                            || (s.length() == 0.0 && o.length() == 0.0),
                        "{weighting:?} {a} {b} {c}: shared {s}, own {o}"
                    );
                }
            }
            let shared = triangle_angle_weighted(a, b, c);
            // The angles of a triangle sum to pi: the weights' lengths do too.
            if shared.iter().all(|w| w.length() > 0.0) {
                let sum: f64 = shared.iter().map(|w| w.length()).sum();
                assert!((sum - std::f64::consts::PI).abs() < 1e-12, "{sum}");
            }
        }
    }
}
