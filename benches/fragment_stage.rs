//! The CPU fragment stage on eight lanes against the scalar one (one pixel at a time), on
//! one thread, bunny and icosphere (level 5) at 1024x1024, every rasterized mode, into the
//! 8-bit sRGB image the panels show:
//!
//! - `frame_<mesh>/<mode>_<stage>`: a whole frame (vertex stage, setup, coverage pass and
//!   shading pass), as a panel redraws it while the camera moves;
//! - `shade_<mesh>/<mode>_<stage>`: the shading pass alone, from a coverage pass kept
//!   from the frame before (as when only the lights or the material changed).
//!
//! The run ends with nanoseconds per covered pixel for both, what the rest of the frame
//! costs (the vertex stage, setup and the coverage pass), and the ratio lanes / scalar.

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
        draw(
            &scene,
            &prepared,
            &scene.shading,
            lanes,
            &mut image,
            &mut visibility,
            false,
        );
        let covered = visibility
            .as_ref()
            .unwrap()
            .coverage_mask()
            .iter()
            .filter(|c| **c)
            .count();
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
}
