//! Measurements shown beside four lessons, computed on the CPU once per change (at most
//! every [`RECOMPUTE_INTERVAL_S`] while the scene keeps changing): the
//! perspective lesson's worst depth ratio with the predicted and measured affine error,
//! the highlight lesson's peak intensity of each mode against the light's position, the
//! normal-weighting lesson's four weightings side by side (shaded, and as normal error),
//! and the terms lesson's grid of every term under every shading mode.

use eframe::egui::{self, Color32};
use egui_plot::{Legend, Line, Plot, PlotPoints, VLine};
use shading_core::glam::{Quat, Vec3};
use shading_core::illumination::TermMask;
use shading_core::illumination::illuminate;
use shading_core::image::Rgb8Image;
use shading_core::metrics::{affine_error_prediction, max_red_difference};
use shading_core::raster::Visibility;
use shading_core::render::{PreparedMesh, render_cpu, render_cpu_rgb8_shared};
use shading_core::scene::Scene;
use shading_core::shading::{Interpolation, ShadingMode};

use super::super::lessons::{self, FigureKind};
use super::super::view::ViewContext;
use crate::palette::mode_rgb;

/// A lesson's measured figure.
#[derive(Clone, Debug, PartialEq)]
pub enum Figures {
    Perspective {
        worst_ratio: f32,
        predicted: f32,
        measured: f32,
    },
    Peaks {
        angles: Vec<f32>,
        curves: Vec<(ShadingMode, Vec<f32>)>,
    },
    /// Small renders in rows and columns, each titled.
    Grid {
        title: String,
        columns: Vec<String>,
        rows: Vec<String>,
        /// Row-major, `rows.len() * columns.len()`.
        cells: Vec<Rgb8Image>,
    },
}

/// A grid cell's side, in pixels.
pub const GRID_CELL: u32 = 84;

const SIZE: u32 = 128;

/// What the figures depend on: the lesson's figure, the scene, the panels, the mesh.
#[derive(Clone, Debug, PartialEq)]
struct FiguresKey {
    kind: FigureKind,
    scene: Scene,
    generation: u64,
}

/// While the scene keeps changing (an orbit, a dragged light), the figures are computed
/// again at most this often (seconds): each is many small renders (the peaks figure 51), a
/// side measurement that need not follow every frame. The last change is always computed.
pub const RECOMPUTE_INTERVAL_S: f64 = 0.15;

/// The figures under the open lesson's explanation, and their cache.
#[derive(Default)]
pub struct LessonFigures {
    cache: Option<(FiguresKey, Figures)>,
    /// When the cached figures were computed (egui's input time, seconds).
    computed_at: f64,
    /// A grid figure's cells as textures, made once per figure.
    textures: Vec<egui::TextureHandle>,
    /// How many times figures were computed (the tests read it).
    pub computations: u64,
}

/// A CPU render, black where it fails (a figure is a side measurement, never a crash).
fn cpu(scene: &Scene, prepared: &PreparedMesh, size: u32) -> shading_core::raster::Framebuffer {
    render_cpu(scene, prepared, &scene.shading, size, size)
        .unwrap_or_else(|_| shading_core::raster::Framebuffer::new(size, size))
}

/// The peak displayed luma of `scene` drawn at 96x96 by the CPU rasterizer, 0 where it
/// fails. `visibility` is the coverage pass of the renders before, shaded from again while
/// the geometry and the camera stay the same.
fn peak_luma(scene: &Scene, prepared: &PreparedMesh, visibility: &mut Option<Visibility>) -> f32 {
    render_cpu_rgb8_shared(scene, prepared, &scene.shading, 96, 96, visibility, false)
        .map_or(0.0, |(image, _)| image.peak_luma())
}

