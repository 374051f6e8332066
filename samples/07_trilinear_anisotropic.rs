//! # Lesson 07: trilinear and anisotropic filtering
//!
//! **Slides:** Part 1, topic 10, "Filtering" [Фильтрация]: trilinear and anisotropic.
//!
//! **Trilinear** filtering is bilinear inside each of the two mip levels nearest to the LOD,
//! blended by the LOD's fraction: eight texels, four from each level (Vulkan:
//! `min_filter LINEAR` + `mipmap_mode LINEAR`). It removes the noise and the level bands of
//! lesson 06, but on a surface seen at a grazing angle the pixel's footprint is long and
//! thin, and the LOD follows its *long* side, so the picture blurs across the short side.
//!
//! **Anisotropic** filtering keeps that detail. The slide explains it with **RIP maps**:
//! besides the square levels store every anisotropic halving (256×128, 128×256, 128×64, …)
//! and read the one whose aspect matches the footprint, at about 4 times the memory of the
//! texture instead of 4/3 (`engine/texture/mip_chain.rs`, `rip_map_bytes`). Real GPUs do it
//! differently, as the Vulkan spec's note describes: with `η = min(ρmax/ρmin, maxAnisotropy)`
//! take `N = ⌈η⌉` trilinear samples spread along the footprint's major axis at the finer
//! LOD `log2(ρmax/η)`, and average them. Each ×2 of the maximum doubles the samples (cost)
//! and halves the blur along the major axis, until `N` reaches the footprint's real aspect.
//!
//! lavapipe's hardware anisotropy is on/off: every level from 2 to 16 gives the same image
//! (Mesa 22 ports an elliptical weighted-average filter), at many times the cost of
//! trilinear (about 8× at 640×480 on this project's machines, 14× at 1280×720). So this lesson also runs the N-sample scheme **written out in the shader**
//! (`shaders-glsl/plane.frag`, variant `SHADER_ANISO`) where the levels really differ, and
//! compares both with trilinear.
//!
//! ## Output
//! - `out/07_trilinear.png`: trilinear, sharp near, blurred towards the horizon.
//! - `out/07_hw_aniso_x2.png` … `x16.png`: the sampler's `anisotropy` field at 2, 4, 8, 16.
//! - `out/07_shader_aniso_x2.png` … `x16.png`: the N-sample scheme with at most 2 … 16 samples.
//!
//! ## In a window
//! `--window` shows the plane live, the camera moving slowly forward as in lesson 06:
//! `+`/`-` step the anisotropy through ×1 (trilinear), ×2, ×4, ×8, ×16, `h` switches between
//! the hardware's anisotropy and the shader's N samples; drag tilts the camera, the wheel
//! zooms; `←`/`→` step through the nine pictures below.
//!
//! ## Erratum
//! The slide's RIP-map explanation is a model, not an error, but it is not what GPUs do:
//! they sample along the footprint (taught here next to it). The filtering slide's erratum,
//! bicubic reading 16 texels and not 8, is lesson 08's.
//!
//! ## Try this
//! - `--max-aniso 16` only, then compare `07_shader_aniso_x16.png` with `07_trilinear.png`
//!   near the horizon: the checker cells stay separate much further away.
//! - `--timing-frames 20` and read the printed GPU times: how much does each doubling cost?
//! - `--window`, then `h` and `+`: watch the horizon sharpen as the shader's samples double.
//! - `--lod-bias 1` on both: anisotropy cannot bring back detail that a positive bias threw away.

use std::process::ExitCode;
use std::sync::Arc;

use parvo::lesson::{self, save_png, CommonArgs, WindowArgs};
use parvo::measure::metrics::flip_mean;
use parvo::measure::stats::median;
use parvo::scene::{Frame, Key, Pointer, Scene, TargetDesc};
use parvo::scenes::plane::{plane_texture_image, PlaneCamera, PlanePass, PlaneScene, Shading, PLANE_FORMAT};
use parvo::texture::mip_chain;
use parvo::texture::MipGen;
use parvo::{vk, DescriptorSet, Device, Result, Sampler, SamplerDesc};

/// Lesson 07: trilinear against hardware and shader anisotropic filtering.
#[derive(clap::Parser, Debug)]
#[command(about = "Lesson 07: trilinear and anisotropic filtering")]
struct Args {
    #[command(flatten)]
    common: CommonArgs,
    #[command(flatten)]
    window: WindowArgs,
    /// Draw only this anisotropy level instead of all four.
    #[arg(long, value_enum)]
    max_aniso: Option<Level>,
    /// Timed frames per image (after one untimed warm-up frame). (`--frames` is the window's.)
    #[arg(long, default_value_t = 3, value_parser = clap::value_parser!(u32).range(1..=1000))]
    timing_frames: u32,
    /// LOD bias of every sampler.
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    lod_bias: f32,
    /// Image width in pixels.
    #[arg(long, default_value_t = 512, value_parser = clap::value_parser!(u32).range(16..=4096))]
    width: u32,
    /// Image height in pixels.
    #[arg(long, default_value_t = 384, value_parser = clap::value_parser!(u32).range(16..=4096))]
    height: u32,
}

