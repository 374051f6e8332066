//! Windows under a virtual X server, driven and captured as a person would: the test starts
//! its own `Xvfb` on a free display, sends keys and pointer input through XTEST with
//! `xdotool` (after `xdotool windowfocus`; `xdotool key --window` would send synthetic events,
//! which winit ignores), and takes the window's pixels from the X server with `xwd`, never
//! from the application's own readback.
//!
//! A missing `Xvfb`, `xdotool` or `xwd` is a failure with the install hint, not a skip:
//! `make deps` installs them (packages `xvfb`, `xdotool`, `x11-apps`).

#![allow(dead_code)] // each test binary uses a different part of the harness

use std::io::{BufRead, BufReader};
use std::path::Path;
use std::process::{Child, ChildStderr, Command, Stdio};
use std::sync::mpsc;
use std::time::{Duration, Instant};

/// The install hint for the X tools.
const FIX: &str = "fix: run `make deps` (or `sudo apt-get install xvfb xdotool x11-apps`)";

/// An Xvfb server on a display of its own, killed on drop (or a handle to one, [`Xvfb::attach`]).
pub struct Xvfb {
    child: Option<Child>,
    /// `:N`.
    pub display: String,
}

impl Xvfb {
    /// Starts `Xvfb :N` on the first free display from 90 up, 24-bit colour (the default
    /// 8-bit screen of `xvfb-run` has no visual a Vulkan swapchain can use).
    pub fn start() -> Xvfb {
        // Tests of one binary run in parallel: each takes its own numbers, and the lock file
        // Xvfb writes (holding its process id) proves which server won a display.
        static NEXT: std::sync::atomic::AtomicU32 = std::sync::atomic::AtomicU32::new(90);
        loop {
            let n = NEXT.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
            if n >= 190 {
                break;
            }
            // A display is taken if its lock file or socket exists (another test, another user).
            if Path::new(&format!("/tmp/.X{n}-lock")).exists() || Path::new(&format!("/tmp/.X11-unix/X{n}")).exists() {
                continue;
            }
            let display = format!(":{n}");
            let child = Command::new("Xvfb")
                .args([&display, "-screen", "0", "1280x1024x24", "-nolisten", "tcp", "-noreset"])
                .stdout(Stdio::null())
                .stderr(Stdio::null())
                .spawn();
            let mut child = match child {
                Ok(c) => c,
                Err(e) => panic!("cannot start Xvfb: {e}\n  {FIX}"),
            };
            let socket = format!("/tmp/.X11-unix/X{n}");
            let deadline = Instant::now() + Duration::from_secs(10);
            while Instant::now() < deadline {
                if let Ok(Some(_)) = child.try_wait() {
                    break; // lost a race for this display: try the next one
                }
                let lock = std::fs::read_to_string(format!("/tmp/.X{n}-lock")).unwrap_or_default();
                if Path::new(&socket).exists() && lock.trim() == child.id().to_string() {
                    return Xvfb { child: Some(child), display };
                }
                std::thread::sleep(Duration::from_millis(50));
            }
            stop(&mut child);
        }
        panic!("no free X display between :90 and :189 for Xvfb");
    }

    /// A handle to the server on `display` that another thread can use; it does not stop it.
    pub fn attach(display: &str) -> Xvfb {
        Xvfb { child: None, display: display.to_string() }
    }

    /// Runs `xdotool ARGS` on this display and returns its output.
    pub fn xdotool(&self, args: &[&str]) -> String {
        run_tool("xdotool", &self.display, args)
    }

    /// Focuses window `id` (Xvfb has no window manager to do it), so XTEST keys reach it.
    pub fn focus(&self, id: u64) {
        self.xdotool(&["windowfocus", "--sync", &format!("{id}")]);
    }

    /// Presses and releases `key` (an X keysym name such as `m`, `Right`, `space`, `Escape`)
    /// through XTEST, as a real keyboard would.
    pub fn key(&self, id: u64, key: &str) {
        self.focus(id);
        self.xdotool(&["key", key]);
    }

    /// Resizes window `id` to `w`×`h` pixels.
    pub fn resize(&self, id: u64, w: u32, h: u32) {
        self.xdotool(&["windowsize", &format!("{id}"), &w.to_string(), &h.to_string()]);
    }

