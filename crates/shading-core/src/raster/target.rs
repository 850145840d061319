//! What the shading pass writes into: a [`Framebuffer`] (linear colour, depth and
//! triangle per pixel, for the measurements and teaching views), or directly the 8-bit
//! image that [`Framebuffer::to_rgb8`] would encode from it (for the panels, PNG export and
//! the benchmark: one write of 3 bytes a pixel instead of 20, and no second pass).

use fearless_simd::Level;
use glam::Vec3;
use rayon::prelude::*;

use super::framebuffer::Framebuffer;
use crate::color::{Gamma, Rgb8Encoder, saturate_rgb};
use crate::image::Rgb8Image;
use crate::lanes::encode::{encode_rgb8_pixels, encode_rgb8_run};
use crate::raster::RunColors;
use crate::raster::pipeline::Fragment;

/// Where the shading pass draws.
pub enum Target<'a> {
    /// Every buffer of the framebuffer.
    Framebuffer(&'a mut Framebuffer),
    /// Only the encoded colour: `background` (linear) where nothing covers a pixel, as
    /// [`Framebuffer::to_rgb8`] writes it.
    Rgb8 {
        /// The image written, 8-bit RGB.
        image: &'a mut Rgb8Image,
        /// How the linear colours are encoded.
        gamma: Gamma,
        /// The colour of pixels nothing covers, linear.
        background: Vec3,
    },
}

impl Target<'_> {
    /// The target's width and height, in pixels.
    #[must_use]
    pub fn size(&self) -> (u32, u32) {
        match self {
            Self::Framebuffer(fb) => (fb.width, fb.height),
            Self::Rgb8 { image, .. } => (image.width, image.height),
        }
    }
}

/// One row of a target, as the shading pass fills it from left to right.
pub(super) trait RowTarget: Send {
    /// A colour as this target stores it (linear, or its 8-bit codes): what a flat-shaded
    /// run of pixels is written with, converted once per triangle.
    type Stored: Copy + Send + Sync;

    /// Whether the target stores each pixel's depth: if not, the depths it is handed are
    /// not computed (and are not the pixels').
    const STORES_DEPTH: bool;

    /// Scattered pixels (a row's short runs, in order): pixel `fragments[i].x` shows
    /// `fragments[i].triangle` with the linear `colors.at(i)` (not yet clamped: each is
    /// clamped to [0, 1] as it is written), at NDC depth `depths[x]` (`depths` is the
    /// row's); shaded on `level`'s lanes, if any, which may write them too.
    fn covered_pixels<V>(
        &mut self,
        level: Option<Level>,
        fragments: &[Fragment<V>],
        colors: &RunColors,
        depths: &[f32],
    );
    /// No triangle covers the pixels `xs`. A target of 8-bit codes may write up to fifteen
    /// pixels past `xs` (up to the row's end), as [`RowTarget::covered_run`] may.
    fn uncovered(&mut self, xs: std::ops::Range<usize>);
    /// The row's bytes (three a pixel) and their encoder, for a target of 8-bit codes,
    /// which a long run may be shaded into straight from the lanes
    /// ([`super::run_rgb8::shade_run_rgb8`]); `None` for any other target. That call may
    /// write up to seven pixels past its run's end: the shading pass must go on writing
    /// every later pixel of the row (runs left to right, the short runs' pixels last).
    fn rgb8(&mut self) -> Option<(&mut [u8], Rgb8Encoder)> {
        None
    }
    /// The pixels from `x` on, one per colour, show `triangle` with the linear `colors`
    /// (not yet clamped: each is clamped to [0, 1] as it is written), at NDC `depths`; the
    /// colours were shaded on `level`'s lanes, which may write them too.
    fn covered_span(
        &mut self,
        level: Level,
        x: usize,
        colors: &RunColors,
        depths: &[f32],
        triangle: u32,
    );
    /// The pixels `xs` show `triangle` in one colour (flat shading), as stored, at NDC
    /// `depths`. A target of 8-bit codes may write up to fifteen pixels past `xs` (up to
    /// the row's end): the shading pass must go on writing every later pixel of the row.
    fn covered_run(
        &mut self,
        xs: std::ops::Range<usize>,
        color: Self::Stored,
        depths: &[f32],
        triangle: u32,
    );
}

/// A row of a [`Framebuffer`].
pub(super) struct FramebufferRow<'a> {
    color: &'a mut [Vec3],
    depth: &'a mut [f32],
    triangle: &'a mut [u32],
}

impl RowTarget for FramebufferRow<'_> {
    /// Linear, clamped to [0, 1].
    type Stored = Vec3;

    const STORES_DEPTH: bool = true;

    #[inline]
    fn covered_pixels<V>(
        &mut self,
        _: Option<Level>,
        fragments: &[Fragment<V>],
        colors: &RunColors,
        depths: &[f32],
    ) {
        for (fragment, color) in fragments.iter().zip(colors.iter()) {
            let x = fragment.x as usize;
            self.color[x] = saturate_rgb(color);
            self.depth[x] = depths[x];
            self.triangle[x] = fragment.triangle;
        }
    }

    #[inline]
    fn uncovered(&mut self, xs: std::ops::Range<usize>) {
        self.color[xs.clone()].fill(Vec3::ZERO);
        self.depth[xs.clone()].fill(1.0);
        self.triangle[xs].fill(super::framebuffer::NO_TRIANGLE);
    }

    #[inline]
    fn covered_span(
        &mut self,
        _: Level,
        x: usize,
        colors: &RunColors,
        depths: &[f32],
        triangle: u32,
    ) {
        let xs = x..x + colors.len();
        for (pixel, color) in self.color[xs.clone()].iter_mut().zip(colors.iter()) {
            *pixel = saturate_rgb(color);
        }
        self.depth[xs.clone()].copy_from_slice(depths);
        self.triangle[xs].fill(triangle);
    }

    #[inline]
    fn covered_run(
        &mut self,
        xs: std::ops::Range<usize>,
        color: Vec3,
        depths: &[f32],
        triangle: u32,
    ) {
        self.color[xs.clone()].fill(color);
        self.depth[xs.clone()].copy_from_slice(depths);
        self.triangle[xs].fill(triangle);
    }
}

