// Flat shading, fragment stage: the polygon's one colour, encoded for the screen.
// shadelab.glsl is joined in front. Built-in twin: shaders/flat.wgsl.

layout(location = 0) flat in vec3 color;

layout(location = 0) out vec4 frag_color;

void main() {
    frag_color = encode(color);
}
