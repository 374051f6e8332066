//! A CPU reference sampler: Vulkan's texel-filtering equations in plain Rust, no Vulkan.
//!
//! It follows the Vulkan specification's chapter "Image Operations" step by step, for 1D, 2D
//! and 3D images, so a student can read what the texture unit does and a test can check a GPU
//! against it:
//!
//! 1. **Scale factor and LOD.** The coordinate derivatives in texels,
//!    `∂u/∂x = width·∂s/∂x` (and v, w, and ∂/∂y), give the footprint lengths
//!    `ρx = |(∂u/∂x, ∂v/∂x, ∂w/∂x)|`, `ρy` likewise; `λ_base = log2(max(ρx, ρy))`.
//!    With anisotropy, `η = min(ρmax/ρmin, maxAnisotropy)` and `λ_base = log2(ρmax/η)`.
//! 2. **Bias and clamp.** `λ' = λ_base + clamp(lodBias, −maxSamplerLodBias, +maxSamplerLodBias)`,
//!    `λ = clamp(λ', minLod, maxLod)`.
//! 3. **Magnify or minify.** `λ ≤ 0`: `magFilter`; `λ > 0`: `minFilter`.
//! 4. **Level selection.** `d' = clamp(λ, 0, levels − 1)`. `mipmapMode NEAREST`: level
//!    `d = 0` if `d' ≤ ½`, else `⌈d' + ½⌉ − 1`. `LINEAR`: levels `⌊d'⌋` and `⌊d'⌋ + 1` (clamped)
//!    blended with weight `frac(d')`.
//! 5. **Texel coordinates** in the level: `u = s·width_level`. `NEAREST`: texel `⌊u⌋`.
//!    `LINEAR`: texels `⌊u − ½⌋` and `⌊u − ½⌋ + 1` with weight `α = frac(u − ½)`.
//! 6. **Addressing** each integer texel coordinate (repeat, mirrored repeat, clamp to edge,
//!    clamp to border, mirror clamp to edge), then the weighted sum.
//!
//! **Precision.** A GPU keeps only `subTexelPrecisionBits` bits of `α` (8 on lavapipe: the
//! weights are multiples of 1/256) and `mipmapPrecisionBits` of the LOD fraction (4: steps
//! of 1/16). [`Precision`] models that rounding; [`ReferenceSampler::bounds`] instead gives,
//! the way the Khronos CTS does, the range of results that *any* coordinate and LOD inside
//! those precision bounds could produce, which is what a fair test accepts.

use ash::vk;

use crate::vulkan::sampler::SamplerDesc;

/// An image for the reference sampler: all its mip levels as `f32` RGBA texels.
#[derive(Clone, Debug)]
pub struct RefImage {
    /// 1, 2 or 3 (the number of coordinates that matter).
    pub dims: usize,
    /// Level 0 first; each `(extent, texels)` with texels x fastest, then y, then z.
    pub levels: Vec<([u32; 3], Vec<[f32; 4]>)>,
}

impl RefImage {
    /// Builds an image from 8-bit UNORM RGBA levels (as uploaded): code `c` becomes `c/255`.
    pub fn from_unorm8(dims: usize, extent: [u32; 3], levels: &[Vec<u8>]) -> Self {
        let levels = levels
            .iter()
            .enumerate()
            .map(|(l, bytes)| {
                let e = crate::texture::mip_chain::level_extent(extent[0], extent[1], extent[2], l as u32);
                (e, bytes.chunks_exact(4).map(|t| [t[0], t[1], t[2], t[3]].map(|c| f32::from(c) / 255.0)).collect())
            })
            .collect();
        RefImage { dims, levels }
    }

    fn texel(&self, level: usize, i: [i64; 3]) -> [f64; 4] {
        let (e, t) = &self.levels[level];
        let idx = (i[2] as usize * e[1] as usize + i[1] as usize) * e[0] as usize + i[0] as usize;
        t[idx].map(f64::from)
    }
}

/// How many fraction bits the reference keeps (`None`: exact, no rounding).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Precision {
    /// `subTexelPrecisionBits`: bits of the linear-filter weight `α` (lavapipe: 8).
    pub sub_texel_bits: Option<u32>,
    /// `mipmapPrecisionBits`: bits of the LOD fraction (lavapipe: 4).
    pub mipmap_bits: Option<u32>,
}

