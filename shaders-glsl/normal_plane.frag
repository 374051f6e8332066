#version 450
// Lesson 10: per-pixel diffuse lighting with the normal taken either from the vertex (the
// same everywhere on a plane) or from the normal map, decoded (x, y, z) = (R, G, B) * 2 - 1
// and turned from tangent space to world space with the T, B, N frame.

layout(set = 0, binding = 0) uniform sampler2D normal_map;

layout(push_constant) uniform Push {
    mat4 view_proj;
    vec4 light;
    vec4 params;
} push;

layout(location = 0) in vec2 in_uv;
layout(location = 1) in vec3 in_normal;
layout(location = 2) in vec4 in_tangent;

layout(location = 0) out vec4 out_color;

void main() {
    vec3 n = normalize(in_normal);
    if (push.params.x > 0.5) {
        // The map stores a unit vector per texel: decode it (the slide's inverse formula
        // has -1 where +1 belongs; this is the forward one, which the slide has right).
        vec3 t_space = normalize(texture(normal_map, in_uv).rgb * 2.0 - 1.0);
        vec3 t = normalize(in_tangent.xyz);
        vec3 b = in_tangent.w * cross(n, t);
        n = normalize(t_space.x * t + t_space.y * b + t_space.z * n);
    }
    // Lambert: without a light (light.w = 0) only the ambient term is left, and the normal,
    // mapped or not, changes nothing.
    float diffuse = push.light.w * max(dot(n, normalize(push.light.xyz)), 0.0);
    vec3 albedo = vec3(push.params.z);
    out_color = vec4(albedo * (push.params.y + diffuse), 1.0);
}
