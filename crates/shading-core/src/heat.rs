//! The false-colour ramp of the teaching views (error heat map, derivative, normal error):
//! black, purple, orange, yellow, white. WGSL twin: `shaders/heat.wgsl`.

/// The ramp's stops, in display values (0 to 1), evenly spaced.
pub const HEAT_STOPS: [[f32; 3]; 5] = [
    [0.0, 0.0, 0.02],
    [0.32, 0.07, 0.45],
    [0.85, 0.26, 0.28],
    [0.99, 0.70, 0.20],
    [1.0, 1.0, 0.85],
];

/// The ramp at `t` in [0, 1] (clamped), as 8-bit display values.
#[must_use]
pub fn heat_color(t: f32) -> [u8; 3] {
    let t = t.clamp(0.0, 1.0) * (HEAT_STOPS.len() - 1) as f32;
    // t >= 0 (or NaN, which casts to 0): the cast is its floor.
    let i = (t as usize).min(HEAT_STOPS.len() - 2);
    let f = t - i as f32;
    // floor(x + 0.5), as heat.wgsl rounds: half away from zero for x >= 0.
    let c =
        |k: usize| ((HEAT_STOPS[i][k] * (1.0 - f) + HEAT_STOPS[i + 1][k] * f) * 255.0 + 0.5) as u8;
    [c(0), c(1), c(2)]
}
