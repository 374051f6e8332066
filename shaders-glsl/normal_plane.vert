#version 450
// Lesson 10: the slide's plane of two triangles. Every vertex has the same normal; the
// tangent frame (T along u, B along v, N) goes to the fragment shader, which reads the
// normal map in that frame.

layout(location = 0) in vec3 in_position;
layout(location = 1) in vec3 in_normal;
layout(location = 2) in vec2 in_uv;
layout(location = 3) in vec4 in_tangent; // xyz: T; w: the sign of B = w * cross(N, T)

layout(push_constant) uniform Push {
    mat4 view_proj;
    vec4 light;  // xyz: direction towards the light (world); w: 1 = light on, 0 = off
    vec4 params; // x: 1 = read the normal map, 0 = use the vertex normal; y: ambient; z: albedo
} push;

layout(location = 0) out vec2 out_uv;
layout(location = 1) out vec3 out_normal;
layout(location = 2) out vec4 out_tangent;

void main() {
    // The plane is drawn in world space (no model matrix): its frame needs no transform.
    out_uv = in_uv;
    out_normal = in_normal;
    out_tangent = in_tangent;
    gl_Position = push.view_proj * vec4(in_position, 1.0);
}
