//! The uniform buffer layout shared with `shaders/lighting.wgsl`: `#[repr(C)]` bytemuck
//! structs with explicit padding. A WGSL `vec3<f32>` is 16-byte aligned, so every `[f32; 3]`
//! here is followed by a 4-byte scalar (a real field where one fits, else padding). The
//! naga layout test in `tests/uniform_layout.rs` checks every offset against the WGSL.

use bytemuck::{Pod, Zeroable};
use shading_core::camera::Camera;
use shading_core::color::Gamma;
use shading_core::illumination::{IlluminationModel, LightKind, Lighting, Material};
use shading_core::mesh::AnalyticSurface;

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
    /// The inverse of `clip_from_world`: the reference pass turns pixels into rays with it.
    pub world_from_clip: [[f32; 4]; 4],
    /// The camera's unit viewing direction, and its near and far distances.
    pub forward_in_world: [f32; 3],
    pub near: f32,
    pub far: f32,
    /// 1: affine (screen-space linear) interpolation. The built-in WGSL fixes it when the
    /// module is loaded (`AFFINE`); the shader lab's GLSL reads it here.
    pub affine: u32,
    pub _pad1: f32,
    pub _pad2: f32,
    /// The scene's `[mesh] scale` as a matrix: object to world (the shader lab's inputs 4
    /// and 5 are in object space).
    pub world_from_object: [[f32; 4]; 4],
}

/// The exact surface the reference pass ray-casts (`shaders/reference.wgsl`), set with the
/// mesh.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct SurfaceUniforms {
    pub center: [f32; 3],
    /// `SURFACE_SPHERE` (0) or `SURFACE_TORUS` (1).
    pub kind: u32,
    /// The sphere's radius, or the torus's major radius.
    pub radius: f32,
    /// The torus's tube radius (0 for a sphere).
    pub minor_radius: f32,
    pub _pad0: f32,
    pub _pad1: f32,
}

impl SurfaceUniforms {
    #[must_use]
    pub fn new(surface: &AnalyticSurface) -> Self {
        match *surface {
            AnalyticSurface::Sphere { center, radius } => Self {
                center: center.to_array(),
                kind: 0,
                radius,
                ..Self::default()
            },
            AnalyticSurface::Torus {
                center,
                major_radius,
                minor_radius,
            } => Self {
                center: center.to_array(),
                kind: 1,
                radius: major_radius,
                minor_radius,
                ..Self::default()
            },
        }
    }
}

impl FrameUniforms {
    /// Packs one panel's frame. Lights beyond [`MAX_LIGHTS`] are dropped (the caller
    /// warns); lights with zero diffuse and specular are skipped, as they add nothing.
    #[must_use]
    pub fn new(
        camera: &Camera,
        aspect: f32,
        material: &Material,
        lighting: &Lighting,
        renormalize: bool,
        gamma: Gamma,
    ) -> Self {
        let clip_from_world = camera.clip_from_world(aspect);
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
            eye_in_world: camera.eye.to_array(),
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
            world_from_clip: clip_from_world.inverse().to_cols_array_2d(),
            forward_in_world: camera.forward().to_array(),
            near: camera.near,
            far: camera.far,
            affine: 0,
            _pad1: 0.0,
            _pad2: 0.0,
            world_from_object: glam::Mat4::IDENTITY.to_cols_array_2d(),
        }
    }
}
