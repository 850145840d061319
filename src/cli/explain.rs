//! `shadelab explain SCENE --pixel X Y [--json]`: the text and JSON forms are
//! [`crate::explain`]'s.

use anyhow::{Result, anyhow};
use shading_core::explain::explain_pixel;
use shading_core::render::PreparedMesh;
use shading_core::scene::Scene;

use super::args::ExplainArgs;
use crate::explain::{to_json, to_text};

/// Runs `shadelab explain`; returns what to print.
pub fn run(args: &ExplainArgs) -> Result<String> {
    let scene = Scene::load(&args.scene).map_err(|e| anyhow!("{e}"))?;
    let scene = args.overrides.apply(scene, &args.scene)?;
    let prepared = PreparedMesh::new(&scene).map_err(|e| anyhow!("{e}"))?;
    let [x, y] = [args.pixel[0], args.pixel[1]];
    let explained = explain_pixel(&scene, &prepared, x, y)
        .map_err(|e| anyhow!("{}: {e}", args.scene.display()))?;
    Ok(if args.json {
        to_json(&explained).to_string()
    } else {
        to_text(&explained, &scene, &args.scene)
    })
}
