//! Rasterizer throughput, pixels per second, per shading mode, at 512x512 and 1024x1024,
//! on the icosphere (level 5, 20,480 triangles) and the Stanford bunny:
//!
//! - `cpu_<mesh>_<size>/<mode>_1t` and `.../<mode>_all`: shading-core's CPU rasterizer on
//!   one thread and on every thread rayon has, including the 8-bit sRGB encode;
//! - `gpu_<mesh>_<size>/<mode>`: shading-gpu on the adapter wgpu finds (lavapipe without
//!   a GPU), including the copy to a buffer and the read-back, so both sides end with the
//!   same 8-bit image in memory.
//!
//! The run ends with, per configuration, the ratio CPU / GPU (target: at most 1) and the
//! CPU's nanoseconds per covered pixel (the frame's time over the pixels the mesh covers)
//! on one thread and on all. Without an adapter the GPU groups are left out and say so.

mod common;

use std::hint::black_box;

use criterion::Throughput;
use shadelab::backend::{Backend, RendererChoice};
use shading_core::render::PreparedMesh;
use shading_core::shading::{ShadingMode, ShadingOptions};

fn mode_name(mode: ShadingMode) -> String {
    mode.label().to_lowercase()
}

fn main() {
    let mut c = common::criterion();
    let mut cpu = Backend::new(RendererChoice::Cpu).unwrap();
    let mut gpu = Backend::new(RendererChoice::Auto).unwrap();
    if gpu.is_gpu() {
        println!("{}", gpu.description);
    } else {
        println!(
            "no GPU adapter ({}): the gpu_* groups are left out",
            gpu.description
        );
    }
    let one_thread = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    println!(
        "CPU rasterizer: 1 thread and {} threads",
        rayon::current_num_threads()
    );

    let mut configurations = Vec::new();
    for (mesh, scene) in common::icosphere_and_bunny() {
        let prepared = PreparedMesh::new(&scene).unwrap();
        cpu.set_mesh(&prepared);
        gpu.set_mesh(&prepared);
        for size in [512u32, 1024] {
            let (_, coverage) = cpu
                .render_with_coverage(&scene, &prepared, &ShadingOptions::default(), size, size)
                .unwrap();
            let covered = coverage.iter().filter(|c| **c).count();
            let cpu_group = format!("cpu_{mesh}_{size}");
            let gpu_group = format!("gpu_{mesh}_{size}");
            let mut group = c.benchmark_group(&cpu_group);
            group.throughput(Throughput::Elements(u64::from(size * size)));
            for mode in ShadingMode::RASTERIZED {
                let options = ShadingOptions {
                    mode,
                    ..scene.shading
                };
                let mut frame = || black_box(cpu.render(&scene, &prepared, &options, size, size));
                group.bench_function(format!("{}_1t", mode_name(mode)), |b| {
                    b.iter(|| one_thread.install(&mut frame));
                });
                group.bench_function(format!("{}_all", mode_name(mode)), |b| b.iter(&mut frame));
            }
            group.finish();
            if gpu.is_gpu() {
                let mut group = c.benchmark_group(&gpu_group);
                group.throughput(Throughput::Elements(u64::from(size * size)));
                for mode in ShadingMode::RASTERIZED {
                    let options = ShadingOptions {
                        mode,
                        ..scene.shading
                    };
                    group.bench_function(mode_name(mode), |b| {
                        b.iter(|| black_box(gpu.render(&scene, &prepared, &options, size, size)));
                    });
                }
                group.finish();
            }
            configurations.push((cpu_group, gpu_group, mesh, size, covered));
        }
    }
    c.final_summary();

    for (cpu_group, gpu_group, mesh, size, covered) in &configurations {
        for mode in ShadingMode::RASTERIZED {
            let name = mode_name(mode);
            let all = format!("{name}_all");
            let one = format!("{name}_1t");
            if let (Some(one_ns), Some(all_ns)) = (
                common::median_ns(cpu_group, &one),
                common::median_ns(cpu_group, &all),
            ) {
                let per_pixel = |ns: f64| ns / *covered as f64;
                println!(
                    "{mesh} {size}x{size} {name}: CPU {:.1} Mpixel/s of image on all threads; \
                     {:.1} ns per covered pixel on 1 thread, {:.1} on {} ({covered} covered)",
                    f64::from(size * size) / all_ns * 1e3,
                    per_pixel(one_ns),
                    per_pixel(all_ns),
                    rayon::current_num_threads(),
                );
            }
            common::print_ratio(
                &format!("{mesh} {size}x{size} {name}, CPU 1 thread / all threads"),
                (cpu_group, &one),
                (cpu_group, &all),
            );
            if gpu.is_gpu() {
                common::print_ratio(
                    &format!("{mesh} {size}x{size} {name}, CPU all threads / GPU (target <= 1)"),
                    (cpu_group, &all),
                    (gpu_group, &name),
                );
            }
        }
    }
}
