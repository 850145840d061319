//! The Benchmark window: the sweep of `shadelab bench` run on a background thread, its
//! error-against-time plot growing live (egui_plot, log-log, one curve per mode and
//! renderer, the Pareto front ringed, the same colours as bench.png), a progress bar, Stop,
//! and Save, which writes the same files as the command line.

use std::ops::ControlFlow;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc;
use std::time::Instant;

use eframe::egui::{self, Color32, Ui};
use egui_plot::{Legend, Line, LineStyle, MarkerShape, Plot, PlotPoints, Points};
use shading_core::shading::ShadingMode;

use crate::bench::{self, MESHES, Report, Row, pareto_front, sweep_size};
use crate::palette::mode_rgb;

enum Event {
    Row(usize, Row),
    Finished(Result<String, String>),
}

struct Running {
    events: mpsc::Receiver<Event>,
    stop: Arc<AtomicBool>,
    started: Instant,
}

#[derive(Default)]
pub struct BenchmarkWindow {
    pub open: bool,
    /// Index into [`MESHES`] of the mesh plotted.
    mesh: usize,
    running: Option<Running>,
    rows: Vec<Row>,
    total: usize,
    renderer_note: String,
    message: Option<String>,
}

impl BenchmarkWindow {
    /// Configurations measured so far, and whether the sweep is still running.
    #[must_use]
    pub fn progress(&self) -> (usize, bool) {
        (self.rows.len(), self.running.is_some())
    }

    fn start(&mut self, ctx: &egui::Context, quick: bool) {
        let (sender, events) = mpsc::channel();
        let stop = Arc::new(AtomicBool::new(false));
        let (thread_stop, ctx) = (Arc::clone(&stop), ctx.clone());
        self.rows.clear();
        self.total = 0;
        self.message = None;
        std::thread::spawn(move || {
            let result = bench::run(quick, |_, total, row| {
                let _ = sender.send(Event::Row(total, row.clone()));
                ctx.request_repaint();
                if thread_stop.load(Ordering::Relaxed) {
                    ControlFlow::Break(())
                } else {
                    ControlFlow::Continue(())
                }
            });
            let _ = sender.send(Event::Finished(
                result
                    .map(|(_, note, _)| note)
                    .map_err(|e| format!("{e:#}")),
            ));
            ctx.request_repaint();
        });
        self.running = Some(Running {
            events,
            stop,
            started: Instant::now(),
        });
    }

    /// Takes what the benchmark thread has sent since the last frame.
    fn poll(&mut self) {
        let Some(running) = &self.running else { return };
        let mut finished = None;
        loop {
            match running.events.try_recv() {
                Ok(Event::Row(total, row)) => {
                    self.total = total;
                    self.rows.push(row);
                }
                Ok(Event::Finished(result)) => finished = Some(result),
                Err(mpsc::TryRecvError::Empty) => break,
                // The thread ended without saying so: it panicked.
                Err(mpsc::TryRecvError::Disconnected) => {
                    finished.get_or_insert(Err("the benchmark thread stopped unexpectedly".into()));
                    break;
                }
            }
        }
        if let Some(result) = finished {
            let seconds = running.started.elapsed().as_secs_f32();
            let stopped = running.stop.load(Ordering::Relaxed);
            self.message = Some(match result {
                Ok(note) => {
                    self.renderer_note = note;
                    format!(
                        "{} {} configurations in {seconds:.0} s",
                        if stopped { "stopped after" } else { "measured" },
                        self.rows.len()
                    )
                }
                Err(e) => format!("the benchmark failed: {e}"),
            });
            self.running = None;
        }
    }

    fn save(&mut self) {
        let Some(dir) = rfd::FileDialog::new()
            .set_title("Folder for bench.csv, bench.md and bench.png")
            .pick_folder()
        else {
            return;
        };
        let report = Report {
            rows: self.rows.clone(),
            renderer_note: self.renderer_note.clone(),
            skips: Vec::new(),
        };
        // Without --force, `write` refuses before writing anything if any file exists.
        self.message = Some(match bench::write(&dir, &report, false) {
            Ok(_) => format!("saved the results in {}", dir.display()),
            Err(e) => format!("not saved: {e:#}"),
        });
    }

    pub fn show(&mut self, ctx: &egui::Context) {
        self.poll();
        let mut open = self.open;
        egui::Window::new("Benchmark")
            .open(&mut open)
            .default_size([640.0, 520.0])
            .show(ctx, |ui| self.contents(ui));
        self.open = open;
        if !open && let Some(running) = &self.running {
            running.stop.store(true, Ordering::Relaxed);
        }
    }

