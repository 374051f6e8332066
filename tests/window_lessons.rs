//! Every converted lesson in a real window, run as a person would run it: the lesson's own
//! program with `--window` on a virtual X server of the test's own, keys through XTEST, and
//! the window's pixels from the X server (`xwd`), compared with the PNG the same program
//! writes headless with the same parameters and `--time`.
//!
//! * every lesson: the window (paused at a time, no overlay) matches the headless picture;
//! * 06 and Task #6: keys and `←`/`→` change the setting, and the capture after each key
//!   matches the headless picture of the new setting; a resize storm recreates the swapchain
//!   without a validation message and the last capture has the new size; closing the window
//!   exits 0;
//! * 08, 09 and 10 (labelled multi-panel pictures): a key that shows one panel alone, in a
//!   window of one cell's size, matches that cell of the headless picture;
//! * 02, 03 and 04 (labelled multi-panel pictures): a key and `→` change the setting and the
//!   picture, and the capture, captions included, matches the headless PNG of the new one;
//! * 06 and Task #6 for 1,000 frames with synchronization validation: no message, no Vulkan
//!   object or allocation made after the first frame, resident memory after frame 1,000
//!   within 5 MB of frame 100.
//!
//! The lesson programs are built by `cargo build --example` when a test first needs them (so
//! `cargo test --test window_lessons` works alone), with the test's own profile.

#![cfg(feature = "window")]

mod xvfb;

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::Mutex;
use std::time::Duration;

use parvo::measure::metrics::flip_mean;
use parvo::measure::screenshot::output_dir;
use parvo::text::label::GridLayout;
use xvfb::{validation_messages, WindowedLesson, Xvfb};

/// The window against the PNG: the same device, the same recorded commands, then a blit of
/// the same size and encoding, so on lavapipe the two are byte-identical (measured: FLIP 0).
/// 0.002 leaves room for a presentation path that rounds a colour differently in a few
/// pixels, and still fails a wrong setting: two neighbouring settings of these lessons (06's
/// nearest- and linear-mipmap-nearest, Task #6's stage b and c) differ by more than 0.05,
/// which each test checks on its own pictures.
const SAME_PICTURE: f32 = 0.002;

/// How long a lesson may take to open its window or redraw after a key: lavapipe compiles
/// each pipeline at first use, with validation on, while other tests share the two cores.
const PATIENCE: Duration = Duration::from_secs(90);

/// The lesson program `name`, built once per test run by cargo with this test's profile.
fn lesson(name: &str) -> PathBuf {
    static BUILT: Mutex<Option<HashMap<String, PathBuf>>> = Mutex::new(None);
    let mut built = BUILT.lock().unwrap_or_else(|p| p.into_inner());
    if let Some(path) = built.get_or_insert_with(HashMap::new).get(name) {
        return path.clone();
    }
    // This test runs from target/<profile>/deps; the lesson is built with the same profile.
    let exe = std::env::current_exe().expect("the test's own path");
    let release = exe.components().any(|c| c.as_os_str() == "release");
    let mut cargo = Command::new(env!("CARGO"));
    cargo.args(["build", "--quiet", "--example", name, "--message-format=json"]);
    if release {
        cargo.arg("--release");
    }
    let out = cargo.current_dir(env!("CARGO_MANIFEST_DIR")).output().expect("cargo build");
    assert!(out.status.success(), "cargo build --example {name} failed:\n{}", String::from_utf8_lossy(&out.stderr));
    let stdout = String::from_utf8_lossy(&out.stdout);
    // The compiler-artifact message of the example names its executable.
    let path = stdout
        .lines()
        .filter(|l| l.contains("\"compiler-artifact\"") && l.contains(&format!("\"name\":\"{name}\"")))
        .find_map(|l| l.split("\"executable\":\"").nth(1).and_then(|r| r.split('"').next()))
        .map(PathBuf::from)
        .unwrap_or_else(|| panic!("cargo did not report the executable of {name}"));
    built.get_or_insert_with(HashMap::new).insert(name.to_string(), path.clone());
    path
}

