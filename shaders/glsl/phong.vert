// Phong shading, vertex stage: no lighting here. The position and the normal go out, to
// be interpolated to every fragment (times w, and w, for affine interpolation: see
// gouraud.vert).
// shadelab.glsl is joined in front. Built-in twin: shaders/phong.wgsl.
// CPU twin: PhongShader in crates/shading-core/src/raster/shaders.rs.

layout(location = 0) in vec3 position_in_world;
layout(location = 1) in vec3 n_in_world;

layout(location = 0) out vec3 position_times_w;
layout(location = 1) out vec3 n_times_w;
layout(location = 2) out float w;

void main() {
    gl_Position = u.clip_from_world * vec4(position_in_world, 1.0);
    w = u.affine == 1u ? gl_Position.w : 1.0;
    position_times_w = position_in_world * w;
    n_times_w = n_in_world * w;
}
