//! The numerical stress suite. Random and adversarial scenes (degenerate and sliver
//! triangles, zero and opposite normals, lights on the surface and at the eye, shininess
//! from 0 to 10 000, colours above 1, meshes 1e5 units from the origin and 1e-5 units
//! across, triangles crossing the near plane and behind the camera, near/far ratios up to
//! 1e6) go through the whole CPU pipeline, every mode, both interpolations, culling on and
//! off. Asserted: no panic, and every pixel and depth finite and in range. Where the scene
//! has an analytic surface, the image must also still agree with the reference as well as
//! the same scene at unit size at the origin does.
//!
//! The seed is fixed, so every run checks the same cases; a failure's shrunk case is saved
//! by proptest under `proptest-regressions/` (replayed first on every run) and is then
//! pinned below as a named test.

use proptest::prelude::*;
use proptest::test_runner::RngSeed;
use shading_core::camera::Camera;
use shading_core::glam::Vec3;
use shading_core::illumination::{IlluminationModel, Light, LightKind, Lighting, Material};
use shading_core::mesh::{Mesh, RenderMesh};
use shading_core::metrics::compare;
use shading_core::normals::{NormalWeighting, build_render_mesh, try_face_normal};
use shading_core::raster::{self, FrameUniforms, Framebuffer, NO_TRIANGLE};
use shading_core::render::{PreparedMesh, render_cpu};
use shading_core::scene::{MeshKind, Scene};
use shading_core::shading::{Interpolation, ShadingMode, ShadingOptions};

const SEED: u64 = 0x5ade_1ab0;
const SIZE: u32 = 24;

fn config(cases: u32) -> ProptestConfig {
    ProptestConfig {
        cases,
        rng_seed: RngSeed::Fixed(SEED),
        max_shrink_iters: 4096,
        ..ProptestConfig::default()
    }
}

/// Every colour finite and in [0, 1]; every covered pixel's depth finite and in [0, 1];
/// uncovered pixels untouched.
fn check_framebuffer(fb: &Framebuffer) -> Result<(), TestCaseError> {
    for i in 0..fb.color.len() {
        let c = fb.color[i];
        prop_assert!(
            c.is_finite() && c.min_element() >= 0.0 && c.max_element() <= 1.0,
            "pixel {i}: colour {c}"
        );
        if fb.triangle[i] == NO_TRIANGLE {
            prop_assert!(
                c == Vec3::ZERO && fb.depth[i] == 1.0,
                "pixel {i} written but not covered"
            );
        } else {
            let d = fb.depth[i];
            prop_assert!(
                d.is_finite() && (0.0..=1.0).contains(&d),
                "pixel {i}: depth {d}"
            );
        }
    }
    Ok(())
}

/// A coordinate in the unit frame: mostly ordinary, sometimes zero, sometimes far out
/// (which puts triangles across the near plane and behind the camera).
fn coordinate() -> impl Strategy<Value = f32> {
    prop_oneof![
        6 => -2.0f32..2.0,
        1 => Just(0.0f32),
        1 => -1000.0f32..1000.0,
    ]
}

fn point() -> impl Strategy<Value = Vec3> {
    (coordinate(), coordinate(), coordinate()).prop_map(|(x, y, z)| Vec3::new(x, y, z))
}

/// Three corners: ordinary, degenerate (a repeated corner), or a sliver (the third corner
/// on the first edge, nudged off it by a hair).
fn triangle() -> impl Strategy<Value = [Vec3; 3]> {
    prop_oneof![
        4 => (point(), point(), point()).prop_map(|(a, b, c)| [a, b, c]),
        1 => (point(), point()).prop_map(|(a, b)| [a, a, b]),
        1 => (point(), point(), 0.0f32..1.0, -1e-6f32..1e-6).prop_map(|(a, b, t, e)| {
            let c = a.lerp(b, t) + Vec3::new(e, -e, e);
            [a, b, c]
        }),
    ]
}

/// A vertex normal as a broken importer or a careless user might supply it.
fn normal() -> impl Strategy<Value = Vec3> {
    prop_oneof![
        4 => point().prop_map(|p| p.normalize_or(Vec3::Z)),
        1 => Just(Vec3::ZERO),
        1 => point(), // not unit length
        1 => Just(Vec3::new(1e-30, 0.0, 0.0)),
    ]
}

