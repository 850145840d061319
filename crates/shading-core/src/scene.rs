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

use std::path::{Path, PathBuf};

use glam::Vec3;
use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::camera::Camera;
use crate::color::Gamma;
use crate::illumination::{IlluminationModel, Light, Lighting, Material, TermMask};
use crate::mesh::obj::{MeshError, ObjOptions, load_obj, parse_obj};
use crate::mesh::{Mesh, procedural};
use crate::normals::NormalWeighting;
use crate::shading::ShadingOptions;
use crate::warning::MeshWarning;

/// Largest image side accepted (pixels).
pub const MAX_IMAGE_SIDE: u32 = 16_384;

#[derive(Debug, Error)]
pub enum SceneError {
    #[error("{path}: cannot read: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{path}: {message}")]
    Parse { path: PathBuf, message: String },
    #[error("{path}: {field} = {value} is invalid: {expected}")]
    Invalid {
        path: PathBuf,
        field: &'static str,
        value: String,
        expected: &'static str,
    },
    #[error(transparent)]
    Mesh(#[from] MeshError),
}

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ImageSettings {
    pub width: u32,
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

/// The kinds of mesh a scene can ask for.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum MeshKind {
    UvSphere,
    #[default]
    Icosphere,
    /// An icosphere with vertices moved along the sphere (`jitter`, `seed`).
    IrregularSphere,
    Torus,
    Cylinder,
    Cube,
    Plane,
    Corrugated,
    TJunction,
    Quad,
    Teapot,
    Obj,
}

impl MeshKind {
    pub const ALL: [Self; 12] = [
        Self::UvSphere,
        Self::Icosphere,
        Self::IrregularSphere,
        Self::Torus,
        Self::Cylinder,
        Self::Cube,
        Self::Plane,
        Self::Corrugated,
        Self::TJunction,
        Self::Quad,
        Self::Teapot,
        Self::Obj,
    ];

    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::UvSphere => "uv-sphere",
            Self::Icosphere => "icosphere",
            Self::IrregularSphere => "irregular-sphere",
            Self::Torus => "torus",
            Self::Cylinder => "cylinder",
            Self::Cube => "cube",
            Self::Plane => "plane",
            Self::Corrugated => "corrugated",
            Self::TJunction => "t-junction",
            Self::Quad => "quad",
            Self::Teapot => "teapot",
            Self::Obj => "obj",
        }
    }
}

/// `[mesh]`: the kind, each kind's own fields (ignored by the other kinds), and how the
/// shading normals are made.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MeshSpec {
    pub kind: MeshKind,
    /// icosphere, irregular-sphere: subdivision level, 0 to 8.
    pub subdivisions: u32,
    /// uv-sphere: rings from pole to pole (2 to 1024) and around (3 to 2048).
    pub stacks: u32,
    pub slices: u32,
    /// Sphere kinds, cylinder: radius. Sphere kinds are centred at `center`.
    pub radius: f32,
    pub center: Vec3,
    /// irregular-sphere: how far vertices move along the sphere, in edge lengths (0 to 0.45).
    pub jitter: f32,
    pub seed: u64,
    /// torus (around the y axis).
    pub major_radius: f32,
    pub minor_radius: f32,
    pub major_segments: u32,
    pub minor_segments: u32,
    /// cylinder: side quads (3 to 4096), height, end caps as n-gons.
    pub segments: u32,
    pub height: f32,
    pub caps: bool,
    /// cube: edge length; plane: side length (default 10).
    pub size: Option<f32>,
    /// plane: quads along each side (1 to 1024).
    pub subdivisions_per_side: u32,
    /// corrugated: number of slanted quads, their width and rise, the strip's depth.
    pub folds: u32,
    pub fold_width: f32,
    pub fold_height: f32,
    pub depth: f32,
    /// t-junction: make the middle vertex a corner of the left polygon too. obj, teapot:
    /// merge vertices at identical positions (default: true for the teapot, whose patch
    /// borders are stored twice; false for obj).
    pub weld: Option<bool>,
    /// quad: which diagonal splits it (0 or 1).
    pub diagonal: u32,
    /// obj: path, relative to the scene file.
    pub path: Option<PathBuf>,
    /// obj, teapot: centre and scale into the unit sphere.
    pub fit_unit_sphere: bool,
    /// authored | face | mean | area | angle | max. Default: area (authored for
    /// t-junction and quad, whose lessons rely on their authored normals).
    pub normals: Option<NormalWeighting>,
    /// Faces meeting at more than this angle do not share vertex normals (0 to 180).
    pub crease_angle_deg: f32,
    /// A scale applied to the built mesh (world_from_object), per axis (0.001 to 1000).
    pub scale: Vec3,
    /// How normals follow a non-uniform `scale`: "inverse-transpose" (right) or "model"
    /// (the deliberate mistake: normals transformed like positions).
    pub normal_matrix: NormalMatrix,
    /// Reverse every polygon's corner order (the deliberate mistake "flipped winding").
    pub flip_winding: bool,
}

