// Exercise 6: the fragment stage lights each fragment with the renormalized interpolated
// normal (nothing to write here).

layout(location = 0) in vec3 point_in_world;
layout(location = 1) in vec3 normal_in_world;

layout(location = 0) out vec4 frag_color;

void main() {
    vec3 n = normalize_or_zero(normal_in_world);
    vec3 v = normalize_or_zero(u.eye_in_world - point_in_world);
    vec3 diffuse = vec3(0.0);
    vec3 specular = vec3(0.0);
    for (uint i = 0u; i < u.light_count; i++) {
        LightInfo light = u.light[i];
        vec3 l = normalize_or_zero(light.position - point_in_world);
        float n_dot_l = dot(n, l);
        if (n_dot_l > 0.0) {
            diffuse += u.material.k_D * light.I_D * n_dot_l;
            vec3 r = reflect(-l, n);
            float cosine = dot(v, r);
            if (cosine > 0.0) {
                specular += u.material.k_S * light.I_S * pow(min(cosine, 1.0), u.material.h);
            }
        }
    }
    frag_color = encode(u.material.I_E + u.material.k_A * u.I_A + diffuse + specular);
}
