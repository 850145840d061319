// Flat shading as the cookbook writes it: the colour is computed per vertex, with the
// vertex's own position and normal, and `flat` hands every fragment of a triangle the
// value of its *provoking vertex* (the first corner in Vulkan and WebGPU). That is not the
// lecture's one shade per polygon at its centroid: it depends on which corner comes first,
// a quad's two triangles can get different colours, and the vertex normal is the average
// of the faces around the corner, not the face's own. Draw it beside flat.vert to see.
// shadelab.glsl is joined in front; the fragment stage is flat.frag.

layout(location = 0) in vec3 position_in_world;
layout(location = 1) in vec3 n_in_world;

layout(location = 0) flat out vec3 color;

// The lecture's equation at one point, with the normal as given (the caller renormalizes):
//   I = I_E + k_A I_A + sum over lights of [ k_D I_D (n.l) + k_S I_S (v.r)^h ]
// Same names, order of terms and guards as lighting.wgsl and illumination.rs.
vec3 illuminate(vec3 point_in_world, vec3 n) {
    vec3 v = normalize_or_zero(u.eye_in_world - point_in_world);
    vec3 emissive = u.material.I_E;
    vec3 ambient = u.material.k_A * u.I_A;
    vec3 diffuse = vec3(0.0);
    vec3 specular = vec3(0.0);
    for (uint i = 0u; i < min(u.light_count, MAX_LIGHTS); i++) {
        LightInfo light = u.light[i];
        // l: the unit vector from the point towards the light.
        vec3 l = light.kind == LIGHT_DIRECTIONAL
            ? normalize_or_zero(-light.direction)
            : normalize_or_zero(light.position - point_in_world);
        float n_dot_l = dot(n, l);
        if (n_dot_l <= 0.0 && u.gate_specular == 1u) {
            continue; // the light is behind the surface: no diffuse and no specular
        }
        diffuse += u.material.k_D * light.I_D * max(n_dot_l, 0.0);
        // v.r with r = reflect(-l, n) (Phong), or n.h with the half vector (Blinn-Phong).
        float cosine;
        if (u.model == MODEL_BLINN_PHONG) {
            vec3 half_vector = normalize_or_zero(l + v);
            cosine = dot(n, half_vector);
        } else {
            vec3 r = reflect(-l, n);
            cosine = dot(v, r);
        }
        if (cosine > 0.0) {
            specular += u.material.k_S * light.I_S * pow(min(cosine, 1.0), max(u.material.h, 0.0));
        }
    }
    // The terms u.terms selects (all of them, except in the per-term view).
    vec3 I = vec3(0.0);
    if ((u.terms & 1u) != 0u) { I += emissive; }
    if ((u.terms & 2u) != 0u) { I += ambient; }
    if ((u.terms & 4u) != 0u) { I += diffuse; }
    if ((u.terms & 8u) != 0u) { I += specular; }
    return I;
}

void main() {
    gl_Position = u.clip_from_world * vec4(position_in_world, 1.0);
    color = illuminate(position_in_world, n_in_world);
}
