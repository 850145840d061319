// Exercise 8: perspective-correct against screen-space (affine) interpolation. The GPU
// interpolates a varying perspective-correctly unless told otherwise. The target is the
// lecture's screen-space interpolation: the colour lerped linearly along the scanline.
// Find the qualifier that asks for it, in both stages.

layout(location = 0) in vec3 position_in_world;
layout(location = 1) in vec3 n_in_world;

// ---- your part: how the colour is interpolated ----
layout(location = 0) out vec3 color;
// ---- end of your part ----

void main() {
    gl_Position = u.clip_from_world * vec4(position_in_world, 1.0);
    vec3 n = n_in_world;
    vec3 diffuse = vec3(0.0);
    for (uint i = 0u; i < u.light_count; i++) {
        LightInfo light = u.light[i];
        vec3 l = normalize_or_zero(light.position - position_in_world);
        diffuse += u.material.k_D * light.I_D * max(dot(n, l), 0.0);
    }
    color = clamp(u.material.I_E + u.material.k_A * u.I_A + diffuse, 0.0, 1.0);
}
