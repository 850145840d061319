// Gouraud shading: lighting in the vertex stage, colour interpolated. The vertex colour is
// clamped to [0, 1] before interpolation, as fixed-function OpenGL did.
// CPU twin: GouraudShader in crates/shading-core/src/raster/shaders.rs.
// AFFINE is replaced at load time by `false` (perspective-correct) or `true` (affine); see
// `affine_w` in interpolation.wgsl for how affine interpolation is made exact on every driver.

struct VertexInput {
    @location(0) position_in_world: vec3<f32>,
    @location(1) n_in_world: vec3<f32>,
}

struct VertexOutput {
    @builtin(position) clip_position: vec4<f32>,
    // The colour times w, and w: divided per fragment (w = 1 when perspective-correct).
    @location(0) color_times_w: vec3<f32>,
    @location(1) w: f32,
}

@vertex
fn vs_main(in: VertexInput) -> VertexOutput {
    var out: VertexOutput;
    out.clip_position = u.clip_from_world * vec4<f32>(in.position_in_world, 1.0);
    let color = illuminate(in.position_in_world, in.n_in_world);
    out.w = affine_w(out.clip_position, AFFINE);
    out.color_times_w = saturate3(color) * out.w;
    return out;
}

@fragment
fn fs_main(in: VertexOutput) -> @location(0) vec4<f32> {
    let color = in.color_times_w / in.w;
    return encode(color);
}
