#version 450
// The tilted-plane scene (lessons 06, 07 and the filtering report): a textured ground plane
// from under the camera to a far horizon, found per pixel by intersecting the view ray with
// the plane y = 0. engine/scenes/plane.rs computes the same mapping on the CPU.
//
// HARDWARE:     texture(): the sampler decides (filters, mip mode, hardware anisotropy).
// SHADER_ANISO: the N-sample scheme of the Vulkan spec's note, written out: N = ceil(eta)
//               trilinear samples along the footprint's major axis at LOD log2(rho_max/eta).
// RIP:          tex is a RIP-map atlas (engine/texture/rip_map.rs): the level along u and the
//               level along v are chosen separately from the footprint's extent in each,
//               and the four nearest levels (i, j), (i+1, j), (i, j+1), (i+1, j+1) are read
//               bilinearly with texelFetch and blended: 16 texels, the RIP map's "trilinear".
// @variant HARDWARE HARDWARE=1
// @variant SHADER_ANISO SHADER_ANISO=1
// @variant RIP RIP=1

layout(set = 0, binding = 0) uniform sampler2D tex;

layout(push_constant) uniform Push {
    vec4 camera; // height above the plane, tan(fov_y / 2), aspect (w / h), pitch (radians, down)
    vec4 plane;  // texture repeats per world unit, far distance, max anisotropy (shader), camera forward
    vec4 target; // width, height, unused, unused
    vec4 sky;    // colour above the horizon (linear)
} push;

layout(location = 0) out vec4 out_color;

#ifdef RIP
// Level 0's size: the atlas is (2w - 1) x (2h - 1) for a w x h power-of-two texture.
ivec2 rip_base() {
    return (textureSize(tex, 0) + 1) / 2;
}

// Bilinear filtering of RIP level (i, j) at uv, repeating inside the level.
vec4 rip_bilinear(vec2 uv, int i, int j) {
    ivec2 base = rip_base();
    ivec2 size = max(ivec2(base.x >> i, base.y >> j), ivec2(1));
    ivec2 offset = 2 * base - 2 * size; // widths of the levels to the left, heights above
    vec2 p = uv * vec2(size) - 0.5;
    ivec2 p0 = ivec2(floor(p));
    vec2 f = p - vec2(p0);
    vec4 t00 = texelFetch(tex, offset + (p0 % size + size) % size, 0);
    vec4 t10 = texelFetch(tex, offset + ((p0 + ivec2(1, 0)) % size + size) % size, 0);
    vec4 t01 = texelFetch(tex, offset + ((p0 + ivec2(0, 1)) % size + size) % size, 0);
    vec4 t11 = texelFetch(tex, offset + ((p0 + ivec2(1, 1)) % size + size) % size, 0);
    return mix(mix(t00, t10, f.x), mix(t01, t11, f.x), f.y);
}
#endif

void main() {
    vec2 ndc = gl_FragCoord.xy / push.target.xy * 2.0 - 1.0;
    // Camera space: x right, y up, z forward; screen y points down.
    vec3 d = vec3(ndc.x * push.camera.y * push.camera.z, -ndc.y * push.camera.y, 1.0);
    float cp = cos(push.camera.w), sp = sin(push.camera.w);
    vec3 w = vec3(d.x, d.y * cp - d.z * sp, d.y * sp + d.z * cp); // pitched down
    // Compute uv everywhere (also above the horizon) so that the 2x2-quad derivatives of the
    // pixels that do show the plane are never taken across a discarded neighbour.
    // t is clamped at twice the far distance: above the horizon it would grow without bound,
    // and the huge derivatives there make an anisotropic filter walk enormous footprints.
    float t = min(push.camera.x / max(-w.y, 1e-6), 2.0 * push.plane.y);
    vec2 uv = (vec2(w.x, w.z) * t + vec2(0.0, push.plane.w)) * push.plane.x;
    bool hit = w.y < 0.0 && t * length(w) <= push.plane.y;
#ifdef HARDWARE
    vec4 c = texture(tex, uv);
#elif defined(RIP)
    vec2 ts = vec2(rip_base());
    vec2 ddx = dFdx(uv), ddy = dFdy(uv);
    // The footprint's extent along u and along v, in level-0 texels, and a level for each.
    float fu = max(abs(ddx.x), abs(ddy.x)) * ts.x;
    float fv = max(abs(ddx.y), abs(ddy.y)) * ts.y;
    vec2 top = log2(ts);
    vec2 lod = clamp(log2(max(vec2(fu, fv), vec2(1e-20))), vec2(0.0), top);
    ivec2 l0 = ivec2(floor(lod));
    ivec2 l1 = min(l0 + 1, ivec2(top));
    vec2 blend = lod - vec2(l0);
    vec4 c = mix(mix(rip_bilinear(uv, l0.x, l0.y), rip_bilinear(uv, l1.x, l0.y), blend.x),
                 mix(rip_bilinear(uv, l0.x, l1.y), rip_bilinear(uv, l1.x, l1.y), blend.x), blend.y);
#else
    vec2 ts = vec2(textureSize(tex, 0));
    vec2 ddx = dFdx(uv), ddy = dFdy(uv);
    float rx = length(ddx * ts), ry = length(ddy * ts);
    float rmax = max(rx, ry), rmin = max(min(rx, ry), 1e-20);
    float eta = min(rmax / rmin, push.plane.z);
    float n = ceil(eta);
    float lod = log2(rmax / eta);
    vec2 major = rx >= ry ? ddx : ddy;
    vec4 c = vec4(0.0);
    for (float i = 0.0; i < n; i += 1.0) {
        c += textureLod(tex, uv + major * ((i + 0.5) / n - 0.5), lod);
    }
    c /= n;
#endif
    out_color = hit ? vec4(c.rgb, 1.0) : push.sky;
}
