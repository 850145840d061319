//! The mesh renderer: one upload of the mesh shared by all modes, per-panel uniform
//! buffers, and pipelines per (mode, interpolation, culling) created on first use. It can
//! draw into any render pass it is handed (the viewer's egui paint callback) and is used
//! by [`crate::offscreen`] for export and tests.

use std::collections::HashMap;

use shading_core::mesh::RenderMesh;
use shading_core::shading::{Interpolation, ShadingMode, ShadingOptions};

use crate::lab_pipelines::LabPipelines;
use crate::mesh_buffers::{FlatVertex, MeshBuffers, SmoothVertex};
use crate::shaders::{normal_error_source, shader_source};
use crate::uniforms::{FrameUniforms, SurfaceUniforms};

/// What a pass draws.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum PassKind {
    /// The mesh shaded in its mode (the reference: the exact surface ray-cast).
    #[default]
    Shade,
    /// The normal-error view: the interpolated normal's angle to the exact one.
    NormalError,
    /// A shader lab program, by the id it was set under ([`MeshRenderer::set_program`]).
    Lab(u64),
}

/// The colour target a pipeline writes.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Target {
    /// The renderer's colour format (egui's surface, or the 8-bit offscreen target).
    #[default]
    Display,
    /// [`FLOAT_TARGET_FORMAT`]: the encoded colour before 8-bit quantization, which the
    /// derivative view differentiates.
    Float,
}

/// The colour format of offscreen targets: the shaders write sRGB-encoded values into a
/// plain UNORM target, exactly as into egui's surface.
pub const OFFSCREEN_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;
/// The depth format of the offscreen targets and of [`Target::Float`] pipelines.
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// The format of [`Target::Float`].
pub const FLOAT_TARGET_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba32Float;

/// What selects a pipeline.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct PipelineKey {
    /// What the pipeline draws.
    pub pass: PassKind,
    /// Flat, Gouraud, Phong or the reference (ignored by the normal-error view).
    pub mode: ShadingMode,
    /// Perspective-correct or affine interpolation (not read by the reference or by lab
    /// programs).
    pub interpolation: Interpolation,
    /// Whether back faces are culled (counter-clockwise triangles face the front).
    pub cull_back_faces: bool,
    /// The colour target the pipeline writes.
    pub target: Target,
}

impl PipelineKey {
    /// The pipeline that draws a panel with these options.
    #[must_use]
    pub fn for_options(options: &ShadingOptions) -> Self {
        Self {
            pass: PassKind::Shade,
            mode: options.mode,
            interpolation: options.interpolation,
            cull_back_faces: options.cull_back_faces,
            target: Target::Display,
        }
    }

    /// This pipeline writing into `target`.
    #[must_use]
    pub fn into_target(self, target: Target) -> Self {
        Self { target, ..self }
    }

    /// The pipeline of the lab program `id`, culling as `options` say (the program reads
    /// the interpolation from its uniforms, so one pipeline serves both).
    #[must_use]
    pub fn lab(id: u64, options: &ShadingOptions) -> Self {
        Self {
            pass: PassKind::Lab(id),
            mode: ShadingMode::Phong,
            interpolation: Interpolation::Perspective,
            cull_back_faces: options.cull_back_faces,
            target: Target::Display,
        }
    }

    /// The normal-error view's pipeline, interpolating and culling as `options` say.
    #[must_use]
    pub fn normal_error(options: &ShadingOptions) -> Self {
        Self {
            pass: PassKind::NormalError,
            mode: ShadingMode::Phong,
            ..Self::for_options(options)
        }
    }
}

struct Panel {
    buffer: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
    /// Which uploaded mesh the panel draws (see [`MeshRenderer::upload_mesh`]).
    mesh_slot: usize,
}

/// Draws a render mesh (a shading mode, the normal-error view or a lab program) into a
/// render pass it is handed, with one uniform buffer per panel.
pub struct MeshRenderer {
    bind_group_layout: wgpu::BindGroupLayout,
    pipeline_layout: wgpu::PipelineLayout,
    color_format: wgpu::TextureFormat,
    depth_format: Option<wgpu::TextureFormat>,
    sample_count: u32,
    modules: HashMap<(PassKind, ShadingMode, Interpolation), wgpu::ShaderModule>,
    pipelines: HashMap<PipelineKey, wgpu::RenderPipeline>,
    /// Uploaded meshes: slot 0 is [`MeshRenderer::set_mesh`]'s, shared by every panel
    /// unless a panel is given its own (panels whose normals differ).
    meshes: Vec<Option<MeshBuffers>>,
    /// The reference pass's layout (frame uniforms, then the surface).
    surface_layout: wgpu::BindGroupLayout,
    reference_layout: wgpu::PipelineLayout,
    panels: Vec<Panel>,
    /// The shader lab's programs.
    lab: LabPipelines,
    /// How many times the mesh was uploaded (for tests of "only on mesh change").
    pub mesh_uploads: u64,
}

