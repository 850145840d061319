//! What tests, scripts and the status line read of the running viewer: the renderer, the
//! mesh, the panels as drawn and laid out, and the windows' progress.

use std::path::Path;

use shading_core::image::Rgb8Image;
use shading_core::mesh::RenderMesh;

use super::ViewerApp;
use crate::viewer::render::image::PanelKey;
use crate::viewer::view::PanelLayout;
use crate::viewer::windows;

impl ViewerApp {
    /// Whether panels are drawn by the GPU.
    #[must_use]
    pub fn uses_gpu(&self) -> bool {
        self.renderer.uses_gpu()
    }

    /// The line the status bar shows about the renderer.
    #[must_use]
    pub fn renderer_description(&self) -> String {
        self.renderer.description()
    }

    #[must_use]
    pub fn render_mesh(&self) -> &RenderMesh {
        self.state.render_mesh()
    }

    /// Opens a scene or a mesh (see [`crate::viewer::state::ViewerState::open_path`]).
    pub fn open_path(&mut self, path: &Path) {
        self.state.open_path(path);
    }

    /// How many CPU panel images were rendered (the reactive-repaint tests read it).
    #[must_use]
    pub fn cpu_renders(&self) -> u64 {
        self.texture_panels.renders
    }

    /// The CPU-drawn panels' cache keys, for tests that check a change reached them.
    #[must_use]
    pub fn cpu_panel_keys(&self) -> Vec<Option<PanelKey>> {
        (0..4)
            .map(|i| self.texture_panels.panel(i).map(|(k, _)| k.clone()))
            .collect()
    }

    /// Panel `i`'s pixels as drawn on the CPU, and the size it was laid out at.
    #[must_use]
    pub fn cpu_panel_pixels(&self, i: usize) -> Option<&Rgb8Image> {
        self.texture_panels.panel(i).map(|(_, image)| image)
    }

    /// The caption the CPU drew under panel `i` (a teaching view's figures), if any.
    #[must_use]
    pub fn cpu_panel_caption(&self, i: usize) -> Option<&str> {
        self.texture_panels.caption(i)
    }

    /// The pinned pixel's explanation as the explain window shows it, if a pixel is pinned.
    #[must_use]
    pub fn explained_pixel(&self) -> Option<&shading_core::explain::PixelExplanation> {
        self.windows.explain.shown()
    }

    /// The Record window's progress (frames done, total) while it records, and its last
    /// message.
    #[must_use]
    pub fn recording(&self) -> (Option<(usize, usize)>, Option<&str>) {
        (
            self.windows.record.progress(),
            self.windows.record.message.as_deref(),
        )
    }

    /// The Record window's options and state.
    pub fn record_window(&mut self) -> &mut windows::record::RecordWindow {
        &mut self.windows.record
    }

    /// The open lesson's figures as last shown.
    #[must_use]
    pub fn lesson_figures(&self) -> &crate::viewer::windows::figures::LessonFigures {
        &self.windows.figures
    }

    /// The panels as laid out in the last frame.
    #[must_use]
    pub fn layouts(&self) -> &[PanelLayout] {
        &self.layouts
    }

    /// The Benchmark window's configurations measured so far, and whether it is running.
    #[cfg(not(target_arch = "wasm32"))]
    #[must_use]
    pub fn benchmark_progress(&self) -> (usize, bool) {
        self.windows.benchmark.progress()
    }
}
