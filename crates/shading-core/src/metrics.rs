//! Error metrics between a render and a reference image, in 8-bit codes of the encoded
//! image (what the user sees), kept apart over interior pixels and silhouette pixels, with
//! coverage mismatch counted on its own; plus FLIP (Andersson et al. 2020) through nv-flip.

use crate::image::Rgb8Image;

/// RMSE, max error and PSNR over one set of pixels, per channel, in 8-bit codes.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ErrorStats {
    pub pixels: usize,
    pub rmse: f64,
    pub max_err: u8,
    /// `20 log10(255 / rmse)`; infinite when the images are equal.
    pub psnr_db: f64,
}

impl ErrorStats {
    fn from_sums(pixels: usize, sum_sq: f64, max_err: u8) -> Self {
        let rmse = if pixels == 0 {
            0.0
        } else {
            (sum_sq / (3 * pixels) as f64).sqrt()
        };
        let psnr_db = if rmse == 0.0 {
            f64::INFINITY
        } else {
            20.0 * (255.0 / rmse).log10()
        };
        Self {
            pixels,
            rmse,
            max_err,
            psnr_db,
        }
    }
}

/// A render compared with a reference.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Comparison {
    /// Pixels covered in both images whose 3x3 neighbourhood is covered in both.
    pub interior: ErrorStats,
    /// Pixels covered in both but next to an uncovered pixel in either.
    pub silhouette: ErrorStats,
    /// Pixels covered in exactly one of the two images.
    pub coverage_mismatch: usize,
}

/// Pixels covered in `coverage` (row-major) with all 8 neighbours covered too.
#[must_use]
pub fn interior_mask(coverage: &[bool], width: u32, height: u32) -> Vec<bool> {
    let (w, h) = (width as i64, height as i64);
    let at = |x: i64, y: i64| x >= 0 && y >= 0 && x < w && y < h && coverage[(y * w + x) as usize];
    let mut mask = vec![false; coverage.len()];
    for y in 0..h {
        for x in 0..w {
            mask[(y * w + x) as usize] = (-1..=1).all(|dy| (-1..=1).all(|dx| at(x + dx, y + dy)));
        }
    }
    mask
}

/// Compares `test` with `reference`; `*_coverage` say which pixels each render covers.
#[must_use]
pub fn compare(
    test: &Rgb8Image,
    test_coverage: &[bool],
    reference: &Rgb8Image,
    reference_coverage: &[bool],
) -> Comparison {
    assert_eq!(
        (test.width, test.height),
        (reference.width, reference.height),
        "images differ in size"
    );
    let both: Vec<bool> = test_coverage
        .iter()
        .zip(reference_coverage)
        .map(|(a, b)| *a && *b)
        .collect();
    let interior = interior_mask(&both, test.width, test.height);
    let (mut interior_sq, mut interior_max, mut interior_n) = (0.0f64, 0u8, 0usize);
    let (mut edge_sq, mut edge_max, mut edge_n) = (0.0f64, 0u8, 0usize);
    let mut mismatch = 0usize;
    for i in 0..both.len() {
        if test_coverage[i] != reference_coverage[i] {
            mismatch += 1;
            continue;
        }
        if !both[i] {
            continue;
        }
        let (sq, max) = pixel_error(
            &test.pixels[3 * i..3 * i + 3],
            &reference.pixels[3 * i..3 * i + 3],
        );
        if interior[i] {
            interior_sq += sq;
            interior_max = interior_max.max(max);
            interior_n += 1;
        } else {
            edge_sq += sq;
            edge_max = edge_max.max(max);
            edge_n += 1;
        }
    }
    Comparison {
        interior: ErrorStats::from_sums(interior_n, interior_sq, interior_max),
        silhouette: ErrorStats::from_sums(edge_n, edge_sq, edge_max),
        coverage_mismatch: mismatch,
    }
}

/// Error over the pixels where `mask` is set.
#[must_use]
pub fn masked_error(a: &Rgb8Image, b: &Rgb8Image, mask: &[bool]) -> ErrorStats {
    let (mut sq, mut max, mut n) = (0.0f64, 0u8, 0usize);
    for (i, _) in mask.iter().enumerate().filter(|(_, m)| **m) {
        let (s, m) = pixel_error(&a.pixels[3 * i..3 * i + 3], &b.pixels[3 * i..3 * i + 3]);
        sq += s;
        max = max.max(m);
        n += 1;
    }
    ErrorStats::from_sums(n, sq, max)
}

/// The fraction of masked pixels whose every channel is within `tolerance` codes.
#[must_use]
pub fn fraction_within(a: &Rgb8Image, b: &Rgb8Image, mask: &[bool], tolerance: u8) -> f64 {
    let (mut ok, mut n) = (0usize, 0usize);
    for (i, _) in mask.iter().enumerate().filter(|(_, m)| **m) {
        n += 1;
        if pixel_error(&a.pixels[3 * i..3 * i + 3], &b.pixels[3 * i..3 * i + 3]).1 <= tolerance {
            ok += 1;
        }
    }
    if n == 0 { 1.0 } else { ok as f64 / n as f64 }
}

