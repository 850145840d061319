// Phong shading: position and normal interpolated, the normal renormalized per fragment
// (interpolating unit vectors does not preserve length; `u.renormalize` turns it off to
// show why), lighting per fragment.
// CPU twin: PhongShader in crates/shading-core/src/raster/shaders.rs.
// AFFINE is replaced at load time by `false` (perspective-correct) or `true` (affine); see
// `affine_w` in interpolation.wgsl for how affine interpolation is made exact on every driver.

struct VertexInput {
    @location(0) position_in_world: vec3<f32>,
    @location(1) n_in_world: vec3<f32>,
}

struct VertexOutput {
    @builtin(position) clip_position: vec4<f32>,
    // Position and normal times w, and w: divided per fragment (w = 1 when
    // perspective-correct).
    @location(0) position_times_w: vec3<f32>,
    @location(1) n_times_w: vec3<f32>,
    @location(2) w: f32,
}

@vertex
fn vs_main(in: VertexInput) -> VertexOutput {
    var out: VertexOutput;
    out.clip_position = u.clip_from_world * vec4<f32>(in.position_in_world, 1.0);
    out.w = affine_w(out.clip_position, AFFINE);
    out.position_times_w = in.position_in_world * out.w;
    out.n_times_w = in.n_in_world * out.w;
    return out;
}

@fragment
fn fs_main(in: VertexOutput) -> @location(0) vec4<f32> {
    let position_in_world = in.position_times_w / in.w;
    var n_in_world = in.n_times_w / in.w;
    if u.renormalize == 1u {
        n_in_world = normalize_or_zero(n_in_world);
    }
    return encode(illuminate(position_in_world, n_in_world));
}
