//! Problems that did not stop a load but that the user must be told about.

use std::fmt;

use crate::shading::NormalWeighting;

/// A counted, structured warning returned beside a mesh. Shown in the viewer's status and
/// printed by the command line; never silently dropped.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum MeshWarning {
    /// Authored normals were asked for but the mesh has none.
    NormalsMissing {
        /// The weighting the normals were computed with instead.
        computed_with: NormalWeighting,
    },
    /// `normals = "analytic"` on a mesh without an exact surface.
    NoExactNormals {
        /// The weighting the normals were computed with instead.
        computed_with: NormalWeighting,
    },
    /// Vertices whose incident faces were all degenerate got a fallback normal.
    VerticesWithoutNormal(usize),
    /// Faces with no area (collinear or repeated corners) were dropped.
    DegenerateFacesDropped(usize),
    /// Faces with fewer than 3 corners were dropped.
    ShortFacesDropped(usize),
    /// Lines that were not valid UTF-8 were read with replacement characters.
    InvalidUtf8Lines(usize),
    /// The file refers to materials; shadelab uses the scene's material instead.
    MaterialsIgnored,
    /// Some normals were missing, out of range or not finite, so none were kept.
    AuthoredNormalsDropped(String),
    /// Positions that no face uses.
    UnusedVertices(usize),
    /// Several objects or groups were merged into one mesh.
    ObjectsMerged(usize),
}

impl fmt::Display for MeshWarning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NormalsMissing { computed_with } => {
                write!(f, "normals missing: computed ({})", computed_with.label())
            }
            Self::NoExactNormals { computed_with } => write!(
                f,
                "no exact normals (only the sphere kinds, the torus and the teapot have them): computed ({})",
                computed_with.label()
            ),
            Self::VerticesWithoutNormal(n) => {
                write!(
                    f,
                    "{n} vertex corners had no usable face: fallback normal used"
                )
            }
            Self::DegenerateFacesDropped(n) => write!(f, "{n} degenerate faces dropped"),
            Self::ShortFacesDropped(n) => write!(f, "{n} faces with fewer than 3 vertices dropped"),
            Self::InvalidUtf8Lines(n) => {
                write!(f, "{n} lines were not valid UTF-8 (read with replacements)")
            }
            Self::MaterialsIgnored => write!(
                f,
                "materials (mtllib/usemtl) ignored: the scene's material is used"
            ),
            Self::AuthoredNormalsDropped(why) => write!(f, "authored normals dropped: {why}"),
            Self::UnusedVertices(n) => write!(f, "{n} vertices are not used by any face"),
            Self::ObjectsMerged(n) => write!(f, "{n} objects merged into one mesh"),
        }
    }
}
