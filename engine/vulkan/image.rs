//! A `VkImage` (1D, 2D or 3D, with mip levels and array layers), its memory and a view of all
//! of it, plus the layout-transition barrier every lesson writes out.

use std::sync::Arc;

use ash::vk;
use gpu_allocator::vulkan::{Allocation, AllocationCreateDesc, AllocationScheme};
use gpu_allocator::MemoryLocation;

use crate::error::{Error, Result, VkContext};
use crate::vulkan::buffer::Buffer;
use crate::vulkan::device::Device;

/// What to create.
#[derive(Clone, Debug)]
pub struct ImageDesc {
    /// Debug name (shown by validation messages and RenderDoc).
    pub name: String,
    /// 1D, 2D or 3D.
    pub dimension: vk::ImageType,
    /// Width, height (1 for 1D) and depth (1 unless 3D), in texels.
    pub extent: vk::Extent3D,
    /// Texel format.
    pub format: vk::Format,
    /// Number of mip levels (1 = no chain).
    pub mip_levels: u32,
    /// Number of array layers.
    pub layers: u32,
    /// How the image will be used.
    pub usage: vk::ImageUsageFlags,
}

impl ImageDesc {
    /// A 2D, one-level, one-layer image.
    pub fn new_2d(name: &str, width: u32, height: u32, format: vk::Format, usage: vk::ImageUsageFlags) -> Self {
        ImageDesc {
            name: name.into(),
            dimension: vk::ImageType::TYPE_2D,
            extent: vk::Extent3D { width, height, depth: 1 },
            format,
            mip_levels: 1,
            layers: 1,
            usage,
        }
    }

    /// The aspect implied by the format (depth formats are depth, the rest colour).
    pub fn aspect(&self) -> vk::ImageAspectFlags {
        aspect_of(self.format)
    }
}

/// Depth for depth formats, colour otherwise.
pub fn aspect_of(format: vk::Format) -> vk::ImageAspectFlags {
    match format {
        vk::Format::D16_UNORM | vk::Format::D32_SFLOAT | vk::Format::X8_D24_UNORM_PACK32 => vk::ImageAspectFlags::DEPTH,
        vk::Format::D24_UNORM_S8_UINT | vk::Format::D32_SFLOAT_S8_UINT | vk::Format::D16_UNORM_S8_UINT => {
            vk::ImageAspectFlags::DEPTH | vk::ImageAspectFlags::STENCIL
        }
        _ => vk::ImageAspectFlags::COLOR,
    }
}

/// Bytes per texel of the uncompressed formats parvo uploads or reads back.
pub fn texel_size(format: vk::Format) -> Option<u32> {
    Some(match format {
        vk::Format::R8_UNORM | vk::Format::R8_SRGB => 1,
        vk::Format::R8G8_UNORM | vk::Format::R16_SFLOAT => 2,
        vk::Format::R8G8B8A8_UNORM
        | vk::Format::R8G8B8A8_SRGB
        | vk::Format::B8G8R8A8_UNORM
        | vk::Format::B8G8R8A8_SRGB => 4,
        vk::Format::R32_SFLOAT | vk::Format::D32_SFLOAT => 4,
        vk::Format::R16G16B16A16_SFLOAT | vk::Format::R32G32_SFLOAT => 8,
        vk::Format::R32G32B32A32_SFLOAT => 16,
        _ => return None,
    })
}

/// An image, its memory and a view of every level and layer. Freed on `Drop`.
pub struct Image {
    /// The image handle.
    pub raw: vk::Image,
    /// A view of all mip levels and layers (`TYPE_1D`/`2D`/`3D` or an array type).
    pub view: vk::ImageView,
    /// What it was created with.
    pub desc: ImageDesc,
    /// Bytes of device memory the driver asked for (all levels).
    pub memory_bytes: u64,
    allocation: Option<Allocation>,
    device: Arc<Device>,
}

