//! Explain-a-pixel against the render: on every scene in `assets/scenes/`, in every mode and
//! both interpolations, at a grid of pixels, the explained `rgb8` is the pixel
//! `render_cpu_rgb8` writes, exactly, covered or not; flat's and Phong's terms sum to the
//! fragment's colour; Gouraud's weighted vertex colours do, its weights sum to 1 and its
//! vertices are the pixel's triangle's.

use std::path::Path;

use shading_core::explain::{ExplainError, explain_pixel};
use shading_core::glam::Vec3;
use shading_core::raster::NO_TRIANGLE;
use shading_core::render::{PreparedMesh, render_cpu, render_cpu_rgb8};
use shading_core::scene::Scene;
use shading_core::shading::{Interpolation, ShadingMode, ShadingOptions};

fn scenes() -> Vec<(String, Scene)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/scenes");
    let mut paths: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| Some(e.ok()?.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    paths.sort();
    paths
        .iter()
        .map(|p| {
            let mut scene = Scene::load(p).unwrap_or_else(|e| panic!("{e}"));
            scene.image.width = 96;
            scene.image.height = 72;
            (p.file_name().unwrap().to_string_lossy().into_owned(), scene)
        })
        .collect()
}

fn close(a: Vec3, b: Vec3) -> bool {
    (a - b).abs().max_element() <= 1e-5 * b.abs().max_element().max(1.0)
}

#[test]
fn explained_pixels_are_the_rendered_pixels_and_their_terms_add_up() {
    let mut checked = [0usize; 3];
    for (name, mut scene) in scenes() {
        for interpolation in [Interpolation::Perspective, Interpolation::Affine] {
            scene.shading.interpolation = interpolation;
            let prepared = PreparedMesh::new(&scene).unwrap();
            let (w, h) = (scene.image.width, scene.image.height);
            let renders: Vec<_> = ShadingMode::RASTERIZED
                .iter()
                .map(|&mode| {
                    let options = ShadingOptions {
                        mode,
                        ..scene.shading
                    };
                    (
                        render_cpu_rgb8(&scene, &prepared, &options, w, h).unwrap(),
                        render_cpu(&scene, &prepared, &options, w, h).unwrap(),
                    )
                })
                .collect();
            for y in (1..h).step_by(7) {
                for x in (2..w).step_by(9) {
                    let explained = explain_pixel(&scene, &prepared, x, y).unwrap();
                    assert_eq!(explained.pixel, [x, y]);
                    for (k, m) in explained.modes.iter().enumerate() {
                        let case = format!("{name} {interpolation:?} {:?} ({x}, {y})", m.mode);
                        let (image, fb) = &renders[k];
                        let i = (y * w + x) as usize;
                        assert_eq!(m.rgb8, image.get(x, y), "{case}: rgb8");
                        assert_eq!(m.covered, fb.triangle[i] != NO_TRIANGLE, "{case}");
                        if !m.covered {
                            continue;
                        }
                        checked[k] += 1;
                        assert_eq!(m.triangle, Some(fb.triangle[i]), "{case}");
                        let e = m.evaluation.as_ref().unwrap();
                        let lights: Vec3 = e.lights.iter().map(|l| l.diffuse).sum();
                        assert!(close(lights, e.terms.diffuse), "{case}: lights' diffuse");
                        match m.mode {
                            ShadingMode::Gouraud => {
                                assert_eq!(m.vertices.len(), 3, "{case}");
                                let weights: f32 = m.vertices.iter().map(|v| v.weight).sum();
                                assert!((weights - 1.0).abs() < 1e-5, "{case}: weights {weights}");
                                let blended: Vec3 =
                                    m.vertices.iter().map(|v| v.linear * v.weight).sum();
                                assert!(
                                    close(blended, m.linear),
                                    "{case}: {blended} vs {}",
                                    m.linear
                                );
                                let corners =
                                    prepared.render_mesh.triangles[fb.triangle[i] as usize];
                                assert!(
                                    m.vertices.iter().all(|v| corners.contains(&v.index)),
                                    "{case}"
                                );
                            }
                            ShadingMode::Flat => {
                                assert!(m.vertices.is_empty());
                                assert_eq!(
                                    e.terms.total(),
                                    m.linear,
                                    "{case}: terms sum to linear"
                                );
                            }
                            _ => {
                                // The pixel is the lanes' colour: the scalar terms sum to
                                // it within half a code at the sRGB encode's steepest slope
                                // (the lanes leave out an invisible specular term).
                                assert!(m.vertices.is_empty());
                                let apart = (e.terms.total() - m.linear).abs().max_element();
                                assert!(
                                    apart <= 1.0 / (2.0 * 255.0 * 12.92),
                                    "{case}: terms sum to linear within {apart}"
                                );
                            }
                        }
                    }
                }
            }
        }
    }
    assert!(
        checked.iter().all(|c| *c > 1000),
        "covered pixels checked: {checked:?}"
    );
}

#[test]
fn the_lost_highlight_is_explained() {
    // Lesson 2: where Phong's highlight peaks, Gouraud's three vertices have almost no
    // specular of their own: the highlight falls inside the triangle, between vertices.
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/scenes");
    let scene = Scene::load(&dir.join("lesson-02-highlight.toml")).unwrap();
    let prepared = PreparedMesh::new(&scene).unwrap();
    let (w, h) = (scene.image.width, scene.image.height);
    let options = ShadingOptions {
        mode: ShadingMode::Phong,
        ..scene.shading
    };
    let phong = render_cpu(&scene, &prepared, &options, w, h).unwrap();
    let peak = (0..phong.color.len())
        .max_by(|a, b| phong.color[*a].x.total_cmp(&phong.color[*b].x))
        .unwrap() as u32;
    let explained = explain_pixel(&scene, &prepared, peak % w, peak / w).unwrap();
    let [_, gouraud, phong] = &explained.modes[..] else {
        panic!("three modes")
    };
    let phong_specular = phong.evaluation.as_ref().unwrap().terms.specular.x;
    let vertex_specular = gouraud
        .vertices
        .iter()
        .map(|v| v.evaluation.terms.specular.x)
        .fold(0.0f32, f32::max);
    assert!(phong_specular > 0.5, "Phong's highlight {phong_specular}");
    assert!(
        vertex_specular < 0.25 * phong_specular,
        "vertices' specular {vertex_specular} against Phong's {phong_specular}"
    );
    assert!(gouraud.linear.x < phong.linear.x);
}

#[test]
fn a_pixel_outside_the_image_is_an_error() {
    let (_, scene) = scenes().remove(0);
    let prepared = PreparedMesh::new(&scene).unwrap();
    assert_eq!(
        explain_pixel(&scene, &prepared, 96, 0),
        Err(ExplainError::OutsideImage {
            x: 96,
            y: 0,
            width: 96,
            height: 72
        })
    );
}
