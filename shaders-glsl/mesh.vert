#version 450
// Task #7: vertex shader for meshes loaded by MeshObjFile.
// Two variants, because a mesh's vertex buffer holds a texture coordinate only if its
// file has UVs, and a shader must not read an attribute the buffer does not have.
// @variant uv HAS_UV
// @variant nouv

layout(location = 0) in vec3 in_position;
layout(location = 1) in vec3 in_normal;
#ifdef HAS_UV
layout(location = 2) in vec2 in_uv;
#endif

#include "mesh_common.glsl"

layout(location = 0) out vec3 world_position;
layout(location = 1) out vec3 world_normal;
layout(location = 2) out vec2 uv;

void main() {
    vec4 p = pc.model * vec4(in_position, 1.0);
    world_position = p.xyz;
    // The model matrix scales uniformly, so mat3(model) keeps normals perpendicular to the
    // surface (a non-uniform scale would need the inverse transpose).
    world_normal = mat3(pc.model) * in_normal;
#ifdef HAS_UV
    // The MTL options first (`-s` scale, `-o` offset, in OBJ's texture space), then the
    // flip: OBJ's v points up, while row 0 of a Vulkan image (and of a PNG) is its top.
    vec2 t = in_uv * pc.uv_transform.xy + pc.uv_transform.zw;
    uv = vec2(t.x, 1.0 - t.y);
#else
    uv = vec2(0.0);
#endif
    gl_Position = frame.view_proj * p;
}
