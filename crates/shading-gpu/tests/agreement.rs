//! GPU and CPU agree. Each mode of four scenes (sphere, bunny, torus, perspective floor)
//! is rendered by shading-gpu and by shading-core's CPU rasterizer at 256x256 and compared
//! on the pixels that are interior on the CPU side (the pixel and its 8 neighbours covered
//! by the same triangle, so not on a triangle edge or silhouette).
//!
//! Tolerance: at least 99.5% of those pixels within 2 of 255 in every channel. Measured on
//! lavapipe (Mesa's software Vulkan driver, "llvmpipe (LLVM 15.0.6, 256 bits)"), which
//! `.ci/run` installs.
//!
//! Without an adapter these tests print that they did not run; with
//! `SHADELAB_REQUIRE_GPU=1` (set by `.ci/run`) they fail instead.

use std::path::Path;

use shading_core::raster::NO_TRIANGLE;
use shading_core::render::{PreparedMesh, render_cpu};
use shading_core::scene::Scene;
use shading_core::shading::{Interpolation, ShadingMode, ShadingOptions};
use shading_gpu::{FrameDescription, GpuContext, OffscreenRenderer};

const SIZE: u32 = 256;

fn gpu() -> Option<GpuContext> {
    match GpuContext::new_headless() {
        Ok(context) => {
            eprintln!("GPU tests on: {}", context.adapter);
            Some(context)
        }
        Err(e) => {
            assert!(
                std::env::var("SHADELAB_REQUIRE_GPU").as_deref() != Ok("1"),
                "SHADELAB_REQUIRE_GPU=1 but {e}"
            );
            eprintln!("NOT RUN: {e} (set SHADELAB_REQUIRE_GPU=1 to make this a failure)");
            None
        }
    }
}

fn scene(name: &str) -> Scene {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../assets/scenes")
        .join(name);
    Scene::load(&path).unwrap_or_else(|e| panic!("{e}"))
}

/// The fraction of CPU-interior pixels within `tolerance`, and how many there were.
fn agreement(
    renderer: &mut OffscreenRenderer,
    scene: &Scene,
    options: &ShadingOptions,
) -> (f64, usize, u8) {
    let prepared = PreparedMesh::new(scene).unwrap();
    renderer.set_mesh(&prepared.render_mesh);
    let lighting = scene.lighting();
    let frame = FrameDescription::from_scene(scene, &lighting);
    let gpu = renderer.render(&frame, options, SIZE, SIZE);
    let cpu_fb = render_cpu(scene, &prepared, options, SIZE, SIZE).unwrap();
    let cpu = cpu_fb.to_rgb8(scene.lighting.gamma, scene.image.background);
    let (w, h) = (SIZE as i64, SIZE as i64);
    let id = |x: i64, y: i64| {
        if x < 0 || y < 0 || x >= w || y >= h {
            NO_TRIANGLE
        } else {
            cpu_fb.triangle[(y * w + x) as usize]
        }
    };
    let (mut ok, mut n, mut worst) = (0usize, 0usize, 0u8);
    for y in 0..h {
        for x in 0..w {
            let t = id(x, y);
            if t == NO_TRIANGLE || !(-1..=1).all(|dy| (-1..=1).all(|dx| id(x + dx, y + dy) == t)) {
                continue;
            }
            n += 1;
            let (a, b) = (gpu.get(x as u32, y as u32), cpu.get(x as u32, y as u32));
            let diff = (0..3).map(|k| a[k].abs_diff(b[k])).max().unwrap_or(0);
            worst = worst.max(diff);
            if diff <= 2 {
                ok += 1;
            }
        }
    }
    (ok as f64 / n.max(1) as f64, n, worst)
}

#[test]
fn gpu_and_cpu_agree_on_interior_pixels() {
    let Some(context) = gpu() else { return };
    let adapter = context.adapter.clone();
    let mut renderer = OffscreenRenderer::new(context);
    let mut report = Vec::new();
    for name in ["sphere.toml", "bunny.toml", "torus.toml", "floor.toml"] {
        let scene = scene(name);
        for mode in ShadingMode::RASTERIZED {
            for interpolation in [Interpolation::Perspective, Interpolation::Affine] {
                let options = ShadingOptions {
                    mode,
                    interpolation,
                    ..scene.shading
                };
                let (fraction, pixels, worst) = agreement(&mut renderer, &scene, &options);
                report.push(format!("{name} {mode:?} {interpolation:?}: {:.3}% of {pixels} within 2 (worst {worst})", 100.0 * fraction));
                assert!(
                    pixels > 1000,
                    "{name} {mode:?}: only {pixels} interior pixels"
                );
                assert!(
                    fraction >= 0.995,
                    "{name} {mode:?} {interpolation:?} on {adapter}: {:.3}% within 2",
                    100.0 * fraction
                );
            }
        }
    }
    eprintln!("{}", report.join("\n"));
}

