#version 450
// Task #6's tangent-frame picture: short coloured lines (a line list) drawn over the sphere,
// T red, B green, N blue, given in the sphere's local (model) space.

layout(location = 0) in vec3 in_position;
layout(location = 1) in vec3 in_colour;

layout(push_constant) uniform Push {
    mat4 clip_from_local; // view_proj * model
} push;

layout(location = 0) out vec3 out_colour;

void main() {
    out_colour = in_colour;
    gl_Position = push.clip_from_local * vec4(in_position, 1.0);
}
