//! Any text given to the scene parser: it returns a valid scene or an error naming the
//! file, never panics, and a scene it accepts survives saving and reloading unchanged.
#![no_main]

use std::path::Path;

use libfuzzer_sys::fuzz_target;
use shading_core::scene::Scene;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let path = Path::new("fuzz.toml");
    match Scene::from_toml_str(text, path) {
        Ok(scene) => {
            let saved = scene.to_toml_string();
            let reloaded = Scene::from_toml_str(&saved, path)
                .unwrap_or_else(|e| panic!("a saved scene does not load: {e}\n{saved}"));
            assert_eq!(reloaded, scene, "saving and reloading changed the scene");
        }
        Err(e) => assert!(
            e.to_string().contains("fuzz.toml"),
            "error without the file: {e}"
        ),
    }
});
