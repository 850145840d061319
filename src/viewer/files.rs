//! Files in and out of the viewer: the desktop's dialogs (rfd, blocking) and, in the
//! browser, its file picker and downloads (rfd's async dialogs). A file picked in the
//! browser arrives in the [`Inbox`] as bytes and is opened on the next frame.

use std::sync::{Arc, Mutex, PoisonError};

/// A file handed over as bytes (picked or dropped in the browser): its name and contents.
#[derive(Clone, Debug, PartialEq)]
pub struct PickedFile {
    pub name: String,
    pub bytes: Arc<[u8]>,
}

/// Files picked in the browser, waiting for the next frame.
#[derive(Clone, Default)]
pub struct Inbox(Arc<Mutex<Vec<PickedFile>>>);

impl Inbox {
    /// The files that arrived since the last call.
    #[must_use]
    pub fn take(&self) -> Vec<PickedFile> {
        std::mem::take(&mut *self.0.lock().unwrap_or_else(PoisonError::into_inner))
    }

    #[cfg_attr(not(target_arch = "wasm32"), allow(dead_code))]
    fn push(&self, file: PickedFile) {
        self.0
            .lock()
            .unwrap_or_else(PoisonError::into_inner)
            .push(file);
    }
}

/// What a dialog is for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FileKind {
    Obj,
    Scene,
    Png,
    /// A GLSL vertex or fragment shader (`.vert`, `.frag`).
    Shader,
}

