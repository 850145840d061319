// Gouraud shading: lighting in the vertex stage, colour interpolated. The vertex colour is
// clamped to [0, 1] before interpolation, as fixed-function OpenGL did.
// CPU twin: GouraudShader in crates/shading-core/src/raster/shaders.rs.
// INTERPOLATION is replaced at load time by `perspective` or `linear` (affine).

struct VertexInput {
    @location(0) position_in_world: vec3<f32>,
    @location(1) n_in_world: vec3<f32>,
}

struct VertexOutput {
    @builtin(position) clip_position: vec4<f32>,
    @location(0) @interpolate(INTERPOLATION) color: vec3<f32>,
}

@vertex
fn vs_main(in: VertexInput) -> VertexOutput {
    var out: VertexOutput;
    out.clip_position = u.clip_from_world * vec4<f32>(in.position_in_world, 1.0);
    let color = illuminate(in.position_in_world, in.n_in_world);
    out.color = saturate3(color);
    return out;
}

@fragment
fn fs_main(in: VertexOutput) -> @location(0) vec4<f32> {
    return encode(in.color);
}
