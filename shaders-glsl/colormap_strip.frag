#version 450
// Lesson 04: a 1D texture drawn as a strip: u picks the texel, v is ignored.
layout(set = 0, binding = 1) uniform sampler1D colormap;

layout(location = 0) in vec2 in_uv;
layout(location = 0) out vec4 out_color;

void main() {
    out_color = vec4(texture(colormap, in_uv.x).rgb, 1.0);
}
