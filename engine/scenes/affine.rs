//! A texture sampled at coordinates that are an affine function of the pixel position,
//! `coord = origin + dx·x + dy·y` (`shaders-glsl/sample_affine.frag`), so the derivatives
//! the sampler computes its LOD from are exactly `dx` and `dy`: one texel per pixel when
//! `dx = (1/width, 0)`, four when it is `(4/width, 0)`. Filtering facts that hold at a given
//! scale (bilinear's range, trilinear's fall-back to bilinear) are measured with it.

use std::sync::Arc;

use crate::error::Result;
use crate::vulkan::commands::draw;
use crate::vulkan::descriptors::{Binding, DescriptorSet};
use crate::vulkan::device::Device;
use crate::vulkan::image::Image;
use crate::vulkan::offscreen::OffscreenTarget;
use crate::vulkan::pipeline::{GraphicsDesc, GraphicsPipeline};
use crate::vulkan::sampler::{Sampler, SamplerDesc};
use crate::vulkan::shaders;

/// The push constants of `sample_affine.frag`: texture coordinate `origin + dx·x + dy·y` at
/// pixel `(x, y)` (pixel centres at `+0.5`). Each is a `vec4` in the shader (std430 pads a
/// `vec3` to 16 bytes anyway); `.xy` is used for 2D textures, `.xyz` for 3D.
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub struct AffinePush {
    /// The coordinate at pixel (0, 0)'s corner.
    pub origin: [f32; 4],
    /// The change of the coordinate per pixel to the right (`dFdx`).
    pub dx: [f32; 4],
    /// The change per pixel down (`dFdy`).
    pub dy: [f32; 4],
}

/// One 2D texture drawn through any sampler at any affine scale, into a target of the
/// texture's format (UNORM textures stay UNORM, so nothing is re-encoded on the way).
pub struct AffineSampler {
    target: OffscreenTarget,
    pipeline: GraphicsPipeline,
    texture: Arc<Image>,
    // Only its layout is used (the pipeline's): every set made in `render` has the same
    // one binding, so it is compatible.
    _layout_set: DescriptorSet,
    device: Arc<Device>,
}

impl AffineSampler {
    /// Prepares `width`×`height` images of `texture` (a 2D image with whatever mip levels
    /// the samplers should see).
    pub fn new(device: &Arc<Device>, texture: &Arc<Image>, (width, height): (u32, u32)) -> Result<Self> {
        let layout_sampler = Sampler::new(device, "affine layout", SamplerDesc::NEAREST)?;
        let layout_set =
            DescriptorSet::new(device, "affine layout set", &[Binding::fragment_texture(texture, &layout_sampler)])?;
        let format = texture.desc.format;
        let pipeline = GraphicsPipeline::new(
            device,
            &GraphicsDesc {
                set_layouts: &[layout_set.layout],
                push_constant_bytes: std::mem::size_of::<AffinePush>() as u32,
                ..GraphicsDesc::new("affine", shaders::FULLSCREEN_TRIANGLE_VERT, shaders::SAMPLE_AFFINE_FRAG_D2, format)
            },
        )?;
        let target = OffscreenTarget::new(device, "affine target", width, height, format, false)?;
        Ok(AffineSampler {
            target,
            pipeline,
            texture: texture.clone(),
            _layout_set: layout_set,
            device: device.clone(),
        })
    }

    /// The texture shown `texels_per_pixel` times smaller than its texel grid (4: each pixel
    /// covers 4×4 texels), starting at texture coordinate `origin`, through `sampler`.
    pub fn render(&self, sampler: &Arc<Sampler>, texels_per_pixel: f64, origin: [f64; 2]) -> Result<image::RgbaImage> {
        let set = DescriptorSet::new(&self.device, "affine set", &[Binding::fragment_texture(&self.texture, sampler)])?;
        let e = self.texture.desc.extent;
        let (du, dv) = (texels_per_pixel / f64::from(e.width), texels_per_pixel / f64::from(e.height));
        let push = AffinePush {
            origin: [origin[0] as f32, origin[1] as f32, 0.0, 0.0],
            dx: [du as f32, 0.0, 0.0, 0.0],
            dy: [0.0, dv as f32, 0.0, 0.0],
        };
        self.target.render("affine sample", [0.0; 4], |cmd| {
            self.pipeline.bind(cmd, Some(set.set));
            self.pipeline.push(cmd, &push);
            draw(&self.device, cmd, 3);
            Ok(())
        })?;
        self.target.read_rgba8()
    }
}
