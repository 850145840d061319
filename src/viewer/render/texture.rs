//! Panels shown as egui textures: every panel where there is no GPU (drawn by the CPU
//! rasterizer), the derivative and error views (by shading-gpu's compute passes where the
//! viewer's GPU has them and is not a software adapter, read back once; else by the CPU),
//! and the scanline view (CPU).
//! Each is kept until its [`PanelKey`] changes: a teaching view whose inputs did not change
//! is not redrawn. On the wgpu window the pixels reach the screen through [`super::blit`]
//! (one texel a pixel); on the OpenGL one (`--renderer cpu`, the browser's fallback) as egui
//! textures.

use std::sync::Arc;

use eframe::egui::{self, Color32, Rect};
use eframe::egui_wgpu;
use shading_core::image::Rgb8Image;

use super::super::panel_meshes::PanelMeshes;
use super::blit::BlitCallback;
use super::image::{PanelKey, PanelView, panel_image};
use crate::backend::Backend;

/// How a CPU-drawn panel's pixels reach the window.
enum Shown {
    /// An egui texture (the OpenGL window).
    Texture(egui::TextureHandle),
    /// RGBA pixels for [`BlitCallback`] (the wgpu window), with the render count that
    /// made them (its generation: uploaded once).
    Blit { pixels: Arc<[u8]>, generation: u64 },
}

/// One CPU-drawn panel.
struct CpuPanel {
    key: PanelKey,
    shown: Shown,
    image: Rgb8Image,
    caption: Option<String>,
}

/// The CPU-drawn panels, kept between frames.
pub struct TexturePanels {
    slots: [Option<CpuPanel>; 4],
    backend: Backend,
    /// Whether the window is wgpu's, with [`super::blit::PanelBlit`] in its callback
    /// resources.
    blit: bool,
    /// How many panel images were rendered (the reactive-repaint tests read it).
    pub renders: u64,
}

impl Default for TexturePanels {
    fn default() -> Self {
        Self::new(false)
    }
}

impl TexturePanels {
    /// `blit`: the window is wgpu's, with [`super::blit::PanelBlit`] in its callback
    /// resources.
    #[must_use]
    pub fn new(blit: bool) -> Self {
        Self {
            slots: Default::default(),
            backend: Backend::cpu().sharing_visibility(),
            blit,
            renders: 0,
        }
    }

    /// Paints panel `i` into `viewport`, rendering it first if `key` changed: the
    /// derivative and error views with `gpu` where given, everything else with the CPU. A
    /// failure is written into the panel, never a crash.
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
    ) {
        let Some(slot) = self.slots.get_mut(i) else {
            return;
        };
        if slot.as_ref().is_none_or(|p| p.key != key) {
            self.renders += 1;
            let backend = match (key.view, gpu) {
                (PanelView::Derivative | PanelView::Error, Some(gpu)) => gpu,
                _ => &mut self.backend,
            };
            match panel_image(&key, meshes, backend) {
                Ok(rendered) => {
                    let shown = if self.blit {
                        Shown::Blit {
                            pixels: to_rgba(&rendered.image),
                            generation: self.renders,
                        }
                    } else {
                        let color = to_color_image(&rendered.image);
                        Shown::Texture(match slot.take().map(|p| p.shown) {
                            Some(Shown::Texture(mut texture)) => {
                                texture.set(color, egui::TextureOptions::LINEAR);
                                texture
                            }
                            _ => ctx.load_texture(
                                format!("panel {i}"),
                                color,
                                egui::TextureOptions::LINEAR,
                            ),
                        })
                    };
                    *slot = Some(CpuPanel {
                        key,
                        shown,
                        image: rendered.image,
                        caption: rendered.caption,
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
                    return;
                }
            }
        }
        match slot {
            Some(CpuPanel {
                shown: Shown::Texture(texture),
                ..
            }) => {
                let uv = Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0));
                painter.image(texture.id(), viewport, uv, Color32::WHITE);
            }
            Some(CpuPanel {
                shown: Shown::Blit { pixels, generation },
                image,
                ..
            }) => {
                let callback = BlitCallback {
                    slot: i,
                    size: [image.width, image.height],
                    generation: *generation,
                    pixels: pixels.clone(),
                };
                painter.add(egui_wgpu::Callback::new_paint_callback(viewport, callback));
            }
            None => {}
        }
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

    /// Forgets panel `i` (it is drawn by the GPU now).
    pub fn clear(&mut self, i: usize) {
        if let Some(slot) = self.slots.get_mut(i) {
            *slot = None;
        }
    }
}

fn to_rgba(image: &Rgb8Image) -> Arc<[u8]> {
    image
        .pixels
        .chunks_exact(3)
        .flat_map(|p| [p[0], p[1], p[2], 255])
        .collect()
}

fn to_color_image(image: &Rgb8Image) -> egui::ColorImage {
    egui::ColorImage::from_rgb([image.width as usize, image.height as usize], &image.pixels)
}
