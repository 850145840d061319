//! The illumination equation: hand-computed values, the guards, and property tests that
//! no finite input gives NaN or infinity.

use proptest::prelude::*;
use shading_core::glam::Vec3;
use shading_core::illumination::*;

fn white_point_light(position: Vec3) -> Lighting {
    Lighting {
        model: IlluminationModel::Phong,
        ambient: Vec3::ONE,
        lights: vec![Light {
            position,
            ..Light::default()
        }],
        ..Lighting::default()
    }
}

fn grey(kd: f32, ks: f32, h: f32) -> Material {
    Material {
        emissive: Vec3::ZERO,
        ambient: Vec3::splat(0.1),
        diffuse: Vec3::splat(kd),
        specular: Vec3::splat(ks),
        shininess: h,
    }
}

#[test]
fn hand_computed_head_on() {
    // Light and eye straight above the point: n.l = 1, r = n, v.r = 1.
    // I = 0 + 0.1*1 + 0.6*1*1 + 0.3*1*1^h = 1.0 for any h.
    let lighting = white_point_light(Vec3::new(0.0, 0.0, 5.0));
    let m = grey(0.6, 0.3, 17.0);
    let i = illuminate(Vec3::ZERO, Vec3::Z, Vec3::new(0.0, 0.0, 2.0), &m, &lighting);
    assert!(i.abs_diff_eq(Vec3::splat(1.0), 1e-6), "{i}");
}

#[test]
fn hand_computed_phong_at_45_degrees() {
    // Light at 45 degrees in the xz-plane, eye straight above.
    // n.l = cos 45 = 0.70711; r = (-0.70711, 0, 0.70711); v = z so v.r = 0.70711.
    // I = 0.1 + 0.5*0.70711 + 0.4*0.70711^2 = 0.1 + 0.353553 + 0.2 = 0.653553.
    let lighting = white_point_light(Vec3::new(1.0, 0.0, 1.0));
    let m = grey(0.5, 0.4, 2.0);
    let i = illuminate(Vec3::ZERO, Vec3::Z, Vec3::new(0.0, 0.0, 3.0), &m, &lighting);
    assert!(i.abs_diff_eq(Vec3::splat(0.653_553), 1e-5), "{i}");
}

#[test]
fn hand_computed_blinn_phong_at_45_degrees() {
    // Same geometry; h = normalize(l + v) is 22.5 degrees off n: n.h = cos 22.5 = 0.92388.
    // I = 0.1 + 0.5*0.70711 + 0.4*0.92388^4 = 0.1 + 0.353553 + 0.4*0.728553 = 0.744975.
    let mut lighting = white_point_light(Vec3::new(1.0, 0.0, 1.0));
    lighting.model = IlluminationModel::BlinnPhong;
    let m = grey(0.5, 0.4, 4.0);
    let i = illuminate(Vec3::ZERO, Vec3::Z, Vec3::new(0.0, 0.0, 3.0), &m, &lighting);
    assert!(i.abs_diff_eq(Vec3::splat(0.744_975), 1e-5), "{i}");
}

#[test]
fn directional_light_and_per_channel_colours() {
    // A red directional light shining straight down on an upward normal: only the red
    // channel gets diffuse; k_A I_A is the same on all channels.
    let lighting = Lighting {
        model: IlluminationModel::Phong,
        ambient: Vec3::new(0.5, 0.5, 0.5),
        lights: vec![Light {
            kind: LightKind::Directional,
            direction: Vec3::new(0.0, -2.0, 0.0),
            diffuse: Vec3::new(1.0, 0.0, 0.0),
            specular: Vec3::ZERO,
            ..Light::default()
        }],
        ..Lighting::default()
    };
    let m = grey(0.8, 0.0, 1.0);
    let i = illuminate(Vec3::ZERO, Vec3::Y, Vec3::new(0.0, 5.0, 5.0), &m, &lighting);
    assert!(i.abs_diff_eq(Vec3::new(0.85, 0.05, 0.05), 1e-6), "{i}");
}

#[test]
fn no_lights_gives_emissive_plus_ambient() {
    let lighting = Lighting {
        lights: vec![],
        ..Lighting::default()
    };
    let mut m = grey(1.0, 1.0, 8.0);
    m.emissive = Vec3::new(0.2, 0.0, 0.0);
    let i = illuminate(Vec3::ZERO, Vec3::Z, Vec3::Z, &m, &lighting);
    assert!(i.abs_diff_eq(Vec3::new(0.3, 0.1, 0.1), 1e-6));
}

