//! # A command: every lesson on a real GPU, compared with lavapipe's pictures (`make gpu-check`)
//!
//! The screenshot tests always render on lavapipe, Mesa's CPU driver, because their references
//! are lavapipe's. This command is the check for a machine that also has a GPU: it runs every
//! lesson (`samples/NN_*.rs`, `samples/task*.rs`) on the first GPU parvo can use, in the
//! loader's order, with the validation layer required (any message fails the lesson), and
//! compares each picture with its reference in `tests/reference/` by FLIP, under a looser
//! threshold than the tests' ([`GPU_MEAN_FLIP`]). A few pictures are not compared; they are
//! listed, each with its reason, in [`EXCLUDED`]. On a machine without a GPU it says so and
//! exits with status 0: there is nothing to compare, and the tests already cover lavapipe.
//!
//! ```text
//! make gpu-check      # builds the lessons, then: cargo run --release --example gpu_check
//! ```
//!
//! It prints one Markdown table row per picture on stdout (progress on stderr) and keeps the
//! GPU's pictures in `out/gpu-check/<lesson>/` (`--out DIR`) to look at. `make test` runs it
//! with the hidden `--device lavapipe`, comparing lavapipe with its own references, which must
//! pass: that tests the comparison itself on a machine with no GPU.

use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};

use clap::Parser;
use parvo::measure::metrics::flip_mean;
use parvo::vk;
use parvo::vulkan::device::DeviceSummary;
use parvo::{Device, Error, Result};

/// Command-line options.
#[derive(Parser, Debug)]
#[command(about = "Run every lesson on the first GPU and compare its pictures with lavapipe's references (FLIP)")]
struct Args {
    /// Folder for the GPU's pictures, one subfolder per lesson.
    #[arg(long, default_value = "out/gpu-check", value_name = "DIR")]
    out: PathBuf,
    /// Run on this device instead of the first GPU (a name fragment or index). Hidden: `make
    /// test` passes `lavapipe` to check the comparison against lavapipe's own references.
    #[arg(long, hide = true, value_name = "NAME|INDEX")]
    device: Option<String>,
}

/// Largest mean FLIP error (0 = identical, 1 = maximally different) of a GPU's picture against
/// lavapipe's reference.
///
/// The screenshot tests allow 0.01 to 0.02 between lavapipe on different CPUs. A GPU differs
/// more, and legitimately: Vulkan lets it compute texture coordinates with as few as 4
/// sub-texel bits and the mip level with 4 bits (the required minimums of
/// `subTexelPrecisionBits` and `mipmapPrecisionBits`; lavapipe has 8 and 4), approximate the
/// level-of-detail scale factor anywhere between max(|∂u/∂x|, …) and √2·(|∂u/∂x| + …), and
/// filter blits and interpolate attributes with its own rounding. 0.05 lets such differences
/// through and still fails what changes whole regions: a missing object, a flipped texture or
/// a wrong filter (`tests/task7_mesh_obj.rs` measures a mean above 0.05 for swapped objects).
/// It is not yet calibrated on a real GPU: record the first GPU run's numbers here.
const GPU_MEAN_FLIP: f32 = 0.05;

/// The options under which each lesson draws what its screenshot tests draw (the references'
/// sizes are smaller than the lessons' defaults, to keep the tests fast). `make test` runs
/// this program on lavapipe, which proves each entry reproduces its references.
const TEST_OPTIONS: &[(&str, &[&str])] = &[
    ("01_texture_quad", &["--size", "256"]),
    ("02_projected_uvs", &["--size", "160"]),
    ("04_texture_dimensions", &["--volume", "64", "--size", "128", "--steps", "128"]),
    ("07_trilinear_anisotropic", &["--width", "256", "--height", "192", "--timing-frames", "1"]),
    ("08_bicubic", &["--zoom", "8"]),
    ("09_texture_material", &["--size", "128"]),
    ("task6_earth", &["--width", "256", "--height", "256"]),
];

/// Pictures the lessons write that are not compared, each with the reason. The one list.
const EXCLUDED: &[(&str, &str)] = &[
    ("07_hw_aniso_x2", HW_ANISO),
    ("07_hw_aniso_x4", HW_ANISO),
    ("07_hw_aniso_x8", HW_ANISO),
    ("07_hw_aniso_x16", HW_ANISO),
    (
        "01_texture_quad_1to1",
        "no reference by design: lesson 01 compares this 1:1 copy with its input texture byte for byte itself \
         and prints whether it is bit-exact",
    ),
    (
        "task6_earth_normal_map",
        "not a rendering: the normal map Task #6 computes on the CPU from the height map, the same on every device",
    ),
];

/// Why the hardware-anisotropy pictures are excluded.
const HW_ANISO: &str = "hardware anisotropic filtering is implementation-defined (the Vulkan spec leaves the \
    sampling scheme open): lavapipe's is on/off, so its x2 to x16 pictures are byte-identical, while other \
    implementations take up to N samples for xN and their pictures differ level by level";

