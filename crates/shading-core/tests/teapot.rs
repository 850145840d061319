//! The teapot's reference and convergence: its patches tessellated at
//! `PATCH_REFERENCE_TESSELLATION` with exact normals are the patch surface to within half a
//! code, and Phong's error against that reference falls as the tessellation grows.

use std::path::Path;

use shading_core::color::encode;
use shading_core::metrics::interior_mask;
use shading_core::normals::NormalWeighting;
use shading_core::raster::Framebuffer;
use shading_core::render::{PreparedMesh, render_cpu};
use shading_core::scene::Scene;
use shading_core::shading::{ShadingMode, ShadingOptions};

const SIZE: u32 = 512;

fn teapot_scene(tessellation: u32, normals: NormalWeighting) -> Scene {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/scenes/teapot.toml");
    let mut scene = Scene::load(&path).unwrap();
    scene.mesh.tessellation = tessellation;
    scene.mesh.normals = Some(normals);
    scene
}

fn render(scene: &Scene, mode: ShadingMode) -> Framebuffer {
    let prepared = PreparedMesh::new(scene).unwrap();
    let options = ShadingOptions {
        mode,
        ..scene.shading
    };
    render_cpu(scene, &prepared, &options, SIZE, SIZE).unwrap()
}

/// The largest and the RMS difference of two renders, in encoded 8-bit codes before
/// quantization, over the pixels interior to both and, with `same_surface`, where both see
/// the same surface (depths within 1e-4: not the body in one and the handle in the other).
fn difference(a: &Framebuffer, b: &Framebuffer, scene: &Scene, same_surface: bool) -> (f64, f64) {
    let (ma, mb) = (
        interior_mask(&a.coverage_mask(), SIZE, SIZE),
        interior_mask(&b.coverage_mask(), SIZE, SIZE),
    );
    let (mut max, mut sum, mut n) = (0.0f64, 0.0f64, 0usize);
    for i in 0..ma.len() {
        if !(ma[i] && mb[i]) || (same_surface && (a.depth[i] - b.depth[i]).abs() > 1e-4) {
            continue;
        }
        for c in 0..3 {
            let code =
                |fb: &Framebuffer| f64::from(encode(fb.color[i][c], scene.lighting.gamma)) * 255.0;
            let d = (code(a) - code(b)).abs();
            max = max.max(d);
            sum += d * d;
        }
        n += 1;
    }
    assert!(n > 10_000, "only {n} pixels compared");
    (max, (sum / (3 * n) as f64).sqrt())
}

/// The reference ray-casts the patches (Newton's method to 1e-12 in the patch
/// parameters), so it is exact up to float rounding. Independent evidence: Phong shading
/// of ever finer tessellations with exact vertex normals converges to it, at second order,
/// to under a tenth of a code RMS and under one code anywhere both see the same surface.
#[test]
fn fine_tessellations_converge_to_the_patch_reference() {
    let scene = teapot_scene(8, NormalWeighting::Analytic);
    let reference = render(&scene, ShadingMode::Reference);
    let phong = |n| {
        render(
            &teapot_scene(n, NormalWeighting::Analytic),
            ShadingMode::Phong,
        )
    };
    let (max_64, rms_64) = difference(&phong(64), &reference, &scene, true);
    let (max_128, rms_128) = difference(&phong(128), &reference, &scene, true);
    assert!(
        rms_128 < 0.02 && max_128 < 1.0,
        "N=128: rms {rms_128} max {max_128}"
    );
    assert!(rms_64 / rms_128 > 2.5, "order: rms {rms_64} -> {rms_128}");
    assert!(max_128 < max_64, "max {max_64} -> {max_128}");
}

/// The order: as the tessellation grows, Phong's error against the patch surface
/// falls, with exact normals and with averaged ones, and faster than first order.
#[test]
fn phong_error_falls_as_the_tessellation_grows() {
    let scene = teapot_scene(8, NormalWeighting::Analytic);
    let reference = render(&scene, ShadingMode::Reference);
    for normals in [NormalWeighting::Analytic, NormalWeighting::Area] {
        let rms: Vec<f64> = [4, 8, 16, 32]
            .into_iter()
            .map(|n| {
                difference(
                    &render(&teapot_scene(n, normals), ShadingMode::Phong),
                    &reference,
                    &scene,
                    true,
                )
                .1
            })
            .collect();
        for pair in rms.windows(2) {
            assert!(pair[1] < pair[0] / 2.0, "{normals:?}: {rms:?}");
        }
    }
    // Exact normals beat averaged ones on the same triangles: what is left is the
    // triangles' own error.
    let at = |normals| {
        difference(
            &render(&teapot_scene(16, normals), ShadingMode::Phong),
            &reference,
            &scene,
            true,
        )
        .1
    };
    assert!(at(NormalWeighting::Analytic) < at(NormalWeighting::Area));
}
