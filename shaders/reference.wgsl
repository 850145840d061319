// The analytic reference: the exact sphere or torus, ray-cast per pixel and shaded with its
// exact normal by the same illuminate() as the polygonal modes. A full-screen triangle
// gives every pixel its NDC position; the fragment turns it into a ray through the pixel
// centre, intersects the surface between the near and far planes, and shades the hit.
// CPU twin: intersect() and render_reference() in crates/shading-core/src/reference.rs.
// surface.wgsl (the surface's uniforms and exact normal) is joined in front.

const NO_HIT: f32 = -1.0;

struct VertexOutput {
    @builtin(position) clip_position: vec4<f32>,
    @location(0) ndc: vec2<f32>,
}

// Vertices 0, 1, 2 at NDC (-1, -1), (3, -1), (-1, 3): one triangle covering the viewport.
@vertex
fn vs_main(@builtin(vertex_index) index: u32) -> VertexOutput {
    let ndc = vec2<f32>(f32((index << 1u) & 2u) * 2.0 - 1.0, f32(index & 2u) * 2.0 - 1.0);
    var out: VertexOutput;
    out.clip_position = vec4<f32>(ndc, 0.0, 1.0);
    out.ndc = ndc;
    return out;
}

fn unproject(ndc: vec3<f32>) -> vec3<f32> {
    let p = u.world_from_clip * vec4<f32>(ndc, 1.0);
    return p.xyz / p.w;
}

// The signed distance to the torus (exact, so sphere tracing never oversteps).
fn torus_sdf(p: vec3<f32>) -> f32 {
    let q = p - surface.center;
    return length(vec2<f32>(length(q.xz) - surface.radius, q.y)) - surface.minor_radius;
}

// The nearest t in (t_min, t_max) where origin + t dir meets the surface, or NO_HIT.
fn intersect(origin: vec3<f32>, dir: vec3<f32>, t_min: f32, t_max: f32) -> f32 {
    if surface.kind == SURFACE_SPHERE {
        let oc = origin - surface.center;
        let b = dot(oc, dir);
        // The discriminant from the component of oc perpendicular to dir: no cancellation
        // when the sphere is small and far away.
        let perp = oc - b * dir;
        let disc = surface.radius * surface.radius - dot(perp, perp);
        if disc < 0.0 {
            return NO_HIT;
        }
        let h = sqrt(disc);
        let near = -b - h;
        let far = -b + h;
        if near > t_min && near < t_max {
            return near;
        }
        if far > t_min && far < t_max {
            return far;
        }
        return NO_HIT;
    }
    // Sphere tracing, then bisection of the sign change to float precision.
    let r = surface.minor_radius;
    var t = t_min;
    var previous = t;
    for (var i = 0; i < 512; i = i + 1) {
        let d = torus_sdf(origin + t * dir);
        if d < 1e-4 * r {
            var lo = previous;
            var hi = t + 1e-3 * r;
            if torus_sdf(origin + hi * dir) > 0.0 {
                return t;
            }
            for (var k = 0; k < 40; k = k + 1) {
                let mid = 0.5 * (lo + hi);
                if torus_sdf(origin + mid * dir) > 0.0 {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            return 0.5 * (lo + hi);
        }
        previous = t;
        t = t + d;
        if t > t_max {
            return NO_HIT;
        }
    }
    return NO_HIT;
}

@fragment
fn fs_main(in: VertexOutput) -> @location(0) vec4<f32> {
    let origin = u.eye_in_world;
    let dir = normalize_or(unproject(vec3<f32>(in.ndc, 1.0)) - unproject(vec3<f32>(in.ndc, 0.0)), u.forward_in_world);
    // Only what lies between the near and far planes is visible, as for the mesh.
    let cosine = max(dot(dir, u.forward_in_world), 1e-6);
    let t = intersect(origin, dir, u.near / cosine, u.far / cosine);
    if t == NO_HIT {
        discard;
    }
    let point_in_world = origin + t * dir;
    return encode(saturate3(illuminate(point_in_world, normal_at(point_in_world))));
}
