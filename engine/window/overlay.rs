//! The status overlay: a few lines of text drawn over the picture, from the font atlas
//! (`engine/text/font_atlas.rs`) uploaded as an `R8_UNORM` texture.
//!
//! Each character is one quad (two triangles, six vertices) whose texture coordinates select
//! its glyph in the atlas; a dark translucent box behind the lines keeps them readable on any
//! picture. The quads are built on the CPU when the text changes and written into a
//! host-visible vertex buffer, one buffer per frame in flight: the GPU may still be reading
//! the other frame's buffer while we write this one. Nothing is created per frame.
//!
//! The overlay draws in its own pass over the scene's pass (`Load::Keep`), before the blit to
//! the swapchain, so it appears in the window but never in the scene's own pixels: the window
//! tests capture with `--no-overlay`, and `S` saves the scene without it.

use std::sync::Arc;

use ash::vk;

use crate::error::Result;
use crate::geometry::vertex::VertexLayout;
use crate::text::font_atlas::FontAtlas;
use crate::texture;
use crate::vulkan::buffer::{Buffer, MemoryLocation};
use crate::vulkan::descriptors::{Binding, DescriptorSet};
use crate::vulkan::device::Device;
use crate::vulkan::image::ImageDesc;
use crate::vulkan::offscreen::{Load, OffscreenTarget};
use crate::vulkan::pipeline::{GraphicsDesc, GraphicsPipeline};
use crate::vulkan::sampler::{Sampler, SamplerDesc};
use crate::vulkan::shaders;
use crate::window::frames::FRAMES_IN_FLIGHT;

/// One overlay vertex: where (pixels), which atlas texel (normalised) and what colour.
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
struct OverlayVertex {
    position: [f32; 2],
    uv: [f32; 2],
    colour: [f32; 4],
}

/// The push constants of `overlay.vert`.
#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct Push {
    target_size: [f32; 2],
}

/// The most characters drawn at once (a status line and a help line fit easily): the size of
/// each per-frame vertex buffer, 6 vertices of 32 bytes per character, 96 KiB.
const MAX_QUADS: usize = 512;
/// The glyphs' size in pixels: readable at 800×600, small enough to cover little.
const FONT_PIXELS: f32 = 15.0;
/// Distance of the box from the window's corner, and of the text from the box's edge.
const MARGIN: f32 = 8.0;
const PADDING: f32 = 6.0;
/// The box: black at 60 % opacity, dark enough for white text over a bright sky.
const BOX: [f32; 4] = [0.0, 0.0, 0.0, 0.6];
/// The first line white, the others light grey.
const TEXT: [[f32; 4]; 2] = [[1.0, 1.0, 1.0, 1.0], [0.75, 0.75, 0.75, 1.0]];

/// The overlay's pipeline, atlas texture and per-frame vertex buffers.
pub struct Overlay {
    // The set keeps the atlas texture and its sampler alive.
    pipeline: GraphicsPipeline,
    set: DescriptorSet,
    vertices: Vec<Buffer>,
    // What each frame slot's buffer holds now: its text and its vertex count.
    written: Vec<(Vec<(usize, String)>, u32)>,
    atlas: FontAtlas,
    device: Arc<Device>,
}

impl Overlay {
    /// Rasterises the atlas, uploads it and builds the pipeline for targets of `format`.
    pub fn new(device: &Arc<Device>, format: vk::Format) -> Result<Self> {
        let atlas = FontAtlas::new(FONT_PIXELS)?;
        let texture = texture::upload(
            device,
            ImageDesc::new_2d(
                "font atlas",
                atlas.width,
                atlas.height,
                vk::Format::R8_UNORM,
                vk::ImageUsageFlags::empty(),
            ),
            &[&atlas.coverage],
        )?;
        // NEAREST: glyph quads sit on whole pixels at the atlas's own scale, so each pixel
        // centre falls on one texel centre and reads it exactly; clamp, so no neighbour
        // glyph bleeds in at a rectangle's edge.
        let sampler = Sampler::new(device, "font atlas", SamplerDesc::NEAREST)?;
        let set = DescriptorSet::new(device, "overlay", &[Binding::fragment_texture(&texture, &sampler)])?;
        // The Rust struct and the layout must agree byte for byte.
        debug_assert_eq!(VertexLayout::QUAD_RGBA.stride() as usize, std::mem::size_of::<OverlayVertex>());
        let pipeline = GraphicsPipeline::new(
            device,
            &GraphicsDesc {
                vertex_layout: Some(VertexLayout::QUAD_RGBA),
                set_layouts: &[set.layout],
                push_constant_bytes: std::mem::size_of::<Push>() as u32,
                alpha_blend: true,
                ..GraphicsDesc::new("overlay", shaders::OVERLAY_VERT, shaders::OVERLAY_FRAG, format)
            },
        )?;
        let bytes = (MAX_QUADS * 6 * std::mem::size_of::<OverlayVertex>()) as u64;
        let vertices = (0..FRAMES_IN_FLIGHT)
            .map(|i| {
                Buffer::new(
                    device,
                    &format!("overlay vertices {i}"),
                    bytes,
                    vk::BufferUsageFlags::VERTEX_BUFFER,
                    MemoryLocation::CpuToGpu,
                )
            })
            .collect::<Result<Vec<_>>>()?;
        Ok(Overlay {
            pipeline,
            set,
            vertices,
            written: vec![(Vec::new(), 0); FRAMES_IN_FLIGHT],
            atlas,
            device: device.clone(),
        })
    }

