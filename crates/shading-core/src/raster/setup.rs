//! Triangle setup: the perspective divide, the viewport transform, snapping to 1/256 pixel,
//! culling, pixel bounds, and the fixed-point edge functions with the top-left fill rule
//! that decide which pixels a triangle covers (exact integers, so every pass that asks
//! gets the same answer).

use fearless_simd::Level;

use super::clip::ClipVertex;
use super::edge_lanes;
use super::run_weights::{RunEdges, RunWeights};
use crate::shading::Interpolation;

/// Sub-pixel precision of snapped vertex positions: 8 bits, as on most GPUs.
pub const SUBPIXEL_BITS: u32 = 8;
const SUBPIXEL: f32 = (1 << SUBPIXEL_BITS) as f32;

/// A triangle after clipping and the perspective divide, ready to rasterize: geometry
/// only. Its varyings are the mesh triangle's three vertices' (after `swapped`), or, for a
/// triangle the clipper cut (`fan` > 0), those of corners 0, `fan` and `fan + 1` of the
/// clipped polygon, which the shading pass recomputes (clipping is rare).
#[derive(Clone, Copy, Debug)]
pub(super) struct TriangleSetup {
    /// Snapped screen positions in 1/256 pixel.
    pub x: [i64; 3],
    pub y: [i64; 3],
    /// NDC depth.
    pub z: [f32; 3],
    /// How much the NDC depth grows from one pixel to the next along a row (it is linear
    /// in screen space).
    pub dz_dx: f32,
    /// 1/w of each vertex, for perspective-correct weights.
    pub inv_w: [f32; 3],
    /// The inverse of twice the area in fixed point (positive after setup).
    pub inv_area: f32,
    /// The render-mesh triangle.
    pub triangle: u32,
    /// Corners 1 and 2 were exchanged to make the area positive.
    pub swapped: bool,
    /// 0 for an unclipped triangle; else its place in the clipped polygon's fan.
    pub fan: u8,
    /// Pixel bounds, inclusive.
    pub min_x: u32,
    pub max_x: u32,
    pub min_y: u32,
    pub max_y: u32,
}

impl TriangleSetup {
    /// The three edge functions at the centre of pixel (`x`, `y`), each with the top-left
    /// rule's bias applied: the pixel is covered when all three are `>= 0`. Edge k is
    /// opposite vertex k. Exact (integers): the coverage pass and the shading pass get the
    /// same values.
    #[inline]
    pub fn edges_at(&self, x: u32, y: u32) -> [i64; 3] {
        let step = SUBPIXEL as i64;
        let (px, py) = (
            i64::from(x) * step + step / 2,
            i64::from(y) * step + step / 2,
        );
        let [x0, x1, x2] = self.x;
        let [y0, y1, y2] = self.y;
        [
            edge(x1, y1, x2, y2, px, py),
            edge(x2, y2, x0, y0, px, py),
            edge(x0, y0, x1, y1, px, py),
        ]
    }

    /// How much each edge function grows from one pixel to the next along a row.
    #[inline]
    pub fn edge_steps(&self) -> [i64; 3] {
        let step = SUBPIXEL as i64;
        let [y0, y1, y2] = self.y;
        [-(y2 - y1) * step, -(y0 - y2) * step, -(y1 - y0) * step]
    }

    /// How much each edge function grows from one row to the next.
    #[inline]
    pub fn edge_row_steps(&self) -> [i64; 3] {
        let step = SUBPIXEL as i64;
        let [x0, x1, x2] = self.x;
        [(x2 - x1) * step, (x0 - x2) * step, (x1 - x0) * step]
    }

    /// The top-left rule's bias of each edge: 0 for a top or left edge, -1 otherwise, so
    /// that `e + bias >= 0` excludes pixel centres exactly on the other edges.
    #[inline]
    pub fn biases(&self) -> [i64; 3] {
        let [x0, x1, x2] = self.x;
        let [y0, y1, y2] = self.y;
        let bias = |ax, ay, bx, by| if is_top_left(ax, ay, bx, by) { 0 } else { -1 };
        [
            bias(x1, y1, x2, y2),
            bias(x2, y2, x0, y0),
            bias(x0, y0, x1, y1),
        ]
    }

