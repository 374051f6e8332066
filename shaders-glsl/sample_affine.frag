#version 450
// Samples a texture at coordinates that are an affine function of the pixel position:
//     coord = origin + dx * gl_FragCoord.x + dy * gl_FragCoord.y
// so the coordinate derivatives the LOD is computed from are exactly dx and dy (lesson 05
// and the GPU-against-CPU-reference test). One variant per image dimension.
// @variant D1 DIM=1
// @variant D2 DIM=2
// @variant D3 DIM=3
// @variant D2_ANISO DIM=2 ANISO=1
//
// D2_ANISO: the N-sample anisotropic scheme of plane.frag (origin.w = maximum anisotropy),
// so the GPU-against-CPU test can check it with exactly known derivatives.

#if DIM == 1
layout(set = 0, binding = 0) uniform sampler1D tex;
#elif DIM == 2
layout(set = 0, binding = 0) uniform sampler2D tex;
#else
layout(set = 0, binding = 0) uniform sampler3D tex;
#endif

layout(push_constant) uniform Push {
    vec4 origin; // coordinate at gl_FragCoord = (0, 0)
    vec4 dx;     // d coord / d x (per pixel to the right)
    vec4 dy;     // d coord / d y (per pixel down)
} push;

layout(location = 0) out vec4 out_color;

void main() {
    vec3 c = (push.origin + push.dx * gl_FragCoord.x + push.dy * gl_FragCoord.y).xyz;
#if DIM == 1
    out_color = texture(tex, c.x);
#elif DIM == 2 && defined(ANISO)
    vec2 uv = c.xy;
    vec2 ts = vec2(textureSize(tex, 0));
    vec2 ddx = dFdx(uv), ddy = dFdy(uv);
    float rx = length(ddx * ts), ry = length(ddy * ts);
    float rmax = max(rx, ry), rmin = max(min(rx, ry), 1e-20);
    float eta = min(rmax / rmin, push.origin.w);
    float n = ceil(eta);
    float lod = log2(rmax / eta);
    vec2 major = rx >= ry ? ddx : ddy;
    vec4 sum = vec4(0.0);
    for (float i = 0.0; i < n; i += 1.0) {
        sum += textureLod(tex, uv + major * ((i + 0.5) / n - 0.5), lod);
    }
    out_color = sum / n;
#elif DIM == 2
    out_color = texture(tex, c.xy);
#else
    out_color = texture(tex, c);
#endif
}
