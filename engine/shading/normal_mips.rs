//! Normal-map mip levels that keep the relief (`--normal-mips`; shader side
//! `shaders-glsl/include/normal_mips.glsl`).
//!
//! A mip level of a normal map stands for the average over a footprint of many level-0
//! texels. The average of unit normals is shorter than 1 where they disagree, and its length
//! is all a plain chain keeps of the relief inside the footprint. [`NormalMips`] is what the
//! shader does with it:
//!
//! | scheme | texture | shader |
//! | --- | --- | --- |
//! | [`NormalMips::Renormalize`] | RGB: the averaged normal, renormalised | lit like one normal: distant relief shades as its mean slope, highlights as sharp as on a mirror |
//! | [`NormalMips::Toksvig`] | the same RGB; alpha: the length of the average (Toksvig) | a wider, dimmer Blinn-Phong lobe, and the mean of the diffuse term over the spread |
//! | [`NormalMips::Lean`] | two more textures: the mean slope B = E(b) and the second moments M = E(b·bᵀ) (LEAN) | a Gaussian lobe in slope space with the footprint's covariance Σ = M − B·Bᵀ: wider across ridges than along them |
//!
//! Renormalised and Toksvig read the same RGBA8 texture ([`FilterMode::NormalMap`] stores the
//! length in alpha), so Toksvig costs no memory and a few instructions. LEAN's moments are
//! linear in the data, so any filter, trilinear included, averages them exactly; they need 16
//! bits (their difference Σ is small next to M), here `R16G16B16A16_SFLOAT` for
//! (B.x, B.y, M.xx, M.yy) and `R16_SFLOAT` for M.xy: 10 bytes a texel more than the map.
//! `report_normal_mips` measures the three against a supersampled render.
//!
//! [`FilterMode::NormalMap`]: crate::texture::mip_chain::FilterMode::NormalMap

use glam::Vec3;

use crate::error::{Error, Result};
use crate::texture::mip_chain::{FilterMode, MipChain, MipLevel};

/// How the normal map's mip levels are lit (see the module docs).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
pub enum NormalMips {
    /// Average, renormalise, light as one normal (before issue 13).
    Renormalize,
    /// Toksvig: the averaged normal's length widens the specular lobe and softens the diffuse.
    Toksvig,
    /// LEAN mapping: the slopes' first and second moments, an anisotropic lobe.
    Lean,
}

impl NormalMips {
    /// Every scheme, in the order of the report.
    pub const ALL: [NormalMips; 3] = [NormalMips::Renormalize, NormalMips::Toksvig, NormalMips::Lean];

    /// What Task #6 uses: the cheapest scheme within 10 % of the best FLIP error in
    /// `report_normal_mips` (the docs give the numbers).
    pub const DEFAULT: NormalMips = NormalMips::Toksvig;

    /// The name on the command line and in the report.
    pub fn name(self) -> &'static str {
        match self {
            NormalMips::Renormalize => "renormalize",
            NormalMips::Toksvig => "toksvig",
            NormalMips::Lean => "lean",
        }
    }
}

/// Parsing a command-line value without clap (`"toksvig"`).
impl std::str::FromStr for NormalMips {
    type Err = String;

    fn from_str(s: &str) -> std::result::Result<Self, String> {
        NormalMips::ALL.into_iter().find(|m| m.name() == s).ok_or_else(|| {
            let names: Vec<&str> = NormalMips::ALL.iter().map(|m| m.name()).collect();
            format!("unknown normal-map mip scheme {s:?}; one of: {}", names.join(", "))
        })
    }
}

/// LEAN mapping's two mip chains, each level encoded as half floats ready for upload.
pub struct LeanChains {
    /// Width and height of level 0.
    pub extent: (u32, u32),
    /// (B.x, B.y, M.xx, M.yy) per texel, `R16G16B16A16_SFLOAT`, level 0 first.
    pub moments: Vec<Vec<u8>>,
    /// M.xy per texel, `R16_SFLOAT`, level 0 first.
    pub cross: Vec<Vec<u8>>,
}

