//! shading-gpu: shadelab's flat, Gouraud and Phong modes on the GPU with wgpu and the WGSL
//! in `shaders/`. Given a render mesh and per-panel settings it draws into a render pass it
//! is handed or into its own textures with read-back. It knows nothing of the app.
//!
//! The module families:
//! - **The device**: [`context`] (adapter, device, and what the user is told of them;
//!   [`GpuError`]).
//! - **Drawing**: [`renderer`] (the mesh on the GPU and a pipeline per mode, drawn into any
//!   render pass), [`frame`] (what one frame draws and its [`uniforms`]), [`shaders`] (the
//!   WGSL joined per mode), [`offscreen`] (frames into its own targets, read back).
//! - **Teaching views** as compute passes handed an [`OffscreenRenderer`]: [`derivative`]
//!   and [`error_map`].
//! - **The shader lab**: [`glsl`] (a student's GLSL compiled by naga's front end, checked,
//!   its loops bounded; the built-ins' twins), drawn through [`renderer`]'s lab pipelines.

#![warn(missing_docs)]

/// The text of a file of the repository's `shaders/` (`shader_source!("phong.wgsl")`),
/// from where `build.rs` found it.
macro_rules! shader_source {
    ($name:literal) => {
        include_str!(concat!(env!("SHADELAB_SHADERS_DIR"), "/", $name))
    };
}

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

/// The README's example, compiled as a doctest (not run: it needs an adapter).
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeExample;
