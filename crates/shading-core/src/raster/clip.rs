//! Clipping in homogeneous space, before the perspective divide: against the near and far
//! planes and a guard band, so that triangles crossing the eye plane are clipped rather
//! than mirrored and fixed-point edge functions cannot overflow.

use glam::Vec4;

use super::pipeline::Varying;

/// Triangles are clipped to a guard band this many times the viewport (in NDC units), so
/// that fixed-point edge functions cannot overflow.
pub const GUARD_BAND: f32 = 8.0;

#[derive(Clone, Copy)]
pub(super) struct ClipVertex<V> {
    pub clip: Vec4,
    pub varying: V,
}

/// Clips a triangle against the near and far planes (`0 <= z <= w`) and the guard band
/// (`|x|, |y| <= GUARD_BAND w`) in homogeneous space, before the divide, so that
/// triangles crossing the eye plane are clipped rather than mirrored.
///
/// A new vertex's position is interpolated with the clip-space parameter `t`. So are its
/// varyings for perspective-correct interpolation; for affine (screen-linear)
/// interpolation they use the parameter along the projected edge instead, so that the
/// clipped triangle interpolates exactly as the unclipped one would on screen (the Vulkan
/// rule for `NoPerspective` outputs, which lavapipe follows).
pub(super) fn clip_polygon<V: Varying>(
    triangle: &[ClipVertex<V>; 3],
    affine: bool,
) -> Vec<ClipVertex<V>> {
    let planes: [fn(Vec4) -> f32; 6] = [
        |c| c.z,
        |c| c.w - c.z,
        |c| GUARD_BAND * c.w - c.x,
        |c| GUARD_BAND * c.w + c.x,
        |c| GUARD_BAND * c.w - c.y,
        |c| GUARD_BAND * c.w + c.y,
    ];
    // Fast path: entirely inside.
    if inside_clip_volume(triangle) {
        return triangle.to_vec();
    }
    let mut polygon = triangle.to_vec();
    for distance in planes {
        if polygon.is_empty() {
            break;
        }
        let mut next = Vec::with_capacity(polygon.len() + 1);
        for i in 0..polygon.len() {
            let a = polygon[i];
            let b = polygon[(i + 1) % polygon.len()];
            let (da, db) = (distance(a.clip), distance(b.clip));
            if da >= 0.0 {
                next.push(a);
            }
            if (da >= 0.0) != (db >= 0.0) {
                let t = da / (da - db);
                let clip = a.clip.lerp(b.clip, t);
                let t_varying = if affine {
                    screen_parameter(a.clip, b.clip, clip).unwrap_or(t)
                } else {
                    t
                };
                next.push(ClipVertex {
                    clip,
                    varying: V::lerp(&a.varying, &b.varying, t_varying),
                });
            }
        }
        polygon = next;
    }
    polygon
}

/// Whether every corner lies inside the clip volume (`0 <= z <= w`, `|x|, |y| <= GUARD_BAND
/// w`): then [`clip_polygon`] leaves the triangle as it is.
#[inline]
pub(super) fn inside_clip_volume<V>(triangle: &[ClipVertex<V>; 3]) -> bool {
    triangle.iter().all(|v| {
        let c = v.clip;
        c.z >= 0.0
            && c.w - c.z >= 0.0
            && GUARD_BAND * c.w - c.x >= 0.0
            && GUARD_BAND * c.w + c.x >= 0.0
            && GUARD_BAND * c.w - c.y >= 0.0
            && GUARD_BAND * c.w + c.y >= 0.0
    })
}

/// Where `p` lies between `a` and `b` after the perspective divide, measured along the
/// projected edge's longer axis; `None` when the projection is degenerate.
fn screen_parameter(a: Vec4, b: Vec4, p: Vec4) -> Option<f32> {
    let (pa, pb, pp) = (a.truncate() / a.w, b.truncate() / b.w, p.truncate() / p.w);
    let d = pb - pa;
    let t = if d.x.abs() >= d.y.abs() {
        (pp.x - pa.x) / d.x
    } else {
        (pp.y - pa.y) / d.y
    };
    t.is_finite().then_some(t)
}