    /// The pixels of row `y` the triangle covers, `x0..=x1` within its bounds, and the
    /// edge functions at `x0`; `None` where it covers none. `bias` and `step` are
    /// [`TriangleSetup::biases`] and [`TriangleSetup::edge_steps`]. Exact: the pixels
    /// where all three `e + bias >= 0`, found per edge by an integer division instead of a
    /// test per pixel (each edge function is linear along the row, so where it holds is
    /// one run, and so is where all three hold). The coverage pass steps the same spans
    /// from row to row ([`RowSpans`](crate::raster::row_spans::RowSpans)).
    #[inline]
    pub fn row_span(&self, y: u32, bias: [i64; 3], step: [i64; 3]) -> Option<(u32, u32, [i64; 3])> {
        let e = self.edges_at(self.min_x, y);
        let last = i64::from(self.max_x - self.min_x);
        let (mut first, mut end) = (0i64, last);
        for k in 0..3 {
            let (a, d) = (e[k] + bias[k], step[k]);
            if d > 0 {
                // Growing: from the first step where a + k d >= 0.
                if a < 0 {
                    first = first.max((-a + d - 1) / d);
                }
            } else if a < 0 {
                // Shrinking or constant, and already outside.
                return None;
            } else if d < 0 {
                // Shrinking: up to the last step where a + k d >= 0.
                end = end.min(a / -d);
            }
        }
        if first > end {
            return None;
        }
        let at_first = [0, 1, 2].map(|k| e[k] + first * step[k]);
        Some((self.min_x + first as u32, self.min_x + end as u32, at_first))
    }

    /// Screen-space (affine) barycentric weights from the edge functions.
    #[inline]
    pub fn weights(&self, e: [i64; 3]) -> [f32; 3] {
        [
            e[0] as f32 * self.inv_area,
            e[1] as f32 * self.inv_area,
            e[2] as f32 * self.inv_area,
        ]
    }

    /// NDC depth at the screen-space weights `b`.
    #[inline]
    pub fn depth(&self, b: [f32; 3]) -> f32 {
        b[0] * self.z[0] + b[1] * self.z[1] + b[2] * self.z[2]
    }

    /// The depth the depth test uses `columns` pixels right of the first pixel of a row's
    /// span ([`TriangleSetup::row_span`]), whose depth by the weights is `first`: stepped
    /// along the row by `dz_dx`, and clamped to NDC's [0, 1], where the corners' depths
    /// are. Both ends of a span are in the triangle, so in exact arithmetic the step stays
    /// between its corners' depths; the clamp keeps its rounding within NDC's range. The
    /// span's first pixel is exact, so every pass that asks gets the same value. A
    /// multiply, an add and the clamp, with no conversion of the pixel's 64-bit edge
    /// functions, so the coverage pass's depth test runs several pixels at once.
    #[inline]
    pub fn depth_along_span(&self, first: f32, columns: f32) -> f32 {
        (first + columns * self.dz_dx).clamp(0.0, 1.0)
    }

    /// The weights the varyings are blended with: `b` as it is for affine
    /// (screen-linear) interpolation, divided by w and renormalized for perspective-
    /// correct interpolation.
    #[inline]
    pub fn varying_weights(&self, b: [f32; 3], interpolation: Interpolation) -> [f32; 3] {
        match interpolation {
            // Screen-space linear: the barycentrics as they are. The WGSL reaches the
            // same value by dividing q * w by w per fragment (shaders/interpolation.wgsl).
            Interpolation::Affine => b,
            Interpolation::Perspective => {
                let pw = [
                    b[0] * self.inv_w[0],
                    b[1] * self.inv_w[1],
                    b[2] * self.inv_w[2],
                ];
                let inv_sum = 1.0 / (pw[0] + pw[1] + pw[2]);
                [pw[0] * inv_sum, pw[1] * inv_sum, pw[2] * inv_sum]
            }
        }
    }

