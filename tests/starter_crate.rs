//! The starter crate that `make new-crate` writes (`tools/new_crate.sh`, templates in
//! `starter/`), tested as a student uses it: written into a temporary folder outside the
//! repository, built against this checkout of parvo with default features off, run on
//! lavapipe with validation required, and its picture checked texel by texel.
//!
//! The build shares this test's target folder, so only parvo without default features and the
//! starter itself compile (dependencies with the same versions and features are reused); the
//! README gives the time of a clean build.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn cargo() -> Command {
    Command::new(std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into()))
}

fn run(cmd: &mut Command) -> Output {
    cmd.output().unwrap_or_else(|e| panic!("cannot run {cmd:?}: {e}"))
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

/// The folder that holds cargo's `tmp/`: this build's target folder, `CARGO_TARGET_DIR`
/// included.
fn target_dir() -> PathBuf {
    let tmp = Path::new(env!("CARGO_TARGET_TMPDIR"));
    tmp.parent().unwrap_or(tmp).to_path_buf()
}

#[test]
fn starter_crate_builds_renders_its_quad_and_names_missing_files() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let tmp = std::env::temp_dir().join(format!("parvo-starter-{}", std::process::id()));
    assert!(!tmp.starts_with(root), "the starter must be tested outside the repository, not in {}", tmp.display());
    let _ = std::fs::remove_dir_all(&tmp);
    let krate = tmp.join("my_task6");

    // 1. The documented step writes the crate, and refuses to write over it.
    let made = run(Command::new(root.join("tools/new_crate.sh")).arg(&krate));
    assert!(made.status.success(), "new_crate.sh failed:\n{}", text(&made.stderr));
    for file in ["Cargo.toml", "Cargo.lock", ".cargo/config.toml", "build.rs", "src/main.rs", "assets/texture.png"] {
        assert!(krate.join(file).is_file(), "new_crate.sh wrote no {file}");
    }
    let manifest = std::fs::read_to_string(krate.join("Cargo.toml")).unwrap();
    assert!(manifest.contains("default-features = false"), "the starter must not build FLIP, plotters and clap");
    let again = run(Command::new(root.join("tools/new_crate.sh")).arg(&krate));
    assert!(!again.status.success() && text(&again.stderr).contains("already exists and is not empty"));

    // 2. It builds without a warning (its own build.rs compiles its shaders).
    let built = run(cargo()
        .args(["build", "--release", "--offline"])
        .current_dir(&krate)
        .env("CARGO_TARGET_DIR", target_dir()));
    let log = text(&built.stderr);
    assert!(built.status.success(), "the starter crate does not build:\n{log}");
    assert!(!log.contains("warning"), "the starter crate builds with warnings:\n{log}");

    // 3. It renders: the middle of the picture is the texture exactly, the rest the black
    //    clear colour.
    let png = tmp.join("quad.png");
    let program = || {
        let mut cmd = cargo();
        cmd.args(["run", "--release", "--offline", "--quiet", "--"])
            .current_dir(&krate)
            .env("CARGO_TARGET_DIR", target_dir())
            .env("PARVO_DEVICE", "lavapipe")
            .env("PARVO_VALIDATION", "1");
        cmd
    };
    let rendered = run(program().arg(&png));
    assert!(rendered.status.success(), "the starter crate failed:\n{}", text(&rendered.stderr));
    let picture = image::open(&png).unwrap_or_else(|e| panic!("cannot read {}: {e}", png.display())).to_rgba8();
    let texture = image::open(krate.join("assets/texture.png")).unwrap().to_rgba8();
    let (w, h) = texture.dimensions();
    assert_eq!(picture.dimensions(), (2 * w, 2 * h));
    let (x0, y0) = (w / 2, h / 2);
    let mut wrong = Vec::new();
    for (x, y, p) in picture.enumerate_pixels() {
        let inside = (x0..x0 + w).contains(&x) && (y0..y0 + h).contains(&y);
        let expected = if inside { *texture.get_pixel(x - x0, y - y0) } else { image::Rgba([0, 0, 0, 255]) };
        if *p != expected {
            wrong.push((x, y, p.0, expected.0));
        }
    }
    assert!(
        wrong.is_empty(),
        "{} pixels differ from the texture drawn 1:1, first {:?}; picture: {}",
        wrong.len(),
        &wrong[..wrong.len().min(4)],
        png.display()
    );
    assert_eq!(picture.get_pixel(w, h), texture.get_pixel(w / 2, h / 2), "the quad's centre texel is the texture's");

    // 4. A missing texture is an error that names the file, and no picture is written.
    std::fs::rename(krate.join("assets/texture.png"), krate.join("assets/moved.png")).unwrap();
    let missing = tmp.join("missing.png");
    let failed = run(program().arg(&missing));
    let message = text(&failed.stderr);
    assert_eq!(failed.status.code(), Some(1), "{message}");
    assert!(message.contains("error: ") && message.contains("assets/texture.png"), "{message}");
    assert!(!missing.exists(), "a failed run wrote {}", missing.display());

    // 5. A wrong argument gets the usage line.
    let usage = run(program().arg("--size"));
    assert_eq!(usage.status.code(), Some(1));
    assert!(text(&usage.stderr).contains("usage: cargo run --release -- [FILE.png]"), "{}", text(&usage.stderr));

    std::fs::remove_dir_all(&tmp).unwrap();
}
