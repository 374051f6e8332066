//! Lesson 04: the phantom, the 1D lookup, 3D slices, the X-ray, and the memory of volumes.

mod common;

#[allow(dead_code)]
#[path = "../samples/04_texture_dimensions.rs"]
mod lesson04;

use common::{assert_clean, check_screenshot, lavapipe, Thresholds};
use glam::Vec3;
use parvo::vk;

#[test]
fn phantom_densities_at_known_points() {
    let d = lesson04::phantom_density;
    assert!((d(Vec3::ZERO) - 0.2).abs() < 1e-6, "brain: 1 − 0.8");
    assert!((d(Vec3::new(0.0, 0.9, 0.0)) - 1.0).abs() < 1e-6, "skull: inside the outer ellipsoid only");
    assert!(d(Vec3::new(0.22, 0.0, 0.0)).abs() < 1e-6, "ventricle: 1 − 0.8 − 0.2");
    assert!((d(Vec3::new(0.0, 0.35, -0.15)) - 0.3).abs() < 1e-6, "the large blob: 0.2 + 0.1");
    assert_eq!(d(Vec3::new(0.0, 0.0, 0.95)), 0.0, "outside the head");
    let v = lesson04::phantom_volume(16);
    assert_eq!(v.len(), 16 * 16 * 16);
}

/// Drawn 1:1, a `sampler1D` reproduces the 256-entry table exactly (pixel centres land on
/// texel centres, as lesson 01 showed for 2D).
#[test]
fn one_dimensional_lookup_is_exact() {
    let device = lavapipe();
    let scene = lesson04::VolumeScene::new(&device, 16, 256).unwrap();
    let strip = scene.colormap_strip().unwrap();
    let table = lesson04::colormap();
    for x in 0..256 {
        assert_eq!(strip.get_pixel(x, 100).0, table[x as usize * 4..x as usize * 4 + 4], "texel {x}");
    }
    assert_clean(&device);
}

/// A slice is a 3D lookup with one coordinate fixed: in the middle of the brain the axial
/// slice shows exactly colormap[51] (density 0.2 · 255 = 51, looked up at entry 51's centre),
/// in a ventricle colormap[0]. Exact: inside each region all voxels are equal, so trilinear
/// interpolation returns the stored code, and the 1D lookup hits a texel centre.
#[test]
fn slices_sample_the_volume() {
    let device = lavapipe();
    let scene = lesson04::VolumeScene::new(&device, 64, 128).unwrap();
    let axial = scene.slice(0, 0.5).unwrap();
    let table = lesson04::colormap();
    let entry = |i: usize| [table[4 * i], table[4 * i + 1], table[4 * i + 2], 255];
    let close = |a: [u8; 4], b: [u8; 4]| a == b;
    // Pixel (64, 64) is the centre (x = 0, y = 0): brain.
    assert!(close(axial.get_pixel(64, 64).0, entry(51)), "{:?} vs {:?}", axial.get_pixel(64, 64).0, entry(51));
    // x = 0.22 → pixel 64 + 0.22·64 ≈ 78: the right ventricle.
    assert!(close(axial.get_pixel(78, 64).0, entry(0)), "{:?}", axial.get_pixel(78, 64).0);
    // Outside the head: density 0 from CLAMP_TO_BORDER and the empty corner.
    assert!(close(axial.get_pixel(2, 2).0, entry(0)));
    assert_clean(&device);
}

/// The slide's figure, from real allocations: 256³ RGBA8 is 64 MiB, R8 a quarter of it.
#[test]
fn volume_memory_matches_the_slide() {
    let device = lavapipe();
    let rgba = lesson04::volume_memory(&device, vk::Format::R8G8B8A8_UNORM).unwrap();
    let r8 = lesson04::volume_memory(&device, vk::Format::R8_UNORM).unwrap();
    assert!(rgba >= 256 * 256 * 256 * 4, "{rgba} bytes");
    assert!(r8 >= 256 * 256 * 256 && r8 * 4 <= rgba + rgba / 20, "R8 {r8} vs RGBA8 {rgba}");
    assert_clean(&device);
}

/// Smooth colormapped images: a mean FLIP of 0.01 absorbs other CPUs' rounding; a wrong
/// axis or a flipped slice moves the ellipses and scores above 0.05.
#[test]
fn screenshots() {
    let device = lavapipe();
    let scene = lesson04::VolumeScene::new(&device, 64, 128).unwrap();
    let t = Thresholds { mean: 0.01, percentile: Some((0.999, 0.3)) };
    let slices: Vec<image::RgbaImage> = (0..3).map(|a| scene.slice(a, 0.5).unwrap()).collect();
    check_screenshot("04_texture_dimensions_slices", &parvo::lesson::grid(&slices.iter().collect::<Vec<_>>(), 3), t);
    check_screenshot("04_texture_dimensions_xray", &scene.xray(30.0, 128).unwrap(), t);
    let strip = scene.colormap_strip().unwrap();
    check_screenshot("04_texture_dimensions_1d", &image::imageops::crop_imm(&strip, 0, 0, 128, 32).to_image(), t);
    assert_clean(&device);
}
