//! Offscreen rendering into the renderer's own colour and depth textures (`targets.rs`),
//! with read-back to memory (rows padded to 256 bytes on the GPU, unpadded here). The
//! targets are kept between frames of the same size, and where the device has timestamp
//! queries the render pass is timed on the GPU. The teaching passes
//! ([`crate::derivative::DerivativePass`], [`crate::error_map::ErrorMapPass`]) run with an
//! [`OffscreenRenderer`] they are handed.

use shading_core::color::{Gamma, encode_rgb8};
use shading_core::glam::Vec3;
use shading_core::image::Rgb8Image;
use shading_core::mesh::RenderMesh;
use shading_core::normal_error::NORMAL_ERROR_BACKGROUND;
use shading_core::shading::{ShadingMode, ShadingOptions};

use crate::compute::{ColorTarget, StorageReadback};
use crate::context::{GpuContext, GpuError};
use crate::frame::FrameDescription;
use crate::renderer::{DEPTH_FORMAT, MeshRenderer, OFFSCREEN_FORMAT, PassKind, PipelineKey};
use crate::targets::{PassTimer, Targets};

/// A GPU renderer for export and tests: a device, the mesh renderer and its mesh.
pub struct OffscreenRenderer {
    /// The device and queue it renders with, and the adapter's description.
    pub context: GpuContext,
    /// The mesh renderer, drawing into the offscreen targets.
    pub renderer: MeshRenderer,
    targets: Option<Targets>,
    timer: Option<PassTimer>,
    /// The GPU time of the last frame's render pass, when the device has timestamps.
    pub last_pass_ms: Option<f64>,
    /// Set by [`OffscreenRenderer::fail_next_read_back`] (tests only).
    pub(crate) fail_next_read_back: bool,
}

impl OffscreenRenderer {
    /// An offscreen renderer on `context`: 8-bit colour, a depth buffer, one sample per
    /// pixel, and the render pass timed where the device has timestamps.
    #[must_use]
    pub fn new(context: GpuContext) -> Self {
        let renderer = MeshRenderer::new(&context.device, OFFSCREEN_FORMAT, Some(DEPTH_FORMAT), 1);
        let timer = context
            .has_timestamps()
            .then(|| PassTimer::new(&context.device));
        Self {
            context,
            renderer,
            targets: None,
            timer,
            last_pass_ms: None,
            fail_next_read_back: false,
        }
    }

    /// Uploads the mesh every frame draws (see [`MeshRenderer::set_mesh`]).
    pub fn set_mesh(&mut self, mesh: &RenderMesh) {
        self.renderer.set_mesh(&self.context.device, mesh);
    }

    /// Makes the next read-back fail, as a lost device or a failed map would: for tests
    /// of the error path only.
    #[doc(hidden)]
    pub fn fail_next_read_back(&mut self) {
        self.fail_next_read_back = true;
    }

    /// Renders one frame of a mode (the reference ray-casts the mesh's exact surface) and
    /// reads it back. A size beyond the
    /// device's texture limit, a validation or out-of-memory error, a failed poll or a
    /// failed read-back is an error, never a black image.
    pub fn render(
        &mut self,
        frame: &FrameDescription<'_>,
        options: &ShadingOptions,
        width: u32,
        height: u32,
    ) -> Result<Rgb8Image, GpuError> {
        self.render_with_coverage(frame, options, width, height)
            .map(|(image, _)| image)
    }

    /// [`OffscreenRenderer::render`], and which pixels the mesh (or the exact surface)
    /// covers: the target is cleared to alpha 0 and the shaders write alpha 1.
    pub fn render_with_coverage(
        &mut self,
        frame: &FrameDescription<'_>,
        options: &ShadingOptions,
        width: u32,
        height: u32,
    ) -> Result<(Rgb8Image, Vec<bool>), GpuError> {
        self.render_pass(
            frame,
            options,
            PipelineKey::for_options(options),
            width,
            height,
        )
    }

    /// The normal-error view of the mesh (see `shaders/normal_error.wgsl`), as shading-core's
    /// `render_normal_error` draws it.
    pub fn render_normal_error(
        &mut self,
        frame: &FrameDescription<'_>,
        options: &ShadingOptions,
        width: u32,
        height: u32,
    ) -> Result<Rgb8Image, GpuError> {
        // The view's own background, written as display values like its ramp.
        let background = NORMAL_ERROR_BACKGROUND.map(|c| f32::from(c) / 255.0);
        let frame = FrameDescription {
            gamma: Gamma::None,
            background: Vec3::from_array(background),
            ..*frame
        };
        self.render_pass(
            &frame,
            options,
            PipelineKey::normal_error(options),
            width,
            height,
        )
        .map(|(image, _)| image)
    }

