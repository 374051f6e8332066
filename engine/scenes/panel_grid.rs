//! A labelled multi-panel picture drawn live, in one pass: lessons 02, 03, 04, 08, 09 and 10
//! show the cases they compare side by side, each panel under a caption band that says what
//! it is, in the PNG and in the window alike.
//!
//! Why not label the PNG afterwards on the CPU? Because the window shows the same scene, and
//! a window capture and the PNG should agree pixel for pixel, captions included. The bands,
//! their text and the gaps do not change from frame to frame, so they are made once per size
//! on the CPU ([`GridLayout::backdrop`], the very pixels of
//! [`labelled_grid`](crate::text::label::labelled_grid)) and uploaded as one texture, the
//! **backdrop**. Each frame draws it 1:1 (`texelFetch`: the bytes arrive unchanged), then each
//! panel into its own viewport over it. A window that is resized gets a new layout and
//! backdrop (in `Scene::resize` or on a key, never per frame).

use std::sync::Arc;

use ash::vk;

use crate::error::Result;
use crate::lesson::GRID_GREY;
use crate::scene::{Pointer, TargetDesc};
use crate::text::label::GridLayout;
use crate::texture;
use crate::texture::mip_chain::srgb_to_linear;
use crate::vulkan::commands::{draw, set_viewport_and_scissor};
use crate::vulkan::descriptors::{Binding, DescriptorSet};
use crate::vulkan::device::Device;
use crate::vulkan::offscreen::{Load, OffscreenTarget};
use crate::vulkan::pipeline::{GraphicsDesc, GraphicsPipeline};
use crate::vulkan::sampler::{Sampler, SamplerDesc};
use crate::vulkan::shaders;

/// What fills a panel's place in the backdrop, under the panel: the grid's grey, the colour
/// a lesson's 3D panels show behind their object (lessons 02 and 10), or a checkerboard under
/// panels with transparent parts (lesson 09).
pub type PanelBackground = fn(u32, u32) -> image::RgbaImage;

/// The grid's grey: panels that cover their place entirely.
pub fn plain_background(width: u32, height: u32) -> image::RgbaImage {
    image::RgbaImage::from_pixel(width, height, image::Rgba([GRID_GREY, GRID_GREY, GRID_GREY, 255]))
}

/// The current backdrop: its layout and labels, and the texture's descriptor set (which keeps
/// the texture alive).
struct Backdrop {
    layout: GridLayout,
    labels: Vec<String>,
    set: DescriptorSet,
}

/// The backdrop of a labelled grid and the pipeline that draws it (see the module docs).
pub struct PanelGrid {
    backdrop: Option<Backdrop>,
    pipeline: GraphicsPipeline,
    sampler: Arc<Sampler>,
    // Only its layout is used (the pipeline's): every backdrop's set has the same single
    // binding, so it is compatible.
    _layout_set: DescriptorSet,
    background: PanelBackground,
    format: vk::Format,
    device: Arc<Device>,
}

impl PanelGrid {
    /// A grid that draws into targets described by `target` (the scene's: `R8G8B8A8_UNORM` or
    /// `_SRGB`, with or without depth). The backdrop texture gets the target's format, so its
    /// bytes pass through unchanged either way.
    pub fn new(device: &Arc<Device>, target: TargetDesc, background: PanelBackground) -> Result<Self> {
        // texelFetch ignores the sampler's filter, but a combined image sampler needs one.
        let sampler = Sampler::new(device, "backdrop nearest", SamplerDesc::NEAREST)?;
        // A 1×1 texture, only so the pipeline has its set layout before the first backdrop.
        let placeholder =
            texture::upload_rgba8(device, "backdrop placeholder", &plain_background(1, 1), target.format)?;
        let layout_set =
            DescriptorSet::new(device, "backdrop layout set", &[Binding::fragment_texture(&placeholder, &sampler)])?;
        let pipeline = GraphicsPipeline::new(
            device,
            &GraphicsDesc {
                set_layouts: &[layout_set.layout],
                // With a depth target the pipeline must name its format (dynamic rendering).
                // The backdrop's triangle lies at depth 0 and must not write it: the panels'
                // 3D drawings, drawn next, test against the cleared depth of 1.
                depth_format: target.depth.then_some(OffscreenTarget::DEPTH_FORMAT),
                depth_write: false,
                ..GraphicsDesc::new(
                    "panel backdrop",
                    shaders::FULLSCREEN_TRIANGLE_VERT,
                    shaders::PANEL_BACKDROP_FRAG,
                    target.format,
                )
            },
        )?;
        Ok(PanelGrid {
            backdrop: None,
            pipeline,
            sampler,
            _layout_set: layout_set,
            background,
            format: target.format,
            device: device.clone(),
        })
    }

    /// Lays out one panel per label, `columns` wide, as large as `size` (the target) allows,
    /// and makes the backdrop if the layout or the labels changed. Returns the layout.
    pub fn arrange(&mut self, labels: &[&str], columns: usize, size: (u32, u32)) -> Result<GridLayout> {
        let layout = GridLayout::fit(labels.len(), columns, size)?;
        let same = self.backdrop.as_ref().is_some_and(|b| b.layout == layout && b.labels.iter().eq(labels.iter()));
        if !same {
            let image = layout.backdrop(labels, self.background)?;
            let tex = texture::upload_rgba8(&self.device, "panel grid backdrop", &image, self.format)?;
            let set =
                DescriptorSet::new(&self.device, "backdrop set", &[Binding::fragment_texture(&tex, &self.sampler)])?;
            // The old backdrop is freed here: the scene's caller waits for the GPU before a
            // resize or a key (the window) or has not submitted yet (headless).
            self.backdrop = Some(Backdrop { layout, labels: labels.iter().map(|l| l.to_string()).collect(), set });
        }
        Ok(layout)
    }

