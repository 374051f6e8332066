//! Lesson 05: the magnification screenshot, and the two filters' defining properties.

mod common;

#[allow(dead_code)] // the lesson's `main` and CLI are not used here
#[path = "../samples/05_magnification.rs"]
mod lesson05;

use common::{assert_clean, check_screenshot, flip_mean, lavapipe, Thresholds};
use parvo::vk;

/// The lesson's image at its default size (16×16 texels on 256×256 pixels per half).
///
/// Threshold: flat colours and smooth ramps, byte-identical run to run on one machine; a mean
/// FLIP of 0.01 allows other CPUs' "few levels in a few pixels". Swapping the two halves
/// (nearest where linear should be) scores far above it, checked below.
#[test]
fn screenshot() {
    let device = lavapipe();
    let tex = lesson05::small_texture(16);
    let clamp = vk::SamplerAddressMode::CLAMP_TO_EDGE;
    let nearest = lesson05::render(&device, &tex, vk::Filter::NEAREST, clamp, 256).unwrap();
    let linear = lesson05::render(&device, &tex, vk::Filter::LINEAR, clamp, 256).unwrap();
    let img = lesson05::side_by_side(&nearest, &linear);
    let t = Thresholds { mean: 0.01, percentile: Some((0.999, 0.2)) };
    check_screenshot("05_magnification", &img, t);
    let swapped = lesson05::side_by_side(&linear, &nearest);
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
    let tex = lesson05::small_texture(16);
    let clamp = vk::SamplerAddressMode::CLAMP_TO_EDGE;
    let nearest = lesson05::render(&device, &tex, vk::Filter::NEAREST, clamp, 256).unwrap();
    let linear = lesson05::render(&device, &tex, vk::Filter::LINEAR, clamp, 256).unwrap();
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
    let colours = |img: &image::RgbaImage| img.pixels().map(|p| p.0).collect::<std::collections::HashSet<_>>().len();
    let own = colours(&tex);
    assert_eq!(colours(&nearest), own);
    assert!(colours(&linear) > 20 * own, "linear shows only {} colours", colours(&linear));
    assert_clean(&device);
}