/// The perspective lesson's figure for `scene`: the worst edge depth ratio, the affine
/// error it predicts and the error measured between affine and perspective-correct
/// Gouraud (linear red).
#[must_use]
pub fn perspective_figure(scene: &Scene, prepared: &PreparedMesh) -> Figures {
    let mut scene = scene.in_render_space();
    scene.shading.mode = ShadingMode::Gouraud;
    let lighting = scene.lighting();
    let mesh = &prepared.render_mesh;
    let shade = |i: usize| {
        illuminate(
            mesh.positions[i],
            mesh.normals[i],
            scene.camera.eye,
            &scene.material,
            &lighting,
        )
        .x
        .clamp(0.0, 1.0)
    };
    let (worst_ratio, predicted) = affine_error_prediction(mesh, &scene.camera, shade);
    scene.shading.interpolation = Interpolation::Perspective;
    let correct = cpu(&scene, prepared, SIZE);
    scene.shading.interpolation = Interpolation::Affine;
    let affine = cpu(&scene, prepared, SIZE);
    let measured = max_red_difference(&correct, &affine);
    Figures::Perspective {
        worst_ratio,
        predicted,
        measured,
    }
}

/// The highlight lesson's figure: each mode's peak displayed luma as the lights swing
/// about the vertical axis through the camera's target, -32 to 32 degrees.
#[must_use]
pub fn highlight_peaks_figure(scene: &Scene, prepared: &PreparedMesh) -> Figures {
    let angles: Vec<f32> = (-8..=8).map(|k| k as f32 * 4.0).collect();
    let mut curves = Vec::new();
    // The lights move, the geometry and the camera do not: one coverage pass for all.
    let mut visibility = None;
    for mode in ShadingMode::RASTERIZED {
        let mut peaks = Vec::new();
        for angle in &angles {
            let mut scene = scene.clone();
            scene.shading.mode = mode;
            let target = scene.camera.target;
            for light in &mut scene.lights {
                light.position = target
                    + Quat::from_axis_angle(Vec3::Y, angle.to_radians())
                        * (light.position - target);
            }
            peaks.push(peak_luma(&scene, prepared, &mut visibility));
        }
        curves.push((mode, peaks));
    }
    Figures::Peaks { angles, curves }
}

/// Lesson 10's grid: each term of the equation alone, and their sum (columns), under
/// flat, Gouraud and Phong (rows).
#[must_use]
pub fn terms_grid_figure(scene: &Scene, prepared: &PreparedMesh) -> Figures {
    let terms: Vec<(&str, TermMask)> = TermMask::EACH
        .into_iter()
        .chain([("sum", TermMask::ALL)])
        .collect();
    let mut cells = Vec::new();
    for mode in ShadingMode::RASTERIZED {
        for &(_, mask) in &terms {
            let mut s = scene.clone();
            s.shading.mode = mode;
            s.lighting.terms = mask;
            cells.push(cpu(&s, prepared, GRID_CELL).to_rgb8(s.lighting.gamma, s.image.background));
        }
    }
    Figures::Grid {
        title: "every term alone, and the sum, under each shading method".into(),
        columns: terms.iter().map(|(name, _)| (*name).to_string()).collect(),
        rows: ShadingMode::RASTERIZED
            .iter()
            .map(|m| m.label().to_string())
            .collect(),
        cells,
    }
}

impl LessonFigures {
    /// The open lesson's figures: computed again when what they depend on changed, at most
    /// every [`RECOMPUTE_INTERVAL_S`] while it keeps changing (the figures shown meanwhile
    /// are of the scene that long ago; a repaint is asked for at the interval's end, so the
    /// last change is computed even when nothing else moves).
    fn figures(&mut self, ctx: &egui::Context, view: &ViewContext<'_>) -> Option<&Figures> {
        let kind = lessons::lesson(view.settings.lesson?).figures?;
        let key = FiguresKey {
            kind,
            scene: view.settings.scene.clone(),
            generation: view.generation,
        };
        let now = ctx.input(|i| i.time);
        let stale = match &self.cache {
            None => Some(0.0),
            Some((k, _)) if k.kind != kind => Some(0.0),
            Some((k, _)) if *k != key => Some(RECOMPUTE_INTERVAL_S - (now - self.computed_at)),
            Some(_) => None,
        };
        match stale {
            Some(wait_s) if wait_s > 0.0 => {
                ctx.request_repaint_after(std::time::Duration::from_secs_f64(wait_s));
            }
            Some(_) => {
                let figures = match kind {
                    FigureKind::Perspective => perspective_figure(&key.scene, view.prepared),
                    FigureKind::HighlightPeaks => highlight_peaks_figure(&key.scene, view.prepared),
                    FigureKind::TermsGrid => terms_grid_figure(&key.scene, view.prepared),
                };
                self.textures.clear();
                self.cache = Some((key, figures));
                self.computed_at = now;
                self.computations += 1;
            }
            None => {}
        }
        self.shown()
    }

