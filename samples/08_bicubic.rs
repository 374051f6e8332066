//! # Lesson 08: bicubic magnification
//!
//! **Slides:** Part 1, topic 10, "Filtering" [Фильтрация], the bicubic part.
//!
//! Magnified strongly, nearest filtering shows blocks and bilinear shows a diamond-shaped
//! blur with kinks at every texel. Bicubic filtering weights the 4×4 texels around the sample
//! with a smooth cubic kernel. Two kernels matter:
//! - the **cubic B-spline**: weights are positive and sum to 1, so it never overshoots, but it
//!   blurs (it does not pass through the texel values);
//! - **Catmull–Rom**: passes through every texel (sharper) but its negative lobes overshoot at
//!   a hard edge, by about 7.4 % of the step.
//!
//! The exact filter reads 16 texels. Because the B-spline's weights are all positive, each
//! pair of neighbouring texels can be read with one *bilinear* fetch at the right position in
//! between, so 4 bilinear fetches give the same result (Sigg and Hadwiger, GPU Gems 2,
//! ch. 20). "The same" up to the hardware: it rounds the fetch position to
//! `subTexelPrecisionBits` (8 on lavapipe) and may round each filtered value to the texture's
//! 8 bits (lavapipe does), which together cost about one 8-bit level (at most 1.5). This
//! lesson measures that against the exact 16-tap version and the continuous kernel in f64.
//!
//! **Erratum:** the slide says bicubic filtering "uses 8 neighbours". 2D bicubic filtering
//! reads a 4×4 neighbourhood: 16 texels (4 bilinear fetches for the B-spline).
//!
//! ## Output
//! - `out/08_bicubic.png`: a 16×16 texture magnified 16×: nearest, bilinear, B-spline with 16
//!   taps, B-spline with 4 bilinear fetches, Catmull–Rom with 16 taps.
//!
//! ## Try this
//! - `--zoom 64` and look at the bilinear panel's diamond-shaped kinks.
//! - Compare the Catmull–Rom panel's dark ring around the white disk with the B-spline's.

use std::process::ExitCode;
use std::sync::Arc;

use clap::Parser;
use parvo::lesson::{self, grid, save_png, CommonArgs};
use parvo::vulkan::commands::draw;
use parvo::vulkan::shaders;
use parvo::{texture, vk, Binding, DescriptorSet, Device, GraphicsDesc, GraphicsPipeline, Image};
use parvo::{OffscreenTarget, Result, Sampler, SamplerDesc};

/// Lesson 08: nearest, bilinear and three bicubic filters on a strongly magnified texture.
#[derive(Parser, Debug)]
#[command(about = "Lesson 08: bicubic magnification (16 texels, or 4 bilinear fetches)")]
struct Args {
    #[command(flatten)]
    common: CommonArgs,
    /// Magnification factor (output pixels per texel).
    #[arg(long, default_value_t = 16, value_parser = clap::value_parser!(u32).range(1..=256))]
    zoom: u32,
}

/// The filters this lesson compares.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// The hardware's nearest filter.
    Nearest,
    /// The hardware's bilinear filter (4 texels).
    Bilinear,
    /// Exact cubic B-spline, 16 `texelFetch`es weighted in float.
    BSpline16,
    /// Cubic B-spline from 4 bilinear fetches.
    BSpline4,
    /// Exact Catmull–Rom, 16 `texelFetch`es.
    CatmullRom16,
}

impl Method {
    /// All methods, in the order of the lesson's picture.
    pub const ALL: [Method; 5] =
        [Method::Nearest, Method::Bilinear, Method::BSpline16, Method::BSpline4, Method::CatmullRom16];