    fn contents(&mut self, ui: &mut Ui) {
        ui.label(
            "Run time against error: every mode and tessellation level on each renderer, \
             timed and scored against the ray-cast surface. Timings taken while the viewer \
             draws are noisier than those of `shadelab bench`.",
        );
        ui.horizontal(|ui| {
            if let Some(running) = &self.running {
                if ui.button("Stop").clicked() {
                    running.stop.store(true, Ordering::Relaxed);
                }
                let total = self.total.max(1);
                ui.add(
                    egui::ProgressBar::new(self.rows.len() as f32 / total as f32)
                        .text(format!("{} of {total}", self.rows.len()))
                        .animate(true),
                );
            } else {
                let ctx = ui.ctx().clone();
                let quick = sweep_size(true, true);
                if ui
                    .button(format!("Run quick (up to {quick} configurations)"))
                    .on_hover_text("256x256, 3 frames each: under a minute on two cores")
                    .clicked()
                {
                    self.start(&ctx, true);
                }
                let full = sweep_size(false, true);
                if ui
                    .button(format!("Run full (up to {full})"))
                    .on_hover_text("256, 512 and 1024 pixels square, 7 frames each")
                    .clicked()
                {
                    self.start(&ctx, false);
                }
                if ui
                    .add_enabled(!self.rows.is_empty(), egui::Button::new("Save results..."))
                    .clicked()
                {
                    self.save();
                }
            }
        });
        if let Some(message) = &self.message {
            ui.label(message);
        }
        ui.horizontal(|ui| {
            ui.label("Mesh:");
            for (i, (name, _)) in MESHES.iter().enumerate() {
                ui.selectable_value(&mut self.mesh, i, *name);
            }
        });
        self.plot(ui);
        for (label, orders) in bench::order_lines(&self.rows) {
            if label.starts_with(MESHES[self.mesh].0) {
                let f = |o: Option<f64>| o.map_or("-".into(), |o| format!("{o:.2}"));
                ui.label(format!(
                    "convergence order, {label}: flat {}, Gouraud {}, Phong {}",
                    f(orders[0]),
                    f(orders[1]),
                    f(orders[2])
                ));
            }
        }
    }

    fn plot(&self, ui: &mut Ui) {
        let mesh = MESHES[self.mesh].0;
        let size = self.rows.iter().map(|r| r.width).min().unwrap_or(256);
        let shown: Vec<&Row> = self
            .rows
            .iter()
            .filter(|r| r.mesh == mesh && r.width == size && r.time_ms > 0.0 && r.rmse > 0.0)
            .collect();
        let log_point = |r: &Row| [r.time_ms.log10(), r.rmse.log10()];
        // Labels at 1, 2 and 5 times a power of ten; the other marks are thin lines.
        let decimal = |mark: egui_plot::GridMark, _: &std::ops::RangeInclusive<f64>| {
            if mark.step_size < 0.2 {
                return String::new();
            }
            let v = 10f64.powf(mark.value);
            if v >= 10.0 {
                format!("{v:.0}")
            } else if v >= 1.0 {
                format!("{v:.1}")
            } else {
                format!("{v:.2}")
            }
        };
        if shown.is_empty() {
            ui.weak(if self.running.is_some() {
                "waiting for the first configuration of this mesh..."
            } else {
                "Run the benchmark to plot error against time here."
            });
        }
        let ring = ui.visuals().strong_text_color();
        Plot::new("benchmark plot")
            .height(300.0)
            .legend(Legend::default().position(egui_plot::Corner::LeftBottom))
            .x_grid_spacer(log_grid)
            .y_grid_spacer(log_grid)
            .x_axis_label(format!("frame time (ms), log scale; {mesh} {size}x{size}"))
            .y_axis_label("interior RMSE (8-bit codes), log scale")
            .x_axis_formatter(decimal)
            .y_axis_formatter(decimal)
            .label_formatter(|hover| {
                let (name, p) = match hover {
                    egui_plot::HoverPosition::NearDataPoint {
                        plot_name,
                        position,
                        ..
                    } => (*plot_name, *position),
                    egui_plot::HoverPosition::Elsewhere { .. } => return None,
                };
                Some(format!(
                    "{name}\n{:.2} ms, RMSE {:.3}",
                    10f64.powf(p.x),
                    10f64.powf(p.y)
                ))
            })
            .show(ui, |plot| {
                for mode in ShadingMode::RASTERIZED {
                    let [r, g, b] = mode_rgb(mode);
                    let color = Color32::from_rgb(r, g, b);
                    for renderer in ["cpu", "gpu"] {
                        let points: Vec<[f64; 2]> = shown
                            .iter()
                            .filter(|row| row.mode == mode && row.renderer == renderer)
                            .map(|row| log_point(row))
                            .collect();
                        if points.is_empty() {
                            continue;
                        }
                        let name = format!("{} ({renderer})", mode.label());
                        let style = if renderer == "cpu" {
                            LineStyle::Solid
                        } else {
                            LineStyle::dashed_loose()
                        };
                        plot.line(
                            Line::new(name.clone(), PlotPoints::from(points.clone()))
                                .color(color)
                                .style(style),
                        );
                        plot.points(Points::new(name, points).color(color).radius(3.0));
                    }
                }
                let all: Vec<(f64, f64)> = shown.iter().map(|r| (r.time_ms, r.rmse)).collect();
                let front: Vec<[f64; 2]> = pareto_front(&all)
                    .into_iter()
                    .map(|i| log_point(shown[i]))
                    .collect();
                if !front.is_empty() {
                    plot.points(
                        Points::new("Pareto front", front)
                            .shape(MarkerShape::Circle)
                            .filled(false)
                            .radius(7.0)
                            .color(ring),
                    );
                }
            });
    }
}

/// Grid marks of a log10 axis: every 1..9 times a power of ten, the decades strongest and 2
/// and 5 next (their step sizes set the line strength and which marks get labels).
fn log_grid(input: egui_plot::GridInput) -> Vec<egui_plot::GridMark> {
    let (lo, hi) = input.bounds;
    let mut marks = Vec::new();
    if !(lo.is_finite() && hi.is_finite()) || hi - lo > 12.0 {
        return marks;
    }
    for decade in (lo.floor() as i32)..=(hi.ceil() as i32) {
        for m in 1..=9 {
            let value = f64::from(decade) + f64::from(m).log10();
            if (lo..=hi).contains(&value) {
                let step_size = match m {
                    1 => 1.0,
                    2 | 5 => 0.3,
                    _ => 0.1,
                };
                marks.push(egui_plot::GridMark { value, step_size });
            }
        }
    }
    marks
}
