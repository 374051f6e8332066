//! A reusable textured quad: lesson 01's pipeline (one (u, v) per vertex, a 3×3 UV matrix,
//! one sampled texture) as an engine helper, for later lessons whose topic is not the quad
//! itself. Lesson 01 writes the same steps out in full on purpose.
//!
//! Two ways to use it: [`QuadRenderer`] draws any quads into a target of its own and reads
//! them back (a measured experiment: lesson 03's precision picture); [`QuadPass`] draws one
//! quad filling the current viewport inside a caller's pass, with any texture and UV matrix
//! (a scene's panels: lesson 03's window and PNGs).

use std::sync::Arc;

use ash::vk;
use glam::Mat3;

use crate::error::Result;
use crate::geometry::vertex::VertexLayout;
use crate::vulkan::buffer::Buffer;
use crate::vulkan::commands::draw_indexed_from;
use crate::vulkan::descriptors::{Binding, DescriptorSet};
use crate::vulkan::device::Device;
use crate::vulkan::image::Image;
use crate::vulkan::offscreen::OffscreenTarget;
use crate::vulkan::pipeline::{GraphicsDesc, GraphicsPipeline};
use crate::vulkan::sampler::Sampler;
use crate::vulkan::shaders;

/// One quad vertex: clip-space position and texture coordinate
/// ([`VertexLayout::QUAD`]).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct QuadVertex {
    /// Clip-space x, y (Vulkan: y down).
    pub position: [f32; 2],
    /// Texture coordinate (u right, v down).
    pub uv: [f32; 2],
}

/// A quad covering the clip-space rectangle `(x0, y0)`–`(x1, y1)` with UVs from `uv0` (top
/// left) to `uv1` (bottom right).
pub fn quad(x0: f32, y0: f32, x1: f32, y1: f32, uv0: [f32; 2], uv1: [f32; 2]) -> [QuadVertex; 4] {
    let v = |x, y, u, t| QuadVertex { position: [x, y], uv: [u, t] };
    [v(x0, y0, uv0[0], uv0[1]), v(x0, y1, uv0[0], uv1[1]), v(x1, y1, uv1[0], uv1[1]), v(x1, y0, uv1[0], uv0[1])]
}

/// The quad as two triangles (Vulkan has no quads).
const INDICES: [u32; 6] = [0, 1, 2, 0, 2, 3];

/// std430 `mat3`: three columns padded to 16 bytes each.
#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct Push {
    uv_transform: [[f32; 4]; 3],
}

/// The quad pipeline for `format`, reading a texture through a set of `layout`.
fn quad_pipeline(
    device: &Arc<Device>,
    layout: vk::DescriptorSetLayout,
    format: vk::Format,
) -> Result<GraphicsPipeline> {
    GraphicsPipeline::new(
        device,
        &GraphicsDesc {
            vertex_layout: Some(VertexLayout::QUAD),
            set_layouts: &[layout],
            push_constant_bytes: std::mem::size_of::<Push>() as u32,
            ..GraphicsDesc::new("textured quad", shaders::TEXTURE_QUAD_VERT, shaders::TEXTURE_QUAD_FRAG, format)
        },
    )
}

/// The UV matrix as the shader's push constants.
fn push(uv_matrix: Mat3) -> Push {
    let c = |v: glam::Vec3| [v.x, v.y, v.z, 0.0];
    Push { uv_transform: [c(uv_matrix.x_axis), c(uv_matrix.y_axis), c(uv_matrix.z_axis)] }
}

/// One textured quad that fills the viewport, drawn inside a caller's pass: the pipeline and
/// the quad's buffers are made once; the texture comes as a descriptor set per draw
/// ([`QuadPass::descriptor_set`]) and the UV matrix as push constants, so one pass serves
/// every panel of a picture. The quad's own (u, v) run from 0 to 1 across the viewport; the
/// UV matrix maps them to what is sampled (a tiling range, a pan and zoom).
pub struct QuadPass {
    pipeline: GraphicsPipeline,
    vertices: Buffer,
    indices: Buffer,
    device: Arc<Device>,
    // Only its layout is used (compatible with every set made by `descriptor_set`).
    _layout_set: DescriptorSet,
}

