//! The draw of lesson 08's five magnification filters: one texture, a nearest and a bilinear
//! sampler, and one pipeline per filter (`shaders-glsl/bicubic.frag`, a variant per kernel),
//! for targets of one colour format. [`Magnifier`](crate::scenes::magnifier::Magnifier)
//! draws it into a float target to measure it; lesson 08's scene into the window's or the
//! picture's 8-bit target, one panel per filter.

use std::sync::Arc;

use ash::vk;

use crate::error::Result;
use crate::texture;
use crate::vulkan::commands::draw;
use crate::vulkan::descriptors::{Binding, DescriptorSet};
use crate::vulkan::device::Device;
use crate::vulkan::image::Image;
use crate::vulkan::pipeline::{GraphicsDesc, GraphicsPipeline};
use crate::vulkan::sampler::{Sampler, SamplerDesc};
use crate::vulkan::shaders;

/// The filters lesson 08 compares.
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

    /// The name a picture's caption gives it.
    pub fn label(self) -> &'static str {
        match self {
            Method::Nearest => "nearest",
            Method::Bilinear => "bilinear",
            Method::BSpline16 => "B-spline, 16 taps",
            Method::BSpline4 => "B-spline, 4 fetches",
            Method::CatmullRom16 => "Catmull–Rom, 16",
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

/// Which part of the texture a draw shows: texture coordinate = (u, v) · `scale` + `offset`,
/// with (u, v) running 0…1 across the viewport (a pan/zoom view's map).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct UvMap {
    /// Texture coordinates per viewport width and height.
    pub scale: [f32; 2],
    /// The texture coordinate at the viewport's top-left corner.
    pub offset: [f32; 2],
}

impl UvMap {
    /// The whole texture over the whole viewport (× 1 + 0 is exact: the same coordinates as
    /// without a map).
    pub const IDENTITY: UvMap = UvMap { scale: [1.0, 1.0], offset: [0.0, 0.0] };
}

/// The texture, its two samplers and a pipeline per [`Method`] for one target format.
pub struct MagnifyPass {
    pipelines: Vec<GraphicsPipeline>,
    nearest: DescriptorSet,
    linear: DescriptorSet,
    texture: Arc<Image>,
    device: Arc<Device>,
}

impl MagnifyPass {
    /// Uploads `tex` and makes the pipelines for targets of `format`.
    pub fn new(device: &Arc<Device>, tex: &image::RgbaImage, format: vk::Format) -> Result<Self> {
        // UNORM: filtering happens on the stored values, so the CPU reference can use them too.
        let texture = texture::upload_rgba8(device, "bicubic test card", tex, vk::Format::R8G8B8A8_UNORM)?;
        let nearest_s = Sampler::new(device, "nearest", SamplerDesc::NEAREST)?;
        let linear_s = Sampler::new(device, "linear", SamplerDesc::LINEAR)?;
        let set = |name, s: &Arc<Sampler>| DescriptorSet::new(device, name, &[Binding::fragment_texture(&texture, s)]);
        let nearest = set("nearest set", &nearest_s)?;
        let linear = set("linear set", &linear_s)?;
        // One pipeline per method, made once (pipeline creation compiles the shader).
        let pipelines = Method::ALL
            .iter()
            .map(|m| {
                GraphicsPipeline::new(
                    device,
                    &GraphicsDesc {
                        set_layouts: &[linear.layout],
                        push_constant_bytes: std::mem::size_of::<UvMap>() as u32,
                        ..GraphicsDesc::new(m.name(), shaders::FULLSCREEN_VERT, m.shader(), format)
                    },
                )
            })
            .collect::<Result<Vec<_>>>()?;
        Ok(MagnifyPass { pipelines, nearest, linear, texture, device: device.clone() })
    }

    /// Binds `method`'s pipeline and texture and draws the viewport's full-screen triangle
    /// `repeats` times (more than once only to time it), inside a pass.
    pub fn record(&self, cmd: vk::CommandBuffer, method: Method, map: UvMap, repeats: u32) {
        let set = if method == Method::Nearest { &self.nearest } else { &self.linear };
        // Both sets have the same layout (one texture), so every pipeline accepts either.
        let pipeline = &self.pipelines[Method::ALL.iter().position(|&m| m == method).unwrap_or(0)];
        pipeline.bind(cmd, Some(set.set));
        pipeline.push(cmd, &map);
        for _ in 0..repeats.max(1) {
            draw(&self.device, cmd, 3);
        }
    }

    /// The texture's size in texels.
    pub fn texture_size(&self) -> (u32, u32) {
        (self.texture.desc.extent.width, self.texture.desc.extent.height)
    }
}
