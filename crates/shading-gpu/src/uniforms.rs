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

/// One light, as `shaders/lighting.wgsl`'s `Light` reads it.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct LightUniform {
    /// The light's position in world space (point lights).
    pub position: [f32; 3],
    /// 0: a point light (`LIGHT_POINT`), 1: a directional light (`LIGHT_DIRECTIONAL`).
    pub kind: u32,
    /// The direction the light travels, in world space (directional lights).
    pub direction: [f32; 3],
    /// Padding after `direction` (a WGSL `vec3<f32>` is 16-byte aligned).
    pub _pad0: f32,
    /// I_D, the light's diffuse intensity in linear RGB.
    pub diffuse: [f32; 3],
    /// Padding after `diffuse`.
    pub _pad1: f32,
    /// I_S, the light's specular intensity in linear RGB.
    pub specular: [f32; 3],
    /// Padding after `specular`.
    pub _pad2: f32,
}

/// The material, as `shaders/lighting.wgsl`'s `Material` reads it.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct MaterialUniform {
    /// I_E, the light the surface emits, in linear RGB.
    pub emissive: [f32; 3],
    /// h, the specular exponent.
    pub shininess: f32,
    /// k_A, the ambient reflection coefficient per RGB channel.
    pub ambient: [f32; 3],
    /// Padding after `ambient` (a WGSL `vec3<f32>` is 16-byte aligned).
    pub _pad0: f32,
    /// k_D, the diffuse reflection coefficient per RGB channel.
    pub diffuse: [f32; 3],
    /// Padding after `diffuse`.
    pub _pad1: f32,
    /// k_S, the specular reflection coefficient per RGB channel.
    pub specular: [f32; 3],
    /// Padding after `specular`.
    pub _pad2: f32,
}

/// One panel's frame, as `shaders/lighting.wgsl`'s `FrameUniforms` (group 0, binding 0) and
/// the shader lab's uniform block read it.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct FrameUniforms {
    /// The camera's view-projection: world space to clip space, column-major.
    pub clip_from_world: [[f32; 4]; 4],
    /// The camera's eye position in world space.
    pub eye_in_world: [f32; 3],
    /// How many of `lights` are used (at most [`MAX_LIGHTS`]).
    pub light_count: u32,
    /// I_A, the global ambient light in linear RGB.
    pub ambient_light: [f32; 3],
    /// 0: the Phong specular term (`MODEL_PHONG`), 1: Blinn-Phong's (`MODEL_BLINN_PHONG`).
    pub model: u32,
    /// The material the mesh is shaded with.
    pub material: MaterialUniform,
    /// The lights that are not dark, in the scene's order; the first `light_count` are
    /// used.
    pub lights: [LightUniform; MAX_LIGHTS],
    /// 1: Phong renormalizes the interpolated normal per fragment, 0: it uses the normal as
    /// interpolated.
    pub renormalize: u32,
    /// 1: the shaders encode the colour with the sRGB transfer function, 0: they write
    /// linear values.
    pub gamma_srgb: u32,
    /// `TermMask::bits`.
    pub terms: u32,
    /// 1: a light adds specular only where n.l > 0; 0: also where it is behind the surface
    /// (the deliberate mistake).
    pub gate_specular: u32,
    /// The inverse of `clip_from_world`: the reference pass turns pixels into rays with it.
    pub world_from_clip: [[f32; 4]; 4],
    /// The camera's unit viewing direction, and its near and far distances.
    pub forward_in_world: [f32; 3],
    /// The camera's near distance, in world units.
    pub near: f32,
    /// The camera's far distance, in world units.
    pub far: f32,
    /// 1: affine (screen-space linear) interpolation. The built-in WGSL fixes it when the
    /// module is loaded (`AFFINE`); the shader lab's GLSL reads it here.
    pub affine: u32,
    /// Padding that keeps `world_from_object` 16-byte aligned.
    pub _pad1: f32,
    /// Padding that keeps `world_from_object` 16-byte aligned.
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
    /// The surface's centre in world space.
    pub center: [f32; 3],
    /// `SURFACE_SPHERE` (0) or `SURFACE_TORUS` (1).
    pub kind: u32,
    /// The sphere's radius, or the torus's major radius.
    pub radius: f32,
    /// The torus's tube radius (0 for a sphere).
    pub minor_radius: f32,
    /// Padding to the struct's 16-byte alignment.
    pub _pad0: f32,
    /// Padding to the struct's 16-byte alignment.
    pub _pad1: f32,
}

impl SurfaceUniforms {
    /// The uniforms of `surface`: kind 0 for a sphere, 1 for a torus (around the y axis).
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
