//! The error map: a render's per-pixel difference from the reference, in 8-bit codes of
//! the encoded images, signed (negative where the render is darker than the reference) and
//! drawn on the A/B difference's diverging map ([`crate::difference::diverging_color`],
//! the same legend: -ERROR_RANGE_CODES darker to +ERROR_RANGE_CODES brighter); and the
//! comparison figures ([`crate::metrics::compare`]) to print beside it. Pixels covered by
//! only one of the two are grey (the silhouette differs), as in the difference panel.
//! WGSL twin: `shaders/error_map.wgsl` (run by shading-gpu's `error_map` module).

use crate::difference::{
    DIFFERENCE_BACKGROUND, DIFFERENCE_MISMATCH_COLOR, diverging_color, luma_weights_10000,
};
use crate::image::Rgb8Image;
use crate::metrics::{Comparison, compare};

/// Errors of this many 8-bit codes or more get the ends of the map.
pub const ERROR_RANGE_CODES: f32 = 24.0;

/// Where neither image is covered (display values).
pub const ERROR_MAP_BACKGROUND: [u8; 3] = DIFFERENCE_BACKGROUND;

/// Where exactly one image is covered.
pub const COVERAGE_MISMATCH_COLOR: [u8; 3] = DIFFERENCE_MISMATCH_COLOR;

/// One pixel of the error map.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PixelError {
    /// Covered in neither image.
    Background,
    /// Covered in both: the largest channel difference, in codes, negative where the
    /// render's luma is below the reference's (exact integer luma, so the CPU and the GPU
    /// agree on the sign).
    Covered(i16),
    /// Covered in exactly one.
    Mismatch,
}

impl PixelError {
    /// The map's colour of this pixel.
    #[must_use]
    pub fn color(self) -> [u8; 3] {
        match self {
            Self::Background => ERROR_MAP_BACKGROUND,
            Self::Covered(codes) => diverging_color(f32::from(codes) / ERROR_RANGE_CODES),
            Self::Mismatch => COVERAGE_MISMATCH_COLOR,
        }
    }

    /// The size of the error, in codes, where both cover the pixel.
    #[must_use]
    pub fn codes(self) -> Option<u8> {
        match self {
            Self::Covered(codes) => Some(codes.unsigned_abs().min(255) as u8),
            _ => None,
        }
    }
}

/// The per-pixel errors of a render against a reference, row-major.
#[derive(Clone, Debug, PartialEq)]
pub struct ErrorMap {
    /// Width, in pixels.
    pub width: u32,
    /// Height, in pixels.
    pub height: u32,
    /// One error per pixel.
    pub errors: Vec<PixelError>,
}

impl ErrorMap {
    /// The errors of `test` against `reference`; `*_coverage` say which pixels each covers.
    #[must_use]
    pub fn new(
        test: &Rgb8Image,
        test_coverage: &[bool],
        reference: &Rgb8Image,
        reference_coverage: &[bool],
    ) -> Self {
        let errors = (0..test_coverage.len())
            .map(|i| match (test_coverage[i], reference_coverage[i]) {
                (false, false) => PixelError::Background,
                (true, true) => {
                    let (a, b) = (&test.pixels[3 * i..3 * i + 3], &reference.pixels[3 * i..]);
                    let largest = (0..3).map(|k| a[k].abs_diff(b[k])).max().unwrap_or(0);
                    let luma = |p: &[u8]| luma_weights_10000([p[0], p[1], p[2]]);
                    let darker = luma(a) < luma(b);
                    PixelError::Covered(if darker {
                        -i16::from(largest)
                    } else {
                        i16::from(largest)
                    })
                }
                _ => PixelError::Mismatch,
            })
            .collect();
        Self {
            width: test.width,
            height: test.height,
            errors,
        }
    }

    /// The map's image.
    #[must_use]
    pub fn image(&self) -> Rgb8Image {
        Rgb8Image {
            width: self.width,
            height: self.height,
            pixels: self.errors.iter().flat_map(|e| e.color()).collect(),
        }
    }
}

/// The error map's image of `test` against `reference`, and the comparison figures.
#[must_use]
pub fn error_heatmap(
    test: &Rgb8Image,
    test_coverage: &[bool],
    reference: &Rgb8Image,
    reference_coverage: &[bool],
) -> (Rgb8Image, Comparison) {
    let map = ErrorMap::new(test, test_coverage, reference, reference_coverage);
    (
        map.image(),
        compare(test, test_coverage, reference, reference_coverage),
    )
}

/// The error panel's caption: "RMSE 1.23, max 9, 14 px outline".
#[must_use]
pub fn error_caption(comparison: &Comparison) -> String {
    format!(
        "RMSE {:.2}, max {}, {} px outline",
        comparison.interior.rmse, comparison.interior.max_err, comparison.coverage_mismatch
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_kind_of_pixel_gets_its_colour_and_the_largest_channel_difference_counts() {
        let mut test = Rgb8Image::new(3, 1, [0, 0, 0]);
        let mut reference = Rgb8Image::new(3, 1, [0, 0, 0]);
        test.set(0, 0, [100, 50, 20]);
        reference.set(0, 0, [106, 48, 32]);
        let map = ErrorMap::new(
            &test,
            &[true, true, false],
            &reference,
            &[true, false, false],
        );
        // Largest channel difference 12 (blue); the render's luma is the lower (584,640
        // against 591,756 ten-thousandths), so the error is negative: darker.
        assert_eq!(
            map.errors,
            [
                PixelError::Covered(-12),
                PixelError::Mismatch,
                PixelError::Background
            ]
        );
        let image = map.image();
        assert_eq!(image.get(0, 0), diverging_color(-0.5));
        assert_eq!(image.get(1, 0), COVERAGE_MISMATCH_COLOR);
        assert_eq!(image.get(2, 0), ERROR_MAP_BACKGROUND);
        assert_eq!(PixelError::Covered(200).color(), diverging_color(1.0));
        // The other way round: brighter, positive, on the orange side.
        let brighter = ErrorMap::new(&reference, &[true], &test, &[true]);
        assert_eq!(brighter.errors[0], PixelError::Covered(12));
        assert_eq!(brighter.errors[0].codes(), Some(12));
        assert_eq!(brighter.image().get(0, 0), diverging_color(0.5));
        assert_eq!(PixelError::Covered(-200).color(), diverging_color(-1.0));
    }
}