/// The folder of one test's files.
fn scratch_dir(test: &str) -> PathBuf {
    std::env::temp_dir().join(format!("parvo-window-{test}-{}", std::process::id()))
}

/// A fresh folder for one test's files.
fn scratch(test: &str) -> PathBuf {
    let dir = scratch_dir(test);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("scratch folder");
    dir
}

/// Runs the lesson headless with `args` into `out` (validation required) and returns nothing;
/// the PNGs are read by name afterwards.
/// Runs lesson `name` headless with `args`, writing its PNGs to `out`. `--no-overlay`: the
/// pictures without the labels drawn into them, as the window (also `--no-overlay`) shows
/// them.
fn headless(name: &str, args: &[&str], out: &Path) {
    let status = Command::new(lesson(name))
        .args(args)
        .arg("--no-overlay")
        .arg("--out")
        .arg(out)
        .env("PARVO_VALIDATION", "1")
        .stdout(std::process::Stdio::null())
        .status()
        .expect("run the lesson headless");
    assert!(status.success(), "{name} {args:?} (headless) failed");
}

fn png(dir: &Path, file: &str) -> image::RgbaImage {
    image::open(dir.join(file)).unwrap_or_else(|e| panic!("{file}: {e}")).to_rgba8()
}

/// Asserts that a capture shows `expected`, saving both for a look when it does not.
fn assert_shows(test: &str, capture: &image::RgbaImage, expected: &image::RgbaImage) {
    let save = |why: &str| {
        let dir = output_dir();
        let _ = std::fs::create_dir_all(&dir);
        let _ = capture.save(dir.join(format!("window-{test}-capture.png")));
        let _ = expected.save(dir.join(format!("window-{test}-headless.png")));
        panic!("{test}: {why} (both images in {})", dir.display());
    };
    if capture.dimensions() != expected.dimensions() {
        save(&format!("the window is {:?}, the picture {:?}", capture.dimensions(), expected.dimensions()));
    }
    let e = flip_mean(expected, capture);
    eprintln!("{test}: FLIP of the window against the headless picture: {e:.5}");
    if e > SAME_PICTURE {
        save(&format!("mean FLIP {e:.5} > {SAME_PICTURE}"));
    }
}

/// Waits (up to 20 s) until window `id` shows `expected`, then checks it with
/// [`assert_shows`]. The lesson prints its status line right after presenting, but the X
/// server may show the image a little later (lavapipe copies it over the X connection, and a
/// window being mapped is painted with its background first): a settled capture that does not
/// match yet is taken again, never accepted with a looser threshold.
fn expect_window(x: &Xvfb, id: u64, test: &str, expected: &image::RgbaImage) {
    let deadline = std::time::Instant::now() + Duration::from_secs(20);
    loop {
        let capture = x.settled_capture(id, Duration::from_secs(10));
        let shown = capture.dimensions() == expected.dimensions() && flip_mean(expected, &capture) <= SAME_PICTURE;
        if shown || std::time::Instant::now() > deadline {
            return assert_shows(test, &capture, expected);
        }
        std::thread::sleep(Duration::from_millis(200));
    }
}

/// Sends `key` and waits for the status line it causes (the lesson prints one after the first
/// frame that shows a new setting), then until the window shows `expected`.
fn press(x: &Xvfb, w: &mut WindowedLesson, key: &str, status: &str, test: &str, expected: &image::RgbaImage) {
    x.key(w.window, key);
    w.wait_for(&format!("status: {status}"), PATIENCE);
    expect_window(x, w.window, test, expected);
}

