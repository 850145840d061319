//! `shadelab bench`: run time against error. A sweep over mesh (icosphere, UV sphere,
//! torus) x tessellation level x shading mode x renderer x resolution; each configuration
//! is timed (median of repeated frames after a warm-up, the renderers taking turns frame by
//! frame; wall time including the read-back,
//! which synchronizes with the device) and scored against the analytic reference.
//! `results` holds the rows and their fits, `plot` draws the error-against-time plot,
//! `skips` times what each skip saves.

pub mod plot;
pub mod results;
pub mod skips;

pub use results::{
    ErrorMeasure, LEVELS, MESHES, Row, convergence_order, order_lines, pareto_front,
};

use std::fmt::Write as _;
use std::ops::ControlFlow;
use std::path::Path;
use std::time::Instant;

use anyhow::{Context, Result};
use shading_core::metrics::{compare, far_from_silhouette, flip_mean, linear_rmse};
use shading_core::raster::NO_TRIANGLE;
use shading_core::render::{PreparedMesh, render_cpu};
use shading_core::scene::{MeshKind, Scene};
use shading_core::shading::{ShadingMode, ShadingOptions};

use crate::atomic_file::write_atomically;
use crate::backend::{Backend, RendererChoice};

/// The sweep's resolutions, each with the frames timed per configuration there, and the
/// frames per measurement of the skips. The full sweep times more frames the smaller the
/// image: a frame at 256x256 takes a millisecond or two, short enough for one slow spell
/// of a shared machine to move a median of 7.
#[must_use]
pub fn sweep_settings(quick: bool) -> (&'static [(u32, usize)], usize) {
    if quick {
        (&[(256, 3)], 3)
    } else {
        (&[(256, 28), (512, 14), (1024, 7)], 7)
    }
}

/// How many configurations the sweep measures.
#[must_use]
pub fn sweep_size(quick: bool, with_gpu: bool) -> usize {
    MESHES.len() * LEVELS as usize * 3 * (1 + usize::from(with_gpu)) * sweep_settings(quick).0.len()
}

/// The scene of one mesh at one tessellation level (levels 0 to 4).
fn scene_for(mesh: MeshKind, level: u32) -> Scene {
    let mut scene = Scene::default();
    scene.mesh.kind = mesh;
    scene.mesh.normals = Some(shading_core::normals::NormalWeighting::Max);
    match mesh {
        MeshKind::Icosphere => scene.mesh.subdivisions = level + 1,
        MeshKind::UvSphere => {
            scene.mesh.stacks = 4 << level;
            scene.mesh.slices = 8 << level;
        }
        _ => {
            scene.mesh.major_segments = 8 << level;
            scene.mesh.minor_segments = 4 << level;
            scene.camera.eye = shading_core::glam::Vec3::new(0.0, 2.0, 2.8);
        }
    }
    scene.material.shininess = 16.0;
    scene
}

