// Affine (screen-space linear) interpolation, made exact on every driver.
//
// A GPU interpolates a varying q perspective-correctly: with screen-space barycentrics b_i
// of the fragment, it computes (sum b_i q_i / w_i) / (sum b_i / w_i). Feed it q_i * w_i and
// w_i instead, and divide the two results per fragment:
//     (sum b_i q_i) / (sum b_i / w_i)  divided by  (sum b_i) / (sum b_i / w_i)  =  sum b_i q_i,
// which is q interpolated linearly on the screen over the original triangle: exactly the
// lecture's affine interpolation, and what the CPU rasterizer computes. Drivers clip
// perspective-correct varyings right; `@interpolate(linear)` on a triangle that crosses the
// viewport's edges is clipped wrongly by some (Mesa 22 draws black wedges), so shadelab
// never uses it.
//
// `affine_w` is the w to multiply by: the vertex's clip w for affine interpolation, 1 for
// perspective-correct (then q_i * 1 / 1 is the plain perspective-correct value).
// CPU twin: the weights in `raster_triangle` and `clip_polygon` (which keeps a clipped
// triangle's affine varyings on the unclipped triangle's screen-space line) in
// crates/shading-core/src/raster/pipeline.rs.
fn affine_w(clip_position: vec4<f32>, affine: bool) -> f32 {
    return select(1.0, clip_position.w, affine);
}
