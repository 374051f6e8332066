// Tangent frames for normal mapping: the columns of the returned mat3 are T (the map's +x,
// east), B (the map's +y, north) and N (the map's +z, up), so the surface normal is
// normalize(tbn * nTex). Mirrored line by line in Rust by engine/shading/tangent_frames.rs, which
// tests/tangent_frames.rs compares with this compiled code.

#ifndef TANGENT_FRAMES_GLSL
#define TANGENT_FRAMES_GLSL

// The slide's frame, taken out of calcNormalFromNormalMap so it can be tested alone.
mat3 frameSlide(vec3 localNormal)
{
    vec3 n = normalize(localNormal);
    vec3 t = normalize(cross(n, vec3(1, 1, 1)));
    vec3 b = cross(n, t);
    return mat3(t, b, n);
}

// Duff, Burgess, Christensen, Hery, Kensler, Liani, Villemin: "Building an Orthonormal
// Basis, Revisited", JCGT 6(1), 2017, listing 3. The only division is by (s + n.z) with s
// the sign of n.z, which is at least 1 in magnitude: no singular direction.
mat3 frameStableOnb(vec3 localNormal)
{
    vec3 n = normalize(localNormal);
    // Not sign(n.z): GLSL's sign(0.0) is 0, and the basis needs +1 or -1.
    float s = n.z >= 0.0 ? 1.0 : -1.0;
    float a = -1.0 / (s + n.z);
    float b = n.x * n.y * a;
    vec3 t = vec3(1.0 + s * n.x * n.x * a, s * b, -s * n.x);
    vec3 bt = vec3(b, s + n.y * n.y * a, -n.y);
    return mat3(t, bt, n);
}

// The sphere's parameterisation: u = 0.5 + longitude / 2π, so east (the direction of
// increasing u) is (cos λ, 0, -sin λ). It comes from u, not from the position, so it exists
// at the poles too. Gram-Schmidt makes it orthogonal to the interpolated normal.
mat3 frameAnalyticSphere(vec3 localNormal, vec2 uv)
{
    const float TAU = 6.28318530717958647692;
    vec3 n = normalize(localNormal);
    float lon = TAU * (uv.x - 0.5);
    vec3 east = vec3(cos(lon), 0.0, -sin(lon));
    vec3 t = normalize(east - n * dot(n, east));
    return mat3(t, cross(n, t), n);
}

// A per-vertex MikkTSpace tangent (xyz) with the bitangent's sign (w), interpolated.
mat3 frameMikkTSpace(vec3 localNormal, vec4 tangent)
{
    vec3 n = normalize(localNormal);
    vec3 t = normalize(tangent.xyz - n * dot(n, tangent.xyz));
    return mat3(t, cross(n, t) * tangent.w, n);
}

// Schüler, "Normal Mapping Without Precomputed Tangents" (2013), from the screen-space
// derivatives of the position (dpdx, dpdy) and of uv. T and B are the surface gradients of u
// and v, both times det = dot(n, cross(dpdx, dpdy)).
//  * Vulkan's dFdy points down the window (OpenGL's up), so det < 0 on front faces; without
//    the sign below T and B both flip and the relief turns inside out.
//  * The original scales both by one common factor to keep the uv stretch (right for maps
//    baked in uv space); this map stores slopes per metre in an orthonormal east/north frame,
//    so each is normalised alone.
//  * v grows to the south, the map's +y is north: B is negated.
mat3 frameDerivatives(vec3 localNormal, vec3 dpdx, vec3 dpdy, vec2 duvdx, vec2 duvdy)
{
    vec3 n = normalize(localNormal);
    vec3 dp2perp = cross(dpdy, n);
    vec3 dp1perp = cross(n, dpdx);
    vec3 t = dp2perp * duvdx.x + dp1perp * duvdy.x;
    vec3 b = dp2perp * duvdx.y + dp1perp * duvdy.y;
    // 1e-30, not 0: tiny derivatives square to denormals.
    if (dot(t, t) < 1e-30 || dot(b, b) < 1e-30) {
        return frameStableOnb(n);
    }
    float detSign = dot(n, cross(dpdx, dpdy)) < 0.0 ? -1.0 : 1.0;
    return mat3(normalize(t) * detSign, normalize(b) * -detSign, n);
}

// The slide's "resulting normal" for any frame.
vec3 applyFrame(mat3 tbn, vec3 nTex)
{
    return normalize(tbn[0] * nTex.x + tbn[1] * nTex.y + tbn[2] * nTex.z);
}

#endif
