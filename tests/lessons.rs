//! Every lesson's artifact is really there, and its fix removes it: measured with
//! shading-core on CPU renders of the lesson scenes in `assets/scenes/`.

use std::path::Path;

use shadelab::viewer::windows::figures::{Figures, highlight_peaks_figure, perspective_figure};
use shading_core::glam::{Quat, Vec2, Vec3};
use shading_core::image::Rgb8Image;
use shading_core::mesh::procedural;
use shading_core::normal_error::{
    NORMAL_ERROR_BACKGROUND, render_normal_error, render_normal_error_shared,
};
use shading_core::normals::{NormalWeighting, vertex_normals};
use shading_core::profile::{Profile, add_edge_crossings, profile, profile_linear};
use shading_core::raster::Framebuffer;
use shading_core::raster::scanline::{ScreenPolygon, barycentric_shade_at};
use shading_core::render::{PreparedMesh, render_cpu};
use shading_core::scene::Scene;
use shading_core::shading::{Interpolation, ShadingMode, ShadingOptions};

const SIZE: u32 = 384;

fn lesson(name: &str) -> Scene {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("assets/scenes")
        .join(name);
    Scene::load(&path).unwrap_or_else(|e| panic!("{e}"))
}

fn render(scene: &Scene, mode: ShadingMode) -> (Framebuffer, Rgb8Image, PreparedMesh) {
    let prepared = PreparedMesh::new(scene).unwrap();
    let options = ShadingOptions {
        mode,
        ..scene.shading
    };
    let fb = render_cpu(scene, &prepared, &options, SIZE, SIZE).unwrap();
    let image = fb.to_rgb8(scene.lighting.gamma, scene.image.background);
    (fb, image, prepared)
}

/// A probe of the linear intensity (not quantized, not gamma-encoded), with the polygon
/// edges it crosses.
fn probe(scene: &Scene, mode: ShadingMode, start: Vec2, end: Vec2) -> Profile {
    let (fb, _, prepared) = render(scene, mode);
    let mut p = profile_linear(&fb, start, end);
    add_edge_crossings(
        &mut p,
        &prepared.render_mesh,
        scene.camera.clip_from_world(1.0),
        &fb,
    );
    p
}

/// The change of slope at sample `at`: the mean first difference over 8 samples after it
/// minus the mean over 8 samples before it (2 samples left out on each side).
fn slope_change(p: &Profile, at: f32) -> Option<f32> {
    let d = &p.first_difference;
    let at = at.round() as i64;
    let mean = |from: i64, to: i64| {
        if from < 0 || to as usize > d.len() {
            return None;
        }
        Some(d[from as usize..to as usize].iter().sum::<f32>() / (to - from) as f32)
    };
    Some(mean(at + 2, at + 10)? - mean(at - 10, at - 2)?)
}

#[test]
fn mach_bands_gouraud_slope_kinks_at_edges_and_phong_is_smoother() {
    let scene = lesson("lesson-01-mach-bands.toml");
    // A horizontal probe through the middle, across the cylinder's vertical edges, inside
    // its outline (which spans x = 89 to 295 at this size).
    let (start, end) = (Vec2::new(100.0, 192.5), Vec2::new(284.0, 192.5));
    let gouraud = probe(&scene, ShadingMode::Gouraud, start, end);
    let crossings = gouraud.edge_crossings.clone();
    assert!(crossings.len() >= 3, "crossings {crossings:?}");
    let midpoints: Vec<f32> = crossings.windows(2).map(|w| 0.5 * (w[0] + w[1])).collect();
    let worst = |p: &Profile, at: &[f32]| {
        at.iter()
            .filter_map(|&c| slope_change(p, c))
            .map(f32::abs)
            .fold(0.0f32, f32::max)
    };
    let least = |p: &Profile, at: &[f32]| {
        at.iter()
            .filter_map(|&c| slope_change(p, c))
            .map(f32::abs)
            .fold(f32::MAX, f32::min)
    };
    // Gouraud: continuous intensity whose slope changes at every edge (and not between).
    let (g_edges, g_between) = (least(&gouraud, &crossings), worst(&gouraud, &midpoints));
    println!(
        "mach bands: gouraud slope change at edges >= {g_edges:.3}, between edges <= {g_between:.3} (codes/px)"
    );
    assert!(
        g_edges > 0.3 && g_edges > 3.0 * g_between,
        "gouraud slope change at edges {g_edges}, between {g_between}"
    );
    // Flat: the intensity itself jumps at the edges.
    let flat = probe(&scene, ShadingMode::Flat, start, end);
    for &c in &crossings {
        let jump = (c.round() as usize - 2..c.round() as usize + 2)
            .map(|i| flat.first_difference[i].abs())
            .fold(0.0f32, f32::max);
        assert!(jump >= 2.0, "flat: no jump at the edge at sample {c}");
    }
    // Phong on the same mesh: the kinks are far smaller.
    let phong = probe(&scene, ShadingMode::Phong, start, end);
    let (p_edges, g_worst) = (worst(&phong, &crossings), worst(&gouraud, &crossings));
    println!(
        "mach bands: largest slope change at edges, phong {p_edges:.3} vs gouraud {g_worst:.3}"
    );
    assert!(
        p_edges * 3.0 < g_worst,
        "phong slope change at edges {p_edges} vs gouraud's {g_worst}"
    );
}

