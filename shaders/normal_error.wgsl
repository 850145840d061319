// The normal-error view: each fragment coloured by the angle between the interpolated
// normal and the exact normal of the surface at the interpolated position;
// 0 black, NORMAL_ERROR_MAX_DEG and above white. Written as display values, not encoded.
// CPU twin: NormalErrorShader in crates/shading-core/src/normal_error.rs.
// surface.wgsl and heat.wgsl are joined in front. AFFINE as in phong.wgsl.

const NORMAL_ERROR_MAX_DEG: f32 = 5.0;
const TAN_NORMAL_ERROR_MAX: f32 = 0.08748866;

// Where the angle between n and exact falls on the ramp: the angle over
// NORMAL_ERROR_MAX_DEG, clamped to [0, 1], without an arctangent (atan r to r^7 under the
// white, where r < 0.0875). Neither need be of unit length; parallel normals, and a zero
// n, are 0.
fn normal_error_ramp(n: vec3<f32>, exact: vec3<f32>) -> f32 {
    let sine = length(cross(n, exact));
    let cosine = dot(n, exact);
    if sine == 0.0 && cosine >= 0.0 {
        return 0.0;
    }
    if !(sine < cosine * TAN_NORMAL_ERROR_MAX) {
        return 1.0;
    }
    let r = sine / cosine;
    let r2 = r * r;
    let angle_rad = r * (1.0 - r2 * (1.0 / 3.0 - r2 * (1.0 / 5.0 - r2 / 7.0)));
    return min(degrees(angle_rad) / NORMAL_ERROR_MAX_DEG, 1.0);
}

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
    // The ramp is of the angle alone: the interpolated normal need not be renormalized.
    let n = in.n_times_w / in.w;
    let exact = normal_at(position_in_world);
    return vec4<f32>(heat_color(normal_error_ramp(n, exact)), 1.0);
}