impl Image {
    /// Creates the image in device-local memory, with a full view.
    pub fn new(device: &Arc<Device>, desc: ImageDesc) -> Result<Self> {
        let e = desc.extent;
        let name = &desc.name;
        let limit = match desc.dimension {
            vk::ImageType::TYPE_1D => device.limits().max_image_dimension1_d,
            vk::ImageType::TYPE_3D => device.limits().max_image_dimension3_d,
            _ => device.limits().max_image_dimension2_d,
        };
        if e.width == 0 || e.height == 0 || e.depth == 0 || e.width.max(e.height).max(e.depth) > limit {
            return Err(Error::invalid(
                format!("size of image {name}"),
                format!(
                    "{}x{}x{} must be between 1 and {limit} in every dimension on {}",
                    e.width,
                    e.height,
                    e.depth,
                    device.name()
                ),
            ));
        }
        let max_levels = 32 - e.width.max(e.height).max(e.depth).leading_zeros();
        if desc.mip_levels == 0 || desc.mip_levels > max_levels || desc.layers == 0 {
            return Err(Error::invalid(
                format!("mip levels of image {name}"),
                format!(
                    "{} levels for {}x{}x{}: must be 1..={max_levels}; layers must be >= 1",
                    desc.mip_levels, e.width, e.height, e.depth
                ),
            ));
        }
        let info = vk::ImageCreateInfo::default()
            .image_type(desc.dimension)
            .format(desc.format)
            .extent(e)
            .mip_levels(desc.mip_levels)
            .array_layers(desc.layers)
            .samples(vk::SampleCountFlags::TYPE_1)
            .tiling(vk::ImageTiling::OPTIMAL)
            .usage(desc.usage)
            .sharing_mode(vk::SharingMode::EXCLUSIVE)
            .initial_layout(vk::ImageLayout::UNDEFINED);
        // SAFETY: plain creation; the format/usage pair is checked by the driver (an error, not UB).
        let raw = unsafe { device.raw.create_image(&info, None) }.map_err(|result| match result {
            vk::Result::ERROR_FORMAT_NOT_SUPPORTED => Error::Unsupported {
                what: format!("format {:?} with usage {:?} (image {name})", desc.format, desc.usage),
                device: device.name(),
                fix: "choose another format, or another device with --device".into(),
            },
            result => Error::Vulkan { call: format!("vkCreateImage({name})"), result },
        })?;
        device.note_created(1);
        device.set_name(raw, name);
        // SAFETY: `raw` is a live image of this device.
        let requirements = unsafe { device.raw.get_image_memory_requirements(raw) };
        let allocation = match device.allocator().allocate(&AllocationCreateDesc {
            name,
            requirements,
            location: MemoryLocation::GpuOnly,
            linear: false,
            allocation_scheme: AllocationScheme::GpuAllocatorManaged,
        }) {
            Ok(a) => {
                device.note_allocation();
                a
            }
            Err(source) => {
                // SAFETY: the image was never used.
                unsafe { device.raw.destroy_image(raw, None) };
                return Err(Error::Allocation { what: format!("image {name}"), source });
            }
        };
        let mut image = Image {
            raw,
            view: vk::ImageView::null(),
            memory_bytes: requirements.size,
            desc,
            allocation: Some(allocation),
            device: device.clone(),
        };
        let alloc = image.allocation.as_ref().ok_or_else(|| Error::invalid("image", "allocation missing"))?;
        // SAFETY: memory and offset come from an allocation made for these requirements.
        unsafe { device.raw.bind_image_memory(raw, alloc.memory(), alloc.offset()) }
            .vk(format!("vkBindImageMemory({})", image.desc.name))?;
        let view_type = match (image.desc.dimension, image.desc.layers) {
            (vk::ImageType::TYPE_1D, 1) => vk::ImageViewType::TYPE_1D,
            (vk::ImageType::TYPE_1D, _) => vk::ImageViewType::TYPE_1D_ARRAY,
            (vk::ImageType::TYPE_3D, _) => vk::ImageViewType::TYPE_3D,
            (_, 1) => vk::ImageViewType::TYPE_2D,
            _ => vk::ImageViewType::TYPE_2D_ARRAY,
        };
        image.view =
            image.create_view(view_type, vk::ComponentMapping::default(), &format!("{} view", image.desc.name))?;
        Ok(image)
    }

    /// Every level and layer of the image.
    pub fn full_range(&self) -> vk::ImageSubresourceRange {
        vk::ImageSubresourceRange {
            aspect_mask: self.desc.aspect(),
            base_mip_level: 0,
            level_count: self.desc.mip_levels,
            base_array_layer: 0,
            layer_count: self.desc.layers,
        }
    }

    /// One mip level, all layers.
    pub fn level_range(&self, level: u32) -> vk::ImageSubresourceRange {
        vk::ImageSubresourceRange { base_mip_level: level, level_count: 1, ..self.full_range() }
    }

    /// Size of mip level `level`: each dimension halves and is clamped at 1.
    pub fn level_extent(&self, level: u32) -> vk::Extent3D {
        let e = self.desc.extent;
        vk::Extent3D {
            width: (e.width >> level).max(1),
            height: (e.height >> level).max(1),
            depth: (e.depth >> level).max(1),
        }
    }

