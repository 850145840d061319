//! Running the commands the UI pushed, after the UI pass (rerun's pattern): the one place
//! a [`Command`] becomes a change of the viewer's state.

use eframe::egui;

use super::ViewerApp;
use crate::viewer::commands::Command;
use crate::viewer::files::{self, FileKind};
use crate::viewer::settings;

impl ViewerApp {
    pub(super) fn run_command(&mut self, ctx: &egui::Context, command: Command) {
        let settings = &mut self.state.settings;
        match command {
            Command::OpenPath(path) => self.state.open_path(&path),
            Command::OpenBytes(file) => self.state.open_bytes(&file.name, &file.bytes),
            Command::OpenObjDialog => self.pick(FileKind::Obj, ctx),
            Command::OpenSceneDialog => self.pick(FileKind::Scene, ctx),
            Command::SaveSceneDialog => self.save_scene(),
            Command::OpenSceneText(name, text) => self.state.open_scene_text(&name, text),
            Command::OpenShaderDialog => self.pick_shaders(ctx),
            Command::SaveShaderDialog => self.save_shaders(),
            Command::ExportPng => {
                self.export_png();
                ctx.request_repaint();
            }
            Command::ShowExportFolder => self.show_export_folder(),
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

impl ViewerApp {
    /// Shows the last export's folder in the file manager.
    fn show_export_folder(&mut self) {
        #[cfg(not(target_arch = "wasm32"))]
        if let Some(folder) = self.last_export.as_ref().and_then(|(p, _)| p.parent())
            && let Err(e) = files::show_folder(folder)
        {
            self.state.error = Some(e);
        }
    }

    /// Opens a file the user picks: at once on the desktop, on a later frame in the
    /// browser (its picker is asynchronous).
    fn pick(&mut self, kind: FileKind, ctx: &egui::Context) {
        #[cfg(not(target_arch = "wasm32"))]
        {
            let _ = ctx;
            if let Some(path) = files::pick_path(kind) {
                self.state.open_path(&path);
            }
        }
        #[cfg(target_arch = "wasm32")]
        files::pick_into(kind, &self.inbox, ctx);
    }

    /// Opens `.vert`/`.frag` files into the Shader lab (one or both).
    fn pick_shaders(&mut self, ctx: &egui::Context) {
        #[cfg(not(target_arch = "wasm32"))]
        {
            let _ = ctx;
            for path in files::pick_paths(FileKind::Shader) {
                self.state.open_path(&path);
            }
        }
        #[cfg(target_arch = "wasm32")]
        files::pick_many_into(FileKind::Shader, &self.inbox, ctx);
    }

    /// Saves the Shader lab's shaders as `NAME.vert` and `NAME.frag` side by side: a
    /// dialog (it asks before replacing the file it names) and atomic writes on the
    /// desktop, two downloads in the browser.
    fn save_shaders(&mut self) {
        let sources = self.state.settings.shader_lab.sources.clone();
        #[cfg(not(target_arch = "wasm32"))]
        if let Some(path) = files::save_path(FileKind::Shader, "my_shader.vert") {
            let vertex = path.with_extension("vert");
            let fragment = path.with_extension("frag");
            // The dialog asked about the file it names; the other one beside it is asked
            // about here.
            let other = if path == fragment { &vertex } else { &fragment };
            if other.exists() && !files::confirm_replace(other) {
                self.state.status = Some(format!("not saved: {} kept", other.display()));
                return;
            }
            let written = [(&vertex, &sources.vertex), (&fragment, &sources.fragment)]
                .into_iter()
                .try_for_each(|(file, text)| {
                    crate::atomic_file::write_atomically(file, text.as_bytes(), true)
                });
            match written {
                Ok(()) => {
                    self.state.status = Some(format!(
                        "saved {} and {}",
                        vertex.display(),
                        fragment.display()
                    ));
                }
                Err(e) => self.state.error = Some(format!("{e:#}")),
            }
        }
        #[cfg(target_arch = "wasm32")]
        {
            files::download(
                FileKind::Shader,
                "my_shader.vert",
                sources.vertex.into_bytes(),
            );
            files::download(
                FileKind::Shader,
                "my_shader.frag",
                sources.fragment.into_bytes(),
            );
            self.state.status =
                Some("my_shader.vert and my_shader.frag offered as downloads".into());
        }
    }

    /// Saves the scene on screen: a dialog and an atomic write on the desktop, a download
    /// in the browser.
    fn save_scene(&mut self) {
        let text = self.state.scene_to_save().to_toml_string();
        #[cfg(not(target_arch = "wasm32"))]
        if let Some(path) = files::save_path(FileKind::Scene, "lesson.toml") {
            // The dialog asked before replacing an existing file.
            self.state.status = Some(
                match crate::atomic_file::write_atomically(&path, text.as_bytes(), true) {
                    Ok(()) => format!("saved {}", path.display()),
                    Err(e) => format!("{e:#}"),
                },
            );
        }
        #[cfg(target_arch = "wasm32")]
        {
            files::download(FileKind::Scene, "lesson.toml", text.into_bytes());
            self.state.status = Some("lesson.toml offered as a download".into());
        }
    }

    /// Exports the comparison. On the desktop: where the save dialog says (opened in the
    /// last export's folder, with a fresh name), or without a dialog a fresh name in
    /// `--export-dir` or the last folder; the status line names the full path. In the
    /// browser: a download.
    fn export_png(&mut self) {
        let scale = self.state.settings.export_scale;
        #[cfg(not(target_arch = "wasm32"))]
        {
            let settings = &self.state.settings;
            // `--export-dir` as given (a missing folder is the write's error, naming it);
            // the remembered folder only while it exists.
            let folder = self
                .export_dir
                .clone()
                .or_else(|| settings.export_folder.clone().filter(|f| f.is_dir()));
            let fresh = crate::viewer::export::fresh_export_path(
                folder.as_deref().unwrap_or(std::path::Path::new(".")),
            );
            let asked = self.export_dir.is_none() && settings.export_asks_where;
            let path = if asked {
                let name = fresh.file_name().map(|n| n.to_string_lossy().into_owned());
                let picked = files::save_path_in(
                    FileKind::Png,
                    &name.unwrap_or_default(),
                    folder.as_deref(),
                );
                let Some(path) = picked else {
                    self.state.status = Some("export cancelled".into());
                    return;
                };
                path
            } else {
                fresh
            };
            let path = std::path::absolute(&path).unwrap_or(path);
            // The dialog asked before replacing an existing file.
            match self.write_comparison(&path, scale, asked) {
                Ok(size) => {
                    let line = format!("exported {} ({size})", path.display());
                    self.state.settings.export_folder = path.parent().map(Into::into);
                    self.state.status = Some(line.clone());
                    self.state.error = None;
                    self.last_export = Some((path, line));
                }
                Err(e) => self.state.error = Some(format!("export failed: {e:#}")),
            }
        }
        #[cfg(target_arch = "wasm32")]
        {
            self.state.status = Some(match self.export_comparison_png(scale) {
                Ok((png, size)) => {
                    files::download(FileKind::Png, "shadelab-compare.png", png);
                    format!("shadelab-compare.png ({size}) offered as a download")
                }
                Err(e) => format!("export failed: {e:#}"),
            });
        }
    }
}
