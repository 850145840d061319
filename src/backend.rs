//! The one render path from a scene to an image: [`Backend::render`], on the GPU
//! (shading-gpu, on whatever adapter wgpu finds, lavapipe included) or with the CPU
//! rasterizer of shading-core. `shadelab render` and `compare`, the viewer's CPU panels and
//! the viewer's exports all call it. It draws the scene in render space (a floating
//! origin, [`Scene::in_render_space`]), as [`PreparedMesh::new`] builds the mesh. The
//! analytic reference is ray-cast by whichever draws (`shaders/reference.wgsl` on the GPU).

use crate::compose::LabelledPanel;
use anyhow::{Context, Result, anyhow, bail};
use shading_core::caption::panel_caption;
use shading_core::derivative::{derivative_caption, derivative_view};
use shading_core::error_map::error_heatmap;
use shading_core::image::Rgb8Image;
use shading_core::metrics::Comparison;
use shading_core::raster::Visibility;
use shading_core::render::{PreparedMesh, render_cpu, render_cpu_rgb8_shared, render_cpu_shared};
use shading_core::scene::Scene;
use shading_core::shading::{ShadingMode, ShadingOptions};
use shading_gpu::{DerivativePass, ErrorMapPass, FrameDescription, GpuContext, OffscreenRenderer};

/// What draws: the command line's `--renderer` (its parser is in `cli::args`, native only).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum RendererChoice {
    /// The GPU if an adapter is found, else the CPU rasterizer.
    #[default]
    Auto,
    /// The GPU; an error if there is no usable adapter.
    Gpu,
    /// shading-core's CPU rasterizer.
    Cpu,
}

pub struct Backend {
    gpu: Option<OffscreenRenderer>,
    /// The generation of the mesh on the GPU ([`Backend::use_mesh`]).
    uploaded: Option<u64>,
    /// One line for the user: what renders, and why.
    pub description: String,
    /// The CPU rasterizer's last coverage pass: its buffers are reused by the next, which
    /// shades from it when sharing is on ([`Backend::share_visibility`]) and the geometry
    /// is the same.
    visibility: Option<Visibility>,
    share_visibility: bool,
    /// The generation of the shader lab program set on the GPU ([`Backend::render_program`]).
    lab_generation: Option<u64>,
    /// The teaching views' GPU passes (their pipelines, made on first use).
    derivative_pass: DerivativePass,
    error_map_pass: ErrorMapPass,
}

impl Backend {
    /// The backend `choice` asks for: the GPU if one is found (and asked for), else the CPU
    /// rasterizer, which `description` then names with the reason.
    pub fn new(choice: RendererChoice) -> Result<Self> {
        if choice == RendererChoice::Cpu {
            return Ok(Self::cpu());
        }
        match GpuContext::new_headless() {
            Ok(context) => Ok(Self::with_context(context)),
            Err(e) if choice == RendererChoice::Gpu => bail!("--renderer gpu: {e}"),
            Err(e) => Ok(Self {
                description: format!("CPU rasterizer ({e})"),
                ..Self::cpu()
            }),
        }
    }

    /// shading-core's CPU rasterizer.
    #[must_use]
    pub fn cpu() -> Self {
        Self {
            gpu: None,
            uploaded: None,
            description: "CPU rasterizer (shading-core)".into(),
            visibility: None,
            share_visibility: false,
            lab_generation: None,
            derivative_pass: DerivativePass::default(),
            error_map_pass: ErrorMapPass::default(),
        }
    }

    /// The GPU of an existing device (the viewer's).
    #[must_use]
    pub fn with_context(context: GpuContext) -> Self {
        let description = format!("GPU: {}", context.adapter);
        Self {
            gpu: Some(OffscreenRenderer::new(context)),
            uploaded: None,
            description,
            visibility: None,
            share_visibility: false,
            lab_generation: None,
            derivative_pass: DerivativePass::default(),
            error_map_pass: ErrorMapPass::default(),
        }
    }

    /// With sharing on, the CPU rasterizer keeps each frame's coverage pass (triangle and
    /// depth per pixel) and shades the next frame from it when the geometry is the same
    /// (the same clip-space vertices, triangles, size and culling): the flat, Gouraud and
    /// Phong panels of one view, or a panel whose lights or material changed. Off by
    /// default, so that a benchmark's repeated frames each pay for their own (in the same
    /// buffers, as the GPU's frames draw into the same textures).
    pub fn share_visibility(&mut self, on: bool) {
        self.share_visibility = on;
        if let Some(kept) = &mut self.visibility {
            kept.forget();
        }
    }

    /// This backend with [`Backend::share_visibility`] on: for callers that draw several
    /// panels of one view, or a sequence of views.
    #[must_use]
    pub fn sharing_visibility(mut self) -> Self {
        self.share_visibility(true);
        self
    }

    #[must_use]
    pub fn is_gpu(&self) -> bool {
        self.gpu.is_some()
    }

