//! Loading the WGSL: each mode's file is joined after the shared lighting and colour code
//! (WGSL has no include), and `INTERPOLATION` is replaced by the chosen qualifier.

use shading_core::shading::{Interpolation, ShadingMode};

pub const LIGHTING_WGSL: &str = include_str!("../../../shaders/lighting.wgsl");
pub const COLOR_WGSL: &str = include_str!("../../../shaders/color.wgsl");
pub const FLAT_WGSL: &str = include_str!("../../../shaders/flat.wgsl");
pub const GOURAUD_WGSL: &str = include_str!("../../../shaders/gouraud.wgsl");
pub const PHONG_WGSL: &str = include_str!("../../../shaders/phong.wgsl");

/// The WGSL `@interpolate` sampling type for an interpolation setting.
#[must_use]
pub fn interpolation_qualifier(interpolation: Interpolation) -> &'static str {
    match interpolation {
        Interpolation::Perspective => "perspective",
        Interpolation::Affine => "linear",
    }
}

/// The complete shader module source for a rasterized mode. `Reference` has no shader
/// and returns `None`.
#[must_use]
pub fn shader_source(mode: ShadingMode, interpolation: Interpolation) -> Option<String> {
    let body = match mode {
        ShadingMode::Flat => FLAT_WGSL,
        ShadingMode::Gouraud => GOURAUD_WGSL,
        ShadingMode::Phong => PHONG_WGSL,
        ShadingMode::Reference => return None,
    };
    let body = body.replace("INTERPOLATION", interpolation_qualifier(interpolation));
    Some(format!("{LIGHTING_WGSL}\n{COLOR_WGSL}\n{body}"))
}