/// The anisotropy levels of the slide (×2, ×4, ×8) and lavapipe's maximum, 16.
const LEVELS: [u32; 4] = [2, 4, 8, 16];

/// `--max-aniso`: one of [`LEVELS`].
#[derive(Clone, Copy, Debug, clap::ValueEnum)]
enum Level {
    /// ×2
    #[value(name = "2")]
    X2,
    /// ×4
    #[value(name = "4")]
    X4,
    /// ×8
    #[value(name = "8")]
    X8,
    /// ×16
    #[value(name = "16")]
    X16,
}

impl Level {
    /// The level as a number.
    fn samples(self) -> u32 {
        LEVELS[self as usize]
    }
}

/// The trilinear sampler (slide mode 4), REPEAT so the texture tiles the plane.
fn trilinear(lod_bias: f32) -> SamplerDesc {
    SamplerDesc {
        mag_filter: vk::Filter::LINEAR,
        min_filter: vk::Filter::LINEAR,
        mipmap_mode: vk::SamplerMipmapMode::LINEAR,
        address: [vk::SamplerAddressMode::REPEAT; 3],
        border: vk::BorderColor::FLOAT_TRANSPARENT_BLACK,
        anisotropy: None,
        lod_bias,
        min_lod: 0.0,
        max_lod: vk::LOD_CLAMP_NONE,
    }
}

/// Trilinear plus hardware anisotropy of at most `level` (checked against the device's
/// `samplerAnisotropy` feature and `maxSamplerAnisotropy` by `Sampler::new`).
fn hardware_anisotropic(level: u32, lod_bias: f32) -> SamplerDesc {
    SamplerDesc { anisotropy: Some(level as f32), ..trilinear(lod_bias) }
}

/// One rendered configuration: its name, image and median GPU milliseconds.
struct Rendered {
    /// File-name stem, e.g. `hw_aniso_x4`.
    pub name: String,
    /// The picture.
    pub image: image::RgbaImage,
    /// Median GPU time of the timed frames.
    pub gpu_ms: f64,
}

/// How fast the camera moves forward in world units per second, as in lesson 06; time 0 is
/// the still pictures' camera.
const CAMERA_SPEED: f32 = 0.25;

/// The plane's camera at animation time `time`.
fn camera_at(time: f64) -> PlaneCamera {
    PlaneCamera { forward: CAMERA_SPEED * time as f32, ..PlaneCamera::CLASSIC }
}

/// Renders trilinear, hardware anisotropy and shader anisotropy at each of `levels`, at
/// animation time `time`.
fn render_all(
    device: &Arc<Device>,
    size: (u32, u32),
    levels: &[u32],
    (frames, time): (u32, f64),
    lod_bias: f32,
) -> Result<Vec<Rendered>> {
    // The exact chain in linear light: the differences between filters are then the
    // filters', not the chain's.
    let texture = plane_texture_image(device, MipGen::Exact)?;
    let scene = PlaneScene::new(device, &texture, size, camera_at(time))?;
    let tri = Sampler::new(device, "trilinear", trilinear(lod_bias))?;
    let mut out = Vec::new();
    let mut draw = |name: String, sampler: &Arc<Sampler>, shading: Shading| -> Result<()> {
        let (image, times) = scene.render_timed(sampler, shading, 1, frames)?;
        out.push(Rendered { name, image, gpu_ms: median(&times) });
        Ok(())
    };
    draw("trilinear".into(), &tri, Shading::Hardware)?;
    for &n in levels {
        let hw = Sampler::new(device, &format!("anisotropy x{n}"), hardware_anisotropic(n, lod_bias))?;
        draw(format!("hw_aniso_x{n}"), &hw, Shading::Hardware)?;
    }
    for &n in levels {
        // The shader does the anisotropic part; the sampler stays trilinear.
        draw(format!("shader_aniso_x{n}"), &tri, Shading::ShaderAnisotropic(n))?;
    }
    Ok(out)
}

