//! RIP maps: the slide's model of anisotropic filtering (slides Part 1, topic 10: "besides
//! the square levels keep the anisotropic ones, 256×128, 128×256, 128×64, …").
//!
//! A mip chain halves both axes together; a RIP map stores every combination of a horizontal
//! and a vertical halving, level (i, j) of size (w/2^i) × (h/2^j). A footprint that is long in
//! v and short in u (a ground plane seen at a grazing angle) then finds a level that is
//! coarse in v and still sharp in u, instead of the mip level that blurs both. The price is
//! memory: (Σ 2^−i)(Σ 2^−j) ≈ 2 × 2 = 4 times level 0, against 4/3 for a mip chain. And it
//! only helps footprints aligned with u and v: a footprint stretched along a diagonal still
//! needs a square level. Real GPUs take several samples along the footprint instead
//! (lesson 07's N-sample scheme).
//!
//! Here the levels are packed into one **atlas** texture: level (i, j) at
//! (Σ_{k<i} w/2^k, Σ_{k<j} h/2^k), so the grid of levels fills the atlas rectangle without a
//! gap and the atlas holds exactly the RIP map's texels. `shaders-glsl/plane.frag` (variant
//! `RIP`) picks the levels from the footprint's extent along u and along v and filters
//! between them; this file builds the atlas on the CPU, every level directly from level 0 by
//! the exact area filter in linear light.

use crate::error::{Error, Result};
use crate::texture::mip_chain::{area_resample, decode, level_count, linear_to_srgb, unorm_to_u8, FilterMode};

/// A 2D RIP map of an sRGB texture, packed into one atlas.
#[derive(Clone, Debug)]
pub struct RipMap {
    /// Level 0's width and height.
    pub size: (u32, u32),
    /// The atlas: every level (i, j) at [`RipMap::offset`]`(i, j)`, sRGB-encoded RGBA8.
    pub atlas: image::RgbaImage,
}

impl RipMap {
    /// Builds every level of `level0` (sRGB RGBA8, width and height powers of two, so that
    /// each halving is exact and the shader can find the offsets in closed form).
    pub fn build(level0: &image::RgbaImage) -> Result<Self> {
        let (w, h) = level0.dimensions();
        if !w.is_power_of_two() || !h.is_power_of_two() {
            return Err(Error::invalid("RIP map", format!("{w}x{h}: width and height must be powers of two")));
        }
        let base: Vec<[f64; 4]> =
            decode(level0.as_raw(), FilterMode::Srgb).into_iter().map(|t| t.map(f64::from)).collect();
        let (levels_x, levels_y) = (level_count(w, 1, 1), level_count(h, 1, 1));
        let mut atlas = image::RgbaImage::new(2 * w - 1, 2 * h - 1);
        for j in 0..levels_y {
            for i in 0..levels_x {
                let (lw, lh) = (w >> i, h >> j);
                let texels = area_resample(&base, [w, h, 1], [lw, lh, 1]);
                let (ox, oy) = Self::offset((w, h), i, j);
                for y in 0..lh {
                    for x in 0..lw {
                        let t = texels[(y * lw + x) as usize].map(|c| c as f32);
                        let px = [linear_to_srgb(t[0]), linear_to_srgb(t[1]), linear_to_srgb(t[2]), unorm_to_u8(t[3])];
                        atlas.put_pixel(ox + x, oy + y, image::Rgba(px));
                    }
                }
            }
        }
        Ok(RipMap { size: (w, h), atlas })
    }

    /// Where level (i, j) starts in the atlas: the widths of the levels to its left and the
    /// heights of those above, (2w − 2·(w >> i), 2h − 2·(h >> j)) for powers of two.
    pub fn offset((w, h): (u32, u32), i: u32, j: u32) -> (u32, u32) {
        (2 * w - 2 * (w >> i), 2 * h - 2 * (h >> j))
    }

    /// Bytes of the atlas (RGBA8): the RIP map's memory, about 4× level 0.
    pub fn bytes(&self) -> u64 {
        u64::from(self.atlas.width()) * u64::from(self.atlas.height()) * 4
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::texture::mip_chain::{rip_map_bytes, MipChain};

    #[test]
    fn atlas_holds_every_level_and_nothing_else() {
        let img = image::RgbaImage::from_fn(16, 8, |x, y| image::Rgba([(x * 16) as u8, (y * 30) as u8, 90, 255]));
        let rip = RipMap::build(&img).unwrap();
        assert_eq!(rip.atlas.dimensions(), (31, 15));
        assert_eq!(rip.bytes(), rip_map_bytes(16, 8, 4));
        // Level (0, 0) is the texture itself; level (i, i) equals mip level i.
        assert_eq!(image::imageops::crop_imm(&rip.atlas, 0, 0, 16, 8).to_image(), img);
        let chain = MipChain::build(img.as_raw(), [16, 8, 1], FilterMode::Srgb).unwrap();
        for l in 1..4 {
            let (ox, oy) = RipMap::offset((16, 8), l, l);
            let level = image::imageops::crop_imm(&rip.atlas, ox, oy, 16 >> l, 8 >> l).to_image();
            let mip = chain.level_bytes(l as usize);
            let diff = level.as_raw().iter().zip(&mip).map(|(a, b)| a.abs_diff(*b)).max().unwrap();
            assert!(diff <= 1, "level ({l}, {l}) differs from mip level {l} by {diff}");
        }
        assert!(RipMap::build(&image::RgbaImage::new(12, 8)).is_err());
    }
}
