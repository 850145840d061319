//! The pipeline: vertex stage, clipping, perspective divide, triangle setup with fixed-point
//! edge functions and the top-left rule, depth test, interpolation, fragment stage.
//!
//! Conventions (WebGPU's): clip space keeps `0 <= z <= w`; NDC x and y run from -1 to 1
//! with y up; pixel (x, y) has its centre at (x + 0.5, y + 0.5) with row 0 at the top; a
//! triangle is front-facing when counter-clockwise in NDC; depth test is `less`.

use glam::{Vec2, Vec3, Vec4};
use rayon::prelude::*;

use super::framebuffer::Framebuffer;
use crate::color::saturate_rgb;
use crate::mesh::RenderMesh;
use crate::shading::{Interpolation, ShadingOptions};

/// Sub-pixel precision of snapped vertex positions: 8 bits, as on most GPUs.
pub const SUBPIXEL_BITS: u32 = 8;
const SUBPIXEL: f32 = (1 << SUBPIXEL_BITS) as f32;
/// Triangles are clipped to a guard band this many times the viewport (in NDC units), so
/// that fixed-point edge functions cannot overflow.
pub const GUARD_BAND: f32 = 8.0;
/// Rows per parallel band.
const BAND_ROWS: u32 = 16;

/// Values carried from the vertex stage to the fragment stage, blended by weights.
pub trait Varying: Copy + Send + Sync {
    /// `a w0 + b w1 + c w2`.
    fn weighted(a: &Self, b: &Self, c: &Self, w: [f32; 3]) -> Self;

    /// `a (1 - t) + b t` (used by clipping).
    fn lerp(a: &Self, b: &Self, t: f32) -> Self {
        Self::weighted(a, b, a, [1.0 - t, t, 0.0])
    }
}

impl Varying for () {
    fn weighted(_: &Self, _: &Self, _: &Self, _: [f32; 3]) -> Self {}
}

impl Varying for Vec3 {
    #[inline]
    fn weighted(a: &Self, b: &Self, c: &Self, w: [f32; 3]) -> Self {
        *a * w[0] + *b * w[1] + *c * w[2]
    }
}

/// A shader program: the vertex and fragment stages of one shading mode.
pub trait Pipeline: Sync {
    type Varying: Varying;

    /// The vertex stage: clip-space position and varyings of render-mesh vertex `index`.
    fn vertex(&self, index: u32) -> (Vec4, Self::Varying);

    /// The fragment stage: linear colour of the pixel centred at `frag_coord` (pixels, as
    /// WGSL's `@builtin(position)`) of `triangle`, from interpolated varyings. The caller
    /// clamps it to [0, 1] when writing the pixel.
    fn fragment(&self, varying: &Self::Varying, triangle: u32, frag_coord: Vec2) -> Vec3;
}

#[derive(Clone, Copy)]
struct ClipVertex<V> {
    clip: Vec4,
    varying: V,
}

/// A triangle after clipping and the perspective divide, ready to rasterize.
#[derive(Clone, Copy)]
struct ScreenTriangle<V> {
    /// Snapped screen positions in 1/256 pixel.
    x: [i64; 3],
    y: [i64; 3],
    /// NDC depth.
    z: [f32; 3],
    /// 1/w of each vertex, for perspective-correct weights.
    inv_w: [f32; 3],
    varying: [V; 3],
    /// Twice the signed area in fixed point (positive after setup).
    area: i64,
    triangle: u32,
    /// Pixel bounds, inclusive.
    min_x: u32,
    max_x: u32,
    min_y: u32,
    max_y: u32,
}

