//! A descriptor set with its own layout and pool: the table of resources a shader reads.
//!
//! Binding `i` of the set is `bindings[i]`. Lessons that teach descriptors can still write
//! them by hand; the others describe what the shader reads in one line per resource.

use std::sync::Arc;

use ash::vk;

use crate::error::{Result, VkContext};
use crate::vulkan::buffer::Buffer;
use crate::vulkan::device::Device;
use crate::vulkan::image::Image;
use crate::vulkan::image_view::ImageView;
use crate::vulkan::sampler::Sampler;

/// One resource of a descriptor set, in binding order.
///
/// A binding holds its resources by `Arc`, and the [`DescriptorSet`] keeps its bindings, so
/// an image, view, sampler or buffer lives at least as long as every set that points at it:
/// no owner has to keep "unused" fields around only to make the drop order right.
#[derive(Clone)]
pub enum Binding {
    /// `uniform sampler2D/1D/3D`: the image's own view of every level and layer, plus a
    /// sampler, in `SHADER_READ_ONLY_OPTIMAL`.
    Texture {
        /// The image to sample (through its full view, [`Image::view`]).
        image: Arc<Image>,
        /// How to sample it.
        sampler: Arc<Sampler>,
        /// Shader stages that read it.
        stages: vk::ShaderStageFlags,
    },
    /// `uniform sampler2D` through an extra view (a swizzle, one mip level), plus a sampler.
    TextureView {
        /// The view to sample; it keeps its image alive.
        view: Arc<ImageView>,
        /// How to sample it.
        sampler: Arc<Sampler>,
        /// Shader stages that read it.
        stages: vk::ShaderStageFlags,
    },
    /// `uniform Block { ... }`.
    Uniform {
        /// The whole buffer is bound.
        buffer: Arc<Buffer>,
        /// Shader stages that read it.
        stages: vk::ShaderStageFlags,
    },
    /// `buffer Block { ... }` (read/write from compute or fragment shaders).
    Storage {
        /// The whole buffer is bound.
        buffer: Arc<Buffer>,
        /// Shader stages that access it.
        stages: vk::ShaderStageFlags,
    },
    /// `image2D` for compute writes, in `GENERAL` layout.
    StorageImage {
        /// The image, through its full view, in `GENERAL` layout.
        image: Arc<Image>,
        /// Shader stages that access it.
        stages: vk::ShaderStageFlags,
    },
}

impl Binding {
    /// A texture read by the fragment shader: the most common binding.
    pub fn fragment_texture(image: &Arc<Image>, sampler: &Arc<Sampler>) -> Self {
        Binding::Texture { image: image.clone(), sampler: sampler.clone(), stages: vk::ShaderStageFlags::FRAGMENT }
    }

    fn ty(&self) -> vk::DescriptorType {
        match self {
            Binding::Texture { .. } | Binding::TextureView { .. } => vk::DescriptorType::COMBINED_IMAGE_SAMPLER,
            Binding::Uniform { .. } => vk::DescriptorType::UNIFORM_BUFFER,
            Binding::Storage { .. } => vk::DescriptorType::STORAGE_BUFFER,
            Binding::StorageImage { .. } => vk::DescriptorType::STORAGE_IMAGE,
        }
    }

    fn stages(&self) -> vk::ShaderStageFlags {
        match *self {
            Binding::Texture { stages, .. }
            | Binding::TextureView { stages, .. }
            | Binding::Uniform { stages, .. }
            | Binding::Storage { stages, .. }
            | Binding::StorageImage { stages, .. } => stages,
        }
    }

    fn image_info(&self) -> vk::DescriptorImageInfo {
        let sampled = vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL;
        match self {
            Binding::Texture { image, sampler, .. } => {
                vk::DescriptorImageInfo { sampler: sampler.raw, image_view: image.view, image_layout: sampled }
            }
            Binding::TextureView { view, sampler, .. } => {
                vk::DescriptorImageInfo { sampler: sampler.raw, image_view: view.raw, image_layout: sampled }
            }
            Binding::StorageImage { image, .. } => vk::DescriptorImageInfo {
                sampler: vk::Sampler::null(),
                image_view: image.view,
                image_layout: vk::ImageLayout::GENERAL,
            },
            _ => vk::DescriptorImageInfo::default(),
        }
    }

    fn buffer_info(&self) -> vk::DescriptorBufferInfo {
        match self {
            Binding::Uniform { buffer, .. } | Binding::Storage { buffer, .. } => {
                vk::DescriptorBufferInfo { buffer: buffer.raw, offset: 0, range: vk::WHOLE_SIZE }
            }
            _ => vk::DescriptorBufferInfo::default(),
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
    // The resources the set points at, kept alive until the set is destroyed (they drop
    // after `Drop::drop` has freed the pool).
    _bindings: Vec<Binding>,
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
            _bindings: bindings.to_vec(),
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

        let image_infos: Vec<[vk::DescriptorImageInfo; 1]> = bindings.iter().map(|b| [b.image_info()]).collect();
        let buffer_infos: Vec<[vk::DescriptorBufferInfo; 1]> = bindings.iter().map(|b| [b.buffer_info()]).collect();
        let writes: Vec<vk::WriteDescriptorSet> = bindings
            .iter()
            .enumerate()
            .map(|(i, b)| {
                let w =
                    vk::WriteDescriptorSet::default().dst_set(out.set).dst_binding(i as u32).descriptor_type(b.ty());
                match b {
                    Binding::Texture { .. } | Binding::TextureView { .. } | Binding::StorageImage { .. } => {
                        w.image_info(&image_infos[i])
                    }
                    _ => w.buffer_info(&buffer_infos[i]),
                }
            })
            .collect();
        // SAFETY: every write refers to live handles (kept alive by `_bindings`) and to the
        // infos above.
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
