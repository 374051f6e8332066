//! Textures: loading image files and uploading texel data into sampled images (here), mip
//! chains and their exact CPU filter ([`mip_chain`]), the same chain built and uploaded a few
//! rows at a time ([`mip_stream`], [`staged_upload`]), and a CPU reference sampler that
//! follows Vulkan's filtering equations ([`reference_sampler`]).

pub mod blit_chain;
pub mod mip_chain;
pub mod mip_stream;
pub mod reference_sampler;
pub mod rip_map;
pub mod staged_upload;

use std::path::Path;
use std::sync::Arc;
use std::time::Instant;

use ash::vk;

use crate::error::{Error, Result};
use crate::texture::mip_chain::{level_count, level_extent, FilterMode};
use crate::texture::mip_stream::MipStream;
use crate::texture::staged_upload::{StagedUpload, DEFAULT_STAGING_BYTES};
use crate::vulkan::buffer::{Buffer, MemoryLocation};
use crate::vulkan::device::Device;
use crate::vulkan::image::{texel_size, Image, ImageDesc};

/// How a texture's mip chain is made.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
pub enum MipGen {
    /// GPU blits, each level from the one above ([`blit_chain`]): fast, but inexact for odd
    /// sizes.
    Blit,
    /// The exact area filter on the CPU ([`mip_chain::MipChain`]), in linear light for sRGB.
    Exact,
}

/// Reads and decodes an image file, with errors that name the file.
fn decode(path: &Path) -> Result<image::DynamicImage> {
    let bytes =
        std::fs::read(path).map_err(|source| Error::Io { action: "cannot read image", path: path.into(), source })?;
    image::load_from_memory(&bytes).map_err(|e| Error::Image {
        path: path.into(),
        message: format!("cannot decode it ({e}); is it a complete PNG or JPEG file?"),
    })
}

/// Decodes an image file (PNG, JPEG) to 8-bit RGBA, with an error that names the file.
pub fn load_rgba8(path: &Path) -> Result<image::RgbaImage> {
    Ok(decode(path)?.to_rgba8())
}

/// Decodes an image file to 8-bit grey (for height maps), with an error that names the file.
pub fn load_luma8(path: &Path) -> Result<image::GrayImage> {
    Ok(decode(path)?.into_luma8())
}

/// Decodes an image file to 8-bit RGB, with an error that names the file: 3 bytes a texel
/// instead of 4 (a JPEG decodes to RGB anyway, so no conversion is made for one).
pub fn load_rgb8(path: &Path) -> Result<image::RgbImage> {
    Ok(decode(path)?.into_rgb8())
}

