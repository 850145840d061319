//! The viewer's document: the settings (with the one scene on screen), the mesh prepared
//! from them, its warnings as typed values, and the last error or status line. Nothing
//! here knows about egui: it is unit-tested without a window.

use std::path::Path;
use std::sync::Arc;

use shading_core::mesh::RenderMesh;
use shading_core::reference::PatchReference;
use shading_core::render::{PreparedMesh, build_render_mesh_for};
use shading_core::scene::{MeshKind, MeshSpec, Scene};
use shading_core::warning::MeshWarning;

mod open;

pub use open::{ShaderStage, shader_stage};

use super::lessons::{self, LessonId};
use super::panel_meshes::PanelMeshes;
use super::settings::{self, Settings};

/// Settings and what is built from them.
pub struct ViewerState {
    pub settings: Settings,
    /// The mesh of `settings.scene`, built in render space (see `Scene::in_render_space`),
    /// with its shading normals. Shared with the GPU paint callbacks.
    pub prepared: Arc<PreparedMesh>,
    /// Counts the rebuilds of `prepared`: caches and GPU uploads compare it.
    pub generation: u64,
    /// `prepared` and its variants for panels with their own normals.
    pub meshes: PanelMeshes,
    /// What loading the mesh reported (kept while only the normals are rebuilt).
    load_warnings: Vec<MeshWarning>,
    /// The `[mesh]` that `prepared` was built from.
    built_spec: MeshSpec,
    /// The last failure (an unreadable file, an invalid scene), shown until the next success.
    pub error: Option<String>,
    /// The last thing done ("opened ..."), for the status line.
    pub status: Option<String>,
    /// An OBJ opened from bytes (in the browser), by the name `[mesh] path` gives it.
    memory_obj: Option<(std::path::PathBuf, Arc<[u8]>)>,
    /// The Shader lab's last program that compiled: what custom panels draw.
    pub lab_program: Option<crate::lab::LabProgramRef>,
    /// The Shader lab's last verdict, and its target: the custom panels' caption line.
    pub lab_verdict: Option<(crate::lab::LabTarget, shading_core::verdict::Verdict)>,
}

/// What the browser says on a visit after an OBJ was dropped: the page keeps the
/// settings, not the file.
#[must_use]
pub fn dropped_file_not_kept(name: &Path) -> String {
    format!(
        "{}: the browser does not keep a dropped file between visits; drop it again (the default mesh is shown)",
        name.display()
    )
}

impl ViewerState {
    /// The state for `settings`; if their mesh no longer builds (a moved OBJ), the default
    /// scene's mesh instead, and the error says why.
    #[must_use]
    pub fn new(mut settings: Settings) -> Self {
        if settings
            .scene
            .validate(Path::new("saved settings"))
            .is_err()
        {
            settings = Settings::default();
        }
        let prepared = Arc::new(PreparedMesh {
            mesh: Default::default(),
            render_mesh: RenderMesh::default(),
            warnings: Vec::new(),
            patch_reference: Default::default(),
        });
        let mut state = Self {
            built_spec: settings.scene.mesh.clone(),
            meshes: PanelMeshes::new(prepared.clone(), 0, settings.scene.mesh.clone()),
            settings,
            prepared,
            generation: 0,
            load_warnings: Vec::new(),
            error: None,
            status: None,
            memory_obj: None,
            lab_program: None,
            lab_verdict: None,
        };
        if !state.rebuild_mesh() {
            // In the browser an OBJ comes only from a drop or the picker, and its bytes are
            // not kept between visits: say so, rather than "cannot read".
            let dropped = state.settings.scene.mesh.path.as_deref().filter(|_| {
                cfg!(target_arch = "wasm32") && state.settings.scene.mesh.kind == MeshKind::Obj
            });
            let error = match dropped {
                Some(name) => Some(dropped_file_not_kept(name)),
                None => state.error.clone(),
            };
            state.settings.scene.mesh = settings::default_scene().mesh;
            state.rebuild_mesh();
            state.error = error;
        }
        state
    }

    #[must_use]
    pub fn render_mesh(&self) -> &RenderMesh {
        &self.prepared.render_mesh
    }

