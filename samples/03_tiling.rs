//! # Lesson 03: tiling, address modes and the precision of large texture coordinates
//!
//! **Slides:** Part 1, topic 5, "Tiling" [Тайлинг], and the repeat/clamp rules of topic 3.
//!
//! Texture coordinates outside [0, 1] are legal; the sampler's *address mode* says what they
//! mean. `REPEAT` keeps only the fractional part, so a UV range of [0, 4] shows the texture
//! four times "like wallpaper". With a well-made (seamless) tile the joins are invisible; a
//! tile whose left and right edges differ (here: a photo with uneven lighting) shows a seam
//! at every join. The other modes mirror every second repetition (`MIRRORED_REPEAT`), repeat
//! the edge texel (`CLAMP_TO_EDGE`), return a fixed colour (`CLAMP_TO_BORDER`), or mirror
//! once and then clamp (`MIRROR_CLAMP_TO_EDGE`: the texture and its mirror image, then edges).
//!
//! Tiling invites very large coordinates (a terrain tiled a million times), and float32 has
//! only 24 significant bits: at u ≈ 2^16 the spacing between floats is 2^-7, so a 16-texel
//! tile keeps only 1/8 of a texel of resolution and the picture jitters in steps. The fix
//! costs nothing: on the CPU, in f64, subtract the integer part of the offset before it goes
//! into a float. With `REPEAT` the picture is unchanged and every bit stays sub-texel.
//!
//! ## Output
//! - `out/03_tiling_wallpaper.png`: a seamless tile and a seamed tile, each repeated 4×4.
//! - `out/03_tiling_address_modes.png`: UVs from −1 to 2 with REPEAT, MIRRORED_REPEAT,
//!   CLAMP_TO_EDGE, CLAMP_TO_BORDER (black border) and, where the device supports it,
//!   MIRROR_CLAMP_TO_EDGE.
//! - `out/03_tiling_precision.png`: columns k = 0, 10, 14, 16 of the offset 2^k + 0.37.
//!   Top row: the naive float32 image. Middle row: its error against the offset-free image,
//!   ×8. Bottom row: the error of the fixed path, ×8 (black: none).
//!
//! `make report` (the `report_texcoords` program) measures both paths for every k from 0 to
//! 16 and writes `out/report/uv_precision.csv` and a plot.
//!
//! ## Try this
//! - `--repeats 16` and look for the seams in the right half of the wallpaper.
//! - `make report` and compare the naive error column of `out/report/uv_precision.csv` with
//!   the predicted bound beside it.

use std::process::ExitCode;
use std::sync::Arc;

use clap::Parser;
use glam::Mat3;
use parvo::geometry::uv_projection::reduce_offset;
use parvo::lesson::{self, grid, save_png, CommonArgs};
use parvo::scenes::textured_quad::{quad, QuadRenderer, QuadVertex};
use parvo::texture::reference_sampler::{RefImage, ReferenceSampler};
use parvo::{texture, vk, Device, Result, Sampler, SamplerDesc};

/// Lesson 03: tiling, address modes, and float precision far from the origin.
#[derive(Parser, Debug)]
#[command(about = "Lesson 03: tiling, address modes and texture-coordinate precision")]
struct Args {
    #[command(flatten)]
    common: CommonArgs,
    /// How many times the wallpaper tiles repeat in each direction.
    #[arg(long, default_value_t = 4, value_parser = clap::value_parser!(u32).range(1..=256))]
    repeats: u32,
}

/// A 64×64 brick tile. Its pattern (32×16 bricks, every other row shifted by half a brick)
/// has a period that divides 64 in both directions, so copies join without a seam. With
/// `lighting_gradient` the tile gets a left-to-right brightness ramp, like a photo lit from
/// one side: the right edge no longer matches the left and every join shows.
pub fn brick_tile(lighting_gradient: bool) -> image::RgbaImage {
    image::RgbaImage::from_fn(64, 64, |x, y| {
        let row = y / 16;
        let shifted = (x + if row % 2 == 1 { 16 } else { 0 }) % 64;
        let mortar = y % 16 < 2 || shifted % 32 < 2;
        // Each brick's shade comes from its index inside the tile, so it repeats with the tile.
        let brick = (row * 2 + shifted / 32) % 8;
        let base: [f32; 3] = if mortar { [0.75, 0.72, 0.68] } else { [0.55 + 0.04 * brick as f32, 0.25, 0.18] };
        let light = if lighting_gradient { 0.55 + 0.7 * x as f32 / 63.0 } else { 1.0 };
        let c = |v: f32| (v * light * 255.0).clamp(0.0, 255.0) as u8;
        image::Rgba([c(base[0]), c(base[1]), c(base[2]), 255])
    })
}