/// The steepest slope LEAN stores: a normal 89.4° from the surface's. Steeper ones (a normal
/// map never holds them, but a decoded 8-bit texel could in principle reach z = 0) would make
/// b = x/z and its square overflow half floats (65504).
const MAX_SLOPE: f32 = 100.0;

impl LeanChains {
    /// Builds both chains from an 8-bit normal map (`(R, G, B) = ((x, y, z) + 1) / 2`, as the
    /// GPU's level 0 holds it): each texel is decoded and renormalised, its slope
    /// b = (x/z, y/z) and the products b.x², b.y², b.x·b.y are the level-0 moments, and every
    /// smaller level is their exact area average ([`MipChain`], in f32).
    pub fn build(normal_map: &image::RgbaImage) -> Result<Self> {
        let (w, h) = normal_map.dimensions();
        if w == 0 || h == 0 {
            return Err(Error::invalid("LEAN moments", "the normal map is empty"));
        }
        let mut moments = Vec::with_capacity(w as usize * h as usize);
        let mut cross = Vec::with_capacity(w as usize * h as usize);
        for p in normal_map.pixels() {
            let n = Vec3::new(p[0].into(), p[1].into(), p[2].into()) / 255.0 * 2.0 - Vec3::ONE;
            let n = n.normalize_or(Vec3::Z);
            let z = n.z.max(1.0 / MAX_SLOPE);
            let (bx, by) = ((n.x / z).clamp(-MAX_SLOPE, MAX_SLOPE), (n.y / z).clamp(-MAX_SLOPE, MAX_SLOPE));
            moments.push([bx, by, bx * bx, by * by]);
            cross.push([bx * by, 0.0, 0.0, 0.0]);
        }
        let chain = |texels| MipChain::from_level0(MipLevel { extent: [w, h, 1], texels }, FilterMode::Unorm);
        let half = |v: f32| half::f16::from_f32(v).to_le_bytes();
        let moments = chain(moments)
            .levels
            .iter()
            .map(|l| l.texels.iter().flat_map(|t| t.iter().flat_map(|&c| half(c))).collect())
            .collect();
        let cross = chain(cross).levels.iter().map(|l| l.texels.iter().flat_map(|t| half(t[0])).collect()).collect();
        Ok(LeanChains { extent: (w, h), moments, cross })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lean_moments_of_two_slopes_give_their_variance() {
        // A 2×2 map: two texels tilted to +x, two to −x, by the same angle. Level 1 averages
        // them: mean slope 0, M.xx = b², so the covariance Σ.xx = M.xx − B.x² = b²; y stays flat.
        let enc = |v: f32| ((v + 1.0) * 0.5 * 255.0).round() as u8;
        let (x, z) = (0.6f32, 0.8f32);
        let img = image::RgbaImage::from_fn(2, 2, |c, _| {
            let x = if c == 0 { x } else { -x };
            image::Rgba([enc(x), enc(0.0), enc(z), 255])
        });
        let lean = LeanChains::build(&img).unwrap();
        assert_eq!(lean.moments.len(), 2);
        let read = |b: &[u8], i: usize| half::f16::from_le_bytes([b[2 * i], b[2 * i + 1]]).to_f32();
        let top = &lean.moments[1];
        let (bx, by, mxx, myy) = (read(top, 0), read(top, 1), read(top, 2), read(top, 3));
        // The decoded texel is (0.6, 0.0039, 0.8) to 8 bits: slope 0.75 in x.
        assert!(bx.abs() < 1e-3 && by.abs() < 0.01, "mean slope ({bx}, {by})");
        assert!((mxx - bx * bx - 0.75 * 0.75).abs() < 0.01, "variance {}", mxx - bx * bx);
        assert!(myy - by * by < 1e-4, "no spread in y");
        assert!(read(&lean.cross[1], 0).abs() < 1e-3);
    }

    #[test]
    fn names_round_trip() {
        for m in NormalMips::ALL {
            assert_eq!(m.name().parse::<NormalMips>(), Ok(m));
        }
        assert!("lean2".parse::<NormalMips>().is_err());
    }
}
