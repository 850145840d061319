//! How the viewer was started: the command line's `shadelab view` options, or the
//! browser link's fragment.

use std::path::PathBuf;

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
    /// The software GPU (its name) that wgpu found at start (in the browser: the page's
    /// WebGL), for which the viewer chose OpenGL and the CPU rasterizer itself (`cpu` is
    /// then set too).
    pub software_gpu: Option<String>,
    /// Draw the panels on the GPU even when it is a software adapter (which otherwise
    /// leaves them to the CPU rasterizer): `--renderer gpu`, `#renderer=gpu`.
    pub gpu_panels: bool,
    /// Open this lesson of the Lessons menu (1-based).
    pub lesson: Option<usize>,
    /// Print frame-time statistics when the run ends.
    pub frame_stats: bool,
    /// Turn the camera by this much every frame (a scripted orbit drag).
    pub orbit_each_frame_deg: Option<f32>,
    /// Open this built-in example scene ([`crate::viewer::examples::EXAMPLES`]; the browser's links).
    pub example: Option<String>,
    /// Open the Shader lab on exercise N (its scene, target and starter).
    pub exercise: Option<usize>,
    /// Load these GLSL files (vertex, fragment) as "my shader", drawn in the fourth panel.
    pub shaders: Option<(PathBuf, PathBuf)>,
    /// A test hook (the crash report's test): panic in the frame after this many frames.
    pub panic_after_frames: Option<u64>,
    /// Export (Ctrl+S) into this folder without a dialog.
    pub export_dir: Option<PathBuf>,
    /// A test hook (the GPU fallback's test): a GPU error after this many frames.
    pub gpu_error_after_frames: Option<u64>,
    /// A test hook (the race's test, `render::race`): the CPU rasterizer's frames in the
    /// race at start take this many milliseconds longer.
    pub race_cpu_handicap_ms: Option<u64>,
    /// Drive the viewer with the soak run's scripted input (`tests/soak.sh`).
    pub soak: bool,
}

impl ViewArgs {
    /// Why the panels are drawn by the CPU rasterizer when `cpu` is set: the status line's
    /// words.
    #[must_use]
    pub fn cpu_reason(&self) -> String {
        if cfg!(target_arch = "wasm32") {
            match &self.software_gpu {
                Some(gpu) => format!(
                    "in the page, with WebGL for the window: faster than the page's software GPU, {gpu}; #renderer=gpu to use it"
                ),
                None => "in the page, with WebGL for the window".into(),
            }
        } else if let Some(gpu) = &self.software_gpu {
            format!(
                "the window on OpenGL: faster than wgpu on the software GPU, {gpu}; --renderer gpu to use wgpu"
            )
        } else {
            "chosen with --renderer cpu".into()
        }
    }
}