fn peak(scene: &Scene, mode: ShadingMode) -> f32 {
    render(scene, mode).1.peak_luma()
}

#[test]
fn the_highlight_inside_a_triangle_is_lost_by_gouraud_and_pulses_with_the_light() {
    let scene = lesson("lesson-02-highlight.toml");
    let (gouraud, phong) = (
        peak(&scene, ShadingMode::Gouraud),
        peak(&scene, ShadingMode::Phong),
    );
    println!("highlight: peak luma gouraud {gouraud:.1}, phong {phong:.1}");
    assert!(phong > 240.0, "phong keeps the highlight: peak {phong}");
    assert!(
        gouraud < phong - 40.0,
        "gouraud's peak {gouraud} should be well below phong's {phong}"
    );
    // Swing the light so that the exact highlight glides from the triangle's centre to
    // its nearest vertex and a little past it: Phong's peak stays, Gouraud's flares up as
    // the highlight reaches the vertex.
    let prepared = PreparedMesh::new(&scene).unwrap();
    let target = scene.camera.target;
    let towards_eye = (scene.camera.eye - target).normalize();
    let vertex = prepared
        .render_mesh
        .positions
        .iter()
        .map(|p| (*p - target).normalize())
        .max_by(|a, b| a.dot(towards_eye).total_cmp(&b.dot(towards_eye)))
        .unwrap();
    let axis = towards_eye.cross(vertex).normalize();
    let angle_to_vertex = towards_eye.angle_between(vertex);
    let mut gouraud_peaks = Vec::new();
    let mut phong_peaks = Vec::new();
    let base = scene.lights[0].position - target;
    for step in 0..=10 {
        // The half-vector turns about half as fast as the light.
        let angle = 2.4 * angle_to_vertex * step as f32 / 10.0;
        let rotation = shading_core::glam::Quat::from_axis_angle(axis, angle);
        let mut moved = scene.clone();
        moved.lights[0].position = target + rotation * base;
        gouraud_peaks.push(peak(&moved, ShadingMode::Gouraud));
        phong_peaks.push(peak(&moved, ShadingMode::Phong));
    }
    let range = |v: &[f32]| {
        v.iter().copied().fold(f32::MIN, f32::max) - v.iter().copied().fold(f32::MAX, f32::min)
    };
    let (g, p) = (range(&gouraud_peaks), range(&phong_peaks));
    println!(
        "highlight: peak range as the highlight swings to the nearest vertex, gouraud {g:.1}, phong {p:.1}"
    );
    assert!(
        g > 3.0 * p.max(1.0),
        "gouraud's peak varies by {g} ({gouraud_peaks:?}), phong's by {p} ({phong_peaks:?})"
    );
}

