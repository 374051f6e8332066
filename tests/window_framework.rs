//! The window framework on its own, with a small scene of this test's own (a noise texture on
//! a full-window quad, panned and zoomed by `PanZoom`, scrolling with time, `m` switching
//! between nearest and bilinear filtering). It runs `parvo::window::run` in this process on a
//! virtual X server and checks, with the window's pixels taken from the X server (`xwd`):
//!
//! * the window shows exactly what `render_headless` renders for the same parameters;
//! * a key changes the parameter, and the window then shows the headless image of the new one;
//! * a resize storm recreates the swapchain without a validation message, and the final
//!   capture has the new size; `S` saves a PNG; Escape ends the loop and `run` returns Ok.
//!
//! One window per process (winit allows one event loop per process), so one test function.

mod xvfb;

use std::sync::Arc;
use std::time::Duration;

use glam::Mat3;
use parvo::geometry::pan_zoom::PanZoom;
use parvo::lesson::noise_texture;
use parvo::measure::screenshot::{assert_clean, lavapipe, output_dir};
use parvo::scene::{render_headless, Frame, Key, Pointer, Scene, TargetDesc};
use parvo::scenes::textured_quad::QuadPass;
use parvo::vulkan::offscreen::Load;
use parvo::window::{self, WindowOptions};
use parvo::{texture, vk, DescriptorSet, Device, DeviceConfig};
use parvo::{ImageDesc, Result, Sampler, SamplerDesc, Validation};

/// The test's scene: a 64×64 noise texture over the whole window, drawn by the engine's
/// [`QuadPass`] (lesson 01's quad pipeline).
struct NoiseScene {
    quad: QuadPass,
    sets: [DescriptorSet; 2],
    bilinear: bool,
    view: PanZoom,
}

const TEXELS: u32 = 64;

impl NoiseScene {
    fn new(device: &Arc<Device>) -> Result<Self> {
        let noise = noise_texture(TEXELS, TEXELS, 7);
        let texture = texture::upload(
            device,
            ImageDesc::new_2d("noise", TEXELS, TEXELS, vk::Format::R8G8B8A8_UNORM, vk::ImageUsageFlags::empty()),
            &[noise.as_raw()],
        )?;
        let repeat = vk::SamplerAddressMode::REPEAT;
        let nearest = Sampler::new(device, "nearest", SamplerDesc::NEAREST.with_address(repeat))?;
        let linear = Sampler::new(device, "linear", SamplerDesc::LINEAR.with_address(repeat))?;
        let sets = [
            QuadPass::descriptor_set(device, &texture, &nearest)?,
            QuadPass::descriptor_set(device, &texture, &linear)?,
        ];
        let quad = QuadPass::new(device, vk::Format::R8G8B8A8_UNORM, &texture, &nearest)?;
        Ok(NoiseScene { quad, sets, bilinear: false, view: PanZoom::new(f64::from(TEXELS), [0.0, 0.0, 1.0, 1.0]) })
    }
}

impl Scene for NoiseScene {
    fn name(&self) -> &str {
        "noise"
    }
    fn status(&self) -> String {
        format!("filter: {}, zoom {:.2}", if self.bilinear { "bilinear" } else { "nearest" }, self.view.zoom)
    }
    fn controls(&self) -> &'static [(&'static str, &'static str)] {
        &[("m", "nearest / bilinear")]
    }
    fn key(&mut self, key: Key) -> Result<bool> {
        Ok(match key {
            Key::Char('m') => {
                self.bilinear = !self.bilinear;
                true
            }
            _ => false,
        })
    }
    fn pointer(&mut self, input: Pointer) -> bool {
        self.view.pointer(input)
    }
    fn animates(&self) -> bool {
        true
    }
    fn target(&self) -> TargetDesc {
        TargetDesc { format: vk::Format::R8G8B8A8_UNORM, depth: false }
    }
    fn resize(&mut self, width: u32, height: u32) -> Result<()> {
        self.view.set_view([0.0, 0.0, f64::from(width), f64::from(height)], f64::from(TEXELS));
        Ok(())
    }
    fn record(&mut self, frame: &mut Frame<'_>) -> Result<()> {
        // Scroll a quarter of the texture per second: the picture moves with time.
        let scroll = Mat3::from_translation(glam::Vec2::new((frame.time * 0.25) as f32, 0.0));
        let m = scroll * self.view.matrix();
        let set = &self.sets[usize::from(self.bilinear)];
        frame.target.record_pass(frame.cmd, Load::Clear([0.0, 0.0, 0.0, 1.0]), |cmd| {
            self.quad.draw(cmd, set, m);
            Ok(())
        })
    }
}

fn device_config() -> DeviceConfig {
    DeviceConfig { device: Some("llvmpipe".into()), validation: Some(Validation::Required), quiet: true }
}

