//! The comparison viewer: one mesh, three (or four) panels side by side, one orbit camera,
//! every control a teacher needs. eframe + egui on wgpu; without a usable GPU adapter it
//! runs on OpenGL and draws with the CPU rasterizer into egui textures, and says so.

mod benchmark;
mod controls;
mod export;
mod figures;
mod gpu_panel;
mod heatmap;
mod lessons;
mod overlays;
mod probe;
pub mod settings;
mod teaching;

use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};
use std::time::Instant;

use anyhow::{Result, anyhow};
use eframe::egui::{self, Color32, Rect, Sense, Ui};
use eframe::egui_wgpu;
use shading_core::camera::OrbitCamera;
use shading_core::color::encode_rgb8;
use shading_core::illumination::{LightKind, Lighting};
use shading_core::image::Rgb8Image;
use shading_core::mesh::{Mesh, RenderMesh};
use shading_core::raster::{self, FrameUniforms as CpuUniforms, Framebuffer, NO_TRIANGLE};
use shading_core::reference::render_reference;
use shading_core::scene::{MeshKind, MeshSpec, Scene};
use shading_core::shading::{ShadingMode, ShadingOptions};
use shading_gpu::{AdapterDescription, FrameUniforms, PipelineKey};

use self::controls::Actions;
use self::gpu_panel::{PanelCallback, ViewerGpu};
use self::overlays::Projector;
use self::settings::{FourthPanel, Settings};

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
}

/// Starts the viewer. Tries wgpu first; if no adapter works, OpenGL with the CPU
/// rasterizer.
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

/// What renders the panels.
enum PanelRenderer {
    Gpu {
        adapter: AdapterDescription,
        render_state: egui_wgpu::RenderState,
    },
    Cpu {
        reason: String,
    },
}

/// A CPU-rendered panel kept until its inputs change.
struct CpuPanel {
    key: String,
    texture: egui::TextureHandle,
    caption: String,
}

/// One panel as laid out this frame.
#[derive(Clone)]
struct PanelLayout {
    title: String,
    subtitle: String,
    label_rect: Rect,
    viewport: Rect,
}

pub struct ViewerApp {
    pub settings: Settings,
    args: ViewArgs,
    /// The mesh as built, and the spec it was built from (kept when a new spec fails).
    mesh: Mesh,
    built_spec: MeshSpec,
    render_mesh: Arc<RenderMesh>,
    generation: u64,
    pub warnings: Vec<String>,
    pub error: Option<String>,
    renderer: PanelRenderer,
    cpu_panels: [Option<CpuPanel>; 4],
    layouts: Vec<PanelLayout>,
    help_open: bool,
    benchmark: benchmark::BenchmarkWindow,
    status: Option<String>,
    frame_count: u64,
    last_frame: Option<Instant>,
    frame_ms: f32,
    ui_ms: f32,
    dragging_light: Option<usize>,
    applied_zoom: f32,
    screenshot: Arc<Mutex<Option<Arc<egui::ColorImage>>>>,
    screenshot_requested: bool,
    outcome: Arc<Mutex<Option<String>>>,
    export_gpu: Option<(shading_gpu::OffscreenRenderer, u64)>,
    /// How many CPU panel renders were made (the reactive-repaint tests read it).
    pub cpu_renders: u64,
    probe_cache: Option<probe::ProbeData>,
    probe_drag_start: Option<egui::Pos2>,
    figures_cache: Option<(String, figures::Figures)>,
    /// Set by wgpu when the GPU device is lost: the panels then fall back to the CPU.
    device_lost: Arc<std::sync::atomic::AtomicBool>,
}

impl ViewerApp {
    pub fn new(
        cc: &eframe::CreationContext<'_>,
        args: ViewArgs,
        outcome: Arc<Mutex<Option<String>>>,
    ) -> Self {
        // Scripted runs (screenshots) start from the defaults so that they are reproducible.
        let mut settings = if args.screenshot.is_some() {
            Settings::default()
        } else {
            cc.storage
                .and_then(|s| eframe::get_value::<Settings>(s, eframe::APP_KEY))
                .unwrap_or_default()
        };
        if settings
            .scene
            .validate(Path::new("saved settings"))
            .is_err()
        {
            settings = Settings::default();
        }
        let device_lost = Arc::new(std::sync::atomic::AtomicBool::new(false));
        if let Some(rs) = &cc.wgpu_render_state {
            let flag = device_lost.clone();
            rs.device.set_device_lost_callback(move |_reason, message| {
                eprintln!("shadelab: the GPU device was lost ({message}); the panels fall back to the CPU rasterizer");
                flag.store(true, std::sync::atomic::Ordering::SeqCst);
            });
        }
        let renderer = match &cc.wgpu_render_state {
            Some(rs) => {
                rs.renderer
                    .write()
                    .callback_resources
                    .insert(ViewerGpu::new(rs));
                PanelRenderer::Gpu {
                    adapter: AdapterDescription::from_info(&rs.adapter.get_info()),
                    render_state: rs.clone(),
                }
            }
            None if args.cpu => PanelRenderer::Cpu {
                reason: "chosen with --renderer cpu".into(),
            },
            None => PanelRenderer::Cpu {
                reason: "no usable wgpu adapter".into(),
            },
        };
        let mut app = Self {
            built_spec: settings.scene.mesh.clone(),
            settings,
            args: args.clone(),
            mesh: Mesh::default(),
            render_mesh: Arc::new(RenderMesh::default()),
            generation: 0,
            warnings: Vec::new(),
            error: None,
            renderer,
            cpu_panels: Default::default(),
            layouts: Vec::new(),
            help_open: false,
            benchmark: benchmark::BenchmarkWindow::default(),
            status: None,
            frame_count: 0,
            last_frame: None,
            frame_ms: 0.0,
            ui_ms: 0.0,
            dragging_light: None,
            applied_zoom: 0.0,
            screenshot: Arc::new(Mutex::new(None)),
            screenshot_requested: false,
            outcome,
            export_gpu: None,
            cpu_renders: 0,
            probe_cache: None,
            probe_drag_start: None,
            figures_cache: None,
            device_lost,
        };
        if !app.rebuild_mesh() {
            // The remembered mesh no longer loads (a moved OBJ): fall back to the default.
            app.settings.scene.mesh = settings::default_scene().mesh;
            app.rebuild_mesh();
        }
        if let Some(n) = args.lesson {
            app.open_lesson(n.saturating_sub(1));
        }
        if let Some(path) = &args.path {
            app.open_path(path);
            if let (Some(error), Some(_)) = (&app.error, &args.screenshot) {
                *app.outcome.lock().unwrap_or_else(|e| e.into_inner()) = Some(error.clone());
            }
        }
        app
    }

