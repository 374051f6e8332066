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
    // A 1D texture is addressed with a single coordinate: the density picks the colour.
    out_color = vec4(texture(colormap, density).rgb, 1.0);
}
