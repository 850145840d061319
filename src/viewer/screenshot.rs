//! The scripted run: after N frames, ask egui for the frame, write it as a PNG with the
//! scene embedded, print where each panel is, and close (after rerun's `Screenshotter`).

use std::path::PathBuf;
use std::sync::{Arc, Mutex};

use anyhow::Result;
use eframe::egui::{self, Rect};
use shading_core::scene::Scene;

use super::export::write_screenshot;
use super::view::{PanelLayout, to_pixels};

/// What a scripted run does.
#[derive(Default)]
pub struct Screenshotter {
    /// Where to write the screenshot; `None` for a run that only exits after N frames.
    path: Option<PathBuf>,
    exit_after_frames: Option<u64>,
    force: bool,
    requested: bool,
    slot: Arc<Mutex<Option<Arc<egui::ColorImage>>>>,
}

/// The frames a screenshot waits for by default (the first frames lay out).
const DEFAULT_FRAMES: u64 = 10;

impl Screenshotter {
    #[must_use]
    pub fn new(path: Option<PathBuf>, exit_after_frames: Option<u64>, force: bool) -> Self {
        Self {
            path,
            exit_after_frames,
            force,
            ..Self::default()
        }
    }

    /// Whether this run is scripted, a screenshot or a run of N frames (it then starts
    /// from the default settings, so that it is reproducible, and leaves nothing behind).
    #[must_use]
    pub fn is_scripted(&self) -> bool {
        self.path.is_some() || self.exit_after_frames.is_some()
    }

    /// Whether this frame is the one a run that only exits after N frames closes on.
    #[must_use]
    pub fn closes_now(&self, frame_count: u64) -> bool {
        self.path.is_none() && self.exit_after_frames == Some(frame_count)
    }

    /// Called once a frame, after the UI. Returns the outcome once the screenshot is
    /// written: the lines to print, or the error.
    pub fn update(
        &mut self,
        ctx: &egui::Context,
        frame_count: u64,
        scene: &Scene,
        renderer_line: &str,
        layouts: &[PanelLayout],
        drawn_by: &[&str],
    ) -> Option<Result<String>> {
        let Some(path) = self.path.clone() else {
            if let Some(n) = self.exit_after_frames {
                if frame_count >= n {
                    ctx.send_viewport_cmd(egui::ViewportCommand::Close);
                }
                ctx.request_repaint();
            }
            return None;
        };
        let n = self.exit_after_frames.unwrap_or(DEFAULT_FRAMES).max(2);
        ctx.request_repaint();
        if frame_count >= n && !self.requested {
            self.requested = true;
            let slot = self.slot.clone();
            ctx.request_screenshot(move |image| {
                if let Ok(mut s) = slot.lock() {
                    *s = Some(image);
                }
            });
        }
        let image = self.slot.lock().ok().and_then(|mut s| s.take())?;
        ctx.send_viewport_cmd(egui::ViewportCommand::Close);
        let result = write_screenshot(&image, &path, self.force, scene).map(|()| {
            let ppp = ctx.pixels_per_point();
            let r = |rect: Rect| {
                format!(
                    "{} {} {} {}",
                    to_pixels(rect.left(), ppp),
                    to_pixels(rect.top(), ppp),
                    to_pixels(rect.width(), ppp),
                    to_pixels(rect.height(), ppp)
                )
            };
            let mut lines = format!(
                "screenshot {} {}x{} renderer: {renderer_line}",
                path.display(),
                image.size[0],
                image.size[1],
            );
            for (i, layout) in layouts.iter().enumerate() {
                lines.push_str(&format!(
                    "\npanel {:?} label {} viewport {} drawn {}",
                    layout.caption.title,
                    r(layout.label_rect),
                    r(layout.viewport),
                    drawn_by.get(i).copied().unwrap_or("callback"),
                ));
            }
            lines
        });
        Some(result)
    }
}
