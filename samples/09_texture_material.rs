//! # Lesson 09: combining a texture with the material
//!
//! **Slides:** Part 1, topic 11, "Texture and material" [Взаимодействие с материалом].
//!
//! The lit material gives a colour Cf per pixel; the texture gives Ct. How to combine them is
//! a choice, and the slide lists the classic ones (OpenGL's "texture environment"):
//! - **replace**: Ct, material and lighting ignored;
//! - **modulate**: Cf · Ct, the usual choice: the texture colours the lit surface;
//! - **blend**: per channel, from Cf to a constant colour Cc by Ct: Cf·(1 − Ct) + Cc·Ct;
//! - textures with only **some components**: luminance only, RGB only, alpha only, luminance
//!   and alpha.
//!
//! Vulkan has no luminance formats and no texture environment (and, before
//! `VK_KHR_maintenance5`'s `A8_UNORM_KHR`, no alpha-only format either). The Vulkan way is a
//! one- or two-channel format (`R8_UNORM`, `R8G8_UNORM`: a quarter or half the memory of
//! RGBA8) and an **image-view component swizzle** that says which stored channel each of r,
//! g, b, a reads: luminance is `(R, R, R, ONE)`, alpha only `(ONE, ONE, ONE, R)`, luminance
//! and alpha `(R, R, R, G)`, RGB only `(R, G, B, ONE)`. The shader then always modulates; the
//! view decides what the texture contributes. The sphere is lit per pixel (ambient + diffuse)
//! and the texture is projected onto it from the front (planar projection, lesson 02).
//!
//! ## Output
//! - `out/09_texture_material.png`: replace, modulate, blend, luminance, RGB only, alpha only,
//!   luminance + alpha, over a checkerboard where the result is transparent.
//!
//! ## Try this
//! - `--material 1,0.2,0.2` and see which panels change (replace does not).
//! - `--light 0,0,1` for a headlight: the centre is brightest and the rim falls to the
//!   ambient level (diffuse = n·l = n.z there).

use std::process::ExitCode;
use std::sync::Arc;

use clap::Parser;
use parvo::lesson::{self, grid, save_png, CommonArgs};
use parvo::vulkan::commands::draw;
use parvo::vulkan::shaders;
use parvo::{texture, vk, Binding, DescriptorSet, Device, GraphicsDesc, GraphicsPipeline, ImageView};
use parvo::{OffscreenTarget, Result, Sampler, SamplerDesc};

/// Lesson 09: texture combine modes and component swizzles.
#[derive(Parser, Debug)]
#[command(about = "Lesson 09: texture and material combine modes, the Vulkan way")]
struct Args {
    #[command(flatten)]
    common: CommonArgs,
    /// Material diffuse colour r,g,b in [0, 1].
    #[arg(long, value_delimiter = ',', num_args = 3, default_values_t = [0.9, 0.85, 0.7])]
    material: Vec<f32>,
    /// Direction towards the light x,y,z (view space, y up, z towards the viewer).
    #[arg(long, value_delimiter = ',', num_args = 3, default_values_t = [-0.5, 0.6, 0.6])]
    light: Vec<f32>,
    /// Size of each panel in pixels.
    #[arg(long, default_value_t = 224, value_parser = clap::value_parser!(u32).range(16..=2048))]
    size: u32,
}

/// The combinations the slide lists.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Combine {
    /// Ct.
    Replace,
    /// Cf · Ct.
    Modulate,
    /// Cf · (1 − Ct) + Cc · Ct per channel (OpenGL's GL_BLEND), alpha modulated.
    Blend,
    /// An `R8` texture read as `(L, L, L, 1)`, modulated.
    Luminance,
    /// An RGBA texture read as `(R, G, B, 1)`, modulated: its alpha ignored.
    RgbOnly,
    /// An `R8` texture read as `(1, 1, 1, A)`, modulated: only opacity changes.
    AlphaOnly,
    /// An `R8G8` texture read as `(L, L, L, A)`, modulated.
    LuminanceAlpha,
}

