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
    /// Times `frame(true)` (with the skip) and `frame(false)` (without it) in turns, a
    /// warm-up frame of each and then `frames` of each, the order of the two swapped every
    /// turn, so that a slow spell of the machine or a cold start slows both; records the
    /// medians as the row of `skip` on `scene`. [`Stopped`] as soon as `keep_going` says so.
    fn time_both(
        &mut self,
        skip: &'static str,
        scene: &'static str,
        mut frame: impl FnMut(bool),
    ) -> Result<(), Stopped> {
        let mut times = [
            Vec::with_capacity(self.frames),
            Vec::with_capacity(self.frames),
        ];
        for k in 0..=self.frames {
            for with in [k % 2 == 0, k % 2 == 1] {
                if (self.keep_going)(None).is_break() {
                    return Err(Stopped);
                }
                let start = Instant::now();
                frame(with);
                if k > 0 {
                    times[usize::from(with)].push(start.elapsed().as_secs_f64() * 1000.0);
                }
            }
        }
        let [without_ms, with_ms] = times.map(|mut t| {
            t.sort_by(f64::total_cmp);
            t[t.len() / 2]
        });
        let row = SkipRow {
            skip,
            scene,
            with_ms,
            without_ms,
        };
        let _ = (self.keep_going)(Some(&row));
        self.rows.push(row);
        Ok(())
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
    let mut both_ways = |skip, name, scene: &Scene, options: &ShadingOptions| {
        timer.time_both(skip, name, |with| {
            cpu_frame(scene, &prepared, options, with)
        })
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
    timer.time_both("back-face culling", "bunny, Phong", |with| {
        let options = if with { &phong } else { &no_cull };
        cpu_frame(&scene, &prepared, options, true);
    })?;

    let flat = ShadingOptions {
        mode: ShadingMode::Flat,
        ..scene.shading
    };
    timer.time_both(
        "vertex normals and face data only on mesh change",
        "bunny, flat",
        |with| {
            if with {
                cpu_frame(&scene, &prepared, &flat, true);
            } else {
                let rebuilt =
                    PreparedMesh::from_mesh(prepared.mesh.clone(), &mut Vec::new(), &scene);
                cpu_frame(&scene, &rebuilt, &flat, true);
            }
        },
    )?;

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
    timer.time_both(
        "hidden panels not rendered",
        "bunny, 3 panels shown, a hidden 4th (Phong)",
        |with| three_panels(!with),
    )?;

    if let Some(gpu) = gpu.filter(|g| g.is_gpu()) {
        gpu.set_mesh(&prepared);
        let mut frame = |upload: bool| {
            if upload {
                gpu.set_mesh(&prepared);
            }
            std::hint::black_box(gpu.render(&scene, &prepared, &phong, SIZE, SIZE).ok());
        };
        timer.time_both(
            "GPU buffers only on mesh change",
            "bunny, Phong, GPU incl. read-back",
            |with| frame(!with),
        )?;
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
