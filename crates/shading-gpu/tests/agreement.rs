//! GPU and CPU agree. Every scene in `assets/scenes/` (and a floor seen from so close that
//! every triangle is clipped), every mode, both interpolations, at 240x560, 256x256 and
//! 640x240, rendered by shading-gpu and by shading-core's CPU rasterizer, compared on the
//! pixels the CPU covers and, apart, on those interior on the CPU side (the pixel and its 8
//! neighbours covered by the same triangle).
//!
//! Tolerance: at least 99.5% of those pixels within 2 of 255 in every channel. Measured on
//! lavapipe (Mesa's software Vulkan driver, "llvmpipe (LLVM 15.0.6, 256 bits)"), which
//! `.ci/run` installs.
//!
//! Without an adapter these tests print that they did not run; with
//! `SHADELAB_REQUIRE_GPU=1` (set by `.ci/run`) they fail instead.

use std::path::Path;

use shading_core::normal_error::render_normal_error;
use shading_core::raster::NO_TRIANGLE;
use shading_core::render::{PreparedMesh, render_cpu};
use shading_core::scene::Scene;
use shading_core::shading::{Interpolation, ShadingMode, ShadingOptions};
use shading_gpu::{FrameDescription, GpuContext, OffscreenRenderer};

const SIZE: u32 = 256;
/// A tall, a square and a wide target.
const SIZES: [(u32, u32); 3] = [(240, 560), (SIZE, SIZE), (640, 240)];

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

/// How GPU and CPU agree on one frame.
struct Agreement {
    /// Of the pixels the CPU covers, the fraction within 2 codes in every channel.
    covered: f64,
    covered_pixels: usize,
    /// Of the CPU-interior pixels (the pixel and its 8 neighbours covered by the same
    /// triangle), the fraction within 2 codes.
    interior: f64,
    worst: u8,
    /// Pixels the CPU leaves as background but the GPU draws (more than 2 codes apart).
    extra: usize,
}

impl Agreement {
    /// One report line: the case, then the figures.
    fn line(&self, case: &str) -> String {
        format!(
            "{case}: {:.2}% of {} covered, {:.2}% interior within 2 (worst interior {}), {} extra",
            100.0 * self.covered,
            self.covered_pixels,
            100.0 * self.interior,
            self.worst,
            self.extra
        )
    }

    /// At least 99.5% of the covered (and of the interior) pixels within 2 codes, and the
    /// GPU drawing nothing where the CPU draws nothing beyond 0.5% of the covered count
    /// (the silhouette's rounding).
    fn agrees(&self) -> bool {
        self.covered >= 0.995
            && self.interior >= 0.995
            && self.covered_pixels >= 500
            && self.extra as f64 <= 0.005 * self.covered_pixels as f64
    }
}

/// Renders `scene` (as written; both sides move it into render space, as every renderer
/// does) with `options` at `width` x `height` on both sides and compares.
fn agreement(
    renderer: &mut OffscreenRenderer,
    scene: &Scene,
    options: &ShadingOptions,
    (width, height): (u32, u32),
) -> Agreement {
    let prepared = PreparedMesh::new(scene).unwrap();
    renderer.set_mesh(&prepared.render_mesh);
    let render_scene = scene.in_render_space();
    let lighting = render_scene.lighting();
    let frame = FrameDescription::from_scene(&render_scene, &lighting);
    let gpu = renderer.render(&frame, options, width, height).unwrap();
    let cpu_fb = render_cpu(scene, &prepared, options, width, height).unwrap();
    let cpu = cpu_fb.to_rgb8(scene.lighting.gamma, scene.image.background);
    let (w, h) = (i64::from(width), i64::from(height));
    let id = |x: i64, y: i64| {
        if x < 0 || y < 0 || x >= w || y >= h {
            NO_TRIANGLE
        } else {
            cpu_fb.triangle[(y * w + x) as usize]
        }
    };
    let (mut covered_ok, mut covered, mut interior_ok, mut interior, mut worst, mut extra) =
        (0usize, 0usize, 0usize, 0usize, 0u8, 0usize);
    for y in 0..h {
        for x in 0..w {
            let t = id(x, y);
            let (a, b) = (gpu.get(x as u32, y as u32), cpu.get(x as u32, y as u32));
            let diff = (0..3).map(|k| a[k].abs_diff(b[k])).max().unwrap_or(0);
            if t == NO_TRIANGLE {
                extra += usize::from(diff > 2);
                continue;
            }
            let close = usize::from(diff <= 2);
            covered += 1;
            covered_ok += close;
            if (-1..=1).all(|dy| (-1..=1).all(|dx| id(x + dx, y + dy) == t)) {
                interior += 1;
                interior_ok += close;
                worst = worst.max(diff);
            }
        }
    }
    Agreement {
        covered: covered_ok as f64 / covered.max(1) as f64,
        covered_pixels: covered,
        interior: interior_ok as f64 / interior.max(1) as f64,
        worst,
        extra,
    }
}