/// A deliberate change of the inputs: shift every texel coordinate by `texel` (in texels of
/// the level being read) and the LOD by `lod`. Used for the CTS-style bounds, and by tests
/// to build a deliberately wrong reference.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Perturbation {
    /// Added to u, v, w (in texels) before filtering.
    pub texel: [f64; 3],
    /// Added to λ' before the min/max LOD clamp.
    pub lod: f64,
}

/// Vulkan's sampling equations for one [`SamplerDesc`].
#[derive(Clone, Copy, Debug)]
pub struct ReferenceSampler {
    /// The sampler being modelled (the same struct the GPU sampler is made from).
    pub desc: SamplerDesc,
    /// Rounding of weights and LOD.
    pub precision: Precision,
    /// The device's `maxSamplerLodBias` (lavapipe: 16).
    pub max_lod_bias: f32,
}

/// The border colour as RGBA floats.
fn border_rgba(b: vk::BorderColor) -> [f64; 4] {
    match b {
        vk::BorderColor::FLOAT_OPAQUE_BLACK | vk::BorderColor::INT_OPAQUE_BLACK => [0.0, 0.0, 0.0, 1.0],
        vk::BorderColor::FLOAT_OPAQUE_WHITE | vk::BorderColor::INT_OPAQUE_WHITE => [1.0; 4],
        _ => [0.0; 4],
    }
}

/// The spec's `mirror(a)`: `a` for `a ≥ 0`, `−(1 + a)` otherwise.
fn mirror(a: i64) -> i64 {
    if a >= 0 {
        a
    } else {
        -(1 + a)
    }
}

/// Applies an address mode to integer texel coordinate `i` of an axis of `size` texels;
/// `None` means "outside, use the border colour".
pub fn wrap(mode: vk::SamplerAddressMode, i: i64, size: u32) -> Option<i64> {
    let n = i64::from(size);
    Some(match mode {
        vk::SamplerAddressMode::REPEAT => i.rem_euclid(n),
        vk::SamplerAddressMode::MIRRORED_REPEAT => (n - 1) - mirror(i.rem_euclid(2 * n) - n),
        vk::SamplerAddressMode::CLAMP_TO_EDGE => i.clamp(0, n - 1),
        vk::SamplerAddressMode::CLAMP_TO_BORDER => {
            if (0..n).contains(&i) {
                i
            } else {
                return None;
            }
        }
        vk::SamplerAddressMode::MIRROR_CLAMP_TO_EDGE => mirror(i).clamp(0, n - 1),
        _ => i.clamp(0, n - 1),
    })
}

fn quantise(x: f64, bits: Option<u32>) -> f64 {
    match bits {
        Some(b) => {
            let s = f64::from(1u32 << b);
            (x * s).round() / s
        }
        None => x,
    }
}

impl ReferenceSampler {
    /// An exact reference (no rounding) for `desc`, with lavapipe's `maxSamplerLodBias` of 16.
    pub fn new(desc: SamplerDesc) -> Self {
        ReferenceSampler { desc, precision: Precision::default(), max_lod_bias: 16.0 }
    }

    /// `λ_base`: log2 of the footprint's scale factor, from the derivatives of the normalised
    /// coordinates along screen x (`ddx`) and y (`ddy`). With `anisotropy`, the footprint's
    /// minor axis sets it (`log2(ρmax/η)`), and the second value is `η`, the number of samples
    /// along the major axis before rounding up.
    pub fn lod_base(&self, image: &RefImage, ddx: [f64; 3], ddy: [f64; 3]) -> (f64, f64) {
        let e = image.levels[0].0;
        let scale =
            |d: [f64; 3]| -> f64 { (0..image.dims).map(|a| (d[a] * f64::from(e[a])).powi(2)).sum::<f64>().sqrt() };
        let (rx, ry) = (scale(ddx), scale(ddy));
        let (rmax, rmin) = (rx.max(ry), rx.min(ry));
        match self.desc.anisotropy {
            Some(max) => {
                let eta = if rmin > 0.0 { (rmax / rmin).min(f64::from(max)) } else { f64::from(max) };
                ((rmax / eta).log2(), eta)
            }
            None => (rmax.log2(), 1.0),
        }
    }

