//! Graphics and compute pipelines, with their pipeline layouts.
//!
//! Pipelines use dynamic rendering (Vulkan 1.3): they name the attachment formats instead of a
//! `VkRenderPass`. Viewport and scissor are dynamic, so one pipeline serves any target size.

use std::sync::Arc;

use ash::vk;

use crate::error::{Result, VkContext};
use crate::geometry::vertex::VertexLayout;
use crate::vulkan::device::Device;

/// Creates a shader module from embedded SPIR-V words (see `parvo::vulkan::shaders`).
fn shader_module(device: &Device, name: &str, words: &[u32]) -> Result<vk::ShaderModule> {
    let info = vk::ShaderModuleCreateInfo::default().code(words);
    // SAFETY: `words` is SPIR-V compiled by build.rs; the module is destroyed after pipeline creation.
    let module = unsafe { device.raw.create_shader_module(&info, None) }.vk(format!("vkCreateShaderModule({name})"))?;
    device.note_created(1);
    Ok(module)
}

fn pipeline_layout(
    device: &Device,
    name: &str,
    set_layouts: &[vk::DescriptorSetLayout],
    push_constant_bytes: u32,
    push_stages: vk::ShaderStageFlags,
) -> Result<vk::PipelineLayout> {
    let ranges = [vk::PushConstantRange { stage_flags: push_stages, offset: 0, size: push_constant_bytes }];
    let info = vk::PipelineLayoutCreateInfo::default()
        .set_layouts(set_layouts)
        .push_constant_ranges(if push_constant_bytes > 0 { &ranges } else { &[] });
    // SAFETY: plain creation; destroyed by the owning pipeline's Drop.
    let layout =
        unsafe { device.raw.create_pipeline_layout(&info, None) }.vk(format!("vkCreatePipelineLayout({name})"))?;
    device.note_created(1);
    device.set_name(layout, name);
    Ok(layout)
}

/// What a graphics pipeline needs. Fields a lesson does not care about have defaults.
#[derive(Clone, Debug)]
pub struct GraphicsDesc<'a> {
    /// Debug name.
    pub name: &'a str,
    /// Vertex shader SPIR-V.
    pub vert: &'a [u32],
    /// Fragment shader SPIR-V.
    pub frag: &'a [u32],
    /// The vertex buffer's layout, one of the engine's ([`VertexLayout`]): the pipeline
    /// reads its bindings and attribute descriptions from it. `None`: no vertex buffer
    /// (full-screen triangles made in the shader), or the two fields below written by hand.
    pub vertex_layout: Option<VertexLayout>,
    /// Vertex buffer bindings written by hand (lesson 01, where the layout is the topic);
    /// empty when `vertex_layout` says it.
    pub vertex_bindings: &'a [vk::VertexInputBindingDescription],
    /// Vertex attributes written by hand: only those the shader reads.
    pub vertex_attributes: &'a [vk::VertexInputAttributeDescription],
    /// Descriptor set layouts, set 0 first.
    pub set_layouts: &'a [vk::DescriptorSetLayout],
    /// Size of the push-constant block, visible to vertex and fragment stages.
    pub push_constant_bytes: u32,
    /// Colour attachment format.
    pub color_format: vk::Format,
    /// Depth attachment format, if depth testing is on.
    pub depth_format: Option<vk::Format>,
    /// With depth testing on: whether passing fragments write their depth (on by default;
    /// off for something drawn first, under the rest, such as a panel grid's backdrop).
    pub depth_write: bool,
    /// Primitive topology.
    pub topology: vk::PrimitiveTopology,
    /// Which faces to cull (front faces are counter-clockwise).
    pub cull_mode: vk::CullModeFlags,
    /// Blend the fragment over what the attachment holds by its alpha ("over":
    /// `src·a + dst·(1 − a)`), as text drawn over a picture needs. Off: the fragment replaces it.
    pub alpha_blend: bool,
}

