//! The Views group of the side panel: the scene's named views (click to jump), the
//! standard ones on keys, storing the current camera, and a view as TOML to copy or paste.

use eframe::egui::{self, Ui};

use super::super::commands::Command;
use super::super::settings::{Settings, StandardView};

/// Named views: the scene's (click to jump), the standard ones, storing the current camera,
/// and copying or pasting a view as TOML.
pub fn views_ui(ui: &mut Ui, settings: &Settings, commands: &mut Vec<Command>) {
    ui.horizontal_wrapped(|ui| {
        for view in StandardView::ALL {
            if ui.small_button(view.label()).clicked() {
                commands.push(Command::StandardView(view));
            }
        }
    });
    ui.horizontal_wrapped(|ui| {
        if settings.scene.views.is_empty() {
            ui.weak("the scene has no named views");
        }
        for view in &settings.scene.views {
            if ui.button(&view.name).clicked() {
                commands.push(Command::GoToView(view.name.clone()));
            }
        }
    });
    ui.horizontal(|ui| {
        if ui.button("Store current (V)").clicked() {
            commands.push(Command::StoreView);
        }
        if ui.button("Copy as TOML").clicked() {
            let view = shading_core::scene::NamedView::of_camera("copied", &settings.scene.camera);
            ui.ctx().copy_text(view.to_toml_string());
        }
    });
    let id = egui::Id::unique("shadelab pasted view");
    let mut text: String = ui.data_mut(|d| d.get_temp(id).unwrap_or_default());
    ui.add(
        egui::TextEdit::multiline(&mut text)
            .desired_rows(2)
            .hint_text("paste a [[views]] entry here"),
    );
    if ui.button("Add pasted view").clicked() && !text.trim().is_empty() {
        commands.push(Command::PasteView(std::mem::take(&mut text)));
    }
    ui.data_mut(|d| d.insert_temp(id, text));
}