fn pixel_error(a: &[u8], b: &[u8]) -> (f64, u8) {
    let mut sq = 0.0;
    let mut max = 0u8;
    for k in 0..3 {
        let d = a[k].abs_diff(b[k]);
        sq += f64::from(d) * f64::from(d);
        max = max.max(d);
    }
    (sq, max)
}

/// The lecture's perspective-distortion prediction for a mesh seen by a camera: over every
/// triangle edge, the depth ratio r of its ends and the worst affine interpolation error
/// `(sqrt(r) - 1) / (sqrt(r) + 1)` times the range of `attribute` along the edge. Returns
/// the largest depth ratio and the largest predicted error.
#[must_use]
pub fn affine_error_prediction(
    mesh: &crate::mesh::RenderMesh,
    camera: &crate::camera::Camera,
    attribute: impl Fn(usize) -> f32,
) -> (f32, f32) {
    let view_from_world = camera.view_from_world();
    let depth = |i: usize| -(view_from_world * mesh.positions[i].extend(1.0)).z;
    let (mut worst_ratio, mut predicted) = (1.0f32, 0.0f32);
    for t in &mesh.triangles {
        for k in 0..3 {
            let (a, b) = (t[k] as usize, t[(k + 1) % 3] as usize);
            let (za, zb) = (depth(a), depth(b));
            if !(za > 0.0 && zb > 0.0) {
                continue;
            }
            let r = za.max(zb) / za.min(zb);
            worst_ratio = worst_ratio.max(r);
            let bound = (r.sqrt() - 1.0) / (r.sqrt() + 1.0);
            predicted = predicted.max(bound * (attribute(a) - attribute(b)).abs());
        }
    }
    (worst_ratio, predicted)
}

/// The largest difference in the red channel of linear light between two framebuffers,
/// over the pixels both cover: the measured side of [`affine_error_prediction`] for the
/// grey floor lesson.
#[must_use]
pub fn max_red_difference(a: &crate::raster::Framebuffer, b: &crate::raster::Framebuffer) -> f32 {
    a.color
        .iter()
        .zip(&b.color)
        .zip(a.triangle.iter().zip(&b.triangle))
        .filter(|(_, (ta, tb))| {
            **ta != crate::raster::NO_TRIANGLE && **tb != crate::raster::NO_TRIANGLE
        })
        .map(|((ca, cb), _)| (ca.x - cb.x).abs())
        .fold(0.0f32, f32::max)
}

/// Mean FLIP error (LDR-FLIP, sRGB inputs) at nv-flip's default 67 pixels per degree.
#[must_use]
pub fn flip_mean(test: &Rgb8Image, reference: &Rgb8Image) -> f32 {
    if test.width == 0 || test.height == 0 {
        return 0.0;
    }
    let reference_image =
        nv_flip::FlipImageRgb8::with_data(reference.width, reference.height, &reference.pixels);
    let test_image = nv_flip::FlipImageRgb8::with_data(test.width, test.height, &test.pixels);
    let error = nv_flip::flip(
        reference_image,
        test_image,
        nv_flip::DEFAULT_PIXELS_PER_DEGREE,
    );
    nv_flip::FlipPool::from_image(&error).mean()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn identical_images_have_no_error() {
        let a = Rgb8Image::new(8, 8, [100, 150, 200]);
        let cover = vec![true; 64];
        let c = compare(&a, &cover, &a, &cover);
        assert_eq!(c.interior.rmse, 0.0);
        assert!(c.interior.psnr_db.is_infinite());
        assert_eq!(c.interior.pixels, 36, "the 6x6 pixels away from the border");
        assert_eq!(c.silhouette.pixels, 28);
        assert!(flip_mean(&a, &a) < 1e-6);
    }

    #[test]
    fn known_error_and_coverage() {
        let a = Rgb8Image::new(8, 8, [100, 100, 100]);
        let mut b = Rgb8Image::new(8, 8, [104, 100, 97]);
        b.set(0, 0, [0, 0, 0]);
        let mut cover_b = vec![true; 64];
        cover_b[63] = false;
        let c = compare(&b, &cover_b, &a, &[true; 64]);
        assert_eq!(c.coverage_mismatch, 1);
        // Interior: every pixel off by (4, 0, 3): rmse = sqrt(25 / 3).
        assert!((c.interior.rmse - (25.0f64 / 3.0).sqrt()).abs() < 1e-9);
        assert_eq!(c.interior.max_err, 4);
        assert_eq!(c.silhouette.max_err, 100);
        assert!(flip_mean(&b, &a) > 0.0);
        assert_eq!(fraction_within(&a, &b, &[true; 64], 4), 63.0 / 64.0);
    }
}
