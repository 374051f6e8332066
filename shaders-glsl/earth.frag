#version 450
// The Earth's fragment shader, Task #6 steps 1 and 3: per-pixel diffuse lighting from one
// directional light, first with the interpolated vertex normal, then with the normal from
// the normal map (in one of five tangent frames), then with the Earth's colour.
//
// Outputs: LIT_VERTEX_NORMAL (stage a, per pixel), GOURAUD (stage a, per vertex: the
// lighting came from the vertex shader), RELIEF (stage b: grey, normal-mapped), EARTH
// (stage c: coloured), NORMALS (the world-space normal itself, for the accuracy test, read
// from level 0 only, so it has no mip scheme). RELIEF and EARTH come in three mip schemes,
// MIPS_RENORMALIZE, MIPS_TOKSVIG and MIPS_LEAN (include/normal_mips.glsl).
//
// @variant lit_vertex_normal LIT_VERTEX_NORMAL=1
// @variant gouraud GOURAUD=1
// @variant relief_slide RELIEF=1 FRAME_SLIDE=1 MIPS_RENORMALIZE=1
// @variant relief_stable_onb RELIEF=1 FRAME_STABLE_ONB=1 MIPS_RENORMALIZE=1
// @variant relief_analytic RELIEF=1 FRAME_ANALYTIC=1 MIPS_RENORMALIZE=1
// @variant relief_mikktspace RELIEF=1 FRAME_MIKKTSPACE=1 MIPS_RENORMALIZE=1
// @variant relief_derivatives RELIEF=1 FRAME_DERIVATIVES=1 MIPS_RENORMALIZE=1
// @variant relief_slide_toksvig RELIEF=1 FRAME_SLIDE=1 MIPS_TOKSVIG=1
// @variant relief_stable_onb_toksvig RELIEF=1 FRAME_STABLE_ONB=1 MIPS_TOKSVIG=1
// @variant relief_analytic_toksvig RELIEF=1 FRAME_ANALYTIC=1 MIPS_TOKSVIG=1
// @variant relief_mikktspace_toksvig RELIEF=1 FRAME_MIKKTSPACE=1 MIPS_TOKSVIG=1
// @variant relief_derivatives_toksvig RELIEF=1 FRAME_DERIVATIVES=1 MIPS_TOKSVIG=1
// @variant relief_slide_lean RELIEF=1 FRAME_SLIDE=1 MIPS_LEAN=1
// @variant relief_stable_onb_lean RELIEF=1 FRAME_STABLE_ONB=1 MIPS_LEAN=1
// @variant relief_analytic_lean RELIEF=1 FRAME_ANALYTIC=1 MIPS_LEAN=1
// @variant relief_mikktspace_lean RELIEF=1 FRAME_MIKKTSPACE=1 MIPS_LEAN=1
// @variant relief_derivatives_lean RELIEF=1 FRAME_DERIVATIVES=1 MIPS_LEAN=1
// @variant earth_slide EARTH=1 FRAME_SLIDE=1 MIPS_RENORMALIZE=1
// @variant earth_stable_onb EARTH=1 FRAME_STABLE_ONB=1 MIPS_RENORMALIZE=1
// @variant earth_analytic EARTH=1 FRAME_ANALYTIC=1 MIPS_RENORMALIZE=1
// @variant earth_mikktspace EARTH=1 FRAME_MIKKTSPACE=1 MIPS_RENORMALIZE=1
// @variant earth_derivatives EARTH=1 FRAME_DERIVATIVES=1 MIPS_RENORMALIZE=1
// @variant earth_slide_toksvig EARTH=1 FRAME_SLIDE=1 MIPS_TOKSVIG=1
// @variant earth_stable_onb_toksvig EARTH=1 FRAME_STABLE_ONB=1 MIPS_TOKSVIG=1
// @variant earth_analytic_toksvig EARTH=1 FRAME_ANALYTIC=1 MIPS_TOKSVIG=1
// @variant earth_mikktspace_toksvig EARTH=1 FRAME_MIKKTSPACE=1 MIPS_TOKSVIG=1
// @variant earth_derivatives_toksvig EARTH=1 FRAME_DERIVATIVES=1 MIPS_TOKSVIG=1
// @variant earth_slide_lean EARTH=1 FRAME_SLIDE=1 MIPS_LEAN=1
// @variant earth_stable_onb_lean EARTH=1 FRAME_STABLE_ONB=1 MIPS_LEAN=1
// @variant earth_analytic_lean EARTH=1 FRAME_ANALYTIC=1 MIPS_LEAN=1
// @variant earth_mikktspace_lean EARTH=1 FRAME_MIKKTSPACE=1 MIPS_LEAN=1
// @variant earth_derivatives_lean EARTH=1 FRAME_DERIVATIVES=1 MIPS_LEAN=1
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
#ifdef MIPS_LEAN
// LEAN's moments follow the other textures: (B.x, B.y, M.xx, M.yy) and M.xy, half floats.
#ifdef EARTH
layout(set = 0, binding = 4) uniform sampler2D leanMoments;
layout(set = 0, binding = 5) uniform sampler2D leanCross;
#else
layout(set = 0, binding = 2) uniform sampler2D leanMoments;
layout(set = 0, binding = 3) uniform sampler2D leanCross;
#endif
#endif