/// A 32×32 texture that is easy to follow through the address modes: a blue-to-yellow ramp
/// in u, darker in v, with a white square in the top-left corner.
pub fn marker_texture() -> image::RgbaImage {
    image::RgbaImage::from_fn(32, 32, |x, y| {
        if x < 8 && y < 8 {
            return image::Rgba([255, 255, 255, 255]);
        }
        let u = x as f32 / 31.0;
        let shade = 1.0 - 0.6 * y as f32 / 31.0;
        let c = |v: f32| (v * shade * 255.0) as u8;
        image::Rgba([c(u), c(u), c(1.0 - u), 255])
    })
}

/// A `size`×`size` texture of pseudo-random texels (for the precision test: every texel
/// differs from its neighbours, so any shift in u changes the bilinear result).
pub fn noise_tile(size: u32) -> image::RgbaImage {
    lesson::noise_texture(size, size, 0x27D4_EB2F)
}

/// Draws `tex` over the whole `size`×`size` target with UVs from `uv0` to `uv1`.
pub fn draw_full(
    device: &Arc<Device>,
    tex: &image::RgbaImage,
    sampler: SamplerDesc,
    uv0: [f32; 2],
    uv1: [f32; 2],
    size: u32,
) -> Result<image::RgbaImage> {
    let image = texture::upload_rgba8(device, "lesson 03 texture", tex, vk::Format::R8G8B8A8_UNORM)?;
    let sampler = Sampler::new(device, "lesson 03 sampler", sampler)?;
    let renderer = QuadRenderer::new(device, &image, &sampler, (size, size))?;
    Ok(renderer.draw(&[quad(-1.0, -1.0, 1.0, 1.0, uv0, uv1)], Mat3::IDENTITY)?.0)
}

/// The seamless and the seamed wallpaper, each tiled `repeats`×`repeats` times.
pub fn wallpaper(device: &Arc<Device>, repeats: u32, size: u32) -> Result<image::RgbaImage> {
    let r = repeats as f32;
    let sampler = SamplerDesc::LINEAR.with_address(vk::SamplerAddressMode::REPEAT);
    let seamless = draw_full(device, &brick_tile(false), sampler, [0.0, 0.0], [r, r], size)?;
    let seamed = draw_full(device, &brick_tile(true), sampler, [0.0, 0.0], [r, r], size)?;
    Ok(grid(&[&seamless, &seamed], 2))
}

/// The address modes, in the order of the picture. MIRROR_CLAMP_TO_EDGE needs the
/// `samplerMirrorClampToEdge` feature (core in Vulkan 1.2, optional); where a device lacks
/// it, the picture has four panels.
pub fn address_mode_list(device: &Device) -> Vec<vk::SamplerAddressMode> {
    let mut modes = vec![
        vk::SamplerAddressMode::REPEAT,
        vk::SamplerAddressMode::MIRRORED_REPEAT,
        vk::SamplerAddressMode::CLAMP_TO_EDGE,
        vk::SamplerAddressMode::CLAMP_TO_BORDER,
    ];
    if device.mirror_clamp_supported {
        modes.push(vk::SamplerAddressMode::MIRROR_CLAMP_TO_EDGE);
    }
    modes
}

/// The address modes on UVs from −1 to 2 (the texture itself sits in the middle ninth).
pub fn address_modes(device: &Arc<Device>, size: u32) -> Result<image::RgbaImage> {
    let tex = marker_texture();
    let mut panels = Vec::new();
    for mode in address_mode_list(device) {
        // Black border: the texture's own white corner square stays visible against it.
        let sampler =
            SamplerDesc { border: vk::BorderColor::FLOAT_OPAQUE_BLACK, ..SamplerDesc::NEAREST.with_address(mode) };
        panels.push(draw_full(device, &tex, sampler, [-1.0, -1.0], [2.0, 2.0], size)?);
    }
    Ok(grid(&panels.iter().collect::<Vec<_>>(), panels.len()))
}

