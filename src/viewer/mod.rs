//! The comparison viewer: one mesh, three (or four) panels side by side, one orbit camera,
//! every control a teacher needs. eframe + egui on wgpu; without a usable GPU adapter it
//! runs on OpenGL and draws with the CPU rasterizer into egui textures, and says so.
//!
//! The layout (see README, "Architecture"): [`state`] is the document and knows nothing of
//! egui; [`view`] holds the pure functions from settings to panels; `render` draws the
//! panels, laid out and decorated by `app::panel_area`; `input`, `ui` and [`windows`]
//! edit the settings and push `commands`; this file orders the frame and runs the
//! commands.

mod app;
mod args;
mod commands;
mod controls;
#[cfg(not(target_arch = "wasm32"))]
mod crash_report;
pub mod examples;
mod export;
pub mod files;
mod frame_stats;
mod input;
pub mod lessons;
mod overlays;
mod panel_controls;
mod panel_meshes;
mod render;
mod screenshot;
pub mod settings;
mod soak;
mod software_webgl;
pub mod state;
mod teaching;
mod ui;
pub mod view;
#[cfg(target_arch = "wasm32")]
pub mod web;
pub mod windows;

#[cfg(not(target_arch = "wasm32"))]
use std::sync::{Arc, Mutex};

#[cfg(not(target_arch = "wasm32"))]
use anyhow::anyhow;
#[cfg(not(target_arch = "wasm32"))]
use eframe::egui;

pub use self::app::ViewerApp;
pub use self::args::ViewArgs;

/// Starts the viewer. Tries wgpu first; if no adapter works, OpenGL with the CPU
/// rasterizer. On a software Vulkan GPU, OpenGL and the CPU rasterizer first
/// (`window_on_gl`). A panic leaves a report (`crash_report.rs`) and says where.
#[cfg(not(target_arch = "wasm32"))]
pub fn run(args: ViewArgs) -> anyhow::Result<()> {
    crash_report::install();
    crash_report::run_caught(|| run_window(args))
}

#[cfg(not(target_arch = "wasm32"))]
fn run_window(args: ViewArgs) -> anyhow::Result<()> {
    let outcome = Arc::new(Mutex::new(None::<String>));
    let options = |renderer| eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_inner_size([1280.0, 800.0])
            .with_min_inner_size([320.0, 240.0])
            .with_title("shadelab")
            .with_app_id("shadelab")
            .with_drag_and_drop(true),
        renderer,
        depth_buffer: 32,
        ..Default::default()
    };
    let start = |renderer, args: &ViewArgs| {
        let (args, outcome) = (args.clone(), outcome.clone());
        eframe::run_native(
            "shadelab",
            options(renderer),
            Box::new(move |cc| Ok(Box::new(ViewerApp::new(cc, args, outcome)))),
        )
    };
    let on_gl = window_on_gl(&args);
    if on_gl.cpu {
        if let Err(gl_error) = start(eframe::Renderer::Glow, &on_gl) {
            if args.cpu {
                return Err(anyhow!("could not open a window: {gl_error}"));
            }
            eprintln!("shadelab: OpenGL could not start ({gl_error}); trying wgpu");
            start(eframe::Renderer::Wgpu, &args)
                .map_err(|e| anyhow!("could not open a window: {e}"))?;
        }
    } else if let Err(wgpu_error) = start(eframe::Renderer::Wgpu, &args) {
        eprintln!(
            "shadelab: wgpu could not start ({wgpu_error}); trying OpenGL with the CPU rasterizer"
        );
        start(eframe::Renderer::Glow, &args)
            .map_err(|e| anyhow!("could not open a window: {e}"))?;
    }
    match outcome.lock().ok().and_then(|mut o| o.take()) {
        Some(error) => Err(anyhow!(error)),
        None => Ok(()),
    }
}

/// `args`, with the window moved to OpenGL and the panels to the CPU rasterizer where wgpu's
/// adapter is a software Vulkan GPU and `--renderer` left the choice to the viewer. The panels are
/// the CPU's there anyway (see `render::PanelRenderer::shades_on_gpu`), and egui's own
/// drawing is what then costs: lavapipe runs every branch of egui-wgpu's fragment shader
/// for every pixel (the manual texture filter as well as the sampler), which made an
/// orbiting frame of the default scene about 2.6 times what the same frame takes through
/// OpenGL on the same Mesa (docs/performance.md, "Frame times of the viewer and its
/// lessons"). What only a GPU draws (a student's GLSL, the exports) is drawn on the software
/// GPU without a window (`render::PanelRenderer::export_backend`). Where OpenGL does not
/// start, the caller goes back to wgpu.
#[cfg(not(target_arch = "wasm32"))]
fn window_on_gl(args: &ViewArgs) -> ViewArgs {
    let mut on_gl = args.clone();
    if args.cpu || args.gpu_panels {
        return on_gl;
    }
    // A software Vulkan driver (lavapipe, where this was measured; SwiftShader): a software
    // GPU on wgpu's own OpenGL backend could not draw beside the window's OpenGL context (a
    // student's GLSL, the exports), and WARP's machines often have no OpenGL worth the
    // name, so those keep the wgpu window.
    if let Some(adapter) =
        shading_gpu::AdapterDescription::probe().filter(|a| a.is_software && a.backend == "Vulkan")
    {
        on_gl.cpu = true;
        on_gl.software_gpu = Some(
            adapter
                .name
                .split(" (")
                .next()
                .unwrap_or(&adapter.name)
                .into(),
        );
    }
    on_gl
}
