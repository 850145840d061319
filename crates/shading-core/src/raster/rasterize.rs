//! Runs a [`Pipeline`] over a mesh: the vertex stage once per vertex, then the visibility
//! buffer's two passes, coverage and depth for the whole frame, and the fragment stage
//! once per visible pixel.

use glam::Vec4;
use rayon::prelude::*;

use super::framebuffer::Framebuffer;
use super::pipeline::Pipeline;
use super::target::Target;
use super::visibility::Visibility;
use crate::mesh::RenderMesh;
use crate::shading::ShadingOptions;

/// Runs `pipeline` over every triangle of `mesh` into `framebuffer` (which it overwrites:
/// every pixel gets the nearest fragment or is cleared). Coverage and depth come first,
/// for the whole frame ([`Visibility`]), then the fragment stage runs once per visible
/// pixel: the image is the one a depth-tested forward renderer draws, without shading
/// the fragments that a nearer one hides.
pub fn rasterize<P: Pipeline>(
    framebuffer: &mut Framebuffer,
    mesh: &RenderMesh,
    pipeline: &P,
    options: &ShadingOptions,
) {
    rasterize_shared(
        Target::Framebuffer(framebuffer),
        mesh,
        pipeline,
        options,
        &mut None,
    );
}

/// [`rasterize`] into `target`, reusing `visibility` when it is of the same geometry (the
/// same clip-space vertices, triangles, size and culling: panels that differ only in
/// shading), and leaving this frame's visibility there for the next panel.
pub fn rasterize_shared<P: Pipeline>(
    target: Target<'_>,
    mesh: &RenderMesh,
    pipeline: &P,
    options: &ShadingOptions,
    visibility: &mut Option<Visibility>,
) {
    let (width, height) = target.size();
    // Vertex stage, once per vertex (as a GPU with a post-transform cache would).
    let (clip, varyings): (Vec<Vec4>, Vec<P::Varying>) = (0..mesh.vertex_count() as u32)
        .into_par_iter()
        .map(|i| pipeline.vertex(i))
        .unzip();
    let cull = options.cull_back_faces;
    let visibility = match visibility {
        Some(kept) if kept.is_of(mesh, &clip, width, height, cull) => kept,
        Some(old) => {
            old.rebuild(mesh, clip, width, height, cull);
            old
        }
        None => visibility.insert(Visibility::new(mesh, clip, width, height, cull)),
    };
    visibility.shade(target, mesh, pipeline, &varyings, options.interpolation);
}
