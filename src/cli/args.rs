//! Every argument of the command line, in one file: the `clap` structs of each subcommand
//! and the parser's view of the render path's enums (`ValueEnum` implemented here, so
//! that the render path, the viewer and the browser build know nothing of `clap`).

use std::path::{Path, PathBuf};

use anyhow::{Result, anyhow};
use clap::builder::PossibleValue;
use clap::{Args, ValueEnum};
use shading_core::scene::Scene;
use shading_core::shading::{Interpolation, ShadingMode};
use shading_core::verdict::DEFAULT_THRESHOLD;

use crate::animate::{Animation, Layout, Sweep};
use crate::backend::{Backend, RendererChoice};
use crate::lab::LabTarget;

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum ModeArg {
    Flat,
    Gouraud,
    Phong,
    Reference,
}

impl From<ModeArg> for ShadingMode {
    fn from(m: ModeArg) -> Self {
        match m {
            ModeArg::Flat => Self::Flat,
            ModeArg::Gouraud => Self::Gouraud,
            ModeArg::Phong => Self::Phong,
            ModeArg::Reference => Self::Reference,
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum InterpolationArg {
    Perspective,
    Affine,
}

impl From<InterpolationArg> for Interpolation {
    fn from(i: InterpolationArg) -> Self {
        match i {
            InterpolationArg::Perspective => Self::Perspective,
            InterpolationArg::Affine => Self::Affine,
        }
    }
}

/// What on the command line overrides a scene file (shared by every subcommand that reads
/// one).
#[derive(Args, Clone, Debug, Default)]
pub struct SceneOverrides {
    /// Image width in pixels (per panel for `compare`); overrides [image] width.
    #[arg(long)]
    pub width: Option<u32>,
    /// Image height in pixels (per panel for `compare`); overrides [image] height.
    #[arg(long)]
    pub height: Option<u32>,
    /// Overrides `[shading] interpolation`.
    #[arg(long, value_enum)]
    pub interpolation: Option<InterpolationArg>,
    /// Use the scene's `[[views]]` entry of this name as the camera.
    #[arg(long, value_name = "NAME")]
    pub view: Option<String>,
}

impl SceneOverrides {
    /// `scene` with the overrides applied, validated again (an error names `origin`).
    pub fn apply(&self, mut scene: Scene, origin: &Path) -> Result<Scene> {
        if let Some(w) = self.width {
            scene.image.width = w;
        }
        if let Some(h) = self.height {
            scene.image.height = h;
        }
        if let Some(i) = self.interpolation {
            scene.shading.interpolation = i.into();
        }
        if let Some(name) = &self.view {
            scene = scene.with_view(name).map_err(|e| anyhow!("{e}"))?;
        }
        scene
            .validate(origin)
            .map_err(|e| anyhow!("{e} (after command-line overrides)"))?;
        Ok(scene)
    }
}

/// Where the scene comes from, and what on the command line overrides it.
#[derive(Args, Clone, Debug)]
pub struct SceneArgs {
    /// Scene file (TOML). See assets/scenes/ for examples.
    #[arg(required_unless_present = "from_png", conflicts_with = "from_png")]
    pub scene: Option<PathBuf>,
    /// Re-render the scene embedded in a PNG that shadelab exported.
    #[arg(long, value_name = "OLD.png")]
    pub from_png: Option<PathBuf>,
    /// Output PNG.
    #[arg(short, long, value_name = "OUT.png")]
    pub output: PathBuf,
    /// Overwrite the output file if it exists.
    #[arg(long)]
    pub force: bool,
    #[arg(long, value_enum, default_value_t = RendererChoice::Auto)]
    pub renderer: RendererChoice,
    #[command(flatten)]
    pub overrides: SceneOverrides,
    /// For the tests of the error path: the first GPU read-back fails.
    #[arg(long, hide = true)]
    pub fail_first_gpu_read_back: bool,
    /// RGBA output: the background transparent, the mesh opaque (never blended into the
    /// background at its silhouette), labels on their own opaque bars.
    #[arg(long)]
    pub transparent: bool,
}

impl SceneArgs {
    /// The backend `--renderer` asks for (with the test hook applied).
    pub fn backend(&self) -> Result<Backend> {
        let backend = Backend::new(self.renderer)?;
        Ok(if self.fail_first_gpu_read_back {
            backend.failing_first_read_back()
        } else {
            backend
        })
    }
}

#[derive(Args, Clone, Debug)]
pub struct RenderArgs {
    #[command(flatten)]
    pub scene: SceneArgs,
    /// Overrides `[shading] mode`.
    #[arg(long, value_enum)]
    pub mode: Option<ModeArg>,
    /// Draw with this GLSL vertex shader (the shader lab's; needs --fragment and a GPU).
    #[arg(
        long,
        value_name = "V.vert",
        requires = "fragment",
        conflicts_with = "mode"
    )]
    pub vertex: Option<PathBuf>,
    /// Draw with this GLSL fragment shader (needs --vertex).
    #[arg(long, value_name = "F.frag", requires = "vertex")]
    pub fragment: Option<PathBuf>,
}

#[derive(Args, Clone, Debug)]
pub struct CompareArgs {
    #[command(flatten)]
    pub scene: SceneArgs,
    /// Add a fourth panel with the analytic reference (sphere kinds and torus only).
    #[arg(long)]
    pub with_reference: bool,
}

#[derive(clap::Args)]
pub struct AnimateArgs {
    #[command(flatten)]
    pub scene: SceneArgs,
    #[arg(long, value_enum)]
    pub sweep: Sweep,
    /// Frames (orbit, light, shininess; the tessellation sweep has one per value).
    #[arg(long, default_value_t = 60)]
    pub frames: u32,
    /// Frames per second of the animation.
    #[arg(long, default_value_t = 30.0)]
    pub fps: f32,
    /// The sweep's first value (degrees, a tessellation value, or h).
    #[arg(long, allow_hyphen_values = true)]
    pub from: Option<f32>,
    /// The sweep's last value.
    #[arg(long, allow_hyphen_values = true)]
    pub to: Option<f32>,
    #[arg(long, value_enum, default_value_t = Layout::Compare)]
    pub layout: Layout,
    /// The mode of `--layout single`.
    #[arg(long, value_enum)]
    pub mode: Option<ModeArg>,
    /// Add the analytic reference as a fourth panel (compare layout).
    #[arg(long)]
    pub with_reference: bool,
    /// Add a "My shader" panel drawn by this GLSL vertex shader (the shader lab's; needs
    /// --fragment, the compare layout and a GPU).
    #[arg(long, value_name = "V.vert", requires = "fragment")]
    pub vertex: Option<PathBuf>,
    /// The fragment shader of --vertex.
    #[arg(long, value_name = "F.frag", requires = "vertex")]
    pub fragment: Option<PathBuf>,
    /// Video only: the full chroma without loss (H.264 4:4:4 at -qp 0, or lossless VP9)
    /// instead of the 4:2:0 that players and slide programs play; for analysis, not slides.
    #[arg(long)]
    pub lossless: bool,
}

impl AnimateArgs {
    #[must_use]
    pub fn animation(&self) -> Animation {
        Animation {
            sweep: self.sweep,
            frames: self.frames,
            fps: self.fps,
            from: self.from,
            to: self.to,
            layout: self.layout,
            with_reference: self.with_reference,
            transparent: self.scene.transparent,
            lab: None,
        }
    }
}

#[derive(clap::Args)]
pub struct ExplainArgs {
    /// The scene file (.toml).
    pub scene: PathBuf,
    /// The pixel: column X and row Y (row 0 at the top, centre at x + 0.5), as in the
    /// scene's image.
    #[arg(long, num_args = 2, value_names = ["X", "Y"], required = true)]
    pub pixel: Vec<u32>,
    /// Print one JSON object instead of text.
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub overrides: SceneOverrides,
}

#[derive(clap::Args, Clone, Debug)]
pub struct CheckArgs {
    /// The scene (.toml) to check on; optional with --exercise, which has its own.
    pub scene: Option<PathBuf>,
    /// The student's vertex shader (GLSL 4.50; shaders/glsl/shadelab.glsl is joined in front).
    #[arg(long, value_name = "V.vert", required_unless_present = "submissions")]
    pub vertex: Option<PathBuf>,
    /// The student's fragment shader.
    #[arg(long, value_name = "F.frag", required_unless_present = "submissions")]
    pub fragment: Option<PathBuf>,
    /// The built-in target: flat, gouraud, phong or blinn-phong (with --exercise: the
    /// exercise's).
    #[arg(long, value_name = "MODE", value_parser = LabTarget::from_name)]
    pub against: Option<LabTarget>,
    /// Take the scene and the target of exercise N (1 to 9).
    #[arg(long, value_name = "N")]
    pub exercise: Option<usize>,
    /// A folder with one subfolder per submission, each holding one .vert and one .frag.
    #[arg(long, value_name = "DIR", conflicts_with_all = ["vertex", "fragment"])]
    pub submissions: Option<PathBuf>,
    /// With --submissions: write the results as CSV here.
    #[arg(long, value_name = "OUT.csv", requires = "submissions")]
    pub csv: Option<PathBuf>,
    /// Overwrite the CSV file if it exists.
    #[arg(long)]
    pub force: bool,
    /// Print one JSON object (with --submissions: one per line).
    #[arg(long)]
    pub json: bool,
    /// The share of covered pixels within 1 code that counts as matching (0 to 1).
    #[arg(long, default_value_t = DEFAULT_THRESHOLD)]
    pub threshold: f64,
    /// Custom shaders need the GPU; `cpu` is refused with exit status 2.
    #[arg(long, value_enum, default_value_t = RendererChoice::Auto)]
    pub renderer: RendererChoice,
    #[command(flatten)]
    pub overrides: SceneOverrides,
}

#[derive(clap::Args)]
pub struct BenchArgs {
    /// One resolution (256x256) and 3 frames a configuration instead of three (256, 512,
    /// 1024) and 28, 14 and 7: 90 configurations instead of 270 with a GPU.
    #[arg(long)]
    pub quick: bool,
    /// Folder for the results (created if missing).
    #[arg(long, value_name = "DIR")]
    pub out: std::path::PathBuf,
    /// Replace the result files if they exist.
    #[arg(long)]
    pub force: bool,
}

#[derive(clap::Args)]
pub struct ViewCommandArgs {
    /// A scene (.toml) or a mesh (.obj); without it, the last session's setup.
    pub path: Option<std::path::PathBuf>,
    /// Take an in-app screenshot after --exit-after-frames frames, write it here, and exit.
    #[arg(long, value_name = "OUT.png")]
    pub screenshot: Option<std::path::PathBuf>,
    /// Exit after this many frames (with --screenshot: take it then).
    #[arg(long, value_name = "N")]
    pub exit_after_frames: Option<u64>,
    /// Overwrite the screenshot file if it exists.
    #[arg(long)]
    pub force: bool,
    /// Open lesson N of the Lessons menu (1 to 10).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..=10))]
    pub lesson: Option<u32>,
    /// Open the Shader lab on exercise N (1 to 9): its scene, target and starter shaders.
    #[arg(long, value_name = "N")]
    pub exercise: Option<usize>,
    /// Draw this GLSL vertex shader as "my shader" in the fourth panel (with --fragment).
    #[arg(long, value_name = "V.vert", requires = "fragment")]
    pub vertex: Option<std::path::PathBuf>,
    /// The fragment shader of --vertex.
    #[arg(long, value_name = "F.frag", requires = "vertex")]
    pub fragment: Option<std::path::PathBuf>,
    /// Print the median and 90th-percentile frame times when the run ends (with
    /// --exit-after-frames: a rerunnable measurement; the first tenth is warm-up).
    #[arg(long)]
    pub frame_stats: bool,
    /// Turn the camera by this many degrees every frame, as a steady orbit drag would (to
    /// measure frames in which every panel must be redrawn).
    #[arg(long, value_name = "DEG", allow_hyphen_values = true)]
    pub orbit_each_frame: Option<f32>,
    /// `cpu` draws the panels with shading-core's rasterizer (on an OpenGL window); `gpu`
    /// on the GPU, a software one too; `auto` on the GPU, or on a software adapter with the
    /// faster of the two, measured at start.
    #[arg(long, value_enum, default_value_t = RendererChoice::Auto)]
    pub renderer: RendererChoice,
    /// For the test of the crash report: panic in the frame after N frames.
    #[arg(long, value_name = "N", hide = true)]
    pub panic_after_frames: Option<u64>,
    /// For the test of the measurement at start on a software adapter: the CPU
    /// rasterizer's frames in it take MS milliseconds longer, as on a slower processor.
    #[arg(long, value_name = "MS", hide = true)]
    pub race_cpu_handicap_ms: Option<u64>,
    /// For the tests of the GPU fallback: a GPU error after N frames.
    #[arg(long, value_name = "N", hide = true)]
    pub gpu_error_after_frames: Option<u64>,
    /// For the soak run (tests/soak.sh): scripted input moves sliders, opens lessons,
    /// switches panels and meshes, frame after frame.
    #[arg(long, hide = true)]
    pub soak: bool,
    /// Export (Ctrl+S) into this folder with a fresh name, without a save dialog.
    #[arg(long, value_name = "DIR")]
    pub export_dir: Option<PathBuf>,
}

/// A `ValueEnum` for a type of the render path: its variants with their names and help.
macro_rules! value_enum {
    ($type:ty, $($variant:ident => $name:literal, $help:literal;)+) => {
        impl ValueEnum for $type {
            fn value_variants<'a>() -> &'a [Self] {
                &[$(Self::$variant),+]
            }

            fn to_possible_value(&self) -> Option<PossibleValue> {
                Some(match self {
                    $(Self::$variant => PossibleValue::new($name).help($help)),+
                })
            }
        }
    };
}

value_enum!(RendererChoice,
    Auto => "auto", "The GPU if an adapter is found, else the CPU rasterizer";
    Gpu => "gpu", "The GPU; an error if there is no usable adapter";
    Cpu => "cpu", "shading-core's CPU rasterizer";
);

value_enum!(Sweep,
    Orbit => "orbit", "The camera turns about its target (degrees; a full turn by default)";
    Light => "light", "The first light swings about the vertical axis through the target (degrees)";
    Tessellation => "tessellation", "The mesh's tessellation parameter, one frame per integer value";
    Shininess => "shininess", "The shininess h, logarithmically";
);

value_enum!(Layout,
    Compare => "compare", "Flat, Gouraud and Phong side by side, labelled (as `shadelab compare`)";
    Single => "single", "One mode (`--mode`, or the scene's)";
);
