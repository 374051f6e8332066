//! Filling an image through a small staging buffer, a few rows at a time.
//!
//! [`crate::texture::upload`] copies the whole texture, every level, into one staging buffer
//! and then into the image: for a while the texels exist three times (the caller's copy, the
//! staging buffer, the image). [`StagedUpload`] keeps a staging buffer of a few megabytes
//! instead; rows go in as they are made, and whenever it is full its contents are copied into
//! the image and it is reused. With [`crate::texture::mip_stream::MipStream`] a texture and
//! its whole mip chain go up without any level existing in full anywhere but the image.

use std::sync::Arc;

use ash::vk;

use crate::error::{Error, Result};
use crate::vulkan::buffer::{Buffer, MemoryLocation};
use crate::vulkan::device::Device;
use crate::vulkan::image::{texel_size, Image, ImageDesc};

/// Staging bytes per copy: large enough that a 4096-texel RGBA8 row fits 256 times (few
/// submissions), small next to the textures it carries.
pub const DEFAULT_STAGING_BYTES: u64 = 4 << 20;

/// An image being filled row by row through one reused staging buffer (see the module docs).
/// The image ends in `SHADER_READ_ONLY_OPTIMAL` when [`StagedUpload::finish`] hands it over.
pub struct StagedUpload {
    // The staging buffer only ever feeds the image; both hold the device through their Arcs.
    image: Image,
    staging: Buffer,
    capacity: u64,
    used: u64,
    /// Copies waiting for the next flush: (buffer offset, level, first row, rows).
    regions: Vec<(u64, u32, u32, u32)>,
    /// Whether a copy has already been submitted (the image left `UNDEFINED`).
    started: bool,
    /// Rows written so far, per level (each row once), so `finish` can refuse a partial image.
    rows_written: Vec<u32>,
    texel: u32,
    device: Arc<Device>,
}

impl StagedUpload {
    /// Creates the image (`SAMPLED` and `TRANSFER_DST` are added to `desc.usage`) and a
    /// staging buffer of `staging_bytes` (at least one row of level 0).
    pub fn new(device: &Arc<Device>, mut desc: ImageDesc, staging_bytes: u64) -> Result<Self> {
        let texel = texel_size(desc.format).ok_or_else(|| {
            Error::invalid(
                format!("format of texture {}", desc.name),
                format!("{:?} cannot be uploaded by parvo", desc.format),
            )
        })?;
        if !device
            .format_properties(desc.format)
            .optimal_tiling_features
            .contains(vk::FormatFeatureFlags::SAMPLED_IMAGE)
        {
            return Err(Error::Unsupported {
                what: format!("sampling from {:?} (texture {})", desc.format, desc.name),
                device: device.name(),
                fix: "convert the texture to R8G8B8A8_UNORM".into(),
            });
        }
        desc.usage |= vk::ImageUsageFlags::TRANSFER_DST | vk::ImageUsageFlags::SAMPLED;
        let row = u64::from(desc.extent.width) * u64::from(texel);
        let capacity = staging_bytes.max(row).div_ceil(16) * 16;
        let image = Image::new(device, desc)?;
        let levels = image.desc.mip_levels as usize;
        let staging = Buffer::new(
            device,
            &format!("{} staging", image.desc.name),
            capacity,
            vk::BufferUsageFlags::TRANSFER_SRC,
            MemoryLocation::CpuToGpu,
        )?;
        Ok(StagedUpload {
            image,
            staging,
            capacity,
            used: 0,
            regions: Vec::new(),
            started: false,
            rows_written: vec![0; levels],
            texel,
            device: device.clone(),
        })
    }

