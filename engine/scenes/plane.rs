//! The tilted-plane scene: the classic picture for minification, mipmaps and anisotropy.
//!
//! A textured ground plane runs from under the camera to a far horizon. Near the bottom of
//! the image one texel covers several pixels (magnification); towards the horizon one pixel
//! covers many texels, and more along the view direction than across it (an anisotropic
//! footprint). Without mipmaps that region flickers and shows moiré; with mipmaps it blurs;
//! anisotropic filtering keeps the detail across the view direction.
//!
//! The GPU side (`shaders-glsl/plane.frag`) finds each pixel's texture coordinate by
//! intersecting the view ray with the plane. [`PlaneCamera::uv_at`] does the same on the
//! CPU for any point of a pixel, so [`ground_truth`] can average the texture over each
//! pixel's exact footprint. Lessons 06 and 07 and `report_filtering` share this scene.

use std::sync::Arc;

use ash::vk;

use crate::error::Result;
use crate::texture::mip_chain::{linear_to_srgb, srgb_to_linear, FilterMode, MipChain};
use crate::texture::reference_sampler::{supersample_pixel, RefImage};
use crate::texture::{self, blit_chain, MipGen};
use crate::vulkan::descriptors::{Binding, DescriptorSet};
use crate::vulkan::device::Device;
use crate::vulkan::image::Image;
use crate::vulkan::offscreen::{Load, OffscreenTarget};
use crate::vulkan::pipeline::{GraphicsDesc, GraphicsPipeline};
use crate::vulkan::sampler::{Sampler, SamplerDesc};
use crate::vulkan::shaders;

/// Where the camera is and how the texture lies on the plane.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlaneCamera {
    /// Eye height above the plane (world units).
    pub height: f32,
    /// Vertical field of view in degrees.
    pub fov_y_deg: f32,
    /// How far the camera looks down from the horizontal, in degrees.
    pub pitch_deg: f32,
    /// Texture repeats per world unit (REPEAT addressing tiles it).
    pub repeats_per_unit: f32,
    /// The plane ends at this distance from the eye (beyond it: sky). Keeping it finite keeps
    /// the farthest footprints a few dozen texels long, so the ground truth stays exact.
    pub far: f32,
    /// How far the camera has moved forward (world units): animating it shows flicker.
    pub forward: f32,
}

impl PlaneCamera {
    /// The course's classic view: low camera, looking slightly down, plane to a far horizon.
    pub const CLASSIC: PlaneCamera =
        PlaneCamera { height: 1.0, fov_y_deg: 60.0, pitch_deg: 18.0, repeats_per_unit: 0.5, far: 40.0, forward: 0.0 };

    /// The texture coordinate seen at the continuous pixel position `(x, y)` of a
    /// `width`×`height` image (pixel centres are at `+0.5`), or `None` for sky.
    pub fn uv_at(&self, x: f64, y: f64, width: u32, height: u32) -> Option<[f64; 2]> {
        let ndc = [x / f64::from(width) * 2.0 - 1.0, y / f64::from(height) * 2.0 - 1.0];
        let tan = (f64::from(self.fov_y_deg).to_radians() * 0.5).tan();
        let aspect = f64::from(width) / f64::from(height);
        let d = [ndc[0] * tan * aspect, -ndc[1] * tan, 1.0];
        let p = f64::from(self.pitch_deg).to_radians();
        let w = [d[0], d[1] * p.cos() - d[2] * p.sin(), d[1] * p.sin() + d[2] * p.cos()];
        if w[1] >= 0.0 {
            return None;
        }
        let t = f64::from(self.height) / -w[1];
        let len = (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]).sqrt();
        if t * len > f64::from(self.far) {
            return None;
        }
        let s = f64::from(self.repeats_per_unit);
        Some([w[0] * t * s, (w[2] * t + f64::from(self.forward)) * s])
    }

    /// The window's mouse on this camera (lessons 06 and 07): dragging up with the left button
    /// looks up towards the horizon, down looks down at the plane; each wheel notch narrows
    /// the field of view by 10 % (zoom in) or widens it. Returns whether the view changed.
    pub fn pointer(&mut self, input: crate::scene::Pointer) -> bool {
        use crate::scene::{Button, Pointer};
        match input {
            Pointer::Drag { button: Button::Left, dy, .. } => {
                self.pitch_deg = (self.pitch_deg + 0.2 * dy).clamp(3.0, 80.0);
                dy != 0.0
            }
            Pointer::Wheel { lines, .. } => {
                self.fov_y_deg = (self.fov_y_deg * 0.9f32.powf(lines)).clamp(5.0, 100.0);
                lines != 0.0
            }
            Pointer::Drag { .. } => false,
        }
    }

    fn push(&self, width: u32, height: u32, max_aniso: f32) -> PlanePush {
        let tan = (self.fov_y_deg.to_radians() * 0.5).tan();
        PlanePush {
            camera: [self.height, tan, width as f32 / height as f32, self.pitch_deg.to_radians()],
            plane: [self.repeats_per_unit, self.far, max_aniso, self.forward],
            target: [width as f32, height as f32, 0.0, 0.0],
            sky: SKY_LINEAR,
        }
    }
}

