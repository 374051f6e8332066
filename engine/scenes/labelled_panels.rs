//! A multi-panel picture drawn by one scene, labelled inside the image: the panels side by
//! side in one pass (a viewport each), then the picture's *frame* over them, the dark gaps and
//! a caption band above each panel, exactly as [`crate::text::label::labelled_grid`] lays out
//! separate images.
//!
//! Why not label the PNG afterwards on the CPU? Because the window shows the same scene: the
//! frame is a texture made once per picture size (on the CPU, from the font atlas), drawn by
//! the scene in both paths, so a window capture and the PNG agree pixel for pixel, captions
//! included. Lessons 02, 03 and 04 use it for their multi-panel pictures.

use std::sync::Arc;

use ash::vk;

use crate::error::{Error, Result};
use crate::scene::TargetDesc;
use crate::text::label::labelled_grid;
use crate::vulkan::commands::{draw, set_viewport};
use crate::vulkan::descriptors::{Binding, DescriptorSet};
use crate::vulkan::device::Device;
use crate::vulkan::offscreen::OffscreenTarget;
use crate::vulkan::pipeline::{GraphicsDesc, GraphicsPipeline};
use crate::vulkan::sampler::{Sampler, SamplerDesc};
use crate::vulkan::shaders;

/// The background of gaps and caption bands: the colour of [`crate::lesson::grid`]'s gaps
/// and of the label bands, so the frame image and a CPU-made grid look the same.
const BACKGROUND: image::Rgba<u8> = image::Rgba([20, 20, 20, 255]);

/// Where the panels of a labelled grid lie: `columns` wide, each panel with a one-line caption
/// band above it, gaps around, in a picture of [`PanelLayout::size`].
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct PanelLayout {
    labels: Vec<String>,
    columns: u32,
    rows: u32,
    panel: (u32, u32),
    gap: u32,
    band: u32,
    size: (u32, u32),
}

impl PanelLayout {
    /// The layout of panels of `panel` pixels, one per label, `columns` wide: the picture is
    /// exactly as large as [`labelled_grid`] makes of such panels (the lesson's PNG size).
    pub fn around(labels: &[&str], columns: usize, panel: (u32, u32)) -> Result<Self> {
        let (gap, band) = gap_and_band()?;
        let (columns, rows) = grid_shape(labels.len(), columns)?;
        let size = (columns * panel.0 + (columns + 1) * gap, rows * (panel.1 + band) + (rows + 1) * gap);
        let labels = labels.iter().map(|l| l.to_string()).collect();
        Ok(PanelLayout { labels, columns, rows, panel, gap, band, size })
    }

    /// The largest panels that fit a picture of `size` (a window's size): the inverse of
    /// [`PanelLayout::around`], which gives back the same panels for the size it made. What is
    /// left over at the right and bottom is background.
    pub fn fit(labels: &[&str], columns: usize, size: (u32, u32)) -> Result<Self> {
        let (gap, band) = gap_and_band()?;
        let (c, r) = grid_shape(labels.len(), columns)?;
        let panel = (
            (size.0.saturating_sub((c + 1) * gap) / c).max(1),
            (size.1.saturating_sub((r + 1) * gap) / r).saturating_sub(band).max(1),
        );
        let mut layout = PanelLayout::around(labels, columns, panel)?;
        layout.size = (size.0.max(layout.size.0), size.1.max(layout.size.1));
        Ok(layout)
    }

    /// The picture's size in pixels.
    pub fn size(&self) -> (u32, u32) {
        self.size
    }

    /// One panel's size in pixels.
    pub fn panel(&self) -> (u32, u32) {
        self.panel
    }

    /// How many panels.
    pub fn len(&self) -> usize {
        self.labels.len()
    }

    /// Whether the layout has no panels (never: [`PanelLayout::around`] refuses that).
    pub fn is_empty(&self) -> bool {
        self.labels.is_empty()
    }

