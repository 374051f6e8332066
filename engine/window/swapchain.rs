//! The swapchain: the images the window system shows, handed to us one at a time.
//!
//! A swapchain is a small ring of images owned by the presentation engine. Each frame we
//! *acquire* one (the engine tells us which, and signals a semaphore when it is really free),
//! draw into it, and *present* it (the engine waits on a semaphore we signal, then shows it).
//! It is tied to the window's size: when the window is resized or minimised, or a call returns
//! `ERROR_OUT_OF_DATE_KHR` (the surface changed and this swapchain can no longer present) or
//! `SUBOPTIMAL_KHR` (it still works, but no longer matches the surface exactly), it is
//! recreated with [`Swapchain::recreate`].
//!
//! Choices, each explained where it is made: the format matches the scene's encoding (an sRGB
//! scene gets an sRGB swapchain), the present mode is FIFO unless asked otherwise, and there
//! is one image more than the minimum. parvo never renders into swapchain images directly:
//! the scene draws into an offscreen target and a blit copies it in (`engine/window/app.rs`),
//! so swapchain images need only `TRANSFER_DST` usage and no image views.

use std::sync::Arc;

use ash::vk;

use crate::error::{Error, Result, VkContext};
use crate::vulkan::device::Device;
use crate::window::surface::Surface;

/// How presented images reach the screen (`--present-mode`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PresentMode {
    /// A queue of images shown one per refresh: no tearing, and the frame loop waits for the
    /// display (vsync). Every Vulkan implementation supports it; parvo's default.
    Fifo,
    /// FIFO, but a late image is shown at once (may tear once instead of waiting a refresh).
    FifoRelaxed,
    /// One waiting slot replaced by each newer image: no tearing, no waiting; frames that
    /// are never shown are thrown away.
    Mailbox,
    /// Shown at once, tearing allowed: the frame loop never waits for the display, so frame
    /// times measure the work, not the refresh rate.
    Immediate,
}

impl PresentMode {
    /// The Vulkan value.
    pub fn vk(self) -> vk::PresentModeKHR {
        match self {
            PresentMode::Fifo => vk::PresentModeKHR::FIFO,
            PresentMode::FifoRelaxed => vk::PresentModeKHR::FIFO_RELAXED,
            PresentMode::Mailbox => vk::PresentModeKHR::MAILBOX,
            PresentMode::Immediate => vk::PresentModeKHR::IMMEDIATE,
        }
    }
}

/// Which present mode to use.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PresentChoice {
    /// Exactly this mode; an error naming the supported ones if the surface lacks it.
    Exactly(PresentMode),
    /// The first mode that does not wait for a refresh (IMMEDIATE, then MAILBOX), else FIFO:
    /// for measuring frame times (`--frames N`).
    Unthrottled,
}

/// What [`Swapchain::acquire`] found.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Acquired {
    /// Image `index` is ours once the semaphore passed to `acquire` is signalled.
    /// `suboptimal`: it can be presented, but the swapchain should be recreated afterwards.
    Image {
        /// Index into [`Swapchain::images`].
        index: u32,
        /// `VK_SUBOPTIMAL_KHR` was returned.
        suboptimal: bool,
    },
    /// `ERROR_OUT_OF_DATE_KHR`: nothing was acquired and the semaphore was not touched;
    /// recreate the swapchain and try again.
    OutOfDate,
    /// `ERROR_SURFACE_LOST_KHR`: the window is gone (destroyed by its owner or the window
    /// system); nothing was acquired.
    SurfaceLost,
}

