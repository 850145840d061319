//! An 8-bit RGB image in memory: what the renderers produce and the metrics compare.

/// Row-major, top row first, 3 bytes per pixel (sRGB-encoded unless the scene says
/// `gamma = "none"`).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Rgb8Image {
    /// Width, in pixels.
    pub width: u32,
    /// Height, in pixels.
    pub height: u32,
    /// R, G, B bytes of each pixel: `3 * width * height` of them.
    pub pixels: Vec<u8>,
}

impl Rgb8Image {
    /// A `width` x `height` image filled with `rgb`.
    #[must_use]
    pub fn new(width: u32, height: u32, rgb: [u8; 3]) -> Self {
        let mut pixels = Vec::with_capacity(width as usize * height as usize * 3);
        for _ in 0..width as usize * height as usize {
            pixels.extend_from_slice(&rgb);
        }
        Self {
            width,
            height,
            pixels,
        }
    }

    /// The pixel at column `x`, row `y` (row 0 at the top), which must be inside the image.
    #[must_use]
    pub fn get(&self, x: u32, y: u32) -> [u8; 3] {
        let i = 3 * (y as usize * self.width as usize + x as usize);
        [self.pixels[i], self.pixels[i + 1], self.pixels[i + 2]]
    }

    /// Writes the pixel at column `x`, row `y` (row 0 at the top), which must be inside the
    /// image.
    pub fn set(&mut self, x: u32, y: u32, rgb: [u8; 3]) {
        let i = 3 * (y as usize * self.width as usize + x as usize);
        self.pixels[i..i + 3].copy_from_slice(&rgb);
    }

    /// The brightest pixel's luma (Rec. 709 weights on the encoded values, 0 to 255).
    #[must_use]
    pub fn peak_luma(&self) -> f32 {
        self.pixels
            .chunks_exact(3)
            .map(|p| 0.2126 * f32::from(p[0]) + 0.7152 * f32::from(p[1]) + 0.0722 * f32::from(p[2]))
            .fold(0.0, f32::max)
    }

    /// Copies `other` into this image with its top-left corner at `(x0, y0)`, clipped.
    pub fn blit(&mut self, other: &Rgb8Image, x0: u32, y0: u32) {
        for y in 0..other.height.min(self.height.saturating_sub(y0)) {
            for x in 0..other.width.min(self.width.saturating_sub(x0)) {
                self.set(x0 + x, y0 + y, other.get(x, y));
            }
        }
    }
}