/// Every scene file, and a floor seen from so close that its corners lie far outside the
/// viewport on every side (every triangle is clipped by the viewport and the near plane).
fn all_scenes() -> Vec<(String, Scene)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/scenes");
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| e.ok()?.file_name().into_string().ok())
        .filter(|n| n.ends_with(".toml"))
        .collect();
    names.sort();
    let mut scenes: Vec<(String, Scene)> = names.iter().map(|n| (n.clone(), scene(n))).collect();
    let mut close = scene("floor.toml");
    close.camera.eye = shading_core::glam::Vec3::new(0.05, 0.25, 0.3);
    close.camera.target = shading_core::glam::Vec3::ZERO;
    close.camera.near = 0.01;
    scenes.push(("floor seen from close".into(), close));
    // A sphere 1e5 units from the origin: every renderer draws it in render space.
    let mut far = scene("sphere.toml");
    let shift = shading_core::glam::Vec3::new(1e5, 0.0, -3e4);
    far.mesh.center += shift;
    far.camera.eye += shift;
    far.camera.target += shift;
    for light in &mut far.lights {
        light.position += shift;
    }
    scenes.push(("sphere 1e5 from the origin".into(), far));
    scenes
}

/// Prints every case's line and fails with the lines of those that did not agree.
fn report(adapter: &impl std::fmt::Display, cases: Vec<(String, bool)>) {
    let lines: Vec<&str> = cases.iter().map(|(line, _)| line.as_str()).collect();
    eprintln!("{}", lines.join("\n"));
    let failures: Vec<&str> = cases
        .iter()
        .filter(|(_, ok)| !ok)
        .map(|(line, _)| line.as_str())
        .collect();
    assert!(
        failures.is_empty(),
        "on {adapter}:\n{}",
        failures.join("\n")
    );
}

/// GPU = CPU on every scene, mode and interpolation, at a tall, a square and a wide size:
/// at least 99.5% of the pixels the CPU covers within 2 codes, edges and silhouettes
/// included, and the same of the interior pixels.
#[test]
fn gpu_and_cpu_agree_on_every_scene_mode_interpolation_and_size() {
    let Some(context) = gpu() else { return };
    let adapter = context.adapter.clone();
    let mut renderer = OffscreenRenderer::new(context);
    let mut cases = Vec::new();
    for (name, scene) in all_scenes() {
        for mode in ShadingMode::RASTERIZED {
            for interpolation in [Interpolation::Perspective, Interpolation::Affine] {
                for size in SIZES {
                    let options = ShadingOptions {
                        mode,
                        interpolation,
                        ..scene.shading
                    };
                    let a = agreement(&mut renderer, &scene, &options, size);
                    let case = format!("{name} {mode:?} {interpolation:?} {}x{}", size.0, size.1);
                    cases.push((a.line(&case), a.agrees()));
                }
            }
        }
    }
    report(&adapter, cases);
}

