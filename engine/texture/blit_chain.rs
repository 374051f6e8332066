//! The classic GPU way to fill a mip chain: level `i` is a linearly filtered `vkCmdBlitImage`
//! of level `i − 1`, with the barriers that move each level from "written" to "read" in
//! between. Lesson 06 teaches it; the filtering report measures it against the exact CPU
//! filter ([`crate::texture::mip_chain::MipChain`]); tests check its hard cases.
//!
//! One bilinear sample per destination texel is exact for even sizes (it is the 2×2 box),
//! but for odd sizes some source texels get no weight: a one-texel line in a 255-wide image
//! can vanish or come out far too bright in the small levels (`docs/sampling.md`). sRGB
//! formats are filtered in linear light by the blit itself.

use std::sync::Arc;

use ash::vk;

use crate::error::Result;
use crate::texture::mip_chain;
use crate::vulkan::device::Device;
use crate::vulkan::image::{Image, ImageDesc};

/// Records the classic mip-generation loop: level `i` is a linearly filtered blit of level
/// `i − 1`, for every level of `image`. On entry every level is in `TRANSFER_DST_OPTIMAL`
/// with level 0 written (by a copy); on exit every level is in `SHADER_READ_ONLY_OPTIMAL`.
///
/// One bilinear sample per destination texel: exact for even sizes (the 2×2 box), but for
/// odd sizes some source texels get no weight (see the tests and `docs/sampling.md`).
pub fn record_blit_chain(device: &Device, cmd: vk::CommandBuffer, image: &Arc<Image>) {
    let levels = image.desc.mip_levels;
    let transfer = vk::PipelineStageFlags2::COPY | vk::PipelineStageFlags2::BLIT;
    let shaders = vk::PipelineStageFlags2::FRAGMENT_SHADER | vk::PipelineStageFlags2::COMPUTE_SHADER;
    let corner = |e: vk::Extent3D| vk::Offset3D { x: e.width as i32, y: e.height as i32, z: e.depth as i32 };
    let layers = |level: u32| vk::ImageSubresourceLayers {
        aspect_mask: vk::ImageAspectFlags::COLOR,
        mip_level: level,
        base_array_layer: 0,
        layer_count: image.desc.layers,
    };
    for i in 1..levels {
        // Level i−1 was just written (the upload's copy for level 0, the previous blit
        // otherwise): those writes must finish before the blit reads it, and it becomes a
        // transfer source.
        image.barrier(
            cmd,
            image.level_range(i - 1),
            (vk::ImageLayout::TRANSFER_DST_OPTIMAL, vk::ImageLayout::TRANSFER_SRC_OPTIMAL),
            (transfer, vk::AccessFlags2::TRANSFER_WRITE),
            (vk::PipelineStageFlags2::BLIT, vk::AccessFlags2::TRANSFER_READ),
        );
        let blit = vk::ImageBlit {
            src_subresource: layers(i - 1),
            src_offsets: [vk::Offset3D::default(), corner(image.level_extent(i - 1))],
            dst_subresource: layers(i),
            dst_offsets: [vk::Offset3D::default(), corner(image.level_extent(i))],
        };
        // SAFETY: level i−1 is TRANSFER_SRC_OPTIMAL and level i TRANSFER_DST_OPTIMAL (set by
        // the upload); both regions lie inside their levels; the format supports linear
        // blits (checked by [`mip_chain::check_blit_support`] before recording).
        unsafe {
            device.raw.cmd_blit_image(
                cmd,
                image.raw,
                vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
                image.raw,
                vk::ImageLayout::TRANSFER_DST_OPTIMAL,
                &[blit],
                vk::Filter::LINEAR,
            )
        };
        // Level i−1 is final: the blit's read must finish before anything reuses it, and
        // shaders will sample it.
        image.barrier(
            cmd,
            image.level_range(i - 1),
            (vk::ImageLayout::TRANSFER_SRC_OPTIMAL, vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL),
            (vk::PipelineStageFlags2::BLIT, vk::AccessFlags2::TRANSFER_READ),
            (shaders, vk::AccessFlags2::SHADER_SAMPLED_READ),
        );
    }
    // The last level was only written (by the last blit, or by the upload if there is one
    // level): make those writes visible to the shaders' sampled reads.
    image.barrier(
        cmd,
        image.level_range(levels - 1),
        (vk::ImageLayout::TRANSFER_DST_OPTIMAL, vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL),
        (transfer, vk::AccessFlags2::TRANSFER_WRITE),
        (shaders, vk::AccessFlags2::SHADER_SAMPLED_READ),
    );
}

/// Uploads level 0 (`width`×`height` RGBA8 bytes) of a texture with a full chain and fills the
/// rest with [`record_blit_chain`]. Checks first that `format` allows linear blits.
pub fn upload_with_blits(
    device: &Arc<Device>,
    name: &str,
    level0: &[u8],
    (width, height): (u32, u32),
    format: vk::Format,
) -> Result<Arc<Image>> {
    mip_chain::check_blit_support(device, format)?;
    let desc = ImageDesc {
        mip_levels: mip_chain::level_count(width, height, 1),
        ..ImageDesc::new_2d(name, width, height, format, vk::ImageUsageFlags::TRANSFER_SRC)
    };
    // Only level 0 is given: `upload` leaves every level in TRANSFER_DST_OPTIMAL for us.
    let image = crate::texture::upload(device, desc, &[level0])?;
    device.submit_once(&format!("mip chain of {name}"), |cmd| {
        record_blit_chain(device, cmd, &image);
        Ok(())
    })?;
    Ok(image)
}
