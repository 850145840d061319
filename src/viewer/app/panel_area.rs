//! The panel area of each frame: the layout of the panels, their captions and legends,
//! the pointer over them, and each panel drawn, by the GPU through a paint callback or as
//! a texture ([`crate::viewer::render`]).

use eframe::egui::{self, Color32, Sense};
use eframe::egui_wgpu;
use shading_core::color::encode_rgb8;
use shading_gpu::PassKind;

use super::ViewerApp;
use crate::viewer::commands::Command;
use crate::viewer::overlays::Projector;
use crate::viewer::render::gpu::PanelCallback;
use crate::viewer::render::image::{PanelKey, PanelView};
use crate::viewer::settings::Settings;
use crate::viewer::view::{self, aspect_of};
use crate::viewer::{settings, teaching, ui, windows};

impl ViewerApp {
    /// The caption of panel `i`'s normal-error view (of the normals it draws), computed
    /// once per mesh.
    fn normal_error_caption(&mut self, i: usize) -> String {
        let scene = view::panel_scene(&self.state.settings, i, 1.0);
        let (mesh, generation) = self.state.meshes.for_scene(&scene);
        if let Some((_, caption)) = self
            .normal_error_captions
            .iter()
            .find(|(g, _)| *g == generation)
        {
            return caption.clone();
        }
        let caption = teaching::normal_error_caption(&mesh.render_mesh);
        // A handful at most: one per weighting shown, of the current mesh.
        self.normal_error_captions.truncate(7);
        self.normal_error_captions
            .insert(0, (generation, caption.clone()));
        caption
    }

    /// A custom panel's caption line: how close the Shader lab's program is to its target.
    fn custom_caption(&self) -> String {
        match (&self.state.lab_program, &self.state.lab_verdict) {
            (None, _) => "no shader compiled yet: open the Shader lab".into(),
            (Some(_), Some((target, verdict))) => format!(
                "vs {}: {}",
                target.label(),
                verdict.summary().replace(" of covered pixels", "")
            ),
            (Some(_), None) => "custom GLSL (Shader lab)".into(),
        }
    }

    /// The panels: layout, captions, input, pixels and what is drawn over them.
    pub(super) fn panels_ui(&mut self, ui: &mut egui::Ui, commands: &mut Vec<Command>) {
        self.race_keys.clear();
        let area = ui.max_rect().shrink(view::PANEL_GAP);
        let n = view::panel_count(&self.state.settings, self.state.exact_surface());
        let label_height =
            (ui.text_style_height(&egui::TextStyle::Heading) * 2.3).min(area.height() * 0.3);
        let ppp = ui.ctx().pixels_per_point();
        self.layouts = view::layout_panels(&self.state.settings, area, n, label_height, ppp);
        ui::panels::paint_gaps(ui.painter(), ui.max_rect(), area, &self.layouts);
        for i in 0..n {
            let layout = self.layouts[i].clone();
            let settings = &self.state.settings;
            let normal_error = settings.shaded_panel(i).is_some_and(|p| p.normal_error)
                || (i == 3 && settings.fourth_panel == settings::FourthPanel::NormalError);
            let custom = settings.shaded_panel(i).is_some_and(|p| p.custom) && !normal_error;
            let caption = match self.texture_panels.caption(i) {
                Some(caption) => Some(caption.to_string()),
                None if normal_error => Some(self.normal_error_caption(i)),
                None if custom => Some(self.custom_caption()),
                None => None,
            };
            ui::panels::panel_label_ui(ui, &layout, caption.as_deref());
            let viewport = layout.viewport;
            if viewport.width() < 1.0 || viewport.height() < 1.0 {
                continue;
            }
            let response = ui.interact(
                viewport,
                ui.scope_id().with(("shadelab panel", i)),
                Sense::click_and_drag(),
            );
            let projector = |settings: &Settings| Projector {
                clip_from_world: view::panel_scene(settings, i, aspect_of(viewport))
                    .in_render_space()
                    .camera
                    .clip_from_world(aspect_of(viewport)),
                rect: viewport,
            };
            let before_input = projector(&self.state.settings);
            self.input.handle(
                ui,
                &response,
                &before_input,
                &mut self.state.settings,
                commands,
            );
            self.draw_panel(ui, i, viewport, ppp);
            let projector = projector(&self.state.settings);
            let painter = ui.painter_at(viewport);
            // The overlays show the normals this panel draws (its own, if it has them).
            let panel_scene = view::panel_scene(&self.state.settings, i, aspect_of(viewport));
            let (panel_mesh, _) = self.state.meshes.for_scene(&panel_scene);
            ui::panels::paint_over_panel(
                &painter,
                i,
                &projector,
                &self.state.settings,
                &panel_mesh,
                self.input.dragging_light,
            );
            let settings = &self.state.settings;
            if i == 3 && !settings.answer_hidden() {
                match settings.fourth_panel {
                    settings::FourthPanel::Difference(..)
                        if settings.ab_show == settings::AbShow::Difference =>
                    {
                        ui::panels::paint_difference_legend(
                            &painter,
                            viewport,
                            settings.difference_range_codes,
                            "",
                        );
                    }
                    settings::FourthPanel::Error(_) => ui::panels::paint_difference_legend(
                        &painter,
                        viewport,
                        shading_core::error_map::ERROR_RANGE_CODES,
                        " than the reference",
                    ),
                    _ => {}
                }
            }
            if let Some(pin) = &self.windows.explain.pin {
                windows::explain::paint_pin(&painter, pin, viewport);
            }
            if response.clicked()
                && ui.input(|input| input.modifiers.alt)
                && let Some(pointer) = response.interact_pointer_pos()
            {
                commands.push(Command::PinExplain(windows::explain::pin_at(
                    i, pointer, viewport,
                )));
            }
            if response.hovered()
                && !response.dragged()
                && ui.input(|input| input.modifiers.alt)
                && let Some(pointer) = response.hover_pos()
                && let Some(text) =
                    windows::inspector::inspector_text(&self.view(), i, pointer, viewport)
            {
                response.on_hover_ui_at_pointer(|ui| {
                    ui.label(egui::RichText::new(text).monospace());
                });
            }
        }
        self.race_renderers(ui.ctx());
    }

