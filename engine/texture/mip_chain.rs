//! Mip chains: level sizes, memory, an exact CPU box filter, and what the GPU blit chain needs.
//!
//! A mip chain (*multum in parvo*, "much in little") stores the texture again at half the
//! size, and again, down to 1×1. Each dimension halves and is **clamped at 1**, so a 256×64
//! texture has 9 levels (256×64, 128×32, …, 4×1, 2×1, 1×1): the level count is set by the
//! largest dimension, `floor(log2(max(w, h, d))) + 1`. The whole chain costs about one third
//! more memory than level 0 (1/4 + 1/16 + … = 1/3 for 2D).
//!
//! Two ways to fill the levels:
//! * **The GPU blit chain** (lesson 06 writes the loop out): `vkCmdBlitImage` from level
//!   `i − 1` into level `i` with a linear filter. Fast, but it takes *one bilinear sample per
//!   destination texel*: when a size is odd (255 → 127) the 2×2 footprint no longer covers
//!   the source, and some source texels get no weight at all. [`check_blit_support`] checks
//!   the format first.
//! * **The exact area filter** ([`MipChain::build`]): every destination texel is the mean of
//!   exactly the source area it covers. For even sizes that is the 2×2 box; for odd sizes
//!   each destination texel overlaps three source texels with the polyphase weights
//!   `(m − i, m, i + 1) / (2m + 1)` (Guthe and Heckbert, NVIDIA TR-01838-001). It works in
//!   **linear light** for sRGB textures (averaging sRGB codes makes a black/white checker
//!   128 instead of the correct 187/188), and it renormalises normal maps.
//!
//! The chain is kept in `f32` between levels, so each level is computed from the previous
//! one without 8-bit rounding; it is encoded to bytes only for upload.

use std::sync::Arc;

use ash::vk;

use crate::error::{Error, Result};
use crate::vulkan::buffer::{Buffer, MemoryLocation};
use crate::vulkan::device::Device;
use crate::vulkan::image::{texel_size, Image};

/// Number of levels of a full chain: `floor(log2(largest dimension)) + 1`.
pub fn level_count(width: u32, height: u32, depth: u32) -> u32 {
    32 - width.max(height).max(depth).max(1).leading_zeros()
}

/// Size of level `level` of a `width`×`height`×`depth` texture: halve, clamp at 1.
pub fn level_extent(width: u32, height: u32, depth: u32, level: u32) -> [u32; 3] {
    [(width >> level).max(1), (height >> level).max(1), (depth >> level).max(1)]
}

/// Sizes of every level of a full chain, level 0 first.
pub fn level_extents(width: u32, height: u32, depth: u32) -> Vec<[u32; 3]> {
    (0..level_count(width, height, depth)).map(|l| level_extent(width, height, depth, l)).collect()
}

/// Memory of a texture without and with its mip chain (and, for comparison, as a RIP map).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MipMemory {
    /// Bytes of level 0 alone.
    pub base_bytes: u64,
    /// Bytes of the full mip chain, level 0 included.
    pub chain_bytes: u64,
}

impl MipMemory {
    /// The full chain relative to level 0 alone (4/3 ≈ 1.33 for large 2D textures, 8/7 for 3D).
    pub fn ratio(&self) -> f64 {
        self.chain_bytes as f64 / self.base_bytes as f64
    }
}

/// Memory of a `width`×`height`×`depth` texture of `texel_bytes`-byte texels, with and
/// without its chain. These are the texel bytes; a driver may add alignment padding (compare
/// [`Image::memory_bytes`]).
pub fn memory(width: u32, height: u32, depth: u32, texel_bytes: u32) -> MipMemory {
    let bytes = |e: [u32; 3]| u64::from(e[0]) * u64::from(e[1]) * u64::from(e[2]) * u64::from(texel_bytes);
    let extents = level_extents(width, height, depth);
    MipMemory { base_bytes: bytes(extents[0]), chain_bytes: extents.iter().map(|&e| bytes(e)).sum() }
}

