//! The derivative view: the magnitude of the gradient of the displayed intensity, in false
//! colour. Where the slope of the shading changes abruptly (Gouraud's polygon edges, the
//! cause of Mach bands), the colour changes abruptly too.
//!
//! The intensity is the luma of the encoded colour before it is quantized to 8 bits (so
//! that the view shows the shading, not the quantization steps); the gradient is taken by
//! central differences where a pixel and its four neighbours are all covered. The colour
//! scale is the 98th percentile of the positive gradients, rounded up to the upper edge of
//! its bin in a logarithmic histogram ([`BINS_PER_OCTAVE`] bins per octave): that is what a
//! GPU finds with one histogram pass, and the CPU computes the same. WGSL twin:
//! `shaders/derivative.wgsl` (run by shading-gpu's `derivative` module).

use glam::Vec3;

use crate::color::{Gamma, encode};
use crate::heat::heat_color;
use crate::image::Rgb8Image;
use crate::raster::{Framebuffer, NO_TRIANGLE};

/// The view's background (display values).
pub const DERIVATIVE_BACKGROUND: [u8; 3] = [10, 10, 14];

/// Bins per octave of the gradient histogram: the scale is at most 2^(1/64) - 1 = 1.1%
/// above the exact percentile.
pub const BINS_PER_OCTAVE: u32 = 64;

/// The histogram's lowest bin starts at 2^LOWEST_OCTAVE (smaller gradients fall into it).
pub const LOWEST_OCTAVE: i32 = -24;

/// Octaves 2^-24 to 2^4 (a gradient of luma in [0, 1] is at most about 0.71 per pixel).
pub const HISTOGRAM_BINS: u32 = 28 * BINS_PER_OCTAVE;

/// The percentile of the positive gradients the ramp's white stands for.
pub const SCALE_PERCENTILE: u32 = 98;

/// The smallest scale: one 8-bit code per 40 pixels, below what a display shows. An image
/// of (nearly) constant intensity has gradients of float rounding noise only, which must
/// stay dark, not fill the ramp.
pub const MIN_SCALE: f32 = 1e-4;

/// The displayed intensity of an encoded colour (Rec. 709 luma weights).
#[must_use]
pub fn displayed_luma(encoded: Vec3) -> f32 {
    0.2126 * encoded.x + 0.7152 * encoded.y + 0.0722 * encoded.z
}

/// The histogram bin of a positive gradient.
#[must_use]
pub fn gradient_bin(gradient: f32) -> u32 {
    let octaves = gradient.log2() - LOWEST_OCTAVE as f32;
    let bin = (octaves * BINS_PER_OCTAVE as f32).floor();
    // NaN and values below the lowest bin go to bin 0.
    if bin >= 0.0 {
        (bin as u32).min(HISTOGRAM_BINS - 1)
    } else {
        0
    }
}

/// The upper edge of bin `bin`: the scale a percentile in that bin rounds up to.
#[must_use]
pub fn bin_upper_edge(bin: u32) -> f32 {
    (LOWEST_OCTAVE as f32 + (bin + 1) as f32 / BINS_PER_OCTAVE as f32).exp2()
}

/// The colour scale of a histogram of `count` positive gradients: the upper edge of the bin
/// that holds the [`SCALE_PERCENTILE`]th percentile (the gradient at sorted index
/// `count * 98 / 100`), at least [`MIN_SCALE`]; 1 when there are none.
#[must_use]
pub fn histogram_scale(histogram: &[u32], count: u32) -> f32 {
    if count == 0 {
        return 1.0;
    }
    percentile_bin_edge(histogram, count).max(MIN_SCALE)
}

fn percentile_bin_edge(histogram: &[u32], count: u32) -> f32 {
    let rank = u64::from(count) * u64::from(SCALE_PERCENTILE) / 100;
    let mut below = 0u64;
    for (bin, n) in histogram.iter().enumerate() {
        below += u64::from(*n);
        if below > rank {
            return bin_upper_edge(bin as u32);
        }
    }
    bin_upper_edge(HISTOGRAM_BINS - 1)
}

/// The derivative view of a framebuffer and its colour scale (intensity per pixel).
pub struct DerivativeView {
    /// The view's colours: the heat ramp at gradient / `scale` on covered pixels, the
    /// background elsewhere.
    pub image: Rgb8Image,
    /// The gradient that the ramp's white stands for.
    pub scale: f32,
    /// Per pixel: the gradient magnitude, 0 where it is not computed.
    pub gradients: Vec<f32>,
}

impl DerivativeView {
    /// The panel's caption.
    #[must_use]
    pub fn caption(&self) -> String {
        derivative_caption(self.scale)
    }
}

/// "|gradient| of the displayed intensity, white 0.0123/px".
#[must_use]
pub fn derivative_caption(scale: f32) -> String {
    format!("|gradient| of the displayed intensity, white {scale:.4}/px")
}