    /// The figures shown now, if any (the tests compare them with a fresh computation).
    #[must_use]
    pub fn shown(&self) -> Option<&Figures> {
        self.cache.as_ref().map(|(_, f)| f)
    }

    /// The figures of the open lesson, under its explanation.
    pub fn ui(&mut self, ui: &mut egui::Ui, view: &ViewContext<'_>) {
        // The grid's textures are made once per figure (not its images copied every frame).
        let grid_cells = match self.figures(ui.ctx(), view) {
            Some(Figures::Grid { cells, .. }) => Some(cells.len()),
            _ => None,
        };
        if grid_cells.is_some_and(|n| n != self.textures.len())
            && let Some((_, Figures::Grid { cells, .. })) = &self.cache
        {
            self.textures = cells
                .iter()
                .enumerate()
                .map(|(i, image)| {
                    let color = egui::ColorImage::from_rgb(
                        [image.width as usize, image.height as usize],
                        &image.pixels,
                    );
                    ui.ctx().load_texture(
                        format!("lesson figure {i}"),
                        color,
                        egui::TextureOptions::LINEAR,
                    )
                })
                .collect();
        }
        let textures = &self.textures;
        match self.shown() {
            Some(Figures::Grid {
                title,
                columns,
                rows,
                ..
            }) => {
                ui.label(title.as_str());
                egui::Grid::new("lesson figure grid")
                    .spacing([6.0, 4.0])
                    .show(ui, |ui| {
                        ui.label("");
                        for c in columns {
                            ui.label(egui::RichText::new(c.as_str()).small());
                        }
                        ui.end_row();
                        for (r, row) in rows.iter().enumerate() {
                            ui.label(row.as_str());
                            for c in 0..columns.len() {
                                if let Some(t) = textures.get(r * columns.len() + c) {
                                    let side = GRID_CELL as f32;
                                    ui.image((t.id(), egui::vec2(side, side)));
                                }
                            }
                            ui.end_row();
                        }
                    });
            }
            Some(Figures::Perspective {
                worst_ratio,
                predicted,
                measured,
            }) => {
                ui.label(format!(
                    "worst edge depth ratio r = {worst_ratio:.2}; predicted worst affine error (sqrt(r)-1)/(sqrt(r)+1) x colour range = {predicted:.3}; measured on this view (Gouraud, linear red) = {measured:.3}"
                ));
            }
            Some(Figures::Peaks { angles, curves }) => {
                ui.label("peak intensity of each mode as the light swings around the vertical axis (0 = now)");
                Plot::new("peaks")
                    .height(110.0)
                    .legend(Legend::default())
                    .show(ui, |plot| {
                        for (mode, peaks) in curves {
                            let points: Vec<[f64; 2]> = angles
                                .iter()
                                .zip(peaks)
                                .map(|(a, p)| [f64::from(*a), f64::from(*p)])
                                .collect();
                            let [r, g, b] = mode_rgb(*mode);
                            plot.line(
                                Line::new(mode.label(), PlotPoints::from(points))
                                    .color(Color32::from_rgb(r, g, b)),
                            );
                        }
                        plot.vline(VLine::new("now", 0.0).color(Color32::from_gray(140)));
                    });
            }
            None => {}
        }
    }
}