#[test]
fn silhouettes_stay_polygonal_under_phong_and_converge_with_tessellation() {
    let mut scene = lesson("lesson-03-silhouettes.toml");
    let mismatch = |scene: &Scene, mode| {
        let (fb, _, _) = render(scene, mode);
        let (reference, _, _) = render(scene, ShadingMode::Reference);
        fb.triangle
            .iter()
            .zip(&reference.triangle)
            .filter(|(a, b)| (**a == u32::MAX) != (**b == u32::MAX))
            .count()
    };
    let coarse_phong = mismatch(&scene, ShadingMode::Phong);
    let coarse_flat = mismatch(&scene, ShadingMode::Flat);
    assert_eq!(
        coarse_phong, coarse_flat,
        "the outline does not depend on the shading"
    );
    assert!(
        coarse_phong > 500,
        "a coarse sphere's outline is visibly polygonal: {coarse_phong} pixels"
    );
    scene.mesh.stacks = 48;
    scene.mesh.slices = 64;
    let fine = mismatch(&scene, ShadingMode::Phong);
    println!(
        "silhouettes: mismatch pixels 6x8 flat {coarse_flat}, phong {coarse_phong}; 48x64 phong {fine}"
    );
    assert!(
        fine * 10 < coarse_phong,
        "finer tessellation: {fine} vs {coarse_phong} pixels"
    );
}

#[test]
fn perspective_distortion_is_at_least_the_predicted_amount_and_vanishes_facing_the_camera() {
    let scene = lesson("lesson-04-perspective.toml");
    let render_interp = |scene: &Scene, interpolation| {
        let prepared = PreparedMesh::new(scene).unwrap();
        let options = ShadingOptions {
            mode: ShadingMode::Gouraud,
            interpolation,
            ..scene.shading
        };
        render_cpu(scene, &prepared, &options, SIZE, SIZE).unwrap()
    };
    let correct = render_interp(&scene, Interpolation::Perspective);
    let affine = render_interp(&scene, Interpolation::Affine);
    // The prediction: along the edge with the largest depth ratio r, affine interpolation
    // errs by up to (sqrt(r) - 1) / (sqrt(r) + 1) of the attribute's range along it. The
    // viewer's lesson figure computes it; this holds that figure to its claim.
    let prepared = PreparedMesh::new(&scene).unwrap();
    let Figures::Perspective {
        predicted,
        measured: figure_measured,
        ..
    } = perspective_figure(&scene, &prepared)
    else {
        panic!("the perspective figure")
    };
    let measured = shading_core::metrics::max_red_difference(&correct, &affine);
    println!("perspective: the viewer's figure says {figure_measured:.3} measured at its size");
    assert!(
        figure_measured >= 0.8 * predicted,
        "the figure's measurement {figure_measured} below the predicted {predicted}"
    );
    println!("perspective: predicted worst affine error {predicted:.3}, measured {measured:.3}");
    assert!(
        predicted > 0.05,
        "the lesson's floor should distort: predicted {predicted}"
    );
    assert!(
        measured >= 0.8 * predicted,
        "measured {measured} below the predicted {predicted}"
    );
    // Facing the camera (depth ratio 1 everywhere): affine and perspective agree.
    let mut facing = scene.clone();
    facing.camera.eye = Vec3::new(0.0, 12.0, 0.0);
    facing.camera.target = Vec3::ZERO;
    facing.camera.up = Vec3::NEG_Z;
    let (c, a) = (
        render_interp(&facing, Interpolation::Perspective),
        render_interp(&facing, Interpolation::Affine),
    );
    let worst = c
        .color
        .iter()
        .zip(&a.color)
        .map(|(c, a)| (*c - *a).abs().max_element())
        .fold(0.0f32, f32::max);
    assert!(
        worst < 1.0 / 255.0,
        "facing the camera they differ by {worst}"
    );
}