/// A resize storm, then the last size: the swapchain and target follow every size, and the
/// capture ends at the last one, drawn.
fn resize_storm(x: &Xvfb, w: &WindowedLesson, last: (u32, u32)) {
    for (sw, sh) in [(300, 200), (90, 70), (400, 260), (150, 150), (220, 120), last] {
        x.resize(w.window, sw, sh);
    }
    let deadline = std::time::Instant::now() + PATIENCE;
    let mut capture = x.settled_capture(w.window, Duration::from_secs(10));
    while capture.dimensions() != last && std::time::Instant::now() < deadline {
        capture = x.settled_capture(w.window, Duration::from_secs(10));
    }
    assert_eq!(capture.dimensions(), last, "the window ends at the last size");
    // The lesson drew the new area: the picture is not the window's empty black.
    let lit = capture.pixels().filter(|p| p[0] > 16 || p[1] > 16 || p[2] > 16).count();
    assert!(lit > capture.pixels().len() / 2, "only {lit} pixels drawn after resizing");
}

/// Ends the run by closing the window, as a window manager's close button would, and checks
/// the exit status and stderr.
fn close_and_check(x: &Xvfb, w: WindowedLesson) {
    let id = w.window;
    x.xdotool(&["windowclose", &id.to_string()]);
    let (status, _, lines) = w.wait_exit(PATIENCE);
    assert!(status.success(), "closing the window must exit 0, got {status}");
    let messages = validation_messages(&lines);
    assert!(messages.is_empty(), "validation messages: {messages:#?}");
}

/// The `--frames` report's counts and memory: (objects, allocations, RSS at 100, RSS at end).
fn frame_report(stdout: &str) -> (u64, u64, f64, f64) {
    let counts = stdout.lines().find(|l| l.contains("created during frames")).expect("a creation count line");
    let numbers: Vec<f64> = counts
        .split(':')
        .nth(1)
        .map(|r| r.split(|c: char| !c.is_ascii_digit() && c != '.').filter_map(|t| t.parse().ok()).collect())
        .unwrap_or_default();
    let memory = stdout.lines().find(|l| l.contains("resident memory")).expect("a resident memory line");
    // "… 115.9 MB after frame 100, 115.7 MB after frame 1000 (-0.3 MB)": the numbers before "MB".
    let words: Vec<&str> = memory.split_whitespace().collect();
    let mb: Vec<f64> = words.windows(2).filter(|p| p[1] == "MB").filter_map(|p| p[0].parse().ok()).collect();
    (numbers[0] as u64, numbers[1] as u64, mb[0], mb[1])
}

/// 1,000 frames with synchronization validation (always on with the layer): nothing made per
/// frame, no message, no memory growth.
fn thousand_frames(name: &str, extra: &[&str]) {
    let x = Xvfb::start();
    let mut args = vec!["--window", "--frames", "1000", "--window-size", "128x96"];
    args.extend_from_slice(extra);
    let w = WindowedLesson::start(&x, &lesson(name), &args);
    let (status, stdout, lines) = w.wait_exit(Duration::from_secs(300));
    assert!(status.success(), "{name} --frames 1000 exited with {status}");
    eprintln!("{stdout}");
    let messages = validation_messages(&lines);
    assert!(messages.is_empty(), "validation messages: {messages:#?}");
    let (objects, allocations, at_100, at_end) = frame_report(&stdout);
    assert_eq!((objects, allocations), (0, 0), "Vulkan objects and allocations made during frames 2..1000");
    assert!((at_end - at_100).abs() <= 5.0, "resident memory {at_100} MB after frame 100, {at_end} MB after 1000");
}

