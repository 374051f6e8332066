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
