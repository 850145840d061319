// Exercise 1: the diffuse term, per vertex (a Gouraud vertex shader).
// The colour of each vertex is I = I_E + k_A I_A + sum over lights of k_D I_D (n.l).
// The material has no specular part here.

layout(location = 0) in vec3 position_in_world;
layout(location = 1) in vec3 n_in_world;

layout(location = 0) out vec3 color;

void main() {
    gl_Position = u.clip_from_world * vec4(position_in_world, 1.0);
    vec3 n = n_in_world;
    vec3 diffuse = vec3(0.0);
    for (uint i = 0u; i < u.light_count; i++) {
        LightInfo light = u.light[i];
        vec3 l = normalize_or_zero(light.position - position_in_world);
        // ---- your part: add this light's diffuse term to `diffuse` ----

        // ---- end of your part ----
    }
    color = clamp(u.material.I_E + u.material.k_A * u.I_A + diffuse, 0.0, 1.0);
}