impl QuadPass {
    /// The pipeline for targets of `format` (without depth); `texture` and `sampler` only
    /// shape the descriptor layout.
    pub fn new(device: &Arc<Device>, format: vk::Format, texture: &Arc<Image>, sampler: &Arc<Sampler>) -> Result<Self> {
        let layout_set = Self::descriptor_set(device, texture, sampler)?;
        let pipeline = quad_pipeline(device, layout_set.layout, format)?;
        let corners = quad(-1.0, -1.0, 1.0, 1.0, [0.0, 0.0], [1.0, 1.0]);
        let vertices = Buffer::with_data(device, "quad vertices", vk::BufferUsageFlags::VERTEX_BUFFER, &corners)?;
        let indices = Buffer::with_data(device, "quad indices", vk::BufferUsageFlags::INDEX_BUFFER, &INDICES)?;
        Ok(QuadPass { pipeline, vertices, indices, device: device.clone(), _layout_set: layout_set })
    }

    /// The set that hands `texture` and `sampler` to the quad's shader.
    pub fn descriptor_set(device: &Arc<Device>, texture: &Arc<Image>, sampler: &Arc<Sampler>) -> Result<DescriptorSet> {
        DescriptorSet::new(device, "quad texture", &[Binding::fragment_texture(texture, sampler)])
    }

    /// Inside a pass: the quad over the current viewport, sampling `set` at `uv_matrix` ·
    /// (u, v, 1) with (u, v) from 0 to 1 across the viewport.
    pub fn draw(&self, cmd: vk::CommandBuffer, set: &DescriptorSet, uv_matrix: Mat3) {
        self.pipeline.bind(cmd, Some(set.set));
        self.pipeline.push(cmd, &push(uv_matrix));
        draw_indexed_from(&self.device, cmd, &self.vertices, &self.indices, INDICES.len() as u32, 0);
    }
}

/// Draws textured quads into an offscreen target: the pipeline, the descriptor set for one
/// texture and sampler, and the target are made once and reused for every draw.
pub struct QuadRenderer {
    // The set keeps the texture and sampler it points at alive.
    target: OffscreenTarget,
    pipeline: GraphicsPipeline,
    set: DescriptorSet,
    indices: Buffer,
    device: Arc<Device>,
}

impl QuadRenderer {
    /// Prepares to draw `texture` through `sampler` into `width`×`height` RGBA8 UNORM images.
    pub fn new(
        device: &Arc<Device>,
        texture: &Arc<Image>,
        sampler: &Arc<Sampler>,
        (width, height): (u32, u32),
    ) -> Result<Self> {
        let format = vk::Format::R8G8B8A8_UNORM;
        let set = QuadPass::descriptor_set(device, texture, sampler)?;
        let pipeline = quad_pipeline(device, set.layout, format)?;
        let indices = Buffer::with_data(device, "quad indices", vk::BufferUsageFlags::INDEX_BUFFER, &INDICES)?;
        let target = OffscreenTarget::new(device, "quad target", width, height, format, false)?;
        Ok(QuadRenderer { target, pipeline, set, indices, device: device.clone() })
    }

    /// Draws the given quads (each with its own UVs) over a grey background with the UV
    /// matrix `uv_matrix`, and returns the image and the GPU milliseconds of the pass.
    pub fn draw(&self, quads: &[[QuadVertex; 4]], uv_matrix: Mat3) -> Result<(image::RgbaImage, f64)> {
        let vertices: Vec<QuadVertex> = quads.iter().flatten().copied().collect();
        let vertices =
            Buffer::with_data(&self.device, "quad vertices", vk::BufferUsageFlags::VERTEX_BUFFER, &vertices)?;
        let push = push(uv_matrix);
        let ms = self.target.render("textured quads", [0.25, 0.25, 0.25, 1.0], |cmd| {
            self.pipeline.bind(cmd, Some(self.set.set));
            self.pipeline.push(cmd, &push);
            for q in 0..quads.len() {
                // Quad q uses vertices 4q..4q+4 through the same six indices.
                draw_indexed_from(&self.device, cmd, &vertices, &self.indices, INDICES.len() as u32, 4 * q as i32);
            }
            Ok(())
        })?;
        Ok((self.target.read_rgba8()?, ms))
    }
}
