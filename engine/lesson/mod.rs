//! What every lesson shares: command-line options, opening the device, writing PNGs safely
//! and turning any error (or validation message) into a clear message and exit status 1.

#[cfg(feature = "cli")]
mod window_args;

use std::path::{Path, PathBuf};
use std::process::ExitCode;
#[cfg(feature = "cli")]
use std::sync::Arc;

use crate::error::{Error, Result};
use crate::vulkan::device::Device;
#[cfg(feature = "cli")]
use crate::vulkan::device::DeviceConfig;
#[cfg(feature = "cli")]
use crate::vulkan::instance::Validation;
#[cfg(feature = "cli")]
pub use window_args::{parse, run, PresentModeArg, WindowArgs};

/// Options every lesson accepts (flatten them into the lesson's own `clap` struct). Needs the
/// `cli` feature (on by default).
#[cfg(feature = "cli")]
#[derive(Clone, Debug, clap::Args)]
pub struct CommonArgs {
    /// Vulkan device to use: an index or a name fragment such as `lavapipe` or `nvidia`.
    /// Default: the PARVO_DEVICE environment variable, else the best device found
    /// (discrete GPU, integrated GPU, then CPU).
    #[arg(long, value_name = "NAME|INDEX")]
    pub device: Option<String>,
    /// Folder the output images are written to.
    #[arg(long, default_value = "out", value_name = "DIR")]
    pub out: PathBuf,
}

#[cfg(feature = "cli")]
impl CommonArgs {
    /// Opens the chosen device (validation on whenever the layer is installed).
    pub fn open_device(&self) -> Result<Arc<Device>> {
        Device::new(&DeviceConfig { device: self.device.clone(), ..Default::default() })
    }
}

/// Options every report program (`samples/report_*.rs`, `make report`) accepts: the same
/// device choice as a lesson, and a folder for its CSV, Markdown and plots.
#[cfg(feature = "cli")]
#[derive(Clone, Debug, clap::Args)]
pub struct ReportArgs {
    /// Vulkan device to use: an index or a name fragment such as `lavapipe` or `nvidia`.
    /// Default: the PARVO_DEVICE environment variable, else the best device found.
    #[arg(long, value_name = "NAME|INDEX")]
    pub device: Option<String>,
    /// Folder the tables, CSV files and plots are written to.
    #[arg(long, default_value = "out/report", value_name = "DIR")]
    pub out: PathBuf,
}

#[cfg(feature = "cli")]
impl ReportArgs {
    /// Opens the chosen device with validation off unless `PARVO_VALIDATION` says otherwise:
    /// reports time the driver, and the layer's own work would be timed with it.
    pub fn open_device(&self) -> Result<Arc<Device>> {
        let validation = match std::env::var("PARVO_VALIDATION").as_deref() {
            Ok("1") => Some(Validation::Required),
            Ok(_) => None,
            Err(_) => Some(Validation::Off),
        };
        Device::new(&DeviceConfig { device: self.device.clone(), validation, ..Default::default() })
    }
}

/// Runs a lesson's body; prints an error as `error: ...` and exits with status 1.
pub fn main(body: impl FnOnce() -> Result<()>) -> ExitCode {
    match body() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

/// Fails if the validation layer reported anything on `device` (lessons call this last).
pub fn finish(device: &Device) -> Result<()> {
    device.instance.check_validation()
}

/// Creates the folder that will hold `path`, if it has one.
pub fn create_parent(path: &Path) -> Result<()> {
    match path.parent().filter(|d| !d.as_os_str().is_empty()) {
        Some(dir) => std::fs::create_dir_all(dir).map_err(|source| Error::Io {
            action: "cannot create folder",
            path: dir.into(),
            source,
        }),
        None => Ok(()),
    }
}

/// A `width`×`height` texture of pseudo-random opaque texels from an integer hash
/// (deterministic on every machine; `seed` picks the pattern). Any shift of the texture
/// coordinates by a fraction of a texel changes the filtered result, which is what exactness
/// tests need.
pub fn noise_texture(width: u32, height: u32, seed: u32) -> image::RgbaImage {
    image::RgbaImage::from_fn(width, height, |x, y| {
        let mut h = x.wrapping_mul(0x9E37_79B1) ^ y.wrapping_mul(0x85EB_CA77) ^ seed;
        h ^= h >> 15;
        h = h.wrapping_mul(0x2C1B_3C6D);
        h ^= h >> 12;
        let [a, b, c, _] = h.to_le_bytes();
        image::Rgba([a, b, c, 255])
    })
}

/// The path of a file under the repository's `assets/` folder, found from the crate root (so a
/// lesson finds its textures from any working directory).
pub fn asset(relative: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("assets").join(relative)
}

/// The temporary name a file is written under before it is renamed to `path`.
fn partial_path(path: &Path) -> PathBuf {
    let mut name = path.file_name().map(|n| n.to_os_string()).unwrap_or_default();
    name.push(".partial");
    path.with_file_name(name)
}

/// Renames the finished temporary file to its final name (an atomic step on one file system).
fn publish(tmp: &Path, path: &Path) -> Result<()> {
    std::fs::rename(tmp, path).map_err(|source| {
        let _ = std::fs::remove_file(tmp);
        Error::Io { action: "cannot write", path: path.into(), source }
    })?;
    eprintln!("wrote {}", path.display());
    Ok(())
}

/// Writes `img` as a PNG, creating the folder. It writes a temporary file first and renames
/// it, so a crash or a full disk never leaves a half-written PNG under the final name.
pub fn save_png(path: &Path, img: &image::RgbaImage) -> Result<()> {
    create_parent(path)?;
    let tmp = partial_path(path);
    img.save_with_format(&tmp, image::ImageFormat::Png).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        Error::Image { path: path.into(), message: format!("cannot write PNG: {e}") }
    })?;
    publish(&tmp, path)
}

