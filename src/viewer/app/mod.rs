//! The running viewer: [`ViewerApp`], the eframe app. This folder holds all of it: the
//! struct, its start from [`ViewArgs`] and the frame (this file), the commands' effects
//! ([`dispatch`]), what tests and scripts read ([`accessors`]), the panel area
//! ([`panel_area`]), the export of the comparison ([`export`]) and, in the browser, the
//! page's link and state (`web`).

mod accessors;
mod dispatch;
mod export;
mod panel_area;
#[cfg(target_arch = "wasm32")]
mod web;

use std::path::PathBuf;
use std::sync::{Arc, Mutex};
use web_time::Instant;

use eframe::egui::{self, Color32};
use shading_core::color::encode_rgb8;

use super::args::ViewArgs;
use super::commands::{self, Command};
use super::frame_stats::FrameStats;
use super::input::PanelInput;
use super::render::PanelRenderer;
use super::render::image::PanelKey;
use super::render::texture::TexturePanels;
use super::screenshot::Screenshotter;
use super::settings::Settings;
use super::state::ViewerState;
use super::view::{PanelLayout, ViewContext};
use super::{examples, files, input, lessons, ui, windows};

/// The windows over the panels.
#[derive(Default)]
struct Windows {
    help_open: bool,
    figures: windows::figures::LessonFigures,
    #[cfg(not(target_arch = "wasm32"))]
    benchmark: windows::benchmark::BenchmarkWindow,
    explain: windows::explain::ExplainWindow,
    pub record: windows::record::RecordWindow,
    shader_lab: windows::shader_lab::ShaderLabWindow,
}

pub struct ViewerApp {
    /// The document: settings, prepared mesh, warnings, errors.
    pub state: ViewerState,
    renderer: PanelRenderer,
    texture_panels: TexturePanels,
    /// The shaded panels this frame drew on the CPU, while the race between the renderers
    /// is still to run (`PanelRenderer::race_pending`).
    race_keys: Vec<PanelKey>,
    input: PanelInput,
    layouts: Vec<PanelLayout>,
    windows: Windows,
    /// The docked scanline probe.
    probe: ui::probe::ProbePanel,
    script: Screenshotter,
    stats: FrameStats,
    /// The normal-error captions drawn by the GPU, by mesh generation.
    normal_error_captions: Vec<(u64, String)>,
    /// `--orbit-each-frame`: the camera turns by this much every frame (radians).
    orbit_each_frame_rad: Option<f32>,
    /// `--panic-after-frames`, a test hook: the frame after this many panics.
    panic_after_frames: Option<u64>,
    /// `--gpu-error-after-frames`, a test hook: a GPU error after this many frames.
    gpu_error_after_frames: Option<u64>,
    /// `--soak`: the soak run's scripted input drives the viewer.
    soak: bool,
    /// `--export-dir`: exports go into this folder without a dialog (scripts, tests).
    #[cfg_attr(target_arch = "wasm32", allow(dead_code))]
    export_dir: Option<std::path::PathBuf>,
    /// The last export's file and the status line it wrote (its "Show folder" button
    /// stays while that line does).
    last_export: Option<(std::path::PathBuf, String)>,
    applied_zoom: f32,
    /// The context's pixels per point in the last frame (the screen's scale times the zoom):
    /// what the export turns the panels' points into pixels with.
    pixels_per_point: f32,
    /// Where a scripted run reports its failure.
    outcome: Arc<Mutex<Option<String>>>,
    /// Files the browser handed over (its picker and drops are asynchronous).
    inbox: files::Inbox,
    /// The page's link fragment last followed (`#lesson=4`), in the browser.
    #[cfg(target_arch = "wasm32")]
    link: Option<String>,
}

