// Gouraud shading, fragment stage: the interpolated colour, nothing else. No lighting
// happens here, which is why a highlight that falls between vertices is lost.
// shadelab.glsl is joined in front. Built-in twin: shaders/gouraud.wgsl.

layout(location = 0) in vec3 color_times_w;
layout(location = 1) in float w;

layout(location = 0) out vec4 frag_color;

void main() {
    vec3 color = color_times_w / w;
    frag_color = encode(color);
}