/// Runs `pipeline` over every triangle of `mesh` into `framebuffer`.
pub fn rasterize<P: Pipeline>(
    framebuffer: &mut Framebuffer,
    mesh: &RenderMesh,
    pipeline: &P,
    options: &ShadingOptions,
) {
    let (width, height) = (framebuffer.width, framebuffer.height);
    if width == 0 || height == 0 {
        return;
    }
    // Vertex stage, once per vertex (as a GPU with a post-transform cache would).
    let vertices: Vec<ClipVertex<P::Varying>> = (0..mesh.vertex_count() as u32)
        .into_par_iter()
        .map(|i| {
            let (clip, varying) = pipeline.vertex(i);
            ClipVertex { clip, varying }
        })
        .collect();

    // Primitive assembly, clipping and setup, per triangle.
    let screen: Vec<ScreenTriangle<P::Varying>> = mesh
        .triangles
        .par_iter()
        .enumerate()
        .flat_map_iter(|(t, tri)| {
            let input = tri.map(|i| vertices[i as usize]);
            let mut out = Vec::new();
            let polygon = clip_polygon(&input, options.interpolation == Interpolation::Affine);
            for k in 1..polygon.len().saturating_sub(1) {
                let corners = [polygon[0], polygon[k], polygon[k + 1]];
                if let Some(s) = setup(&corners, t as u32, width, height, options.cull_back_faces) {
                    out.push(s);
                }
            }
            out
        })
        .collect();

    // Bin triangles into bands of rows, then rasterize the bands in parallel. Within a
    // band triangles keep their submission order, so the result does not depend on the
    // number of threads.
    let bands = height.div_ceil(BAND_ROWS) as usize;
    let mut binned: Vec<Vec<u32>> = vec![Vec::new(); bands];
    for (i, s) in screen.iter().enumerate() {
        for band in (s.min_y / BAND_ROWS)..=(s.max_y / BAND_ROWS) {
            binned[band as usize].push(i as u32);
        }
    }
    let row_len = width as usize;
    let band_len = row_len * BAND_ROWS as usize;
    framebuffer
        .color
        .par_chunks_mut(band_len)
        .zip(framebuffer.depth.par_chunks_mut(band_len))
        .zip(framebuffer.triangle.par_chunks_mut(band_len))
        .enumerate()
        .for_each(|(band, ((color, depth), ids))| {
            let y0 = band as u32 * BAND_ROWS;
            let y1 = (y0 + BAND_ROWS).min(height) - 1;
            for &i in &binned[band] {
                let s = &screen[i as usize];
                raster_triangle(
                    s,
                    pipeline,
                    options.interpolation,
                    width,
                    y0,
                    y1,
                    color,
                    depth,
                    ids,
                );
            }
        });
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
fn clip_polygon<V: Varying>(triangle: &[ClipVertex<V>; 3], affine: bool) -> Vec<ClipVertex<V>> {
    let planes: [fn(Vec4) -> f32; 6] = [
        |c| c.z,
        |c| c.w - c.z,
        |c| GUARD_BAND * c.w - c.x,
        |c| GUARD_BAND * c.w + c.x,
        |c| GUARD_BAND * c.w - c.y,
        |c| GUARD_BAND * c.w + c.y,
    ];
    // Fast path: entirely inside.
    if triangle
        .iter()
        .all(|v| planes.iter().all(|d| d(v.clip) >= 0.0))
    {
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

/// Perspective divide, viewport transform, snapping, culling and bounds.
fn setup<V: Varying>(
    corners: &[ClipVertex<V>; 3],
    triangle: u32,
    width: u32,
    height: u32,
    cull_back_faces: bool,
) -> Option<ScreenTriangle<V>> {
    let mut x = [0i64; 3];
    let mut y = [0i64; 3];
    let mut z = [0f32; 3];
    let mut inv_w = [0f32; 3];
    for (k, v) in corners.iter().enumerate() {
        if !(v.clip.w > 0.0) || !v.clip.is_finite() {
            return None;
        }
        let w = 1.0 / v.clip.w;
        let ndc = v.clip.truncate() * w;
        let sx = (ndc.x + 1.0) * 0.5 * width as f32;
        let sy = (1.0 - ndc.y) * 0.5 * height as f32;
        x[k] = (sx * SUBPIXEL).round() as i64;
        y[k] = (sy * SUBPIXEL).round() as i64;
        z[k] = ndc.z;
        inv_w[k] = w;
    }
    let mut varying = corners.map(|c| c.varying);
    // Screen y points down, so counter-clockwise in NDC has negative area here.
    let mut area = edge(x[0], y[0], x[1], y[1], x[2], y[2]);
    if area == 0 {
        return None;
    }
    let front_facing = area < 0;
    if cull_back_faces && !front_facing {
        return None;
    }
    if area < 0 {
        x.swap(1, 2);
        y.swap(1, 2);
        z.swap(1, 2);
        inv_w.swap(1, 2);
        varying.swap(1, 2);
        area = -area;
    }
    let to_pixel_min = |v: i64| {
        ((v - (SUBPIXEL as i64 / 2)) as f32 / SUBPIXEL)
            .ceil()
            .max(0.0) as i64
    };
    let to_pixel_max = |v: i64| ((v - (SUBPIXEL as i64 / 2)) as f32 / SUBPIXEL).floor() as i64;
    let min_x = to_pixel_min(*x.iter().min()?);
    let max_x = to_pixel_max(*x.iter().max()?).min(width as i64 - 1);
    let min_y = to_pixel_min(*y.iter().min()?);
    let max_y = to_pixel_max(*y.iter().max()?).min(height as i64 - 1);
    if min_x > max_x || min_y > max_y {
        return None;
    }
    Some(ScreenTriangle {
        x,
        y,
        z,
        inv_w,
        varying,
        area,
        triangle,
        min_x: min_x as u32,
        max_x: max_x as u32,
        min_y: min_y as u32,
        max_y: max_y as u32,
    })
}

/// The edge function of `a -> b` at `p`: positive on the interior side of a triangle
/// with positive area (screen coordinates, y down).
#[inline]
fn edge(ax: i64, ay: i64, bx: i64, by: i64, px: i64, py: i64) -> i64 {
    (bx - ax) * (py - ay) - (by - ay) * (px - ax)
}

/// Top-left rule: a pixel centre exactly on an edge belongs to the triangle only if the
/// edge is a top edge (horizontal, interior below) or a left edge (going up).
#[inline]
fn is_top_left(ax: i64, ay: i64, bx: i64, by: i64) -> bool {
    (ay == by && bx > ax) || by < ay
}

#[allow(clippy::too_many_arguments)]
fn raster_triangle<P: Pipeline>(
    s: &ScreenTriangle<P::Varying>,
    pipeline: &P,
    interpolation: Interpolation,
    width: u32,
    band_y0: u32,
    band_y1: u32,
    color: &mut [Vec3],
    depth: &mut [f32],
    ids: &mut [u32],
) {
    let y_start = s.min_y.max(band_y0);
    let y_end = s.max_y.min(band_y1);
    if y_start > y_end {
        return;
    }
    let [x0, x1, x2] = s.x;
    let [y0, y1, y2] = s.y;
    // Edge k is opposite vertex k; the bias excludes non-top-left edges at exactly 0.
    let bias = |ax, ay, bx, by| if is_top_left(ax, ay, bx, by) { 0 } else { -1 };
    let bias0 = bias(x1, y1, x2, y2);
    let bias1 = bias(x2, y2, x0, y0);
    let bias2 = bias(x0, y0, x1, y1);
    let step = SUBPIXEL as i64;
    let half = step / 2;
    let inv_area = 1.0 / s.area as f32;
    let px0 = s.min_x as i64 * step + half;
    // Per-pixel increments of each edge function along x.
    let dx0 = -(y2 - y1) * step;
    let dx1 = -(y0 - y2) * step;
    let dx2 = -(y1 - y0) * step;
    for py_index in y_start..=y_end {
        let py = py_index as i64 * step + half;
        let mut e0 = edge(x1, y1, x2, y2, px0, py);
        let mut e1 = edge(x2, y2, x0, y0, px0, py);
        let mut e2 = edge(x0, y0, x1, y1, px0, py);
        let row = ((py_index - band_y0) * width) as usize;
        for px_index in s.min_x..=s.max_x {
            if (e0 + bias0) >= 0 && (e1 + bias1) >= 0 && (e2 + bias2) >= 0 {
                let b = [
                    e0 as f32 * inv_area,
                    e1 as f32 * inv_area,
                    e2 as f32 * inv_area,
                ];
                let z = b[0] * s.z[0] + b[1] * s.z[1] + b[2] * s.z[2];
                let i = row + px_index as usize;
                if z < depth[i] {
                    let w = match interpolation {
                        // Screen-space linear: the barycentrics as they are. The WGSL
                        // reaches the same value by dividing q * w by w per fragment
                        // (shaders/interpolation.wgsl).
                        Interpolation::Affine => b,
                        Interpolation::Perspective => {
                            let pw = [b[0] * s.inv_w[0], b[1] * s.inv_w[1], b[2] * s.inv_w[2]];
                            let sum = pw[0] + pw[1] + pw[2];
                            [pw[0] / sum, pw[1] / sum, pw[2] / sum]
                        }
                    };
                    let varying =
                        P::Varying::weighted(&s.varying[0], &s.varying[1], &s.varying[2], w);
                    depth[i] = z;
                    let frag_coord = Vec2::new(px_index as f32 + 0.5, py_index as f32 + 0.5);
                    color[i] = saturate_rgb(pipeline.fragment(&varying, s.triangle, frag_coord));
                    ids[i] = s.triangle;
                }
            }
            e0 += dx0;
            e1 += dx1;
            e2 += dx2;
        }
    }
}
