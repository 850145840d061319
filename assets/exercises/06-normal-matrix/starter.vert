// Exercise 6: the normal matrix. This vertex shader gets the mesh in object space
// (inputs 4 and 5) and takes it to world space itself with u.world_from_object, the
// cookbook's model matrix; here it stretches the sphere to twice its width. Positions are
// transformed by the matrix, but a normal transformed the same way is no longer
// perpendicular to the stretched surface: the shading leans. Normals need the inverse
// transpose of the matrix's upper 3x3 (the cookbook's NormalMatrix).

layout(location = 4) in vec3 position_in_object;
layout(location = 5) in vec3 n_in_object;

layout(location = 0) out vec3 point_in_world;
layout(location = 1) out vec3 normal_in_world;

void main() {
    vec4 position = u.world_from_object * vec4(position_in_object, 1.0);
    gl_Position = u.clip_from_world * position;
    point_in_world = position.xyz;
    // ---- your part: the normal matrix ----
    mat3 normal_matrix = mat3(u.world_from_object);
    // ---- end of your part ----
    normal_in_world = normalize(normal_matrix * n_in_object);
}