/// The rows of `framebuffer`, top to bottom.
pub(super) fn framebuffer_rows(
    framebuffer: &mut Framebuffer,
) -> impl IndexedParallelIterator<Item = FramebufferRow<'_>> {
    let width = framebuffer.width.max(1) as usize;
    framebuffer
        .color
        .par_chunks_mut(width)
        .zip(framebuffer.depth.par_chunks_mut(width))
        .zip(framebuffer.triangle.par_chunks_mut(width))
        .map(|((color, depth), triangle)| FramebufferRow {
            color,
            depth,
            triangle,
        })
}

/// A row of an 8-bit image.
pub(super) struct Rgb8Row<'a> {
    pixels: &'a mut [u8],
    encoder: Rgb8Encoder,
    /// The background's codes, sixteen pixels of them: a run of background is written
    /// sixteen pixels (48 bytes, a copy of a size known at compile time) at a time.
    background: [u8; PATTERN_BYTES],
    /// The last colour encoded and its codes: a pixel of the colour of the one before is
    /// not encoded again.
    last: (Vec3, [u8; 3]),
}

impl RowTarget for Rgb8Row<'_> {
    /// The encoded codes.
    type Stored = [u8; 3];

    const STORES_DEPTH: bool = false;

    #[inline]
    fn covered_pixels<V>(
        &mut self,
        level: Option<Level>,
        fragments: &[Fragment<V>],
        colors: &RunColors,
        _: &[f32],
    ) {
        // The encode clamps each channel itself.
        if let Some(level) = level {
            let x_of = |i: usize| fragments[i].x as usize;
            encode_rgb8_pixels(level, self.encoder, colors, x_of, self.pixels);
            return;
        }
        for (fragment, color) in fragments.iter().zip(colors.iter()) {
            let x = fragment.x as usize;
            if color != self.last.0 {
                self.last = (color, self.encoder.encode(color));
            }
            self.pixels[3 * x..3 * x + 3].copy_from_slice(&self.last.1);
        }
    }

    #[inline]
    fn uncovered(&mut self, xs: std::ops::Range<usize>) {
        fill_past_end(self.pixels, xs, &self.background);
    }

    #[inline]
    fn rgb8(&mut self) -> Option<(&mut [u8], Rgb8Encoder)> {
        Some((self.pixels, self.encoder))
    }

    #[inline]
    fn covered_span(&mut self, level: Level, x: usize, colors: &RunColors, _: &[f32], _: u32) {
        // The encode clamps each channel itself.
        let pixels = &mut self.pixels[3 * x..3 * (x + colors.len())];
        encode_rgb8_run(level, self.encoder, colors, pixels);
    }

    #[inline]
    fn covered_run(&mut self, xs: std::ops::Range<usize>, codes: [u8; 3], _: &[f32], _: u32) {
        let pattern: [u8; PATTERN_BYTES] = std::array::from_fn(|i| codes[i % 3]);
        fill_past_end(self.pixels, xs, &pattern);
    }
}

/// The bytes of sixteen pixels: a run of one colour is written that many at a time.
const PATTERN_BYTES: usize = 48;

/// The pixels `xs` of `row` (3 bytes each) set to the codes repeated in `pattern`, sixteen
/// pixels (a copy of a size known at compile time) at a time: the last sixteen may run
/// past `xs`, up to the row's end, as [`RowTarget::covered_run`] and
/// [`RowTarget::uncovered`] allow. One copy of three
/// bytes per pixel cost a quarter of a flat frame's shading pass.
#[inline]
fn fill_past_end(row: &mut [u8], xs: std::ops::Range<usize>, pattern: &[u8; PATTERN_BYTES]) {
    let end = 3 * xs.end;
    let mut at = 3 * xs.start;
    while at < end {
        let n = PATTERN_BYTES.min(row.len() - at);
        row[at..at + n].copy_from_slice(&pattern[..n]);
        at += PATTERN_BYTES;
    }
}

/// The rows of `image`, top to bottom, encoded with `encoder` over `background` (linear).
pub(super) fn rgb8_rows(
    image: &mut Rgb8Image,
    encoder: Rgb8Encoder,
    background: Vec3,
) -> impl IndexedParallelIterator<Item = Rgb8Row<'_>> {
    let codes = encoder.encode(background);
    let background: [u8; PATTERN_BYTES] = std::array::from_fn(|i| codes[i % 3]);
    let row_bytes = 3 * image.width.max(1) as usize;
    image
        .pixels
        .par_chunks_mut(row_bytes)
        .map(move |pixels| Rgb8Row {
            pixels,
            encoder,
            background,
            // NaN equals no colour: the first covered pixel is encoded.
            last: (Vec3::NAN, [0; 3]),
        })
}