#[test]
fn lesson06_window_follows_keys_pictures_and_resizes() {
    let out = scratch("06");
    // Paused at 1.5 s: the camera has moved 0.375 units forward, so time is really applied.
    let common = ["--width", "256", "--height", "192", "--time", "1.5"];
    headless("06_mipmaps", &common, &out);
    let (none, nearest, linear) = (
        png(&out, "06_no_mipmaps.png"),
        png(&out, "06_nearest_mipmap_nearest.png"),
        png(&out, "06_linear_mipmap_nearest.png"),
    );
    let next = png(&out, "06_nearest_mipmap_linear.png");
    assert!(flip_mean(&nearest, &linear) > 0.05 && flip_mean(&none, &nearest) > 0.05, "neighbouring settings differ");

    let x = Xvfb::start();
    let mut args = vec!["--window", "--paused", "--no-overlay", "--out"];
    let out_arg = out.to_string_lossy().into_owned();
    args.push(&out_arg);
    args.extend_from_slice(&common);
    let mut w = WindowedLesson::start(&x, &lesson("06_mipmaps"), &args);
    w.wait_for("status: nearest-mipmap-nearest, mip chain off", PATIENCE);
    expect_window(&x, w.window, "06-start", &none);
    press(&x, &mut w, "n", "nearest-mipmap-nearest, mip chain on", "06-n", &nearest);
    press(&x, &mut w, "m", "linear-mipmap-nearest, mip chain on", "06-m", &linear);
    // The setting is now picture 3 of the list (linear-mipmap-nearest); → goes to picture 4.
    press(&x, &mut w, "Right", "nearest-mipmap-linear, mip chain on", "06-right", &next);
    resize_storm(&x, &w, (200, 150));
    close_and_check(&x, w);
}

#[test]
fn lesson06_thousand_frames_make_nothing_and_keep_memory() {
    thousand_frames("06_mipmaps", &[]);
}

#[test]
fn window_without_a_display_says_how_to_get_one() {
    let out = Command::new(lesson("06_mipmaps"))
        .args(["--window"])
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .output()
        .expect("run the lesson");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "exit status; stderr: {stderr}");
    assert!(stderr.contains("--window needs a display") && stderr.contains("xvfb-run"), "{stderr}");
}

#[test]
fn task6_window_follows_keys_pictures_and_resizes() {
    let out = scratch("task6");
    let frame2 = out.join("mikktspace");
    let size = ["--width", "128", "--height", "128"];
    headless("task6_earth", &size, &out);
    let mut with_frame = size.to_vec();
    with_frame.extend_from_slice(&["--frame", "mikktspace"]);
    headless("task6_earth", &with_frame, &frame2);
    let (a, b, c) = (
        png(&out, "task6_earth_a_lighting.png"),
        png(&out, "task6_earth_b_normal_map.png"),
        png(&out, "task6_earth_c_earth.png"),
    );
    let (b2, c2) = (png(&frame2, "task6_earth_b_normal_map.png"), png(&frame2, "task6_earth_c_earth.png"));
    assert!(flip_mean(&b, &c) > 0.05, "stage b and c differ");

    let x = Xvfb::start();
    let out_arg = out.to_string_lossy().into_owned();
    let mut args = vec!["--window", "--paused", "--no-overlay", "--out", &out_arg];
    args.extend_from_slice(&size);
    let mut w = WindowedLesson::start(&x, &lesson("task6_earth"), &args);
    w.wait_for("status: stage c: the Earth, analytic frame", PATIENCE);
    expect_window(&x, w.window, "task6-start", &c);
    press(&x, &mut w, "b", "stage b: the normal map, analytic frame", "task6-b", &b);
    press(&x, &mut w, "f", "stage b: the normal map, mikktspace frame", "task6-f", &b2);
    // → from picture 3 (stage b) wraps round to picture 1, the Earth.
    press(&x, &mut w, "Right", "stage c: the Earth, mikktspace frame", "task6-right", &c2);
    // Stage a is two panels: a window twice as wide shows the PNG's two images. The window
    // draws them as two viewports of one pass, the PNG as two images: a handful of pixels
    // differ by one level (float rounding of the shifted viewport), well inside SAME_PICTURE.
    x.resize(w.window, 256, 128);
    x.key(w.window, "f");
    w.wait_for("status: stage c: the Earth, derivatives frame", PATIENCE);
    x.key(w.window, "a");
    w.wait_for("status: stage a", PATIENCE);
    expect_window(&x, w.window, "task6-a", &a);
    resize_storm(&x, &w, (180, 140));
    close_and_check(&x, w);
}

