//! `shadelab render` and `shadelab compare`, and what the subcommands that read a scene
//! share: loading it (from its file or a PNG), refusing to overwrite the output, and
//! compiling a shader lab program.

use std::path::Path;

use anyhow::{Context, Result, anyhow, bail};
use shading_core::render::PreparedMesh;
use shading_core::scene::Scene;
use shading_core::shading::ShadingMode;

use super::args::{CompareArgs, RenderArgs, SceneArgs};
use crate::atomic_file::write_atomically;
use crate::backend::{Backend, RendererChoice, compare_panels, prepare};
use crate::compose::{compose, compose_alpha};
use crate::png_file::{Embedded, coverage_alpha, embeddable, encode_png_with_alpha, read_embedded};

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
