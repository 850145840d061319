//! Scene files: TOML, every field with a default, unknown fields rejected with the field's
//! name and the file's. The field names are part of the user interface: add, never rename.
//!
//! ```toml
//! [image]    width, height, background
//! [mesh]     kind, the kind's own fields, normals, crease_angle_deg
//! [camera]   eye, target, up, fov_y_deg, near, far
//! [material] emissive, ambient, diffuse, specular, shininess
//! [lighting] model, ambient, gamma
//! [[lights]] kind, position | direction, diffuse, specular
//! [shading]  mode, interpolation, renormalize, cull_back_faces
//! ```
//!
//! One concept a file: `mesh_spec.rs` (what mesh to build), `validate.rs` (every value's
//! range), and this file (the scene itself, reading and writing it). The floating origin
//! the renderers use is [`Scene::in_render_space`], in [`crate::render`].

mod mesh_spec;
mod validate;
mod views;

use std::path::{Path, PathBuf};

use glam::Vec3;
use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::camera::Camera;
use crate::color::Gamma;
use crate::illumination::{IlluminationModel, Light, Lighting, Material, TermMask};
use crate::mesh::obj::MeshError;
use crate::shading::ShadingOptions;

pub use mesh_spec::{MeshKind, MeshSpec, NormalMatrix};
pub use views::NamedView;

/// Largest image side accepted (pixels).
pub const MAX_IMAGE_SIDE: u32 = 16_384;

/// Largest scene file read (bytes): anything bigger is not a scene file.
pub const MAX_SCENE_FILE_BYTES: u64 = 16 << 20;

/// Why a scene could not be read, or is not valid.
#[derive(Debug, Error)]
pub enum SceneError {
    /// The file could not be read.
    #[error("{path}: cannot read: {source}")]
    Io {
        /// Where the scene came from, as the message names it.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The text is not a scene: too large, not UTF-8, or not a scene's TOML.
    #[error("{path}: {message}")]
    Parse {
        /// Where the scene came from, as the message names it.
        path: PathBuf,
        /// What is wrong, on one line.
        message: String,
    },
    /// A value is outside what its field accepts.
    #[error("{path}: {field} = {value} is invalid: {expected}")]
    Invalid {
        /// Where the scene came from, as the message names it.
        path: PathBuf,
        /// The field, as `section.name`.
        field: &'static str,
        /// The value, as the message shows it.
        value: String,
        /// What the field accepts.
        expected: String,
    },
    /// The mesh could not be loaded.
    #[error(transparent)]
    Mesh(#[from] MeshError),
    /// No view of the scene has that name.
    #[error("{path}: no view named \"{name}\"; {known}")]
    UnknownView {
        /// Where the scene came from, as the message names it.
        path: PathBuf,
        /// The name asked for.
        name: String,
        /// The views there are, as the message lists them.
        known: String,
    },
}

/// `[image]`: the image's size and background.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ImageSettings {
    /// Width, in pixels.
    pub width: u32,
    /// Height, in pixels.
    pub height: u32,
    /// Linear RGB.
    pub background: Vec3,
}

impl Default for ImageSettings {
    fn default() -> Self {
        Self {
            width: 512,
            height: 512,
            background: Vec3::ZERO,
        }
    }
}

/// `[lighting]`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LightingSettings {
    /// Which specular term the equation uses.
    pub model: IlluminationModel,
    /// I_A.
    pub ambient: Vec3,
    /// How linear values are encoded when written to a pixel.
    pub gamma: Gamma,
    /// The terms summed (all by default; the per-term view shows one at a time).
    pub terms: TermMask,
    /// Specular only where n.l > 0 (false shows the deliberate mistake).
    pub gate_specular: bool,
}

impl Default for LightingSettings {
    fn default() -> Self {
        Self {
            model: IlluminationModel::Phong,
            ambient: Vec3::ONE,
            gamma: Gamma::Srgb,
            terms: TermMask::ALL,
            gate_specular: true,
        }
    }
}

/// A vertex and a fragment shader's GLSL source, as the shader lab keeps them.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LabShaders {
    /// The vertex shader's GLSL source.
    pub vertex: String,
    /// The fragment shader's GLSL source.
    pub fragment: String,
}

/// A whole scene file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Scene {
    /// `[image]`: size and background.
    pub image: ImageSettings,
    /// `[mesh]`: the mesh and how its shading normals are made.
    pub mesh: MeshSpec,
    /// `[camera]`.
    pub camera: Camera,
    /// `[material]`: the surface's reflectance.
    pub material: Material,
    /// `[lighting]`: the model, the global ambient, the gamma and the terms summed.
    pub lighting: LightingSettings,
    /// `[[lights]]`: the lights the equation sums over.
    pub lights: Vec<Light>,
    /// `[shading]`: the mode, the interpolation, renormalization and culling.
    pub shading: ShadingOptions,
    /// Named cameras (`[[views]]`).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub views: Vec<NamedView>,
    /// A shader lab program saved with the scene (`[shader_lab]`): a student's GLSL, kept
    /// as text (the core does not compile it).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub shader_lab: Option<LabShaders>,
    /// Where the scene came from (relative mesh paths resolve against its folder).
    #[serde(skip)]
    pub source: Option<PathBuf>,
}

impl Default for Scene {
    fn default() -> Self {
        Self {
            image: ImageSettings::default(),
            mesh: MeshSpec::default(),
            camera: Camera::default(),
            material: Material::default(),
            lighting: LightingSettings::default(),
            lights: vec![Light::default()],
            shading: ShadingOptions::default(),
            views: Vec::new(),
            shader_lab: None,
            source: None,
        }
    }
}

