//! Where bilinear filtering serves (slides Part 1, topic 10: "good when each pixel is covered
//! by 0.5 to 2 texels"), measured: a texture shown at a uniform scale of `s` texels per pixel,
//! filtered by nearest, by bilinear without mipmaps and by trilinear, each compared by FLIP
//! with the ground truth, the mean of level 0 over the pixel's exact footprint (many samples
//! per pixel, as the filtering report's plane does).
//!
//! Also the cost of each filter in texels read per pixel, and the memory traffic that means
//! at 1080p and 60 frames per second before any texture cache (the slide's "tens of GB/s").

use std::sync::Arc;

use ash::vk;

use crate::error::Result;
use crate::measure::metrics::flip_mean;
use crate::scenes::affine::AffineSampler;
use crate::texture::reference_sampler::{supersample_pixel, RefImage};
use crate::vulkan::device::Device;
use crate::vulkan::image::Image;
use crate::vulkan::sampler::{Sampler, SamplerDesc};

/// One scale and the three filters' errors there.
#[derive(Clone, Copy, Debug)]
pub struct RangeRow {
    /// Texels per pixel along each axis.
    pub texels_per_pixel: f64,
    /// Mean FLIP of nearest, level 0 only.
    pub nearest: f32,
    /// Mean FLIP of bilinear, level 0 only.
    pub bilinear: f32,
    /// Mean FLIP of trilinear (bilinear in the two nearest mip levels, blended).
    pub trilinear: f32,
}

/// The ground truth at `s` texels per pixel: every pixel the mean of `texture` (8-bit UNORM,
/// bilinear level 0, REPEAT) over its footprint, with at least 4×4 and about two samples per
/// texel the footprint spans (at most 64×64).
pub fn area_truth(
    texture: &image::RgbaImage,
    (width, height): (u32, u32),
    s: f64,
    origin: [f64; 2],
) -> image::RgbaImage {
    let (tw, th) = texture.dimensions();
    let reference = RefImage::from_unorm8(2, [tw, th, 1], &[texture.as_raw().clone()]);
    let n = (2.0 * s).ceil().clamp(4.0, 64.0) as u32;
    let (du, dv) = (s / f64::from(tw), s / f64::from(th));
    let address = [vk::SamplerAddressMode::REPEAT; 3];
    let mut out = image::RgbaImage::new(width, height);
    for (x, y, p) in out.enumerate_pixels_mut() {
        let v = supersample_pixel(
            &reference,
            address,
            f64::from(x),
            f64::from(y),
            n,
            |fx, fy| Some([origin[0] + du * fx, origin[1] + dv * fy]),
            [0.0; 4],
        );
        *p = image::Rgba(v.map(|c| (c.clamp(0.0, 1.0) * 255.0).round() as u8));
    }
    out
}

/// Measures nearest, bilinear and trilinear on `texture` (uploaded with its full chain as
/// `image`) at every scale of `scales`, on `width`×`height` images.
pub fn measure(
    device: &Arc<Device>,
    texture: &image::RgbaImage,
    image: &Arc<Image>,
    size: (u32, u32),
    scales: &[f64],
) -> Result<Vec<RangeRow>> {
    let scene = AffineSampler::new(device, image, size)?;
    let repeat = vk::SamplerAddressMode::REPEAT;
    // "No mipmaps" is max_lod 0: the sampler never leaves level 0.
    let nearest = Sampler::new(device, "nearest level 0", SamplerDesc::NEAREST.with_address(repeat))?;
    let bilinear = Sampler::new(device, "bilinear level 0", SamplerDesc::LINEAR.with_address(repeat))?;
    let trilinear = Sampler::new(device, "trilinear", SamplerDesc::LINEAR_MIPMAP_LINEAR.with_address(repeat))?;
    // A quarter texel off the grid, so no scale lands every sample exactly on texel centres.
    let origin = [0.25 / f64::from(texture.width()), 0.25 / f64::from(texture.height())];
    scales
        .iter()
        .map(|&s| {
            let truth = area_truth(texture, size, s, origin);
            let err =
                |sampler: &Arc<Sampler>| -> Result<f32> { Ok(flip_mean(&truth, &scene.render(sampler, s, origin)?)) };
            Ok(RangeRow {
                texels_per_pixel: s,
                nearest: err(&nearest)?,
                bilinear: err(&bilinear)?,
                trilinear: err(&trilinear)?,
            })
        })
        .collect()
}

/// A filter's cost in texels read per pixel, derived from what it does (one probe of a
/// trilinear filter reads 2×2 texels in each of two levels).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FilterCost {
    /// One texel.
    Nearest,
    /// 2×2 texels of one level.
    Bilinear,
    /// 2×2 texels in each of two levels.
    Trilinear,
    /// `n` trilinear probes along the footprint's major axis (the N-sample scheme; Vulkan's
    /// `maxAnisotropy` bounds `n`).
    Anisotropic(u32),
}

impl FilterCost {
    /// Texels read per pixel.
    pub fn texels(self) -> u32 {
        match self {
            FilterCost::Nearest => 1,
            FilterCost::Bilinear => 4,
            FilterCost::Trilinear => 8,
            FilterCost::Anisotropic(n) => 8 * n.max(1),
        }
    }

    /// Gigabytes per second read from a texture of `bytes_per_texel` at `width`×`height` and
    /// `hz` frames per second, one sample per pixel, with no cache: texels × bytes × pixels
    /// × frames. Texture caches and compression cut the real traffic by large factors
    /// (neighbouring pixels share most of their texels).
    pub fn uncached_gb_per_s(self, (width, height): (u32, u32), hz: u32, bytes_per_texel: u32) -> f64 {
        f64::from(self.texels()) * f64::from(bytes_per_texel) * f64::from(width) * f64::from(height) * f64::from(hz)
            / 1e9
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn costs_at_1080p() {
        assert_eq!(FilterCost::Anisotropic(16).texels(), 128);
        // 8 texels × 4 bytes × 1920·1080 pixels × 60 Hz = 3.98 GB/s for trilinear.
        let tri = FilterCost::Trilinear.uncached_gb_per_s((1920, 1080), 60, 4);
        assert!((tri - 3.981_312).abs() < 1e-6, "{tri}");
        assert!((FilterCost::Anisotropic(16).uncached_gb_per_s((1920, 1080), 60, 4) - 16.0 * tri).abs() < 1e-9);
    }
}
