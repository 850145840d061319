//! The scanline probe: intensity along a segment of an image, its first and second
//! differences (the first-derivative kinks behind Mach bands), and where the segment
//! crosses polygon edges.

use glam::{Mat4, Vec2, Vec3};

use crate::image::Rgb8Image;
use crate::mesh::RenderMesh;
use crate::raster::{Framebuffer, NO_TRIANGLE};

/// Intensity samples along a segment, one per pixel step.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Profile {
    /// Sample positions in pixels.
    pub points: Vec<Vec2>,
    /// Luma in 8-bit codes (Rec. 709 weights): of the encoded pixel ([`profile`]) or of the
    /// linear colour ([`profile_linear`]).
    pub intensity: Vec<f32>,
    /// `intensity[i + 1] - intensity[i]`.
    pub first_difference: Vec<f32>,
    /// `intensity[i + 2] - 2 intensity[i + 1] + intensity[i]`.
    pub second_difference: Vec<f32>,
    /// Where the segment crosses a visible polygon edge, as a sample index (fractional).
    pub edge_crossings: Vec<f32>,
}

/// Samples the linear colour of `framebuffer` (luminance, scaled to 0..255 but neither
/// encoded nor quantized) from `start` to `end`: the exact shape of the interpolation,
/// for measuring slope changes smaller than one 8-bit code.
#[must_use]
pub fn profile_linear(framebuffer: &Framebuffer, start: Vec2, end: Vec2) -> Profile {
    sample(start, end, framebuffer.width, framebuffer.height, |x, y| {
        255.0 * crate::color::luminance(framebuffer.color[(y * framebuffer.width + x) as usize])
    })
}

/// Samples `framebuffer` as displayed (encoded with `gamma`) but not quantized to 8 bits,
/// so that slope changes below one code stay visible in plots.
#[must_use]
pub fn profile_encoded(
    framebuffer: &Framebuffer,
    gamma: crate::color::Gamma,
    start: Vec2,
    end: Vec2,
) -> Profile {
    sample(start, end, framebuffer.width, framebuffer.height, |x, y| {
        let c = framebuffer.color[(y * framebuffer.width + x) as usize];
        let e = |v: f32| crate::color::encode(v, gamma);
        255.0 * (0.2126 * e(c.x) + 0.7152 * e(c.y) + 0.0722 * e(c.z))
    })
}

/// Samples `image` from `start` to `end` (pixel coordinates) at unit steps, nearest pixel.
#[must_use]
pub fn profile(image: &Rgb8Image, start: Vec2, end: Vec2) -> Profile {
    sample(start, end, image.width, image.height, |x, y| {
        let [r, g, b] = image.get(x, y);
        0.2126 * f32::from(r) + 0.7152 * f32::from(g) + 0.0722 * f32::from(b)
    })
}

fn sample(
    start: Vec2,
    end: Vec2,
    width: u32,
    height: u32,
    value: impl Fn(u32, u32) -> f32,
) -> Profile {
    let length = start.distance(end);
    let count = (length.ceil() as usize).max(1) + 1;
    let mut out = Profile::default();
    for i in 0..count {
        let p = start.lerp(end, i as f32 / (count - 1) as f32);
        let x = (p.x.floor() as i64).clamp(0, i64::from(width) - 1) as u32;
        let y = (p.y.floor() as i64).clamp(0, i64::from(height) - 1) as u32;
        out.points.push(p);
        out.intensity.push(value(x, y));
    }
    out.first_difference = out.intensity.windows(2).map(|w| w[1] - w[0]).collect();
    out.second_difference = out
        .intensity
        .windows(3)
        .map(|w| w[2] - 2.0 * w[1] + w[0])
        .collect();
    out
}

/// Adds the crossings of the profile's segment with `mesh`'s polygon edges as projected by
/// `clip_from_world` into a `width` x `height` image. An edge counts when the polygons on
/// its two sides differ in `framebuffer` (so hidden edges behind the surface are skipped).
pub fn add_edge_crossings(
    profile: &mut Profile,
    mesh: &RenderMesh,
    clip_from_world: Mat4,
    framebuffer: &Framebuffer,
) {
    let (Some(&start), Some(&end)) = (profile.points.first(), profile.points.last()) else {
        return;
    };
    let (width, height) = (framebuffer.width, framebuffer.height);
    let to_screen = |p: Vec3| {
        let c = clip_from_world * p.extend(1.0);
        (c.w > 1e-6).then(|| {
            Vec2::new(
                (c.x / c.w + 1.0) * 0.5 * width as f32,
                (1.0 - c.y / c.w) * 0.5 * height as f32,
            )
        })
    };
    let polygon_at = |p: Vec2| {
        let (x, y) = (p.x.floor(), p.y.floor());
        if x < 0.0 || y < 0.0 || x >= width as f32 || y >= height as f32 {
            return None;
        }
        let t = framebuffer.triangle[(y as u32 * width + x as u32) as usize];
        (t != NO_TRIANGLE).then(|| mesh.triangle_polygon[t as usize])
    };
    let direction = end - start;
    let samples = (profile.points.len() - 1) as f32;
    for [a, b] in &mesh.polygon_edges {
        let (Some(a), Some(b)) = (to_screen(*a), to_screen(*b)) else {
            continue;
        };
        // Solve start + s (end - start) = a + u (b - a).
        let edge = b - a;
        let denom = direction.perp_dot(edge);
        if denom.abs() < 1e-9 {
            continue;
        }
        let s = (a - start).perp_dot(edge) / denom;
        let u = (a - start).perp_dot(direction) / denom;
        if !(0.0..=1.0).contains(&s) || !(0.0..=1.0).contains(&u) {
            continue;
        }
        let at = start + s * direction;
        let across = direction.normalize_or_zero();
        let (before, after) = (polygon_at(at - across), polygon_at(at + across));
        if before != after && (before.is_some() || after.is_some()) {
            profile.edge_crossings.push(s * samples);
        }
    }
    profile.edge_crossings.sort_by(f32::total_cmp);
    profile
        .edge_crossings
        .dedup_by(|a, b| (*a - *b).abs() < 0.5);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn differences_of_a_ramp_with_a_kink() {
        // Intensity rises 2 codes per pixel, then 6: the first difference steps from 2 to 6
        // and the second difference spikes at the kink.
        let mut image = Rgb8Image::new(20, 1, [0, 0, 0]);
        for x in 0..20u32 {
            let v = if x < 10 { 2 * x } else { 20 + 6 * (x - 10) } as u8;
            image.set(x, 0, [v, v, v]);
        }
        let p = profile(&image, Vec2::new(0.5, 0.5), Vec2::new(19.5, 0.5));
        assert_eq!(p.intensity.len(), 20);
        assert!((p.first_difference[3] - 2.0).abs() < 1e-3);
        assert!((p.first_difference[12] - 6.0).abs() < 1e-3);
        let (kink, _) = p
            .second_difference
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.total_cmp(b.1))
            .unwrap();
        // second_difference[i] is centred on sample i + 1: the kink at sample 10.
        assert_eq!(kink, 9, "second difference peaks where the slope changes");
    }
}
