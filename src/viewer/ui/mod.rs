//! The UI around the panels: the side panel, the status line, the lesson bar, the docked
//! scanline probe. Each
//! function edits `&mut Settings` and pushes [`Command`](super::commands::Command)s.

pub mod lesson_bar;
pub mod panels;
pub mod probe;
pub mod side_panel;
pub mod status;
pub mod views;
