//! # Lesson 05: magnification, nearest against linear
//!
//! **Slides:** Part 1, topic 7, "Scaling" [Масштабирование], and the bilinear part of topic
//! 10, "Filtering" [Фильтрация].
//!
//! When a texture is shown larger than it is, one texel covers many pixels: the texture is
//! *magnified*, and the sampler's `mag_filter` decides what lies between texel centres.
//! `NEAREST` returns the texel whose square contains the sample point: sharp **blocks**.
//! `LINEAR` blends the four texels around it with bilinear weights, `(1 − α)(1 − β)`,
//! `α(1 − β)`, `(1 − α)β`, `αβ`, where `α = frac(u·w − ½)` and `β = frac(v·h − ½)`: smooth
//! but **blurred**, because no filter can invent detail the 16×16 texels do not hold (the
//! slide: "too small a texture: blurry").
//!
//! The draw is one full-screen triangle whose fragment shader samples at
//! `uv = gl_FragCoord.xy / size`, so the texture fills the square exactly; the sampler
//! below is written out field by field, the lesson's topic.
//!
//! ## Output
//! - `out/05_magnification.png`: a 16×16 texture enlarged 16 times, nearest on the left,
//!   linear on the right.
//!
//! ## Erratum
//! None on this slide (topic 7). The filtering slide's erratum (bicubic reads 16 texels, not
//! 8) is lesson 08's.
//!
//! ## Try this
//! - `--texels 4`: with only 4×4 texels, linear shows its bilinear "diamonds" between centres.
//! - `--address repeat` and look at the outer edge of the linear half: the blend now wraps
//!   around to the opposite side of the texture instead of clamping.
//! - `--texels 64 --size 64`: one texel per pixel, and nearest and linear agree exactly.

use std::process::ExitCode;
use std::sync::Arc;

use clap::Parser;
use parvo::lesson::{self, save_png, CommonArgs};
use parvo::vulkan::shaders;
use parvo::{texture, vk, Binding, DescriptorSet, Device, GraphicsDesc, GraphicsPipeline, OffscreenTarget};
use parvo::{Result, Sampler, SamplerDesc};

/// What the sampler does outside [0, 1] (`--address`).
#[derive(Clone, Copy, Debug, clap::ValueEnum)]
enum Address {
    /// CLAMP_TO_EDGE: the edge texel continues outwards.
    Clamp,
    /// REPEAT: the texture tiles.
    Repeat,
    /// MIRRORED_REPEAT: every other tile is mirrored.
    Mirror,
}

/// Lesson 05: magnification with nearest and linear filtering.
#[derive(Parser, Debug)]
#[command(about = "Lesson 05: magnification, nearest against linear")]
struct Args {
    #[command(flatten)]
    common: CommonArgs,
    /// Texture size in texels (square).
    #[arg(long, default_value_t = 16, value_parser = clap::value_parser!(u32).range(2..=256))]
    texels: u32,
    /// Size of each half of the output image, in pixels (square).
    #[arg(long, default_value_t = 256, value_parser = clap::value_parser!(u32).range(16..=4096))]
    size: u32,
    /// Address mode on both axes.
    #[arg(long, value_enum, default_value_t = Address::Clamp)]
    address: Address,
}

/// The push constants of `sample_affine.frag`: `coord = origin + dx·x + dy·y`.
#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct Push {
    origin: [f32; 4],
    dx: [f32; 4],
    dy: [f32; 4],
}

/// A small picture that shows blocks and blur well: a face on a checker.
fn small_texture(n: u32) -> image::RgbaImage {
    image::RgbaImage::from_fn(n, n, |x, y| {
        // Texel centre in [-1, 1].
        let p = |i: u32| (i as f32 + 0.5) / n as f32 * 2.0 - 1.0;
        let (px, py) = (p(x), p(y));
        let r = (px * px + py * py).sqrt();
        let eye = ((px.abs() - 0.3).powi(2) + (py + 0.25).powi(2)).sqrt() < 0.14;
        let mouth = py > 0.15 && py < 0.4 && px.abs() < 0.4 && (r - 0.45).abs() < 0.12;
        if eye || mouth {
            image::Rgba([30, 30, 60, 255])
        } else if r < 0.75 {
            image::Rgba([250, 210, 40, 255])
        } else if (x + y) % 2 == 0 {
            image::Rgba([60, 140, 220, 255])
        } else {
            image::Rgba([230, 240, 255, 255])
        }
    })
}