fn main() -> ExitCode {
    let args = Args::parse();
    match run(&args) {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::FAILURE,
        Err(e) => {
            eprintln!("gpu-check: error: {e}");
            ExitCode::FAILURE
        }
    }
}

/// The device gpu-check runs on: the first GPU parvo can use, in the loader's order.
fn first_gpu(devices: &[DeviceSummary]) -> Option<&DeviceSummary> {
    devices.iter().find(|d| d.usable && d.device_type != vk::PhysicalDeviceType::CPU)
}

/// The lessons, found as the Makefile finds them: `samples/NN_*.rs`, then `samples/task*.rs`.
fn lessons(root: &Path) -> Result<Vec<String>> {
    let dir = root.join("samples");
    let entries = std::fs::read_dir(&dir).map_err(|source| Error::Io { action: "cannot list", path: dir, source })?;
    let mut names: Vec<String> = entries
        .filter_map(|e| e.ok()?.file_name().into_string().ok())
        .filter_map(|f| f.strip_suffix(".rs").map(str::to_string))
        .filter(|n| {
            let b = n.as_bytes();
            n.starts_with("task") || (b.len() > 3 && b[0].is_ascii_digit() && b[1].is_ascii_digit() && b[2] == b'_')
        })
        .collect();
    names.sort();
    Ok(names)
}

/// What became of one picture.
enum Outcome {
    Compared(f32),
    Excluded(&'static str),
    Failed(String),
}

fn run(args: &Args) -> Result<bool> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let device = match &args.device {
        Some(d) => {
            eprintln!("gpu-check: device override `{d}`: comparing that device with lavapipe's references");
            d.clone()
        }
        None => {
            let devices = match Device::list() {
                Ok(d) => d,
                // No loader or no driver at all: there is no GPU either.
                Err(e @ (Error::NoLoader(_) | Error::NoDevice(_))) => {
                    println!("gpu-check: no Vulkan device at all ({e}); nothing to compare.");
                    return Ok(true);
                }
                Err(e) => return Err(e),
            };
            let listing: Vec<String> = devices.iter().map(|d| format!("{}: {}", d.index, d.description)).collect();
            match first_gpu(&devices) {
                Some(gpu) => {
                    eprintln!("gpu-check: devices [{}]; running on {}", listing.join(", "), gpu.index);
                    gpu.index.to_string()
                }
                None => {
                    let unusable: Vec<&str> = devices
                        .iter()
                        .filter(|d| !d.usable && d.device_type != vk::PhysicalDeviceType::CPU)
                        .map(|d| d.name.as_str())
                        .collect();
                    let note = if unusable.is_empty() {
                        String::new()
                    } else {
                        format!(" ({} offer no Vulkan 1.3 with a graphics+compute queue)", unusable.join(", "))
                    };
                    println!(
                        "gpu-check: no GPU that parvo can use{note}; devices: [{}]. Nothing to compare: the \
                         screenshot tests (`make test`) already check lavapipe.",
                        listing.join(", ")
                    );
                    return Ok(true);
                }
            }
        }
    };

    // The lessons are built next to this program (`make gpu-check` builds them first).
    let exe = std::env::current_exe().map_err(|source| Error::Io {
        action: "cannot find this program's own path",
        path: PathBuf::from("gpu_check"),
        source,
    })?;
    let bin_dir = exe.parent().unwrap_or(Path::new("."));
    let mut rows: Vec<(String, Outcome)> = Vec::new();
    let mut produced: Vec<String> = Vec::new();
    for lesson in lessons(root)? {
        let program = bin_dir.join(format!("{lesson}{}", std::env::consts::EXE_SUFFIX));
        if !program.is_file() {
            return Err(Error::invalid(
                format!("lesson {lesson}"),
                format!(
                    "{} is not built; build the lessons first: `cargo build --release --examples` \
                     (`make gpu-check` does)",
                    program.display()
                ),
            ));
        }
        let out = args.out.join(&lesson);
        if out.exists() {
            std::fs::remove_dir_all(&out).map_err(|source| Error::Io {
                action: "cannot clear the old pictures in",
                path: out.clone(),
                source,
            })?;
        }
        eprintln!("== {lesson}");
        let options = TEST_OPTIONS.iter().find(|(l, _)| *l == lesson).map_or(&[][..], |(_, o)| *o);
        let result = Command::new(&program)
            .args(options)
            .arg("--device")
            .arg(&device)
            .arg("--out")
            .arg(&out)
            // Required: a lesson without the layer would pass unchecked.
            .env("PARVO_VALIDATION", "1")
            .output()
            .map_err(|source| Error::Io { action: "cannot run", path: program.clone(), source })?;
        let stderr = String::from_utf8_lossy(&result.stderr);
        if let Some(line) = stderr.lines().find(|l| l.starts_with("parvo: using")) {
            eprintln!("   {line}");
        }
        if !result.status.success() {
            eprintln!("{stderr}");
            rows.push((
                lesson.clone(),
                Outcome::Failed(format!("the lesson failed ({}); its messages are above", result.status)),
            ));
            continue;
        }
        let mut pictures: Vec<PathBuf> = match std::fs::read_dir(&out) {
            Ok(entries) => entries
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.extension().is_some_and(|e| e == "png"))
                .collect(),
            Err(_) => Vec::new(),
        };
        pictures.sort();
        for picture in pictures {
            let name = picture.file_stem().and_then(|s| s.to_str()).unwrap_or_default().to_string();
            produced.push(name.clone());
            let outcome = compare(root, &name, &picture);
            rows.push((name, outcome));
        }
    }

    println!("| picture | mean FLIP (limit {GPU_MEAN_FLIP}) | result |");
    println!("| --- | ---: | --- |");
    let mut passed = true;
    for (name, outcome) in &rows {
        match outcome {
            Outcome::Compared(mean) if *mean <= GPU_MEAN_FLIP => println!("| {name} | {mean:.4} | ok |"),
            Outcome::Compared(mean) => {
                passed = false;
                println!("| {name} | {mean:.4} | **too different** |");
            }
            Outcome::Excluded(why) => println!("| {name} | | excluded: {why} |"),
            Outcome::Failed(why) => {
                passed = false;
                println!("| {name} | | **failed**: {why} |");
            }
        }
    }
    // An exclusion that no lesson needs any more misleads: keep the list true. (When a lesson
    // failed, its pictures are missing for that reason instead.)
    let lesson_failed = rows.iter().any(|(_, o)| matches!(o, Outcome::Failed(_)));
    for (name, _) in EXCLUDED.iter().filter(|(n, _)| !lesson_failed && !produced.iter().any(|p| p == n)) {
        passed = false;
        println!(
            "| {name} | | **stale exclusion**: no lesson writes it; remove it from EXCLUDED in samples/gpu_check.rs |"
        );
    }
    let compared = rows.iter().filter(|(_, o)| matches!(o, Outcome::Compared(_))).count();
    eprintln!(
        "gpu-check: {compared} pictures compared, {} excluded; {} (pictures in {})",
        rows.iter().filter(|(_, o)| matches!(o, Outcome::Excluded(_))).count(),
        if passed { "all within the limit" } else { "FAILED" },
        args.out.display()
    );
    Ok(passed)
}