    /// Whether panels are drawn by the GPU.
    #[must_use]
    pub fn uses_gpu(&self) -> bool {
        matches!(self.renderer, PanelRenderer::Gpu { .. })
    }

    /// The line the status bar shows about the renderer.
    #[must_use]
    pub fn renderer_description(&self) -> String {
        match &self.renderer {
            PanelRenderer::Gpu { adapter, .. } => format!("GPU: {adapter}"),
            PanelRenderer::Cpu { reason } => format!("CPU rasterizer ({reason})"),
        }
    }

    #[must_use]
    pub fn render_mesh(&self) -> &RenderMesh {
        &self.render_mesh
    }

    /// Opens a scene (.toml) or a mesh (.obj, or anything else, read as OBJ). On failure
    /// the current scene and mesh are kept and the error is shown.
    pub fn open_path(&mut self, path: &Path) {
        let is_scene = path
            .extension()
            .and_then(|e| e.to_str())
            .is_some_and(|e| e.eq_ignore_ascii_case("toml"));
        if is_scene {
            match Scene::load(path) {
                Ok(mut scene) => {
                    // Make a relative OBJ path absolute: the settings outlive the folder.
                    if let (MeshKind::Obj, Some(p)) = (scene.mesh.kind, &scene.mesh.path) {
                        scene.mesh.path = Some(scene.base_dir().join(p));
                    }
                    let previous = self.settings.clone();
                    self.settings.adopt_scene(scene);
                    if self.rebuild_mesh() {
                        self.status = Some(format!("opened {}", path.display()));
                    } else {
                        let error = self.error.clone();
                        self.settings = previous;
                        self.error = error;
                    }
                }
                Err(e) => self.error = Some(e.to_string()),
            }
        } else {
            let previous = self.settings.scene.mesh.clone();
            let absolute = std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf());
            self.settings.scene.mesh = MeshSpec {
                kind: MeshKind::Obj,
                path: Some(absolute),
                ..previous.clone()
            };
            if self.rebuild_mesh() {
                self.status = Some(format!("opened {}", path.display()));
                self.frame_mesh();
            } else {
                self.settings.scene.mesh = previous;
            }
        }
    }

    /// Opens lesson `index` of the Lessons menu.
    pub fn open_lesson(&mut self, index: usize) {
        let previous = self.settings.clone();
        match lessons::apply(&mut self.settings, index) {
            Ok(()) if self.rebuild_mesh() => {
                self.status = Some(format!("lesson: {}", lessons::LESSONS[index].title));
            }
            Ok(()) => {
                let error = self.error.clone();
                self.settings = previous;
                self.error = error;
            }
            Err(e) => self.error = Some(e),
        }
    }

    /// Builds the mesh and its shading normals from the settings. On failure keeps the
    /// previous mesh, restores its spec and shows the error; returns whether it worked.
    fn rebuild_mesh(&mut self) -> bool {
        let spec = self.settings.scene.mesh.clone();
        let base = self.settings.scene.base_dir();
        let validation = self.settings.scene.validate(Path::new("scene"));
        let built = validation.and_then(|()| spec.build(&base));
        match built {
            Ok((mesh, warnings)) => {
                self.mesh = mesh;
                self.built_spec = spec;
                self.warnings = warnings.iter().map(ToString::to_string).collect();
                self.error = None;
                self.rebuild_normals();
                true
            }
            Err(e) => {
                self.error = Some(format!("{e} (the previous mesh is kept)"));
                self.settings.scene.mesh = self.built_spec.clone();
                false
            }
        }
    }

    fn rebuild_normals(&mut self) {
        let spec = &self.settings.scene.mesh;
        let (render_mesh, warnings) = shading_core::render::build_render_mesh_for(&self.mesh, spec);
        self.warnings
            .retain(|w| !w.starts_with("normals missing") && !w.contains("fallback normal"));
        self.warnings
            .extend(warnings.iter().map(ToString::to_string));
        self.render_mesh = Arc::new(render_mesh);
        self.generation += 1;
        self.built_spec = self.settings.scene.mesh.clone();
    }

    fn frame_mesh(&mut self) {
        let (center, radius) = self.render_mesh.bounding_sphere();
        self.settings.orbit.frame(center, radius);
    }

    fn reset_camera(&mut self) {
        self.settings.orbit = OrbitCamera::from_camera(&self.settings.scene.camera);
    }

    /// Panels shown this frame: the three modes, and the fourth panel if it is on and the
    /// mesh has a reference.
    fn panel_count(&self) -> usize {
        let fourth = self.settings.fourth_panel;
        if fourth != FourthPanel::Hidden
            && (!fourth.needs_reference() || self.render_mesh.analytic.is_some())
        {
            4
        } else {
            3
        }
    }

    /// The scene as panel `i` renders it. In a panel taller than wide, the field of view
    /// is widened so that it spans the panel's width instead of its height: the mesh then
    /// fits the narrow side, as in MeshLab and Blender.
    fn panel_scene(&self, i: usize) -> Scene {
        let aspect = self
            .layouts
            .get(i)
            .map_or(1.0, |l| l.viewport.width() / l.viewport.height().max(1.0));
        self.panel_scene_with_aspect(i, aspect)
    }

    fn panel_scene_with_aspect(&self, i: usize, aspect: f32) -> Scene {
        let mut scene = self.settings.current_scene();
        if aspect < 1.0 && aspect > 0.0 {
            let half = (scene.camera.fov_y_deg.to_radians() * 0.5).tan() / aspect;
            scene.camera.fov_y_deg = (2.0 * half.atan()).to_degrees().min(170.0);
        }
        if let Some(panel) = self.settings.panels.get(i) {
            scene.shading.mode = panel.mode;
            scene.lighting.model = panel.model;
            if let Some(interpolation) = panel.interpolation {
                scene.shading.interpolation = interpolation;
            }
        } else {
            scene.shading.mode = ShadingMode::Reference;
        }
        scene
    }

    fn panel_titles(&self, i: usize) -> (String, String) {
        match self.settings.panels.get(i) {
            Some(panel) => {
                let frequency = match panel.mode {
                    ShadingMode::Flat => "per polygon",
                    ShadingMode::Gouraud => "per vertex",
                    _ => "per pixel",
                };
                let model = match panel.model {
                    shading_core::illumination::IlluminationModel::Phong => "Phong lighting",
                    shading_core::illumination::IlluminationModel::BlinnPhong => {
                        "Blinn-Phong lighting"
                    }
                };
                {
                    let interpolation = panel
                        .interpolation
                        .unwrap_or(self.settings.scene.shading.interpolation);
                    let smooth = matches!(panel.mode, ShadingMode::Gouraud | ShadingMode::Phong);
                    let suffix = match (smooth, interpolation) {
                        (true, shading_core::shading::Interpolation::Affine) => ", affine",
                        (true, _) if panel.interpolation.is_some() => ", perspective-correct",
                        _ => "",
                    };
                    (
                        panel.mode.label().to_string(),
                        format!("{frequency}, {model}{suffix}"),
                    )
                }
            }
            None => match self.settings.fourth_panel {
                FourthPanel::Error(k) => ("Error".to_string(), format!("panel {} vs exact", k + 1)),
                FourthPanel::Derivative(k) => (
                    "Derivative".to_string(),
                    format!("of panel {}, false colour", k + 1),
                ),
                FourthPanel::NormalError => (
                    "Normal error".to_string(),
                    "angle to the exact normal".to_string(),
                ),
                FourthPanel::Scanline { .. } => (
                    "Scanline".to_string(),
                    "the lecture's edge-then-span interpolation".to_string(),
                ),
                _ => (
                    "Reference".to_string(),
                    "exact surface, ray-cast".to_string(),
                ),
            },
        }
    }
}

