//! What the UI asks the app to do: every button and shortcut pushes a [`Command`], and
//! the app runs them after the UI pass (rerun's pattern). [`KEYMAP`] is the one table of
//! shortcuts: it feeds both the keyboard handling and the help window.

use std::path::PathBuf;

use eframe::egui::{self, Key, Modifiers};

use super::lessons::LessonId;
use super::settings::StandardView;

/// A pinned pixel: the panel and where in it (0 to 1 across and down).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pin {
    pub panel: usize,
    pub uv: [f32; 2],
}

#[derive(Clone, Debug, PartialEq)]
pub enum Command {
    OpenPath(PathBuf),
    /// A file handed over as bytes (dropped or picked in the browser).
    OpenBytes(super::files::PickedFile),
    OpenObjDialog,
    OpenSceneDialog,
    SaveSceneDialog,
    /// Open a scene given as text (an exercise's): the name its messages give it.
    OpenSceneText(String, &'static str),
    /// Open `.vert`/`.frag` files into the Shader lab.
    OpenShaderDialog,
    /// Save the Shader lab's two shaders as `NAME.vert` and `NAME.frag`.
    SaveShaderDialog,
    ExportPng,
    /// Open the last export's folder in the file manager.
    ShowExportFolder,
    ResetDefaults,
    FrameMesh,
    ResetCamera,
    OpenLesson(LessonId),
    CloseLesson,
    CloseProbe,
    /// Explain the pixel of a panel (Alt + click).
    PinExplain(Pin),
    /// The open lesson's next or previous step (PageDown, PageUp: what clickers send).
    NextStep,
    PreviousStep,
    /// The A/B panel's flicker: show the other of the two.
    FlickerAb,
    StandardView(super::settings::StandardView),
    GoToView(String),
    /// Store the current camera as a named view (V).
    StoreView,
    /// Add a view pasted as a `[[views]]` TOML entry.
    PasteView(String),
    /// Open the Record window (an animation of the current scene).
    OpenRecord,
    CloseExplain,
    ToggleHelp,
    CloseHelp,
    TogglePresentation,
    ToggleWireframe,
    ToggleSidePanel,
}

/// A shortcut: the keys, and whether it also works while a text field has the keyboard.
pub struct Shortcut {
    pub modifiers: Modifiers,
    pub key: Key,
    pub command: Command,
    pub while_typing: bool,
    /// How the help window writes it.
    pub keys: &'static str,
    pub what: &'static str,
}

const fn shortcut(
    modifiers: Modifiers,
    key: Key,
    command: Command,
    while_typing: bool,
    keys: &'static str,
    what: &'static str,
) -> Shortcut {
    Shortcut {
        modifiers,
        key,
        command,
        while_typing,
        keys,
        what,
    }
}

/// Every keyboard shortcut.
pub static KEYMAP: [Shortcut; 17] = [
    shortcut(
        Modifiers::COMMAND,
        Key::S,
        Command::ExportPng,
        true,
        "Ctrl+S",
        "export the comparison as PNG",
    ),
    shortcut(
        Modifiers::NONE,
        Key::F1,
        Command::ToggleHelp,
        true,
        "F1 or ?",
        "this window",
    ),
    shortcut(
        Modifiers::NONE,
        Key::Questionmark,
        Command::ToggleHelp,
        false,
        "",
        "",
    ),
    shortcut(
        Modifiers::SHIFT,
        Key::Slash,
        Command::ToggleHelp,
        false,
        "",
        "",
    ),
    shortcut(
        Modifiers::NONE,
        Key::P,
        Command::TogglePresentation,
        false,
        "P",
        "presentation mode: no side panel, larger text",
    ),
    shortcut(
        Modifiers::NONE,
        Key::F,
        Command::FrameMesh,
        false,
        "F",
        "frame the mesh",
    ),
    shortcut(
        Modifiers::NONE,
        Key::W,
        Command::ToggleWireframe,
        false,
        "W",
        "wireframe on or off",
    ),
    shortcut(
        Modifiers::NONE,
        Key::Tab,
        Command::ToggleSidePanel,
        false,
        "Tab",
        "side panel on or off",
    ),
    shortcut(
        Modifiers::NONE,
        Key::Num1,
        Command::StandardView(StandardView::Front),
        false,
        "1, 3, 7",
        "front, side, top view",
    ),
    shortcut(
        Modifiers::NONE,
        Key::Num3,
        Command::StandardView(StandardView::Side),
        false,
        "",
        "",
    ),
    shortcut(
        Modifiers::NONE,
        Key::Num7,
        Command::StandardView(StandardView::Top),
        false,
        "",
        "",
    ),
    shortcut(
        Modifiers::NONE,
        Key::Num0,
        Command::StandardView(StandardView::Home),
        false,
        "0",
        "the scene's own camera (the three-quarter view)",
    ),
    shortcut(
        Modifiers::NONE,
        Key::V,
        Command::StoreView,
        false,
        "V",
        "store the current camera as a named view (saved with the scene)",
    ),
    shortcut(
        Modifiers::NONE,
        Key::X,
        Command::FlickerAb,
        false,
        "X",
        "A/B panel: flicker between its two panels",
    ),
    shortcut(
        Modifiers::NONE,
        Key::PageDown,
        Command::NextStep,
        false,
        "PageDown",
        "the open lesson's next step (set up, predict, reveal, fix)",
    ),
    shortcut(
        Modifiers::NONE,
        Key::PageUp,
        Command::PreviousStep,
        false,
        "PageUp",
        "the open lesson's previous step",
    ),
    shortcut(
        Modifiers::NONE,
        Key::Escape,
        Command::CloseHelp,
        false,
        "Esc",
        "close this window",
    ),
];

/// The mouse gestures, for the help window.
pub const GESTURES: [(&str, &str); 9] = [
    ("left drag", "orbit (all panels move together)"),
    ("right drag, shift + drag", "pan"),
    ("wheel", "zoom"),
    ("double-click", "reset the camera to the scene's"),
    (
        "drag a numbered sun",
        "move that light (around the camera's target)",
    ),
    (
        "Ctrl + drag",
        "draw the scanline probe (plots of intensity and its difference)",
    ),
    (
        "Alt + hover",
        "n, l, v, r, h, n.l and each panel's colour at that point",
    ),
    (
        "Alt + click",
        "explain that pixel: the equation with its numbers, in every mode",
    ),
    (
        "Lessons menu",
        "every shading problem of the lecture, set up and explained",
    ),
];

/// The commands of the shortcuts pressed this frame (consumed from the input).
pub fn collect_shortcuts(ctx: &egui::Context, commands: &mut Vec<Command>) {
    let typing = ctx.egui_wants_keyboard_input();
    ctx.input_mut(|input| {
        for shortcut in &KEYMAP {
            let pressed = (shortcut.while_typing || !typing)
                && input.consume_key(shortcut.modifiers, shortcut.key);
            // `?` arrives with or without shift, depending on the layout.
            let shifted = shortcut.key == Key::Questionmark
                && !typing
                && input.consume_key(Modifiers::SHIFT, Key::Questionmark);
            if (pressed || shifted) && commands.last() != Some(&shortcut.command) {
                commands.push(shortcut.command.clone());
            }
        }
    });
}

/// Files dropped on the window this frame: the first one is opened.
#[cfg(not(target_arch = "wasm32"))]
pub fn collect_dropped_files(ctx: &egui::Context, commands: &mut Vec<Command>) {
    let dropped = ctx.input(|i| i.raw.dropped_files.first().map(|f| f.path().to_path_buf()));
    if let Some(path) = dropped {
        commands.push(Command::OpenPath(path));
    }
}