#[test]
fn rotating_the_quad_changes_the_scanline_shade_of_the_same_point() {
    let scene = lesson("lesson-05-orientation.toml");
    let prepared = PreparedMesh::new(&scene).unwrap();
    let mesh = &prepared.render_mesh;
    let lighting = scene.lighting();
    // The quad on screen with its Gouraud vertex shades, as the lecture draws it.
    let clip_from_world = scene.camera.clip_from_world(1.0);
    let corners: Vec<usize> = (0..4)
        .map(|k| {
            mesh.source_vertex
                .iter()
                .position(|&v| v as usize == k)
                .unwrap()
        })
        .collect();
    let polygon = ScreenPolygon {
        points: corners
            .iter()
            .map(|&i| {
                let c = clip_from_world * mesh.positions[i].extend(1.0);
                Vec2::new(
                    (c.x / c.w + 1.0) * 0.5 * SIZE as f32,
                    (1.0 - c.y / c.w) * 0.5 * SIZE as f32,
                )
            })
            .collect(),
        shades: corners
            .iter()
            .map(|&i| {
                shading_core::illumination::illuminate(
                    mesh.positions[i],
                    mesh.normals[i],
                    scene.camera.eye,
                    &scene.material,
                    &lighting,
                )
            })
            .collect(),
    };
    let center = polygon.points.iter().copied().sum::<Vec2>() / 4.0;
    let point = center + Vec2::new(-0.18, -0.3) * 200.0;
    let rotate = |p: Vec2| center + Vec2::from_angle(90f32.to_radians()).rotate(p - center);
    let before = polygon.scanline_shade_at(point).unwrap().x;
    let after = polygon
        .rotated(center, 90.0)
        .scanline_shade_at(rotate(point))
        .unwrap()
        .x;
    println!("orientation: scanline shade {before:.3} -> {after:.3} after a 90 degree turn");
    assert!(
        (before - after).abs() > 0.05,
        "scanline shade {before} vs {after} after rotating by 90 degrees"
    );
    // The reference (interpolation fixed to the surface, here the triangulation's
    // barycentric one) gives the point the same shade in both orientations.
    let tri_before = barycentric_shade_at(&polygon, 0, point).unwrap().x;
    let tri_after = barycentric_shade_at(&polygon.rotated(center, 90.0), 0, rotate(point))
        .unwrap()
        .x;
    assert!((tri_before - tri_after).abs() < 1e-3);
    // And on the GPU's triangles, the diagonal decides: flipping it changes the point.
    let mut flipped = scene.clone();
    flipped.mesh.diagonal = 1;
    let (_, a, _) = render(&scene, ShadingMode::Gouraud);
    let (_, b, _) = render(&flipped, ShadingMode::Gouraud);
    let (x, y) = (point.x as u32, point.y as u32);
    assert!(
        a.get(x, y)[0].abs_diff(b.get(x, y)[0]) > 10,
        "diagonal flip: {:?} vs {:?}",
        a.get(x, y),
        b.get(x, y)
    );
}

/// The intensity step across the panel's shared edge (x = 0 in the world, the image's
/// centre column), the largest over the edge's height.
fn t_junction_step(weld: bool) -> f32 {
    let mut scene = lesson("lesson-06-t-junction.toml");
    scene.mesh.weld = Some(weld);
    let (_, image, _) = render(&scene, ShadingMode::Gouraud);
    let mid = SIZE / 2;
    let mut worst = 0.0f32;
    for y in (mid - 60)..(mid + 60) {
        let p = profile(
            &image,
            Vec2::new(mid as f32 - 6.5, y as f32 + 0.5),
            Vec2::new(mid as f32 + 6.5, y as f32 + 0.5),
        );
        // The step: the jump across the edge beyond the local slope on either side.
        let d = &p.first_difference;
        let slope = (d[1] + d[d.len() - 2]) * 0.5;
        let jump = d.iter().map(|v| (v - slope).abs()).fold(0.0f32, f32::max);
        worst = worst.max(jump);
    }
    worst
}

#[test]
fn the_t_junction_steps_until_welded() {
    let (before, after) = (t_junction_step(false), t_junction_step(true));
    println!("t-junction: step across the shared edge {before:.1} codes, welded {after:.1}");
    assert!(
        before > 8.0,
        "the step across the shared edge is visible: {before} codes"
    );
    assert!(after < 3.0, "welded, the step is gone: {after} codes");
}

/// The standard deviation of the intensity along a probe across the folds.
fn fold_variation(scene: &Scene, mode: ShadingMode) -> f32 {
    let (_, image, _) = render(scene, mode);
    let p = profile(&image, Vec2::new(80.0, 200.5), Vec2::new(304.0, 200.5));
    let mean = p.intensity.iter().sum::<f32>() / p.intensity.len() as f32;
    (p.intensity.iter().map(|v| (v - mean).powi(2)).sum::<f32>() / p.intensity.len() as f32).sqrt()
}

