//! The derivative view on the GPU: the panel drawn into a float target (the encoded colour
//! before 8-bit quantization), then `shaders/derivative.wgsl`'s three compute passes
//! (gradients and their histogram, the scale, the colours), read back as an image with its
//! scale. The CPU twin is shading-core's `derivative_view`.

use shading_core::derivative::HISTOGRAM_BINS;
use shading_core::image::Rgb8Image;
use shading_core::shading::ShadingOptions;

use crate::compute::{ColorTarget, StorageReadback};
use crate::compute::{
    buffer_entry, compute_pipelines, storage_entry, texture_entry, texture_view_entry,
    unpack_rgba8, words,
};
use crate::context::GpuError;
use crate::frame::FrameDescription;
use crate::offscreen::OffscreenRenderer;
use crate::renderer::{FLOAT_TARGET_FORMAT, PipelineKey, Target};
use crate::shaders::derivative_source;

/// The derivative view as the GPU drew it.
pub struct GpuDerivativeView {
    /// The view: each covered pixel's gradient on the heat ramp, at gradient over `scale`.
    pub image: Rgb8Image,
    /// The gradient that the ramp's white stands for.
    pub scale: f32,
    /// Per pixel: the gradient magnitude, 0 where it is not computed.
    pub gradients: Vec<f32>,
}

/// The view's compute pipelines and their bind group layout, and the targets of the last
/// size (kept, as the offscreen renderer keeps its own).
struct DerivativePipelines {
    layout: wgpu::BindGroupLayout,
    gradients: wgpu::ComputePipeline,
    scale: wgpu::ComputePipeline,
    color: wgpu::ComputePipeline,
    targets: Option<DerivativeTargets>,
}

/// The float source target, the three buffers and their bind group, for one size.
struct DerivativeTargets {
    size: (u32, u32),
    source: ColorTarget,
    gradients: StorageReadback,
    statistics: StorageReadback,
    colors: StorageReadback,
    bind_group: wgpu::BindGroup,
}

impl DerivativeTargets {
    fn new(device: &wgpu::Device, layout: &wgpu::BindGroupLayout, size: (u32, u32)) -> Self {
        let source = ColorTarget::new(device, FLOAT_TARGET_FORMAT, size.0, size.1);
        let pixels = u64::from(size.0) * u64::from(size.1);
        let gradients = StorageReadback::new(device, "shadelab gradients", 4 * pixels);
        let statistics = StorageReadback::new(
            device,
            "shadelab gradient histogram",
            4 * (2 + u64::from(HISTOGRAM_BINS)),
        );
        let colors = StorageReadback::new(device, "shadelab derivative colours", 4 * pixels);
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("shadelab derivative"),
            layout,
            entries: &[
                texture_view_entry(0, &source.view),
                buffer_entry(1, &gradients.storage),
                buffer_entry(2, &statistics.storage),
                buffer_entry(3, &colors.storage),
            ],
        });
        Self {
            size,
            source,
            gradients,
            statistics,
            colors,
            bind_group,
        }
    }
}

impl DerivativePipelines {
    fn new(device: &wgpu::Device) -> Self {
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("shadelab derivative"),
            entries: &[
                texture_entry(0),
                storage_entry(1),
                storage_entry(2),
                storage_entry(3),
            ],
        });
        let [gradients, scale, color] = compute_pipelines(
            device,
            "shadelab derivative",
            &derivative_source(),
            &layout,
            ["gradients_main", "scale_main", "color_main"],
        );
        Self {
            layout,
            gradients,
            scale,
            color,
            targets: None,
        }
    }
}

/// The derivative view as a pass of an [`OffscreenRenderer`]: its compute pipelines and
/// targets, made on first use and kept for the next frame.
#[derive(Default)]
pub struct DerivativePass {
    pipelines: Option<DerivativePipelines>,
}

impl DerivativePass {
    /// The derivative view of the panel that `options` draw with `gpu`'s mesh (see
    /// shading-core's `derivative_view`), at `width` x `height`.
    pub fn render(
        &mut self,
        gpu: &mut OffscreenRenderer,
        frame: &FrameDescription<'_>,
        options: &ShadingOptions,
        width: u32,
        height: u32,
    ) -> Result<GpuDerivativeView, GpuError> {
        let (width, height) = (width.max(1), height.max(1));
        gpu.check_teaching_view(
            width,
            height,
            options.mode == shading_core::shading::ShadingMode::Reference,
        )?;
        let scopes = gpu.push_error_scopes();
        let device = gpu.context.device.clone();
        let pipelines = self
            .pipelines
            .get_or_insert_with(|| DerivativePipelines::new(&device));
        // Taken out while the panel is drawn into it, put back below.
        let targets = match pipelines.targets.take() {
            Some(t) if t.size == (width, height) => t,
            _ => DerivativeTargets::new(&device, &pipelines.layout, (width, height)),
        };
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("shadelab derivative"),
        });
        encoder.clear_buffer(&targets.statistics.storage, 0, None);
        let key = PipelineKey::for_options(options).into_target(Target::Float);
        let aspect = width as f32 / height as f32;
        gpu.encode_pass_into(
            &mut encoder,
            &targets.source,
            frame,
            options,
            key,
            0,
            aspect,
        );
        let Some(pipelines) = &mut self.pipelines else {
            unreachable!("made above");
        };
        let groups = (width.div_ceil(8), height.div_ceil(8));
        {
            let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some("shadelab derivative"),
                timestamp_writes: None,
            });
            pass.set_bind_group(0, &targets.bind_group, &[]);
            pass.set_pipeline(&pipelines.gradients);
            pass.dispatch_workgroups(groups.0, groups.1, 1);
            pass.set_pipeline(&pipelines.scale);
            pass.dispatch_workgroups(1, 1, 1);
            pass.set_pipeline(&pipelines.color);
            pass.dispatch_workgroups(groups.0, groups.1, 1);
        }
        for buffer in [&targets.gradients, &targets.statistics, &targets.colors] {
            buffer.copy(&mut encoder);
        }
        let read = [&targets.gradients, &targets.statistics, &targets.colors];
        let data = gpu.submit_and_read(scopes, encoder, &read);
        if let Some(pipelines) = &mut self.pipelines {
            pipelines.targets = Some(targets);
        }
        let data = data?;
        let pixels = u64::from(width) * u64::from(height);
        let statistics = words(&data[1]);
        Ok(GpuDerivativeView {
            image: unpack_rgba8(&words(&data[2]), width, height),
            scale: f32::from_bits(statistics[1]),
            gradients: bytemuck::pod_collect_to_vec(&data[0][..(4 * pixels) as usize]),
        })
    }
}
