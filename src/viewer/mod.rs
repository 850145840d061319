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
/// rasterizer. A panic leaves a report (`crash_report.rs`) and says where.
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
    let start = |renderer| {
        let (args, outcome) = (args.clone(), outcome.clone());
        eframe::run_native(
            "shadelab",
            options(renderer),
            Box::new(move |cc| Ok(Box::new(ViewerApp::new(cc, args, outcome)))),
        )
    };
    if args.cpu {
        start(eframe::Renderer::Glow).map_err(|e| anyhow!("could not open a window: {e}"))?;
    } else if let Err(wgpu_error) = start(eframe::Renderer::Wgpu) {
        eprintln!(
            "shadelab: wgpu could not start ({wgpu_error}); trying OpenGL with the CPU rasterizer"
        );
        start(eframe::Renderer::Glow).map_err(|e| anyhow!("could not open a window: {e}"))?;
    }
    match outcome.lock().ok().and_then(|mut o| o.take()) {
        Some(error) => Err(anyhow!(error)),
        None => Ok(()),
    }
}