/// Creates a sampled image and uploads `levels[i]` (tightly packed texels) into mip level `i`;
/// the image ends in `SHADER_READ_ONLY_OPTIMAL`. `desc.mip_levels` must equal `levels.len()`,
/// unless `levels` holds only level 0 and the caller fills the rest (e.g. by blits) itself,
/// in which case the image is left in `TRANSFER_DST_OPTIMAL` for levels 1.. and level 0 in
/// `TRANSFER_DST_OPTIMAL` as well.
pub fn upload(device: &Arc<Device>, mut desc: ImageDesc, levels: &[&[u8]]) -> Result<Arc<Image>> {
    let texel = texel_size(desc.format).ok_or_else(|| {
        Error::invalid(
            format!("format of texture {}", desc.name),
            format!("{:?} cannot be uploaded by parvo", desc.format),
        )
    })?;
    desc.usage |= vk::ImageUsageFlags::TRANSFER_DST | vk::ImageUsageFlags::SAMPLED;
    let complete = levels.len() as u32 == desc.mip_levels;
    if levels.is_empty() || (!complete && levels.len() != 1) {
        return Err(Error::invalid(
            format!("mip data of texture {}", desc.name),
            format!("{} levels given for an image of {} levels", levels.len(), desc.mip_levels),
        ));
    }
    if !device.format_properties(desc.format).optimal_tiling_features.contains(vk::FormatFeatureFlags::SAMPLED_IMAGE) {
        return Err(Error::Unsupported {
            what: format!("sampling from {:?} (texture {})", desc.format, desc.name),
            device: device.name(),
            fix: "convert the texture to R8G8B8A8_UNORM".into(),
        });
    }
    let image = Image::new(device, desc)?;
    let mut offsets = Vec::with_capacity(levels.len());
    let mut total = 0u64;
    for (i, data) in levels.iter().enumerate() {
        let e = image.level_extent(i as u32);
        let expected = u64::from(e.width)
            * u64::from(e.height)
            * u64::from(e.depth)
            * u64::from(image.desc.layers)
            * u64::from(texel);
        if data.len() as u64 != expected {
            return Err(Error::invalid(
                format!("level {i} of texture {}", image.desc.name),
                format!("{} bytes given, {expected} expected for {}x{}x{}", data.len(), e.width, e.height, e.depth),
            ));
        }
        offsets.push(total);
        // Copy offsets must be a multiple of the texel size; 16 covers every format here.
        total = (total + expected).div_ceil(16) * 16;
    }
    let mut staging = Buffer::new(
        device,
        &format!("{} staging", image.desc.name),
        total,
        vk::BufferUsageFlags::TRANSFER_SRC,
        MemoryLocation::CpuToGpu,
    )?;
    for (data, &off) in levels.iter().zip(&offsets) {
        staging.write(off, data)?;
    }
    device.submit_once(&format!("upload {}", image.desc.name), |cmd| {
        image.begin_copies(cmd);
        let regions: Vec<vk::BufferImageCopy> = offsets
            .iter()
            .enumerate()
            .map(|(i, &off)| {
                vk::BufferImageCopy::default()
                    .buffer_offset(off)
                    .image_subresource(vk::ImageSubresourceLayers {
                        aspect_mask: vk::ImageAspectFlags::COLOR,
                        mip_level: i as u32,
                        base_array_layer: 0,
                        layer_count: image.desc.layers,
                    })
                    .image_extent(image.level_extent(i as u32))
            })
            .collect();
        image.copy_from_buffer(cmd, &staging, &regions)?;
        if complete {
            image.copies_done_for_sampling(cmd);
        }
        Ok(())
    })?;
    // Shared: the descriptor sets that sample it keep it alive.
    Ok(Arc::new(image))
}

/// Uploads an 8-bit RGBA picture as a one-level 2D texture (`R8G8B8A8_SRGB` for colour,
/// `R8G8B8A8_UNORM` for data such as normal maps).
pub fn upload_rgba8(
    device: &Arc<Device>,
    name: &str,
    img: &image::RgbaImage,
    format: vk::Format,
) -> Result<Arc<Image>> {
    let desc = ImageDesc::new_2d(name, img.width(), img.height(), format, vk::ImageUsageFlags::SAMPLED);
    upload(device, desc, &[img.as_raw()])
}

/// Uploads an 8-bit RGBA picture as a 2D texture of `format` with its full mip chain, built
/// on the CPU by the exact area filter ([`mip_chain::MipChain`]) in `mode`:
/// [`FilterMode::Srgb`] averages sRGB colour in linear light, [`FilterMode::NormalMap`]
/// averages the vectors and renormalises them, [`FilterMode::Unorm`] takes plain averages
/// (masks, data). Level 0 is uploaded exactly as given, so the GPU's level 0 is the image any
/// CPU reference samples. The image is `SAMPLED` plus `extra_usage` (e.g. `TRANSFER_SRC` to
/// read levels back) and ends in `SHADER_READ_ONLY_OPTIMAL`. Returns it with the CPU
/// milliseconds the chain and its upload took. (It is [`upload_streamed`] reading the rows of
/// `img`.)
pub fn upload_with_mips(
    device: &Arc<Device>,
    name: &str,
    img: &image::RgbaImage,
    format: vk::Format,
    mode: FilterMode,
    extra_usage: vk::ImageUsageFlags,
) -> Result<(Arc<Image>, f64)> {
    let row = 4 * img.width() as usize;
    let rows = |y: u32, out: &mut Vec<u8>| out.extend_from_slice(&img.as_raw()[y as usize * row..][..row]);
    upload_streamed(device, name, img.dimensions(), rows, (format, mode, 0), extra_usage)
}