/// The reference pass (the exact sphere or torus ray-cast per pixel on the GPU) equals
/// shading-core's `render_reference` on every scene with an exact surface, at three sizes.
#[test]
fn the_gpu_reference_equals_the_cpu_reference() {
    let Some(context) = gpu() else { return };
    let adapter = context.adapter.clone();
    let mut renderer = OffscreenRenderer::new(context);
    let mut cases = Vec::new();
    let mut tested = 0;
    for (name, scene) in all_scenes() {
        if PreparedMesh::new(&scene)
            .unwrap()
            .render_mesh
            .analytic
            .is_none()
        {
            continue;
        }
        tested += 1;
        for size in SIZES {
            let options = ShadingOptions {
                mode: ShadingMode::Reference,
                ..scene.shading
            };
            let a = agreement(&mut renderer, &scene, &options, size);
            let case = format!("{name} reference {}x{}", size.0, size.1);
            cases.push((a.line(&case), a.agrees()));
        }
    }
    assert!(tested >= 5, "only {tested} scenes have an exact surface");
    report(&adapter, cases);
}

/// The normal-error view on the GPU equals shading-core's `render_normal_error` on every
/// scene with an exact surface, both interpolations, at three sizes.
#[test]
fn the_gpu_normal_error_view_equals_the_cpu_one() {
    let Some(context) = gpu() else { return };
    let adapter = context.adapter.clone();
    let mut renderer = OffscreenRenderer::new(context);
    let mut cases = Vec::new();
    for (name, scene) in all_scenes() {
        let prepared = PreparedMesh::new(&scene).unwrap();
        if prepared.render_mesh.analytic.is_none() {
            continue;
        }
        renderer.set_mesh(&prepared.render_mesh);
        let render_scene = scene.in_render_space();
        let lighting = render_scene.lighting();
        let frame = FrameDescription::from_scene(&render_scene, &lighting);
        for interpolation in [Interpolation::Perspective, Interpolation::Affine] {
            let options = ShadingOptions {
                interpolation,
                ..scene.shading
            };
            for (w, h) in SIZES {
                let gpu = renderer
                    .render_normal_error(&frame, &options, w, h)
                    .unwrap();
                let cpu = render_normal_error(
                    &prepared.render_mesh,
                    &render_scene.camera,
                    &options,
                    w,
                    h,
                )
                .unwrap();
                let background = shading_core::normal_error::NORMAL_ERROR_BACKGROUND;
                let (mut ok, mut covered, mut extra) = (0usize, 0usize, 0usize);
                for (g, c) in gpu.pixels.chunks_exact(3).zip(cpu.pixels.chunks_exact(3)) {
                    if c == background {
                        extra += usize::from(g != background);
                        continue;
                    }
                    covered += 1;
                    ok += usize::from((0..3).all(|k| g[k].abs_diff(c[k]) <= 2));
                }
                let fraction = ok as f64 / covered.max(1) as f64;
                let line = format!(
                    "{name} normal error {interpolation:?} {w}x{h}: {:.2}% of {covered} within 2, {extra} extra",
                    100.0 * fraction
                );
                let no_extra = extra as f64 <= 0.005 * covered as f64;
                cases.push((line, fraction >= 0.995 && covered >= 500 && no_extra));
            }
        }
    }
    report(&adapter, cases);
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
            object_scale: scene.mesh.scale,
        };
        images.push(renderer.render(&frame, &scene.shading, 64, 64).unwrap());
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
            let image = renderer
                .render(
                    &frame,
                    &ShadingOptions {
                        mode: ShadingMode::Flat,
                        ..scene.shading
                    },
                    16,
                    16,
                )
                .unwrap();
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
    let first = renderer.render(&frame, &options, 96, 64).unwrap();
    let start = std::time::Instant::now();
    let reused = renderer.render(&frame, &options, 96, 64).unwrap();
    let wall_ms = start.elapsed().as_secs_f64() * 1000.0;
    let pass_ms = renderer.last_pass_ms;
    let other_size = renderer.render(&frame, &options, 50, 70).unwrap();
    let again = renderer.render(&frame, &options, 96, 64).unwrap();
    assert_eq!(first, reused, "the same frame twice into the same targets");
    assert_eq!(first, again, "the same frame after a size change and back");
    // A fresh renderer (fresh targets) gives the frame of the other size exactly too.
    let mut fresh = OffscreenRenderer::new(gpu().expect("the adapter found above"));
    fresh.set_mesh(&prepared.render_mesh);
    assert_eq!(other_size, fresh.render(&frame, &options, 50, 70).unwrap());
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

