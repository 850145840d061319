//! What draws the panels: the GPU through egui paint callbacks ([`gpu`]: the three shaded
//! panels, the reference and the normal-error view), or images shown as textures
//! ([`texture`], with [`image`]: everything where there is no GPU, drawn by the CPU
//! rasterizer; the derivative and error views, drawn by shading-gpu's compute passes where
//! the GPU has them and is not a software adapter; the scanline view, on the CPU).
//! On a software adapter the faster of the two draws the shaded panels, measured at start
//! ([`race`]). A lost GPU device, or any GPU error egui's frame did not catch, switches the
//! panels to the CPU for the rest of the run, and the status line says why.

pub mod gpu;
pub mod image;
pub mod race;
pub mod texture;

use std::sync::{Arc, Mutex};

use eframe::egui_wgpu;
use shading_core::render::PreparedMesh;
use shading_gpu::{AdapterDescription, GpuContext};

use self::gpu::ViewerGpu;
use self::image::{PanelKey, panel_image};
use self::race::{RaceState, race, wall_clock_ms};
use super::args::ViewArgs;
use super::panel_meshes::PanelMeshes;
use crate::backend::Backend;

enum Kind {
    Gpu {
        adapter: AdapterDescription,
        render_state: egui_wgpu::RenderState,
        /// The offscreen renderer on the same device, for exports.
        export: Option<Box<Backend>>,
    },
    Cpu {
        reason: String,
    },
}

/// The panels' renderer, chosen at start.
pub struct PanelRenderer {
    kind: Kind,
    /// The current mesh's triangle count ([`PanelRenderer::set_triangles`]).
    triangles: usize,
    /// Set by wgpu when the device is lost or an error escapes: why.
    gpu_failure: Arc<Mutex<Option<String>>>,
    /// The CPU exports' backend.
    cpu_backend: Backend,
    /// `--renderer gpu`: the panels stay on a software adapter too.
    gpu_panels: bool,
    /// The software GPU without a window, where the window is on OpenGL because of it.
    offscreen: OffscreenGpu,
    /// On a software adapter, with `--renderer` left to the viewer: which draws the
    /// shaded panels faster.
    race: RaceState,
    /// The software GPU beside the OpenGL window (`ViewArgs::software_gpu`), by name.
    software_gpu: Option<String>,
    /// `ViewArgs::race_cpu_handicap_ms`, a test hook.
    race_cpu_handicap: std::time::Duration,
}

/// With the window on OpenGL over a software GPU (`ViewArgs::software_gpu`), that GPU
/// without a window ([`GpuContext::new_headless_beside_gl`]), made on first use: it draws
/// what the CPU rasterizer cannot (a student's GLSL) and the exports, as the wgpu window's
/// device did.
enum OffscreenGpu {
    /// No such GPU: the window is not on OpenGL because of one.
    Absent,
    /// Not made yet.
    Pending,
    Ready(Box<Backend>),
    /// It would not start (the panels and exports stay on the CPU).
    Failed,
}

impl PanelRenderer {
    /// The GPU of eframe's wgpu state where there is one; else the CPU, and why: the
    /// reason `args` give where the CPU was chosen, else that no adapter was usable.
    #[must_use]
    pub fn new(render_state: Option<&egui_wgpu::RenderState>, args: &ViewArgs) -> Self {
        let cpu_reason = args.cpu.then(|| args.cpu_reason());
        let gpu_failure = Arc::new(Mutex::new(None::<String>));
        let kind = match render_state {
            Some(rs) => {
                let report = |slot: &Arc<Mutex<Option<String>>>, why: String| {
                    // wgpu's messages run over several lines; the status line has one.
                    let why = why.split_whitespace().collect::<Vec<_>>().join(" ");
                    eprintln!("shadelab: {why}; the panels fall back to the CPU rasterizer");
                    if let Ok(mut s) = slot.lock() {
                        s.get_or_insert(why);
                    }
                };
                let slot = gpu_failure.clone();
                rs.device.set_device_lost_callback(move |_reason, message| {
                    report(&slot, format!("the GPU device was lost ({message})"));
                });
                let slot = gpu_failure.clone();
                rs.device.on_uncaptured_error(Arc::new(move |error| {
                    report(&slot, format!("GPU error: {error}"));
                }));
                rs.renderer
                    .write()
                    .callback_resources
                    .insert(ViewerGpu::new(rs));
                Kind::Gpu {
                    adapter: AdapterDescription::from_info(&rs.adapter.get_info()),
                    render_state: rs.clone(),
                    export: None,
                }
            }
            None => Kind::Cpu {
                reason: cpu_reason.unwrap_or_else(|| "no usable wgpu adapter".into()),
            },
        };
        let offscreen = if args.software_gpu.is_some() && render_state.is_none() {
            OffscreenGpu::Pending
        } else {
            OffscreenGpu::Absent
        };
        // A software adapter the window is on, or the one beside the OpenGL window; not
        // where `--renderer` chose, nor in the browser (whose read-backs cannot be waited
        // for).
        let software_window = matches!(&kind, Kind::Gpu { adapter, .. } if adapter.is_software);
        let race = if !cfg!(target_arch = "wasm32")
            && !args.gpu_panels
            && (software_window || matches!(offscreen, OffscreenGpu::Pending))
        {
            RaceState::Pending
        } else {
            RaceState::NotRun
        };
        Self {
            kind,
            triangles: 0,
            gpu_failure,
            cpu_backend: Backend::cpu().sharing_visibility(),
            gpu_panels: args.gpu_panels,
            offscreen,
            race,
            software_gpu: args.software_gpu.clone(),
            race_cpu_handicap: std::time::Duration::from_millis(
                args.race_cpu_handicap_ms.unwrap_or(0),
            ),
        }
    }