/// How normals are transformed by `[mesh] scale`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum NormalMatrix {
    /// `(M^-1)^T`: normals stay perpendicular to the surface.
    #[default]
    InverseTranspose,
    /// `M`, as for positions: wrong under non-uniform scale.
    Model,
}

impl Default for MeshSpec {
    fn default() -> Self {
        Self {
            kind: MeshKind::Icosphere,
            subdivisions: 3,
            stacks: 16,
            slices: 32,
            radius: 1.0,
            center: Vec3::ZERO,
            jitter: 0.3,
            seed: 1,
            major_radius: 1.0,
            minor_radius: 0.4,
            major_segments: 32,
            minor_segments: 16,
            segments: 24,
            height: 2.0,
            caps: true,
            size: None,
            subdivisions_per_side: 2,
            folds: 6,
            fold_width: 0.5,
            fold_height: 0.35,
            depth: 2.0,
            weld: None,
            diagonal: 0,
            path: None,
            fit_unit_sphere: true,
            normals: None,
            crease_angle_deg: 180.0,
            scale: Vec3::ONE,
            normal_matrix: NormalMatrix::InverseTranspose,
            flip_winding: false,
        }
    }
}

impl MeshSpec {
    /// The weighting in force: the field, or the kind's default.
    #[must_use]
    pub fn weighting(&self) -> NormalWeighting {
        self.normals.unwrap_or(match self.kind {
            MeshKind::TJunction | MeshKind::Quad => NormalWeighting::Authored,
            _ => NormalWeighting::Area,
        })
    }

    /// Builds the mesh; `base_dir` resolves a relative OBJ path. `flip_winding` is applied
    /// here; `scale` is applied to the render mesh (see [`crate::render::build_render_mesh_for`]).
    pub fn build(&self, base_dir: &Path) -> Result<(Mesh, Vec<MeshWarning>), SceneError> {
        let (mut mesh, warnings) = self.build_unflipped(base_dir)?;
        if self.flip_winding {
            mesh.flip_winding();
        }
        Ok((mesh, warnings))
    }

    fn build_unflipped(&self, base_dir: &Path) -> Result<(Mesh, Vec<MeshWarning>), SceneError> {
        let mesh = match self.kind {
            MeshKind::UvSphere => {
                procedural::uv_sphere(self.stacks, self.slices, self.radius, self.center)
            }
            MeshKind::Icosphere => {
                procedural::icosphere(self.subdivisions, self.radius, self.center)
            }
            MeshKind::IrregularSphere => {
                let mut mesh = procedural::irregular_sphere(
                    self.subdivisions,
                    self.jitter,
                    self.seed,
                    self.radius,
                );
                for p in &mut mesh.positions {
                    *p += self.center;
                }
                mesh.analytic = Some(crate::mesh::AnalyticSurface::Sphere {
                    center: self.center,
                    radius: self.radius,
                });
                mesh
            }
            MeshKind::Torus => procedural::torus(
                self.major_radius,
                self.minor_radius,
                self.major_segments,
                self.minor_segments,
                self.center,
            ),
            MeshKind::Cylinder => {
                procedural::cylinder(self.segments, self.radius, self.height, self.caps)
            }
            MeshKind::Cube => procedural::cube(self.size.unwrap_or(1.5)),
            MeshKind::Plane => {
                procedural::plane(self.size.unwrap_or(10.0), self.subdivisions_per_side)
            }
            MeshKind::Corrugated => {
                procedural::corrugated(self.folds, self.fold_width, self.fold_height, self.depth)
            }
            MeshKind::TJunction => procedural::t_junction(self.weld.unwrap_or(false)),
            MeshKind::Quad => procedural::quad(self.diagonal),
            MeshKind::Teapot => {
                let options = ObjOptions {
                    fit_unit_sphere: self.fit_unit_sphere,
                    ..ObjOptions::default()
                };
                let (mut mesh, warnings) = parse_obj(
                    TEAPOT_OBJ.as_bytes(),
                    Path::new("<built-in teapot>"),
                    &options,
                )?;
                if self.weld.unwrap_or(true) {
                    mesh.weld_identical_positions();
                }
                return Ok((mesh, warnings));
            }
            MeshKind::Obj => {
                let Some(path) = &self.path else {
                    return Err(SceneError::Invalid {
                        path: base_dir.to_path_buf(),
                        field: "mesh.path",
                        value: "(missing)".into(),
                        expected: "kind = \"obj\" needs path = \"FILE.obj\"",
                    });
                };
                let options = ObjOptions {
                    fit_unit_sphere: self.fit_unit_sphere,
                    ..ObjOptions::default()
                };
                let (mut mesh, warnings) = load_obj(&base_dir.join(path), &options)?;
                if self.weld.unwrap_or(false) {
                    mesh.weld_identical_positions();
                }
                return Ok((mesh, warnings));
            }
        };
        Ok((mesh, Vec::new()))
    }
}

