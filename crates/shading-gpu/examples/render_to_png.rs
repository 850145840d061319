//! Renders the default scene (an icosphere under one point light) in Phong shading with
//! the GPU offscreen renderer and writes it as a PNG. Exits with status 1 when wgpu finds
//! no adapter.
//!
//! Run: `cargo run -p shading-gpu --example render_to_png -- sphere.png`

use shading_core::render::PreparedMesh;
use shading_core::scene::Scene;
use shading_gpu::{FrameDescription, GpuContext, OffscreenRenderer};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let Some(path) = std::env::args_os().nth(1) else {
        eprintln!("usage: render_to_png OUTPUT.png");
        std::process::exit(2);
    };
    let context = match GpuContext::new_headless() {
        Ok(context) => context,
        Err(e) => {
            eprintln!("render_to_png: {e}; without a GPU, install lavapipe (mesa-vulkan-drivers)");
            std::process::exit(1);
        }
    };
    let adapter = context.adapter.to_string();
    let scene = Scene::default();
    let prepared = PreparedMesh::new(&scene)?;
    let mut renderer = OffscreenRenderer::new(context);
    renderer.set_mesh(&prepared.render_mesh);
    // The GPU draws in render space, as the CPU does (see `Scene::in_render_space`).
    let render_scene = scene.in_render_space();
    let lighting = render_scene.lighting();
    let frame = FrameDescription::from_scene(&render_scene, &lighting);
    let (width, height) = (scene.image.width, scene.image.height);
    let image = renderer.render(&frame, &scene.shading, width, height)?;
    image::save_buffer(
        &path,
        &image.pixels,
        image.width,
        image.height,
        image::ColorType::Rgb8,
    )?;
    println!(
        "wrote {} ({width}x{height}, {:?} shading on {adapter}, peak luma {:.0} of 255)",
        path.display(),
        scene.shading.mode,
        image.peak_luma()
    );
    Ok(())
}