    /// On a software adapter, the first frame that drew shaded panels on the CPU draws them
    /// again on each renderer and keeps the faster ([`crate::viewer::render::race`]); where
    /// the adapter won, the next frame draws them on it.
    fn race_renderers(&mut self, ctx: &egui::Context) {
        let keys = std::mem::take(&mut self.race_keys);
        if keys.is_empty() || !self.renderer.race_pending() {
            return;
        }
        let (prepared, generation) = (&self.state.prepared, self.state.generation);
        if self
            .renderer
            .run_race(&keys, &self.state.meshes, prepared, generation)
        {
            self.texture_panels.clear_all();
        }
        // The status line names the outcome.
        ctx.request_repaint();
    }

    /// Panel `i`'s pixels: a GPU paint callback for the shaded panels, the analytic
    /// reference and the normal-error view where there is a GPU; else, and for the other
    /// teaching views, a texture (the derivative and error views drawn by the GPU's compute
    /// passes where it has them and is not a software adapter).
    fn draw_panel(&mut self, ui: &egui::Ui, i: usize, viewport: egui::Rect, ppp: f32) {
        let painter = ui.painter_at(viewport);
        let scene = view::panel_scene(&self.state.settings, i, aspect_of(viewport));
        let fourth = self.state.settings.fourth_panel;
        // The GPU's reference pass ray-casts analytic surfaces; the teapot's patches are
        // drawn (finely tessellated) into a texture by the CPU rasterizer.
        let analytic = self.state.exact_surface() == settings::ExactSurface::Analytic;
        let pass = match (i, fourth) {
            _ if self
                .state
                .settings
                .shaded_panel(i)
                .is_some_and(|p| p.normal_error) =>
            {
                Some(PassKind::NormalError)
            }
            _ if self.view().panel_lab(i).is_some() => {
                Some(PassKind::Lab(crate::lab::CHECK_PROGRAM_ID))
            }
            (0..=2, _) | (_, settings::FourthPanel::Panel(_)) => Some(PassKind::Shade),
            (_, settings::FourthPanel::Reference) if analytic => Some(PassKind::Shade),
            (_, settings::FourthPanel::NormalError) => Some(PassKind::NormalError),
            _ => None,
        };
        // A student's GLSL runs only on the GPU, a software one included.
        let on_gpu = |pass: &PassKind| {
            self.renderer.shades_on_gpu()
                || (matches!(pass, PassKind::Lab(_)) && self.renderer.uses_gpu())
        };
        if let Some(pass) = pass.filter(on_gpu) {
            self.texture_panels.clear(i);
            if pass == PassKind::NormalError {
                let [r, g, b] = shading_core::normal_error::NORMAL_ERROR_BACKGROUND;
                painter.rect_filled(viewport, 0.0, Color32::from_rgb(r, g, b));
            }
            let (mesh, generation) = self.state.meshes.for_scene(&scene);
            let callback = PanelCallback::new(
                i,
                &scene,
                aspect_of(viewport),
                pass,
                mesh,
                generation,
                // The scene's mesh is shared; a panel with its own normals has its own.
                if generation == self.state.generation {
                    0
                } else {
                    i + 1
                },
            )
            .with_lab(self.view().panel_lab(i));
            painter.add(egui_wgpu::Callback::new_paint_callback(viewport, callback));
            return;
        }
        // The window's clear colour is this background already; a panel with no image yet
        // might leave something to cover. (Over an image a fill would only cost: every
        // filled pixel is shaded, twice here, on a software adapter.)
        if self.texture_panels.panel(i).is_none() {
            let [r, g, b] = encode_rgb8(scene.image.background, scene.lighting.gamma);
            painter.rect_filled(viewport, 0.0, Color32::from_rgb(r, g, b));
        }
        let size = view::panel_pixels(viewport, ppp);
        let key = PanelKey::new(&self.view(), i, size);
        // The derivative and error views draw the mesh: on a software adapter the CPU
        // rasterizer does that too (lavapipe's draws grow memory, see `shades_on_gpu`).
        // A student's GLSL needs a GPU wherever it is drawn.
        let (prepared, generation) = (&self.state.prepared, self.state.generation);
        if self.renderer.race_pending() && key.view == PanelView::Shaded && !key.draws_glsl() {
            self.race_keys.push(key.clone());
        }
        // A software GPU beside the OpenGL window that won the race draws the shaded views
        // (only those: the rest stay as they were).
        let gpu_shades = self.renderer.shades_textures_on_gpu() && key.view == PanelView::Shaded;
        let gpu = if self.renderer.shades_on_gpu() || gpu_shades {
            Some(self.renderer.export_backend(prepared, generation))
        } else if key.draws_glsl() {
            self.renderer.glsl_backend(prepared, generation)
        } else {
            None
        };
        let gpu_failed = self.texture_panels.paint(
            ui.ctx(),
            &painter,
            i,
            viewport,
            key,
            &self.state.meshes,
            gpu,
            gpu_shades,
        );
        if let Some(why) = gpu_failed {
            self.renderer.race_lost(&why);
            self.state.status = Some(format!(
                "the software GPU failed drawing a panel ({why}): the CPU rasterizer draws them"
            ));
        }
    }
}
