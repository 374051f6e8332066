//! Lesson 07: screenshots of trilinear, hardware and shader anisotropy, and what each buys
//! against the supersampled ground truth.

mod common;

#[allow(dead_code)] // the lesson's `main` and CLI are not used here
#[path = "../samples/07_trilinear_anisotropic.rs"]
mod lesson07;

use common::{assert_clean, check_screenshot, flip_mean, lavapipe, Thresholds};
use parvo::scenes::plane::{ground_truth, plane_texture, PlaneCamera};

const SIZE: (u32, u32) = (256, 192);

/// Every image of the lesson. Threshold: smooth filtered images, byte-identical run to run on
/// lavapipe; mean FLIP 0.01 leaves room for other CPUs' rounding (as in lesson 01). The
/// difference between trilinear and anisotropy ×16 is several times larger (checked below),
/// so a sampler that silently ignored the anisotropy field would fail.
#[test]
fn screenshots() {
    let device = lavapipe();
    let rendered = lesson07::render_all(&device, SIZE, &lesson07::LEVELS, 1, 0.0).unwrap();
    let t = Thresholds { mean: 0.01, percentile: Some((0.99, 0.3)) };
    for r in &rendered {
        check_screenshot(&format!("07_{}", r.name), &r.image, t);
    }
    let tri = &rendered[0].image;
    let by_name = |n: &str| &rendered.iter().find(|r| r.name == n).unwrap().image;
    for name in ["hw_aniso_x16", "shader_aniso_x16"] {
        let m = flip_mean(tri, by_name(name));
        assert!(m > 2.0 * t.mean, "{name} differs from trilinear only by {m}");
    }
    assert_clean(&device);
}

/// Anisotropy is closer to the ground truth than trilinear, and the shader's N-sample scheme
/// improves from ×2 to ×16 (the levels differ, unlike lavapipe's on/off hardware path).
#[test]
fn anisotropy_is_closer_to_the_ground_truth() {
    let device = lavapipe();
    let rendered = lesson07::render_all(&device, SIZE, &[2, 16], 1, 0.0).unwrap();
    let truth = ground_truth(&PlaneCamera::CLASSIC, &plane_texture(256), SIZE);
    let err = |n: &str| flip_mean(&truth, &rendered.iter().find(|r| r.name == n).unwrap().image);
    let (tri, hw, s2, s16) = (err("trilinear"), err("hw_aniso_x16"), err("shader_aniso_x2"), err("shader_aniso_x16"));
    println!(
        "FLIP against ground truth: trilinear {tri:.4}, hardware x16 {hw:.4}, shader x2 {s2:.4}, shader x16 {s16:.4}"
    );
    assert!(hw < tri && s16 < tri, "anisotropy must beat trilinear");
    assert!(s16 < s2, "shader x16 ({s16}) must beat shader x2 ({s2})");
    assert_clean(&device);
}