    /// Writes whole rows of mip level `level`, starting at row `first_row`: `bytes` holds
    /// them tightly packed. Flushes to the image whenever the staging buffer fills.
    pub fn write_rows(&mut self, level: u32, first_row: u32, bytes: &[u8]) -> Result<()> {
        if level >= self.image.desc.mip_levels {
            return Err(self.bad(format!("level {level} of {}", self.image.desc.mip_levels)));
        }
        let e = self.image.level_extent(level);
        let row = u64::from(e.width) * u64::from(self.texel);
        let rows = bytes.len() as u64 / row;
        if !(bytes.len() as u64).is_multiple_of(row) || u64::from(first_row) + rows > u64::from(e.height) {
            return Err(self.bad(format!(
                "{} bytes at row {first_row} of level {level} ({}x{})",
                bytes.len(),
                e.width,
                e.height
            )));
        }
        self.rows_written[level as usize] += rows as u32;
        let mut done = 0u64;
        while done < rows {
            // Copy offsets must be a multiple of the texel size; 16 covers every format here.
            let offset = self.used.div_ceil(16) * 16;
            let fit = (self.capacity.saturating_sub(offset) / row).min(rows - done);
            if fit == 0 {
                self.flush()?;
                continue;
            }
            let chunk = &bytes[(done * row) as usize..((done + fit) * row) as usize];
            self.staging.write(offset, chunk)?;
            let y = first_row + done as u32;
            // Rows that continue the previous region (same level, next rows, next bytes) join it.
            match self.regions.last_mut() {
                Some((o, l, y0, n)) if *l == level && *y0 + *n == y && *o + u64::from(*n) * row == offset => {
                    *n += fit as u32;
                }
                _ => self.regions.push((offset, level, y, fit as u32)),
            }
            self.used = offset + fit * row;
            done += fit;
        }
        Ok(())
    }

    fn bad(&self, what: String) -> Error {
        Error::invalid(format!("staged upload of texture {}", self.image.desc.name), what)
    }

    /// Copies what the staging buffer holds into the image and empties it.
    fn flush(&mut self) -> Result<()> {
        self.submit(false)
    }

    /// Records the copies of the waiting regions (and, when `last`, the move to
    /// `SHADER_READ_ONLY_OPTIMAL`) and waits for them.
    fn submit(&mut self, last: bool) -> Result<()> {
        let image = &self.image;
        let regions: Vec<vk::BufferImageCopy> = self
            .regions
            .iter()
            .map(|&(offset, level, y, rows)| {
                let e = image.level_extent(level);
                vk::BufferImageCopy::default()
                    .buffer_offset(offset)
                    .image_subresource(vk::ImageSubresourceLayers {
                        aspect_mask: vk::ImageAspectFlags::COLOR,
                        mip_level: level,
                        base_array_layer: 0,
                        layer_count: 1,
                    })
                    .image_offset(vk::Offset3D { x: 0, y: y as i32, z: 0 })
                    .image_extent(vk::Extent3D { width: e.width, height: rows, depth: 1 })
            })
            .collect();
        let started = self.started;
        let staging = &self.staging;
        let device = &self.device;
        device.submit_once(&format!("upload {}", image.desc.name), |cmd| {
            if started {
                // The previous chunk's copies wrote other rows of this image; order them before
                // these (write after write), and keep the layout.
                image.barrier(
                    cmd,
                    image.full_range(),
                    (vk::ImageLayout::TRANSFER_DST_OPTIMAL, vk::ImageLayout::TRANSFER_DST_OPTIMAL),
                    (vk::PipelineStageFlags2::COPY, vk::AccessFlags2::TRANSFER_WRITE),
                    (vk::PipelineStageFlags2::COPY, vk::AccessFlags2::TRANSFER_WRITE),
                );
            } else {
                image.begin_copies(cmd);
            }
            image.copy_from_buffer(cmd, staging, &regions)?;
            if last {
                image.copies_done_for_sampling(cmd);
            }
            Ok(())
        })?;
        // The fence wait in submit_once means the copies have read the staging buffer: it may
        // be overwritten now.
        self.started = true;
        self.regions.clear();
        self.used = 0;
        Ok(())
    }

    /// Copies the rest, moves the image to `SHADER_READ_ONLY_OPTIMAL` and returns it (the
    /// staging buffer is freed here). Every texel of every level must have been written.
    pub fn finish(mut self) -> Result<Arc<Image>> {
        for (level, &rows) in self.rows_written.iter().enumerate() {
            let want = self.image.level_extent(level as u32).height;
            if rows != want {
                return Err(self.bad(format!("level {level} got {rows} of its {want} rows")));
            }
        }
        self.submit(true)?;
        let StagedUpload { image, .. } = self;
        // Shared: the descriptor sets that sample it keep it alive.
        Ok(Arc::new(image))
    }
}
