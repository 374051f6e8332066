//! An extra view of an image, owned: e.g. a one-channel texture seen as luminance through a
//! component swizzle. Destroyed on `Drop`, so it must be dropped before its image.

use std::sync::Arc;

use ash::vk;

use crate::error::Result;
use crate::vulkan::device::Device;
use crate::vulkan::image::Image;

/// A `VkImageView` of every level and layer of an [`Image`], with a component mapping.
pub struct ImageView {
    /// The view handle (for descriptor sets).
    pub raw: vk::ImageView,
    device: Arc<Device>,
}

impl ImageView {
    /// Creates a 2D (or `ty`) view of `image` whose channels are rearranged by `components`:
    /// `vk::ComponentMapping { r: R, g: R, b: R, a: ONE }` reads an `R8` texture as grey.
    pub fn new(
        device: &Arc<Device>,
        image: &Image,
        ty: vk::ImageViewType,
        components: vk::ComponentMapping,
        name: &str,
    ) -> Result<Self> {
        Ok(ImageView { raw: image.create_view(ty, components, name)?, device: device.clone() })
    }
}

impl Drop for ImageView {
    fn drop(&mut self) {
        // SAFETY: the GPU is idle when lessons drop resources; the image outlives the view
        // because owners declare views after (dropped before) their images.
        unsafe { self.device.raw.destroy_image_view(self.raw, None) };
    }
}
