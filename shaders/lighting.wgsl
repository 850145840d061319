// The lecture's illumination equation, per RGB channel, in linear light:
//
//   I = I_E + k_A I_A + sum over lights of [ k_D I_D (n.l) + k_S I_S (v.r)^h ]
//
// Same names, same order of terms and the same guards as
// crates/shading-core/src/illumination.rs; read them side by side. This file is joined in
// front of flat.wgsl, gouraud.wgsl and phong.wgsl when they are loaded (WGSL has no
// include), together with color.wgsl.

const MAX_LIGHTS: u32 = 8u;
const LIGHT_POINT: u32 = 0u;
const LIGHT_DIRECTIONAL: u32 = 1u;
const MODEL_PHONG: u32 = 0u;
const MODEL_BLINN_PHONG: u32 = 1u;

struct Light {
    position: vec3<f32>,   // world position (point lights)
    kind: u32,             // LIGHT_POINT or LIGHT_DIRECTIONAL
    direction: vec3<f32>,  // world direction the light travels (directional lights)
    _pad0: f32,
    diffuse: vec3<f32>,    // I_D
    _pad1: f32,
    specular: vec3<f32>,   // I_S
    _pad2: f32,
}

struct Material {
    emissive: vec3<f32>,   // I_E
    shininess: f32,        // h
    ambient: vec3<f32>,    // k_A
    _pad0: f32,
    diffuse: vec3<f32>,    // k_D
    _pad1: f32,
    specular: vec3<f32>,   // k_S
    _pad2: f32,
}

struct FrameUniforms {
    clip_from_world: mat4x4<f32>,
    eye_in_world: vec3<f32>,
    light_count: u32,
    ambient_light: vec3<f32>,  // I_A
    model: u32,                // MODEL_PHONG or MODEL_BLINN_PHONG
    material: Material,
    lights: array<Light, 8>,
    renormalize: u32,          // Phong: renormalize the interpolated normal
    gamma_srgb: u32,           // 1: encode with sRGB, 0: write linear values
    terms: u32,                // the terms summed: emissive 1, ambient 2, diffuse 4, specular 8
    gate_specular: u32,        // 1: specular only where n.l > 0 (0: the deliberate mistake)
    world_from_clip: mat4x4<f32>, // the inverse of clip_from_world (reference.wgsl's rays)
    forward_in_world: vec3<f32>,  // the camera's unit viewing direction
    near: f32,
    far: f32,
    affine: u32,               // 1: affine interpolation (read by the shader lab's GLSL)
    _pad1: f32,
    _pad2: f32,
    world_from_object: mat4x4<f32>, // the scene's [mesh] scale (read by the shader lab's GLSL)
}

@group(0) @binding(0) var<uniform> u: FrameUniforms;

// glam's normalize_or: a zero vector becomes `fallback`.
fn normalize_or(v: vec3<f32>, fallback: vec3<f32>) -> vec3<f32> {
    let length_squared = dot(v, v);
    if length_squared > 0.0 {
        return v * inverseSqrt(length_squared);
    }
    return fallback;
}

// glam's normalize_or_zero: a zero vector stays zero.
fn normalize_or_zero(v: vec3<f32>) -> vec3<f32> {
    let length_squared = dot(v, v);
    if length_squared > 0.0 {
        return v * inverseSqrt(length_squared);
    }
    return vec3<f32>(0.0);
}

// Unit vector from the point towards the light, or zero when undefined.
fn l_in_world(light: Light, point_in_world: vec3<f32>) -> vec3<f32> {
    if light.kind == LIGHT_DIRECTIONAL {
        return normalize_or_zero(-light.direction);
    }
    return normalize_or_zero(light.position - point_in_world);
}

// v.r with r = reflect(-l, n) (Phong), or n.h with h = normalize(l + v) (Blinn-Phong).
fn specular_cosine(n: vec3<f32>, l: vec3<f32>, v: vec3<f32>) -> f32 {
    if u.model == MODEL_BLINN_PHONG {
        let h = normalize_or_zero(l + v);
        return dot(n, h);
    }
    let r = reflect(-l, n);
    return dot(v, r);
}

// The equation at one point. The normal is used as given (the caller renormalizes).
fn illuminate(point_in_world: vec3<f32>, n_in_world: vec3<f32>) -> vec3<f32> {
    let n = n_in_world;
    let v = normalize_or_zero(u.eye_in_world - point_in_world);
    let emissive = u.material.emissive;
    let ambient = u.material.ambient * u.ambient_light;
    var diffuse = vec3<f32>(0.0);
    var specular = vec3<f32>(0.0);
    for (var i = 0u; i < min(u.light_count, MAX_LIGHTS); i = i + 1u) {
        let light = u.lights[i];
        let l = l_in_world(light, point_in_world);
        let n_dot_l = dot(n, l);
        if n_dot_l <= 0.0 && u.gate_specular == 1u {
            // Light behind the surface: no diffuse and no specular.
            continue;
        }
        diffuse = diffuse + u.material.diffuse * light.diffuse * max(n_dot_l, 0.0);
        let cosine = specular_cosine(n, l, v);
        if cosine > 0.0 {
            let power = pow(min(cosine, 1.0), max(u.material.shininess, 0.0));
            specular = specular + u.material.specular * light.specular * power;
        }
    }
    return masked_total(emissive, ambient, diffuse, specular);
}

// The sum of the terms u.terms selects (all of them, except in the per-term view).
fn masked_total(emissive: vec3<f32>, ambient: vec3<f32>, diffuse: vec3<f32>, specular: vec3<f32>) -> vec3<f32> {
    var total = vec3<f32>(0.0);
    if (u.terms & 1u) != 0u { total = total + emissive; }
    if (u.terms & 2u) != 0u { total = total + ambient; }
    if (u.terms & 4u) != 0u { total = total + diffuse; }
    if (u.terms & 8u) != 0u { total = total + specular; }
    return total;
}
