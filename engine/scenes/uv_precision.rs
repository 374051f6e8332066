//! The precision of large texture coordinates (lesson 03, "Tiling" (Тайлинг)): a 16×16 noise
//! tile shown once across the target, bilinear with `REPEAT`, with an offset 2^k + 0.37 added
//! to u and v, drawn two ways:
//!
//! - **naive**: the offset goes into the float32 vertex UVs as it is. float32 has 24
//!   significant bits, so at u ≈ 2^16 its spacing is 2^−7: a 16-texel tile keeps 1/8 of a
//!   texel of resolution and the picture moves in steps;
//! - **fixed**: in f64 on the CPU, drop the integer part first
//!   ([`crate::geometry::uv_projection::reduce_offset`]); with `REPEAT` the picture is the
//!   same, and every bit that reaches the GPU is sub-texel.
//!
//! Both are measured against the exact bilinear result, computed in f64 by the CPU reference
//! sampler, and against a predicted bound. Lesson 03 shows the picture; the
//! texture-coordinate report tabulates k = 0 to 16.

use std::sync::Arc;

use ash::vk;
use glam::Mat3;

use crate::error::Result;
use crate::geometry::uv_projection::reduce_offset;
use crate::scenes::textured_quad::{quad, QuadRenderer, QuadVertex};
use crate::texture;
use crate::texture::reference_sampler::{RefImage, ReferenceSampler};
use crate::vulkan::device::Device;
use crate::vulkan::sampler::{Sampler, SamplerDesc};

/// A `size`×`size` texture of pseudo-random texels (for the precision test: every texel
/// differs from its neighbours, so any shift in u changes the bilinear result).
pub fn noise_tile(size: u32) -> image::RgbaImage {
    crate::lesson::noise_texture(size, size, 0x27D4_EB2F)
}

/// Target size of the precision scene. Not a power of two on purpose: with 256 pixels the
/// pixel centres (x + 0.5)/256 are multiples of 1/512, which float32 stores exactly up to
/// offsets of 2^14 (where its spacing reaches 1/512), hiding most of the rounding a real
/// scene suffers.
pub const PRECISION_SIZE: u32 = 250;

/// The fractional offset added to every power of two, so the fixed path is not trivially 0.
pub const FRACTION: f64 = 0.37;

/// The precision experiment: a 16×16 noise tile, bilinear, shown once across a
/// `size`×`size` target, with `offset` added to u and v.
pub struct PrecisionScene {
    renderer: QuadRenderer,
}

impl PrecisionScene {
    /// Uploads the tile and prepares the renderer.
    pub fn new(device: &Arc<Device>, size: u32) -> Result<Self> {
        let texture = texture::upload_rgba8(device, "noise tile", &noise_tile(16), vk::Format::R8G8B8A8_UNORM)?;
        let sampler = Sampler::new(device, "repeat", SamplerDesc::LINEAR.with_address(vk::SamplerAddressMode::REPEAT))?;
        Ok(PrecisionScene { renderer: QuadRenderer::new(device, &texture, &sampler, (size, size))? })
    }

    /// Naive: the offset goes into the float32 vertex UVs as it is.
    pub fn naive(&self, offset: f64) -> Result<image::RgbaImage> {
        let o = offset as f32;
        self.draw([o, o], [o + 1.0, o + 1.0])
    }

    /// Fixed: in f64, drop the integer part first (REPEAT makes the result identical), then
    /// convert what is left, a number in [0, 1), to float32 with all its bits sub-texel.
    pub fn fixed(&self, offset: f64) -> Result<image::RgbaImage> {
        let o = reduce_offset(offset);
        self.draw([o, o], [o + 1.0, o + 1.0])
    }

    fn draw(&self, uv0: [f32; 2], uv1: [f32; 2]) -> Result<image::RgbaImage> {
        let q: [QuadVertex; 4] = quad(-1.0, -1.0, 1.0, 1.0, uv0, uv1);
        Ok(self.renderer.draw(&[q], Mat3::IDENTITY)?.0)
    }
}

