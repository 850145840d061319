//! What the criterion benches share: one output folder, a generated one-million-triangle
//! mesh, and the ratios printed at the end of a run from criterion's own estimates (both
//! sides of a ratio are measured in the same run, on the same machine).

#![allow(dead_code)] // each bench uses its own part

use std::path::PathBuf;
use std::sync::OnceLock;
use std::time::SystemTime;

use criterion::Criterion;
use shading_core::glam::Vec3;
use shading_core::mesh::Mesh;
use shading_core::scene::{MeshKind, Scene};

/// Where criterion writes its estimates (and where the ratios are read back from).
fn output_dir() -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .map_or_else(
            || PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("target"),
            PathBuf::from,
        )
        .join("criterion")
}

/// When this run started: estimates older than this are another run's.
static STARTED: OnceLock<SystemTime> = OnceLock::new();

/// Criterion with short runs (the slowest benches take a second a frame on two cores).
#[must_use]
pub fn criterion() -> Criterion {
    STARTED.get_or_init(SystemTime::now);
    Criterion::default()
        .output_directory(&output_dir())
        .sample_size(10)
        .warm_up_time(std::time::Duration::from_millis(500))
        .measurement_time(std::time::Duration::from_secs(2))
        .configure_from_args()
}

/// The median time in nanoseconds criterion measured for `group/id` in this run (`None`
/// when it was not measured in this run, e.g. filtered out: its file is older).
#[must_use]
pub fn median_ns(group: &str, id: &str) -> Option<f64> {
    let path = output_dir().join(group).join(id).join("new/estimates.json");
    let written = std::fs::metadata(&path).ok()?.modified().ok()?;
    if written < *STARTED.get()? {
        return None;
    }
    let json: serde_json::Value = serde_json::from_slice(&std::fs::read(path).ok()?).ok()?;
    json["median"]["point_estimate"].as_f64()
}

/// Prints `numerator / denominator` of two medians of this run, or why it cannot.
pub fn print_ratio(label: &str, numerator: (&str, &str), denominator: (&str, &str)) {
    match (
        median_ns(numerator.0, numerator.1),
        median_ns(denominator.0, denominator.1),
    ) {
        (Some(a), Some(b)) => println!(
            "ratio {label}: {:.2} ({:.3} ms / {:.3} ms)",
            a / b,
            a / 1e6,
            b / 1e6
        ),
        _ => println!("ratio {label}: not measured in this run"),
    }
}

/// A bumpy height field of `n` x `n` quads, each split into two triangles: 2 n^2
/// triangles (n = 708 gives 1,002,528), every vertex shared by up to six of them, with
/// varied triangle shapes so that the weightings differ.
#[must_use]
pub fn height_field(n: u32) -> Mesh {
    let side = n + 1;
    let mut positions = Vec::with_capacity((side * side) as usize);
    for j in 0..side {
        for i in 0..side {
            let (u, v) = (i as f32 / n as f32, j as f32 / n as f32);
            let z = 0.05 * (13.0 * u).sin() * (7.0 * v).cos() + 0.02 * (41.0 * (u + v)).sin();
            positions.push(Vec3::new(u * 2.0 - 1.0, v * 2.0 - 1.0, z));
        }
    }
    let mut polygons = Vec::with_capacity((2 * n * n) as usize);
    for j in 0..n {
        for i in 0..n {
            let a = j * side + i;
            let (b, c, d) = (a + 1, a + side + 1, a + side);
            polygons.push(vec![a, b, c]);
            polygons.push(vec![a, c, d]);
        }
    }
    Mesh::from_polygons(positions, &polygons, None)
}

/// `mesh` as OBJ text (positions and faces only).
#[must_use]
pub fn to_obj(mesh: &Mesh) -> String {
    use std::fmt::Write as _;
    let mut text = String::with_capacity(mesh.positions.len() * 40 + mesh.triangle_count() * 24);
    for p in &mesh.positions {
        let _ = writeln!(text, "v {} {} {}", p.x, p.y, p.z);
    }
    for t in &mesh.triangle_corners {
        let [a, b, c] = t.map(|k| mesh.corner_positions[k as usize] + 1);
        let _ = writeln!(text, "f {a} {b} {c}");
    }
    text
}

/// The rasterizer benches' two meshes: the icosphere at level 5 (20,480 triangles) and the
/// Stanford bunny scene.
#[must_use]
pub fn icosphere_and_bunny() -> Vec<(&'static str, Scene)> {
    let mut icosphere = Scene::default();
    icosphere.mesh.kind = MeshKind::Icosphere;
    icosphere.mesh.subdivisions = 5;
    let bunny_path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/scenes/bunny.toml");
    let bunny = Scene::load(&bunny_path).expect("assets/scenes/bunny.toml");
    vec![("icosphere", icosphere), ("bunny", bunny)]
}
