//! Opening files into the viewer's document: a scene, a mesh, or a shader, from a path
//! or (in the browser and from drops) from its bytes. On failure the document is kept as
//! it was and the error names the file.

use std::path::Path;

use super::*;

impl ViewerState {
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
    use super::*;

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
