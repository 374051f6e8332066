//! Lesson 09: every combine mode and every swizzle against the same formula on the CPU.

mod common;

#[allow(dead_code)]
#[path = "../samples/09_texture_material.rs"]
mod lesson09;

use common::{assert_clean, check_screenshot, lavapipe, Thresholds};
use lesson09::{combine, Combine, CombineScene, Push, TextureSet};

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
    let img = lesson09::picture(&device, [0.9, 0.85, 0.7], [-0.5, 0.6, 0.6], 128).unwrap();
    check_screenshot("09_texture_material", &img, Thresholds { mean: 0.01, percentile: Some((0.999, 0.3)) });
    assert_clean(&device);
}
