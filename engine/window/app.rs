//! The frame loop: winit's event loop, input to the scene, and one frame per redraw.
//!
//! Ownership: [`Live`] holds everything that belongs to the open window, in drop order (frame
//! slots, overlay, offscreen target, swapchain, surface, window); its `Drop` first waits until
//! the device is idle, because frames in flight and pending presents still use them.

use std::ffi::CStr;
use std::sync::Arc;
use std::time::Instant;

use ash::vk;
use winit::application::ApplicationHandler;
use winit::dpi::PhysicalSize;
use winit::event::{ElementState, MouseButton, MouseScrollDelta, WindowEvent};
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop};
use winit::keyboard::{KeyCode, PhysicalKey};
use winit::raw_window_handle::{HasDisplayHandle, HasWindowHandle, RawWindowHandle};
use winit::window::{Window, WindowId};

use crate::error::{Error, Result, VkContext};
use crate::scene::{controls_text, render_headless, Button, Frame, Key, Pointer, Scene, FRAME_TIME};
use crate::vulkan::device::{CreationCounts, Device};
use crate::vulkan::image::image_barrier;
use crate::vulkan::offscreen::OffscreenTarget;
use crate::window::frames::{Frames, FRAMES_IN_FLIGHT};
use crate::window::overlay::Overlay;
use crate::window::surface::Surface;
use crate::window::swapchain::{Acquired, PresentChoice, PresentMode, Swapchain};
use crate::window::WindowOptions;

pub(super) fn run<S: Scene>(
    options: &WindowOptions,
    make_scene: impl FnOnce(&Arc<Device>) -> Result<S>,
) -> Result<Arc<Device>> {
    // winit would also fail without DISPLAY, with a less helpful message.
    if std::env::var_os("DISPLAY").is_none_or(|d| d.is_empty()) {
        return Err(Error::NoDisplay("the DISPLAY environment variable is not set".into()));
    }
    let mut builder = EventLoop::builder();
    // The tests run a window from a test thread; X11 allows an event loop on any thread.
    #[cfg(all(unix, not(target_os = "macos")))]
    winit::platform::x11::EventLoopBuilderExtX11::with_any_thread(&mut builder, true);
    let event_loop =
        builder.build().map_err(|e| Error::NoDisplay(format!("the X server on DISPLAY cannot be reached ({e})")))?;
    let display =
        event_loop.display_handle().map_err(|e| Error::NoDisplay(format!("winit gave no display handle ({e})")))?;
    // The instance extensions this window system needs: VK_KHR_surface and, for X11,
    // VK_KHR_xlib_surface.
    let names =
        ash_window::enumerate_required_extensions(display.as_raw()).vk("ash_window::enumerate_required_extensions")?;
    // SAFETY: ash-window returns pointers to 'static NUL-terminated extension names.
    let names: Vec<&'static CStr> = names.iter().map(|&p| unsafe { CStr::from_ptr(p) }).collect();
    let device = Device::with_presentation(&options.device, &names)?;
    let scene = make_scene(&device)?;
    let mut app = App::new(device.clone(), scene, options.clone());
    event_loop.run_app(&mut app).map_err(|e| Error::invalid("window event loop", e.to_string()))?;
    app.finish()?;
    Ok(device)
}

/// Everything that belongs to the open window (see the module docs for the drop order).
struct Live {
    frames: Frames,
    overlay: Option<Overlay>,
    // None while the window is minimised (no swapchain, nothing to draw into).
    target: Option<OffscreenTarget>,
    swapchain: Option<Swapchain>,
    surface: Surface,
    window: Window,
    device: Arc<Device>,
}

impl Drop for Live {
    fn drop(&mut self) {
        // Frames in flight and pending presents use the fields below: let them finish.
        let _ = self.device.wait_idle();
    }
}

/// Animation time: from the frame number with `--frames`, else from the clock; `Space`
/// freezes it.
struct AnimationClock {
    base: f64,
    running_since: Option<Instant>,
    from_frames: bool,
    frames_advanced: u64,
}

