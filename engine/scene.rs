//! One scene, two ways to show it: the interface every lesson's drawing implements, so that
//! the same code writes a PNG (headless, [`render_headless`]) and draws a live window
//! (`parvo::window`, feature `window`).
//!
//! A [`Scene`] owns its pipelines, textures and buffers and the parameters a student changes
//! (the mip mode, the tangent frame, the camera). It **records** its drawing into a command
//! buffer the caller gives it ([`Frame`]), into a colour (and depth) target the caller owns;
//! it never submits and never waits. Who submits decides how the picture is shown:
//!
//! * [`render_headless`] records one frame into an [`OffscreenTarget`] of the size asked for,
//!   submits it once, waits and reads the pixels back. Lessons save that as their PNG.
//! * the window records the same frame into an offscreen target of the window's size, draws
//!   the status overlay on top, copies it into the swapchain image and presents it, two frames
//!   in flight (`docs/window.md`).
//!
//! Because the scene cannot tell the two apart, a window capture and a PNG of the same
//! parameters and time are the same pixels; the window tests check exactly that.
//!
//! Input arrives already translated from the window system: [`Key`] (by physical key
//! position, so a Russian or German layout gives the same keys) and [`Pointer`] (drags and
//! the wheel). The shared helpers [`Orbit`](crate::geometry::orbit::Orbit) and
//! [`PanZoom`](crate::geometry::pan_zoom::PanZoom) turn pointer input into a camera or a
//! 2D view transform.

use std::sync::Arc;

use ash::vk;

use crate::error::Result;
use crate::vulkan::device::Device;
use crate::vulkan::offscreen::OffscreenTarget;

/// Seconds of animation time per frame when time comes from the frame number
/// (`--window --frames N`): frame `i` is drawn at `--time` + `i` × 1/60 s, so a capture at
/// frame `i` can be rendered headless with `--time` set to the same value.
pub const FRAME_TIME: f64 = 1.0 / 60.0;

/// The keys every window has (`engine/window/app.rs`), for `--help` and the start message.
pub const WINDOW_KEYS: &[(&str, &str)] = &[
    ("←/→", "previous/next picture of the lesson"),
    ("Space", "pause/resume the animation"),
    ("S", "save the current frame as a PNG (without the overlay)"),
    ("Esc", "quit (so does closing the window)"),
];

/// The controls as `--help` and the window print them: the lesson's keys, the window's,
/// then the pictures ←/→ steps through.
pub fn controls_text(lesson: &[(&str, &str)], pictures: &[&str]) -> String {
    let mut out = String::from("controls:");
    for (key, what) in lesson.iter().chain(WINDOW_KEYS) {
        out.push_str(&format!("\n  {key:<12} {what}"));
    }
    if !pictures.is_empty() {
        out.push_str(&format!("\n  pictures: {}", pictures.join(", ")));
    }
    out
}

/// A key a lesson can react to, by its position on a US keyboard (the physical key, not the
/// letter the layout types). The window keeps `Space` (pause), `S` (save), `Esc` (quit) and
/// `←`/`→` (the lesson's pictures) for itself; a scene never sees them.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Key {
    /// A letter `'a'..='z'` or digit `'0'..='9'` key (always lower case).
    Char(char),
    /// Arrow up.
    Up,
    /// Arrow down.
    Down,
    /// Page up.
    PageUp,
    /// Page down.
    PageDown,
    /// `+` / `=` key (or keypad plus).
    Plus,
    /// `-` key (or keypad minus).
    Minus,
    /// Tab.
    Tab,
}

/// A mouse button.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Button {
    /// The left (primary) button.
    Left,
    /// The right button.
    Right,
    /// The middle button (wheel press).
    Middle,
}

/// Pointer input, in window pixels (x right, y down, origin at the top left).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Pointer {
    /// The pointer moved by (`dx`, `dy`) to (`x`, `y`) while `button` was held.
    Drag {
        /// The button held.
        button: Button,
        /// Movement since the last event.
        dx: f32,
        /// Movement since the last event.
        dy: f32,
        /// Where the pointer is now.
        x: f32,
        /// Where the pointer is now.
        y: f32,
    },
    /// The wheel turned by `lines` notches (positive: away from the user, "zoom in") with the
    /// pointer at (`x`, `y`).
    Wheel {
        /// Notches (fractional for touchpads).
        lines: f32,
        /// Where the pointer is.
        x: f32,
        /// Where the pointer is.
        y: f32,
    },
}

