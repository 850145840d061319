//! What the viewer remembers between runs (eframe persistence). Every struct is
//! `#[serde(default)]`, so a settings file written by an older version still loads.

use serde::{Deserialize, Serialize};
use shading_core::camera::Camera;
use shading_core::illumination::IlluminationModel;
use shading_core::scene::Scene;
use shading_core::shading::{Interpolation, NormalWeighting, ShadingMode};
use shading_gpu::glsl::twins::builtin_glsl;

use crate::lab::{LabSources, LabTarget};

/// A lesson's identity, as settings remember it (stable across reordering); the lessons
/// themselves are in `lessons.rs`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum LessonId {
    MachBands,
    LostHighlight,
    Silhouettes,
    Perspective,
    Orientation,
    SharedVertices,
    ErroneousMean,
    NormalWeightings,
    Mistakes,
    Terms,
}

/// One of the comparison panels (the three, or a fourth shaded one).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(default)]
pub struct PanelSettings {
    pub mode: ShadingMode,
    pub model: IlluminationModel,
    /// This panel's interpolation, or the scene's when `None`.
    pub interpolation: Option<Interpolation>,
    /// This panel's vertex normals, or the scene's when `None` (lesson 8 gives each panel
    /// its own weighting).
    pub normals: Option<NormalWeighting>,
    /// Show this panel's normal-error view (its normals' angle to the exact surface)
    /// instead of its shading.
    pub normal_error: bool,
    /// Draw this panel with the Shader lab's program (the last that compiled) instead of
    /// its mode's shaders; its mode stays what the CPU draws and what captions fall back to.
    pub custom: bool,
}

impl Default for PanelSettings {
    fn default() -> Self {
        Self {
            mode: ShadingMode::Phong,
            model: IlluminationModel::Phong,
            interpolation: None,
            normals: None,
            normal_error: false,
            custom: false,
        }
    }
}

/// The scanline probe: a segment in panel coordinates (0..1 across, 0..1 down), the same
/// in every panel.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Probe {
    pub start: [f32; 2],
    pub end: [f32; 2],
}

/// The optional fourth panel.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum FourthPanel {
    #[default]
    Hidden,
    /// The analytic surface, ray-cast.
    Reference,
    /// Per-pixel error of panel `n` (0..3) against the reference, signed (darker or
    /// brighter), on the A/B difference's diverging map and legend.
    Error(usize),
    /// The derivative of panel `n`'s intensity in false colour ("exaggerate" Mach bands).
    Derivative(usize),
    /// The angular error of the shading normals against the exact surface.
    NormalError,
    /// The lecture's scanline interpolation of the first polygon, optionally rotated.
    Scanline { rotated: bool },
    /// A/B: panel `a` minus panel `b` (0..3), signed, on a diverging map.
    Difference(usize, usize),
    /// A fourth shaded panel with its own settings (lesson 8: a fourth weighting).
    Panel(PanelSettings),
}

impl FourthPanel {
    /// Whether this view can be drawn for a mesh with `exact` surface: the reference and
    /// the error map need one, the normal error an analytic one (its normal anywhere).
    #[must_use]
    pub fn available(self, exact: ExactSurface) -> bool {
        match self {
            Self::Reference | Self::Error(_) => exact != ExactSurface::None,
            Self::NormalError => exact == ExactSurface::Analytic,
            Self::Panel(panel) => !panel.normal_error || exact == ExactSurface::Analytic,
            _ => true,
        }
    }
}