    /// The current layout (after [`PanelGrid::arrange`]).
    pub fn layout(&self) -> Option<GridLayout> {
        self.backdrop.as_ref().map(|b| b.layout)
    }

    /// The viewport of panel `index` in the current layout.
    pub fn viewport(&self, index: usize) -> vk::Rect2D {
        let [x, y, w, h] = self.layout().map(|l| l.panel_rect(index)).unwrap_or([0, 0, 1, 1]);
        vk::Rect2D { offset: vk::Offset2D { x: x as i32, y: y as i32 }, extent: vk::Extent2D { width: w, height: h } }
    }

    /// Pointer input over any panel as if it were over the same place of the first panel (in
    /// a gap or a band: of the nearest panel): the lessons whose panels show the same texture
    /// region move them all with one [`PanZoom`](crate::geometry::pan_zoom::PanZoom) that maps
    /// the first panel.
    pub fn to_first_panel(&self, input: Pointer) -> Pointer {
        let Some(layout) = self.layout() else { return input };
        let shift = |x: f32, y: f32| {
            let ([x0, y0, ..], [xi, yi, ..]) = (layout.panel_rect(0), layout.panel_rect(layout.nearest_panel(x, y)));
            (x - xi as f32 + x0 as f32, y - yi as f32 + y0 as f32)
        };
        match input {
            Pointer::Wheel { lines, x, y } => {
                let (x, y) = shift(x, y);
                Pointer::Wheel { lines, x, y }
            }
            Pointer::Drag { button, dx, dy, x, y } => {
                let (x, y) = shift(x, y);
                Pointer::Drag { button, dx, dy, x, y }
            }
        }
    }

    /// Records the whole picture into `target`: a clear (the grid's grey, for whatever the
    /// layout leaves over at the right and bottom, and depth to 1), the backdrop, and then
    /// `panel(cmd, index)` for every panel with the viewport and scissor set to it.
    pub fn record(
        &self,
        cmd: vk::CommandBuffer,
        target: &OffscreenTarget,
        mut panel: impl FnMut(vk::CommandBuffer, usize) -> Result<()>,
    ) -> Result<()> {
        // A clear colour is given in the target's encoding: linear light for an sRGB target.
        let grey = if self.format == vk::Format::R8G8B8A8_SRGB {
            srgb_to_linear(GRID_GREY)
        } else {
            f32::from(GRID_GREY) / 255.0
        };
        let clear = Load::Clear([grey, grey, grey, 1.0]);
        let Some(backdrop) = &self.backdrop else {
            return target.record_pass(cmd, clear, |_| Ok(()));
        };
        let (w, h) = backdrop.layout.size();
        // Each rectangle's scissor is clipped to the target: a window smaller than the smallest
        // grid (one pixel per panel) still gets that grid, which then overflows it.
        let size = target.size();
        let set = |cmd, rect: vk::Rect2D| set_viewport_and_scissor(&self.device, cmd, rect, clip(rect, size));
        target.record_pass(cmd, clear, |cmd| {
            // The backdrop's own size, not the target's: every fetch lands inside the texture.
            set(cmd, vk::Rect2D { offset: vk::Offset2D::default(), extent: vk::Extent2D { width: w, height: h } });
            self.pipeline.bind(cmd, Some(backdrop.set.set));
            draw(&self.device, cmd, 3);
            for index in 0..backdrop.layout.count {
                set(cmd, self.viewport(index));
                panel(cmd, index)?;
            }
            Ok(())
        })
    }
}

/// The part of `rect` inside a target of `size` (empty, at the nearest edge, when none is).
fn clip(rect: vk::Rect2D, (width, height): (u32, u32)) -> vk::Rect2D {
    let span = |start: i32, len: u32, limit: u32| {
        let (lo, hi) = (i64::from(start), i64::from(start) + i64::from(len));
        let lo = lo.clamp(0, i64::from(limit));
        (lo as u32, (hi.clamp(lo, i64::from(limit)) - lo) as u32)
    };
    let ((x, w), (y, h)) =
        (span(rect.offset.x, rect.extent.width, width), span(rect.offset.y, rect.extent.height, height));
    vk::Rect2D { offset: vk::Offset2D { x: x as i32, y: y as i32 }, extent: vk::Extent2D { width: w, height: h } }
}

#[cfg(test)]
mod tests {
    use super::clip;
    use ash::vk;

    #[test]
    fn scissors_stay_inside_the_target() {
        let r = |x, y, w, h| vk::Rect2D { offset: vk::Offset2D { x, y }, extent: vk::Extent2D { width: w, height: h } };
        assert_eq!(clip(r(4, 4, 10, 10), (100, 100)), r(4, 4, 10, 10), "inside: unchanged");
        assert_eq!(clip(r(90, 95, 20, 20), (100, 100)), r(90, 95, 10, 5), "across the corner: cut");
        let outside = clip(r(120, 4, 10, 10), (100, 100));
        assert_eq!((outside.extent.width, outside.offset.x), (0, 100), "outside: empty, at the edge");
        assert_eq!(clip(r(-5, 0, 10, 10), (100, 100)), r(0, 0, 5, 10), "left of the target: cut");
    }
}