/// Exact equality, with the first differing pixel named when not.
fn assert_same(name: &str, window: &image::RgbaImage, headless: &image::RgbaImage) {
    assert_eq!(window.dimensions(), headless.dimensions(), "{name}: sizes differ");
    // Same device, same recorded commands, and a same-size NEAREST blit between images of
    // the same encoding: the window's pixels must be the headless pixels exactly. The FLIP
    // check that lessons use is looser; here any difference is a framework bug.
    let first = window.enumerate_pixels().zip(headless.pixels()).find(|((_, _, a), b)| a != b);
    if let Some(((x, y, a), b)) = first {
        let dir = output_dir();
        let _ = std::fs::create_dir_all(&dir);
        let _ = window.save(dir.join(format!("{name}-window.png")));
        let _ = headless.save(dir.join(format!("{name}-headless.png")));
        panic!("{name}: pixel ({x}, {y}) is {a:?} in the window, {b:?} headless (images in {})", dir.display());
    }
}

#[test]
fn window_shows_the_headless_pixels_and_survives_keys_and_resizes() {
    let x = xvfb::Xvfb::start();
    // The window is opened by this process: point it at the virtual server.
    std::env::set_var("DISPLAY", &x.display);
    let (w, h) = (96u32, 64u32);
    let time = 0.75;

    // The references, headless, on a device of their own.
    let (nearest, bilinear) = {
        let device = lavapipe();
        let mut scene = NoiseScene::new(&device).expect("scene");
        let a = render_headless(&device, &mut scene, (w, h), time).expect("headless");
        scene.bilinear = true;
        let b = render_headless(&device, &mut scene, (w, h), time).expect("headless");
        assert_clean(&device);
        (a, b)
    };
    assert_ne!(nearest, bilinear, "the two filters must give different pictures, or the key test proves nothing");

    let out = std::env::temp_dir().join(format!("parvo-window-test-{}", std::process::id()));
    let options = WindowOptions {
        size: (w, h),
        frames: None,
        overlay: false,
        present_mode: None,
        time,
        paused: true,
        out: out.clone(),
        device: device_config(),
    };
    let display = x.display.clone();
    let driver = std::thread::spawn(move || {
        let x = xvfb::Xvfb::attach(&display);
        drive(&x, (w, h), &nearest, &bilinear);
    });
    let device = window::run(&options, NoiseScene::new).expect("window run");
    let driven = driver.join();
    assert_clean(&device);
    if let Err(panic) = driven {
        std::panic::resume_unwind(panic);
    }
    let saved: Vec<_> = std::fs::read_dir(&out).map(|d| d.flatten().collect()).unwrap_or_default();
    assert_eq!(saved.len(), 1, "S saves one PNG into {}", out.display());
    let _ = std::fs::remove_dir_all(&out);
}

/// Captures window `id` until it shows `expected` (or 20 s pass) and returns the last capture:
/// the X server may show a presented image a little later, and a window being mapped is
/// painted with its background first.
fn shown(x: &xvfb::Xvfb, id: u64, expected: &image::RgbaImage) -> image::RgbaImage {
    let deadline = std::time::Instant::now() + Duration::from_secs(20);
    loop {
        let capture = x.settled_capture(id, Duration::from_secs(10));
        if &capture == expected || std::time::Instant::now() > deadline {
            return capture;
        }
        std::thread::sleep(Duration::from_millis(200));
    }
}

/// The test's half that plays the user: runs on its own thread while the window runs.
fn drive(x: &xvfb::Xvfb, (w, h): (u32, u32), nearest: &image::RgbaImage, bilinear: &image::RgbaImage) {
    let id: u64 = loop {
        let found = std::process::Command::new("xdotool")
            // By process id (_NET_WM_PID): the title's "·" is not Latin-1, and xdotool
            // matches names on the Latin-1 WM_NAME.
            .args(["search", "--sync", "--pid", &std::process::id().to_string()])
            .env("DISPLAY", &x.display)
            .output()
            .expect("xdotool");
        if let Some(id) = String::from_utf8_lossy(&found.stdout).lines().next().and_then(|l| l.trim().parse().ok()) {
            break id;
        }
    };
    assert_same("framework-nearest", &shown(x, id, nearest), nearest);
    x.key(id, "m");
    assert_same("framework-bilinear", &shown(x, id, bilinear), bilinear);

    // A resize storm: the swapchain and the target follow every size; the last one stays.
    for (sw, sh) in [(200, 120), (50, 40), (300, 200), (120, 90), (160, 100)] {
        x.resize(id, sw, sh);
    }
    let wait = std::time::Instant::now();
    let mut last = x.settled_capture(id, Duration::from_secs(20));
    while last.dimensions() != (160, 100) && wait.elapsed() < Duration::from_secs(20) {
        last = x.settled_capture(id, Duration::from_secs(20));
    }
    assert_eq!(last.dimensions(), (160, 100), "the window ends at the last size");
    assert_ne!(last.get_pixel(150, 90), &image::Rgba([0, 0, 0, 255]), "the new area is drawn, not black");
    let _ = (w, h);

    x.key(id, "s");
    x.key(id, "Escape");
}
