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
//! ## In a window
//! `--window` shows both halves live with one pan/zoom for the two: drag moves the texture,
//! the wheel zooms in until single texels fill the panel, so the blocks and the bilinear
//! ramps between texel centres can be followed pixel by pixel. `+`/`-` double or halve the
//! texels, `a` steps through the address modes.
//!
//! ## Try this
//! - `--texels 4`: with only 4×4 texels, linear shows its bilinear "diamonds" between centres.
//! - `--address repeat` and look at the outer edge of the linear half: the blend now wraps
//!   around to the opposite side of the texture instead of clamping.
//! - `--texels 64 --size 64`: one texel per pixel, and nearest and linear agree exactly.

use std::process::ExitCode;
use std::sync::Arc;

use parvo::geometry::pan_zoom::PanZoom;
use parvo::lesson::{self, save_png, CommonArgs, WindowArgs};
use parvo::scene::{Frame, Key, Pointer, Scene, TargetDesc};
use parvo::scenes::affine::AffinePush;
use parvo::vulkan::commands::set_viewport;
use parvo::vulkan::offscreen::Load;
use parvo::vulkan::shaders;
use parvo::{texture, vk, Binding, DescriptorSet, Device, GraphicsDesc, GraphicsPipeline, Image, OffscreenTarget};
use parvo::{Result, Sampler, SamplerDesc};

/// What the sampler does outside [0, 1] (`--address`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum Address {
    /// CLAMP_TO_EDGE: the edge texel continues outwards.
    Clamp,
    /// REPEAT: the texture tiles.
    Repeat,
    /// MIRRORED_REPEAT: every other tile is mirrored.
    Mirror,
}

/// Lesson 05: magnification with nearest and linear filtering.
#[derive(clap::Parser, Debug)]
#[command(about = "Lesson 05: magnification, nearest against linear")]
struct Args {
    #[command(flatten)]
    common: CommonArgs,
    #[command(flatten)]
    window: WindowArgs,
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

/// UNORM texture and target: texel bytes are filtered as they are (no sRGB decoding), so
/// the blends between colours are easy to check by hand.
const FORMAT: vk::Format = vk::Format::R8G8B8A8_UNORM;

/// The lesson's draw: the texture through a sampler whose magnification filter is `filter`,
/// sampled by one full-screen triangle at coordinates an affine function of the pixel.
struct Magnify {
    pipeline: GraphicsPipeline,
    // The set keeps the texture and the sampler alive.
    set: DescriptorSet,
    device: Arc<Device>,
}

impl Magnify {
    fn new(
        device: &Arc<Device>,
        tex: &Arc<Image>,
        filter: vk::Filter,
        address: vk::SamplerAddressMode,
    ) -> Result<Self> {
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
        let set = DescriptorSet::new(device, "lesson 05 set", &[Binding::fragment_texture(tex, &sampler)])?;
        let pipeline = GraphicsPipeline::new(
            device,
            &GraphicsDesc {
                set_layouts: &[set.layout],
                push_constant_bytes: std::mem::size_of::<AffinePush>() as u32,
                ..GraphicsDesc::new(
                    "magnification",
                    shaders::FULLSCREEN_TRIANGLE_VERT,
                    shaders::SAMPLE_AFFINE_FRAG_D2,
                    FORMAT,
                )
            },
        )?;
        Ok(Magnify { pipeline, set, device: device.clone() })
    }

