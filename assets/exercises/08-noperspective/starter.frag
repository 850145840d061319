// Exercise 8: the fragment stage writes the interpolated colour; its `in` must be
// interpolated as the vertex stage's `out` says.

// ---- your part: how the colour is interpolated ----
layout(location = 0) in vec3 color;
// ---- end of your part ----

layout(location = 0) out vec4 frag_color;

void main() {
    frag_color = encode(color);
}
