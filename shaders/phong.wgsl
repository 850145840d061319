// Phong shading: position and normal interpolated, the normal renormalized per fragment
// (interpolating unit vectors does not preserve length; `u.renormalize` turns it off to
// show why), lighting per fragment.
// CPU twin: PhongShader in crates/shading-core/src/raster/shaders.rs.
// INTERPOLATION is replaced at load time by `perspective` or `linear` (affine).

struct VertexInput {
    @location(0) position_in_world: vec3<f32>,
    @location(1) n_in_world: vec3<f32>,
}

struct VertexOutput {
    @builtin(position) clip_position: vec4<f32>,
    @location(0) @interpolate(INTERPOLATION) position_in_world: vec3<f32>,
    @location(1) @interpolate(INTERPOLATION) n_in_world: vec3<f32>,
}

@vertex
fn vs_main(in: VertexInput) -> VertexOutput {
    var out: VertexOutput;
    out.clip_position = u.clip_from_world * vec4<f32>(in.position_in_world, 1.0);
    out.position_in_world = in.position_in_world;
    out.n_in_world = in.n_in_world;
    return out;
}

@fragment
fn fs_main(in: VertexOutput) -> @location(0) vec4<f32> {
    var n_in_world = in.n_in_world;
    if u.renormalize == 1u {
        n_in_world = normalize_or_zero(n_in_world);
    }
    return encode(illuminate(in.position_in_world, n_in_world));
}
