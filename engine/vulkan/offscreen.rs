//! An offscreen render target (colour + optional depth) of any size, rendered with dynamic
//! rendering and read back to the CPU. Lessons need no window: they write PNGs.

use std::sync::Arc;

use ash::vk;

use crate::error::{Error, Result};
use crate::vulkan::buffer::{Buffer, MemoryLocation};
use crate::vulkan::device::Device;
use crate::vulkan::image::{texel_size, Image, ImageDesc};
use crate::vulkan::timer::GpuTimer;

/// How [`OffscreenTarget::record_pass`] treats what the target already holds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Load {
    /// Discard it and clear colour to this RGBA value (in the target's encoding: linear for
    /// an sRGB target) and depth to 1.
    Clear([f32; 4]),
    /// Keep the colour an earlier pass of the same command buffer wrote and draw over it
    /// (no depth attachment).
    Keep,
}

/// Colour (and depth) images plus a timer for the pass.
pub struct OffscreenTarget {
    /// The colour attachment.
    pub color: Image,
    /// The depth attachment ([`OffscreenTarget::DEPTH_FORMAT`]), if requested.
    pub depth: Option<Image>,
    timer: GpuTimer,
    device: Arc<Device>,
}

/// The largest target size parvo accepts: large enough for print-quality lesson images,
/// small enough that a typo (`--width 100000`) fails clearly instead of exhausting memory.
pub const MAX_TARGET_SIZE: u32 = 8192;

impl OffscreenTarget {
    /// The depth format of every target; pipelines that test depth name it. 32-bit float
    /// depth works as an attachment on lavapipe and practically every GPU. 16-bit depth would
    /// halve the memory traffic, but it is too coarse for Task #7: its picture changes with
    /// `D16_UNORM` (tried on lavapipe).
    pub const DEPTH_FORMAT: vk::Format = vk::Format::D32_SFLOAT;

    /// Creates a `width`×`height` target with the given colour format and optional depth.
    pub fn new(
        device: &Arc<Device>,
        name: &str,
        width: u32,
        height: u32,
        format: vk::Format,
        depth: bool,
    ) -> Result<Self> {
        if width == 0 || height == 0 || width > MAX_TARGET_SIZE || height > MAX_TARGET_SIZE {
            return Err(Error::invalid(
                format!("size of render target {name}"),
                format!("{width}x{height}: width and height must be between 1 and {MAX_TARGET_SIZE}"),
            ));
        }
        let needed = vk::FormatFeatureFlags::COLOR_ATTACHMENT | vk::FormatFeatureFlags::TRANSFER_SRC;
        if !device.format_properties(format).optimal_tiling_features.contains(needed) {
            return Err(Error::Unsupported {
                what: format!("{format:?} as a colour attachment that can be copied"),
                device: device.name(),
                fix: "use R8G8B8A8_UNORM or R32G32B32A32_SFLOAT".into(),
            });
        }
        let color = Image::new(
            device,
            ImageDesc::new_2d(
                &format!("{name} colour"),
                width,
                height,
                format,
                vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::TRANSFER_SRC,
            ),
        )?;
        let depth = if depth {
            Some(Image::new(
                device,
                ImageDesc::new_2d(
                    &format!("{name} depth"),
                    width,
                    height,
                    Self::DEPTH_FORMAT,
                    vk::ImageUsageFlags::DEPTH_STENCIL_ATTACHMENT,
                ),
            )?)
        } else {
            None
        };
        let timer = GpuTimer::new(device, &format!("{name} timer"))?;
        Ok(OffscreenTarget { color, depth, timer, device: device.clone() })
    }

    /// Width and height in pixels.
    pub fn size(&self) -> (u32, u32) {
        (self.color.desc.extent.width, self.color.desc.extent.height)
    }

    /// Clears the target to `clear`, runs `draw` inside dynamic rendering with a full-size
    /// viewport, waits for the GPU and returns the GPU time of the pass in milliseconds.
    pub fn render(
        &self,
        what: &str,
        clear: [f32; 4],
        draw: impl FnOnce(vk::CommandBuffer) -> Result<()>,
    ) -> Result<f64> {
        self.device.submit_once(what, |cmd| {
            self.timer.start(cmd);
            self.record_pass(cmd, Load::Clear(clear), draw)?;
            self.timer.stop(cmd);
            Ok(())
        })?;
        self.timer.millis()
    }

