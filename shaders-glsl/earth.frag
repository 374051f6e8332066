#version 450
// The Earth's fragment shader, Task #6 steps 1 and 3: per-pixel diffuse lighting from one
// directional light, first with the interpolated vertex normal, then with the normal from
// the normal map (in one of five tangent frames), then with the Earth's colour.
//
// Outputs: LIT_VERTEX_NORMAL (stage a, per pixel), GOURAUD (stage a, per vertex: the
// lighting came from the vertex shader), RELIEF (stage b: grey, normal-mapped), EARTH
// (stage c: coloured), NORMALS (the world-space normal itself, for the accuracy test).
//
// @variant lit_vertex_normal LIT_VERTEX_NORMAL=1
// @variant gouraud GOURAUD=1
// @variant relief_slide RELIEF=1 FRAME_SLIDE=1
// @variant relief_stable_onb RELIEF=1 FRAME_STABLE_ONB=1
// @variant relief_analytic RELIEF=1 FRAME_ANALYTIC=1
// @variant relief_mikktspace RELIEF=1 FRAME_MIKKTSPACE=1
// @variant relief_derivatives RELIEF=1 FRAME_DERIVATIVES=1
// @variant earth_slide EARTH=1 FRAME_SLIDE=1
// @variant earth_stable_onb EARTH=1 FRAME_STABLE_ONB=1
// @variant earth_analytic EARTH=1 FRAME_ANALYTIC=1
// @variant earth_mikktspace EARTH=1 FRAME_MIKKTSPACE=1
// @variant earth_derivatives EARTH=1 FRAME_DERIVATIVES=1
// @variant normals_slide NORMALS=1 FRAME_SLIDE=1
// @variant normals_stable_onb NORMALS=1 FRAME_STABLE_ONB=1
// @variant normals_analytic NORMALS=1 FRAME_ANALYTIC=1
// @variant normals_mikktspace NORMALS=1 FRAME_MIKKTSPACE=1
// @variant normals_derivatives NORMALS=1 FRAME_DERIVATIVES=1

#include "earth_globals.glsl"

#if defined(RELIEF) || defined(EARTH) || defined(NORMALS)
#define NORMAL_MAPPED
#endif

#if defined(EARTH) || defined(FRAME_DERIVATIVES)
#define NEEDS_POSITION
layout(location = 0) in vec3 vLocalPosition;
#endif
#ifndef GOURAUD
layout(location = 1) in vec3 vLocalNormal;
#endif
#ifdef NORMAL_MAPPED
layout(location = 2) in vec2 vUv;
#endif
#ifdef FRAME_MIKKTSPACE
layout(location = 3) in vec4 vTangent;
#endif
#ifdef GOURAUD
layout(location = 4) in float vDiffuse;
#endif

layout(location = 0) out vec4 outColour;

#ifdef NORMAL_MAPPED
// The slide's sampler, with the set and binding Vulkan requires (see normal_map_slide.glsl).
layout(set = 0, binding = 1) uniform sampler2D textureNormalMap;
#include "normal_map_slide.glsl"
#include "tangent_frames.glsl"
#endif
#ifdef EARTH
layout(set = 0, binding = 2) uniform sampler2D earthColour; // sRGB: sampled as linear colour
layout(set = 0, binding = 3) uniform sampler2D waterMask;   // 1 on the oceans, 0 on land
#endif

#ifdef NORMAL_MAPPED
// The normal from the normal map, in local space (the space of vLocalNormal).
vec3 mappedLocalNormal()
{
#if defined(FRAME_SLIDE)
    return calcNormalFromNormalMap(vLocalNormal, vUv); // the slide, verbatim
#else
    vec3 nTex = normalize(texture(textureNormalMap, vUv).rgb * 2.0 - 1.0);
#if defined(FRAME_STABLE_ONB)
    mat3 tbn = frameStableOnb(vLocalNormal);
#elif defined(FRAME_ANALYTIC)
    mat3 tbn = frameAnalyticSphere(vLocalNormal, vUv);
#elif defined(FRAME_MIKKTSPACE)
    mat3 tbn = frameMikkTSpace(vLocalNormal, vTangent);
#elif defined(FRAME_DERIVATIVES)
    // dFdx/dFdy: how position and uv change to the next pixel right and down (one 2x2 quad).
    mat3 tbn = frameDerivatives(vLocalNormal, dFdx(vLocalPosition), dFdy(vLocalPosition), dFdx(vUv), dFdy(vUv));
#endif
    return applyFrame(tbn, nTex);
#endif
}
#endif

void main()
{
    vec3 L = g.lightDir.xyz;
    float ambient = g.material.y;
#if defined(GOURAUD)
    outColour = vec4(vec3(g.material.x * (ambient + vDiffuse)), 1.0);
#else
    // Local -> world with the normal matrix (the inverse transpose keeps normals
    // perpendicular to the surface even under non-uniform scaling).
    vec3 geometric = normalize(mat3(g.normalMatrix) * vLocalNormal);
#if defined(LIT_VERTEX_NORMAL)
    float diffuse = max(dot(geometric, L), 0.0); // Lambert, now per pixel
    outColour = vec4(vec3(g.material.x * (ambient + diffuse)), 1.0);
#else
    vec3 n = normalize(mat3(g.normalMatrix) * mappedLocalNormal());
#if defined(NORMALS)
    outColour = vec4(n, 1.0);
#else
    // A mapped normal can face the sun where the sphere itself does not (relief lit on the
    // night side). Fading the light out over the last few degrees before the geometric
    // terminator (dot < 0.05, about 3°) hides that without touching the lit hemisphere.
    float horizon = smoothstep(0.0, 0.05, dot(geometric, L));
    float diffuse = max(dot(n, L), 0.0) * horizon;
#if defined(RELIEF)
    outColour = vec4(vec3(g.material.x * (ambient + diffuse)), 1.0);
#else
    vec3 albedo = texture(earthColour, vUv).rgb;
    // Blinn-Phong highlight, only where the mask says water: oceans are smooth, land is not.
    vec3 worldPosition = (g.model * vec4(vLocalPosition, 1.0)).xyz;
    vec3 V = normalize(g.cameraPos.xyz - worldPosition);
    vec3 H = normalize(L + V);
    float water = texture(waterMask, vUv).r;
    float specular = water * g.material.z * pow(max(dot(n, H), 0.0), g.material.w) * horizon;
    outColour = vec4(albedo * (ambient + diffuse) + vec3(specular), 1.0);
#endif
#endif
#endif
#endif
}