#[test]
fn the_erroneous_mean_flattens_the_folds_and_the_fixes_restore_them() {
    let scene = lesson("lesson-07-erroneous-mean.toml");
    for mode in [ShadingMode::Gouraud, ShadingMode::Phong] {
        let averaged = fold_variation(&scene, mode);
        println!(
            "erroneous mean: {mode:?} deviation across folds with averaged normals {averaged:.2}"
        );
        assert!(
            averaged < 2.0,
            "{mode:?}: averaged normals should look flat, deviation {averaged}"
        );
        let mut faces = scene.clone();
        faces.mesh.normals = Some(NormalWeighting::Face);
        let mut creased = scene.clone();
        creased.mesh.crease_angle_deg = 30.0;
        for (fix, fixed) in [("face normals", faces), ("crease angle", creased)] {
            let v = fold_variation(&fixed, mode);
            assert!(
                v > 10.0 * averaged.max(0.5),
                "{mode:?} with {fix}: deviation {v} vs {averaged}"
            );
        }
    }
}

#[test]
fn max_weights_are_exact_on_the_lesson_sphere_and_the_others_are_not() {
    let scene = lesson("lesson-08-normal-weightings.toml");
    let (mesh, _) = scene.mesh.build(Path::new(".")).unwrap();
    let surface = mesh.analytic.unwrap();
    let error = |w| {
        vertex_normals(&mesh, w)
            .iter()
            .zip(&mesh.positions)
            .map(|(n, p)| {
                let n = n.unwrap();
                let exact = surface.normal_at(*p);
                n.cross(exact).length().atan2(n.dot(exact)).to_degrees()
            })
            .fold(0.0f32, f32::max)
    };
    assert!(
        error(NormalWeighting::Max) < 1e-3,
        "Max: {} degrees",
        error(NormalWeighting::Max)
    );
    for w in [
        NormalWeighting::Mean,
        NormalWeighting::Area,
        NormalWeighting::Angle,
    ] {
        assert!(
            error(w) > 1.0,
            "{w:?} is unexpectedly exact: {} degrees",
            error(w)
        );
    }
    // The same holds on a sphere that is not the lesson's.
    let other = procedural::irregular_sphere(3, 0.3, 11, 1.0);
    let n = vertex_normals(&other, NormalWeighting::Max);
    assert!(
        n.iter()
            .zip(&other.positions)
            .all(|(n, p)| n.unwrap().angle_between(p.normalize()) < 1e-3)
    );
}

/// Lesson 8's four normal-error panels, drawn as the viewer draws them (one after another
/// from one kept coverage pass: the weightings move only the normals), are each the image
/// drawn alone; and they show the lesson: Max's panel is black at nearly every pixel, the
/// other three are not.
#[test]
fn the_normal_error_panels_share_one_coverage_pass_and_show_max_exact() {
    let scene = lesson("lesson-08-normal-weightings.toml").in_render_space();
    let mut visibility = None;
    let mut dark_fraction = Vec::new();
    for w in [
        NormalWeighting::Mean,
        NormalWeighting::Area,
        NormalWeighting::Angle,
        NormalWeighting::Max,
    ] {
        let mut weighted = scene.clone();
        weighted.mesh.normals = Some(w);
        let prepared = PreparedMesh::new(&weighted).unwrap();
        let mesh = &prepared.render_mesh;
        let (camera, options) = (&weighted.camera, &weighted.shading);
        let shared =
            render_normal_error_shared(mesh, camera, options, SIZE, SIZE, &mut visibility).unwrap();
        let alone = render_normal_error(mesh, camera, options, SIZE, SIZE).unwrap();
        assert!(
            shared == alone,
            "{w:?}: the shared pass draws another image"
        );
        let background = NORMAL_ERROR_BACKGROUND;
        let covered: Vec<[u8; 3]> = shared
            .pixels
            .chunks_exact(3)
            .map(|p| [p[0], p[1], p[2]])
            .filter(|p| *p != background)
            .collect();
        assert!(covered.len() > 10_000, "{w:?}: the sphere fills the panel");
        let dark = covered.iter().filter(|p| p.iter().all(|&c| c < 20)).count();
        dark_fraction.push(dark as f32 / covered.len() as f32);
    }
    assert!(
        dark_fraction[3] > 0.95,
        "Max: {:.3} of the pixels under 0.25 degrees",
        dark_fraction[3]
    );
    for (w, fraction) in ["mean", "area", "angle"].iter().zip(&dark_fraction) {
        assert!(
            *fraction < dark_fraction[3] - 0.2,
            "{w}: {fraction:.3} dark against Max's {:.3}",
            dark_fraction[3]
        );
    }
}

