//! Samplers: how a texture is read. Every field is explicit at the call site.
//!
//! Vulkan splits OpenGL's single minification enum into two fields: `min_filter` (nearest or
//! linear *within* a level) and `mipmap_mode` (nearest level or linear *between* two levels).
//! The presets below give all three namings side by side. The course slide swaps the names of
//! the second and third modes; the names here are OpenGL's (filter first, then mip selection).

use std::sync::Arc;

use ash::vk;

use crate::error::{Error, Result, VkContext};
use crate::vulkan::device::Device;

/// Everything a `VkSampler` needs, spelled out.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SamplerDesc {
    /// Filter when one texel covers more than one pixel (magnification).
    pub mag_filter: vk::Filter,
    /// Filter inside a mip level when one pixel covers more than one texel (minification).
    pub min_filter: vk::Filter,
    /// How levels are chosen: the nearest level, or a blend of the two nearest.
    pub mipmap_mode: vk::SamplerMipmapMode,
    /// What happens outside [0, 1] in u, v and w.
    pub address: [vk::SamplerAddressMode; 3],
    /// Colour returned by `CLAMP_TO_BORDER`.
    pub border: vk::BorderColor,
    /// `None`: no anisotropic filtering; `Some(n)`: up to `n` (checked against the device).
    pub anisotropy: Option<f32>,
    /// Added to the computed level of detail (negative: sharper, positive: blurrier).
    pub lod_bias: f32,
    /// Smallest level of detail used (0 = the full-size level).
    pub min_lod: f32,
    /// Largest level of detail used (`vk::LOD_CLAMP_NONE` = down to 1×1). 0 disables mipmapping.
    pub max_lod: f32,
}

impl SamplerDesc {
    /// Nearest texel, no mipmapping, clamp to edge: reads texels exactly.
    pub const NEAREST: SamplerDesc = SamplerDesc {
        mag_filter: vk::Filter::NEAREST,
        min_filter: vk::Filter::NEAREST,
        mipmap_mode: vk::SamplerMipmapMode::NEAREST,
        address: [vk::SamplerAddressMode::CLAMP_TO_EDGE; 3],
        border: vk::BorderColor::FLOAT_TRANSPARENT_BLACK,
        anisotropy: None,
        lod_bias: 0.0,
        min_lod: 0.0,
        max_lod: 0.0,
    };

    /// Bilinear, no mipmapping, clamp to edge.
    pub const LINEAR: SamplerDesc =
        SamplerDesc { mag_filter: vk::Filter::LINEAR, min_filter: vk::Filter::LINEAR, ..SamplerDesc::NEAREST };

    /// Slide mode 1, OpenGL `GL_NEAREST_MIPMAP_NEAREST`: nearest texel of the nearest level.
    /// Vulkan: `min_filter NEAREST`, `mipmap_mode NEAREST`.
    pub const NEAREST_MIPMAP_NEAREST: SamplerDesc = SamplerDesc { max_lod: vk::LOD_CLAMP_NONE, ..SamplerDesc::NEAREST };

    /// Slide mode 2 (the slide wrongly calls it "nearest-mipmap-linear"), OpenGL
    /// `GL_LINEAR_MIPMAP_NEAREST`: bilinear inside the nearest level.
    /// Vulkan: `min_filter LINEAR`, `mipmap_mode NEAREST`.
    pub const LINEAR_MIPMAP_NEAREST: SamplerDesc = SamplerDesc { max_lod: vk::LOD_CLAMP_NONE, ..SamplerDesc::LINEAR };

    /// Slide mode 3 (the slide wrongly calls it "linear-mipmap-nearest"), OpenGL
    /// `GL_NEAREST_MIPMAP_LINEAR`: nearest texel in each of the two nearest levels, blended.
    /// Vulkan: `min_filter NEAREST`, `mipmap_mode LINEAR`.
    pub const NEAREST_MIPMAP_LINEAR: SamplerDesc =
        SamplerDesc { mipmap_mode: vk::SamplerMipmapMode::LINEAR, ..SamplerDesc::NEAREST_MIPMAP_NEAREST };

