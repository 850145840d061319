//! The shading settings: where the illumination equation is evaluated, how values are
//! interpolated across a triangle, and where the vertex normals come from.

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
    /// The modes the rasterizers draw: flat, Gouraud and Phong, in that order.
    pub const RASTERIZED: [Self; 3] = [Self::Flat, Self::Gouraud, Self::Phong];

    /// The mode's name: "Flat", "Gouraud", "Phong" or "Reference".
    #[must_use]
    pub fn label(self) -> &'static str {
        match self {
            Self::Flat => "Flat",
            Self::Gouraud => "Gouraud",
            Self::Phong => "Phong",
            Self::Reference => "Reference",
        }
    }

    /// Where the illumination equation is evaluated, in the lecture's words.
    #[must_use]
    pub fn frequency(self) -> &'static str {
        match self {
            Self::Flat => "per polygon",
            Self::Gouraud => "per vertex",
            Self::Phong => "per pixel",
            Self::Reference => "exact surface, ray-cast",
        }
    }

    /// Whether values are interpolated across a triangle (so the interpolation matters).
    #[must_use]
    pub fn is_smooth(self) -> bool {
        matches!(self, Self::Gouraud | Self::Phong)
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
    /// Where the illumination equation is evaluated.
    pub mode: ShadingMode,
    /// How values are interpolated across a triangle.
    pub interpolation: Interpolation,
    /// Phong only: renormalize the interpolated normal per pixel.
    pub renormalize: bool,
    /// Skip triangles facing away from the eye (clockwise in NDC).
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

/// Where the shading normals come from.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum NormalWeighting {
    /// The normals in the file (or built into the procedural mesh).
    Authored,
    /// Each polygon's own normal: no sharing at all.
    Face,
    /// Unweighted mean of incident polygon normals (Gouraud).
    Mean,
    /// Area-weighted.
    #[default]
    Area,
    /// Angle-weighted (Thurmer and Wuthrich 1998).
    Angle,
    /// Sine over the product of edge lengths (Max 1999).
    Max,
    /// The exact normal of the surface the mesh samples (the sphere kinds, the torus, the
    /// teapot's patches): no averaging at all, so only the coarse triangles remain wrong.
    Analytic,
}

impl NormalWeighting {
    /// Every weighting, in declaration order.
    pub const ALL: [Self; 7] = [
        Self::Authored,
        Self::Face,
        Self::Mean,
        Self::Area,
        Self::Angle,
        Self::Max,
        Self::Analytic,
    ];

    /// The weighting's short name: "mean (Gouraud)", "Max 1999".
    #[must_use]
    pub fn label(self) -> &'static str {
        match self {
            Self::Authored => "authored",
            Self::Face => "face",
            Self::Mean => "mean (Gouraud)",
            Self::Area => "area",
            Self::Angle => "angle (Thurmer-Wuthrich)",
            Self::Max => "Max 1999",
            Self::Analytic => "analytic (exact)",
        }
    }

    /// A panel title's words for these normals: "Max normals".
    #[must_use]
    pub fn title(self) -> &'static str {
        match self {
            Self::Authored => "authored normals",
            Self::Face => "face normals",
            Self::Mean => "mean normals",
            Self::Area => "area normals",
            Self::Angle => "angle normals",
            Self::Max => "Max normals",
            Self::Analytic => "exact normals",
        }
    }
}