/// Mean absolute difference in linear light between two renders, over pixels both cover.
fn mean_difference(a: &Framebuffer, b: &Framebuffer) -> f32 {
    let (mut sum, mut n) = (0.0f32, 0usize);
    for i in 0..a.color.len() {
        if a.triangle[i] != u32::MAX && b.triangle[i] != u32::MAX {
            sum += (a.color[i] - b.color[i]).abs().max_element();
            n += 1;
        }
    }
    sum / n.max(1) as f32
}

#[test]
fn each_deliberate_mistake_shows() {
    let scene = lesson("lesson-09-mistakes.toml");
    let (correct, _, _) = render(&scene, ShadingMode::Phong);
    let mut mistakes: Vec<(&str, Scene)> = Vec::new();
    let mut s = scene.clone();
    s.shading.renormalize = false;
    mistakes.push(("no renormalization", s));
    let mut s = scene.clone();
    s.lighting.gate_specular = false;
    mistakes.push(("specular not gated", s));
    let mut s = scene.clone();
    s.mesh.normal_matrix = shading_core::scene::NormalMatrix::Model;
    mistakes.push(("wrong normal matrix", s));
    let mut s = scene.clone();
    s.mesh.crease_angle_deg = 180.0;
    mistakes.push(("averaging across hard edges", s));
    for (name, wrong) in &mistakes {
        let (fb, _, _) = render(wrong, ShadingMode::Phong);
        let d = mean_difference(&correct, &fb);
        assert!(d > 0.004, "{name}: the image hardly changes ({d})");
    }
    // Flipped winding with culling: the front faces are culled, the inside shows.
    let mut flipped = scene.clone();
    flipped.mesh.flip_winding = true;
    let (fb, _, _) = render(&flipped, ShadingMode::Phong);
    // Culling now removes the faces that face the camera: what is drawn is the far side
    // (other triangles) seen from inside.
    let both = fb
        .triangle
        .iter()
        .zip(&correct.triangle)
        .filter(|(a, b)| **a != u32::MAX && **b != u32::MAX);
    let (same, total) = both.fold((0, 0), |(s, t), (a, b)| (s + usize::from(a == b), t + 1));
    assert!(
        total > 1000 && same * 5 < total,
        "flipped winding: {same} of {total} pixels show the same triangle"
    );
}

#[test]
fn the_right_normal_matrix_keeps_normals_perpendicular_and_the_wrong_one_does_not() {
    let scene = lesson("lesson-09-mistakes.toml");
    let angle_to_faces = |matrix| {
        let mut s = scene.clone();
        s.mesh.normal_matrix = matrix;
        s.mesh.normals = Some(NormalWeighting::Face);
        let prepared = PreparedMesh::new(&s).unwrap();
        let m = &prepared.render_mesh;
        // Every face normal against the scaled triangle's true normal.
        m.triangles
            .iter()
            .zip(&m.triangle_polygon)
            .filter_map(|(t, &p)| {
                let [a, b, c] = t.map(|i| m.positions[i as usize]);
                let true_normal = (b - a).cross(c - a).try_normalize()?;
                Some(
                    m.polygon_normals[p as usize]
                        .angle_between(true_normal)
                        .to_degrees(),
                )
            })
            .fold(0.0f32, f32::max)
    };
    assert!(angle_to_faces(shading_core::scene::NormalMatrix::InverseTranspose) < 0.01);
    assert!(angle_to_faces(shading_core::scene::NormalMatrix::Model) > 10.0);
}

