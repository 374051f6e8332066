//! The `VkSurfaceKHR`: Vulkan's handle for "the inside of this window", made from winit's raw
//! window handles by ash-window. The swapchain is created for a surface; the surface outlives
//! every swapchain made for it and goes before the window it belongs to.

use std::sync::Arc;

use ash::vk;
use winit::raw_window_handle::{HasDisplayHandle, HasWindowHandle};

use crate::error::{Error, Result, VkContext};
use crate::vulkan::device::Device;

/// A surface of one window, with the `VK_KHR_surface` functions to query it.
pub struct Surface {
    /// The surface handle.
    pub raw: vk::SurfaceKHR,
    /// `VK_KHR_surface` functions (capabilities, formats, present modes).
    pub loader: ash::khr::surface::Instance,
    device: Arc<Device>,
}

impl Surface {
    /// Creates the surface of `window` and checks that `device`'s queue can present to it.
    pub fn new(device: &Arc<Device>, window: &winit::window::Window) -> Result<Self> {
        let instance = &device.instance;
        let handles = window.display_handle().and_then(|d| Ok((d, window.window_handle()?)));
        let (display, handle) = handles.map_err(|e| Error::invalid("window", format!("no window handle: {e}")))?;
        // SAFETY: the handles come from a live winit window, which the caller keeps alive
        // longer than the surface (`App` drops the surface first).
        let raw = unsafe {
            ash_window::create_surface(&instance.entry, &instance.raw, display.as_raw(), handle.as_raw(), None)
        }
        .vk("vkCreate*SurfaceKHR(window)")?;
        device.note_created(1);
        let loader = ash::khr::surface::Instance::new(&instance.entry, &instance.raw);
        let surface = Surface { raw, loader, device: device.clone() };
        // Not every queue of every device can present to every surface (a compute-only
        // device, a GPU not wired to this display): ask, and name the device if not.
        // SAFETY: plain query on our physical device and surface.
        let presents =
            unsafe { surface.loader.get_physical_device_surface_support(device.physical, device.queue_family, raw) }
                .vk("vkGetPhysicalDeviceSurfaceSupportKHR")?;
        if !presents {
            return Err(Error::Unsupported {
                what: format!("presenting to this window from queue family {}", device.queue_family),
                device: device.name(),
                fix: "choose another device with --device (parvo lists them when a name matches nothing)".into(),
            });
        }
        Ok(surface)
    }

    /// The surface's current capabilities (size limits, image counts, usages).
    pub fn capabilities(&self) -> Result<vk::SurfaceCapabilitiesKHR> {
        // SAFETY: plain query on a live surface.
        unsafe { self.loader.get_physical_device_surface_capabilities(self.device.physical, self.raw) }
            .vk("vkGetPhysicalDeviceSurfaceCapabilitiesKHR")
    }

    /// The formats (and colour spaces) the surface can show.
    pub fn formats(&self) -> Result<Vec<vk::SurfaceFormatKHR>> {
        // SAFETY: plain query on a live surface.
        unsafe { self.loader.get_physical_device_surface_formats(self.device.physical, self.raw) }
            .vk("vkGetPhysicalDeviceSurfaceFormatsKHR")
    }

    /// The present modes the surface supports (FIFO always).
    pub fn present_modes(&self) -> Result<Vec<vk::PresentModeKHR>> {
        // SAFETY: plain query on a live surface.
        unsafe { self.loader.get_physical_device_surface_present_modes(self.device.physical, self.raw) }
            .vk("vkGetPhysicalDeviceSurfacePresentModesKHR")
    }
}

impl Drop for Surface {
    fn drop(&mut self) {
        // SAFETY: every swapchain made for this surface is gone (the App drops them first).
        unsafe { self.loader.destroy_surface(self.raw, None) };
    }
}