    /// Whether the last save kept the settings: if not, the error line says so (until a
    /// save succeeds again, which the status line then says).
    pub fn settings_saved(&mut self, kept: bool) {
        let said = self.error.as_deref() == Some(settings::NOT_SAVED);
        if !kept && !said {
            self.error = Some(settings::NOT_SAVED.to_string());
        } else if kept && said {
            self.error = None;
            self.status = Some("settings saved".into());
        }
    }

    /// Everything the mesh and its normals reported, typed.
    #[must_use]
    pub fn warnings(&self) -> &[MeshWarning] {
        &self.prepared.warnings
    }

    /// The exact surface the mesh approximates, which decides the reference views.
    #[must_use]
    pub fn exact_surface(&self) -> settings::ExactSurface {
        if self.prepared.render_mesh.analytic.is_some() {
            settings::ExactSurface::Analytic
        } else if self.prepared.has_reference() {
            settings::ExactSurface::Patches
        } else {
            settings::ExactSurface::None
        }
    }

    /// The scene "Save scene" writes: exactly the one on screen.
    #[must_use]
    pub fn scene_to_save(&self) -> Scene {
        let mut scene = self.settings.scene.clone();
        // A panel drawn by the student's shader: its sources are part of what is on screen.
        let custom = (0..4).any(|i| self.settings.shaded_panel(i).is_some_and(|p| p.custom));
        if custom {
            scene.shader_lab = Some(self.settings.shader_lab.sources.clone());
        }
        scene
    }

    /// Opens a lesson of the Lessons menu; on failure nothing changes but the error.
    pub fn open_lesson(&mut self, id: LessonId) {
        let previous = self.settings.clone();
        match lessons::apply(&mut self.settings, id) {
            Ok(()) if self.rebuild_mesh() => {
                self.status = Some(format!("lesson: {}", lessons::lesson(id).heading()));
            }
            Ok(()) => self.settings = previous,
            Err(e) => self.error = Some(e.to_string()),
        }
    }

    /// The open lesson's next (`forward`) or previous step. Stepping onto the last step
    /// applies the lesson's fix; stepping back from it sets the lesson up again.
    pub fn step_lesson(&mut self, forward: bool) {
        let Some(id) = self.settings.lesson else {
            return;
        };
        let step = self.settings.lesson_step;
        let last = super::settings::STEP_NAMES.len() - 1;
        if forward && step < last {
            let before = self.settings.clone();
            if step + 1 == last {
                (lessons::lesson(id).fix)(&mut self.settings);
                self.settings.lesson = Some(id);
            }
            self.settings.lesson_step = step + 1;
            self.sync(&before);
        } else if !forward && step > 0 {
            if step == last {
                self.open_lesson(id);
            }
            self.settings.lesson_step = step - 1;
        }
    }

    /// The camera of a standard view: front, side and top keep the distance to the target;
    /// "home" is the scene's own camera.
    pub fn standard_view(&mut self, view: super::settings::StandardView) {
        use super::settings::StandardView;
        use shading_core::glam::Vec3;
        let camera = &mut self.settings.scene.camera;
        let distance = camera.eye.distance(camera.target);
        let direction = match view {
            StandardView::Home => {
                *camera = self.settings.home_camera;
                return;
            }
            StandardView::Front => Vec3::Z,
            StandardView::Side => Vec3::X,
            // A hair off the vertical, so that "up" stays defined.
            StandardView::Top => Vec3::new(0.0, 1.0, 1e-3).normalize(),
        };
        camera.eye = camera.target + direction * distance;
        camera.up = Vec3::Y;
    }

    /// Jumps to the scene's view `name`.
    pub fn go_to_view(&mut self, name: &str) {
        match self.settings.scene.with_view(name) {
            Ok(scene) => self.settings.scene.camera = scene.camera,
            Err(e) => self.error = Some(e.to_string()),
        }
    }

    /// Stores the current camera as a new view of the scene ("view 1", "view 2", ...) and
    /// returns its name; saving the scene writes it.
    pub fn store_view(&mut self, name: Option<&str>) -> String {
        let scene = &mut self.settings.scene;
        let taken = |n: &str| scene.views.iter().any(|v| v.name == n);
        let name = match name.map(str::trim).filter(|n| !n.is_empty() && !taken(n)) {
            Some(n) => n.to_string(),
            None => (1..)
                .map(|k| format!("view {k}"))
                .find(|n| !taken(n))
                .unwrap_or_default(),
        };
        scene.views.push(shading_core::scene::NamedView::of_camera(
            &name,
            &scene.camera,
        ));
        self.status = Some(format!("stored the camera as view \"{name}\""));
        name
    }