    /// The name used in reports.
    pub fn name(self) -> &'static str {
        match self {
            Method::Nearest => "nearest",
            Method::Bilinear => "bilinear",
            Method::BSpline16 => "bspline_16tap",
            Method::BSpline4 => "bspline_4fetch",
            Method::CatmullRom16 => "catmullrom_16tap",
        }
    }

    fn shader(self) -> &'static [u32] {
        match self {
            Method::Nearest | Method::Bilinear => shaders::BICUBIC_FRAG_HARDWARE,
            Method::BSpline16 => shaders::BICUBIC_FRAG_BSPLINE16,
            Method::BSpline4 => shaders::BICUBIC_FRAG_BSPLINE4,
            Method::CatmullRom16 => shaders::BICUBIC_FRAG_CATMULLROM16,
        }
    }
}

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
    pipelines: Vec<GraphicsPipeline>,
    nearest: DescriptorSet,
    linear: DescriptorSet,
    texture: Arc<Image>,
    device: Arc<Device>,
}

impl Magnifier {
    /// Uploads `tex` and prepares a `width`×`height` float target.
    pub fn new(device: &Arc<Device>, tex: &image::RgbaImage, (width, height): (u32, u32)) -> Result<Self> {
        // UNORM: filtering happens on the stored values, so the CPU reference can use them too.
        let texture = texture::upload_rgba8(device, "bicubic test card", tex, vk::Format::R8G8B8A8_UNORM)?;
        let nearest_s = Sampler::new(device, "nearest", SamplerDesc::NEAREST)?;
        let linear_s = Sampler::new(device, "linear", SamplerDesc::LINEAR)?;
        let set = |name, s: &Arc<Sampler>| DescriptorSet::new(device, name, &[Binding::fragment_texture(&texture, s)]);
        let nearest = set("nearest set", &nearest_s)?;
        let linear = set("linear set", &linear_s)?;
        // A float target: the accuracy comparison must not be hidden by 8-bit rounding.
        let target =
            OffscreenTarget::new(device, "bicubic target", width, height, vk::Format::R32G32B32A32_SFLOAT, false)?;
        // One pipeline per method, made once (pipeline creation compiles the shader).
        let pipelines = Method::ALL
            .iter()
            .map(|m| {
                GraphicsPipeline::new(
                    device,
                    &GraphicsDesc {
                        set_layouts: &[linear.layout],
                        ..GraphicsDesc::new(m.name(), shaders::FULLSCREEN_VERT, m.shader(), target.color.desc.format)
                    },
                )
            })
            .collect::<Result<Vec<_>>>()?;
        Ok(Magnifier { target, pipelines, nearest, linear, texture, device: device.clone() })
    }

    /// Draws the whole texture over the whole target with `method`, `repeats` times in one
    /// pass (to time it), and returns RGBA floats and the GPU milliseconds of the pass.
    pub fn render(&self, method: Method, repeats: u32) -> Result<(Vec<f32>, f64)> {
        let set = if method == Method::Nearest { &self.nearest } else { &self.linear };
        // Both sets have the same layout (one texture), so every pipeline accepts either.
        let pipeline = &self.pipelines[Method::ALL.iter().position(|&m| m == method).unwrap_or(0)];
        let ms = self.target.render(method.name(), [0.0; 4], |cmd| {
            pipeline.bind(cmd, Some(set.set));
            for _ in 0..repeats.max(1) {
                draw(&self.device, cmd, 3);
            }
            Ok(())
        })?;
        Ok((self.target.read_f32()?, ms))
    }

    /// The texture's size in texels.
    pub fn texture_size(&self) -> (u32, u32) {
        (self.texture.desc.extent.width, self.texture.desc.extent.height)
    }
}

