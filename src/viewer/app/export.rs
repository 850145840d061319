//! The viewer's export of the comparison on screen (Ctrl+S): the panels as they are laid
//! out, drawn again at the export's scale by [`crate::viewer::export`].

use std::path::Path;

use anyhow::Result;

use super::ViewerApp;
use crate::atomic_file::write_atomically;
use crate::viewer::export::{ExportSetup, export_comparison_png};
use crate::viewer::view::ViewContext;

impl ViewerApp {
    /// Renders every visible panel at `scale` times its size on screen, through the
    /// command line's render path, draws the overlays and labels, and writes one PNG with
    /// the scene embedded (never over an existing file). Returns the image size.
    pub fn export_comparison(&mut self, path: &Path, scale: u32) -> Result<String> {
        self.write_comparison(path, scale, false)
    }

    /// [`ViewerApp::export_comparison`], replacing `path` if `replace` (a save dialog has
    /// asked), in one rename: a failed export keeps the old file.
    pub(super) fn write_comparison(
        &mut self,
        path: &Path,
        scale: u32,
        replace: bool,
    ) -> Result<String> {
        let (png, size) = self.export_comparison_png(scale)?;
        write_atomically(path, &png, replace)?;
        Ok(size)
    }

    /// [`ViewerApp::export_comparison`]'s PNG file as bytes (the browser offers it
    /// as a download), and the image size.
    pub fn export_comparison_png(&mut self, scale: u32) -> Result<(Vec<u8>, String)> {
        let renderer_line = self.renderer.description();
        let setup = ExportSetup {
            pixels_per_point: self.pixels_per_point,
            renderer_line: &renderer_line,
        };
        let view = ViewContext::new(&self.state, &self.layouts);
        let backend = self
            .renderer
            .export_backend(&self.state.prepared, self.state.generation);
        export_comparison_png(&view, backend, &setup, scale)
    }
}