/// Bytes of a 2D **RIP map** (the slide's model of anisotropic filtering): every combination
/// of a horizontal and a vertical halving, `w/2^i × h/2^j` for all `i`, `j` (256×256,
/// 256×128, 128×256, 128×128, …). It is `(Σ 2^-i)(Σ 2^-j) ≈ 2 × 2 = 4` times level 0, against
/// 4/3 for mipmaps. Real GPUs take several samples along the footprint instead.
pub fn rip_map_bytes(width: u32, height: u32, texel_bytes: u32) -> u64 {
    let widths: Vec<u64> = (0..level_count(width, 1, 1)).map(|i| u64::from((width >> i).max(1))).collect();
    let heights: Vec<u64> = (0..level_count(height, 1, 1)).map(|j| u64::from((height >> j).max(1))).collect();
    widths.iter().map(|w| heights.iter().map(|h| w * h).sum::<u64>()).sum::<u64>() * u64::from(texel_bytes)
}

/// What the texel values mean, which decides how they may be averaged.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FilterMode {
    /// Linear data (`*_UNORM` colours, masks, heights): average the codes directly.
    Unorm,
    /// sRGB colour (`*_SRGB`): decode to linear light, average, encode again. Alpha is linear.
    Srgb,
    /// A tangent-space normal map in `*_UNORM`: decode `n = 2c − 1` and renormalise each
    /// texel (so 8-bit rounding alone never shortens an average), average, renormalise,
    /// encode `c = (n + 1) / 2`. The length of the average before renormalising (< 1 where
    /// the normals disagree) is Toksvig's roughness measure: the encoded levels carry it in
    /// alpha (255 = all normals alike), whatever alpha the source had.
    NormalMap,
}

/// One level of a [`MipChain`]: `f32` RGBA texels, x fastest, then y, then z.
#[derive(Clone, Debug, PartialEq)]
pub struct MipLevel {
    /// Width, height and depth in texels.
    pub extent: [u32; 3],
    /// Texel values in linear light (sRGB decoded; normal maps as averaged unit vectors, not
    /// renormalised, `w` 1).
    pub texels: Vec<[f32; 4]>,
}

impl MipLevel {
    /// Number of texels.
    pub fn len(&self) -> usize {
        self.texels.len()
    }

    /// Whether the level holds no texels (never true for a level made by parvo).
    pub fn is_empty(&self) -> bool {
        self.texels.is_empty()
    }

    /// The texel at (x, y, z).
    pub fn texel(&self, x: u32, y: u32, z: u32) -> [f32; 4] {
        let [w, h, _] = self.extent;
        self.texels[((z * h + y) * w + x) as usize]
    }
}

/// A full mip chain made on the CPU with the exact area filter.
#[derive(Clone, Debug, PartialEq)]
pub struct MipChain {
    /// How the texels were averaged (and how [`MipChain::to_bytes`] encodes them).
    pub mode: FilterMode,
    /// Level 0 first, down to 1×1×1.
    pub levels: Vec<MipLevel>,
}

/// sRGB transfer function, decode: code 0..=255 to linear light 0..=1 (IEC 61966-2-1).
pub fn srgb_to_linear(code: u8) -> f32 {
    let c = f64::from(code) / 255.0;
    (if c <= 0.04045 { c / 12.92 } else { ((c + 0.055) / 1.055).powf(2.4) }) as f32
}

/// sRGB transfer function, encode: linear light to the nearest code (clamped to 0..=255).
pub fn linear_to_srgb(linear: f32) -> u8 {
    let l = f64::from(linear).clamp(0.0, 1.0);
    let c = if l <= 0.0031308 { l * 12.92 } else { 1.055 * l.powf(1.0 / 2.4) - 0.055 };
    (c * 255.0).round() as u8
}

/// A linear value 0..=1 to the nearest 8-bit UNORM code.
pub fn unorm_to_u8(v: f32) -> u8 {
    (v.clamp(0.0, 1.0) * 255.0).round() as u8
}

