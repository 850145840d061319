//! The lecture's local illumination equation, per RGB channel, in linear light:
//!
//! ```text
//! I = I_E + k_A I_A + sum over lights i of [ k_D I_D,i (n.l_i) + k_S I_S,i (v.r_i)^h ]
//! ```
//!
//! with `r = reflect(-l, n)` (Phong 1975), or, for the Blinn-Phong model (Blinn 1977), the
//! halfway vector `h = normalize(l + v)` and the term `(n.h)^h`.
//!
//! This is the function every shading mode evaluates; the modes differ only in *where* it is
//! evaluated (once per polygon, per vertex, per pixel). `shaders/lighting.wgsl` is the same
//! code, with the same names in the same order.
//!
//! Guards, so that no finite input gives NaN or infinity:
//! - every direction is built with `normalize_or_zero`: a light exactly at the shaded point,
//!   or the eye exactly at it, gives a zero vector, whose dot products are 0, so that light
//!   contributes nothing (or, for the eye, no specular);
//! - the normal is used as given (callers decide whether to renormalize: that is Phong
//!   shading's renormalize switch). A zero normal gives `n.l = 0`, so only I_E + k_A I_A;
//! - the specular cosine is clamped to [0, 1] before the power, so a non-unit normal
//!   cannot overflow `(v.r)^h` for h up to 10 000, and `0^0` never arises: the term is
//!   only evaluated when `n.l > 0` and the cosine is `> 0`, so `h = 0` gives exactly 1.

use glam::Vec3;
use serde::{Deserialize, Serialize};

/// Which specular term the equation uses; independent of the shading frequency.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum IlluminationModel {
    /// `(v.r)^h` with `r = reflect(-l, n)` (Phong 1975).
    #[default]
    Phong,
    /// `(n.h)^h` with `h = normalize(l + v)` (Blinn 1977).
    BlinnPhong,
}

impl IlluminationModel {
    pub const ALL: [Self; 2] = [Self::Phong, Self::BlinnPhong];

    /// The model's name.
    #[must_use]
    pub fn label(self) -> &'static str {
        match self {
            Self::Phong => "Phong",
            Self::BlinnPhong => "Blinn-Phong",
        }
    }

    /// The name with its specular term.
    #[must_use]
    pub fn label_with_term(self) -> &'static str {
        match self {
            Self::Phong => "Phong (v.r)^h",
            Self::BlinnPhong => "Blinn-Phong (n.h)^h",
        }
    }
}

/// Surface reflectance: the k's of the equation, linear RGB.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Material {
    /// I_E, light emitted by the surface itself.
    pub emissive: Vec3,
    /// k_A.
    pub ambient: Vec3,
    /// k_D.
    pub diffuse: Vec3,
    /// k_S.
    pub specular: Vec3,
    /// h, the specular exponent (0 to 10 000).
    pub shininess: f32,
}

impl Default for Material {
    fn default() -> Self {
        Self {
            emissive: Vec3::ZERO,
            ambient: Vec3::splat(0.1),
            diffuse: Vec3::new(0.7, 0.2, 0.2),
            specular: Vec3::splat(0.5),
            shininess: 32.0,
        }
    }
}

/// Where a light is.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum LightKind {
    /// At `position`; `l` varies over the surface.
    #[default]
    Point,
    /// Infinitely far, shining along `direction` (from the light into the scene).
    Directional,
}

/// One light of the sum, with its own diffuse and specular intensity.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Light {
    pub kind: LightKind,
    /// World position (point lights).
    pub position: Vec3,
    /// World direction the light travels (directional lights).
    pub direction: Vec3,
    /// I_D.
    pub diffuse: Vec3,
    /// I_S.
    pub specular: Vec3,
}

impl Default for Light {
    fn default() -> Self {
        Self {
            kind: LightKind::Point,
            position: Vec3::new(2.0, 2.0, 3.0),
            direction: Vec3::new(-1.0, -1.0, -1.0),
            diffuse: Vec3::ONE,
            specular: Vec3::ONE,
        }
    }
}

impl Light {
    /// Unit vector from `point_in_world` towards the light, or zero when undefined
    /// (a point light exactly at the point, a zero direction).
    #[must_use]
    #[inline]
    pub fn l_in_world(&self, point_in_world: Vec3) -> Vec3 {
        match self.kind {
            LightKind::Point => (self.position - point_in_world).normalize_or_zero(),
            LightKind::Directional => (-self.direction).normalize_or_zero(),
        }
    }

    /// A light whose I_D and I_S are both zero adds nothing and can be skipped.
    #[must_use]
    pub fn is_dark(&self) -> bool {
        self.diffuse == Vec3::ZERO && self.specular == Vec3::ZERO
    }
}

/// The light-dependent part of the scene: the model, the global ambient and the lights.
#[derive(Clone, Debug, PartialEq)]
pub struct Lighting {
    pub model: IlluminationModel,
    /// I_A.
    pub ambient: Vec3,
    pub lights: Vec<Light>,
    /// Which terms are summed (all of them, except in the per-term view).
    pub terms: TermMask,
    /// Specular only where n.l > 0. Turning this off is one of the lesson's deliberate
    /// mistakes: highlights then appear on the dark side of the terminator.
    pub gate_specular: bool,
    /// Skip work that cannot change the result: dark lights, the specular term when
    /// k_S or I_S is zero, `powf` for integer shininess. Off only to measure the gain.
    pub skip_unneeded_work: bool,
}

impl Default for Lighting {
    fn default() -> Self {
        Self {
            model: IlluminationModel::Phong,
            ambient: Vec3::ONE,
            lights: vec![Light::default()],
            terms: TermMask::ALL,
            gate_specular: true,
            skip_unneeded_work: true,
        }
    }
}

