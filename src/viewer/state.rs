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
            let error = state.error.clone();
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

    /// Opens a scene (.toml) or a mesh (.obj, or anything else, read as OBJ). On failure
    /// the current scene and mesh are kept and the error names the file.
    pub fn open_path(&mut self, path: &Path) {
        if shader_stage(&path.to_string_lossy()).is_some() {
            match std::fs::read(path) {
                Ok(bytes) => self.open_shader_bytes(&path.display().to_string(), &bytes),
                Err(e) => self.error = Some(format!("{}: cannot read ({e})", path.display())),
            }
            return;
        }
        let is_scene = path
            .extension()
            .and_then(|e| e.to_str())
            .is_some_and(|e| e.eq_ignore_ascii_case("toml"));
        let previous = self.settings.clone();
        if is_scene {
            match Scene::load(path) {
                Ok(mut scene) => {
                    // A relative OBJ path made absolute: the settings outlive the folder
                    // (and the scene's own folder may be relative, as on a command line).
                    if let (MeshKind::Obj, Some(p)) = (scene.mesh.kind, &scene.mesh.path) {
                        let joined = scene.base_dir().join(p);
                        scene.mesh.path = Some(std::path::absolute(&joined).unwrap_or(joined));
                    }
                    self.settings.adopt_scene(scene);
                }
                Err(e) => {
                    self.error = Some(e.to_string());
                    return;
                }
            }
        } else {
            let absolute = std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf());
            self.settings.scene.mesh = MeshSpec {
                kind: MeshKind::Obj,
                path: Some(absolute),
                ..previous.scene.mesh.clone()
            };
        }
        if self.rebuild_mesh() {
            self.status = Some(format!("opened {}", path.display()));
            if !is_scene {
                self.frame_mesh();
            }
        } else {
            self.settings = previous;
        }
    }

    /// Opens a file handed over as bytes (the browser has no paths): a scene (`.toml`) or
    /// a mesh (anything else, read as OBJ), kept in memory for rebuilds.
    pub fn open_bytes(&mut self, name: &str, bytes: &[u8]) {
        if shader_stage(name).is_some() {
            self.open_shader_bytes(name, bytes);
            return;
        }
        if name.to_ascii_lowercase().ends_with(".toml") {
            match std::str::from_utf8(bytes) {
                Ok(text) => self.open_scene_text(name, text),
                Err(_) => self.error = Some(format!("{name}: not a text file (UTF-8)")),
            }
            return;
        }
        let previous = (self.settings.clone(), self.memory_obj.clone());
        self.memory_obj = Some((std::path::PathBuf::from(name), Arc::from(bytes)));
        self.settings.scene.mesh = MeshSpec {
            kind: MeshKind::Obj,
            path: Some(std::path::PathBuf::from(name)),
            ..previous.0.scene.mesh.clone()
        };
        if self.rebuild_mesh() {
            self.status = Some(format!("opened {name}"));
            self.frame_mesh();
        } else {
            (self.settings, self.memory_obj) = previous;
        }
    }

    /// Opens a scene from its text (a built-in example, a file picked or dropped in the
    /// browser): `name` is what the messages call it. On failure nothing changes but the
    /// error, which names it.
    pub fn open_scene_text(&mut self, name: &str, text: &str) {
        let previous = self.settings.clone();
        match Scene::from_toml_str(text, Path::new(name)) {
            Ok(scene) => self.settings.adopt_scene(scene),
            Err(e) => {
                self.error = Some(e.to_string());
                return;
            }
        }
        if self.rebuild_mesh() {
            self.status = Some(format!("opened {name}"));
        } else {
            self.settings = previous;
        }
    }

    /// Puts a shader file into the Shader lab: a `.vert` replaces the student's vertex
    /// shader, a `.frag` the fragment shader, and the window opens on it (a panel draws it
    /// if none did). The lab compiles it on its next frame. A file that is not UTF-8 text
    /// changes nothing but the error, which names it.
    pub fn open_shader_bytes(&mut self, name: &str, bytes: &[u8]) {
        let Some(stage) = shader_stage(name) else {
            self.error = Some(format!("{name}: not a .vert or .frag shader"));
            return;
        };
        let Ok(text) = std::str::from_utf8(bytes) else {
            self.error = Some(format!("{name}: not a text file (UTF-8)"));
            return;
        };
        let lab = &mut self.settings.shader_lab;
        match stage {
            ShaderStage::Vertex => lab.sources.vertex = text.to_string(),
            ShaderStage::Fragment => lab.sources.fragment = text.to_string(),
        }
        lab.open = true;
        let target = lab.target;
        if !self.settings.draws_lab() {
            self.settings.show_lab_in_fourth_panel(target);
        }
        self.error = None;
        self.status = Some(format!("Shader lab: opened {name}"));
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

/// The two stages a shader file can hold.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ShaderStage {
    Vertex,
    Fragment,
}

