//! The window options every lesson flattens into its command line (`--window`, `--frames`,
//! …) and the entry point that either opens the lesson's scene in a window or runs its
//! headless body.

use std::process::ExitCode;
use std::sync::Arc;

use crate::error::Result;
use crate::lesson::{finish, main, CommonArgs};
use crate::scene::{controls_text, Scene};
use crate::vulkan::device::{Device, DeviceConfig};

/// Options for showing a lesson live (flatten them into the lesson's `clap` struct).
#[derive(Clone, Debug, clap::Args)]
#[command(next_help_heading = "Window (see docs/window.md)")]
pub struct WindowArgs {
    /// Show the lesson in a window instead of writing PNG files: drag, wheel and keys change
    /// what it draws (listed below and when the window opens). Needs a display; without one
    /// use `xvfb-run -a -s '-screen 0 1280x1024x24'`.
    #[arg(long)]
    pub window: bool,
    /// Draw N frames, print the median CPU and GPU milliseconds per frame, frames per second
    /// and the Vulkan objects created per frame, and exit. Animation time then comes from the
    /// frame number (1/60 s per frame), so frame N shows `--time` + N/60.
    #[arg(long, value_name = "N", requires = "window", value_parser = clap::value_parser!(u64).range(1..=1_000_000))]
    pub frames: Option<u64>,
    /// No text over the picture: in a window, no status lines; headless, the pictures without
    /// the labels drawn into them (the window's panels carry none, so a window capture is
    /// compared with these).
    #[arg(long)]
    pub no_overlay: bool,
    /// How frames reach the screen. Default: fifo (one per display refresh, no tearing);
    /// with --frames the first of immediate and mailbox the window supports, so the frame
    /// rate measures the work.
    #[arg(long, value_enum, requires = "window")]
    pub present_mode: Option<PresentModeArg>,
    /// Window size in pixels, WIDTHxHEIGHT (default: the size of the lesson's picture).
    /// (Not `--size`: several lessons use that name for their picture's size.)
    #[arg(long, value_name = "WxH", requires = "window", value_parser = parse_size)]
    pub window_size: Option<(u32, u32)>,
    /// Animation time in seconds: of the pictures written headless, or at the window's start.
    /// A window capture at frame N of `--frames` matches the headless picture at N/60.
    #[arg(long, value_name = "SECONDS", default_value_t = 0.0, value_parser = parse_time)]
    pub time: f64,
    /// Start with the animation paused (Space resumes it).
    #[arg(long, requires = "window")]
    pub paused: bool,
}

/// `--present-mode`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum PresentModeArg {
    /// One image per refresh, queued: no tearing, waits for the display (vsync).
    Fifo,
    /// As fifo, but a late image is shown at once.
    FifoRelaxed,
    /// The newest image replaces the waiting one: no tearing, no waiting.
    Mailbox,
    /// Shown at once, may tear; never waits.
    Immediate,
}

/// The window sizes `--window-size` accepts (as `OffscreenTarget`'s limit, and at least one glyph row
/// of the overlay).
const SIZE_RANGE: std::ops::RangeInclusive<u32> = 16..=8192;

fn parse_size(s: &str) -> std::result::Result<(u32, u32), String> {
    let (w, h) = s.split_once(['x', 'X']).ok_or_else(|| format!("{s:?} is not WIDTHxHEIGHT, e.g. 800x600"))?;
    let parse = |v: &str| v.trim().parse::<u32>().ok().filter(|v| SIZE_RANGE.contains(v));
    match (parse(w), parse(h)) {
        (Some(w), Some(h)) => Ok((w, h)),
        _ => Err(format!(
            "{s:?}: width and height must be whole numbers from {} to {}",
            SIZE_RANGE.start(),
            SIZE_RANGE.end()
        )),
    }
}

fn parse_time(s: &str) -> std::result::Result<f64, String> {
    match s.parse::<f64>() {
        Ok(t) if t.is_finite() && (0.0..=1e6).contains(&t) => Ok(t),
        _ => Err(format!("{s:?}: a time in seconds from 0 to 1000000")),
    }
}

/// Parses a lesson's command line with its window controls (`controls`, and the keys every
/// window has) at the end of `--help`.
pub fn parse<A: clap::Parser>(controls: &[(&str, &str)]) -> A {
    let command = A::command().after_help(format!("Window {}", controls_text(controls, &[])));
    let matches = command.get_matches();
    A::from_arg_matches(&matches).unwrap_or_else(|e| e.exit())
}

/// Runs a lesson: with `--window`, makes its scene with `scene` and shows it live (its
/// picture size `picture_size` unless `--size` says otherwise); otherwise runs `headless`,
/// the body that writes its PNGs. Errors print as `error: …` and exit with status 1, and so
/// does any validation message.
///
/// `window` and `common` are taken by value (clones of the lesson's own), so the `headless`
/// closure may own the lesson's arguments.
pub fn run<S: Scene>(
    window: WindowArgs,
    common: CommonArgs,
    picture_size: (u32, u32),
    scene: impl FnOnce(&Arc<Device>) -> Result<S>,
    headless: impl FnOnce() -> Result<()>,
) -> ExitCode {
    main(|| if window.window { open(&window, &common, picture_size, scene) } else { headless() })
}

#[cfg(feature = "window")]
fn open<S: Scene>(
    window: &WindowArgs,
    common: &CommonArgs,
    picture_size: (u32, u32),
    scene: impl FnOnce(&Arc<Device>) -> Result<S>,
) -> Result<()> {
    use crate::window::PresentMode;
    let present_mode = window.present_mode.map(|m| match m {
        PresentModeArg::Fifo => PresentMode::Fifo,
        PresentModeArg::FifoRelaxed => PresentMode::FifoRelaxed,
        PresentModeArg::Mailbox => PresentMode::Mailbox,
        PresentModeArg::Immediate => PresentMode::Immediate,
    });
    let options = crate::window::WindowOptions {
        size: window.window_size.unwrap_or(picture_size),
        frames: window.frames,
        overlay: !window.no_overlay,
        present_mode,
        time: window.time,
        paused: window.paused,
        out: common.out.clone(),
        device: DeviceConfig { device: common.device.clone(), ..Default::default() },
    };
    let device = crate::window::run(&options, scene)?;
    finish(&device)
}

#[cfg(not(feature = "window"))]
fn open<S: Scene>(
    _window: &WindowArgs,
    _common: &CommonArgs,
    _picture_size: (u32, u32),
    _scene: impl FnOnce(&Arc<Device>) -> Result<S>,
) -> Result<()> {
    Err(crate::error::Error::invalid(
        "--window",
        "this build of parvo has no window support; build it with the `window` feature (on by default)",
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_and_times_are_checked() {
        assert_eq!(parse_size("800x600"), Ok((800, 600)));
        assert_eq!(parse_size("64X48"), Ok((64, 48)));
        for bad in ["800", "0x600", "800x", "99999x10", "axb", "8x8"] {
            assert!(parse_size(bad).is_err(), "{bad}");
        }
        assert_eq!(parse_time("1.5"), Ok(1.5));
        for bad in ["-1", "nan", "inf", "x"] {
            assert!(parse_time(bad).is_err(), "{bad}");
        }
    }
}
