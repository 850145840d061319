//! The lesson bar under the panels: the open lesson's title, its explanation, its steps for
//! presenting (set up, predict, reveal, fix; PageDown and PageUp), its one-click toggles and
//! its measured figures.

use super::super::panel_meshes::PanelMeshes;
use eframe::egui::{self, Ui};
use shading_core::illumination::TermMask;
use shading_core::scene::NormalMatrix;

use super::super::commands::Command;
use super::super::lessons::{self, LessonToggles};
use super::super::settings::{FourthPanel, STEP_NAMES, Settings};
use super::super::view::ViewContext;
use super::super::windows::figures::LessonFigures;

/// The bar, if a lesson is open: the toggles edit `settings`, then the figures are
/// measured on the settings as edited.
pub fn lesson_bar(
    ui: &mut Ui,
    settings: &mut Settings,
    meshes: &PanelMeshes,
    figures: &mut LessonFigures,
    commands: &mut Vec<Command>,
) {
    let Some(id) = settings.lesson else {
        return;
    };
    let lesson = lessons::lesson(id);
    egui::Panel::bottom("lesson").show(ui, |ui| {
        ui.add_space(4.0);
        ui.horizontal(|ui| {
            ui.strong(lesson.heading());
            if ui.small_button("close").clicked() {
                commands.push(Command::CloseLesson);
            }
        });
        ui.label(lesson.explanation);
        steps_ui(ui, lesson, settings, commands);
        toggles_ui(ui, lesson.toggles, settings);
        if settings.answer_hidden() {
            return;
        }
        let view = ViewContext {
            settings,
            prepared: meshes.base(),
            meshes,
            generation: meshes.generation(),
            layouts: &[],
            lab: None,
        };
        figures.ui(ui, &view);
        ui.add_space(4.0);
    });
}

/// The lesson's steps for presenting: where we are, what to say, previous and next
/// (PageUp, PageDown), and "predict first".
fn steps_ui(
    ui: &mut Ui,
    lesson: &lessons::Lesson,
    settings: &mut Settings,
    commands: &mut Vec<Command>,
) {
    let step = settings.lesson_step.min(STEP_NAMES.len() - 1);
    ui.horizontal_wrapped(|ui| {
        if ui
            .add_enabled(step > 0, egui::Button::new("< previous").small())
            .on_hover_text("PageUp")
            .clicked()
        {
            commands.push(Command::PreviousStep);
        }
        if ui
            .add_enabled(
                step + 1 < STEP_NAMES.len(),
                egui::Button::new("next >").small(),
            )
            .on_hover_text("PageDown")
            .clicked()
        {
            commands.push(Command::NextStep);
        }
        ui.strong(format!(
            "Step {} of {}: {}.",
            step + 1,
            STEP_NAMES.len(),
            STEP_NAMES[step]
        ));
        ui.label(lesson.steps[step]);
    });
    ui.checkbox(
        &mut settings.predict_first,
        "predict first: hide the answer (fourth panel, probe, figure) until the reveal step",
    );
}

/// The one-click toggles of the lessons that have them.
fn toggles_ui(ui: &mut Ui, toggles: LessonToggles, settings: &mut Settings) {
    match toggles {
        LessonToggles::Mistakes => {
            ui.horizontal_wrapped(|ui| {
                let scene = &mut settings.scene;
                let mut no_renormalize = !scene.shading.renormalize;
                if ui
                    .checkbox(
                        &mut no_renormalize,
                        "no renormalization after interpolation",
                    )
                    .changed()
                {
                    scene.shading.renormalize = !no_renormalize;
                }
                let mut ungated = !scene.lighting.gate_specular;
                if ui
                    .checkbox(&mut ungated, "specular not gated by n.l > 0")
                    .changed()
                {
                    scene.lighting.gate_specular = !ungated;
                }
                let mut wrong_matrix = scene.mesh.normal_matrix == NormalMatrix::Model;
                if ui
                    .checkbox(
                        &mut wrong_matrix,
                        "wrong normal matrix (M, not its inverse transpose)",
                    )
                    .changed()
                {
                    scene.mesh.normal_matrix = if wrong_matrix {
                        NormalMatrix::Model
                    } else {
                        NormalMatrix::InverseTranspose
                    };
                }
                let mut across = scene.mesh.crease_angle_deg >= 180.0;
                if ui
                    .checkbox(&mut across, "averaging across hard edges")
                    .changed()
                {
                    // Off: back to a crease angle that keeps the hard edges (40 degrees).
                    scene.mesh.crease_angle_deg = if across { 180.0 } else { 40.0 };
                }
                ui.checkbox(&mut scene.mesh.flip_winding, "flipped winding");
            });
        }
        LessonToggles::Orientation => {
            ui.horizontal(|ui| {
                let mut rotated = matches!(
                    settings.fourth_panel,
                    FourthPanel::Scanline { rotated: true }
                );
                if ui
                    .checkbox(
                        &mut rotated,
                        "rotate the quad by 90 degrees (scanline panel)",
                    )
                    .changed()
                {
                    settings.fourth_panel = FourthPanel::Scanline { rotated };
                }
                let mut flipped = settings.scene.mesh.diagonal == 1;
                if ui
                    .checkbox(&mut flipped, "flip the quad's diagonal (triangles, GPU)")
                    .changed()
                {
                    settings.scene.mesh.diagonal = u32::from(flipped);
                }
            });
        }
        LessonToggles::Terms => {
            ui.horizontal(|ui| {
                let t = &mut settings.scene.lighting.terms;
                ui.label("show");
                for (label, mask) in [("all (the sum)", TermMask::ALL)]
                    .into_iter()
                    .chain(TermMask::EACH)
                {
                    ui.radio_value(t, mask, label);
                }
            });
        }
        LessonToggles::None => {}
    }
}