/// The cubic B-spline convolution of `tex` evaluated in f64 at every pixel centre of a
/// `width`×`height` image (clamp to edge): the continuous kernel, the ground truth.
pub fn bspline_reference(tex: &image::RgbaImage, (width, height): (u32, u32)) -> Vec<f64> {
    let weights = |t: f64| {
        let (t2, t3) = (t * t, t * t * t);
        [
            (1.0 - t).powi(3) / 6.0,
            (3.0 * t3 - 6.0 * t2 + 4.0) / 6.0,
            (-3.0 * t3 + 3.0 * t2 + 3.0 * t + 1.0) / 6.0,
            t3 / 6.0,
        ]
    };
    let (tw, th) = (tex.width() as i64, tex.height() as i64);
    let mut out = Vec::with_capacity((width * height * 4) as usize);
    for y in 0..height {
        for x in 0..width {
            let px = (f64::from(x) + 0.5) / f64::from(width) * tw as f64 - 0.5;
            let py = (f64::from(y) + 0.5) / f64::from(height) * th as f64 - 0.5;
            let (ix, iy) = (px.floor() as i64, py.floor() as i64);
            let (wx, wy) = (weights(px - px.floor()), weights(py - py.floor()));
            let mut sum = [0.0f64; 4];
            for (j, wyj) in wy.iter().enumerate() {
                for (i, wxi) in wx.iter().enumerate() {
                    let tx = (ix + i as i64 - 1).clamp(0, tw - 1) as u32;
                    let ty = (iy + j as i64 - 1).clamp(0, th - 1) as u32;
                    let p = tex.get_pixel(tx, ty);
                    for (c, s) in sum.iter_mut().enumerate() {
                        *s += wxi * wyj * f64::from(p[c]) / 255.0;
                    }
                }
            }
            out.extend_from_slice(&sum);
        }
    }
    out
}

/// Largest and mean absolute difference of the RGB channels, in 8-bit levels (1 LSB = 1/255).
pub fn error_lsb(a: &[f32], b: impl Fn(usize) -> f64) -> (f64, f64) {
    let (mut max, mut sum, mut n) = (0.0f64, 0.0f64, 0usize);
    for (i, &v) in a.iter().enumerate() {
        if i % 4 == 3 {
            continue; // alpha is 1 everywhere
        }
        let e = (f64::from(v) - b(i)).abs() * 255.0;
        max = max.max(e);
        sum += e;
        n += 1;
    }
    (max, sum / n.max(1) as f64)
}

/// Converts float RGBA to an 8-bit image (rounded, clamped: Catmull–Rom's overshoot clips).
pub fn to_rgba8(data: &[f32], (width, height): (u32, u32)) -> image::RgbaImage {
    let bytes = data.iter().map(|v| (v.clamp(0.0, 1.0) * 255.0).round() as u8).collect();
    image::RgbaImage::from_raw(width, height, bytes).unwrap_or_default()
}

/// The lesson's picture: the five methods side by side.
pub fn picture(device: &Arc<Device>, zoom: u32) -> Result<image::RgbaImage> {
    let card = test_card();
    let size = (card.width() * zoom, card.height() * zoom);
    let magnifier = Magnifier::new(device, &card, size)?;
    let panels: Vec<image::RgbaImage> =
        Method::ALL.iter().map(|&m| Ok(to_rgba8(&magnifier.render(m, 1)?.0, size))).collect::<Result<_>>()?;
    Ok(grid(&panels.iter().collect::<Vec<_>>(), panels.len()))
}

fn run(args: Args) -> Result<()> {
    let device = args.common.open_device()?;
    save_png(&args.common.out.join("08_bicubic.png"), &picture(&device, args.zoom)?)?;

    let card = test_card();
    let size = (card.width() * args.zoom, card.height() * args.zoom);
    let magnifier = Magnifier::new(&device, &card, size)?;
    let exact = magnifier.render(Method::BSpline16, 1)?.0;
    let four = magnifier.render(Method::BSpline4, 1)?.0;
    let truth = bspline_reference(&card, size);
    let (max, mean) = error_lsb(&four, |i| f64::from(exact[i]));
    println!("4-fetch B-spline against 16 taps: max {max:.3} LSB, mean {mean:.4} LSB");
    let (max, mean) = error_lsb(&exact, |i| truth[i]);
    println!("16-tap B-spline against the continuous kernel: max {max:.5} LSB, mean {mean:.6} LSB");
    lesson::finish(&device)
}

fn main() -> ExitCode {
    let args = Args::parse();
    lesson::main(|| run(args))
}