#[test]
fn task6_thousand_frames_make_nothing_and_keep_memory() {
    thousand_frames("task6_earth", &[]);
}

/// The window of `name` started with `args` (paused, no overlay) shows `picture`, the PNG the
/// lesson writes headless with the same `args`; returns the running lesson for more checks.
fn window_matches_headless(x: &Xvfb, name: &str, args: &[&str], picture: &str, status: &str) -> WindowedLesson {
    let out = scratch(name);
    headless(name, args, &out);
    let expected = png(&out, picture);
    let mut window_args = vec!["--window", "--paused", "--no-overlay"];
    window_args.extend_from_slice(args);
    let mut w = WindowedLesson::start(x, &lesson(name), &window_args);
    w.wait_for(&format!("status: {status}"), PATIENCE);
    expect_window(x, w.window, name, &expected);
    w
}

#[test]
fn lesson01_window_matches_headless_and_zooms() {
    let x = Xvfb::start();
    let mut w =
        window_matches_headless(&x, "01_texture_quad", &["--size", "128"], "01_texture_quad.png", "01_texture_quad:");
    let out = scratch("01-linear");
    headless("01_texture_quad", &["--size", "128", "--filter", "linear"], &out);
    press(&x, &mut w, "f", "01_texture_quad: the slide's UVs, Linear", "01-f", &png(&out, "01_texture_quad.png"));
    // The wheel zooms into the texture around the pointer: the picture changes, the status says so.
    let before = x.settled_capture(w.window, Duration::from_secs(10));
    x.xdotool(&["mousemove", "--window", &w.window.to_string(), "40", "40", "click", "4"]);
    // (One notch zooms by 1.2; X servers may report a notch as one or two wheel events.)
    let zoomed = w.wait_for("filtering, zoom", PATIENCE);
    assert!(!zoomed.ends_with("zoom 1.0×"), "{zoomed}");
    assert_ne!(x.settled_capture(w.window, Duration::from_secs(10)), before, "zooming changes the picture");
    close_and_check(&x, w);
}

#[test]
fn lesson05_window_matches_headless_and_follows_keys() {
    let x = Xvfb::start();
    let args = ["--size", "64", "--texels", "16"];
    let mut w = window_matches_headless(&x, "05_magnification", &args, "05_magnification.png", "16x16 texels");
    let out = scratch("05-32");
    headless("05_magnification", &["--size", "64", "--texels", "32"], &out);
    // The right half is drawn through a viewport shifted by 68 pixels: its coordinates are
    // the same up to float rounding, well inside SAME_PICTURE.
    press(&x, &mut w, "plus", "32x32 texels", "05-plus", &png(&out, "05_magnification.png"));
    close_and_check(&x, w);
}

/// As a person runs it: `06_mipmaps --window` keeps drawing until Escape, and the plane moves
/// (two captures a second apart differ), then Escape exits 0.
#[test]
fn lesson06_moves_until_escape() {
    let x = Xvfb::start();
    let mut w = WindowedLesson::start(&x, &lesson("06_mipmaps"), &["--window", "--window-size", "160x120"]);
    w.wait_for("status: ", PATIENCE);
    let first = x.capture(w.window);
    std::thread::sleep(Duration::from_secs(1));
    let second = x.capture(w.window);
    assert_ne!(first, second, "the camera moves: captures a second apart differ");
    x.key(w.window, "Escape");
    let (status, _, lines) = w.wait_exit(PATIENCE);
    assert!(status.success(), "Escape exits 0, got {status}");
    assert!(validation_messages(&lines).is_empty());
}

