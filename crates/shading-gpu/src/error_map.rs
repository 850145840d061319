//! The error heat map on the GPU: the panel and the analytic reference drawn into two 8-bit
//! targets, then `shaders/error_map.wgsl`'s compute pass (per-pixel error, colour, and the
//! sums of shading-core's `compare`), read back with the figures. The CPU twins are
//! shading-core's `ErrorMap` and `metrics::compare`.

use shading_core::error_map::{ErrorMap, PixelError};
use shading_core::image::Rgb8Image;
use shading_core::metrics::{Comparison, ErrorStats};
use shading_core::shading::{ShadingMode, ShadingOptions};

use crate::compute::{ColorTarget, StorageReadback};
use crate::compute::{
    buffer_entry, compute_pipelines, storage_entry, texture_entry, texture_view_entry,
    unpack_rgba8, words,
};
use crate::context::GpuError;
use crate::frame::FrameDescription;
use crate::offscreen::OffscreenRenderer;
use crate::renderer::{OFFSCREEN_FORMAT, PipelineKey};
use crate::shaders::error_map_source;

/// The error heat map as the GPU drew it.
pub struct GpuErrorMap {
    /// The view: each pixel's error on the diverging map (grey where only one of the two
    /// images covers it).
    pub image: Rgb8Image,
    /// The per-pixel errors the colours stand for.
    pub map: ErrorMap,
    /// Per pixel: the sum of the squared channel differences (0 unless covered in both).
    pub squared: Vec<u32>,
    /// The figures, summed on the GPU.
    pub comparison: Comparison,
}

/// The pass's compute pipeline and its bind group layout, and the targets of the last
/// size.
struct ErrorMapPipelines {
    layout: wgpu::BindGroupLayout,
    pipeline: wgpu::ComputePipeline,
    targets: Option<ErrorMapTargets>,
}

/// The two source targets, the three buffers and their bind group, for one size.
struct ErrorMapTargets {
    size: (u32, u32),
    test: ColorTarget,
    reference: ColorTarget,
    errors: StorageReadback,
    colors: StorageReadback,
    sums: StorageReadback,
    bind_group: wgpu::BindGroup,
}

impl ErrorMapTargets {
    fn new(device: &wgpu::Device, layout: &wgpu::BindGroupLayout, size: (u32, u32)) -> Self {
        let test = ColorTarget::new(device, OFFSCREEN_FORMAT, size.0, size.1);
        let reference = ColorTarget::new(device, OFFSCREEN_FORMAT, size.0, size.1);
        let pixels = u64::from(size.0) * u64::from(size.1);
        let errors = StorageReadback::new(device, "shadelab errors", 4 * pixels);
        let colors = StorageReadback::new(device, "shadelab error colours", 4 * pixels);
        let sums = StorageReadback::new(device, "shadelab error sums", 4 * SUM_WORDS as u64);
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("shadelab error map"),
            layout,
            entries: &[
                texture_view_entry(0, &test.view),
                texture_view_entry(1, &reference.view),
                buffer_entry(2, &errors.storage),
                buffer_entry(3, &colors.storage),
                buffer_entry(4, &sums.storage),
            ],
        });
        Self {
            size,
            test,
            reference,
            errors,
            colors,
            sums,
            bind_group,
        }
    }
}

impl ErrorMapPipelines {
    fn new(device: &wgpu::Device) -> Self {
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("shadelab error map"),
            entries: &[
                texture_entry(0),
                texture_entry(1),
                storage_entry(2),
                storage_entry(3),
                storage_entry(4),
            ],
        });
        let [pipeline] = compute_pipelines(
            device,
            "shadelab error map",
            &error_map_source(),
            &layout,
            ["error_main"],
        );
        Self {
            layout,
            pipeline,
            targets: None,
        }
    }
}

/// The sums' words, in `shaders/error_map.wgsl`'s order.
const SUM_WORDS: usize = 9;