    /// Creates an extra view with a component swizzle (e.g. an R8 texture read as luminance).
    /// [`ImageView`](crate::vulkan::image_view::ImageView) owns it and destroys it with
    /// [`Image::destroy_view`] while the image is still alive.
    pub(crate) fn create_view(
        &self,
        ty: vk::ImageViewType,
        components: vk::ComponentMapping,
        name: &str,
    ) -> Result<vk::ImageView> {
        let info = vk::ImageViewCreateInfo::default()
            .image(self.raw)
            .view_type(ty)
            .format(self.desc.format)
            .components(components)
            .subresource_range(self.full_range());
        // SAFETY: the image is live and the range lies inside it.
        let view =
            unsafe { self.device.raw.create_image_view(&info, None) }.vk(format!("vkCreateImageView({name})"))?;
        self.device.note_created(1);
        self.device.set_name(view, name);
        Ok(view)
    }

    /// Destroys a view made by [`Image::create_view`].
    pub(crate) fn destroy_view(&self, view: vk::ImageView) {
        // SAFETY: the caller promises the view is no longer in use (the GPU is idle).
        unsafe { self.device.raw.destroy_image_view(view, None) };
    }

    /// Records a layout transition with a full pipeline barrier (synchronization2).
    ///
    /// `src` is the stage and access that last touched the image and must finish first;
    /// `dst` is the stage and access that will use it next and must wait. Lessons spell out
    /// both, with a comment saying why, at every call.
    pub fn barrier(
        &self,
        cmd: vk::CommandBuffer,
        range: vk::ImageSubresourceRange,
        (old, new): (vk::ImageLayout, vk::ImageLayout),
        src: (vk::PipelineStageFlags2, vk::AccessFlags2),
        dst: (vk::PipelineStageFlags2, vk::AccessFlags2),
    ) {
        image_barrier(&self.device, cmd, self.raw, range, (old, new), src, dst);
    }

    /// The barrier before the first copy into a new image: nothing has touched it, so its
    /// contents are discarded (`UNDEFINED`) and the copy waits for nothing but the layout change.
    pub fn begin_copies(&self, cmd: vk::CommandBuffer) {
        self.barrier(
            cmd,
            self.full_range(),
            (vk::ImageLayout::UNDEFINED, vk::ImageLayout::TRANSFER_DST_OPTIMAL),
            (vk::PipelineStageFlags2::NONE, vk::AccessFlags2::NONE),
            (vk::PipelineStageFlags2::COPY, vk::AccessFlags2::TRANSFER_WRITE),
        );
    }

    /// The barrier after the last copy into a texture: fragment (and compute) shaders read it
    /// next, so the copies' writes must be visible to their sampled reads.
    pub fn copies_done_for_sampling(&self, cmd: vk::CommandBuffer) {
        self.barrier(
            cmd,
            self.full_range(),
            (vk::ImageLayout::TRANSFER_DST_OPTIMAL, vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL),
            (vk::PipelineStageFlags2::COPY, vk::AccessFlags2::TRANSFER_WRITE),
            (
                vk::PipelineStageFlags2::FRAGMENT_SHADER | vk::PipelineStageFlags2::COMPUTE_SHADER,
                vk::AccessFlags2::SHADER_SAMPLED_READ,
            ),
        );
    }

    /// Copies `regions` of `staging` (rows tightly packed) into the image, which is in
    /// `TRANSFER_DST_OPTIMAL` (after [`Image::begin_copies`]). Each region is checked first:
    /// it must lie inside its mip level and layers, and its bytes inside the buffer, so a wrong
    /// size from a caller is an error here, never a read or write out of bounds on the GPU.
    pub(crate) fn copy_from_buffer(
        &self,
        cmd: vk::CommandBuffer,
        staging: &Buffer,
        regions: &[vk::BufferImageCopy],
    ) -> Result<()> {
        let texel = texel_size(self.desc.format)
            .ok_or_else(|| Error::invalid(format!("copy into {}", self.desc.name), "a format parvo cannot size"))?;
        for r in regions {
            let (s, o, e) = (r.image_subresource, r.image_offset, r.image_extent);
            let level = self.level_extent(s.mip_level.min(self.desc.mip_levels.saturating_sub(1)));
            let inside =
                |offset: i32, len: u32, limit: u32| offset >= 0 && offset as u64 + u64::from(len) <= u64::from(limit);
            let bytes = u64::from(e.width)
                * u64::from(e.height)
                * u64::from(e.depth)
                * u64::from(s.layer_count)
                * u64::from(texel);
            let fits = s.mip_level < self.desc.mip_levels
                && u64::from(s.base_array_layer) + u64::from(s.layer_count) <= u64::from(self.desc.layers)
                && inside(o.x, e.width, level.width)
                && inside(o.y, e.height, level.height)
                && inside(o.z, e.depth, level.depth)
                && r.buffer_offset + bytes <= staging.size;
            if !fits {
                return Err(Error::invalid(
                    format!("copy into {}", self.desc.name),
                    format!(
                        "region {r:?} lies outside level {} or the {}-byte staging buffer",
                        s.mip_level, staging.size
                    ),
                ));
            }
        }
        if regions.is_empty() {
            return Ok(());
        }
        // SAFETY: `cmd` is recording, the image and buffer are live, the image is in
        // TRANSFER_DST_OPTIMAL (the callers' barrier) and every region was checked above to lie
        // inside both.
        unsafe {
            self.device.raw.cmd_copy_buffer_to_image(
                cmd,
                staging.raw,
                self.raw,
                vk::ImageLayout::TRANSFER_DST_OPTIMAL,
                regions,
            )
        };
        Ok(())
    }
}

