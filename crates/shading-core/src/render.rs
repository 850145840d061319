//! From a scene to pixels on the CPU: build the mesh and its shading normals once, then
//! render any shading mode (rasterized, or the analytic reference) at any size.

use crate::image::Rgb8Image;
use crate::mesh::{Mesh, RenderMesh};
use crate::normals::build_render_mesh;
use crate::raster::{self, FrameUniforms, Framebuffer};
use crate::reference::{ReferenceError, render_reference};
use crate::scene::{MeshSpec, NormalMatrix, Scene, SceneError};
use crate::shading::{ShadingMode, ShadingOptions};
use crate::warning::MeshWarning;

/// A scene's mesh, built and given its shading normals: rebuilt only when the mesh, the
/// weighting or the crease angle changes.
#[derive(Clone, Debug)]
pub struct PreparedMesh {
    pub mesh: Mesh,
    pub render_mesh: RenderMesh,
    pub warnings: Vec<MeshWarning>,
}

impl PreparedMesh {
    pub fn new(scene: &Scene) -> Result<Self, SceneError> {
        let (mesh, mut warnings) = scene.mesh.build(&scene.base_dir())?;
        Ok(Self::from_mesh(mesh, &mut warnings, scene))
    }

    /// Computes the shading normals of an already built mesh under the scene's settings.
    #[must_use]
    pub fn from_mesh(mesh: Mesh, warnings: &mut Vec<MeshWarning>, scene: &Scene) -> Self {
        let (render_mesh, normal_warnings) = build_render_mesh_for(&mesh, &scene.mesh);
        warnings.extend(normal_warnings);
        Self {
            mesh,
            render_mesh,
            warnings: std::mem::take(warnings),
        }
    }
}

/// The render mesh of `mesh` under a scene's `[mesh]` settings: shading normals by the
/// weighting and crease angle, then the scale with its normal matrix.
#[must_use]
pub fn build_render_mesh_for(mesh: &Mesh, spec: &MeshSpec) -> (RenderMesh, Vec<MeshWarning>) {
    let (mut render_mesh, warnings) =
        build_render_mesh(mesh, spec.weighting(), spec.crease_angle_deg);
    render_mesh.apply_scale(
        spec.scale,
        spec.normal_matrix == NormalMatrix::InverseTranspose,
    );
    (render_mesh, warnings)
}

/// Renders one panel with the CPU: a rasterized mode, or the ray-cast reference.
pub fn render_cpu(
    scene: &Scene,
    prepared: &PreparedMesh,
    options: &ShadingOptions,
    width: u32,
    height: u32,
) -> Result<Framebuffer, ReferenceError> {
    let lighting = scene.lighting();
    let aspect = width as f32 / height.max(1) as f32;
    match options.mode {
        ShadingMode::Reference => {
            let surface = prepared.render_mesh.analytic.ok_or_else(|| {
                ReferenceError::NoAnalyticSurface(scene.mesh.kind.name().to_string())
            })?;
            Ok(render_reference(
                &surface,
                &scene.camera,
                &scene.material,
                &lighting,
                width,
                height,
            ))
        }
        _ => {
            let uniforms = FrameUniforms::new(&scene.camera, aspect, &scene.material, &lighting);
            Ok(raster::render(
                &prepared.render_mesh,
                &uniforms,
                options,
                width,
                height,
            ))
        }
    }
}

/// [`render_cpu`], encoded with the scene's gamma over its background.
pub fn render_cpu_rgb8(
    scene: &Scene,
    prepared: &PreparedMesh,
    options: &ShadingOptions,
    width: u32,
    height: u32,
) -> Result<Rgb8Image, ReferenceError> {
    Ok(render_cpu(scene, prepared, options, width, height)?
        .to_rgb8(scene.lighting.gamma, scene.image.background))
}