    /// Whether the race between the CPU rasterizer and the software adapter is still to
    /// run ([`PanelRenderer::run_race`]).
    #[must_use]
    pub fn race_pending(&self) -> bool {
        self.race == RaceState::Pending
    }

    /// Runs the race on `keys`, the shaded panels one frame drew (see [`race`]), and
    /// returns whether the adapter won, so that the panels drawn by the CPU must be drawn
    /// again. It says the outcome on stderr too.
    pub fn run_race(
        &mut self,
        keys: &[PanelKey],
        meshes: &PanelMeshes,
        prepared: &PreparedMesh,
        generation: u64,
    ) -> bool {
        let mut cpu = Backend::cpu().sharing_visibility();
        let handicap = self.race_cpu_handicap;
        let outcome = {
            let gpu = self.export_backend(prepared, generation);
            if gpu.is_gpu() {
                let mut frame = |on_gpu: bool| -> anyhow::Result<()> {
                    // Every frame pays for its coverage pass, as an orbiting one does.
                    cpu.share_visibility(true);
                    if !on_gpu && !handicap.is_zero() {
                        std::thread::sleep(handicap);
                    }
                    let backend = if on_gpu { &mut *gpu } else { &mut cpu };
                    for key in keys {
                        panel_image(key, meshes, backend)?;
                    }
                    Ok(())
                };
                race(&mut frame, wall_clock_ms())
            } else {
                Err(anyhow::anyhow!("the software GPU would not start"))
            }
        };
        let name = self.adapter_name();
        self.race = match outcome {
            Ok(result) => {
                let drawn = if result.gpu_wins() {
                    name.as_str()
                } else {
                    "the CPU rasterizer"
                };
                eprintln!("shadelab: the panels on {drawn}: {}", result.summary(&name));
                RaceState::Done(result)
            }
            Err(e) => {
                eprintln!(
                    "shadelab: {name} could not draw the panels ({e:#}); the CPU rasterizer does"
                );
                RaceState::Failed(format!("{e:#}"))
            }
        };
        self.race.gpu_won()
    }

    /// The software GPU that won the race failed drawing a panel (`why`): the CPU
    /// rasterizer draws them from now on.
    pub fn race_lost(&mut self, why: &str) {
        eprintln!("shadelab: {why}; the panels fall back to the CPU rasterizer");
        self.race = RaceState::Failed(why.to_string());
    }

    /// The software adapter's short name (before its driver's details in brackets).
    fn adapter_name(&self) -> String {
        let full = match &self.kind {
            Kind::Gpu { adapter, .. } => adapter.name.clone(),
            Kind::Cpu { .. } => self
                .software_gpu
                .clone()
                .unwrap_or_else(|| "the software GPU".into()),
        };
        full.split(" (").next().unwrap_or(&full).to_string()
    }

    /// Whether the texture panels draw the shaded views on the software GPU without a
    /// window: it won the race beside the OpenGL window.
    #[must_use]
    pub fn shades_textures_on_gpu(&self) -> bool {
        self.race.gpu_won() && matches!(self.offscreen, OffscreenGpu::Ready(_))
    }

    /// Whether the three shaded panels are drawn by the GPU.
    #[must_use]
    pub fn uses_gpu(&self) -> bool {
        matches!(self.kind, Kind::Gpu { .. })
    }

    /// Tells the renderer how big the current mesh is.
    pub fn set_triangles(&mut self, triangles: usize) {
        self.triangles = triangles;
    }

    /// Whether a student's GLSL can be drawn: on the window's GPU, or on the software GPU
    /// without a window where the window is on OpenGL.
    #[must_use]
    pub fn runs_glsl(&self) -> bool {
        self.uses_gpu()
            || matches!(
                self.offscreen,
                OffscreenGpu::Pending | OffscreenGpu::Ready(_)
            )
    }

