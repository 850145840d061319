// The normal-error view: each fragment coloured by the angle between the interpolated
// (renormalized) normal and the exact normal of the surface at the interpolated position;
// 0 black, NORMAL_ERROR_MAX_DEG and above white. Written as display values, not encoded.
// CPU twin: NormalErrorShader in crates/shading-core/src/normal_error.rs.
// surface.wgsl and heat.wgsl are joined in front. AFFINE as in phong.wgsl.

const NORMAL_ERROR_MAX_DEG: f32 = 5.0;

struct VertexInput {
    @location(0) position_in_world: vec3<f32>,
    @location(1) n_in_world: vec3<f32>,
}

struct VertexOutput {
    @builtin(position) clip_position: vec4<f32>,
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
    let n = normalize_or_zero(in.n_times_w / in.w);
    let exact = normal_at(position_in_world);
    let angle_deg = degrees(atan2(length(cross(n, exact)), dot(n, exact)));
    return vec4<f32>(heat_color(angle_deg / NORMAL_ERROR_MAX_DEG), 1.0);
}
