//! Every lesson in a window (feature `window`): a winit window, a Vulkan surface and
//! swapchain, two frames in flight, live input and a text overlay, around any [`Scene`].
//!
//! The frame, in the order it is recorded (`app.rs`; explained in `docs/window.md`):
//!
//! 1. wait for the frame slot's fence, acquire a swapchain image (the slot's semaphore);
//! 2. the scene records its passes into an **offscreen target of the window's size**, owned
//!    here and recreated on resize;
//! 3. the overlay draws the status text over it (`--no-overlay` skips it);
//! 4. a blit copies the target into the swapchain image, which then goes to `PRESENT_SRC`;
//! 5. submit (waiting on the acquire semaphore, signalling the image's render-finished
//!    semaphore and the slot's fence) and present.
//!
//! Why draw offscreen and blit, instead of rendering into the swapchain image: the scene
//! records exactly what [`render_headless`](crate::scene::render_headless) records, into the
//! same kind of target, so the window shows the very pixels of the lesson's PNG; and the
//! scene's pipelines never depend on the swapchain's format (BGRA or RGBA, whatever the
//! window system offers), which may even change when the swapchain is recreated. The cost is
//! one copy of the picture per frame, small next to drawing it.

mod app;
pub mod frames;
pub mod overlay;
pub mod surface;
pub mod swapchain;

use std::path::PathBuf;
use std::sync::Arc;

use crate::error::Result;
use crate::scene::Scene;
use crate::vulkan::device::{Device, DeviceConfig};
pub use swapchain::PresentMode;

/// How to run the window (the lessons' `--window` options fill it).
#[derive(Clone, Debug)]
pub struct WindowOptions {
    /// Inner size of the window in pixels at start.
    pub size: (u32, u32),
    /// Run this many frames, print the timing and creation counts, and exit. Animation time
    /// then comes from the frame number ([`FRAME_TIME`](crate::scene::FRAME_TIME) per frame).
    pub frames: Option<u64>,
    /// Draw the status overlay.
    pub overlay: bool,
    /// The present mode; `None`: FIFO, or with `frames` the first of IMMEDIATE and MAILBOX
    /// that the surface supports (so frame times measure work, not the display's refresh).
    pub present_mode: Option<PresentMode>,
    /// Animation time at the start, in seconds.
    pub time: f64,
    /// Start with the animation paused.
    pub paused: bool,
    /// Folder `S` saves PNGs into.
    pub out: PathBuf,
    /// Which device, and validation.
    pub device: DeviceConfig,
}

/// Opens a window, makes the scene with `make_scene` on a device that can present to it, and
/// runs the frame loop until Escape, the window is closed, or `options.frames` have been
/// drawn. Returns the device, so the caller can check validation last.
///
/// Without a display (no `DISPLAY`, or the X server cannot be reached) this fails with
/// [`Error::NoDisplay`](crate::error::Error::NoDisplay), which says how to get one.
pub fn run<S: Scene>(
    options: &WindowOptions,
    make_scene: impl FnOnce(&Arc<Device>) -> Result<S>,
) -> Result<Arc<Device>> {
    app::run(options, make_scene)
}