/// The one-click toggles of the lessons that have them (9: mistakes, 10: terms).
fn lesson_toggles_ui(ui: &mut Ui, settings: &mut Settings) {
    match settings.lesson {
        Some(8) => {
            ui.horizontal_wrapped(|ui| {
                let scene = &mut settings.scene;
                let mut no_renormalize = !scene.shading.renormalize;
                ui.checkbox(
                    &mut no_renormalize,
                    "no renormalization after interpolation",
                );
                scene.shading.renormalize = !no_renormalize;
                let mut ungated = !scene.lighting.gate_specular;
                ui.checkbox(&mut ungated, "specular not gated by n.l > 0");
                scene.lighting.gate_specular = !ungated;
                let mut wrong_matrix =
                    scene.mesh.normal_matrix == shading_core::scene::NormalMatrix::Model;
                ui.checkbox(
                    &mut wrong_matrix,
                    "wrong normal matrix (M, not its inverse transpose)",
                );
                scene.mesh.normal_matrix = if wrong_matrix {
                    shading_core::scene::NormalMatrix::Model
                } else {
                    shading_core::scene::NormalMatrix::InverseTranspose
                };
                let mut across = scene.mesh.crease_angle_deg >= 180.0;
                ui.checkbox(&mut across, "averaging across hard edges");
                scene.mesh.crease_angle_deg = if across {
                    180.0
                } else {
                    scene.mesh.crease_angle_deg.min(40.0)
                };
                ui.checkbox(&mut scene.mesh.flip_winding, "flipped winding");
            });
        }
        Some(4) => {
            ui.horizontal(|ui| {
                let mut rotated = matches!(
                    settings.fourth_panel,
                    FourthPanel::Scanline { rotated: true }
                );
                ui.checkbox(
                    &mut rotated,
                    "rotate the quad by 90 degrees (scanline panel)",
                );
                settings.fourth_panel = FourthPanel::Scanline { rotated };
                let mut flipped = settings.scene.mesh.diagonal == 1;
                ui.checkbox(&mut flipped, "flip the quad's diagonal (triangles, GPU)");
                settings.scene.mesh.diagonal = u32::from(flipped);
            });
        }
        Some(9) => {
            ui.horizontal(|ui| {
                use shading_core::illumination::TermMask;
                let t = &mut settings.scene.lighting.terms;
                let none = TermMask {
                    emissive: false,
                    ambient: false,
                    diffuse: false,
                    specular: false,
                };
                ui.label("show");
                for (label, mask) in [
                    ("all (the sum)", TermMask::ALL),
                    (
                        "I_E",
                        TermMask {
                            emissive: true,
                            ..none
                        },
                    ),
                    (
                        "k_A I_A",
                        TermMask {
                            ambient: true,
                            ..none
                        },
                    ),
                    (
                        "diffuse",
                        TermMask {
                            diffuse: true,
                            ..none
                        },
                    ),
                    (
                        "specular",
                        TermMask {
                            specular: true,
                            ..none
                        },
                    ),
                ] {
                    ui.radio_value(t, mask, label);
                }
            });
        }
        _ => {}
    }
}

