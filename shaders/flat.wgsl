// Flat shading: the colour is computed once per polygon, at its centroid with its face
// normal, and every pixel of the polygon gets it. Each triangle corner carries its
// polygon's centroid and normal (built once per mesh), so the vertex stage computes the
// same colour at all three corners and `@interpolate(flat)` passes it on unchanged.
// CPU twin: FlatShader in crates/shading-core/src/raster/shaders.rs.

struct VertexInput {
    @location(0) position_in_world: vec3<f32>,
    @location(1) centroid_in_world: vec3<f32>,
    @location(2) n_in_world: vec3<f32>,
}

struct VertexOutput {
    @builtin(position) clip_position: vec4<f32>,
    @location(0) @interpolate(flat) color: vec3<f32>,
}

@vertex
fn vs_main(in: VertexInput) -> VertexOutput {
    var out: VertexOutput;
    out.clip_position = u.clip_from_world * vec4<f32>(in.position_in_world, 1.0);
    out.color = illuminate(in.centroid_in_world, in.n_in_world);
    return out;
}

@fragment
fn fs_main(in: VertexOutput) -> @location(0) vec4<f32> {
    return encode(in.color);
}
