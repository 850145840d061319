//! Loading the WGSL: each mode's file is joined after the shared lighting, colour and
//! interpolation code (WGSL has no include), and `AFFINE` is replaced by `true` or `false`.
//! The files are read through `crates/shading-gpu/shaders`, a link to the repository's
//! `shaders/`, so that the packaged crate carries them (`build.rs` falls back to
//! `../../shaders` where the link did not check out as one).

use shading_core::shading::{Interpolation, ShadingMode};

/// `shaders/lighting.wgsl`: the frame uniforms and the illumination equation, shared by
/// every mode.
pub const LIGHTING_WGSL: &str = shader_source!("lighting.wgsl");
/// `shaders/color.wgsl`: the clamp and the sRGB encoding of a shaded colour.
pub const COLOR_WGSL: &str = shader_source!("color.wgsl");
/// `shaders/interpolation.wgsl`: affine interpolation made exact on top of the GPU's
/// perspective-correct one.
pub const INTERPOLATION_WGSL: &str = shader_source!("interpolation.wgsl");
/// `shaders/flat.wgsl`: flat shading's vertex and fragment stages.
pub const FLAT_WGSL: &str = shader_source!("flat.wgsl");
/// `shaders/gouraud.wgsl`: Gouraud shading's vertex and fragment stages.
pub const GOURAUD_WGSL: &str = shader_source!("gouraud.wgsl");
/// `shaders/phong.wgsl`: Phong shading's vertex and fragment stages.
pub const PHONG_WGSL: &str = shader_source!("phong.wgsl");
/// `shaders/reference.wgsl`: the analytic reference, the exact surface ray-cast per pixel.
pub const REFERENCE_WGSL: &str = shader_source!("reference.wgsl");
/// `shaders/surface.wgsl`: the exact sphere or torus a mesh approximates, with its normals.
pub const SURFACE_WGSL: &str = shader_source!("surface.wgsl");
/// `shaders/heat.wgsl`: the teaching views' false-colour ramp.
pub const HEAT_WGSL: &str = shader_source!("heat.wgsl");
/// `shaders/diverging.wgsl`: the diverging colour map of signed differences.
pub const DIVERGING_WGSL: &str = shader_source!("diverging.wgsl");
/// `shaders/normal_error.wgsl`: the normal-error view's vertex and fragment stages.
pub const NORMAL_ERROR_WGSL: &str = shader_source!("normal_error.wgsl");
/// `shaders/derivative.wgsl`: the derivative view's three compute passes.
pub const DERIVATIVE_WGSL: &str = shader_source!("derivative.wgsl");
/// `shaders/error_map.wgsl`: the error heat map's compute pass.
pub const ERROR_MAP_WGSL: &str = shader_source!("error_map.wgsl");

/// What replaces `AFFINE` in the WGSL. Both settings use the default perspective-correct
/// `@interpolate`; affine divides `q * w` by `w` per fragment (see interpolation.wgsl).
#[must_use]
pub fn affine_flag(interpolation: Interpolation) -> &'static str {
    match interpolation {
        Interpolation::Perspective => "false",
        Interpolation::Affine => "true",
    }
}

/// The complete shader module source for a mode: a rasterized mode's, or the analytic
/// reference's ray-caster (which interpolates nothing, so `interpolation` does not matter).
#[must_use]
pub fn shader_source(mode: ShadingMode, interpolation: Interpolation) -> Option<String> {
    let body = match mode {
        ShadingMode::Flat => FLAT_WGSL,
        ShadingMode::Gouraud => GOURAUD_WGSL,
        ShadingMode::Phong => PHONG_WGSL,
        ShadingMode::Reference => {
            return Some(format!(
                "{LIGHTING_WGSL}\n{COLOR_WGSL}\n{SURFACE_WGSL}\n{REFERENCE_WGSL}"
            ));
        }
    };
    let body = body.replace("AFFINE", affine_flag(interpolation));
    Some(format!(
        "{LIGHTING_WGSL}\n{COLOR_WGSL}\n{INTERPOLATION_WGSL}\n{body}"
    ))
}

/// The normal-error view's module: the interpolated normal against the exact surface's.
#[must_use]
pub fn normal_error_source(interpolation: Interpolation) -> String {
    let body = NORMAL_ERROR_WGSL.replace("AFFINE", affine_flag(interpolation));
    format!("{LIGHTING_WGSL}\n{INTERPOLATION_WGSL}\n{SURFACE_WGSL}\n{HEAT_WGSL}\n{body}")
}

/// The derivative view's compute passes.
#[must_use]
pub fn derivative_source() -> String {
    format!("{HEAT_WGSL}\n{DERIVATIVE_WGSL}")
}

/// The error heat map's compute pass.
#[must_use]
pub fn error_map_source() -> String {
    format!("{DIVERGING_WGSL}\n{ERROR_MAP_WGSL}")
}