/// A failed read-back is an error, not a black picture; the renderer works again after it.
#[test]
fn a_failed_read_back_is_an_error_and_the_next_frame_renders() {
    let Some(context) = gpu() else { return };
    let mut renderer = OffscreenRenderer::new(context);
    let scene = scene("sphere.toml");
    let prepared = PreparedMesh::new(&scene).unwrap();
    renderer.set_mesh(&prepared.render_mesh);
    let lighting = scene.lighting();
    let frame = FrameDescription::from_scene(&scene, &lighting);
    renderer.fail_next_read_back();
    let error = renderer
        .render(&frame, &scene.shading, 64, 64)
        .expect_err("the injected failure is reported");
    assert!(
        error.to_string().contains("reading the frame back failed"),
        "{error}"
    );
    let image = renderer.render(&frame, &scene.shading, 64, 64).unwrap();
    assert!(
        image.pixels.iter().any(|&c| c > 100),
        "the sphere was drawn"
    );
    let limit = renderer.context.max_texture_side();
    assert!(
        renderer
            .render(&frame, &scene.shading, limit + 1, 8)
            .is_err(),
        "a size beyond the device's limit is an error, not a smaller image"
    );
}

/// Of the pixels where `cpu` is not `background`, the fraction whose `gpu` colour is within
/// 2 codes in every channel; the count; and the pixels only the GPU draws.
fn image_agreement(
    gpu: &shading_core::image::Rgb8Image,
    cpu: &shading_core::image::Rgb8Image,
    background: [u8; 3],
) -> (f64, usize, usize) {
    let (mut ok, mut covered, mut extra) = (0usize, 0usize, 0usize);
    for (g, c) in gpu.pixels.chunks_exact(3).zip(cpu.pixels.chunks_exact(3)) {
        if c == background {
            extra += usize::from(g != background);
            continue;
        }
        covered += 1;
        ok += usize::from((0..3).all(|k| g[k].abs_diff(c[k]) <= 2));
    }
    (ok as f64 / covered.max(1) as f64, covered, extra)
}

/// The derivative view on the GPU (shaders/derivative.wgsl) against shading-core's
/// `derivative_view` on every scene and mode at three sizes, in its two parts:
/// - the scale: the GPU's equals shading-core's `histogram_scale` of the GPU's own
///   gradients within one histogram bin (1.1%; a value on a bin edge may fall either way).
///   It may differ more from the CPU's own scale: a percentile of Gouraud's few distinct
///   gradients (one per triangle) jumps between them when a handful of pixels differ;
/// - the colours: at least 99.5% of the covered pixels within 2 codes of the CPU's
///   gradients coloured at the GPU's scale, and nothing drawn where the CPU draws nothing.
#[test]
fn the_gpu_derivative_view_equals_the_cpu_one() {
    use shading_core::derivative::{
        BINS_PER_OCTAVE, DERIVATIVE_BACKGROUND, HISTOGRAM_BINS, derivative_image, derivative_view,
        gradient_bin, histogram_scale,
    };
    let Some(context) = gpu() else { return };
    let adapter = context.adapter.clone();
    let mut renderer = OffscreenRenderer::new(context);
    let mut derivative_pass = shading_gpu::DerivativePass::default();
    let one_bin = 2f32.powf(1.0 / BINS_PER_OCTAVE as f32) * 1.0001;
    let mut cases = Vec::new();
    for (name, scene) in all_scenes() {
        let prepared = PreparedMesh::new(&scene).unwrap();
        renderer.set_mesh(&prepared.render_mesh);
        let render_scene = scene.in_render_space();
        let lighting = render_scene.lighting();
        let frame = FrameDescription::from_scene(&render_scene, &lighting);
        for mode in ShadingMode::RASTERIZED {
            let options = ShadingOptions {
                mode,
                ..scene.shading
            };
            for (w, h) in SIZES {
                let gpu = derivative_pass
                    .render(&mut renderer, &frame, &options, w, h)
                    .unwrap();
                let fb = render_cpu(&scene, &prepared, &options, w, h).unwrap();
                let cpu = derivative_view(&fb, scene.lighting.gamma);
                let mut histogram = vec![0u32; HISTOGRAM_BINS as usize];
                let positive: Vec<f32> =
                    gpu.gradients.iter().copied().filter(|g| *g > 0.0).collect();
                for g in &positive {
                    histogram[gradient_bin(*g) as usize] += 1;
                }
                let expected_scale = histogram_scale(&histogram, positive.len() as u32);
                let ratio = gpu.scale / expected_scale;
                let at_gpu_scale =
                    derivative_image(&cpu.gradients, &fb.coverage_mask(), w, h, gpu.scale);
                let (fraction, covered, extra) =
                    image_agreement(&gpu.image, &at_gpu_scale, DERIVATIVE_BACKGROUND);
                let line = format!(
                    "{name} derivative {mode:?} {w}x{h}: scale GPU {:.5} (its gradients' {:.5}, CPU {:.5}), {:.2}% of {covered} within 2, {extra} extra",
                    gpu.scale,
                    expected_scale,
                    cpu.scale,
                    100.0 * fraction
                );
                let scale_ok = ratio <= one_bin && ratio >= 1.0 / one_bin;
                let no_extra = extra as f64 <= 0.005 * covered as f64;
                cases.push((
                    line,
                    scale_ok && fraction >= 0.995 && no_extra && covered >= 500,
                ));
            }
        }
    }
    report(&adapter, cases);
}

