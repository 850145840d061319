// Colour encoding, as crates/shading-core/src/color.rs: clamp to [0, 1] when writing the
// pixel, then the sRGB transfer function (or nothing, for gamma = "none"). egui's render
// targets are not sRGB, so the shaders encode themselves, exactly as the CPU does for PNGs.

fn saturate3(c: vec3<f32>) -> vec3<f32> {
    return clamp(c, vec3<f32>(0.0), vec3<f32>(1.0));
}

fn linear_to_srgb(linear: vec3<f32>) -> vec3<f32> {
    let c = saturate3(linear);
    let low = 12.92 * c;
    let high = 1.055 * pow(c, vec3<f32>(1.0 / 2.4)) - 0.055;
    return select(high, low, c <= vec3<f32>(0.0031308));
}

fn encode(linear: vec3<f32>) -> vec4<f32> {
    if u.gamma_srgb == 1u {
        return vec4<f32>(linear_to_srgb(linear), 1.0);
    }
    return vec4<f32>(saturate3(linear), 1.0);
}
