// The error map, in one compute pass over the render and the reference (8-bit targets,
// alpha 1 where covered, 0 elsewhere): per pixel the largest channel difference in codes,
// negative where the render's luma is below the reference's, on the diverging map
// (ERROR_RANGE_CODES at its ends), grey where exactly one of the two is covered; and the
// sums of crates/shading-core/src/metrics.rs `compare`: interior pixels (both covered with
// all 8 neighbours) apart from silhouette pixels.
// CPU twins: ErrorMap in crates/shading-core/src/error_map.rs, and `compare`.
// diverging.wgsl is joined in front.

const ERROR_RANGE_CODES: f32 = 24.0;
const BACKGROUND: vec3<f32> = vec3<f32>(12.0, 12.0, 16.0) / 255.0;
const COVERAGE_MISMATCH: vec3<f32> = vec3<f32>(150.0, 150.0, 150.0) / 255.0;

// The sums, one word each; the sums of squared channel differences in two words (lo, hi),
// as a frame of a million pixels can reach 2e11.
const INTERIOR_PIXELS: u32 = 0u;
const INTERIOR_SQ: u32 = 1u; // and 2u
const INTERIOR_MAX: u32 = 3u;
const SILHOUETTE_PIXELS: u32 = 4u;
const SILHOUETTE_SQ: u32 = 5u; // and 6u
const SILHOUETTE_MAX: u32 = 7u;
const COVERAGE_MISMATCH_PIXELS: u32 = 8u;

struct Sums {
    words: array<atomic<u32>, 9>,
}

@group(0) @binding(0) var test_image: texture_2d<f32>;
@group(0) @binding(1) var reference_image: texture_2d<f32>;
// Per pixel: bits 0-7 the largest difference, 8-25 the sum of squares, 26 the render is
// darker than the reference, 30 the render covers it, 31 the reference covers it.
@group(0) @binding(2) var<storage, read_write> errors: array<u32>;
@group(0) @binding(3) var<storage, read_write> pixels: array<u32>;
@group(0) @binding(4) var<storage, read_write> sums: Sums;

fn codes(image: texture_2d<f32>, p: vec2<i32>) -> vec4<u32> {
    return vec4<u32>(round(textureLoad(image, p, 0) * 255.0));
}

fn both_covered(p: vec2<i32>, size: vec2<i32>) -> bool {
    if p.x < 0 || p.y < 0 || p.x >= size.x || p.y >= size.y {
        return false;
    }
    return textureLoad(test_image, p, 0).a > 0.5 && textureLoad(reference_image, p, 0).a > 0.5;
}

fn add_wide(lo: u32, value: u32) {
    let before = atomicAdd(&sums.words[lo], value);
    if before + value < before {
        atomicAdd(&sums.words[lo + 1u], 1u);
    }
}

// Rec. 709 luma times 10,000 in integers, exact: luma_weights_10000() on the CPU.
fn luma_10000(c: vec4<u32>) -> u32 {
    return 2126u * c.r + 7152u * c.g + 722u * c.b;
}

fn pack_rgba8(c: vec3<f32>) -> u32 {
    let q = vec3<u32>(round(clamp(c, vec3<f32>(0.0), vec3<f32>(1.0)) * 255.0));
    return q.r | (q.g << 8u) | (q.b << 16u) | (255u << 24u);
}

@compute @workgroup_size(8, 8)
fn error_main(@builtin(global_invocation_id) id: vec3<u32>) {
    let size = vec2<i32>(textureDimensions(test_image));
    let p = vec2<i32>(id.xy);
    if p.x >= size.x || p.y >= size.y {
        return;
    }
    let i = id.y * u32(size.x) + id.x;
    let a = codes(test_image, p);
    let b = codes(reference_image, p);
    let test_covered = a.a > 127u;
    let reference_covered = b.a > 127u;
    let coverage_bits = select(0u, 1u << 30u, test_covered) | select(0u, 1u << 31u, reference_covered);
    if test_covered != reference_covered {
        errors[i] = coverage_bits;
        pixels[i] = pack_rgba8(COVERAGE_MISMATCH);
        atomicAdd(&sums.words[COVERAGE_MISMATCH_PIXELS], 1u);
        return;
    }
    if !test_covered {
        errors[i] = 0u;
        pixels[i] = pack_rgba8(BACKGROUND);
        return;
    }
    let d = vec3<u32>(max(a.rgb, b.rgb) - min(a.rgb, b.rgb));
    let largest = max(d.r, max(d.g, d.b));
    let sq = d.r * d.r + d.g * d.g + d.b * d.b;
    let darker = luma_10000(a) < luma_10000(b);
    errors[i] = largest | (sq << 8u) | select(0u, 1u << 26u, darker) | coverage_bits;
    let signed = select(f32(largest), -f32(largest), darker);
    pixels[i] = pack_rgba8(diverging_color(signed / ERROR_RANGE_CODES));
    var interior = true;
    for (var dy = -1; dy <= 1; dy++) {
        for (var dx = -1; dx <= 1; dx++) {
            interior = interior && both_covered(p + vec2<i32>(dx, dy), size);
        }
    }
    if interior {
        atomicAdd(&sums.words[INTERIOR_PIXELS], 1u);
        add_wide(INTERIOR_SQ, sq);
        atomicMax(&sums.words[INTERIOR_MAX], largest);
    } else {
        atomicAdd(&sums.words[SILHOUETTE_PIXELS], 1u);
        add_wide(SILHOUETTE_SQ, sq);
        atomicMax(&sums.words[SILHOUETTE_MAX], largest);
    }
}
