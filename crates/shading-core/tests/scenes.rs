//! Every example scene in `assets/scenes/` parses, builds its mesh, and renders with the
//! CPU rasterizer to a non-empty image.

use std::path::Path;

use shading_core::render::{PreparedMesh, render_cpu};
use shading_core::scene::Scene;

#[test]
fn every_example_scene_parses_builds_and_renders() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/scenes");
    let mut count = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().and_then(|e| e.to_str()) != Some("toml") {
            continue;
        }
        let scene = Scene::load(&path).unwrap_or_else(|e| panic!("{e}"));
        let prepared = PreparedMesh::new(&scene).unwrap_or_else(|e| panic!("{e}"));
        let fb = render_cpu(&scene, &prepared, &scene.shading, 64, 64)
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let covered = fb
            .triangle
            .iter()
            .filter(|t| **t != shading_core::raster::NO_TRIANGLE)
            .count();
        assert!(
            covered > 64,
            "{}: only {covered} pixels covered",
            path.display()
        );
        count += 1;
    }
    assert!(count >= 5, "found only {count} scenes");
}
