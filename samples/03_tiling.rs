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
//! The two paths, naive and fixed, are `parvo::scenes::uv_precision` (read it with this
//! lesson: `naive` and `fixed` are three lines each); they live in the engine because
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
use parvo::lesson::{self, grid, save_png, CommonArgs};
use parvo::scenes::textured_quad::{quad, QuadRenderer};
use parvo::scenes::uv_precision::{PrecisionScene, FRACTION, PRECISION_SIZE};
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
fn brick_tile(lighting_gradient: bool) -> image::RgbaImage {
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
fn marker_texture() -> image::RgbaImage {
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

/// Draws `tex` over the whole `size`×`size` target with UVs from `uv0` to `uv1`.
fn draw_full(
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
fn wallpaper(device: &Arc<Device>, repeats: u32, size: u32) -> Result<image::RgbaImage> {
    let r = repeats as f32;
    let sampler = SamplerDesc::LINEAR.with_address(vk::SamplerAddressMode::REPEAT);
    let seamless = draw_full(device, &brick_tile(false), sampler, [0.0, 0.0], [r, r], size)?;
    let seamed = draw_full(device, &brick_tile(true), sampler, [0.0, 0.0], [r, r], size)?;
    Ok(grid(&[&seamless, &seamed], 2))
}

/// The address modes, in the order of the picture. MIRROR_CLAMP_TO_EDGE needs the
/// `samplerMirrorClampToEdge` feature (core in Vulkan 1.2, optional); where a device lacks
/// it, the picture has four panels.
fn address_mode_list(device: &Device) -> Vec<vk::SamplerAddressMode> {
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
fn address_modes(device: &Arc<Device>, size: u32) -> Result<image::RgbaImage> {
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

/// |a − b| per channel, multiplied by 8 so that an error of a few levels becomes visible.
fn amplified_difference(a: &image::RgbaImage, b: &image::RgbaImage) -> image::RgbaImage {
    image::RgbaImage::from_fn(a.width(), a.height(), |x, y| {
        let (p, q) = (a.get_pixel(x, y), b.get_pixel(x, y));
        let d = |i: usize| p[i].abs_diff(q[i]).saturating_mul(8);
        image::Rgba([d(0), d(1), d(2), 255])
    })
}

/// The precision picture: for k = 0, 10, 14, 16, the naive image, its error ×8, and the
/// fixed path's error ×8, each a 96×96 crop (about 6×6 texels, enough to see the staircase).
fn precision_picture(scene: &PrecisionScene) -> Result<image::RgbaImage> {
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

#[cfg(test)]
mod tests {
    //! Lesson 03: tiling seams, address modes, and float precision of large UV offsets.

    use super::*;
    use parvo::measure::screenshot::{assert_clean, check_screenshot, lavapipe, Thresholds};
    use parvo::scenes::uv_precision::{precision_table, predicted_bound};
    use parvo::{vk, SamplerDesc};

    /// Flat-colour bricks and ramps: identical run to run on one machine; a mean FLIP of 0.01
    /// leaves room for other CPUs' rounding, while a wrong address mode changes whole panels
    /// (mean > 0.1). The percentile bound catches a single wrong panel corner.
    const T: Thresholds = Thresholds { mean: 0.01, percentile: Some((0.999, 0.3)) };

    #[test]
    fn screenshots() {
        let device = lavapipe();
        check_screenshot("03_tiling_wallpaper", &wallpaper(&device, 4, 256).unwrap(), T);
        check_screenshot("03_tiling_address_modes", &address_modes(&device, 96).unwrap(), T);
        let scene = PrecisionScene::new(&device, PRECISION_SIZE).unwrap();
        check_screenshot("03_tiling_precision", &precision_picture(&scene).unwrap(), T);
        assert_clean(&device);
    }

    /// Mean absolute colour jump between pixel columns x−1 and x of an image.
    fn column_jump(img: &image::RgbaImage, x: u32) -> f64 {
        let total: u32 = (0..img.height())
            .map(|y| {
                (0..3).map(|c| u32::from(img.get_pixel(x - 1, y)[c].abs_diff(img.get_pixel(x, y)[c]))).sum::<u32>()
            })
            .sum();
        f64::from(total) / f64::from(img.height() * 3)
    }

    /// With the seamless tile a join looks like any other column boundary; with the unevenly
    /// lit tile it is a visible step. 256 pixels for 4 repeats: one texel per pixel.
    #[test]
    fn seamless_tile_has_no_seam_and_seamed_tile_has_one() {
        let device = lavapipe();
        let sampler = SamplerDesc::NEAREST.with_address(vk::SamplerAddressMode::REPEAT);
        for (seamed, name) in [(false, "seamless"), (true, "seamed")] {
            let img = draw_full(&device, &brick_tile(seamed), sampler, [0.0, 0.0], [4.0, 4.0], 256).unwrap();
            // Exactly periodic: tile copies are identical pixel for pixel.
            for x in 0..64 {
                for y in 0..256 {
                    assert_eq!(img.get_pixel(x, y), img.get_pixel(x + 128, y), "{name}: copies differ at {x},{y}");
                }
            }
            let joins: f64 = [64, 128, 192].iter().map(|&x| column_jump(&img, x)).sum::<f64>() / 3.0;
            let inside: f64 = (40..56).map(|x| column_jump(&img, x)).sum::<f64>() / 16.0;
            if seamed {
                assert!(joins > 60.0 && joins > 10.0 * inside, "{name}: join step {joins:.1}, inside {inside:.1}");
            } else {
                assert!(joins < 40.0, "{name}: join step {joins:.1} (inside {inside:.1})");
            }
        }
        assert_clean(&device);
    }

    /// REPEAT keeps the fraction, MIRRORED_REPEAT mirrors odd copies, CLAMP_TO_EDGE repeats the
    /// edge texel, CLAMP_TO_BORDER returns the border colour: checked on exact texels.
    #[test]
    fn address_modes_follow_the_spec() {
        let device = lavapipe();
        let tex = marker_texture();
        // 96 pixels for u in [−1, 2]: 32 pixels per unit, one pixel per texel.
        let draw = |mode| {
            let s =
                SamplerDesc { border: vk::BorderColor::FLOAT_OPAQUE_BLACK, ..SamplerDesc::NEAREST.with_address(mode) };
            draw_full(&device, &tex, s, [-1.0, -1.0], [2.0, 2.0], 96).unwrap()
        };
        let texel = |x: u32, y: u32| *tex.get_pixel(x, y);
        let repeat = draw(vk::SamplerAddressMode::REPEAT);
        let mirror = draw(vk::SamplerAddressMode::MIRRORED_REPEAT);
        let clamp = draw(vk::SamplerAddressMode::CLAMP_TO_EDGE);
        let border = draw(vk::SamplerAddressMode::CLAMP_TO_BORDER);
        assert!(device.mirror_clamp_supported, "lavapipe offers samplerMirrorClampToEdge");
        let mirror_clamp = draw(vk::SamplerAddressMode::MIRROR_CLAMP_TO_EDGE);
        for (px, py) in [(5u32, 40u32), (20, 70), (90, 3)] {
            // Pixel p shows u = p/32 − 1 (+ half a texel): texel coordinate p − 32, wrapped.
            let (u, v) = (px as i32 - 32, py as i32 - 32);
            let wrap = |t: i32| t.rem_euclid(32) as u32;
            let mirror_of = |t: i32| {
                let m = t.rem_euclid(64);
                if m < 32 {
                    m as u32
                } else {
                    (63 - m) as u32
                }
            };
            let clamp_of = |t: i32| t.clamp(0, 31) as u32;
            // The spec: clamp(mirror(t), 0, size − 1), with mirror(t) = t ≥ 0 ? t : −(1 + t).
            let mirror_clamp_of = |t: i32| (if t >= 0 { t } else { -(1 + t) }).clamp(0, 31) as u32;
            assert_eq!(*repeat.get_pixel(px, py), texel(wrap(u), wrap(v)), "repeat at {px},{py}");
            assert_eq!(*mirror.get_pixel(px, py), texel(mirror_of(u), mirror_of(v)), "mirror at {px},{py}");
            assert_eq!(*clamp.get_pixel(px, py), texel(clamp_of(u), clamp_of(v)), "clamp at {px},{py}");
            assert_eq!(
                *mirror_clamp.get_pixel(px, py),
                texel(mirror_clamp_of(u), mirror_clamp_of(v)),
                "mirror clamp at {px},{py}"
            );
            let inside = (0..32).contains(&u) && (0..32).contains(&v);
            let expected = if inside { texel(u as u32, v as u32) } else { image::Rgba([0, 0, 0, 255]) };
            assert_eq!(*border.get_pixel(px, py), expected, "border at {px},{py}");
        }
        assert_clean(&device);
    }

    /// Against the exact result (Vulkan's bilinear equations in f64, coordinates in f64), the
    /// naive float32 path's error grows with the offset and stays inside the predicted bound; the
    /// f64-reduced path stays within the bound of an offset-free UV (the sampler's own rounding)
    /// at every offset, and it is identical to the offset-free GPU image.
    #[test]
    fn large_offsets_lose_precision_unless_reduced_in_f64() {
        let device = lavapipe();
        let scene = PrecisionScene::new(&device, PRECISION_SIZE).unwrap();
        let bits = device.limits().sub_texel_precision_bits;
        let rows = precision_table(&scene, &[0, 4, 10, 13, 14, 15, 16]).unwrap();
        for r in &rows {
            let bound = predicted_bound(r.k, bits);
            assert!(r.naive <= bound, "k={}: naive error {:.2} above the predicted {bound:.2}", r.k, r.naive);
            let fixed_bound = predicted_bound(0, bits);
            assert!(
                r.fixed <= fixed_bound,
                "k={}: the fixed path is off by {:.2} (bound {fixed_bound:.2})",
                r.k,
                r.fixed
            );
            assert_eq!(r.fixed_vs_origin, 0, "k={}: the fixed path changed the picture", r.k);
        }
        let at = |k| rows.iter().find(|r| r.k == k).map(|r| r.naive).unwrap();
        assert!(at(16) >= 16.0, "at 2^16 float32 keeps 1/8 texel: expected a visible error, got {}", at(16));
        assert!(at(16) > 2.0 * at(14) && at(14) > at(10), "the error must grow: {rows:?}");
        // The exact reference is not blind: the naive error at 2^16 is far above the fixed one.
        assert!(at(16) > 8.0 * rows[0].fixed.max(1.0));
        assert_clean(&device);
    }
}