/// The Utah teapot (Martin Newell, 1975; public domain), as triangulated in the npm package
/// `teapot`; see `assets/README.md`.
pub const TEAPOT_OBJ: &str = include_str!("../../../assets/teapot.obj");

/// `[lighting]`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LightingSettings {
    pub model: IlluminationModel,
    /// I_A.
    pub ambient: Vec3,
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

/// A whole scene file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Scene {
    pub image: ImageSettings,
    pub mesh: MeshSpec,
    pub camera: Camera,
    pub material: Material,
    pub lighting: LightingSettings,
    pub lights: Vec<Light>,
    pub shading: ShadingOptions,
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
            source: None,
        }
    }
}

impl Scene {
    /// Where the renderers put their origin: the mesh's centre, for the kinds placed by
    /// `mesh.center` (the sphere kinds and the torus), times `mesh.scale`; else the origin.
    #[must_use]
    pub fn render_origin(&self) -> glam::DVec3 {
        match self.mesh.kind {
            MeshKind::UvSphere
            | MeshKind::Icosphere
            | MeshKind::IrregularSphere
            | MeshKind::Torus => self.mesh.center.as_dvec3() * self.mesh.scale.as_dvec3(),
            _ => glam::DVec3::ZERO,
        }
    }

    /// The same scene moved by `-render_origin()` (a floating origin): the mesh is built
    /// around the origin, and the camera and the point lights are moved with it in f64. The
    /// image is the same, but a sphere 1e5 units out no longer has its vertices rounded to
    /// f32's 0.008-unit spacing there, nor do the view transforms cancel 1e5-sized terms.
    /// Renderers take this; files and the viewer keep the scene as written.
    #[must_use]
    pub fn in_render_space(&self) -> Scene {
        let origin = self.render_origin();
        let mut moved = self.clone();
        if origin == glam::DVec3::ZERO {
            return moved;
        }
        let shift = |p: Vec3| (p.as_dvec3() - origin).as_vec3();
        moved.mesh.center = Vec3::ZERO;
        moved.camera.eye = shift(self.camera.eye);
        moved.camera.target = shift(self.camera.target);
        for light in &mut moved.lights {
            light.position = shift(light.position);
        }
        moved
    }