/// The error map on the GPU (shaders/error_map.wgsl) against shading-core's `ErrorMap`,
/// compared on the per-pixel errors the colours stand for: where the CPU finds both
/// covered, at least 99.5% of the GPU's errors within 2 codes of the CPU's in size and on
/// the same side (darker or brighter) where larger than 2 codes, and at most 0.5% of the
/// pixels covered differently; every colour the diverging map's of its own signed error;
/// and the figures the GPU sums exactly those of `metrics::compare`'s rules applied to the
/// GPU's own per-pixel errors (the reduction is exact, integer arithmetic).
#[test]
fn the_gpu_error_map_equals_the_cpu_one() {
    use shading_core::error_map::{ErrorMap, PixelError};
    use shading_core::metrics::{Comparison, ErrorStats, interior_mask};
    let Some(context) = gpu() else { return };
    let adapter = context.adapter.clone();
    let mut renderer = OffscreenRenderer::new(context);
    let mut error_map_pass = shading_gpu::ErrorMapPass::default();
    let mut cases = Vec::new();
    for (name, scene) in all_scenes() {
        let prepared = PreparedMesh::new(&scene).unwrap();
        if prepared.render_mesh.analytic.is_none() {
            continue;
        }
        renderer.set_mesh(&prepared.render_mesh);
        let render_scene = scene.in_render_space();
        let lighting = render_scene.lighting();
        let frame = FrameDescription::from_scene(&render_scene, &lighting);
        for mode in ShadingMode::RASTERIZED {
            let options = ShadingOptions {
                mode,
                ..scene.shading
            };
            let exact = ShadingOptions {
                mode: ShadingMode::Reference,
                ..options
            };
            for (w, h) in SIZES {
                let gpu = error_map_pass
                    .render(&mut renderer, &frame, &options, w, h)
                    .unwrap();
                let encode = |options: &ShadingOptions| {
                    let fb = render_cpu(&scene, &prepared, options, w, h).unwrap();
                    let image = fb.to_rgb8(scene.lighting.gamma, scene.image.background);
                    (image, fb.coverage_mask())
                };
                let ((test, test_coverage), (reference, reference_coverage)) =
                    (encode(&options), encode(&exact));
                let cpu = ErrorMap::new(&test, &test_coverage, &reference, &reference_coverage);
                let (mut both, mut close, mut differently) = (0usize, 0usize, 0usize);
                for (g, c) in gpu.map.errors.iter().zip(&cpu.errors) {
                    match (g, c) {
                        (PixelError::Covered(a), PixelError::Covered(b)) => {
                            both += 1;
                            // Sizes within 2 codes, and on the same side of the reference
                            // unless the error is within 2 codes of none (a one-code change
                            // of either image may flip a tiny error's sign).
                            let sizes_close = a.unsigned_abs().abs_diff(b.unsigned_abs()) <= 2;
                            let same_side =
                                a.signum() == b.signum() || a.abs() <= 2 || b.abs() <= 2;
                            close += usize::from(sizes_close && same_side);
                        }
                        (a, b) if a != b => differently += 1,
                        _ => {}
                    }
                }
                let colours_ok = gpu.map.image() == gpu.image;
                // metrics::compare's rules on the GPU's per-pixel data.
                let covered: Vec<bool> = gpu
                    .map
                    .errors
                    .iter()
                    .map(|e| matches!(e, PixelError::Covered(_)))
                    .collect();
                let interior = interior_mask(&covered, w, h);
                let mut sums = [(0usize, 0f64, 0u8); 2];
                for (i, e) in gpu.map.errors.iter().enumerate() {
                    if let Some(d) = e.codes() {
                        let s = &mut sums[usize::from(!interior[i])];
                        *s = (s.0 + 1, s.1 + f64::from(gpu.squared[i]), s.2.max(d));
                    }
                }
                let expected = Comparison {
                    interior: ErrorStats::from_sums(sums[0].0, sums[0].1, sums[0].2),
                    silhouette: ErrorStats::from_sums(sums[1].0, sums[1].1, sums[1].2),
                    coverage_mismatch: gpu
                        .map
                        .errors
                        .iter()
                        .filter(|e| **e == PixelError::Mismatch)
                        .count(),
                };
                let cpu_figures = shading_core::metrics::compare(
                    &test,
                    &test_coverage,
                    &reference,
                    &reference_coverage,
                );
                let fraction = close as f64 / both.max(1) as f64;
                let line = format!(
                    "{name} error map {mode:?} {w}x{h}: {:.2}% of {both} within 2, {differently} covered differently, RMSE GPU {:.3} CPU {:.3}",
                    100.0 * fraction,
                    gpu.comparison.interior.rmse,
                    cpu_figures.interior.rmse
                );
                let ok = fraction >= 0.995
                    && both >= 500
                    && differently as f64 <= 0.005 * both as f64
                    && colours_ok
                    && gpu.comparison == expected
                    && (gpu.comparison.interior.rmse - cpu_figures.interior.rmse).abs() <= 0.5;
                cases.push((line, ok));
            }
        }
    }
    report(&adapter, cases);
}