    /// The rectangle of panel `index` (row by row), below its caption band.
    pub fn rect(&self, index: usize) -> vk::Rect2D {
        let (c, r) = (index as u32 % self.columns, index as u32 / self.columns);
        let x = self.gap + c * (self.panel.0 + self.gap);
        let y = self.gap + r * (self.panel.1 + self.band + self.gap) + self.band;
        vk::Rect2D {
            offset: vk::Offset2D { x: x as i32, y: y as i32 },
            extent: vk::Extent2D { width: self.panel.0, height: self.panel.1 },
        }
    }

    /// The picture without its panels: background, gaps and captions, transparent (alpha 0)
    /// where the panels go. It is [`labelled_grid`] of empty panels, so the captions are
    /// drawn exactly where the CPU-made grid draws them.
    pub fn frame_image(&self) -> Result<image::RgbaImage> {
        let empty = image::RgbaImage::from_pixel(self.panel.0, self.panel.1, image::Rgba([0, 0, 0, 0]));
        let panels: Vec<(&image::RgbaImage, &str)> = self.labels.iter().map(|l| (&empty, l.as_str())).collect();
        let grid = labelled_grid(&panels, self.columns as usize)?;
        let mut frame = image::RgbaImage::from_pixel(self.size.0, self.size.1, BACKGROUND);
        image::imageops::replace(&mut frame, &grid, 0, 0);
        Ok(frame)
    }
}

/// The gap and caption band of [`labelled_grid`], measured on a grid of one 1×1 panel: its
/// width is 1 + 2 gaps, its height 1 + band + 2 gaps (so they are never restated here).
fn gap_and_band() -> Result<(u32, u32)> {
    let probe = labelled_grid(&[(&image::RgbaImage::new(1, 1), "probe")], 1)?;
    let gap = (probe.width() - 1) / 2;
    Ok((gap, probe.height() - 1 - 2 * gap))
}

fn grid_shape(count: usize, columns: usize) -> Result<(u32, u32)> {
    if count == 0 || columns == 0 {
        return Err(Error::invalid("panel layout", format!("{count} panels in {columns} columns: need at least one")));
    }
    let columns = columns.min(count);
    Ok((columns as u32, count.div_ceil(columns) as u32))
}

/// A [`PanelLayout`] on the GPU: the frame image as a texture (made again only when the
/// picture's size changes, never per frame) and the pipeline that draws it over the panels.
pub struct LabelledPanels {
    labels: Vec<String>,
    columns: usize,
    layout: PanelLayout,
    // The set keeps the frame texture and the sampler alive.
    set: DescriptorSet,
    pipeline: GraphicsPipeline,
    sampler: Arc<Sampler>,
    target: TargetDesc,
    device: Arc<Device>,
}

impl LabelledPanels {
    /// Prepares the frame of a picture of `labels.len()` panels, `columns` wide, for targets
    /// described by `target` (the scene's). Its size is set by [`LabelledPanels::resize`].
    pub fn new(device: &Arc<Device>, labels: &[&str], columns: usize, target: TargetDesc) -> Result<Self> {
        let layout = PanelLayout::around(labels, columns, (1, 1))?;
        // texelFetch ignores the sampler's filter, but a combined image sampler needs one.
        let sampler = Sampler::new(device, "panel frame sampler", SamplerDesc::NEAREST)?;
        let set = Self::frame_set(device, &layout, &sampler, target.format)?;
        let pipeline = GraphicsPipeline::new(
            device,
            &GraphicsDesc {
                set_layouts: &[set.layout],
                // With a depth target the pipeline must name its format (dynamic rendering).
                // The frame's triangle lies at depth 0, in front of everything, so the test
                // always passes: it is drawn last and covers only gaps and bands.
                depth_format: target.depth.then_some(OffscreenTarget::DEPTH_FORMAT),
                // "Over" with alpha 1 (frame) or 0 (panels): exactly the frame's or the panel's bytes.
                alpha_blend: true,
                ..GraphicsDesc::new(
                    "panel frame",
                    shaders::FULLSCREEN_TRIANGLE_VERT,
                    shaders::PANEL_FRAME_FRAG,
                    target.format,
                )
            },
        )?;
        Ok(LabelledPanels {
            labels: labels.iter().map(|l| l.to_string()).collect(),
            columns,
            layout,
            set,
            pipeline,
            sampler,
            target,
            device: device.clone(),
        })
    }

