//! The Shader lab window: a student's GLSL vertex and fragment shader, edited here and
//! compiled as they type (after a pause) or on Ctrl+Enter, drawn on the viewer's GPU beside
//! the built-in target with the A/B difference and the verdict; the exercises with their
//! text, hints and starters; the built-ins' GLSL to read and copy. A shader that does not
//! compile shows its message and marks its line, and the last one that compiled keeps
//! drawing. The text lives in the settings, so it survives a restart (and a reload in the
//! browser).

use std::sync::Arc;

use eframe::egui::{self, Color32, RichText};
use shading_core::difference::DifferenceMap;
use shading_core::image::Rgb8Image;
use shading_core::scene::Scene;
use shading_core::verdict::{DEFAULT_THRESHOLD, Verdict};
use shading_gpu::glsl::CompileError;
use shading_gpu::glsl::twins::{FLAT_PROVOKING, builtin_glsl};
use web_time::{Duration, Instant};

mod editor;

use self::editor::{Tab, editor_ui};
use super::super::commands::Command;
use super::super::render::PanelRenderer;
use super::super::settings::{FourthPanel, LabSettings, PanelSettings};
use super::super::state::ViewerState;
use crate::lab::exercises::{EXERCISES, exercise};
use crate::lab::{LabProgramRef, LabSources, LabTarget, check_program};

/// The id of the viewer's lab program on the GPU.
const VIEWER_PROGRAM_ID: u64 = 1;

/// How long typing must pause before the shader is compiled.
const DEBOUNCE: Duration = Duration::from_millis(400);

/// The side of the three images, in pixels.
const IMAGE_WIDTH: u32 = 320;
const IMAGE_HEIGHT: u32 = 240;

/// The window's working state (the text itself is in [`LabSettings`]).
#[derive(Default)]
pub struct ShaderLabWindow {
    tab: Tab,
    /// The sources last compiled, and what came of them.
    compiled_sources: Option<LabSources>,
    error: Option<CompileError>,
    /// Bumped on every program that compiled.
    program_generation: u64,
    edited_at: Option<Instant>,
    /// What the images were drawn from: scene, mesh generation, program generation, target.
    drawn: Option<(Scene, u64, u64, LabTarget)>,
    images: Option<[egui::TextureHandle; 3]>,
    verdict: Option<Verdict>,
    render_error: Option<String>,
    show_solution: bool,
}

fn texture(ctx: &egui::Context, name: &str, image: &Rgb8Image) -> egui::TextureHandle {
    let color =
        egui::ColorImage::from_rgb([image.width as usize, image.height as usize], &image.pixels);
    ctx.load_texture(name, color, egui::TextureOptions::LINEAR)
}

impl ShaderLabWindow {
    /// Compiles the sources if they changed and typing has paused (or `now` is asked); a
    /// program that compiled becomes the state's, which custom panels draw.
    fn compile_if_due(&mut self, state: &mut ViewerState, now: bool) {
        let lab = &state.settings.shader_lab;
        if self.compiled_sources.as_ref() == Some(&lab.sources) {
            return;
        }
        let due = now || self.edited_at.is_none_or(|t| t.elapsed() >= DEBOUNCE);
        if !due {
            return;
        }
        self.compiled_sources = Some(lab.sources.clone());
        self.edited_at = None;
        // Nothing written yet (settings saved before the lab had a starting program): no
        // program, and no error to show for it.
        if lab.sources.vertex.trim().is_empty() && lab.sources.fragment.trim().is_empty() {
            self.error = None;
            return;
        }
        match crate::lab::compile(&lab.sources) {
            Ok(program) => {
                self.program_generation += 1;
                state.lab_program = Some(LabProgramRef {
                    generation: self.program_generation,
                    program: Arc::new(program),
                    sources: Arc::new(lab.sources.clone()),
                });
                self.error = None;
            }
            Err(e) => {
                // The last program that compiled keeps drawing.
                state.status = Some(format!("Shader lab: {e}"));
                self.error = Some(e);
            }
        }
    }