/// Target size of the precision scene. Not a power of two on purpose: with 256 pixels the
/// pixel centres (x + 0.5)/256 are multiples of 1/512, which float32 stores exactly up to
/// offsets of 2^14 (where its spacing reaches 1/512), hiding most of the rounding a real
/// scene suffers.
pub const PRECISION_SIZE: u32 = 250;

/// The fractional offset added to every power of two, so the fixed path is not trivially 0.
pub const FRACTION: f64 = 0.37;

/// The precision experiment: a 16×16 noise tile, bilinear, shown once across a
/// `size`×`size` target, with `offset` added to u and v.
pub struct PrecisionScene {
    renderer: QuadRenderer,
}

impl PrecisionScene {
    /// Uploads the tile and prepares the renderer.
    pub fn new(device: &Arc<Device>, size: u32) -> Result<Self> {
        let texture = texture::upload_rgba8(device, "noise tile", &noise_tile(16), vk::Format::R8G8B8A8_UNORM)?;
        let sampler = Sampler::new(device, "repeat", SamplerDesc::LINEAR.with_address(vk::SamplerAddressMode::REPEAT))?;
        Ok(PrecisionScene { renderer: QuadRenderer::new(device, &texture, &sampler, (size, size))? })
    }

    /// Naive: the offset goes into the float32 vertex UVs as it is.
    pub fn naive(&self, offset: f64) -> Result<image::RgbaImage> {
        let o = offset as f32;
        self.draw([o, o], [o + 1.0, o + 1.0])
    }

    /// Fixed: in f64, drop the integer part first (REPEAT makes the result identical), then
    /// convert what is left, a number in [0, 1), to float32 with all its bits sub-texel.
    pub fn fixed(&self, offset: f64) -> Result<image::RgbaImage> {
        let o = reduce_offset(offset);
        self.draw([o, o], [o + 1.0, o + 1.0])
    }

    fn draw(&self, uv0: [f32; 2], uv1: [f32; 2]) -> Result<image::RgbaImage> {
        let q: [QuadVertex; 4] = quad(-1.0, -1.0, 1.0, 1.0, uv0, uv1);
        Ok(self.renderer.draw(&[q], Mat3::IDENTITY)?.0)
    }
}

/// Largest per-channel difference between two images of the same size, in 8-bit levels.
pub fn max_abs_diff(a: &image::RgbaImage, b: &image::RgbaImage) -> u8 {
    a.as_raw().iter().zip(b.as_raw()).map(|(x, y)| x.abs_diff(*y)).max().unwrap_or(0)
}

/// |a − b| per channel, multiplied by 8 so that an error of a few levels becomes visible.
pub fn amplified_difference(a: &image::RgbaImage, b: &image::RgbaImage) -> image::RgbaImage {
    image::RgbaImage::from_fn(a.width(), a.height(), |x, y| {
        let (p, q) = (a.get_pixel(x, y), b.get_pixel(x, y));
        let d = |i: usize| p[i].abs_diff(q[i]).saturating_mul(8);
        image::Rgba([d(0), d(1), d(2), 255])
    })
}

/// One row of the precision table.
#[derive(Clone, Copy, Debug)]
pub struct PrecisionRow {
    /// The exponent k of the offset 2^k + FRACTION.
    pub k: u32,
    /// Largest error of the naive path against the exact result, in 8-bit levels.
    pub naive: f64,
    /// Largest error of the fixed path against the exact result, in 8-bit levels.
    pub fixed: f64,
    /// Largest difference between the fixed path and the offset-free GPU image, in levels.
    pub fixed_vs_origin: u8,
}

/// The largest error, in 8-bit levels against the exact result, that a path whose UVs have
/// magnitude about 2^k can show, for a 16-texel tile on a device with `sub_texel_bits`.
///
/// float32 spacing at 2^k is 2^(k−23) in u, 16× that in texels. The vertex UV and the
/// rasterizer's interpolation a0 + ∂a/∂x·x + ∂a/∂y·y round about four times, half a spacing
/// each: up to 2 spacings. The sampler rounds the position to 1/2^bits of a texel: half a step
/// per axis, one step for both. Neighbouring texels differ by at most 255 levels. The filtered
/// value may be rounded to 8 bits (lavapipe does) and so is the output: 0.5 + 0.5.
/// Together: 255·(2·spacing + 2^−bits) + 1. The fixed path's UVs stay below 2, so its bound
/// is that of k = 0: about 2 levels, all of it the sampler's own rounding.
pub fn predicted_bound(k: u32, sub_texel_bits: u32) -> f64 {
    let spacing_texels = 2f64.powi(k as i32 - 23) * 16.0;
    255.0 * (2.0 * spacing_texels + 2f64.powi(-(sub_texel_bits as i32))) + 1.0
}

