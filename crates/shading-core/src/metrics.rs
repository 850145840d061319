//! Error metrics between a render and a reference image, in 8-bit codes of the encoded
//! image (what the user sees), kept apart over interior pixels and silhouette pixels, with
//! coverage mismatch counted on its own; plus FLIP (Andersson et al. 2020) through nv-flip.

use crate::image::Rgb8Image;

/// RMSE, max error and PSNR over one set of pixels, per channel, in 8-bit codes.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ErrorStats {
    /// How many pixels the figures are over.
    pub pixels: usize,
    /// Root mean square of the channel differences, in codes.
    pub rmse: f64,
    /// The largest channel difference, in codes.
    pub max_err: u8,
    /// `20 log10(255 / rmse)`; infinite when the images are equal.
    pub psnr_db: f64,
}

impl ErrorStats {
    /// The figures of `pixels` pixels whose squared channel differences sum to `sum_sq`.
    #[must_use]
    pub fn from_sums(pixels: usize, sum_sq: f64, max_err: u8) -> Self {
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

/// Pixels of `coverage` more than `distance_px` pixels (chessboard distance) from every
/// uncovered pixel and from the image border: the interior far from the silhouette, where
/// the shading's own convergence can be measured without the silhouette's grazing-view
/// error. Two passes of a chessboard distance transform, O(pixels).
#[must_use]
pub fn far_from_silhouette(
    coverage: &[bool],
    width: u32,
    height: u32,
    distance_px: u32,
) -> Vec<bool> {
    let (w, h) = (width as usize, height as usize);
    let mut d = vec![0u32; w * h];
    let get = |d: &[u32], x: isize, y: isize| -> u32 {
        if x < 0 || y < 0 || x >= w as isize || y >= h as isize {
            0
        } else {
            d[y as usize * w + x as usize]
        }
    };
    for y in 0..h {
        for x in 0..w {
            if coverage[y * w + x] {
                let (xi, yi) = (x as isize, y as isize);
                let m = get(&d, xi - 1, yi)
                    .min(get(&d, xi - 1, yi - 1))
                    .min(get(&d, xi, yi - 1))
                    .min(get(&d, xi + 1, yi - 1));
                d[y * w + x] = m + 1;
            }
        }
    }
    for y in (0..h).rev() {
        for x in (0..w).rev() {
            if d[y * w + x] > 0 {
                let (xi, yi) = (x as isize, y as isize);
                let m = get(&d, xi + 1, yi)
                    .min(get(&d, xi + 1, yi + 1))
                    .min(get(&d, xi, yi + 1))
                    .min(get(&d, xi - 1, yi + 1));
                d[y * w + x] = d[y * w + x].min(m + 1);
            }
        }
    }
    d.iter().map(|v| *v > distance_px).collect()
}

/// RMSE in linear light, scaled to 0..255 and per channel, between two float framebuffers
/// over `mask`: the error before 8-bit quantization, whose floor of about 0.29 codes would
/// otherwise flatten the convergence of the finest meshes. `None` when the mask is empty.
#[must_use]
pub fn linear_rmse(
    test: &crate::raster::Framebuffer,
    reference: &crate::raster::Framebuffer,
    mask: &[bool],
) -> Option<f64> {
    let (mut sum, mut n) = (0.0f64, 0usize);
    for (i, _) in mask.iter().enumerate().filter(|(_, m)| **m) {
        let d = (test.color[i] - reference.color[i]) * 255.0;
        sum += f64::from(d.length_squared());
        n += 3;
    }
    (n > 0).then(|| (sum / n as f64).sqrt())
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
/// Native builds only (nv-flip is C++).
#[cfg(not(target_arch = "wasm32"))]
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
    fn far_from_silhouette_keeps_the_pixels_at_least_that_far_inside() {
        // A 20x20 covered square at (5, 5) in a 30x30 image: chessboard distance to the
        // nearest uncovered pixel is min(x - 4, 25 - x, y - 4, 25 - y).
        let (w, h) = (30u32, 30u32);
        let coverage: Vec<bool> = (0..w * h)
            .map(|i| (5..25).contains(&(i % w)) && (5..25).contains(&(i / w)))
            .collect();
        for distance in [0u32, 1, 3, 9, 10] {
            let mask = far_from_silhouette(&coverage, w, h, distance);
            for i in 0..(w * h) as usize {
                let (x, y) = (i as i64 % 30, i as i64 / 30);
                let expected =
                    coverage[i] && (x - 4).min(25 - x).min(y - 4).min(25 - y) > i64::from(distance);
                assert_eq!(mask[i], expected, "distance {distance}, pixel ({x}, {y})");
            }
        }
        // The image border counts as uncovered.
        let full = vec![true; 9];
        assert_eq!(
            far_from_silhouette(&full, 3, 3, 1)
                .iter()
                .filter(|m| **m)
                .count(),
            1
        );
    }

    #[test]
    fn linear_rmse_is_the_per_channel_error_in_codes() {
        let mut a = crate::raster::Framebuffer::new(2, 1);
        let b = crate::raster::Framebuffer::new(2, 1);
        a.color[0] = glam::Vec3::new(0.1, 0.0, 0.0);
        let rmse = linear_rmse(&a, &b, &[true, true]).unwrap();
        // One channel of six is off by 25.5 codes.
        assert!(
            (rmse - (25.5f64 * 25.5 / 6.0).sqrt()).abs() < 1e-4,
            "{rmse}"
        );
        assert_eq!(linear_rmse(&a, &b, &[false, false]), None);
    }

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
