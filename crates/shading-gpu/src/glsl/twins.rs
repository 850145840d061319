//! The built-in modes written as lab GLSL (`shaders/glsl/`): what the Shaders window shows
//! for a built-in panel, what "copy into my shader" starts from, and what the tests render
//! beside the WGSL built-ins to prove they draw the same image.

use shading_core::shading::ShadingMode;

/// A vertex and a fragment shader, with the file names they are shown and saved under.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct GlslPair {
    /// The vertex shader's GLSL source.
    pub vertex: &'static str,
    /// The fragment shader's GLSL source.
    pub fragment: &'static str,
    /// The vertex shader's file name in `shaders/glsl/`.
    pub vertex_file: &'static str,
    /// The fragment shader's file name in `shaders/glsl/`.
    pub fragment_file: &'static str,
}

/// The lecture's flat shading: one colour per polygon, computed at its centroid with its
/// face normal.
pub const FLAT: GlslPair = GlslPair {
    vertex: shader_source!("glsl/flat.vert"),
    fragment: shader_source!("glsl/flat.frag"),
    vertex_file: "flat.vert",
    fragment_file: "flat.frag",
};

/// The cookbook's flat shading: `flat` takes the provoking vertex's own colour.
pub const FLAT_PROVOKING: GlslPair = GlslPair {
    vertex: shader_source!("glsl/flat_provoking.vert"),
    fragment: FLAT.fragment,
    vertex_file: "flat_provoking.vert",
    fragment_file: "flat.frag",
};

/// Gouraud shading: the colour computed per vertex, clamped to [0, 1], and interpolated.
pub const GOURAUD: GlslPair = GlslPair {
    vertex: shader_source!("glsl/gouraud.vert"),
    fragment: shader_source!("glsl/gouraud.frag"),
    vertex_file: "gouraud.vert",
    fragment_file: "gouraud.frag",
};

/// Phong shading; the same shaders compute Blinn-Phong when the scene's model is.
pub const PHONG: GlslPair = GlslPair {
    vertex: shader_source!("glsl/phong.vert"),
    fragment: shader_source!("glsl/phong.frag"),
    vertex_file: "phong.vert",
    fragment_file: "phong.frag",
};

/// The GLSL twin of a rasterized built-in mode (the reference ray-casts, and has none).
#[must_use]
pub fn builtin_glsl(mode: ShadingMode) -> Option<GlslPair> {
    match mode {
        ShadingMode::Flat => Some(FLAT),
        ShadingMode::Gouraud => Some(GOURAUD),
        ShadingMode::Phong => Some(PHONG),
        ShadingMode::Reference => None,
    }
}
