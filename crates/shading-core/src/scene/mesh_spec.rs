//! `[mesh]`: which mesh a scene asks for, and building it.

use std::path::{Path, PathBuf};

use glam::Vec3;
use serde::{Deserialize, Serialize};

use super::SceneError;
use crate::mesh::obj::{ObjOptions, load_obj, parse_obj};
use crate::mesh::{Mesh, procedural, teapot};
use crate::shading::NormalWeighting;
use crate::warning::MeshWarning;

/// The kinds of mesh a scene can ask for.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum MeshKind {
    /// A latitude-longitude sphere (`stacks`, `slices`, `radius`, `center`).
    UvSphere,
    /// A subdivided icosahedron with every vertex on the sphere (`subdivisions`, `radius`,
    /// `center`).
    #[default]
    Icosphere,
    /// An icosphere with vertices moved along the sphere (`jitter`, `seed`).
    IrregularSphere,
    /// A torus around the y axis (`major_radius`, `minor_radius`, `major_segments`,
    /// `minor_segments`, `center`).
    Torus,
    /// A cylinder around the y axis (`segments`, `radius`, `height`, `caps`).
    Cylinder,
    /// An axis-aligned cube centred at the origin (`size`, default 1.5).
    Cube,
    /// A square floor in the xz-plane at y = 0 (`size`, `subdivisions_per_side`).
    Plane,
    /// The lecture's zig-zag strip whose averaged normals point straight up (`folds`,
    /// `fold_width`, `fold_height`, `depth`).
    Corrugated,
    /// The lecture's panel with a T-junction in the middle of an edge (`weld`).
    TJunction,
    /// One quad whose vertex shades form a saddle (`diagonal`).
    Quad,
    /// The Utah teapot from its Bezier patches (`tessellation`, `weld`, `fit_unit_sphere`).
    Teapot,
    /// A Wavefront OBJ file (`path`, `weld`, `fit_unit_sphere`).
    Obj,
}

impl MeshKind {
    /// Every kind, in declaration order.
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

    /// The kind as a scene file writes it: "uv-sphere", "t-junction".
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
    /// Which mesh is built.
    pub kind: MeshKind,
    /// icosphere, irregular-sphere: subdivision level, 0 to 8.
    pub subdivisions: u32,
    /// uv-sphere: rings from pole to pole (2 to 1024) and around (3 to 2048).
    pub stacks: u32,
    /// uv-sphere: segments around (3 to 2048).
    pub slices: u32,
    /// Sphere kinds, cylinder: radius. Sphere kinds are centred at `center`.
    pub radius: f32,
    /// Sphere kinds, torus: the centre.
    pub center: Vec3,
    /// irregular-sphere: how far vertices move along the sphere, in edge lengths (0 to 0.45).
    pub jitter: f32,
    /// irregular-sphere: the seed that fixes the directions the vertices move in.
    pub seed: u64,
    /// torus (around the y axis).
    pub major_radius: f32,
    /// torus: the tube's radius.
    pub minor_radius: f32,
    /// torus: segments around the ring (3 to 2048).
    pub major_segments: u32,
    /// torus: segments around the tube (3 to 2048).
    pub minor_segments: u32,
    /// cylinder: side quads (3 to 4096), height, end caps as n-gons.
    pub segments: u32,
    /// cylinder: its extent along y, centred at y = 0.
    pub height: f32,
    /// cylinder: close each end with one n-gon.
    pub caps: bool,
    /// cube: edge length; plane: side length (default 10).
    pub size: Option<f32>,
    /// plane: quads along each side (1 to 1024).
    pub subdivisions_per_side: u32,
    /// corrugated: number of slanted quads, their width and rise, the strip's depth.
    pub folds: u32,
    /// corrugated: each quad's width along x.
    pub fold_width: f32,
    /// corrugated: how far each quad rises or falls, in y.
    pub fold_height: f32,
    /// corrugated: the strip's extent along z.
    pub depth: f32,
    /// teapot: segments per Bezier patch side (1 to 128).
    pub tessellation: u32,
    /// t-junction: make the middle vertex a corner of the left polygon too. obj, teapot:
    /// merge vertices at identical positions (default: true for the teapot, whose patches
    /// each have their own border; false for obj).
    pub weld: Option<bool>,
    /// quad: which diagonal splits it (0 or 1).
    pub diagonal: u32,
    /// obj: path, relative to the scene file.
    pub path: Option<PathBuf>,
    /// obj, teapot: centre and scale into the unit sphere.
    pub fit_unit_sphere: bool,
    /// authored | face | mean | area | angle | max | analytic (the exact surface's; sphere
    /// kinds, torus, teapot). Default: area (authored for t-junction and quad, whose
    /// lessons rely on their authored normals).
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
            tessellation: teapot::DEFAULT_TESSELLATION,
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

    /// [`MeshSpec::build`] for `kind = "obj"` from the file's bytes, already read (the
    /// browser has no files); `name` names it in messages.
    pub fn build_obj_from_bytes(
        &self,
        name: &Path,
        bytes: &[u8],
    ) -> Result<(Mesh, Vec<MeshWarning>), SceneError> {
        let options = ObjOptions {
            fit_unit_sphere: self.fit_unit_sphere,
            ..ObjOptions::default()
        };
        let (mut mesh, warnings) = parse_obj(bytes, name, &options)?;
        if self.weld.unwrap_or(false) {
            mesh.weld_identical_positions();
        }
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
            MeshKind::Teapot => teapot::teapot(
                self.tessellation,
                self.fit_unit_sphere,
                self.weld.unwrap_or(true),
            ),
            MeshKind::Obj => {
                let Some(path) = &self.path else {
                    return Err(SceneError::Invalid {
                        path: base_dir.to_path_buf(),
                        field: "mesh.path",
                        value: "(missing)".into(),
                        expected: "kind = \"obj\" needs path = \"FILE.obj\"".into(),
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

#[cfg(test)]
mod tests {
    use std::path::{Path, PathBuf};

    use super::*;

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
