//! Offscreen rendering into the renderer's own colour and depth textures, with read-back
//! to memory (rows padded to 256 bytes on the GPU, unpadded here). The targets are kept
//! between frames of the same size, and where the device has timestamp queries the render
//! pass is timed on the GPU.

use shading_core::camera::Camera;
use shading_core::color::{Gamma, encode_rgb8};
use shading_core::glam::Vec3;
use shading_core::illumination::{Lighting, Material};
use shading_core::image::Rgb8Image;
use shading_core::mesh::RenderMesh;
use shading_core::normal_error::NORMAL_ERROR_BACKGROUND;
use shading_core::shading::{Interpolation, ShadingMode, ShadingOptions};

use crate::context::{GpuContext, GpuError};
use crate::renderer::{MeshRenderer, PassKind, PipelineKey};
use crate::uniforms::FrameUniforms;

/// The colour format of offscreen targets: the shaders write sRGB-encoded values into a
/// plain UNORM target, exactly as into egui's surface.
pub const OFFSCREEN_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// What one offscreen frame needs besides the mesh.
#[derive(Clone, Copy, Debug)]
pub struct FrameDescription<'a> {
    pub camera: &'a Camera,
    pub material: &'a Material,
    pub lighting: &'a Lighting,
    pub gamma: Gamma,
    /// Linear RGB.
    pub background: Vec3,
    /// The scene's `[mesh] scale` (world_from_object), for the shader lab's object space.
    pub object_scale: Vec3,
}

impl<'a> FrameDescription<'a> {
    /// The frame a scene describes; `lighting` is `scene.lighting()`, owned by the caller.
    #[must_use]
    pub fn from_scene(scene: &'a shading_core::scene::Scene, lighting: &'a Lighting) -> Self {
        Self {
            camera: &scene.camera,
            material: &scene.material,
            lighting,
            gamma: scene.lighting.gamma,
            background: scene.image.background,
            object_scale: scene.mesh.scale,
        }
    }

    /// The uniforms of this frame drawn with `options` into a target of `aspect` (width
    /// over height): the one place offscreen frames and the viewer's panels get them.
    #[must_use]
    pub fn uniforms(&self, options: &ShadingOptions, aspect: f32) -> FrameUniforms {
        FrameUniforms {
            affine: u32::from(options.interpolation == Interpolation::Affine),
            world_from_object: shading_core::glam::Mat4::from_scale(self.object_scale)
                .to_cols_array_2d(),
            ..FrameUniforms::new(
                self.camera,
                aspect,
                self.material,
                self.lighting,
                options.renormalize,
                self.gamma,
            )
        }
    }
}

/// A GPU renderer for export and tests: a device, the mesh renderer and its mesh.
pub struct OffscreenRenderer {
    pub context: GpuContext,
    pub renderer: MeshRenderer,
    targets: Option<Targets>,
    timer: Option<PassTimer>,
    /// The GPU time of the last frame's render pass, when the device has timestamps.
    pub last_pass_ms: Option<f64>,
    /// Set by [`OffscreenRenderer::fail_next_read_back`] (tests only).
    pub(crate) fail_next_read_back: bool,
    /// The teaching views' compute pipelines, made on first use.
    pub(crate) derivative: Option<crate::derivative::DerivativePipelines>,
    pub(crate) error_map: Option<crate::error_map::ErrorMapPipelines>,
}

/// The colour and depth textures and the read-back buffer of one size.
struct Targets {
    size: (u32, u32),
    color: wgpu::Texture,
    color_view: wgpu::TextureView,
    depth_view: wgpu::TextureView,
    readback: wgpu::Buffer,
    padded_row: u32,
}

/// Two timestamps around the render pass, resolved and read back with the image.
struct PassTimer {
    queries: wgpu::QuerySet,
    resolved: wgpu::Buffer,
    readback: wgpu::Buffer,
}

impl Targets {
    fn new(device: &wgpu::Device, width: u32, height: u32) -> Self {
        let size = wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        };
        let texture = |label, format, usage| {
            device.create_texture(&wgpu::TextureDescriptor {
                label: Some(label),
                size,
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage,
                view_formats: &[],
            })
        };
        let color = texture(
            "shadelab offscreen colour",
            OFFSCREEN_FORMAT,
            wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        );
        let depth = texture(
            "shadelab offscreen depth",
            DEPTH_FORMAT,
            wgpu::TextureUsages::RENDER_ATTACHMENT,
        );
        let padded_row = (width * 4).div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT)
            * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
        let readback = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("shadelab read-back"),
            size: u64::from(padded_row) * u64::from(height),
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        });
        Self {
            size: (width, height),
            color_view: color.create_view(&wgpu::TextureViewDescriptor::default()),
            depth_view: depth.create_view(&wgpu::TextureViewDescriptor::default()),
            color,
            readback,
            padded_row,
        }
    }
}

impl PassTimer {
    fn new(device: &wgpu::Device) -> Self {
        let buffer = |label, usage| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size: 2 * wgpu::QUERY_SIZE as u64,
                usage,
                mapped_at_creation: false,
            })
        };
        Self {
            queries: device.create_query_set(&wgpu::QuerySetDescriptor {
                label: Some("shadelab pass timestamps"),
                ty: wgpu::QueryType::Timestamp,
                count: 2,
            }),
            resolved: buffer(
                "shadelab resolved timestamps",
                wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC,
            ),
            readback: buffer(
                "shadelab timestamp read-back",
                wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            ),
        }
    }
}

impl OffscreenRenderer {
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
            derivative: None,
            error_map: None,
        }
    }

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
        let limit = self.context.max_texture_side();
        let (width, height) = (width.max(1), height.max(1));
        let needs_surface = match key.pass {
            PassKind::NormalError => true,
            PassKind::Shade => options.mode == ShadingMode::Reference,
            PassKind::Lab(_) => false,
        };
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
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("shadelab offscreen"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: &targets.color_view,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        // Alpha 0: the shaders write 1 where they draw (the coverage).
                        load: wgpu::LoadOp::Clear(wgpu::Color { r, g, b, a: 0.0 }),
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &targets.depth_view,
                    depth_ops: Some(wgpu::Operations {
                        load: wgpu::LoadOp::Clear(1.0),
                        store: wgpu::StoreOp::Store,
                    }),
                    stencil_ops: None,
                }),
                timestamp_writes: self
                    .timer
                    .as_ref()
                    .map(|t| wgpu::RenderPassTimestampWrites {
                        query_set: &t.queries,
                        beginning_of_pass_write_index: Some(0),
                        end_of_pass_write_index: Some(1),
                    }),
                occlusion_query_set: None,
                multiview_mask: None,
            });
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