/// The error map as a pass of an [`OffscreenRenderer`]: its compute pipelines and targets,
/// made on first use and kept for the next frame.
#[derive(Default)]
pub struct ErrorMapPass {
    pipelines: Option<ErrorMapPipelines>,
}

impl ErrorMapPass {
    /// The error heat map of the panel `options` draw with `gpu`'s mesh against the
    /// analytic reference (the mesh must have an exact surface), at `width` x `height`.
    pub fn render(
        &mut self,
        gpu: &mut OffscreenRenderer,
        frame: &FrameDescription<'_>,
        options: &ShadingOptions,
        width: u32,
        height: u32,
    ) -> Result<GpuErrorMap, GpuError> {
        let (width, height) = (width.max(1), height.max(1));
        gpu.check_teaching_view(width, height, true)?;
        let scopes = gpu.push_error_scopes();
        let device = gpu.context.device.clone();
        let pipelines = self
            .pipelines
            .get_or_insert_with(|| ErrorMapPipelines::new(&device));
        // Taken out while the panels are drawn into it, put back below.
        let targets = match pipelines.targets.take() {
            Some(t) if t.size == (width, height) => t,
            _ => ErrorMapTargets::new(&device, &pipelines.layout, (width, height)),
        };
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("shadelab error map"),
        });
        encoder.clear_buffer(&targets.sums.storage, 0, None);
        let aspect = width as f32 / height as f32;
        let exact = ShadingOptions {
            mode: ShadingMode::Reference,
            ..*options
        };
        for (panel, (target, options)) in [(&targets.test, options), (&targets.reference, &exact)]
            .into_iter()
            .enumerate()
        {
            let key = PipelineKey::for_options(options);
            gpu.encode_pass_into(&mut encoder, target, frame, options, key, panel, aspect);
        }
        let Some(pipelines) = &self.pipelines else {
            unreachable!("made above");
        };
        {
            let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some("shadelab error map"),
                timestamp_writes: None,
            });
            pass.set_bind_group(0, &targets.bind_group, &[]);
            pass.set_pipeline(&pipelines.pipeline);
            pass.dispatch_workgroups(width.div_ceil(8), height.div_ceil(8), 1);
        }
        for buffer in [&targets.errors, &targets.colors, &targets.sums] {
            buffer.copy(&mut encoder);
        }
        let read = [&targets.errors, &targets.colors, &targets.sums];
        let data = gpu.submit_and_read(scopes, encoder, &read);
        if let Some(pipelines) = &mut self.pipelines {
            pipelines.targets = Some(targets);
        }
        let data = data?;
        let pixels = u64::from(width) * u64::from(height);
        let per_pixel = words(&data[0]);
        let per_pixel = &per_pixel[..pixels as usize];
        let s = words(&data[2]);
        let wide = |lo: usize| (f64::from(s[lo + 1]) * 4_294_967_296.0) + f64::from(s[lo]);
        let comparison = Comparison {
            interior: ErrorStats::from_sums(s[0] as usize, wide(1), s[3] as u8),
            silhouette: ErrorStats::from_sums(s[4] as usize, wide(5), s[7] as u8),
            coverage_mismatch: s[8] as usize,
        };
        Ok(GpuErrorMap {
            image: unpack_rgba8(&words(&data[1]), width, height),
            map: ErrorMap {
                width,
                height,
                errors: per_pixel.iter().map(|w| pixel_error(*w)).collect(),
            },
            squared: per_pixel.iter().map(|w| (w >> 8) & 0x3_ffff).collect(),
            comparison,
        })
    }
}

/// A pixel's error from its word: bits 0-7 the largest difference, 26 its sign (darker),
/// 30 and 31 coverage.
fn pixel_error(word: u32) -> PixelError {
    match (word & (1 << 30) != 0, word & (1 << 31) != 0) {
        (false, false) => PixelError::Background,
        (true, true) => {
            let codes = (word & 0xff) as i16;
            PixelError::Covered(if word & (1 << 26) != 0 { -codes } else { codes })
        }
        _ => PixelError::Mismatch,
    }
}
