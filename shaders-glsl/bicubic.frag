#version 450
// Lesson 08: magnification filters. One file, one variant per method (build.rs compiles each).
// @variant hardware HARDWARE
// @variant bspline16 BSPLINE16
// @variant bspline4 BSPLINE4
// @variant catmullrom16 CATMULLROM16

layout(set = 0, binding = 0) uniform sampler2D tex; // NEAREST or LINEAR sampler, clamp to edge

layout(push_constant) uniform Push {
    // uv = in_uv * scale + offset: the window's pan and zoom; (1, 1) and (0, 0) leave the
    // coordinates exactly as they are (the measurements and the picture).
    vec2 scale;
    vec2 offset;
} push;

layout(location = 0) in vec2 in_uv;
layout(location = 0) out vec4 out_color;

// Cubic B-spline weights for the four texels around a sample, t = fractional position in
// [0, 1) between texel 1 and texel 2. They are positive and sum to 1: no overshoot, some blur.
vec4 bspline_weights(float t) {
    float t2 = t * t, t3 = t2 * t;
    return vec4((1.0 - t) * (1.0 - t) * (1.0 - t),
                3.0 * t3 - 6.0 * t2 + 4.0,
                -3.0 * t3 + 3.0 * t2 + 3.0 * t + 1.0,
                t3) / 6.0;
}

// Catmull-Rom weights: the cubic that passes through the texels (interpolates); its
// negative lobes make it overshoot at edges.
vec4 catmullrom_weights(float t) {
    float t2 = t * t, t3 = t2 * t;
    return vec4(-t3 + 2.0 * t2 - t,
                3.0 * t3 - 5.0 * t2 + 2.0,
                -3.0 * t3 + 4.0 * t2 + t,
                t3 - t2) * 0.5;
}

// Exact 16-tap filter: read the 4x4 neighbourhood with texelFetch (no hardware filtering)
// and weight it in float. 16 texels, not the 8 the slide claims.
vec4 sixteen_taps(vec2 uv, bool catmull) {
    ivec2 size = textureSize(tex, 0);
    vec2 p = uv * vec2(size) - 0.5;   // texel space: texel centres at integers
    vec2 i = floor(p);
    vec2 f = p - i;
    vec4 wx = catmull ? catmullrom_weights(f.x) : bspline_weights(f.x);
    vec4 wy = catmull ? catmullrom_weights(f.y) : bspline_weights(f.y);
    vec4 sum = vec4(0.0);
    for (int y = 0; y < 4; ++y) {
        for (int x = 0; x < 4; ++x) {
            // Clamp to edge by hand: texelFetch does no addressing.
            ivec2 t = clamp(ivec2(i) + ivec2(x - 1, y - 1), ivec2(0), size - 1);
            sum += wx[x] * wy[y] * texelFetch(tex, t, 0);
        }
    }
    return sum;
}

// The B-spline with 4 bilinear fetches (Sigg and Hadwiger, GPU Gems 2, ch. 20): the weights
// of texels 0+1 (and 2+3) are positive, so one bilinear fetch at the right position between
// them returns their weighted sum. Exact in real numbers; the hardware rounds the position to
// subTexelPrecisionBits, which is the error this lesson measures.
vec4 bspline_four_fetches(vec2 uv) {
    vec2 size = vec2(textureSize(tex, 0));
    vec2 p = uv * size - 0.5;
    vec2 i = floor(p);
    vec2 f = p - i;
    vec4 wx = bspline_weights(f.x), wy = bspline_weights(f.y);
    vec2 g0 = vec2(wx.x + wx.y, wy.x + wy.y);        // weight of the left/top pair
    vec2 g1 = vec2(wx.z + wx.w, wy.z + wy.w);        // weight of the right/bottom pair
    vec2 h0 = i - 1.0 + vec2(wx.y, wy.y) / g0 + 0.5; // fetch positions (texel centres at +0.5)
    vec2 h1 = i + 1.0 + vec2(wx.w, wy.w) / g1 + 0.5;
    vec4 a = texture(tex, vec2(h0.x, h0.y) / size);
    vec4 b = texture(tex, vec2(h1.x, h0.y) / size);
    vec4 c = texture(tex, vec2(h0.x, h1.y) / size);
    vec4 d = texture(tex, vec2(h1.x, h1.y) / size);
    return g0.y * (g0.x * a + g1.x * b) + g1.y * (g0.x * c + g1.x * d);
}

void main() {
    vec2 uv = in_uv * push.scale + push.offset;
#if defined(HARDWARE)
    out_color = texture(tex, uv);             // nearest or bilinear, as the sampler says
#elif defined(BSPLINE16)
    out_color = sixteen_taps(uv, false);
#elif defined(BSPLINE4)
    out_color = bspline_four_fetches(uv);
#elif defined(CATMULLROM16)
    out_color = sixteen_taps(uv, true);
#endif
}