impl ViewerApp {
    pub fn new(
        cc: &eframe::CreationContext<'_>,
        args: ViewArgs,
        outcome: Arc<Mutex<Option<String>>>,
    ) -> Self {
        let script =
            Screenshotter::new(args.screenshot.clone(), args.exit_after_frames, args.force);
        // Scripted runs (screenshots) start from the defaults so that they are reproducible.
        let settings = if script.is_scripted() {
            Settings::default()
        } else {
            cc.storage
                .and_then(|s| eframe::get_value::<Settings>(s, eframe::APP_KEY))
                .unwrap_or_default()
        };
        let mut app = Self {
            state: ViewerState::new(settings),
            renderer: PanelRenderer::new(cc.wgpu_render_state.as_ref(), &args),
            texture_panels: TexturePanels::default(),
            race_keys: Vec::new(),
            input: PanelInput::default(),
            layouts: Vec::new(),
            windows: Windows::default(),
            probe: ui::probe::ProbePanel::default(),
            script,
            stats: FrameStats {
                samples: args.frame_stats.then(Vec::new),
                ..FrameStats::default()
            },
            normal_error_captions: Vec::new(),
            orbit_each_frame_rad: args.orbit_each_frame_deg.map(f32::to_radians),
            panic_after_frames: args.panic_after_frames,
            gpu_error_after_frames: args.gpu_error_after_frames,
            soak: args.soak,
            export_dir: args.export_dir.clone(),
            last_export: None,
            applied_zoom: 0.0,
            pixels_per_point: 1.0,
            outcome,
            inbox: files::Inbox::default(),
            #[cfg(target_arch = "wasm32")]
            link: None,
        };
        if let Some(n) = args.lesson {
            match lessons::by_number(n) {
                Some(id) => app.state.open_lesson(id),
                None => {
                    app.state.error = Some(format!(
                        "--lesson {n}: there are lessons 1 to {}",
                        lessons::LESSONS.len()
                    ));
                }
            }
        }
        if let Some(n) = args.exercise {
            match crate::lab::exercises::exercise(n) {
                Some(e) => {
                    app.state
                        .open_scene_text(&format!("exercise {}", e.folder), e.scene_toml);
                    let lab = &mut app.state.settings.shader_lab;
                    lab.open = true;
                    lab.exercise = Some(n);
                    lab.target = e.target;
                    lab.sources = e.starter();
                    app.state.settings.show_lab_in_fourth_panel(e.target);
                }
                None => {
                    app.state.error = Some(format!(
                        "--exercise {n}: there are exercises 1 to {}",
                        crate::lab::exercises::EXERCISES.len()
                    ));
                }
            }
        }
        if let Some((vertex, fragment)) = &args.shaders {
            let read = |path: &PathBuf| {
                std::fs::read_to_string(path)
                    .map_err(|e| format!("{}: cannot read ({e})", path.display()))
            };
            match (read(vertex), read(fragment)) {
                (Ok(v), Ok(f)) => {
                    let lab = &mut app.state.settings.shader_lab;
                    lab.sources = crate::lab::LabSources {
                        vertex: v,
                        fragment: f,
                    };
                    let target = lab.target;
                    app.state.settings.show_lab_in_fourth_panel(target);
                }
                (Err(e), _) | (_, Err(e)) => app.state.error = Some(e),
            }
        }
        if let Some(path) = &args.path {
            app.state.open_path(path);
        }
        if let Some(name) = &args.example {
            match examples::example(name) {
                Some((file, text)) => app.state.open_scene_text(&file, text),
                None => {
                    app.state.error = Some(format!(
                        "scene={name}: the built-in scenes are {}",
                        examples::EXAMPLES.map(|(n, _)| n).join(", ")
                    ));
                }
            }
        }
        if app.script.is_scripted()
            && let Some(error) = &app.state.error
        {
            *app.outcome.lock().unwrap_or_else(|e| e.into_inner()) = Some(error.clone());
        }
        app
    }

    fn view(&self) -> ViewContext<'_> {
        ViewContext::new(&self.state, &self.layouts)
    }
}