impl Combine {
    /// Every mode, in the picture's order.
    pub const ALL: [Combine; 7] = [
        Combine::Replace,
        Combine::Modulate,
        Combine::Blend,
        Combine::Luminance,
        Combine::RgbOnly,
        Combine::AlphaOnly,
        Combine::LuminanceAlpha,
    ];

    /// The shader's mode: 0 replace, 1 modulate, 2 blend.
    fn shader_mode(self) -> i32 {
        match self {
            Combine::Replace => 0,
            Combine::Blend => 2,
            _ => 1,
        }
    }
}

/// What each texture stores: RGBA colour with an alpha pattern; its luminance; its alpha.
struct TextureSet {
    /// 64×64 RGBA: colour stripes, alpha falling off in rings.
    pub rgba: image::RgbaImage,
    /// The same picture's luma (Rec. 709 weights on the stored, gamma-encoded bytes: Y′, not
    /// the linear-light luminance Y), one byte per texel.
    pub luminance: Vec<u8>,
    /// Its alpha, one byte per texel.
    pub alpha: Vec<u8>,
}

impl TextureSet {
    /// Builds the three textures' texels on the CPU.
    pub fn new() -> Self {
        let rgba = image::RgbaImage::from_fn(64, 64, |x, y| {
            let stripe = (x / 8 + y / 16) % 4;
            let rgb = [[220, 60, 40], [240, 200, 40], [40, 140, 220], [60, 180, 90]][stripe as usize];
            let (dx, dy) = (x as f32 - 31.5, y as f32 - 31.5);
            let ring = ((dx * dx + dy * dy).sqrt() / 6.0).floor() as u32;
            let a = if ring.is_multiple_of(2) { 255 } else { 96 };
            image::Rgba([rgb[0], rgb[1], rgb[2], a])
        });
        let luminance = rgba
            .pixels()
            .map(|p| (0.2126 * f32::from(p[0]) + 0.7152 * f32::from(p[1]) + 0.0722 * f32::from(p[2])).round() as u8)
            .collect();
        let alpha = rgba.pixels().map(|p| p[3]).collect();
        TextureSet { rgba, luminance, alpha }
    }

    /// The texture `mode` reads, after its swizzle, as floats in [0, 1] (the tests' CPU side).
    #[cfg(test)]
    fn texel(&self, mode: Combine, x: u32, y: u32) -> [f32; 4] {
        let i = (y * 64 + x) as usize;
        let n = |b: u8| f32::from(b) / 255.0;
        let p = self.rgba.get_pixel(x, y);
        let (l, a) = (n(self.luminance[i]), n(self.alpha[i]));
        match mode {
            Combine::Replace | Combine::Modulate | Combine::Blend => [n(p[0]), n(p[1]), n(p[2]), n(p[3])],
            Combine::Luminance => [l, l, l, 1.0],
            Combine::RgbOnly => [n(p[0]), n(p[1]), n(p[2]), 1.0],
            Combine::AlphaOnly => [1.0, 1.0, 1.0, a],
            Combine::LuminanceAlpha => [l, l, l, a],
        }
    }
}

impl Default for TextureSet {
    fn default() -> Self {
        Self::new()
    }
}

/// The combine formula on the CPU (what the shader computes after lighting), for the tests.
#[cfg(test)]
fn combine(mode: Combine, lit: [f32; 4], constant: [f32; 4], t: [f32; 4]) -> [f32; 4] {
    match mode.shader_mode() {
        0 => t,
        1 => [lit[0] * t[0], lit[1] * t[1], lit[2] * t[2], lit[3] * t[3]],
        _ => {
            let mix = |c: usize| lit[c] * (1.0 - t[c]) + constant[c] * t[c];
            [mix(0), mix(1), mix(2), lit[3] * t[3]]
        }
    }
}