    /// Records one pass into `cmd` without submitting it: the barriers that make the target an
    /// attachment, dynamic rendering with a full-size viewport and scissor around `draw`.
    /// [`OffscreenTarget::render`] is this inside `submit_once`; the window's frame loop
    /// records it into the frame's own command buffer (`engine/window/`).
    ///
    /// [`Load::Clear`] discards the previous contents and clears colour and depth;
    /// [`Load::Keep`] draws over the colour written by an earlier pass in the same command
    /// buffer, without depth (a text overlay over the picture).
    pub fn record_pass(
        &self,
        cmd: vk::CommandBuffer,
        load: Load,
        draw: impl FnOnce(vk::CommandBuffer) -> Result<()>,
    ) -> Result<()> {
        let (w, h) = self.size();
        let dev = &self.device;
        let color_write = (vk::PipelineStageFlags2::COLOR_ATTACHMENT_OUTPUT, vk::AccessFlags2::COLOR_ATTACHMENT_WRITE);
        let color_rw = (
            vk::PipelineStageFlags2::COLOR_ATTACHMENT_OUTPUT,
            vk::AccessFlags2::COLOR_ATTACHMENT_WRITE | vk::AccessFlags2::COLOR_ATTACHMENT_READ,
        );
        match load {
            // Colour: the previous contents are discarded (UNDEFINED) because we clear. The
            // source scope covers the last frame's attachment writes and its readback copy or
            // blit to a window, so this frame's writes cannot overtake them (write-after-write,
            // write-after-read).
            Load::Clear(_) => self.color.barrier(
                cmd,
                self.color.full_range(),
                (vk::ImageLayout::UNDEFINED, vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL),
                (
                    vk::PipelineStageFlags2::COLOR_ATTACHMENT_OUTPUT
                        | vk::PipelineStageFlags2::COPY
                        | vk::PipelineStageFlags2::BLIT,
                    vk::AccessFlags2::COLOR_ATTACHMENT_WRITE,
                ),
                color_rw,
            ),
            // Kept: the earlier pass's colour writes must land before this pass reads (blends)
            // and writes the same pixels; the layout stays.
            Load::Keep => self.color.barrier(
                cmd,
                self.color.full_range(),
                (vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL, vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL),
                color_write,
                color_rw,
            ),
        }
        let depth = match load {
            Load::Clear(_) => self.depth.as_ref(),
            Load::Keep => None,
        };
        if let Some(depth) = depth {
            // Depth: cleared too; wait for the previous pass's depth tests and writes.
            let tests = vk::PipelineStageFlags2::EARLY_FRAGMENT_TESTS | vk::PipelineStageFlags2::LATE_FRAGMENT_TESTS;
            let rw = vk::AccessFlags2::DEPTH_STENCIL_ATTACHMENT_WRITE | vk::AccessFlags2::DEPTH_STENCIL_ATTACHMENT_READ;
            depth.barrier(
                cmd,
                depth.full_range(),
                (vk::ImageLayout::UNDEFINED, vk::ImageLayout::DEPTH_ATTACHMENT_OPTIMAL),
                (tests, vk::AccessFlags2::DEPTH_STENCIL_ATTACHMENT_WRITE),
                (tests, rw),
            );
        }
        let (load_op, clear) = match load {
            Load::Clear(c) => (vk::AttachmentLoadOp::CLEAR, c),
            Load::Keep => (vk::AttachmentLoadOp::LOAD, [0.0; 4]),
        };
        let color_att = [vk::RenderingAttachmentInfo::default()
            .image_view(self.color.view)
            .image_layout(vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL)
            .load_op(load_op)
            .store_op(vk::AttachmentStoreOp::STORE)
            .clear_value(vk::ClearValue { color: vk::ClearColorValue { float32: clear } })];
        let depth_att = depth.map(|d| {
            vk::RenderingAttachmentInfo::default()
                .image_view(d.view)
                .image_layout(vk::ImageLayout::DEPTH_ATTACHMENT_OPTIMAL)
                .load_op(vk::AttachmentLoadOp::CLEAR)
                .store_op(vk::AttachmentStoreOp::DONT_CARE)
                .clear_value(vk::ClearValue { depth_stencil: vk::ClearDepthStencilValue { depth: 1.0, stencil: 0 } })
        });
        let area = vk::Rect2D { offset: vk::Offset2D { x: 0, y: 0 }, extent: vk::Extent2D { width: w, height: h } };
        let mut info = vk::RenderingInfo::default().render_area(area).layer_count(1).color_attachments(&color_att);
        if let Some(d) = &depth_att {
            info = info.depth_attachment(d);
        }
        // Vulkan's framebuffer y points down; parvo keeps that (v = 0 is the image's top
        // row, as in a PNG), so no negative-height viewport trick is needed.
        let viewport =
            vk::Viewport { x: 0.0, y: 0.0, width: w as f32, height: h as f32, min_depth: 0.0, max_depth: 1.0 };
        // SAFETY: `cmd` is recording; the attachments are in the layouts named above.
        unsafe {
            dev.raw.cmd_begin_rendering(cmd, &info);
            dev.raw.cmd_set_viewport(cmd, 0, &[viewport]);
            dev.raw.cmd_set_scissor(cmd, 0, &[area]);
        }
        let drawn = draw(cmd);
        // SAFETY: rendering began above.
        unsafe { dev.raw.cmd_end_rendering(cmd) };
        drawn
    }

