//! Work skipped because a scene does not need it never changes the image: every example
//! scene, every mode, rendered with and without the skips, within 1 of 255 per channel.

use std::path::Path;

use shading_core::glam::Vec3;
use shading_core::illumination::Light;
use shading_core::raster::{self, FrameUniforms};
use shading_core::render::PreparedMesh;
use shading_core::scene::Scene;
use shading_core::shading::{ShadingMode, ShadingOptions};

fn scenes() -> Vec<Scene> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/scenes");
    let mut out = Vec::new();
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().and_then(|e| e.to_str()) == Some("toml") {
            out.push(Scene::load(&path).unwrap());
        }
    }
    out
}

fn max_code_difference(
    a: &shading_core::image::Rgb8Image,
    b: &shading_core::image::Rgb8Image,
) -> u8 {
    a.pixels
        .iter()
        .zip(&b.pixels)
        .map(|(x, y)| x.abs_diff(*y))
        .max()
        .unwrap_or(0)
}

#[test]
fn skipping_dark_lights_zero_specular_and_powf_does_not_change_any_image() {
    for mut scene in scenes() {
        // A dark light and a light without specular, to give the skips something to skip.
        scene.lights.push(Light {
            diffuse: Vec3::ZERO,
            specular: Vec3::ZERO,
            ..Light::default()
        });
        scene.lights.push(Light {
            position: Vec3::new(-3.0, 1.0, 2.0),
            specular: Vec3::ZERO,
            diffuse: Vec3::splat(0.3),
            ..Light::default()
        });
        let prepared = PreparedMesh::new(&scene).unwrap();
        let fast = scene.lighting();
        let slow = shading_core::illumination::Lighting {
            skip_unneeded_work: false,
            ..fast.clone()
        };
        for mode in ShadingMode::RASTERIZED {
            let options = ShadingOptions {
                mode,
                ..scene.shading
            };
            let render = |lighting| {
                let uniforms = FrameUniforms::new(&scene.camera, 1.0, &scene.material, lighting);
                raster::render(&prepared.render_mesh, &uniforms, &options, 96, 96)
                    .to_rgb8(scene.lighting.gamma, scene.image.background)
            };
            let d = max_code_difference(&render(&fast), &render(&slow));
            assert!(
                d <= 1,
                "{:?} {mode:?}: skips changed the image by {d} codes",
                scene.source
            );
        }
    }
}

#[test]
fn back_face_culling_does_not_change_closed_meshes() {
    for mut scene in scenes()
        .into_iter()
        .filter(|s| s.mesh.kind.name().contains("sphere") || s.mesh.kind.name() == "torus")
    {
        let prepared = PreparedMesh::new(&scene).unwrap();
        let lighting = scene.lighting();
        let mut images = Vec::new();
        for cull in [true, false] {
            scene.shading.cull_back_faces = cull;
            let uniforms = FrameUniforms::new(&scene.camera, 1.0, &scene.material, &lighting);
            let options = ShadingOptions {
                mode: ShadingMode::Phong,
                ..scene.shading
            };
            images.push(
                raster::render(&prepared.render_mesh, &uniforms, &options, 128, 128)
                    .to_rgb8(scene.lighting.gamma, scene.image.background),
            );
        }
        let d = max_code_difference(&images[0], &images[1]);
        assert_eq!(
            d, 0,
            "{:?}: culling changed the image by {d} codes",
            scene.source
        );
    }
}
