//! Renders the default scene in flat, Gouraud and Phong shading with the CPU rasterizer
//! and prints each one's error against the analytic reference (the exact sphere, ray-cast).
//!
//! Run: `cargo run -p shading-core --example compare_modes`

use shading_core::image::Rgb8Image;
use shading_core::metrics::compare;
use shading_core::render::{PreparedMesh, render_cpu};
use shading_core::scene::Scene;
use shading_core::shading::{ShadingMode, ShadingOptions};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let scene = Scene::default();
    let prepared = PreparedMesh::new(&scene)?;
    let (width, height) = (scene.image.width, scene.image.height);
    let draw = |mode| -> Result<(Rgb8Image, Vec<bool>), Box<dyn std::error::Error>> {
        let options = ShadingOptions {
            mode,
            ..scene.shading
        };
        let framebuffer = render_cpu(&scene, &prepared, &options, width, height)?;
        let image = framebuffer.to_rgb8(scene.lighting.gamma, scene.image.background);
        Ok((image, framebuffer.coverage_mask()))
    };
    let (exact, exact_coverage) = draw(ShadingMode::Reference)?;
    println!("{width}x{height}, error against the exact sphere in 8-bit codes:");
    println!("mode      interior RMSE  interior max  silhouette RMSE  coverage mismatch");
    for mode in [ShadingMode::Flat, ShadingMode::Gouraud, ShadingMode::Phong] {
        let (image, coverage) = draw(mode)?;
        let error = compare(&image, &coverage, &exact, &exact_coverage);
        println!(
            "{:<9} {:>13.3} {:>13} {:>16.3} {:>18}",
            format!("{mode:?}"),
            error.interior.rmse,
            error.interior.max_err,
            error.silhouette.rmse,
            error.coverage_mismatch
        );
    }
    Ok(())
}
