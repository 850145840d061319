//! The explain window: Alt + click pins a pixel of a panel, and the window writes the
//! lecture's equation with its numbers filled in for flat, Gouraud and Phong side by side
//! (the text of `shadelab explain`, from shading-core's `explain_pixel`), for that pixel at
//! the panel's size on screen. A ring marks the pixel on every panel. Recomputed only when
//! the scene, the mesh, the panel size or the pin changes.

use eframe::egui::{self, Color32, Pos2, Rect};
use shading_core::explain::{PixelExplanation, explain_pixel};
use shading_core::scene::Scene;

use super::super::commands::{Command, Pin};
use super::super::view::{ViewContext, aspect_of, panel_pixels};
use crate::explain::{EQUATION, mode_text};

/// Everything the explanation depends on.
#[derive(Clone, Debug, PartialEq)]
struct Key {
    scene: Scene,
    generation: u64,
    pixel: [u32; 2],
}

#[derive(Default)]
pub struct ExplainWindow {
    pub pin: Option<Pin>,
    cache: Option<(Key, PixelExplanation)>,
    /// How many explanations were computed (tests of the cache read it).
    pub computed: u64,
}

/// Where the pinned pixel's centre is on a panel.
#[must_use]
pub fn pin_position(pin: &Pin, viewport: Rect) -> Pos2 {
    viewport.min + egui::vec2(pin.uv[0] * viewport.width(), pin.uv[1] * viewport.height())
}

/// The pin of a click at `pointer` on panel `panel`.
#[must_use]
pub fn pin_at(panel: usize, pointer: Pos2, viewport: Rect) -> Pin {
    let d = pointer - viewport.min;
    Pin {
        panel,
        uv: [
            (d.x / viewport.width().max(1.0)).clamp(0.0, 1.0),
            (d.y / viewport.height().max(1.0)).clamp(0.0, 1.0),
        ],
    }
}

impl ExplainWindow {
    /// The explanation last shown, while a pixel is pinned.
    #[must_use]
    pub fn shown(&self) -> Option<&PixelExplanation> {
        self.pin?;
        self.cache.as_ref().map(|(_, e)| e)
    }

    /// The explanation of the pinned pixel, computed if its key changed.
    fn explanation(
        &mut self,
        view: &ViewContext<'_>,
        pixels_per_point: f32,
    ) -> Option<&PixelExplanation> {
        let pin = self.pin?;
        let viewport = view.layouts.get(pin.panel)?.viewport;
        let [width, height] = panel_pixels(viewport, pixels_per_point);
        let mut scene = view.panel_scene(pin.panel.min(2), aspect_of(viewport));
        scene.image.width = width;
        scene.image.height = height;
        let at = |uv: f32, n: u32| ((uv * n as f32) as u32).min(n - 1);
        let key = Key {
            scene,
            generation: view.generation,
            pixel: [at(pin.uv[0], width), at(pin.uv[1], height)],
        };
        if self.cache.as_ref().is_none_or(|(k, _)| *k != key) {
            let [x, y] = key.pixel;
            let (prepared, _) = view.meshes.for_scene(&key.scene);
            let explained = explain_pixel(&key.scene, &prepared, x, y).ok()?;
            self.computed += 1;
            self.cache = Some((key, explained));
        }
        self.cache.as_ref().map(|(_, e)| e)
    }

    /// The window, while a pixel is pinned; closing it removes the pin.
    pub fn show(
        &mut self,
        ctx: &egui::Context,
        view: &ViewContext<'_>,
        commands: &mut Vec<Command>,
    ) {
        let ppp = ctx.pixels_per_point();
        let Some(explained) = self.explanation(view, ppp).cloned() else {
            return;
        };
        let Some((key, _)) = &self.cache else {
            return;
        };
        let scene = &key.scene;
        let custom = self.pin.is_some_and(|p| view.panel_lab(p.panel).is_some());
        let mut open = true;
        let [x, y] = explained.pixel;
        // Over the side panel, so that the shaded panels stay visible.
        egui::Window::new("Explain this pixel")
            .open(&mut open)
            .default_pos(ctx.content_rect().left_top() + egui::vec2(8.0, 40.0))
            .default_width(400.0)
            .show(ctx, |ui| {
                ui.label(format!(
                    "Pixel ({x}, {y}) of panel {} ({}x{} pixels). Alt + click another pixel to move the pin.",
                    self.pin.map_or(1, |p| p.panel + 1),
                    explained.size[0],
                    explained.size[1]
                ));
                if custom {
                    ui.colored_label(
                        Color32::from_rgb(230, 170, 90),
                        "This panel draws your GLSL, which runs on the GPU only: the numbers below are shading-core's built-in modes at this pixel, the answers your shader is checked against.",
                    );
                }
                ui.label(egui::RichText::new(EQUATION).monospace().strong());
                egui::ScrollArea::vertical().max_height(560.0).show(ui, |ui| {
                    for m in &explained.modes {
                        ui.separator();
                        ui.label(egui::RichText::new(mode_text(m, &explained, scene)).monospace());
                    }
                });
            });
        if !open {
            commands.push(Command::CloseExplain);
        }
    }
}

/// The ring that marks the pinned pixel on a panel.
pub fn paint_pin(painter: &egui::Painter, pin: &Pin, viewport: Rect) {
    let center = pin_position(pin, viewport);
    for (radius, color) in [
        (7.0, Color32::BLACK),
        (6.0, Color32::from_rgb(255, 60, 200)),
    ] {
        painter.circle_stroke(center, radius, egui::Stroke::new(2.0, color));
    }
}
