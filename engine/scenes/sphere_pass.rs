//! One draw of a sphere mesh with one pipeline, for lessons whose topic is the shaders.
//!
//! A normal-mapping lesson swaps vertex and fragment shaders, textures and output formats
//! between its stages; the plumbing under each stage is the same: vertex and index buffers,
//! one uniform block, a descriptor set of the uniform and the textures, a pipeline for the
//! mesh's [`VertexLayout`], and a draw into an [`OffscreenTarget`]. [`SpherePass`] is that
//! plumbing, so the lesson keeps only its choices.
//!
//! In a window the camera and the light move: [`SpherePass::update_uniforms`] replaces the
//! uniform block inside the frame's command buffer (`vkCmdUpdateBuffer`), so one buffer
//! serves every frame in flight: each frame's shaders read the block its own update wrote,
//! in queue order, and no CPU write can race a frame the GPU is still drawing.
//!
//! [`VertexLayout`]: crate::geometry::sphere::VertexLayout

use std::sync::Arc;

use ash::vk;

use crate::error::{Error, Result};
use crate::geometry::sphere::SphereMesh;
use crate::vulkan::buffer::Buffer;
use crate::vulkan::commands::update_uniforms;
use crate::vulkan::descriptors::{Binding, DescriptorSet};
use crate::vulkan::device::Device;
use crate::vulkan::image::Image;
use crate::vulkan::offscreen::OffscreenTarget;
use crate::vulkan::pipeline::{GraphicsDesc, GraphicsPipeline};
use crate::vulkan::sampler::Sampler;

/// A sphere mesh on the GPU with its pipeline and descriptors: binding 0 is the uniform
/// block (vertex and fragment stages), bindings 1.. the textures (fragment stage), all read
/// through one sampler.
pub struct SpherePass {
    // The set holds its uniform buffer, textures and sampler; the device outlives them all
    // through the Arc.
    pipeline: GraphicsPipeline,
    set: DescriptorSet,
    uniforms: Arc<Buffer>,
    vertices: Buffer,
    indices: Buffer,
    index_count: u32,
    pipeline_name: String,
    device: Arc<Device>,
}

impl SpherePass {
    /// Uploads `mesh` and the uniform block `uniforms` (a `#[repr(C)]` struct laid out as the
    /// shaders' std140 block), binds `textures` with `sampler` (which must be given if any
    /// texture is) and builds the pipeline of `vert` and `frag` drawing into `color_format`.
    /// The back faces are culled: the sphere is convex, so that is all the hidden-surface
    /// removal it needs, no depth buffer.
    #[allow(clippy::too_many_arguments)]
    pub fn new<T: bytemuck::Pod>(
        device: &Arc<Device>,
        name: &str,
        mesh: &SphereMesh,
        (vert, frag): (&[u32], &[u32]),
        textures: &[&Arc<Image>],
        sampler: Option<&Arc<Sampler>>,
        uniforms: &T,
        color_format: vk::Format,
    ) -> Result<Self> {
        // TRANSFER_DST too: `update_uniforms` writes it from a command buffer.
        let usage = vk::BufferUsageFlags::UNIFORM_BUFFER | vk::BufferUsageFlags::TRANSFER_DST;
        let ubo = Arc::new(Buffer::with_data(device, &format!("{name} globals"), usage, &[*uniforms])?);
        let stages = vk::ShaderStageFlags::VERTEX | vk::ShaderStageFlags::FRAGMENT;
        let mut bindings = vec![Binding::Uniform { buffer: ubo.clone(), stages }];
        for image in textures {
            let sampler = sampler.ok_or_else(|| Error::invalid("sphere pass", "textures need a sampler"))?;
            bindings.push(Binding::fragment_texture(image, sampler));
        }
        let set = DescriptorSet::new(device, name, &bindings)?;
        let set_layouts = [set.layout];
        let pipeline = GraphicsPipeline::new(
            device,
            &GraphicsDesc {
                vertex_layout: Some(mesh.layout),
                set_layouts: &set_layouts,
                cull_mode: vk::CullModeFlags::BACK,
                ..GraphicsDesc::new(name, vert, frag, color_format)
            },
        )?;
        let vertices = Buffer::with_data(
            device,
            &format!("{name} vertices"),
            vk::BufferUsageFlags::VERTEX_BUFFER,
            &mesh.vertices,
        )?;
        let indices =
            Buffer::with_data(device, &format!("{name} indices"), vk::BufferUsageFlags::INDEX_BUFFER, &mesh.indices)?;
        Ok(SpherePass {
            pipeline,
            set,
            uniforms: ubo,
            vertices,
            indices,
            index_count: mesh.indices.len() as u32,
            pipeline_name: name.to_string(),
            device: device.clone(),
        })
    }

    /// Replaces the vertex and index buffers with `mesh`'s (same vertex layout), keeping the
    /// pipeline: a finer or coarser tessellation. The GPU must be idle (the old buffers go).
    pub fn set_mesh(&mut self, mesh: &SphereMesh) -> Result<()> {
        let name = self.pipeline_name.clone();
        self.vertices = Buffer::with_data(
            &self.device,
            &format!("{name} vertices"),
            vk::BufferUsageFlags::VERTEX_BUFFER,
            &mesh.vertices,
        )?;
        self.indices = Buffer::with_data(
            &self.device,
            &format!("{name} indices"),
            vk::BufferUsageFlags::INDEX_BUFFER,
            &mesh.indices,
        )?;
        self.index_count = mesh.indices.len() as u32;
        Ok(())
    }

    /// Records, outside a render pass, the replacement of the uniform block by `uniforms`
    /// (the same type the pass was made with): [`update_uniforms`], with its two barriers.
    pub fn update_uniforms<T: bytemuck::Pod>(&self, cmd: vk::CommandBuffer, uniforms: &T) {
        update_uniforms(&self.device, cmd, &self.uniforms, uniforms);
    }

    /// Records the draw, inside a render pass whose colour format is the pass's.
    pub fn draw(&self, cmd: vk::CommandBuffer) {
        self.pipeline.bind(cmd, Some(self.set.set));
        crate::vulkan::commands::draw_indexed(&self.device, cmd, &self.vertices, &self.indices, self.index_count);
    }

    /// The clear colour the pass draws over: black space; alpha 0 only in float
    /// (`R32G32B32A32_SFLOAT`) targets, where alpha 1 then marks the pixels the sphere covers.
    pub fn clear_colour(format: vk::Format) -> [f32; 4] {
        [0.0, 0.0, 0.0, if format == vk::Format::R32G32B32A32_SFLOAT { 0.0 } else { 1.0 }]
    }

    /// Renders into `target` and returns the GPU milliseconds. The background is black space;
    /// its alpha is 0 only in float (`R32G32B32A32_SFLOAT`) targets, where alpha 1 then marks
    /// the pixels the sphere covers, for measurements against a CPU truth.
    pub fn render(&self, target: &OffscreenTarget, what: &str) -> Result<f64> {
        target.render(what, Self::clear_colour(target.color.desc.format), |cmd| {
            self.draw(cmd);
            Ok(())
        })
    }
}
