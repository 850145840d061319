//! A mesh on the GPU: the indexed buffer Gouraud and Phong draw, the flat buffer of
//! per-corner face data, the shader lab's per-corner inputs once a program exists, and the
//! exact surface's uniforms for the reference passes. Built once per mesh change.

use bytemuck::{Pod, Zeroable};
use shading_core::mesh::RenderMesh;
use wgpu::util::DeviceExt;

use crate::uniforms::SurfaceUniforms;

/// Vertex of the shared (indexed) buffer used by Gouraud and Phong.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub(crate) struct SmoothVertex {
    position_in_world: [f32; 3],
    n_in_world: [f32; 3],
}

/// Vertex of the flat buffer: one per triangle corner, carrying its polygon's centroid
/// and face normal. Built once per mesh change.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub(crate) struct FlatVertex {
    position_in_world: [f32; 3],
    centroid_in_world: [f32; 3],
    n_in_world: [f32; 3],
}

/// Per triangle corner, beside [`FlatVertex`], for the lab programs.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub(crate) struct LabVertex {
    n_in_world: [f32; 3],
    position_in_object: [f32; 3],
    n_in_object: [f32; 3],
}

/// The [`LabVertex`] of every triangle corner of `mesh`, in draw order.
pub(crate) fn lab_vertices(mesh: &RenderMesh) -> Vec<LabVertex> {
    mesh.triangles
        .iter()
        .flat_map(|triangle| {
            triangle.map(|v| {
                let (position_in_object, n_in_object) = mesh.in_object_space(v as usize);
                LabVertex {
                    n_in_world: mesh.normals[v as usize].to_array(),
                    position_in_object: position_in_object.to_array(),
                    n_in_object: n_in_object.to_array(),
                }
            })
        })
        .collect()
}

pub(crate) struct MeshBuffers {
    pub(crate) smooth_vertices: wgpu::Buffer,
    pub(crate) indices: wgpu::Buffer,
    pub(crate) index_count: u32,
    pub(crate) flat_vertices: wgpu::Buffer,
    pub(crate) flat_vertex_count: u32,
    /// Each corner's vertex normal, and its position and normal in object space, beside
    /// the flat buffer: the lab programs' inputs at locations 1, 4 and 5 (built only once a
    /// program was set, [`MeshRenderer::set_program`]).
    pub(crate) lab_normals: Option<wgpu::Buffer>,
    /// The mesh's exact surface for the reference and normal-error passes, if it has one.
    pub(crate) surface: Option<wgpu::BindGroup>,
}

impl MeshBuffers {
    /// Uploads `mesh`; with `lab_inputs`, also the shader lab programs' per-corner data.
    pub(crate) fn new(
        device: &wgpu::Device,
        mesh: &RenderMesh,
        surface_layout: &wgpu::BindGroupLayout,
        lab_inputs: bool,
    ) -> Self {
        let smooth: Vec<SmoothVertex> = mesh
            .positions
            .iter()
            .zip(&mesh.normals)
            .map(|(p, n)| SmoothVertex {
                position_in_world: p.to_array(),
                n_in_world: n.to_array(),
            })
            .collect();
        let indices: Vec<u32> = mesh.triangles.iter().flatten().copied().collect();
        let flat: Vec<FlatVertex> = mesh
            .triangles
            .iter()
            .zip(&mesh.triangle_polygon)
            .flat_map(|(triangle, &polygon)| {
                let centroid = mesh.polygon_centroids[polygon as usize].to_array();
                let normal = mesh.polygon_normals[polygon as usize].to_array();
                triangle.map(|v| FlatVertex {
                    position_in_world: mesh.positions[v as usize].to_array(),
                    centroid_in_world: centroid,
                    n_in_world: normal,
                })
            })
            .collect();
        // wgpu refuses zero-sized vertex buffers: keep one dummy element.
        let smooth_bytes: &[u8] = if smooth.is_empty() {
            &[0; 24]
        } else {
            bytemuck::cast_slice(&smooth)
        };
        let index_bytes: &[u8] = if indices.is_empty() {
            &[0; 4]
        } else {
            bytemuck::cast_slice(&indices)
        };
        let flat_bytes: &[u8] = if flat.is_empty() {
            &[0; 36]
        } else {
            bytemuck::cast_slice(&flat)
        };
        let lab_normals = lab_inputs.then(|| lab_vertices(mesh));
        let buffer = |label, contents, usage| {
            device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(label),
                contents,
                usage,
            })
        };
        let surface = mesh.analytic.map(|surface| {
            let uniforms = SurfaceUniforms::new(&surface);
            let buffer = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("shadelab surface"),
                contents: bytemuck::bytes_of(&uniforms),
                usage: wgpu::BufferUsages::UNIFORM,
            });
            device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("shadelab surface"),
                layout: surface_layout,
                entries: &[wgpu::BindGroupEntry {
                    binding: 0,
                    resource: buffer.as_entire_binding(),
                }],
            })
        });
        Self {
            smooth_vertices: buffer(
                "shadelab smooth vertices",
                smooth_bytes,
                wgpu::BufferUsages::VERTEX,
            ),
            indices: buffer("shadelab indices", index_bytes, wgpu::BufferUsages::INDEX),
            index_count: indices.len() as u32,
            flat_vertices: buffer(
                "shadelab flat vertices",
                flat_bytes,
                wgpu::BufferUsages::VERTEX,
            ),
            flat_vertex_count: flat.len() as u32,
            lab_normals: lab_normals.as_deref().map(|normals| {
                let bytes: &[u8] = if normals.is_empty() {
                    &[0; 36]
                } else {
                    bytemuck::cast_slice(normals)
                };
                buffer("shadelab lab normals", bytes, wgpu::BufferUsages::VERTEX)
            }),
            surface,
        }
    }
}