/// Push constants of `combine.frag`.
#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct Push {
    /// Material colour.
    pub material: [f32; 4],
    /// Constant colour of the blend mode.
    pub constant: [f32; 4],
    /// Direction towards the light.
    pub light: [f32; 4],
    mode: i32,
    flat_lit: i32,
    _pad: [i32; 2],
}

impl Push {
    /// Constants for `mode`; `flat_lit` skips the sphere and lighting (Cf = material).
    pub fn new(mode: Combine, material: [f32; 4], light: [f32; 3], flat_lit: bool) -> Self {
        Push {
            material,
            // A cold blue, far from every texture colour, so the blend mode is easy to see.
            constant: [0.1, 0.3, 0.9, 1.0],
            light: [light[0], light[1], light[2], 0.0],
            mode: mode.shader_mode(),
            flat_lit: i32::from(flat_lit),
            _pad: [0; 2],
        }
    }
}

/// Textures, views (with their swizzles), one descriptor set per mode, and the pipeline.
struct CombineScene {
    // Drop order: target, pipeline and sets first, then the views, then sampler and images.
    target: OffscreenTarget,
    pipeline: GraphicsPipeline,
    sets: Vec<DescriptorSet>,
    device: Arc<Device>,
}

impl CombineScene {
    /// Uploads the textures and makes a `size`×`size` target.
    pub fn new(device: &Arc<Device>, textures: &TextureSet, size: u32) -> Result<Self> {
        use vk::ComponentSwizzle as S;
        let unorm = vk::Format::R8G8B8A8_UNORM;
        let rgba = texture::upload_rgba8(device, "rgba", &textures.rgba, unorm)?;
        let one = |name, data: &[u8]| {
            texture::upload(
                device,
                parvo::ImageDesc::new_2d(name, 64, 64, vk::Format::R8_UNORM, vk::ImageUsageFlags::SAMPLED),
                &[data],
            )
        };
        let lum = one("luminance R8", &textures.luminance)?;
        let alpha = one("alpha R8", &textures.alpha)?;
        // Two channels: R = luminance, G = alpha, interleaved.
        let la: Vec<u8> = textures.luminance.iter().zip(&textures.alpha).flat_map(|(&l, &a)| [l, a]).collect();
        let lum_alpha = texture::upload(
            device,
            parvo::ImageDesc::new_2d(
                "luminance+alpha R8G8",
                64,
                64,
                vk::Format::R8G8_UNORM,
                vk::ImageUsageFlags::SAMPLED,
            ),
            &[&la],
        )?;
        // NEAREST: panels in tests are drawn 1:1 and compared texel by texel.
        let sampler = Sampler::new(device, "combine", SamplerDesc::NEAREST)?;
        let swizzle = |r, g, b, a| vk::ComponentMapping { r, g, b, a };
        let mut sets = Vec::new();
        for mode in Combine::ALL {
            let (image, mapping) = match mode {
                Combine::Replace | Combine::Modulate | Combine::Blend => (&rgba, swizzle(S::R, S::G, S::B, S::A)),
                Combine::Luminance => (&lum, swizzle(S::R, S::R, S::R, S::ONE)),
                Combine::RgbOnly => (&rgba, swizzle(S::R, S::G, S::B, S::ONE)),
                Combine::AlphaOnly => (&alpha, swizzle(S::ONE, S::ONE, S::ONE, S::R)),
                Combine::LuminanceAlpha => (&lum_alpha, swizzle(S::R, S::R, S::R, S::G)),
            };
            // The view holds its image, and the set holds the view and the sampler.
            let view = ImageView::new(image, vk::ImageViewType::TYPE_2D, mapping, &format!("{mode:?} view"))?;
            let stages = vk::ShaderStageFlags::FRAGMENT;
            sets.push(DescriptorSet::new(
                device,
                &format!("{mode:?}"),
                &[Binding::TextureView { view, sampler: sampler.clone(), stages }],
            )?);
        }
        let pipeline = GraphicsPipeline::new(
            device,
            &GraphicsDesc {
                set_layouts: &[sets[0].layout],
                push_constant_bytes: std::mem::size_of::<Push>() as u32,
                ..GraphicsDesc::new("combine", shaders::FULLSCREEN_VERT, shaders::COMBINE_FRAG, unorm)
            },
        )?;
        let target = OffscreenTarget::new(device, "combine target", size, size, unorm, false)?;
        Ok(CombineScene { target, pipeline, sets, device: device.clone() })
    }

