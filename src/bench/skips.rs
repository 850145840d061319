//! What each skip saves: the same frame timed with the skip and without it, on the scene the
//! skip is for. That the skips never change the image is tested in
//! `crates/shading-core/tests/skips.rs`; here only their cost is measured.

use std::fmt::Write as _;
use std::ops::ControlFlow;
use std::path::Path;
use std::time::Instant;

use anyhow::Result;
use shading_core::glam::Vec3;
use shading_core::illumination::Light;
use shading_core::mesh::obj::{ObjOptions, parse_obj};
use shading_core::raster::{self, FrameUniforms};
use shading_core::render::PreparedMesh;
use shading_core::scene::{MeshKind, Scene};
use shading_core::shading::{ShadingMode, ShadingOptions};

use crate::backend::Backend;

/// One skip, timed both ways.
#[derive(Clone, Debug)]
pub struct SkipRow {
    pub skip: &'static str,
    pub scene: &'static str,
    /// Median frame time with the skip (what shadelab does).
    pub with_ms: f64,
    /// Median frame time doing the work the skip avoids.
    pub without_ms: f64,
}

const SIZE: u32 = 512;

/// The skips were stopped part-way (Ctrl+C, the viewer's Stop): nothing of them is kept.
#[derive(Debug)]
pub struct Stopped;

impl std::fmt::Display for Stopped {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("stopped while timing the skips")
    }
}

impl std::error::Error for Stopped {}

/// Times frames for the skips, asking `keep_going` before each frame whether to go on
/// (`None`), and telling it each finished row (`Some`).
struct Timer<'a> {
    frames: usize,
    keep_going: &'a mut dyn FnMut(Option<&SkipRow>) -> ControlFlow<()>,
    rows: Vec<SkipRow>,
}

impl Timer<'_> {
    /// The median of `frames` frames after a warm-up frame; [`Stopped`] as soon as
    /// `keep_going` says so.
    fn median_ms(&mut self, mut frame: impl FnMut()) -> Result<f64, Stopped> {
        let mut times = Vec::with_capacity(self.frames);
        for k in 0..=self.frames {
            if (self.keep_going)(None).is_break() {
                return Err(Stopped);
            }
            let start = Instant::now();
            frame();
            if k > 0 {
                times.push(start.elapsed().as_secs_f64() * 1000.0);
            }
        }
        times.sort_by(f64::total_cmp);
        Ok(times[times.len() / 2])
    }

    fn push(&mut self, row: SkipRow) {
        let _ = (self.keep_going)(Some(&row));
        self.rows.push(row);
    }
}

/// The Stanford bunny of assets/, built into the binary so the bench runs from anywhere.
fn bunny_scene() -> Result<(Scene, PreparedMesh)> {
    let mut scene = Scene::default();
    scene.mesh.kind = MeshKind::Obj;
    scene.camera.eye = Vec3::new(0.0, 0.3, 2.6);
    scene.material.shininess = 24.0;
    let bytes = include_bytes!("../../assets/bunny.obj");
    let (mut mesh, mut warnings) =
        parse_obj(bytes, Path::new("assets/bunny.obj"), &ObjOptions::default())
            .map_err(|e| anyhow::anyhow!("{e}"))?;
    mesh.fit_unit_sphere();
    let prepared = PreparedMesh::from_mesh(mesh, &mut warnings, &scene);
    Ok((scene, prepared))
}

fn cpu_frame(scene: &Scene, prepared: &PreparedMesh, options: &ShadingOptions, skip: bool) {
    let mut lighting = scene.lighting();
    lighting.skip_unneeded_work = skip;
    let uniforms = FrameUniforms::new(&scene.camera, 1.0, &scene.material, &lighting);
    std::hint::black_box(raster::render(
        &prepared.render_mesh,
        &uniforms,
        options,
        SIZE,
        SIZE,
    ));
}

