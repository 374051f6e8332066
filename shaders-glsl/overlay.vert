#version 450
// The window's text overlay: quads placed in pixels, one per glyph (engine/window/overlay.rs).

layout(location = 0) in vec2 in_position; // pixels from the target's top left
layout(location = 1) in vec2 in_uv;       // the glyph's texel in the font atlas, normalised
layout(location = 2) in vec4 in_colour;   // the text's colour and opacity

layout(push_constant) uniform Push {
    vec2 target_size; // pixels
} push;

layout(location = 0) out vec2 out_uv;
layout(location = 1) out vec4 out_colour;

void main() {
    // Pixels to clip space: x 0…w → −1…1, y 0…h → −1…1 (Vulkan's y points down, as pixels do).
    gl_Position = vec4(in_position / push.target_size * 2.0 - 1.0, 0.0, 1.0);
    out_uv = in_uv;
    out_colour = in_colour;
}