impl<'a> GraphicsDesc<'a> {
    /// A triangle-list pipeline with no vertex input, no depth and no culling.
    pub fn new(name: &'a str, vert: &'a [u32], frag: &'a [u32], color_format: vk::Format) -> Self {
        GraphicsDesc {
            name,
            vert,
            frag,
            vertex_layout: None,
            vertex_bindings: &[],
            vertex_attributes: &[],
            set_layouts: &[],
            push_constant_bytes: 0,
            color_format,
            depth_format: None,
            depth_write: true,
            topology: vk::PrimitiveTopology::TRIANGLE_LIST,
            cull_mode: vk::CullModeFlags::NONE,
            alpha_blend: false,
        }
    }
}

/// Push-constant stages used by every graphics pipeline.
pub const GRAPHICS_PUSH_STAGES: vk::ShaderStageFlags =
    vk::ShaderStageFlags::from_raw(vk::ShaderStageFlags::VERTEX.as_raw() | vk::ShaderStageFlags::FRAGMENT.as_raw());

/// A graphics pipeline and its layout.
pub struct GraphicsPipeline {
    /// The pipeline.
    pub raw: vk::Pipeline,
    /// Its layout (for binding descriptor sets and push constants).
    pub layout: vk::PipelineLayout,
    device: Arc<Device>,
}

