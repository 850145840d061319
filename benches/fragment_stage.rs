//! The CPU fragment stage on eight lanes against the scalar one (one pixel at a time), on
//! one thread, bunny and icosphere (level 5) at 1024x1024, every rasterized mode, into the
//! 8-bit sRGB image the panels show:
//!
//! - `frame_<mesh>/<mode>_<stage>`: a whole frame (vertex stage, setup, coverage pass and
//!   shading pass), as a panel redraws it while the camera moves;
//! - `shade_<mesh>/<mode>_<stage>`: the shading pass alone, from a coverage pass kept
//!   from the frame before (as when only the lights or the material changed).
//!
//! - `split_icosphere<level>/<mode>`: whole frames on lanes of an icosphere of 320
//!   triangles (level 1: large ones) and of 327,680 (level 7: a pixel or two each), which
//!   cover nearly the same pixels, so that the two frames' times give the cost of a
//!   triangle and the cost of a covered pixel apart.
//!
//! The run ends with nanoseconds per covered pixel for both, what the rest of the frame
//! costs (the vertex stage, setup and the coverage pass), the ratio lanes / scalar, and the
//! per-triangle and per-pixel costs.

mod common;

use std::hint::black_box;

use shading_core::color::Gamma;
use shading_core::image::Rgb8Image;
use shading_core::lanes::FragmentStage;
use shading_core::raster::{self, FrameUniforms, Target, Visibility};
use shading_core::render::PreparedMesh;
use shading_core::scene::Scene;
use shading_core::shading::{ShadingMode, ShadingOptions};

const SIZE: u32 = 1024;

/// Draws one frame of `scene` into `image`; with `keep`, from the coverage of the last.
fn draw(
    scene: &Scene,
    prepared: &PreparedMesh,
    options: &ShadingOptions,
    stage: FragmentStage,
    image: &mut Rgb8Image,
    visibility: &mut Option<Visibility>,
    keep: bool,
) {
    let lighting = scene.lighting();
    let mut uniforms = FrameUniforms::new(&scene.camera, 1.0, &scene.material, &lighting);
    uniforms.fragment_stage = stage;
    if !keep && let Some(kept) = visibility {
        kept.forget();
    }
    let target = Target::Rgb8 {
        image,
        gamma: Gamma::Srgb,
        background: scene.image.background,
    };
    raster::render_to(
        target,
        &prepared.render_mesh,
        &uniforms,
        options,
        visibility,
    );
}

/// Draws a first frame of `scene` (its own shading, on lanes) and returns the pixels it
/// covers: the same for every mode of the scene.
fn first_frame_covered(
    scene: &Scene,
    prepared: &PreparedMesh,
    stage: FragmentStage,
    image: &mut Rgb8Image,
    visibility: &mut Option<Visibility>,
) -> usize {
    draw(
        scene,
        prepared,
        &scene.shading,
        stage,
        image,
        visibility,
        false,
    );
    let mask = visibility
        .as_ref()
        .expect("a frame was drawn")
        .coverage_mask();
    mask.iter().filter(|c| **c).count()
}

