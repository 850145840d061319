//! Panels shown as egui textures: every panel where there is no GPU (drawn by the CPU
//! rasterizer), the derivative and error views (by shading-gpu's compute passes where the
//! viewer's GPU has them and is not a software adapter, read back once; else by the CPU),
//! and the scanline view (CPU).
//! Each is kept until its [`PanelKey`] changes: a teaching view whose inputs did not change
//! is not redrawn.
//! They are shown as egui textures. In a wgpu window on lavapipe a paint callback copying
//! each panel one texel to a pixel was faster (egui-wgpu's shader is slow there) but grew
//! the process's memory as lavapipe's other draws do; on a software adapter the window is
//! OpenGL's now (`viewer::window_on_gl`), which draws the textures fast itself.

use eframe::egui::{self, Color32, Rect};
use shading_core::image::Rgb8Image;

use super::super::panel_meshes::PanelMeshes;
use super::image::{PanelKey, PanelView, panel_image};
use crate::backend::Backend;

/// One CPU-drawn panel.
struct CpuPanel {
    key: PanelKey,
    texture: egui::TextureHandle,
    image: Rgb8Image,
    caption: Option<String>,
    /// Drawn by a GPU (and read back), not by the CPU rasterizer.
    on_gpu: bool,
}

/// The CPU-drawn panels, kept between frames.
pub struct TexturePanels {
    slots: [Option<CpuPanel>; 4],
    backend: Backend,
    /// How many panel images were rendered (the reactive-repaint tests read it).
    pub renders: u64,
}

impl Default for TexturePanels {
    fn default() -> Self {
        Self {
            slots: Default::default(),
            backend: Backend::cpu().sharing_visibility(),
            renders: 0,
        }
    }
}

impl TexturePanels {
    /// Paints panel `i` into `viewport`, rendering it first if `key` changed: the
    /// derivative and error views, the panels that draw a student's GLSL, and with
    /// `gpu_shades` the shaded views too (a software GPU that won the race,
    /// [`super::race`]), with `gpu` where given, everything else with the CPU. A
    /// failure is written into the panel, never a crash; a shaded view the GPU failed to
    /// draw is drawn by the CPU instead, and the GPU's error returned, so that the caller
    /// stops giving it the shaded views.
    #[allow(clippy::too_many_arguments)]
    pub fn paint(
        &mut self,
        ctx: &egui::Context,
        painter: &egui::Painter,
        i: usize,
        viewport: Rect,
        key: PanelKey,
        meshes: &PanelMeshes,
        gpu: Option<&mut Backend>,
        gpu_shades: bool,
    ) -> Option<String> {
        let slot = self.slots.get_mut(i)?;
        let mut gpu_failed = None;
        if slot.as_ref().is_none_or(|p| p.key != key) {
            self.renders += 1;
            let glsl = key.draws_glsl();
            let shaded_on_gpu = key.view == PanelView::Shaded && gpu_shades && !glsl;
            let backend = match (key.view, gpu) {
                (PanelView::Derivative | PanelView::Error, Some(gpu)) => gpu,
                (_, Some(gpu)) if glsl || shaded_on_gpu => gpu,
                _ => &mut self.backend,
            };
            let mut on_gpu = backend.is_gpu();
            let mut image = panel_image(&key, meshes, backend);
            if shaded_on_gpu
                && on_gpu
                && let Err(e) = &image
            {
                gpu_failed = Some(format!("{e:#}"));
                on_gpu = false;
                image = panel_image(&key, meshes, &mut self.backend);
            }
            match image {
                Ok(rendered) => {
                    let color = to_color_image(&rendered.image);
                    let texture = match slot.take() {
                        Some(mut old) => {
                            old.texture.set(color, egui::TextureOptions::LINEAR);
                            old.texture
                        }
                        None => ctx.load_texture(
                            format!("panel {i}"),
                            color,
                            egui::TextureOptions::LINEAR,
                        ),
                    };
                    *slot = Some(CpuPanel {
                        key,
                        texture,
                        image: rendered.image,
                        caption: rendered.caption,
                        on_gpu,
                    });
                }
                Err(e) => {
                    *slot = None;
                    painter.text(
                        viewport.center(),
                        egui::Align2::CENTER_CENTER,
                        format!("{e:#}"),
                        egui::FontId::proportional(14.0),
                        Color32::from_rgb(255, 110, 100),
                    );
                    return gpu_failed;
                }
            }
        }
        if let Some(panel) = slot {
            let uv = Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0));
            painter.image(panel.texture.id(), viewport, uv, Color32::WHITE);
        }
        gpu_failed
    }

    /// The caption panel `i` drew (the error panel's RMSE), if any.
    #[must_use]
    pub fn caption(&self, i: usize) -> Option<&str> {
        self.slots.get(i)?.as_ref()?.caption.as_deref()
    }

    /// Panel `i`'s key and pixels as last drawn.
    #[must_use]
    pub fn panel(&self, i: usize) -> Option<(&PanelKey, &Rgb8Image)> {
        let p = self.slots.get(i)?.as_ref()?;
        Some((&p.key, &p.image))
    }

    /// Whether panel `i`'s texture was drawn by a GPU (read back) rather than the CPU
    /// rasterizer; `None` where no texture shows it (a paint callback draws it, or nothing).
    #[must_use]
    pub fn drawn_on_gpu(&self, i: usize) -> Option<bool> {
        Some(self.slots.get(i)?.as_ref()?.on_gpu)
    }

    /// Forgets panel `i` (it is drawn by the GPU now).
    pub fn clear(&mut self, i: usize) {
        if let Some(slot) = self.slots.get_mut(i) {
            *slot = None;
        }
    }

    /// Forgets every panel (another renderer draws them now).
    pub fn clear_all(&mut self) {
        self.slots = Default::default();
    }
}

fn to_color_image(image: &Rgb8Image) -> egui::ColorImage {
    egui::ColorImage::from_rgb([image.width as usize, image.height as usize], &image.pixels)
}
