//! `shadelab bench`: run time against error. A sweep over mesh (icosphere, UV sphere,
//! torus) x tessellation level x shading mode x renderer x resolution; each configuration
//! is timed (median of repeated frames after a warm-up; wall time including the read-back,
//! which synchronizes with the device) and scored against the analytic reference.

use std::fmt::Write as _;
use std::path::Path;
use std::time::Instant;

use anyhow::{Context, Result};
use shading_core::metrics::{compare, flip_mean};
use shading_core::raster::NO_TRIANGLE;
use shading_core::render::{PreparedMesh, render_cpu};
use shading_core::scene::{MeshKind, Scene};
use shading_core::shading::{ShadingMode, ShadingOptions};

use crate::backend::{Backend, RendererChoice};
use crate::png_file::write_atomically;

/// One measured configuration.
#[derive(Clone, Debug)]
pub struct Row {
    pub mesh: &'static str,
    pub mode: ShadingMode,
    pub renderer: &'static str,
    pub level: u32,
    pub triangles: usize,
    /// Mean edge length of the triangles (world units), for the convergence fit.
    pub edge: f64,
    pub width: u32,
    pub height: u32,
    pub time_ms: f64,
    pub rmse: f64,
    pub max_err: u8,
    pub flip_mean: f32,
    pub silhouette_px: usize,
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

/// Runs the sweep; `progress` is told each finished configuration.
pub fn run(
    quick: bool,
    mut progress: impl FnMut(usize, usize, &Row),
) -> Result<(Vec<Row>, String)> {
    let meshes = [
        ("icosphere", MeshKind::Icosphere),
        ("uv-sphere", MeshKind::UvSphere),
        ("torus", MeshKind::Torus),
    ];
    let sizes: &[u32] = if quick { &[256] } else { &[256, 512] };
    let frames = if quick { 3 } else { 7 };
    let mut backends = vec![("cpu", Backend::new(RendererChoice::Cpu)?)];
    let gpu = Backend::new(RendererChoice::Auto)?;
    let gpu_name = gpu.description.clone();
    if gpu.is_gpu() {
        backends.push(("gpu", gpu));
    }
    let total = meshes.len() * 5 * 3 * backends.len() * sizes.len();
    let mut rows = Vec::with_capacity(total);
    for (mesh_name, kind) in meshes {
        for level in 0..5 {
            let scene = scene_for(kind, level);
            let prepared = PreparedMesh::new(&scene).map_err(|e| anyhow::anyhow!("{e}"))?;
            let edge = mean_edge(&prepared);
            for &size in sizes {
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
                    for (renderer, backend) in &mut backends {
                        backend.set_mesh(&prepared);
                        let mut image = backend.render(&scene, &prepared, &options, size, size)?;
                        let mut times = Vec::with_capacity(frames);
                        for _ in 0..frames {
                            let start = Instant::now();
                            image = backend.render(&scene, &prepared, &options, size, size)?;
                            times.push(start.elapsed().as_secs_f64() * 1000.0);
                        }
                        let c = compare(&image, &coverage, &reference, &reference_coverage);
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
                            flip_mean: flip_mean(&image, &reference),
                            silhouette_px: c.coverage_mismatch,
                        };
                        progress(rows.len() + 1, total, &row);
                        rows.push(row);
                    }
                }
            }
        }
    }
    Ok((rows, gpu_name))
}

/// Least-squares slope of log(rmse) against log(edge length) for one mode's rows.
#[must_use]
pub fn convergence_order(
    rows: &[Row],
    mesh: &str,
    mode: ShadingMode,
    renderer: &str,
) -> Option<f64> {
    let points: Vec<(f64, f64)> = rows
        .iter()
        .filter(|r| {
            r.mesh == mesh
                && r.mode == mode
                && r.renderer == renderer
                && r.width == 256
                && r.rmse > 0.0
        })
        .map(|r| (r.edge.ln(), r.rmse.ln()))
        .collect();
    if points.len() < 3 {
        return None;
    }
    let n = points.len() as f64;
    let (mx, my) = (
        points.iter().map(|p| p.0).sum::<f64>() / n,
        points.iter().map(|p| p.1).sum::<f64>() / n,
    );
    let num: f64 = points.iter().map(|(x, y)| (x - mx) * (y - my)).sum();
    let den: f64 = points.iter().map(|(x, _)| (x - mx).powi(2)).sum();
    Some(num / den)
}

/// Writes `bench.csv` and `bench.md` into `dir` (created if missing; existing files are
/// replaced only with `force`).
pub fn write(dir: &Path, rows: &[Row], renderer_note: &str, force: bool) -> Result<Vec<String>> {
    std::fs::create_dir_all(dir).with_context(|| format!("{}: cannot create", dir.display()))?;
    let mut csv = String::from(
        "mesh,mode,renderer,level,triangles,width,height,time_ms,rmse,max_err,flip_mean,silhouette_px\n",
    );
    let mut md = format!(
        "# shadelab bench\n\nRenderers: CPU rasterizer; {renderer_note}.\n\n| mesh | mode | renderer | level | triangles | size | time (ms) | RMSE | max | FLIP | silhouette px |\n|---|---|---|---|---|---|---|---|---|---|---|\n"
    );
    for r in rows {
        let mode = r.mode.label().to_lowercase();
        let _ = writeln!(
            csv,
            "{},{mode},{},{},{},{},{},{:.3},{:.3},{},{:.4},{}",
            r.mesh,
            r.renderer,
            r.level,
            r.triangles,
            r.width,
            r.height,
            r.time_ms,
            r.rmse,
            r.max_err,
            r.flip_mean,
            r.silhouette_px
        );
        let _ = writeln!(
            md,
            "| {} | {mode} | {} | {} | {} | {}x{} | {:.2} | {:.3} | {} | {:.4} | {} |",
            r.mesh,
            r.renderer,
            r.level,
            r.triangles,
            r.width,
            r.height,
            r.time_ms,
            r.rmse,
            r.max_err,
            r.flip_mean,
            r.silhouette_px
        );
    }
    let mut orders = Vec::new();
    md.push_str("\n## Convergence order (slope of log RMSE against log edge length, 256x256)\n\n| mesh | renderer | flat | Gouraud | Phong |\n|---|---|---|---|---|\n");
    for mesh in ["icosphere", "uv-sphere", "torus"] {
        for renderer in ["cpu", "gpu"] {
            let order = |m| {
                convergence_order(rows, mesh, m, renderer)
                    .map_or("-".to_string(), |o| format!("{o:.2}"))
            };
            let (f, g, p) = (
                order(ShadingMode::Flat),
                order(ShadingMode::Gouraud),
                order(ShadingMode::Phong),
            );
            if f == "-" {
                continue;
            }
            orders.push(format!(
                "{mesh} {renderer}: flat {f}, Gouraud {g}, Phong {p}"
            ));
            let _ = writeln!(md, "| {mesh} | {renderer} | {f} | {g} | {p} |");
        }
    }
    write_atomically(&dir.join("bench.csv"), csv.as_bytes(), force)?;
    write_atomically(&dir.join("bench.md"), md.as_bytes(), force)?;
    Ok(orders)
}