#[test]
fn lesson07_window_follows_keys_and_pictures() {
    let x = Xvfb::start();
    let args = ["--width", "128", "--height", "96", "--time", "1"];
    let mut w = window_matches_headless(&x, "07_trilinear_anisotropic", &args, "07_trilinear.png", "trilinear");
    let out = scratch("07");
    headless("07_trilinear_anisotropic", &args, &out);
    assert!(flip_mean(&png(&out, "07_trilinear.png"), &png(&out, "07_shader_aniso_x4.png")) > 0.01);
    press(&x, &mut w, "plus", "hardware anisotropy x2", "07-plus", &png(&out, "07_hw_aniso_x2.png"));
    press(&x, &mut w, "h", "shader anisotropy x2", "07-h", &png(&out, "07_shader_aniso_x2.png"));
    press(&x, &mut w, "Right", "shader anisotropy x4", "07-right", &png(&out, "07_shader_aniso_x4.png"));
    close_and_check(&x, w);
}

#[test]
fn task7_window_follows_keys_and_the_camera() {
    let x = Xvfb::start();
    let size = ["--width", "300", "--height", "120"];
    let mut w = window_matches_headless(&x, "task7_mesh_obj", &size, "task7_mesh_obj.png", "cube + sphere + house");
    let out = scratch("task7-sphere");
    let sphere = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/sphere.obj");
    let sphere = sphere.to_string_lossy().into_owned();
    let mut alone = vec!["--render", &sphere];
    alone.extend_from_slice(&size);
    headless("task7_mesh_obj", &alone, &out);
    // `2` shows the sphere alone, framed as `--render` frames one file.
    press(&x, &mut w, "2", "sphere, the picture's camera", "task7-2", &png(&out, "task7_mesh_obj_sphere.png"));
    // A drag turns the camera: the picture changes; `r` brings the picture's camera back.
    let before = x.settled_capture(w.window, Duration::from_secs(10));
    x.xdotool(&["mousemove", "--window", &w.window.to_string(), "150", "60"]);
    x.xdotool(&["mousedown", "1", "mousemove_relative", "--sync", "40", "0", "mouseup", "1"]);
    w.wait_for("status: sphere, your camera", PATIENCE);
    assert_ne!(x.settled_capture(w.window, Duration::from_secs(10)), before, "a drag turns the camera");
    press(&x, &mut w, "r", "sphere, the picture's camera", "task7-r", &png(&out, "task7_mesh_obj_sphere.png"));
    resize_storm(&x, &w, (240, 160));
    close_and_check(&x, w);
}

/// Cell `index` of a labelled picture laid out as `layout`: the labelled grid of that one panel.
fn cell(picture: &image::RgbaImage, layout: &GridLayout, index: usize) -> image::RgbaImage {
    let [x, y, w, h] = layout.cell_rect(index);
    image::imageops::crop_imm(picture, x, y, w, h).to_image()
}

/// The window of a labelled multi-panel lesson shows one panel alone after `key`: resized to one
/// labelled cell of `panel` pixels, it then shows cell `index` of the headless picture (its panel
/// drawn in a viewport at another place, the same up to float rounding).
fn one_panel(x: &Xvfb, w: &mut WindowedLesson, key: &str, status: &str, test: &str, expected: &image::RgbaImage) {
    let (cw, ch) = expected.dimensions();
    x.resize(w.window, cw, ch);
    press(x, w, key, status, test, expected);
}

#[test]
fn lesson08_window_matches_headless_and_shows_one_filter() {
    let x = Xvfb::start();
    // 16 texels magnified 4×: five 64-pixel panels, a small window.
    let args = ["--zoom", "4"];
    let mut w = window_matches_headless(&x, "08_bicubic", &args, "08_bicubic.png", "all five filters");
    let picture = png(&scratch_dir("08_bicubic"), "08_bicubic.png");
    let layout = GridLayout::new(5, 5, (64, 64)).unwrap();
    assert!(flip_mean(&cell(&picture, &layout, 0), &cell(&picture, &layout, 1)) > 0.01, "nearest and bilinear differ");
    one_panel(&x, &mut w, "2", "bilinear alone", "08-2", &cell(&picture, &layout, 1));
    close_and_check(&x, w);
}