    /// The frame image of `layout` as a texture, in the target's format (an sRGB texture
    /// decodes what an sRGB target encodes again: the same bytes either way).
    fn frame_set(
        device: &Arc<Device>,
        layout: &PanelLayout,
        sampler: &Arc<Sampler>,
        format: vk::Format,
    ) -> Result<DescriptorSet> {
        let image = crate::texture::upload_rgba8(device, "panel frame", &layout.frame_image()?, format)?;
        DescriptorSet::new(device, "panel frame", &[Binding::fragment_texture(&image, sampler)])
    }

    /// The picture is now `width`×`height`: the largest panels that fit, and their frame.
    /// (The caller has waited for the GPU: the old frame texture may go.)
    pub fn resize(&mut self, width: u32, height: u32) -> Result<()> {
        let labels: Vec<&str> = self.labels.iter().map(String::as_str).collect();
        let layout = PanelLayout::fit(&labels, self.columns, (width, height))?;
        if layout != self.layout {
            self.set = Self::frame_set(&self.device, &layout, &self.sampler, self.target.format)?;
            self.layout = layout;
        }
        Ok(())
    }

    /// The current layout.
    pub fn layout(&self) -> &PanelLayout {
        &self.layout
    }

    /// Sets the viewport and scissor to panel `index`: what follows draws into it alone.
    pub fn viewport(&self, cmd: vk::CommandBuffer, index: usize) {
        set_viewport(&self.device, cmd, self.layout.rect(index));
    }

    /// Draws the frame over the whole target, after the panels, inside the same pass.
    pub fn draw_frame(&self, cmd: vk::CommandBuffer) {
        let (width, height) = self.layout.size();
        let whole = vk::Rect2D { offset: vk::Offset2D { x: 0, y: 0 }, extent: vk::Extent2D { width, height } };
        set_viewport(&self.device, cmd, whole);
        self.pipeline.bind(cmd, Some(self.set.set));
        draw(&self.device, cmd, 3);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fit_inverts_around_and_the_frame_matches_a_labelled_grid() {
        let labels = ["nearest", "linear", "cubic"];
        let layout = PanelLayout::around(&labels, 2, (40, 30)).unwrap();
        assert_eq!(PanelLayout::fit(&labels, 2, layout.size()).unwrap(), layout);
        // The frame is the labelled grid of the same panels, with the panels cut out.
        let panel = image::RgbaImage::from_pixel(40, 30, image::Rgba([200, 10, 10, 255]));
        let grid = labelled_grid(&[(&panel, "nearest"), (&panel, "linear"), (&panel, "cubic")], 2).unwrap();
        assert_eq!(grid.dimensions(), layout.size());
        let frame = layout.frame_image().unwrap();
        for (x, y, p) in frame.enumerate_pixels() {
            let inside = (0..3).any(|i| {
                let r = layout.rect(i);
                let (x0, y0) = (r.offset.x as u32, r.offset.y as u32);
                (x0..x0 + r.extent.width).contains(&x) && (y0..y0 + r.extent.height).contains(&y)
            });
            if inside {
                assert_eq!(p[3], 0, "panel pixel {x},{y} must be transparent");
                assert_eq!(grid.get_pixel(x, y), &image::Rgba([200, 10, 10, 255]), "{x},{y} is a panel in the grid");
            } else if x < grid.width() && y < grid.height() {
                assert_eq!(p, grid.get_pixel(x, y), "frame pixel {x},{y}");
            }
        }
        // A larger window: larger panels, the rest background.
        let big = PanelLayout::fit(&labels, 2, (300, 200)).unwrap();
        assert!(big.panel().0 > 40 && big.size() == (300, 200));
        assert!(PanelLayout::around(&[], 2, (4, 4)).is_err());
    }
}