impl Scene {
    /// Reads and validates a scene file.
    pub fn load(path: &Path) -> Result<Self, SceneError> {
        let io = |source| SceneError::Io {
            path: path.to_path_buf(),
            source,
        };
        if std::fs::metadata(path).map_err(io)?.len() > MAX_SCENE_FILE_BYTES {
            return Err(SceneError::Parse {
                path: path.to_path_buf(),
                message: "larger than 16 MiB: not a scene file".into(),
            });
        }
        let bytes = std::fs::read(path).map_err(io)?;
        let text = String::from_utf8(bytes).map_err(|_| SceneError::Parse {
            path: path.to_path_buf(),
            message: "not UTF-8 text".into(),
        })?;
        let mut scene = Self::from_toml_str(&text, path)?;
        scene.source = Some(path.to_path_buf());
        Ok(scene)
    }

    /// Parses and validates scene text; `path` names the source in messages.
    pub fn from_toml_str(text: &str, path: &Path) -> Result<Self, SceneError> {
        let scene: Self = toml::from_str(text).map_err(|e| SceneError::Parse {
            path: path.to_path_buf(),
            message: e
                .to_string()
                .trim_end()
                .replace('\n', " ")
                .replace("  ", " "),
        })?;
        scene.validate(path)?;
        Ok(scene)
    }

    /// The scene as TOML (what PNGs embed and "Save scene" writes).
    #[must_use]
    pub fn to_toml_string(&self) -> String {
        toml::to_string(self).unwrap_or_default()
    }

    /// The folder relative mesh paths resolve against.
    #[must_use]
    pub fn base_dir(&self) -> PathBuf {
        self.source
            .as_deref()
            .and_then(Path::parent)
            .map(Path::to_path_buf)
            .unwrap_or_else(|| PathBuf::from("."))
    }

    /// The lights and model as the illumination code takes them.
    #[must_use]
    pub fn lighting(&self) -> Lighting {
        Lighting {
            model: self.lighting.model,
            ambient: self.lighting.ambient,
            lights: self.lights.clone(),
            terms: self.lighting.terms,
            gate_specular: self.lighting.gate_specular,
            skip_unneeded_work: true,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shading::NormalWeighting;

    #[test]
    fn the_issue_example_parses_with_its_values() {
        let text = r#"
[image]
width = 512
height = 512
background = [0.0, 0.0, 0.0]
[mesh]
kind = "icosphere"
subdivisions = 3
radius = 1.0
normals = "area"
crease_angle_deg = 180.0
[camera]
eye = [0.0, 0.0, 3.0]
target = [0.0, 0.0, 0.0]
up = [0.0, 1.0, 0.0]
fov_y_deg = 45.0
near = 0.1
far = 100.0
[material]
emissive = [0.0, 0.0, 0.0]
ambient = [0.1, 0.1, 0.1]
diffuse = [0.7, 0.2, 0.2]
specular = [0.5, 0.5, 0.5]
shininess = 32.0
[lighting]
model = "phong"
ambient = [1.0, 1.0, 1.0]
gamma = "srgb"
[[lights]]
kind = "point"
position = [2.0, 2.0, 3.0]
diffuse = [1.0, 1.0, 1.0]
specular = [1.0, 1.0, 1.0]
[shading]
mode = "phong"
interpolation = "perspective"
renormalize = true
cull_back_faces = true
"#;
        let scene = Scene::from_toml_str(text, Path::new("example.toml")).unwrap();
        let mut expected = Scene::default();
        expected.mesh.normals = Some(NormalWeighting::Area);
        assert_eq!(scene, expected, "the example is exactly the defaults");
        // A tiny scene is valid too, and round-trips through TOML.
        let tiny = Scene::from_toml_str("[mesh]\nkind = \"torus\"\n", Path::new("t.toml")).unwrap();
        assert_eq!(tiny.mesh.kind, MeshKind::Torus);
        let again = Scene::from_toml_str(&tiny.to_toml_string(), Path::new("t.toml")).unwrap();
        assert_eq!(again, tiny);
    }

    #[test]
    fn misspelled_and_bad_fields_are_named() {
        let err = Scene::from_toml_str("[mesh]\nradus = 2.0\n", Path::new("lesson.toml"))
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("lesson.toml") && err.contains("radus"),
            "{err}"
        );
        let err = Scene::from_toml_str("[camera]\nfov_y_deg = 0.0\n", Path::new("a.toml"))
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("camera.fov_y_deg") && err.contains("a.toml"),
            "{err}"
        );
        let err = Scene::from_toml_str("[shading]\nmode = \"toon\"\n", Path::new("b.toml"))
            .unwrap_err()
            .to_string();
        assert!(err.contains("toon") && err.contains("b.toml"), "{err}");
        let err = Scene::from_toml_str("[mesh]\nsubdivisions = 12\n", Path::new("c.toml"))
            .unwrap_err()
            .to_string();
        assert!(err.contains("mesh.subdivisions"), "{err}");
        let err = Scene::from_toml_str("[camera]\neye = [0.0, 0.0, 0.0]\n", Path::new("d.toml"))
            .unwrap_err()
            .to_string();
        assert!(err.contains("camera.target"), "{err}");
        assert!(
            Scene::from_toml_str("lights = []\n", Path::new("e.toml"))
                .unwrap()
                .lights
                .is_empty()
        );
    }
}