#[test]
fn lesson09_window_follows_keys_and_the_light() {
    let x = Xvfb::start();
    let args = ["--size", "48"];
    let mut w = window_matches_headless(&x, "09_texture_material", &args, "09_texture_material.png", "all eight modes");
    let out = scratch("09-red");
    headless("09_texture_material", &["--size", "48", "--material", "1,0.2,0.2"], &out);
    let red = png(&out, "09_texture_material.png");
    assert!(flip_mean(&red, &png(&scratch_dir("09_texture_material"), "09_texture_material.png")) > 0.01);
    // `c`: the next material, the "try this" red; `8`: the material alone, one cell of it.
    press(&x, &mut w, "c", "all eight modes, material 1.00,0.20,0.20", "09-c", &red);
    let layout = GridLayout::new(8, 4, (48, 48)).unwrap();
    one_panel(&x, &mut w, "8", "material only alone", "09-8", &cell(&red, &layout, 7));
    // A right-button drag moves the light: the status says where, the picture changes.
    let before = x.settled_capture(w.window, Duration::from_secs(10));
    x.xdotool(&["mousemove", "--window", &w.window.to_string(), "20", "40"]);
    x.xdotool(&["mousedown", "3", "mousemove_relative", "--sync", "40", "0", "mouseup", "3"]);
    let moved = w.wait_for("status: material only alone", PATIENCE);
    assert!(!moved.contains("light -0.50,0.60,0.60"), "{moved}");
    assert_ne!(x.settled_capture(w.window, Duration::from_secs(10)), before, "the light moved");
    close_and_check(&x, w);
}

#[test]
fn lesson10_window_toggles_the_map_the_light_and_the_view() {
    let x = Xvfb::start();
    let args = ["--size", "64"];
    let mut w = window_matches_headless(&x, "10_normal_mapping", &args, "10_normal_mapping.png", "four views");
    let dir = scratch_dir("10_normal_mapping");
    let (views, maps) = (png(&dir, "10_normal_mapping.png"), png(&dir, "10_normal_map.png"));
    let layout = GridLayout::new(4, 2, (64, 64)).unwrap();
    let cells: Vec<image::RgbaImage> = (0..4).map(|i| cell(&views, &layout, i)).collect();
    assert!(flip_mean(&cells[0], &cells[1]) > 0.01, "the map changes the lit plane");
    // Each key shows one view alone; the four keys go through the picture's four panels.
    one_panel(&x, &mut w, "m", "vertex normal, lit, light", "10-m", &cells[0]);
    press(&x, &mut w, "m", "normal map, lit, light", "10-mm", &cells[1]);
    press(&x, &mut w, "l", "normal map, light off", "10-l", &cells[2]);
    x.key(w.window, "l");
    w.wait_for("status: normal map, lit, light", PATIENCE);
    press(&x, &mut w, "g", "normal map, lit, grazing", "10-g", &cells[3]);
    // A right-button drag moves the light: the status says where, the shading changes.
    let before = x.settled_capture(w.window, Duration::from_secs(10));
    x.xdotool(&["mousemove", "--window", &w.window.to_string(), "30", "50"]);
    x.xdotool(&["mousedown", "3", "mousemove_relative", "--sync", "30", "0", "mouseup", "3"]);
    let moved = w.wait_for("status: normal map, lit, grazing", PATIENCE);
    assert!(!moved.contains("azimuth 135°, elevation 30°"), "{moved}");
    assert_ne!(x.settled_capture(w.window, Duration::from_secs(10)), before, "the light moved");
    // → goes to the second picture, the height field and the normal map.
    x.resize(w.window, maps.width(), maps.height());
    press(&x, &mut w, "Right", "height field and normal map", "10-right", &maps);
    close_and_check(&x, w);
}