    /// Reads and validates a scene file.
    pub fn load(path: &Path) -> Result<Self, SceneError> {
        let io = |source| SceneError::Io {
            path: path.to_path_buf(),
            source,
        };
        if std::fs::metadata(path).map_err(io)?.len() > 16 << 20 {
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

    /// Checks every value's range; the error names the field and the file.
    pub fn validate(&self, path: &Path) -> Result<(), SceneError> {
        let invalid = |field: &'static str, value: String, expected: &'static str| {
            Err(SceneError::Invalid {
                path: path.to_path_buf(),
                field,
                value,
                expected,
            })
        };
        let finite = |v: Vec3| v.is_finite();
        let colour = |v: Vec3| v.is_finite() && v.min_element() >= 0.0;
        let i = &self.image;
        if !(1..=MAX_IMAGE_SIDE).contains(&i.width) {
            return invalid("image.width", i.width.to_string(), "1 to 16384");
        }
        if !(1..=MAX_IMAGE_SIDE).contains(&i.height) {
            return invalid("image.height", i.height.to_string(), "1 to 16384");
        }
        if !colour(i.background) {
            return invalid(
                "image.background",
                format!("{}", i.background),
                "non-negative finite RGB",
            );
        }
        let m = &self.mesh;
        let ranges: [(&'static str, u32, u32, u32, &'static str); 9] = [
            ("mesh.subdivisions", m.subdivisions, 0, 8, "0 to 8"),
            ("mesh.stacks", m.stacks, 2, 1024, "2 to 1024"),
            ("mesh.slices", m.slices, 3, 2048, "3 to 2048"),
            (
                "mesh.major_segments",
                m.major_segments,
                3,
                2048,
                "3 to 2048",
            ),
            (
                "mesh.minor_segments",
                m.minor_segments,
                3,
                2048,
                "3 to 2048",
            ),
            ("mesh.segments", m.segments, 3, 4096, "3 to 4096"),
            (
                "mesh.subdivisions_per_side",
                m.subdivisions_per_side,
                1,
                1024,
                "1 to 1024",
            ),
            ("mesh.folds", m.folds, 2, 1024, "2 to 1024"),
            ("mesh.diagonal", m.diagonal, 0, 1, "0 or 1"),
        ];
        for (field, value, lo, hi, expected) in ranges {
            if !(lo..=hi).contains(&value) {
                return invalid(field, value.to_string(), expected);
            }
        }
        let positive: [(&'static str, f32); 8] = [
            ("mesh.radius", m.radius),
            ("mesh.major_radius", m.major_radius),
            ("mesh.minor_radius", m.minor_radius),
            ("mesh.height", m.height),
            ("mesh.size", m.size.unwrap_or(1.0)),
            ("mesh.fold_width", m.fold_width),
            ("mesh.depth", m.depth),
            ("mesh.fold_height", m.fold_height + 1.0),
        ];
        for (field, value) in positive {
            if !(value.is_finite() && value > 0.0 && value < 1e6) {
                return invalid(field, value.to_string(), "a positive number below 1e6");
            }
        }
        if !(0.0..=0.45).contains(&m.jitter) {
            return invalid("mesh.jitter", m.jitter.to_string(), "0 to 0.45");
        }
        if !finite(m.center) || m.center.abs().max_element() > 1e6 {
            return invalid(
                "mesh.center",
                format!("{}", m.center),
                "finite, within 1e6 of the origin",
            );
        }
        if !m.scale.is_finite() || m.scale.min_element() < 1e-3 || m.scale.max_element() > 1e3 {
            return invalid(
                "mesh.scale",
                format!("{}", m.scale),
                "0.001 to 1000 on each axis",
            );
        }
        if !(0.0..=180.0).contains(&m.crease_angle_deg) {
            return invalid(
                "mesh.crease_angle_deg",
                m.crease_angle_deg.to_string(),
                "0 to 180",
            );
        }
        let c = &self.camera;
        if !finite(c.eye) || !finite(c.target) || !finite(c.up) {
            return invalid(
                "camera",
                format!("eye {} target {} up {}", c.eye, c.target, c.up),
                "finite vectors",
            );
        }
        if c.eye.distance(c.target) <= 1e-6 * c.eye.length().max(1.0) {
            return invalid(
                "camera.target",
                format!("{}", c.target),
                "a point different from camera.eye",
            );
        }
        if c.up.length() == 0.0 {
            return invalid("camera.up", format!("{}", c.up), "a non-zero vector");
        }
        if !(1.0..=179.0).contains(&c.fov_y_deg) {
            return invalid(
                "camera.fov_y_deg",
                c.fov_y_deg.to_string(),
                "1 to 179 degrees",
            );
        }
        if !(c.near.is_finite() && c.near > 0.0) {
            return invalid("camera.near", c.near.to_string(), "a positive number");
        }
        if !(c.far.is_finite() && c.far > c.near && c.far / c.near <= 1e7) {
            return invalid(
                "camera.far",
                c.far.to_string(),
                "greater than near, with far/near at most 1e7",
            );
        }
        let mat = &self.material;
        for (field, value) in [
            ("material.emissive", mat.emissive),
            ("material.ambient", mat.ambient),
            ("material.diffuse", mat.diffuse),
            ("material.specular", mat.specular),
        ] {
            if !colour(value) {
                return invalid(field, format!("{value}"), "non-negative finite RGB");
            }
        }
        if !(0.0..=10_000.0).contains(&mat.shininess) {
            return invalid(
                "material.shininess",
                mat.shininess.to_string(),
                "0 to 10000",
            );
        }
        if !colour(self.lighting.ambient) {
            return invalid(
                "lighting.ambient",
                format!("{}", self.lighting.ambient),
                "non-negative finite RGB",
            );
        }
        for light in &self.lights {
            if !colour(light.diffuse) || !colour(light.specular) {
                return invalid(
                    "lights.diffuse/specular",
                    format!("{} {}", light.diffuse, light.specular),
                    "non-negative finite RGB",
                );
            }
            if !finite(light.position) || !finite(light.direction) {
                return invalid(
                    "lights.position/direction",
                    format!("{} {}", light.position, light.direction),
                    "finite vectors",
                );
            }
            if light.kind == crate::illumination::LightKind::Directional
                && light.direction.length() == 0.0
            {
                return invalid(
                    "lights.direction",
                    format!("{}", light.direction),
                    "a non-zero vector",
                );
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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

    #[test]
    fn every_kind_builds() {
        for kind in MeshKind::ALL {
            let spec = MeshSpec {
                kind,
                path: Some(PathBuf::from("../../assets/bunny.obj")),
                ..MeshSpec::default()
            };
            let (mesh, _) = spec
                .build(Path::new(env!("CARGO_MANIFEST_DIR")))
                .unwrap_or_else(|e| panic!("{kind:?}: {e}"));
            assert!(mesh.triangle_count() > 0, "{kind:?}");
        }
    }
}
