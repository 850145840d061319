//! What one frame draws besides the mesh: the camera, material, lights, gamma, background
//! and object scale, and the uniforms they give a panel (the one place offscreen frames and
//! the viewer's panels get them).

use shading_core::camera::Camera;
use shading_core::color::Gamma;
use shading_core::glam::Vec3;
use shading_core::illumination::{Lighting, Material};
use shading_core::shading::{Interpolation, ShadingOptions};

use crate::uniforms::FrameUniforms;

/// What one offscreen frame needs besides the mesh.
#[derive(Clone, Copy, Debug)]
pub struct FrameDescription<'a> {
    /// The camera the frame is seen through.
    pub camera: &'a Camera,
    /// The material the mesh is shaded with.
    pub material: &'a Material,
    /// The illumination model, the global ambient light and the lights.
    pub lighting: &'a Lighting,
    /// How the shaded linear colour is encoded for display (sRGB, or written linear).
    pub gamma: Gamma,
    /// Linear RGB.
    pub background: Vec3,
    /// The scene's `[mesh] scale` (world_from_object), for the shader lab's object space.
    pub object_scale: Vec3,
}

impl<'a> FrameDescription<'a> {
    /// The frame a scene describes; `lighting` is `scene.lighting()`, owned by the caller.
    #[must_use]
    pub fn from_scene(scene: &'a shading_core::scene::Scene, lighting: &'a Lighting) -> Self {
        Self {
            camera: &scene.camera,
            material: &scene.material,
            lighting,
            gamma: scene.lighting.gamma,
            background: scene.image.background,
            object_scale: scene.mesh.scale,
        }
    }

    /// The uniforms of this frame drawn with `options` into a target of `aspect` (width
    /// over height): the one place offscreen frames and the viewer's panels get them.
    #[must_use]
    pub fn uniforms(&self, options: &ShadingOptions, aspect: f32) -> FrameUniforms {
        FrameUniforms {
            affine: u32::from(options.interpolation == Interpolation::Affine),
            world_from_object: shading_core::glam::Mat4::from_scale(self.object_scale)
                .to_cols_array_2d(),
            ..FrameUniforms::new(
                self.camera,
                aspect,
                self.material,
                self.lighting,
                options.renormalize,
                self.gamma,
            )
        }
    }
}
