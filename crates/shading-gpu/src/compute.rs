//! What the teaching views' compute passes share: their source targets and read-back
//! buffers, recording a panel into a target, submitting and reading back with the errors
//! checked, bind group entries, pipelines from one module's entry points, and unpacking
//! the RGBA8 words they write.

use shading_core::image::Rgb8Image;

use crate::renderer::DEPTH_FORMAT;
use crate::targets::texture_2d;

/// A colour texture with its depth buffer, that a render pass draws into and a compute
/// pass reads.
pub(crate) struct ColorTarget {
    pub view: wgpu::TextureView,
    pub(crate) depth_view: wgpu::TextureView,
}

impl ColorTarget {
    pub(crate) fn new(device: &wgpu::Device, format: wgpu::TextureFormat, w: u32, h: u32) -> Self {
        let texture = |label, format, usage| {
            texture_2d(device, label, format, usage, w, h)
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
    pub(crate) staging: wgpu::Buffer,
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