    /// The run of `len` pixels of a row from the one whose edge functions are `e`
    /// rightwards, for the weights on lanes: `None` where they do not convert exactly
    /// there ([`edge_lanes::fit`]).
    #[inline]
    pub(super) fn run_edges(&self, e: [i64; 3], len: usize) -> Option<RunEdges> {
        let step = self.edge_steps();
        edge_lanes::fit(e, step, len).then_some(RunEdges {
            e,
            step,
            len,
            inv_area: self.inv_area,
            inv_w: self.inv_w,
        })
    }

    /// Replaces `out` with the weights the varyings are blended with (as
    /// [`TriangleSetup::varying_weights`] of [`TriangleSetup::weights`]) of the `len`
    /// pixels of a row from the one whose edge functions are `e` rightwards: on lanes
    /// ([`RunWeights::fill`]) where they convert exactly there, else one pixel at a time.
    /// The same weights either way, to the last bit.
    pub fn run_weights(
        &self,
        level: Level,
        e: [i64; 3],
        len: usize,
        interpolation: Interpolation,
        out: &mut RunWeights,
    ) {
        let step = self.edge_steps();
        if let Some(edges) = self.run_edges(e, len) {
            out.fill(level, &edges, interpolation);
        } else {
            out.clear();
            let mut e = e;
            for _ in 0..len {
                out.push(self.weights(e));
                e = [0, 1, 2].map(|k| e[k] + step[k]);
            }
            out.finish(level, self.inv_w, interpolation);
        }
    }
}

/// Perspective divide, viewport transform, snapping, culling and bounds of `corners`,
/// which are corners 0, `fan` and `fan + 1` of mesh triangle `triangle` after clipping
/// (`fan` is 0 when it was not clipped).
pub(super) fn setup<V>(
    corners: &[ClipVertex<V>; 3],
    triangle: u32,
    fan: u8,
    width: u32,
    height: u32,
    cull_back_faces: bool,
) -> Option<TriangleSetup> {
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
        x[k] = round_to_i64(sx * SUBPIXEL);
        y[k] = round_to_i64(sy * SUBPIXEL);
        z[k] = ndc.z;
        inv_w[k] = w;
    }
    // Screen y points down, so counter-clockwise in NDC has negative area here.
    let mut area = edge(x[0], y[0], x[1], y[1], x[2], y[2]);
    if area == 0 {
        return None;
    }
    let front_facing = area < 0;
    if cull_back_faces && !front_facing {
        return None;
    }
    let swapped = area < 0;
    if swapped {
        x.swap(1, 2);
        y.swap(1, 2);
        z.swap(1, 2);
        inv_w.swap(1, 2);
        area = -area;
    }
    let min_x = first_pixel_from(*x.iter().min()?);
    let max_x = last_pixel_to(*x.iter().max()?).min(width as i64 - 1);
    let min_y = first_pixel_from(*y.iter().min()?);
    let max_y = last_pixel_to(*y.iter().max()?).min(height as i64 - 1);
    if min_x > max_x || min_y > max_y {
        return None;
    }
    let mut s = TriangleSetup {
        x,
        y,
        z,
        dz_dx: 0.0,
        inv_w,
        inv_area: 1.0 / area as f32,
        triangle,
        swapped,
        fan,
        min_x: min_x as u32,
        max_x: max_x as u32,
        min_y: min_y as u32,
        max_y: max_y as u32,
    };
    // The depth's change over one step of the edge functions.
    s.dz_dx = s.depth(s.weights(s.edge_steps()));
    Some(s)
}

/// The first pixel (not below 0) whose centre lies at or after `v` (1/256 pixel).
#[inline]
fn first_pixel_from(v: i64) -> i64 {
    let step = SUBPIXEL as i64;
    (v - step / 2 + step - 1).div_euclid(step).max(0)
}

/// The last pixel whose centre lies at or before `v` (1/256 pixel).
#[inline]
fn last_pixel_to(v: i64) -> i64 {
    let step = SUBPIXEL as i64;
    (v - step / 2).div_euclid(step)
}

