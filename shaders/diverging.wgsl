// The A/B difference's diverging map, after Crameri's "berlin": blue (-1, darker) through
// near black (0) to orange (+1, brighter), as display values. CPU twin: diverging_color()
// in crates/shading-core/src/difference.rs (same stops, same rounding to 8 bits).

fn diverging_stop(i: i32) -> vec3<f32> {
    switch i {
        case 0: { return vec3<f32>(0.62, 0.83, 1.0); }
        case 1: { return vec3<f32>(0.15, 0.43, 0.67); }
        case 2: { return vec3<f32>(0.07, 0.07, 0.07); }
        case 3: { return vec3<f32>(0.67, 0.27, 0.12); }
        default: { return vec3<f32>(1.0, 0.68, 0.5); }
    }
}

// The map at t in [-1, 1] (clamped), rounded to 8-bit steps half away from zero as the
// CPU's f32::round (WGSL's round() rounds half to even).
fn diverging_color(t: f32) -> vec3<f32> {
    let x = (clamp(t, -1.0, 1.0) + 1.0) * 2.0;
    let i = min(i32(floor(x)), 3);
    let f = x - f32(i);
    let c = diverging_stop(i) * (1.0 - f) + diverging_stop(i + 1) * f;
    return floor(c * 255.0 + 0.5) / 255.0;
}