    /// `λ`: the base LOD plus the sampler's bias, clamped to `[min_lod, max_lod]`.
    pub fn lod(&self, lod_base: f64, extra: f64) -> f64 {
        let bias = f64::from(self.desc.lod_bias.clamp(-self.max_lod_bias, self.max_lod_bias));
        let l = quantise(lod_base + bias, self.precision.mipmap_bits) + extra;
        l.max(f64::from(self.desc.min_lod)).min(f64::from(self.desc.max_lod))
    }

    /// Samples `image` at normalised coordinate `coord` with implicit LOD from the derivatives,
    /// as `texture()` in a fragment shader does.
    pub fn sample(&self, image: &RefImage, coord: [f64; 3], ddx: [f64; 3], ddy: [f64; 3]) -> [f64; 4] {
        self.sample_perturbed(image, coord, ddx, ddy, Perturbation::default())
    }

    /// [`ReferenceSampler::sample`] with the inputs shifted by `p`.
    pub fn sample_perturbed(
        &self,
        image: &RefImage,
        coord: [f64; 3],
        ddx: [f64; 3],
        ddy: [f64; 3],
        p: Perturbation,
    ) -> [f64; 4] {
        let (base, _) = self.lod_base(image, ddx, ddy);
        self.sample_at_lod(image, coord, self.lod(base, p.lod), p.texel)
    }

    /// Samples at an explicit, already biased and clamped LOD `lambda` (steps 3 to 6), as
    /// `textureLod()` does after its own clamp; `shift` is added to the texel coordinates.
    pub fn sample_at_lod(&self, image: &RefImage, coord: [f64; 3], lambda: f64, shift: [f64; 3]) -> [f64; 4] {
        let filter = if lambda <= 0.0 { self.desc.mag_filter } else { self.desc.min_filter };
        let q = (image.levels.len() - 1) as f64;
        let d = lambda.clamp(0.0, q);
        match self.desc.mipmap_mode {
            vk::SamplerMipmapMode::LINEAR => {
                let hi = d.floor();
                let delta = d - hi;
                let a = self.filter_level(image, hi as usize, coord, filter, shift);
                if delta == 0.0 {
                    return a;
                }
                let b = self.filter_level(image, ((hi + 1.0).min(q)) as usize, coord, filter, shift);
                std::array::from_fn(|c| (1.0 - delta) * a[c] + delta * b[c])
            }
            _ => {
                let level = if d <= 0.5 { 0.0 } else { (d + 0.5).ceil() - 1.0 };
                self.filter_level(image, level as usize, coord, filter, shift)
            }
        }
    }

    /// Nearest or linear filtering inside one level (steps 5 and 6).
    fn filter_level(
        &self,
        image: &RefImage,
        level: usize,
        coord: [f64; 3],
        filter: vk::Filter,
        shift: [f64; 3],
    ) -> [f64; 4] {
        let e = image.levels[level].0;
        let dims = image.dims;
        let border = border_rgba(self.desc.border);
        let fetch = |i: [i64; 3]| -> [f64; 4] {
            let mut w = [0i64; 3];
            for a in 0..3 {
                if a >= dims {
                    w[a] = 0;
                    continue;
                }
                match wrap(self.desc.address[a], i[a], e[a]) {
                    Some(v) => w[a] = v,
                    None => return border,
                }
            }
            image.texel(level, w)
        };
        let u: [f64; 3] = std::array::from_fn(|a| if a < dims { coord[a] * f64::from(e[a]) + shift[a] } else { 0.0 });
        if filter == vk::Filter::NEAREST {
            return fetch(u.map(|x| x.floor() as i64));
        }
        let mut i0 = [0i64; 3];
        let mut alpha = [0.0f64; 3];
        for a in 0..dims {
            let x = u[a] - 0.5;
            i0[a] = x.floor() as i64;
            alpha[a] = quantise(x - x.floor(), self.precision.sub_texel_bits);
        }
        let mut acc = [0.0f64; 4];
        for corner in 0..(1usize << dims) {
            let mut i = i0;
            let mut weight = 1.0;
            for a in 0..dims {
                let bit = (corner >> a) & 1;
                i[a] += bit as i64;
                weight *= if bit == 1 { alpha[a] } else { 1.0 - alpha[a] };
            }
            if weight == 0.0 {
                continue;
            }
            let t = fetch(i);
            for c in 0..4 {
                acc[c] += weight * t[c];
            }
        }
        acc
    }