#ifdef NORMAL_MAPPED
// The tangent frame (columns T east, B north, N up) in local space, for the chosen variant.
mat3 tangentFrame()
{
#if defined(FRAME_SLIDE)
    return frameSlide(vLocalNormal);
#elif defined(FRAME_STABLE_ONB)
    return frameStableOnb(vLocalNormal);
#elif defined(FRAME_ANALYTIC)
    return frameAnalyticSphere(vLocalNormal, vUv);
#elif defined(FRAME_MIKKTSPACE)
    return frameMikkTSpace(vLocalNormal, vTangent);
#elif defined(FRAME_DERIVATIVES)
    // dFdx/dFdy: how position and uv change to the next pixel right and down (one 2x2 quad).
    return frameDerivatives(vLocalNormal, dFdx(vLocalPosition), dFdy(vLocalPosition), dFdx(vUv), dFdy(vUv));
#endif
}

// The normal from the normal map, in local space (the space of vLocalNormal).
vec3 mappedLocalNormal()
{
#if defined(FRAME_SLIDE)
    return calcNormalFromNormalMap(vLocalNormal, vUv); // the slide, verbatim
#else
    vec3 nTex = normalize(texture(textureNormalMap, vUv).rgb * 2.0 - 1.0);
    return applyFrame(tangentFrame(), nTex);
#endif
}
#endif

#if defined(RELIEF) || defined(EARTH)
#include "normal_mips.glsl"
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
#elif defined(NORMALS)
    outColour = vec4(normalize(mat3(g.normalMatrix) * mappedLocalNormal()), 1.0);
#else
    ReliefSample relief = sampleRelief();
    vec3 n = normalize(mat3(g.normalMatrix) * relief.n);
    // A mapped normal can face the sun where the sphere itself does not (relief lit on the
    // night side). Fading the light out over the last few degrees before the geometric
    // terminator (dot < 0.05, about 3°) hides that without touching the lit hemisphere.
    float horizon = smoothstep(0.0, 0.05, dot(geometric, L));
    float diffuse = reliefDiffuse(relief, dot(n, L)) * horizon;
#if defined(RELIEF)
    outColour = vec4(vec3(g.material.x * (ambient + diffuse)), 1.0);
#else
    vec3 albedo = texture(earthColour, vUv).rgb;
    // Blinn-Phong highlight: the oceans are smooth (strength material.z where the mask says
    // water); land is matte unless surface.x (--land-specular) gives it a gloss.
    vec3 worldPosition = (g.model * vec4(vLocalPosition, 1.0)).xyz;
    vec3 V = normalize(g.cameraPos.xyz - worldPosition);
    vec3 H = normalize(L + V);
    float water = texture(waterMask, vUv).r;
    float gloss = mix(g.surface.x, g.material.z, water);
    float specular = gloss * reliefSpecular(relief, n, H, g.material.w) * horizon;
    outColour = vec4(albedo * (ambient + diffuse) + vec3(specular), 1.0);
#endif
#endif
#endif
}
