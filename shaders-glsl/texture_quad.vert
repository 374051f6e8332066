#version 450
// Lesson 01: one explicit (u, v) per vertex, transformed by a 3x3 UV matrix.

layout(location = 0) in vec2 in_position; // clip-space x, y (Vulkan: y points down)
layout(location = 1) in vec2 in_uv;       // the vertex's texture coordinate

layout(push_constant) uniform Push {
    // A 2D affine transform of texture coordinates in homogeneous form: uv' = M * (u, v, 1).
    // std430 stores each mat3 column as a vec4 (16 bytes), so the Rust side pads it.
    mat3 uv_transform;
} push;

layout(location = 0) out vec2 out_uv;

void main() {
    out_uv = (push.uv_transform * vec3(in_uv, 1.0)).xy;
    gl_Position = vec4(in_position, 0.0, 1.0);
}