/// The swapchain, its images and one render-finished semaphore per image.
pub struct Swapchain {
    /// The swapchain handle.
    pub raw: vk::SwapchainKHR,
    /// `VK_KHR_swapchain` functions.
    pub loader: ash::khr::swapchain::Device,
    /// Its images (owned by the swapchain: we never destroy them).
    pub images: Vec<vk::Image>,
    /// Their format and colour space.
    pub format: vk::SurfaceFormatKHR,
    /// Their size.
    pub extent: vk::Extent2D,
    /// The present mode in use.
    pub present_mode: vk::PresentModeKHR,
    /// `render_finished[i]` is signalled by the submission that drew image `i` and waited on
    /// by the present of image `i`.
    ///
    /// **One per swapchain image, not one per frame in flight.** A present has no fence: we
    /// never learn when the presentation engine has finished waiting on its semaphore. The
    /// only proof that it has is that the same image was acquired again, so a semaphore tied
    /// to the image is safe to signal again when that image comes back, and one tied to the
    /// frame slot is not (the slot can come round while its last present is still pending).
    /// Validation layers from the 1.4.313 SDK on report the per-frame mistake
    /// (`VUID-vkQueueSubmit-pSignalSemaphores-00067`, "may still be in use by
    /// VkSwapchainKHR"); Debian 12's layer (1.3.239) does not, so the rule is stated here.
    /// See the Vulkan Guide's chapter "Swapchain semaphore reuse".
    pub render_finished: Vec<vk::Semaphore>,
    device: Arc<Device>,
}

/// The swapchain format for a scene drawn in `target_format`: the same encoding (sRGB or
/// UNORM) in the order window systems usually offer (BGRA first), so that a blit copies the
/// scene's stored bytes unchanged. A blit between an sRGB and a UNORM image would convert
/// (decode on read, or not encode on write) and the window would look darker or paler than
/// the PNG.
fn choose_format(
    device: &Device,
    formats: &[vk::SurfaceFormatKHR],
    target_format: vk::Format,
) -> Result<vk::SurfaceFormatKHR> {
    let srgb = matches!(target_format, vk::Format::R8G8B8A8_SRGB | vk::Format::B8G8R8A8_SRGB);
    let wanted: &[vk::Format] = if srgb {
        &[vk::Format::B8G8R8A8_SRGB, vk::Format::R8G8B8A8_SRGB]
    } else {
        &[vk::Format::B8G8R8A8_UNORM, vk::Format::R8G8B8A8_UNORM]
    };
    let blit_dst =
        |f: vk::Format| device.format_properties(f).optimal_tiling_features.contains(vk::FormatFeatureFlags::BLIT_DST);
    wanted
        .iter()
        .find_map(|&w| {
            formats
                .iter()
                .find(|f| f.format == w && f.color_space == vk::ColorSpaceKHR::SRGB_NONLINEAR && blit_dst(w))
                .copied()
        })
        .ok_or_else(|| Error::Unsupported {
            what: format!(
                "a {} swapchain format the scene's {target_format:?} can be blitted to (the surface offers {:?})",
                if srgb { "sRGB" } else { "UNORM" },
                formats.iter().map(|f| f.format).collect::<Vec<_>>()
            ),
            device: device.name(),
            fix: "try another device with --device".into(),
        })
}

fn choose_present_mode(
    device: &Device,
    modes: &[vk::PresentModeKHR],
    choice: PresentChoice,
) -> Result<vk::PresentModeKHR> {
    match choice {
        PresentChoice::Exactly(mode) if modes.contains(&mode.vk()) => Ok(mode.vk()),
        PresentChoice::Exactly(mode) => Err(Error::Unsupported {
            what: format!("present mode {mode:?} on this window (supported: {modes:?})"),
            device: device.name(),
            fix: "pick one of the supported modes with --present-mode, or leave the default (fifo)".into(),
        }),
        PresentChoice::Unthrottled => Ok([vk::PresentModeKHR::IMMEDIATE, vk::PresentModeKHR::MAILBOX]
            .into_iter()
            .find(|m| modes.contains(m))
            // FIFO is the one mode every implementation must support.
            .unwrap_or(vk::PresentModeKHR::FIFO)),
    }
}

