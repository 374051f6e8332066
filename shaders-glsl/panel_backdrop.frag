#version 450
// The backdrop of a multi-panel picture (its gaps, caption bands and what lies under each
// panel, made on the CPU by `parvo::text::label`), drawn under the panels one texel per pixel.
// texelFetch reads texel (x, y) for pixel (x, y) with no filtering and no coordinate rounding,
// so the bytes reach the target unchanged. The viewport covers the backdrop exactly, so no
// fetch falls outside it.

layout(set = 0, binding = 0) uniform sampler2D backdrop;

layout(location = 0) out vec4 out_colour;

void main() {
    out_colour = texelFetch(backdrop, ivec2(gl_FragCoord.xy), 0);
}
