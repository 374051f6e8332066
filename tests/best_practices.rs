//! Best-practices validation as a portability check: every lesson runs once more with the
//! layer's best-practices checks and its NVIDIA and AMD checks on, and must report nothing
//! that `validation-allow.txt` does not allow. These checks stand in for real GPUs while the
//! tests run on lavapipe.
//!
//! The lessons run as the built example binaries (`cargo test` builds them), because layer
//! 1.3.239 takes the vendor checks only from the environment of a starting program
//! (`VK_LAYER_ENABLES`). The tests below them prove that the count is not blind: a message
//! the list does not allow is counted and fails, an allowed one is printed and is not.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Instant, SystemTime};

use parvo::vulkan::instance::VENDOR_CHECKS;
use parvo::{texture, vk, Device, DeviceConfig, Error, OffscreenTarget, Validation};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The lessons, named as the Makefile names them: `samples/NN_*.rs`, then `samples/task*.rs`.
fn lessons() -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(root().join("samples"))
        .expect("samples/ is readable")
        .filter_map(|e| e.ok()?.file_name().into_string().ok())
        .filter_map(|f| f.strip_suffix(".rs").map(str::to_string))
        .filter(|n| n.starts_with("task") || (n.len() > 3 && n.as_bytes()[..2].iter().all(u8::is_ascii_digit)))
        .collect();
    names.sort_by_key(|n| (n.starts_with("task"), n.clone()));
    names
}

/// Where Cargo put the example binaries: next to this test's `deps/` folder, so a
/// `CARGO_TARGET_DIR` elsewhere is followed.
fn examples_dir() -> PathBuf {
    let exe = std::env::current_exe().expect("the test knows its own path");
    exe.parent().and_then(Path::parent).expect("the test binary lies in <target>/<profile>/deps").join("examples")
}

/// The newest modification time of the files under `dir` (recursively).
fn newest(dir: &Path) -> SystemTime {
    let mut t = SystemTime::UNIX_EPOCH;
    for entry in std::fs::read_dir(dir).into_iter().flatten().flatten() {
        let path = entry.path();
        let m = if path.is_dir() { newest(&path) } else { entry.metadata().and_then(|m| m.modified()).unwrap_or(t) };
        t = t.max(m);
    }
    t
}

/// What one lesson run printed: its validation lines, split into allowed and counted.
struct Run {
    lesson: String,
    ok: bool,
    allowed: Vec<String>,
    counted: Vec<String>,
    seconds: f64,
    stderr_tail: String,
}

fn run_lesson(bin: &Path, lesson: &str, out: &Path) -> Run {
    let start = Instant::now();
    let output = Command::new(bin)
        .args(["--device", "lavapipe", "--out"])
        .arg(out)
        .env("PARVO_BEST_PRACTICES", "1")
        .env("VK_LAYER_ENABLES", VENDOR_CHECKS)
        .output()
        .unwrap_or_else(|e| panic!("cannot run {}: {e}", bin.display()));
    let seconds = start.elapsed().as_secs_f64();
    let stderr = String::from_utf8_lossy(&output.stderr);
    let lines: Vec<String> = stderr.lines().filter(|l| l.starts_with("[vulkan validation")).map(String::from).collect();
    let (allowed, counted) = lines.into_iter().partition(|l| l.starts_with("[vulkan validation warning, allowed by "));
    let tail: Vec<&str> = stderr.lines().rev().take(5).collect();
    Run {
        lesson: lesson.to_string(),
        ok: output.status.success(),
        allowed,
        counted,
        seconds,
        stderr_tail: tail.into_iter().rev().collect::<Vec<_>>().join("\n"),
    }
}