    /// Makes the lab program `id` (see [`MeshRenderer::set_program`]). Set programs before
    /// the mesh, or set the mesh again: the first program makes uploads carry the lab
    /// programs' vertex normals.
    pub fn set_program(
        &mut self,
        id: u64,
        program: &crate::glsl::ShaderProgram,
    ) -> Result<(), GpuError> {
        self.renderer.set_program(&self.context.device, id, program)
    }

    /// Renders one frame with the lab program `id` in place of the mode's shaders (the
    /// same uniforms, target, depth and culling) and reads it back with its coverage.
    pub fn render_lab(
        &mut self,
        frame: &FrameDescription<'_>,
        options: &ShadingOptions,
        id: u64,
        width: u32,
        height: u32,
    ) -> Result<(Rgb8Image, Vec<bool>), GpuError> {
        if !self.renderer.has_program(id) {
            return Err(GpuError::Render(format!(
                "no shader lab program {id} was set"
            )));
        }
        if self.renderer.needs_lab_upload() {
            return Err(GpuError::Render(
                "the mesh was uploaded before the first shader lab program: set it again".into(),
            ));
        }
        self.render_pass(frame, options, PipelineKey::lab(id, options), width, height)
    }

    fn render_pass(
        &mut self,
        frame: &FrameDescription<'_>,
        options: &ShadingOptions,
        key: PipelineKey,
        width: u32,
        height: u32,
    ) -> Result<(Rgb8Image, Vec<bool>), GpuError> {
        let (width, height) = (width.max(1), height.max(1));
        let needs_surface = match key.pass {
            PassKind::NormalError => true,
            PassKind::Shade => options.mode == ShadingMode::Reference,
            PassKind::Lab(_) => false,
        };
        self.check_frame(width, height, needs_surface)?;
        let device = self.context.device.clone();
        let out_of_memory = device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
        let validation = device.push_error_scope(wgpu::ErrorFilter::Validation);
        self.encode_and_submit(frame, options, key, width, height);
        let read = self.read_back(width, height);
        let errors = [validation, out_of_memory]
            .map(|scope| pollster::block_on(scope.pop()).map(|e| e.to_string()));
        if let Some(error) = errors.into_iter().flatten().next() {
            return Err(GpuError::Render(error));
        }
        read
    }