/// Renders one panel on the CPU into a framebuffer.
fn cpu_framebuffer(scene: &Scene, mesh: &RenderMesh, width: u32, height: u32) -> Framebuffer {
    let lighting = scene.lighting();
    if scene.shading.mode == ShadingMode::Reference {
        if let Some(surface) = &mesh.analytic {
            return render_reference(
                surface,
                &scene.camera,
                &scene.material,
                &lighting,
                width,
                height,
            );
        }
        return Framebuffer::new(width, height);
    }
    let aspect = width as f32 / height.max(1) as f32;
    let uniforms = CpuUniforms::new(&scene.camera, aspect, &scene.material, &lighting);
    raster::render(mesh, &uniforms, &scene.shading, width, height)
}

fn coverage(fb: &Framebuffer) -> Vec<bool> {
    fb.triangle.iter().map(|t| *t != NO_TRIANGLE).collect()
}

fn to_color_image(image: &Rgb8Image) -> egui::ColorImage {
    egui::ColorImage::from_rgb([image.width as usize, image.height as usize], &image.pixels)
}

/// The colour between and around the panels.
const GAP_COLOR: Color32 = Color32::from_rgb(14, 15, 18);

/// Paints what of `outer` the panel columns (label and viewport) do not cover: the margin
/// around `inner` and the gaps between columns, as strips that meet only at their ends.
fn paint_gaps(painter: &egui::Painter, outer: Rect, inner: Rect, layouts: &[PanelLayout]) {
    let strip = |min: egui::Pos2, max: egui::Pos2| {
        let r = Rect::from_min_max(min, max);
        if r.width() > 0.0 && r.height() > 0.0 {
            painter.rect_filled(r, 0.0, GAP_COLOR);
        }
    };
    strip(outer.min, egui::pos2(outer.right(), inner.top()));
    strip(egui::pos2(outer.left(), inner.bottom()), outer.max);
    let mut x = outer.left();
    for layout in layouts {
        let left = layout.label_rect.left();
        strip(egui::pos2(x, inner.top()), egui::pos2(left, inner.bottom()));
        x = layout.label_rect.right().max(left);
    }
    strip(
        egui::pos2(x, inner.top()),
        egui::pos2(outer.right(), inner.bottom()),
    );
}

impl eframe::App for ViewerApp {
    /// The panels' background, so that the GPU panels need no fill of their own.
    fn clear_color(&self, _visuals: &egui::Visuals) -> [f32; 4] {
        let scene = &self.settings.scene;
        let [r, g, b] = encode_rgb8(scene.image.background, scene.lighting.gamma);
        Color32::from_rgb(r, g, b).to_normalized_gamma_f32()
    }

    fn persist_egui_memory(&self) -> bool {
        // Scripted runs leave no window positions behind.
        self.args.screenshot.is_none()
    }

    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        if self.args.screenshot.is_none() {
            eframe::set_value(storage, eframe::APP_KEY, &self.settings);
        }
    }

    fn ui(&mut self, ui: &mut Ui, _frame: &mut eframe::Frame) {
        let started = Instant::now();
        if let Some(last) = self.last_frame {
            self.frame_ms = last.elapsed().as_secs_f32() * 1000.0;
        }
        self.last_frame = Some(started);
        self.frame_count += 1;
        let ctx = ui.ctx().clone();
        let before = self.settings.clone();
        if self.uses_gpu() && self.device_lost.load(std::sync::atomic::Ordering::SeqCst) {
            self.renderer = PanelRenderer::Cpu {
                reason: "the GPU device was lost".into(),
            };
            self.export_gpu = None;
            self.status = Some("GPU device lost: drawing with the CPU rasterizer".into());
        }
        let mut actions = Actions::default();

        self.shortcuts(&ctx, &mut actions);
        self.dropped_files(&ctx);
        let zoom = self.settings.ui_scale * if self.settings.presentation { 1.5 } else { 1.0 };
        if (zoom - self.applied_zoom).abs() > 1e-3 {
            ctx.set_zoom_factor(zoom);
            self.applied_zoom = zoom;
        }

        let show_side = self.settings.side_panel_open && !self.settings.presentation;
        egui::Panel::bottom("status").show(ui, |ui| self.status_ui(ui));
        if let Some(lesson) = self.settings.lesson.and_then(|i| lessons::LESSONS.get(i)) {
            let mut close = false;
            egui::Panel::bottom("lesson").show(ui, |ui| {
                ui.add_space(4.0);
                ui.horizontal(|ui| {
                    ui.strong(lesson.title);
                    if ui.small_button("close").clicked() {
                        close = true;
                    }
                });
                ui.label(lesson.explanation);
                lesson_toggles_ui(ui, &mut self.settings);
                self.lesson_figures_ui(ui);
                ui.add_space(4.0);
            });
            if close {
                self.settings.lesson = None;
            }
        }
        if show_side {
            egui::Panel::left("controls")
                .resizable(true)
                .default_size(320.0)
                .show(ui, |ui| {
                    egui::ScrollArea::vertical()
                        .show(ui, |ui| self.side_panel_ui(ui, &mut actions));
                });
        }
        egui::CentralPanel::default()
            // No fill: the window is cleared to the panels' background (see `clear_color`)
            // and only the margins and gaps are painted, which on lavapipe halves the
            // frame time (every filled pixel is a fragment-shader pixel there).
            .frame(egui::Frame::NONE)
            .show(ui, |ui| self.panels_ui(ui));
        self.help_window(&ctx);
        self.probe_window(&ctx);
        self.benchmark.show(&ctx);

        // Rebuild what the changes need: the mesh, or only its normals.
        if self.settings.scene.mesh != self.built_spec {
            let m = (&self.settings.scene.mesh, &self.built_spec);
            let only_normals = MeshSpec {
                normals: m.1.normals,
                crease_angle_deg: m.1.crease_angle_deg,
                scale: m.1.scale,
                normal_matrix: m.1.normal_matrix,
                ..m.0.clone()
            } == *m.1;
            if only_normals {
                self.rebuild_normals();
            } else {
                self.rebuild_mesh();
            }
        }
        if before.scene != self.settings.scene
            && self.settings.scene.validate(Path::new("scene")).is_err()
        {
            self.settings.scene = before.scene.clone();
        }
        self.handle_actions(&ctx, actions);
        self.screenshot_step(&ctx);
        self.ui_ms = started.elapsed().as_secs_f32() * 1000.0;
    }
}