#[test]
fn shininess_zero_gives_full_specular_only_where_lit() {
    // (v.r)^0 = 1 where v.r > 0 and n.l > 0, and 0 elsewhere (no 0^0).
    let lighting = white_point_light(Vec3::new(1.0, 0.0, 1.0));
    let m = grey(0.0, 0.5, 0.0);
    let t = illuminate_terms(Vec3::ZERO, Vec3::Z, Vec3::new(0.0, 0.0, 3.0), &m, &lighting);
    assert_eq!(t.specular, Vec3::splat(0.5));
    // Eye on the same side as the light: v.r < 0, no specular even at h = 0.
    let t = illuminate_terms(Vec3::ZERO, Vec3::Z, Vec3::new(3.0, 0.0, 0.1), &m, &lighting);
    assert_eq!(t.specular, Vec3::ZERO);
}

#[test]
fn the_per_term_view_sums_to_the_whole() {
    // Each term alone, summed, is the full equation; none is the zero colour.
    let lighting = white_point_light(Vec3::new(1.0, 0.5, 1.0));
    let mut m = grey(0.5, 0.4, 8.0);
    m.emissive = Vec3::splat(0.05);
    let (p, n, eye) = (Vec3::ZERO, Vec3::Z, Vec3::new(0.2, 0.0, 3.0));
    let full = illuminate(p, n, eye, &m, &lighting);
    let only = |mask: TermMask| {
        illuminate(
            p,
            n,
            eye,
            &m,
            &Lighting {
                terms: mask,
                ..lighting.clone()
            },
        )
    };
    let none = TermMask {
        emissive: false,
        ambient: false,
        diffuse: false,
        specular: false,
    };
    let parts = [
        only(TermMask {
            emissive: true,
            ..none
        }),
        only(TermMask {
            ambient: true,
            ..none
        }),
        only(TermMask {
            diffuse: true,
            ..none
        }),
        only(TermMask {
            specular: true,
            ..none
        }),
    ];
    assert!(parts.iter().all(|c| c.min_element() > 0.0), "{parts:?}");
    assert!(
        (parts.iter().copied().sum::<Vec3>() - full)
            .abs()
            .max_element()
            < 1e-6
    );
    assert_eq!(only(none), Vec3::ZERO);
    assert_eq!(TermMask::ALL.bits(), 15);
}

#[test]
fn ungated_specular_lights_the_dark_side() {
    // Light behind the surface (n.l < 0) but the eye near the mirror direction of -l:
    // the gated equation gives only ambient; the mistake adds a highlight.
    let lighting = white_point_light(Vec3::new(1.0, 0.0, -0.2));
    let m = grey(0.5, 0.8, 4.0);
    let eye = Vec3::new(-1.0, 0.0, -0.2) * 3.0;
    let gated = illuminate_terms(Vec3::ZERO, Vec3::Z, eye, &m, &lighting);
    let ungated = illuminate_terms(
        Vec3::ZERO,
        Vec3::Z,
        eye,
        &m,
        &Lighting {
            gate_specular: false,
            ..lighting
        },
    );
    assert_eq!(gated.specular, Vec3::ZERO);
    assert!(ungated.specular.x > 0.1, "{ungated:?}");
    assert_eq!(
        ungated.diffuse,
        Vec3::ZERO,
        "diffuse is clamped at 0 either way"
    );
}

#[test]
fn squaring_matches_powf() {
    for h in [0.0f32, 1.0, 2.0, 7.0, 32.0, 100.0, 1000.0, 4096.0] {
        for c in [0.0f32, 0.1, 0.5, 0.9, 0.99, 0.999_9, 1.0] {
            let (fast, slow) = (specular_power(c, h, true), specular_power(c, h, false));
            // Twelve squarings at most: a relative error far below one 8-bit code.
            assert!(
                (fast - slow).abs() <= 4e-5 * slow.max(1e-3),
                "{c}^{h}: {fast} vs {slow}"
            );
        }
    }
    // Non-integer exponents always take powf.
    assert_eq!(specular_power(0.5, 2.5, true), 0.5f32.powf(2.5));
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 2000, ..ProptestConfig::default() })]

    /// Skipping unneeded work never changes a colour by more than float rounding.
    #[test]
    fn skipping_unneeded_work_does_not_change_the_result(
        p in vec3(2.0), n in vec3(1.0), eye in vec3(5.0), lp in vec3(5.0),
        ks in prop_oneof![Just(0.0f32), 0.0f32..1.0], is in prop_oneof![Just(0.0f32), 0.0f32..1.0],
        id in prop_oneof![Just(0.0f32), 0.0f32..1.0], h in prop_oneof![(0u32..300).prop_map(|h| h as f32), 0.0f32..300.0],
        model in model(),
    ) {
        let n = n.normalize_or_zero();
        let light = Light { position: lp, diffuse: Vec3::splat(id), specular: Vec3::splat(is), ..Light::default() };
        let fast = Lighting { model, lights: vec![light, Light { diffuse: Vec3::ZERO, specular: Vec3::ZERO, ..light }], ..Lighting::default() };
        let slow = Lighting { skip_unneeded_work: false, ..fast.clone() };
        let m = grey(0.6, ks, h);
        let (a, b) = (illuminate(p, n, eye, &m, &fast), illuminate(p, n, eye, &m, &slow));
        prop_assert!((a - b).abs().max_element() <= 1e-5 * b.max_element().max(1.0), "{a} vs {b}");
    }
}

