#version 450
// Lesson 02: the projected texture under a simple directional light.
layout(set = 0, binding = 0) uniform sampler2D tex;

layout(push_constant) uniform Push {
    mat4 clip_from_object;
    vec4 light;
} push;

layout(location = 0) in vec2 in_uv;
layout(location = 1) in vec3 in_normal;
layout(location = 0) out vec4 out_color;

void main() {
    // Lambert's diffuse term plus 0.25 ambient, so the far side stays readable; unlit (w = 0)
    // for tests that read the texel back.
    float diffuse = max(dot(normalize(in_normal), normalize(push.light.xyz)), 0.0);
    float shade = push.light.w > 0.5 ? 0.25 + 0.75 * diffuse : 1.0;
    out_color = vec4(texture(tex, in_uv).rgb * shade, 1.0);
}