    /// Records the render pass (and the timestamp and read-back copies) and submits it.
    fn encode_and_submit(
        &mut self,
        frame: &FrameDescription<'_>,
        options: &ShadingOptions,
        key: PipelineKey,
        width: u32,
        height: u32,
    ) {
        let device = &self.context.device;
        let queue = &self.context.queue;
        let uniforms = frame.uniforms(options, width as f32 / height as f32);
        self.renderer.ensure_panels(device, 1);
        self.renderer.write_panel(queue, 0, &uniforms);
        self.renderer.prepare_pipeline(device, key);
        let targets = match &mut self.targets {
            Some(t) if t.size == (width, height) => t,
            slot => slot.insert(Targets::new(device, width, height)),
        };
        // The clear colour is the background, encoded as the shaders encode.
        let [r, g, b] = encode_rgb8(frame.background, frame.gamma).map(|c| f64::from(c) / 255.0);
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("shadelab offscreen"),
        });
        {
            let timestamps = self
                .timer
                .as_ref()
                .map(|t| wgpu::RenderPassTimestampWrites {
                    query_set: &t.queries,
                    beginning_of_pass_write_index: Some(0),
                    end_of_pass_write_index: Some(1),
                });
            // Alpha 0: the shaders write 1 where they draw (the coverage).
            let mut pass = begin_cleared_pass(
                &mut encoder,
                "shadelab offscreen",
                [&targets.color_view, &targets.depth_view],
                wgpu::Color { r, g, b, a: 0.0 },
                timestamps,
            );
            self.renderer.draw(&mut pass, 0, key);
        }
        if let Some(t) = &self.timer {
            encoder.resolve_query_set(&t.queries, 0..2, &t.resolved, 0);
            encoder.copy_buffer_to_buffer(&t.resolved, 0, &t.readback, 0, t.resolved.size());
        }
        encoder.copy_texture_to_buffer(
            wgpu::TexelCopyTextureInfo {
                texture: &targets.color,
                mip_level: 0,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            wgpu::TexelCopyBufferInfo {
                buffer: &targets.readback,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(targets.padded_row),
                    rows_per_image: Some(height),
                },
            },
            targets.color.size(),
        );
        queue.submit([encoder.finish()]);
    }

    /// Maps the read-back buffer (and the timestamps), waits for the GPU, and unpads the
    /// rows into an image.
    fn read_back(&mut self, width: u32, height: u32) -> Result<(Rgb8Image, Vec<bool>), GpuError> {
        let failed =
            |why: String| GpuError::Render(format!("reading the frame back failed: {why}"));
        let Some(targets) = &self.targets else {
            return Err(failed("no frame was rendered".into()));
        };
        let slice = targets.readback.slice(..);
        let (sender, receiver) = std::sync::mpsc::channel();
        slice.map_async(wgpu::MapMode::Read, move |result| {
            let _ = sender.send(result);
        });
        let (time_sender, time_receiver) = std::sync::mpsc::channel();
        if let Some(t) = &self.timer {
            t.readback
                .slice(..)
                .map_async(wgpu::MapMode::Read, move |result| {
                    let _ = time_sender.send(result);
                });
        }
        let polled = self
            .context
            .device
            .poll(wgpu::PollType::wait_indefinitely())
            .map_err(|e| failed(format!("waiting for the GPU: {e}")));
        self.last_pass_ms = None;
        if let (Some(t), Ok(Ok(()))) = (&self.timer, time_receiver.try_recv()) {
            if let Ok(data) = t.readback.slice(..).get_mapped_range() {
                let ticks: &[u64] = bytemuck::cast_slice(&data);
                let ns = ticks[1].saturating_sub(ticks[0]) as f64
                    * f64::from(self.context.queue.get_timestamp_period());
                self.last_pass_ms = Some(ns / 1e6);
            }
            t.readback.unmap();
        }
        let mapped = match receiver.try_recv() {
            Ok(Ok(())) => Ok(()),
            Ok(Err(e)) => Err(failed(e.to_string())),
            Err(_) => Err(failed("the GPU did not finish the copy".into())),
        };
        let is_mapped = mapped.is_ok();
        let injected = std::mem::take(&mut self.fail_next_read_back);
        let result = polled.and(mapped).and_then(|()| {
            if injected {
                return Err(failed("injected for a test".into()));
            }
            let data = slice
                .get_mapped_range()
                .map_err(|e| failed(e.to_string()))?;
            let mut pixels = Vec::with_capacity((width * height * 3) as usize);
            let mut coverage = Vec::with_capacity((width * height) as usize);
            for row in data
                .chunks_exact(targets.padded_row as usize)
                .take(height as usize)
            {
                for rgba in row[..(width * 4) as usize].chunks_exact(4) {
                    pixels.extend_from_slice(&rgba[..3]);
                    coverage.push(rgba[3] > 127);
                }
            }
            Ok((pixels, coverage))
        });
        if is_mapped {
            targets.readback.unmap();
        }
        let (pixels, coverage) = result?;
        Ok((
            Rgb8Image {
                width,
                height,
                pixels,
            },
            coverage,
        ))
    }
}

/// What the teaching passes ([`crate::derivative`], [`crate::error_map`]) use: drawing a
/// panel into their own target, and submitting and reading back their buffers.
impl OffscreenRenderer {
    /// Whether the device runs compute shaders with storage buffers (not on WebGL2): the
    /// teaching views need them.
    #[must_use]
    pub fn has_compute(&self) -> bool {
        let limits = self.context.device.limits();
        limits.max_storage_buffers_per_shader_stage >= 4
            && limits.max_compute_invocations_per_workgroup >= 64
    }

    /// Checks what a teaching view needs: compute, a size within the device's limit and,
    /// where `needs_surface`, the mesh's exact surface.
    pub(crate) fn check_teaching_view(
        &self,
        width: u32,
        height: u32,
        needs_surface: bool,
    ) -> Result<(), GpuError> {
        if !self.has_compute() {
            return Err(GpuError::Render(
                "this GPU has no compute shaders with storage buffers".into(),
            ));
        }
        self.check_frame(width, height, needs_surface)
    }

    /// Checks what any frame needs: a size within the device's limit and, where
    /// `needs_surface`, the mesh's exact surface.
    fn check_frame(&self, width: u32, height: u32, needs_surface: bool) -> Result<(), GpuError> {
        let limit = self.context.max_texture_side();
        if needs_surface && !self.renderer.has_surface() {
            return Err(GpuError::Render(
                "the reference needs a mesh with an exact surface (the sphere kinds, the torus)"
                    .into(),
            ));
        }
        if width > limit || height > limit {
            return Err(GpuError::Render(format!(
                "{width}x{height} is larger than this GPU's limit of {limit} pixels a side"
            )));
        }
        Ok(())
    }