/// `v.round() as i64` (half away from zero, NaN to 0, saturating), without a call to
/// libm's `roundf`: an f32 of magnitude 2^23 or more is an integer already, and below that
/// the truncation's remainder `v - trunc(v)` is exact.
#[inline]
fn round_to_i64(v: f32) -> i64 {
    if !(v.abs() < 8_388_608.0) {
        return v as i64;
    }
    let t = v as i64;
    let remainder = v - t as f32;
    // Branch-free: a remainder's side of one half is as likely either way.
    t + i64::from(remainder >= 0.5) - i64::from(remainder <= -0.5)
}

/// The edge function of `a -> b` at `p`: positive on the interior side of a triangle
/// with positive area (screen coordinates, y down).
#[inline]
pub(super) fn edge(ax: i64, ay: i64, bx: i64, by: i64, px: i64, py: i64) -> i64 {
    (bx - ax) * (py - ay) - (by - ay) * (px - ax)
}

/// Top-left rule: a pixel centre exactly on an edge belongs to the triangle only if the
/// edge is a top edge (horizontal, interior below) or a left edge (going up).
#[inline]
fn is_top_left(ax: i64, ay: i64, bx: i64, by: i64) -> bool {
    (ay == by && bx > ax) || by < ay
}

#[cfg(test)]
mod tests {
    use proptest::prelude::*;

    use super::*;
    use crate::lanes::levels_to_test;
    use crate::raster::row_spans::RowSpans;

    /// The setup, without culling, of a triangle whose clip-space corners `corner` gives.
    fn set_up(
        mut corner: impl FnMut() -> glam::Vec4,
        width: u32,
        height: u32,
    ) -> Option<TriangleSetup> {
        let corners = [(); 3].map(|()| ClipVertex {
            clip: corner(),
            varying: (),
        });
        setup(&corners, 0, 0, width, height, false)
    }