    /// Adds a view pasted as TOML (a `[[views]]` entry) and jumps to it.
    pub fn paste_view(&mut self, text: &str) {
        match shading_core::scene::NamedView::from_toml_str(text) {
            Ok(view) => {
                let name = view.name.clone();
                let before = self.settings.clone();
                self.settings.scene.views.retain(|v| v.name != name);
                self.settings.scene.views.push(view);
                self.go_to_view(&name);
                if let Err(e) = self
                    .settings
                    .scene
                    .validate(std::path::Path::new("pasted view"))
                {
                    self.settings = before;
                    self.error = Some(format!("{e} (the view was not added)"));
                }
            }
            Err(e) => self.error = Some(format!("pasted view: {e}")),
        }
    }

    /// Back to the defaults (the UI options too).
    pub fn reset_defaults(&mut self) {
        self.settings = Settings::default();
        self.rebuild_mesh();
        self.status = Some("settings reset to defaults".into());
    }

    /// Aims the camera at the mesh's bounding sphere.
    pub fn frame_mesh(&mut self) {
        let (center_in_render, radius) = self.prepared.render_mesh.bounding_sphere();
        let scene = &mut self.settings.scene;
        let center = scene.point_in_world(center_in_render);
        let mut orbit = shading_core::camera::OrbitCamera::from_camera(&scene.camera);
        orbit.frame(center, radius);
        scene.camera = shading_core::camera::Camera {
            up: scene.camera.up,
            ..orbit.to_camera()
        };
    }

    /// Back to the camera the scene was opened with.
    pub fn reset_camera(&mut self) {
        self.settings.scene.camera = self.settings.home_camera;
    }

    /// After the UI edited the settings: an invalid scene is undone, and the mesh or only
    /// its normals are rebuilt if their settings changed.
    pub fn sync(&mut self, before: &Settings) {
        if before.scene != self.settings.scene
            && let Err(e) = self.settings.scene.validate(Path::new("scene"))
        {
            self.settings.scene = before.scene.clone();
            self.error = Some(format!("{e} (the change was undone)"));
        }
        if self.settings.scene.mesh == self.built_spec {
            return;
        }
        let (now, built) = (&self.settings.scene.mesh, &self.built_spec);
        let only_normals = MeshSpec {
            normals: built.normals,
            crease_angle_deg: built.crease_angle_deg,
            scale: built.scale,
            normal_matrix: built.normal_matrix,
            ..now.clone()
        } == *built;
        if only_normals {
            self.rebuild_normals();
        } else {
            self.rebuild_mesh();
        }
    }

    /// Builds the mesh and its normals from the settings. On failure keeps the previous
    /// mesh, restores its spec and records the error; returns whether it worked.
    fn rebuild_mesh(&mut self) -> bool {
        let scene = &self.settings.scene;
        let spec = scene.in_render_space().mesh;
        let built = scene.validate(Path::new("scene")).and_then(|()| {
            match (&self.memory_obj, spec.kind, &spec.path) {
                (Some((name, bytes)), MeshKind::Obj, Some(path)) if path == name => {
                    spec.build_obj_from_bytes(name, bytes)
                }
                _ => spec.build(&scene.base_dir()),
            }
        });
        match built {
            Ok((mesh, warnings)) => {
                self.load_warnings = warnings;
                let mut all = self.load_warnings.clone();
                let render_scene = scene.in_render_space();
                self.install(PreparedMesh::from_mesh(mesh, &mut all, &render_scene));
                self.error = None;
                true
            }
            Err(e) => {
                self.error = Some(format!("{e} (the previous mesh is kept)"));
                self.settings.scene.mesh = self.built_spec.clone();
                false
            }
        }
    }

