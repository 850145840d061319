//! Showing a CPU-drawn panel on the wgpu window: an egui paint callback copies its pixels
//! one texel to one pixel into egui's render pass (no filtering, no colour conversion in
//! the shader). egui's own textured quad runs its general fragment shader on every pixel
//! of the panel, which on a software adapter (lavapipe) costs more than drawing the mesh:
//! the idle default scene took 110 ms a frame with the panels as egui textures, 70 ms with
//! no panels at all (see docs/performance.md).

use std::sync::Arc;

use eframe::egui;
use eframe::egui_wgpu::{self, CallbackResources, CallbackTrait, ScreenDescriptor};
use eframe::wgpu;

/// The pass: a triangle covering the viewport, whose varying is the texel coordinate;
/// each pixel loads its texel.
const BLIT_WGSL: &str = r"
@group(0) @binding(0) var panel: texture_2d<f32>;

struct Out {
    @builtin(position) position: vec4<f32>,
    @location(0) texel: vec2<f32>,
};

@vertex
fn vs_main(@builtin(vertex_index) i: u32) -> Out {
    // (0, 0), (2, 0), (0, 2) in viewport units: the viewport is the triangle's lower half.
    let corner = vec2<f32>(f32((i << 1u) & 2u), f32(i & 2u));
    var out: Out;
    out.position = vec4<f32>(corner.x * 2.0 - 1.0, 1.0 - corner.y * 2.0, 0.0, 1.0);
    out.texel = corner * vec2<f32>(textureDimensions(panel));
    return out;
}

@fragment
fn fs_main(in: Out) -> @location(0) vec4<f32> {
    let size = vec2<i32>(textureDimensions(panel));
    let texel = clamp(vec2<i32>(floor(in.texel)), vec2<i32>(0), size - vec2<i32>(1));
    return textureLoad(panel, texel, 0);
}
";

/// One slot's texture on the GPU, and the pixels' generation it holds.
struct SlotTexture {
    size: [u32; 2],
    generation: u64,
    texture: wgpu::Texture,
    bind_group: wgpu::BindGroup,
}

/// Lives in egui-wgpu's callback resources for the whole run: the pipeline and a texture
/// for each of the four panel slots.
pub struct PanelBlit {
    pipeline: wgpu::RenderPipeline,
    layout: wgpu::BindGroupLayout,
    /// The textures' format: sRGB where the window's is (the load decodes, the store
    /// encodes again: the panel's codes reach the window unchanged).
    format: wgpu::TextureFormat,
    slots: [Option<SlotTexture>; 4],
}

impl PanelBlit {
    #[must_use]
    pub fn new(render_state: &egui_wgpu::RenderState) -> Self {
        let device = &render_state.device;
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("panel blit"),
            source: wgpu::ShaderSource::Wgsl(BLIT_WGSL.into()),
        });
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("panel blit"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
                ty: wgpu::BindingType::Texture {
                    sample_type: wgpu::TextureSampleType::Float { filterable: false },
                    view_dimension: wgpu::TextureViewDimension::D2,
                    multisampled: false,
                },
                count: None,
            }],
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("panel blit"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("panel blit"),
            layout: Some(&pipeline_layout),
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some("vs_main"),
                compilation_options: wgpu::PipelineCompilationOptions::default(),
                buffers: &[],
            },
            fragment: Some(wgpu::FragmentState {
                module: &module,
                entry_point: Some("fs_main"),
                compilation_options: wgpu::PipelineCompilationOptions::default(),
                targets: &[Some(wgpu::ColorTargetState {
                    format: render_state.target_format,
                    blend: None,
                    write_mask: wgpu::ColorWrites::ALL,
                })],
            }),
            primitive: wgpu::PrimitiveState::default(),
            // egui's pass has the window's depth buffer (`depth_buffer: 32`).
            depth_stencil: Some(wgpu::DepthStencilState {
                format: wgpu::TextureFormat::Depth32Float,
                depth_write_enabled: Some(false),
                depth_compare: Some(wgpu::CompareFunction::Always),
                stencil: wgpu::StencilState::default(),
                bias: wgpu::DepthBiasState::default(),
            }),
            multisample: wgpu::MultisampleState::default(),
            multiview_mask: None,
            cache: None,
        });
        let format = if render_state.target_format.is_srgb() {
            wgpu::TextureFormat::Rgba8UnormSrgb
        } else {
            wgpu::TextureFormat::Rgba8Unorm
        };
        Self {
            pipeline,
            layout,
            format,
            slots: Default::default(),
        }
    }

    /// Slot `slot` holds `pixels` (RGBA, `size`), of `generation`: uploaded only when the
    /// generation differs, into a new texture only when the size does.
    fn upload(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        slot: usize,
        size: [u32; 2],
        generation: u64,
        pixels: &[u8],
    ) {
        let Some(entry) = self.slots.get_mut(slot) else {
            return;
        };
        if entry
            .as_ref()
            .is_some_and(|t| t.size == size && t.generation == generation)
        {
            return;
        }
        let extent = wgpu::Extent3d {
            width: size[0],
            height: size[1],
            depth_or_array_layers: 1,
        };
        if entry.as_ref().is_none_or(|t| t.size != size) {
            let texture = device.create_texture(&wgpu::TextureDescriptor {
                label: Some("panel blit"),
                size: extent,
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format: self.format,
                usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
                view_formats: &[],
            });
            let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
            let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("panel blit"),
                layout: &self.layout,
                entries: &[wgpu::BindGroupEntry {
                    binding: 0,
                    resource: wgpu::BindingResource::TextureView(&view),
                }],
            });
            *entry = Some(SlotTexture {
                size,
                generation,
                texture,
                bind_group,
            });
        }
        if let Some(t) = entry {
            t.generation = generation;
            queue.write_texture(
                wgpu::TexelCopyTextureInfo {
                    texture: &t.texture,
                    mip_level: 0,
                    origin: wgpu::Origin3d::ZERO,
                    aspect: wgpu::TextureAspect::All,
                },
                pixels,
                wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(4 * size[0]),
                    rows_per_image: Some(size[1]),
                },
                extent,
            );
        }
    }
}

/// One CPU-drawn panel's draw: its slot, its pixels (RGBA) and their generation.
pub struct BlitCallback {
    pub slot: usize,
    pub size: [u32; 2],
    pub generation: u64,
    pub pixels: Arc<[u8]>,
}

impl CallbackTrait for BlitCallback {
    fn prepare(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        _screen: &ScreenDescriptor,
        _encoder: &mut wgpu::CommandEncoder,
        resources: &mut CallbackResources,
    ) -> Vec<wgpu::CommandBuffer> {
        if let Some(blit) = resources.get_mut::<PanelBlit>() {
            blit.upload(
                device,
                queue,
                self.slot,
                self.size,
                self.generation,
                &self.pixels,
            );
        }
        Vec::new()
    }

    fn paint(
        &self,
        _info: egui::PaintCallbackInfo,
        pass: &mut wgpu::RenderPass<'static>,
        resources: &CallbackResources,
    ) {
        if let Some(blit) = resources.get::<PanelBlit>()
            && let Some(Some(t)) = blit.slots.get(self.slot)
        {
            pass.set_pipeline(&blit.pipeline);
            pass.set_bind_group(0, &t.bind_group, &[]);
            pass.draw(0..3, 0..1);
        }
    }
}