impl FileKind {
    fn filter(self) -> (&'static str, &'static [&'static str]) {
        match self {
            Self::Obj => ("Wavefront OBJ", &["obj", "OBJ"]),
            Self::Scene => ("shadelab scene", &["toml"]),
            Self::Png => ("PNG image", &["png"]),
            Self::Shader => ("GLSL shader", &["vert", "frag"]),
        }
    }
}

/// The desktop's open dialog.
#[cfg(not(target_arch = "wasm32"))]
#[must_use]
pub fn pick_path(kind: FileKind) -> Option<std::path::PathBuf> {
    let (name, extensions) = kind.filter();
    rfd::FileDialog::new()
        .add_filter(name, extensions)
        .pick_file()
}

/// The desktop's open dialog, several files at once.
#[cfg(not(target_arch = "wasm32"))]
#[must_use]
pub fn pick_paths(kind: FileKind) -> Vec<std::path::PathBuf> {
    let (name, extensions) = kind.filter();
    rfd::FileDialog::new()
        .add_filter(name, extensions)
        .pick_files()
        .unwrap_or_default()
}

/// The desktop's save dialog (it asks before replacing a file).
#[cfg(not(target_arch = "wasm32"))]
#[must_use]
pub fn save_path(kind: FileKind, file_name: &str) -> Option<std::path::PathBuf> {
    save_path_in(kind, file_name, None)
}

/// The desktop's save dialog, opened in `folder` where one is given.
#[cfg(not(target_arch = "wasm32"))]
#[must_use]
pub fn save_path_in(
    kind: FileKind,
    file_name: &str,
    folder: Option<&std::path::Path>,
) -> Option<std::path::PathBuf> {
    let (name, extensions) = kind.filter();
    let mut dialog = rfd::FileDialog::new()
        .add_filter(name, extensions)
        .set_file_name(file_name);
    if let Some(folder) = folder {
        dialog = dialog.set_directory(folder);
    }
    dialog.save_file()
}

/// Opens `folder` in the desktop's file manager (xdg-open, open, explorer); an error
/// names the folder.
#[cfg(not(target_arch = "wasm32"))]
pub fn show_folder(folder: &std::path::Path) -> Result<(), String> {
    let program = if cfg!(target_os = "windows") {
        "explorer"
    } else if cfg!(target_os = "macos") {
        "open"
    } else {
        "xdg-open"
    };
    let mut child = std::process::Command::new(program)
        .arg(folder)
        .spawn()
        .map_err(|e| format!("{}: cannot open ({program}: {e})", folder.display()))?;
    // Reaped when it exits, so that no finished opener stays behind as a zombie.
    std::thread::spawn(move || child.wait());
    Ok(())
}

/// Asks whether to replace `path`, which exists (a second file a save writes beside the
/// one its dialog asked about).
#[cfg(not(target_arch = "wasm32"))]
#[must_use]
pub fn confirm_replace(path: &std::path::Path) -> bool {
    rfd::MessageDialog::new()
        .set_level(rfd::MessageLevel::Warning)
        .set_title("Replace the file?")
        .set_description(format!("{} exists. Replace it?", path.display()))
        .set_buttons(rfd::MessageButtons::YesNo)
        .show()
        == rfd::MessageDialogResult::Yes
}

/// The browser's file picker; the file lands in `inbox` and a repaint is asked for.
#[cfg(target_arch = "wasm32")]
pub fn pick_into(kind: FileKind, inbox: &Inbox, ctx: &eframe::egui::Context) {
    let (inbox, ctx) = (inbox.clone(), ctx.clone());
    wasm_bindgen_futures::spawn_local(async move {
        let (name, extensions) = kind.filter();
        if let Some(file) = rfd::AsyncFileDialog::new()
            .add_filter(name, extensions)
            .pick_file()
            .await
        {
            receive(&inbox, &ctx, &file).await;
        }
    });
}

/// The browser's file picker, several files at once; each lands in `inbox`.
#[cfg(target_arch = "wasm32")]
pub fn pick_many_into(kind: FileKind, inbox: &Inbox, ctx: &eframe::egui::Context) {
    let (inbox, ctx) = (inbox.clone(), ctx.clone());
    wasm_bindgen_futures::spawn_local(async move {
        let (name, extensions) = kind.filter();
        for file in rfd::AsyncFileDialog::new()
            .add_filter(name, extensions)
            .pick_files()
            .await
            .unwrap_or_default()
        {
            receive(&inbox, &ctx, &file).await;
        }
    });
}

/// Reads a picked file into `inbox` and asks for a repaint.
#[cfg(target_arch = "wasm32")]
async fn receive(inbox: &Inbox, ctx: &eframe::egui::Context, file: &rfd::FileHandle) {
    let bytes = file.read().await;
    inbox.push(PickedFile {
        name: file.file_name(),
        bytes: bytes.into(),
    });
    ctx.request_repaint();
}

/// Offers `bytes` as a download called `file_name` (the browser asks where, or saves to
/// its downloads folder).
#[cfg(target_arch = "wasm32")]
pub fn download(kind: FileKind, file_name: &str, bytes: Vec<u8>) {
    let file_name = file_name.to_string();
    wasm_bindgen_futures::spawn_local(async move {
        let (name, extensions) = kind.filter();
        if let Some(handle) = rfd::AsyncFileDialog::new()
            .add_filter(name, extensions)
            .set_file_name(&file_name)
            .save_file()
            .await
        {
            // rfd's web handle starts the download; it has no error to report.
            let _ = handle.write(&bytes).await;
        }
    });
}

/// A file dropped on the page: the browser reads it asynchronously into `inbox`.
#[cfg(target_arch = "wasm32")]
pub fn read_dropped(ctx: &eframe::egui::Context, inbox: &Inbox) {
    let Some(file) = ctx.input(|i| i.raw.dropped_files.first().cloned()) else {
        return;
    };
    let (inbox, ctx) = (inbox.clone(), ctx.clone());
    wasm_bindgen_futures::spawn_local(async move {
        let name = file
            .path()
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_else(|| "dropped file".into());
        match file.bytes_async().await {
            Ok(bytes) => inbox.push(PickedFile {
                name,
                bytes: bytes.into(),
            }),
            Err(e) => inbox.push(PickedFile {
                name: format!("{name} (unreadable: {e})"),
                bytes: Arc::from(Vec::new()),
            }),
        }
        ctx.request_repaint();
    });
}
