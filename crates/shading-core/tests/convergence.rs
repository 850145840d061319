//! Accuracy against the analytic sphere: as the icosphere is subdivided, flat shading's
//! interior error falls about as h (first order) and Gouraud's and Phong's about as h^2
//! (second order), and Phong is more accurate than Gouraud on the same mesh.

use std::path::Path;

use shading_core::metrics::{compare, interior_mask};
use shading_core::normals::NormalWeighting;
use shading_core::render::{PreparedMesh, render_cpu};
use shading_core::scene::{MeshKind, Scene};
use shading_core::shading::{ShadingMode, ShadingOptions};

const SIZE: u32 = 256;

fn scene(level: u32) -> Scene {
    let mut scene = Scene::from_toml_str("", Path::new("convergence.toml")).unwrap();
    scene.mesh.kind = MeshKind::Icosphere;
    scene.mesh.subdivisions = level;
    scene.material.shininess = 16.0;
    // Max's weights give the exact normal at every vertex of a sphere; the other weightings
    // add an O(h) vertex-normal error on the icosphere's irregular valences, which would
    // hide the interpolation's own order.
    scene.mesh.normals = Some(NormalWeighting::Max);
    scene
}

/// Interior RMSE of `mode` against the reference, in linear light scaled to 0..255 (before
/// 8-bit quantization, whose 0.29-code floor would otherwise flatten the finest levels),
/// and in 8-bit sRGB codes.
fn rmse(level: u32, mode: ShadingMode) -> (f64, f64) {
    let scene = scene(level);
    let prepared = PreparedMesh::new(&scene).unwrap();
    let render = |mode| {
        let options = ShadingOptions {
            mode,
            ..scene.shading
        };
        render_cpu(&scene, &prepared, &options, SIZE, SIZE).unwrap()
    };
    let (test, reference) = (render(mode), render(ShadingMode::Reference));
    let coverage = |fb: &shading_core::raster::Framebuffer| {
        fb.triangle
            .iter()
            .map(|t| *t != shading_core::raster::NO_TRIANGLE)
            .collect::<Vec<_>>()
    };
    let (test_coverage, reference_coverage) = (coverage(&test), coverage(&reference));
    let both: Vec<bool> = test_coverage
        .iter()
        .zip(&reference_coverage)
        .map(|(a, b)| *a && *b)
        .collect();
    let interior = interior_mask(&both, SIZE, SIZE);
    // The order is measured away from the silhouette: near it the view is grazing and the
    // O(h^2) gap between chord and sphere turns into a much larger lateral shift, which
    // belongs to the silhouette error (measured apart), not to the shading's convergence.
    let disc_radius =
        (reference_coverage.iter().filter(|c| **c).count() as f32 / std::f32::consts::PI).sqrt();
    let centre = 0.5 * SIZE as f32;
    let away_from_silhouette = |i: usize| {
        let (x, y) = (
            (i as u32 % SIZE) as f32 + 0.5,
            (i as u32 / SIZE) as f32 + 0.5,
        );
        ((x - centre).powi(2) + (y - centre).powi(2)).sqrt() < 0.8 * disc_radius
    };
    let (mut sum, mut n) = (0.0f64, 0usize);
    for i in (0..interior.len()).filter(|i| interior[*i] && away_from_silhouette(*i)) {
        let d = (test.color[i] - reference.color[i]) * 255.0;
        sum += f64::from(d.length_squared());
        n += 3;
    }
    let encoded = compare(
        &test.to_rgb8(scene.lighting.gamma, scene.image.background),
        &test_coverage,
        &reference.to_rgb8(scene.lighting.gamma, scene.image.background),
        &reference_coverage,
    );
    ((sum / n as f64).sqrt(), encoded.interior.rmse)
}

/// Least-squares slope of log(error) against log(h), with h halving per level.
fn order(errors: &[f64]) -> f64 {
    let points: Vec<(f64, f64)> = errors
        .iter()
        .enumerate()
        .map(|(i, e)| ((0.5f64).powi(i as i32).ln(), e.ln()))
        .collect();
    let n = points.len() as f64;
    let (sx, sy) = points
        .iter()
        .fold((0.0, 0.0), |(a, b), (x, y)| (a + x, b + y));
    let (mx, my) = (sx / n, sy / n);
    let num: f64 = points.iter().map(|(x, y)| (x - mx) * (y - my)).sum();
    let den: f64 = points.iter().map(|(x, _)| (x - mx).powi(2)).sum();
    num / den
}

#[test]
fn flat_is_first_order_and_gouraud_and_phong_second_order() {
    // Levels 3 to 6 (1280 to 81920 triangles): past level 2 the highlight is resolved by
    // the vertices, and Gouraud is in its asymptotic regime.
    let levels = 3..7;
    let measure = |mode| levels.clone().map(|l| rmse(l, mode)).collect::<Vec<_>>();
    let (flat, gouraud, phong) = (
        measure(ShadingMode::Flat),
        measure(ShadingMode::Gouraud),
        measure(ShadingMode::Phong),
    );
    println!(
        "8-bit sRGB RMSE: flat {:.3?}",
        flat.iter().map(|e| e.1).collect::<Vec<_>>()
    );
    println!(
        "8-bit sRGB RMSE: gouraud {:.3?}",
        gouraud.iter().map(|e| e.1).collect::<Vec<_>>()
    );
    println!(
        "8-bit sRGB RMSE: phong {:.3?}",
        phong.iter().map(|e| e.1).collect::<Vec<_>>()
    );
    let linear = |v: Vec<(f64, f64)>| v.iter().map(|e| e.0).collect::<Vec<_>>();
    let (flat, gouraud, phong) = (linear(flat), linear(gouraud), linear(phong));
    let (of, og, op) = (order(&flat), order(&gouraud), order(&phong));
    println!(
        "flat {flat:.3?} order {of:.2}\ngouraud {gouraud:.3?} order {og:.2}\nphong {phong:.3?} order {op:.2}"
    );
    assert!((0.8..1.2).contains(&of), "flat order {of:.2}: {flat:?}");
    assert!(
        (1.6..2.4).contains(&og),
        "gouraud order {og:.2}: {gouraud:?}"
    );
    assert!((1.7..2.3).contains(&op), "phong order {op:.2}: {phong:?}");
    for i in 0..flat.len() {
        assert!(
            phong[i] < gouraud[i],
            "level {}: phong {} >= gouraud {}",
            i + 3,
            phong[i],
            gouraud[i]
        );
        assert!(
            gouraud[i] < flat[i],
            "level {}: gouraud {} >= flat {}",
            i + 3,
            gouraud[i],
            flat[i]
        );
    }
}