/// Colours up to 4 (above 1 on purpose) and occasionally zero.
fn color() -> impl Strategy<Value = Vec3> {
    prop_oneof![
        3 => (0.0f32..4.0, 0.0f32..4.0, 0.0f32..4.0).prop_map(|(r, g, b)| Vec3::new(r, g, b)),
        1 => Just(Vec3::ZERO),
    ]
}

fn shininess() -> impl Strategy<Value = f32> {
    prop_oneof![
        Just(0.0f32),
        Just(1.0f32),
        Just(10_000.0f32),
        (0u32..=64).prop_map(|h| h as f32),
        0.0f32..10_000.0,
    ]
}

/// Where a light is: anywhere, exactly on a mesh vertex, exactly at the eye, or
/// directional (possibly with a zero direction).
#[derive(Clone, Debug)]
enum LightPlace {
    Free(Vec3),
    OnVertex(usize),
    AtEye,
    Directional(Vec3),
}

fn light() -> impl Strategy<Value = (LightPlace, Vec3, Vec3)> {
    let place = prop_oneof![
        2 => point().prop_map(LightPlace::Free),
        1 => (0usize..36).prop_map(LightPlace::OnVertex),
        1 => Just(LightPlace::AtEye),
        1 => prop_oneof![point(), Just(Vec3::ZERO)].prop_map(LightPlace::Directional),
    ];
    (place, color(), color())
}

/// How big the world is and where the scene sits in it: unit size at the origin, 1e5 units
/// away, 1e-5 units across, or both far and small.
fn frame() -> impl Strategy<Value = (f32, Vec3)> {
    prop_oneof![
        3 => Just((1.0f32, Vec3::ZERO)),
        1 => Just((1.0f32, Vec3::new(1e5, -3e4, 7e4))),
        1 => Just((1e-5f32, Vec3::ZERO)),
        1 => Just((1e-2f32, Vec3::splat(1e5))),
    ]
}

#[derive(Clone, Debug)]
struct StressScene {
    triangles: Vec<[Vec3; 3]>,
    normals: Vec<Vec3>,
    eye: Vec3,
    target: Vec3,
    fov_y_deg: f32,
    near: f32,
    /// far = near * 10^far_decades (up to a million).
    far_decades: f32,
    material: (Vec3, Vec3, Vec3, Vec3, f32),
    model: IlluminationModel,
    lights: Vec<(LightPlace, Vec3, Vec3)>,
    frame: (f32, Vec3),
}

fn stress_scene() -> impl Strategy<Value = StressScene> {
    (
        prop::collection::vec(triangle(), 1..12),
        prop::collection::vec(normal(), 36),
        (point(), point(), 1.0f32..179.0),
        (prop_oneof![Just(1e-4f32), 1e-3f32..1.0], 0.0f32..=6.0),
        (color(), color(), color(), color(), shininess()),
        prop_oneof![
            Just(IlluminationModel::Phong),
            Just(IlluminationModel::BlinnPhong)
        ],
        prop::collection::vec(light(), 0..4),
        frame(),
    )
        .prop_map(
            |(
                triangles,
                normals,
                (eye, target, fov_y_deg),
                (near, far_decades),
                material,
                model,
                lights,
                frame,
            )| {
                StressScene {
                    triangles,
                    normals,
                    eye,
                    target,
                    fov_y_deg,
                    near,
                    far_decades,
                    material,
                    model,
                    lights,
                    frame,
                }
            },
        )
}

impl StressScene {
    fn to_world(&self, p: Vec3) -> Vec3 {
        p * self.frame.0 + self.frame.1
    }

