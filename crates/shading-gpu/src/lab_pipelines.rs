//! The shader lab's programs on the GPU: their pipelines, by program id and culling, made
//! with the same pipeline layout (the frame uniforms), colour and depth targets as the
//! built-in modes, reading the flat buffer and the per-corner [`LabVertex`] buffer.

use std::collections::HashMap;

use crate::mesh_buffers::{FlatVertex, LabVertex};

/// The lab programs' vertex layout: the flat buffer (location 0 the corner, 2 its
/// polygon's centroid, 3 its face normal) and [`LabVertex`] (1 the corner's vertex normal,
/// 4 and 5 its position and normal in object space).
const LAB_FLAT_ATTRIBUTES: [wgpu::VertexAttribute; 3] =
    wgpu::vertex_attr_array![0 => Float32x3, 2 => Float32x3, 3 => Float32x3];
const LAB_ATTRIBUTES: [wgpu::VertexAttribute; 3] =
    wgpu::vertex_attr_array![1 => Float32x3, 4 => Float32x3, 5 => Float32x3];

/// What a lab pipeline draws into, as the renderer's own pipelines.
pub(crate) struct LabTarget<'a> {
    pub layout: &'a wgpu::PipelineLayout,
    pub color_format: wgpu::TextureFormat,
    pub depth_format: Option<wgpu::TextureFormat>,
    pub sample_count: u32,
}

/// The lab programs' pipelines.
#[derive(Default)]
pub(crate) struct LabPipelines {
    pipelines: HashMap<(u64, bool), wgpu::RenderPipeline>,
    /// Whether mesh uploads build the [`LabVertex`] buffer (once a program was set).
    inputs: bool,
}

impl LabPipelines {
    /// Makes the pipelines of a lab program under `id` (replacing the program that had
    /// it). Everything wgpu could refuse is tried here, inside error scopes, so a program
    /// that is stored draws without error; on an error the previous program of `id` stays.
    /// In the browser an error scope cannot be waited for: there the program (validated by
    /// naga and [`crate::glsl::compile_program`] before) is stored, and an error wgpu still
    /// finds goes to the device's uncaptured-error handler.
    pub fn set(
        &mut self,
        device: &wgpu::Device,
        target: &LabTarget<'_>,
        id: u64,
        program: &crate::glsl::ShaderProgram,
    ) -> Result<(), crate::GpuError> {
        #[cfg(not(target_arch = "wasm32"))]
        let scopes = [
            device.push_error_scope(wgpu::ErrorFilter::Validation),
            device.push_error_scope(wgpu::ErrorFilter::Internal),
        ];
        let module = |label, stage: &crate::glsl::CompiledStage| {
            device.create_shader_module(wgpu::ShaderModuleDescriptor {
                label: Some(label),
                source: wgpu::ShaderSource::Naga(std::borrow::Cow::Owned(stage.module.clone())),
            })
        };
        let vertex = module("shadelab lab vertex", &program.vertex);
        let fragment = module("shadelab lab fragment", &program.fragment);
        let pipelines = [false, true].map(|cull| {
            (
                cull,
                device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                    label: Some("shadelab lab"),
                    layout: Some(target.layout),
                    vertex: wgpu::VertexState {
                        module: &vertex,
                        entry_point: Some("main"),
                        compilation_options: Default::default(),
                        buffers: &[
                            Some(wgpu::VertexBufferLayout {
                                array_stride: std::mem::size_of::<FlatVertex>() as u64,
                                step_mode: wgpu::VertexStepMode::Vertex,
                                attributes: &LAB_FLAT_ATTRIBUTES,
                            }),
                            Some(wgpu::VertexBufferLayout {
                                array_stride: std::mem::size_of::<LabVertex>() as u64,
                                step_mode: wgpu::VertexStepMode::Vertex,
                                attributes: &LAB_ATTRIBUTES,
                            }),
                        ],
                    },
                    primitive: wgpu::PrimitiveState {
                        topology: wgpu::PrimitiveTopology::TriangleList,
                        front_face: wgpu::FrontFace::Ccw,
                        cull_mode: cull.then_some(wgpu::Face::Back),
                        ..Default::default()
                    },
                    depth_stencil: target.depth_format.map(|format| wgpu::DepthStencilState {
                        format,
                        depth_write_enabled: Some(true),
                        depth_compare: Some(wgpu::CompareFunction::Less),
                        stencil: wgpu::StencilState::default(),
                        bias: wgpu::DepthBiasState::default(),
                    }),
                    multisample: wgpu::MultisampleState {
                        count: target.sample_count,
                        ..Default::default()
                    },
                    fragment: Some(wgpu::FragmentState {
                        module: &fragment,
                        entry_point: Some("main"),
                        compilation_options: Default::default(),
                        targets: &[Some(wgpu::ColorTargetState {
                            format: target.color_format,
                            blend: None,
                            write_mask: wgpu::ColorWrites::ALL,
                        })],
                    }),
                    multiview_mask: None,
                    cache: None,
                }),
            )
        });
        #[cfg(not(target_arch = "wasm32"))]
        {
            // Popped innermost first.
            let [validation, internal] = scopes;
            let errors = [internal, validation].map(|scope| pollster::block_on(scope.pop()));
            if let Some(error) = errors.into_iter().flatten().next() {
                return Err(crate::GpuError::Render(format!(
                    "the GPU refused the shader: {error}"
                )));
            }
        }
        for (cull, pipeline) in pipelines {
            self.pipelines.insert((id, cull), pipeline);
        }
        self.inputs = true;
        Ok(())
    }

    pub fn remove(&mut self, id: u64) {
        self.pipelines.retain(|(program, _), _| *program != id);
    }

    #[must_use]
    pub fn has(&self, id: u64) -> bool {
        self.pipelines.contains_key(&(id, false))
    }

    #[must_use]
    pub fn get(&self, id: u64, cull_back_faces: bool) -> Option<&wgpu::RenderPipeline> {
        self.pipelines.get(&(id, cull_back_faces))
    }

    /// Whether mesh uploads should build the lab programs' vertex data.
    #[must_use]
    pub fn wants_inputs(&self) -> bool {
        self.inputs
    }
}
