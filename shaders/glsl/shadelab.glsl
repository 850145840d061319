// shadelab.glsl: what every shader of the shader lab is given. It is joined in front of
// each vertex and fragment shader before they are compiled (GLSL 4.50, Vulkan rules), so a
// shader does not declare any of it. Read it beside shaders/lighting.wgsl, which declares
// the same uniform block for the built-in WGSL shaders, and beside
// crates/shading-core/src/illumination.rs, the CPU's twin of the equation:
//
//   I = I_E + k_A I_A + sum over lights of [ k_D I_D (n.l) + k_S I_S (v.r)^h ]
//
// The vertex inputs a vertex shader may declare (each a vec3, in world space):
//   layout(location = 0) in vec3 position_in_world;  // the vertex
//   layout(location = 1) in vec3 n_in_world;         // its vertex normal (the average)
//   layout(location = 2) in vec3 centroid_in_world;  // its polygon's centroid
//   layout(location = 3) in vec3 face_n_in_world;    // its polygon's face normal
//   layout(location = 4) in vec3 position_in_object; // the vertex before [mesh] scale
//   layout(location = 5) in vec3 n_in_object;        // its vertex normal before the scale
// (u.world_from_object takes object space to world space, as the cookbook's model matrix.)
// A fragment shader writes one colour: layout(location = 0) out vec4.

const uint MAX_LIGHTS = 8u;
const uint LIGHT_POINT = 0u;
const uint LIGHT_DIRECTIONAL = 1u;
const uint MODEL_PHONG = 0u;
const uint MODEL_BLINN_PHONG = 1u;

// One light (the cookbook's LightInfo).
struct LightInfo {
    vec3 position;   // world position (point lights)
    uint kind;       // LIGHT_POINT or LIGHT_DIRECTIONAL
    vec3 direction;  // world direction the light travels (directional lights)
    float pad0;
    vec3 I_D;        // diffuse intensity
    float pad1;
    vec3 I_S;        // specular intensity
    float pad2;
};

// The surface (the cookbook's MaterialInfo).
struct MaterialInfo {
    vec3 I_E;        // emitted intensity
    float h;         // shininess, the specular exponent
    vec3 k_A;        // ambient reflectance
    float pad0;
    vec3 k_D;        // diffuse reflectance
    float pad1;
    vec3 k_S;        // specular reflectance
    float pad2;
};

// Everything a frame sets, in the std140 layout of the built-in shaders' uniform block.
layout(std140, set = 0, binding = 0) uniform Frame {
    mat4 clip_from_world;   // projection times view: world to clip space
    vec3 eye_in_world;      // the camera's position
    uint light_count;       // how many of light[] are in use
    vec3 I_A;               // ambient light intensity
    uint model;             // MODEL_PHONG or MODEL_BLINN_PHONG
    MaterialInfo material;
    LightInfo light[8];
    uint renormalize;       // 1: renormalize the interpolated normal (Phong)
    uint gamma_srgb;        // 1: encode the colour with sRGB, 0: write linear values
    uint terms;             // the terms summed: emissive 1, ambient 2, diffuse 4, specular 8
    uint gate_specular;     // 1: no specular where n.l <= 0
    mat4 world_from_clip;   // the inverse of clip_from_world
    vec3 forward_in_world;  // the camera's viewing direction
    float near;
    float far;
    uint affine;            // 1: interpolate affinely on the screen (see gouraud.vert)
    float pad1;
    float pad2;
    mat4 world_from_object; // the scene's [mesh] scale: object space to world space
} u;

// glam's normalize_or_zero: a zero vector stays zero instead of becoming NaN.
vec3 normalize_or_zero(vec3 v) {
    float length_squared = dot(v, v);
    if (length_squared > 0.0) {
        return v * inversesqrt(length_squared);
    }
    return vec3(0.0);
}

// The sRGB transfer function, as the built-ins write every pixel (the render target is
// not sRGB, so the shaders encode): clamp to [0, 1], then encode.
vec4 encode(vec3 linear_color) {
    vec3 c = clamp(linear_color, vec3(0.0), vec3(1.0));
    if (u.gamma_srgb == 1u) {
        vec3 low = 12.92 * c;
        vec3 high = 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055;
        c = mix(high, low, lessThanEqual(c, vec3(0.0031308)));
    }
    return vec4(c, 1.0);
}
