//! Loading the WGSL: each mode's file is joined after the shared lighting, colour and
//! interpolation code (WGSL has no include), and `AFFINE` is replaced by `true` or `false`.

use shading_core::shading::{Interpolation, ShadingMode};

pub const LIGHTING_WGSL: &str = include_str!("../../../shaders/lighting.wgsl");
pub const COLOR_WGSL: &str = include_str!("../../../shaders/color.wgsl");
pub const INTERPOLATION_WGSL: &str = include_str!("../../../shaders/interpolation.wgsl");
pub const FLAT_WGSL: &str = include_str!("../../../shaders/flat.wgsl");
pub const GOURAUD_WGSL: &str = include_str!("../../../shaders/gouraud.wgsl");
pub const PHONG_WGSL: &str = include_str!("../../../shaders/phong.wgsl");
pub const REFERENCE_WGSL: &str = include_str!("../../../shaders/reference.wgsl");
pub const SURFACE_WGSL: &str = include_str!("../../../shaders/surface.wgsl");
pub const HEAT_WGSL: &str = include_str!("../../../shaders/heat.wgsl");
pub const DIVERGING_WGSL: &str = include_str!("../../../shaders/diverging.wgsl");
pub const NORMAL_ERROR_WGSL: &str = include_str!("../../../shaders/normal_error.wgsl");
pub const DERIVATIVE_WGSL: &str = include_str!("../../../shaders/derivative.wgsl");
pub const ERROR_MAP_WGSL: &str = include_str!("../../../shaders/error_map.wgsl");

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
