//! Lesson 06: screenshots of the plane without mipmaps, with the four modes, with tinted
//! levels, and of the slide's 256×64 chain; and that mipmapping really removes the noise.

mod common;

#[allow(dead_code)] // the lesson's `main` and CLI are not used here
#[path = "../samples/06_mipmaps.rs"]
mod lesson06;

use common::{assert_clean, check_screenshot, flip_mean, lavapipe, Thresholds};
use parvo::scenes::plane::{ground_truth, plane_texture, PlaneCamera};
use parvo::SamplerDesc;

/// Test size: small enough for a few seconds on lavapipe, large enough to show the horizon.
const SIZE: (u32, u32) = (256, 192);

/// Threshold for the plane images: lavapipe is byte-identical run to run; the no-mipmap image
/// is high-frequency noise where other CPUs' rounding could flip single texels, and FLIP
/// weighs such isolated flips lightly, so a mean of 0.02 (percentile 99 % under 0.5). A wrong
/// mip mode changes the whole far half (checked below: far above the threshold).
const PLANE: Thresholds = Thresholds { mean: 0.02, percentile: Some((0.99, 0.5)) };

#[test]
fn screenshots_of_the_four_modes() {
    let device = lavapipe();
    let texture = lesson06::plane_texture_image(&device, "blit", false).unwrap();
    let mut images = Vec::new();
    for (name, desc) in lesson06::MODES {
        let img = lesson06::render_plane(&device, &texture, desc, SIZE).unwrap();
        check_screenshot(&format!("06_{name}"), &img, PLANE);
        images.push(img);
    }
    // The modes really differ: no mipmaps against trilinear is far above the threshold.
    let m = flip_mean(&images[0], &images[4]);
    assert!(m > 3.0 * PLANE.mean, "no mipmaps vs trilinear differ only by {m}");
    assert_clean(&device);
}

/// The lesson's field-by-field samplers are the engine's named presets (whose docs carry
/// the slide's, OpenGL's and Vulkan's names), with REPEAT addressing.
#[test]
fn lesson_modes_are_the_engine_presets() {
    let repeat = parvo::vk::SamplerAddressMode::REPEAT;
    let presets = [
        SamplerDesc::NEAREST,
        SamplerDesc::NEAREST_MIPMAP_NEAREST,
        SamplerDesc::LINEAR_MIPMAP_NEAREST,
        SamplerDesc::NEAREST_MIPMAP_LINEAR,
        SamplerDesc::LINEAR_MIPMAP_LINEAR,
    ];
    for ((name, desc), preset) in lesson06::MODES.iter().zip(presets) {
        assert_eq!(*desc, preset.with_address(repeat), "{name}");
    }
}

/// Mipmapping removes the flicker: a camera step of about one texel changes the far half of
/// the picture several times more without mipmaps than with trilinear filtering.
#[test]
fn mipmaps_remove_the_flicker() {
    let device = lavapipe();
    let texture = lesson06::plane_texture_image(&device, "blit", false).unwrap();
    let (none, none_change) = lesson06::flicker(&device, &texture, SamplerDesc::NEAREST, SIZE, 0.01).unwrap();
    let (tri, tri_change) =
        lesson06::flicker(&device, &texture, SamplerDesc::LINEAR_MIPMAP_LINEAR, SIZE, 0.01).unwrap();
    println!("far-half change per pixel: no mipmaps {none_change:.2} levels, trilinear {tri_change:.2}");
    assert!(none_change > 3.0 * tri_change, "no mipmaps {none_change} vs trilinear {tri_change}");
    check_screenshot("06_flicker", &parvo::lesson::grid(&[&none, &tri], 2), PLANE);
    assert_clean(&device);
}

/// Mipmapping removes the noise: against the supersampled ground truth, trilinear is much
/// closer than no mipmaps.
#[test]
fn mipmaps_are_closer_to_the_ground_truth() {
    let device = lavapipe();
    let texture = lesson06::plane_texture_image(&device, "blit", false).unwrap();
    let truth = ground_truth(&PlaneCamera::CLASSIC, &plane_texture(256), SIZE);
    let none = lesson06::render_plane(&device, &texture, SamplerDesc::NEAREST, SIZE).unwrap();
    let tri = lesson06::render_plane(&device, &texture, SamplerDesc::LINEAR_MIPMAP_LINEAR, SIZE).unwrap();
    let (e_none, e_tri) = (flip_mean(&truth, &none), flip_mean(&truth, &tri));
    println!("FLIP against ground truth: no mipmaps {e_none:.4}, trilinear {e_tri:.4}");
    assert!(e_tri < 0.8 * e_none, "trilinear {e_tri} not clearly better than no mipmaps {e_none}");
    assert_clean(&device);
}

/// Tinted levels: level 0 (untinted) at the bottom, then red (level 1), green (level 2) and
/// blue (level 3) bands further up, in that order; with trilinear the bands blend.
#[test]
fn tinted_levels_show_where_the_levels_switch() {
    let device = lavapipe();
    let tinted = lesson06::plane_texture_image(&device, "exact", true).unwrap();
    let img = lesson06::render_plane(&device, &tinted, SamplerDesc::LINEAR_MIPMAP_NEAREST, SIZE).unwrap();
    check_screenshot("06_tinted_levels", &img, PLANE);
    let tri = lesson06::render_plane(&device, &tinted, SamplerDesc::LINEAR_MIPMAP_LINEAR, SIZE).unwrap();
    check_screenshot("06_tinted_trilinear", &tri, PLANE);
    // Which tint dominates a row (centre column average): the first row (from the bottom)
    // where red, green and blue each dominates must come in level order.
    let dominant = |y: u32| {
        let (mut r, mut g, mut b) = (0u32, 0u32, 0u32);
        for x in SIZE.0 / 4..3 * SIZE.0 / 4 {
            let p = img.get_pixel(x, y);
            r += u32::from(p[0]);
            g += u32::from(p[1]);
            b += u32::from(p[2]);
        }
        if g > r && g > b {
            'g'
        } else if b > r && b > g {
            'b'
        } else {
            'r'
        }
    };
    let first = |c: char| (0..SIZE.1).rev().find(|&y| dominant(y) == c);
    let (g, b) = (first('g').unwrap(), first('b').unwrap());
    assert!(g > b, "green band (level 2) must lie below blue (level 3): rows {g} and {b}");
    assert_clean(&device);
}

/// The slide's chain written out level by level.
#[test]
fn screenshot_of_the_256x64_chain() {
    let device = lavapipe();
    let chain = lesson06::slide_chain(&device).unwrap();
    let strip = lesson06::chain_strip(&chain);
    // Box-filtered bars and ramps; same reasoning as lesson 01's threshold.
    check_screenshot("06_chain_256x64", &strip, Thresholds { mean: 0.01, percentile: Some((0.999, 0.2)) });
    assert_clean(&device);
}
