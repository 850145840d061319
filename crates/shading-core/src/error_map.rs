//! The error heat map: a render's per-pixel difference from the analytic reference, in
//! 8-bit codes of the encoded images, as false colour; and the comparison figures
//! ([`crate::metrics::compare`]) to print beside it. Pixels covered by only one of the two
//! are drawn in cyan (the silhouette differs). WGSL twin: `shaders/error_map.wgsl` (run by
//! shading-gpu's `error_map` module).

use crate::heat::heat_color;
use crate::image::Rgb8Image;
use crate::metrics::{Comparison, compare};

/// Differences at or above this many 8-bit codes get the ramp's white.
pub const HEAT_MAX_CODES: f32 = 24.0;

/// Where neither image is covered (display values).
pub const ERROR_MAP_BACKGROUND: [u8; 3] = [12, 12, 16];

/// Where exactly one image is covered.
pub const COVERAGE_MISMATCH_COLOR: [u8; 3] = [0, 220, 230];

/// One pixel of the error map.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PixelError {
    /// Covered in neither image.
    Background,
    /// Covered in both: the largest channel difference, in codes.
    Covered(u8),
    /// Covered in exactly one.
    Mismatch,
}

impl PixelError {
    /// The heat map's colour of this pixel.
    #[must_use]
    pub fn color(self) -> [u8; 3] {
        match self {
            Self::Background => ERROR_MAP_BACKGROUND,
            Self::Covered(codes) => heat_color(f32::from(codes) / HEAT_MAX_CODES),
            Self::Mismatch => COVERAGE_MISMATCH_COLOR,
        }
    }
}

/// The per-pixel errors of a render against a reference, row-major.
#[derive(Clone, Debug, PartialEq)]
pub struct ErrorMap {
    pub width: u32,
    pub height: u32,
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
                    PixelError::Covered((0..3).map(|k| a[k].abs_diff(b[k])).max().unwrap_or(0))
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

    /// The heat map.
    #[must_use]
    pub fn image(&self) -> Rgb8Image {
        Rgb8Image {
            width: self.width,
            height: self.height,
            pixels: self.errors.iter().flat_map(|e| e.color()).collect(),
        }
    }
}

/// The heat map of `test` against `reference`, and the comparison figures.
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
        assert_eq!(
            map.errors,
            [
                PixelError::Covered(12),
                PixelError::Mismatch,
                PixelError::Background
            ]
        );
        let image = map.image();
        assert_eq!(image.get(0, 0), heat_color(0.5));
        assert_eq!(image.get(1, 0), COVERAGE_MISMATCH_COLOR);
        assert_eq!(image.get(2, 0), ERROR_MAP_BACKGROUND);
        assert_eq!(PixelError::Covered(200).color(), heat_color(1.0));
    }
}
