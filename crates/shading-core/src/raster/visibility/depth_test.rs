//! The coverage pass's depth test along one row's span of a triangle: each pixel's depth
//! stepped along the row from the span's first pixel
//! ([`TriangleSetup::depth_along_span`]), and where it is nearer than the band's depth
//! buffer, the depth and the triangle's index stored. One pixel at a time
//! ([`test_columns`], the reference) or eight at a time on lanes ([`test_span_lanes`]),
//! with the same result to the bit: the same multiply, add and clamp, the same comparison.
//!
//! On lanes, a span's last group of fewer than eight pixels is tested whole under a mask
//! of the span's pixels: the lanes past the span load and store back what they hold (the
//! rest of the row, or the next row's first pixels, all of the band's buffers). Only a
//! group that would run past the band's buffers is tested one pixel at a time. Most spans
//! are shorter than eight pixels, and most of a triangle's pixels are in groups of that
//! kind: without the mask, they were the scalar loop's.

use std::ops::Range;

use fearless_simd::prelude::*;
use fearless_simd::{f32x8, i32x8, u32x8};

use crate::raster::setup::TriangleSetup;

/// Depth-tests the pixels `columns` of a span, counted from its first pixel, whose depth
/// is `first`; `depth` and `nearest` start at that pixel. One pixel at a time.
#[inline(always)]
pub(super) fn test_columns(
    s: &TriangleSetup,
    first: f32,
    index: u32,
    columns: Range<usize>,
    depth: &mut [f32],
    nearest: &mut [u32],
) {
    let offset = columns.start;
    // Branch-free, so that the compiler tests several pixels at once.
    for (i, (d, n)) in depth[columns.clone()]
        .iter_mut()
        .zip(&mut nearest[columns])
        .enumerate()
    {
        let z = s.depth_along_span(first, (offset + i) as u32 as f32);
        let nearer = z < *d;
        // The depth as a minimum, not a choice between the stored depth and `z`: with
        // the choice, the compiler dropped the store of an unchanged depth and branched
        // per pixel (the triangle's choice it compiles to a mask). Where `z` is not
        // nearer, the minimum is the stored depth (or a zero of the other sign).
        *d = z.min(*d);
        *n = if nearer { index } else { *n };
    }
}

/// [`test_columns`] for the `len` pixels of a span, eight at a time. `depth` and
/// `nearest` start at the span's first pixel and run to the band's end (the lanes past the
/// span are left as they are).
#[inline(always)]
pub(super) fn test_span_lanes<S: Simd>(
    simd: S,
    s: &TriangleSetup,
    first: f32,
    index: u32,
    len: usize,
    depth: &mut [f32],
    nearest: &mut [u32],
) {
    let lane = i32x8::from_slice(simd, &[0, 1, 2, 3, 4, 5, 6, 7]);
    let lane_columns = simd.cvt_f32_i32x8(lane);
    let dz_dx = f32x8::splat(simd, s.dz_dx);
    let first_depth = f32x8::splat(simd, first);
    let span_end = i32x8::splat(simd, len as i32);
    let triangle = u32x8::splat(simd, index);
    let room = depth.len().min(nearest.len());
    for group in (0..len).step_by(8) {
        let lanes = group..group + 8;
        if lanes.end > room {
            test_columns(s, first, index, group..len, depth, nearest);
            return;
        }
        // Column numbers below 2^24 are exact in f32, and so is `group + lane`: the
        // column `depth_along_span` gets.
        let columns = f32x8::splat(simd, group as f32) + lane_columns;
        // `clamp(0, 1)` as a minimum then a maximum: the same value (bar the sign of a
        // zero, which no comparison sees). A NaN depth becomes 1, which is no nearer than
        // any stored depth, as the NaN is not.
        let z = (first_depth + columns * dz_dx).min(1.0).max(0.0);
        let stored = f32x8::from_slice(simd, &depth[lanes.clone()]);
        let in_span = (lane + group as i32).simd_lt(span_end);
        let nearer = z.simd_lt(stored) & in_span;
        nearer
            .select(z, stored)
            .store_slice(&mut depth[lanes.clone()]);
        let held = u32x8::from_slice(simd, &nearest[lanes.clone()]);
        nearer
            .select(triangle, held)
            .store_slice(&mut nearest[lanes]);
    }
}

#[cfg(test)]
mod tests {
    use glam::Vec4;

    use crate::raster::clip::ClipVertex;
    use crate::raster::framebuffer::NO_TRIANGLE;
    use crate::raster::setup::{TriangleSetup, setup};
    use crate::raster::visibility::cover::cover_on;

    /// Triangles of every size, from under a pixel to the whole frame, overlapping at
    /// random depths (some past the far plane, some tilted steeply in depth), in frames
    /// whose widths are not multiples of eight and whose last band is partial, some
    /// reaching the frame's last pixel (where a span's last group of lanes would run past
    /// the band's buffers).
    fn soup(seed: u64, width: u32, height: u32) -> Vec<TriangleSetup> {
        let mut state = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        let mut next = move || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((state >> 40) as f32) / (1u64 << 24) as f32
        };
        let mut setups = Vec::new();
        for t in 0..120u32 {
            let size = [0.02, 0.1, 0.5, 2.5][t as usize % 4];
            let centre = [next() * 2.4 - 1.2, next() * 2.4 - 1.2];
            let corners = [0, 1, 2].map(|_| {
                let z = next() * 1.2 - 0.1;
                ClipVertex {
                    clip: Vec4::new(
                        centre[0] + (next() - 0.5) * size,
                        centre[1] + (next() - 0.5) * size,
                        z,
                        1.0,
                    ),
                    varying: (),
                }
            });
            setups.extend(setup(&corners, t, 0, width, height, false));
        }
        // Two triangles over the frame's bottom-right corner, the nearest of all.
        for (t, corners) in [
            [[1.0, -1.0], [-0.2, -1.0], [1.0, 0.3]],
            [[1.0, -1.0], [1.0, -0.1], [0.4, -1.0]],
        ]
        .into_iter()
        .enumerate()
        {
            let corners = corners.map(|[x, y]| ClipVertex {
                clip: Vec4::new(x, y, -0.5 + 0.1 * t as f32, 1.0),
                varying: (),
            });
            setups.extend(setup(&corners, 200 + t as u32, 0, width, height, false));
        }
        setups
    }

    /// The coverage pass's depth test on lanes (the last group of a span under a mask)
    /// finds the nearest triangle the one-pixel-at-a-time test finds, at every pixel, on
    /// every instruction set this machine has.
    #[test]
    fn the_depth_test_on_lanes_finds_the_nearest_triangles_of_the_one_pixel_test() {
        let mut covered = 0;
        for (seed, [width, height]) in [[1u32, 1], [7, 5], [13, 17], [64, 33], [97, 70], [250, 40]]
            .into_iter()
            .enumerate()
        {
            let setups = soup(seed as u64, width, height);
            let mut expected = Vec::new();
            cover_on(None, &setups, width, height, &mut expected);
            covered += expected.iter().filter(|&&n| n != NO_TRIANGLE).count();
            for level in crate::lanes::levels_to_test() {
                // A used buffer, as the next frame hands it over.
                let mut nearest = vec![3; 11];
                cover_on(Some(level), &setups, width, height, &mut nearest);
                assert!(
                    nearest == expected,
                    "{width}x{height} on {level:?}: {} pixels differ",
                    nearest
                        .iter()
                        .zip(&expected)
                        .filter(|(a, b)| a != b)
                        .count()
                );
            }
        }
        assert!(covered > 10_000, "the soups cover pixels: {covered}");
    }
}