/// The sky colour above the far edge, in linear light (a pale blue).
pub const SKY_LINEAR: [f32; 4] = [0.45, 0.6, 0.85, 1.0];

/// The push constants of `plane.frag` (four `vec4`s).
#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct PlanePush {
    camera: [f32; 4],
    plane: [f32; 4],
    target: [f32; 4],
    sky: [f32; 4],
}

/// How the plane's fragment shader filters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Shading {
    /// One `texture()` call: the sampler's filters, mip mode and hardware anisotropy decide.
    Hardware,
    /// The N-sample anisotropic scheme written out in the shader, with at most this many
    /// trilinear samples along the footprint's major axis (use a trilinear sampler).
    ShaderAnisotropic(u32),
    /// The scene's texture is a RIP-map atlas ([`crate::texture::rip_map::RipMap`]): levels
    /// along u and v chosen separately, read with `texelFetch` (the sampler is not used).
    RipMap,
}

/// The plane's three pipelines (hardware filtering, shader anisotropy, RIP map) and its texture: draws
/// the plane into any `R8G8B8A8_SRGB` target of any size, recorded into a caller's command
/// buffer ([`PlanePass::record`]). [`PlaneScene`] pairs it with a target of its own; lessons
/// 06 and 07 use it directly for their window scenes.
pub struct PlanePass {
    texture: Arc<Image>,
    hardware: GraphicsPipeline,
    shader_aniso: GraphicsPipeline,
    rip: GraphicsPipeline,
    device: Arc<Device>,
    // Only its layout is used (compatible with every set made by `descriptor_set`).
    _layout_set: DescriptorSet,
}

/// The plane's colour format: the shader writes linear light and the target encodes it.
pub const PLANE_FORMAT: vk::Format = vk::Format::R8G8B8A8_SRGB;

impl PlanePass {
    /// Builds the three pipelines for `texture` (an sRGB texture, ideally with a mip chain).
    pub fn new(device: &Arc<Device>, texture: &Arc<Image>) -> Result<Self> {
        let layout_sampler = Sampler::new(device, "plane layout sampler", SamplerDesc::LINEAR)?;
        let layout_set =
            DescriptorSet::new(device, "plane layout set", &[Binding::fragment_texture(texture, &layout_sampler)])?;
        let make = |name: &str, frag: &[u32]| {
            GraphicsPipeline::new(
                device,
                &GraphicsDesc {
                    set_layouts: &[layout_set.layout],
                    push_constant_bytes: std::mem::size_of::<PlanePush>() as u32,
                    ..GraphicsDesc::new(name, shaders::FULLSCREEN_TRIANGLE_VERT, frag, PLANE_FORMAT)
                },
            )
        };
        let hardware = make("plane (hardware filtering)", shaders::PLANE_FRAG_HARDWARE)?;
        let shader_aniso = make("plane (shader anisotropy)", shaders::PLANE_FRAG_SHADER_ANISO)?;
        let rip = make("plane (RIP map)", shaders::PLANE_FRAG_RIP)?;
        Ok(PlanePass {
            texture: texture.clone(),
            hardware,
            shader_aniso,
            rip,
            device: device.clone(),
            _layout_set: layout_set,
        })
    }

    /// The descriptor set that hands this pass's texture and `sampler` to the shader.
    pub fn descriptor_set(&self, sampler: &Arc<Sampler>) -> Result<DescriptorSet> {
        DescriptorSet::new(&self.device, "plane set", &[Binding::fragment_texture(&self.texture, sampler)])
    }