/// Compares one picture with `tests/reference/NAME.png`, unless it is excluded.
fn compare(root: &Path, name: &str, picture: &Path) -> Outcome {
    if let Some((_, why)) = EXCLUDED.iter().find(|(n, _)| *n == name) {
        return Outcome::Excluded(why);
    }
    let reference = root.join("tests/reference").join(format!("{name}.png"));
    if !reference.is_file() {
        return Outcome::Failed(format!(
            "no reference {}: add one (the screenshot tests write it) or list the picture in EXCLUDED with the reason",
            reference.display()
        ));
    }
    let load = |p: &Path| parvo::texture::load_rgba8(p);
    match (load(&reference), load(picture)) {
        (Ok(r), Ok(a)) if r.dimensions() == a.dimensions() => Outcome::Compared(flip_mean(&r, &a)),
        (Ok(r), Ok(a)) => {
            Outcome::Failed(format!("size {:?}, the reference's is {:?}", a.dimensions(), r.dimensions()))
        }
        (Err(e), _) | (_, Err(e)) => Outcome::Failed(e.to_string()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn summary(index: usize, device_type: vk::PhysicalDeviceType, usable: bool) -> DeviceSummary {
        DeviceSummary { index, name: format!("device {index}"), device_type, usable, description: String::new() }
    }

    #[test]
    fn the_first_usable_gpu_is_chosen_and_never_a_cpu_device() {
        use vk::PhysicalDeviceType as T;
        assert_eq!(first_gpu(&[summary(0, T::CPU, true)]), None, "lavapipe alone: no GPU");
        assert_eq!(first_gpu(&[]), None);
        let devices =
            [summary(0, T::CPU, true), summary(1, T::DISCRETE_GPU, false), summary(2, T::INTEGRATED_GPU, true)];
        assert_eq!(first_gpu(&devices).map(|d| d.index), Some(2), "a GPU without Vulkan 1.3 is skipped");
        let devices = [summary(0, T::DISCRETE_GPU, true), summary(1, T::INTEGRATED_GPU, true)];
        assert_eq!(first_gpu(&devices).map(|d| d.index), Some(0), "loader order decides");
    }

    #[test]
    fn lessons_are_found_as_the_makefile_finds_them() {
        let found = lessons(Path::new(env!("CARGO_MANIFEST_DIR"))).unwrap();
        assert_eq!(found.first().map(String::as_str), Some("01_texture_quad"));
        assert!(found.iter().any(|l| l == "task6_earth") && found.iter().any(|l| l == "task7_mesh_obj"));
        assert!(!found.iter().any(|l| l.starts_with("report_") || l == "gpu_check"), "{found:?}");
    }

    #[test]
    fn every_exclusion_has_a_reason_and_none_is_listed_twice() {
        for (i, (name, why)) in EXCLUDED.iter().enumerate() {
            assert!(why.len() > 40, "{name}: say why it is excluded");
            assert!(!EXCLUDED[..i].iter().any(|(n, _)| n == name), "{name} is listed twice");
        }
    }
}