impl GraphicsPipeline {
    /// Builds the pipeline.
    pub fn new(device: &Arc<Device>, desc: &GraphicsDesc<'_>) -> Result<Self> {
        let name = desc.name;
        let layout = pipeline_layout(device, name, desc.set_layouts, desc.push_constant_bytes, GRAPHICS_PUSH_STAGES)?;
        // From here on `pipeline` owns the layout, so an early return frees it.
        let mut pipeline = GraphicsPipeline { raw: vk::Pipeline::null(), layout, device: device.clone() };
        let vert = shader_module(device, name, desc.vert)?;
        let frag = match shader_module(device, name, desc.frag) {
            Ok(f) => f,
            Err(e) => {
                // SAFETY: unused module.
                unsafe { device.raw.destroy_shader_module(vert, None) };
                return Err(e);
            }
        };
        let stages = [
            vk::PipelineShaderStageCreateInfo::default().stage(vk::ShaderStageFlags::VERTEX).module(vert).name(c"main"),
            vk::PipelineShaderStageCreateInfo::default()
                .stage(vk::ShaderStageFlags::FRAGMENT)
                .module(frag)
                .name(c"main"),
        ];
        // The engine's layout, or the hand-written descriptions, never both: a layout replaces
        // both hand-written fields, so debug builds check that they are empty.
        debug_assert!(
            desc.vertex_layout.is_none() || (desc.vertex_bindings.is_empty() && desc.vertex_attributes.is_empty()),
            "{name}: a vertex layout and hand-written vertex descriptions"
        );
        let layout_bindings = desc.vertex_layout.map(|l| l.bindings());
        let layout_attributes = desc.vertex_layout.map(|l| l.descriptions());
        let vertex_input = vk::PipelineVertexInputStateCreateInfo::default()
            .vertex_binding_descriptions(layout_bindings.as_ref().map_or(desc.vertex_bindings, |b| &b[..]))
            .vertex_attribute_descriptions(layout_attributes.as_deref().unwrap_or(desc.vertex_attributes));
        let assembly = vk::PipelineInputAssemblyStateCreateInfo::default().topology(desc.topology);
        let viewport = vk::PipelineViewportStateCreateInfo::default().viewport_count(1).scissor_count(1);
        let raster = vk::PipelineRasterizationStateCreateInfo::default()
            .polygon_mode(vk::PolygonMode::FILL)
            .cull_mode(desc.cull_mode)
            .front_face(vk::FrontFace::COUNTER_CLOCKWISE)
            .line_width(1.0);
        let multisample =
            vk::PipelineMultisampleStateCreateInfo::default().rasterization_samples(vk::SampleCountFlags::TYPE_1);
        let depth = vk::PipelineDepthStencilStateCreateInfo::default()
            .depth_test_enable(desc.depth_format.is_some())
            .depth_write_enable(desc.depth_format.is_some() && desc.depth_write)
            .depth_compare_op(vk::CompareOp::LESS);
        let mut blend_attachment =
            vk::PipelineColorBlendAttachmentState::default().color_write_mask(vk::ColorComponentFlags::RGBA);
        if desc.alpha_blend {
            // Colour: src·a + dst·(1 − a). Alpha: the destination's alpha is kept (the
            // picture stays opaque where text is drawn over it).
            blend_attachment = blend_attachment
                .blend_enable(true)
                .src_color_blend_factor(vk::BlendFactor::SRC_ALPHA)
                .dst_color_blend_factor(vk::BlendFactor::ONE_MINUS_SRC_ALPHA)
                .color_blend_op(vk::BlendOp::ADD)
                .src_alpha_blend_factor(vk::BlendFactor::ZERO)
                .dst_alpha_blend_factor(vk::BlendFactor::ONE)
                .alpha_blend_op(vk::BlendOp::ADD);
        }
        let blend_attachments = [blend_attachment];
        let blend = vk::PipelineColorBlendStateCreateInfo::default().attachments(&blend_attachments);
        let dynamic_states = [vk::DynamicState::VIEWPORT, vk::DynamicState::SCISSOR];
        let dynamic = vk::PipelineDynamicStateCreateInfo::default().dynamic_states(&dynamic_states);
        let color_formats = [desc.color_format];
        let mut rendering = vk::PipelineRenderingCreateInfo::default()
            .color_attachment_formats(&color_formats)
            .depth_attachment_format(desc.depth_format.unwrap_or(vk::Format::UNDEFINED));
        let info = vk::GraphicsPipelineCreateInfo::default()
            .stages(&stages)
            .vertex_input_state(&vertex_input)
            .input_assembly_state(&assembly)
            .viewport_state(&viewport)
            .rasterization_state(&raster)
            .multisample_state(&multisample)
            .depth_stencil_state(&depth)
            .color_blend_state(&blend)
            .dynamic_state(&dynamic)
            .layout(layout)
            .push_next(&mut rendering);
        // SAFETY: every pointer in `info` refers to locals that live until the call returns.
        let created = unsafe { device.raw.create_graphics_pipelines(vk::PipelineCache::null(), &[info], None) };
        // SAFETY: modules are only needed during creation.
        unsafe {
            device.raw.destroy_shader_module(vert, None);
            device.raw.destroy_shader_module(frag, None);
        }
        pipeline.raw = created.map_err(|(_, r)| r).vk(format!("vkCreateGraphicsPipelines({name})"))?[0];
        device.note_created(1);
        device.set_name(pipeline.raw, name);
        Ok(pipeline)
    }

    /// Binds the pipeline and, if given, descriptor set 0.
    pub fn bind(&self, cmd: vk::CommandBuffer, set: Option<vk::DescriptorSet>) {
        // SAFETY: `cmd` is recording inside dynamic rendering with matching formats.
        unsafe {
            self.device.raw.cmd_bind_pipeline(cmd, vk::PipelineBindPoint::GRAPHICS, self.raw);
            if let Some(set) = set {
                self.device.raw.cmd_bind_descriptor_sets(
                    cmd,
                    vk::PipelineBindPoint::GRAPHICS,
                    self.layout,
                    0,
                    &[set],
                    &[],
                );
            }
        }
    }

    /// Binds descriptor set 0 alone, for the next draws with this (already bound) pipeline:
    /// switching materials need not bind the pipeline again.
    pub fn bind_set(&self, cmd: vk::CommandBuffer, set: vk::DescriptorSet) {
        // SAFETY: `cmd` is recording; the set's layout is compatible with this pipeline's.
        unsafe {
            self.device.raw.cmd_bind_descriptor_sets(cmd, vk::PipelineBindPoint::GRAPHICS, self.layout, 0, &[set], &[])
        };
    }