    /// Binds, pushes and draws, inside a pass over a `size` target.
    fn draw(
        &self,
        cmd: vk::CommandBuffer,
        size: (u32, u32),
        camera: &PlaneCamera,
        set: &DescriptorSet,
        shading: Shading,
    ) {
        let (pipeline, max_aniso) = match shading {
            Shading::Hardware => (&self.hardware, 1.0),
            Shading::ShaderAnisotropic(n) => (&self.shader_aniso, n.max(1) as f32),
            Shading::RipMap => (&self.rip, 1.0),
        };
        pipeline.bind(cmd, Some(set.set));
        pipeline.push(cmd, &camera.push(size.0, size.1, max_aniso));
        crate::vulkan::commands::draw(&self.device, cmd, 3);
    }

    /// Records the plane seen from `camera` into `target` (a [`PLANE_FORMAT`] target) with
    /// `set` (from [`PlanePass::descriptor_set`]), without submitting.
    pub fn record(
        &self,
        cmd: vk::CommandBuffer,
        target: &OffscreenTarget,
        camera: &PlaneCamera,
        set: &DescriptorSet,
        shading: Shading,
    ) -> Result<()> {
        // The full-screen triangle writes every pixel (plane or sky), so the clear colour never
        // shows: all zeros is the one a GPU can clear without writing (a compressed clear).
        target.record_pass(cmd, Load::Clear([0.0; 4]), |cmd| {
            self.draw(cmd, target.size(), camera, set, shading);
            Ok(())
        })
    }
}

/// The plane scene rendered into an sRGB target of a fixed size, with one texture.
pub struct PlaneScene {
    /// The camera.
    pub camera: PlaneCamera,
    /// The render target (`R8G8B8A8_SRGB`: the shader's linear output is encoded on write).
    pub target: OffscreenTarget,
    pass: PlanePass,
}

impl PlaneScene {
    /// Builds both pipelines and a `width`×`height` target for `texture` (an sRGB texture,
    /// ideally with a mip chain).
    pub fn new(
        device: &Arc<Device>,
        texture: &Arc<Image>,
        (width, height): (u32, u32),
        camera: PlaneCamera,
    ) -> Result<Self> {
        let pass = PlanePass::new(device, texture)?;
        let target = OffscreenTarget::new(device, "plane target", width, height, PLANE_FORMAT, false)?;
        Ok(PlaneScene { camera, target, pass })
    }

    /// The descriptor set that hands this scene's texture and `sampler` to the shader.
    pub fn descriptor_set(&self, sampler: &Arc<Sampler>) -> Result<DescriptorSet> {
        self.pass.descriptor_set(sampler)
    }

    /// Draws one frame with `set` (from [`PlaneScene::descriptor_set`]) into the target and
    /// returns its GPU milliseconds (timestamps around the pass). Read the image with
    /// `self.target.read_rgba8()`.
    pub fn frame(&self, set: &DescriptorSet, shading: Shading) -> Result<f64> {
        let size = self.target.size();
        // Cleared to zeros, as in `PlanePass::record`.
        self.target.render("plane", [0.0; 4], |cmd| {
            self.pass.draw(cmd, size, &self.camera, set, shading);
            Ok(())
        })
    }

    /// Renders `frames` times (the first `warmup` untimed, to let lavapipe compile the shader),
    /// reads the image back and returns it with the GPU milliseconds of each timed frame.
    pub fn render_timed(
        &self,
        sampler: &Arc<Sampler>,
        shading: Shading,
        warmup: u32,
        frames: u32,
    ) -> Result<(image::RgbaImage, Vec<f64>)> {
        let set = self.descriptor_set(sampler)?;
        let mut times = Vec::new();
        for frame in 0..warmup + frames.max(1) {
            let ms = self.frame(&set, shading)?;
            if frame >= warmup {
                times.push(ms);
            }
        }
        Ok((self.target.read_rgba8()?, times))
    }

    /// Renders once and returns the image.
    pub fn render(&self, sampler: &Arc<Sampler>, shading: Shading) -> Result<image::RgbaImage> {
        Ok(self.render_timed(sampler, shading, 0, 1)?.0)
    }
}

