// The derivative view, in three compute passes over a float target that holds the encoded
// colour before 8-bit quantization (alpha 1 where the mesh is drawn, 0 elsewhere):
//   gradients_main: |gradient| of the displayed intensity by central differences, where a
//                   pixel and its four neighbours are covered, counted into a log histogram;
//   scale_main:     the histogram bin of the 98th percentile, its upper edge the scale;
//   color_main:     the false-colour ramp at gradient / scale, packed as RGBA8.
// CPU twin: derivative_view in crates/shading-core/src/derivative.rs (same constants).
// heat.wgsl is joined in front.

const BINS_PER_OCTAVE: f32 = 64.0;
const LOWEST_OCTAVE: f32 = -24.0;
const HISTOGRAM_BINS: u32 = 1792u; // 28 octaves
const SCALE_PERCENTILE: u32 = 98u;
const MIN_SCALE: f32 = 1e-4; // float noise of a constant image stays dark
const BACKGROUND: vec3<f32> = vec3<f32>(10.0, 10.0, 14.0) / 255.0;

struct Statistics {
    count: atomic<u32>,   // positive gradients
    scale: f32,           // written by scale_main
    histogram: array<atomic<u32>, HISTOGRAM_BINS>,
}

@group(0) @binding(0) var encoded: texture_2d<f32>;
@group(0) @binding(1) var<storage, read_write> gradients: array<f32>;
@group(0) @binding(2) var<storage, read_write> statistics: Statistics;
@group(0) @binding(3) var<storage, read_write> pixels: array<u32>;

fn is_covered(p: vec2<i32>) -> bool {
    return textureLoad(encoded, p, 0).a > 0.5;
}

fn displayed_luma(p: vec2<i32>) -> f32 {
    let c = textureLoad(encoded, p, 0).rgb;
    return 0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b;
}

fn gradient_bin(gradient: f32) -> u32 {
    let bin = floor((log2(gradient) - LOWEST_OCTAVE) * BINS_PER_OCTAVE);
    return u32(clamp(bin, 0.0, f32(HISTOGRAM_BINS - 1u)));
}

@compute @workgroup_size(8, 8)
fn gradients_main(@builtin(global_invocation_id) id: vec3<u32>) {
    let size = textureDimensions(encoded);
    if id.x >= size.x || id.y >= size.y {
        return;
    }
    let i = id.y * size.x + id.x;
    gradients[i] = 0.0;
    if id.x < 1u || id.y < 1u || id.x + 1u >= size.x || id.y + 1u >= size.y {
        return;
    }
    let p = vec2<i32>(id.xy);
    let right = p + vec2<i32>(1, 0);
    let left = p - vec2<i32>(1, 0);
    let down = p + vec2<i32>(0, 1);
    let up = p - vec2<i32>(0, 1);
    if !(is_covered(p) && is_covered(left) && is_covered(right) && is_covered(up) && is_covered(down)) {
        return;
    }
    let gx = 0.5 * (displayed_luma(right) - displayed_luma(left));
    let gy = 0.5 * (displayed_luma(down) - displayed_luma(up));
    let g = sqrt(gx * gx + gy * gy);
    gradients[i] = g;
    if g > 0.0 {
        atomicAdd(&statistics.histogram[gradient_bin(g)], 1u);
        atomicAdd(&statistics.count, 1u);
    }
}

@compute @workgroup_size(1)
fn scale_main() {
    let count = atomicLoad(&statistics.count);
    if count == 0u {
        statistics.scale = 1.0;
        return;
    }
    // count * 98 / 100 without overflowing 32 bits.
    let rank = (count / 100u) * SCALE_PERCENTILE + (count % 100u) * SCALE_PERCENTILE / 100u;
    var below = 0u;
    for (var bin = 0u; bin < HISTOGRAM_BINS; bin++) {
        below += atomicLoad(&statistics.histogram[bin]);
        if below > rank {
            statistics.scale = max(exp2(LOWEST_OCTAVE + f32(bin + 1u) / BINS_PER_OCTAVE), MIN_SCALE);
            return;
        }
    }
    statistics.scale = exp2(LOWEST_OCTAVE + f32(HISTOGRAM_BINS) / BINS_PER_OCTAVE);
}

fn pack_rgba8(c: vec3<f32>) -> u32 {
    let q = vec3<u32>(round(clamp(c, vec3<f32>(0.0), vec3<f32>(1.0)) * 255.0));
    return q.r | (q.g << 8u) | (q.b << 16u) | (255u << 24u);
}

@compute @workgroup_size(8, 8)
fn color_main(@builtin(global_invocation_id) id: vec3<u32>) {
    let size = textureDimensions(encoded);
    if id.x >= size.x || id.y >= size.y {
        return;
    }
    let i = id.y * size.x + id.x;
    var c = BACKGROUND;
    if is_covered(vec2<i32>(id.xy)) {
        c = heat_color(gradients[i] / statistics.scale);
    }
    pixels[i] = pack_rgba8(c);
}