    /// Draws the student's program and the target when either changed.
    fn render_if_stale(
        &mut self,
        ctx: &egui::Context,
        state: &mut ViewerState,
        renderer: &mut PanelRenderer,
    ) {
        let lab = &state.settings.shader_lab;
        let Some(program) = state.lab_program.clone() else {
            return;
        };
        let mut scene = state.settings.scene.clone();
        scene.image.width = IMAGE_WIDTH;
        scene.image.height = IMAGE_HEIGHT;
        let key = (
            scene.clone(),
            state.generation,
            self.program_generation,
            lab.target,
        );
        if self.drawn.as_ref() == Some(&key) {
            return;
        }
        let target = lab.target;
        if cfg!(target_arch = "wasm32") {
            self.drawn = Some(key);
            self.render_error = Some(
                "In the browser the verdict needs the desktop build (a page cannot wait for a GPU read-back): your shader draws in the My shader panel, and `shadelab check` gives its verdict."
                    .into(),
            );
            return;
        }
        let backend = renderer.export_backend(&state.prepared, state.generation);
        let result = backend
            .set_program(VIEWER_PROGRAM_ID, &program.program)
            .and_then(|()| {
                backend.use_mesh(&state.prepared, state.generation);
                check_program(
                    backend,
                    &scene,
                    &state.prepared,
                    target,
                    VIEWER_PROGRAM_ID,
                    DEFAULT_THRESHOLD,
                )
            });
        self.drawn = Some(key);
        match result {
            Ok(checked) => {
                let difference = DifferenceMap::new(
                    &checked.test.0,
                    &checked.test.1,
                    &checked.target.0,
                    &checked.target.1,
                )
                .image(state.settings.difference_range_codes);
                self.images = Some([
                    texture(ctx, "shader lab: yours", &checked.test.0),
                    texture(ctx, "shader lab: target", &checked.target.0),
                    texture(ctx, "shader lab: difference", &difference),
                ]);
                let lab = &mut state.settings.shader_lab;
                if checked.verdict.matches()
                    && let Some(n) = lab.exercise
                    && exercise(n).is_some_and(|e| e.target == target)
                    && !lab.solved.contains(&n)
                {
                    lab.solved.push(n);
                    state.status = Some(format!("Shader lab: exercise {n} solved"));
                }
                self.verdict = Some(checked.verdict);
                state.lab_verdict = Some((target, checked.verdict));
                self.render_error = None;
            }
            Err(e) => {
                self.render_error = Some(format!("{e:#}"));
                self.verdict = None;
            }
        }
    }

    pub fn show(
        &mut self,
        ctx: &egui::Context,
        state: &mut ViewerState,
        renderer: &mut PanelRenderer,
        commands: &mut Vec<Command>,
    ) {
        if !state.settings.shader_lab.open {
            // Custom panels draw the program with the window closed too.
            self.compile_if_due(state, true);
            return;
        }
        let compile_now = ctx.input_mut(|i| {
            i.consume_shortcut(&egui::KeyboardShortcut::new(
                egui::Modifiers::COMMAND,
                egui::Key::Enter,
            ))
        });
        let mut open = true;
        let mut edited = false;
        let window_error = self.error.clone();
        egui::Window::new("Shader lab")
            .open(&mut open)
            .default_width(760.0)
            .default_height(640.0)
            .show(ctx, |ui| {
                let settings = &mut state.settings;
                let lab = &mut settings.shader_lab;
                self.toolbar_ui(
                    ui,
                    lab,
                    &mut settings.panels,
                    &mut settings.fourth_panel,
                    &mut edited,
                    commands,
                );
                ui.separator();
                self.results_ui(ui, lab);
                ui.separator();
                edited |= editor_ui(ui, &mut self.tab, lab, window_error.as_ref());
            });
        state.settings.shader_lab.open = open;
        if edited {
            self.edited_at = Some(Instant::now());
            ctx.request_repaint_after(DEBOUNCE);
        }
        self.compile_if_due(state, compile_now);
        if self.edited_at.is_some() {
            ctx.request_repaint_after(DEBOUNCE);
        }
        self.render_if_stale(ctx, state, renderer);
    }

