//! The shader lab's costs:
//!
//! - `shader_lab/compile`: the Phong twin (`shaders/glsl/phong.{vert,frag}`, 82 lines, with
//!   the 97-line prelude joined in front of each stage) parsed, validated, its loops
//!   bounded and its interface checked: what happens after each pause in typing.
//! - `shader_lab/compile_and_swap`: that, plus the pipelines made on the GPU (both culling
//!   modes) inside error scopes: the time from the student's keystroke to a panel that
//!   can draw the new shader. Target: under 50 ms.
//! - `shader_lab/frame_builtin` and `shader_lab/frame_lab`: one offscreen 512x512 Phong
//!   frame of the default scene with read-back, by the WGSL built-in and by its GLSL twin
//!   through the lab pipeline; their ratio says what a custom panel costs per frame.
//!
//! The GPU parts need an adapter (lavapipe counts) and are skipped without one.

mod common;

use std::hint::black_box;
use std::path::Path;

use shading_core::render::PreparedMesh;
use shading_core::scene::Scene;
use shading_core::shading::{ShadingMode, ShadingOptions};
use shading_gpu::glsl::twins::PHONG;
use shading_gpu::{FrameDescription, GpuContext, OffscreenRenderer, compile_program};

fn main() {
    let mut c = common::criterion();
    let mut group = c.benchmark_group("shader_lab");
    group.bench_function("compile", |b| {
        b.iter(|| compile_program(black_box(PHONG.vertex), black_box(PHONG.fragment)).unwrap());
    });
    let context = match GpuContext::new_headless() {
        Ok(context) => context,
        Err(e) => {
            println!("shader_lab: GPU parts skipped: {e}");
            group.finish();
            return;
        }
    };
    println!("shader_lab on {}", context.adapter);
    let mut renderer = OffscreenRenderer::new(context);
    group.bench_function("compile_and_swap", |b| {
        b.iter(|| {
            let program = compile_program(PHONG.vertex, PHONG.fragment).unwrap();
            renderer.set_program(0, &program).unwrap();
        });
    });
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/scenes/default.toml");
    let scene = Scene::load(&path).unwrap().in_render_space();
    let prepared = PreparedMesh::new(&scene).unwrap();
    renderer.set_mesh(&prepared.render_mesh);
    let lighting = scene.lighting();
    let frame = FrameDescription::from_scene(&scene, &lighting);
    let options = ShadingOptions {
        mode: ShadingMode::Phong,
        ..scene.shading
    };
    group.bench_function("frame_builtin", |b| {
        b.iter(|| renderer.render(&frame, &options, 512, 512).unwrap());
    });
    group.bench_function("frame_lab", |b| {
        b.iter(|| renderer.render_lab(&frame, &options, 0, 512, 512).unwrap());
    });
    group.finish();
    common::print_ratio(
        "lab frame / built-in frame (512x512 Phong)",
        ("shader_lab", "frame_lab"),
        ("shader_lab", "frame_builtin"),
    );
}
