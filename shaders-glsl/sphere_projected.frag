#version 450
// Lesson 02: spherical (phi, theta) texture coordinates computed per pixel, and the seam.
// @variant naive NAIVE
// @variant grad GRAD
// @variant tarini TARINI
layout(set = 0, binding = 0) uniform sampler2D tex;

layout(push_constant) uniform Push {
    mat4 clip_from_object;
    vec4 light;
} push;

layout(location = 0) in vec3 in_object;
layout(location = 1) in vec3 in_normal;
layout(location = 0) out vec4 out_color;

const float PI = 3.14159265358979;
const float TAU = 6.28318530717959;

void main() {
    vec3 d = normalize(in_object);
    // Longitude 0 towards +z, u from 0 at -180 degrees to 1 at +180; v from the north pole.
    float u = atan(d.x, d.z) / TAU + 0.5;
    float v = acos(clamp(d.y, -1.0, 1.0)) / PI;
#if defined(NAIVE)
    // u jumps from 1 to 0 at the seam, inside one 2x2 pixel quad: the derivative there is
    // about 1 texture width per pixel, so the GPU picks the smallest mip: a line of average colour.
    vec4 c = texture(tex, vec2(u, v));
#elif defined(GRAD)
    // Fix 1: the longitude's derivative from the derivative of the direction, which has no
    // jump: d atan2(x, z) = (z dx - x dz) / (x^2 + z^2). textureGrad uses it for the LOD.
    vec3 dpx = dFdx(d), dpy = dFdy(d);
    float r2 = max(d.x * d.x + d.z * d.z, 1e-12);
    vec2 gx = vec2((d.z * dpx.x - d.x * dpx.z) / (TAU * r2), dFdx(v));
    vec2 gy = vec2((d.z * dpy.x - d.x * dpy.z) / (TAU * r2), dFdy(v));
    vec4 c = textureGrad(tex, vec2(u, v), gx, gy);
#elif defined(TARINI)
    // Fix 2 (Tarini 2012): a second u whose seam lies on the opposite side; per pixel, use
    // whichever varies less across the pixel quad. With REPEAT both read the same texels.
    // Away from both seams the two fwidths are equal up to rounding; the 0.001 margin makes
    // that case pick u2 in every pixel of a quad, so the quad's derivatives stay consistent.
    float u2 = fract(u + 0.5) - 0.5;
    vec4 c = texture(tex, vec2(fwidth(u) < fwidth(u2) - 0.001 ? u : u2, v));
#endif
    // Lambert's diffuse term plus 0.25 ambient, so the far side stays readable; unlit (w = 0)
    // for tests that read the texel back.
    float diffuse = max(dot(normalize(in_normal), normalize(push.light.xyz)), 0.0);
    float shade = push.light.w > 0.5 ? 0.25 + 0.75 * diffuse : 1.0;
    out_color = vec4(c.rgb * shade, 1.0);
}
