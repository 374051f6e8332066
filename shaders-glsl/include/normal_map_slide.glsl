// The course slide's normal-mapping function (part 2, "Normal mapping"), compiled as written.
//
// Only the declaration above the function differs from the slide. The slide declares
//
//     uniform sampler2D textureNormalMap;
//
// which is OpenGL GLSL: there the application binds the texture to the uniform by name at
// run time. Vulkan GLSL has no such lookup; every opaque uniform needs an explicit
// `layout(set = S, binding = B)`, and glslang rejects the bare declaration. So the *including*
// shader declares `textureNormalMap` with its set and binding before `#include`-ing this file,
// and the function body below is the slide's, character for character (its Russian comments
// translated; the slide's last comment says "height map" but means the normal map).
//
// Known defect, kept on purpose: cross(n, vec3(1,1,1)) is the zero vector when n is parallel
// to ±(1,1,1)/√3, and normalize() of zero is NaN. The frame also ignores the texture's u
// direction, so the relief is rotated by an angle that changes over the surface.
// tangent_frames.glsl holds the fixes; tests/tangent_frames.rs runs both on the GPU.

#ifndef NORMAL_MAP_SLIDE_GLSL
#define NORMAL_MAP_SLIDE_GLSL

vec3 calcNormalFromNormalMap(vec3 localNormal, vec2 uv)
{
    // Compute the basis vectors of the normal's frame (tangent space)
    vec3 n = normalize( localNormal.xyz );
    vec3 t = normalize( cross(n, vec3(1,1,1)) );
    vec3 b = cross(n, t);
    // Fetch the normal from the normal map
    vec3 normal = texture( textureNormalMap, uv ).rgb;
    normal = normalize( normal * 2.0 - 1.0 );
    // Compute the resulting normal
    vec3 resultingNormal = normalize( normal.x * t + normal.y * b + normal.z * n );
    return resultingNormal;
}

#endif