impl AnimationClock {
    fn new(start: f64, paused: bool, from_frames: bool) -> Self {
        AnimationClock { base: start, running_since: (!paused).then(Instant::now), from_frames, frames_advanced: 0 }
    }

    fn running(&self) -> bool {
        self.running_since.is_some()
    }

    fn time(&self) -> f64 {
        if self.from_frames {
            self.base + self.frames_advanced as f64 * FRAME_TIME
        } else {
            self.base + self.running_since.map_or(0.0, |t| t.elapsed().as_secs_f64())
        }
    }

    fn toggle(&mut self) {
        let now = self.time();
        (self.base, self.frames_advanced) = (now, 0);
        self.running_since = if self.running() { None } else { Some(Instant::now()) };
    }

    /// A frame was drawn: with `--frames`, time moves on by one frame.
    fn advance(&mut self) {
        if self.running() {
            self.frames_advanced += 1;
        }
    }
}

/// What `--frames N` reports.
#[derive(Default)]
struct FrameStats {
    cpu_ms: Vec<f64>,
    gpu_ms: Vec<f64>,
    gpu_seen: u64,
    // After frame 1: the start of the measured stretch and the creation counts then.
    after_first: Option<(Instant, CreationCounts)>,
    last_present: Option<Instant>,
    rss_at_100: Option<f64>,
    present_mode: Option<vk::PresentModeKHR>,
    size: (u32, u32),
}

struct App<S: Scene> {
    device: Arc<Device>,
    scene: S,
    options: WindowOptions,
    live: Option<Live>,
    error: Option<Error>,
    clock: AnimationClock,
    frame: u64,
    slot: usize,
    resized: bool,
    redraw: bool,
    status_shown: String,
    picture: usize,
    cursor: Option<(f32, f32)>,
    held: Vec<Button>,
    closed: bool,
    stats: FrameStats,
}

impl<S: Scene> App<S> {
    fn new(device: Arc<Device>, scene: S, options: WindowOptions) -> Self {
        let clock = AnimationClock::new(options.time, options.paused, options.frames.is_some());
        App {
            device,
            scene,
            options,
            live: None,
            error: None,
            clock,
            frame: 0,
            slot: 0,
            resized: true,
            redraw: true,
            status_shown: String::new(),
            picture: 0,
            cursor: None,
            held: Vec::new(),
            closed: false,
            stats: FrameStats::default(),
        }
    }

    fn fail(&mut self, event_loop: &ActiveEventLoop, e: Error) {
        if self.error.is_none() {
            self.error = Some(e);
        }
        event_loop.exit();
    }

    /// The window was closed (or destroyed): end the loop; the exit status is 0.
    fn close(&mut self, event_loop: &ActiveEventLoop) {
        if !self.closed {
            eprintln!("window: closed");
            self.closed = true;
        }
        event_loop.exit();
    }

    fn present_choice(&self) -> PresentChoice {
        match (self.options.present_mode, self.options.frames) {
            (Some(mode), _) => PresentChoice::Exactly(mode),
            (None, Some(_)) => PresentChoice::Unthrottled,
            (None, None) => PresentChoice::Exactly(PresentMode::Fifo),
        }
    }

    /// Opens the window, its surface, frame slots and overlay; the swapchain and target follow
    /// on the first frame.
    fn open(&mut self, event_loop: &ActiveEventLoop) -> Result<Live> {
        let (w, h) = self.options.size;
        let attributes = Window::default_attributes()
            .with_title(format!("parvo · {}", self.scene.name()))
            .with_inner_size(PhysicalSize::new(w, h));
        let window = event_loop
            .create_window(attributes)
            .map_err(|e| Error::NoDisplay(format!("the window could not be created ({e})")))?;
        let surface = Surface::new(&self.device, &window)?;
        let frames = Frames::new(&self.device)?;
        let overlay =
            if self.options.overlay { Some(Overlay::new(&self.device, self.scene.target().format)?) } else { None };
        let id = match window.window_handle().map(|h| h.as_raw()) {
            Ok(RawWindowHandle::Xlib(h)) => format!("X11 window 0x{:x}", h.window),
            Ok(RawWindowHandle::Xcb(h)) => format!("X11 window 0x{:x}", h.window.get()),
            _ => "window".into(),
        };
        eprintln!("window: {id}, {w}x{h}, {}", self.scene.name());
        eprintln!("{}", controls_text(self.scene.controls(), self.scene.pictures()));
        Ok(Live { frames, overlay, target: None, swapchain: None, surface, window, device: self.device.clone() })
    }