impl ViewerApp {
    fn shortcuts(&mut self, ctx: &egui::Context, actions: &mut Actions) {
        let typing = ctx.egui_wants_keyboard_input();
        ctx.input_mut(|i| {
            if i.consume_key(egui::Modifiers::COMMAND, egui::Key::S) {
                actions.export_png = true;
            }
            if i.consume_key(egui::Modifiers::NONE, egui::Key::F1) {
                self.help_open = !self.help_open;
            }
            if typing {
                return;
            }
            if i.consume_key(egui::Modifiers::NONE, egui::Key::Questionmark)
                || i.consume_key(egui::Modifiers::SHIFT, egui::Key::Questionmark)
                || i.consume_key(egui::Modifiers::SHIFT, egui::Key::Slash)
            {
                self.help_open = !self.help_open;
            }
            if i.consume_key(egui::Modifiers::NONE, egui::Key::P) {
                self.settings.presentation = !self.settings.presentation;
            }
            if i.consume_key(egui::Modifiers::NONE, egui::Key::F) {
                actions.frame_mesh = true;
            }
            if i.consume_key(egui::Modifiers::NONE, egui::Key::W) {
                self.settings.overlays.wireframe = !self.settings.overlays.wireframe;
            }
            if i.consume_key(egui::Modifiers::NONE, egui::Key::Tab) {
                self.settings.side_panel_open = !self.settings.side_panel_open;
            }
            if i.consume_key(egui::Modifiers::NONE, egui::Key::Escape) {
                self.help_open = false;
            }
        });
    }

    fn dropped_files(&mut self, ctx: &egui::Context) {
        let dropped: Vec<PathBuf> = ctx.input(|i| {
            i.raw
                .dropped_files
                .iter()
                .map(|f| f.path().to_path_buf())
                .collect()
        });
        if let Some(path) = dropped.first() {
            self.open_path(path);
        }
    }

    fn side_panel_ui(&mut self, ui: &mut Ui, actions: &mut Actions) {
        ui.add_space(4.0);
        ui.horizontal(|ui| {
            ui.heading("shadelab");
            ui.menu_button("Lessons", |ui| {
                for (i, lesson) in lessons::LESSONS.iter().enumerate() {
                    if ui.button(lesson.title).clicked() {
                        actions.lesson = Some(i);
                        ui.close();
                    }
                }
            });
            if ui
                .button("Benchmark")
                .on_hover_text("run time against error, measured live")
                .clicked()
            {
                self.benchmark.open = true;
            }
        });
        let header = |ui: &mut Ui, title: &str, open: bool, body: &mut dyn FnMut(&mut Ui)| {
            egui::CollapsingHeader::new(title)
                .default_open(open)
                .show(ui, |ui| body(ui));
        };
        let warnings = self.warnings.clone();
        let error = self.error.clone();
        header(ui, "Mesh", true, &mut |ui| {
            controls::mesh_ui(
                ui,
                &mut self.settings.scene.mesh,
                actions,
                &warnings,
                error.as_deref(),
            )
        });
        header(ui, "Normals", true, &mut |ui| {
            controls::normals_ui(ui, &mut self.settings.scene.mesh)
        });
        header(ui, "Lights", true, &mut |ui| {
            let lighting = &mut self.settings.scene.lighting;
            controls::lights_ui(ui, &mut lighting.ambient, &mut self.settings.scene.lights);
        });
        header(ui, "Material", true, &mut |ui| {
            controls::material_ui(ui, &mut self.settings)
        });
        header(ui, "Rendering", false, &mut |ui| {
            controls::rendering_ui(ui, &mut self.settings)
        });
        header(ui, "Overlays", false, &mut |ui| {
            controls::overlays_ui(ui, &mut self.settings.overlays)
        });
        let has_reference = self.render_mesh.analytic.is_some();
        header(ui, "Panels", false, &mut |ui| {
            let s = &mut self.settings;
            controls::panels_ui(ui, &mut s.panels, &mut s.fourth_panel, has_reference);
        });
        header(ui, "View and files", false, &mut |ui| {
            controls::view_ui(ui, &mut self.settings, actions)
        });
        ui.add_space(6.0);
        ui.weak("F1: help and shortcuts");
    }

    fn status_ui(&mut self, ui: &mut Ui) {
        ui.horizontal_wrapped(|ui| {
            let description = self.renderer_description();
            let software = match &self.renderer {
                PanelRenderer::Gpu { adapter, .. } => adapter.is_software,
                PanelRenderer::Cpu { .. } => true,
            };
            let color = if software {
                Color32::from_rgb(240, 180, 80)
            } else {
                ui.visuals().text_color()
            };
            ui.colored_label(color, description);
            ui.separator();
            ui.label(format!(
                "{} triangles, {} vertices",
                self.render_mesh.triangle_count(),
                self.render_mesh.vertex_count()
            ));
            ui.separator();
            ui.label(format!(
                "frame {:.1} ms (ui {:.1} ms)",
                self.frame_ms, self.ui_ms
            ));
            if let Some(status) = &self.status {
                ui.separator();
                ui.label(status);
            }
            if let Some(error) = &self.error {
                ui.separator();
                ui.colored_label(Color32::from_rgb(255, 110, 100), error);
            }
        });
    }

