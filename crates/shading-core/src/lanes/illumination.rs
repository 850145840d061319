//! The illumination equation of [`crate::illumination`] at eight points at once: the same
//! names (`n`, `l`, `v`, `r`, `n_dot_l`, `cosine`) and the same steps, each on eight lanes.
//! What the scalar equation recomputes at every point (the masked emissive and ambient
//! terms, `k_D I_D` and `k_S I_S`, a directional light's `l`) is computed once per frame
//! in [`PreparedLighting`].
//!
//! One step the scalar path does not take: a light's specular term is left out where it is
//! too small to change an 8-bit code (and `pow` not run when that is so at all eight
//! points). With
//! `k_S I_S` at most `s` in every channel, `s cosine^h < e` where `e = 1 / (2 255 12.92 L)`
//! (half a code at the sRGB encode's steepest slope, 12.92, shared by `L` specular
//! lights), that is `cosine < (e / s)^(1/h)`. The term left out is then under half a code
//! in sum, so the image differs from the scalar one by at most a code there.

use fearless_simd::f32x8;
use fearless_simd::prelude::*;
use glam::Vec3;

use super::math::pow;
use crate::illumination::{IlluminationModel, LightKind, Lighting, Material};

/// Eight 3-vectors, one per lane (a structure of arrays).
#[derive(Clone, Copy, Debug)]
pub struct Vec3x8<S: Simd> {
    /// The x components.
    pub x: f32x8<S>,
    /// The y components.
    pub y: f32x8<S>,
    /// The z components.
    pub z: f32x8<S>,
}

impl<S: Simd> Vec3x8<S> {
    /// `v` in every lane.
    #[inline(always)]
    pub fn splat(simd: S, v: Vec3) -> Self {
        Self {
            x: f32x8::splat(simd, v.x),
            y: f32x8::splat(simd, v.y),
            z: f32x8::splat(simd, v.z),
        }
    }

    /// The lanes of `v`, one vector each.
    #[inline(always)]
    pub fn from_vec3s(simd: S, v: &[Vec3; 8]) -> Self {
        Self {
            x: f32x8::from_fn(simd, |i| v[i].x),
            y: f32x8::from_fn(simd, |i| v[i].y),
            z: f32x8::from_fn(simd, |i| v[i].z),
        }
    }

    /// Each lane's vector.
    #[inline(always)]
    pub fn to_vec3s(self) -> [Vec3; 8] {
        let (x, y, z) = (self.x.as_slice(), self.y.as_slice(), self.z.as_slice());
        std::array::from_fn(|i| Vec3::new(x[i], y[i], z[i]))
    }

    /// The dot product in each lane.
    #[inline(always)]
    pub fn dot(self, other: Self) -> f32x8<S> {
        self.x * other.x + self.y * other.y + self.z * other.z
    }

    /// Each lane's vector times its `s`.
    #[inline(always)]
    pub fn scale(self, s: f32x8<S>) -> Self {
        Self {
            x: self.x * s,
            y: self.y * s,
            z: self.z * s,
        }
    }

    /// Each lane's `s` times the constant `c`, per channel.
    #[inline(always)]
    pub fn of_scalar(c: Vec3, s: f32x8<S>) -> Self {
        Self {
            x: s * c.x,
            y: s * c.y,
            z: s * c.z,
        }
    }

    /// Each lane's vector made unit length, or zero where its length is 0 or not finite
    /// (glam's `normalize_or_zero`).
    #[inline(always)]
    pub fn normalize_or_zero(self) -> Self {
        let recip = 1.0 / self.dot(self).sqrt();
        let ok = recip.simd_gt(0.0) & recip.simd_lt(f32::INFINITY);
        let recip = ok.select(recip, f32x8::splat(recip.simd, 0.0));
        self.scale(recip)
    }
}

impl<S: Simd> std::ops::Add for Vec3x8<S> {
    type Output = Self;
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        Self {
            x: self.x + o.x,
            y: self.y + o.y,
            z: self.z + o.z,
        }
    }
}

impl<S: Simd> std::ops::Sub for Vec3x8<S> {
    type Output = Self;
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        Self {
            x: self.x - o.x,
            y: self.y - o.y,
            z: self.z - o.z,
        }
    }
}

/// One light, with what its terms need computed once.
#[derive(Clone, Copy, Debug)]
struct PreparedLight {
    /// A point light's position, in world space.
    position_in_world: Vec3,
    /// A directional light's `l`, the same at every point.
    l_in_world: Option<Vec3>,
    /// `k_D I_D`, or zero when the diffuse terms are not summed.
    diffuse: Vec3,
    /// `k_S I_S`, or `None` when the specular term adds nothing.
    specular: Option<Vec3>,
    /// Below this cosine at all eight points the specular term changes no 8-bit code.
    cosine_visible: f32,
}