#[test]
fn the_terms_rendered_apart_sum_to_the_whole() {
    use shading_core::illumination::TermMask;
    let scene = lesson("lesson-10-terms.toml");
    let none = TermMask {
        emissive: false,
        ambient: false,
        diffuse: false,
        specular: false,
    };
    for mode in ShadingMode::RASTERIZED {
        let (full, _, _) = render(&scene, mode);
        let parts: Vec<Framebuffer> = [
            TermMask {
                emissive: true,
                ..none
            },
            TermMask {
                ambient: true,
                ..none
            },
            TermMask {
                diffuse: true,
                ..none
            },
            TermMask {
                specular: true,
                ..none
            },
        ]
        .into_iter()
        .map(|terms| {
            let mut s = scene.clone();
            s.lighting.terms = terms;
            render(&s, mode).0
        })
        .collect();
        let mut checked = 0;
        for i in 0..full.color.len() {
            // Where the sum was not clamped (and, for Gouraud, no vertex was).
            if full.triangle[i] == u32::MAX || full.color[i].max_element() >= 0.95 {
                continue;
            }
            let sum: Vec3 = parts.iter().map(|p| p.color[i]).sum();
            if mode == ShadingMode::Gouraud {
                // Gouraud clamps each vertex colour before interpolating, so where a vertex
                // of the full render was clamped the parts sum to more.
                assert!(
                    (sum - full.color[i]).min_element() > -2e-3,
                    "{mode:?} pixel {i}: {sum} vs {}",
                    full.color[i]
                );
            } else {
                assert!(
                    (sum - full.color[i]).abs().max_element() < 2e-3,
                    "{mode:?} pixel {i}: {sum} vs {}",
                    full.color[i]
                );
            }
            checked += 1;
        }
        assert!(checked > 5000, "{mode:?}: only {checked} pixels checked");
    }
    let term = |terms: TermMask, mode| {
        let mut s = scene.clone();
        s.lighting.terms = terms;
        render(&s, mode).0
    };
    let specular = TermMask {
        specular: true,
        ..none
    };
    let diffuse = TermMask {
        diffuse: true,
        ..none
    };
    let max_difference = |a: &Framebuffer, b: &Framebuffer| {
        a.color
            .iter()
            .zip(&b.color)
            .map(|(x, y)| (*x - *y).abs().max_element())
            .fold(0.0f32, f32::max)
    };
    let spec_gap = max_difference(
        &term(specular, ShadingMode::Gouraud),
        &term(specular, ShadingMode::Phong),
    );
    let diff_gap = max_difference(
        &term(diffuse, ShadingMode::Gouraud),
        &term(diffuse, ShadingMode::Phong),
    );
    assert!(
        spec_gap > 3.0 * diff_gap,
        "specular gap {spec_gap} vs diffuse gap {diff_gap}"
    );
}

/// The lost highlight's figure (each mode's peak displayed luma as the light swings about
/// the camera's target) is what separate renders measure: every point equals a full CPU
/// render of its own, encoded through the framebuffer (the figure shades all of them from
/// one coverage pass and encodes straight to 8 bits). And it shows the lesson: wherever
/// the light swings, Phong's peak is far above Gouraud's (255 against about 170 codes of
/// luma).
#[test]
fn the_highlight_peaks_figure_measures_what_separate_renders_do() {
    let scene = lesson("lesson-02-highlight.toml");
    let prepared = PreparedMesh::new(&scene).unwrap();
    let Figures::Peaks { angles, curves } = highlight_peaks_figure(&scene, &prepared) else {
        panic!("the peaks figure")
    };
    assert_eq!(angles.len(), 17);
    assert_eq!(curves.len(), 3, "flat, Gouraud and Phong");
    for (mode, peaks) in &curves {
        for (angle, peak) in angles.iter().zip(peaks) {
            let mut swung = scene.clone();
            swung.shading.mode = *mode;
            let target = swung.camera.target;
            for light in &mut swung.lights {
                light.position = target
                    + Quat::from_axis_angle(Vec3::Y, angle.to_radians())
                        * (light.position - target);
            }
            let alone = render_cpu(&swung, &prepared, &swung.shading, 96, 96)
                .unwrap()
                .to_rgb8(swung.lighting.gamma, swung.image.background)
                .peak_luma();
            assert_eq!(*peak, alone, "{mode:?} at {angle} degrees");
        }
    }
    let curve = |mode| &curves.iter().find(|(m, _)| *m == mode).unwrap().1;
    let (gouraud, phong) = (curve(ShadingMode::Gouraud), curve(ShadingMode::Phong));
    for (i, angle) in angles.iter().enumerate() {
        assert!(
            phong[i] > gouraud[i] + 60.0,
            "at {angle} degrees Phong keeps the highlight that Gouraud loses: {} against {}",
            phong[i],
            gouraud[i]
        );
    }
}
