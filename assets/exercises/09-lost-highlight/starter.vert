// Exercise 9: the specular term per vertex (Gouraud). Add k_S I_S (v.r)^h to each vertex's
// colour, then compare with the Phong panel: on this coarse sphere the highlight falls
// between vertices, and Gouraud shading smears it or loses it.

layout(location = 0) in vec3 position_in_world;
layout(location = 1) in vec3 n_in_world;

layout(location = 0) out vec3 color;

void main() {
    gl_Position = u.clip_from_world * vec4(position_in_world, 1.0);
    vec3 n = n_in_world;
    vec3 v = normalize_or_zero(u.eye_in_world - position_in_world);
    vec3 diffuse = vec3(0.0);
    vec3 specular = vec3(0.0);
    for (uint i = 0u; i < u.light_count; i++) {
        LightInfo light = u.light[i];
        vec3 l = normalize_or_zero(light.position - position_in_world);
        float n_dot_l = dot(n, l);
        if (n_dot_l > 0.0) {
            diffuse += u.material.k_D * light.I_D * n_dot_l;
            // ---- your part: add this light's specular term to `specular` ----

            // ---- end of your part ----
        }
    }
    color = clamp(u.material.I_E + u.material.k_A * u.I_A + diffuse + specular, 0.0, 1.0);
}
