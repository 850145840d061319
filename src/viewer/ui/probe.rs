//! The scanline probe, docked under the panels (it never covers them or the lesson text):
//! intensity along the probe line for every visible panel and the analytic reference, with
//! vertical markers where the line crosses polygon edges, and beside it a plot of the first
//! difference (the discontinuities behind Mach bands). The values are those displayed (luma
//! of the encoded pixels, before 8-bit rounding).

use eframe::egui::{self, Color32};
use egui_plot::{Legend, Line, Plot, PlotPoints, VLine};
use shading_core::glam::Vec2;
use shading_core::profile::{Profile, add_edge_crossings, profile_encoded};

use shading_core::render::render_cpu;
use shading_core::shading::ShadingMode;

use super::super::commands::Command;
use super::super::settings::Probe;
use super::super::view::ViewContext;
use crate::palette::mode_rgb;

/// What the probe's curves depend on: the panels' scenes, the mesh, the probe, the size.
#[derive(Clone, Debug, PartialEq)]
struct ProbeKey {
    scenes: Vec<shading_core::scene::Scene>,
    generation: u64,
    probe: Probe,
    size: [u32; 2],
}

/// The probe's curves, computed on the CPU once per change of its key.
struct ProbeData {
    key: ProbeKey,
    /// Name, colour (the mode's), dashed (a mode already drawn), profile.
    curves: Vec<(String, Color32, bool, Profile)>,
    crossings: Vec<f32>,
}

/// The docked probe and its cache.
#[derive(Default)]
pub struct ProbePanel {
    cache: Option<ProbeData>,
}

/// A curve's name, colour, intensity points and first-difference points.
type Curve = (String, Color32, bool, Vec<[f64; 2]>, Vec<[f64; 2]>);

/// A curve in its mode's colour, dashed where an earlier panel has the same mode.
fn styled<'a>(line: Line<'a>, color: Color32, dashed: bool) -> Line<'a> {
    let line = line.color(color);
    if dashed {
        line.style(egui_plot::LineStyle::dashed_dense())
    } else {
        line
    }
}

fn color32([r, g, b]: [u8; 3]) -> Color32 {
    Color32::from_rgb(r, g, b)
}

impl ProbePanel {
    fn data(&mut self, view: &ViewContext<'_>) -> Option<&ProbeData> {
        let probe = view.settings.probe?;
        let layout = view.layouts.first()?;
        let (w, h) = (
            layout.viewport.width().round().max(1.0) as u32,
            layout.viewport.height().round().max(1.0) as u32,
        );
        let start = Vec2::new(probe.start[0] * w as f32, probe.start[1] * h as f32);
        let end = Vec2::new(probe.end[0] * w as f32, probe.end[1] * h as f32);
        let panel_count = if view.prepared.has_reference() { 4 } else { 3 };
        let aspect = w as f32 / h as f32;
        let key = ProbeKey {
            scenes: (0..panel_count)
                .map(|i| view.panel_scene(i, aspect))
                .collect(),
            generation: view.generation,
            probe,
            size: [w, h],
        };
        if self.cache.as_ref().is_none_or(|d| d.key != key) {
            let mut curves = Vec::new();
            let mut crossings = Vec::new();
            for (i, scene) in key.scenes.iter().enumerate() {
                let (prepared, _) = view.meshes.for_scene(scene);
                let fb = render_cpu(scene, &prepared, &scene.shading, w, h).ok()?;
                let mut p = profile_encoded(&fb, scene.lighting.gamma, start, end);
                if i == 0 {
                    add_edge_crossings(
                        &mut p,
                        &prepared.render_mesh,
                        scene.in_render_space().camera.clip_from_world(aspect),
                        &fb,
                    );
                    crossings = p.edge_crossings.clone();
                }
                let mode = scene.shading.mode;
                let name = if mode == ShadingMode::Reference {
                    "reference".into()
                } else {
                    format!("{} {}", i + 1, mode.label())
                };
                let repeated = key.scenes[..i].iter().any(|s| s.shading.mode == mode);
                curves.push((name, color32(mode_rgb(mode)), repeated, p));
            }
            self.cache = Some(ProbeData {
                key,
                curves,
                crossings,
            });
        }
        self.cache.as_ref()
    }

    /// The probe's bottom panel, while a probe is set; "close" removes the probe.
    pub fn show(&mut self, ui: &mut egui::Ui, view: &ViewContext<'_>, commands: &mut Vec<Command>) {
        if view.settings.probe.is_none() || view.settings.answer_hidden() {
            return;
        }
        let Some(data) = self.data(view) else {
            return;
        };
        let curves: Vec<Curve> = data
            .curves
            .iter()
            .map(|(name, color, dashed, p)| {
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
                (name.clone(), *color, *dashed, values, diffs)
            })
            .collect();
        let crossings = data.crossings.clone();
        // The difference plot's range ignores the few huge steps at the outline, so that
        // the small kinks inside (the Mach bands) stay readable.
        let mut magnitudes: Vec<f32> = data
            .curves
            .iter()
            .flat_map(|(_, _, _, p)| p.first_difference.iter().map(|v| v.abs()))
            .collect();
        magnitudes.sort_by(f32::total_cmp);
        let robust = magnitudes
            .get(magnitudes.len() * 95 / 100)
            .copied()
            .unwrap_or(1.0)
            .max(1.0);
        let y_limit = f64::from(robust) * 2.0;
        egui::Panel::bottom("probe")
            .resizable(true)
            .default_size(230.0)
            .show(ui, |ui| {
                ui.horizontal(|ui| {
                    ui.strong("Scanline probe");
                    if ui.small_button("close").clicked() {
                        commands.push(Command::CloseProbe);
                    }
                    ui.label("Ctrl + drag across a panel to move it. Dashed lines: polygon edges crossed.");
                });
                let plot_height = (ui.available_height() - 22.0).max(60.0);
                ui.columns(2, |columns| {
                    columns[0].label("Intensity along the probe (displayed luma, 0 to 255, before rounding)");
                    Plot::new("probe intensity").height(plot_height).legend(Legend::default()).show(&mut columns[0], |plot| {
                        for (name, color, dashed, values, _) in &curves {
                            plot.line(styled(Line::new(name.clone(), PlotPoints::from(values.clone())), *color, *dashed));
                        }
                        for c in &crossings {
                            plot.vline(VLine::new("edge", f64::from(*c)).color(Color32::from_gray(110)).style(egui_plot::LineStyle::dashed_loose()));
                        }
                    });
                    columns[1].label("First difference (a step is a kink in the intensity: Mach bands)");
                    Plot::new("probe difference").height(plot_height).default_y_bounds(-y_limit, y_limit).legend(Legend::default()).show(&mut columns[1], |plot| {
                        for (name, color, dashed, _, diffs) in &curves {
                            plot.line(styled(Line::new(name.clone(), PlotPoints::from(diffs.clone())), *color, *dashed));
                        }
                        for c in &crossings {
                            plot.vline(VLine::new("edge", f64::from(*c)).color(Color32::from_gray(110)).style(egui_plot::LineStyle::dashed_loose()));
                        }
                    });
                });
            });
    }
}
