// Exercise 5: flat shading, one colour per polygon. This is the cookbook's version: the
// colour is lit at each vertex with its own normal, and `flat` hands every fragment the
// colour of the triangle's provoking (first) vertex. Make it the lecture's flat shading:
// one shade per polygon, at the polygon's centroid with its face normal (inputs 2 and 3).

layout(location = 0) in vec3 position_in_world;
layout(location = 2) in vec3 centroid_in_world;
layout(location = 3) in vec3 face_n_in_world;

layout(location = 0) flat out vec3 color;

vec3 illuminate(vec3 point, vec3 n) {
    vec3 v = normalize_or_zero(u.eye_in_world - point);
    vec3 diffuse = vec3(0.0);
    vec3 specular = vec3(0.0);
    for (uint i = 0u; i < u.light_count; i++) {
        LightInfo light = u.light[i];
        vec3 l = normalize_or_zero(light.position - point);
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
    return u.material.I_E + u.material.k_A * u.I_A + diffuse + specular;
}

void main() {
    gl_Position = u.clip_from_world * vec4(position_in_world, 1.0);
    color = illuminate(centroid_in_world, face_n_in_world);
}
