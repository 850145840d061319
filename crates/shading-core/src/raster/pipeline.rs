//! The programmable stages: a [`Pipeline`] is a shading mode's vertex and fragment stage,
//! and [`Varying`] what the vertex stage hands to the fragment stage, blended by weights.
//! The fixed-function stages around them are [`super::clip`] (clipping in homogeneous
//! space), [`super::setup`] (the perspective divide, fixed-point edge functions and the
//! top-left rule) and [`super::visibility`] (coverage and depth, then shading);
//! [`super::rasterize()`] runs them in order.
//!
//! Conventions (WebGPU's): clip space keeps `0 <= z <= w`; NDC x and y run from -1 to 1
//! with y up; pixel (x, y) has its centre at (x + 0.5, y + 0.5) with row 0 at the top; a
//! triangle is front-facing when counter-clockwise in NDC; depth test is `less`.

use fearless_simd::{Level, Simd, f32x8};
use glam::{Vec2, Vec3, Vec4};

use super::run_colors::RunColors;
use super::run_weights::RunWeights;
use crate::lanes::illumination::Vec3x8;

/// Values carried from the vertex stage to the fragment stage, blended by weights.
pub trait Varying: Copy + Send + Sync {
    /// `a w0 + b w1 + c w2`.
    fn weighted(a: &Self, b: &Self, c: &Self, w: [f32; 3]) -> Self;

    /// `a (1 - t) + b t` (used by clipping).
    fn lerp(a: &Self, b: &Self, t: f32) -> Self {
        Self::weighted(a, b, a, [1.0 - t, t, 0.0])
    }
}

impl Varying for () {
    fn weighted(_: &Self, _: &Self, _: &Self, _: [f32; 3]) -> Self {}
}

impl Varying for Vec3 {
    #[inline]
    fn weighted(a: &Self, b: &Self, c: &Self, w: [f32; 3]) -> Self {
        *a * w[0] + *b * w[1] + *c * w[2]
    }
}

/// A shader program: the vertex and fragment stages of one shading mode.
pub trait Pipeline: Sync {
    /// What this program's vertex stage hands to its fragment stage.
    type Varying: Varying;

    /// Whether the fragment stage gives every pixel of a triangle the same colour (flat
    /// shading, whatever the pixel): the shading pass then runs it once per set-up
    /// triangle, with no interpolation, and writes each run of the triangle's pixels in a
    /// row at once.
    const ONE_COLOR_PER_TRIANGLE: bool = false;

    /// The vertex stage: clip-space position and varyings of render-mesh vertex `index`.
    fn vertex(&self, index: u32) -> (Vec4, Self::Varying);

    /// The fragment stage: linear colour of the pixel centred at `frag_coord` (pixels, as
    /// WGSL's `@builtin(position)`) of `triangle`, from interpolated varyings. The caller
    /// clamps it to [0, 1] when writing the pixel.
    fn fragment(&self, varying: &Self::Varying, triangle: u32, frag_coord: Vec2) -> Vec3;

    /// The fragment stage over the covered pixels of row `y`, left to right: one linear
    /// colour per fragment pushed onto `colors` (the caller clamps them). By default
    /// [`Pipeline::fragment`] one pixel at a time ([`fragment_row_scalar`]); a shader may
    /// shade several at once (Phong's eight lanes, [`crate::lanes`]).
    fn fragment_row(&self, fragments: &[Fragment<Self::Varying>], y: u32, colors: &mut RunColors) {
        fragment_row_scalar(self, fragments, y, colors);
    }

    /// The instruction set this shader's [`Pipeline::fragment_run`] shades eight pixels at
    /// a time with; `None` when it has no such version, and the shading pass then
    /// interpolates every pixel itself.
    fn run_lanes(&self) -> Option<Level> {
        None
    }

    /// The fragment stage over a run of adjacent pixels of `triangle` in row `y` from
    /// column `x`, `corners` its corner varyings and `weights` each pixel's varying
    /// weights: one linear colour per pixel pushed onto `colors` (the caller clamps
    /// them), a structure of arrays that the 8-bit encode reads on lanes. By default [`Pipeline::fragment`] one pixel at a time, the reference for a
    /// shader's version on lanes ([`fragment_run_scalar`]).
    fn fragment_run(
        &self,
        corners: &[Self::Varying; 3],
        triangle: u32,
        weights: &RunWeights,
        (x, y): (u32, u32),
        colors: &mut RunColors,
    ) {
        fragment_run_scalar(self, corners, triangle, weights, (x, y), colors);
    }

    /// The fragment stage of eight pixels of a run on the lanes of `simd`, the instruction
    /// set [`Pipeline::run_lanes`] gives: their linear colours (not clamped) from the
    /// corner varyings and each pixel's varying weights, what [`Pipeline::fragment_run`]
    /// gives for each group of eight of a run. `None` (the default) for a shader with no
    /// version on lanes; every shader whose `run_lanes` gives an instruction set has one.
    #[inline(always)]
    fn fragment_lanes<S: Simd>(
        &self,
        simd: S,
        corners: &[Self::Varying; 3],
        weights: [f32x8<S>; 3],
    ) -> Option<Vec3x8<S>> {
        let _ = (simd, corners, weights);
        None
    }
}

/// A covered pixel of a row, as the shading pass hands it to the fragment stage.
#[derive(Clone, Copy, Debug)]
pub struct Fragment<V> {
    /// The pixel's column.
    pub x: u32,
    /// The render-mesh triangle that covers it.
    pub triangle: u32,
    /// The interpolated varyings at its centre.
    pub varying: V,
}

/// [`Pipeline::fragment_row`] one pixel at a time: the reference every other way of
/// running the fragment stage is tested against.
pub fn fragment_row_scalar<P: Pipeline + ?Sized>(
    pipeline: &P,
    fragments: &[Fragment<P::Varying>],
    y: u32,
    colors: &mut RunColors,
) {
    for f in fragments {
        let frag_coord = Vec2::new(f.x as f32 + 0.5, y as f32 + 0.5);
        colors.push(pipeline.fragment(&f.varying, f.triangle, frag_coord));
    }
}

/// [`Pipeline::fragment_run`] one pixel at a time: each pixel's varyings blended from the
/// corners with its weights, then [`Pipeline::fragment`].
pub fn fragment_run_scalar<P: Pipeline + ?Sized>(
    pipeline: &P,
    corners: &[P::Varying; 3],
    triangle: u32,
    weights: &RunWeights,
    (x, y): (u32, u32),
    colors: &mut RunColors,
) {
    let [c0, c1, c2] = corners;
    for i in 0..weights.len() {
        let frag_coord = Vec2::new((x + i as u32) as f32 + 0.5, y as f32 + 0.5);
        let varying = P::Varying::weighted(c0, c1, c2, weights.at(i));
        colors.push(pipeline.fragment(&varying, triangle, frag_coord));
    }
}
