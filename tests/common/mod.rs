//! Shared test harness: a lavapipe device with validation required, a validation check, and
//! screenshot comparison with NVIDIA FLIP.
//!
//! Screenshot references live in `tests/reference/NAME.png` and double as the README's
//! pictures. They are lavapipe's images, so screenshot tests always render on lavapipe, even
//! on a machine with a GPU. On failure the actual image and a FLIP difference image are
//! written to `target/tmp/screenshots/` (cargo's `CARGO_TARGET_TMPDIR`, so inside
//! `CARGO_TARGET_DIR` when that is set); re-bless on purpose with `PARVO_BLESS=1 make test` and
//! say why in the commit message.

#![allow(dead_code)] // each test binary uses a different part of the harness

use std::path::PathBuf;
use std::sync::Arc;

use parvo::{Device, DeviceConfig, Validation};

/// A lavapipe device with the validation layer required (tests never run without it).
///
/// Panics with the install hint if lavapipe or the layer is missing: a test must fail, not
/// skip, when the machine cannot run it.
pub fn lavapipe() -> Arc<Device> {
    match Device::new(&DeviceConfig {
        device: Some("llvmpipe".into()),
        validation: Some(Validation::Required),
        quiet: true,
    }) {
        Ok(d) => d,
        Err(e) => panic!("tests need lavapipe and the validation layer: {e}\n  fix: run `make deps`"),
    }
}

/// Asserts that the validation layer reported no error and no warning on `device`.
pub fn assert_clean(device: &Device) {
    let (errors, warnings) = device.instance.validation_counts();
    assert_eq!(
        (errors, warnings),
        (0, 0),
        "validation reported {errors} error(s) and {warnings} warning(s); see stderr"
    );
}

/// How different a screenshot may be from its reference.
#[derive(Clone, Copy, Debug)]
pub struct Thresholds {
    /// Largest allowed mean FLIP error (0 = identical, 1 = maximally different).
    pub mean: f32,
    /// Optionally: at most this FLIP error at this percentile (e.g. `(0.99, 0.1)`), which
    /// catches a small region that is badly wrong while the mean stays low.
    pub percentile: Option<(f32, f32)>,
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The per-pixel FLIP error map of `actual` against `reference` (same size).
pub fn flip_map(reference: &image::RgbaImage, actual: &image::RgbaImage) -> nv_flip::FlipImageFloat {
    let rgb = |img: &image::RgbaImage| -> Vec<u8> { img.pixels().flat_map(|p| [p[0], p[1], p[2]]).collect() };
    let (w, h) = actual.dimensions();
    nv_flip::flip(
        nv_flip::FlipImageRgb8::with_data(w, h, &rgb(reference)),
        nv_flip::FlipImageRgb8::with_data(w, h, &rgb(actual)),
        nv_flip::DEFAULT_PIXELS_PER_DEGREE,
    )
}

/// Mean FLIP error of `actual` against `reference`.
pub fn flip_mean(reference: &image::RgbaImage, actual: &image::RgbaImage) -> f32 {
    nv_flip::FlipPool::from_image(&flip_map(reference, actual)).mean()
}

/// Compares `actual` with `tests/reference/{name}.png` using FLIP.
pub fn check_screenshot(name: &str, actual: &image::RgbaImage, t: Thresholds) {
    let reference_path = root().join("tests/reference").join(format!("{name}.png"));
    // Cargo's folder for integration-test files, inside the target folder wherever that is.
    let out_dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("screenshots");
    let bless = std::env::var_os("PARVO_BLESS").is_some_and(|v| v == "1");
    let ci = std::env::var("CI").is_ok_and(|v| v == "true" || v == "1");
    if bless || !reference_path.exists() {
        if !bless && ci {
            panic!(
                "reference {} is missing; CI never writes references. Run the tests locally and commit it.",
                reference_path.display()
            );
        }
        actual.save(&reference_path).unwrap_or_else(|e| panic!("cannot write {}: {e}", reference_path.display()));
        eprintln!("wrote reference {} (commit it, with the reason in the message)", reference_path.display());
        return;
    }
    let reference = image::open(&reference_path)
        .unwrap_or_else(|e| panic!("cannot read reference {}: {e}", reference_path.display()))
        .to_rgba8();
    std::fs::create_dir_all(&out_dir).unwrap_or_else(|e| panic!("cannot create {}: {e}", out_dir.display()));
    let actual_path = out_dir.join(format!("{name}-actual.png"));
    if reference.dimensions() != actual.dimensions() {
        actual.save(&actual_path).ok();
        panic!(
            "{name}: size {:?} differs from the reference's {:?}; actual image: {}",
            actual.dimensions(),
            reference.dimensions(),
            actual_path.display()
        );
    }
    let (w, h) = actual.dimensions();
    let error_map = flip_map(&reference, actual);
    let mut pool = nv_flip::FlipPool::from_image(&error_map);
    let mean = pool.mean();
    let mut failures = Vec::new();
    if mean > t.mean {
        failures.push(format!("mean FLIP error {mean:.5} > {}", t.mean));
    }
    if let Some((p, limit)) = t.percentile {
        let v = pool.get_percentile(p, true);
        if v > limit {
            failures.push(format!("FLIP error at percentile {p} is {v:.5} > {limit}"));
        }
    }
    if !failures.is_empty() {
        let diff_path = out_dir.join(format!("{name}-difference.png"));
        actual.save(&actual_path).ok();
        let diff = error_map.apply_color_lut(&nv_flip::magma_lut());
        image::RgbImage::from_raw(w, h, diff.to_vec()).map(|d| d.save(&diff_path).ok());
        panic!(
            "screenshot {name} differs from {}: {}\n  actual: {}\n  difference: {}\n  if the change is intended, re-bless with `PARVO_BLESS=1 make test` and give the reason in the commit message",
            reference_path.display(),
            failures.join("; "),
            actual_path.display(),
            diff_path.display()
        );
    }
}