    /// Slide mode 4, OpenGL `GL_LINEAR_MIPMAP_LINEAR` ("trilinear"): bilinear in each of the
    /// two nearest levels, blended. Vulkan: `min_filter LINEAR`, `mipmap_mode LINEAR`.
    pub const LINEAR_MIPMAP_LINEAR: SamplerDesc =
        SamplerDesc { mipmap_mode: vk::SamplerMipmapMode::LINEAR, ..SamplerDesc::LINEAR_MIPMAP_NEAREST };

    /// The same description with one address mode on every axis.
    pub const fn with_address(self, mode: vk::SamplerAddressMode) -> Self {
        SamplerDesc { address: [mode; 3], ..self }
    }
}

/// A `VkSampler`, destroyed on `Drop`.
pub struct Sampler {
    /// The sampler handle.
    pub raw: vk::Sampler,
    /// What it was created from.
    pub desc: SamplerDesc,
    device: Arc<Device>,
}

impl Sampler {
    /// Creates the sampler, checking anisotropy and mirror-clamp support first. It comes
    /// shared (`Arc`): descriptor sets that use it keep it alive.
    pub fn new(device: &Arc<Device>, name: &str, desc: SamplerDesc) -> Result<Arc<Self>> {
        if let Some(level) = desc.anisotropy {
            let max = device.limits().max_sampler_anisotropy;
            if !device.anisotropy_supported {
                return Err(Error::Unsupported {
                    what: "anisotropic filtering (samplerAnisotropy)".into(),
                    device: device.name(),
                    fix: "set anisotropy to None".into(),
                });
            }
            if !(1.0..=max).contains(&level) {
                return Err(Error::invalid(
                    format!("anisotropy of sampler {name}"),
                    format!("{level} must be between 1 and {max} (maxSamplerAnisotropy)"),
                ));
            }
        }
        if desc.address.contains(&vk::SamplerAddressMode::MIRROR_CLAMP_TO_EDGE) && !device.mirror_clamp_supported {
            return Err(Error::Unsupported {
                what: format!("MIRROR_CLAMP_TO_EDGE addressing (samplerMirrorClampToEdge) for sampler {name}"),
                device: device.name(),
                fix: "use MIRRORED_REPEAT or CLAMP_TO_EDGE".into(),
            });
        }
        let max_bias = device.limits().max_sampler_lod_bias;
        if !(-max_bias..=max_bias).contains(&desc.lod_bias) {
            return Err(Error::invalid(
                format!("LOD bias of sampler {name}"),
                format!("{} must be between -{max_bias} and {max_bias} (maxSamplerLodBias)", desc.lod_bias),
            ));
        }
        // Written so that a NaN bound is rejected too.
        if desc.min_lod.is_nan() || desc.max_lod.is_nan() || desc.min_lod > desc.max_lod {
            return Err(Error::invalid(
                format!("LOD range of sampler {name}"),
                format!("min_lod {} must not exceed max_lod {}", desc.min_lod, desc.max_lod),
            ));
        }
        let info = vk::SamplerCreateInfo::default()
            .mag_filter(desc.mag_filter)
            .min_filter(desc.min_filter)
            .mipmap_mode(desc.mipmap_mode)
            .address_mode_u(desc.address[0])
            .address_mode_v(desc.address[1])
            .address_mode_w(desc.address[2])
            .border_color(desc.border)
            .anisotropy_enable(desc.anisotropy.is_some())
            .max_anisotropy(desc.anisotropy.unwrap_or(1.0))
            .mip_lod_bias(desc.lod_bias)
            .min_lod(desc.min_lod)
            .max_lod(desc.max_lod);
        // SAFETY: every field was checked against the device's limits above.
        let raw = unsafe { device.raw.create_sampler(&info, None) }.vk(format!("vkCreateSampler({name})"))?;
        device.note_created(1);
        device.set_name(raw, name);
        Ok(Arc::new(Sampler { raw, desc, device: device.clone() }))
    }
}

impl Drop for Sampler {
    fn drop(&mut self) {
        // SAFETY: the GPU is idle when lessons drop their resources.
        unsafe { self.device.raw.destroy_sampler(self.raw, None) };
    }
}
