#version 450
// Lesson 02: a mesh with per-vertex (u, v) made on the CPU by a projection.
layout(location = 0) in vec3 in_position; // unit sphere: also the object-space normal
layout(location = 1) in vec2 in_uv;

layout(push_constant) uniform Push {
    mat4 clip_from_object; // projection * view * model
    vec4 light;            // xyz: towards the light, in object space; w: 1 lit, 0 unlit
} push;

layout(location = 0) out vec2 out_uv;
layout(location = 1) out vec3 out_normal;

void main() {
    out_uv = in_uv;
    out_normal = in_position; // unit sphere: the normal is the position
    gl_Position = push.clip_from_object * vec4(in_position, 1.0);
}