/// A layout transition on any image (also one not owned by an [`Image`]).
pub fn image_barrier(
    device: &Device,
    cmd: vk::CommandBuffer,
    image: vk::Image,
    range: vk::ImageSubresourceRange,
    (old, new): (vk::ImageLayout, vk::ImageLayout),
    src: (vk::PipelineStageFlags2, vk::AccessFlags2),
    dst: (vk::PipelineStageFlags2, vk::AccessFlags2),
) {
    let barrier = [vk::ImageMemoryBarrier2::default()
        .image(image)
        .subresource_range(range)
        .old_layout(old)
        .new_layout(new)
        .src_stage_mask(src.0)
        .src_access_mask(src.1)
        .dst_stage_mask(dst.0)
        .dst_access_mask(dst.1)];
    let dep = vk::DependencyInfo::default().image_memory_barriers(&barrier);
    // SAFETY: `cmd` is recording and `image` is live; the barrier only orders work.
    unsafe { device.raw.cmd_pipeline_barrier2(cmd, &dep) };
}

impl Drop for Image {
    fn drop(&mut self) {
        // SAFETY: the GPU is idle (submit_once waits); view, then image, then memory.
        unsafe {
            self.device.raw.destroy_image_view(self.view, None);
            self.device.raw.destroy_image(self.raw, None);
        }
        if let Some(a) = self.allocation.take() {
            let _ = self.device.allocator().free(a);
        }
    }
}

#[cfg(all(test, feature = "report"))]
mod tests {
    use ash::vk;
    use gpu_allocator::MemoryLocation;

    use super::{Image, ImageDesc};
    use crate::measure::screenshot::{assert_clean, lavapipe};
    use crate::vulkan::buffer::Buffer;

    /// A region that would read past the staging buffer or write past the level is refused
    /// before anything is recorded; one that fits is copied.
    #[test]
    fn copies_outside_the_level_or_the_buffer_are_errors() {
        let device = lavapipe();
        let usage = vk::ImageUsageFlags::TRANSFER_DST | vk::ImageUsageFlags::SAMPLED;
        let image = Image::new(&device, ImageDesc::new_2d("copy check", 8, 8, vk::Format::R8G8B8A8_UNORM, usage))
            .expect("image");
        let staging =
            Buffer::new(&device, "copy check", 8 * 8 * 4, vk::BufferUsageFlags::TRANSFER_SRC, MemoryLocation::CpuToGpu)
                .expect("buffer");
        let region = |offset: u64, x: i32, width: u32| {
            vk::BufferImageCopy::default()
                .buffer_offset(offset)
                .image_subresource(vk::ImageSubresourceLayers {
                    aspect_mask: vk::ImageAspectFlags::COLOR,
                    mip_level: 0,
                    base_array_layer: 0,
                    layer_count: 1,
                })
                .image_offset(vk::Offset3D { x, y: 0, z: 0 })
                .image_extent(vk::Extent3D { width, height: 8, depth: 1 })
        };
        let copy = |r: vk::BufferImageCopy| {
            device.submit_once("copy check", |cmd| {
                image.begin_copies(cmd);
                image.copy_from_buffer(cmd, &staging, &[r])?;
                image.copies_done_for_sampling(cmd);
                Ok(())
            })
        };
        let past_the_buffer = copy(region(4, 0, 8)).expect_err("4 bytes past the buffer's end");
        assert!(past_the_buffer.to_string().contains("copy check"), "{past_the_buffer}");
        assert!(copy(region(0, 1, 8)).is_err(), "one texel past the level's right edge");
        copy(region(0, 0, 8)).expect("the whole level fits");
        assert_clean(&device);
    }
}