    /// Copies the colour image to host memory: the raw bytes of every texel, row by row.
    fn read_bytes(&self) -> Result<Vec<u8>> {
        let (w, h) = self.size();
        let format = self.color.desc.format;
        let texel = texel_size(format)
            .ok_or_else(|| Error::invalid("readback format", format!("{format:?} has no known texel size")))?;
        let staging = Buffer::new(
            &self.device,
            "readback staging",
            u64::from(w) * u64::from(h) * u64::from(texel),
            vk::BufferUsageFlags::TRANSFER_DST,
            MemoryLocation::GpuToCpu,
        )?;
        self.device.submit_once("readback", |cmd| {
            // The render pass's colour writes must land before the copy reads them.
            self.color.barrier(
                cmd,
                self.color.full_range(),
                (vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL, vk::ImageLayout::TRANSFER_SRC_OPTIMAL),
                (vk::PipelineStageFlags2::COLOR_ATTACHMENT_OUTPUT, vk::AccessFlags2::COLOR_ATTACHMENT_WRITE),
                (vk::PipelineStageFlags2::COPY, vk::AccessFlags2::TRANSFER_READ),
            );
            let region = vk::BufferImageCopy::default()
                .image_subresource(vk::ImageSubresourceLayers {
                    aspect_mask: vk::ImageAspectFlags::COLOR,
                    mip_level: 0,
                    base_array_layer: 0,
                    layer_count: 1,
                })
                .image_extent(vk::Extent3D { width: w, height: h, depth: 1 });
            // SAFETY: the image is in TRANSFER_SRC_OPTIMAL and the buffer holds w*h texels.
            unsafe {
                self.device.raw.cmd_copy_image_to_buffer(
                    cmd,
                    self.color.raw,
                    vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
                    staging.raw,
                    &[region],
                )
            };
            // The copy's writes must be made visible to the host before we read the buffer:
            // a fence wait alone covers device accesses only.
            crate::vulkan::commands::memory_barrier(
                &self.device,
                cmd,
                (vk::PipelineStageFlags2::COPY, vk::AccessFlags2::TRANSFER_WRITE),
                (vk::PipelineStageFlags2::HOST, vk::AccessFlags2::HOST_READ),
            );
            // Back to the attachment layout, so `render` and a second readback find it there.
            // The copy's read must finish before anything writes the image again.
            self.color.barrier(
                cmd,
                self.color.full_range(),
                (vk::ImageLayout::TRANSFER_SRC_OPTIMAL, vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL),
                (vk::PipelineStageFlags2::COPY, vk::AccessFlags2::NONE),
                (vk::PipelineStageFlags2::COLOR_ATTACHMENT_OUTPUT, vk::AccessFlags2::COLOR_ATTACHMENT_WRITE),
            );
            Ok(())
        })?;
        // The HOST barrier above and the fence wait make the copy visible; gpu-allocator only
        // uses HOST_COHERENT memory for GpuToCpu, so no vkInvalidateMappedMemoryRanges is needed.
        Ok(staging.read()?.to_vec())
    }

    /// Reads an 8-bit RGBA target back as an image (row 0 is the top of the picture).
    pub fn read_rgba8(&self) -> Result<image::RgbaImage> {
        let format = self.color.desc.format;
        if !matches!(format, vk::Format::R8G8B8A8_UNORM | vk::Format::R8G8B8A8_SRGB) {
            return Err(Error::invalid("readback", format!("read_rgba8 needs an R8G8B8A8 target, not {format:?}")));
        }
        let (w, h) = self.size();
        image::RgbaImage::from_raw(w, h, self.read_bytes()?).ok_or_else(|| Error::invalid("readback", "size mismatch"))
    }

    /// Reads an `R32G32B32A32_SFLOAT` target back as `w*h*4` floats.
    pub fn read_f32(&self) -> Result<Vec<f32>> {
        let format = self.color.desc.format;
        if format != vk::Format::R32G32B32A32_SFLOAT {
            return Err(Error::invalid(
                "readback",
                format!("read_f32 needs an R32G32B32A32_SFLOAT target, not {format:?}"),
            ));
        }
        Ok(self.read_bytes()?.chunks_exact(4).map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]])).collect())
    }
}