fn main() {
    let mut c = common::criterion();
    let one_thread = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let lanes = FragmentStage::detect();
    println!(
        "fragment stage: {} against {}",
        lanes.description(),
        FragmentStage::Scalar.description()
    );
    let stages = [("scalar", FragmentStage::Scalar), ("lanes", lanes)];
    let mut rows = Vec::new();
    for (mesh, scene) in common::icosphere_and_bunny() {
        let scene = scene.in_render_space();
        let prepared = PreparedMesh::new(&scene).unwrap();
        let mut image = Rgb8Image::new(SIZE, SIZE, [0; 3]);
        let mut visibility = None;
        let covered = first_frame_covered(&scene, &prepared, lanes, &mut image, &mut visibility);
        let triangles = prepared.render_mesh.triangles.len();
        for (kind, keep) in [("frame", false), ("shade", true)] {
            let group_name = format!("{kind}_{mesh}");
            let mut group = c.benchmark_group(&group_name);
            for mode in ShadingMode::RASTERIZED {
                let options = ShadingOptions {
                    mode,
                    ..scene.shading
                };
                for (stage_name, stage) in stages {
                    let id = format!("{}_{stage_name}", mode.label().to_lowercase());
                    draw(
                        &scene,
                        &prepared,
                        &options,
                        stage,
                        &mut image,
                        &mut visibility,
                        false,
                    );
                    group.bench_function(&id, |b| {
                        b.iter(|| {
                            one_thread.install(|| {
                                draw(
                                    &scene,
                                    &prepared,
                                    &options,
                                    stage,
                                    &mut image,
                                    &mut visibility,
                                    keep,
                                );
                            });
                            black_box(&image);
                        });
                    });
                }
            }
            group.finish();
        }
        rows.push((mesh, covered, triangles));
    }
    let mut split = Vec::new();
    for level in [1u32, 7] {
        let mut scene = Scene::default();
        scene.mesh.kind = shading_core::scene::MeshKind::Icosphere;
        scene.mesh.subdivisions = level;
        let scene = scene.in_render_space();
        let prepared = PreparedMesh::new(&scene).unwrap();
        let mut image = Rgb8Image::new(SIZE, SIZE, [0; 3]);
        let mut visibility = None;
        // Before the group, so that its covered pixels are known even when a filter runs
        // none of the group's benchmarks.
        let covered = first_frame_covered(&scene, &prepared, lanes, &mut image, &mut visibility);
        let group_name = format!("split_icosphere{level}");
        let mut group = c.benchmark_group(&group_name);
        for mode in ShadingMode::RASTERIZED {
            let options = ShadingOptions {
                mode,
                ..scene.shading
            };
            group.bench_function(mode.label().to_lowercase(), |b| {
                b.iter(|| {
                    one_thread.install(|| {
                        draw(
                            &scene,
                            &prepared,
                            &options,
                            lanes,
                            &mut image,
                            &mut visibility,
                            false,
                        );
                    });
                    black_box(&image);
                });
            });
        }
        group.finish();
        split.push((group_name, covered, prepared.render_mesh.triangles.len()));
    }
    c.final_summary();
    for (mesh, covered, triangles) in rows {
        println!("{mesh} {SIZE}x{SIZE}: {covered} covered pixels, {triangles} triangles, 1 thread");
        for mode in ShadingMode::RASTERIZED {
            let name = mode.label().to_lowercase();
            for stage in ["scalar", "lanes"] {
                let id = format!("{name}_{stage}");
                let (Some(frame), Some(shade)) = (
                    common::median_ns(&format!("frame_{mesh}"), &id),
                    common::median_ns(&format!("shade_{mesh}"), &id),
                ) else {
                    continue;
                };
                let rest = (frame - shade).max(0.0);
                println!(
                    "  {name:7} {stage:6}: frame {:.1} ns per covered pixel ({:.2} ms); shading pass {:.1} ns per covered pixel; the rest (vertex stage, setup, coverage pass) {:.2} ms, {:.0} ns per triangle",
                    frame / covered as f64,
                    frame / 1e6,
                    shade / covered as f64,
                    rest / 1e6,
                    rest / triangles as f64,
                );
            }
            for kind in ["frame", "shade"] {
                common::print_ratio(
                    &format!("{mesh} {name} {kind}, lanes / scalar"),
                    (&format!("{kind}_{mesh}"), &format!("{name}_lanes")),
                    (&format!("{kind}_{mesh}"), &format!("{name}_scalar")),
                );
            }
        }
    }
    // t = a * triangles + b * pixels for the two icospheres: a per triangle, b per pixel.
    let [(large, p1, t1), (tiny, p7, t7)] = &split[..] else {
        return;
    };
    println!(
        "cost split, lanes, 1 thread, {SIZE}x{SIZE}: icosphere level 1 ({t1} triangles, {p1} covered pixels), level 7 ({t7} triangles, {p7} covered pixels)"
    );
    for mode in ShadingMode::RASTERIZED {
        let id = mode.label().to_lowercase();
        let (Some(time1), Some(time7)) =
            (common::median_ns(large, &id), common::median_ns(tiny, &id))
        else {
            continue;
        };
        let (p1, t1, p7, t7) = (*p1 as f64, *t1 as f64, *p7 as f64, *t7 as f64);
        let per_triangle = (time7 * p1 - time1 * p7) / (t7 * p1 - t1 * p7);
        let per_pixel = (time1 - per_triangle * t1) / p1;
        println!(
            "  {id:7}: {:.2} ms and {:.2} ms a frame; {per_triangle:.0} ns per triangle, {per_pixel:.1} ns per covered pixel",
            time1 / 1e6,
            time7 / 1e6
        );
    }
}
