//! The shadelab application: the command line and the viewer. Everything that knows about
//! files, windows and input lives here; shading-core and shading-gpu know nothing of it.
//!
//! The module families:
//! - **One render path**: [`backend`] (a scene to an image on the GPU or the CPU, for the
//!   command line, the viewer's exports and the benches), and what the command line and
//!   the viewer both use beside it: [`animate`] (the animation engine), [`explain`]
//!   (explain-a-pixel as text and JSON), [`lab`] (the shader lab's targets, programs and
//!   exercises), and natively `bench`.
//! - **The command line** (native only): `cli`, the one module that knows `clap`
//!   (`cli::args` holds every argument); each subcommand's work in a file of its name.
//! - **Files out**: [`png_file`] (PNGs with the scene and shaders embedded),
//!   [`atomic_file`] (all or nothing, never over a file without asking), [`compose`] and
//!   [`text`] (labelled comparisons), [`palette`] (one colour per mode).
//! - **The viewer**: [`viewer`] (eframe and egui, natively and in the browser).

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
#[cfg(not(target_arch = "wasm32"))]
pub mod cli;
pub mod compose;
pub mod explain;
pub mod lab;
pub mod palette;
pub mod png_file;
pub mod text;
pub mod viewer;
