//! The help window: the mouse gestures and the keyboard shortcuts, from the one keymap.

use eframe::egui;

use super::super::commands::{GESTURES, KEYMAP};

/// Shows the help window while `open`.
pub fn show(ctx: &egui::Context, open: &mut bool) {
    egui::Window::new("Help and shortcuts")
        .open(open)
        .resizable(false)
        .show(ctx, |ui| {
            egui::Grid::new("shortcuts").striped(true).show(ui, |ui| {
                let keys = KEYMAP
                    .iter()
                    .filter(|s| !s.keys.is_empty())
                    .map(|s| (s.keys, s.what));
                for (keys, what) in GESTURES.iter().copied().chain(keys) {
                    ui.strong(keys);
                    ui.label(what);
                    ui.end_row();
                }
            });
            ui.separator();
            ui.label("Drop an .obj or a scene .toml on the window to open it.");
        });
}