    fn help_window(&mut self, ctx: &egui::Context) {
        let mut open = self.help_open;
        egui::Window::new("Help and shortcuts")
            .open(&mut open)
            .resizable(false)
            .show(ctx, |ui| {
                egui::Grid::new("shortcuts").striped(true).show(ui, |ui| {
                    for (keys, what) in [
                        ("left drag", "orbit (all panels move together)"),
                        ("right drag, shift + drag", "pan"),
                        ("wheel", "zoom"),
                        ("double-click", "reset the camera to the scene's"),
                        ("drag a numbered sun", "move that light"),
                        (
                            "Ctrl + drag",
                            "draw the scanline probe (plots of intensity and its difference)",
                        ),
                        (
                            "Alt + hover",
                            "n, l, v, r, h, n.l and each panel's colour at that point",
                        ),
                        (
                            "Lessons menu",
                            "every shading problem of the lecture, set up and explained",
                        ),
                        ("F", "frame the mesh"),
                        ("W", "wireframe on or off"),
                        ("P", "presentation mode: no side panel, larger text"),
                        ("Tab", "side panel on or off"),
                        ("Ctrl+S", "export the comparison as PNG"),
                        ("F1 or ?", "this window"),
                    ] {
                        ui.strong(keys);
                        ui.label(what);
                        ui.end_row();
                    }
                });
                ui.separator();
                ui.label("Drop an .obj or a scene .toml on the window to open it.");
            });
        self.help_open = open;
    }

    fn panels_ui(&mut self, ui: &mut Ui) {
        let area = ui.max_rect().shrink(6.0);
        let n = self.panel_count();
        let gap = 6.0;
        let width = ((area.width() - gap * (n as f32 - 1.0)) / n as f32).max(0.0);
        let label_height =
            (ui.text_style_height(&egui::TextStyle::Heading) * 2.3).min(area.height() * 0.3);
        self.layouts.clear();
        for i in 0..n {
            let left = area.left() + i as f32 * (width + gap);
            let label_rect = Rect::from_min_size(
                egui::pos2(left, area.top()),
                egui::vec2(width, label_height),
            );
            let viewport = Rect::from_min_max(
                egui::pos2(left, label_rect.bottom()),
                egui::pos2(left + width, area.bottom()),
            );
            let (title, subtitle) = self.panel_titles(i);
            self.layouts.push(PanelLayout {
                title,
                subtitle,
                label_rect,
                viewport,
            });
        }
        paint_gaps(ui.painter(), ui.max_rect(), area, &self.layouts);
        for i in 0..n {
            let layout = self.layouts[i].clone();
            self.panel_label_ui(ui, i, &layout);
            if layout.viewport.width() < 1.0 || layout.viewport.height() < 1.0 {
                continue;
            }
            self.camera_input(ui, i, layout.viewport);
            self.draw_panel(ui, i, layout.viewport);
        }
    }

    fn panel_label_ui(&mut self, ui: &mut Ui, i: usize, layout: &PanelLayout) {
        ui.painter()
            .rect_filled(layout.label_rect, 0.0, Color32::from_rgb(24, 26, 31));
        let mut child = ui.new_child(
            egui::UiBuilder::new().max_rect(layout.label_rect.shrink2(egui::vec2(4.0, 2.0))),
        );
        child.vertical_centered(|ui| {
            ui.label(
                egui::RichText::new(&layout.title)
                    .heading()
                    .color(Color32::from_gray(240)),
            );
            let caption = self
                .cpu_panels
                .get(i)
                .and_then(|p| p.as_ref())
                .map(|p| p.caption.clone())
                .unwrap_or_default();
            let subtitle = if caption.is_empty() {
                layout.subtitle.clone()
            } else {
                caption
            };
            ui.label(
                egui::RichText::new(subtitle)
                    .small()
                    .color(Color32::from_gray(170)),
            );
        });
    }

    fn camera_input(&mut self, ui: &mut Ui, i: usize, viewport: Rect) {
        let response = ui.interact(
            viewport,
            ui.scope_id().with(("shadelab panel", i)),
            Sense::click_and_drag(),
        );
        let projector = Projector {
            clip_from_world: self.clip_from_world(i, viewport),
            rect: viewport,
        };
        if response.drag_started_by(egui::PointerButton::Primary)
            && let Some(pointer) = response.interact_pointer_pos()
        {
            let lights = overlays::light_positions(&projector, &self.settings.scene.lights);
            self.dragging_light = lights
                .iter()
                .position(|p| p.is_some_and(|p| p.distance(pointer) < 12.0));
        }
        let delta = response.drag_delta();
        let shift = ui.input(|i| i.modifiers.shift);
        let ctrl = ui.input(|i| i.modifiers.command);
        if ctrl && response.dragged_by(egui::PointerButton::Primary) {
            // Ctrl + drag draws the scanline probe, in panel coordinates shared by all panels.
            let pointer = response.interact_pointer_pos();
            if response.drag_started() || self.probe_drag_start.is_none() {
                self.probe_drag_start = pointer;
            }
            if let (Some(start), Some(end)) = (self.probe_drag_start, pointer) {
                let to_panel = |p: egui::Pos2| {
                    [
                        ((p.x - viewport.left()) / viewport.width().max(1.0)).clamp(0.0, 1.0),
                        ((p.y - viewport.top()) / viewport.height().max(1.0)).clamp(0.0, 1.0),
                    ]
                };
                if start.distance(end) > 3.0 {
                    self.settings.probe = Some(settings::Probe {
                        start: to_panel(start),
                        end: to_panel(end),
                    });
                }
            }
            if response.drag_stopped() {
                self.probe_drag_start = None;
            }
            return;
        }
        self.probe_drag_start = None;
        if response.dragged_by(egui::PointerButton::Primary) && !shift {
            if let Some(light) = self
                .dragging_light
                .and_then(|k| self.settings.scene.lights.get_mut(k))
            {
                let mut orbit = OrbitCamera::from_camera(&shading_core::camera::Camera {
                    eye: light.position,
                    target: self.settings.orbit.target,
                    ..Default::default()
                });
                orbit.orbit(delta.x * 0.01, -delta.y * 0.01);
                light.position = orbit.eye();
            } else {
                self.settings.orbit.orbit(-delta.x * 0.01, delta.y * 0.01);
            }
        }
        if response.dragged_by(egui::PointerButton::Secondary)
            || (response.dragged_by(egui::PointerButton::Primary) && shift)
        {
            let h = viewport.height().max(1.0);
            self.settings.orbit.pan(-delta.x / h, delta.y / h);
        }
        if response.drag_stopped() {
            self.dragging_light = None;
        }
        if response.double_clicked() {
            self.reset_camera();
        }
        if response.hovered()
            && !response.dragged()
            && ui.input(|i| i.modifiers.alt)
            && let Some(pointer) = response.hover_pos()
            && let Some(text) = self.inspector_text(i, pointer, viewport)
        {
            response.clone().on_hover_ui_at_pointer(|ui| {
                ui.label(egui::RichText::new(text).monospace());
            });
        }
        if response.hovered() {
            let scroll = ui.input(|i| i.smooth_scroll_delta.y);
            if scroll != 0.0 {
                self.settings.orbit.zoom((-scroll * 0.003).exp());
            }
        }
    }