    /// (Re)creates the swapchain after a resize or an out-of-date result, and the offscreen
    /// target when the size changed. Returns false while the window is minimised.
    fn ensure_swapchain(&mut self) -> Result<bool> {
        let present = self.present_choice();
        let desc = self.scene.target();
        let Some(live) = self.live.as_mut() else { return Ok(false) };
        if !self.resized && live.swapchain.is_some() {
            return Ok(true);
        }
        let size = live.window.inner_size();
        let size = (size.width, size.height);
        let swapchain = match live.swapchain.take() {
            Some(old) => old.recreate(&live.surface, size, desc.format, present)?,
            None => {
                // The previous target may still be read by a frame in flight.
                self.device.wait_idle()?;
                Swapchain::new(&self.device, &live.surface, size, desc.format, present)?
            }
        };
        self.resized = false;
        let Some(swapchain) = swapchain else {
            live.target = None;
            return Ok(false);
        };
        let (w, h) = (swapchain.extent.width, swapchain.extent.height);
        if live.target.as_ref().map(|t| t.size()) != Some((w, h)) {
            // The blit reads the target: the format must allow it (checked before creating).
            if !self
                .device
                .format_properties(desc.format)
                .optimal_tiling_features
                .contains(vk::FormatFeatureFlags::BLIT_SRC)
            {
                return Err(Error::Unsupported {
                    what: format!("blits from {:?}", desc.format),
                    device: self.device.name(),
                    fix: "choose another device with --device".into(),
                });
            }
            live.target = None;
            live.target = Some(OffscreenTarget::new(&self.device, "window target", w, h, desc.format, desc.depth)?);
            self.scene.resize(w, h)?;
        }
        self.stats.present_mode = Some(swapchain.present_mode);
        self.stats.size = (w, h);
        live.swapchain = Some(swapchain);
        Ok(true)
    }

    /// The overlay's lines: the scene's status, then the picture and the window's keys.
    fn overlay_lines(&self) -> Vec<String> {
        let pictures = self.scene.pictures();
        let mut second = String::new();
        if !self.clock.running() {
            second.push_str("paused · ");
        }
        if !pictures.is_empty() {
            match self.scene.picture() {
                Some(i) => second.push_str(&format!("picture {}/{}: {} (←/→) · ", i + 1, pictures.len(), pictures[i])),
                None => second.push_str("not one of the lesson's pictures (←/→) · "),
            }
        }
        second.push_str("Space pause · S save · Esc quit");
        vec![self.scene.status(), second]
    }

