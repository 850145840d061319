//! Every shader variant parses and validates with naga, and every uniform struct in the
//! WGSL has exactly the field offsets and size of its `#[repr(C)]` Rust twin. Needs no GPU.

use std::mem::{offset_of, size_of};

use naga::valid::{Capabilities, ValidationFlags, Validator};
use shading_core::shading::{Interpolation, ShadingMode};
use shading_gpu::glsl::twins::PHONG;
use shading_gpu::glsl::{Stage, compile_stage};
use shading_gpu::shaders::{normal_error_source, shader_source};
use shading_gpu::uniforms::{FrameUniforms, LightUniform, MaterialUniform, SurfaceUniforms};

fn module(mode: ShadingMode, interpolation: Interpolation) -> naga::Module {
    let source = shader_source(mode, interpolation).expect("every mode has a shader");
    let module = naga::front::wgsl::parse_str(&source)
        .unwrap_or_else(|e| panic!("{mode:?} {interpolation:?}: {}", e.emit_to_string(&source)));
    Validator::new(ValidationFlags::all(), Capabilities::all())
        .validate(&module)
        .unwrap_or_else(|e| panic!("{mode:?} {interpolation:?}: {}", e.emit_to_string(&source)));
    module
}

/// (member name, offset) of a named struct, and its size.
fn layout(module: &naga::Module, name: &str) -> (Vec<(String, u32)>, u32) {
    for (_, ty) in module.types.iter() {
        if let (Some(true), naga::TypeInner::Struct { members, span }) =
            (ty.name.as_deref().map(|n| n == name), &ty.inner)
        {
            let members = members
                .iter()
                .map(|m| (m.name.clone().unwrap_or_default(), m.offset))
                .collect();
            return (members, *span);
        }
    }
    panic!("struct {name} not found in the shader");
}

macro_rules! assert_layout {
    ($module:expr, $wgsl:literal, $rust:ty, [$($field:ident),* $(,)?]) => {{
        let (members, span) = layout($module, $wgsl);
        let rust: Vec<(String, u32)> = vec![$((stringify!($field).to_string(), offset_of!($rust, $field) as u32)),*];
        assert_eq!(members, rust, "{} field names and offsets", $wgsl);
        assert_eq!(span as usize, size_of::<$rust>(), "{} size", $wgsl);
    }};
}

#[test]
fn every_variant_validates_and_uniforms_match_the_rust_structs() {
    for mode in [
        ShadingMode::Flat,
        ShadingMode::Gouraud,
        ShadingMode::Phong,
        ShadingMode::Reference,
    ] {
        for interpolation in [Interpolation::Perspective, Interpolation::Affine] {
            let module = module(mode, interpolation);
            if mode == ShadingMode::Reference {
                assert_layout!(
                    &module,
                    "SurfaceUniforms",
                    SurfaceUniforms,
                    [center, kind, radius, minor_radius, _pad0, _pad1]
                );
            }
            assert_layout!(
                &module,
                "Light",
                LightUniform,
                [
                    position, kind, direction, _pad0, diffuse, _pad1, specular, _pad2
                ]
            );
            assert_layout!(
                &module,
                "Material",
                MaterialUniform,
                [
                    emissive, shininess, ambient, _pad0, diffuse, _pad1, specular, _pad2
                ]
            );
            assert_layout!(
                &module,
                "FrameUniforms",
                FrameUniforms,
                [
                    clip_from_world,
                    eye_in_world,
                    light_count,
                    ambient_light,
                    model,
                    material,
                    lights,
                    renormalize,
                    gamma_srgb,
                    terms,
                    gate_specular,
                    world_from_clip,
                    forward_in_world,
                    near,
                    far,
                    affine,
                    _pad1,
                    _pad2,
                    world_from_object
                ]
            );
        }
    }
}

