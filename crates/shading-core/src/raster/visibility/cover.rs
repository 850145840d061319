//! The coverage pass: the triangles binned into bands of rows, each band rasterized
//! against a depth buffer of its own, the nearest triangle of every pixel written into the
//! visibility buffer. The depth test along each row's span is in `depth_test.rs`.

use fearless_simd::Level;
use rayon::prelude::*;

use super::depth_test::{test_columns, test_span_lanes};
use crate::lanes::FragmentStage;
use crate::raster::framebuffer::NO_TRIANGLE;
use crate::raster::row_spans::RowSpans;
use crate::raster::setup::TriangleSetup;

/// Rows per parallel band of the coverage pass.
const BAND_ROWS: u32 = 16;

/// The coverage pass into `nearest` (resized to the frame): triangles binned into bands
/// of rows, bands rasterized in parallel. Within a band triangles keep their submission
/// order, so the result does not depend on the number of threads. The depth test runs on
/// the lanes of this machine's best instruction set (the result is the same on any).
pub(super) fn cover(setups: &[TriangleSetup], width: u32, height: u32, nearest: &mut Vec<u32>) {
    cover_on(
        FragmentStage::detect().level(),
        setups,
        width,
        height,
        nearest,
    );
}

/// [`cover`], the depth test on the lanes of `level`, or with `None` one pixel at a time.
pub(super) fn cover_on(
    level: Option<Level>,
    setups: &[TriangleSetup],
    width: u32,
    height: u32,
    nearest: &mut Vec<u32>,
) {
    // Each band clears its own rows just before it rasterizes them, while they are in
    // its core's cache: here the buffer only takes the frame's size.
    let pixels = width as usize * height as usize;
    nearest.resize(pixels, NO_TRIANGLE);
    if pixels == 0 {
        return;
    }
    let bands = height.div_ceil(BAND_ROWS) as usize;
    let mut binned: Vec<Vec<u32>> = vec![Vec::new(); bands];
    for (i, s) in setups.iter().enumerate() {
        for band in (s.min_y / BAND_ROWS)..=(s.max_y / BAND_ROWS) {
            binned[band as usize].push(i as u32);
        }
    }
    let band_len = width as usize * BAND_ROWS as usize;
    // The depth buffer is one band's, reused by the next band its thread rasterizes (it
    // stays in the core's cache), not the frame's: no pass after this one reads it.
    nearest.par_chunks_mut(band_len).enumerate().for_each_init(
        || vec![1.0f32; band_len],
        |depth, (band, nearest)| {
            let y0 = band as u32 * BAND_ROWS;
            let y1 = (y0 + BAND_ROWS).min(height) - 1;
            nearest.fill(NO_TRIANGLE);
            let depth = &mut depth[..nearest.len()];
            depth.fill(1.0);
            let band = Band {
                rows: [y0, y1],
                width,
                triangles: &binned[band],
            };
            match level {
                Some(level) => fearless_simd::dispatch!(
                    level,
                    simd => cover_band_lanes(simd, &band, setups, nearest, depth)
                ),
                None => {
                    for &i in band.triangles {
                        cover_triangle(&setups[i as usize], &band, nearest, depth, |span| {
                            test_columns(
                                span.s,
                                span.first,
                                i,
                                0..span.len,
                                span.depth,
                                span.nearest,
                            );
                        });
                    }
                }
            }
        },
    );
}

/// A band of rows of the coverage pass and the triangles binned into it.
struct Band<'a> {
    /// Its first and last row.
    rows: [u32; 2],
    /// The frame's width.
    width: u32,
    /// Indices into the setups of the triangles that touch it, in submission order.
    triangles: &'a [u32],
}

/// One row's span of a triangle, to depth-test.
struct Span<'a> {
    /// The triangle.
    s: &'a TriangleSetup,
    /// The depth of its first pixel.
    first: f32,
    /// Its pixels.
    len: usize,
    /// The band's depths and triangle indices from its first pixel to the band's end.
    depth: &'a mut [f32],
    nearest: &'a mut [u32],
}

/// The band's triangles depth-tested on the lanes of `simd`.
#[inline(always)]
fn cover_band_lanes<S: fearless_simd::Simd>(
    simd: S,
    band: &Band<'_>,
    setups: &[TriangleSetup],
    nearest: &mut [u32],
    depth: &mut [f32],
) {
    for &i in band.triangles {
        cover_triangle(&setups[i as usize], band, nearest, depth, |span| {
            test_span_lanes(
                simd,
                span.s,
                span.first,
                i,
                span.len,
                span.depth,
                span.nearest,
            );
        });
    }
}

/// Hands `test` each row's span of triangle `s` in the band's rows.
#[inline(always)]
fn cover_triangle(
    s: &TriangleSetup,
    band: &Band<'_>,
    nearest: &mut [u32],
    depth: &mut [f32],
    mut test: impl FnMut(Span<'_>),
) {
    let [band_y0, band_y1] = band.rows;
    let y_start = s.min_y.max(band_y0);
    let y_end = s.max_y.min(band_y1);
    if y_start > y_end {
        return;
    }
    let mut spans = RowSpans::new(s, y_start);
    for py in y_start..=y_end {
        let Some((x0, x1, e)) = spans.next_row() else {
            continue;
        };
        let start = ((py - band_y0) * band.width + x0) as usize;
        test(Span {
            s,
            first: s.depth(s.weights(e)),
            len: (x1 - x0 + 1) as usize,
            depth: &mut depth[start..],
            nearest: &mut nearest[start..],
        });
    }
}
