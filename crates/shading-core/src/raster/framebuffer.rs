//! The render target of the CPU rasterizer: linear colour, depth, and the triangle that
//! covers each pixel (which the metrics use to tell interior pixels from edges).

use glam::Vec3;
use rayon::prelude::*;

use crate::color::{Gamma, Rgb8Encoder};
use crate::image::Rgb8Image;

/// `n` copies of `value`, written on every thread: a framebuffer at 1024x1024 is 20 MB of
/// writes.
pub(crate) fn filled<T: Clone + Send>(value: T, n: usize) -> Vec<T> {
    let mut v = Vec::with_capacity(n);
    v.par_extend(rayon::iter::repeat_n(value, n));
    v
}

/// Marks a pixel no triangle covers.
pub const NO_TRIANGLE: u32 = u32::MAX;

/// The CPU rasterizer's render target: per pixel (row-major, top row first) a linear
/// colour, a depth and the triangle that wrote it.
#[derive(Clone, Debug, PartialEq)]
pub struct Framebuffer {
    /// Width, in pixels.
    pub width: u32,
    /// Height, in pixels.
    pub height: u32,
    /// Linear colour, already clamped to [0, 1] (the clamp happens when a pixel is written).
    pub color: Vec<Vec3>,
    /// NDC depth, 0 at the near plane, 1 at the far plane (cleared to 1).
    pub depth: Vec<f32>,
    /// The render-mesh triangle that wrote each pixel, or [`NO_TRIANGLE`].
    pub triangle: Vec<u32>,
}

impl Framebuffer {
    /// A `width` x `height` framebuffer, cleared (black, depth 1, no triangle).
    #[must_use]
    pub fn new(width: u32, height: u32) -> Self {
        let n = width as usize * height as usize;
        Self {
            width,
            height,
            color: filled(Vec3::ZERO, n),
            depth: filled(1.0, n),
            triangle: filled(NO_TRIANGLE, n),
        }
    }

    /// Clears every pixel to black, depth 1 and no triangle.
    pub fn clear(&mut self) {
        self.color.fill(Vec3::ZERO);
        self.depth.fill(1.0);
        self.triangle.fill(NO_TRIANGLE);
    }

    /// Whether a triangle covers pixel `(x, y)` (row 0 at the top).
    #[must_use]
    pub fn covered(&self, x: u32, y: u32) -> bool {
        self.triangle[(y * self.width + x) as usize] != NO_TRIANGLE
    }

    /// Which pixels a triangle covers, row by row.
    #[must_use]
    pub fn coverage_mask(&self) -> Vec<bool> {
        self.triangle.iter().map(|t| *t != NO_TRIANGLE).collect()
    }

    /// Encodes to 8-bit RGB, with `background` (linear) where nothing was drawn.
    #[must_use]
    pub fn to_rgb8(&self, gamma: Gamma, background: Vec3) -> Rgb8Image {
        let encoder = Rgb8Encoder::new(gamma);
        let background = encoder.encode(background);
        let mut pixels = vec![0u8; self.color.len() * 3];
        pixels
            .par_chunks_mut(3 * 4096)
            .zip(self.color.par_chunks(4096))
            .zip(self.triangle.par_chunks(4096))
            .for_each(|((out, color), triangle)| {
                for ((rgb, c), t) in out.chunks_exact_mut(3).zip(color).zip(triangle) {
                    rgb.copy_from_slice(&if *t == NO_TRIANGLE {
                        background
                    } else {
                        encoder.encode(*c)
                    });
                }
            });
        Rgb8Image {
            width: self.width,
            height: self.height,
            pixels,
        }
    }
}
