#version 450
// Lesson 02: a sphere whose texture coordinates are computed per pixel; the vertex shader
// only passes the object-space position on.
layout(location = 0) in vec3 in_position;

layout(push_constant) uniform Push {
    mat4 clip_from_object; // projection * view * model
    vec4 light;            // xyz: towards the light, in object space; w: 1 lit, 0 unlit
} push;

layout(location = 0) out vec3 out_object;
layout(location = 1) out vec3 out_normal;

void main() {
    out_object = in_position;
    out_normal = in_position; // unit sphere: the normal is the position
    gl_Position = push.clip_from_object * vec4(in_position, 1.0);
}
