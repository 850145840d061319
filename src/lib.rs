//! The shadelab application: the command line and the viewer.
//! Everything that knows about files, windows and input lives here; shading-core and
//! shading-gpu know nothing of it.

/// mimalloc keeps freed pages for reuse: a frame's framebuffer and visibility buffer
/// (tens of megabytes at 1024x1024) would otherwise be returned to the kernel and faulted in
/// again, zeroed, every frame, and page faults serialize the rasterizer's threads.
#[cfg(not(target_arch = "wasm32"))]
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

pub mod animate;
pub mod atomic_file;
pub mod backend;
#[cfg(not(target_arch = "wasm32"))]
pub mod bench;
pub mod commands;
pub mod compose;
pub mod explain;
pub mod lab;
pub mod palette;
pub mod png_file;
pub mod text;
pub mod viewer;