    /// Draws and presents one frame.
    fn draw_frame(&mut self, event_loop: &ActiveEventLoop) -> Result<()> {
        if self.closed || !self.ensure_swapchain()? {
            return Ok(());
        }
        let lines = if self.options.overlay { self.overlay_lines() } else { Vec::new() };
        let time = self.clock.time();
        let slot = self.slot;
        let App { live, scene, stats, device, .. } = self;
        let Some(live) = live.as_mut() else { return Ok(()) };
        let (Some(swapchain), Some(target)) = (live.swapchain.as_ref(), live.target.as_ref()) else { return Ok(()) };

        // 1. The slot is free once the GPU has finished the frame that last used it.
        if let Some(ms) = live.frames.wait(slot)? {
            stats.gpu_seen += 1;
            // The first GPU time is frame 1's: shaders are compiled and caches cold then.
            if stats.gpu_seen > 1 {
                stats.gpu_ms.push(ms);
            }
        }
        // 2. An image to draw into; its semaphore is signalled when it is really free.
        let (index, suboptimal) = match swapchain.acquire(live.frames.image_available(slot))? {
            Acquired::Image { index, suboptimal } => (index, suboptimal),
            Acquired::OutOfDate => {
                self.resized = true;
                return Ok(());
            }
            Acquired::SurfaceLost => {
                // The window was destroyed under us (e.g. `xdotool windowclose`): as closed.
                self.close(event_loop);
                return Ok(());
            }
        };
        let started = Instant::now();
        let cmd = live.frames.begin(slot)?;
        // 3. The scene, exactly as headless, then the overlay over it.
        scene.record(&mut Frame { cmd, target, time, slot })?;
        if let Some(overlay) = live.overlay.as_mut() {
            overlay.record(cmd, target, slot, &lines)?;
        }
        // 4. Into the swapchain image.
        record_blit(device, cmd, target, swapchain.images[index as usize], swapchain.extent);
        // 5. Submit and present.
        live.frames.submit(slot, swapchain.render_finished[index as usize])?;
        let cpu_ms = started.elapsed().as_secs_f64() * 1e3;
        let out_of_date = swapchain.present(index)?;
        let now = Instant::now();

        self.frame += 1;
        self.slot = (slot + 1) % FRAMES_IN_FLIGHT;
        self.clock.advance();
        self.resized |= suboptimal || out_of_date;
        if self.frame == 1 {
            self.stats.after_first = Some((now, self.device.creation_counts()));
        } else {
            self.stats.cpu_ms.push(cpu_ms);
        }
        self.stats.last_present = Some(now);
        if self.frame == 100 {
            self.stats.rss_at_100 = resident_mb();
        }
        let status = self.scene.status();
        if status != self.status_shown {
            // Printed after the present, so a test that waits for this line knows the frame
            // with this setting has been handed to the window system.
            eprintln!("status: {status}");
            live.window.set_title(&format!("parvo · {} · {status}", self.scene.name()));
            self.status_shown = status;
        }
        if self.options.frames.is_some_and(|n| self.frame >= n) {
            event_loop.exit();
        }
        Ok(())
    }

    fn key(&mut self, event_loop: &ActiveEventLoop, code: KeyCode, repeat: bool) -> Result<()> {
        match code {
            KeyCode::Escape => event_loop.exit(),
            KeyCode::Space if !repeat => {
                self.clock.toggle();
                self.redraw = true;
            }
            KeyCode::KeyS if !repeat => self.save()?,
            KeyCode::ArrowLeft | KeyCode::ArrowRight => {
                let count = self.scene.pictures().len();
                if count > 0 {
                    // From the picture the setting is now (a key may have changed it).
                    let now = self.scene.picture().unwrap_or(self.picture);
                    let step = if code == KeyCode::ArrowRight { 1 } else { count - 1 };
                    self.picture = (now + step) % count;
                    // The scene may replace textures or pipelines the GPU still uses.
                    self.device.wait_idle()?;
                    self.scene.show_picture(self.picture)?;
                    self.redraw = true;
                }
            }
            _ => {
                if let Some(key) = lesson_key(code) {
                    // Held keys repeat only where repeating makes sense (stepping a value).
                    if repeat && !matches!(key, Key::Up | Key::Down | Key::Plus | Key::Minus) {
                        return Ok(());
                    }
                    self.device.wait_idle()?;
                    self.redraw |= self.scene.key(key)?;
                }
            }
        }
        Ok(())
    }

    /// `S`: the current frame rendered again through the headless path at the window's size
    /// and time, so the file is the scene without the overlay.
    fn save(&mut self) -> Result<()> {
        let Some(size) = self.live.as_ref().and_then(|l| l.target.as_ref()).map(|t| t.size()) else { return Ok(()) };
        // The scene's per-slot data for slot 0 may be in use by a frame in flight.
        self.device.wait_idle()?;
        let image = render_headless(&self.device, &mut self.scene, size, self.clock.time())?;
        let path = self.options.out.join(format!("{}_window_{:05}.png", self.scene.name(), self.frame));
        crate::lesson::save_png(&path, &image)
    }

