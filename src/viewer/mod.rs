//! The comparison viewer: one mesh, three (or four) panels side by side, one orbit camera,
//! every control a teacher needs. eframe + egui on wgpu; without a usable GPU adapter it
//! runs on OpenGL and draws with the CPU rasterizer into egui textures, and says so.
//!
//! The layout (see README, "Architecture"): [`state`] is the document and knows nothing of
//! egui; [`view`] holds the pure functions from settings to panels; [`render`] draws the
//! panels; [`input`], [`ui`] and [`windows`] edit the settings and push [`commands`];
//! this file orders the frame and runs the commands.

mod accessors;
mod commands;
mod controls;
mod dispatch;
pub mod examples;
mod export;
pub mod files;
mod frame_stats;
mod input;
pub mod lessons;
mod overlays;
mod panel_meshes;
mod render;
mod screenshot;
pub mod settings;
pub mod state;
mod teaching;
mod ui;
pub mod view;
#[cfg(target_arch = "wasm32")]
pub mod web;
pub mod windows;

use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};
use web_time::Instant;

use anyhow::Result;
#[cfg(not(target_arch = "wasm32"))]
use anyhow::anyhow;
use eframe::egui::{self, Color32, Sense};
use eframe::egui_wgpu;
use shading_core::color::encode_rgb8;
use shading_gpu::PassKind;

use self::commands::Command;
use self::export::{ExportSetup, export_comparison};
use self::frame_stats::FrameStats;
use self::input::PanelInput;
use self::overlays::Projector;
use self::render::PanelRenderer;
use self::render::gpu::PanelCallback;
use self::render::image::PanelKey;
use self::render::texture::TexturePanels;
use self::screenshot::Screenshotter;
use self::settings::Settings;
use self::state::ViewerState;
use self::view::{PanelLayout, ViewContext, aspect_of};

/// How the viewer was started.
#[derive(Clone, Debug, Default)]
pub struct ViewArgs {
    /// A scene (.toml) or mesh (.obj) to open instead of the remembered one.
    pub path: Option<PathBuf>,
    /// Take an in-app screenshot after `exit_after_frames` frames, write it here, exit.
    pub screenshot: Option<PathBuf>,
    pub exit_after_frames: Option<u64>,
    /// Overwrite the screenshot file if it exists.
    pub force: bool,
    /// Draw the panels with the CPU rasterizer (the window then uses OpenGL).
    pub cpu: bool,
    /// Open this lesson of the Lessons menu (1-based).
    pub lesson: Option<usize>,
    /// Print frame-time statistics when the run ends.
    pub frame_stats: bool,
    /// Turn the camera by this much every frame (a scripted orbit drag).
    pub orbit_each_frame_deg: Option<f32>,
    /// Open this built-in example scene ([`examples::EXAMPLES`]; the browser's links).
    pub example: Option<String>,
}

/// Starts the viewer. Tries wgpu first; if no adapter works, OpenGL with the CPU
/// rasterizer.
#[cfg(not(target_arch = "wasm32"))]
pub fn run(args: ViewArgs) -> Result<()> {
    let outcome = Arc::new(Mutex::new(None::<String>));
    let options = |renderer| eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_inner_size([1280.0, 800.0])
            .with_min_inner_size([320.0, 240.0])
            .with_title("shadelab")
            .with_app_id("shadelab")
            .with_drag_and_drop(true),
        renderer,
        depth_buffer: 32,
        ..Default::default()
    };
    let start = |renderer| {
        let (args, outcome) = (args.clone(), outcome.clone());
        eframe::run_native(
            "shadelab",
            options(renderer),
            Box::new(move |cc| Ok(Box::new(ViewerApp::new(cc, args, outcome)))),
        )
    };
    if args.cpu {
        start(eframe::Renderer::Glow).map_err(|e| anyhow!("could not open a window: {e}"))?;
    } else if let Err(wgpu_error) = start(eframe::Renderer::Wgpu) {
        eprintln!(
            "shadelab: wgpu could not start ({wgpu_error}); trying OpenGL with the CPU rasterizer"
        );
        start(eframe::Renderer::Glow).map_err(|e| anyhow!("could not open a window: {e}"))?;
    }
    match outcome.lock().ok().and_then(|mut o| o.take()) {
        Some(error) => Err(anyhow!(error)),
        None => Ok(()),
    }
}