/// The stage of a shader file, by its extension (`.vert`, `.frag`, in any case).
#[must_use]
pub fn shader_stage(name: &str) -> Option<ShaderStage> {
    let extension = Path::new(name).extension()?.to_str()?;
    if extension.eq_ignore_ascii_case("vert") {
        Some(ShaderStage::Vertex)
    } else if extension.eq_ignore_ascii_case("frag") {
        Some(ShaderStage::Fragment)
    } else {
        None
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

    /// `shadelab view assets/scenes/bunny.toml`: a scene given by a relative path, whose
    /// OBJ path is relative to the scene, loads that OBJ (its folder was once joined twice).
    #[test]
    fn a_scene_opened_by_a_relative_path_finds_its_obj() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        let relative = Path::new("assets/scenes/bunny.toml");
        assert!(root.join(relative).is_file());
        // Tests run in the package's folder, where the relative path is the one a user types.
        assert_eq!(std::env::current_dir().unwrap(), root);
        let mut state = ViewerState::new(Settings::default());
        state.open_path(relative);
        assert!(state.error.is_none(), "{:?}", state.error);
        let path = state.settings.scene.mesh.path.clone().expect("an OBJ path");
        assert!(path.is_absolute() && path.is_file(), "{}", path.display());
        // The bunny has 3,674 faces; the default sphere 320.
        assert!(
            state.render_mesh().triangles.len() >= 3_674,
            "the bunny is on screen"
        );
    }

    #[test]
    fn a_bad_file_names_itself_and_keeps_the_previous_state() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("broken.toml");
        std::fs::write(&path, "[mesh]\nkind = \"no-such-kind\"\n").unwrap();
        let mut state = ViewerState::new(Settings::default());
        let (settings, generation) = (state.settings.clone(), state.generation);
        state.open_path(&path);
        let error = state.error.clone().expect("an error");
        assert!(error.contains("broken.toml"), "{error}");
        assert_eq!(state.settings, settings);
        assert_eq!(state.generation, generation, "the mesh was not rebuilt");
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

    /// A `.vert` and a `.frag` (dropped, opened, or picked in the browser) land in the
    /// Shader lab's two editors, open the window and give a panel to draw them; the scene
    /// and the mesh stay as they were.
    #[test]
    fn shader_files_open_in_the_shader_lab() {
        let dir = tempfile::tempdir().unwrap();
        let vertex = dir.path().join("mine.vert");
        std::fs::write(&vertex, "// my vertex shader\n").unwrap();
        let mut state = ViewerState::new(Settings::default());
        let (scene, generation) = (state.settings.scene.clone(), state.generation);
        state.open_path(&vertex);
        state.open_bytes("Mine.FRAG", b"// my fragment shader\n");
        let lab = &state.settings.shader_lab;
        assert!(state.error.is_none(), "{:?}", state.error);
        assert_eq!(lab.sources.vertex, "// my vertex shader\n");
        assert_eq!(lab.sources.fragment, "// my fragment shader\n");
        assert!(lab.open, "the window opens on the file");
        assert!(
            matches!(&state.settings.fourth_panel, settings::FourthPanel::Panel(p) if p.custom),
            "a panel draws the student's shader"
        );
        assert_eq!(state.settings.scene, scene, "the scene is untouched");
        assert_eq!(state.generation, generation, "the mesh is not rebuilt");
    }

    /// A shader file that cannot be read, or is not text, names itself and keeps the
    /// student's text.
    #[test]
    fn a_bad_shader_file_names_itself_and_keeps_the_text() {
        let mut state = ViewerState::new(Settings::default());
        state.settings.shader_lab.sources.fragment = "// kept\n".into();
        state.open_bytes("binary.frag", &[0xff, 0xfe, 0x00, 0x80]);
        let error = state.error.clone().unwrap_or_default();
        assert!(
            error.contains("binary.frag") && error.contains("UTF-8"),
            "{error}"
        );
        state.open_path(Path::new("/no/such/folder/missing.vert"));
        let error = state.error.clone().unwrap_or_default();
        assert!(
            error.contains("missing.vert") && error.contains("cannot read"),
            "{error}"
        );
        assert_eq!(state.settings.shader_lab.sources.fragment, "// kept\n");
        assert!(!state.settings.shader_lab.open);
    }
}
