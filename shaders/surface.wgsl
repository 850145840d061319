// The exact surface a mesh approximates (the sphere kinds and the torus), set with the
// mesh: the reference ray-casts it, the normal-error view compares normals with it.
// CPU twin: AnalyticSurface in crates/shading-core/src/mesh/mod.rs.

const SURFACE_SPHERE: u32 = 0u;
const SURFACE_TORUS: u32 = 1u;

struct SurfaceUniforms {
    center: vec3<f32>,
    kind: u32,            // SURFACE_SPHERE or SURFACE_TORUS
    radius: f32,          // the sphere's radius, or the torus's major radius
    minor_radius: f32,    // the torus's tube radius
    _pad0: f32,
    _pad1: f32,
}

@group(1) @binding(0) var<uniform> surface: SurfaceUniforms;

// The exact outward unit normal at a surface point.
fn normal_at(p: vec3<f32>) -> vec3<f32> {
    let q = p - surface.center;
    if surface.kind == SURFACE_SPHERE {
        return normalize_or(q, vec3<f32>(0.0, 1.0, 0.0));
    }
    let ring = normalize_or(vec3<f32>(q.x, 0.0, q.z), vec3<f32>(1.0, 0.0, 0.0)) * surface.radius;
    return normalize_or(q - ring, vec3<f32>(0.0, 1.0, 0.0));
}
