//! Measurements shown beside two lessons, computed on the CPU once per change: the
//! perspective lesson's worst depth ratio with the predicted and measured affine error,
//! and the highlight lesson's peak intensity of each mode against the light's position.

use eframe::egui::{self, Color32};
use egui_plot::{Legend, Line, Plot, PlotPoints, VLine};
use shading_core::glam::{Quat, Vec3};
use shading_core::illumination::illuminate;
use shading_core::metrics::{affine_error_prediction, max_red_difference};
use shading_core::render::{PreparedMesh, render_cpu};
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
}

const SIZE: u32 = 128;

/// What the figures depend on: the lesson's figure, the scene, the panels, the mesh.
#[derive(Clone, Debug, PartialEq)]
struct FiguresKey {
    kind: FigureKind,
    scene: Scene,
    generation: u64,
}

/// The figures under the open lesson's explanation, and their cache.
#[derive(Default)]
pub struct LessonFigures {
    cache: Option<(FiguresKey, Figures)>,
}

/// A CPU render, black where it fails (a figure is a side measurement, never a crash).
fn cpu(scene: &Scene, prepared: &PreparedMesh, size: u32) -> shading_core::raster::Framebuffer {
    render_cpu(scene, prepared, &scene.shading, size, size)
        .unwrap_or_else(|_| shading_core::raster::Framebuffer::new(size, size))
}

fn peak_luma(scene: &Scene, prepared: &PreparedMesh) -> f32 {
    cpu(scene, prepared, 96)
        .to_rgb8(scene.lighting.gamma, scene.image.background)
        .peak_luma()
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
            peaks.push(peak_luma(&scene, prepared));
        }
        curves.push((mode, peaks));
    }
    Figures::Peaks { angles, curves }
}

impl LessonFigures {
    fn figures(&mut self, view: &ViewContext<'_>) -> Option<&Figures> {
        let kind = lessons::lesson(view.settings.lesson?).figures?;
        let key = FiguresKey {
            kind,
            scene: view.settings.scene.clone(),
            generation: view.generation,
        };
        if self.cache.as_ref().is_none_or(|(k, _)| *k != key) {
            let figures = match kind {
                FigureKind::Perspective => perspective_figure(&key.scene, view.prepared),
                FigureKind::HighlightPeaks => highlight_peaks_figure(&key.scene, view.prepared),
            };
            self.cache = Some((key, figures));
        }
        self.cache.as_ref().map(|(_, f)| f)
    }

    /// The figures of the open lesson, under its explanation.
    pub fn ui(&mut self, ui: &mut egui::Ui, view: &ViewContext<'_>) {
        match self.figures(view) {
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
