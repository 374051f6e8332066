#version 450
// The window's text overlay: the atlas stores coverage, not colour, so one atlas serves any
// text colour; the pipeline blends the result over the picture by its alpha.

layout(set = 0, binding = 0) uniform sampler2D atlas;

layout(location = 0) in vec2 in_uv;
layout(location = 1) in vec4 in_colour;
layout(location = 0) out vec4 out_colour;

void main() {
    float coverage = texture(atlas, in_uv).r;
    out_colour = vec4(in_colour.rgb, in_colour.a * coverage);
}
