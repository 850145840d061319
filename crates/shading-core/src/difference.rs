//! A/B of two renders: the signed difference of their displayed intensity, per pixel, in
//! 8-bit codes (A minus B: positive where A is brighter), with a diverging, colour-blind
//! safe map (blue where A is darker, orange where it is brighter, near black where they
//! agree) over a range shared by every difference panel, and the summary a teacher reads
//! out: RMSE, the largest difference and the share of pixels more than one code apart.

use crate::image::Rgb8Image;

/// Where neither render covers the pixel (display values).
pub const DIFFERENCE_BACKGROUND: [u8; 3] = [12, 12, 16];

/// Where exactly one render covers the pixel (a silhouette difference).
pub const DIFFERENCE_MISMATCH_COLOR: [u8; 3] = [150, 150, 150];

/// The diverging map's stops from -1 (A darker) through 0 to +1 (A brighter): blue to
/// near black to orange, after Crameri's "berlin" (readable with every common colour
/// vision deficiency, and on a dark projector background).
pub const DIVERGING_STOPS: [[f32; 3]; 5] = [
    [0.62, 0.83, 1.0],
    [0.15, 0.43, 0.67],
    [0.07, 0.07, 0.07],
    [0.67, 0.27, 0.12],
    [1.0, 0.68, 0.5],
];

/// The map at `t` in [-1, 1] (clamped), as 8-bit display values.
#[must_use]
pub fn diverging_color(t: f32) -> [u8; 3] {
    let x = (t.clamp(-1.0, 1.0) + 1.0) * 2.0;
    let i = (x.floor() as usize).min(DIVERGING_STOPS.len() - 2);
    let f = x - i as f32;
    let c = |k: usize| {
        ((DIVERGING_STOPS[i][k] * (1.0 - f) + DIVERGING_STOPS[i + 1][k] * f) * 255.0).round() as u8
    };
    [c(0), c(1), c(2)]
}

/// Rec. 709 luma of an 8-bit pixel times 10,000, in integers: exact, so that renderers
/// agree on which of two pixels is brighter (WGSL twin in `shaders/error_map.wgsl`).
#[must_use]
pub fn luma_weights_10000(rgb: [u8; 3]) -> u32 {
    2126 * u32::from(rgb[0]) + 7152 * u32::from(rgb[1]) + 722 * u32::from(rgb[2])
}

/// The displayed intensity of an 8-bit pixel, in codes (Rec. 709 luma weights).
#[must_use]
pub fn luma_codes(rgb: [u8; 3]) -> f32 {
    0.2126 * f32::from(rgb[0]) + 0.7152 * f32::from(rgb[1]) + 0.0722 * f32::from(rgb[2])
}

/// One pixel of an A/B difference.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PixelDifference {
    /// Covered by neither.
    Background,
    /// Covered by both: luma of A minus luma of B, in codes.
    Covered(f32),
    /// Covered by exactly one.
    Mismatch,
}

/// What the difference panel prints.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct DifferenceSummary {
    /// Pixels covered by both.
    pub pixels: usize,
    /// Root mean square of the luma differences, in codes.
    pub rmse_codes: f64,
    /// The largest difference by magnitude, with its sign.
    pub max_codes: f32,
    /// The share of the pixels covered by both that differ by more than one code.
    pub over_one_code: f64,
    /// Pixels covered by exactly one.
    pub mismatch: usize,
}

/// The signed difference of A and B.
#[derive(Clone, Debug, PartialEq)]
pub struct DifferenceMap {
    /// Width, in pixels.
    pub width: u32,
    /// Height, in pixels.
    pub height: u32,
    /// The pixels, row-major.
    pub pixels: Vec<PixelDifference>,
}

impl DifferenceMap {
    /// A minus B; `*_coverage` say which pixels each covers.
    #[must_use]
    pub fn new(a: &Rgb8Image, a_coverage: &[bool], b: &Rgb8Image, b_coverage: &[bool]) -> Self {
        let pixels = (0..a_coverage.len())
            .map(|i| match (a_coverage[i], b_coverage[i]) {
                (false, false) => PixelDifference::Background,
                (true, true) => {
                    let at = |image: &Rgb8Image| {
                        [
                            image.pixels[3 * i],
                            image.pixels[3 * i + 1],
                            image.pixels[3 * i + 2],
                        ]
                    };
                    PixelDifference::Covered(luma_codes(at(a)) - luma_codes(at(b)))
                }
                _ => PixelDifference::Mismatch,
            })
            .collect();
        Self {
            width: a.width,
            height: a.height,
            pixels,
        }
    }

