//! A strongly magnified texture drawn with one of five filters: the hardware's nearest and
//! bilinear, and three bicubic filters written in `shaders-glsl/bicubic.frag` (exact 16-tap
//! B-spline, the B-spline from 4 bilinear fetches, exact 16-tap Catmull–Rom). Lesson 08
//! shows the pictures; the texture-coordinate report times each filter and measures it
//! against the continuous kernel ([`crate::measure::bicubic`]).
//!
//! The target is `R32G32B32A32_SFLOAT`, so an accuracy comparison is not hidden by 8-bit
//! rounding of the output.

use std::sync::Arc;

use ash::vk;

use crate::error::Result;
use crate::texture;
use crate::vulkan::commands::draw;
use crate::vulkan::descriptors::{Binding, DescriptorSet};
use crate::vulkan::device::Device;
use crate::vulkan::image::Image;
use crate::vulkan::offscreen::OffscreenTarget;
use crate::vulkan::pipeline::{GraphicsDesc, GraphicsPipeline};
use crate::vulkan::sampler::{Sampler, SamplerDesc};
use crate::vulkan::shaders;

/// The filters this lesson compares.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// The hardware's nearest filter.
    Nearest,
    /// The hardware's bilinear filter (4 texels).
    Bilinear,
    /// Exact cubic B-spline, 16 `texelFetch`es weighted in float.
    BSpline16,
    /// Cubic B-spline from 4 bilinear fetches.
    BSpline4,
    /// Exact Catmull–Rom, 16 `texelFetch`es.
    CatmullRom16,
}

impl Method {
    /// All methods, in the order of the lesson's picture.
    pub const ALL: [Method; 5] =
        [Method::Nearest, Method::Bilinear, Method::BSpline16, Method::BSpline4, Method::CatmullRom16];

    /// The name used in reports.
    pub fn name(self) -> &'static str {
        match self {
            Method::Nearest => "nearest",
            Method::Bilinear => "bilinear",
            Method::BSpline16 => "bspline_16tap",
            Method::BSpline4 => "bspline_4fetch",
            Method::CatmullRom16 => "catmullrom_16tap",
        }
    }

    fn shader(self) -> &'static [u32] {
        match self {
            Method::Nearest | Method::Bilinear => shaders::BICUBIC_FRAG_HARDWARE,
            Method::BSpline16 => shaders::BICUBIC_FRAG_BSPLINE16,
            Method::BSpline4 => shaders::BICUBIC_FRAG_BSPLINE4,
            Method::CatmullRom16 => shaders::BICUBIC_FRAG_CATMULLROM16,
        }
    }
}

/// A 16×16 test texture with what filters struggle with: a hard-edged white disk, a
/// one-texel diagonal line, and a smooth colour ramp along the bottom rows.
pub fn test_card() -> image::RgbaImage {
    image::RgbaImage::from_fn(16, 16, |x, y| {
        let (fx, fy) = (x as f32 + 0.5, y as f32 + 0.5);
        if y >= 12 {
            let t = x as f32 / 15.0;
            return image::Rgba([(255.0 * t) as u8, 90, (255.0 * (1.0 - t)) as u8, 255]);
        }
        if (fx - 5.0).powi(2) + (fy - 6.0).powi(2) < 12.0 {
            return image::Rgba([255, 255, 255, 255]);
        }
        if x == y + 2 && x >= 9 {
            return image::Rgba([250, 200, 40, 255]);
        }
        image::Rgba([20, 30, 70, 255])
    })
}

/// Renders magnified views of one texture into a float target.
pub struct Magnifier {
    target: OffscreenTarget,
    pipelines: Vec<GraphicsPipeline>,
    nearest: DescriptorSet,
    linear: DescriptorSet,
    texture: Arc<Image>,
    device: Arc<Device>,
}

impl Magnifier {
    /// Uploads `tex` and prepares a `width`×`height` float target.
    pub fn new(device: &Arc<Device>, tex: &image::RgbaImage, (width, height): (u32, u32)) -> Result<Self> {
        // UNORM: filtering happens on the stored values, so the CPU reference can use them too.
        let texture = texture::upload_rgba8(device, "bicubic test card", tex, vk::Format::R8G8B8A8_UNORM)?;
        let nearest_s = Sampler::new(device, "nearest", SamplerDesc::NEAREST)?;
        let linear_s = Sampler::new(device, "linear", SamplerDesc::LINEAR)?;
        let set = |name, s: &Arc<Sampler>| DescriptorSet::new(device, name, &[Binding::fragment_texture(&texture, s)]);
        let nearest = set("nearest set", &nearest_s)?;
        let linear = set("linear set", &linear_s)?;
        // A float target: the accuracy comparison must not be hidden by 8-bit rounding.
        let target =
            OffscreenTarget::new(device, "bicubic target", width, height, vk::Format::R32G32B32A32_SFLOAT, false)?;
        // One pipeline per method, made once (pipeline creation compiles the shader).
        let pipelines = Method::ALL
            .iter()
            .map(|m| {
                GraphicsPipeline::new(
                    device,
                    &GraphicsDesc {
                        set_layouts: &[linear.layout],
                        ..GraphicsDesc::new(m.name(), shaders::FULLSCREEN_VERT, m.shader(), target.color.desc.format)
                    },
                )
            })
            .collect::<Result<Vec<_>>>()?;
        Ok(Magnifier { target, pipelines, nearest, linear, texture, device: device.clone() })
    }

    /// Draws the whole texture over the whole target with `method`, `repeats` times in one
    /// pass (to time it), and returns RGBA floats and the GPU milliseconds of the pass.
    pub fn render(&self, method: Method, repeats: u32) -> Result<(Vec<f32>, f64)> {
        let set = if method == Method::Nearest { &self.nearest } else { &self.linear };
        // Both sets have the same layout (one texture), so every pipeline accepts either.
        let pipeline = &self.pipelines[Method::ALL.iter().position(|&m| m == method).unwrap_or(0)];
        let ms = self.target.render(method.name(), [0.0; 4], |cmd| {
            pipeline.bind(cmd, Some(set.set));
            for _ in 0..repeats.max(1) {
                draw(&self.device, cmd, 3);
            }
            Ok(())
        })?;
        Ok((self.target.read_f32()?, ms))
    }

    /// The texture's size in texels.
    pub fn texture_size(&self) -> (u32, u32) {
        (self.texture.desc.extent.width, self.texture.desc.extent.height)
    }
}
