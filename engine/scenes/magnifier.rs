//! A strongly magnified texture drawn with one of five filters, read back to measure them:
//! the hardware's nearest and bilinear, and three bicubic filters written in
//! `shaders-glsl/bicubic.frag` (exact 16-tap B-spline, the B-spline from 4 bilinear fetches,
//! exact 16-tap Catmull–Rom), drawn by [`MagnifyPass`]. Lesson 08's tests and the
//! texture-coordinate report measure each filter against the continuous kernel
//! ([`crate::measure::bicubic`]) and time it; lesson 08's picture draws the same pass into an
//! 8-bit target, one panel per filter.
//!
//! The target is `R32G32B32A32_SFLOAT`, so an accuracy comparison is not hidden by 8-bit
//! rounding of the output.

use std::sync::Arc;

use ash::vk;

use crate::error::Result;
use crate::vulkan::device::Device;
use crate::vulkan::offscreen::OffscreenTarget;

pub use crate::scenes::magnify_pass::Method;
use crate::scenes::magnify_pass::{MagnifyPass, UvMap};

/// A 16×16 test texture with what filters struggle with: a hard-edged white disk, a
/// one-texel diagonal line, and a smooth colour ramp along the bottom rows.
pub fn test_card() -> image::RgbaImage {
    image::RgbaImage::from_fn(16, 16, |x, y| {
        let (fx, fy) = (x as f32 + 0.5, y as f32 + 0.5);
        if y >= 12 {
            let t = x as f32 / 15.0;
            return image::Rgba([(255.0 * t) as u8, 90, (255.0 * (1.0 - t)) as u8, 255]);
        }
        if (fx - 5.0).powi(2) + (fy - 6.0).powi(2) < 12.0 {
            return image::Rgba([255, 255, 255, 255]);
        }
        if x == y + 2 && x >= 9 {
            return image::Rgba([250, 200, 40, 255]);
        }
        image::Rgba([20, 30, 70, 255])
    })
}

/// Renders magnified views of one texture into a float target.
pub struct Magnifier {
    target: OffscreenTarget,
    pass: MagnifyPass,
}

impl Magnifier {
    /// Uploads `tex` and prepares a `width`×`height` float target.
    pub fn new(device: &Arc<Device>, tex: &image::RgbaImage, (width, height): (u32, u32)) -> Result<Self> {
        // A float target: the accuracy comparison must not be hidden by 8-bit rounding.
        let format = vk::Format::R32G32B32A32_SFLOAT;
        let target = OffscreenTarget::new(device, "bicubic target", width, height, format, false)?;
        Ok(Magnifier { target, pass: MagnifyPass::new(device, tex, format)? })
    }

    /// Draws the whole texture over the whole target with `method`, `repeats` times in one
    /// pass (to time it), and returns RGBA floats and the GPU milliseconds of the pass.
    pub fn render(&self, method: Method, repeats: u32) -> Result<(Vec<f32>, f64)> {
        let ms = self.target.render(method.name(), [0.0; 4], |cmd| {
            self.pass.record(cmd, method, UvMap::IDENTITY, repeats);
            Ok(())
        })?;
        Ok((self.target.read_f32()?, ms))
    }

    /// The texture's size in texels.
    pub fn texture_size(&self) -> (u32, u32) {
        self.pass.texture_size()
    }
}