    fn pointer(&mut self, input: Pointer) {
        self.redraw |= self.scene.pointer(input);
    }

    /// Ends the run: collects the last GPU times, frees the window and prints the report.
    fn finish(mut self) -> Result<()> {
        let rss_end = resident_mb();
        if let Some(live) = self.live.as_mut() {
            for k in 0..FRAMES_IN_FLIGHT {
                if let Ok(Some(ms)) = live.frames.wait((self.slot + k) % FRAMES_IN_FLIGHT) {
                    self.stats.gpu_seen += 1;
                    if self.stats.gpu_seen > 1 {
                        self.stats.gpu_ms.push(ms);
                    }
                }
            }
        }
        let counts = self.device.creation_counts();
        self.live = None;
        if let Some(e) = self.error.take() {
            return Err(e);
        }
        if self.options.frames.is_some() {
            print_report(&self, counts, rss_end);
        }
        Ok(())
    }
}

impl<S: Scene> ApplicationHandler for App<S> {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.live.is_some() {
            return;
        }
        match self.open(event_loop) {
            Ok(live) => {
                live.window.request_redraw();
                self.live = Some(live);
            }
            Err(e) => self.fail(event_loop, e),
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        let result = match event {
            WindowEvent::CloseRequested | WindowEvent::Destroyed => {
                self.close(event_loop);
                Ok(())
            }
            WindowEvent::Resized(_) => {
                self.resized = true;
                Ok(())
            }
            WindowEvent::RedrawRequested => {
                self.redraw = false;
                self.draw_frame(event_loop)
            }
            // Synthetic presses are winit's replay of the keys held down when the window gains
            // focus: a key typed just as the focus arrives (the tests focus, then type) would
            // count twice, so only real presses count.
            WindowEvent::KeyboardInput { event, is_synthetic: false, .. } if event.state == ElementState::Pressed => {
                match event.physical_key {
                    PhysicalKey::Code(code) => self.key(event_loop, code, event.repeat),
                    PhysicalKey::Unidentified(_) => Ok(()),
                }
            }
            WindowEvent::MouseInput { state, button, .. } => {
                let button = match button {
                    MouseButton::Left => Some(Button::Left),
                    MouseButton::Right => Some(Button::Right),
                    MouseButton::Middle => Some(Button::Middle),
                    _ => None,
                };
                if let Some(b) = button {
                    self.held.retain(|&h| h != b);
                    if state == ElementState::Pressed {
                        self.held.push(b);
                    }
                }
                Ok(())
            }
            WindowEvent::CursorMoved { position, .. } => {
                let (x, y) = (position.x as f32, position.y as f32);
                if let (Some((px, py)), Some(&button)) = (self.cursor, self.held.last()) {
                    self.pointer(Pointer::Drag { button, dx: x - px, dy: y - py, x, y });
                }
                self.cursor = Some((x, y));
                Ok(())
            }
            WindowEvent::MouseWheel { delta, .. } => {
                let lines = match delta {
                    MouseScrollDelta::LineDelta(_, y) => y,
                    // Touchpads report pixels; about 40 of them make one wheel notch.
                    MouseScrollDelta::PixelDelta(p) => (p.y / 40.0) as f32,
                };
                let (x, y) = self.cursor.unwrap_or((0.0, 0.0));
                // A wheel notch may change what a scene must rebuild (Task #6 tessellates the
                // sphere for the eye's distance), so the GPU must be done with the old
                // resources, as for keys. Drags only change numbers and do not wait.
                self.device.wait_idle().map(|()| self.pointer(Pointer::Wheel { lines, x, y }))
            }
            _ => Ok(()),
        };
        if let Err(e) = result {
            self.fail(event_loop, e);
        }
    }

    fn about_to_wait(&mut self, event_loop: &ActiveEventLoop) {
        // Draw continuously only while something moves; otherwise sleep until input.
        let animating = self.options.frames.is_some() || (self.scene.animates() && self.clock.running());
        if let Some(live) = &self.live {
            if animating || self.redraw || self.resized {
                live.window.request_redraw();
            }
        }
        event_loop.set_control_flow(ControlFlow::Wait);
    }
}

