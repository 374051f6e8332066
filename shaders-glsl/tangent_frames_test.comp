#version 450
// Evaluates every tangent frame of include/tangent_frames.glsl and the slide's own
// calcNormalFromNormalMap (include/normal_map_slide.glsl, through a real texture fetch) on a
// buffer of test cases, so tests/tangent_frames.rs can compare the *compiled* GLSL with the
// Rust reference in engine/shading/tangent_frames.rs.

layout(local_size_x = 64) in;

struct Case {
    vec4 normal;   // xyz: the (local) vertex normal
    vec4 nTex;     // xyz: a tangent-space normal
    vec4 uv;       // xy: uv for the analytic frame; zw: a texel centre of textureNormalMap
    vec4 tangent;  // a MikkTSpace tangent, w = bitangent sign
    vec4 dpdx;     // xyz: screen-space derivatives of the position...
    vec4 dpdy;
    vec4 duv;      // ...and of uv: xy = d/dx, zw = d/dy
};

layout(set = 0, binding = 0, std430) readonly buffer Cases { Case cases[]; };
// Six results per case: the five frames applied to nTex, then calcNormalFromNormalMap.
layout(set = 0, binding = 1, std430) writeonly buffer Results { vec4 results[]; };
// The slide's sampler, with the set and binding Vulkan requires (see normal_map_slide.glsl).
layout(set = 0, binding = 2) uniform sampler2D textureNormalMap;

layout(push_constant) uniform Push { uint count; } pc;

#include "normal_map_slide.glsl"
#include "tangent_frames.glsl"

void main()
{
    uint i = gl_GlobalInvocationID.x;
    if (i >= pc.count) {
        return;
    }
    Case c = cases[i];
    vec3 n = c.normal.xyz;
    vec3 nTex = c.nTex.xyz;
    results[6 * i + 0] = vec4(applyFrame(frameSlide(n), nTex), 0.0);
    results[6 * i + 1] = vec4(applyFrame(frameStableOnb(n), nTex), 0.0);
    results[6 * i + 2] = vec4(applyFrame(frameAnalyticSphere(n, c.uv.xy), nTex), 0.0);
    results[6 * i + 3] = vec4(applyFrame(frameMikkTSpace(n, c.tangent), nTex), 0.0);
    results[6 * i + 4] = vec4(applyFrame(frameDerivatives(n, c.dpdx.xyz, c.dpdy.xyz, c.duv.xy, c.duv.zw), nTex), 0.0);
    // The slide's function calls texture(); outside fragment shaders GLSL has no implicit
    // level of detail and reads level 0, which is the only level of the test texture.
    results[6 * i + 5] = vec4(calcNormalFromNormalMap(n, c.uv.zw), 0.0);
}