    /// Only the shading normals (weighting, crease angle, scale, normal matrix) changed.
    fn rebuild_normals(&mut self) {
        let spec = &self.settings.scene.mesh;
        let mesh = self.prepared.mesh.clone();
        let (render_mesh, normal_warnings) = build_render_mesh_for(&mesh, spec);
        let mut warnings = self.load_warnings.clone();
        warnings.extend(normal_warnings);
        let patch_reference = PatchReference::for_spec(spec);
        self.install(PreparedMesh {
            mesh,
            render_mesh,
            warnings,
            patch_reference,
        });
    }

    fn install(&mut self, prepared: PreparedMesh) {
        self.prepared = Arc::new(prepared);
        self.generation += 1;
        self.built_spec = self.settings.scene.mesh.clone();
        self.meshes = PanelMeshes::new(
            self.prepared.clone(),
            self.generation,
            self.built_spec.clone(),
        );
    }
}

#[cfg(test)]
mod tests {
    use shading_core::glam::Vec3;

    use super::*;

    fn far_scene() -> Scene {
        let mut scene = settings::default_scene();
        scene.mesh.center = Vec3::new(1e5, 0.0, 0.0);
        scene.camera.eye += scene.mesh.center;
        scene.camera.target += scene.mesh.center;
        for light in &mut scene.lights {
            light.position += scene.mesh.center;
        }
        scene
    }

    #[test]
    fn the_mesh_is_built_in_render_space_and_framed_in_the_world() {
        let mut settings = Settings::default();
        settings.adopt_scene(far_scene());
        let mut state = ViewerState::new(settings);
        let (center, _) = state.render_mesh().bounding_sphere();
        assert!(
            center.length() < 1e-3,
            "the far sphere is built around the render origin: {center}"
        );
        let target_before = state.settings.scene.camera.target;
        state.frame_mesh();
        let target = state.settings.scene.camera.target;
        assert!(
            (target - Vec3::new(1e5, 0.0, 0.0)).length() < 0.05,
            "framing aims at the sphere in the world: {target} (was {target_before})"
        );
    }

    #[test]
    fn opening_a_scene_keeps_every_value_to_the_last_bit() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("far.toml");
        let mut scene = far_scene();
        scene.lights[0].position = Vec3::new(100_003.14, 2.718_281_7, -9.999_999);
        std::fs::write(&path, scene.to_toml_string()).unwrap();
        let mut state = ViewerState::new(Settings::default());
        state.open_path(&path);
        assert!(state.error.is_none(), "{:?}", state.error);
        let saved = state.scene_to_save();
        assert_eq!(saved.lights, scene.lights, "lights as typed");
        assert_eq!(saved.camera, scene.camera, "camera as typed");
        assert_eq!(saved.mesh, scene.mesh);
    }

    #[test]
    fn a_normals_change_rebuilds_only_the_normals_and_keeps_load_warnings_typed() {
        let bunny = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/bunny.obj");
        let mut state = ViewerState::new(Settings::default());
        state.open_path(&bunny);
        assert!(state.error.is_none(), "{:?}", state.error);
        let loaded: Vec<MeshWarning> = state.warnings().to_vec();
        let before = state.settings.clone();
        state.settings.scene.mesh.crease_angle_deg = 30.0;
        let generation = state.generation;
        state.sync(&before);
        assert_eq!(state.generation, generation + 1);
        for w in &loaded {
            if !matches!(w, MeshWarning::NormalsMissing { .. }) {
                assert!(state.warnings().contains(w), "{w} was lost");
            }
        }
        // An invalid edit is undone and explained.
        let before = state.settings.clone();
        state.settings.scene.mesh.crease_angle_deg = 500.0;
        state.sync(&before);
        assert_eq!(state.settings.scene.mesh.crease_angle_deg, 30.0);
        assert!(
            state
                .error
                .as_deref()
                .unwrap_or("")
                .contains("crease_angle_deg")
        );
    }

    #[test]
    fn lessons_open_by_identity() {
        let mut state = ViewerState::new(Settings::default());
        state.open_lesson(LessonId::Perspective);
        assert_eq!(state.settings.lesson, Some(LessonId::Perspective));
        assert!(
            state
                .status
                .as_deref()
                .unwrap_or("")
                .contains("4. Perspective")
        );
        assert_eq!(lessons::by_number(4), Some(LessonId::Perspective));
        assert_eq!(lessons::by_number(0), None);
        assert_eq!(lessons::by_number(11), None);
    }
}