    /// Binds, pushes `push` and draws the full-screen triangle, inside a pass.
    fn draw(&self, cmd: vk::CommandBuffer, push: &AffinePush) {
        self.pipeline.bind(cmd, Some(self.set.set));
        self.pipeline.push(cmd, push);
        parvo::vulkan::commands::draw(&self.device, cmd, 3);
    }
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
    let tex = texture::upload_rgba8(device, "lesson 05 texture", texture, FORMAT)?;
    let draw = Magnify::new(device, &tex, filter, address)?;
    // uv = gl_FragCoord / size: pixel centre (x + ½)/size, so u runs from 0 to 1 across.
    let s = 1.0 / size as f32;
    let push = AffinePush { origin: [0.0; 4], dx: [s, 0.0, 0.0, 0.0], dy: [0.0, s, 0.0, 0.0] };
    let target = OffscreenTarget::new(device, "lesson 05 target", size, size, FORMAT, false)?;
    target.render("magnify", [0.0; 4], |cmd| {
        draw.draw(cmd, &push);
        Ok(())
    })?;
    target.read_rgba8()
}

/// The gap between the two halves, in pixels, and its grey.
const GAP: u32 = 4;
const GAP_GREY: u8 = 32;

/// Two images side by side with a 4-pixel dark gap.
fn side_by_side(left: &image::RgbaImage, right: &image::RgbaImage) -> image::RgbaImage {
    let (w, h) = left.dimensions();
    let mut out = image::RgbaImage::from_pixel(2 * w + GAP, h, image::Rgba([GAP_GREY, GAP_GREY, GAP_GREY, 255]));
    image::imageops::overlay(&mut out, left, 0, 0);
    image::imageops::overlay(&mut out, right, i64::from(w + GAP), 0);
    out
}

impl Address {
    fn vk(self) -> vk::SamplerAddressMode {
        match self {
            Address::Clamp => vk::SamplerAddressMode::CLAMP_TO_EDGE,
            Address::Repeat => vk::SamplerAddressMode::REPEAT,
            Address::Mirror => vk::SamplerAddressMode::MIRRORED_REPEAT,
        }
    }
}

/// The window's keys (`--help` lists them too).
const CONTROLS: &[(&str, &str)] = &[
    ("+/-", "twice or half as many texels (2 to 256)"),
    ("a", "next address mode: clamp, repeat, mirror"),
    ("r", "back to the whole texture"),
    ("drag", "move the texture (both halves)"),
    ("wheel", "zoom in, down to single texels"),
];

/// The lesson in a window: the two halves of `05_magnification.png` as two viewports of one
/// pass, with one pan/zoom for both.
struct MagnifyScene {
    start: (u32, Address),
    texels: u32,
    address: Address,
    nearest: Magnify,
    linear: Magnify,
    view: PanZoom,
    size: (u32, u32),
    device: Arc<Device>,
}

impl MagnifyScene {
    fn new(device: &Arc<Device>, texels: u32, address: Address) -> Result<Self> {
        let (nearest, linear) = Self::draws(device, texels, address)?;
        let view = PanZoom::new(f64::from(texels), [0.0, 0.0, 1.0, 1.0]);
        Ok(MagnifyScene {
            start: (texels, address),
            texels,
            address,
            nearest,
            linear,
            view,
            size: (1, 1),
            device: device.clone(),
        })
    }

    /// One texture, two samplers.
    fn draws(device: &Arc<Device>, texels: u32, address: Address) -> Result<(Magnify, Magnify)> {
        let tex = texture::upload_rgba8(device, "lesson 05 texture", &small_texture(texels), FORMAT)?;
        Ok((
            Magnify::new(device, &tex, vk::Filter::NEAREST, address.vk())?,
            Magnify::new(device, &tex, vk::Filter::LINEAR, address.vk())?,
        ))
    }

    fn rebuild(&mut self) -> Result<()> {
        (self.nearest, self.linear) = Self::draws(&self.device, self.texels, self.address)?;
        self.resize(self.size.0, self.size.1)
    }

    /// The width of each half: the picture is two halves and the gap.
    fn half(&self) -> u32 {
        self.size.0.saturating_sub(GAP).max(2) / 2
    }

    /// The push constants for the half that starts at pixel `x0`: the pixel's coordinate in
    /// the half (0…1), through the pan/zoom view, as `origin + dx·x + dy·y`.
    fn push(&self, x0: u32) -> AffinePush {
        // uv = centre + (q − ½) / zoom with q = ((x − x0) / w, y / h), written out as affine.
        let (w, h) = (f64::from(self.half()), f64::from(self.size.1));
        let (c, z) = (self.view.centre, self.view.zoom);
        let u0 = c.x - (f64::from(x0) / w + 0.5) / z;
        let v0 = c.y - 0.5 / z;
        AffinePush {
            origin: [u0 as f32, v0 as f32, 0.0, 0.0],
            dx: [(1.0 / (w * z)) as f32, 0.0, 0.0, 0.0],
            dy: [0.0, (1.0 / (h * z)) as f32, 0.0, 0.0],
        }
    }
}

impl Scene for MagnifyScene {
    fn name(&self) -> &str {
        "05_magnification"
    }