/// The exact surface a mesh approximates, as far as the reference views care.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum ExactSurface {
    #[default]
    None,
    /// The teapot's Bezier patches (drawn as a fine tessellation).
    Patches,
    /// A sphere or torus, ray-cast.
    Analytic,
}

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(default)]
pub struct Overlays {
    pub wireframe: bool,
    pub vertex_normals: bool,
    pub face_normals: bool,
    pub silhouette: bool,
    /// The exact outline of the analytic surface (spheres), drawn over the mesh.
    pub exact_outline: bool,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Settings {
    /// The scene on screen: mesh, camera, material, lights, shading options. The only copy
    /// of each: the camera and light controls edit it in place, and saving writes it.
    pub scene: Scene,
    /// The camera as the scene was opened (double-click returns to it).
    pub home_camera: Camera,
    pub panels: [PanelSettings; 3],
    pub fourth_panel: FourthPanel,
    pub overlays: Overlays,
    pub side_panel_open: bool,
    pub presentation: bool,
    pub ui_scale: f32,
    /// Export resolution, as a multiple of the panels' size on screen.
    pub export_scale: u32,
    /// Export with a transparent background (RGBA; the mesh and the labels opaque).
    pub export_transparent: bool,
    /// Export (Ctrl+S) asks where to save; off, it writes a fresh name into
    /// `export_folder` (or the current folder) without asking (the desktop's choice; the
    /// browser always downloads).
    pub export_asks_where: bool,
    /// The folder of the last export, where the next one's dialog opens.
    pub export_folder: Option<std::path::PathBuf>,
    pub probe: Option<Probe>,
    /// The lesson last opened from the Lessons menu (its explanation is shown).
    pub lesson: Option<LessonId>,
    /// How the panels are arranged (exports use the same arrangement).
    pub arrangement: Arrangement,
    /// The open lesson's step: 0 set up, 1 predict, 2 reveal, 3 fix.
    pub lesson_step: usize,
    /// Hide the lesson's answer (its fourth panel, probe and figure) until the reveal step.
    pub predict_first: bool,
    /// The difference panels' range: this many 8-bit codes at either end of the map.
    pub difference_range_codes: f32,
    /// What the A/B panel shows: the difference, a wipe, or one of the two (flicker).
    pub ab_show: AbShow,
    /// The wipe's split, 0 (all B) to 1 (all A) across the panel.
    pub ab_wipe: f32,
    /// The shader lab: the student's GLSL, target, exercise and solved exercises.
    pub shader_lab: LabSettings,
    /// Flicker: B is shown (else A); `X` toggles.
    pub ab_flicker_b: bool,
}

/// The views on keys: front, side, top (from the current distance to the target), and
/// the scene's own camera (the default three-quarter view).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StandardView {
    Front,
    Side,
    Top,
    Home,
}

impl StandardView {
    pub const ALL: [Self; 4] = [Self::Front, Self::Side, Self::Top, Self::Home];

    #[must_use]
    pub fn label(self) -> &'static str {
        match self {
            Self::Front => "front (1)",
            Self::Side => "side (3)",
            Self::Top => "top (7)",
            Self::Home => "scene's (0)",
        }
    }
}

/// What the A/B panel shows.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum AbShow {
    /// A minus B on the diverging map.
    #[default]
    Difference,
    /// A left of the split, B right of it.
    Wipe,
    /// A or B, toggled with `X`: the eye catches what changes.
    Flicker,
}

/// The difference panels' range unless set.
pub const DEFAULT_DIFFERENCE_RANGE_CODES: f32 = 16.0;

/// The lesson steps' names; the answer shows from [`REVEAL_STEP`], the fix is applied at
/// the last.
pub const STEP_NAMES: [&str; 4] = ["Set up", "Predict", "Reveal", "Fix"];
pub const REVEAL_STEP: usize = 2;

/// How the panels share the window.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum Arrangement {
    /// One row, or a grid of two rows where that makes each panel's shorter side (the one
    /// the mesh is fitted to) at least 10% longer.
    #[default]
    Auto,
    /// Side by side in one row.
    Row,
    /// Two rows.
    Grid,
}

impl Arrangement {
    pub const ALL: [Self; 3] = [Self::Auto, Self::Row, Self::Grid];

    #[must_use]
    pub fn label(self) -> &'static str {
        match self {
            Self::Auto => "auto",
            Self::Row => "one row",
            Self::Grid => "two rows",
        }
    }
}

