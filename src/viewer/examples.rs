//! The example scenes built into the binary (the lessons' scenes are in `lessons.rs`): what
//! the browser build opens from a link (`#scene=teapot`), where there are no files.

/// `(name, scene file)`: the scenes of `assets/scenes/` that need no OBJ file.
pub const EXAMPLES: [(&str, &str); 5] = [
    ("default", include_str!("../../assets/scenes/default.toml")),
    ("sphere", include_str!("../../assets/scenes/sphere.toml")),
    ("torus", include_str!("../../assets/scenes/torus.toml")),
    ("teapot", include_str!("../../assets/scenes/teapot.toml")),
    ("floor", include_str!("../../assets/scenes/floor.toml")),
];

/// The example called `name`, as `(file name, text)`.
#[must_use]
pub fn example(name: &str) -> Option<(String, &'static str)> {
    EXAMPLES
        .iter()
        .find(|(n, _)| n.eq_ignore_ascii_case(name))
        .map(|(n, text)| (format!("{n}.toml"), *text))
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use super::*;

    #[test]
    fn every_example_is_a_valid_scene_with_a_built_in_mesh() {
        for (name, text) in EXAMPLES {
            let scene = shading_core::scene::Scene::from_toml_str(text, Path::new(name))
                .unwrap_or_else(|e| panic!("{name}: {e}"));
            assert_ne!(
                scene.mesh.kind,
                shading_core::scene::MeshKind::Obj,
                "{name}"
            );
        }
        assert!(example("Teapot").is_some());
        assert!(example("bunny").is_none());
    }
}