    /// The contents of window `id` as the X server holds them (`xwd`), as RGBA.
    pub fn capture(&self, id: u64) -> image::RgbaImage {
        let out = Command::new("xwd")
            .args(["-silent", "-display", &self.display, "-id", &format!("{id}")])
            .output()
            .unwrap_or_else(|e| panic!("cannot run xwd: {e}\n  {FIX}"));
        assert!(out.status.success(), "xwd failed: {}", String::from_utf8_lossy(&out.stderr));
        parse_xwd(&out.stdout).unwrap_or_else(|e| panic!("cannot read xwd's output: {e}"))
    }

    /// Captures window `id` until two captures 150 ms apart are identical (the picture has
    /// settled on screen) and returns it; gives up after `timeout`.
    pub fn settled_capture(&self, id: u64, timeout: Duration) -> image::RgbaImage {
        let deadline = Instant::now() + timeout;
        let mut last = self.capture(id);
        loop {
            std::thread::sleep(Duration::from_millis(150));
            let now = self.capture(id);
            if now == last || Instant::now() > deadline {
                return now;
            }
            last = now;
        }
    }
}

impl Drop for Xvfb {
    fn drop(&mut self) {
        if let Some(child) = self.child.as_mut() {
            stop(child);
        }
    }
}

/// Stops an X server with SIGTERM, so it removes its lock file and socket (SIGKILL, what
/// `Child::kill` sends, would leave them, and the display would look taken to the next test);
/// SIGKILL only if it has not gone after two seconds.
fn stop(child: &mut Child) {
    let _ = Command::new("kill").arg(child.id().to_string()).status();
    let deadline = Instant::now() + Duration::from_secs(2);
    while Instant::now() < deadline {
        if let Ok(Some(_)) = child.try_wait() {
            return;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    let _ = child.kill();
    let _ = child.wait();
}

fn run_tool(tool: &str, display: &str, args: &[&str]) -> String {
    let out = Command::new(tool)
        .args(args)
        .env("DISPLAY", display)
        .output()
        .unwrap_or_else(|e| panic!("cannot run {tool}: {e}\n  {FIX}"));
    assert!(out.status.success(), "{tool} {args:?} failed: {}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// Decodes an XWD file (the X Window Dump format `xwd` writes) of a TrueColor window.
///
/// The header is 25 big-endian 32-bit fields (`XWDFileHeader` in `<X11/XWDFile.h>`), then the
/// window name, then `ncolors` 12-byte colour entries, then the pixels, `bytes_per_line` per
/// row, each pixel `bits_per_pixel` wide in the byte order the header names, with its red,
/// green and blue bits where the masks say.
pub fn parse_xwd(data: &[u8]) -> Result<image::RgbaImage, String> {
    let field = |i: usize| -> Result<u32, String> {
        data.get(4 * i..4 * i + 4)
            .map(|b| u32::from_be_bytes([b[0], b[1], b[2], b[3]]))
            .ok_or_else(|| "file shorter than its header".to_string())
    };
    let header_size = field(0)? as usize;
    let version = field(1)?;
    if version != 7 {
        return Err(format!("XWD version {version}, expected 7"));
    }
    let (width, height) = (field(4)?, field(5)?);
    let byte_order = field(7)?; // 0: least significant byte first
    let bits_per_pixel = field(11)?;
    let bytes_per_line = field(12)? as usize;
    let masks = [field(14)?, field(15)?, field(16)?];
    let ncolors = field(19)? as usize;
    if bits_per_pixel != 32 && bits_per_pixel != 24 {
        return Err(format!("{bits_per_pixel} bits per pixel; start Xvfb with a 24-bit screen"));
    }
    let start = header_size + 12 * ncolors;
    let bytes = (bits_per_pixel / 8) as usize;
    let need = start + bytes_per_line * height as usize;
    if data.len() < need {
        return Err(format!("{} bytes, {need} expected for {width}x{height}", data.len()));
    }
    let channel = |pixel: u32, mask: u32| -> u8 {
        if mask == 0 {
            return 0;
        }
        let v = (pixel & mask) >> mask.trailing_zeros();
        let bits = mask.count_ones();
        (v * 255 / ((1u32 << bits) - 1)) as u8
    };
    Ok(image::RgbaImage::from_fn(width, height, |x, y| {
        let at = start + y as usize * bytes_per_line + x as usize * bytes;
        let b = &data[at..at + bytes];
        let pixel = match (byte_order, bytes) {
            (0, 4) => u32::from_le_bytes([b[0], b[1], b[2], b[3]]),
            (_, 4) => u32::from_be_bytes([b[0], b[1], b[2], b[3]]),
            (0, _) => u32::from_le_bytes([b[0], b[1], b[2], 0]),
            (_, _) => u32::from_be_bytes([0, b[0], b[1], b[2]]),
        };
        image::Rgba([channel(pixel, masks[0]), channel(pixel, masks[1]), channel(pixel, masks[2]), 255])
    }))
}

/// A lesson running in a window: the child process, the lines it writes to stderr (read on
/// a thread, so the pipe never fills), and its X window.
pub struct WindowedLesson {
    /// The process.
    pub child: Child,
    /// Its X window id, from the `window: X11 window 0x…` line it prints.
    pub window: u64,
    lines: mpsc::Receiver<String>,
    stdout: Option<std::thread::JoinHandle<String>>,
    /// Every stderr line seen so far.
    pub seen: Vec<String>,
}

impl WindowedLesson {
    /// Starts `program ARGS` on `x`'s display and waits (up to a minute: lavapipe compiles
    /// shaders at first use) for it to report its window.
    pub fn start(x: &Xvfb, program: &Path, args: &[&str]) -> WindowedLesson {
        let mut child = Command::new(program)
            .args(args)
            .env("DISPLAY", &x.display)
            .env("PARVO_VALIDATION", "1")
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap_or_else(|e| panic!("cannot start {}: {e}", program.display()));
        let stderr: ChildStderr = child.stderr.take().expect("stderr was piped");
        let mut out = child.stdout.take().expect("stdout was piped");
        // Read on a thread too: a full pipe would block the lesson.
        let stdout = std::thread::spawn(move || {
            let mut s = String::new();
            let _ = std::io::Read::read_to_string(&mut out, &mut s);
            s
        });
        let (tx, lines) = mpsc::channel();
        std::thread::spawn(move || {
            for line in BufReader::new(stderr).lines().map_while(Result::ok) {
                eprintln!("  | {line}");
                if tx.send(line).is_err() {
                    break;
                }
            }
        });
        let mut lesson = WindowedLesson { child, window: 0, lines, stdout: Some(stdout), seen: Vec::new() };
        let line = lesson.wait_for("window: X11 window 0x", Duration::from_secs(60));
        let hex = line.split("0x").nth(1).and_then(|s| s.split(',').next()).unwrap_or("");
        lesson.window = u64::from_str_radix(hex, 16).unwrap_or_else(|_| panic!("no window id in {line:?}"));
        lesson
    }

    /// Waits for a stderr line containing `needle` and returns it.
    pub fn wait_for(&mut self, needle: &str, timeout: Duration) -> String {
        let deadline = Instant::now() + timeout;
        loop {
            let left = deadline.saturating_duration_since(Instant::now());
            match self.lines.recv_timeout(left) {
                Ok(line) => {
                    self.seen.push(line.clone());
                    if line.contains(needle) {
                        return line;
                    }
                }
                Err(_) => {
                    panic!("no line containing {needle:?} within {timeout:?}; stderr so far:\n{}", self.seen.join("\n"))
                }
            }
        }
    }

    /// Waits for the process to exit (up to `timeout`), reads the rest of stderr and returns
    /// the exit status and stdout.
    pub fn wait_exit(mut self, timeout: Duration) -> (std::process::ExitStatus, String, Vec<String>) {
        let deadline = Instant::now() + timeout;
        let status = loop {
            if let Some(s) = self.child.try_wait().expect("try_wait") {
                break s;
            }
            if Instant::now() > deadline {
                let _ = self.child.kill();
                panic!("the lesson did not exit within {timeout:?}; stderr:\n{}", self.seen.join("\n"));
            }
            std::thread::sleep(Duration::from_millis(50));
        };
        while let Ok(line) = self.lines.recv_timeout(Duration::from_secs(2)) {
            self.seen.push(line);
        }
        let stdout = self.stdout.take().and_then(|t| t.join().ok()).unwrap_or_default();
        (status, stdout, std::mem::take(&mut self.seen))
    }
}

impl Drop for WindowedLesson {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// Validation messages among stderr lines (the engine prints each as `[vulkan validation …]`).
pub fn validation_messages(lines: &[String]) -> Vec<&String> {
    lines.iter().filter(|l| l.contains("[vulkan validation")).collect()
}