/// Uploads a 2D texture and its mip chain from the rows of its level 0, without any level
/// existing in full outside the image: `row(y, out)` appends row y of level 0 as 8-bit RGBA
/// (from a decoded file, converting as it goes), [`MipStream`] makes the levels below as rows
/// arrive (bit for bit [`mip_chain::MipChain`]'s, in `mode`), and [`StagedUpload`] carries
/// them to the GPU through a few megabytes of staging memory.
///
/// `format` is `R8G8B8A8_*` (all four channels) or `R8_UNORM` (the red channel: a mask).
/// `top_level` drops the finest levels a view never reads: the image's level 0 is then the
/// chain's level `top_level` (levels above it are still computed, on the way down, and
/// thrown away). Returns the image (`SAMPLED` plus `extra_usage`, in
/// `SHADER_READ_ONLY_OPTIMAL`) and the milliseconds taken (reading the rows included).
pub fn upload_streamed(
    device: &Arc<Device>,
    name: &str,
    (width, height): (u32, u32),
    mut row: impl FnMut(u32, &mut Vec<u8>),
    (format, mode, top_level): (vk::Format, FilterMode, u32),
    extra_usage: vk::ImageUsageFlags,
) -> Result<(Arc<Image>, f64)> {
    let start = Instant::now();
    let channels = match texel_size(format) {
        Some(4) => 4,
        Some(1) => 1,
        _ => {
            return Err(Error::invalid(
                format!("format of texture {name}"),
                format!("{format:?}: a streamed chain is RGBA8 or R8"),
            ))
        }
    };
    let mut stream = MipStream::new(width, height, mode, top_level)?;
    let [w, h, _] = level_extent(width, height, 1, top_level);
    let desc = ImageDesc {
        mip_levels: level_count(width, height, 1) - top_level,
        ..ImageDesc::new_2d(name, w, h, format, vk::ImageUsageFlags::SAMPLED | extra_usage)
    };
    let mut upload = StagedUpload::new(device, desc, DEFAULT_STAGING_BYTES)?;
    let mut red = Vec::new();
    let mut out = |level: u32, y: u32, rgba: &[u8]| {
        if channels == 4 {
            upload.write_rows(level - top_level, y, rgba)
        } else {
            red.clear();
            red.extend(rgba.iter().step_by(4));
            upload.write_rows(level - top_level, y, &red)
        }
    };
    let mut buf = Vec::with_capacity(4 * width as usize);
    for y in 0..height {
        buf.clear();
        row(y, &mut buf);
        stream.push_row(&buf, &mut out)?;
    }
    stream.finish(&mut out)?;
    let image = upload.finish()?;
    Ok((image, start.elapsed().as_secs_f64() * 1e3))
}

/// Uploads a 2D chain made on the CPU, level 0 first (every level given). The image is
/// sampled and also a transfer source, so its levels can be read back.
pub fn upload_levels(
    device: &Arc<Device>,
    name: &str,
    levels: &[Vec<u8>],
    (width, height): (u32, u32),
    format: vk::Format,
) -> Result<Arc<Image>> {
    let desc = ImageDesc {
        mip_levels: levels.len() as u32,
        ..ImageDesc::new_2d(name, width, height, format, vk::ImageUsageFlags::TRANSFER_SRC)
    };
    let slices: Vec<&[u8]> = levels.iter().map(|l| l.as_slice()).collect();
    upload(device, desc, &slices)
}