    fn clip_from_world(&self, i: usize, viewport: Rect) -> shading_core::glam::Mat4 {
        let aspect = viewport.width() / viewport.height().max(1.0);
        self.panel_scene(i).camera.clip_from_world(aspect)
    }

    fn draw_panel(&mut self, ui: &mut Ui, i: usize, viewport: Rect) {
        let scene = self.panel_scene(i);
        let background = encode_rgb8(scene.image.background, scene.lighting.gamma);
        let painter = ui.painter_at(viewport);
        if i >= 3 || !self.uses_gpu() {
            // The window's clear colour is this background already; only panels drawn as
            // images (CPU panels, the fourth panel) might leave something to cover.
            painter.rect_filled(
                viewport,
                0.0,
                Color32::from_rgb(background[0], background[1], background[2]),
            );
        }
        let gpu_panel = i < 3 && self.uses_gpu();
        if gpu_panel {
            let aspect = viewport.width() / viewport.height().max(1.0);
            let lighting = scene.lighting();
            let uniforms = FrameUniforms::new(
                scene.camera.clip_from_world(aspect),
                scene.camera.eye,
                &scene.material,
                &lighting,
                scene.shading.renormalize,
                scene.lighting.gamma,
            );
            let key = PipelineKey {
                mode: scene.shading.mode,
                interpolation: scene.shading.interpolation,
                cull_back_faces: scene.shading.cull_back_faces,
            };
            let callback = PanelCallback {
                panel: i,
                key,
                uniforms,
                mesh: self.render_mesh.clone(),
                generation: self.generation,
            };
            painter.add(egui_wgpu::Callback::new_paint_callback(viewport, callback));
        } else {
            self.draw_cpu_panel(ui, &painter, i, viewport, &scene);
        }
        let projector = Projector {
            clip_from_world: self.clip_from_world(i, viewport),
            rect: viewport,
        };
        overlays::draw(
            &painter,
            &projector,
            &self.render_mesh,
            scene.camera.eye,
            &self.settings.overlays,
        );
        if let Some(probe) = self.settings.probe {
            let at = |p: [f32; 2]| {
                egui::pos2(
                    viewport.left() + p[0] * viewport.width(),
                    viewport.top() + p[1] * viewport.height(),
                )
            };
            let (a, b) = (at(probe.start), at(probe.end));
            painter.line_segment(
                [a, b],
                egui::Stroke::new(2.0, Color32::from_rgb(255, 230, 60)),
            );
            painter.circle_filled(a, 4.0, Color32::from_rgb(255, 230, 60));
            painter.circle_filled(b, 4.0, Color32::from_rgb(255, 230, 60));
        }
        if i < 3 {
            overlays::draw_lights(
                &painter,
                &projector,
                &self.settings.scene.lights,
                self.dragging_light,
            );
        }
    }

