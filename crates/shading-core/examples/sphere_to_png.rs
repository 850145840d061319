//! Renders the default scene (an icosphere under one point light) with the CPU rasterizer
//! in Phong shading and writes it as a PNG.
//!
//! Run: `cargo run -p shading-core --example sphere_to_png -- sphere.png`

use shading_core::render::{PreparedMesh, render_cpu_rgb8};
use shading_core::scene::Scene;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let Some(path) = std::env::args_os().nth(1) else {
        eprintln!("usage: sphere_to_png OUTPUT.png");
        std::process::exit(2);
    };
    let scene = Scene::default();
    let prepared = PreparedMesh::new(&scene)?;
    let (width, height) = (scene.image.width, scene.image.height);
    // The scene's own options: Phong, perspective-correct interpolation.
    let image = render_cpu_rgb8(&scene, &prepared, &scene.shading, width, height)?;
    image::save_buffer(
        &path,
        &image.pixels,
        image.width,
        image.height,
        image::ColorType::Rgb8,
    )?;
    println!(
        "wrote {} ({width}x{height}, {:?} shading, peak luma {:.0} of 255)",
        path.display(),
        scene.shading.mode,
        image.peak_luma()
    );
    Ok(())
}
