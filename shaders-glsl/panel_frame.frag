#version 450
// The frame of a multi-panel picture (its gaps and caption bands, made on the CPU by
// `parvo::text::label`), drawn over the panels one texel per pixel. texelFetch reads texel
// (x, y) for pixel (x, y) with no filtering and no coordinate rounding, so the bytes reach the
// target unchanged; alpha is 1 on the frame and 0 over the panels, and the pipeline blends
// "over", so the panels drawn before show through exactly.

layout(set = 0, binding = 0) uniform sampler2D frame;

layout(location = 0) out vec4 out_colour;

void main() {
    out_colour = texelFetch(frame, ivec2(gl_FragCoord.xy), 0);
}
