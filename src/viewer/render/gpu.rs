//! Drawing a panel on the GPU: an egui paint callback that draws the mesh with
//! shading-gpu straight into egui's render pass (faster on lavapipe than showing a
//! separate texture). The mesh is uploaded once per change, each panel has its own
//! uniform buffer, and a slider change rewrites only that buffer.

use std::sync::Arc;

use eframe::egui;
use eframe::egui_wgpu::{self, CallbackResources, CallbackTrait, ScreenDescriptor};
use eframe::wgpu;
use shading_core::render::PreparedMesh;
use shading_core::scene::Scene;
use shading_gpu::{FrameDescription, FrameUniforms, MeshRenderer, PassKind, PipelineKey};

/// Lives in egui-wgpu's callback resources for the whole run.
pub struct ViewerGpu {
    pub renderer: MeshRenderer,
    /// The mesh generation last uploaded into each of the renderer's mesh slots (0: the
    /// scene's, shared; 1 to 4: panels with their own normals).
    pub generations: Vec<u64>,
    /// The generation of the Shader lab program set on the renderer, and why the last one
    /// could not be set.
    pub lab_generation: Option<u64>,
    pub lab_error: Option<String>,
}

impl ViewerGpu {
    #[must_use]
    pub fn new(render_state: &egui_wgpu::RenderState) -> Self {
        let renderer = MeshRenderer::new(
            &render_state.device,
            render_state.target_format,
            Some(wgpu::TextureFormat::Depth32Float),
            1,
        );
        Self {
            renderer,
            generations: Vec::new(),
            lab_generation: None,
            lab_error: None,
        }
    }
}

/// Plain data for one panel's draw.
pub struct PanelCallback {
    pub panel: usize,
    pub key: PipelineKey,
    pub uniforms: FrameUniforms,
    pub mesh: Arc<PreparedMesh>,
    pub generation: u64,
    /// The renderer's mesh slot this panel draws.
    pub mesh_slot: usize,
    /// A custom panel's program (its key's pass is `PassKind::Lab`).
    pub lab: Option<crate::lab::LabProgramRef>,
}

impl PanelCallback {
    /// Panel `panel` of `scene` (as written) in a viewport of `aspect`: the uniforms are
    /// made in render space by the function the offscreen renderer uses, so that the
    /// panel on screen is the image `shadelab render` writes.
    #[must_use]
    pub fn new(
        panel: usize,
        scene: &Scene,
        aspect: f32,
        pass: PassKind,
        mesh: Arc<PreparedMesh>,
        generation: u64,
        mesh_slot: usize,
    ) -> Self {
        let render_scene = scene.in_render_space();
        let lighting = render_scene.lighting();
        let frame = FrameDescription::from_scene(&render_scene, &lighting);
        Self {
            panel,
            key: match pass {
                PassKind::Shade => PipelineKey::for_options(&render_scene.shading),
                PassKind::NormalError => PipelineKey::normal_error(&render_scene.shading),
                PassKind::Lab(id) => PipelineKey::lab(id, &render_scene.shading),
            },
            uniforms: frame.uniforms(&render_scene.shading, aspect),
            mesh,
            generation,
            mesh_slot,
            lab: None,
        }
    }

    /// This callback drawing the Shader lab's program `lab` (its pass must be
    /// `PassKind::Lab`).
    #[must_use]
    pub fn with_lab(self, lab: Option<crate::lab::LabProgramRef>) -> Self {
        Self { lab, ..self }
    }
}

impl CallbackTrait for PanelCallback {
    fn prepare(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        _screen: &ScreenDescriptor,
        _encoder: &mut wgpu::CommandEncoder,
        resources: &mut CallbackResources,
    ) -> Vec<wgpu::CommandBuffer> {
        if let Some(gpu) = resources.get_mut::<ViewerGpu>() {
            if let (Some(lab), PassKind::Lab(id)) = (&self.lab, self.key.pass)
                && gpu.lab_generation != Some(lab.generation)
            {
                gpu.lab_generation = Some(lab.generation);
                gpu.lab_error = gpu
                    .renderer
                    .set_program(device, id, &lab.program)
                    .err()
                    .map(|e| e.to_string());
                if gpu.renderer.needs_lab_upload() {
                    // Uploaded before the first program: every slot again, with the
                    // programs' vertex normals.
                    gpu.generations.fill(u64::MAX);
                }
            }
            let slot = self.mesh_slot;
            if gpu.generations.len() <= slot {
                gpu.generations.resize(slot + 1, u64::MAX);
            }
            if gpu.generations[slot] != self.generation {
                gpu.renderer
                    .upload_mesh(device, slot, &self.mesh.render_mesh);
                gpu.generations[slot] = self.generation;
            }
            gpu.renderer.ensure_panels(device, 4);
            gpu.renderer.use_mesh_slot(self.panel, slot);
            gpu.renderer.write_panel(queue, self.panel, &self.uniforms);
            gpu.renderer.prepare_pipeline(device, self.key);
        }
        Vec::new()
    }

    fn paint(
        &self,
        _info: egui::PaintCallbackInfo,
        pass: &mut wgpu::RenderPass<'static>,
        resources: &CallbackResources,
    ) {
        if let Some(gpu) = resources.get::<ViewerGpu>() {
            gpu.renderer.draw(pass, self.panel, self.key);
        }
    }
}
