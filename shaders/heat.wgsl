// The teaching views' false-colour ramp: black, purple, orange, yellow, white, as display
// values. CPU twin: heat_color() in crates/shading-core/src/heat.rs (same stops, same
// rounding to 8 bits).

fn heat_stop(i: i32) -> vec3<f32> {
    switch i {
        case 0: { return vec3<f32>(0.0, 0.0, 0.02); }
        case 1: { return vec3<f32>(0.32, 0.07, 0.45); }
        case 2: { return vec3<f32>(0.85, 0.26, 0.28); }
        case 3: { return vec3<f32>(0.99, 0.70, 0.20); }
        default: { return vec3<f32>(1.0, 1.0, 0.85); }
    }
}

// The ramp at t in [0, 1] (clamped), rounded to 8-bit steps as the CPU does: half away
// from zero, as Rust's f32::round (WGSL's round() rounds half to even, and stop 3's
// 0.70 * 255 is such a tie).
fn heat_color(t: f32) -> vec3<f32> {
    let x = clamp(t, 0.0, 1.0) * 4.0;
    let i = min(i32(floor(x)), 3);
    let f = x - f32(i);
    let c = heat_stop(i) * (1.0 - f) + heat_stop(i + 1) * f;
    return floor(c * 255.0 + 0.5) / 255.0;
}