#[test]
fn the_normal_error_view_validates_in_both_interpolations() {
    for interpolation in [Interpolation::Perspective, Interpolation::Affine] {
        let source = normal_error_source(interpolation);
        let module = naga::front::wgsl::parse_str(&source)
            .unwrap_or_else(|e| panic!("{interpolation:?}: {}", e.emit_to_string(&source)));
        Validator::new(ValidationFlags::all(), Capabilities::all())
            .validate(&module)
            .unwrap_or_else(|e| panic!("{interpolation:?}: {}", e.emit_to_string(&source)));
        assert_layout!(
            &module,
            "SurfaceUniforms",
            SurfaceUniforms,
            [center, kind, radius, minor_radius, _pad0, _pad1]
        );
    }
}

#[test]
fn interpolation_variants_differ_only_in_the_affine_flag_and_never_use_linear() {
    for mode in [ShadingMode::Gouraud, ShadingMode::Phong] {
        let perspective = shader_source(mode, Interpolation::Perspective).unwrap();
        let affine = shader_source(mode, Interpolation::Affine).unwrap();
        assert!(perspective.contains("affine_w(out.clip_position, false)"));
        assert!(affine.contains("affine_w(out.clip_position, true)"));
        // `@interpolate(linear)` is clipped wrongly by some drivers: no code line uses it.
        for source in [&perspective, &affine] {
            let code = source.lines().filter(|l| !l.trim_start().starts_with("//"));
            assert!(code.clone().all(|l| !l.contains("@interpolate(linear)")));
            assert!(
                code.clone().all(|l| !l.contains("AFFINE")),
                "placeholder left"
            );
        }
        assert_eq!(
            perspective.replace("false", "true"),
            affine.replace("false", "true")
        );
    }
}

#[test]
fn the_teaching_views_compute_modules_validate() {
    use shading_gpu::shaders::{derivative_source, error_map_source};
    for (name, source) in [
        ("derivative", derivative_source()),
        ("error map", error_map_source()),
    ] {
        let module = naga::front::wgsl::parse_str(&source)
            .unwrap_or_else(|e| panic!("{name}: {}", e.emit_to_string(&source)));
        Validator::new(ValidationFlags::all(), Capabilities::all())
            .validate(&module)
            .unwrap_or_else(|e| panic!("{name}: {}", e.emit_to_string(&source)));
        assert!(
            module
                .entry_points
                .iter()
                .all(|e| e.stage == naga::ShaderStage::Compute),
            "{name}: compute passes only"
        );
    }
}

/// The value of the WGSL constant `name` (a literal).
fn constant(module: &naga::Module, name: &str) -> f64 {
    let (_, c) = module
        .constants
        .iter()
        .find(|(_, c)| c.name.as_deref() == Some(name))
        .unwrap_or_else(|| panic!("no constant {name}"));
    match module.global_expressions[c.init] {
        naga::Expression::Literal(naga::Literal::F32(v)) => f64::from(v),
        naga::Expression::Literal(naga::Literal::U32(v)) => f64::from(v),
        naga::Expression::Literal(naga::Literal::I32(v)) => f64::from(v),
        ref e => panic!("{name} is not a literal: {e:?}"),
    }
}

#[test]
fn the_teaching_views_constants_are_shading_cores() {
    use shading_core::derivative as d;
    use shading_gpu::shaders::{derivative_source, error_map_source};
    let derivative = naga::front::wgsl::parse_str(&derivative_source()).unwrap();
    assert_eq!(
        constant(&derivative, "BINS_PER_OCTAVE"),
        f64::from(d::BINS_PER_OCTAVE)
    );
    assert_eq!(
        constant(&derivative, "LOWEST_OCTAVE"),
        f64::from(d::LOWEST_OCTAVE)
    );
    assert_eq!(
        constant(&derivative, "HISTOGRAM_BINS"),
        f64::from(d::HISTOGRAM_BINS)
    );
    assert_eq!(
        constant(&derivative, "SCALE_PERCENTILE"),
        f64::from(d::SCALE_PERCENTILE)
    );
    assert_eq!(constant(&derivative, "MIN_SCALE"), f64::from(d::MIN_SCALE));
    let error_map = naga::front::wgsl::parse_str(&error_map_source()).unwrap();
    assert_eq!(
        constant(&error_map, "ERROR_RANGE_CODES"),
        f64::from(shading_core::error_map::ERROR_RANGE_CODES)
    );
}

