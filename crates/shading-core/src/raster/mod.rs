//! The CPU reference rasterizer, shaped like a small GPU pipeline: a vertex stage that
//! produces a clip-space position and varyings, clipping against the near plane in
//! homogeneous space, half-space edge functions with the top-left fill rule, a depth
//! buffer found for the whole frame before any shading ([`visibility`]: a visibility
//! buffer, which panels of one geometry share), and a fragment stage run once per visible
//! pixel, writing a framebuffer or directly the 8-bit image ([`target`]). The shaders in
//! [`shaders`] use the same names and formulas as `shaders/*.wgsl`, so the two can be read
//! side by side.
//!
//! [`scanline`] is the lecture's textbook polygon scanline interpolation, kept apart: it
//! exists to teach orientation dependence, not to render scenes.

pub mod clip;
mod edge_lanes;
pub mod framebuffer;
pub mod pipeline;
pub mod rasterize;
mod row_spans;
pub mod run_colors;
mod run_rgb8;
pub mod run_weights;
pub mod scanline;
pub mod setup;
pub mod shaders;
pub mod target;
pub mod visibility;

pub use framebuffer::{Framebuffer, NO_TRIANGLE};
pub use pipeline::{Pipeline, Varying};
pub use rasterize::{rasterize, rasterize_shared};
pub use run_colors::RunColors;
pub use run_weights::RunWeights;
pub use shaders::{FlatShader, FrameUniforms, GouraudShader, PhongShader};
pub use target::Target;
pub use visibility::Visibility;

use crate::mesh::RenderMesh;
use crate::shading::{ShadingMode, ShadingOptions};

/// Renders `mesh` with the CPU rasterizer into a new framebuffer of the given size.
/// `ShadingMode::Reference` is not rasterized (see [`crate::reference`]) and gives an
/// empty framebuffer.
#[must_use]
pub fn render(
    mesh: &RenderMesh,
    uniforms: &FrameUniforms<'_>,
    options: &ShadingOptions,
    width: u32,
    height: u32,
) -> Framebuffer {
    let mut framebuffer = Framebuffer::new(width, height);
    render_into(&mut framebuffer, mesh, uniforms, options);
    framebuffer
}

/// Renders into an existing framebuffer (every pixel is overwritten).
pub fn render_into(
    framebuffer: &mut Framebuffer,
    mesh: &RenderMesh,
    uniforms: &FrameUniforms<'_>,
    options: &ShadingOptions,
) {
    render_shared(framebuffer, mesh, uniforms, options, &mut None);
}

/// [`render_into`], shading from `visibility` when it is of the same geometry (see
/// [`rasterize_shared`]): the flat, Gouraud and Phong panels of one view rasterize their
/// coverage once.
pub fn render_shared(
    framebuffer: &mut Framebuffer,
    mesh: &RenderMesh,
    uniforms: &FrameUniforms<'_>,
    options: &ShadingOptions,
    visibility: &mut Option<Visibility>,
) {
    render_to(
        Target::Framebuffer(framebuffer),
        mesh,
        uniforms,
        options,
        visibility,
    );
}

/// Renders `mesh` into `target` with the shader of `options.mode`, sharing `visibility`
/// as [`render_shared`] does. `ShadingMode::Reference` is not rasterized and leaves the
/// target as it is.
pub fn render_to(
    target: Target<'_>,
    mesh: &RenderMesh,
    uniforms: &FrameUniforms<'_>,
    options: &ShadingOptions,
    visibility: &mut Option<Visibility>,
) {
    match options.mode {
        ShadingMode::Flat => rasterize_shared(
            target,
            mesh,
            &FlatShader::new(mesh, uniforms),
            options,
            visibility,
        ),
        ShadingMode::Gouraud => rasterize_shared(
            target,
            mesh,
            &GouraudShader::new(mesh, uniforms),
            options,
            visibility,
        ),
        ShadingMode::Phong => rasterize_shared(
            target,
            mesh,
            &PhongShader::new(mesh, uniforms, options.renormalize),
            options,
            visibility,
        ),
        ShadingMode::Reference => {}
    }
}
