//! The linear colours of a run of adjacent pixels of one triangle in a row, as
//! [`super::Pipeline::fragment_run`] shades them, or of a row's scattered pixels, as
//! [`super::Pipeline::fragment_row`] shades them: a structure of arrays (one array per
//! channel), so that eight pixels' colours leave the lanes in three stores, and the 8-bit
//! encode takes them back into lanes in three loads
//! ([`crate::lanes::encode::encode_rgb8_run`], [`crate::lanes::encode::encode_rgb8_pixels`]).

use fearless_simd::{Simd, SimdBase};
use glam::Vec3;

use crate::lanes::illumination::Vec3x8;

/// Each pixel's linear colour (not yet clamped), one array per channel.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RunColors {
    /// Red, green and blue of each pixel, in order.
    pub channels: [Vec<f32>; 3],
}

impl RunColors {
    /// The number of pixels.
    #[must_use]
    pub fn len(&self) -> usize {
        self.channels[0].len()
    }

    /// Whether there are none.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Pixel `i`'s colour.
    #[must_use]
    #[inline]
    pub fn at(&self, i: usize) -> Vec3 {
        Vec3::new(
            self.channels[0][i],
            self.channels[1][i],
            self.channels[2][i],
        )
    }

    /// Starts a new run, with no pixels.
    pub fn clear(&mut self) {
        self.channels.iter_mut().for_each(Vec::clear);
    }

    /// Appends a pixel's colour.
    #[inline]
    pub fn push(&mut self, color: Vec3) {
        for (channel, value) in self.channels.iter_mut().zip(color.to_array()) {
            channel.push(value);
        }
    }

    /// Appends the colours of the first `n` (at most 8) lanes of `colors`. All eight are
    /// copied with a length known at compile time, a few stores where a length known only
    /// at run time is a call to `memcpy` per channel (about 8% of a Gouraud frame of large
    /// triangles).
    #[inline(always)]
    pub fn push_lanes<S: Simd>(&mut self, colors: &Vec3x8<S>, n: usize) {
        let [r, g, b] = &mut self.channels;
        if n == 8 {
            r.extend_from_slice(&colors.x.as_slice()[..8]);
            g.extend_from_slice(&colors.y.as_slice()[..8]);
            b.extend_from_slice(&colors.z.as_slice()[..8]);
            return;
        }
        r.extend_from_slice(&colors.x.as_slice()[..n]);
        g.extend_from_slice(&colors.y.as_slice()[..n]);
        b.extend_from_slice(&colors.z.as_slice()[..n]);
    }

    /// Every pixel's colour, in order.
    pub fn iter(&self) -> impl Iterator<Item = Vec3> + '_ {
        (0..self.len()).map(|i| self.at(i))
    }
}
