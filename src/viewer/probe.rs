//! The scanline probe window: intensity along the probe line for every visible panel and
//! the analytic reference, with vertical markers where the line crosses polygon edges,
//! and a second plot of the first difference (the discontinuities behind Mach bands).
//! The values are those displayed (luma of the encoded pixels, before 8-bit rounding).

use eframe::egui::{self, Color32};
use egui_plot::{Legend, Line, Plot, PlotPoints, VLine};
use shading_core::glam::Vec2;
use shading_core::profile::{Profile, add_edge_crossings, profile_encoded};

use super::{ViewerApp, cpu_framebuffer};

/// The probe's curves, computed on the CPU once per change of scene, probe or size.
pub struct ProbeData {
    key: String,
    curves: Vec<(String, Profile)>,
    crossings: Vec<f32>,
}

/// A curve's name, its intensity points and its first-difference points.
type Curve = (String, Vec<[f64; 2]>, Vec<[f64; 2]>);

const COLORS: [Color32; 4] = [
    Color32::from_rgb(240, 160, 60),
    Color32::from_rgb(90, 200, 120),
    Color32::from_rgb(90, 160, 250),
    Color32::from_rgb(230, 230, 230),
];

impl ViewerApp {
    fn probe_data(&mut self) -> Option<&ProbeData> {
        let probe = self.settings.probe?;
        let layout = self.layouts.first()?.clone();
        let (w, h) = (
            layout.viewport.width().round().max(1.0) as u32,
            layout.viewport.height().round().max(1.0) as u32,
        );
        let start = Vec2::new(probe.start[0] * w as f32, probe.start[1] * h as f32);
        let end = Vec2::new(probe.end[0] * w as f32, probe.end[1] * h as f32);
        let key = format!(
            "{:?}|{:?}|{}|{w}x{h}|{:?}",
            self.settings.current_scene(),
            self.settings.panels,
            self.generation,
            probe
        );
        if self.probe_cache.as_ref().is_none_or(|d| d.key != key) {
            let mut curves = Vec::new();
            let mut crossings = Vec::new();
            let panel_count = if self.render_mesh.analytic.is_some() {
                4
            } else {
                3
            };
            for i in 0..panel_count {
                let scene = self.panel_scene_with_aspect(i, w as f32 / h as f32);
                let fb = cpu_framebuffer(&scene, &self.render_mesh, w, h);
                let mut p = profile_encoded(&fb, scene.lighting.gamma, start, end);
                if i == 0 {
                    add_edge_crossings(
                        &mut p,
                        &self.render_mesh,
                        scene.camera.clip_from_world(w as f32 / h as f32),
                        &fb,
                    );
                    crossings = p.edge_crossings.clone();
                }
                let name = if i < 3 {
                    format!("{} {}", i + 1, self.settings.panels[i].mode.label())
                } else {
                    "reference".into()
                };
                curves.push((name, p));
            }
            self.probe_cache = Some(ProbeData {
                key,
                curves,
                crossings,
            });
        }
        self.probe_cache.as_ref()
    }

    /// The probe window, while a probe is set.
    pub(super) fn probe_window(&mut self, ctx: &egui::Context) {
        if self.settings.probe.is_none() {
            return;
        }
        let mut open = true;
        let Some(data) = self.probe_data() else {
            return;
        };
        let curves: Vec<Curve> = data
            .curves
            .iter()
            .map(|(name, p)| {
                let values = p
                    .intensity
                    .iter()
                    .enumerate()
                    .map(|(i, v)| [i as f64, f64::from(*v)])
                    .collect();
                let diffs = p
                    .first_difference
                    .iter()
                    .enumerate()
                    .map(|(i, v)| [i as f64 + 0.5, f64::from(*v)])
                    .collect();
                (name.clone(), values, diffs)
            })
            .collect();
        let crossings = data.crossings.clone();
        // The difference plot's range ignores the few huge steps at the outline, so that
        // the small kinks inside (the Mach bands) stay readable.
        let mut magnitudes: Vec<f32> = data
            .curves
            .iter()
            .flat_map(|(_, p)| p.first_difference.iter().map(|v| v.abs()))
            .collect();
        magnitudes.sort_by(f32::total_cmp);
        let robust = magnitudes
            .get(magnitudes.len() * 95 / 100)
            .copied()
            .unwrap_or(1.0)
            .max(1.0);
        let y_limit = f64::from(robust) * 2.0;
        egui::Window::new("Scanline probe")
            .open(&mut open)
            .default_pos(ctx.content_rect().left_bottom() + egui::vec2(10.0, -480.0)).default_size([520.0, 420.0]).show(ctx, |ui| {
            ui.label("Ctrl + drag across a panel to move the probe. Dashed lines: polygon edges crossed.");
            ui.label("Intensity along the probe (displayed luma, 0 to 255, before rounding)");
            Plot::new("probe intensity").height(170.0).legend(Legend::default()).show(ui, |plot| {
                for (k, (name, values, _)) in curves.iter().enumerate() {
                    plot.line(Line::new(name.clone(), PlotPoints::from(values.clone())).color(COLORS[k % 4]));
                }
                for c in &crossings {
                    plot.vline(VLine::new("edge", f64::from(*c)).color(Color32::from_gray(110)).style(egui_plot::LineStyle::dashed_loose()));
                }
            });
            ui.label("First difference (a step here is a kink in the intensity: Mach bands)");
            Plot::new("probe difference").height(150.0).default_y_bounds(-y_limit, y_limit).legend(Legend::default()).show(ui, |plot| {
                for (k, (name, _, diffs)) in curves.iter().enumerate() {
                    plot.line(Line::new(name.clone(), PlotPoints::from(diffs.clone())).color(COLORS[k % 4]));
                }
                for c in &crossings {
                    plot.vline(VLine::new("edge", f64::from(*c)).color(Color32::from_gray(110)).style(egui_plot::LineStyle::dashed_loose()));
                }
            });
        });
        if !open {
            self.settings.probe = None;
        }
    }
}
