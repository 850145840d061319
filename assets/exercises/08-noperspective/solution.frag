// Exercise 8: the fragment stage writes the interpolated colour; its `in` must be
// interpolated as the vertex stage's `out` says.

layout(location = 0) noperspective in vec3 color;

layout(location = 0) out vec4 frag_color;

void main() {
    frag_color = encode(color);
}