/// Shrinks `img` by a whole `factor` in both directions, each output pixel the mean of its
/// `factor`×`factor` block in linear light (sRGB decoded, averaged, encoded; alpha averaged
/// as is): the area filter for supersampled references, which are rendered `factor` times
/// larger and so hold `factor²` samples per pixel. The size must be a multiple of `factor`.
pub fn box_downsample_srgb(img: &image::RgbaImage, factor: u32) -> Result<image::RgbaImage> {
    let (w, h) = img.dimensions();
    if factor == 0 || w % factor != 0 || h % factor != 0 {
        return Err(Error::invalid("supersampled image", format!("{w}x{h} is not a multiple of {factor}")));
    }
    let table = srgb_table();
    let n = f64::from(factor * factor);
    Ok(image::RgbaImage::from_fn(w / factor, h / factor, |x, y| {
        let mut acc = [0.0f64; 4];
        for dy in 0..factor {
            for dx in 0..factor {
                let p = img.get_pixel(x * factor + dx, y * factor + dy);
                for c in 0..3 {
                    acc[c] += f64::from(table[usize::from(p[c])]);
                }
                acc[3] += f64::from(p[3]) / 255.0;
            }
        }
        let [r, g, b, a] = acc.map(|v| (v / n) as f32);
        image::Rgba([linear_to_srgb(r), linear_to_srgb(g), linear_to_srgb(b), unorm_to_u8(a)])
    }))
}

/// Exact area weights for resampling one axis of `src` texels down to `dst` texels.
///
/// Destination texel `i` covers the source interval `[i·src/dst, (i+1)·src/dst)`; each
/// source texel `j` gets the length of its overlap with that interval divided by the
/// interval's length, so the weights of each destination texel sum to 1 and every source
/// texel's total contribution is proportional to its size (no texel is lost or counted
/// twice). For `src = 2·dst` this is the 2×2 box (½, ½); for `src = 2m + 1`, `dst = m`
/// it gives the polyphase weights `(m − i, m, i + 1) / (2m + 1)`.
pub fn area_weights(src: u32, dst: u32) -> Vec<Vec<(u32, f64)>> {
    let scale = f64::from(src) / f64::from(dst);
    (0..dst)
        .map(|i| {
            let (lo, hi) = (f64::from(i) * scale, f64::from(i + 1) * scale);
            let first = lo.floor() as u32;
            let last = (hi.ceil() as u32).min(src);
            (first..last)
                .filter_map(|j| {
                    let overlap = hi.min(f64::from(j + 1)) - lo.max(f64::from(j));
                    (overlap > 0.0).then_some((j, overlap / scale))
                })
                .collect()
        })
        .collect()
}

/// Resamples `texels` (`extent`, x fastest) to `dst` with the separable area filter, in f64.
pub(crate) fn area_resample(texels: &[[f64; 4]], extent: [u32; 3], dst: [u32; 3]) -> Vec<[f64; 4]> {
    let mut cur = texels.to_vec();
    let mut size = extent;
    for axis in 0..3 {
        if size[axis] == dst[axis] {
            continue;
        }
        let weights = area_weights(size[axis], dst[axis]);
        let mut next_size = size;
        next_size[axis] = dst[axis];
        let [nw, nh, nd] = next_size;
        let mut next = vec![[0.0f64; 4]; (nw * nh * nd) as usize];
        for z in 0..nd {
            for y in 0..nh {
                for x in 0..nw {
                    let out_index = ((z * nh + y) * nw + x) as usize;
                    let i = [x, y, z][axis];
                    let mut acc = [0.0f64; 4];
                    for &(j, w) in &weights[i as usize] {
                        let mut src = [x, y, z];
                        src[axis] = j;
                        let t = cur[((src[2] * size[1] + src[1]) * size[0] + src[0]) as usize];
                        for c in 0..4 {
                            acc[c] += w * t[c];
                        }
                    }
                    next[out_index] = acc;
                }
            }
        }
        cur = next;
        size = next_size;
    }
    cur
}