#[test]
fn lesson02_window_follows_keys_and_pictures() {
    let x = Xvfb::start();
    // From behind (--yaw 180), where the seam of the wrapped projections is.
    let args = ["--size", "96", "--yaw", "180"];
    let mut w = window_matches_headless(&x, "02_projected_uvs", &args, "02_projected_uvs.png", "CPU projections");
    let out = scratch("02-keys");
    headless("02_projected_uvs", &args, &out);
    let split = png(&out, "02_projected_uvs.png");
    // The same pictures without the CPU seam split (the seam picture does not depend on it).
    let unsplit_out = scratch("02-unsplit");
    headless("02_projected_uvs", &["--size", "96", "--yaw", "180", "--no-seam-split"], &unsplit_out);
    let (unsplit, seam) = (png(&unsplit_out, "02_projected_uvs.png"), png(&unsplit_out, "02_projected_uvs_seam.png"));
    // The smeared column is one triangle wide in two of the three panels: measured FLIP 0.018
    // at 96-pixel panels, nine times SAME_PICTURE, so a window that ignored the key would fail.
    let smear = flip_mean(&split, &unsplit);
    assert!(smear > 5.0 * SAME_PICTURE, "the unsplit seam must show from behind: FLIP {smear}");
    press(&x, &mut w, "d", "CPU projections planar | cylindrical | spherical, seam split off", "02-d", &unsplit);
    // → shows the seam picture (its own split): a window of its size shows its PNG.
    x.resize(w.window, seam.width(), seam.height());
    press(&x, &mut w, "Right", "per-pixel spherical UVs", "02-right", &seam);
    close_and_check(&x, w);
}

#[test]
fn lesson03_window_follows_keys_and_pictures() {
    let x = Xvfb::start();
    let mut w = window_matches_headless(&x, "03_tiling", &[], "03_tiling_wallpaper.png", "wallpaper");
    let out = scratch("03-8");
    headless("03_tiling", &["--repeats", "8"], &out);
    let (eight, modes) = (png(&out, "03_tiling_wallpaper.png"), png(&out, "03_tiling_address_modes.png"));
    press(&x, &mut w, "plus", "wallpaper: seamless | seamed tile, 8×8 repeats", "03-plus", &eight);
    // → shows the address modes (from the wallpaper, whose repeats it resets): a window of
    // their picture's size shows their PNG.
    x.resize(w.window, modes.width(), modes.height());
    press(&x, &mut w, "Right", "address modes", "03-right", &modes);
    close_and_check(&x, w);
}

#[test]
fn lesson04_window_follows_keys_and_pictures() {
    let x = Xvfb::start();
    // A small volume and few samples: the X-ray costs size² × steps trilinear samples a frame.
    let args = ["--volume", "64", "--size", "96", "--steps", "64"];
    let mut w = window_matches_headless(&x, "04_texture_dimensions", &args, "04_texture_dimensions_xray.png", "X-ray");
    let out = scratch("04-keys");
    headless("04_texture_dimensions", &["--volume", "64", "--size", "96", "--steps", "128"], &out);
    let (xray, slices) = (png(&out, "04_texture_dimensions_xray.png"), png(&out, "04_texture_dimensions_slices.png"));
    press(&x, &mut w, "plus", "X-ray at 0°, tilted 0°, 128 samples per ray", "04-plus", &xray);
    // → shows the slices: a window of their picture's size shows their PNG; ↑ moves the cut.
    x.resize(w.window, slices.width(), slices.height());
    press(&x, &mut w, "Right", "slices axial | coronal | sagittal at 0.500", "04-right", &slices);
    let moved = scratch("04-up");
    headless("04_texture_dimensions", &["--volume", "64", "--size", "96", "--slice", "0.53125"], &moved);
    let up = png(&moved, "04_texture_dimensions_slices.png");
    assert!(flip_mean(&up, &slices) > 5.0 * SAME_PICTURE, "moving the cut changes the slices");
    press(&x, &mut w, "Up", "slices axial | coronal | sagittal at 0.531", "04-up", &up);
    close_and_check(&x, w);
}
