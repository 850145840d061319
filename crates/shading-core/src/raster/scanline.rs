//! The textbook scanline interpolation of the lecture's Gouraud slide, for one polygon on
//! screen with a shade per vertex: for a scanline through P, find where it crosses the
//! polygon's edges (X on AB, Y on another edge), interpolate the shades along the edges
//!
//! ```text
//! t_AB = |AX| / |AB|,   S_X = S_A + t_AB (S_B - S_A),   likewise S_Y,
//! ```
//!
//! then along the span: `S_P = S_X + t (S_Y - S_X)`.
//!
//! Applied to a whole quad (not split into triangles), the result depends on which edges a
//! scanline meets, so it changes when the polygon is rotated on screen: rotate a quad by 90
//! degrees and the same surface point gets a different shade. Triangles do not have this
//! problem (barycentric interpolation is unique), which [`barycentric_shade_at`] shows.

use glam::{Vec2, Vec3};

/// A convex polygon on screen (pixel coordinates, y down) with one shade per vertex.
#[derive(Clone, Debug, PartialEq)]
pub struct ScreenPolygon {
    /// The vertices, in pixels (y down), in order around the polygon.
    pub points: Vec<Vec2>,
    /// The shade of each vertex (parallel to `points`).
    pub shades: Vec<Vec3>,
}

impl ScreenPolygon {
    /// The same polygon rotated by `angle_deg` about `center` (the shades stay with their
    /// vertices, as they are attached to the surface).
    #[must_use]
    pub fn rotated(&self, center: Vec2, angle_deg: f32) -> Self {
        let rotation = Vec2::from_angle(angle_deg.to_radians());
        Self {
            points: self
                .points
                .iter()
                .map(|p| center + rotation.rotate(*p - center))
                .collect(),
            shades: self.shades.clone(),
        }
    }

    /// The shade at screen point `p` by scanline interpolation, or `None` outside.
    #[must_use]
    pub fn scanline_shade_at(&self, p: Vec2) -> Option<Vec3> {
        // Crossings of the horizontal line through p with every edge: (x, S).
        let n = self.points.len();
        let mut crossings: Vec<(f32, Vec3)> = Vec::with_capacity(2);
        for i in 0..n {
            let (a, b) = (self.points[i], self.points[(i + 1) % n]);
            let (sa, sb) = (self.shades[i], self.shades[(i + 1) % n]);
            // Half-open in y so that a vertex on the scanline is counted once.
            if (a.y <= p.y && p.y < b.y) || (b.y <= p.y && p.y < a.y) {
                let t_ab = (p.y - a.y) / (b.y - a.y);
                let x = a.x + t_ab * (b.x - a.x);
                crossings.push((x, sa + t_ab * (sb - sa)));
            }
        }
        crossings.sort_by(|l, r| l.0.total_cmp(&r.0));
        let (&(x_x, s_x), &(x_y, s_y)) = (crossings.first()?, crossings.last()?);
        if p.x < x_x || p.x >= x_y || x_y <= x_x {
            return None;
        }
        let t = (p.x - x_x) / (x_y - x_x);
        Some(s_x + t * (s_y - s_x))
    }

    /// Fills a `width` x `height` image, sampling at pixel centres; `None` outside.
    #[must_use]
    pub fn fill(&self, width: u32, height: u32) -> Vec<Option<Vec3>> {
        let mut out = Vec::with_capacity(width as usize * height as usize);
        for y in 0..height {
            for x in 0..width {
                out.push(self.scanline_shade_at(Vec2::new(x as f32 + 0.5, y as f32 + 0.5)));
            }
        }
        out
    }
}

/// The shade at `p` when the polygon is split into a fan of triangles from vertex
/// `first` and each triangle is interpolated barycentrically.
#[must_use]
pub fn barycentric_shade_at(polygon: &ScreenPolygon, first: usize, p: Vec2) -> Option<Vec3> {
    let n = polygon.points.len();
    let corner = |i: usize| (first + i) % n;
    for i in 1..n - 1 {
        let [a, b, c] = [corner(0), corner(i), corner(i + 1)];
        let (pa, pb, pc) = (polygon.points[a], polygon.points[b], polygon.points[c]);
        let area = (pb - pa).perp_dot(pc - pa);
        if area == 0.0 {
            continue;
        }
        let wa = (pc - pb).perp_dot(p - pb) / area;
        let wb = (pa - pc).perp_dot(p - pc) / area;
        let wc = 1.0 - wa - wb;
        if wa >= -1e-6 && wb >= -1e-6 && wc >= -1e-6 {
            return Some(polygon.shades[a] * wa + polygon.shades[b] * wb + polygon.shades[c] * wc);
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    fn saddle() -> ScreenPolygon {
        // The lecture's quad A B C D with bright A and C, dark B and D.
        ScreenPolygon {
            points: vec![
                Vec2::new(10.0, 10.0),
                Vec2::new(90.0, 20.0),
                Vec2::new(80.0, 90.0),
                Vec2::new(20.0, 70.0),
            ],
            shades: vec![Vec3::ONE, Vec3::ZERO, Vec3::ONE, Vec3::ZERO],
        }
    }

    #[test]
    fn reproduces_vertex_shades_and_edge_lerps() {
        let q = ScreenPolygon {
            points: vec![
                Vec2::new(0.0, 0.0),
                Vec2::new(10.0, 0.0),
                Vec2::new(10.0, 10.0),
                Vec2::new(0.0, 10.0),
            ],
            shades: vec![Vec3::ZERO, Vec3::X, Vec3::X, Vec3::ZERO],
        };
        // Shade varies only with x here: S_P = x / 10 on every scanline.
        let s = q.scanline_shade_at(Vec2::new(2.5, 5.0)).unwrap();
        assert!((s.x - 0.25).abs() < 1e-6);
        assert!(q.scanline_shade_at(Vec2::new(11.0, 5.0)).is_none());
        assert_eq!(q.fill(10, 10).iter().filter(|s| s.is_some()).count(), 100);
    }

    #[test]
    fn rotating_a_quad_changes_the_shade_of_the_same_point() {
        let quad = saddle();
        let center = Vec2::new(50.0, 50.0);
        let point = Vec2::new(35.0, 30.0);
        let before = quad.scanline_shade_at(point).unwrap().x;
        let rotated = quad.rotated(center, 90.0);
        let same_point = center + Vec2::from_angle(90f32.to_radians()).rotate(point - center);
        let after = rotated.scanline_shade_at(same_point).unwrap().x;
        assert!(
            (before - after).abs() > 0.05,
            "scanline: {before} vs {after}"
        );
        // Triangles are interpolated the same way whatever the orientation.
        let tri_before = barycentric_shade_at(&quad, 0, point).unwrap().x;
        let tri_after = barycentric_shade_at(&rotated, 0, same_point).unwrap().x;
        assert!(
            (tri_before - tri_after).abs() < 1e-4,
            "{tri_before} vs {tri_after}"
        );
    }
}