/// Which of the equation's four terms are summed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TermMask {
    pub emissive: bool,
    pub ambient: bool,
    pub diffuse: bool,
    pub specular: bool,
}

impl TermMask {
    pub const ALL: Self = Self {
        emissive: true,
        ambient: true,
        diffuse: true,
        specular: true,
    };

    /// The mask as bits (emissive 1, ambient 2, diffuse 4, specular 8), as the WGSL reads it.
    #[must_use]
    pub fn bits(self) -> u32 {
        u32::from(self.emissive)
            | u32::from(self.ambient) << 1
            | u32::from(self.diffuse) << 2
            | u32::from(self.specular) << 3
    }
}

impl Default for TermMask {
    fn default() -> Self {
        Self::ALL
    }
}

/// The four terms of the equation, kept apart (for the per-term view) and summed by
/// [`Terms::total`].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Terms {
    pub emissive: Vec3,
    pub ambient: Vec3,
    pub diffuse: Vec3,
    pub specular: Vec3,
}

impl Terms {
    /// I = I_E + k_A I_A + diffuse + specular.
    #[must_use]
    #[inline]
    pub fn total(&self) -> Vec3 {
        self.emissive + self.ambient + self.diffuse + self.specular
    }

    /// The sum of the terms `mask` selects.
    #[must_use]
    #[inline]
    pub fn masked_total(&self, mask: TermMask) -> Vec3 {
        let pick = |on: bool, v: Vec3| if on { v } else { Vec3::ZERO };
        pick(mask.emissive, self.emissive)
            + pick(mask.ambient, self.ambient)
            + pick(mask.diffuse, self.diffuse)
            + pick(mask.specular, self.specular)
    }
}

/// `reflect(-l, n)`: the mirror direction of the light about `n` (GLSL/WGSL `reflect`).
#[must_use]
#[inline]
pub fn reflect(incident: Vec3, n: Vec3) -> Vec3 {
    incident - 2.0 * n.dot(incident) * n
}

/// `cosine^shininess`. With `fast` and an integer exponent up to 4096, by repeated
/// squaring (about a dozen multiplications instead of `powf`'s log and exp); the result
/// differs from `powf` only in the last bits.
#[must_use]
#[inline]
pub fn specular_power(cosine: f32, shininess: f32, fast: bool) -> f32 {
    if fast && shininess.fract() == 0.0 && shininess <= 4096.0 {
        let mut exponent = shininess as u32;
        let mut base = cosine;
        let mut result = 1.0f32;
        while exponent > 0 {
            if exponent & 1 == 1 {
                result *= base;
            }
            base *= base;
            exponent >>= 1;
        }
        result
    } else {
        cosine.powf(shininess)
    }
}

/// The specular cosine for one light: `v.r` (Phong) or `n.h` (Blinn-Phong).
#[must_use]
#[inline]
pub fn specular_cosine(model: IlluminationModel, n: Vec3, l: Vec3, v: Vec3) -> f32 {
    match model {
        IlluminationModel::Phong => {
            let r = reflect(-l, n);
            v.dot(r)
        }
        IlluminationModel::BlinnPhong => {
            let h = (l + v).normalize_or_zero();
            n.dot(h)
        }
    }
}

/// Evaluates the equation at one point, each term apart.
///
/// `n_in_world` is used as given (not renormalized here); `eye_in_world` is the camera
/// position. See the module documentation for the guards.
#[must_use]
pub fn illuminate_terms(
    point_in_world: Vec3,
    n_in_world: Vec3,
    eye_in_world: Vec3,
    material: &Material,
    lighting: &Lighting,
) -> Terms {
    let n = n_in_world;
    let v = (eye_in_world - point_in_world).normalize_or_zero();
    let emissive = material.emissive;
    let ambient = material.ambient * lighting.ambient;
    let mut diffuse = Vec3::ZERO;
    let mut specular = Vec3::ZERO;
    let skip = lighting.skip_unneeded_work;
    let material_has_specular = material.specular != Vec3::ZERO;
    for light in &lighting.lights {
        if skip && light.is_dark() {
            // A light with zero I_D and I_S adds exactly nothing.
            continue;
        }
        let l = light.l_in_world(point_in_world);
        let n_dot_l = n.dot(l);
        if n_dot_l <= 0.0 && lighting.gate_specular {
            // Light behind the surface: no diffuse and no specular.
            continue;
        }
        diffuse += material.diffuse * light.diffuse * n_dot_l.max(0.0);
        if skip && (!material_has_specular || light.specular == Vec3::ZERO) {
            // k_S I_S = 0: the specular term is zero whatever the cosine.
            continue;
        }
        let cosine = specular_cosine(lighting.model, n, l, v);
        if cosine > 0.0 {
            let power = specular_power(cosine.min(1.0), material.shininess.max(0.0), skip);
            specular += material.specular * light.specular * power;
        }
    }
    Terms {
        emissive,
        ambient,
        diffuse,
        specular,
    }
}

/// Evaluates the equation at one point: `I = I_E + k_A I_A + sum [k_D I_D (n.l) + k_S I_S (v.r)^h]`
/// (only the terms `lighting.terms` selects).
#[must_use]
#[inline]
pub fn illuminate(
    point_in_world: Vec3,
    n_in_world: Vec3,
    eye_in_world: Vec3,
    material: &Material,
    lighting: &Lighting,
) -> Vec3 {
    illuminate_terms(point_in_world, n_in_world, eye_in_world, material, lighting)
        .masked_total(lighting.terms)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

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
}
