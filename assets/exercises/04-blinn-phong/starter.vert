// Exercise 4: the vertex stage passes position and normal on (nothing to write here).

layout(location = 0) in vec3 position_in_world;
layout(location = 1) in vec3 n_in_world;

// Out to the fragment shader, interpolated across each triangle.
layout(location = 0) out vec3 point_in_world;
layout(location = 1) out vec3 normal_in_world;

void main() {
    gl_Position = u.clip_from_world * vec4(position_in_world, 1.0);
    point_in_world = position_in_world;
    normal_in_world = n_in_world;
}