    /// The backend for a panel image that draws a student's GLSL: the export backend
    /// where that is a GPU ([`PanelRenderer::runs_glsl`]), else `None`.
    pub fn glsl_backend(
        &mut self,
        prepared: &PreparedMesh,
        generation: u64,
    ) -> Option<&mut Backend> {
        self.runs_glsl()
            .then(|| self.export_backend(prepared, generation))
            .filter(|b| b.is_gpu())
    }

    /// Whether the shaded panels (and the reference and normal-error views) are drawn by
    /// the GPU: it is there and working, and not a software adapter (unless
    /// `--renderer gpu`, or the adapter won the race at start, [`race`]). On a software
    /// adapter the CPU rasterizer draws them unless the race says otherwise: lavapipe's
    /// draws of the panels grow the process's memory by megabytes a second while they are
    /// redrawn (see docs/performance.md, "Hours of use"), and on the machines measured it
    /// is also the faster: for big meshes by one visibility pass for the three panels,
    /// where lavapipe runs the vertex stage and setup once per panel, and for small ones
    /// with the window on OpenGL (`viewer::window_on_gl`; the wgpu window only where
    /// OpenGL does not start).
    #[must_use]
    pub fn shades_on_gpu(&self) -> bool {
        self.uses_gpu() && !self.software_panels_on_cpu()
    }

    /// Natively only: in the browser a software WebGL starts the page on WebGL with the
    /// CPU panels already (`viewer::web`), so a software GPU here was asked for
    /// (`#renderer=gpu`) or is what started; and wgpu's window there with the CPU panels
    /// is no faster than with the GPU's (docs/performance.md, "In the browser").
    fn software_panels_on_cpu(&self) -> bool {
        !cfg!(target_arch = "wasm32")
            && self.is_software()
            && !self.gpu_panels
            && !self.race.gpu_won()
    }

    /// The status line's words: what renders, and why.
    #[must_use]
    pub fn description(&self) -> String {
        let name = self.adapter_name();
        let on_adapter = self.shades_on_gpu() || self.shades_textures_on_gpu();
        let race = match &self.race {
            RaceState::NotRun => None,
            RaceState::Pending => Some(format!(
                "measuring it against {name}; --renderer gpu to use {name}"
            )),
            RaceState::Done(result) if result.gpu_wins() => Some(format!(
                "{}; --renderer cpu for the CPU rasterizer",
                result.summary(&name)
            )),
            RaceState::Done(result) => Some(format!(
                "{}; --renderer gpu to use {name}",
                result.summary(&name)
            )),
            RaceState::Failed(why) => Some(format!("{name} could not draw them: {why}")),
        };
        match (&self.kind, race) {
            (Kind::Gpu { adapter, .. }, Some(race)) if on_adapter => {
                format!("GPU: {adapter} ({race})")
            }
            // Beside the OpenGL window, without a window of its own.
            (Kind::Cpu { .. }, Some(race)) if on_adapter => {
                format!("{name} for the panels ({race})")
            }
            (_, Some(race)) => format!("CPU rasterizer for the panels ({race})"),
            (Kind::Gpu { adapter, .. }, None) => format!("GPU: {adapter}"),
            (Kind::Cpu { reason }, None) => format!("CPU rasterizer ({reason})"),
        }
    }

    /// Whether the pixels come from software (lavapipe, or the CPU rasterizer).
    #[must_use]
    pub fn is_software(&self) -> bool {
        match &self.kind {
            Kind::Gpu { adapter, .. } => adapter.is_software,
            Kind::Cpu { .. } => true,
        }
    }

    /// Lets wgpu free what finished frames used: neither eframe nor egui-wgpu polls the
    /// device, and without a poll the staging memory of every frame's uploads stays
    /// allocated (on lavapipe, megabytes a second while the panels redraw). Does not wait.
    pub fn maintain(&self) {
        #[cfg(not(target_arch = "wasm32"))]
        if let Kind::Gpu { render_state, .. } = &self.kind {
            let _ = render_state
                .device
                .poll(eframe::egui_wgpu::wgpu::PollType::wait_indefinitely());
        }
    }