    /// The GPU's own time for the last frame's render pass (timestamp queries), where the
    /// adapter has them; `None` on the CPU rasterizer.
    #[must_use]
    pub fn last_gpu_pass_ms(&self) -> Option<f64> {
        self.gpu.as_ref().and_then(|g| g.last_pass_ms)
    }

    /// Uploads the mesh to the GPU (once per mesh).
    pub fn set_mesh(&mut self, prepared: &PreparedMesh) {
        if let Some(gpu) = &mut self.gpu {
            gpu.set_mesh(&prepared.render_mesh);
        }
        self.uploaded = None;
    }

    /// Uploads the mesh unless the one of this `generation` (a caller's count of its mesh
    /// changes) is there already.
    pub fn use_mesh(&mut self, prepared: &PreparedMesh, generation: u64) {
        if self.uploaded != Some(generation) {
            self.set_mesh(prepared);
            self.uploaded = Some(generation);
        }
    }

    /// Renders one panel of `scene` (as written, or already in render space) with `options`.
    /// `prepared` is [`PreparedMesh::new`] of the scene; call [`Backend::set_mesh`] with it
    /// first.
    pub fn render(
        &mut self,
        scene: &Scene,
        prepared: &PreparedMesh,
        options: &ShadingOptions,
        width: u32,
        height: u32,
    ) -> Result<Rgb8Image> {
        self.render_image(scene, prepared, options, width, height, false)
            .map(|(image, _)| image)
    }

    /// [`Backend::render`], and which pixels the mesh (or the exact surface) covers, as the
    /// renderer that drew them says (for transparent output: no pixel of the background
    /// is kept as opaque, none of the mesh is dropped).
    pub fn render_with_coverage(
        &mut self,
        scene: &Scene,
        prepared: &PreparedMesh,
        options: &ShadingOptions,
        width: u32,
        height: u32,
    ) -> Result<(Rgb8Image, Vec<bool>)> {
        self.render_image(scene, prepared, options, width, height, true)
            .map(|(image, coverage)| (image, coverage.unwrap_or_default()))
    }

    /// The image, and with `coverage` its coverage (the GPU reads it back either way; the
    /// CPU rasterizer finds it only when asked).
    fn render_image(
        &mut self,
        scene: &Scene,
        prepared: &PreparedMesh,
        options: &ShadingOptions,
        width: u32,
        height: u32,
        coverage: bool,
    ) -> Result<(Rgb8Image, Option<Vec<bool>>)> {
        let scene = &scene.in_render_space();
        let no_surface = needs_cpu_reference(options, prepared);
        match &mut self.gpu {
            Some(gpu) if !no_surface => {
                let limit = gpu.context.max_texture_side();
                if width > limit || height > limit {
                    bail!(
                        "{width}x{height} is larger than this GPU's limit of {limit} pixels a side (try --renderer cpu)"
                    );
                }
                let lighting = scene.lighting();
                let frame = FrameDescription::from_scene(scene, &lighting);
                let (image, mask) = gpu.render_with_coverage(&frame, options, width, height)?;
                Ok((image, Some(mask)))
            }
            _ => {
                if let Some(gpu) = &mut self.gpu {
                    gpu.last_pass_ms = None;
                }
                Ok(render_cpu_rgb8_shared(
                    scene,
                    prepared,
                    options,
                    width,
                    height,
                    self.cpu_visibility(),
                    coverage,
                )?)
            }
        }
    }

    /// The CPU rasterizer's kept coverage pass, for whatever the CPU draws next: forgotten
    /// first unless sharing is on ([`Backend::share_visibility`]).
    pub fn cpu_visibility(&mut self) -> &mut Option<Visibility> {
        if !self.share_visibility
            && let Some(kept) = &mut self.visibility
        {
            kept.forget();
        }
        &mut self.visibility
    }

    /// Makes the shader lab program `id` on the GPU. Without a GPU (or with the CPU
    /// rasterizer chosen) this is an error that says so: a student's GLSL runs only on a GPU
    /// adapter (lavapipe counts). Call before [`Backend::set_mesh`], or set the mesh again.
    pub fn set_program(&mut self, id: u64, program: &shading_gpu::ShaderProgram) -> Result<()> {
        let Some(gpu) = &mut self.gpu else {
            bail!(
                "custom shaders need a GPU adapter (lavapipe, Mesa's software Vulkan, counts); this run draws with the {}",
                self.description
            );
        };
        gpu.set_program(id, program)?;
        self.uploaded = None;
        self.lab_generation = None;
        Ok(())
    }

    /// [`Backend::render_lab`] with the viewer's program `lab` (set on the GPU when its
    /// generation changed; the mesh is set again then), and its coverage.
    pub fn render_program(
        &mut self,
        scene: &Scene,
        prepared: &PreparedMesh,
        lab: &crate::lab::LabProgramRef,
        width: u32,
        height: u32,
    ) -> Result<(Rgb8Image, Vec<bool>)> {
        if self.lab_generation != Some(lab.generation) {
            self.set_program(crate::lab::CHECK_PROGRAM_ID, &lab.program)?;
            self.set_mesh(prepared);
            self.lab_generation = Some(lab.generation);
        }
        self.render_lab(
            scene,
            &scene.shading,
            crate::lab::CHECK_PROGRAM_ID,
            width,
            height,
        )
    }