/// The 2:1 case of [`area_resample`] for a 2D level whose width and height both halve
/// exactly (every level of a power-of-two texture but the last few): each destination texel
/// is the 2×2 box. It is the same arithmetic, in the same order, as the separable path
/// (x pass `0.5·a + 0.5·b`, then y pass), so the result is bit-identical, but it reads the
/// `f32` texels directly instead of copying whole levels to `f64` first: about 10× faster
/// and no level-sized temporaries (a 4096×2048 colour map would need 256 MB per copy).
fn halve_2d(texels: &[[f32; 4]], extent: [u32; 3]) -> Option<Vec<[f32; 4]>> {
    let [w, h, d] = extent;
    if d != 1 || w % 2 != 0 || h % 2 != 0 {
        return None;
    }
    let (w, h) = (w as usize, h as usize);
    let mut out = Vec::with_capacity(w / 2 * (h / 2));
    for y in 0..h / 2 {
        out.extend(halve_rows(&texels[2 * y * w..][..w], &texels[(2 * y + 1) * w..][..w]));
    }
    Some(out)
}

/// One row of the 2×2 box: destination texel x is the mean of texels 2x and 2x + 1 of the
/// two source rows `row0` (above) and `row1`, in the separable path's order (see
/// [`halve_2d`], which calls this for every row pair; [`crate::texture::mip_stream`] calls it
/// as rows arrive). The rows have the same even length.
pub(crate) fn halve_rows(row0: &[[f32; 4]], row1: &[[f32; 4]]) -> Vec<[f32; 4]> {
    row0.chunks_exact(2)
        .zip(row1.chunks_exact(2))
        .map(|(ab, ce)| {
            let (a, b, c, e) = (ab[0], ab[1], ce[0], ce[1]);
            std::array::from_fn(|k| {
                let top = 0.0 + 0.5 * f64::from(a[k]) + 0.5 * f64::from(b[k]);
                let bottom = 0.0 + 0.5 * f64::from(c[k]) + 0.5 * f64::from(e[k]);
                (0.0 + 0.5 * top + 0.5 * bottom) as f32
            })
        })
        .collect()
}

/// sRGB decoding through a table of the 256 possible codes: the same values as calling
/// `srgb_to_linear` per texel, without a `powf` for each of millions of channels (made once,
/// as row-by-row decoding calls [`decode`] thousands of times).
fn srgb_table() -> &'static [f32; 256] {
    static TABLE: std::sync::OnceLock<[f32; 256]> = std::sync::OnceLock::new();
    TABLE.get_or_init(|| std::array::from_fn(|c| srgb_to_linear(c as u8)))
}

/// Decodes 8-bit RGBA texels to linear values according to `mode`.
pub(crate) fn decode(bytes: &[u8], mode: FilterMode) -> Vec<[f32; 4]> {
    let srgb = srgb_table();
    bytes
        .chunks_exact(4)
        .map(|t| match mode {
            FilterMode::Unorm => [t[0], t[1], t[2], t[3]].map(|c| f32::from(c) / 255.0),
            FilterMode::Srgb => {
                [srgb[usize::from(t[0])], srgb[usize::from(t[1])], srgb[usize::from(t[2])], f32::from(t[3]) / 255.0]
            }
            FilterMode::NormalMap => {
                let n = |c: u8| f32::from(c) / 255.0 * 2.0 - 1.0;
                let (x, y, z) = (n(t[0]), n(t[1]), n(t[2]));
                // A code triple is a unit vector only to 8-bit precision (|n| within about
                // 0.007 of 1); renormalised, a patch of equal normals averages to length 1.
                let len = (x * x + y * y + z * z).sqrt();
                if len > 0.0 {
                    [x / len, y / len, z / len, 1.0]
                } else {
                    [0.0, 0.0, 1.0, 1.0]
                }
            }
        })
        .collect()
}

impl MipChain {
    /// Builds the full chain from level 0 given as tightly packed 8-bit RGBA texels
    /// (`extent` = width, height, depth), each level from the previous one with the exact
    /// area filter, in linear light for [`FilterMode::Srgb`].
    pub fn build(rgba8: &[u8], extent: [u32; 3], mode: FilterMode) -> Result<Self> {
        let [w, h, d] = extent;
        let count = u64::from(w) * u64::from(h) * u64::from(d);
        if count == 0 || rgba8.len() as u64 != count * 4 {
            return Err(Error::invalid(
                "mip chain level 0",
                format!("{} bytes for {w}x{h}x{d} RGBA8 texels (expected {})", rgba8.len(), count * 4),
            ));
        }
        Ok(Self::from_level0(MipLevel { extent, texels: decode(rgba8, mode) }, mode))
    }