#[test]
fn degenerate_geometry_is_finite() {
    let lighting = white_point_light(Vec3::ZERO);
    let m = grey(0.5, 0.5, 10_000.0);
    // Light exactly at the point, eye exactly at the point, zero normal.
    for (p, n, eye) in [
        (Vec3::ZERO, Vec3::Z, Vec3::Z),
        (Vec3::Z, Vec3::Z, Vec3::Z),
        (Vec3::X, Vec3::ZERO, Vec3::Z),
    ] {
        let i = illuminate(p, n, eye, &m, &lighting);
        assert!(i.is_finite(), "{p} {n} {eye} -> {i}");
    }
}

fn vec3(range: f32) -> impl Strategy<Value = Vec3> {
    (-range..range, -range..range, -range..range).prop_map(|(x, y, z)| Vec3::new(x, y, z))
}

fn colour() -> impl Strategy<Value = Vec3> {
    (0.0f32..4.0, 0.0f32..4.0, 0.0f32..4.0).prop_map(|(x, y, z)| Vec3::new(x, y, z))
}

fn model() -> impl Strategy<Value = IlluminationModel> {
    prop_oneof![
        Just(IlluminationModel::Phong),
        Just(IlluminationModel::BlinnPhong)
    ]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 2000, ..ProptestConfig::default() })]

    /// No finite input gives NaN or infinity, including non-unit and zero normals,
    /// colours above 1 and shininess up to 10 000.
    #[test]
    fn finite_inputs_give_finite_output(
        p in vec3(10.0), n in vec3(2.0), eye in vec3(10.0), lp in vec3(10.0),
        kd in colour(), ks in colour(), id in colour(), is in colour(),
        h in 0.0f32..10_000.0, model in model(), directional in any::<bool>(),
    ) {
        let light = Light {
            kind: if directional { LightKind::Directional } else { LightKind::Point },
            position: lp, direction: lp, diffuse: id, specular: is,
        };
        let lighting = Lighting { model, ambient: Vec3::ONE, lights: vec![light], ..Lighting::default() };
        let m = Material { emissive: Vec3::ZERO, ambient: kd, diffuse: kd, specular: ks, shininess: h };
        let i = illuminate(p, n, eye, &m, &lighting);
        prop_assert!(i.is_finite(), "{i}");
        prop_assert!(i.min_element() >= 0.0);
    }

    /// More k_D or more I_D never darkens a point (monotone in each).
    #[test]
    fn monotone_in_kd_and_id(
        p in vec3(2.0), n in vec3(1.0), eye in vec3(5.0), lp in vec3(5.0),
        kd in 0.0f32..2.0, dk in 0.0f32..2.0, id in 0.0f32..2.0, di in 0.0f32..2.0,
        model in model(),
    ) {
        let n = n.normalize_or_zero();
        let eval = |kd: f32, id: f32| {
            let lighting = Lighting { model, ambient: Vec3::ONE, lights: vec![Light {
                position: lp, diffuse: Vec3::splat(id), ..Light::default() }], ..Lighting::default() };
            illuminate(p, n, eye, &grey(kd, 0.5, 16.0), &lighting).x
        };
        prop_assert!(eval(kd + dk, id) >= eval(kd, id));
        prop_assert!(eval(kd, id + di) >= eval(kd, id));
    }

    /// Where n.l <= 0 there is no specular, whatever the eye and the model.
    #[test]
    fn no_specular_when_light_is_behind(
        n in vec3(1.0), l_dir in vec3(1.0), eye in vec3(5.0), model in model(), h in 0.0f32..200.0,
    ) {
        let n = n.normalize_or(Vec3::Z);
        // Mirror the light to the back of the surface: n.l <= 0.
        let l_dir = if n.dot(l_dir) > 0.0 { l_dir - 2.0 * n.dot(l_dir) * n } else { l_dir };
        let lp = l_dir * 3.0;
        let lighting = Lighting { model, ambient: Vec3::ONE, lights: vec![Light { position: lp, ..Light::default() }], ..Lighting::default() };
        let t = illuminate_terms(Vec3::ZERO, n, eye, &grey(0.5, 1.0, h), &lighting);
        prop_assert_eq!(t.specular, Vec3::ZERO);
        prop_assert_eq!(t.diffuse, Vec3::ZERO);
    }
}
