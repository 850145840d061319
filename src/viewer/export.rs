//! Exports from the viewer: the comparison (every visible panel with its label) rendered
//! offscreen at 1x, 2x or 4x of its size on screen, with the scene embedded, and the
//! scripted in-app screenshot. Files are never overwritten silently.

use std::path::{Path, PathBuf};

use anyhow::{Result, bail};
use eframe::egui;
use shading_core::image::Rgb8Image;
use shading_core::scene::Scene;
use shading_gpu::{FrameDescription, GpuContext, OffscreenRenderer};

use super::overlays::{self, Projector};
use super::{PanelRenderer, ViewerApp, cpu_framebuffer};
use crate::compose::{LabelledPanel, compose};
use crate::png_file::{Embedded, encode_png, write_atomically};

/// The largest exported panel side, in pixels.
pub const MAX_EXPORT_SIDE: u32 = 8192;

/// A file name in the current folder that does not exist yet.
#[must_use]
pub fn fresh_export_path() -> PathBuf {
    let stamp = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_secs())
        .unwrap_or(0);
    let mut path = PathBuf::from(format!("shadelab-compare-{stamp}.png"));
    let mut n = 2;
    while path.exists() {
        path = PathBuf::from(format!("shadelab-compare-{stamp}-{n}.png"));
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

impl ViewerApp {
    /// Renders every visible panel offscreen at `scale` times its size on screen, labels
    /// them, and writes one PNG (never over an existing file). Returns the image size.
    pub fn export_comparison(&mut self, path: &Path, scale: u32) -> Result<String> {
        if self.layouts.is_empty() {
            bail!("nothing to export yet");
        }
        let ppp = self.applied_zoom.max(0.1);
        let mut panels = Vec::new();
        for (i, layout) in self.layouts.clone().iter().enumerate() {
            let side = |v: f32| {
                ((v * ppp).round() as u32)
                    .saturating_mul(scale)
                    .clamp(1, MAX_EXPORT_SIDE)
            };
            let (width, height) = (
                side(layout.viewport.width()),
                side(layout.viewport.height()),
            );
            let scene = self.panel_scene(i);
            let mut image = if i < 3 {
                self.export_panel(&scene, width, height)
            } else {
                self.cpu_panel_image(i, &scene, width, height).0
            };
            // The overlays, as on screen, scaled to the exported size.
            let projector = Projector {
                clip_from_world: self.clip_from_world(i, layout.viewport),
                rect: layout.viewport,
            };
            let lines = overlays::segments(
                &projector,
                &self.render_mesh,
                scene.camera.eye,
                &self.settings.overlays,
            );
            let scale = width as f32 / layout.viewport.width().max(1.0);
            overlays::rasterize(&mut image, &lines, layout.viewport.min, scale);
            let subtitle = match self.cpu_panels.get(i).and_then(|p| p.as_ref()) {
                Some(p) if !p.caption.is_empty() => p.caption.clone(),
                _ => layout.subtitle.clone(),
            };
            panels.push(LabelledPanel {
                title: layout.title.clone(),
                subtitle,
                image,
            });
        }
        let image = compose(&panels);
        let mut scene = self.settings.current_scene();
        scene.shading.mode = self.settings.panels[0].mode;
        let embedded = Embedded {
            scene_toml: scene.to_toml_string(),
            command: "compare".into(),
            description: format!("shadelab viewer export; {}", self.renderer_description()),
        };
        write_atomically(path, &encode_png(&image, &embedded)?, false)?;
        Ok(format!("{}x{}", image.width, image.height))
    }

    /// One rasterized panel at export size: on the viewer's GPU device when it has one.
    fn export_panel(&mut self, scene: &Scene, width: u32, height: u32) -> Rgb8Image {
        if let PanelRenderer::Gpu {
            adapter,
            render_state,
        } = &self.renderer
        {
            let limit = render_state.device.limits().max_texture_dimension_2d;
            if width <= limit && height <= limit {
                let (renderer, generation) = self.export_gpu.get_or_insert_with(|| {
                    let context = GpuContext {
                        device: render_state.device.clone(),
                        queue: render_state.queue.clone(),
                        adapter: adapter.clone(),
                    };
                    (OffscreenRenderer::new(context), u64::MAX)
                });
                if *generation != self.generation {
                    renderer.set_mesh(&self.render_mesh);
                    *generation = self.generation;
                }
                let lighting = scene.lighting();
                return renderer.render(
                    &FrameDescription::from_scene(scene, &lighting),
                    &scene.shading,
                    width,
                    height,
                );
            }
        }
        cpu_framebuffer(scene, &self.render_mesh, width, height)
            .to_rgb8(scene.lighting.gamma, scene.image.background)
    }
}
