//! What the teaching views' compute passes share: their source targets and read-back
//! buffers, recording a panel into a target, submitting and reading back with the errors
//! checked, bind group entries, pipelines from one module's entry points, and unpacking
//! the RGBA8 words they write.

use shading_core::image::Rgb8Image;
use shading_core::shading::ShadingOptions;

use crate::context::GpuError;
use crate::offscreen::{DEPTH_FORMAT, FrameDescription, OffscreenRenderer};
use crate::renderer::PipelineKey;

/// A colour texture with its depth buffer, that a render pass draws into and a compute
/// pass reads.
pub(crate) struct ColorTarget {
    pub view: wgpu::TextureView,
    depth_view: wgpu::TextureView,
}

impl ColorTarget {
    pub(crate) fn new(device: &wgpu::Device, format: wgpu::TextureFormat, w: u32, h: u32) -> Self {
        let texture = |label, format, usage| {
            device
                .create_texture(&wgpu::TextureDescriptor {
                    label: Some(label),
                    size: wgpu::Extent3d {
                        width: w,
                        height: h,
                        depth_or_array_layers: 1,
                    },
                    mip_level_count: 1,
                    sample_count: 1,
                    dimension: wgpu::TextureDimension::D2,
                    format,
                    usage,
                    view_formats: &[],
                })
                .create_view(&wgpu::TextureViewDescriptor::default())
        };
        Self {
            view: texture(
                "shadelab teaching source",
                format,
                wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING,
            ),
            depth_view: texture(
                "shadelab teaching depth",
                DEPTH_FORMAT,
                wgpu::TextureUsages::RENDER_ATTACHMENT,
            ),
        }
    }
}

/// A storage buffer a compute pass writes, and the buffer it is copied into to be read.
pub(crate) struct StorageReadback {
    pub storage: wgpu::Buffer,
    staging: wgpu::Buffer,
}

impl StorageReadback {
    pub(crate) fn new(device: &wgpu::Device, label: &str, bytes: u64) -> Self {
        let buffer = |usage| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size: bytes.max(4).next_multiple_of(4),
                usage,
                mapped_at_creation: false,
            })
        };
        Self {
            storage: buffer(
                wgpu::BufferUsages::STORAGE
                    | wgpu::BufferUsages::COPY_SRC
                    | wgpu::BufferUsages::COPY_DST,
            ),
            staging: buffer(wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ),
        }
    }

    pub(crate) fn copy(&self, encoder: &mut wgpu::CommandEncoder) {
        encoder.copy_buffer_to_buffer(&self.storage, 0, &self.staging, 0, self.storage.size());
    }
}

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
        let limit = self.context.max_texture_side();
        if !self.has_compute() {
            return Err(GpuError::Render(
                "this GPU has no compute shaders with storage buffers".into(),
            ));
        }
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
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("shadelab teaching source"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: &target.view,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT),
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: &target.depth_view,
                depth_ops: Some(wgpu::Operations {
                    load: wgpu::LoadOp::Clear(1.0),
                    store: wgpu::StoreOp::Store,
                }),
                stencil_ops: None,
            }),
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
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

/// A read-write storage buffer at `binding`, seen by compute.
pub(crate) fn storage_entry(binding: u32) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::COMPUTE,
        ty: wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Storage { read_only: false },
            has_dynamic_offset: false,
            min_binding_size: None,
        },
        count: None,
    }
}

/// A float texture read with `textureLoad` at `binding` (not filtered: float targets are
/// not filterable everywhere).
pub(crate) fn texture_entry(binding: u32) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::COMPUTE,
        ty: wgpu::BindingType::Texture {
            sample_type: wgpu::TextureSampleType::Float { filterable: false },
            view_dimension: wgpu::TextureViewDimension::D2,
            multisampled: false,
        },
        count: None,
    }
}

pub(crate) fn buffer_entry(binding: u32, buffer: &wgpu::Buffer) -> wgpu::BindGroupEntry<'_> {
    wgpu::BindGroupEntry {
        binding,
        resource: buffer.as_entire_binding(),
    }
}

pub(crate) fn texture_view_entry(
    binding: u32,
    view: &wgpu::TextureView,
) -> wgpu::BindGroupEntry<'_> {
    wgpu::BindGroupEntry {
        binding,
        resource: wgpu::BindingResource::TextureView(view),
    }
}

/// One compute pipeline per entry point of `source`, all with the bind group `layout`.
pub(crate) fn compute_pipelines<const N: usize>(
    device: &wgpu::Device,
    label: &str,
    source: &str,
    layout: &wgpu::BindGroupLayout,
    entry_points: [&str; N],
) -> [wgpu::ComputePipeline; N] {
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some(label),
        source: wgpu::ShaderSource::Wgsl(source.into()),
    });
    let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some(label),
        bind_group_layouts: &[Some(layout)],
        immediate_size: 0,
    });
    entry_points.map(|entry_point| {
        device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
            label: Some(entry_point),
            layout: Some(&pipeline_layout),
            module: &module,
            entry_point: Some(entry_point),
            compilation_options: Default::default(),
            cache: None,
        })
    })
}

/// An image from words packed `r | g << 8 | b << 16 | a << 24` (alpha dropped).
pub(crate) fn unpack_rgba8(words: &[u32], width: u32, height: u32) -> Rgb8Image {
    let pixels = words
        .iter()
        .take((width * height) as usize)
        .flat_map(|w| {
            let [r, g, b, _] = w.to_le_bytes();
            [r, g, b]
        })
        .collect();
    Rgb8Image {
        width,
        height,
        pixels,
    }
}

/// Bytes read back as 32-bit words.
pub(crate) fn words(bytes: &[u8]) -> Vec<u32> {
    bytemuck::pod_collect_to_vec(bytes)
}