    fn status(&self) -> String {
        format!(
            "{n}x{n} texels, {:?} addressing, nearest | linear, zoom {:.1}×",
            self.address,
            self.view.zoom,
            n = self.texels
        )
    }

    fn controls(&self) -> &'static [(&'static str, &'static str)] {
        CONTROLS
    }

    fn key(&mut self, key: Key) -> Result<bool> {
        match key {
            Key::Plus if self.texels < 256 => self.texels *= 2,
            Key::Minus if self.texels > 2 => self.texels /= 2,
            Key::Char('a') => {
                self.address = match self.address {
                    Address::Clamp => Address::Repeat,
                    Address::Repeat => Address::Mirror,
                    Address::Mirror => Address::Clamp,
                }
            }
            Key::Char('r') => {
                self.view.reset();
                return Ok(true);
            }
            _ => return Ok(false),
        }
        self.rebuild()?;
        Ok(true)
    }

    fn pointer(&mut self, input: Pointer) -> bool {
        // The right half shows the same texture region: a pointer there stands for the point
        // at the same place in the left half, which the view maps.
        let shift = (self.half() + GAP) as f32;
        let input = match input {
            Pointer::Wheel { lines, x, y } if x >= shift => Pointer::Wheel { lines, x: x - shift, y },
            other => other,
        };
        self.view.pointer(input)
    }

    fn pictures(&self) -> &'static [&'static str] {
        &["05_magnification"]
    }

    fn show_picture(&mut self, _index: usize) -> Result<()> {
        (self.texels, self.address) = self.start;
        self.view.reset();
        self.rebuild()
    }

    fn picture(&self) -> Option<usize> {
        ((self.texels, self.address) == self.start && self.view.is_identity()).then_some(0)
    }

    fn target(&self) -> TargetDesc {
        TargetDesc { format: FORMAT, depth: false }
    }

    fn resize(&mut self, width: u32, height: u32) -> Result<()> {
        self.size = (width, height);
        // The view maps the left half; the right one follows with the same texture region.
        let half = f64::from(self.half());
        self.view.set_view([0.0, 0.0, half, f64::from(height)], f64::from(self.texels));
        Ok(())
    }

    fn record(&mut self, frame: &mut Frame<'_>) -> Result<()> {
        let (w, h) = frame.target.size();
        let half = self.half();
        let rect = |x: u32, width: u32| vk::Rect2D {
            offset: vk::Offset2D { x: x as i32, y: 0 },
            extent: vk::Extent2D { width: width.max(1), height: h },
        };
        let (left, right) = (rect(0, half), rect(half + GAP, w.saturating_sub(half + GAP)));
        let (push_left, push_right) = (self.push(0), self.push(half + GAP));
        let grey = f32::from(GAP_GREY) / 255.0;
        let (device, nearest, linear) = (&self.device, &self.nearest, &self.linear);
        // Cleared to the gap's grey; the two halves are drawn over it.
        frame.target.record_pass(frame.cmd, Load::Clear([grey, grey, grey, 1.0]), |cmd| {
            set_viewport(device, cmd, left);
            nearest.draw(cmd, &push_left);
            set_viewport(device, cmd, right);
            linear.draw(cmd, &push_right);
            Ok(())
        })
    }
}

fn run(args: Args) -> Result<()> {
    let device = args.common.open_device()?;
    let address = args.address.vk();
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
    let args: Args = lesson::parse(CONTROLS);
    let (window, common, size) = (args.window.clone(), args.common.clone(), (2 * args.size + GAP, args.size));
    let (texels, address) = (args.texels, args.address);
    lesson::run(window, common, size, |device| MagnifyScene::new(device, texels, address), || run(args))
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