impl MeshRenderer {
    /// A renderer for targets of `color_format`, with `depth_format` (`None`: no depth
    /// test) and `sample_count` samples per pixel; it has no mesh, panels or pipelines
    /// until they are set.
    #[must_use]
    pub fn new(
        device: &wgpu::Device,
        color_format: wgpu::TextureFormat,
        depth_format: Option<wgpu::TextureFormat>,
        sample_count: u32,
    ) -> Self {
        let bind_group_layout = uniform_layout(
            device,
            "shadelab frame uniforms",
            wgpu::ShaderStages::VERTEX_FRAGMENT,
            std::mem::size_of::<FrameUniforms>(),
        );
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("shadelab"),
            bind_group_layouts: &[Some(&bind_group_layout)],
            immediate_size: 0,
        });
        let surface_layout = uniform_layout(
            device,
            "shadelab surface uniforms",
            wgpu::ShaderStages::FRAGMENT,
            std::mem::size_of::<SurfaceUniforms>(),
        );
        let reference_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("shadelab reference"),
            bind_group_layouts: &[Some(&bind_group_layout), Some(&surface_layout)],
            immediate_size: 0,
        });
        Self {
            bind_group_layout,
            pipeline_layout,
            color_format,
            depth_format,
            sample_count,
            modules: HashMap::new(),
            pipelines: HashMap::new(),
            surface_layout,
            reference_layout,
            meshes: Vec::new(),
            panels: Vec::new(),
            lab: LabPipelines::default(),
            mesh_uploads: 0,
        }
    }

    /// Uploads the mesh every panel draws (slot 0): the indexed vertex buffer shared by
    /// Gouraud and Phong, and the flat buffer of per-corner face data. Call only when the
    /// mesh or its normals change.
    pub fn set_mesh(&mut self, device: &wgpu::Device, mesh: &RenderMesh) {
        self.upload_mesh(device, 0, mesh);
    }

    /// Uploads a mesh into `slot` (0 is the shared one); panels draw it after
    /// [`MeshRenderer::use_mesh_slot`].
    pub fn upload_mesh(&mut self, device: &wgpu::Device, slot: usize, mesh: &RenderMesh) {
        let buffers = MeshBuffers::new(device, mesh, &self.surface_layout, self.lab.wants_inputs());
        if self.meshes.len() <= slot {
            self.meshes.resize_with(slot + 1, || None);
        }
        self.meshes[slot] = Some(buffers);
        self.mesh_uploads += 1;
    }

    /// Whether the mesh has an exact surface, so that the reference can be drawn.
    #[must_use]
    pub fn has_surface(&self) -> bool {
        self.shared_mesh().is_some_and(|m| m.surface.is_some())
    }

    /// Whether the shared mesh (slot 0) has been uploaded.
    #[must_use]
    pub fn has_mesh(&self) -> bool {
        self.shared_mesh().is_some()
    }

    fn shared_mesh(&self) -> Option<&MeshBuffers> {
        self.meshes.first()?.as_ref()
    }

    /// Makes `panel` draw the mesh in `slot` (0: the shared one).
    pub fn use_mesh_slot(&mut self, panel: usize, slot: usize) {
        if let Some(p) = self.panels.get_mut(panel) {
            p.mesh_slot = slot;
        }
    }

    /// Makes sure `count` panels have their own uniform buffer (one shared buffer would
    /// hold only the last write when several panels are drawn in one pass).
    pub fn ensure_panels(&mut self, device: &wgpu::Device, count: usize) {
        while self.panels.len() < count {
            let buffer = device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("shadelab panel uniforms"),
                size: std::mem::size_of::<FrameUniforms>() as u64,
                usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            });
            let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("shadelab panel"),
                layout: &self.bind_group_layout,
                entries: &[wgpu::BindGroupEntry {
                    binding: 0,
                    resource: buffer.as_entire_binding(),
                }],
            });
            self.panels.push(Panel {
                buffer,
                bind_group,
                mesh_slot: 0,
            });
        }
    }

    /// Rewrites one panel's small uniform buffer: all a slider change costs.
    pub fn write_panel(&self, queue: &wgpu::Queue, panel: usize, uniforms: &FrameUniforms) {
        if let Some(p) = self.panels.get(panel) {
            queue.write_buffer(&p.buffer, 0, bytemuck::bytes_of(uniforms));
        }
    }

    /// Creates the pipeline for `key` if it does not exist yet.
    pub fn prepare_pipeline(&mut self, device: &wgpu::Device, key: PipelineKey) {
        if self.pipelines.contains_key(&key) {
            return;
        }
        let source = match key.pass {
            PassKind::Shade => shader_source(key.mode, key.interpolation),
            PassKind::NormalError => Some(normal_error_source(key.interpolation)),
            // Made by set_program, where its errors are caught.
            PassKind::Lab(_) => None,
        };
        let Some(source) = source else {
            return;
        };
        let module = self
            .modules
            .entry((key.pass, key.mode, key.interpolation))
            .or_insert_with(|| {
                device.create_shader_module(wgpu::ShaderModuleDescriptor {
                    label: Some(key.mode.label()),
                    source: wgpu::ShaderSource::Wgsl(source.into()),
                })
            });
        let (color_format, depth_format, sample_count) = match key.target {
            Target::Display => (self.color_format, self.depth_format, self.sample_count),
            Target::Float => (FLOAT_TARGET_FORMAT, Some(DEPTH_FORMAT), 1),
        };
        if key.pass == PassKind::Shade && key.mode == ShadingMode::Reference {
            let pipeline = reference_pipeline(
                device,
                module,
                &self.reference_layout,
                color_format,
                depth_format,
                sample_count,
            );
            self.pipelines.insert(key, pipeline);
            return;
        }
        let smooth_attributes = wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3];
        let flat_attributes =
            wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32x3];
        let layout = if key.pass == PassKind::Shade && key.mode == ShadingMode::Flat {
            wgpu::VertexBufferLayout {
                array_stride: std::mem::size_of::<FlatVertex>() as u64,
                step_mode: wgpu::VertexStepMode::Vertex,
                attributes: &flat_attributes,
            }
        } else {
            wgpu::VertexBufferLayout {
                array_stride: std::mem::size_of::<SmoothVertex>() as u64,
                step_mode: wgpu::VertexStepMode::Vertex,
                attributes: &smooth_attributes,
            }
        };
        let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some(key.mode.label()),
            // The normal-error view also reads the exact surface (group 1).
            layout: Some(match key.pass {
                PassKind::NormalError => &self.reference_layout,
                PassKind::Shade | PassKind::Lab(_) => &self.pipeline_layout,
            }),
            vertex: wgpu::VertexState {
                module,
                entry_point: Some("vs_main"),
                compilation_options: Default::default(),
                buffers: &[Some(layout)],
            },
            primitive: wgpu::PrimitiveState {
                topology: wgpu::PrimitiveTopology::TriangleList,
                front_face: wgpu::FrontFace::Ccw,
                cull_mode: key.cull_back_faces.then_some(wgpu::Face::Back),
                ..Default::default()
            },
            depth_stencil: depth_format.map(|format| wgpu::DepthStencilState {
                format,
                depth_write_enabled: Some(true),
                depth_compare: Some(wgpu::CompareFunction::Less),
                stencil: wgpu::StencilState::default(),
                bias: wgpu::DepthBiasState::default(),
            }),
            multisample: wgpu::MultisampleState {
                count: sample_count,
                ..Default::default()
            },
            fragment: Some(wgpu::FragmentState {
                module,
                entry_point: Some("fs_main"),
                compilation_options: Default::default(),
                targets: &[Some(wgpu::ColorTargetState {
                    format: color_format,
                    blend: None,
                    write_mask: wgpu::ColorWrites::ALL,
                })],
            }),
            multiview_mask: None,
            cache: None,
        });
        self.pipelines.insert(key, pipeline);
    }

    /// Makes the pipelines of the shader lab program `id` (see `LabPipelines::set`).
    /// After the first program, call [`MeshRenderer::needs_lab_upload`]: meshes uploaded
    /// before it lack the lab programs' per-corner inputs.
    pub fn set_program(
        &mut self,
        device: &wgpu::Device,
        id: u64,
        program: &crate::glsl::ShaderProgram,
    ) -> Result<(), crate::GpuError> {
        let target = crate::lab_pipelines::LabTarget {
            layout: &self.pipeline_layout,
            color_format: self.color_format,
            depth_format: self.depth_format,
            sample_count: self.sample_count,
        };
        self.lab.set(device, &target, id, program)
    }

    /// Forgets the lab program `id`.
    pub fn remove_program(&mut self, id: u64) {
        self.lab.remove(id);
    }

    /// Whether a lab program exists under `id`.
    #[must_use]
    pub fn has_program(&self, id: u64) -> bool {
        self.lab.has(id)
    }

    /// Whether an uploaded mesh lacks the lab programs' inputs (it was uploaded before the
    /// first program): upload it again.
    #[must_use]
    pub fn needs_lab_upload(&self) -> bool {
        self.lab.wants_inputs()
            && self
                .meshes
                .iter()
                .flatten()
                .any(|m| m.lab_normals.is_none())
    }

    /// Draws the mesh for one panel. The pipeline must have been prepared and the
    /// panel's uniforms written; otherwise nothing is drawn.
    pub fn draw(&self, pass: &mut wgpu::RenderPass<'_>, panel: usize, key: PipelineKey) {
        let Some(panel) = self.panels.get(panel) else {
            return;
        };
        let mesh = self.meshes.get(panel.mesh_slot).and_then(Option::as_ref);
        if let PassKind::Lab(id) = key.pass {
            let pipeline = self.lab.get(id, key.cull_back_faces);
            if let (Some(mesh), Some(pipeline)) = (mesh, pipeline)
                && let Some(normals) = &mesh.lab_normals
            {
                pass.set_pipeline(pipeline);
                pass.set_bind_group(0, &panel.bind_group, &[]);
                pass.set_vertex_buffer(0, mesh.flat_vertices.slice(..));
                pass.set_vertex_buffer(1, normals.slice(..));
                pass.draw(0..mesh.flat_vertex_count, 0..1);
            }
            return;
        }
        let (Some(mesh), Some(pipeline)) = (mesh, self.pipelines.get(&key)) else {
            return;
        };
        pass.set_pipeline(pipeline);
        pass.set_bind_group(0, &panel.bind_group, &[]);
        if key.pass == PassKind::NormalError {
            if let Some(surface) = &mesh.surface {
                pass.set_bind_group(1, surface, &[]);
                pass.set_vertex_buffer(0, mesh.smooth_vertices.slice(..));
                pass.set_index_buffer(mesh.indices.slice(..), wgpu::IndexFormat::Uint32);
                pass.draw_indexed(0..mesh.index_count, 0, 0..1);
            }
        } else if key.mode == ShadingMode::Reference {
            // One full-screen triangle; the fragment stage ray-casts the exact surface.
            if let Some(surface) = &mesh.surface {
                pass.set_bind_group(1, surface, &[]);
                pass.draw(0..3, 0..1);
            }
        } else if key.mode == ShadingMode::Flat {
            pass.set_vertex_buffer(0, mesh.flat_vertices.slice(..));
            pass.draw(0..mesh.flat_vertex_count, 0..1);
        } else {
            pass.set_vertex_buffer(0, mesh.smooth_vertices.slice(..));
            pass.set_index_buffer(mesh.indices.slice(..), wgpu::IndexFormat::Uint32);
            pass.draw_indexed(0..mesh.index_count, 0, 0..1);
        }
    }
}