    /// Renders one panel of `scene` with the shader lab program `id` in place of the mode's
    /// shaders, and its coverage.
    pub fn render_lab(
        &mut self,
        scene: &Scene,
        options: &ShadingOptions,
        id: u64,
        width: u32,
        height: u32,
    ) -> Result<(Rgb8Image, Vec<bool>)> {
        let scene = &scene.in_render_space();
        let Some(gpu) = &mut self.gpu else {
            bail!("custom shaders need a GPU adapter");
        };
        let lighting = scene.lighting();
        let frame = FrameDescription::from_scene(scene, &lighting);
        Ok(gpu.render_lab(&frame, options, id, width, height)?)
    }

    /// Makes the first GPU read-back fail: a test hook for the error path (the command
    /// line's hidden `--fail-first-gpu-read-back`). Nothing happens on the CPU.
    #[must_use]
    pub fn failing_first_read_back(mut self) -> Self {
        if let Some(gpu) = &mut self.gpu {
            gpu.fail_next_read_back();
        }
        self
    }

    /// The GPU, where it can draw the teaching views (compute shaders; not on WebGL2).
    fn teaching_gpu(gpu: &mut Option<OffscreenRenderer>) -> Option<&mut OffscreenRenderer> {
        gpu.as_mut().filter(|gpu| gpu.has_compute())
    }

    /// The derivative view of the panel `options` draw (shading-core's `derivative_view`;
    /// on the GPU `shaders/derivative.wgsl`) and its caption.
    pub fn derivative(
        &mut self,
        scene: &Scene,
        prepared: &PreparedMesh,
        options: &ShadingOptions,
        width: u32,
        height: u32,
    ) -> Result<(Rgb8Image, String)> {
        let scene = &scene.in_render_space();
        let no_surface = needs_cpu_reference(options, prepared);
        if let Some(gpu) = Self::teaching_gpu(&mut self.gpu).filter(|_| !no_surface) {
            let lighting = scene.lighting();
            let frame = FrameDescription::from_scene(scene, &lighting);
            let view = self
                .derivative_pass
                .render(gpu, &frame, options, width, height)?;
            return Ok((view.image, derivative_caption(view.scale)));
        }
        // From the panels' shared coverage pass where it is kept (the panel it derives from).
        let fb = render_cpu_shared(
            scene,
            prepared,
            options,
            width,
            height,
            self.cpu_visibility(),
        )?;
        let view = derivative_view(&fb, scene.lighting.gamma);
        let caption = view.caption();
        Ok((view.image, caption))
    }

    /// The error map of the panel `options` draw against the reference
    /// (shading-core's `ErrorMap` and `compare`; on the GPU `shaders/error_map.wgsl`).
    pub fn error_map(
        &mut self,
        scene: &Scene,
        prepared: &PreparedMesh,
        options: &ShadingOptions,
        width: u32,
        height: u32,
    ) -> Result<(Rgb8Image, Comparison)> {
        let scene = &scene.in_render_space();
        if !prepared.has_reference() {
            bail!(
                "the error map needs a mesh with an exact surface (the sphere kinds, the torus, the teapot)"
            );
        }
        if let Some(gpu) =
            Self::teaching_gpu(&mut self.gpu).filter(|_| prepared.render_mesh.analytic.is_some())
        {
            let lighting = scene.lighting();
            let frame = FrameDescription::from_scene(scene, &lighting);
            let map = self
                .error_map_pass
                .render(gpu, &frame, options, width, height)?;
            return Ok((map.image, map.comparison));
        }
        let exact = ShadingOptions {
            mode: ShadingMode::Reference,
            ..*options
        };
        // The panel's own image, from the panels' shared coverage pass where it is kept.
        let (test, test_coverage) = render_cpu_rgb8_shared(
            scene,
            prepared,
            options,
            width,
            height,
            self.cpu_visibility(),
            true,
        )?;
        let reference = render_cpu(scene, prepared, &exact, width, height)?;
        let reference_image = reference.to_rgb8(scene.lighting.gamma, scene.image.background);
        Ok(error_heatmap(
            &test,
            &test_coverage.unwrap_or_default(),
            &reference_image,
            &reference.coverage_mask(),
        ))
    }
}

/// The reference of a mesh without an analytic surface (the teapot's patches) is drawn by
/// the CPU rasterizer: the GPU's reference pass ray-casts analytic surfaces only.
fn needs_cpu_reference(options: &ShadingOptions, prepared: &PreparedMesh) -> bool {
    options.mode == ShadingMode::Reference && prepared.render_mesh.analytic.is_none()
}

/// The scene's mesh built and prepared, each warning printed on stderr naming the mesh.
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