/// Records the copy of the finished picture into swapchain image `image`, with the barriers
/// that order it after the drawing and before the present.
fn record_blit(
    device: &Device,
    cmd: vk::CommandBuffer,
    target: &OffscreenTarget,
    image: vk::Image,
    extent: vk::Extent2D,
) {
    let colour = vk::ImageSubresourceRange {
        aspect_mask: vk::ImageAspectFlags::COLOR,
        base_mip_level: 0,
        level_count: 1,
        base_array_layer: 0,
        layer_count: 1,
    };
    // The target: the scene's and the overlay's colour writes must land before the blit
    // reads them.
    target.color.barrier(
        cmd,
        colour,
        (vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL, vk::ImageLayout::TRANSFER_SRC_OPTIMAL),
        (vk::PipelineStageFlags2::COLOR_ATTACHMENT_OUTPUT, vk::AccessFlags2::COLOR_ATTACHMENT_WRITE),
        (vk::PipelineStageFlags2::BLIT, vk::AccessFlags2::TRANSFER_READ),
    );
    // The swapchain image: its old contents are not needed (UNDEFINED), since the blit
    // overwrites every pixel. The source stage is the one the submission waits on the
    // acquire semaphore at (ALL_TRANSFER), so this barrier, and the blit after it, start
    // only once the presentation engine has let go of the image.
    image_barrier(
        device,
        cmd,
        image,
        colour,
        (vk::ImageLayout::UNDEFINED, vk::ImageLayout::TRANSFER_DST_OPTIMAL),
        (vk::PipelineStageFlags2::ALL_TRANSFER, vk::AccessFlags2::NONE),
        (vk::PipelineStageFlags2::BLIT, vk::AccessFlags2::TRANSFER_WRITE),
    );
    let corner = vk::Offset3D { x: extent.width as i32, y: extent.height as i32, z: 1 };
    let layers = vk::ImageSubresourceLayers {
        aspect_mask: vk::ImageAspectFlags::COLOR,
        mip_level: 0,
        base_array_layer: 0,
        layer_count: 1,
    };
    let region = vk::ImageBlit {
        src_subresource: layers,
        src_offsets: [vk::Offset3D::default(), corner],
        dst_subresource: layers,
        dst_offsets: [vk::Offset3D::default(), corner],
    };
    // A blit, not a copy: it also reorders channels (the target is RGBA, swapchains are
    // usually BGRA). Same size and NEAREST, so every pixel is copied unchanged; both images
    // have the same encoding (sRGB or UNORM, `swapchain.rs`), so no conversion either.
    // SAFETY: both images are in the layouts set above; the region lies inside both (the
    // target is made at the swapchain's extent).
    unsafe {
        device.raw.cmd_blit_image(
            cmd,
            target.color.raw,
            vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
            image,
            vk::ImageLayout::TRANSFER_DST_OPTIMAL,
            &[region],
            vk::Filter::NEAREST,
        )
    };
    // The swapchain image goes to the layout the presentation engine reads. The blit's
    // writes must be done first; what waits for them is the present, through the
    // render-finished semaphore signalled after all commands (`Frames::submit`), so no
    // later stage of this command buffer needs to wait here.
    image_barrier(
        device,
        cmd,
        image,
        colour,
        (vk::ImageLayout::TRANSFER_DST_OPTIMAL, vk::ImageLayout::PRESENT_SRC_KHR),
        (vk::PipelineStageFlags2::BLIT, vk::AccessFlags2::TRANSFER_WRITE),
        (vk::PipelineStageFlags2::NONE, vk::AccessFlags2::NONE),
    );
}