    /// The CTS-style acceptance range: the per-channel minimum and maximum of the results for
    /// every texel-coordinate shift in `{−ε, 0, +ε}` on each axis and LOD shift in
    /// `{−δ, 0, +δ}`, with `ε = 2^−texel_bits` texels and `δ = 2^−mip_bits`. A GPU whose
    /// weights and LOD are correct to those many bits lands inside (filtering is linear in
    /// `α` and in the LOD fraction between these points, so the corners bound it).
    pub fn bounds(
        &self,
        image: &RefImage,
        coord: [f64; 3],
        ddx: [f64; 3],
        ddy: [f64; 3],
        texel_bits: u32,
        mip_bits: u32,
    ) -> ([f64; 4], [f64; 4]) {
        let delta = 1.0 / f64::from(1u32 << mip_bits);
        let mut range = Range::EMPTY;
        for lod in [-delta, 0.0, delta] {
            for texel in texel_shifts(image.dims, texel_bits) {
                range.widen(self.sample_perturbed(image, coord, ddx, ddy, Perturbation { texel, lod }));
            }
        }
        (range.lo, range.hi)
    }

    /// The **anisotropic reference** the spec's note describes: `N = ⌈η⌉` samples spaced
    /// evenly along the footprint's major axis (the longer of `ddx`, `ddy`), each filtered
    /// with this sampler's min filter and mip mode at `λ = log2(ρmax/η)`, averaged. The
    /// sampler's own `anisotropy` field is the maximum `η`.
    pub fn sample_anisotropic(&self, image: &RefImage, coord: [f64; 3], ddx: [f64; 3], ddy: [f64; 3]) -> [f64; 4] {
        let (base, eta) = self.lod_base(image, ddx, ddy);
        let lambda = self.lod(base, 0.0);
        let n = eta.ceil().max(1.0) as usize;
        let mut acc = [0.0f64; 4];
        for c in along_major_axis(image, coord, ddx, ddy, n) {
            let v = self.sample_at_lod(image, c, lambda, [0.0; 3]);
            for k in 0..4 {
                acc[k] += v[k] / n as f64;
            }
        }
        acc
    }

    /// The CTS-style acceptance range of [`ReferenceSampler::sample_anisotropic`]: for each of
    /// the `N` samples along the major axis, the range over texel shifts `{−ε, 0, +ε}` per
    /// axis and LOD shifts `{−δ, 0, +δ}` (as in [`ReferenceSampler::bounds`]), averaged.
    pub fn anisotropic_bounds(
        &self,
        image: &RefImage,
        coord: [f64; 3],
        ddx: [f64; 3],
        ddy: [f64; 3],
        texel_bits: u32,
        mip_bits: u32,
    ) -> ([f64; 4], [f64; 4]) {
        let (base, eta) = self.lod_base(image, ddx, ddy);
        let n = eta.ceil().max(1.0) as usize;
        let delta = 1.0 / f64::from(1u32 << mip_bits);
        let (mut lo, mut hi) = ([0.0f64; 4], [0.0f64; 4]);
        for c in along_major_axis(image, coord, ddx, ddy, n) {
            let mut range = Range::EMPTY;
            for dl in [-delta, 0.0, delta] {
                let lambda = self.lod(base, dl);
                for shift in texel_shifts(image.dims, texel_bits) {
                    range.widen(self.sample_at_lod(image, c, lambda, shift));
                }
            }
            for ch in 0..4 {
                lo[ch] += range.lo[ch] / n as f64;
                hi[ch] += range.hi[ch] / n as f64;
            }
        }
        (lo, hi)
    }
}

/// The texel-coordinate shifts of the acceptance range: every combination of `{−ε, 0, +ε}`
/// on each of the image's `dims` axes, `ε = 2^−texel_bits` texels (3, 9 or 27 shifts).
fn texel_shifts(dims: usize, texel_bits: u32) -> impl Iterator<Item = [f64; 3]> {
    let eps = 1.0 / f64::from(1u32 << texel_bits);
    (0..3usize.pow(dims as u32)).map(move |k| {
        let mut shift = [0.0; 3];
        let mut rest = k;
        for s in shift.iter_mut().take(dims) {
            *s = [-eps, 0.0, eps][rest % 3];
            rest /= 3;
        }
        shift
    })
}