impl Swapchain {
    /// Creates a swapchain for `surface` of `size` (the window's inner size, used when the
    /// surface leaves the size to us) for a scene drawn in `target_format`. Returns `None`
    /// while the surface has zero area (a minimised window): nothing can be presented then.
    pub fn new(
        device: &Arc<Device>,
        surface: &Surface,
        size: (u32, u32),
        target_format: vk::Format,
        present: PresentChoice,
    ) -> Result<Option<Self>> {
        Self::create(device, surface, size, target_format, present, vk::SwapchainKHR::null())
    }

    fn create(
        device: &Arc<Device>,
        surface: &Surface,
        size: (u32, u32),
        target_format: vk::Format,
        present: PresentChoice,
        old: vk::SwapchainKHR,
    ) -> Result<Option<Self>> {
        let caps = surface.capabilities()?;
        // currentExtent is the window's size, or 0xFFFFFFFF when the window system lets the
        // swapchain decide (then the window's inner size, within the allowed range).
        let extent = if caps.current_extent.width != u32::MAX {
            caps.current_extent
        } else {
            vk::Extent2D {
                width: size.0.clamp(caps.min_image_extent.width, caps.max_image_extent.width),
                height: size.1.clamp(caps.min_image_extent.height, caps.max_image_extent.height),
            }
        };
        if extent.width == 0 || extent.height == 0 {
            return Ok(None);
        }
        if !caps.supported_usage_flags.contains(vk::ImageUsageFlags::TRANSFER_DST) {
            return Err(Error::Unsupported {
                what: "swapchain images that can be blitted to (TRANSFER_DST usage)".into(),
                device: device.name(),
                fix: "try another device with --device".into(),
            });
        }
        let format = choose_format(device, &surface.formats()?, target_format)?;
        let present_mode = choose_present_mode(device, &surface.present_modes()?, present)?;
        // One image more than the minimum: with the minimum, acquire can block until the
        // presentation engine gives an image back; one spare lets us record the next frame
        // meanwhile. max_image_count 0 means "no upper limit".
        let mut count = caps.min_image_count + 1;
        if caps.max_image_count > 0 {
            count = count.min(caps.max_image_count);
        }
        // Opaque: the window shows our pixels, not what is behind it.
        let composite = if caps.supported_composite_alpha.contains(vk::CompositeAlphaFlagsKHR::OPAQUE) {
            vk::CompositeAlphaFlagsKHR::OPAQUE
        } else {
            vk::CompositeAlphaFlagsKHR::INHERIT
        };
        let loader = ash::khr::swapchain::Device::new(&device.instance.raw, &device.raw);
        let info = vk::SwapchainCreateInfoKHR::default()
            .surface(surface.raw)
            .min_image_count(count)
            .image_format(format.format)
            .image_color_space(format.color_space)
            .image_extent(extent)
            .image_array_layers(1)
            // Only blits write these images (see the module docs).
            .image_usage(vk::ImageUsageFlags::TRANSFER_DST)
            // One queue draws and presents, so no sharing between queue families.
            .image_sharing_mode(vk::SharingMode::EXCLUSIVE)
            .pre_transform(caps.current_transform)
            .composite_alpha(composite)
            .present_mode(present_mode)
            // Pixels hidden behind another window need not be drawn.
            .clipped(true)
            // The swapchain being replaced, if any: its images still on screen can be handed
            // over instead of the window going blank for a moment.
            .old_swapchain(old);
        // SAFETY: `info` points at locals; the surface is live and supports these settings
        // (checked above).
        let raw = unsafe { loader.create_swapchain(&info, None) }.vk("vkCreateSwapchainKHR")?;
        device.note_created(1);
        let mut swapchain = Swapchain {
            raw,
            loader,
            images: Vec::new(),
            format,
            extent,
            present_mode,
            render_finished: Vec::new(),
            device: device.clone(),
        };
        // SAFETY: plain query on the swapchain just made.
        swapchain.images = unsafe { swapchain.loader.get_swapchain_images(raw) }.vk("vkGetSwapchainImagesKHR")?;
        for (i, &image) in swapchain.images.iter().enumerate() {
            device.set_name(image, &format!("swapchain image {i}"));
            // SAFETY: plain creation; destroyed in Drop.
            let semaphore = unsafe { device.raw.create_semaphore(&vk::SemaphoreCreateInfo::default(), None) }
                .vk("vkCreateSemaphore(render finished)")?;
            device.note_created(1);
            device.set_name(semaphore, &format!("render finished, image {i}"));
            swapchain.render_finished.push(semaphore);
        }
        Ok(Some(swapchain))
    }

