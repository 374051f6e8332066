#version 450

// The quad's corners come in clip space (x right, y down in Vulkan) with one texture
// coordinate each; the rasterizer interpolates the coordinate for every pixel.
layout(location = 0) in vec2 in_position;
layout(location = 1) in vec2 in_uv;

layout(location = 0) out vec2 out_uv;

void main() {
    out_uv = in_uv;
    gl_Position = vec4(in_position, 0.0, 1.0);
}