/// Draws `texture` filling a `size`×`size` target through a sampler whose magnification
/// filter is `filter`.
fn render(
    device: &Arc<Device>,
    texture: &image::RgbaImage,
    filter: vk::Filter,
    address: vk::SamplerAddressMode,
    size: u32,
) -> Result<image::RgbaImage> {
    // UNORM texture and target: texel bytes are filtered as they are (no sRGB decoding), so
    // the blends between colours are easy to check by hand.
    let format = vk::Format::R8G8B8A8_UNORM;
    let tex = texture::upload_rgba8(device, "lesson 05 texture", texture, format)?;
    // The sampler, every field visible. Only `mag_filter` matters here: the texture is
    // magnified everywhere (λ < 0), so `min_filter` and the mip fields are never used.
    let sampler = Sampler::new(
        device,
        "lesson 05 sampler",
        SamplerDesc {
            mag_filter: filter,
            min_filter: filter,
            mipmap_mode: vk::SamplerMipmapMode::NEAREST,
            address: [address; 3],
            border: vk::BorderColor::FLOAT_OPAQUE_BLACK,
            anisotropy: None,
            lod_bias: 0.0,
            min_lod: 0.0,
            // One level only: 0 turns mipmapping off.
            max_lod: 0.0,
        },
    )?;
    let set = DescriptorSet::new(device, "lesson 05 set", &[Binding::fragment_texture(&tex, &sampler)])?;
    let pipeline = GraphicsPipeline::new(
        device,
        &GraphicsDesc {
            set_layouts: &[set.layout],
            push_constant_bytes: std::mem::size_of::<Push>() as u32,
            ..GraphicsDesc::new(
                "magnification",
                shaders::FULLSCREEN_TRIANGLE_VERT,
                shaders::SAMPLE_AFFINE_FRAG_D2,
                format,
            )
        },
    )?;
    // uv = gl_FragCoord / size: pixel centre (x + ½)/size, so u runs from 0 to 1 across.
    let s = 1.0 / size as f32;
    let push = Push { origin: [0.0; 4], dx: [s, 0.0, 0.0, 0.0], dy: [0.0, s, 0.0, 0.0] };
    let target = OffscreenTarget::new(device, "lesson 05 target", size, size, format, false)?;
    target.render("magnify", [0.0; 4], |cmd| {
        pipeline.bind(cmd, Some(set.set));
        pipeline.push(cmd, &push);
        parvo::vulkan::commands::draw(device, cmd, 3);
        Ok(())
    })?;
    target.read_rgba8()
}

/// Two images side by side with a 4-pixel dark gap.
fn side_by_side(left: &image::RgbaImage, right: &image::RgbaImage) -> image::RgbaImage {
    let (w, h) = left.dimensions();
    let mut out = image::RgbaImage::from_pixel(2 * w + 4, h, image::Rgba([32, 32, 32, 255]));
    image::imageops::overlay(&mut out, left, 0, 0);
    image::imageops::overlay(&mut out, right, i64::from(w) + 4, 0);
    out
}

fn run(args: Args) -> Result<()> {
    let device = args.common.open_device()?;
    let address = match args.address {
        Address::Clamp => vk::SamplerAddressMode::CLAMP_TO_EDGE,
        Address::Repeat => vk::SamplerAddressMode::REPEAT,
        Address::Mirror => vk::SamplerAddressMode::MIRRORED_REPEAT,
    };
    let tex = small_texture(args.texels);
    let nearest = render(&device, &tex, vk::Filter::NEAREST, address, args.size)?;
    let linear = render(&device, &tex, vk::Filter::LINEAR, address, args.size)?;
    println!(
        "{n}x{n} texels on {s}x{s} pixels: each texel covers {:.1}x{:.1} pixels",
        args.size as f32 / args.texels as f32,
        args.size as f32 / args.texels as f32,
        n = args.texels,
        s = args.size
    );
    save_png(&args.common.out.join("05_magnification.png"), &side_by_side(&nearest, &linear))?;
    lesson::finish(&device)
}