    fn draw_cpu_panel(
        &mut self,
        ui: &Ui,
        painter: &egui::Painter,
        i: usize,
        viewport: Rect,
        scene: &Scene,
    ) {
        let ppp = ui.ctx().pixels_per_point();
        let width = (viewport.width() * ppp).round().clamp(1.0, 8192.0) as u32;
        let height = (viewport.height() * ppp).round().clamp(1.0, 8192.0) as u32;
        let key = format!(
            "{:?}|{}|{width}x{height}|{:?}|{}",
            scene, self.generation, self.settings.fourth_panel, i
        );
        let stale = self.cpu_panels[i].as_ref().is_none_or(|p| p.key != key);
        if stale {
            let (image, caption) = self.cpu_panel_image(i, scene, width, height);
            self.cpu_renders += 1;
            let color_image = to_color_image(&image);
            match &mut self.cpu_panels[i] {
                Some(panel) => {
                    panel.texture.set(color_image, egui::TextureOptions::LINEAR);
                    panel.key = key;
                    panel.caption = caption;
                }
                None => {
                    let texture = ui.ctx().load_texture(
                        format!("panel {i}"),
                        color_image,
                        egui::TextureOptions::LINEAR,
                    );
                    self.cpu_panels[i] = Some(CpuPanel {
                        key,
                        texture,
                        caption,
                    });
                }
            }
        }
        if let Some(panel) = &self.cpu_panels[i] {
            let uv = Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0));
            painter.image(panel.texture.id(), viewport, uv, Color32::WHITE);
        }
    }

    /// The image of a CPU-drawn panel, and a caption (the RMSE for the error panel).
    fn cpu_panel_image(
        &self,
        i: usize,
        scene: &Scene,
        width: u32,
        height: u32,
    ) -> (Rgb8Image, String) {
        let encode = |fb: &Framebuffer, scene: &Scene| {
            fb.to_rgb8(scene.lighting.gamma, scene.image.background)
        };
        match (i, self.settings.fourth_panel) {
            (3, FourthPanel::Derivative(k)) => {
                let source = self.panel_scene(k.min(2));
                let fb = cpu_framebuffer(&source, &self.render_mesh, width, height);
                return teaching::derivative_image(&fb, source.lighting.gamma);
            }
            (3, FourthPanel::NormalError) => {
                return teaching::normal_error_image(
                    &self.render_mesh,
                    &scene.camera,
                    &scene.shading,
                    width,
                    height,
                );
            }
            (3, FourthPanel::Scanline { rotated }) => {
                return teaching::scanline_image(
                    &self.mesh,
                    &self.render_mesh,
                    scene,
                    rotated,
                    (width, height),
                );
            }
            _ => {}
        }
        if let (3, FourthPanel::Error(k)) = (i, self.settings.fourth_panel) {
            let test_scene = self.panel_scene(k.min(2));
            let test = cpu_framebuffer(&test_scene, &self.render_mesh, width, height);
            let reference = cpu_framebuffer(scene, &self.render_mesh, width, height);
            let (image, comparison) = heatmap::error_heatmap(
                &encode(&test, &test_scene),
                &coverage(&test),
                &encode(&reference, scene),
                &coverage(&reference),
            );
            let caption = format!(
                "RMSE {:.2}, max {}, {} px outline",
                comparison.interior.rmse, comparison.interior.max_err, comparison.coverage_mismatch
            );
            return (image, caption);
        }
        let fb = cpu_framebuffer(scene, &self.render_mesh, width, height);
        (encode(&fb, scene), String::new())
    }

    fn handle_actions(&mut self, ctx: &egui::Context, actions: Actions) {
        if let Some(lesson) = actions.lesson {
            self.open_lesson(lesson);
        }
        if actions.reset_defaults {
            self.settings = Settings::default();
            self.rebuild_mesh();
            self.status = Some("settings reset to defaults".into());
        }
        if actions.frame_mesh {
            self.frame_mesh();
        }
        if actions.open_obj
            && let Some(path) = rfd::FileDialog::new()
                .add_filter("Wavefront OBJ", &["obj", "OBJ"])
                .pick_file()
        {
            self.open_path(&path);
        }
        if actions.open_scene
            && let Some(path) = rfd::FileDialog::new()
                .add_filter("shadelab scene", &["toml"])
                .pick_file()
        {
            self.open_path(&path);
        }
        if actions.save_scene
            && let Some(path) = rfd::FileDialog::new()
                .add_filter("shadelab scene", &["toml"])
                .set_file_name("lesson.toml")
                .save_file()
        {
            // The dialog asked before replacing an existing file.
            let text = self.settings.current_scene().to_toml_string();
            self.status = Some(
                match crate::png_file::write_atomically(&path, text.as_bytes(), true) {
                    Ok(()) => format!("saved {}", path.display()),
                    Err(e) => format!("{e:#}"),
                },
            );
        }
        if actions.export_png {
            let path = export::fresh_export_path();
            self.status = Some(
                match self.export_comparison(&path, self.settings.export_scale) {
                    Ok(size) => format!("exported {} ({size})", path.display()),
                    Err(e) => format!("export failed: {e:#}"),
                },
            );
            ctx.request_repaint();
        }
    }

    /// The scripted screenshot: after N frames, ask egui for the frame, write it, exit.
    fn screenshot_step(&mut self, ctx: &egui::Context) {
        let Some(path) = self.args.screenshot.clone() else {
            if let Some(n) = self.args.exit_after_frames {
                if self.frame_count >= n {
                    ctx.send_viewport_cmd(egui::ViewportCommand::Close);
                }
                ctx.request_repaint();
            }
            return;
        };
        let n = self.args.exit_after_frames.unwrap_or(10).max(2);
        ctx.request_repaint();
        if self.frame_count >= n && !self.screenshot_requested {
            self.screenshot_requested = true;
            let slot = self.screenshot.clone();
            ctx.request_screenshot(move |image| {
                if let Ok(mut s) = slot.lock() {
                    *s = Some(image);
                }
            });
        }
        let taken = self.screenshot.lock().ok().and_then(|mut s| s.take());
        if let Some(image) = taken {
            let result = export::write_screenshot(
                &image,
                &path,
                self.args.force,
                &self.settings.current_scene(),
            );
            match result {
                Ok(()) => {
                    let ppp = ctx.pixels_per_point();
                    println!(
                        "screenshot {} {}x{} renderer: {}",
                        path.display(),
                        image.size[0],
                        image.size[1],
                        self.renderer_description()
                    );
                    for layout in &self.layouts {
                        let r = |rect: Rect| {
                            format!(
                                "{} {} {} {}",
                                (rect.left() * ppp).round(),
                                (rect.top() * ppp).round(),
                                (rect.width() * ppp).round(),
                                (rect.height() * ppp).round()
                            )
                        };
                        println!(
                            "panel {:?} label {} viewport {}",
                            layout.title,
                            r(layout.label_rect),
                            r(layout.viewport)
                        );
                    }
                }
                Err(e) => {
                    if let Ok(mut o) = self.outcome.lock() {
                        *o = Some(format!("{e:#}"));
                    }
                }
            }
            ctx.send_viewport_cmd(egui::ViewportCommand::Close);
        }
    }

    /// Where the light gizmos are, for tests.
    #[must_use]
    pub fn light_count(&self) -> usize {
        self.settings
            .scene
            .lights
            .iter()
            .filter(|l| l.kind == LightKind::Point)
            .count()
    }

    /// The lighting of panel `i` (per-panel model).
    #[must_use]
    pub fn panel_lighting(&self, i: usize) -> Lighting {
        self.panel_scene(i).lighting()
    }

    /// The Benchmark window's configurations measured so far, and whether it is running.
    #[must_use]
    pub fn benchmark_progress(&self) -> (usize, bool) {
        self.benchmark.progress()
    }

    /// The CPU-drawn panel images' cache keys, for tests that check a change reached them.
    #[must_use]
    pub fn cpu_panel_keys(&self) -> Vec<String> {
        self.cpu_panels
            .iter()
            .map(|p| p.as_ref().map(|p| p.key.clone()).unwrap_or_default())
            .collect()
    }

    /// Panel options as the renderers take them.
    #[must_use]
    pub fn panel_options(&self, i: usize) -> ShadingOptions {
        self.panel_scene(i).shading
    }
}
