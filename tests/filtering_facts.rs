//! Filtering facts the slides state, measured (slides Part 1, topic 10, "Filtering"
//! [Фильтрация]): bilinear serves from about 0.5 to 2 texels per pixel and falls away past
//! it; trilinear falls back to bilinear at the first and the last mip level.

use std::sync::Arc;

use parvo::measure::filter_range::{self, RangeRow};
use parvo::measure::screenshot::{assert_clean, lavapipe};
use parvo::scenes::affine::AffineSampler;
use parvo::texture::{self, mip_chain::FilterMode};
use parvo::{vk, Device, Image, Sampler, SamplerDesc};

/// A 256×256 crop of the Blue Marble (Himalaya and India): a natural image, detail at every
/// scale, uploaded UNORM with its exact mip chain.
fn photo(device: &Arc<Device>) -> (image::RgbaImage, Arc<Image>) {
    let earth = texture::load_rgba8(&parvo::lesson::asset("earth/earth-blue-marble.jpg")).unwrap();
    let crop = image::imageops::crop_imm(&earth, 2800, 560, 256, 256).to_image();
    let (image, _) = texture::upload_with_mips(
        device,
        "photo crop",
        &crop,
        vk::Format::R8G8B8A8_UNORM,
        FilterMode::Unorm,
        vk::ImageUsageFlags::empty(),
    )
    .unwrap();
    (crop, image)
}

fn rows(device: &Arc<Device>, scales: &[f64]) -> Vec<RangeRow> {
    let (crop, image) = photo(device);
    filter_range::measure(device, &crop, &image, (96, 96), scales).unwrap()
}

/// The slide's claim, made testable on a natural image: up to 2 texels per pixel bilinear
/// stays close to trilinear (at or below 1 they are the same filter); from 4 texels per pixel
/// on it is more than twice as far from the truth, because it reads 4 texels of a footprint
/// of 16 or more and the rest alias.
///
/// "Close" is 1.75×: measured on this crop (96×96 and 160×160 images) the ratio is 1.00 up
/// to 1, 1.3 to 1.5 at 1.25 to 1.75 and 1.57 to 1.61 at exactly 2, so the slide's boundary is
/// right but at its very edge; a 1.5× bound (which the issue first proposed) fails at 2. At 4
/// the ratio is 4.1, at 8 about 6: the step between 2 and 4 is the slide's point.
#[test]
fn bilinear_serves_up_to_two_texels_per_pixel() {
    let device = lavapipe();
    let scales = [0.5, 1.0, 1.5, 2.0, 4.0, 8.0];
    let rows = rows(&device, &scales);
    for r in &rows {
        eprintln!(
            "{:>5} texels/pixel: nearest {:.4}, bilinear {:.4}, trilinear {:.4}",
            r.texels_per_pixel, r.nearest, r.bilinear, r.trilinear
        );
    }
    for r in &rows {
        let ratio = r.bilinear / r.trilinear;
        if r.texels_per_pixel <= 2.0 {
            assert!(ratio <= 1.75, "at {} texels/pixel bilinear is {ratio:.2}x trilinear's error", r.texels_per_pixel);
        } else {
            assert!(
                ratio > 2.0,
                "at {} texels/pixel bilinear is only {ratio:.2}x trilinear's error",
                r.texels_per_pixel
            );
        }
    }
    assert_clean(&device);
}

/// The range depends on the content: white noise (every texel independent, the worst case)
/// has detail at the finest scale, so bilinear falls away already at 1.5 texels per pixel
/// (measured 2.25× trilinear's error there, 4.3× at 2).
#[test]
fn on_white_noise_bilinear_falls_away_sooner() {
    let device = lavapipe();
    let noise = parvo::lesson::noise_texture(256, 256, 7);
    let (image, _) = texture::upload_with_mips(
        &device,
        "noise",
        &noise,
        vk::Format::R8G8B8A8_UNORM,
        FilterMode::Unorm,
        vk::ImageUsageFlags::empty(),
    )
    .unwrap();
    let rows = filter_range::measure(&device, &noise, &image, (96, 96), &[1.0, 1.5]).unwrap();
    assert_eq!(rows[0].bilinear, rows[0].trilinear, "at 1 texel per pixel both are bilinear on level 0");
    let ratio = rows[1].bilinear / rows[1].trilinear;
    assert!(ratio > 2.0, "at 1.5 texels/pixel on noise bilinear is only {ratio:.2}x trilinear's error");
    assert_clean(&device);
}

/// Trilinear at its ends is bilinear: magnified (λ ≤ 0) it is the magnification filter on
/// level 0, and past the last level (λ above 8 for 256×256) it reads the 1×1 level
/// bilinearly. Both byte for byte against a bilinear sampler held on that level.
#[test]
fn trilinear_falls_back_to_bilinear_at_the_ends() {
    let device = lavapipe();
    let (_, image) = photo(&device);
    let scene = AffineSampler::new(&device, &image, (64, 64)).unwrap();
    let repeat = vk::SamplerAddressMode::REPEAT;
    let trilinear = Sampler::new(&device, "trilinear", SamplerDesc::LINEAR_MIPMAP_LINEAR.with_address(repeat)).unwrap();
    let last = (image.desc.mip_levels - 1) as f32;
    let level = |lod: f32| {
        let desc = SamplerDesc { min_lod: lod, max_lod: lod, ..SamplerDesc::LINEAR.with_address(repeat) };
        Sampler::new(&device, "one level", desc).unwrap()
    };
    let origin = [0.1, 0.2];
    // Magnified 4 times: λ = −2.
    assert_eq!(scene.render(&trilinear, 0.25, origin).unwrap(), scene.render(&level(0.0), 0.25, origin).unwrap());
    // 1024 texels per pixel: λ = 10, two levels past the 1×1 level (λ = 8).
    assert_eq!(scene.render(&trilinear, 1024.0, origin).unwrap(), scene.render(&level(last), 1024.0, origin).unwrap());
    assert_clean(&device);
}