fn run(args: Args) -> Result<()> {
    let device = args.common.open_device()?;
    let levels: Vec<u32> = match args.max_aniso {
        Some(level) => vec![level.samples()],
        None => LEVELS.to_vec(),
    };
    let timing = (args.timing_frames, args.window.time);
    let rendered = render_all(&device, (args.width, args.height), &levels, timing, args.lod_bias)?;
    let tri = &rendered[0];
    for r in &rendered {
        save_png(&args.common.out.join(format!("07_{}.png", r.name)), &r.image)?;
        let same_as_tri = if r.name == tri.name {
            String::new()
        } else {
            format!(", FLIP vs trilinear {:.4}", flip_mean(&tri.image, &r.image))
        };
        println!("{:<16} {:>8.2} GPU ms{same_as_tri}", r.name, r.gpu_ms);
    }
    let hw: Vec<&Rendered> = rendered.iter().filter(|r| r.name.starts_with("hw_")).collect();
    let identical = hw.windows(2).all(|w| w[0].image == w[1].image);
    println!(
        "hardware anisotropy levels {} on {}",
        if identical { "give byte-identical images (on/off)" } else { "differ" },
        device.name()
    );
    let base = mip_chain::memory(256, 256, 1, 4);
    let rip = mip_chain::rip_map_bytes(256, 256, 4);
    println!(
        "memory of the 256x256 texture: {} B alone, {} B with mipmaps (x{:.2}), {} B as a RIP map (x{:.2})",
        base.base_bytes,
        base.chain_bytes,
        base.ratio(),
        rip,
        rip as f64 / base.base_bytes as f64
    );
    lesson::finish(&device)
}

/// The lesson's nine pictures, in the order `←`/`→` steps through them.
const PICTURES: [&str; 9] = [
    "07_trilinear",
    "07_hw_aniso_x2",
    "07_hw_aniso_x4",
    "07_hw_aniso_x8",
    "07_hw_aniso_x16",
    "07_shader_aniso_x2",
    "07_shader_aniso_x4",
    "07_shader_aniso_x8",
    "07_shader_aniso_x16",
];

/// The window's keys (`--help` lists them too).
const CONTROLS: &[(&str, &str)] = &[
    ("+/-", "anisotropy up/down: x1 (trilinear), x2, x4, x8, x16"),
    ("h", "the hardware's anisotropy / the shader's N samples"),
    ("r", "reset the camera"),
    ("drag", "tilt the camera (pitch)"),
    ("wheel", "zoom (field of view)"),
];

/// The lesson in a window: the plane with trilinear or one anisotropy level, done by the
/// sampler or by the shader, the camera moving forward with time.
struct AnisoScene {
    pass: PlanePass,
    /// 1 (trilinear), 2, 4, 8 or 16.
    level: u32,
    shader: bool,
    lod_bias: f32,
    camera: PlaneCamera,
    // The sampler of the current setting, inside the set (made when the setting changes).
    set: DescriptorSet,
    device: Arc<Device>,
}

impl AnisoScene {
    fn new(device: &Arc<Device>, lod_bias: f32) -> Result<Self> {
        let pass = PlanePass::new(device, &plane_texture_image(device, MipGen::Exact)?)?;
        let sampler = Sampler::new(device, "trilinear", trilinear(lod_bias))?;
        let set = pass.descriptor_set(&sampler)?;
        Ok(AnisoScene {
            pass,
            level: 1,
            shader: false,
            lod_bias,
            camera: PlaneCamera::CLASSIC,
            set,
            device: device.clone(),
        })
    }

    /// The sampler for the setting: the shader's scheme samples through a trilinear sampler.
    fn rebuild(&mut self) -> Result<()> {
        let desc = if self.level == 1 || self.shader {
            trilinear(self.lod_bias)
        } else {
            hardware_anisotropic(self.level, self.lod_bias)
        };
        let sampler = Sampler::new(&self.device, "plane sampler", desc)?;
        self.set = self.pass.descriptor_set(&sampler)?;
        Ok(())
    }
}

impl Scene for AnisoScene {
    fn name(&self) -> &str {
        "07_trilinear_anisotropic"
    }

    fn status(&self) -> String {
        match (self.level, self.shader) {
            (1, _) => "trilinear (x1)".to_string(),
            (n, false) => format!("hardware anisotropy x{n}"),
            (n, true) => format!("shader anisotropy x{n} ({n} trilinear samples)"),
        }
    }

