//! The Record window: `shadelab animate` from the viewer's current scene, on a background
//! thread, with a progress bar and Cancel. The animation is an animated PNG written to a
//! new file (never over an existing one), with the scene and the sweep embedded.

use std::ops::ControlFlow;
use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc;

use eframe::egui;
use shading_core::scene::Scene;

use crate::animate::{Animation, Layout, Rendered, Sweep, encode_apng, render_frames};
use crate::atomic_file::write_atomically;
use crate::backend::{Backend, RendererChoice};
use crate::png_file::Embedded;

struct Running {
    done: Arc<AtomicUsize>,
    total: Arc<AtomicUsize>,
    cancel: Arc<AtomicBool>,
    result: mpsc::Receiver<Result<String, String>>,
}

pub struct RecordWindow {
    pub open: bool,
    pub animation: Animation,
    running: Option<Running>,
    /// The last run's outcome.
    pub message: Option<String>,
    /// Where recordings are written (the working folder unless set).
    pub folder: PathBuf,
}

impl Default for RecordWindow {
    fn default() -> Self {
        Self {
            open: false,
            animation: Animation {
                sweep: Sweep::Orbit,
                frames: 60,
                fps: 30.0,
                from: None,
                to: None,
                layout: Layout::Compare,
                with_reference: false,
                transparent: false,
                lab: None,
            },
            running: None,
            message: None,
            folder: PathBuf::from("."),
        }
    }
}

/// A new file name in `folder`: `shadelab-{sweep}-{time}.png`.
fn fresh_path(folder: &std::path::Path, sweep: Sweep) -> PathBuf {
    let stamp = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs());
    let name = format!("{sweep:?}").to_lowercase();
    let mut path = folder.join(format!("shadelab-{name}-{stamp}.png"));
    let mut n = 2;
    while path.exists() {
        path = folder.join(format!("shadelab-{name}-{stamp}-{n}.png"));
        n += 1;
    }
    path
}

/// Renders and writes the animation (the background thread's work).
pub fn record(
    scene: &Scene,
    animation: &Animation,
    path: &std::path::Path,
    progress: &mut dyn FnMut(usize, usize) -> ControlFlow<()>,
) -> anyhow::Result<String> {
    let mut backend = Backend::new(RendererChoice::Auto)?.sharing_visibility();
    let Rendered {
        scene,
        frames,
        sweep,
    } = render_frames(scene, animation, &mut backend, progress)?;
    let embedded = Embedded {
        scene_toml: crate::png_file::embeddable(&scene).to_toml_string(),
        command: "animate".into(),
        description: sweep,
    };
    let lab_text = animation
        .lab
        .as_ref()
        .map(crate::lab::LabProgramRef::png_text);
    let extra = lab_text.as_ref().map_or(&[][..], |t| t.as_slice());
    let bytes = encode_apng(&frames, animation.fps, &embedded, extra)?;
    write_atomically(path, &bytes, false)?;
    Ok(format!(
        "wrote {} ({} frames)",
        path.display(),
        frames.len()
    ))
}

impl RecordWindow {
    /// Whether a recording is running, and its frames done of the total.
    #[must_use]
    pub fn progress(&self) -> Option<(usize, usize)> {
        let r = self.running.as_ref()?;
        Some((
            r.done.load(Ordering::Relaxed),
            r.total.load(Ordering::Relaxed),
        ))
    }

    /// Starts recording `scene` into a new file.
    pub fn start(&mut self, ctx: &egui::Context, scene: Scene) {
        let (sender, result) = mpsc::channel();
        let running = Running {
            done: Arc::new(AtomicUsize::new(0)),
            total: Arc::new(AtomicUsize::new(0)),
            cancel: Arc::new(AtomicBool::new(false)),
            result,
        };
        let (done, total, cancel) = (
            Arc::clone(&running.done),
            Arc::clone(&running.total),
            Arc::clone(&running.cancel),
        );
        let animation = self.animation.clone();
        let ctx = ctx.clone();
        let path = fresh_path(&self.folder, animation.sweep);
        std::thread::spawn(move || {
            let mut progress = |d: usize, t: usize| {
                done.store(d, Ordering::Relaxed);
                total.store(t, Ordering::Relaxed);
                ctx.request_repaint();
                if cancel.load(Ordering::Relaxed) {
                    ControlFlow::Break(())
                } else {
                    ControlFlow::Continue(())
                }
            };
            let outcome = record(&scene, &animation, &path, &mut progress);
            let _ = sender.send(outcome.map_err(|e| format!("{e:#}")));
            ctx.request_repaint();
        });
        self.message = None;
        self.running = Some(running);
    }

    /// Collects a finished run's outcome.
    pub fn poll(&mut self) {
        let Some(running) = &self.running else {
            return;
        };
        if let Ok(outcome) = running.result.try_recv() {
            self.message = Some(match outcome {
                Ok(message) => message,
                Err(e) => e,
            });
            self.running = None;
        }
    }

    /// The window: the sweep and its options, Record, and while running a progress bar
    /// and Cancel.
    pub fn show(&mut self, ctx: &egui::Context, scene: &Scene) {
        self.poll();
        if !self.open {
            return;
        }
        let mut open = self.open;
        let mut start = false;
        egui::Window::new("Record an animation")
            .open(&mut open)
            .default_width(340.0)
            .show(ctx, |ui| {
                let a = &mut self.animation;
                let idle = self.running.is_none();
                ui.add_enabled_ui(idle, |ui| {
                    ui.horizontal(|ui| {
                        ui.label("sweep");
                        for (sweep, label) in [
                            (Sweep::Orbit, "orbit"),
                            (Sweep::Light, "light"),
                            (Sweep::Tessellation, "tessellation"),
                            (Sweep::Shininess, "shininess"),
                        ] {
                            ui.radio_value(&mut a.sweep, sweep, label);
                        }
                    });
                    ui.add(egui::Slider::new(&mut a.frames, 2..=240).text("frames"));
                    ui.add(egui::Slider::new(&mut a.fps, 1.0..=60.0).text("frames a second"));
                    ui.checkbox(&mut a.with_reference, "with the analytic reference");
                    ui.checkbox(&mut a.transparent, "transparent background");
                    ui.weak(
                        "Flat, Gouraud and Phong side by side at the scene's image size, as `shadelab animate`; written as a lossless animated PNG to a new file in the working folder.",
                    );
                    start = ui.button("Record").clicked();
                });
                if let Some(running) = &self.running {
                    let (done, total) = (
                        running.done.load(Ordering::Relaxed),
                        running.total.load(Ordering::Relaxed).max(1),
                    );
                    ui.add(
                        egui::ProgressBar::new(done as f32 / total as f32)
                            .text(format!("frame {done} of {total}")),
                    );
                    if ui.button("Cancel").clicked() {
                        running.cancel.store(true, Ordering::Relaxed);
                    }
                }
                if let Some(message) = &self.message {
                    ui.label(message.as_str());
                }
            });
        self.open = open;
        if start {
            self.start(ctx, scene.clone());
        }
    }
}