fn main() -> ExitCode {
    let args = Args::parse();
    lesson::main(|| run(args))
}

#[cfg(test)]
mod tests {
    //! Lesson 05: the magnification screenshot, and the two filters' defining properties.

    use super::*;
    use parvo::measure::metrics::flip_mean;
    use parvo::measure::screenshot::{assert_clean, check_screenshot, lavapipe, Thresholds};
    use parvo::vk;

    /// The lesson's image at its default size (16×16 texels on 256×256 pixels per half).
    ///
    /// Threshold: flat colours and smooth ramps, byte-identical run to run on one machine; a mean
    /// FLIP of 0.01 allows other CPUs' "few levels in a few pixels". Swapping the two halves
    /// (nearest where linear should be) scores far above it, checked below.
    #[test]
    fn screenshot() {
        let device = lavapipe();
        let tex = small_texture(16);
        let clamp = vk::SamplerAddressMode::CLAMP_TO_EDGE;
        let nearest = render(&device, &tex, vk::Filter::NEAREST, clamp, 256).unwrap();
        let linear = render(&device, &tex, vk::Filter::LINEAR, clamp, 256).unwrap();
        let img = side_by_side(&nearest, &linear);
        let t = Thresholds { mean: 0.01, percentile: Some((0.999, 0.2)) };
        check_screenshot("05_magnification", &img, t);
        let swapped = side_by_side(&linear, &nearest);
        let m = flip_mean(&img, &swapped);
        assert!(m > 5.0 * t.mean, "swapped halves score only {m}");
        assert_clean(&device);
    }

    /// Nearest makes blocks: inside a 16×16-pixel texel square every pixel is that texel.
    /// Linear blurs: every pixel is the bilinear blend of the CPU reference sampler, within the
    /// precision bounds of lavapipe's 8-bit weights plus one 8-bit rounding per lerp (two in
    /// 2D; see `tests/sampling_reference.rs` for the derivation).
    #[test]
    fn blocks_against_blur() {
        use parvo::texture::reference_sampler::{RefImage, ReferenceSampler};
        use parvo::SamplerDesc;
        let device = lavapipe();
        let tex = small_texture(16);
        let clamp = vk::SamplerAddressMode::CLAMP_TO_EDGE;
        let nearest = render(&device, &tex, vk::Filter::NEAREST, clamp, 256).unwrap();
        let linear = render(&device, &tex, vk::Filter::LINEAR, clamp, 256).unwrap();
        for (x, y, p) in nearest.enumerate_pixels() {
            assert_eq!(p, tex.get_pixel(x / 16, y / 16), "nearest at pixel ({x}, {y})");
        }
        let image = RefImage::from_unorm8(2, [16, 16, 1], &[tex.as_raw().clone()]);
        let reference = ReferenceSampler::new(SamplerDesc::LINEAR.with_address(clamp));
        let d = [1.0 / 256.0, 0.0, 0.0];
        let e = [0.0, 1.0 / 256.0, 0.0];
        let tolerance = 2.0 / 255.0 + 1e-5;
        let mut worst: f64 = 0.0;
        for (x, y, p) in linear.enumerate_pixels() {
            let c = [(f64::from(x) + 0.5) / 256.0, (f64::from(y) + 0.5) / 256.0, 0.0];
            let (lo, hi) = reference.bounds(&image, c, d, e, 8, 4);
            for ch in 0..4 {
                let v = f64::from(p[ch]) / 255.0;
                worst = worst.max((lo[ch] - v).max(v - hi[ch]));
            }
        }
        assert!(worst <= tolerance, "linear is {worst} outside the bilinear bounds");
        // Blocks against blur in one number: nearest shows only the texture's own colours,
        // linear adds the blends between them.
        let colours =
            |img: &image::RgbaImage| img.pixels().map(|p| p.0).collect::<std::collections::HashSet<_>>().len();
        let own = colours(&tex);
        assert_eq!(colours(&nearest), own);
        assert!(colours(&linear) > 20 * own, "linear shows only {} colours", colours(&linear));
        assert_clean(&device);
    }
}