/// A bind group layout of one uniform buffer of `size` bytes at binding 0.
fn uniform_layout(
    device: &wgpu::Device,
    label: &str,
    visibility: wgpu::ShaderStages,
    size: usize,
) -> wgpu::BindGroupLayout {
    device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some(label),
        entries: &[wgpu::BindGroupLayoutEntry {
            binding: 0,
            visibility,
            ty: wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Uniform,
                has_dynamic_offset: false,
                min_binding_size: wgpu::BufferSize::new(size as u64),
            },
            count: None,
        }],
    })
}

/// The reference pass's pipeline: no vertex buffers (a full-screen triangle), depth
/// neither tested nor written (it draws alone), no culling.
fn reference_pipeline(
    device: &wgpu::Device,
    module: &wgpu::ShaderModule,
    layout: &wgpu::PipelineLayout,
    color_format: wgpu::TextureFormat,
    depth_format: Option<wgpu::TextureFormat>,
    sample_count: u32,
) -> wgpu::RenderPipeline {
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some("shadelab reference"),
        layout: Some(layout),
        vertex: wgpu::VertexState {
            module,
            entry_point: Some("vs_main"),
            compilation_options: Default::default(),
            buffers: &[],
        },
        primitive: wgpu::PrimitiveState::default(),
        depth_stencil: depth_format.map(|format| wgpu::DepthStencilState {
            format,
            depth_write_enabled: Some(false),
            depth_compare: Some(wgpu::CompareFunction::Always),
            stencil: wgpu::StencilState::default(),
            bias: wgpu::DepthBiasState::default(),
        }),
        multisample: wgpu::MultisampleState {
            count: sample_count,
            ..Default::default()
        },
        fragment: Some(wgpu::FragmentState {
            module,
            entry_point: Some("fs_main"),
            compilation_options: Default::default(),
            targets: &[Some(wgpu::ColorTargetState {
                format: color_format,
                blend: None,
                write_mask: wgpu::ColorWrites::ALL,
            })],
        }),
        multiview_mask: None,
        cache: None,
    })
}