    /// Draws one mode; the result's alpha is the combined alpha (0 outside the sphere).
    pub fn draw(&self, mode: Combine, push: &Push) -> Result<image::RgbaImage> {
        let index = Combine::ALL.iter().position(|&m| m == mode).unwrap_or(0);
        self.target.render("combine", [0.0; 4], |cmd| {
            // Every set has the same layout (one texture), so one pipeline serves them all.
            self.pipeline.bind(cmd, Some(self.sets[index].set));
            self.pipeline.push(cmd, push);
            draw(&self.device, cmd, 3);
            Ok(())
        })?;
        self.target.read_rgba8()
    }
}

/// Composites an image with alpha over a grey checkerboard, so transparency shows in a PNG.
fn over_checkerboard(img: &image::RgbaImage) -> image::RgbaImage {
    image::RgbaImage::from_fn(img.width(), img.height(), |x, y| {
        let p = img.get_pixel(x, y);
        let bg = if (x / 16 + y / 16) % 2 == 0 { 90.0 } else { 150.0 };
        let a = f32::from(p[3]) / 255.0;
        let c = |i: usize| (f32::from(p[i]) * a + bg * (1.0 - a)).round() as u8;
        image::Rgba([c(0), c(1), c(2), 255])
    })
}

/// The lesson's picture: every mode on the lit sphere.
fn picture(device: &Arc<Device>, material: [f32; 3], light: [f32; 3], size: u32) -> Result<image::RgbaImage> {
    let scene = CombineScene::new(device, &TextureSet::new(), size)?;
    let material = [material[0], material[1], material[2], 1.0];
    let panels: Vec<image::RgbaImage> = Combine::ALL
        .iter()
        .map(|&m| Ok(over_checkerboard(&scene.draw(m, &Push::new(m, material, light, false))?)))
        .collect::<Result<_>>()?;
    Ok(grid(&panels.iter().collect::<Vec<_>>(), 4))
}

fn run(args: Args) -> Result<()> {
    let device = args.common.open_device()?;
    let v3 = |v: &[f32]| [v[0], v[1], v[2]];
    let img = picture(&device, v3(&args.material), v3(&args.light), args.size)?;
    save_png(&args.common.out.join("09_texture_material.png"), &img)?;
    lesson::finish(&device)
}

fn main() -> ExitCode {
    let args = Args::parse();
    lesson::main(|| run(args))
}

#[cfg(test)]
mod tests {
    //! Lesson 09: every combine mode and every swizzle against the same formula on the CPU.

    use super::*;
    use parvo::measure::screenshot::{assert_clean, check_screenshot, lavapipe, Thresholds};

    /// Largest 8-bit difference between the GPU image and the CPU formula applied to `expect_mode`.
    fn max_error(scene: &CombineScene, textures: &TextureSet, mode: Combine, expect_mode: Combine) -> u8 {
        let material = [0.8, 0.5, 0.3, 0.75];
        let push = Push::new(mode, material, [0.0, 0.0, 1.0], true);
        let img = scene.draw(mode, &push).unwrap();
        let mut worst = 0u8;
        for (x, y, p) in img.enumerate_pixels() {
            let expected = combine(expect_mode, material, push.constant, textures.texel(expect_mode, x, y));
            for c in 0..4 {
                let e = (expected[c].clamp(0.0, 1.0) * 255.0).round() as u8;
                worst = worst.max(e.abs_diff(p[c]));
            }
        }
        worst
    }

