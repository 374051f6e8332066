//! An extra view of an image, owned: e.g. a one-channel texture seen as luminance through a
//! component swizzle. The view holds its image by `Arc`, so the image outlives it.

use std::sync::Arc;

use ash::vk;

use crate::error::Result;
use crate::vulkan::image::Image;

/// A `VkImageView` of every level and layer of an [`Image`], with a component mapping.
pub struct ImageView {
    /// The view handle (for descriptor sets).
    pub raw: vk::ImageView,
    // Vulkan requires the image to outlive its views; holding it here guarantees that.
    image: Arc<Image>,
}

impl ImageView {
    /// Creates a 2D (or `ty`) view of `image` whose channels are rearranged by `components`:
    /// `vk::ComponentMapping { r: R, g: R, b: R, a: ONE }` reads an `R8` texture as grey.
    pub fn new(
        image: &Arc<Image>,
        ty: vk::ImageViewType,
        components: vk::ComponentMapping,
        name: &str,
    ) -> Result<Arc<Self>> {
        Ok(Arc::new(ImageView { raw: image.create_view(ty, components, name)?, image: image.clone() }))
    }
}

impl Drop for ImageView {
    fn drop(&mut self) {
        // The image (held above) is still alive; `destroy_view` needs the GPU idle, which it
        // is when owners drop resources.
        self.image.destroy_view(self.raw);
    }
}