impl Default for Settings {
    fn default() -> Self {
        let scene = default_scene();
        Self {
            home_camera: scene.camera,
            scene,
            panels: [
                PanelSettings {
                    mode: ShadingMode::Flat,
                    ..PanelSettings::default()
                },
                PanelSettings {
                    mode: ShadingMode::Gouraud,
                    ..PanelSettings::default()
                },
                PanelSettings {
                    mode: ShadingMode::Phong,
                    ..PanelSettings::default()
                },
            ],
            // The exact surface beside the three methods: the ground truth they approximate
            // (shown where the mesh has one), and it fills the 2x2 grid of the first screen.
            fourth_panel: FourthPanel::Reference,
            arrangement: Arrangement::Auto,
            lesson_step: 0,
            predict_first: false,
            difference_range_codes: DEFAULT_DIFFERENCE_RANGE_CODES,
            ab_show: AbShow::Difference,
            ab_wipe: 0.5,
            shader_lab: LabSettings::default(),
            ab_flicker_b: false,
            overlays: Overlays::default(),
            side_panel_open: true,
            presentation: false,
            ui_scale: 1.0,
            export_scale: 2,
            export_transparent: false,
            export_asks_where: true,
            export_folder: None,
            probe: None,
            lesson: None,
        }
    }
}

/// The scene opened on first start: `assets/scenes/default.toml`, built in.
#[must_use]
pub fn default_scene() -> Scene {
    const DEFAULT: &str = include_str!("../../assets/scenes/default.toml");
    Scene::from_toml_str(DEFAULT, std::path::Path::new("default.toml")).unwrap_or_default()
}

impl Settings {
    /// The settings of shaded panel `i`: the three, and the fourth when it is one.
    #[must_use]
    pub fn shaded_panel(&self, i: usize) -> Option<PanelSettings> {
        let panel = match (self.panels.get(i), self.fourth_panel) {
            (Some(panel), _) => *panel,
            (None, FourthPanel::Panel(panel)) if i == self.panels.len() => panel,
            _ => return None,
        };
        // "Predict first": a panel's normal-error view is the answer, shown at the reveal.
        Some(PanelSettings {
            normal_error: panel.normal_error && !self.answer_hidden(),
            ..panel
        })
    }

    /// Whether the open lesson's answer is hidden: "predict first", before the reveal step.
    #[must_use]
    pub fn answer_hidden(&self) -> bool {
        self.lesson.is_some() && self.predict_first && self.lesson_step < REVEAL_STEP
    }

    /// Settings for a scene just opened: its camera, its illumination model in every
    /// panel, and no lesson (a lesson sets itself again after this).
    pub fn adopt_scene(&mut self, mut scene: Scene) {
        // A scene saved with a shader lab program: the program goes to the lab (the scene
        // on screen carries none; saving adds it back while a panel draws it).
        if let Some(sources) = scene.shader_lab.take() {
            self.shader_lab.sources = sources;
            if !self.draws_lab() {
                self.show_lab_in_fourth_panel(self.shader_lab.target);
            }
        }
        self.home_camera = scene.camera;
        self.lesson = None;
        for panel in &mut self.panels {
            panel.model = scene.lighting.model;
        }
        self.scene = scene;
    }
}

/// What the Shader lab keeps with the settings: the student's text (so that it survives a
/// restart, and a reload in the browser), the target, the exercise and the ones solved.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct LabSettings {
    pub open: bool,
    pub sources: LabSources,
    pub target: LabTarget,
    /// The exercise being worked on (1-based), if any.
    pub exercise: Option<usize>,
    /// Exercises whose check passed.
    pub solved: Vec<usize>,
}

impl Default for LabSettings {
    /// The lab starts on the built-in Phong shaders in GLSL, which draw the Phong target
    /// exactly: a working program to read and change.
    fn default() -> Self {
        let phong = builtin_glsl(ShadingMode::Phong).expect("Phong has a GLSL twin");
        Self {
            open: false,
            sources: LabSources {
                vertex: phong.vertex.into(),
                fragment: phong.fragment.into(),
            },
            target: LabTarget::Phong,
            exercise: None,
            solved: Vec::new(),
        }
    }
}

