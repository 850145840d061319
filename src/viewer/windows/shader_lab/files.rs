//! The Shader lab's files: open a `.vert`/`.frag`, save both (native dialogs).

use eframe::egui;

use super::LabSettings;

/// Open and save `.vert` / `.frag` files (native dialogs).
pub(super) fn files_ui(ui: &mut egui::Ui, lab: &mut LabSettings, edited: &mut bool) {
    if ui
        .button("Open…")
        .on_hover_text("a .vert and/or a .frag file")
        .clicked()
        && let Some(paths) = rfd::FileDialog::new()
            .add_filter("GLSL shaders", &["vert", "frag"])
            .pick_files()
    {
        for path in paths {
            match std::fs::read_to_string(&path) {
                Ok(text) if path.extension().is_some_and(|e| e == "frag") => {
                    lab.sources.fragment = text;
                    *edited = true;
                }
                Ok(text) => {
                    lab.sources.vertex = text;
                    *edited = true;
                }
                Err(e) => eprintln!("shadelab: {}: cannot read ({e})", path.display()),
            }
        }
    }
    if ui
        .button("Save…")
        .on_hover_text("both shaders: NAME.vert and NAME.frag beside it")
        .clicked()
        && let Some(path) = rfd::FileDialog::new()
            .add_filter("GLSL vertex shader", &["vert"])
            .set_file_name("my_shader.vert")
            .save_file()
    {
        let vertex = path.with_extension("vert");
        let fragment = path.with_extension("frag");
        // The dialog asked before replacing the file it names; the .frag beside it is
        // written the same way, atomically.
        for (file, text) in [
            (&vertex, &lab.sources.vertex),
            (&fragment, &lab.sources.fragment),
        ] {
            if let Err(e) = crate::atomic_file::write_atomically(file, text.as_bytes(), true) {
                eprintln!("shadelab: {e:#}");
            }
        }
    }
}
