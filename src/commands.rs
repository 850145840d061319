//! The command line's subcommands: `render` and `compare`.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result, anyhow, bail};
use clap::{Args, ValueEnum};
use shading_core::caption::panel_caption;
use shading_core::render::PreparedMesh;
use shading_core::scene::{MeshKind, Scene};
use shading_core::shading::{Interpolation, ShadingMode, ShadingOptions};

use crate::atomic_file::write_atomically;
use crate::backend::{Backend, RendererChoice};
use crate::compose::{LabelledPanel, compose, compose_alpha};
use crate::png_file::{Embedded, coverage_alpha, encode_png_with_alpha, read_embedded};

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

/// `--renderer auto|gpu|cpu`: the parser's view of the render path's [`RendererChoice`],
/// kept here so that the render path knows nothing of the command line.
impl ValueEnum for RendererChoice {
    fn value_variants<'a>() -> &'a [Self] {
        &[Self::Auto, Self::Gpu, Self::Cpu]
    }

    fn to_possible_value(&self) -> Option<clap::builder::PossibleValue> {
        Some(match self {
            Self::Auto => clap::builder::PossibleValue::new("auto")
                .help("The GPU if an adapter is found, else the CPU rasterizer"),
            Self::Gpu => clap::builder::PossibleValue::new("gpu")
                .help("The GPU; an error if there is no usable adapter"),
            Self::Cpu => {
                clap::builder::PossibleValue::new("cpu").help("shading-core's CPU rasterizer")
            }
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

/// A custom shader that cannot run: it does not compile, or there is no GPU. The command
/// line exits with status 2 for it.
#[derive(Debug)]
pub struct LabRefused(pub String);

impl std::fmt::Display for LabRefused {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for LabRefused {}

#[derive(Args, Clone, Debug)]
pub struct CompareArgs {
    #[command(flatten)]
    pub scene: SceneArgs,
    /// Add a fourth panel with the analytic reference (sphere kinds and torus only).
    #[arg(long)]
    pub with_reference: bool,
}

/// Loads the scene (from its file or a PNG) and applies the overrides.
pub fn load_scene(args: &SceneArgs) -> Result<(Scene, String)> {
    let (scene, command) = match (&args.scene, &args.from_png) {
        (_, Some(png)) => read_embedded(png)?,
        (Some(path), None) => (
            Scene::load(path).map_err(|e| anyhow!("{e}"))?,
            String::new(),
        ),
        (None, None) => bail!("give a scene file or --from-png"),
    };
    let origin = args
        .scene
        .as_deref()
        .or(args.from_png.as_deref())
        .unwrap_or(Path::new("scene"));
    let scene = args.overrides.apply(scene, origin)?;
    Ok((scene, command))
}

/// The scene as embedded in a PNG: an OBJ path made absolute, so `--from-png` works from
/// any folder.
pub fn embeddable(scene: &Scene) -> Scene {
    let mut embedded = scene.clone();
    if let (MeshKind::Obj, Some(path)) = (embedded.mesh.kind, &scene.mesh.path) {
        let full = scene.base_dir().join(path);
        embedded.mesh.path = Some(full.canonicalize().unwrap_or(full));
    }
    embedded
}

pub fn prepare(scene: &Scene) -> Result<PreparedMesh> {
    let prepared = PreparedMesh::new(scene).map_err(|e| anyhow!("{e}"))?;
    let name = scene.mesh.path.as_deref().map_or_else(
        || scene.mesh.kind.name().to_string(),
        |p| p.display().to_string(),
    );
    for warning in &prepared.warnings {
        eprintln!("warning: {name}: {warning}");
    }
    if scene.lights.len() > shading_gpu::uniforms::MAX_LIGHTS {
        eprintln!(
            "warning: the GPU evaluates the first {} of {} lights",
            shading_gpu::uniforms::MAX_LIGHTS,
            scene.lights.len()
        );
    }
    Ok(prepared)
}

pub fn check_output(args: &SceneArgs) -> Result<()> {
    if !args.force && args.output.exists() {
        bail!(
            "{}: already exists (use --force to overwrite)",
            args.output.display()
        );
    }
    Ok(())
}

/// Writes the output PNG of `render` or `compare`, with the scene embedded (RGBA where
/// `alpha` is given).
fn write_png(
    args: &SceneArgs,
    image: &shading_core::image::Rgb8Image,
    alpha: Option<&[u8]>,
    scene: &Scene,
    command: &str,
    description: String,
) -> Result<()> {
    let embedded = Embedded {
        scene_toml: embeddable(scene).to_toml_string(),
        command: command.into(),
        description,
    };
    write_atomically(
        &args.output,
        &encode_png_with_alpha(image, alpha, &embedded)?,
        args.force,
    )
}

/// The labelled panels of `shadelab compare`: flat, Gouraud and Phong (and the analytic
/// reference), each at the scene's image size, drawn by `backend` (its mesh set), and each
/// panel's coverage.
pub fn compare_panels(
    scene: &Scene,
    prepared: &PreparedMesh,
    backend: &mut Backend,
    with_reference: bool,
) -> Result<(Vec<LabelledPanel>, Vec<Vec<bool>>)> {
    let mut modes = ShadingMode::RASTERIZED.to_vec();
    if with_reference {
        if !prepared.has_reference() {
            bail!(
                "--with-reference: mesh kind `{}` has no exact surface",
                scene.mesh.kind.name()
            );
        }
        modes.push(ShadingMode::Reference);
    }
    let mut panels = Vec::new();
    let mut coverages = Vec::new();
    for mode in modes {
        let options = ShadingOptions {
            mode,
            ..scene.shading
        };
        let (image, coverage) = backend
            .render_with_coverage(
                scene,
                prepared,
                &options,
                scene.image.width,
                scene.image.height,
            )
            .with_context(|| format!("rendering the {} panel", mode.label()))?;
        let caption = panel_caption(&options, scene.lighting.model, false);
        panels.push(LabelledPanel {
            title: caption.title,
            subtitle: caption.subtitle,
            image,
        });
        coverages.push(coverage);
    }
    Ok((panels, coverages))
}

/// `shadelab render`.
pub fn render(args: &RenderArgs) -> Result<String> {
    check_output(&args.scene)?;
    let (mut scene, _) = load_scene(&args.scene)?;
    if let Some(mode) = args.mode {
        scene.shading.mode = mode.into();
    }
    // Rendered with a floating origin (in `Backend::render`); the file embeds the scene as
    // written.
    let prepared = prepare(&scene)?;
    if scene.shading.mode == ShadingMode::Reference && !prepared.has_reference() {
        bail!(
            "{}: the reference mode needs an exact surface (uv-sphere, icosphere, irregular-sphere, torus or teapot), not `{}`",
            args.scene
                .scene
                .as_deref()
                .unwrap_or(Path::new("scene"))
                .display(),
            scene.mesh.kind.name()
        );
    }
    if let (Some(vertex), Some(fragment)) = (&args.vertex, &args.fragment) {
        return render_lab(args, &scene, &prepared, vertex, fragment);
    }
    let mut backend = args.scene.backend()?;
    backend.set_mesh(&prepared);
    let (image, coverage) = backend.render_with_coverage(
        &scene,
        &prepared,
        &scene.shading,
        scene.image.width,
        scene.image.height,
    )?;
    let description = format!(
        "{} shading, {}",
        scene.shading.mode.label(),
        backend.description
    );
    let alpha = args.scene.transparent.then(|| coverage_alpha(&coverage));
    write_png(
        &args.scene,
        &image,
        alpha.as_deref(),
        &scene,
        "render",
        description,
    )?;
    Ok(format!(
        "wrote {} ({}x{}, {}, {})",
        args.scene.output.display(),
        image.width,
        image.height,
        scene.shading.mode.label(),
        backend.description
    ))
}

/// The refusal of a custom shader on a run without a GPU adapter.
fn needs_gpu(why: &str) -> LabRefused {
    LabRefused(format!(
        "custom shaders need a GPU adapter (lavapipe, Mesa's software Vulkan, counts): {why}"
    ))
}

/// A student's shaders read and compiled for `backend`, which must be a GPU: the program
/// (set on the GPU when first drawn) and its sources. A file that cannot be read is an
/// error naming it; a shader that does not compile, or no GPU, a [`LabRefused`].
pub fn lab_program(
    vertex: &Path,
    fragment: &Path,
    backend: &Backend,
) -> Result<crate::lab::LabProgramRef> {
    let read = |path: &Path| {
        std::fs::read_to_string(path).with_context(|| format!("{}: cannot read", path.display()))
    };
    let sources = crate::lab::LabSources {
        vertex: read(vertex)?,
        fragment: read(fragment)?,
    };
    let program = crate::lab::compile(&sources)
        .map_err(|e| LabRefused(crate::lab::located(&e, vertex, fragment)))?;
    if !backend.is_gpu() {
        return Err(needs_gpu(&backend.description).into());
    }
    Ok(crate::lab::LabProgramRef {
        generation: 1,
        program: std::sync::Arc::new(program),
        sources: std::sync::Arc::new(sources),
    })
}

/// `shadelab render --vertex V --fragment F`: the scene drawn by a shader lab program,
/// with both sources embedded in the PNG.
fn render_lab(
    args: &RenderArgs,
    scene: &Scene,
    prepared: &PreparedMesh,
    vertex: &Path,
    fragment: &Path,
) -> Result<String> {
    if args.scene.renderer == RendererChoice::Cpu {
        return Err(needs_gpu("--renderer cpu cannot run them").into());
    }
    let mut backend =
        Backend::new(RendererChoice::Gpu).map_err(|e| needs_gpu(&format!("{e:#}")))?;
    let lab = lab_program(vertex, fragment, &backend)?;
    let (image, coverage) =
        backend.render_program(scene, prepared, &lab, scene.image.width, scene.image.height)?;
    let description = format!(
        "custom shaders {} and {}, {}",
        vertex.display(),
        fragment.display(),
        backend.description
    );
    let alpha = args.scene.transparent.then(|| coverage_alpha(&coverage));
    let embedded = Embedded {
        scene_toml: embeddable(scene).to_toml_string(),
        command: "render".into(),
        description,
    };
    let bytes = crate::png_file::encode_png_with_text(
        &image,
        alpha.as_deref(),
        &embedded,
        &lab.png_text(),
    )?;
    write_atomically(&args.scene.output, &bytes, args.scene.force)?;
    Ok(format!(
        "wrote {} ({}x{}, custom shaders, {})",
        args.scene.output.display(),
        image.width,
        image.height,
        backend.description
    ))
}

/// `shadelab compare`.
pub fn compare(args: &CompareArgs) -> Result<String> {
    check_output(&args.scene)?;
    let (scene, _) = load_scene(&args.scene)?;
    let prepared = prepare(&scene)?;
    let mut backend = args.scene.backend()?.sharing_visibility();
    backend.set_mesh(&prepared);
    let (panels, coverages) = compare_panels(&scene, &prepared, &mut backend, args.with_reference)?;
    let image = compose(&panels);
    let description = format!(
        "flat, Gouraud and Phong side by side; {}",
        backend.description
    );
    let alpha = args
        .scene
        .transparent
        .then(|| compose_alpha(&panels, &coverages));
    write_png(
        &args.scene,
        &image,
        alpha.as_deref(),
        &scene,
        "compare",
        description,
    )?;
    Ok(format!(
        "wrote {} ({}x{}, {} panels, {})",
        args.scene.output.display(),
        image.width,
        image.height,
        panels.len(),
        backend.description
    ))
}