    /// Records a render pass of `key` into `target`, cleared to transparent black: alpha 1
    /// where the mesh (or the exact surface) is drawn, 0 elsewhere. `panel` picks the
    /// uniform buffer, so that several passes can be recorded before one submit.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn encode_pass_into(
        &mut self,
        encoder: &mut wgpu::CommandEncoder,
        target: &ColorTarget,
        frame: &FrameDescription<'_>,
        options: &ShadingOptions,
        key: PipelineKey,
        panel: usize,
        aspect: f32,
    ) {
        let device = &self.context.device;
        self.renderer.ensure_panels(device, panel + 1);
        self.renderer
            .write_panel(&self.context.queue, panel, &frame.uniforms(options, aspect));
        self.renderer.prepare_pipeline(device, key);
        let mut pass = begin_cleared_pass(
            encoder,
            "shadelab teaching source",
            [&target.view, &target.depth_view],
            wgpu::Color::TRANSPARENT,
            None,
        );
        self.renderer.draw(&mut pass, panel, key);
    }

    /// Submits `encoder` (which must have copied each buffer with
    /// [`StorageReadback::copy`]), waits, and returns the buffers' bytes. Validation and
    /// out-of-memory errors of everything since `scopes` were pushed, a failed poll and a
    /// failed map are errors.
    pub(crate) fn submit_and_read(
        &mut self,
        scopes: [wgpu::ErrorScopeGuard; 2],
        encoder: wgpu::CommandEncoder,
        buffers: &[&StorageReadback],
    ) -> Result<Vec<Vec<u8>>, GpuError> {
        let failed = |why: String| GpuError::Render(format!("reading the view back failed: {why}"));
        self.context.queue.submit([encoder.finish()]);
        let receivers: Vec<_> = buffers
            .iter()
            .map(|b| {
                let (sender, receiver) = std::sync::mpsc::channel();
                b.staging
                    .slice(..)
                    .map_async(wgpu::MapMode::Read, move |result| {
                        let _ = sender.send(result);
                    });
                receiver
            })
            .collect();
        let polled = self
            .context
            .device
            .poll(wgpu::PollType::wait_indefinitely())
            .map(|_| ())
            .map_err(|e| failed(format!("waiting for the GPU: {e}")));
        let injected = std::mem::take(&mut self.fail_next_read_back);
        let mut out = Vec::new();
        let mut result = polled;
        for (buffer, receiver) in buffers.iter().zip(receivers) {
            match receiver.try_recv() {
                Ok(Ok(())) => {
                    if result.is_ok() {
                        match buffer.staging.slice(..).get_mapped_range() {
                            Ok(data) => out.push(data.to_vec()),
                            Err(e) => result = Err(failed(e.to_string())),
                        }
                    }
                    buffer.staging.unmap();
                }
                Ok(Err(e)) => result = result.and(Err(failed(e.to_string()))),
                Err(_) => {
                    result = result.and(Err(failed("the GPU did not finish the copy".into())));
                }
            }
        }
        let [validation, out_of_memory] = scopes;
        let errors = [validation, out_of_memory]
            .map(|scope| pollster::block_on(scope.pop()).map(|e| e.to_string()));
        if let Some(error) = errors.into_iter().flatten().next() {
            return Err(GpuError::Render(error));
        }
        if injected {
            return Err(failed("injected for a test".into()));
        }
        result.map(|()| out)
    }

    /// Pushes the error scopes [`OffscreenRenderer::submit_and_read`] pops.
    pub(crate) fn push_error_scopes(&self) -> [wgpu::ErrorScopeGuard; 2] {
        let device = &self.context.device;
        let out_of_memory = device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
        let validation = device.push_error_scope(wgpu::ErrorFilter::Validation);
        [validation, out_of_memory]
    }
}

/// A render pass into a colour and a depth view (`[colour, depth]`), cleared to `clear` and
/// depth 1, both kept.
fn begin_cleared_pass<'e>(
    encoder: &'e mut wgpu::CommandEncoder,
    label: &str,
    [color, depth]: [&wgpu::TextureView; 2],
    clear: wgpu::Color,
    timestamp_writes: Option<wgpu::RenderPassTimestampWrites<'_>>,
) -> wgpu::RenderPass<'e> {
    encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: Some(label),
        color_attachments: &[Some(wgpu::RenderPassColorAttachment {
            view: color,
            depth_slice: None,
            resolve_target: None,
            ops: wgpu::Operations {
                load: wgpu::LoadOp::Clear(clear),
                store: wgpu::StoreOp::Store,
            },
        })],
        depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
            view: depth,
            depth_ops: Some(wgpu::Operations {
                load: wgpu::LoadOp::Clear(1.0),
                store: wgpu::StoreOp::Store,
            }),
            stencil_ops: None,
        }),
        timestamp_writes,
        occlusion_query_set: None,
        multiview_mask: None,
    })
}
