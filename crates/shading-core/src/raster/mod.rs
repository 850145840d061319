//! The CPU reference rasterizer, shaped like a small GPU pipeline: a vertex stage that
//! produces a clip-space position and varyings, clipping against the near plane in
//! homogeneous space, half-space edge functions with the top-left fill rule, a depth
//! buffer, and a fragment stage. The shaders in [`shaders`] use the same names and formulas
//! as `shaders/*.wgsl`, so the two can be read side by side.
//!
//! [`scanline`] is the lecture's textbook polygon scanline interpolation, kept apart: it
//! exists to teach orientation dependence, not to render scenes.

pub mod framebuffer;
pub mod pipeline;
pub mod scanline;
pub mod shaders;

pub use framebuffer::{Framebuffer, NO_TRIANGLE};
pub use pipeline::{Pipeline, Varying, rasterize};
pub use shaders::{FlatShader, FrameUniforms, GouraudShader, PhongShader};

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

/// Renders into an existing (cleared) framebuffer.
pub fn render_into(
    framebuffer: &mut Framebuffer,
    mesh: &RenderMesh,
    uniforms: &FrameUniforms<'_>,
    options: &ShadingOptions,
) {
    match options.mode {
        ShadingMode::Flat => {
            rasterize(framebuffer, mesh, &FlatShader::new(mesh, uniforms), options)
        }
        ShadingMode::Gouraud => rasterize(
            framebuffer,
            mesh,
            &GouraudShader::new(mesh, uniforms),
            options,
        ),
        ShadingMode::Phong => {
            rasterize(
                framebuffer,
                mesh,
                &PhongShader::new(mesh, uniforms, options.renormalize),
                options,
            );
        }
        ShadingMode::Reference => {}
    }
}