/// The `n` sample positions of the anisotropic reference: spaced evenly along the
/// footprint's major axis (the longer of `ddx`, `ddy` measured in texels), centred on `coord`.
fn along_major_axis(
    image: &RefImage,
    coord: [f64; 3],
    ddx: [f64; 3],
    ddy: [f64; 3],
    n: usize,
) -> impl Iterator<Item = [f64; 3]> {
    let e = image.levels[0].0;
    let len = |d: [f64; 3]| (0..image.dims).map(|a| (d[a] * f64::from(e[a])).powi(2)).sum::<f64>();
    let major = if len(ddx) >= len(ddy) { ddx } else { ddy };
    (0..n).map(move |i| {
        let t = (i as f64 + 0.5) / n as f64 - 0.5;
        std::array::from_fn(|a| coord[a] + t * major[a])
    })
}

/// A per-channel range of filtered values, widened sample by sample.
struct Range {
    lo: [f64; 4],
    hi: [f64; 4],
}

impl Range {
    const EMPTY: Range = Range { lo: [f64::INFINITY; 4], hi: [f64::NEG_INFINITY; 4] };

    fn widen(&mut self, v: [f64; 4]) {
        for ((lo, hi), v) in self.lo.iter_mut().zip(&mut self.hi).zip(v) {
            *lo = lo.min(v);
            *hi = hi.max(v);
        }
    }
}

/// The **supersampled ground truth** of one pixel: the mean of `n`×`n` stratified samples of
/// level 0 (bilinear, so the texture is treated as a continuous function) at the texture
/// coordinates `uv_at(x, y)` returns for points `(x, y)` spread evenly over the pixel's square
/// `[px, px + 1) × [py, py + 1)`. Samples where `uv_at` gives `None` (off the surface) count
/// as `background`. This is what perfect filtering of the exact footprint would give.
pub fn supersample_pixel(
    image: &RefImage,
    address: [vk::SamplerAddressMode; 3],
    px: f64,
    py: f64,
    n: u32,
    uv_at: impl Fn(f64, f64) -> Option<[f64; 2]>,
    background: [f64; 4],
) -> [f64; 4] {
    let sampler = ReferenceSampler::new(SamplerDesc { address, ..SamplerDesc::LINEAR });
    let mut acc = [0.0f64; 4];
    let inv = 1.0 / f64::from(n);
    for j in 0..n {
        for i in 0..n {
            let (x, y) = (px + (f64::from(i) + 0.5) * inv, py + (f64::from(j) + 0.5) * inv);
            let v = match uv_at(x, y) {
                Some([u, v]) => sampler.sample_at_lod(image, [u, v, 0.0], 0.0, [0.0; 3]),
                None => background,
            };
            for c in 0..4 {
                acc[c] += v[c] * inv * inv;
            }
        }
    }
    acc
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eight_sub_texel_bits_round_weights_to_256ths() {
        // Two texels 0 and 1: a linear sample's value is its weight α, so the rounding shows.
        let image = RefImage { dims: 1, levels: vec![([2, 1, 1], vec![[0.0; 4], [1.0; 4]])] };
        let mut s = ReferenceSampler::new(SamplerDesc::LINEAR);
        // u·w − ½ = 0.301: texel 0 weighted 0.699, texel 1 weighted 0.301.
        let coord = [(0.5 + 0.301) / 2.0, 0.0, 0.0];
        let exact = s.sample_at_lod(&image, coord, 0.0, [0.0; 3])[0];
        s.precision.sub_texel_bits = Some(8);
        let rounded = s.sample_at_lod(&image, coord, 0.0, [0.0; 3])[0];
        assert!((exact - 0.301).abs() < 1e-9, "{exact}");
        assert_eq!(rounded * 256.0, (0.301f64 * 256.0).round());
    }

    #[test]
    fn address_modes_follow_the_spec() {
        use vk::SamplerAddressMode as A;
        let w = |m, i| wrap(m, i, 4);
        assert_eq!([-1, 0, 3, 4, 5].map(|i| w(A::REPEAT, i)), [Some(3), Some(0), Some(3), Some(0), Some(1)]);
        assert_eq!([-2, -1, 4, 5, 8].map(|i| w(A::MIRRORED_REPEAT, i)), [Some(1), Some(0), Some(3), Some(2), Some(0)]);
        assert_eq!([-1, 4].map(|i| w(A::CLAMP_TO_BORDER, i)), [None, None]);
        assert_eq!([-3, -1, 6].map(|i| w(A::MIRROR_CLAMP_TO_EDGE, i)), [Some(2), Some(0), Some(3)]);
    }
}
