#version 450
// Task #7: per-pixel lighting of a mesh: Lambert diffuse plus Blinn-Phong specular from one
// directional light, the diffuse colour modulated by the material's map_Kd texture.

#include "mesh_common.glsl"

layout(set = 0, binding = 1) uniform sampler2D diffuse_map;

layout(location = 0) in vec3 world_position;
layout(location = 1) in vec3 world_normal;
layout(location = 2) in vec2 uv;

layout(location = 0) out vec4 out_color;

void main() {
    // Interpolated normals are shorter than 1 between vertices: normalise per pixel.
    vec3 n = normalize(world_normal);
    // Two-sided lighting: seen from behind, a face is lit as its back side.
    if (!gl_FrontFacing) {
        n = -n;
    }
    vec3 l = normalize(frame.light_direction.xyz);
    vec3 v = normalize(frame.camera_position.xyz - world_position);
    vec3 h = normalize(l + v); // Blinn's half vector

    vec3 albedo = pc.diffuse.rgb;
    if (pc.flags.x != 0u) {
        albedo *= texture(diffuse_map, uv).rgb; // "modulate" (slides, Part 1, topic 11)
    }
    float diffuse = max(dot(n, l), 0.0);
    // No highlight on faces turned away from the light.
    float specular = diffuse > 0.0 ? pow(max(dot(n, h), 0.0), max(pc.specular.a, 1.0)) : 0.0;
    vec3 color = albedo * (frame.light_color.a + frame.light_color.rgb * diffuse)
               + pc.specular.rgb * frame.light_color.rgb * specular;
    // The target is sRGB: the hardware encodes this linear value when it stores it.
    out_color = vec4(color, 1.0);
}