    /// The triangles as a render mesh with the given (unchecked) vertex normals, built the
    /// way `build_render_mesh` builds one, but without its normal repair: this is what a
    /// shader sees when something upstream goes wrong.
    fn raw_render_mesh(&self) -> RenderMesh {
        let mut mesh = RenderMesh::default();
        for (t, tri) in self.triangles.iter().enumerate() {
            let world = tri.map(|p| self.to_world(p));
            for (k, p) in world.iter().enumerate() {
                mesh.positions.push(*p);
                mesh.normals
                    .push(self.normals[(3 * t + k) % self.normals.len()]);
                mesh.source_vertex.push((3 * t + k) as u32);
            }
            let base = 3 * t as u32;
            mesh.triangles.push([base, base + 1, base + 2]);
            mesh.triangle_polygon.push(t as u32);
            mesh.polygon_normals
                .push(try_face_normal(world[0], world[1], world[2]).unwrap_or(Vec3::ZERO));
            mesh.polygon_centroids
                .push((world[0] + world[1] + world[2]) / 3.0);
        }
        mesh
    }

    /// The same triangles as a polygon mesh (shared corners where positions repeat).
    fn polygon_mesh(&self) -> Mesh {
        let positions: Vec<Vec3> = self
            .triangles
            .iter()
            .flat_map(|t| t.map(|p| self.to_world(p)))
            .collect();
        let polygons: Vec<Vec<u32>> = (0..self.triangles.len() as u32)
            .map(|t| vec![3 * t, 3 * t + 1, 3 * t + 2])
            .collect();
        let mut mesh = Mesh::from_polygons(positions, &polygons, None);
        mesh.weld_identical_positions();
        mesh
    }

    fn camera(&self) -> Camera {
        let s = self.frame.0;
        Camera {
            eye: self.to_world(self.eye),
            target: self.to_world(self.target),
            up: Vec3::Y,
            fov_y_deg: self.fov_y_deg,
            near: self.near * s,
            far: self.near * s * 10f32.powf(self.far_decades),
        }
    }

    fn material(&self) -> Material {
        let (emissive, ambient, diffuse, specular, shininess) = self.material;
        Material {
            emissive,
            ambient,
            diffuse,
            specular,
            shininess,
        }
    }

    fn lighting(&self, skip_unneeded_work: bool) -> Lighting {
        let vertex = |i: usize| {
            let t = &self.triangles[(i / 3) % self.triangles.len()];
            self.to_world(t[i % 3])
        };
        let lights = self
            .lights
            .iter()
            .map(|(place, diffuse, specular)| {
                let (kind, position, direction) = match place {
                    LightPlace::Free(p) => (LightKind::Point, self.to_world(*p), Vec3::NEG_Y),
                    LightPlace::OnVertex(i) => (LightKind::Point, vertex(*i), Vec3::NEG_Y),
                    LightPlace::AtEye => (LightKind::Point, self.to_world(self.eye), Vec3::NEG_Y),
                    LightPlace::Directional(d) => (LightKind::Directional, Vec3::ZERO, *d),
                };
                Light {
                    kind,
                    position,
                    direction,
                    diffuse: *diffuse,
                    specular: *specular,
                }
            })
            .collect();
        Lighting {
            model: self.model,
            ambient: Vec3::splat(1.5),
            lights,
            skip_unneeded_work,
            ..Lighting::default()
        }
    }

    /// Renders `mesh` in every mode, both interpolations, culling on and off, with and
    /// without the skips, and checks each framebuffer.
    fn render_all(&self, mesh: &RenderMesh) -> Result<(), TestCaseError> {
        let camera = self.camera();
        let material = self.material();
        for skip in [true, false] {
            let lighting = self.lighting(skip);
            let uniforms = FrameUniforms::new(&camera, 1.0, &material, &lighting);
            for mode in ShadingMode::RASTERIZED {
                for interpolation in [Interpolation::Perspective, Interpolation::Affine] {
                    for cull_back_faces in [true, false] {
                        let options = ShadingOptions {
                            mode,
                            interpolation,
                            cull_back_faces,
                            renormalize: !cull_back_faces,
                        };
                        let fb = raster::render(mesh, &uniforms, &options, SIZE, SIZE);
                        check_framebuffer(&fb)?;
                    }
                }
            }
        }
        Ok(())
    }
}

