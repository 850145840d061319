//! Running the commands the UI pushed, after the UI pass (rerun's pattern): the one place
//! a [`Command`] becomes a change of the viewer's state.

use eframe::egui;

use super::commands::Command;
use super::{ViewerApp, export, settings};

impl ViewerApp {
    pub(super) fn run_command(&mut self, ctx: &egui::Context, command: Command) {
        let settings = &mut self.state.settings;
        match command {
            Command::OpenPath(path) => self.state.open_path(&path),
            Command::OpenObjDialog => {
                if let Some(path) = rfd::FileDialog::new()
                    .add_filter("Wavefront OBJ", &["obj", "OBJ"])
                    .pick_file()
                {
                    self.state.open_path(&path);
                }
            }
            Command::OpenSceneDialog => {
                if let Some(path) = rfd::FileDialog::new()
                    .add_filter("shadelab scene", &["toml"])
                    .pick_file()
                {
                    self.state.open_path(&path);
                }
            }
            Command::SaveSceneDialog => {
                if let Some(path) = rfd::FileDialog::new()
                    .add_filter("shadelab scene", &["toml"])
                    .set_file_name("lesson.toml")
                    .save_file()
                {
                    // The dialog asked before replacing an existing file.
                    let text = self.state.scene_to_save().to_toml_string();
                    self.state.status = Some(
                        match crate::atomic_file::write_atomically(&path, text.as_bytes(), true) {
                            Ok(()) => format!("saved {}", path.display()),
                            Err(e) => format!("{e:#}"),
                        },
                    );
                }
            }
            Command::ExportPng => {
                let path = export::fresh_export_path();
                let scale = settings.export_scale;
                self.state.status = Some(match self.export_comparison(&path, scale) {
                    Ok(size) => format!("exported {} ({size})", path.display()),
                    Err(e) => format!("export failed: {e:#}"),
                });
                ctx.request_repaint();
            }
            Command::ResetDefaults => self.state.reset_defaults(),
            Command::FrameMesh => self.state.frame_mesh(),
            Command::ResetCamera => self.state.reset_camera(),
            Command::OpenLesson(id) => self.state.open_lesson(id),
            Command::CloseLesson => settings.lesson = None,
            Command::CloseProbe => settings.probe = None,
            Command::PinExplain(pin) => self.windows.explain.pin = Some(pin),
            Command::CloseExplain => self.windows.explain.pin = None,
            Command::NextStep => self.state.step_lesson(true),
            Command::StandardView(view) => self.state.standard_view(view),
            Command::GoToView(name) => self.state.go_to_view(&name),
            Command::OpenRecord => self.windows.record.open = true,
            Command::StoreView => {
                self.state.store_view(None);
            }
            Command::PasteView(text) => self.state.paste_view(&text),
            Command::FlickerAb => {
                settings.ab_show = settings::AbShow::Flicker;
                settings.ab_flicker_b = !settings.ab_flicker_b;
            }
            Command::PreviousStep => self.state.step_lesson(false),
            Command::ToggleHelp => self.windows.help_open = !self.windows.help_open,
            Command::CloseHelp => self.windows.help_open = false,
            Command::TogglePresentation => settings.presentation = !settings.presentation,
            Command::ToggleWireframe => {
                settings.overlays.wireframe = !settings.overlays.wireframe;
            }
            Command::ToggleSidePanel => settings.side_panel_open = !settings.side_panel_open,
        }
    }
}