    /// Sets the push constants (vertex and fragment stages) from a plain-data struct.
    pub fn push<T: bytemuck::Pod>(&self, cmd: vk::CommandBuffer, value: &T) {
        // SAFETY: the layout declares a push range of at least size_of::<T>() for these stages.
        unsafe {
            self.device.raw.cmd_push_constants(cmd, self.layout, GRAPHICS_PUSH_STAGES, 0, bytemuck::bytes_of(value))
        };
    }
}

impl Drop for GraphicsPipeline {
    fn drop(&mut self) {
        // SAFETY: the GPU is idle; pipeline before its layout.
        unsafe {
            if self.raw != vk::Pipeline::null() {
                self.device.raw.destroy_pipeline(self.raw, None);
            }
            self.device.raw.destroy_pipeline_layout(self.layout, None);
        }
    }
}

/// A compute pipeline and its layout.
pub struct ComputePipeline {
    /// The pipeline.
    pub raw: vk::Pipeline,
    /// Its layout.
    pub layout: vk::PipelineLayout,
    device: Arc<Device>,
}

impl ComputePipeline {
    /// Builds a compute pipeline from SPIR-V, descriptor set layouts and a push-constant size.
    pub fn new(
        device: &Arc<Device>,
        name: &str,
        comp: &[u32],
        set_layouts: &[vk::DescriptorSetLayout],
        push_constant_bytes: u32,
    ) -> Result<Self> {
        let layout = pipeline_layout(device, name, set_layouts, push_constant_bytes, vk::ShaderStageFlags::COMPUTE)?;
        let mut pipeline = ComputePipeline { raw: vk::Pipeline::null(), layout, device: device.clone() };
        let module = shader_module(device, name, comp)?;
        let stage = vk::PipelineShaderStageCreateInfo::default()
            .stage(vk::ShaderStageFlags::COMPUTE)
            .module(module)
            .name(c"main");
        let info = vk::ComputePipelineCreateInfo::default().stage(stage).layout(layout);
        // SAFETY: `info` points at locals that outlive the call.
        let created = unsafe { device.raw.create_compute_pipelines(vk::PipelineCache::null(), &[info], None) };
        // SAFETY: only needed during creation.
        unsafe { device.raw.destroy_shader_module(module, None) };
        pipeline.raw = created.map_err(|(_, r)| r).vk(format!("vkCreateComputePipelines({name})"))?[0];
        device.note_created(1);
        device.set_name(pipeline.raw, name);
        Ok(pipeline)
    }

    /// Binds the pipeline and set 0, pushes constants and dispatches `groups` workgroups.
    pub fn dispatch<T: bytemuck::Pod>(
        &self,
        cmd: vk::CommandBuffer,
        set: vk::DescriptorSet,
        push: &T,
        groups: [u32; 3],
    ) {
        // SAFETY: `cmd` is recording outside a render pass; the layout matches the set and push size.
        unsafe {
            self.device.raw.cmd_bind_pipeline(cmd, vk::PipelineBindPoint::COMPUTE, self.raw);
            self.device.raw.cmd_bind_descriptor_sets(cmd, vk::PipelineBindPoint::COMPUTE, self.layout, 0, &[set], &[]);
            if std::mem::size_of::<T>() > 0 {
                self.device.raw.cmd_push_constants(
                    cmd,
                    self.layout,
                    vk::ShaderStageFlags::COMPUTE,
                    0,
                    bytemuck::bytes_of(push),
                );
            }
            self.device.raw.cmd_dispatch(cmd, groups[0], groups[1], groups[2]);
        }
    }
}

impl Drop for ComputePipeline {
    fn drop(&mut self) {
        // SAFETY: the GPU is idle; pipeline before its layout.
        unsafe {
            if self.raw != vk::Pipeline::null() {
                self.device.raw.destroy_pipeline(self.raw, None);
            }
            self.device.raw.destroy_pipeline_layout(self.layout, None);
        }
    }
}
