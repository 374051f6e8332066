#version 450
// Samples a texture at coordinates that are an affine function of the pixel position:
//     coord = origin + dx * gl_FragCoord.x + dy * gl_FragCoord.y
// so the coordinate derivatives the LOD is computed from are exactly dx and dy (lesson 05
// and the GPU-against-CPU-reference test). One variant per image dimension.
// @variant D1 DIM=1
// @variant D2 DIM=2
// @variant D3 DIM=3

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
#elif DIM == 2
    out_color = texture(tex, c.xy);
#else
    out_color = texture(tex, c);
#endif
}
