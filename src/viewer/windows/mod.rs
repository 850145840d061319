//! Windows over the panels. Each owns its state and caches and takes a read-only
//! [`ViewContext`](super::view::ViewContext) of the viewer's state.

#[cfg(not(target_arch = "wasm32"))]
pub mod benchmark;
pub mod explain;
pub mod figures;
pub mod help;
pub mod inspector;
pub mod record;
pub mod shader_lab;
