//! Lesson 03: tiling seams, address modes, and float precision of large UV offsets.

mod common;

#[allow(dead_code)]
#[path = "../samples/03_tiling.rs"]
mod lesson03;

use common::{assert_clean, check_screenshot, lavapipe, Thresholds};
use parvo::{vk, SamplerDesc};

/// Flat-colour bricks and ramps: identical run to run on one machine; a mean FLIP of 0.01
/// leaves room for other CPUs' rounding, while a wrong address mode changes whole panels
/// (mean > 0.1). The percentile bound catches a single wrong panel corner.
const T: Thresholds = Thresholds { mean: 0.01, percentile: Some((0.999, 0.3)) };

#[test]
fn screenshots() {
    let device = lavapipe();
    check_screenshot("03_tiling_wallpaper", &lesson03::wallpaper(&device, 4, 256).unwrap(), T);
    check_screenshot("03_tiling_address_modes", &lesson03::address_modes(&device, 96).unwrap(), T);
    let scene = lesson03::PrecisionScene::new(&device, lesson03::PRECISION_SIZE).unwrap();
    check_screenshot("03_tiling_precision", &lesson03::precision_picture(&scene).unwrap(), T);
    assert_clean(&device);
}

/// Mean absolute colour jump between pixel columns x−1 and x of an image.
fn column_jump(img: &image::RgbaImage, x: u32) -> f64 {
    let total: u32 = (0..img.height())
        .map(|y| (0..3).map(|c| u32::from(img.get_pixel(x - 1, y)[c].abs_diff(img.get_pixel(x, y)[c]))).sum::<u32>())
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
        let img =
            lesson03::draw_full(&device, &lesson03::brick_tile(seamed), sampler, [0.0, 0.0], [4.0, 4.0], 256).unwrap();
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
    let tex = lesson03::marker_texture();
    // 96 pixels for u in [−1, 2]: 32 pixels per unit, one pixel per texel.
    let draw = |mode| {
        let s = SamplerDesc { border: vk::BorderColor::FLOAT_OPAQUE_BLACK, ..SamplerDesc::NEAREST.with_address(mode) };
        lesson03::draw_full(&device, &tex, s, [-1.0, -1.0], [2.0, 2.0], 96).unwrap()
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
    let scene = lesson03::PrecisionScene::new(&device, lesson03::PRECISION_SIZE).unwrap();
    let bits = device.limits().sub_texel_precision_bits;
    let rows = lesson03::precision_table(&scene, &[0, 4, 10, 13, 14, 15, 16]).unwrap();
    for r in &rows {
        let bound = lesson03::predicted_bound(r.k, bits);
        assert!(r.naive <= bound, "k={}: naive error {:.2} above the predicted {bound:.2}", r.k, r.naive);
        let fixed_bound = lesson03::predicted_bound(0, bits);
        assert!(r.fixed <= fixed_bound, "k={}: the fixed path is off by {:.2} (bound {fixed_bound:.2})", r.k, r.fixed);
        assert_eq!(r.fixed_vs_origin, 0, "k={}: the fixed path changed the picture", r.k);
    }
    let at = |k| rows.iter().find(|r| r.k == k).map(|r| r.naive).unwrap();
    assert!(at(16) >= 16.0, "at 2^16 float32 keeps 1/8 texel: expected a visible error, got {}", at(16));
    assert!(at(16) > 2.0 * at(14) && at(14) > at(10), "the error must grow: {rows:?}");
    // The exact reference is not blind: the naive error at 2^16 is far above the fixed one.
    assert!(at(16) > 8.0 * rows[0].fixed.max(1.0));
    assert_clean(&device);
}