    fn toolbar_ui(
        &mut self,
        ui: &mut egui::Ui,
        lab: &mut LabSettings,
        panels: &mut [PanelSettings; 3],
        fourth: &mut FourthPanel,
        edited: &mut bool,
        commands: &mut Vec<Command>,
    ) {
        ui.horizontal_wrapped(|ui| {
            let exercise_label = ui.label("Exercise:").id;
            let current = lab.exercise.and_then(exercise).map_or_else(
                || "free (no exercise)".to_string(),
                |e| format!("{}. {}", e.number, e.title),
            );
            egui::ComboBox::from_id_salt("shader lab exercise")
                .selected_text(current)
                .width(300.0)
                .show_ui(ui, |ui| {
                    if ui
                        .selectable_label(lab.exercise.is_none(), "free (no exercise)")
                        .clicked()
                    {
                        lab.exercise = None;
                    }
                    for e in &EXERCISES {
                        let mark = if lab.solved.contains(&e.number) {
                            "✔ "
                        } else {
                            ""
                        };
                        let label = format!("{mark}{}. {}", e.number, e.title);
                        if ui
                            .selectable_label(lab.exercise == Some(e.number), label)
                            .clicked()
                        {
                            lab.exercise = Some(e.number);
                            lab.target = e.target;
                            lab.sources = e.starter();
                            self.show_solution = false;
                            *edited = true;
                            commands.push(Command::OpenSceneText(
                                format!("exercise {}", e.folder),
                                e.scene_toml,
                            ));
                            *fourth = FourthPanel::Panel(PanelSettings {
                                mode: e.target.mode(),
                                custom: true,
                                ..PanelSettings::default()
                            });
                        }
                    }
                })
                .response
                .labelled_by(exercise_label);
            let target_label = ui.label("Target:").id;
            egui::ComboBox::from_id_salt("shader lab target")
                .selected_text(lab.target.label())
                .show_ui(ui, |ui| {
                    for t in LabTarget::ALL {
                        ui.selectable_value(&mut lab.target, t, t.label());
                    }
                })
                .response
                .labelled_by(target_label);
            if ui
                .button("Copy the built-in")
                .on_hover_text("the target's built-in GLSL into your shader (replaces your text)")
                .clicked()
                && let Some(pair) = builtin_glsl(lab.target.mode())
            {
                lab.sources = LabSources {
                    vertex: pair.vertex.into(),
                    fragment: pair.fragment.into(),
                };
                *edited = true;
            }
            if ui
                .button("Cookbook flat")
                .on_hover_text(
                    "flat shading with the provoking vertex's colour, as the cookbook writes it",
                )
                .clicked()
            {
                lab.sources = LabSources {
                    vertex: FLAT_PROVOKING.vertex.into(),
                    fragment: FLAT_PROVOKING.fragment.into(),
                };
                *edited = true;
            }
            if ui
                .button("Open…")
                .on_hover_text("a .vert and/or a .frag file (dropping one on the window works too)")
                .clicked()
            {
                commands.push(Command::OpenShaderDialog);
            }
            if ui
                .button("Save…")
                .on_hover_text("both shaders: NAME.vert and NAME.frag beside it")
                .clicked()
            {
                commands.push(Command::SaveShaderDialog);
            }
        });
        ui.horizontal_wrapped(|ui| {
            ui.label("Draw my shader in panel:");
            for (k, panel) in panels.iter_mut().enumerate() {
                ui.toggle_value(&mut panel.custom, format!("{}", k + 1))
                    .on_hover_text(
                        "the panel draws your shader: orbit, sliders, overlays, A/B and export work there",
                    );
            }
            let mut fourth_custom = matches!(fourth, FourthPanel::Panel(p) if p.custom);
            if ui
                .toggle_value(&mut fourth_custom, "4 (beside the built-ins)")
                .changed()
            {
                if fourth_custom {
                    *fourth = FourthPanel::Panel(PanelSettings {
                        mode: lab.target.mode(),
                        custom: true,
                        ..PanelSettings::default()
                    });
                } else {
                    *fourth = FourthPanel::Hidden;
                }
            }
        });
        if let Some(e) = lab.exercise.and_then(exercise) {
            ui.label(RichText::new(e.text).strong());
            egui::CollapsingHeader::new("Hints").show(ui, |ui| {
                for hint in e.hints {
                    ui.label(format!("• {hint}"));
                }
            });
            ui.horizontal(|ui| {
                if ui.button("Start over").clicked() {
                    lab.sources = e.starter();
                    *edited = true;
                }
                ui.checkbox(&mut self.show_solution, "I want to see the solution");
                if self.show_solution && ui.button("Load the solution").clicked() {
                    lab.sources = e.solution();
                    *edited = true;
                }
            });
        }
    }

    fn results_ui(&self, ui: &mut egui::Ui, lab: &LabSettings) {
        if let Some(error) = &self.render_error {
            ui.colored_label(Color32::from_rgb(230, 120, 90), error);
            return;
        }
        let Some(images) = &self.images else {
            ui.label("Your shader appears here once it compiles.");
            return;
        };
        ui.horizontal(|ui| {
            for (texture, caption) in images.iter().zip([
                "Your shader".to_string(),
                format!("Target: {}", lab.target.label()),
                "Difference (yours minus target)".to_string(),
            ]) {
                ui.vertical(|ui| {
                    ui.label(caption);
                    let size = egui::vec2(IMAGE_WIDTH as f32, IMAGE_HEIGHT as f32) * 0.7;
                    ui.image((texture.id(), size));
                });
            }
        });
        if let Some(v) = &self.verdict {
            let color = if v.matches() {
                Color32::from_rgb(120, 200, 120)
            } else {
                Color32::from_rgb(230, 170, 90)
            };
            ui.colored_label(color, RichText::new(v.summary()).strong());
        }
        if self.error.is_some() {
            ui.label("(drawn by the last shader that compiled)");
        }
    }
}
