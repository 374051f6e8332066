#version 450
// The Earth's vertex shader, Task #6 step 2: it passes the vertex's *local* position and
// normal (and uv, and a tangent where the variant needs one) on to the fragment shader,
// where the lighting now happens. Each variant reads only the attributes its mesh holds and
// writes only the outputs its fragment shader reads (validation warns about the others).
//
// @variant gouraud GOURAUD=1
// @variant lit OUT_NORMAL=1
// @variant uv OUT_NORMAL=1 HAS_UV=1
// @variant uv_position OUT_NORMAL=1 HAS_UV=1 OUT_POSITION=1
// @variant mikktspace OUT_NORMAL=1 HAS_UV=1 HAS_TANGENT=1
// @variant mikktspace_position OUT_NORMAL=1 HAS_UV=1 HAS_TANGENT=1 OUT_POSITION=1

#include "earth_globals.glsl"

layout(location = 0) in vec3 inPosition;
layout(location = 1) in vec3 inNormal;
#ifdef HAS_UV
layout(location = 2) in vec2 inUv;
#endif
#ifdef HAS_TANGENT
layout(location = 3) in vec4 inTangent;
#endif

// The slide's "spare interpolators" (HLSL TEXCOORD1/2): in GLSL, matching locations.
#ifdef OUT_POSITION
layout(location = 0) out vec3 vLocalPosition;
#endif
#ifdef OUT_NORMAL
layout(location = 1) out vec3 vLocalNormal;
#endif
#ifdef HAS_UV
layout(location = 2) out vec2 vUv;
#endif
#ifdef HAS_TANGENT
layout(location = 3) out vec4 vTangent;
#endif
#ifdef GOURAUD
layout(location = 4) out float vDiffuse;
#endif

void main()
{
#ifdef OUT_POSITION
    vLocalPosition = inPosition;
#endif
#ifdef OUT_NORMAL
    vLocalNormal = inNormal;
#endif
#ifdef HAS_UV
    vUv = inUv;
#endif
#ifdef HAS_TANGENT
    vTangent = inTangent;
#endif
#ifdef GOURAUD
    // Task #3's way: Lambert's cosine law evaluated once per vertex, then interpolated.
    vec3 n = normalize(mat3(g.normalMatrix) * inNormal);
    vDiffuse = max(dot(n, g.lightDir.xyz), 0.0);
#endif
    gl_Position = g.viewProj * g.model * vec4(inPosition, 1.0);
}