/// Largest per-channel difference between two images of the same size, in 8-bit levels.
pub fn max_abs_diff(a: &image::RgbaImage, b: &image::RgbaImage) -> u8 {
    a.as_raw().iter().zip(b.as_raw()).map(|(x, y)| x.abs_diff(*y)).max().unwrap_or(0)
}

/// One row of the precision table.
#[derive(Clone, Copy, Debug)]
pub struct PrecisionRow {
    /// The exponent k of the offset 2^k + FRACTION.
    pub k: u32,
    /// Largest error of the naive path against the exact result, in 8-bit levels.
    pub naive: f64,
    /// Largest error of the fixed path against the exact result, in 8-bit levels.
    pub fixed: f64,
    /// Largest difference between the fixed path and the offset-free GPU image, in levels.
    pub fixed_vs_origin: u8,
}

/// The largest error, in 8-bit levels against the exact result, that a path whose UVs have
/// magnitude about 2^k can show, for a 16-texel tile on a device with `sub_texel_bits`.
///
/// float32 spacing at 2^k is 2^(k−23) in u, 16× that in texels. The vertex UV and the
/// rasterizer's interpolation a0 + ∂a/∂x·x + ∂a/∂y·y round about four times, half a spacing
/// each: up to 2 spacings. The sampler rounds the position to 1/2^bits of a texel: half a step
/// per axis, one step for both. Neighbouring texels differ by at most 255 levels. The filtered
/// value may be rounded to 8 bits (lavapipe does) and so is the output: 0.5 + 0.5.
/// Together: 255·(2·spacing + 2^−bits) + 1. The fixed path's UVs stay below 2, so its bound
/// is that of k = 0: about 2 levels, all of it the sampler's own rounding.
pub fn predicted_bound(k: u32, sub_texel_bits: u32) -> f64 {
    let spacing_texels = 2f64.powi(k as i32 - 23) * 16.0;
    255.0 * (2.0 * spacing_texels + 2f64.powi(-(sub_texel_bits as i32))) + 1.0
}

/// Largest difference, in 8-bit levels, between `img` and the exact bilinear result at the
/// offset: Vulkan's filtering equations in f64 on the CPU (`parvo::texture::reference_sampler`, no
/// rounding), at every pixel centre, the coordinate computed in f64 too.
pub fn error_vs_exact(img: &image::RgbaImage, tile: &image::RgbaImage, offset: f64) -> f64 {
    let reference = RefImage::from_unorm8(2, [tile.width(), tile.height(), 1], &[tile.as_raw().clone()]);
    let sampler = ReferenceSampler::new(SamplerDesc::LINEAR.with_address(vk::SamplerAddressMode::REPEAT));
    let (w, h) = img.dimensions();
    let (dx, dy) = ([1.0 / f64::from(w), 0.0, 0.0], [0.0, 1.0 / f64::from(h), 0.0]);
    let mut worst = 0.0f64;
    for (x, y, p) in img.enumerate_pixels() {
        let coord = [offset + (f64::from(x) + 0.5) / f64::from(w), offset + (f64::from(y) + 0.5) / f64::from(h), 0.0];
        let exact = sampler.sample(&reference, coord, dx, dy);
        for c in 0..3 {
            worst = worst.max((f64::from(p[c]) - 255.0 * exact[c]).abs());
        }
    }
    worst
}

/// Measures both paths for offsets 2^k + FRACTION, k in `ks`, against the exact result, and
/// the fixed path against the GPU image at FRACTION itself.
pub fn precision_table(scene: &PrecisionScene, ks: &[u32]) -> Result<Vec<PrecisionRow>> {
    let tile = noise_tile(16);
    let origin = scene.naive(FRACTION)?;
    ks.iter()
        .map(|&k| {
            let offset = f64::from(1u32 << k) + FRACTION;
            let (naive, fixed) = (scene.naive(offset)?, scene.fixed(offset)?);
            Ok(PrecisionRow {
                k,
                naive: error_vs_exact(&naive, &tile, offset),
                fixed: error_vs_exact(&fixed, &tile, offset),
                fixed_vs_origin: max_abs_diff(&origin, &fixed),
            })
        })
        .collect()
}