proptest! {
    #![proptest_config(config(4096))]

    /// Shaders fed unrepaired data (zero, tiny and non-unit normals on degenerate and sliver
    /// triangles) still write finite, in-range pixels.
    #[test]
    fn raw_adversarial_triangles_give_finite_pixels(scene in stress_scene()) {
        scene.render_all(&scene.raw_render_mesh())?;
    }

    /// The normal builder never makes a NaN or non-unit normal from adversarial polygons,
    /// under any weighting and crease angle, and what it builds renders cleanly.
    #[test]
    fn built_render_meshes_have_unit_normals_and_finite_pixels(
        scene in stress_scene(),
        weighting in prop::sample::select(NormalWeighting::ALL.to_vec()),
        crease_angle_deg in prop_oneof![Just(0.0f32), Just(180.0f32), 0.0f32..180.0],
    ) {
        let (render, _) = build_render_mesh(&scene.polygon_mesh(), weighting, crease_angle_deg);
        for n in render.normals.iter().chain(&render.polygon_normals) {
            prop_assert!(n.is_finite(), "normal {n}");
        }
        for n in &render.normals {
            prop_assert!((n.length() - 1.0).abs() < 1e-3, "vertex normal {n} is not unit length");
        }
        scene.render_all(&render)?;
    }
}

/// The interior RMSE (8-bit codes) of Phong against the analytic reference, for an
/// icosphere of `radius` at `center`, seen from `center + (0, 0.6, 3) radius` with
/// `near = 0.1 radius` and `far = near * near_far_ratio`.
fn phong_error(center: Vec3, radius: f32, near_far_ratio: f32) -> f64 {
    let mut scene = Scene::default();
    scene.mesh.kind = MeshKind::Icosphere;
    scene.mesh.subdivisions = 4;
    scene.mesh.center = center;
    scene.mesh.radius = radius;
    scene.mesh.normals = Some(NormalWeighting::Max);
    scene.camera.eye = center + Vec3::new(0.0, 0.6, 3.0) * radius;
    scene.camera.target = center;
    scene.camera.near = 0.1 * radius;
    scene.camera.far = scene.camera.near * near_far_ratio;
    scene.lights = vec![Light {
        position: center + Vec3::new(2.0, 3.0, 4.0) * radius,
        ..Light::default()
    }];
    let scene = scene.in_render_space();
    let prepared = PreparedMesh::new(&scene).unwrap();
    let size = 128;
    let render = |mode| {
        let options = ShadingOptions {
            mode,
            ..scene.shading
        };
        render_cpu(&scene, &prepared, &options, size, size).unwrap()
    };
    let (test, reference) = (render(ShadingMode::Phong), render(ShadingMode::Reference));
    let coverage = |fb: &Framebuffer| {
        fb.triangle
            .iter()
            .map(|t| *t != NO_TRIANGLE)
            .collect::<Vec<_>>()
    };
    let c = compare(
        &test.to_rgb8(scene.lighting.gamma, scene.image.background),
        &coverage(&test),
        &reference.to_rgb8(scene.lighting.gamma, scene.image.background),
        &coverage(&reference),
    );
    assert!(
        c.interior.pixels > 2000,
        "the sphere covers {} interior pixels",
        c.interior.pixels
    );
    c.interior.rmse
}

#[test]
fn far_tiny_and_deep_scenes_agree_with_the_reference_as_well_as_the_unit_scene() {
    let baseline = phong_error(Vec3::ZERO, 1.0, 1000.0);
    assert!(baseline < 0.5, "baseline RMSE {baseline}");
    for (what, center, radius, ratio) in [
        (
            "1e5 units from the origin",
            Vec3::new(1e5, -3e4, 7e4),
            1.0,
            1000.0,
        ),
        ("1e-5 units across", Vec3::ZERO, 1e-5, 1000.0),
        (
            "1e-5 across, 1e-3 from the origin",
            Vec3::splat(1e-3),
            1e-5,
            1000.0,
        ),
        ("near/far ratio 1e6", Vec3::ZERO, 1.0, 1e6),
        ("1e4 units across, 1e5 away", Vec3::splat(1e5), 1e4, 1e6),
    ] {
        let error = phong_error(center, radius, ratio);
        println!("{what}: interior RMSE {error:.3} (unit scene {baseline:.3})");
        assert!(
            error <= baseline + 0.25,
            "{what}: interior RMSE {error:.3} against {baseline:.3} for the unit scene"
        );
    }
}
