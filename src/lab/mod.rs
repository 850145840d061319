//! The shader lab: a student's GLSL drawn beside a built-in target and judged against it.
//! [`LabTarget`] names what a program is checked against, [`check_program`] renders both
//! and gives the verdict (shading-core's [`Verdict`]), [`exercises`] holds the exercises,
//! [`program`] the compiled program itself. `shadelab check` is in the command line
//! (`cli/check.rs`).

pub mod exercises;
pub mod program;

pub use program::{CHECK_PROGRAM_ID, LabProgramRef, LabSources, compile};

use std::fmt::Write as _;
use std::path::Path;

use anyhow::{Result, anyhow};
use shading_core::illumination::IlluminationModel;
use shading_core::image::Rgb8Image;
use shading_core::render::PreparedMesh;
use shading_core::scene::Scene;
use shading_core::shading::ShadingMode;
use shading_core::verdict::Verdict;
use shading_gpu::CompileError;
use shading_gpu::glsl::Stage;

use crate::backend::Backend;

/// What a student's shader is checked against: a built-in mode and model, with the rest
/// of the scene's settings.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum LabTarget {
    Flat,
    Gouraud,
    #[default]
    Phong,
    BlinnPhong,
}

impl LabTarget {
    pub const ALL: [Self; 4] = [Self::Flat, Self::Gouraud, Self::Phong, Self::BlinnPhong];

    /// The name on the command line and in files.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Flat => "flat",
            Self::Gouraud => "gouraud",
            Self::Phong => "phong",
            Self::BlinnPhong => "blinn-phong",
        }
    }

    /// The name in captions.
    #[must_use]
    pub fn label(self) -> &'static str {
        match self {
            Self::Flat => "Flat",
            Self::Gouraud => "Gouraud",
            Self::Phong => "Phong",
            Self::BlinnPhong => "Blinn-Phong",
        }
    }

    /// Parses [`LabTarget::name`].
    pub fn from_name(name: &str) -> Result<Self, String> {
        Self::ALL
            .into_iter()
            .find(|t| t.name() == name)
            .ok_or_else(|| {
                format!(
                    "`{name}` is not a target: use {}",
                    Self::ALL.map(Self::name).join(", ")
                )
            })
    }

    /// The built-in mode that draws the target.
    #[must_use]
    pub fn mode(self) -> ShadingMode {
        match self {
            Self::Flat => ShadingMode::Flat,
            Self::Gouraud => ShadingMode::Gouraud,
            Self::Phong | Self::BlinnPhong => ShadingMode::Phong,
        }
    }

    /// `scene` as the target draws it: its mode, and the model for Phong and Blinn-Phong
    /// (flat and Gouraud keep the scene's model).
    #[must_use]
    pub fn apply(self, scene: &Scene) -> Scene {
        let mut scene = scene.clone();
        scene.shading.mode = self.mode();
        match self {
            Self::Phong => scene.lighting.model = IlluminationModel::Phong,
            Self::BlinnPhong => scene.lighting.model = IlluminationModel::BlinnPhong,
            Self::Flat | Self::Gouraud => {}
        }
        scene
    }
}

/// A program checked against its target: both images with their coverage, and the verdict.
pub struct Checked {
    pub target: (Rgb8Image, Vec<bool>),
    pub test: (Rgb8Image, Vec<bool>),
    pub verdict: Verdict,
}

/// Renders `target` and the program set under `id` on `backend` (its mesh set from
/// `prepared`, after the program) at the scene's image size, and compares them.
pub fn check_program(
    backend: &mut Backend,
    scene: &Scene,
    prepared: &PreparedMesh,
    target: LabTarget,
    id: u64,
    threshold: f64,
) -> Result<Checked> {
    let target_scene = target.apply(scene);
    let (width, height) = (scene.image.width, scene.image.height);
    let reference = backend
        .render_with_coverage(
            &target_scene,
            prepared,
            &target_scene.shading,
            width,
            height,
        )
        .map_err(|e| anyhow!("rendering the {} target: {e:#}", target.label()))?;
    let test = backend.render_lab(&target_scene, &target_scene.shading, id, width, height)?;
    let verdict = Verdict::new(&reference.0, &reference.1, &test.0, &test.1, threshold);
    Ok(Checked {
        target: reference,
        test,
        verdict,
    })
}

/// `file:line:column: error: message`, as compilers print it.
#[must_use]
pub fn located(error: &CompileError, vertex: &Path, fragment: &Path) -> String {
    let file = match error.stage {
        Stage::Vertex => vertex,
        Stage::Fragment => fragment,
    };
    let mut place = file.display().to_string();
    if let Some(line) = error.line {
        let _ = write!(place, ":{line}");
        if let Some(column) = error.column {
            let _ = write!(place, ":{column}");
        }
    }
    let more = if error.more > 0 {
        format!(" (and {} more)", error.more)
    } else {
        String::new()
    };
    format!("{place}: error: {}{more}", error.message)
}