/// The windows over the panels.
#[derive(Default)]
struct Windows {
    help_open: bool,
    figures: windows::figures::LessonFigures,
    #[cfg(not(target_arch = "wasm32"))]
    benchmark: windows::benchmark::BenchmarkWindow,
    explain: windows::explain::ExplainWindow,
    pub record: windows::record::RecordWindow,
}

pub struct ViewerApp {
    /// The document: settings, prepared mesh, warnings, errors.
    pub state: ViewerState,
    renderer: PanelRenderer,
    texture_panels: TexturePanels,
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
    applied_zoom: f32,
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
            renderer: PanelRenderer::new(cc.wgpu_render_state.as_ref(), args.cpu),
            texture_panels: TexturePanels::default(),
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
            applied_zoom: 0.0,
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

    /// The normal-error panel's caption (its vertex statistics), once per mesh.
    /// The caption of panel `i`'s normal-error view (of the normals it draws), computed
    /// once per mesh.
    fn normal_error_caption(&mut self, i: usize) -> String {
        let scene = view::panel_scene(&self.state.settings, i, 1.0);
        let (mesh, generation) = self.state.meshes.for_scene(&scene);
        if let Some((_, caption)) = self
            .normal_error_captions
            .iter()
            .find(|(g, _)| *g == generation)
        {
            return caption.clone();
        }
        let caption = teaching::normal_error_caption(&mesh.render_mesh);
        // A handful at most: one per weighting shown, of the current mesh.
        self.normal_error_captions.truncate(7);
        self.normal_error_captions
            .insert(0, (generation, caption.clone()));
        caption
    }