    /// With lighting off (Cf = the material colour) and the 64×64 texture drawn 1:1 with
    /// NEAREST, each pixel is the formula applied to one texel: within 1 LSB (float rounding of
    /// the UNORM conversion), for all seven modes and their swizzles.
    #[test]
    fn every_mode_matches_the_cpu_formula() {
        let device = lavapipe();
        let textures = TextureSet::new();
        let scene = CombineScene::new(&device, &textures, 64).unwrap();
        for mode in Combine::ALL {
            let e = max_error(&scene, &textures, mode, mode);
            assert!(e <= 1, "{mode:?}: {e} LSB from the CPU formula");
        }
        // Not blind: the luminance view checked against the RGB-only formula is far off, and so
        // is alpha-only against luminance+alpha.
        assert!(max_error(&scene, &textures, Combine::Luminance, Combine::RgbOnly) > 50);
        assert!(max_error(&scene, &textures, Combine::AlphaOnly, Combine::LuminanceAlpha) > 50);
        assert_clean(&device);
    }

    /// Flat-coloured rings on a smoothly lit sphere: 0.01 mean FLIP absorbs other CPUs' rounding;
    /// a wrong swizzle changes a whole panel's colours and scores above 0.05.
    #[test]
    fn screenshot() {
        let device = lavapipe();
        let img = picture(&device, [0.9, 0.85, 0.7], [-0.5, 0.6, 0.6], 128).unwrap();
        check_screenshot("09_texture_material", &img, Thresholds { mean: 0.01, percentile: Some((0.999, 0.3)) });
        assert_clean(&device);
    }

    /// The lit path too: inside the sphere each pixel is the formula applied to the texel and to
    /// the material lit by ambient 0.15 + 0.85·max(n·l, 0) with n = (x, y, √(1 − x² − y²));
    /// outside it the shader writes transparent black. Within 1 LSB for every mode.
    #[test]
    fn lit_sphere_matches_the_cpu_lighting() {
        let device = lavapipe();
        let textures = TextureSet::new();
        let scene = CombineScene::new(&device, &textures, 64).unwrap();
        let material = [0.9, 0.85, 0.7, 1.0];
        let light = glam::Vec3::new(-0.5, 0.6, 0.6);
        let l = light.normalize();
        for mode in Combine::ALL {
            let push = Push::new(mode, material, light.to_array(), false);
            let img = scene.draw(mode, &push).unwrap();
            let mut worst = 0u8;
            for (x, y, p) in img.enumerate_pixels() {
                let (px, py) = ((x as f32 + 0.5) / 64.0 * 2.0 - 1.0, 1.0 - (y as f32 + 0.5) / 64.0 * 2.0);
                let r2 = px * px + py * py;
                // Pixels right at the rim may fall either side of r² = 1 in float: skip a thin band.
                if (r2 - 1.0).abs() < 0.05 {
                    continue;
                }
                let expected = if r2 > 1.0 {
                    [0.0; 4]
                } else {
                    let n = glam::Vec3::new(px, py, (1.0 - r2).sqrt());
                    let shade = 0.15 + 0.85 * n.dot(l).max(0.0);
                    let lit = [material[0] * shade, material[1] * shade, material[2] * shade, material[3]];
                    combine(mode, lit, push.constant, textures.texel(mode, x, y))
                };
                for c in 0..4 {
                    worst = worst.max(((expected[c].clamp(0.0, 1.0) * 255.0).round() as u8).abs_diff(p[c]));
                }
            }
            assert!(worst <= 1, "{mode:?}: lit sphere {worst} LSB from the CPU");
        }
        assert_clean(&device);
    }
}