/// Times every skip on the CPU rasterizer at 512x512 (and the mesh upload on `gpu`, when
/// there is one), `frames` frames each way. `keep_going` is asked before every frame
/// whether to go on (`None`; a break stops the timing there, with a [`Stopped`] error)
/// and is told each row as it is timed (`Some`).
pub fn run(
    frames: usize,
    gpu: Option<&mut Backend>,
    keep_going: &mut dyn FnMut(Option<&SkipRow>) -> ControlFlow<()>,
) -> Result<Vec<SkipRow>> {
    let (scene, prepared) = bunny_scene()?;
    let phong = ShadingOptions {
        mode: ShadingMode::Phong,
        ..scene.shading
    };
    let mut timer = Timer {
        frames,
        keep_going,
        rows: Vec::new(),
    };
    let mut both_ways = |skip, name, scene: &Scene, options: &ShadingOptions| -> Result<()> {
        let with_ms = timer.median_ms(|| cpu_frame(scene, &prepared, options, true))?;
        let without_ms = timer.median_ms(|| cpu_frame(scene, &prepared, options, false))?;
        timer.push(SkipRow {
            skip,
            scene: name,
            with_ms,
            without_ms,
        });
        Ok(())
    };

    let mut no_specular = scene.clone();
    no_specular.material.specular = Vec3::ZERO;
    both_ways(
        "specular term when k_S = 0",
        "bunny, Phong, k_S = 0",
        &no_specular,
        &phong,
    )?;

    let mut dark_lights = scene.clone();
    for k in 0..7 {
        dark_lights.lights.push(Light {
            position: Vec3::new(k as f32 - 3.0, 2.0, 1.0),
            diffuse: Vec3::ZERO,
            specular: Vec3::ZERO,
            ..Light::default()
        });
    }
    both_ways(
        "lights with zero intensity",
        "bunny, Phong, 1 lit + 7 dark lights",
        &dark_lights,
        &phong,
    )?;

    let mut integer = scene.clone();
    integer.material.shininess = 64.0;
    both_ways(
        "pow left out where the specular term changes no code",
        "bunny, Phong, h = 64",
        &integer,
        &phong,
    )?;

    let no_cull = ShadingOptions {
        cull_back_faces: false,
        ..phong
    };
    let with_ms = timer.median_ms(|| cpu_frame(&scene, &prepared, &phong, true))?;
    let without_ms = timer.median_ms(|| cpu_frame(&scene, &prepared, &no_cull, true))?;
    timer.push(SkipRow {
        skip: "back-face culling",
        scene: "bunny, Phong",
        with_ms,
        without_ms,
    });

    let flat = ShadingOptions {
        mode: ShadingMode::Flat,
        ..scene.shading
    };
    let with_ms = timer.median_ms(|| cpu_frame(&scene, &prepared, &flat, true))?;
    let without_ms = timer.median_ms(|| {
        let rebuilt = PreparedMesh::from_mesh(prepared.mesh.clone(), &mut Vec::new(), &scene);
        cpu_frame(&scene, &rebuilt, &flat, true);
    })?;
    timer.push(SkipRow {
        skip: "vertex normals and face data only on mesh change",
        scene: "bunny, flat",
        with_ms,
        without_ms,
    });

    let three_panels = |with_hidden: bool| {
        for mode in ShadingMode::RASTERIZED {
            let options = ShadingOptions {
                mode,
                ..scene.shading
            };
            cpu_frame(&scene, &prepared, &options, true);
        }
        if with_hidden {
            let options = ShadingOptions {
                mode: ShadingMode::Phong,
                ..scene.shading
            };
            cpu_frame(&scene, &prepared, &options, true);
        }
    };
    let with_ms = timer.median_ms(|| three_panels(false))?;
    let without_ms = timer.median_ms(|| three_panels(true))?;
    timer.push(SkipRow {
        skip: "hidden panels not rendered",
        scene: "bunny, 3 panels shown, a hidden 4th (Phong)",
        with_ms,
        without_ms,
    });

    if let Some(gpu) = gpu.filter(|g| g.is_gpu()) {
        gpu.set_mesh(&prepared);
        let mut frame = |upload: bool| {
            if upload {
                gpu.set_mesh(&prepared);
            }
            std::hint::black_box(gpu.render(&scene, &prepared, &phong, SIZE, SIZE).ok());
        };
        let with_ms = timer.median_ms(|| frame(false))?;
        let without_ms = timer.median_ms(|| frame(true))?;
        timer.push(SkipRow {
            skip: "GPU buffers only on mesh change",
            scene: "bunny, Phong, GPU incl. read-back",
            with_ms,
            without_ms,
        });
    }
    Ok(timer.rows)
}

/// The skips as a Markdown section.
#[must_use]
pub fn markdown(rows: &[SkipRow]) -> String {
    if rows.is_empty() {
        return "\n## What each skip saves\n\nNot timed in this run (the viewer's Benchmark \
                window times the sweep only; `shadelab bench` also times the skips).\n"
            .into();
    }
    let mut md = format!(
        "\n## What each skip saves ({SIZE}x{SIZE}, CPU rasterizer unless noted)\n\n\
         | skip | scene | with (ms) | without (ms) | without / with |\n|---|---|---|---|---|\n"
    );
    for r in rows {
        let _ = writeln!(
            md,
            "| {} | {} | {:.2} | {:.2} | {:.2} |",
            r.skip,
            r.scene,
            r.with_ms,
            r.without_ms,
            r.without_ms / r.with_ms
        );
    }
    md.push_str(
        "\nNot timed: no redraw when nothing changes (the viewer repaints only on input, \
         so an idle window costs no frames at all).\n",
    );
    md
}