    fn view(&self) -> ViewContext<'_> {
        ViewContext {
            settings: &self.state.settings,
            prepared: &self.state.prepared,
            meshes: &self.state.meshes,
            generation: self.state.generation,
            layouts: &self.layouts,
        }
    }

    /// Renders every visible panel at `scale` times its size on screen and writes one
    /// labelled PNG (never over an existing file). Returns the image size.
    pub fn export_comparison(&mut self, path: &Path, scale: u32) -> Result<String> {
        let renderer_line = self.renderer.description();
        let setup = ExportSetup {
            pixels_per_point: self.applied_zoom,
            renderer_line: &renderer_line,
        };
        let view = ViewContext {
            settings: &self.state.settings,
            prepared: &self.state.prepared,
            meshes: &self.state.meshes,
            generation: self.state.generation,
            layouts: &self.layouts,
        };
        let backend = self
            .renderer
            .export_backend(&self.state.prepared, self.state.generation);
        export_comparison(&view, backend, &setup, path, scale)
    }

    /// [`ViewerApp::export_comparison`] as PNG bytes (the browser's download).
    pub fn export_comparison_png(&mut self, scale: u32) -> Result<(Vec<u8>, String)> {
        let renderer_line = self.renderer.description();
        let setup = ExportSetup {
            pixels_per_point: self.applied_zoom,
            renderer_line: &renderer_line,
        };
        let view = ViewContext {
            settings: &self.state.settings,
            prepared: &self.state.prepared,
            meshes: &self.state.meshes,
            generation: self.state.generation,
            layouts: &self.layouts,
        };
        let backend = self
            .renderer
            .export_backend(&self.state.prepared, self.state.generation);
        export::export_comparison_png(&view, backend, &setup, scale)
    }

    /// The panels: layout, captions, input, pixels and what is drawn over them.
    fn panels_ui(&mut self, ui: &mut egui::Ui, commands: &mut Vec<Command>) {
        let area = ui.max_rect().shrink(view::PANEL_GAP);
        let n = view::panel_count(&self.state.settings, self.state.exact_surface());
        let label_height =
            (ui.text_style_height(&egui::TextStyle::Heading) * 2.3).min(area.height() * 0.3);
        self.layouts = view::layout_panels(&self.state.settings, area, n, label_height);
        ui::panels::paint_gaps(ui.painter(), ui.max_rect(), area, &self.layouts);
        let ppp = ui.ctx().pixels_per_point();
        for i in 0..n {
            let layout = self.layouts[i].clone();
            let settings = &self.state.settings;
            let normal_error = settings.shaded_panel(i).is_some_and(|p| p.normal_error)
                || (i == 3 && settings.fourth_panel == settings::FourthPanel::NormalError);
            let caption = match self.texture_panels.caption(i) {
                Some(caption) => Some(caption.to_string()),
                None if normal_error => Some(self.normal_error_caption(i)),
                None => None,
            };
            ui::panels::panel_label_ui(ui, &layout, caption.as_deref());
            let viewport = layout.viewport;
            if viewport.width() < 1.0 || viewport.height() < 1.0 {
                continue;
            }
            let response = ui.interact(
                viewport,
                ui.scope_id().with(("shadelab panel", i)),
                Sense::click_and_drag(),
            );
            let projector = |settings: &Settings| Projector {
                clip_from_world: view::panel_scene(settings, i, aspect_of(viewport))
                    .in_render_space()
                    .camera
                    .clip_from_world(aspect_of(viewport)),
                rect: viewport,
            };
            let before_input = projector(&self.state.settings);
            self.input.handle(
                ui,
                &response,
                &before_input,
                &mut self.state.settings,
                commands,
            );
            self.draw_panel(ui, i, viewport, ppp);
            let projector = projector(&self.state.settings);
            let painter = ui.painter_at(viewport);
            // The overlays show the normals this panel draws (its own, if it has them).
            let panel_scene = view::panel_scene(&self.state.settings, i, aspect_of(viewport));
            let (panel_mesh, _) = self.state.meshes.for_scene(&panel_scene);
            ui::panels::paint_over_panel(
                &painter,
                i,
                &projector,
                &self.state.settings,
                &panel_mesh,
                self.input.dragging_light,
            );
            let settings = &self.state.settings;
            if i == 3 && !settings.answer_hidden() {
                match settings.fourth_panel {
                    settings::FourthPanel::Difference(..)
                        if settings.ab_show == settings::AbShow::Difference =>
                    {
                        ui::panels::paint_difference_legend(
                            &painter,
                            viewport,
                            settings.difference_range_codes,
                            "",
                        );
                    }
                    settings::FourthPanel::Error(_) => ui::panels::paint_difference_legend(
                        &painter,
                        viewport,
                        shading_core::error_map::ERROR_RANGE_CODES,
                        " than the reference",
                    ),
                    _ => {}
                }
            }
            if let Some(pin) = &self.windows.explain.pin {
                windows::explain::paint_pin(&painter, pin, viewport);
            }
            if response.clicked()
                && ui.input(|input| input.modifiers.alt)
                && let Some(pointer) = response.interact_pointer_pos()
            {
                commands.push(Command::PinExplain(windows::explain::pin_at(
                    i, pointer, viewport,
                )));
            }
            if response.hovered()
                && !response.dragged()
                && ui.input(|input| input.modifiers.alt)
                && let Some(pointer) = response.hover_pos()
                && let Some(text) =
                    windows::inspector::inspector_text(&self.view(), i, pointer, viewport)
            {
                response.on_hover_ui_at_pointer(|ui| {
                    ui.label(egui::RichText::new(text).monospace());
                });
            }
        }
    }

    /// Panel `i`'s pixels: a GPU paint callback for the shaded panels, the analytic
    /// reference and the normal-error view where there is a GPU; else, and for the other
    /// teaching views, a texture (the derivative and error views drawn by the GPU's compute
    /// passes where it has them).
    fn draw_panel(&mut self, ui: &egui::Ui, i: usize, viewport: egui::Rect, ppp: f32) {
        let painter = ui.painter_at(viewport);
        let scene = view::panel_scene(&self.state.settings, i, aspect_of(viewport));
        let fourth = self.state.settings.fourth_panel;
        // The GPU's reference pass ray-casts analytic surfaces; the teapot's patches are
        // drawn (finely tessellated) into a texture by the CPU rasterizer.
        let analytic = self.state.exact_surface() == settings::ExactSurface::Analytic;
        let pass = match (i, fourth) {
            _ if self
                .state
                .settings
                .shaded_panel(i)
                .is_some_and(|p| p.normal_error) =>
            {
                Some(PassKind::NormalError)
            }
            (0..=2, _) | (_, settings::FourthPanel::Panel(_)) => Some(PassKind::Shade),
            (_, settings::FourthPanel::Reference) if analytic => Some(PassKind::Shade),
            (_, settings::FourthPanel::NormalError) => Some(PassKind::NormalError),
            _ => None,
        };
        if let Some(pass) = pass.filter(|_| self.renderer.shades_on_gpu()) {
            self.texture_panels.clear(i);
            if pass == PassKind::NormalError {
                let [r, g, b] = shading_core::normal_error::NORMAL_ERROR_BACKGROUND;
                painter.rect_filled(viewport, 0.0, Color32::from_rgb(r, g, b));
            }
            let (mesh, generation) = self.state.meshes.for_scene(&scene);
            let callback = PanelCallback::new(
                i,
                &scene,
                aspect_of(viewport),
                pass,
                mesh,
                generation,
                // The scene's mesh is shared; a panel with its own normals has its own.
                if generation == self.state.generation {
                    0
                } else {
                    i + 1
                },
            );
            painter.add(egui_wgpu::Callback::new_paint_callback(viewport, callback));
            return;
        }
        // The window's clear colour is this background already; a panel with no image yet
        // might leave something to cover. (Over an image a fill would only cost: every
        // filled pixel is shaded, twice here, on a software adapter.)
        if self.texture_panels.panel(i).is_none() {
            let [r, g, b] = encode_rgb8(scene.image.background, scene.lighting.gamma);
            painter.rect_filled(viewport, 0.0, Color32::from_rgb(r, g, b));
        }
        let side = |v: f32| (v * ppp).round().clamp(1.0, export::MAX_EXPORT_SIDE as f32) as u32;
        let size = [side(viewport.width()), side(viewport.height())];
        let key = PanelKey::new(&self.view(), i, size);
        let gpu = self.renderer.uses_gpu().then(|| {
            self.renderer
                .export_backend(&self.state.prepared, self.state.generation)
        });
        self.texture_panels.paint(
            ui.ctx(),
            &painter,
            i,
            viewport,
            key,
            &self.state.meshes,
            gpu,
        );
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
            eframe::set_value(storage, eframe::APP_KEY, &self.state.settings);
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
        let ctx = ui.ctx().clone();
        if let Some(why) = self.renderer.check_gpu_failure() {
            self.state.status = Some(format!("{why}: drawing with the CPU rasterizer"));
        }
        let before = self.state.settings.clone();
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
            error: self.state.error.as_deref(),
        };
        egui::Panel::bottom("status").show(ui, |ui| ui::status::status_ui(ui, &status));
        ui::lesson_bar::lesson_bar(
            ui,
            &mut self.state.settings,
            &self.state.meshes,
            &mut self.windows.figures,
            &mut commands,
        );
        // Above the lesson text, under the panels, which shrink to make room. Its curves
        // are of the panels as laid out in the last frame.
        let view = ViewContext {
            settings: &self.state.settings,
            prepared: &self.state.prepared,
            meshes: &self.state.meshes,
            generation: self.state.generation,
            layouts: &self.layouts,
        };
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
        let view = ViewContext {
            settings: &self.state.settings,
            prepared: &self.state.prepared,
            meshes: &self.state.meshes,
            generation: self.state.generation,
            layouts: &self.layouts,
        };
        self.windows.explain.show(&ctx, &view, &mut commands);
        #[cfg(not(target_arch = "wasm32"))]
        self.windows.benchmark.show(&ctx);
        let scene = self.state.scene_to_save();
        self.windows.record.show(&ctx, &scene);

        self.state.sync(&before);
        for command in commands {
            self.run_command(&ctx, command);
        }
        #[cfg(target_arch = "wasm32")]
        web::publish_state(self, &renderer_line);
        if self.script.closes_now(self.stats.count)
            && let Some(summary) = self.stats.summary()
        {
            println!("{summary}");
        }
        let scene = self.state.scene_to_save();
        if let Some(result) = self.script.update(
            &ctx,
            self.stats.count,
            &scene,
            &renderer_line,
            &self.layouts,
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
