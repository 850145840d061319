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
    /// Both models, Phong first.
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
    /// Point or directional.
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
    /// Which specular term the equation uses.
    pub model: IlluminationModel,
    /// I_A.
    pub ambient: Vec3,
    /// The lights summed over.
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
    /// Whether I_E is summed.
    pub emissive: bool,
    /// Whether k_A I_A is summed.
    pub ambient: bool,
    /// Whether the lights' diffuse terms are summed.
    pub diffuse: bool,
    /// Whether the lights' specular terms are summed.
    pub specular: bool,
}

impl TermMask {
    /// Every term summed.
    pub const ALL: Self = Self {
        emissive: true,
        ambient: true,
        diffuse: true,
        specular: true,
    };

    const NONE: Self = Self {
        emissive: false,
        ambient: false,
        diffuse: false,
        specular: false,
    };

    /// Each term alone, with the equation's name for it: I_E, k_A I_A, diffuse, specular.
    pub const EACH: [(&'static str, Self); 4] = [
        (
            "I_E",
            Self {
                emissive: true,
                ..Self::NONE
            },
        ),
        (
            "k_A I_A",
            Self {
                ambient: true,
                ..Self::NONE
            },
        ),
        (
            "diffuse",
            Self {
                diffuse: true,
                ..Self::NONE
            },
        ),
        (
            "specular",
            Self {
                specular: true,
                ..Self::NONE
            },
        ),
    ];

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
    /// I_E, linear light.
    pub emissive: Vec3,
    /// k_A I_A, linear light.
    pub ambient: Vec3,
    /// The lights' diffuse terms summed, `k_D I_D max(n.l, 0)`, linear light.
    pub diffuse: Vec3,
    /// The lights' specular terms summed, `k_S I_S (v.r)^h` or `(n.h)^h`, linear light.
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

/// One light's diffuse and specular terms, `k_D I_D (n.l)` and `k_S I_S (v.r)^h` (or
/// `(n.h)^h`), with the guards of [`illuminate_terms`], which sums them over the lights.
/// `v` is the unit vector to the eye.
#[must_use]
#[inline]
pub fn light_terms(
    light: &Light,
    point_in_world: Vec3,
    n: Vec3,
    v: Vec3,
    material: &Material,
    lighting: &Lighting,
) -> (Vec3, Vec3) {
    let skip = lighting.skip_unneeded_work;
    if skip && light.is_dark() {
        // A light with zero I_D and I_S adds exactly nothing.
        return (Vec3::ZERO, Vec3::ZERO);
    }
    let l = light.l_in_world(point_in_world);
    let n_dot_l = n.dot(l);
    if n_dot_l <= 0.0 && lighting.gate_specular {
        // Light behind the surface: no diffuse and no specular.
        return (Vec3::ZERO, Vec3::ZERO);
    }
    let diffuse = material.diffuse * light.diffuse * n_dot_l.max(0.0);
    if skip && (material.specular == Vec3::ZERO || light.specular == Vec3::ZERO) {
        // k_S I_S = 0: the specular term is zero whatever the cosine.
        return (diffuse, Vec3::ZERO);
    }
    let cosine = specular_cosine(lighting.model, n, l, v);
    let mut specular = Vec3::ZERO;
    if cosine > 0.0 {
        let power = specular_power(cosine.min(1.0), material.shininess.max(0.0), skip);
        specular = material.specular * light.specular * power;
    }
    (diffuse, specular)
}

/// Evaluates the equation at one point, each term apart.
///
/// `n_in_world` is used as given (not renormalized here); `eye_in_world` is the camera
/// position. See the module documentation for the guards.
#[must_use]
#[inline]
pub fn illuminate_terms(
    point_in_world: Vec3,
    n_in_world: Vec3,
    eye_in_world: Vec3,
    material: &Material,
    lighting: &Lighting,
) -> Terms {
    let n = n_in_world;
    let v = (eye_in_world - point_in_world).normalize_or_zero();
    let mut diffuse = Vec3::ZERO;
    let mut specular = Vec3::ZERO;
    for light in &lighting.lights {
        let (d, s) = light_terms(light, point_in_world, n, v, material, lighting);
        diffuse += d;
        specular += s;
    }
    Terms {
        emissive: material.emissive,
        ambient: material.ambient * lighting.ambient,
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
