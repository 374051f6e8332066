//! Screenshot tests: a lavapipe device with validation required, the validation check, and
//! comparison with a reference image by NVIDIA FLIP.
//!
//! References live in `tests/reference/NAME.png` and double as the README's pictures. They
//! are lavapipe's images, so screenshot tests always render on lavapipe, even on a machine
//! with a GPU. On failure the actual image and a FLIP difference image are written to
//! `target/screenshots/` (under `CARGO_TARGET_DIR` when that is set) and the message says
//! where; re-bless on purpose with `PARVO_BLESS=1 make test` and say why in the commit
//! message. A missing reference is written locally, but fails under CI (`CI=true`).
//!
//! These are test helpers: like `assert!`, they panic when the check fails (that is how a
//! Rust test fails), and only tests call them.

use std::path::PathBuf;
use std::sync::Arc;

use crate::measure::metrics::flip_map;
use crate::vulkan::device::{Device, DeviceConfig};
use crate::vulkan::instance::Validation;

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

/// The repository's root (references are found from here, not from the working directory).
fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Where failed screenshots go: `$CARGO_TARGET_DIR/screenshots`, else `target/screenshots`.
pub fn output_dir() -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR").map_or_else(|| root().join("target"), PathBuf::from).join("screenshots")
}

/// The reference image `tests/reference/{name}.png`.
pub fn reference_path(name: &str) -> PathBuf {
    root().join("tests/reference").join(format!("{name}.png"))
}

/// Compares `actual` with `tests/reference/{name}.png` using FLIP; panics with the measured
/// error and the paths of the actual and difference images when a threshold is exceeded.
pub fn check_screenshot(name: &str, actual: &image::RgbaImage, t: Thresholds) {
    let reference_path = reference_path(name);
    let out_dir = output_dir();
    let bless = std::env::var_os("PARVO_BLESS").is_some_and(|v| v == "1");
    let ci = std::env::var("CI").is_ok_and(|v| v == "true" || v == "1");
    if bless || !reference_path.exists() {
        if !bless && ci {
            panic!(
                "reference {} is missing; CI never writes references. Run the tests locally and commit it.",
                reference_path.display()
            );
        }
        if let Err(e) = crate::lesson::save_png(&reference_path, actual) {
            panic!("cannot write reference: {e}");
        }
        eprintln!("wrote reference {} (commit it, with the reason in the message)", reference_path.display());
        return;
    }
    let reference = match image::open(&reference_path) {
        Ok(img) => img.to_rgba8(),
        Err(e) => panic!("cannot read reference {}: {e}", reference_path.display()),
    };
    let actual_path = out_dir.join(format!("{name}-actual.png"));
    if reference.dimensions() != actual.dimensions() {
        crate::lesson::save_png(&actual_path, actual).ok();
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
        crate::lesson::save_png(&actual_path, actual).ok();
        let diff = error_map.apply_color_lut(&nv_flip::magma_lut());
        if let Some(rgb) = image::RgbImage::from_raw(w, h, diff.to_vec()) {
            crate::lesson::save_png(&diff_path, &image::DynamicImage::ImageRgb8(rgb).to_rgba8()).ok();
        }
        panic!(
            "screenshot {name} differs from {}: {}\n  actual: {}\n  difference: {}\n  if the change is intended, re-bless with `PARVO_BLESS=1 make test` and give the reason in the commit message",
            reference_path.display(),
            failures.join("; "),
            actual_path.display(),
            diff_path.display()
        );
    }
}