    /// Numbers in [0, 1) from a xorshift generator seeded with `state`.
    fn uniform(mut state: u64) -> impl FnMut() -> f32 {
        move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f32 / (1u64 << 53) as f32
        }
    }

    /// The row spans are exactly the pixels the per-pixel edge test covers, on 20,000
    /// triangles of every size and shape (slivers, axis-aligned edges, triangles larger
    /// than the frame and ones that straddle its sides), both windings; and the spans
    /// stepped from row to row ([`RowSpans`]) are the same, stepped from the triangle's
    /// first row and from a row part-way down (where a band of rows begins).
    #[test]
    fn row_spans_are_the_pixels_the_edge_test_covers() {
        let mut next = uniform(0x2545_f491_4f6c_dd1d);
        let (width, height) = (48u32, 40u32);
        let mut covered_pixels = 0usize;
        for t in 0..20_000 {
            let scale = [0.05f32, 0.3, 1.5][t % 3];
            let corner = || {
                let mut c = glam::Vec4::new(
                    (next() * 2.0 - 1.0) * scale,
                    (next() * 2.0 - 1.0) * scale,
                    0.5,
                    1.0,
                );
                // Snap some corners to a row or column, for edges along the axes.
                if t % 5 == 0 {
                    c.y = (c.y * 8.0).round() / 8.0;
                }
                c
            };
            let Some(s) = set_up(corner, width, height) else {
                continue;
            };
            let (bias, step) = (s.biases(), s.edge_steps());
            let mut stepped = RowSpans::new(&s, s.min_y);
            let part_way = s.min_y + t as u32 % (s.max_y - s.min_y + 1);
            let mut stepped_part_way = RowSpans::new(&s, part_way);
            for y in s.min_y..=s.max_y {
                let span = s.row_span(y, bias, step);
                assert_eq!(stepped.next_row(), span, "triangle {t} row {y}: stepped");
                if y >= part_way {
                    assert_eq!(
                        stepped_part_way.next_row(),
                        span,
                        "triangle {t} row {y}: stepped from row {part_way}"
                    );
                }
                let by_pixel: Vec<u32> = (s.min_x..=s.max_x)
                    .filter(|&x| {
                        let e = s.edges_at(x, y);
                        (0..3).all(|k| e[k] + bias[k] >= 0)
                    })
                    .collect();
                covered_pixels += by_pixel.len();
                match span {
                    None => assert!(by_pixel.is_empty(), "triangle {t} row {y}: {by_pixel:?}"),
                    Some((x0, x1, e)) => {
                        assert_eq!(
                            by_pixel,
                            (x0..=x1).collect::<Vec<_>>(),
                            "triangle {t} row {y}"
                        );
                        assert_eq!(e, s.edges_at(x0, y), "triangle {t} row {y}: edges at x0");
                    }
                }
            }
        }
        assert!(
            covered_pixels > 1_000_000,
            "the triangles cover pixels ({covered_pixels})"
        );
    }

    /// The depth stepped along a span is the depth the exact weights interpolate, at every
    /// covered pixel of 5,000 triangles of every size and shape (up to six times the
    /// frame, most of the guard band) with corners at every depth: within 5e-7 (four ulps
    /// of 1), and in [0, 1].
    #[test]
    fn the_depth_stepped_along_a_span_is_the_interpolated_depth() {
        let mut next = uniform(0x9e37_79b9_7f4a_7c15);
        let (width, height) = (160u32, 120u32);
        let (mut pixels, mut worst) = (0usize, 0.0f32);
        for t in 0..5_000 {
            let scale = [0.05f32, 0.3, 1.5, 6.0][t % 4];
            let corner = || {
                let w = 0.2 + 3.0 * next();
                glam::Vec4::new(
                    (next() * 2.0 - 1.0) * scale * w,
                    (next() * 2.0 - 1.0) * scale * w,
                    next() * w,
                    w,
                )
            };
            let Some(s) = set_up(corner, width, height) else {
                continue;
            };
            let (bias, step) = (s.biases(), s.edge_steps());
            for y in s.min_y..=s.max_y {
                let Some((x0, x1, e)) = s.row_span(y, bias, step) else {
                    continue;
                };
                let first = s.depth(s.weights(e));
                for x in x0..=x1 {
                    let exact = s.depth(s.weights(s.edges_at(x, y)));
                    let stepped = s.depth_along_span(first, (x - x0) as f32);
                    assert!(
                        (0.0..=1.0).contains(&stepped),
                        "triangle {t} ({x}, {y}): {stepped}"
                    );
                    worst = worst.max((stepped - exact).abs());
                    pixels += 1;
                }
            }
        }
        assert!(pixels > 1_000_000, "the triangles cover pixels ({pixels})");
        assert!(
            worst < 5e-7,
            "the step strays {worst:e} from the weights' depth"
        );
    }

    /// Every f32 whose bits are a multiple of 97 (44 million values of every magnitude and
    /// sign, NaNs and infinities included).
    #[test]
    fn round_to_i64_is_rounds_cast() {
        for bits in (0..=u32::MAX).step_by(97) {
            let v = f32::from_bits(bits);
            assert_eq!(round_to_i64(v), v.round() as i64, "at {v:e}");
        }
    }

    /// The integer pixel bounds are the float formulas they replaced, over +-16,384 pixels.
    #[test]
    fn pixel_bounds_are_the_float_formulas() {
        let half = SUBPIXEL as i64 / 2;
        for v in -(1i64 << 22)..(1i64 << 22) {
            let float_min = ((v - half) as f32 / SUBPIXEL).ceil().max(0.0) as i64;
            let float_max = ((v - half) as f32 / SUBPIXEL).floor() as i64;
            assert_eq!(first_pixel_from(v), float_min, "at {v}");
            assert_eq!(last_pixel_to(v), float_max, "at {v}");
        }
    }

    #[test]
    fn halfway_points_round_away_from_zero() {
        for k in -4000..4000 {
            let v = k as f32 * 0.5;
            for v in [v, v.next_up(), v.next_down()] {
                assert_eq!(round_to_i64(v), v.round() as i64, "at {v:e}");
            }
        }
    }

    // A row's weights on lanes (`TriangleSetup::run_weights`, by `RunWeights::fill`)
    // against the per-pixel weights they stand in for: each pixel's `weights(e)` pushed
    // one at a time and then finished, bit for bit, over edge functions of every size up
    // to and past the lanes' limit, for runs of every length (whole groups of eight and
    // tails), both interpolations and every instruction set.

    /// A triangle whose rows step its edge functions by `-256 * (y2 - y1)`,
    /// `-256 * (y0 - y2)` and `-256 * (y1 - y0)`.
    fn stepping(y: [i64; 3], inv_area: f32, inv_w: [f32; 3]) -> TriangleSetup {
        TriangleSetup {
            x: [0; 3],
            y,
            z: [0.0; 3],
            dz_dx: 0.0,
            inv_w,
            inv_area,
            triangle: 0,
            swapped: false,
            fan: 0,
            min_x: 0,
            max_x: 0,
            min_y: 0,
            max_y: 0,
        }
    }

    /// A run's weights pushed pixel by pixel and finished: the reference for
    /// [`TriangleSetup::run_weights`].
    fn pushed(
        level: Level,
        s: &TriangleSetup,
        e: [i64; 3],
        len: usize,
        interpolation: Interpolation,
    ) -> RunWeights {
        let step = s.edge_steps();
        let mut weights = RunWeights::default();
        let mut e = e;
        for _ in 0..len {
            weights.push(s.weights(e));
            e = [0, 1, 2].map(|k| e[k] + step[k]);
        }
        weights.finish(level, s.inv_w, interpolation);
        weights
    }

    fn assert_run_weights_are_pushed(s: &TriangleSetup, e: [i64; 3], len: usize) {
        for level in levels_to_test() {
            for interpolation in [Interpolation::Perspective, Interpolation::Affine] {
                let expected = pushed(level, s, e, len, interpolation);
                // A used buffer, longer than the run, as the shading pass hands it over.
                let mut filled = pushed(level, s, e, len + 13, interpolation);
                s.run_weights(level, e, len, interpolation, &mut filled);
                assert_eq!(filled.len(), len);
                for k in 0..3 {
                    let bits = |w: &[f32]| w.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
                    assert_eq!(
                        bits(&filled.w[k]),
                        bits(&expected.w[k]),
                        "corner {k}, e {e:?}, step {:?}, len {len}, {interpolation:?}, {level:?}",
                        s.edge_steps()
                    );
                }
            }
        }
    }

    proptest! {
        #[test]
        fn run_weights_are_the_pushed_weights_bit_for_bit(
            y in prop::array::uniform3(-(1i64 << 22)..(1i64 << 22)),
            e in prop::array::uniform3(-(1i64 << 46)..(1i64 << 46)),
            len in 1usize..40,
            inv_area in 1e-14f32..1e-3,
            inv_w in prop::array::uniform3(0.01f32..10.0),
        ) {
            assert_run_weights_are_pushed(&stepping(y, inv_area, inv_w), e, len);
        }
    }

    #[test]
    fn run_weights_round_ties_and_large_edges_as_the_pushed_weights() {
        let s = stepping([0, 1, 3], 1.0 / (1u64 << 40) as f32, [1.0, 0.5, 2.0]);
        // Steps of -512, -768 and +256: values crossing 2^24 and 2^25 (where f32 starts
        // rounding, and where its ties fall), crossing zero, near the split's limit, and
        // past it (the per-pixel road).
        for base in [
            (1 << 24) - 2000,
            (1 << 25) + 1,
            -(1 << 25) - 3,
            -700,
            edge_lanes::LIMIT - 5000,
            -edge_lanes::LIMIT + 5000,
            edge_lanes::LIMIT + 1,
            i64::MAX / 4,
        ] {
            for len in [1, 7, 8, 9, 17] {
                assert_run_weights_are_pushed(&s, [base, -base, base / 3 + 1], len);
            }
        }
    }
}
