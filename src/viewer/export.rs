//! Exports from the viewer: the comparison (every visible panel with its label) rendered
//! offscreen at 1x, 2x or 4x of its size on screen, with the scene embedded, and the
//! in-app screenshot's PNG. Files are never overwritten silently.

use std::path::Path;
#[cfg(not(target_arch = "wasm32"))]
use std::path::PathBuf;

use anyhow::{Context, Result, bail};
use eframe::egui;
use shading_core::image::Rgb8Image;
use shading_core::scene::Scene;

use super::overlays::{self, Projector};
use super::render::image::{PanelImage, PanelKey, panel_image};
use super::view::{MAX_PANEL_SIDE, ViewContext, aspect_of, panel_pixels};
use crate::atomic_file::write_atomically;
use crate::backend::Backend;
use crate::compose::{LabelledPanel, compose_grid, compose_grid_alpha};
use crate::png_file::{Embedded, encode_png};

/// A file in `folder` that does not exist yet, named by the time
/// (`shadelab-compare-<seconds>.png`, then `-2`, `-3`...).
#[cfg(not(target_arch = "wasm32"))]
#[must_use]
pub fn fresh_export_path(folder: &Path) -> PathBuf {
    let stamp = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_secs())
        .unwrap_or(0);
    let mut path = folder.join(format!("shadelab-compare-{stamp}.png"));
    let mut n = 2;
    while path.exists() {
        path = folder.join(format!("shadelab-compare-{stamp}-{n}.png"));
        n += 1;
    }
    path
}

/// Writes an egui screenshot (RGBA) as an RGB PNG with the scene embedded.
pub fn write_screenshot(
    image: &egui::ColorImage,
    path: &Path,
    force: bool,
    scene: &Scene,
) -> Result<()> {
    let [w, h] = image.size;
    let mut pixels = Vec::with_capacity(w * h * 3);
    for c in &image.pixels {
        pixels.extend_from_slice(&[c.r(), c.g(), c.b()]);
    }
    let rgb = Rgb8Image {
        width: w as u32,
        height: h as u32,
        pixels,
    };
    let embedded = Embedded {
        scene_toml: scene.to_toml_string(),
        command: "view".into(),
        description: "shadelab viewer screenshot".into(),
    };
    write_atomically(path, &encode_png(&rgb, &embedded)?, force)
}

/// What an export needs besides the state: the viewer's pixels per point, and the words
/// for what renders.
pub struct ExportSetup<'a> {
    /// The context's pixels per point (screen scale times zoom), as the panels are drawn.
    pub pixels_per_point: f32,
    pub renderer_line: &'a str,
}

/// The comparison of every visible panel of `view`, rendered through `backend` at `scale`
/// times its size on screen, as PNG bytes with the scene embedded, and the image size.
pub fn export_comparison_png(
    view: &ViewContext<'_>,
    backend: &mut Backend,
    setup: &ExportSetup<'_>,
    scale: u32,
) -> Result<(Vec<u8>, String)> {
    if view.layouts.is_empty() {
        bail!("nothing to export yet");
    }
    let ppp = setup.pixels_per_point.max(0.1);
    let mut panels = Vec::new();
    let mut coverages = Vec::new();
    for (i, layout) in view.layouts.iter().enumerate() {
        // The panel's pixels on screen, times the export's scale.
        let size = panel_pixels(layout.viewport, ppp)
            .map(|side| side.saturating_mul(scale).min(MAX_PANEL_SIDE));
        let key = PanelKey::new(view, i, size);
        let PanelImage {
            mut image,
            caption,
            coverage,
        } = panel_image(&key, view.meshes, backend)
            .with_context(|| format!("rendering panel {}", i + 1))?;
        // The overlays, as on screen, scaled to the exported size.
        let panel_scene = view.panel_scene_on_screen(i);
        let (panel_mesh, _) = view.meshes.for_scene(&panel_scene);
        let render_scene = panel_scene.in_render_space();
        let projector = Projector {
            clip_from_world: render_scene
                .camera
                .clip_from_world(aspect_of(layout.viewport)),
            rect: layout.viewport,
        };
        let lines = overlays::segments(
            &projector,
            &panel_mesh.render_mesh,
            render_scene.camera.eye,
            &view.settings.overlays,
        );
        let to_pixels = size[0] as f32 / layout.viewport.width().max(1.0);
        let unlined = image.clone();
        overlays::rasterize(&mut image, &lines, layout.viewport.min, to_pixels);
        // Overlay lines are drawn, so they are opaque too.
        let mut covered =
            coverage.unwrap_or_else(|| vec![true; (image.width * image.height) as usize]);
        for (i, (a, b)) in image
            .pixels
            .chunks_exact(3)
            .zip(unlined.pixels.chunks_exact(3))
            .enumerate()
        {
            covered[i] |= a != b;
        }
        coverages.push(covered);
        panels.push(LabelledPanel {
            title: layout.caption.title.clone(),
            subtitle: caption.unwrap_or_else(|| layout.caption.subtitle.clone()),
            image,
        });
    }
    // In the arrangement on screen: one row, or rows of as many panels as the first.
    let columns = super::view::columns_of(view.layouts);
    let image = compose_grid(&panels, columns);
    let alpha = view
        .settings
        .export_transparent
        .then(|| compose_grid_alpha(&panels, &coverages, columns));
    let mut scene = view.settings.scene.clone();
    scene.shading.mode = view.settings.panels[0].mode;
    let embedded = Embedded {
        scene_toml: scene.to_toml_string(),
        command: "compare".into(),
        description: format!("shadelab viewer export; {}", setup.renderer_line),
    };
    // A panel drawn by the student's shader: the sources of the program that drew it (not
    // the editor's text, which may not compile) go into the PNG beside the scene.
    let lab = (0..panels.len()).find_map(|i| view.panel_lab(i));
    let extra = lab.as_ref().map(crate::lab::LabProgramRef::png_text);
    Ok((
        crate::png_file::encode_png_with_text(
            &image,
            alpha.as_deref(),
            &embedded,
            extra.as_ref().map_or(&[], |e| e.as_slice()),
        )?,
        format!("{}x{}", image.width, image.height),
    ))
}