/// Largest difference, in 8-bit levels, between `img` and the exact bilinear result at the
/// offset: Vulkan's filtering equations in f64 on the CPU (`parvo::texture::reference_sampler`, no
/// rounding), at every pixel centre, the coordinate computed in f64 too.
pub fn error_vs_exact(img: &image::RgbaImage, tile: &image::RgbaImage, offset: f64) -> f64 {
    let reference = RefImage::from_unorm8(2, [tile.width(), tile.height(), 1], &[tile.as_raw().clone()]);
    let sampler = ReferenceSampler::new(SamplerDesc::LINEAR.with_address(vk::SamplerAddressMode::REPEAT));
    let (w, h) = img.dimensions();
    let (dx, dy) = ([1.0 / f64::from(w), 0.0, 0.0], [0.0, 1.0 / f64::from(h), 0.0]);
    let mut worst = 0.0f64;
    for (x, y, p) in img.enumerate_pixels() {
        let coord = [offset + (f64::from(x) + 0.5) / f64::from(w), offset + (f64::from(y) + 0.5) / f64::from(h), 0.0];
        let exact = sampler.sample(&reference, coord, dx, dy);
        for c in 0..3 {
            worst = worst.max((f64::from(p[c]) - 255.0 * exact[c]).abs());
        }
    }
    worst
}

/// Measures both paths for offsets 2^k + FRACTION, k in `ks`, against the exact result, and
/// the fixed path against the GPU image at FRACTION itself.
pub fn precision_table(scene: &PrecisionScene, ks: &[u32]) -> Result<Vec<PrecisionRow>> {
    let tile = noise_tile(16);
    let origin = scene.naive(FRACTION)?;
    ks.iter()
        .map(|&k| {
            let offset = f64::from(1u32 << k) + FRACTION;
            let (naive, fixed) = (scene.naive(offset)?, scene.fixed(offset)?);
            Ok(PrecisionRow {
                k,
                naive: error_vs_exact(&naive, &tile, offset),
                fixed: error_vs_exact(&fixed, &tile, offset),
                fixed_vs_origin: max_abs_diff(&origin, &fixed),
            })
        })
        .collect()
}

/// The precision picture: for k = 0, 10, 14, 16, the naive image, its error ×8, and the
/// fixed path's error ×8, each a 96×96 crop (about 6×6 texels, enough to see the staircase).
pub fn precision_picture(scene: &PrecisionScene) -> Result<image::RgbaImage> {
    let shown = [0u32, 10, 14, 16];
    let truth = scene.naive(FRACTION)?;
    let (mut images, mut naive_err, mut fixed_err) = (Vec::new(), Vec::new(), Vec::new());
    for &k in &shown {
        let offset = f64::from(1u32 << k) + FRACTION;
        let crop = |img: &image::RgbaImage| image::imageops::crop_imm(img, 0, 0, 96, 96).to_image();
        let naive = scene.naive(offset)?;
        naive_err.push(crop(&amplified_difference(&truth, &naive)));
        fixed_err.push(crop(&amplified_difference(&truth, &scene.fixed(offset)?)));
        images.push(crop(&naive));
    }
    let panels: Vec<&image::RgbaImage> = images.iter().chain(&naive_err).chain(&fixed_err).collect();
    Ok(grid(&panels, shown.len()))
}

fn run(args: Args) -> Result<()> {
    let device = args.common.open_device()?;
    let out = &args.common.out;
    save_png(&out.join("03_tiling_wallpaper.png"), &wallpaper(&device, args.repeats, 384)?)?;
    save_png(&out.join("03_tiling_address_modes.png"), &address_modes(&device, 192)?)?;

    let scene = PrecisionScene::new(&device, PRECISION_SIZE)?;
    save_png(&out.join("03_tiling_precision.png"), &precision_picture(&scene)?)?;

    lesson::finish(&device)
}

fn main() -> ExitCode {
    let args = Args::parse();
    lesson::main(|| run(args))
}
