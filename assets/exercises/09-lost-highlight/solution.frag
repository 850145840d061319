// Exercise 9: the fragment stage only writes the interpolated colour.

layout(location = 0) in vec3 color;

layout(location = 0) out vec4 frag_color;

void main() {
    frag_color = encode(color);
}