    fn controls(&self) -> &'static [(&'static str, &'static str)] {
        CONTROLS
    }

    fn key(&mut self, key: Key) -> Result<bool> {
        match key {
            Key::Plus if self.level < 16 => self.level *= 2,
            Key::Minus if self.level > 1 => self.level /= 2,
            Key::Char('h') => self.shader = !self.shader,
            Key::Char('r') => {
                self.camera = PlaneCamera::CLASSIC;
                return Ok(true);
            }
            _ => return Ok(false),
        }
        self.rebuild()?;
        Ok(true)
    }

    fn pointer(&mut self, input: Pointer) -> bool {
        self.camera.pointer(input)
    }

    fn pictures(&self) -> &'static [&'static str] {
        &PICTURES
    }

    fn show_picture(&mut self, index: usize) -> Result<()> {
        (self.level, self.shader) = match index {
            0 => (1, false),
            1..=4 => (LEVELS[index - 1], false),
            _ => (LEVELS[(index - 5).min(3)], true),
        };
        self.rebuild()
    }

    fn picture(&self) -> Option<usize> {
        let i = LEVELS.iter().position(|&l| l == self.level);
        Some(match (i, self.shader) {
            (None, _) => 0,
            (Some(i), false) => 1 + i,
            (Some(i), true) => 5 + i,
        })
    }

    fn animates(&self) -> bool {
        true
    }

    fn target(&self) -> TargetDesc {
        TargetDesc { format: PLANE_FORMAT, depth: false }
    }

    fn record(&mut self, frame: &mut Frame<'_>) -> Result<()> {
        let camera = PlaneCamera { forward: self.camera.forward + CAMERA_SPEED * frame.time as f32, ..self.camera };
        let shading =
            if self.shader && self.level > 1 { Shading::ShaderAnisotropic(self.level) } else { Shading::Hardware };
        self.pass.record(frame.cmd, frame.target, &camera, &self.set, shading)
    }
}

fn main() -> ExitCode {
    let args: Args = lesson::parse(CONTROLS);
    let (window, common, size) = (args.window.clone(), args.common.clone(), (args.width, args.height));
    let lod_bias = args.lod_bias;
    lesson::run(window, common, size, |device| AnisoScene::new(device, lod_bias), || run(args))
}

#[cfg(test)]
mod tests {
    //! Lesson 07: screenshots of trilinear, hardware and shader anisotropy, and what each buys
    //! against the supersampled ground truth.

    use super::*;
    use parvo::measure::metrics::flip_mean;
    use parvo::measure::screenshot::{assert_clean, check_screenshot, lavapipe, Thresholds};
    use parvo::scenes::plane::{ground_truth, plane_texture, PlaneCamera};

    const SIZE: (u32, u32) = (256, 192);

    /// Every image of the lesson. Threshold: smooth filtered images, byte-identical run to run on
    /// lavapipe; mean FLIP 0.01 leaves room for other CPUs' rounding (as in lesson 01). The
    /// difference between trilinear and anisotropy ×16 is several times larger (checked below),
    /// so a sampler that silently ignored the anisotropy field would fail.
    #[test]
    fn screenshots() {
        let device = lavapipe();
        let rendered = render_all(&device, SIZE, &LEVELS, (1, 0.0), 0.0).unwrap();
        let t = Thresholds { mean: 0.01, percentile: Some((0.99, 0.3)) };
        for r in &rendered {
            check_screenshot(&format!("07_{}", r.name), &r.image, t);
        }
        let tri = &rendered[0].image;
        let by_name = |n: &str| &rendered.iter().find(|r| r.name == n).unwrap().image;
        for name in ["hw_aniso_x16", "shader_aniso_x16"] {
            let m = flip_mean(tri, by_name(name));
            assert!(m > 2.0 * t.mean, "{name} differs from trilinear only by {m}");
        }
        assert_clean(&device);
    }

    /// Anisotropy is closer to the ground truth than trilinear, and the shader's N-sample scheme
    /// improves from ×2 to ×16 (the levels differ, unlike lavapipe's on/off hardware path).
    #[test]
    fn anisotropy_is_closer_to_the_ground_truth() {
        let device = lavapipe();
        let rendered = render_all(&device, SIZE, &[2, 16], (1, 0.0), 0.0).unwrap();
        let truth = ground_truth(&PlaneCamera::CLASSIC, &plane_texture(256), SIZE);
        let err = |n: &str| flip_mean(&truth, &rendered.iter().find(|r| r.name == n).unwrap().image);
        let (tri, hw, s2, s16) =
            (err("trilinear"), err("hw_aniso_x16"), err("shader_aniso_x2"), err("shader_aniso_x16"));
        println!(
            "FLIP against ground truth: trilinear {tri:.4}, hardware x16 {hw:.4}, shader x2 {s2:.4}, shader x16 {s16:.4}"
        );
        assert!(hw < tri && s16 < tri, "anisotropy must beat trilinear");
        assert!(s16 < s2, "shader x16 ({s16}) must beat shader x2 ({s2})");
        assert_clean(&device);
    }
}
