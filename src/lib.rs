//! The shadelab application: the command line and the viewer.
//! Everything that knows about files, windows and input lives here; shading-core and
//! shading-gpu know nothing of it.

pub mod animate;
pub mod atomic_file;
pub mod backend;
#[cfg(not(target_arch = "wasm32"))]
pub mod bench;
pub mod commands;
pub mod compose;
pub mod explain;
pub mod palette;
pub mod png_file;
pub mod text;
pub mod viewer;