/// Writes `frames` as an animated GIF that loops forever, `delay_ms` between frames, the same
/// way as [`save_png`] (folder created, temporary file, rename). Each frame gets its own
/// 256-colour palette (the image crate's NeuQuant quantiser), enough for a lesson's motion.
pub fn save_gif(path: &Path, frames: &[image::RgbaImage], delay_ms: u32) -> Result<()> {
    use image::codecs::gif::{GifEncoder, Repeat};
    create_parent(path)?;
    let tmp = partial_path(path);
    let fail = |message: String| {
        let _ = std::fs::remove_file(&tmp);
        Error::Image { path: path.into(), message }
    };
    let file = std::fs::File::create(&tmp).map_err(|e| fail(format!("cannot create: {e}")))?;
    let mut encoder = GifEncoder::new_with_speed(std::io::BufWriter::new(file), 10);
    encoder.set_repeat(Repeat::Infinite).map_err(|e| fail(format!("cannot write GIF: {e}")))?;
    let delay = image::Delay::from_numer_denom_ms(delay_ms, 1);
    for f in frames {
        encoder
            .encode_frame(image::Frame::from_parts(f.clone(), 0, 0, delay))
            .map_err(|e| fail(format!("cannot write GIF: {e}")))?;
    }
    drop(encoder);
    publish(&tmp, path)
}

/// Writes a text file (CSV, Markdown, JSON) the same way as [`save_png`]: folder created,
/// temporary file, then a rename, so no reader ever sees half a table.
pub fn write_text(path: &Path, text: &str) -> Result<()> {
    write_bytes(path, text.as_bytes())
}

/// Writes any file atomically, as [`write_text`] does (a generated mesh, a table).
pub fn write_bytes(path: &Path, bytes: &[u8]) -> Result<()> {
    create_parent(path)?;
    let tmp = partial_path(path);
    std::fs::write(&tmp, bytes).map_err(|source| {
        let _ = std::fs::remove_file(&tmp);
        Error::Io { action: "cannot write", path: path.into(), source }
    })?;
    publish(&tmp, path)
}

/// The dark gap between and around the cells of [`grid`], in pixels.
pub const GRID_GAP: u32 = 4;

/// The grey of [`grid`]'s gaps (and of the caption bands of `text::label`).
pub const GRID_GREY: u8 = 20;

/// Lays images out in a grid, `columns` wide, with a 4-pixel dark gap: lessons put the cases
/// they compare side by side in one PNG. Cells take the size of the largest image.
pub fn grid(images: &[&image::RgbaImage], columns: usize) -> image::RgbaImage {
    const GAP: u32 = GRID_GAP;
    let columns = columns.max(1);
    let rows = images.len().div_ceil(columns);
    let cw = images.iter().map(|i| i.width()).max().unwrap_or(1);
    let ch = images.iter().map(|i| i.height()).max().unwrap_or(1);
    let w = columns as u32 * cw + (columns as u32 + 1) * GAP;
    let h = rows as u32 * ch + (rows as u32 + 1) * GAP;
    let mut out = image::RgbaImage::from_pixel(w, h, image::Rgba([GRID_GREY, GRID_GREY, GRID_GREY, 255]));
    for (i, img) in images.iter().enumerate() {
        let (c, r) = ((i % columns) as u32, (i / columns) as u32);
        image::imageops::replace(&mut out, *img, i64::from(GAP + c * (cw + GAP)), i64::from(GAP + r * (ch + GAP)));
    }
    out
}
