#version 450
// Lesson 04: one slice through a 3D texture, coloured through a 1D texture (a colormap).
layout(set = 0, binding = 0) uniform sampler3D volume;   // density in [0, 1], one channel
layout(set = 0, binding = 1) uniform sampler1D colormap; // 256 colours, a lookup table

layout(push_constant) uniform Push {
    int axis;       // 0: axial (w fixed), 1: coronal (v fixed), 2: sagittal (u fixed)
    float position; // the fixed coordinate, in [0, 1]
} push;

layout(location = 0) in vec2 in_uv;
layout(location = 0) out vec4 out_color;

void main() {
    // Texture w runs up the head; image rows run down, so vertical cuts use 1 - v for w.
    vec3 p = push.axis == 0 ? vec3(in_uv, push.position)
           : push.axis == 1 ? vec3(in_uv.x, push.position, 1.0 - in_uv.y)
           :                  vec3(push.position, in_uv.x, 1.0 - in_uv.y);
    float density = texture(volume, p).r;
    // A 1D texture is addressed with a single coordinate: the density picks the colour. Entry
    // i's centre is at (i + 0.5) / 256, and density d stands for code 255 d, so the lookup is
    // (255 d + 0.5) / 256; plain `d` would be up to half an entry off (lesson 01's half-texel).
    out_color = vec4(texture(colormap, (density * 255.0 + 0.5) / 256.0).rgb, 1.0);
}