    /// Builds the chain from an already decoded level 0 (linear values; normal vectors for
    /// [`FilterMode::NormalMap`]).
    pub fn from_level0(level0: MipLevel, mode: FilterMode) -> Self {
        let [w, h, d] = level0.extent;
        let mut levels = vec![level0];
        for l in 1..level_count(w, h, d) {
            let prev = &levels[levels.len() - 1];
            let dst = level_extent(w, h, d, l);
            let texels = halve_2d(&prev.texels, prev.extent).unwrap_or_else(|| {
                let wide: Vec<[f64; 4]> = prev.texels.iter().map(|t| t.map(f64::from)).collect();
                area_resample(&wide, prev.extent, dst).into_iter().map(|t| t.map(|c| c as f32)).collect()
            });
            levels.push(MipLevel { extent: dst, texels });
        }
        MipChain { mode, levels }
    }

    /// Level `level` encoded as 8-bit RGBA bytes, ready for [`crate::texture::upload`]: sRGB
    /// encoded for [`FilterMode::Srgb`], renormalised and mapped to `(n + 1) / 2` for
    /// [`FilterMode::NormalMap`] (see [`encode_texel`]).
    pub fn level_bytes(&self, level: usize) -> Vec<u8> {
        self.levels[level].texels.iter().flat_map(|t| encode_texel(self.mode, t)).collect()
    }

    /// Every level encoded as bytes (see [`MipChain::level_bytes`]), level 0 first.
    pub fn to_bytes(&self) -> Vec<Vec<u8>> {
        (0..self.levels.len()).map(|l| self.level_bytes(l)).collect()
    }

    /// For a normal map: the length of each averaged normal of `level` before renormalising
    /// (1 where the normals agreed, smaller where they spread: Toksvig's roughness measure).
    pub fn normal_lengths(&self, level: usize) -> Vec<f32> {
        self.levels[level].texels.iter().map(|t| (t[0] * t[0] + t[1] * t[1] + t[2] * t[2]).sqrt()).collect()
    }
}

/// One texel of a [`MipChain`] level as 8-bit RGBA: sRGB encoded for [`FilterMode::Srgb`],
/// renormalised and mapped to `(n + 1) / 2` for [`FilterMode::NormalMap`] (with the length of
/// the mean normal in alpha), the nearest code otherwise.
pub fn encode_texel(mode: FilterMode, t: &[f32; 4]) -> [u8; 4] {
    match mode {
        FilterMode::Unorm => t.map(unorm_to_u8),
        FilterMode::Srgb => [linear_to_srgb(t[0]), linear_to_srgb(t[1]), linear_to_srgb(t[2]), unorm_to_u8(t[3])],
        FilterMode::NormalMap => {
            let len = (t[0] * t[0] + t[1] * t[1] + t[2] * t[2]).sqrt().max(1e-12);
            let c = |v: f32| unorm_to_u8((v / len + 1.0) * 0.5);
            // Alpha: the length of the mean normal, Toksvig's measure (1 = no spread).
            [c(t[0]), c(t[1]), c(t[2]), unorm_to_u8(len)]
        }
    }
}

/// The f64 **reference** for level `level`: the mean of level 0 over exactly the area each
/// texel of that level covers, computed directly from level 0 in one step (not level by
/// level). Values are linear (decoded as `mode` says). Used to measure every generator.
pub fn area_reference(rgba8: &[u8], extent: [u32; 3], mode: FilterMode, level: u32) -> Vec<[f64; 4]> {
    let base: Vec<[f64; 4]> = decode(rgba8, mode).into_iter().map(|t| t.map(f64::from)).collect();
    area_resample(&base, extent, level_extent(extent[0], extent[1], extent[2], level))
}

