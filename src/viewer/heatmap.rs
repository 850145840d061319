//! The error panel: per-pixel difference from the analytic reference as a heat map, with
//! the interior RMSE (shading-core's metrics) to print beside it.

pub use shading_core::heat::heat_color;
use shading_core::image::Rgb8Image;
use shading_core::metrics::{Comparison, compare};

/// Differences at or above this many 8-bit codes get the hottest colour.
pub const HEAT_MAX_CODES: f32 = 24.0;

/// The heat map of `test` against `reference`, and the comparison figures. Pixels covered
/// by only one of the two are drawn in cyan (silhouette mismatch).
#[must_use]
pub fn error_heatmap(
    test: &Rgb8Image,
    test_coverage: &[bool],
    reference: &Rgb8Image,
    reference_coverage: &[bool],
) -> (Rgb8Image, Comparison) {
    let comparison = compare(test, test_coverage, reference, reference_coverage);
    let mut out = Rgb8Image::new(test.width, test.height, [0, 0, 0]);
    for i in 0..test_coverage.len() {
        let (x, y) = (i as u32 % test.width, i as u32 / test.width);
        let color = match (test_coverage[i], reference_coverage[i]) {
            (false, false) => [12, 12, 16],
            (true, true) => {
                let (a, b) = (test.get(x, y), reference.get(x, y));
                let d = (0..3).map(|k| a[k].abs_diff(b[k])).max().unwrap_or(0);
                heat_color(f32::from(d) / HEAT_MAX_CODES)
            }
            _ => [0, 220, 230],
        };
        out.set(x, y, color);
    }
    (out, comparison)
}