    /// The figures the panel prints; those over the pixels covered by both are zero where
    /// there are none.
    #[must_use]
    pub fn summary(&self) -> DifferenceSummary {
        let mut s = DifferenceSummary::default();
        let mut sum_sq = 0.0f64;
        let mut over = 0usize;
        for p in &self.pixels {
            match *p {
                PixelDifference::Covered(d) => {
                    s.pixels += 1;
                    sum_sq += f64::from(d) * f64::from(d);
                    over += usize::from(d.abs() > 1.0);
                    if d.abs() > s.max_codes.abs() {
                        s.max_codes = d;
                    }
                }
                PixelDifference::Mismatch => s.mismatch += 1,
                PixelDifference::Background => {}
            }
        }
        if s.pixels > 0 {
            s.rmse_codes = (sum_sq / s.pixels as f64).sqrt();
            s.over_one_code = over as f64 / s.pixels as f64;
        }
        s
    }

    /// The map's colours, `range_codes` codes of difference at either end.
    #[must_use]
    pub fn image(&self, range_codes: f32) -> Rgb8Image {
        let range = range_codes.max(f32::MIN_POSITIVE);
        Rgb8Image {
            width: self.width,
            height: self.height,
            pixels: self
                .pixels
                .iter()
                .flat_map(|p| match *p {
                    PixelDifference::Background => DIFFERENCE_BACKGROUND,
                    PixelDifference::Covered(d) => diverging_color(d / range),
                    PixelDifference::Mismatch => DIFFERENCE_MISMATCH_COLOR,
                })
                .collect(),
        }
    }
}

/// "A - B: RMSE 2.31, max +41.0, 12.3% > 1 code (range 16 codes)".
#[must_use]
pub fn difference_caption(summary: &DifferenceSummary, range_codes: f32) -> String {
    format!(
        "RMSE {:.2}, max {:+.1}, {:.1}% > 1 code (range {range_codes} codes)",
        summary.rmse_codes,
        summary.max_codes,
        100.0 * summary.over_one_code
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_sign_says_which_is_brighter_and_the_summary_counts_right() {
        let mut a = Rgb8Image::new(4, 1, [100, 100, 100]);
        let b = Rgb8Image::new(4, 1, [100, 100, 100]);
        a.set(0, 0, [110, 110, 110]);
        a.set(1, 0, [99, 99, 99]);
        let map = DifferenceMap::new(
            &a,
            &[true, true, true, false],
            &b,
            &[true, true, false, false],
        );
        assert_eq!(map.pixels[3], PixelDifference::Background);
        assert_eq!(map.pixels[2], PixelDifference::Mismatch);
        let PixelDifference::Covered(d) = map.pixels[0] else {
            panic!()
        };
        assert!((d - 10.0).abs() < 1e-4, "A brighter: +10 codes, got {d}");
        let s = map.summary();
        assert_eq!((s.pixels, s.mismatch), (2, 1));
        assert!((s.max_codes - 10.0).abs() < 1e-4);
        assert!((s.rmse_codes - (101.0f64 / 2.0).sqrt()).abs() < 1e-3);
        assert!(
            (s.over_one_code - 0.5).abs() < 1e-9,
            "only the +10 pixel is over one code"
        );
        let image = map.image(10.0);
        assert_eq!(image.get(0, 0), diverging_color(1.0));
        assert_eq!(image.get(2, 0), DIFFERENCE_MISMATCH_COLOR);
    }

    #[test]
    fn the_map_diverges_from_near_black() {
        let [r0, g0, b0] = diverging_color(0.0);
        assert!(r0 < 30 && g0 < 30 && b0 < 30);
        let darker = diverging_color(-1.0);
        let brighter = diverging_color(1.0);
        assert!(darker[2] > darker[0], "A darker: blue");
        assert!(brighter[0] > brighter[2], "A brighter: orange");
        assert_eq!(diverging_color(-5.0), darker);
    }
}