/// The physical key → lesson key table (by position on a US keyboard).
fn lesson_key(code: KeyCode) -> Option<Key> {
    use KeyCode as K;
    const LETTERS: [KeyCode; 26] = [
        K::KeyA,
        K::KeyB,
        K::KeyC,
        K::KeyD,
        K::KeyE,
        K::KeyF,
        K::KeyG,
        K::KeyH,
        K::KeyI,
        K::KeyJ,
        K::KeyK,
        K::KeyL,
        K::KeyM,
        K::KeyN,
        K::KeyO,
        K::KeyP,
        K::KeyQ,
        K::KeyR,
        K::KeyS,
        K::KeyT,
        K::KeyU,
        K::KeyV,
        K::KeyW,
        K::KeyX,
        K::KeyY,
        K::KeyZ,
    ];
    const DIGITS: [KeyCode; 10] =
        [K::Digit0, K::Digit1, K::Digit2, K::Digit3, K::Digit4, K::Digit5, K::Digit6, K::Digit7, K::Digit8, K::Digit9];
    const PAD: [KeyCode; 10] = [
        K::Numpad0,
        K::Numpad1,
        K::Numpad2,
        K::Numpad3,
        K::Numpad4,
        K::Numpad5,
        K::Numpad6,
        K::Numpad7,
        K::Numpad8,
        K::Numpad9,
    ];
    if let Some(i) = LETTERS.iter().position(|&k| k == code) {
        return Some(Key::Char((b'a' + i as u8) as char));
    }
    if let Some(i) = DIGITS.iter().position(|&k| k == code).or_else(|| PAD.iter().position(|&k| k == code)) {
        return Some(Key::Char((b'0' + i as u8) as char));
    }
    Some(match code {
        K::ArrowUp => Key::Up,
        K::ArrowDown => Key::Down,
        K::PageUp => Key::PageUp,
        K::PageDown => Key::PageDown,
        K::Equal | K::NumpadAdd => Key::Plus,
        K::Minus | K::NumpadSubtract => Key::Minus,
        K::Tab => Key::Tab,
        _ => return None,
    })
}

/// This process's resident memory in MB (`VmRSS` of `/proc/self/status`), where Linux has it.
fn resident_mb() -> Option<f64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let kb: f64 =
        status.lines().find_map(|l| l.strip_prefix("VmRSS:"))?.trim().trim_end_matches("kB").trim().parse().ok()?;
    Some(kb / 1024.0)
}

fn print_report<S: Scene>(app: &App<S>, counts: CreationCounts, rss_end: Option<f64>) {
    let s = &app.stats;
    let median = crate::measure::stats::median;
    let (cpu, gpu) = (median(&s.cpu_ms), median(&s.gpu_ms));
    let fps = match (s.after_first, s.last_present) {
        (Some((start, _)), Some(end)) if app.frame > 1 => (app.frame - 1) as f64 / (end - start).as_secs_f64(),
        _ => f64::NAN,
    };
    let created = s.after_first.map(|(_, first)| counts - first).unwrap_or_default();
    let mode = s.present_mode.map_or("none".into(), |m| format!("{m:?}"));
    println!(
        "{} in a window: {} frames at {}x{}, present mode {mode}, {}",
        app.scene.name(),
        app.frame,
        s.size.0,
        s.size.1,
        app.device.name()
    );
    println!("  CPU per frame (record + submit), median of frames 2..{}: {cpu:.3} ms", app.frame);
    println!("  GPU per frame (timestamps, scene + overlay + blit), median: {gpu:.3} ms");
    println!("  CPU / GPU: {:.1} %", 100.0 * cpu / gpu);
    println!("  frames per second: {fps:.1}");
    println!(
        "  created during frames 2..{}: {} objects, {} allocations",
        app.frame, created.objects, created.allocations
    );
    if let (Some(a), Some(b)) = (s.rss_at_100, rss_end) {
        println!(
            "  resident memory: {a:.1} MB after frame 100, {b:.1} MB after frame {} ({:+.1} MB)",
            app.frame,
            b - a
        );
    }
    if app.device.instance.validation_on() {
        println!("  (validation on: CPU times include the layer's checks; PARVO_VALIDATION=0 times the engine alone)");
    }
    if mode == "FIFO" {
        println!(
            "  (FIFO: on a real display the frame rate stops at its refresh rate; a virtual X server has no refresh, \
             and lavapipe's X11 path copies each frame at once, so there FIFO measures the work; docs/window.md)"
        );
    }
}