/// The plane's texture on the GPU: [`plane_texture`]`(256)` as `R8G8B8A8_SRGB` with its full
/// mip chain, made by GPU blits or by the exact CPU area filter in linear light.
pub fn plane_texture_image(device: &Arc<Device>, mipgen: MipGen) -> Result<Arc<Image>> {
    let tex = plane_texture(256);
    let format = vk::Format::R8G8B8A8_SRGB;
    match mipgen {
        MipGen::Blit => blit_chain::upload_with_blits(device, "plane texture", tex.as_raw(), tex.dimensions(), format),
        MipGen::Exact => {
            let chain = MipChain::build(tex.as_raw(), [256, 256, 1], FilterMode::Srgb)?;
            texture::upload_levels(device, "plane texture", &chain.to_bytes(), tex.dimensions(), format)
        }
    }
}

/// The plane's texture: a `size`×`size` sRGB checker of 16 cells per side in two warm tones,
/// with a dark one-texel grid line at every cell border and a fine 2-texel stripe pattern
/// in every other cell: detail that aliases visibly when minified without mipmaps.
pub fn plane_texture(size: u32) -> image::RgbaImage {
    let cell = (size / 16).max(2);
    image::RgbaImage::from_fn(size, size, |x, y| {
        let (cx, cy) = (x / cell, y / cell);
        if x % cell == 0 || y % cell == 0 {
            return image::Rgba([40, 30, 25, 255]);
        }
        if (cx + cy) % 2 == 0 {
            image::Rgba([225, 200, 150, 255])
        } else if (x / 2) % 2 == 0 {
            image::Rgba([150, 60, 40, 255])
        } else {
            image::Rgba([200, 120, 70, 255])
        }
    })
}

/// The supersampled **ground truth** of the scene: every pixel is the mean of level 0 of
/// `texture` (8-bit sRGB, decoded to linear light, bilinear, REPEAT) over the pixel's exact
/// footprint, with `n`×`n` samples per pixel where `n` grows with the footprint (at least
/// 4, up to 32, about two samples per texel the footprint spans). Encoded to sRGB.
pub fn ground_truth(camera: &PlaneCamera, texture: &image::RgbaImage, (width, height): (u32, u32)) -> image::RgbaImage {
    let (tw, th) = texture.dimensions();
    let texels: Vec<[f32; 4]> = texture
        .pixels()
        .map(|p| [srgb_to_linear(p[0]), srgb_to_linear(p[1]), srgb_to_linear(p[2]), f32::from(p[3]) / 255.0])
        .collect();
    let image = RefImage { dims: 2, levels: vec![([tw, th, 1], texels)] };
    let sky = SKY_LINEAR.map(f64::from);
    let address = [vk::SamplerAddressMode::REPEAT; 3];
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get()).min(8) as u32;
    let mut rows: Vec<Vec<u8>> = vec![Vec::new(); height as usize];
    std::thread::scope(|scope| {
        let chunks: Vec<_> = rows.chunks_mut(height.div_ceil(threads) as usize).enumerate().collect();
        for (c, chunk) in chunks {
            let image = &image;
            let start = c as u32 * height.div_ceil(threads);
            scope.spawn(move || {
                for (r, row) in chunk.iter_mut().enumerate() {
                    let py = f64::from(start + r as u32);
                    for px in 0..width {
                        let px = f64::from(px);
                        // Footprint length in texels, from the pixel's corners.
                        let corners =
                            [(px, py), (px + 1.0, py), (px, py + 1.0)].map(|(x, y)| camera.uv_at(x, y, width, height));
                        let n = match corners {
                            [Some(a), Some(b), Some(c)] => {
                                let l = |p: [f64; 2], q: [f64; 2]| {
                                    ((p[0] - q[0]) * f64::from(tw)).abs().max(((p[1] - q[1]) * f64::from(th)).abs())
                                };
                                (2.0 * l(a, b).max(l(a, c))).ceil().clamp(4.0, 32.0) as u32
                            }
                            _ => 8,
                        };
                        let v =
                            supersample_pixel(image, address, px, py, n, |x, y| camera.uv_at(x, y, width, height), sky);
                        row.extend([
                            linear_to_srgb(v[0] as f32),
                            linear_to_srgb(v[1] as f32),
                            linear_to_srgb(v[2] as f32),
                            255,
                        ]);
                    }
                }
            });
        }
    });
    let bytes: Vec<u8> = rows.into_iter().flatten().collect();
    image::RgbaImage::from_raw(width, height, bytes).unwrap_or_else(|| image::RgbaImage::new(width, height))
}
