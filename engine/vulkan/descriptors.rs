//! A descriptor set with its own layout and pool: the table of resources a shader reads.
//!
//! Binding `i` of the set is `bindings[i]`. Lessons that teach descriptors can still write
//! them by hand; the others describe what the shader reads in one line per resource.

use std::sync::Arc;

use ash::vk;

use crate::error::{Result, VkContext};
use crate::vulkan::device::Device;

/// One resource of a descriptor set, in binding order.
#[derive(Clone, Copy, Debug)]
pub enum Binding {
    /// `uniform sampler2D/1D/3D` (an image view plus a sampler), in `SHADER_READ_ONLY_OPTIMAL`.
    Texture {
        /// The image view to sample.
        view: vk::ImageView,
        /// How to sample it.
        sampler: vk::Sampler,
        /// Shader stages that read it.
        stages: vk::ShaderStageFlags,
    },
    /// `uniform Block { ... }`.
    Uniform {
        /// The whole buffer is bound.
        buffer: vk::Buffer,
        /// Shader stages that read it.
        stages: vk::ShaderStageFlags,
    },
    /// `buffer Block { ... }` (read/write from compute or fragment shaders).
    Storage {
        /// The whole buffer is bound.
        buffer: vk::Buffer,
        /// Shader stages that access it.
        stages: vk::ShaderStageFlags,
    },
    /// `image2D` for compute writes, in `GENERAL` layout.
    StorageImage {
        /// The image view, in `GENERAL` layout.
        view: vk::ImageView,
        /// Shader stages that access it.
        stages: vk::ShaderStageFlags,
    },
}

impl Binding {
    fn ty(&self) -> vk::DescriptorType {
        match self {
            Binding::Texture { .. } => vk::DescriptorType::COMBINED_IMAGE_SAMPLER,
            Binding::Uniform { .. } => vk::DescriptorType::UNIFORM_BUFFER,
            Binding::Storage { .. } => vk::DescriptorType::STORAGE_BUFFER,
            Binding::StorageImage { .. } => vk::DescriptorType::STORAGE_IMAGE,
        }
    }
    fn stages(&self) -> vk::ShaderStageFlags {
        match *self {
            Binding::Texture { stages, .. }
            | Binding::Uniform { stages, .. }
            | Binding::Storage { stages, .. }
            | Binding::StorageImage { stages, .. } => stages,
        }
    }
}

/// A descriptor set layout, the pool it came from and the set itself.
pub struct DescriptorSet {
    /// The layout, for pipeline layouts.
    pub layout: vk::DescriptorSetLayout,
    /// The set, for `vkCmdBindDescriptorSets`.
    pub set: vk::DescriptorSet,
    pool: vk::DescriptorPool,
    device: Arc<Device>,
}

impl DescriptorSet {
    /// Creates a layout for `bindings`, allocates one set and writes every binding.
    pub fn new(device: &Arc<Device>, name: &str, bindings: &[Binding]) -> Result<Self> {
        let layout_bindings: Vec<vk::DescriptorSetLayoutBinding> = bindings
            .iter()
            .enumerate()
            .map(|(i, b)| {
                vk::DescriptorSetLayoutBinding::default()
                    .binding(i as u32)
                    .descriptor_type(b.ty())
                    .descriptor_count(1)
                    .stage_flags(b.stages())
            })
            .collect();
        let info = vk::DescriptorSetLayoutCreateInfo::default().bindings(&layout_bindings);
        // SAFETY: plain creation; destroyed in Drop.
        let layout = unsafe { device.raw.create_descriptor_set_layout(&info, None) }
            .vk(format!("vkCreateDescriptorSetLayout({name})"))?;
        device.note_created(1);
        device.set_name(layout, name);
        // The pool holds exactly this one set.
        let sizes: Vec<vk::DescriptorPoolSize> =
            bindings.iter().map(|b| vk::DescriptorPoolSize { ty: b.ty(), descriptor_count: 1 }).collect();
        let pool_info = vk::DescriptorPoolCreateInfo::default().max_sets(1).pool_sizes(&sizes);
        let sizes_or_dummy = if sizes.is_empty() { None } else { Some(pool_info) };
        let mut out = DescriptorSet {
            layout,
            set: vk::DescriptorSet::null(),
            pool: vk::DescriptorPool::null(),
            device: device.clone(),
        };
        let Some(pool_info) = sizes_or_dummy else { return Ok(out) };
        // SAFETY: plain creation; destroyed in Drop.
        out.pool = unsafe { device.raw.create_descriptor_pool(&pool_info, None) }
            .vk(format!("vkCreateDescriptorPool({name})"))?;
        device.note_created(1);
        let layouts = [layout];
        let alloc = vk::DescriptorSetAllocateInfo::default().descriptor_pool(out.pool).set_layouts(&layouts);
        // SAFETY: the pool was sized for exactly this layout.
        out.set =
            unsafe { device.raw.allocate_descriptor_sets(&alloc) }.vk(format!("vkAllocateDescriptorSets({name})"))?[0];
        device.note_created(1);
        device.set_name(out.set, name);

        let image_infos: Vec<[vk::DescriptorImageInfo; 1]> = bindings
            .iter()
            .map(|b| match *b {
                Binding::Texture { view, sampler, .. } => [vk::DescriptorImageInfo {
                    sampler,
                    image_view: view,
                    image_layout: vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
                }],
                Binding::StorageImage { view, .. } => [vk::DescriptorImageInfo {
                    sampler: vk::Sampler::null(),
                    image_view: view,
                    image_layout: vk::ImageLayout::GENERAL,
                }],
                _ => [vk::DescriptorImageInfo::default()],
            })
            .collect();
        let buffer_infos: Vec<[vk::DescriptorBufferInfo; 1]> = bindings
            .iter()
            .map(|b| match *b {
                Binding::Uniform { buffer, .. } | Binding::Storage { buffer, .. } => {
                    [vk::DescriptorBufferInfo { buffer, offset: 0, range: vk::WHOLE_SIZE }]
                }
                _ => [vk::DescriptorBufferInfo::default()],
            })
            .collect();
        let writes: Vec<vk::WriteDescriptorSet> = bindings
            .iter()
            .enumerate()
            .map(|(i, b)| {
                let w =
                    vk::WriteDescriptorSet::default().dst_set(out.set).dst_binding(i as u32).descriptor_type(b.ty());
                match b {
                    Binding::Texture { .. } | Binding::StorageImage { .. } => w.image_info(&image_infos[i]),
                    _ => w.buffer_info(&buffer_infos[i]),
                }
            })
            .collect();
        // SAFETY: every write refers to live handles supplied by the caller and to the infos above.
        unsafe { device.raw.update_descriptor_sets(&writes, &[]) };
        Ok(out)
    }
}

impl Drop for DescriptorSet {
    fn drop(&mut self) {
        // SAFETY: the GPU is idle; destroying the pool frees the set.
        unsafe {
            if self.pool != vk::DescriptorPool::null() {
                self.device.raw.destroy_descriptor_pool(self.pool, None);
            }
            self.device.raw.destroy_descriptor_set_layout(self.layout, None);
        }
    }
}
