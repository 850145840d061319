//! Measurements shown beside two lessons, computed on the CPU once per change: the
//! perspective lesson's worst depth ratio with the predicted and measured affine error,
//! and the highlight lesson's peak intensity of each mode against the light's position.
//! Also the hover inspector's values at a surface point.

use eframe::egui::{self, Color32};
use egui_plot::{Legend, Line, Plot, PlotPoints, VLine};
use shading_core::glam::{Quat, Vec3};
use shading_core::illumination::{illuminate, reflect};
use shading_core::mesh::RenderMesh;
use shading_core::metrics::{affine_error_prediction, max_red_difference};
use shading_core::scene::Scene;
use shading_core::shading::{Interpolation, ShadingMode};

use super::{ViewerApp, cpu_framebuffer};

pub enum Figures {
    Perspective {
        worst_ratio: f32,
        predicted: f32,
        measured: f32,
    },
    Peaks {
        angles: Vec<f32>,
        curves: Vec<(String, Vec<f32>)>,
    },
}

const SIZE: u32 = 128;

fn peak_luma(scene: &Scene, mesh: &RenderMesh) -> f32 {
    let image =
        cpu_framebuffer(scene, mesh, 96, 96).to_rgb8(scene.lighting.gamma, scene.image.background);
    image
        .pixels
        .chunks_exact(3)
        .map(|p| 0.2126 * f32::from(p[0]) + 0.7152 * f32::from(p[1]) + 0.0722 * f32::from(p[2]))
        .fold(0.0, f32::max)
}

impl ViewerApp {
    fn figures(&mut self, lesson: usize) -> Option<&Figures> {
        let key = format!(
            "{lesson}|{:?}|{:?}|{}",
            self.settings.current_scene(),
            self.settings.panels,
            self.generation
        );
        if self.figures_cache.as_ref().is_none_or(|(k, _)| *k != key) {
            let figures = match lesson {
                3 => {
                    let mut scene = self.settings.current_scene();
                    scene.shading.mode = ShadingMode::Gouraud;
                    let lighting = scene.lighting();
                    let mesh = &self.render_mesh;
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
                    let (worst_ratio, predicted) =
                        affine_error_prediction(mesh, &scene.camera, shade);
                    scene.shading.interpolation = Interpolation::Perspective;
                    let correct = cpu_framebuffer(&scene, mesh, SIZE, SIZE);
                    scene.shading.interpolation = Interpolation::Affine;
                    let affine = cpu_framebuffer(&scene, mesh, SIZE, SIZE);
                    let measured = max_red_difference(&correct, &affine);
                    Figures::Perspective {
                        worst_ratio,
                        predicted,
                        measured,
                    }
                }
                1 => {
                    let angles: Vec<f32> = (-8..=8).map(|k| k as f32 * 4.0).collect();
                    let mut curves = Vec::new();
                    for mode in ShadingMode::RASTERIZED {
                        let mut peaks = Vec::new();
                        for angle in &angles {
                            let mut scene = self.settings.current_scene();
                            scene.shading.mode = mode;
                            let target = scene.camera.target;
                            for light in &mut scene.lights {
                                light.position = target
                                    + Quat::from_axis_angle(Vec3::Y, angle.to_radians())
                                        * (light.position - target);
                            }
                            peaks.push(peak_luma(&scene, &self.render_mesh));
                        }
                        curves.push((mode.label().to_string(), peaks));
                    }
                    Figures::Peaks { angles, curves }
                }
                _ => return None,
            };
            self.figures_cache = Some((key, figures));
        }
        self.figures_cache.as_ref().map(|(_, f)| f)
    }

    /// The figures of the open lesson, under its explanation.
    pub(super) fn lesson_figures_ui(&mut self, ui: &mut egui::Ui) {
        let Some(lesson) = self.settings.lesson else {
            return;
        };
        match self.figures(lesson) {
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
                let colors = [
                    Color32::from_rgb(240, 160, 60),
                    Color32::from_rgb(90, 200, 120),
                    Color32::from_rgb(90, 160, 250),
                ];
                ui.label("peak intensity of each mode as the light swings around the vertical axis (0 = now)");
                Plot::new("peaks")
                    .height(110.0)
                    .legend(Legend::default())
                    .show(ui, |plot| {
                        for (k, (name, peaks)) in curves.iter().enumerate() {
                            let points: Vec<[f64; 2]> = angles
                                .iter()
                                .zip(peaks)
                                .map(|(a, p)| [f64::from(*a), f64::from(*p)])
                                .collect();
                            plot.line(
                                Line::new(name.clone(), PlotPoints::from(points))
                                    .color(colors[k % 3]),
                            );
                        }
                        plot.vline(VLine::new("now", 0.0).color(Color32::from_gray(140)));
                    });
            }
            None => {}
        }
    }

    /// The values at the surface point under the pointer, for every panel's mode.
    pub(super) fn inspector_text(
        &self,
        panel: usize,
        pointer: egui::Pos2,
        viewport: egui::Rect,
    ) -> Option<String> {
        let scene = self.panel_scene(panel);
        let (w, h) = (
            viewport.width().max(1.0) as u32,
            viewport.height().max(1.0) as u32,
        );
        let (origin, dir) = scene.camera.ray_through_pixel(
            pointer.x - viewport.left(),
            pointer.y - viewport.top(),
            w,
            h,
        );
        let (triangle, weights, _) = self.render_mesh.pick(origin, dir)?;
        let (point, n) = self.render_mesh.interpolate(triangle, weights);
        let fmt = |v: Vec3| format!("({:+.2}, {:+.2}, {:+.2})", v.x, v.y, v.z);
        let mut text = format!("point {}\nn {}", fmt(point), fmt(n));
        let v = (scene.camera.eye - point).normalize_or_zero();
        text.push_str(&format!("\nv {}", fmt(v)));
        if let Some(light) = scene.lights.first() {
            let l = light.l_in_world(point);
            let r = reflect(-l, n);
            let half = (l + v).normalize_or_zero();
            text.push_str(&format!(
                "\nl {} (light 1)\nn.l {:+.3}\nr {}  v.r {:+.3}\nh {}  n.h {:+.3}",
                fmt(l),
                n.dot(l),
                fmt(r),
                v.dot(r),
                fmt(half),
                n.dot(half)
            ));
        }
        for i in 0..3 {
            let s = self.panel_scene(i);
            let lighting = s.lighting();
            let t = self.render_mesh.triangles[triangle];
            let color = match s.shading.mode {
                ShadingMode::Flat => {
                    let p = self.render_mesh.triangle_polygon[triangle] as usize;
                    illuminate(
                        self.render_mesh.polygon_centroids[p],
                        self.render_mesh.polygon_normals[p],
                        s.camera.eye,
                        &s.material,
                        &lighting,
                    )
                }
                ShadingMode::Gouraud => (0..3)
                    .map(|k| {
                        let vi = t[k] as usize;
                        let c = illuminate(
                            self.render_mesh.positions[vi],
                            self.render_mesh.normals[vi],
                            s.camera.eye,
                            &s.material,
                            &lighting,
                        );
                        shading_core::color::saturate_rgb(c) * weights[k]
                    })
                    .sum(),
                _ => illuminate(point, n, s.camera.eye, &s.material, &lighting),
            };
            text.push_str(&format!(
                "\npanel {} {}: colour {} (linear)",
                i + 1,
                s.shading.mode.label(),
                fmt(shading_core::color::saturate_rgb(color))
            ));
        }
        Some(text)
    }
}