/// Fails with a clear error unless `format` can be the source and destination of a
/// linearly filtered `vkCmdBlitImage`, which the GPU blit chain needs.
pub fn check_blit_support(device: &Device, format: vk::Format) -> Result<()> {
    let needed = vk::FormatFeatureFlags::BLIT_SRC
        | vk::FormatFeatureFlags::BLIT_DST
        | vk::FormatFeatureFlags::SAMPLED_IMAGE_FILTER_LINEAR;
    let have = device.format_properties(format).optimal_tiling_features;
    if have.contains(needed) {
        Ok(())
    } else {
        Err(Error::Unsupported {
            what: format!("linear blits from and to {format:?} (has {have:?})"),
            device: device.name(),
            fix: "generate the chain on the CPU with MipChain::build and upload every level".into(),
        })
    }
}

/// Who uses an image in `layout`, for the barriers around a readback: the stages, the access
/// that may have written it there, and the access that reads it there.
fn layout_users(layout: vk::ImageLayout) -> Result<(vk::PipelineStageFlags2, vk::AccessFlags2, vk::AccessFlags2)> {
    match layout {
        // Shaders sample it; nothing writes an image in a read-only layout, so there is nothing
        // to make available, only reads to wait for.
        vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL => Ok((
            vk::PipelineStageFlags2::VERTEX_SHADER
                | vk::PipelineStageFlags2::FRAGMENT_SHADER
                | vk::PipelineStageFlags2::COMPUTE_SHADER,
            vk::AccessFlags2::NONE,
            vk::AccessFlags2::SHADER_SAMPLED_READ,
        )),
        // Copies and blits write it (an upload that left levels to be filled on the GPU).
        vk::ImageLayout::TRANSFER_DST_OPTIMAL => Ok((
            vk::PipelineStageFlags2::COPY | vk::PipelineStageFlags2::BLIT,
            vk::AccessFlags2::TRANSFER_WRITE,
            vk::AccessFlags2::NONE,
        )),
        other => Err(Error::invalid(
            "mip readback",
            format!("images in {other:?}; fix: read from SHADER_READ_ONLY_OPTIMAL or TRANSFER_DST_OPTIMAL"),
        )),
    }
}

