// Exercise 3: this fragment shader only writes the interpolated colour; make it light the fragment.

layout(location = 0) in vec3 color;

layout(location = 0) out vec4 frag_color;

void main() {
    frag_color = encode(color);
}