/// The teaching views keep their targets between calls of one size without mixing frames
/// up (the same frame twice, another size in between, gives the same image), and a failed
/// read-back is an error, after which the next frame is whole again.
#[test]
fn teaching_views_reuse_their_targets_and_report_failed_read_backs() {
    let Some(context) = gpu() else { return };
    let mut renderer = OffscreenRenderer::new(context);
    let mut derivative_pass = shading_gpu::DerivativePass::default();
    let mut error_map_pass = shading_gpu::ErrorMapPass::default();
    let scene = scene("lesson-02-highlight.toml");
    let prepared = PreparedMesh::new(&scene).unwrap();
    renderer.set_mesh(&prepared.render_mesh);
    let render_scene = scene.in_render_space();
    let lighting = render_scene.lighting();
    let frame = FrameDescription::from_scene(&render_scene, &lighting);
    let options = scene.shading;
    let first = error_map_pass
        .render(&mut renderer, &frame, &options, 120, 90)
        .unwrap();
    let other = error_map_pass
        .render(&mut renderer, &frame, &options, 64, 64)
        .unwrap();
    assert_eq!((other.image.width, other.image.height), (64, 64));
    let again = error_map_pass
        .render(&mut renderer, &frame, &options, 120, 90)
        .unwrap();
    assert_eq!(first.image, again.image);
    assert_eq!(first.comparison, again.comparison);
    let derivative = derivative_pass
        .render(&mut renderer, &frame, &options, 120, 90)
        .unwrap();
    renderer.fail_next_read_back();
    let failed = derivative_pass.render(&mut renderer, &frame, &options, 120, 90);
    assert!(
        matches!(&failed, Err(e) if e.to_string().contains("reading the view back failed")),
        "a failed read-back must be an error"
    );
    renderer.fail_next_read_back();
    assert!(
        error_map_pass
            .render(&mut renderer, &frame, &options, 120, 90)
            .is_err()
    );
    let after = derivative_pass
        .render(&mut renderer, &frame, &options, 120, 90)
        .unwrap();
    assert_eq!(derivative.image, after.image);
    assert_eq!(derivative.scale, after.scale);
}