/// What a scene draws into: the colour format decides the encoding (`R8G8B8A8_SRGB`: the
/// shader writes linear light and the hardware encodes it; `R8G8B8A8_UNORM`: the shader's
/// numbers are stored as they are), and whether a depth buffer comes with it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TargetDesc {
    /// Colour format of the target (8-bit RGBA, sRGB or UNORM, so it can be saved as a PNG).
    pub format: vk::Format,
    /// Whether the target has a `D32_SFLOAT` depth buffer.
    pub depth: bool,
}

/// One frame to record: the command buffer, the target and the animation time.
pub struct Frame<'a> {
    /// The command buffer, recording, outside any render pass. The scene records its passes
    /// with [`OffscreenTarget::record_pass`] and leaves the target's colour in
    /// `COLOR_ATTACHMENT_OPTIMAL` with its writes at `COLOR_ATTACHMENT_OUTPUT`, as a pass
    /// leaves it.
    pub cmd: vk::CommandBuffer,
    /// What to draw into (its size is the size of the picture).
    pub target: &'a OffscreenTarget,
    /// Animation time in seconds.
    pub time: f64,
    /// Which of the frames in flight this is (`0` or `1` in a window, `0` headless). A scene
    /// that writes CPU-visible memory every frame keeps one copy per slot; the GPU may still
    /// read the other slot's copy.
    pub slot: usize,
}

/// A lesson's drawing: parameters, input, and recording a frame (see the module docs).
pub trait Scene {
    /// A short name, e.g. `06_mipmaps`: the window title and saved file names.
    fn name(&self) -> &str;

    /// The current setting in a few words (`mode: linear-mipmap-linear, mips on`): the title
    /// bar and the overlay show it, and the window prints it when it changes.
    fn status(&self) -> String;

    /// The lesson's own keys and what they do, as (`key`, `what`) pairs, for `--help` and the
    /// message the window prints when it opens.
    fn controls(&self) -> &'static [(&'static str, &'static str)] {
        &[]
    }

    /// A lesson key was pressed; returns whether anything changed (the window then redraws).
    fn key(&mut self, _key: Key) -> Result<bool> {
        Ok(false)
    }

    /// Pointer input (drag, wheel); returns whether anything changed.
    fn pointer(&mut self, _input: Pointer) -> bool {
        false
    }

    /// The lesson's pictures in order, the main one (its README picture) first, each as the
    /// stem of the PNG the headless lesson writes for it (`06_linear_mipmap_linear`). The
    /// window steps through them with `←`/`→`. Empty: the scene is one picture.
    fn pictures(&self) -> &'static [&'static str] {
        &[]
    }

    /// Sets the parameters to those of picture `index` of [`Scene::pictures`].
    fn show_picture(&mut self, _index: usize) -> Result<()> {
        Ok(())
    }

    /// Which of [`Scene::pictures`] the current setting is, if any (keys can leave them all:
    /// lesson 06 with mode 2 and no mip chain has no PNG). The overlay shows it, and `←`/`→`
    /// step from it. `None` by default.
    fn picture(&self) -> Option<usize> {
        None
    }

    /// Whether the picture changes with time (the window then draws continuously; otherwise
    /// it draws only when something changes).
    fn animates(&self) -> bool {
        false
    }

    /// The format and depth of the target this scene draws into.
    fn target(&self) -> TargetDesc;

    /// The target is now `width`×`height`: recreate whatever depends on the size (called
    /// before the first frame and after every window resize, never per frame).
    fn resize(&mut self, _width: u32, _height: u32) -> Result<()> {
        Ok(())
    }

    /// Records this frame into `frame.cmd`, drawing into `frame.target` at `frame.time`.
    fn record(&mut self, frame: &mut Frame<'_>) -> Result<()>;
}

/// Renders `scene` headless: a `width`×`height` target of the scene's format, one frame at
/// `time` recorded and submitted once, then read back. The same recording the window makes
/// each frame, so the PNG and the window show the same pixels.
pub fn render_headless<S: Scene + ?Sized>(
    device: &Arc<Device>,
    scene: &mut S,
    (width, height): (u32, u32),
    time: f64,
) -> Result<image::RgbaImage> {
    let desc = scene.target();
    let target = OffscreenTarget::new(device, scene.name(), width, height, desc.format, desc.depth)?;
    scene.resize(width, height)?;
    device.submit_once(&format!("{} frame", scene.name()), |cmd| {
        scene.record(&mut Frame { cmd, target: &target, time, slot: 0 })
    })?;
    target.read_rgba8()
}