/// The shader lab's prelude (`shaders/glsl/shadelab.glsl`) declares the same uniform block
/// in GLSL's std140: the same offsets and size as `FrameUniforms`, under the lecture's names.
#[test]
fn the_prelude_uniform_block_has_the_rust_layout() {
    let stage = compile_stage(Stage::Fragment, PHONG.fragment).expect("phong.frag compiles");
    let module = &stage.module;
    let offsets = |names: &[&str], rust: &[usize]| -> Vec<(String, u32)> {
        names
            .iter()
            .zip(rust)
            .map(|(n, o)| ((*n).to_string(), *o as u32))
            .collect()
    };
    let (light, light_size) = layout(module, "LightInfo");
    assert_eq!(
        light,
        offsets(
            &[
                "position",
                "kind",
                "direction",
                "pad0",
                "I_D",
                "pad1",
                "I_S",
                "pad2"
            ],
            &[
                offset_of!(LightUniform, position),
                offset_of!(LightUniform, kind),
                offset_of!(LightUniform, direction),
                offset_of!(LightUniform, _pad0),
                offset_of!(LightUniform, diffuse),
                offset_of!(LightUniform, _pad1),
                offset_of!(LightUniform, specular),
                offset_of!(LightUniform, _pad2),
            ]
        )
    );
    assert_eq!(light_size as usize, size_of::<LightUniform>());
    let (material, material_size) = layout(module, "MaterialInfo");
    assert_eq!(
        material,
        offsets(
            &["I_E", "h", "k_A", "pad0", "k_D", "pad1", "k_S", "pad2"],
            &[
                offset_of!(MaterialUniform, emissive),
                offset_of!(MaterialUniform, shininess),
                offset_of!(MaterialUniform, ambient),
                offset_of!(MaterialUniform, _pad0),
                offset_of!(MaterialUniform, diffuse),
                offset_of!(MaterialUniform, _pad1),
                offset_of!(MaterialUniform, specular),
                offset_of!(MaterialUniform, _pad2),
            ]
        )
    );
    assert_eq!(material_size as usize, size_of::<MaterialUniform>());
    let (frame, frame_size) = layout(module, "Frame");
    let names: Vec<&str> = frame.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(
        names,
        [
            "clip_from_world",
            "eye_in_world",
            "light_count",
            "I_A",
            "model",
            "material",
            "light",
            "renormalize",
            "gamma_srgb",
            "terms",
            "gate_specular",
            "world_from_clip",
            "forward_in_world",
            "near",
            "far",
            "affine",
            "pad1",
            "pad2",
            "world_from_object"
        ]
    );
    let rust = [
        offset_of!(FrameUniforms, clip_from_world),
        offset_of!(FrameUniforms, eye_in_world),
        offset_of!(FrameUniforms, light_count),
        offset_of!(FrameUniforms, ambient_light),
        offset_of!(FrameUniforms, model),
        offset_of!(FrameUniforms, material),
        offset_of!(FrameUniforms, lights),
        offset_of!(FrameUniforms, renormalize),
        offset_of!(FrameUniforms, gamma_srgb),
        offset_of!(FrameUniforms, terms),
        offset_of!(FrameUniforms, gate_specular),
        offset_of!(FrameUniforms, world_from_clip),
        offset_of!(FrameUniforms, forward_in_world),
        offset_of!(FrameUniforms, near),
        offset_of!(FrameUniforms, far),
        offset_of!(FrameUniforms, affine),
        offset_of!(FrameUniforms, _pad1),
        offset_of!(FrameUniforms, _pad2),
        offset_of!(FrameUniforms, world_from_object),
    ];
    let glsl: Vec<usize> = frame.iter().map(|(_, o)| *o as usize).collect();
    assert_eq!(glsl, rust, "Frame offsets against FrameUniforms");
    assert_eq!(frame_size as usize, size_of::<FrameUniforms>());
}
