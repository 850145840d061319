// Exercise 5: the fragment stage writes the polygon's one colour.

layout(location = 0) flat in vec3 color;

layout(location = 0) out vec4 frag_color;

void main() {
    frag_color = encode(color);
}