/// Copies mip level `level` of `image` (layer 0) back to the CPU as tightly packed texels.
///
/// The image must be in `layout`, `SHADER_READ_ONLY_OPTIMAL` (a finished texture) or
/// `TRANSFER_DST_OPTIMAL`; it is moved to `TRANSFER_SRC_OPTIMAL` for the copy and back to
/// `layout` afterwards.
pub fn read_level(device: &Arc<Device>, image: &Image, level: u32, layout: vk::ImageLayout) -> Result<Vec<u8>> {
    let (users, written_by, read_by) = layout_users(layout)?;
    let texel = texel_size(image.desc.format)
        .ok_or_else(|| Error::invalid("mip readback", format!("{:?} has no known texel size", image.desc.format)))?;
    if level >= image.desc.mip_levels {
        return Err(Error::invalid(
            "mip readback",
            format!("level {level} of image {} with {} levels", image.desc.name, image.desc.mip_levels),
        ));
    }
    let e = image.level_extent(level);
    let bytes = u64::from(e.width) * u64::from(e.height) * u64::from(e.depth) * u64::from(texel);
    let staging = Buffer::new(
        device,
        &format!("{} level {level} readback", image.desc.name),
        bytes,
        vk::BufferUsageFlags::TRANSFER_DST,
        MemoryLocation::GpuToCpu,
    )?;
    let range = image.level_range(level);
    device.submit_once(&format!("read level {level} of {}", image.desc.name), |cmd| {
        // Whatever used the level last in `layout` (a shader's sampling, a copy's or blit's
        // writes) must finish, and its writes be made available, before the copy reads it.
        image.barrier(
            cmd,
            range,
            (layout, vk::ImageLayout::TRANSFER_SRC_OPTIMAL),
            (users, written_by),
            (vk::PipelineStageFlags2::COPY, vk::AccessFlags2::TRANSFER_READ),
        );
        let region = vk::BufferImageCopy::default()
            .image_subresource(vk::ImageSubresourceLayers {
                aspect_mask: vk::ImageAspectFlags::COLOR,
                mip_level: level,
                base_array_layer: 0,
                layer_count: 1,
            })
            .image_extent(e);
        // SAFETY: the level is in TRANSFER_SRC_OPTIMAL and the buffer holds exactly its texels.
        unsafe {
            device.raw.cmd_copy_image_to_buffer(
                cmd,
                image.raw,
                vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
                staging.raw,
                &[region],
            )
        };
        // The copy's writes must be made visible to the host before we read the buffer: a
        // fence wait alone covers device accesses only.
        crate::vulkan::commands::memory_barrier(
            device,
            cmd,
            (vk::PipelineStageFlags2::COPY, vk::AccessFlags2::TRANSFER_WRITE),
            (vk::PipelineStageFlags2::HOST, vk::AccessFlags2::HOST_READ),
        );
        // Back to the caller's layout, after the copy's read; the next users of that layout
        // (shaders sampling it, or copies and blits writing it) wait for the transition.
        image.barrier(
            cmd,
            range,
            (vk::ImageLayout::TRANSFER_SRC_OPTIMAL, layout),
            (vk::PipelineStageFlags2::COPY, vk::AccessFlags2::NONE),
            (users, read_by | written_by),
        );
        Ok(())
    })?;
    Ok(staging.read()?.to_vec())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slide_chain_has_nine_levels() {
        let sizes: Vec<[u32; 2]> = level_extents(256, 64, 1).iter().map(|e| [e[0], e[1]]).collect();
        assert_eq!(sizes, [[256, 64], [128, 32], [64, 16], [32, 8], [16, 4], [8, 2], [4, 1], [2, 1], [1, 1]]);
    }

    #[test]
    fn the_2x2_fast_path_equals_the_general_area_filter_bit_for_bit() {
        // Awkward values (not multiples of 1/255) so any change of rounding order shows.
        let (w, h) = (16u32, 6u32);
        let texels: Vec<[f32; 4]> =
            (0..w * h).map(|i| std::array::from_fn(|k| ((i * 7 + k as u32 * 13) % 97) as f32 / 97.3 + 1e-3)).collect();
        let fast = halve_2d(&texels, [w, h, 1]).unwrap_or_default();
        let wide: Vec<[f64; 4]> = texels.iter().map(|t| t.map(f64::from)).collect();
        let general: Vec<[f32; 4]> =
            area_resample(&wide, [w, h, 1], [w / 2, h / 2, 1]).into_iter().map(|t| t.map(|c| c as f32)).collect();
        assert_eq!(fast.len(), 24);
        let bits = |v: &[[f32; 4]]| v.iter().flatten().map(|c| c.to_bits()).collect::<Vec<u32>>();
        assert_eq!(bits(&fast), bits(&general));
        // Odd sizes and 3D levels take the general path.
        assert!(halve_2d(&texels[..15 * 6], [15, 6, 1]).is_none());
        assert!(halve_2d(&texels, [4, 4, 6]).is_none());
    }

    #[test]
    fn srgb_table_matches_the_transfer_function() {
        let bytes: Vec<u8> = (0..=255u8).flat_map(|c| [c, c, c, 255]).collect();
        for (c, t) in decode(&bytes, FilterMode::Srgb).iter().enumerate() {
            assert_eq!(t[0].to_bits(), srgb_to_linear(c as u8).to_bits(), "code {c}");
        }
    }

    #[test]
    fn odd_weights_are_polyphase() {
        // 7 -> 3: m = 3, weights (m - i, m, i + 1) / 7.
        let w = area_weights(7, 3);
        let expect = [[3.0, 3.0, 1.0], [2.0, 3.0, 2.0], [1.0, 3.0, 3.0]];
        for (i, row) in w.iter().enumerate() {
            assert_eq!(row.len(), 3);
            for (k, &(j, wt)) in row.iter().enumerate() {
                assert_eq!(j, 2 * i as u32 + k as u32);
                assert!((wt - expect[i][k] / 7.0).abs() < 1e-12, "{i} {k} {wt}");
            }
        }
    }
}