/// A frame's material and lighting, prepared for [`illuminate`].
#[derive(Clone, Debug)]
pub struct PreparedLighting {
    eye_in_world: Vec3,
    /// The emissive and ambient terms, as masked: the same at every point.
    constant: Vec3,
    lights: Vec<PreparedLight>,
    model: IlluminationModel,
    gate_specular: bool,
    /// `h`, at least 0.
    shininess: f32,
}

/// Half an 8-bit code at the sRGB encode's steepest slope, in linear light.
const INVISIBLE: f64 = 1.0 / (2.0 * 255.0 * 12.92);

impl PreparedLighting {
    /// The terms that do not depend on the point, for the eye at `eye_in_world`.
    #[must_use]
    pub fn new(eye_in_world: Vec3, material: &Material, lighting: &Lighting) -> Self {
        let terms = lighting.terms;
        let mut constant = Vec3::ZERO;
        if terms.emissive {
            constant += material.emissive;
        }
        if terms.ambient {
            constant += material.ambient * lighting.ambient;
        }
        let shininess = material.shininess.max(0.0);
        // The scalar path's skips, taken as it takes them (`skip_unneeded_work`).
        let skip = lighting.skip_unneeded_work;
        let lit: Vec<_> = lighting
            .lights
            .iter()
            .filter(|light| !(skip && light.is_dark()))
            .collect();
        let specular_lights = lit
            .iter()
            .filter(|light| material.specular * light.specular != Vec3::ZERO)
            .count()
            .max(1);
        let invisible = INVISIBLE / specular_lights as f64;
        let lights = lit
            .into_iter()
            .map(|light| {
                let specular = material.specular * light.specular;
                let specular =
                    (terms.specular && !(skip && specular == Vec3::ZERO)).then_some(specular);
                let strongest = specular.map_or(0.0, |s| f64::from(s.max_element()));
                let cosine_visible = if !skip || shininess == 0.0 {
                    0.0
                } else {
                    (invisible / strongest).powf(1.0 / f64::from(shininess)) as f32
                };
                PreparedLight {
                    position_in_world: light.position,
                    l_in_world: (light.kind == LightKind::Directional)
                        .then(|| (-light.direction).normalize_or_zero()),
                    diffuse: if terms.diffuse {
                        material.diffuse * light.diffuse
                    } else {
                        Vec3::ZERO
                    },
                    specular,
                    cosine_visible,
                }
            })
            .collect();
        Self {
            eye_in_world,
            constant,
            lights,
            model: lighting.model,
            gate_specular: lighting.gate_specular,
            shininess,
        }
    }
}

/// [`crate::illumination::illuminate`] at eight points: `I = I_E + k_A I_A + sum [k_D I_D
/// (n.l) + k_S I_S (v.r)^h]`, the terms as masked, `n_in_world` used as given.
#[inline(always)]
pub fn illuminate<S: Simd>(
    simd: S,
    point_in_world: Vec3x8<S>,
    n_in_world: Vec3x8<S>,
    lighting: &PreparedLighting,
) -> Vec3x8<S> {
    let n = n_in_world;
    let v = (Vec3x8::splat(simd, lighting.eye_in_world) - point_in_world).normalize_or_zero();
    let mut diffuse = Vec3x8::splat(simd, Vec3::ZERO);
    let mut specular = diffuse;
    for light in &lighting.lights {
        let l = match light.l_in_world {
            Some(l) => Vec3x8::splat(simd, l),
            None => {
                (Vec3x8::splat(simd, light.position_in_world) - point_in_world).normalize_or_zero()
            }
        };
        let n_dot_l = n.dot(l);
        let lit = n_dot_l.simd_gt(0.0);
        if lighting.gate_specular && lit.all_false() {
            // Light behind the surface at all eight points: no diffuse and no specular.
            continue;
        }
        diffuse = diffuse + Vec3x8::of_scalar(light.diffuse, n_dot_l.max(0.0));
        let Some(k_s_i_s) = light.specular else {
            continue;
        };
        let cosine = match lighting.model {
            IlluminationModel::Phong => {
                // r = reflect(-l, n) = -l + 2 (n.l) n.
                let r = n.scale(n_dot_l + n_dot_l) - l;
                v.dot(r)
            }
            IlluminationModel::BlinnPhong => {
                let h = (l + v).normalize_or_zero();
                n.dot(h)
            }
        };
        let mut on = cosine.simd_gt(0.0);
        if lighting.gate_specular {
            on &= lit;
        }
        // Where the term would change no code it is left out, lane by lane (so that a
        // pixel's colour does not depend on its neighbours); pow runs only when a lane
        // needs it.
        let visible = on & cosine.simd_ge(light.cosine_visible);
        if visible.all_false() {
            continue;
        }
        let power = visible.select(
            pow(simd, cosine, lighting.shininess),
            f32x8::splat(simd, 0.0),
        );
        specular = specular + Vec3x8::of_scalar(k_s_i_s, power);
    }
    Vec3x8::splat(simd, lighting.constant) + diffuse + specular
}