fn mean_edge(prepared: &PreparedMesh) -> f64 {
    let m = &prepared.render_mesh;
    let mut sum = 0.0f64;
    for t in &m.triangles {
        for k in 0..3 {
            sum += f64::from(
                m.positions[t[k] as usize].distance(m.positions[t[(k + 1) % 3] as usize]),
            );
        }
    }
    sum / (3 * m.triangles.len().max(1)) as f64
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Where [`run_all`] is, for its progress callback.
pub enum Step<'a> {
    /// Configuration `done` of `total` of the sweep is measured.
    Configuration {
        done: usize,
        total: usize,
        row: &'a Row,
    },
    /// A frame of the skips is about to be timed.
    SkipFrame,
    /// A skip is timed.
    Skip(&'a skips::SkipRow),
}

/// Runs the sweep and then the skips: everything `shadelab bench` writes. `progress` is
/// told each step and may stop the run there (an error then: nothing is returned).
pub fn run_all(
    quick: bool,
    mut progress: impl FnMut(Step<'_>) -> ControlFlow<()>,
) -> Result<Report> {
    let mut stopped = None;
    let (rows, renderer_note, mut gpu) = run(quick, |done, total, row| {
        let flow = progress(Step::Configuration { done, total, row });
        if flow.is_break() {
            stopped = Some(total);
        }
        flow
    })?;
    if let Some(total) = stopped {
        anyhow::bail!(
            "stopped after {} of {total} configurations; nothing was written",
            rows.len()
        );
    }
    let skips = skips::run(sweep_settings(quick).1, gpu.as_mut(), &mut |timed| {
        progress(timed.map_or(Step::SkipFrame, Step::Skip))
    })?;
    Ok(Report {
        rows,
        renderer_note,
        skips,
    })
}

/// Runs the sweep; `progress` is told each finished configuration and may stop the sweep
/// there (the viewer's Stop button). Returns the rows measured, the
/// GPU adapter's name (or why there is none) and the GPU backend, when there is one.
pub fn run(
    quick: bool,
    mut progress: impl FnMut(usize, usize, &Row) -> ControlFlow<()>,
) -> Result<(Vec<Row>, String, Option<Backend>)> {
    let (sizes, _) = sweep_settings(quick);
    let mut backends = vec![("cpu", Backend::new(RendererChoice::Cpu)?)];
    let gpu = Backend::new(RendererChoice::Auto)?;
    let gpu_name = gpu.description.clone();
    if gpu.is_gpu() {
        backends.push(("gpu", gpu));
    }
    let total = sweep_size(quick, backends.len() > 1);
    let mut rows = Vec::with_capacity(total);
    'sweep: for (mesh_name, kind) in MESHES {
        for level in 0..LEVELS {
            let scene = scene_for(kind, level);
            let prepared = PreparedMesh::new(&scene).map_err(|e| anyhow::anyhow!("{e}"))?;
            let edge = mean_edge(&prepared);
            for &(size, frames) in sizes {
                let reference_fb = render_cpu(
                    &scene,
                    &prepared,
                    &ShadingOptions {
                        mode: ShadingMode::Reference,
                        ..scene.shading
                    },
                    size,
                    size,
                )?;
                let reference = reference_fb.to_rgb8(scene.lighting.gamma, scene.image.background);
                let reference_coverage: Vec<bool> = reference_fb
                    .triangle
                    .iter()
                    .map(|t| *t != NO_TRIANGLE)
                    .collect();
                for mode in ShadingMode::RASTERIZED {
                    let options = ShadingOptions {
                        mode,
                        ..scene.shading
                    };
                    // Coverage from the CPU render (the GPU covers the same pixels, see the
                    // agreement test), so that silhouette mismatch is counted the same way.
                    let cpu_fb = render_cpu(&scene, &prepared, &options, size, size)?;
                    let coverage: Vec<bool> =
                        cpu_fb.triangle.iter().map(|t| *t != NO_TRIANGLE).collect();
                    let both: Vec<bool> = coverage
                        .iter()
                        .zip(&reference_coverage)
                        .map(|(a, b)| *a && *b)
                        .collect();
                    let far = far_from_silhouette(&both, size, size, size / 10);
                    let cpu_rmse_linear = linear_rmse(&cpu_fb, &reference_fb, &far);
                    // The renderers' frames interleaved, after a warm-up frame of each: a
                    // slow spell of a shared machine slows both alike, not one of them.
                    let mut images = Vec::with_capacity(backends.len());
                    for (_, backend) in &mut backends {
                        backend.set_mesh(&prepared);
                        images.push(backend.render(&scene, &prepared, &options, size, size)?);
                    }
                    let mut times = vec![Vec::with_capacity(frames); backends.len()];
                    let mut pass_times = vec![Vec::with_capacity(frames); backends.len()];
                    for _ in 0..frames {
                        for (k, (_, backend)) in backends.iter_mut().enumerate() {
                            let start = Instant::now();
                            images[k] = backend.render(&scene, &prepared, &options, size, size)?;
                            times[k].push(start.elapsed().as_secs_f64() * 1000.0);
                            pass_times[k].extend(backend.last_gpu_pass_ms());
                        }
                    }
                    for (((renderer, _), image), (times, pass_times)) in backends
                        .iter()
                        .zip(&images)
                        .zip(times.into_iter().zip(pass_times))
                    {
                        let c = compare(image, &coverage, &reference, &reference_coverage);
                        let row = Row {
                            mesh: mesh_name,
                            mode,
                            renderer,
                            level,
                            triangles: prepared.render_mesh.triangle_count(),
                            edge,
                            width: size,
                            height: size,
                            time_ms: median(times),
                            rmse: c.interior.rmse,
                            max_err: c.interior.max_err,
                            flip_mean: flip_mean(image, &reference),
                            silhouette_px: c.coverage_mismatch,
                            gpu_pass_ms: (!pass_times.is_empty()).then(|| median(pass_times)),
                            rmse_linear: if *renderer == "cpu" {
                                cpu_rmse_linear
                            } else {
                                None
                            },
                        };
                        let flow = progress(rows.len() + 1, total, &row);
                        rows.push(row);
                        if flow.is_break() {
                            break 'sweep;
                        }
                    }
                }
            }
        }
    }
    let gpu = backends
        .into_iter()
        .find(|(name, _)| *name == "gpu")
        .map(|(_, b)| b);
    Ok((rows, gpu_name, gpu))
}

/// Everything one `shadelab bench` run measured.
pub struct Report {
    pub rows: Vec<Row>,
    /// The GPU adapter, or why there is none.
    pub renderer_note: String,
    pub skips: Vec<skips::SkipRow>,
}

/// The files [`write()`] writes.
pub const OUTPUT_FILES: [&str; 4] = ["bench.csv", "bench.md", "bench.png", "skips.csv"];

fn fmt_order(o: Option<f64>) -> String {
    o.map_or("-".to_string(), |o| format!("{o:.2}"))
}

/// Writes `bench.csv`, `bench.md`, `bench.png` and (when the skips were timed) `skips.csv`
/// into `dir` (created if missing; existing
/// files are replaced only with `force`). Returns the convergence-order lines to print.
pub fn write(dir: &Path, report: &Report, force: bool) -> Result<Vec<String>> {
    std::fs::create_dir_all(dir).with_context(|| format!("{}: cannot create", dir.display()))?;
    // All or nothing: refuse before writing any file if one of them exists.
    for name in OUTPUT_FILES {
        let path = dir.join(name);
        if !force && path.exists() {
            anyhow::bail!(
                "{}: already exists (use --force to overwrite)",
                path.display()
            );
        }
    }
    let rows = &report.rows;
    let mut csv = String::from(
        "mesh,mode,renderer,level,triangles,width,height,time_ms,rmse,max_err,flip_mean,silhouette_px,rmse_linear,gpu_pass_ms\n",
    );
    let mut md = format!(
        "# shadelab bench\n\nRenderers: CPU rasterizer; {}.\n\n![error against time](bench.png)\n\n\
         RMSE and max are interior errors in 8-bit sRGB codes; linear RMSE is in linear light \
         (0..255) before quantization, far from the silhouette, on the CPU rasterizer's float \
         framebuffer. Time is the median wall time of a frame including the read-back; GPU \
         pass is the GPU's own time for the render pass (timestamp queries), where the \
         adapter has them.\n\n\
         | mesh | mode | renderer | level | triangles | width | height | time (ms) | RMSE | max | FLIP | silhouette px | linear RMSE | GPU pass (ms) |\n\
         |---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n",
        report.renderer_note
    );
    for r in rows {
        let fields = r.fields();
        let _ = writeln!(csv, "{}", fields.join(","));
        let _ = writeln!(md, "| {} |", fields.join(" | "));
    }
    let mut printed = Vec::new();
    md.push_str(
        "\n## Convergence order\n\nSlope of log error against log mean edge length, 256x256; \
         in theory 1 for flat and 2 for Gouraud and Phong. The 8-bit orders are lower at the \
         finest levels, where the error reaches the quantization floor.\n\n\
         | mesh, renderer, error | flat | Gouraud | Phong |\n|---|---|---|---|\n",
    );
    for (label, [f, g, p]) in order_lines(rows) {
        let (f, g, p) = (fmt_order(f), fmt_order(g), fmt_order(p));
        printed.push(format!("{label}: flat {f}, Gouraud {g}, Phong {p}"));
        let _ = writeln!(md, "| {label} | {f} | {g} | {p} |");
    }
    md.push_str(&skips::markdown(&report.skips));
    let png = plot::draw(rows, &report.renderer_note)?;
    write_atomically(&dir.join("bench.csv"), csv.as_bytes(), force)?;
    write_atomically(&dir.join("bench.md"), md.as_bytes(), force)?;
    write_atomically(&dir.join("bench.png"), &png, force)?;
    let mut skip_csv = String::from("skip,scene,with_skip_ms,without_skip_ms,saved_ratio\n");
    for s in &report.skips {
        let _ = writeln!(
            skip_csv,
            "\"{}\",\"{}\",{:.3},{:.3},{:.2}",
            s.skip,
            s.scene,
            s.with_ms,
            s.without_ms,
            s.without_ms / s.with_ms
        );
    }
    if !report.skips.is_empty() {
        write_atomically(&dir.join("skips.csv"), skip_csv.as_bytes(), force)?;
    }
    Ok(printed)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(level: u32, time_ms: f64, rmse: f64) -> Row {
        Row {
            mesh: "icosphere",
            mode: ShadingMode::Phong,
            renderer: "cpu",
            level,
            triangles: 80 << (2 * level),
            edge: 0.5f64.powi(level as i32),
            width: 256,
            height: 256,
            time_ms,
            rmse,
            max_err: 1,
            flip_mean: 0.01,
            silhouette_px: 0,
            rmse_linear: Some(rmse),
            gpu_pass_ms: None,
        }
    }

    #[test]
    fn pareto_front_keeps_only_the_undominated_points_in_time_order() {
        let points = [(1.0, 9.0), (2.0, 5.0), (3.0, 6.0), (2.5, 1.0), (0.5, 20.0)];
        assert_eq!(pareto_front(&points), vec![4, 0, 1, 3]);
        assert!(pareto_front(&[]).is_empty());
    }

    #[test]
    fn convergence_order_recovers_the_slope() {
        // Error 3 h^2: order 2 exactly, over all levels and over the finest three.
        let rows: Vec<Row> = (0..5)
            .map(|l| row(l, 1.0, 3.0 * 0.25f64.powi(l as i32)))
            .collect();
        for levels in [0..=4, 2..=4] {
            let order = convergence_order(
                &rows,
                "icosphere",
                ShadingMode::Phong,
                "cpu",
                ErrorMeasure::Linear,
                levels,
            )
            .unwrap();
            assert!((order - 2.0).abs() < 1e-9, "{order}");
        }
    }

    #[test]
    fn write_is_all_or_nothing_without_force() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("bench.png"), b"someone's plot").unwrap();
        let report = Report {
            rows: vec![row(0, 1.0, 2.0)],
            renderer_note: "test".into(),
            skips: Vec::new(),
        };
        let error = write(dir.path(), &report, false).unwrap_err().to_string();
        assert!(
            error.contains("bench.png") && error.contains("--force"),
            "{error}"
        );
        assert!(!dir.path().join("bench.csv").exists(), "nothing written");
        assert_eq!(
            std::fs::read(dir.path().join("bench.png")).unwrap(),
            b"someone's plot"
        );
        // With force everything is written; without skips there is no skips.csv.
        write(dir.path(), &report, true).unwrap();
        assert!(dir.path().join("bench.csv").exists());
        assert!(!dir.path().join("skips.csv").exists());
        let md = std::fs::read_to_string(dir.path().join("bench.md")).unwrap();
        assert!(md.contains("Not timed in this run"));
    }
}
