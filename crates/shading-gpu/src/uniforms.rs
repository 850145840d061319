//! The uniform buffer layout shared with `shaders/lighting.wgsl`: `#[repr(C)]` bytemuck
//! structs with explicit padding. A WGSL `vec3<f32>` is 16-byte aligned, so every `[f32; 3]`
//! here is followed by a 4-byte scalar (a real field where one fits, else padding). The
//! naga layout test in `tests/uniform_layout.rs` checks every offset against the WGSL.

use bytemuck::{Pod, Zeroable};
use shading_core::color::Gamma;
use shading_core::glam::Mat4;
use shading_core::illumination::{IlluminationModel, LightKind, Lighting, Material};

/// As many lights as the GPU path evaluates (`MAX_LIGHTS` in the WGSL).
pub const MAX_LIGHTS: usize = 8;

#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct LightUniform {
    pub position: [f32; 3],
    pub kind: u32,
    pub direction: [f32; 3],
    pub _pad0: f32,
    pub diffuse: [f32; 3],
    pub _pad1: f32,
    pub specular: [f32; 3],
    pub _pad2: f32,
}

#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct MaterialUniform {
    pub emissive: [f32; 3],
    pub shininess: f32,
    pub ambient: [f32; 3],
    pub _pad0: f32,
    pub diffuse: [f32; 3],
    pub _pad1: f32,
    pub specular: [f32; 3],
    pub _pad2: f32,
}

#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct FrameUniforms {
    pub clip_from_world: [[f32; 4]; 4],
    pub eye_in_world: [f32; 3],
    pub light_count: u32,
    pub ambient_light: [f32; 3],
    pub model: u32,
    pub material: MaterialUniform,
    pub lights: [LightUniform; MAX_LIGHTS],
    pub renormalize: u32,
    pub gamma_srgb: u32,
    /// `TermMask::bits`.
    pub terms: u32,
    pub gate_specular: u32,
}

impl FrameUniforms {
    /// Packs one panel's frame. Lights beyond [`MAX_LIGHTS`] are dropped (the caller
    /// warns); lights with zero diffuse and specular are skipped, as they add nothing.
    #[must_use]
    pub fn new(
        clip_from_world: Mat4,
        eye_in_world: shading_core::glam::Vec3,
        material: &Material,
        lighting: &Lighting,
        renormalize: bool,
        gamma: Gamma,
    ) -> Self {
        let mut lights = [LightUniform::default(); MAX_LIGHTS];
        let mut light_count = 0usize;
        for light in lighting
            .lights
            .iter()
            .filter(|l| !l.is_dark())
            .take(MAX_LIGHTS)
        {
            lights[light_count] = LightUniform {
                position: light.position.to_array(),
                kind: match light.kind {
                    LightKind::Point => 0,
                    LightKind::Directional => 1,
                },
                direction: light.direction.to_array(),
                diffuse: light.diffuse.to_array(),
                specular: light.specular.to_array(),
                ..LightUniform::default()
            };
            light_count += 1;
        }
        Self {
            clip_from_world: clip_from_world.to_cols_array_2d(),
            eye_in_world: eye_in_world.to_array(),
            light_count: light_count as u32,
            ambient_light: lighting.ambient.to_array(),
            model: match lighting.model {
                IlluminationModel::Phong => 0,
                IlluminationModel::BlinnPhong => 1,
            },
            material: MaterialUniform {
                emissive: material.emissive.to_array(),
                shininess: material.shininess,
                ambient: material.ambient.to_array(),
                diffuse: material.diffuse.to_array(),
                specular: material.specular.to_array(),
                ..MaterialUniform::default()
            },
            lights,
            renormalize: u32::from(renormalize),
            gamma_srgb: u32::from(gamma == Gamma::Srgb),
            terms: lighting.terms.bits(),
            gate_specular: u32::from(lighting.gate_specular),
        }
    }
}