impl Settings {
    /// Whether any panel draws the student's shader.
    #[must_use]
    pub fn draws_lab(&self) -> bool {
        (0..4).any(|i| self.shaded_panel(i).is_some_and(|p| p.custom))
    }

    /// Shows the student's shader as the fourth panel, beside the built-ins, in the
    /// target's mode (what draws there where custom shaders cannot run).
    pub fn show_lab_in_fourth_panel(&mut self, target: LabTarget) {
        let model = match target {
            LabTarget::BlinnPhong => IlluminationModel::BlinnPhong,
            LabTarget::Phong => IlluminationModel::Phong,
            LabTarget::Flat | LabTarget::Gouraud => self.scene.lighting.model,
        };
        self.fourth_panel = FourthPanel::Panel(PanelSettings {
            mode: target.mode(),
            model,
            custom: true,
            ..PanelSettings::default()
        });
    }
}

/// Why the settings were not saved, on the error line until a save succeeds again.
#[cfg(target_arch = "wasm32")]
pub const NOT_SAVED: &str = "Settings not saved: the browser's storage for this page is full. \
    They are kept while the page is open; Save scene... keeps the scene as a file, and \
    clearing this site's data in the browser's settings makes room.";
/// Why the settings were not saved, on the error line until a save succeeds again.
#[cfg(not(target_arch = "wasm32"))]
pub const NOT_SAVED: &str = "Settings not saved: the settings store did not keep them. \
    They are kept while the viewer is open; Save scene... keeps the scene as a file.";

/// Saves `settings` in `storage` under eframe's key for the app, as `eframe::set_value`
/// does, and reads them back: whether the store kept them. The browser's local storage
/// refuses a write when the page's share of it is full, and eframe only logs that; the
/// settings would then be lost at the next visit.
pub fn store(storage: &mut dyn eframe::Storage, settings: &Settings) -> bool {
    let Ok(text) = ron::ser::to_string(settings) else {
        return false;
    };
    storage.set_string(eframe::APP_KEY, text.clone());
    storage.get_string(eframe::APP_KEY).as_deref() == Some(text.as_str())
}

#[cfg(test)]
mod tests {
    use std::collections::HashMap;

    use super::*;

    /// A store with room for `capacity` bytes in all, refusing a write that does not fit
    /// (the browser's local storage, full).
    struct SmallStore {
        capacity: usize,
        items: HashMap<String, String>,
    }

    impl eframe::Storage for SmallStore {
        fn get_string(&self, key: &str) -> Option<String> {
            self.items.get(key).cloned()
        }

        fn set_string(&mut self, key: &str, value: String) {
            let others: usize = self
                .items
                .iter()
                .filter(|(k, _)| k.as_str() != key)
                .map(|(k, v)| k.len() + v.len())
                .sum();
            if others + key.len() + value.len() <= self.capacity {
                self.items.insert(key.to_string(), value);
            }
        }

        fn remove_string(&mut self, key: &str) {
            self.items.remove(key);
        }

        fn flush(&mut self) {}
    }

    #[test]
    fn store_says_whether_the_settings_were_kept_and_they_load_back() {
        let mut settings = Settings::default();
        let mut roomy = SmallStore {
            capacity: usize::MAX,
            items: HashMap::new(),
        };
        assert!(store(&mut roomy, &settings));
        assert_eq!(
            eframe::get_value::<Settings>(&roomy, eframe::APP_KEY),
            Some(settings.clone())
        );

        // Full: the earlier settings stay in the store, and the new ones are reported lost.
        let used = roomy.items[eframe::APP_KEY].len() + eframe::APP_KEY.len();
        roomy.capacity = used;
        settings.export_folder = Some("/home/teacher/slides".into());
        assert!(!store(&mut roomy, &settings));
        assert_eq!(
            eframe::get_value::<Settings>(&roomy, eframe::APP_KEY),
            Some(Settings::default())
        );

        // Room again: saved.
        roomy.capacity = usize::MAX;
        assert!(store(&mut roomy, &settings));
        assert_eq!(
            eframe::get_value::<Settings>(&roomy, eframe::APP_KEY),
            Some(settings)
        );
    }
}
