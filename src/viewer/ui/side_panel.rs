//! The side panel: the Lessons menu, the Benchmark button and the groups of controls.

use crate::viewer::settings::ExactSurface;
use eframe::egui::{self, Ui};
use shading_core::warning::MeshWarning;

use super::super::commands::Command;
use super::super::controls;
use super::super::lessons::LESSONS;
use super::super::panel_controls;
use super::super::settings::{FourthPanel, Settings};

/// What the side panel shows besides the settings it edits.
pub struct SidePanelInfo<'a> {
    pub warnings: &'a [MeshWarning],
    pub error: Option<&'a str>,
    pub exact_surface: ExactSurface,
}

/// The side panel. Returns whether the Benchmark button was pressed.
pub fn side_panel_ui(
    ui: &mut Ui,
    settings: &mut Settings,
    info: &SidePanelInfo<'_>,
    commands: &mut Vec<Command>,
) -> bool {
    let mut benchmark = false;
    ui.add_space(4.0);
    ui.horizontal(|ui| {
        ui.heading("shadelab");
        ui.menu_button("Lessons", |ui| {
            for lesson in &LESSONS {
                if ui.button(lesson.heading()).clicked() {
                    commands.push(Command::OpenLesson(lesson.id));
                    ui.close();
                }
            }
        });
        benchmark = ui
            .add_enabled(!cfg!(target_arch = "wasm32"), egui::Button::new("Benchmark"))
            .on_hover_text("run time against error, measured live")
            .on_disabled_hover_text(
                "not in the browser: the benchmark times the native renderers on threads (run shadelab bench)",
            )
            .clicked();
        ui.toggle_value(&mut settings.shader_lab.open, "Shader lab")
            .on_hover_text("write the lecture's GLSL shaders and check them against the built-ins");
    });
    let header = |ui: &mut Ui, title: &str, open: bool, body: &mut dyn FnMut(&mut Ui)| {
        egui::CollapsingHeader::new(title)
            .default_open(open)
            .show(ui, |ui| body(ui));
    };
    header(ui, "Mesh", true, &mut |ui| {
        controls::mesh_ui(
            ui,
            &mut settings.scene.mesh,
            commands,
            info.warnings,
            info.error,
        );
    });
    header(ui, "Normals", true, &mut |ui| {
        controls::normals_ui(ui, &mut settings.scene.mesh);
    });
    header(ui, "Lights", true, &mut |ui| {
        let scene = &mut settings.scene;
        let target = scene.camera.target;
        controls::lights_ui(ui, &mut scene.lighting.ambient, &mut scene.lights, target);
    });
    header(ui, "Material", true, &mut |ui| {
        controls::material_ui(ui, settings)
    });
    header(ui, "Rendering", false, &mut |ui| {
        controls::rendering_ui(ui, settings)
    });
    header(ui, "Overlays", false, &mut |ui| {
        controls::overlays_ui(ui, &mut settings.overlays);
    });
    header(ui, "Panels", false, &mut |ui| {
        panel_controls::panels_ui(
            ui,
            &mut settings.panels,
            &mut settings.fourth_panel,
            info.exact_surface,
        );
        panel_controls::arrangement_ui(ui, &mut settings.arrangement);
        if matches!(settings.fourth_panel, FourthPanel::Difference(..)) {
            panel_controls::ab_ui(ui, settings);
        }
    });
    header(ui, "Views", false, &mut |ui| {
        super::views::views_ui(ui, settings, commands);
    });
    header(ui, "View and files", false, &mut |ui| {
        controls::view_ui(ui, settings, commands);
    });
    ui.add_space(6.0);
    ui.weak("F1: help and shortcuts");
    benchmark
}
