//! The status line: what renders (in amber when it is software), the mesh's size, the
//! frame time, the last thing done and the last error.

use eframe::egui::{Color32, Ui};

use super::super::commands::Command;

/// What the status line says.
pub struct StatusInfo<'a> {
    pub renderer: &'a str,
    pub software: bool,
    pub triangles: usize,
    pub vertices: usize,
    pub frame_ms: f32,
    pub ui_ms: f32,
    pub status: Option<&'a str>,
    /// The status line is an export's: it gets a button that shows the file's folder.
    pub exported: bool,
    pub error: Option<&'a str>,
}

/// Amber, for software rendering.
pub const SOFTWARE_COLOR: Color32 = Color32::from_rgb(240, 180, 80);
/// Red, for errors.
pub const ERROR_COLOR: Color32 = Color32::from_rgb(255, 110, 100);

pub fn status_ui(ui: &mut Ui, info: &StatusInfo<'_>, commands: &mut Vec<Command>) {
    ui.horizontal_wrapped(|ui| {
        let color = if info.software {
            SOFTWARE_COLOR
        } else {
            ui.visuals().text_color()
        };
        ui.colored_label(color, info.renderer);
        ui.separator();
        ui.label(format!(
            "{} triangles, {} vertices",
            info.triangles, info.vertices
        ));
        ui.separator();
        ui.label(format!(
            "frame {:.1} ms (ui {:.1} ms)",
            info.frame_ms, info.ui_ms
        ));
        if let Some(status) = info.status {
            ui.separator();
            ui.label(status);
            if info.exported && ui.small_button("Show folder").clicked() {
                commands.push(Command::ShowExportFolder);
            }
        }
        if let Some(error) = info.error {
            ui.separator();
            ui.colored_label(ERROR_COLOR, error);
        }
    });
}
