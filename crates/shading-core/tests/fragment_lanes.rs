//! The fragment stage on eight lanes draws the scalar fragment stage's image within one
//! 8-bit code: every example scene, every mode, both interpolations, and variants that
//! reach every branch of the lane equation (Blinn-Phong, no specular gate, no
//! renormalization, directional and several lights, each term alone, the extreme
//! exponents, a close-up that fills the frame), each with the skips of unneeded work on
//! and off; and the 8-bit target's lanes, which shade and encode a run in one pass, give
//! the codes of the framebuffer's lanes encoded pixel by pixel.

use std::path::Path;

use shading_core::color::Gamma;
use shading_core::glam::Vec3;
use shading_core::illumination::{IlluminationModel, Light, LightKind, TermMask};
use shading_core::image::Rgb8Image;
use shading_core::lanes::FragmentStage;
use shading_core::raster::{self, FrameUniforms, Framebuffer, Target};
use shading_core::render::PreparedMesh;
use shading_core::scene::Scene;
use shading_core::shading::{Interpolation, ShadingMode, ShadingOptions};

fn scenes() -> Vec<Scene> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/scenes");
    let mut out: Vec<Scene> = std::fs::read_dir(dir)
        .unwrap()
        .map(|entry| entry.unwrap().path())
        .filter(|path| path.extension().and_then(|e| e.to_str()) == Some("toml"))
        .map(|path| Scene::load(&path).unwrap())
        .collect();
    out.sort_by(|a, b| a.source.cmp(&b.source));
    assert!(out.len() >= 16, "the example scenes are found");
    out
}

/// The scene as it is, and changed so that each branch of the equation runs.
fn variants(scene: &Scene) -> Vec<(String, Scene)> {
    let mut out = vec![("as it is".to_string(), scene.clone())];
    let mut change = |name: &str, f: &dyn Fn(&mut Scene)| {
        let mut s = scene.clone();
        f(&mut s);
        out.push((name.to_string(), s));
    };
    change("Blinn-Phong", &|s| {
        s.lighting.model = IlluminationModel::BlinnPhong
    });
    change("no specular gate", &|s| s.lighting.gate_specular = false);
    change("no renormalization", &|s| s.shading.renormalize = false);
    change("three lights", &|s| {
        s.lights.push(Light {
            kind: LightKind::Directional,
            direction: Vec3::new(0.3, -1.0, -0.4),
            diffuse: Vec3::new(0.2, 0.3, 0.1),
            specular: Vec3::new(0.4, 0.4, 0.9),
            ..Light::default()
        });
        s.lights.push(Light {
            position: Vec3::new(-2.0, 0.5, 1.5),
            diffuse: Vec3::splat(0.3),
            specular: Vec3::ZERO,
            ..Light::default()
        });
    });
    // The mesh fills the frame: runs reach the rows' right ends.
    change("close up", &|s| s.camera.fov_y_deg = 8.0);
    for h in [0.0, 1.0, 1000.0, 10_000.0] {
        change(&format!("shininess {h}"), &|s| s.material.shininess = h);
    }
    for (name, terms) in TermMask::EACH {
        change(&format!("{name} alone"), &|s| s.lighting.terms = terms);
    }
    out
}

fn render(
    scene: &Scene,
    options: &ShadingOptions,
    skips: bool,
    stage: FragmentStage,
    [width, height]: [u32; 2],
) -> (Rgb8Image, Framebuffer) {
    let prepared = PreparedMesh::new(scene).unwrap();
    let mut lighting = scene.lighting();
    lighting.skip_unneeded_work = skips;
    let aspect = width as f32 / height as f32;
    let mut uniforms = FrameUniforms::new(&scene.camera, aspect, &scene.material, &lighting);
    uniforms.fragment_stage = stage;
    let mut image = Rgb8Image::new(width, height, [0; 3]);
    let target = Target::Rgb8 {
        image: &mut image,
        gamma: Gamma::Srgb,
        background: scene.image.background,
    };
    raster::render_to(target, &prepared.render_mesh, &uniforms, options, &mut None);
    let framebuffer = raster::render(&prepared.render_mesh, &uniforms, options, width, height);
    (image, framebuffer)
}

#[test]
fn the_lanes_draw_the_scalar_image_within_one_code() {
    let lanes = FragmentStage::detect();
    assert!(matches!(lanes, FragmentStage::Lanes(_)));
    let size = [96, 72];
    let (mut compared, mut differing, mut linear_differing) = (0usize, 0usize, 0usize);
    for scene in scenes() {
        for ((variant, scene), skips) in variants(&scene)
            .into_iter()
            .flat_map(|v| [(v.clone(), true), (v, false)])
        {
            for mode in ShadingMode::RASTERIZED {
                for interpolation in [Interpolation::Perspective, Interpolation::Affine] {
                    let options = ShadingOptions {
                        mode,
                        interpolation,
                        ..scene.shading
                    };
                    let (scalar, scalar_fb) =
                        render(&scene, &options, skips, FragmentStage::Scalar, size);
                    let (lane, lane_fb) = render(&scene, &options, skips, lanes, size);
                    let worst = scalar
                        .pixels
                        .iter()
                        .zip(&lane.pixels)
                        .map(|(a, b)| a.abs_diff(*b))
                        .max()
                        .unwrap();
                    assert!(
                        worst <= 1,
                        "{:?} {variant} (skips {skips}) {mode:?} {interpolation:?}: {worst} codes apart",
                        scene.source
                    );
                    assert_eq!(scalar_fb.triangle, lane_fb.triangle, "the same coverage");
                    // The 8-bit target's long runs are shaded and encoded on the lanes in
                    // one pass (`raster::run_rgb8`); the framebuffer's keep their linear
                    // colours. Encoded with the table, those are the same codes.
                    assert!(
                        lane == lane_fb.to_rgb8(Gamma::Srgb, scene.image.background),
                        "{:?} {variant} {mode:?} {interpolation:?}: the 8-bit target's lanes differ from the framebuffer's encoded",
                        scene.source
                    );
                    // Flat and Gouraud shade the same colours on both; Gouraud's lanes
                    // only encode them, to the scalar encode's codes exactly.
                    if mode != ShadingMode::Phong {
                        assert!(
                            scalar == lane,
                            "{:?} {variant} {mode:?} {interpolation:?}: the lanes' 8-bit encode differs",
                            scene.source
                        );
                    }
                    compared += scalar.pixels.len();
                    differing += scalar
                        .pixels
                        .iter()
                        .zip(&lane.pixels)
                        .filter(|(a, b)| a != b)
                        .count();
                    linear_differing += scalar_fb
                        .color
                        .iter()
                        .zip(&lane_fb.color)
                        .filter(|(a, b)| a != b)
                        .count();
                }
            }
        }
    }
    // The lanes ran (their polynomial pow differs from powf in the last bits of the
    // linear colour), and a code apart is rare.
    assert!(linear_differing > 0, "the lanes were not used");
    assert!(
        differing * 100 < compared,
        "{differing} of {compared} channels a code apart"
    );
}