impl eframe::App for ViewerApp {
    /// The panels' background, so that the GPU panels need no fill of their own.
    fn clear_color(&self, _visuals: &egui::Visuals) -> [f32; 4] {
        let scene = &self.state.settings.scene;
        let [r, g, b] = encode_rgb8(scene.image.background, scene.lighting.gamma);
        Color32::from_rgb(r, g, b).to_normalized_gamma_f32()
    }

    fn persist_egui_memory(&self) -> bool {
        // Scripted runs leave no window positions behind.
        !self.script.is_scripted()
    }

    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        if !self.script.is_scripted() {
            let kept = super::settings::store(storage, &self.state.settings);
            self.state.settings_saved(kept);
        }
    }

    /// In the browser the settings are saved every few seconds (on frames): a closed tab
    /// gives the page no reliable last chance to save.
    #[cfg(target_arch = "wasm32")]
    fn auto_save_interval(&self) -> std::time::Duration {
        std::time::Duration::from_secs(3)
    }

    /// One frame: input and shortcuts give commands, the UI edits the settings, the panels
    /// and windows draw from them, the state rebuilds what changed, the commands run.
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        let started = Instant::now();
        #[cfg(target_arch = "wasm32")]
        self.follow_link(&_frame.info().web_info.location.hash);
        if let Some(last) = self.stats.last_frame {
            self.stats.frame_ms = last.elapsed().as_secs_f32() * 1000.0;
            let sample = (self.stats.frame_ms, self.stats.ui_ms);
            if let Some(samples) = &mut self.stats.samples {
                samples.push(sample);
            }
        }
        if let Some(angle) = self.orbit_each_frame_rad {
            input::edit_orbit(&mut self.state.settings.scene.camera, |o| {
                o.orbit(angle, 0.0)
            });
        }
        self.stats.last_frame = Some(started);
        self.stats.count += 1;
        if let Some(n) = self.panic_after_frames
            && self.stats.count > n
        {
            panic!("--panic-after-frames {n}: the test hook's panic");
        }
        self.renderer.maintain();
        if self.gpu_error_after_frames == Some(self.stats.count) {
            self.renderer.inject_gpu_error();
        }
        let ctx = ui.ctx().clone();
        if let Some(why) = self.renderer.check_gpu_failure() {
            self.state.status = Some(format!("{why}: drawing with the CPU rasterizer"));
        }
        let before = self.state.settings.clone();
        if self.soak {
            crate::viewer::soak::step(&mut self.state, self.stats.count);
            ui.ctx().request_repaint();
        }
        let mut commands = Vec::new();
        commands::collect_shortcuts(&ctx, &mut commands);
        #[cfg(not(target_arch = "wasm32"))]
        commands::collect_dropped_files(&ctx, &mut commands);
        #[cfg(target_arch = "wasm32")]
        files::read_dropped(&ctx, &self.inbox);
        // Files the browser handed over since the last frame (picked or dropped).
        commands.extend(self.inbox.take().into_iter().map(Command::OpenBytes));
        let settings = &self.state.settings;
        let zoom = settings.ui_scale * if settings.presentation { 1.5 } else { 1.0 };
        if (zoom - self.applied_zoom).abs() > 1e-3 {
            ctx.set_zoom_factor(zoom);
            self.applied_zoom = zoom;
        }
        self.pixels_per_point = ctx.pixels_per_point();

        self.renderer
            .set_triangles(self.state.render_mesh().triangle_count());
        let renderer_line = self.renderer.description();
        let status = ui::status::StatusInfo {
            renderer: &renderer_line,
            software: self.renderer.is_software(),
            triangles: self.state.render_mesh().triangle_count(),
            vertices: self.state.render_mesh().vertex_count(),
            frame_ms: self.stats.frame_ms,
            ui_ms: self.stats.ui_ms,
            status: self.state.status.as_deref(),
            exported: self
                .last_export
                .as_ref()
                .filter(|(_, line)| self.state.status.as_ref() == Some(line))
                .is_some(),
            error: self.state.error.as_deref(),
        };
        egui::Panel::bottom("status")
            .show(ui, |ui| ui::status::status_ui(ui, &status, &mut commands));
        ui::lesson_bar::lesson_bar(
            ui,
            &mut self.state.settings,
            &self.state.meshes,
            &mut self.windows.figures,
            &mut commands,
        );
        // Above the lesson text, under the panels, which shrink to make room. Its curves
        // are of the panels as laid out in the last frame.
        let view = ViewContext::new(&self.state, &self.layouts);
        self.probe.show(ui, &view, &mut commands);
        let settings = &self.state.settings;
        if settings.side_panel_open && !settings.presentation {
            let info = ui::side_panel::SidePanelInfo {
                warnings: &self.state.prepared.warnings,
                error: self.state.error.as_deref(),
                exact_surface: self.state.exact_surface(),
            };
            let settings = &mut self.state.settings;
            let mut benchmark = false;
            egui::Panel::left("controls")
                .resizable(true)
                .default_size(320.0)
                .show(ui, |ui| {
                    egui::ScrollArea::vertical().show(ui, |ui| {
                        benchmark =
                            ui::side_panel::side_panel_ui(ui, settings, &info, &mut commands);
                    });
                });
            #[cfg(not(target_arch = "wasm32"))]
            {
                self.windows.benchmark.open |= benchmark;
            }
            #[cfg(target_arch = "wasm32")]
            let _ = benchmark;
        }
        egui::CentralPanel::default()
            // No fill: the window is cleared to the panels' background (see `clear_color`)
            // and only the margins and gaps are painted, which on lavapipe halves the
            // frame time (every filled pixel is a fragment-shader pixel there).
            .frame(egui::Frame::NONE)
            .show(ui, |ui| self.panels_ui(ui, &mut commands));
        windows::help::show(&ctx, &mut self.windows.help_open);
        let view = ViewContext::new(&self.state, &self.layouts);
        self.windows.explain.show(&ctx, &view, &mut commands);
        #[cfg(not(target_arch = "wasm32"))]
        self.windows.benchmark.show(&ctx);
        let scene = self.state.scene_to_save();
        // A panel that draws the student's shader is recorded too, as a "My shader" panel
        // after the built-in modes (on a GPU: the CPU rasterizer cannot run GLSL).
        let custom = (0..4).any(|i| self.view().panel_lab(i).is_some());
        self.windows.record.animation.lab = self
            .state
            .lab_program
            .clone()
            .filter(|_| custom && self.renderer.runs_glsl());
        self.windows.record.show(&ctx, &scene);
        self.windows
            .shader_lab
            .show(&ctx, &mut self.state, &mut self.renderer, &mut commands);

        self.state.sync(&before);
        for command in commands {
            self.run_command(&ctx, command);
        }
        #[cfg(target_arch = "wasm32")]
        self.publish_state(&renderer_line);
        if self.script.closes_now(self.stats.count)
            && let Some(summary) = self.stats.summary()
        {
            println!("{summary}");
        }
        let scene = self.state.scene_to_save();
        #[cfg(not(target_arch = "wasm32"))]
        super::crash_report::remember(&renderer_line, &scene);
        // Who drew each panel, for the screenshot's lines (the tests read them).
        let drawn_by: Vec<&str> = if self.script.is_scripted() {
            (0..self.layouts.len())
                .map(|i| match self.texture_panels.drawn_on_gpu(i) {
                    Some(true) => "gpu-texture",
                    Some(false) => "cpu-texture",
                    None => "callback",
                })
                .collect()
        } else {
            Vec::new()
        };
        if let Some(result) = self.script.update(
            &ctx,
            self.stats.count,
            &scene,
            &renderer_line,
            &self.layouts,
            &drawn_by,
        ) {
            match result {
                Ok(lines) => println!("{lines}"),
                Err(e) => {
                    *self.outcome.lock().unwrap_or_else(|e| e.into_inner()) =
                        Some(format!("{e:#}"));
                }
            }
        }
        self.stats.ui_ms = started.elapsed().as_secs_f32() * 1000.0;
    }
}