    /// A test hook: makes a GPU error no error scope catches (a buffer both mapped for
    /// reading and for writing, which wgpu's validation refuses), as a failing driver
    /// would, so that the fallback to the CPU runs on a real device.
    pub fn inject_gpu_error(&self) {
        if let Kind::Gpu { render_state, .. } = &self.kind {
            use eframe::egui_wgpu::wgpu;
            let _invalid = render_state.device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("shadelab's test hook: an invalid buffer"),
                size: 4,
                usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::MAP_WRITE,
                mapped_at_creation: false,
            });
        }
    }

    /// Switches to the CPU if the device was lost or failed; returns why, once.
    pub fn check_gpu_failure(&mut self) -> Option<String> {
        if !self.uses_gpu() {
            return None;
        }
        let why = self.gpu_failure.lock().ok()?.clone()?;
        // The renderer's words stay short; the status line gets the whole message.
        let reason = if why.starts_with("the GPU device was lost") {
            "the GPU device was lost"
        } else {
            "after a GPU error"
        };
        self.kind = Kind::Cpu {
            reason: reason.into(),
        };
        // What was measured against the adapter is moot now.
        self.race = RaceState::NotRun;
        Some(why)
    }

    /// The backend exports render with, its mesh set to `prepared`: an offscreen renderer
    /// on the viewer's own GPU device (or on the software GPU, without a window, where the
    /// window is on OpenGL because of it), or the CPU rasterizer.
    pub fn export_backend(&mut self, prepared: &PreparedMesh, generation: u64) -> &mut Backend {
        // In the browser a GPU read-back cannot be waited for: exports and the teaching
        // views take the CPU rasterizer there.
        if cfg!(target_arch = "wasm32") {
            return &mut self.cpu_backend;
        }
        match &mut self.kind {
            Kind::Gpu {
                adapter,
                render_state,
                export,
            } => {
                let backend = &mut **export.get_or_insert_with(|| {
                    let context = GpuContext {
                        device: render_state.device.clone(),
                        queue: render_state.queue.clone(),
                        adapter: adapter.clone(),
                    };
                    Box::new(Backend::with_context(context).sharing_visibility())
                });
                backend.use_mesh(prepared, generation);
                backend
            }
            Kind::Cpu { .. } => {
                if matches!(self.offscreen, OffscreenGpu::Pending) {
                    self.offscreen = match GpuContext::new_headless_beside_gl() {
                        Ok(context) => OffscreenGpu::Ready(Box::new(
                            Backend::with_context(context).sharing_visibility(),
                        )),
                        Err(e) => {
                            eprintln!(
                                "shadelab: the software GPU would not start without a window ({e}); custom shaders and exports stay on the CPU"
                            );
                            OffscreenGpu::Failed
                        }
                    };
                }
                match &mut self.offscreen {
                    OffscreenGpu::Ready(backend) => {
                        backend.use_mesh(prepared, generation);
                        backend
                    }
                    _ => &mut self.cpu_backend,
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::race::RaceResult;
    use super::*;

    /// The renderer beside an OpenGL window on a software GPU, as `viewer::window_on_gl`
    /// starts it (no wgpu window; the software GPU made on first use).
    fn beside_gl() -> PanelRenderer {
        let args = ViewArgs {
            cpu: true,
            software_gpu: Some("llvmpipe".into()),
            ..ViewArgs::default()
        };
        PanelRenderer::new(None, &args)
    }

    /// The status line in each state of the race beside the OpenGL window: pending, won
    /// by the CPU rasterizer, and lost by the software GPU; and no race where `--renderer`
    /// chose or there is no software GPU.
    #[test]
    fn the_status_line_says_where_the_race_stands() {
        let mut renderer = beside_gl();
        assert!(renderer.race_pending());
        assert_eq!(
            renderer.description(),
            "CPU rasterizer for the panels (measuring it against llvmpipe; --renderer gpu to use llvmpipe)"
        );
        renderer.race = RaceState::Done(RaceResult {
            cpu_ms: 7.1,
            gpu_ms: 17.0,
        });
        assert!(!renderer.race_pending());
        assert!(!renderer.shades_textures_on_gpu());
        assert_eq!(
            renderer.description(),
            "CPU rasterizer for the panels (7.1 ms a frame against llvmpipe's 17 ms, measured at start; --renderer gpu to use llvmpipe)"
        );
        renderer.race_lost("device lost");
        assert!(!renderer.shades_textures_on_gpu());
        assert_eq!(
            renderer.description(),
            "CPU rasterizer for the panels (llvmpipe could not draw them: device lost)"
        );
        // A software GPU that won but is not there to draw (it would not start) draws
        // nothing, and the line does not claim it does.
        renderer.race = RaceState::Done(RaceResult {
            cpu_ms: 17.0,
            gpu_ms: 7.1,
        });
        renderer.offscreen = OffscreenGpu::Failed;
        assert!(!renderer.shades_textures_on_gpu());
        assert!(
            renderer
                .description()
                .starts_with("CPU rasterizer for the panels (")
        );
        for args in [
            ViewArgs {
                cpu: true,
                ..ViewArgs::default()
            },
            ViewArgs::default(),
        ] {
            let renderer = PanelRenderer::new(None, &args);
            assert!(!renderer.race_pending(), "{args:?}");
            assert!(
                renderer.description().starts_with("CPU rasterizer ("),
                "{args:?}"
            );
        }
    }
}