#[test]
fn changing_a_setting_does_not_reupload_the_mesh() {
    let Some(context) = gpu() else { return };
    let mut renderer = OffscreenRenderer::new(context);
    let scene = scene("sphere.toml");
    let prepared = PreparedMesh::new(&scene).unwrap();
    renderer.set_mesh(&prepared.render_mesh);
    let lighting = scene.lighting();
    let mut material = scene.material;
    let mut images = Vec::new();
    for shininess in [4.0, 400.0] {
        material.shininess = shininess;
        let frame = FrameDescription {
            camera: &scene.camera,
            material: &material,
            lighting: &lighting,
            gamma: scene.lighting.gamma,
            background: scene.image.background,
        };
        images.push(renderer.render(&frame, &scene.shading, 64, 64));
    }
    assert_ne!(images[0], images[1], "the new shininess reached the GPU");
    assert_eq!(
        renderer.renderer.mesh_uploads, 1,
        "only uniforms were rewritten"
    );
}

#[test]
fn the_shaders_encode_srgb_exactly_as_the_cpu() {
    // One function on both sides: a flat, unlit, emissive-only mesh shows the emissive
    // value encoded by shaders/color.wgsl; shading-core's color.rs must give the same code.
    let Some(context) = gpu() else { return };
    let mut renderer = OffscreenRenderer::new(context);
    let mut scene = scene("sphere.toml");
    scene.lights.clear();
    scene.lighting.ambient = shading_core::glam::Vec3::ZERO;
    scene.material.specular = shading_core::glam::Vec3::ZERO;
    let prepared = PreparedMesh::new(&scene).unwrap();
    renderer.set_mesh(&prepared.render_mesh);
    for gamma in [
        shading_core::color::Gamma::Srgb,
        shading_core::color::Gamma::None,
    ] {
        scene.lighting.gamma = gamma;
        for level in 0..=64 {
            let value = level as f32 / 64.0;
            scene.material.emissive =
                shading_core::glam::Vec3::new(value, value * 0.5, value * 0.25);
            let lighting = scene.lighting();
            let frame = FrameDescription::from_scene(&scene, &lighting);
            let image = renderer.render(
                &frame,
                &ShadingOptions {
                    mode: ShadingMode::Flat,
                    ..scene.shading
                },
                16,
                16,
            );
            let expected = shading_core::color::encode_rgb8(scene.material.emissive, gamma);
            let got = image.get(8, 8);
            for k in 0..3 {
                assert!(
                    got[k].abs_diff(expected[k]) <= 1,
                    "{gamma:?} level {level}: GPU {got:?}, CPU {expected:?}"
                );
            }
        }
    }
}

/// The offscreen targets are kept between frames and remade on a size change without
/// mixing frames up, and where the adapter has timestamp queries the render pass's GPU time
/// is reported, positive and no longer than the whole frame's wall time.
#[test]
fn reused_targets_give_the_same_frames_and_pass_times_are_sane() {
    let Some(context) = gpu() else { return };
    let has_timestamps = context.has_timestamps();
    eprintln!("timestamp queries: {has_timestamps}");
    let mut renderer = OffscreenRenderer::new(context);
    let scene = scene("sphere.toml");
    let prepared = PreparedMesh::new(&scene).unwrap();
    renderer.set_mesh(&prepared.render_mesh);
    let lighting = scene.lighting();
    let frame = FrameDescription::from_scene(&scene, &lighting);
    let options = ShadingOptions {
        mode: ShadingMode::Phong,
        ..scene.shading
    };
    let first = renderer.render(&frame, &options, 96, 64);
    let start = std::time::Instant::now();
    let reused = renderer.render(&frame, &options, 96, 64);
    let wall_ms = start.elapsed().as_secs_f64() * 1000.0;
    let pass_ms = renderer.last_pass_ms;
    let other_size = renderer.render(&frame, &options, 50, 70);
    let again = renderer.render(&frame, &options, 96, 64);
    assert_eq!(first, reused, "the same frame twice into the same targets");
    assert_eq!(first, again, "the same frame after a size change and back");
    // A fresh renderer (fresh targets) gives the frame of the other size exactly too.
    let mut fresh = OffscreenRenderer::new(gpu().expect("the adapter found above"));
    fresh.set_mesh(&prepared.render_mesh);
    assert_eq!(other_size, fresh.render(&frame, &options, 50, 70));
    assert!(
        first.pixels.iter().any(|&c| c > 100),
        "the sphere was drawn"
    );
    match pass_ms {
        Some(pass_ms) => {
            assert!(has_timestamps);
            assert!(
                pass_ms > 0.0 && pass_ms <= wall_ms,
                "pass {pass_ms} ms, frame {wall_ms} ms"
            );
        }
        None => assert!(
            !has_timestamps,
            "the adapter has timestamps but none was read"
        ),
    }
}