/// The derivative view of `fb` encoded with `gamma`.
#[must_use]
pub fn derivative_view(fb: &Framebuffer, gamma: Gamma) -> DerivativeView {
    let (w, h) = (fb.width as usize, fb.height as usize);
    let covered = |i: usize| fb.triangle[i] != NO_TRIANGLE;
    let luma = |i: usize| {
        let c = fb.color[i];
        displayed_luma(Vec3::new(
            encode(c.x, gamma),
            encode(c.y, gamma),
            encode(c.z, gamma),
        ))
    };
    let mut gradients = vec![0.0f32; w * h];
    let mut histogram = vec![0u32; HISTOGRAM_BINS as usize];
    let mut count = 0u32;
    for y in 1..h.saturating_sub(1) {
        for x in 1..w.saturating_sub(1) {
            let i = y * w + x;
            if ![i, i - 1, i + 1, i - w, i + w].into_iter().all(covered) {
                continue;
            }
            let gx = 0.5 * (luma(i + 1) - luma(i - 1));
            let gy = 0.5 * (luma(i + w) - luma(i - w));
            let g = (gx * gx + gy * gy).sqrt();
            gradients[i] = g;
            if g > 0.0 {
                histogram[gradient_bin(g) as usize] += 1;
                count += 1;
            }
        }
    }
    let scale = histogram_scale(&histogram, count);
    DerivativeView {
        image: derivative_image(&gradients, &fb.coverage_mask(), fb.width, fb.height, scale),
        scale,
        gradients,
    }
}

/// The view's colours: the ramp at gradient / scale where `covered`, else the background.
#[must_use]
pub fn derivative_image(
    gradients: &[f32],
    covered: &[bool],
    width: u32,
    height: u32,
    scale: f32,
) -> Rgb8Image {
    let pixels = gradients
        .iter()
        .zip(covered)
        .flat_map(|(g, covered)| {
            if *covered {
                heat_color(g / scale)
            } else {
                DERIVATIVE_BACKGROUND
            }
        })
        .collect();
    Rgb8Image {
        width,
        height,
        pixels,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bins_are_logarithmic_and_edges_bound_their_values() {
        // Each value lies below its bin's upper edge and at or above the previous edge.
        for g in [1e-9f32, 1e-6, 0.001, 0.0123, 0.25, 0.5, 0.7, 3.0] {
            let bin = gradient_bin(g);
            assert!(g < bin_upper_edge(bin) || bin == 0, "{g} in bin {bin}");
            if bin > 0 && g > bin_upper_edge(0) {
                assert!(g >= bin_upper_edge(bin - 1) * 0.9999, "{g} in bin {bin}");
            }
        }
        assert_eq!(gradient_bin(f32::NAN), 0);
        assert_eq!(gradient_bin(1e30), HISTOGRAM_BINS - 1);
        // One octave is BINS_PER_OCTAVE bins.
        assert_eq!(gradient_bin(0.5) - gradient_bin(0.25), BINS_PER_OCTAVE);
    }

    #[test]
    fn the_scale_is_the_98th_percentile_rounded_up_to_its_bin_edge() {
        // 1000 gradients 0.001, 0.002, ..., 1.0: the exact 98th percentile (sorted index
        // 980) is 0.981.
        let gradients: Vec<f32> = (1..=1000).map(|k| k as f32 / 1000.0).collect();
        let mut histogram = vec![0u32; HISTOGRAM_BINS as usize];
        for g in &gradients {
            histogram[gradient_bin(*g) as usize] += 1;
        }
        let scale = histogram_scale(&histogram, 1000);
        assert!(
            (0.981..0.981 * 1.011).contains(&scale),
            "scale {scale} is not within one bin above 0.981"
        );
        assert_eq!(histogram_scale(&histogram, 0), 1.0);
    }

    #[test]
    fn a_linear_ramp_has_a_constant_gradient_and_edges_stay_dark() {
        // Intensity rising by 0.01 per pixel to the right, gamma none: |gradient| = 0.01
        // everywhere it is computed, which is then the scale, so those pixels are white.
        let (w, h) = (20u32, 10u32);
        let mut fb = Framebuffer::new(w, h);
        for y in 0..h {
            for x in 0..w {
                let i = (y * w + x) as usize;
                fb.color[i] = Vec3::splat(0.1 + 0.01 * x as f32);
                fb.triangle[i] = 0;
            }
        }
        let view = derivative_view(&fb, Gamma::None);
        let inner = (5 * w + 7) as usize;
        assert!((view.gradients[inner] - 0.01).abs() < 1e-5);
        assert!(view.scale >= 0.01 && view.scale < 0.01 * 1.011);
        assert_eq!(
            view.image.get(7, 5),
            heat_color(view.gradients[inner] / view.scale)
        );
        // The border row has no central difference: gradient 0, the ramp's black.
        assert_eq!(view.gradients[3], 0.0);
        assert_eq!(view.image.get(3, 0), heat_color(0.0));
    }
}
