//! Lesson 01: screenshots, the exact 1:1 texel-to-pixel copy, and the UV transform.

mod common;

#[allow(dead_code)] // the lesson's `main` and CLI are not used here
#[path = "../samples/01_texture_quad.rs"]
mod lesson01;

use common::{assert_clean, check_screenshot, flip_mean, lavapipe, Thresholds};
use glam::{Mat3, Vec2};
use parvo::{vk, SamplerDesc};

/// Screenshots of the lesson's two quad images at a fixed size.
///
/// Threshold: the images are flat-shaded checkers; on one machine lavapipe is byte-identical
/// run to run, and across CPUs it may differ by a few levels in a few pixels. A mean FLIP of
/// 0.01 allows that; a UV or orientation mistake moves whole cells and gives a mean far above
/// it (the upside-down check below measures one). The 99.9th percentile bound catches one
/// wrong cell: a cell is about 26×26 of the 256×256 pixels, 1 % of the image, far more than the
/// 0.1 % the percentile leaves out.
#[test]
fn screenshots() {
    let device = lavapipe();
    let tex = lesson01::orientation_texture();
    let sampler = SamplerDesc::NEAREST.with_address(vk::SamplerAddressMode::REPEAT);
    let t = Thresholds { mean: 0.01, percentile: Some((0.999, 0.2)) };
    let plain =
        lesson01::render(&device, &tex, sampler, &lesson01::slide_quad(0.8), Mat3::IDENTITY, (256, 256)).unwrap();
    check_screenshot("01_texture_quad", &plain, t);
    let m = lesson01::uv_transform(2.0, 30.0, Vec2::new(0.1, 0.0));
    let transformed = lesson01::render(&device, &tex, sampler, &lesson01::slide_quad(0.8), m, (256, 256)).unwrap();
    check_screenshot("01_texture_quad_transformed", &transformed, t);
    // The threshold is not blind: the texture upside down (what the slide's OpenGL code shows
    // without a flip) is far above it.
    let flipped = image::imageops::flip_vertical(&plain);
    let m = flip_mean(&plain, &flipped);
    assert!(m > 10.0 * t.mean, "an upside-down quad scores only {m}");
    assert_clean(&device);
}

/// The slide's quad shows the texture upright in Vulkan: the white (u≈0, v≈0) cell is at the
/// top left of the quad, red grows to the right and green downwards. Exact pixel checks.
#[test]
fn quad_orientation() {
    let device = lavapipe();
    let tex = lesson01::orientation_texture();
    // The quad fills the 64×64 target exactly: pixel (x, y) shows texel (x, y).
    let img =
        lesson01::render(&device, &tex, SamplerDesc::NEAREST, &lesson01::slide_quad(1.0), Mat3::IDENTITY, (64, 64))
            .unwrap();
    assert_eq!(img.get_pixel(3, 3).0, [255, 255, 255, 255], "white cell must be top-left");
    assert_eq!(img.get_pixel(60, 60).0, tex.get_pixel(60, 60).0);
    assert!(img.get_pixel(60, 20)[0] > img.get_pixel(20, 20)[0], "red grows with u (to the right)");
    assert!(img.get_pixel(20, 60)[1] > img.get_pixel(20, 20)[1], "green grows with v (downwards)");
    assert_clean(&device);
}

/// Texel count equals pixel count: a 253×131 texture (odd, non-power-of-two, where a
/// half-texel mistake shows) on a 253×131 target is reproduced bit for bit, with NEAREST and
/// with LINEAR (pixel centres land on texel centres, so the bilinear weights are 1 and 0).
#[test]
fn one_to_one_is_bit_exact() {
    let device = lavapipe();
    let noise = lesson01::noise_texture(253, 131);
    for (name, sampler) in [("nearest", SamplerDesc::NEAREST), ("linear", SamplerDesc::LINEAR)] {
        let copy = lesson01::render_one_to_one(&device, &noise, sampler).unwrap();
        let wrong = copy.pixels().zip(noise.pixels()).filter(|(a, b)| a != b).count();
        assert_eq!(wrong, 0, "{name}: {wrong} of {} pixels differ from the texture", 253 * 131);
    }
    assert_clean(&device);
}

/// A half-texel shift of the UVs must break the exact copy under LINEAR (the test above
/// could not fail if the comparison were blind): every texel then blends with a neighbour.
#[test]
fn half_texel_shift_is_detected() {
    let device = lavapipe();
    let noise = lesson01::noise_texture(253, 131);
    let shift = Mat3::from_translation(Vec2::new(0.5 / 253.0, 0.0));
    let img =
        lesson01::render(&device, &noise, SamplerDesc::LINEAR, &lesson01::slide_quad(1.0), shift, (253, 131)).unwrap();
    let wrong = img.pixels().zip(noise.pixels()).filter(|(a, b)| a != b).count();
    assert!(wrong > 253 * 131 / 2, "only {wrong} pixels changed under a half-texel shift");
    assert_clean(&device);
}

/// The UV matrix moves a marked texel exactly where the matrix says. With
/// uv' = T(37/W, 11/H) · S(0.5) · uv, pixel x samples texel floor(0.5·x + 0.25 + 37), so
/// texel 60 shows at pixels 46 and 47; in y, texel 40 at rows 58 and 59 (H = 131, 11 rows).
#[test]
fn uv_transform_moves_marked_texel() {
    let device = lavapipe();
    let (w, h) = (253u32, 131u32);
    let (tx, ty) = (60u32, 40u32);
    let mut tex = image::RgbaImage::from_pixel(w, h, image::Rgba([0, 0, 0, 255]));
    tex.put_pixel(tx, ty, image::Rgba([255, 255, 255, 255]));
    let m = Mat3::from_translation(Vec2::new(37.0 / w as f32, 11.0 / h as f32)) * Mat3::from_scale(Vec2::splat(0.5));
    let img = lesson01::render(&device, &tex, SamplerDesc::NEAREST, &lesson01::slide_quad(1.0), m, (w, h)).unwrap();
    // Predict every pixel in f64 from the same matrix.
    let mut expected = Vec::new();
    for y in 0..h {
        for x in 0..w {
            let u = 0.5 * (f64::from(x) + 0.5) / f64::from(w) + 37.0 / f64::from(w);
            let v = 0.5 * (f64::from(y) + 0.5) / f64::from(h) + 11.0 / f64::from(h);
            if (u * f64::from(w)).floor() as u32 == tx && (v * f64::from(h)).floor() as u32 == ty {
                expected.push((x, y));
            }
        }
    }
    assert_eq!(expected, vec![(46, 58), (47, 58), (46, 59), (47, 59)]);
    let lit: Vec<(u32, u32)> = img.enumerate_pixels().filter(|(_, _, p)| p[0] == 255).map(|(x, y, _)| (x, y)).collect();
    assert_eq!(lit, expected);
    assert_clean(&device);
}