    /// Splits lines wider than `width` pixels after their " · " and ", " separators, so a
    /// small window shows every item rather than cutting them off. Each piece keeps the index
    /// of the line it came from (its colour).
    fn wrap(&self, lines: &[String], width: f32) -> Vec<(usize, String)> {
        let room = width - 2.0 * (MARGIN + PADDING);
        let mut out = Vec::new();
        for (i, line) in lines.iter().enumerate() {
            // Pieces that end with their separator ("stage b: the normal map, ").
            let mut pieces = Vec::new();
            let mut rest = line.as_str();
            while let Some(at) = [" · ", ", "].iter().filter_map(|sep| rest.find(sep).map(|p| p + sep.len())).min() {
                pieces.push(&rest[..at]);
                rest = &rest[at..];
            }
            pieces.push(rest);
            let mut current = String::new();
            for piece in pieces {
                if !current.is_empty() && self.atlas.text_width(format!("{current}{piece}").trim_end()) > room {
                    out.push((i, current.trim_end().trim_end_matches(['·', ',']).trim_end().to_string()));
                    current.clear();
                }
                current.push_str(piece);
            }
            out.push((i, current));
        }
        out
    }

    /// The quads for `lines`: the box, then every glyph, clipped to [`MAX_QUADS`].
    fn layout(&self, lines: &[(usize, String)]) -> Vec<OverlayVertex> {
        let a = &self.atlas;
        let (aw, ah) = (a.width as f32, a.height as f32);
        let mut out = Vec::new();
        let mut quad = |x0: f32, y0: f32, x1: f32, y1: f32, uv0: [f32; 2], uv1: [f32; 2], colour: [f32; 4]| {
            if out.len() / 6 >= MAX_QUADS {
                return;
            }
            let v = |x, y, u, t| OverlayVertex { position: [x, y], uv: [u, t], colour };
            let (tl, tr, bl, br) = (
                v(x0, y0, uv0[0], uv0[1]),
                v(x1, y0, uv1[0], uv0[1]),
                v(x0, y1, uv0[0], uv1[1]),
                v(x1, y1, uv1[0], uv1[1]),
            );
            out.extend([tl, bl, br, tl, br, tr]);
        };
        let width = lines.iter().map(|(_, l)| a.text_width(l)).fold(0.0, f32::max);
        let height = lines.len() as f32 * a.line_height as f32;
        // The box samples the solid block: coverage 1 everywhere inside it.
        let solid = [(a.solid[0] as f32 + 1.0) / aw, (a.solid[1] as f32 + 1.0) / ah];
        quad(MARGIN, MARGIN, MARGIN + width.ceil() + 2.0 * PADDING, MARGIN + height + 2.0 * PADDING, solid, solid, BOX);
        for (row, (source, line)) in lines.iter().enumerate() {
            let top = MARGIN + PADDING + (row as u32 * a.line_height) as f32;
            let mut pen = MARGIN + PADDING;
            for c in line.chars() {
                let Some(g) = a.glyph(c) else { continue };
                if g.rect[2] > 0 {
                    // Whole pixels: the pen rounded, plus the glyph's integer offset.
                    let x = pen.round() + g.offset[0] as f32;
                    let y = top + g.offset[1] as f32;
                    let [gx, gy, gw, gh] = g.rect.map(|v| v as f32);
                    let uv0 = [gx / aw, gy / ah];
                    let uv1 = [(gx + gw) / aw, (gy + gh) / ah];
                    quad(x, y, x + gw, y + gh, uv0, uv1, TEXT[(*source).min(1)]);
                }
                pen += g.advance;
            }
        }
        out
    }

    /// Records the overlay pass for frame slot `slot`: `lines` of text over what `target`
    /// holds. Rewrites the slot's vertex buffer only when its text changed; the caller has
    /// waited for the slot's fence, so the GPU no longer reads that buffer.
    pub fn record(
        &mut self,
        cmd: vk::CommandBuffer,
        target: &OffscreenTarget,
        slot: usize,
        lines: &[String],
    ) -> Result<()> {
        let (w, h) = target.size();
        let lines = self.wrap(lines, w as f32);
        if self.written[slot].0 != lines {
            let vertices = self.layout(&lines);
            self.vertices[slot].write(0, bytemuck::cast_slice(&vertices))?;
            self.written[slot] = (lines, vertices.len() as u32);
        }
        let count = self.written[slot].1;
        let push = Push { target_size: [w as f32, h as f32] };
        target.record_pass(cmd, Load::Keep, |cmd| {
            self.pipeline.bind(cmd, Some(self.set.set));
            self.pipeline.push(cmd, &push);
            // SAFETY: `cmd` is recording inside the pass; the buffer holds `count` vertices.
            unsafe {
                self.device.raw.cmd_bind_vertex_buffers(cmd, 0, &[self.vertices[slot].raw], &[0]);
                self.device.raw.cmd_draw(cmd, count, 1, 0, 0);
            }
            Ok(())
        })
    }
}
