//! The per-panel shading settings: where the illumination equation is evaluated, and how
//! values are interpolated across a triangle.

use serde::{Deserialize, Serialize};

/// Shading frequency (the lecture's three methods), plus the analytic reference.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ShadingMode {
    /// Once per polygon, at its centroid with the face normal; every pixel gets that colour.
    Flat,
    /// At the vertices; colours interpolated (Gouraud 1971).
    Gouraud,
    /// Normals and positions interpolated, lighting per pixel (Phong 1975).
    #[default]
    Phong,
    /// The exact surface ray-cast per pixel with exact normals (analytic meshes only).
    Reference,
}

impl ShadingMode {
    pub const RASTERIZED: [Self; 3] = [Self::Flat, Self::Gouraud, Self::Phong];

    #[must_use]
    pub fn label(self) -> &'static str {
        match self {
            Self::Flat => "Flat",
            Self::Gouraud => "Gouraud",
            Self::Phong => "Phong",
            Self::Reference => "Reference",
        }
    }
}

/// How varyings are interpolated across a triangle on screen.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Interpolation {
    /// attribute/w and 1/w interpolated linearly, then divided: what GPUs do by default
    /// (WGSL `@interpolate(perspective)`).
    #[default]
    Perspective,
    /// Linear in screen space (WGSL `@interpolate(linear)`): the lecture's perspective
    /// distortion.
    Affine,
}

/// Everything that decides how one panel is shaded, besides the scene itself.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ShadingOptions {
    pub mode: ShadingMode,
    pub interpolation: Interpolation,
    /// Phong only: renormalize the interpolated normal per pixel.
    pub renormalize: bool,
    pub cull_back_faces: bool,
}

impl Default for ShadingOptions {
    fn default() -> Self {
        Self {
            mode: ShadingMode::Phong,
            interpolation: Interpolation::Perspective,
            renormalize: true,
            cull_back_faces: true,
        }
    }
}
