//! The shader lab's GLSL twins draw the built-ins' images. Every scene in `assets/scenes/`,
//! flat, Gouraud and Phong (and Phong under Blinn-Phong), both interpolations, at 256x256
//! and 320x200: the twin compiled through naga's GLSL front end and drawn by the lab's
//! pipeline, against the WGSL built-in. Both must cover the same pixels, and every covered
//! pixel must be within 1 code in every channel. Measured on lavapipe, which `.ci/run`
//! installs; the figures are printed.
//!
//! Without an adapter these tests print that they did not run; with
//! `SHADELAB_REQUIRE_GPU=1` (set by `.ci/run`) they fail instead.

use std::path::Path;

use shading_core::illumination::IlluminationModel;
use shading_core::image::Rgb8Image;
use shading_core::render::PreparedMesh;
use shading_core::scene::Scene;
use shading_core::shading::{Interpolation, ShadingMode, ShadingOptions};
use shading_gpu::glsl::twins::{FLAT, FLAT_PROVOKING, builtin_glsl};
use shading_gpu::{FrameDescription, GpuContext, OffscreenRenderer, compile_program};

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

fn scenes() -> Vec<(String, Scene)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/scenes");
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| e.ok()?.file_name().into_string().ok())
        .filter(|n| n.ends_with(".toml"))
        .collect();
    names.sort();
    names
        .into_iter()
        .map(|n| {
            let scene = Scene::load(&dir.join(&n)).unwrap_or_else(|e| panic!("{e}"));
            (n, scene)
        })
        .collect()
}

/// How two frames of one scene compare.
#[derive(Default)]
struct Difference {
    /// Pixels both cover.
    covered: usize,
    /// Of those, how many differ by more than 1 code in some channel.
    beyond_one: usize,
    /// The largest difference on a pixel both cover.
    worst: u8,
    /// Pixels one covers and the other does not.
    coverage_mismatch: usize,
}

fn difference(a: &(Rgb8Image, Vec<bool>), b: &(Rgb8Image, Vec<bool>)) -> Difference {
    let mut d = Difference::default();
    for (i, (ca, cb)) in a.1.iter().zip(&b.1).enumerate() {
        if ca != cb {
            d.coverage_mismatch += 1;
            continue;
        }
        if !ca {
            continue;
        }
        let (pa, pb) = (&a.0.pixels[3 * i..3 * i + 3], &b.0.pixels[3 * i..3 * i + 3]);
        let diff = (0..3).map(|k| pa[k].abs_diff(pb[k])).max().unwrap_or(0);
        d.covered += 1;
        d.beyond_one += usize::from(diff > 1);
        d.worst = d.worst.max(diff);
    }
    d
}

/// Renders the built-in and program `id` of one scene.
fn pair(
    renderer: &mut OffscreenRenderer,
    scene: &Scene,
    options: &ShadingOptions,
    id: u64,
    (width, height): (u32, u32),
) -> ((Rgb8Image, Vec<bool>), (Rgb8Image, Vec<bool>)) {
    let render_scene = scene.in_render_space();
    let lighting = render_scene.lighting();
    let frame = FrameDescription::from_scene(&render_scene, &lighting);
    let builtin = renderer
        .render_with_coverage(&frame, options, width, height)
        .unwrap();
    let lab = renderer
        .render_lab(&frame, options, id, width, height)
        .unwrap();
    (builtin, lab)
}

#[test]
fn glsl_twins_draw_the_builtin_images_on_every_scene() {
    let Some(context) = gpu() else { return };
    let adapter = context.adapter.clone();
    let mut renderer = OffscreenRenderer::new(context);
    for (id, mode) in ShadingMode::RASTERIZED.into_iter().enumerate() {
        let twin = builtin_glsl(mode).expect("a rasterized mode has a twin");
        let program = compile_program(twin.vertex, twin.fragment).expect("the twin compiles");
        renderer
            .set_program(id as u64, &program)
            .expect("the GPU takes the twin");
    }
    let mut lines = Vec::new();
    let mut failures = Vec::new();
    let (mut total_covered, mut total_worst) = (0usize, 0u8);
    for (name, mut scene) in scenes() {
        let prepared = PreparedMesh::new(&scene).unwrap();
        renderer.set_mesh(&prepared.render_mesh);
        for model in [IlluminationModel::Phong, IlluminationModel::BlinnPhong] {
            scene.lighting.model = model;
            for (id, mode) in ShadingMode::RASTERIZED.into_iter().enumerate() {
                if model == IlluminationModel::BlinnPhong && mode != ShadingMode::Phong {
                    continue;
                }
                for interpolation in [Interpolation::Perspective, Interpolation::Affine] {
                    for size in [(256, 256), (320, 200)] {
                        let options = ShadingOptions {
                            mode,
                            interpolation,
                            ..scene.shading
                        };
                        let (builtin, lab) = pair(&mut renderer, &scene, &options, id as u64, size);
                        let d = difference(&builtin, &lab);
                        let line = format!(
                            "{name} {} {model:?} {interpolation:?} {}x{}: {} covered, {} beyond 1 code, worst {}, {} coverage mismatches",
                            mode.label(),
                            size.0,
                            size.1,
                            d.covered,
                            d.beyond_one,
                            d.worst,
                            d.coverage_mismatch
                        );
                        total_covered += d.covered;
                        total_worst = total_worst.max(d.worst);
                        if d.beyond_one > 0 || d.coverage_mismatch > 0 || d.covered == 0 {
                            failures.push(line.clone());
                        }
                        lines.push(line);
                    }
                }
            }
        }
    }
    eprintln!("{}", lines.join("\n"));
    eprintln!(
        "{} frames, {total_covered} covered pixels compared, worst difference {total_worst} code(s)",
        lines.len()
    );
    assert!(
        failures.is_empty(),
        "on {adapter}:\n{}",
        failures.join("\n")
    );
}

/// The cookbook's `flat` (provoking vertex) is not the lecture's flat shading: on a mesh
/// whose vertex normals differ from its face normals, the two differ on many pixels.
#[test]
fn the_provoking_vertex_variant_differs_from_the_centroid_flat() {
    let Some(context) = gpu() else { return };
    let mut renderer = OffscreenRenderer::new(context);
    for (id, pair) in [FLAT, FLAT_PROVOKING].into_iter().enumerate() {
        let program = compile_program(pair.vertex, pair.fragment).unwrap();
        renderer.set_program(id as u64, &program).unwrap();
    }
    let (_, scene) = scenes()
        .into_iter()
        .find(|(n, _)| n == "sphere.toml")
        .expect("sphere.toml");
    let prepared = PreparedMesh::new(&scene).unwrap();
    renderer.set_mesh(&prepared.render_mesh);
    let options = ShadingOptions {
        mode: ShadingMode::Flat,
        ..scene.shading
    };
    let render_scene = scene.in_render_space();
    let lighting = render_scene.lighting();
    let frame = FrameDescription::from_scene(&render_scene, &lighting);
    let centroid = renderer.render_lab(&frame, &options, 0, 256, 256).unwrap();
    let provoking = renderer.render_lab(&frame, &options, 1, 256, 256).unwrap();
    let d = difference(&centroid, &provoking);
    eprintln!(
        "flat at the centroid vs the provoking vertex: {} of {} covered pixels beyond 1 code, worst {}",
        d.beyond_one, d.covered, d.worst
    );
    assert_eq!(d.coverage_mismatch, 0, "the same triangles are drawn");
    assert!(
        d.beyond_one * 10 > d.covered,
        "more than a tenth of the pixels differ: {} of {}",
        d.beyond_one,
        d.covered
    );
}
