//! shading-gpu: shadelab's flat, Gouraud and Phong modes on the GPU with wgpu and the WGSL
//! in `shaders/`. Given a render mesh and per-panel settings it draws into a render pass it
//! is handed or into its own textures with read-back. It knows nothing of the app.

mod compute;
pub mod context;
pub mod derivative;
pub mod error_map;
pub mod frame;
pub mod glsl;
mod lab_pipelines;
mod mesh_buffers;
pub mod offscreen;
pub mod renderer;
pub mod shaders;
mod targets;
pub mod uniforms;

pub use context::{AdapterDescription, GpuContext, GpuError};
pub use derivative::{DerivativePass, GpuDerivativeView};
pub use error_map::{ErrorMapPass, GpuErrorMap};
pub use frame::FrameDescription;
pub use glsl::{CompileError, ShaderProgram, compile_program};
pub use offscreen::OffscreenRenderer;
pub use renderer::{MeshRenderer, PassKind, PipelineKey, Target};
pub use uniforms::FrameUniforms;
pub use wgpu;