    /// Replaces this swapchain with a new one for the surface's current size. Waits until the
    /// device is idle first: the old images and semaphores may still be in use by frames in
    /// flight and by pending presents. Returns `None` (and keeps nothing) while minimised.
    pub fn recreate(
        self,
        surface: &Surface,
        size: (u32, u32),
        target_format: vk::Format,
        present: PresentChoice,
    ) -> Result<Option<Self>> {
        self.device.wait_idle()?;
        let device = self.device.clone();
        let new = Self::create(&device, surface, size, target_format, present, self.raw);
        // The old swapchain is retired by the create call (its images can no longer be
        // acquired) and destroyed here, whether or not the new one was made.
        drop(self);
        new
    }

    /// Asks for the next image; `signal` is signalled when the presentation engine has let go
    /// of it (it may still be on screen when this returns). Waits at most until an image is
    /// available.
    pub fn acquire(&self, signal: vk::Semaphore) -> Result<Acquired> {
        // SAFETY: the semaphore is unsignalled with no pending wait (the caller waited for the
        // frame slot's fence, which covers the submission that last waited on it).
        match unsafe { self.loader.acquire_next_image(self.raw, u64::MAX, signal, vk::Fence::null()) } {
            Ok((index, suboptimal)) => Ok(Acquired::Image { index, suboptimal }),
            Err(vk::Result::ERROR_OUT_OF_DATE_KHR) => Ok(Acquired::OutOfDate),
            Err(vk::Result::ERROR_SURFACE_LOST_KHR) => Ok(Acquired::SurfaceLost),
            Err(result) => Err(Error::Vulkan { call: "vkAcquireNextImageKHR".into(), result }),
        }
    }

    /// Presents image `index` once `render_finished[index]` is signalled. Returns whether the
    /// swapchain should be recreated (`SUBOPTIMAL_KHR` or `ERROR_OUT_OF_DATE_KHR`); a lost
    /// surface (the window is gone) counts as that too, and the next acquire reports it.
    pub fn present(&self, index: u32) -> Result<bool> {
        let waits = [self.render_finished[index as usize]];
        let swapchains = [self.raw];
        let indices = [index];
        let info =
            vk::PresentInfoKHR::default().wait_semaphores(&waits).swapchains(&swapchains).image_indices(&indices);
        // SAFETY: the image was acquired and a submission that signals `waits` was queued.
        match unsafe { self.loader.queue_present(self.device.queue, &info) } {
            Ok(suboptimal) => Ok(suboptimal),
            Err(vk::Result::ERROR_OUT_OF_DATE_KHR | vk::Result::ERROR_SURFACE_LOST_KHR) => Ok(true),
            Err(result) => Err(Error::Vulkan { call: "vkQueuePresentKHR".into(), result }),
        }
    }
}

impl Drop for Swapchain {
    fn drop(&mut self) {
        // SAFETY: callers wait for the device to be idle before dropping a swapchain
        // (`recreate`, and `App` on exit), so no submission or present uses these any more.
        // The images belong to the swapchain and go with it; we destroy only what we made.
        unsafe {
            for &s in &self.render_finished {
                self.device.raw.destroy_semaphore(s, None);
            }
            self.loader.destroy_swapchain(self.raw, None);
        }
    }
}