#[test]
fn every_lesson_passes_best_practices_with_the_nvidia_and_amd_checks() {
    let dir = examples_dir();
    let names = lessons();
    assert!(names.len() >= 11, "expected lessons 01..09 and the two tasks in samples/, found {names:?}");
    // What every lesson program is built from: the engine and the shaders. The allow list is
    // read at run time. Each program also depends on its own file, and only on that one of
    // samples/: cargo leaves a lesson's program alone when another lesson's file changes.
    let shared = [root().join("engine"), root().join("shaders-glsl")]
        .iter()
        .map(|d| newest(d))
        .max()
        .unwrap_or(SystemTime::UNIX_EPOCH);
    for name in &names {
        let own = std::fs::metadata(root().join("samples").join(format!("{name}.rs"))).and_then(|m| m.modified());
        let sources = own.map_or(shared, |t| t.max(shared));
        let bin = dir.join(name);
        let built = std::fs::metadata(&bin).and_then(|m| m.modified()).unwrap_or_else(|_| {
            panic!(
                "lesson binary {} is missing.\n  fix: cargo build --release --examples (`make test` does it first)",
                bin.display()
            )
        });
        assert!(
            built >= sources,
            "lesson binary {} is older than the sources.\n  fix: cargo build --release --examples (`make test` does it first)",
            bin.display()
        );
    }

    let out = std::env::temp_dir().join(format!("parvo-best-practices-{}", std::process::id()));
    let runs: Vec<Run> = names.iter().map(|n| run_lesson(&dir.join(n), n, &out)).collect();
    let _ = std::fs::remove_dir_all(&out);

    println!("{:<26} {:>8} {:>8} {:>12} {:>8}", "lesson", "messages", "allowed", "not allowed", "seconds");
    for r in &runs {
        let total = r.allowed.len() + r.counted.len();
        println!("{:<26} {total:>8} {:>8} {:>12} {:>8.2}", r.lesson, r.allowed.len(), r.counted.len(), r.seconds);
    }
    println!("total {:.1} s", runs.iter().map(|r| r.seconds).sum::<f64>());

    // The vendor checks really reached the layer: their messages carry the vendor's name
    // (the allowed ones are enough to tell).
    let all: Vec<&String> = runs.iter().flat_map(|r| r.allowed.iter().chain(&r.counted)).collect();
    for vendor in ["[NVIDIA]", "[AMD]"] {
        assert!(
            all.iter().any(|l| l.contains(vendor)),
            "no {vendor} message in any lesson: are the vendor checks on? VK_LAYER_ENABLES={VENDOR_CHECKS}"
        );
    }

    let failures: Vec<String> = runs
        .iter()
        .filter(|r| !r.ok || !r.counted.is_empty())
        .map(|r| {
            let shown: Vec<&str> = r.counted.iter().take(5).map(String::as_str).collect();
            format!(
                "{}: exit {}, {} message(s) not in validation-allow.txt:\n{}\n(last lines of stderr:\n{})",
                r.lesson,
                if r.ok { "0" } else { "non-zero" },
                r.counted.len(),
                shown.join("\n"),
                r.stderr_tail
            )
        })
        .collect();
    assert!(
        failures.is_empty(),
        "best-practices validation failed:\n{}\n  fix: correct the code; only a message that does not apply goes into \
         validation-allow.txt, with its reason",
        failures.join("\n\n")
    );
}

/// A lavapipe device with best practices on (the vendor checks need the environment; the
/// checks used below are not vendor-specific).
fn best_practices_device() -> std::sync::Arc<Device> {
    Device::new(&DeviceConfig {
        device: Some("llvmpipe".into()),
        validation: Some(Validation::BestPractices),
        quiet: true,
    })
    .unwrap_or_else(|e| panic!("tests need lavapipe and the validation layer: {e}\n  fix: run `make deps`"))
}

/// A barrier that waits for ALL_COMMANDS is valid but over-broad; best practices reports it,
/// the allow list does not allow it, so it counts and fails the check.
#[test]
fn a_message_the_allow_list_does_not_allow_counts() {
    let device = best_practices_device();
    assert!(device.instance.best_practices_on());
    let target = OffscreenTarget::new(&device, "broad barrier", 8, 8, vk::Format::R8G8B8A8_UNORM, false).unwrap();
    assert_eq!(device.instance.validation_counts(), (0, 0), "clean before the mistake");
    device
        .submit_once("all-commands barrier", |cmd| {
            target.color.barrier(
                cmd,
                target.color.full_range(),
                (vk::ImageLayout::UNDEFINED, vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL),
                (vk::PipelineStageFlags2::ALL_COMMANDS, vk::AccessFlags2::NONE),
                (vk::PipelineStageFlags2::COLOR_ATTACHMENT_OUTPUT, vk::AccessFlags2::COLOR_ATTACHMENT_WRITE),
            );
            Ok(())
        })
        .unwrap();
    let (errors, warnings) = device.instance.validation_counts();
    assert!(errors == 0 && warnings >= 1, "best practices did not count the ALL_COMMANDS barrier: {errors} {warnings}");
    assert!(matches!(device.instance.check_validation(), Err(Error::Validation { .. })));
}

/// The layer-1.3.239 mistake the list allows (SHADER_SAMPLED_READ into
/// SHADER_READ_ONLY_OPTIMAL) is printed and not counted; the same barrier with one more,
/// really unexpected flag is counted, because the entry is narrowed to that exact mask.
#[test]
fn an_allowed_message_does_not_count_but_a_wider_mask_does() {
    let device = best_practices_device();
    let before = device.instance.allowed_count();
    // The upload ends with a barrier to SHADER_READ_ONLY_OPTIMAL for SHADER_SAMPLED_READ.
    let image = texture::upload_rgba8(
        &device,
        "allowed barrier",
        &image::RgbaImage::from_pixel(4, 4, image::Rgba([1, 2, 3, 255])),
        vk::Format::R8G8B8A8_UNORM,
    )
    .unwrap();
    assert!(device.instance.allowed_count() > before, "the upload's barrier was not reported as allowed");
    assert_eq!(device.instance.validation_counts(), (0, 0), "an allowed message was counted");

    let shaders = vk::PipelineStageFlags2::FRAGMENT_SHADER;
    device
        .submit_once("wider mask", |cmd| {
            image.barrier(
                cmd,
                image.full_range(),
                (vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL, vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL),
                (shaders, vk::AccessFlags2::NONE),
                (shaders, vk::AccessFlags2::SHADER_SAMPLED_READ | vk::AccessFlags2::MEMORY_READ),
            );
            Ok(())
        })
        .unwrap();
    let (errors, warnings) = device.instance.validation_counts();
    assert!(errors == 0 && warnings >= 1, "MEMORY_READ for SHADER_READ_ONLY_OPTIMAL was allowed: {errors} {warnings}");
}
