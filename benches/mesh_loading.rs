//! OBJ loading and vertex normals on a generated one-million-triangle mesh.
//!
//! - `obj_1m/shadelab`: shading-core's `load_obj` (read, the parallel parse, every value
//!   checked, polygons triangulated) plus area-weighted vertex normals, i.e. everything
//!   between the file and a mesh ready to shade;
//! - `obj_1m/tobj`: tobj's bare parse of the same file with the same options.
//!   Target: shadelab at most 1.0x tobj.
//! - `normals_1m/<weighting>`: `build_render_mesh` for each weighting.

mod common;

use std::hint::black_box;
use std::path::Path;

use criterion::Throughput;
use shading_core::mesh::obj::{ObjOptions, load_obj};
use shading_core::normals::{NormalWeighting, build_render_mesh};
// Link the application's allocator (mimalloc, in `src/lib.rs`), so that loading and the
// normals are measured as `shadelab` runs them: with glibc's, the freshly allocated arrays
// of a one-million-triangle mesh are page faults.
use shadelab as _;

fn main() {
    let mut c = common::criterion();
    let mesh = common::height_field(708);
    let triangles = mesh.triangle_count() as u64;
    let dir = tempfile::tempdir().expect("a temporary folder for the generated OBJ");
    let path = dir.path().join("height-field-1m.obj");
    std::fs::write(&path, common::to_obj(&mesh)).expect("writing the generated OBJ");
    println!(
        "generated {} ({} triangles, {} MB)",
        path.display(),
        triangles,
        std::fs::metadata(&path).map_or(0, |m| m.len() >> 20)
    );

    let mut group = c.benchmark_group("obj_1m");
    group.throughput(Throughput::Elements(triangles));
    group.bench_function("shadelab", |b| {
        b.iter(|| {
            let (mesh, _) = load_obj(black_box(&path), &ObjOptions::default()).unwrap();
            black_box(build_render_mesh(&mesh, NormalWeighting::Area, 180.0))
        });
    });
    group.bench_function("tobj", |b| b.iter(|| black_box(tobj_bare_parse(&path))));
    group.finish();

    let mut group = c.benchmark_group("normals_1m");
    group.throughput(Throughput::Elements(triangles));
    for weighting in NormalWeighting::ALL {
        group.bench_function(format!("{weighting:?}").to_lowercase(), |b| {
            b.iter(|| black_box(build_render_mesh(black_box(&mesh), weighting, 180.0)));
        });
    }
    group.finish();
    c.final_summary();

    common::print_ratio(
        "OBJ load + validation + normals / tobj bare parse (target <= 1.0)",
        ("obj_1m", "shadelab"),
        ("obj_1m", "tobj"),
    );
}

/// What tobj alone does with the file, with the loader's own options.
fn tobj_bare_parse(path: &Path) -> usize {
    let options = tobj::LoadOptions {
        single_index: false,
        triangulate: false,
        ignore_points: true,
        ignore_lines: true,
    };
    let (models, _) = tobj::load_obj(path, &options).unwrap();
    models.iter().map(|m| m.mesh.indices.len()).sum()
}
