// What a normal map's mip levels keep of the relief, and how the lighting uses it
// (`--normal-mips`, Rust side engine/shading/normal_mips.rs).
//
// A mip texel (and a trilinear sample) stands for the average over a footprint of many
// level-0 texels. Averaging unit normals gives a shorter vector whose direction is the mean
// slope; its length says how much the normals inside disagree. Three ways to light it:
//
//  MIPS_RENORMALIZE (default before issue 13): normalize the average and light it like a
//    single normal. Whatever spread there was is lost: distant relief shades like the flat
//    mean slope and highlights stay as sharp as on a mirror (specular aliasing).
//  MIPS_TOKSVIG: the alpha channel holds the length |Na| of the averaged unit normals (1 at
//    level 0). Toksvig (NVIDIA, "Mipmapping Normal Maps", 2004) turns it into a wider, dimmer
//    Blinn-Phong lobe: ft = |Na| / (|Na| + s·(1 − |Na|)), exponent ft·s, scaled by
//    (1 + ft·s) / (1 + s). The diffuse term is the mean of max(0, n·l) over the spread.
//  MIPS_LEAN: LEAN mapping (Olano and Baker, "LEAN Mapping", I3D 2010). Two more textures
//    hold the first and second moments of the normals' slopes, B = E[b] and
//    M = E[b bᵀ] with b = (n.x/n.z, n.y/n.z); both average exactly under any filter, so
//    the covariance Σ = M − B Bᵀ of the slopes in the footprint survives every mip level and
//    the lobe widens anisotropically, along the direction the relief varies in.
//
// The including shader defines textureNormalMap (and, for LEAN, leanMoments and leanCross),
// vUv and vLocalNormal, and mappedLocalNormal() / tangentFrame().

#ifndef NORMAL_MIPS_GLSL
#define NORMAL_MIPS_GLSL

// The relief under one pixel: the shading normal in local space and the spread around it,
// spread2 = E|n − (n·n̄)n̄|², the mean squared tangential part of the normals (0 = all equal).
struct ReliefSample {
    vec3 n;
    float spread2;
#ifdef MIPS_TOKSVIG
    float len; // |Na|, Toksvig's measure
#endif
#ifdef MIPS_LEAN
    mat3 tbn;   // tangent frame (local space), to take the half vector into slope space
    vec2 mean;  // B, the mean slope
    mat2 cov;   // Σ, the slopes' covariance in the footprint
#endif
};

ReliefSample sampleRelief()
{
    ReliefSample r;
#if defined(MIPS_LEAN)
    vec4 m = texture(leanMoments, vUv);
    float mxy = texture(leanCross, vUv).r;
    r.tbn = tangentFrame();
    r.mean = m.xy;
    // Σ = M − B·Bᵀ; filtering can make it slightly indefinite where it is ~0, hence the clamps.
    float sxx = max(m.z - m.x * m.x, 0.0);
    float syy = max(m.w - m.y * m.y, 0.0);
    float sxy = mxy - m.x * m.y;
    r.cov = mat2(sxx, sxy, sxy, syy);
    // The normal of the mean slope: n ∝ (b.x, b.y, 1) in the tangent frame.
    r.n = normalize(r.tbn * vec3(r.mean, 1.0));
    // A slope change δb tilts the normal by about |δb| / (1 + |B|²): the tangential spread.
    float k = 1.0 + dot(r.mean, r.mean);
    r.spread2 = min((sxx + syy) / (k * k), 1.0);
#else
    r.n = mappedLocalNormal();
#if defined(MIPS_TOKSVIG)
    r.len = clamp(texture(textureNormalMap, vUv).a, 1e-3, 1.0);
    // |Na|² = |E n|² ≈ 1 − E|tangential part|² for unit normals.
    r.spread2 = 1.0 - r.len * r.len;
#else
    r.spread2 = 0.0;
#endif
#endif
    return r;
}

// The mean of max(0, n·l) over normals spread around n̄ (nl = n̄·l): n·l has mean |Na|·nl and,
// for a spread that is the same in every tangential direction, variance
// spread2/2 · (1 − nl²) (only the part of l along the tangent plane sees the spread). Taking
// n·l as Gaussian, E[max(0, X)] = μ·Φ(μ/σ) + σ·φ(μ/σ): a Lambert term that is darker on lit
// relief (some normals turn away) and lighter just past its terminator. Without spread it is
// max(0, nl) exactly.
float reliefDiffuse(ReliefSample r, float nl)
{
#if defined(MIPS_RENORMALIZE)
    return max(nl, 0.0);
#else
    float mu = sqrt(max(1.0 - r.spread2, 0.0)) * nl;
    float sigma = sqrt(max(0.5 * r.spread2 * (1.0 - nl * nl), 0.0));
    if (sigma < 1e-4) {
        return max(mu, 0.0);
    }
    // Clamped so tanh's exponentials stay finite; beyond ±8σ Φ is 0 or 1 to float precision.
    float x = clamp(mu / sigma, -8.0, 8.0);
    // Φ(x) ≈ ½(1 + tanh(√(2/π)(x + 0.044715x³))) (within 2e-4), φ(x) = e^(−x²/2)/√(2π).
    float Phi = 0.5 * (1.0 + tanh(0.7978845608 * (x + 0.044715 * x * x * x)));
    float phi = 0.3989422804 * exp(-0.5 * x * x);
    return mu * Phi + sigma * phi;
#endif
}

// The specular lobe for the world-space normal n and half vector H, shininess s (its peak is
// 1 for a single flat normal, as the plain Blinn-Phong pow(n·h, s)).
float reliefSpecular(ReliefSample r, vec3 n, vec3 H, float s)
{
#if defined(MIPS_LEAN)
    // The half vector in the tangent frame, as a slope: the normal that reflects the sun into
    // the eye. The lobe is a Gaussian in slope space around B with covariance Σ + (1/s)·I;
    // 1/s is Blinn-Phong's own width (pow(cos θ, s) ≈ exp(−s·θ²/2)). Its peak falls as the
    // covariance grows (the same light spread over more directions).
    vec3 h = transpose(mat3(g.normalMatrix) * r.tbn) * H;
    if (h.z <= 0.0) {
        return 0.0;
    }
    vec2 d = h.xy / h.z - r.mean;
    mat2 sigma = r.cov + mat2(1.0 / s);
    float det = determinant(sigma);
    float e = dot(d, inverse(sigma) * d);
    return exp(-0.5 * e) / (s * sqrt(det));
#elif defined(MIPS_TOKSVIG)
    float ft = r.len / (r.len + s * (1.0 - r.len));
    float st = ft * s;
    return (1.0 + st) / (1.0 + s) * pow(max(dot(n, H), 0.0), st);
#else
    return pow(max(dot(n, H), 0.0), s);
#endif
}

#endif
