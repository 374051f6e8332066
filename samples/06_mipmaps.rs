//! # Lesson 06: minification and mipmaps
//!
//! **Slides:** Part 1, topics 8 and 9, "Mipmaps" [MIP-текстурирование] and minification with
//! mipmaps.
//!
//! When a surface is far away, one pixel covers many texels. Sampling one of them (or four,
//! bilinearly) picks texels almost at random: the picture shows noise and moiré, and it
//! flickers when the camera moves. A **mip chain** stores the texture again at ½, ¼, … of its
//! size down to 1×1 (each dimension halving and clamped at 1: the slide's 256×64 chain has 9
//! levels), about one third more memory. The sampler measures the pixel's footprint in
//! texels (the LOD, λ = log2 of the footprint) and reads the level that fits. Vulkan has two
//! fields for the four minification modes of the slide: `min_filter` (nearest or bilinear
//! inside a level) and `mipmap_mode` (the nearest level, or a blend of the two nearest).
//!
//! This lesson fills the chain the classic GPU way, **the blit loop**: each level is a
//! linear-filtered `vkCmdBlitImage` of the previous one, with the barriers that move each
//! level from "written" to "read" in between. Read it beside this lesson in
//! `engine/texture/blit_chain.rs` (`record_blit_chain`, every barrier explained): it lives in
//! the engine because the filtering report and the tests use the same loop. (The exact
//! alternative, an area-weighted box filter in linear light, is `MipChain::build`:
//! `--mipgen exact`.) It then draws the textured ground plane to the horizon
//! without mipmaps and with each of the four modes, and with *tinted* levels so you can see
//! where the sampler switches from one level to the next.
//!
//! ## Output
//! - `out/06_no_mipmaps.png`: nearest, no mip chain: the far half is noise (the slide's
//!   "random texels, lost detail, flicker").
//! - `out/06_nearest_mipmap_nearest.png`, `06_linear_mipmap_nearest.png`,
//!   `06_nearest_mipmap_linear.png`, `06_linear_mipmap_linear.png`: the four modes.
//! - `out/06_tinted_levels.png`: every level tinted (level 0 untinted, 1 red, 2 green, 3
//!   blue, …) and `linear-mipmap-nearest`: sharp bands where the level switches (the slide's
//!   "visible boundary between mip levels"). `06_tinted_trilinear.png`: the same with
//!   `linear-mipmap-linear`, where the bands blend smoothly.
//! - `out/06_flicker.gif`: flicker as motion, the camera moving forward about one texel a
//!   frame: without mipmaps (left) the far plane sparkles, with trilinear (right) it glides.
//! - `out/06_flicker.png`: the same in a still picture: how much each pixel changes between
//!   two frames about one texel apart (×4). Without mipmaps the far half changes everywhere;
//!   with trilinear the far half is almost black, and only near the camera, where a texel
//!   covers several pixels and really moves by about a pixel, both change.
//! - `out/06_chain_256x64.png`: the slide's non-square 256×64 chain, read back from the GPU
//!   level by level (256×64, 128×32, …, 2×1, 1×1), each enlarged with nearest filtering so
//!   even the last level is visible, its size written under it.
//!
//! ## In a window
//! `--window` shows the plane live, the camera moving slowly forward, so the flicker of the
//! no-mipmap picture is seen as what it is: motion. `m` steps through the four modes, `n`
//! switches the mip chain off and on (the flicker comes and goes), `t` tints the levels,
//! `+`/`-` change the LOD bias; drag tilts the camera, the wheel zooms (field of view);
//! `←`/`→` step through the pictures below. The window draws the same [`MipmapScene`] the
//! PNGs are rendered from, so a capture and a PNG of the same setting and `--time` agree.
//!
//! ## Erratum on the slide
//! The slide labels its second mode "nearest-mipmap-linear" and its third
//! "linear-mipmap-nearest". In OpenGL's naming (filter first, then mip selection) the second,
//! bilinear inside the nearest level, is `GL_LINEAR_MIPMAP_NEAREST`, and the third, nearest
//! texel in each of the two nearest levels then blended, is `GL_NEAREST_MIPMAP_LINEAR`. The
//! slide swapped them; the presets in `engine/vulkan/sampler.rs` give all three namings.
//!
//! ## Try this
//! - `--mode nearest-mipmap-nearest --lod-bias -2` and watch the noise come back near the
//!   horizon (a negative bias picks too detailed a level).
//! - `--lod-bias 1.5` for the opposite mistake: everything blurs.
//! - `--window`, then `n`: watch the far half sparkle while the camera moves, and calm down
//!   when the mip chain comes back.
//! - `--mipgen exact` and compare `06_linear_mipmap_linear.png` with the blit version: with a
//!   power-of-two texture they nearly agree; lesson tests show where they differ (odd sizes).

use std::process::ExitCode;
use std::sync::Arc;

use parvo::lesson::{self, save_png, CommonArgs, WindowArgs};
use parvo::scene::{render_headless, Frame, Key, Pointer, Scene, TargetDesc};
use parvo::scenes::plane::{
    plane_texture, plane_texture_image, PlaneCamera, PlanePass, PlaneScene, Shading, PLANE_FORMAT,
};
use parvo::text::label;
use parvo::texture::mip_chain::{self, FilterMode, MipChain};
use parvo::texture::{blit_chain, MipGen};
use parvo::{texture, vk, DescriptorSet, Device, Image, Result, Sampler, SamplerDesc};

/// Lesson 06: minification, mip chains and the four mip modes.
#[derive(clap::Parser, Debug)]
#[command(about = "Lesson 06: minification, mipmaps and the four mip modes")]
struct Args {
    #[command(flatten)]
    common: CommonArgs,
    #[command(flatten)]
    window: WindowArgs,
    /// Which plane images to draw: all, or one mode (`none` = no mipmaps).
    #[arg(long, value_enum, default_value_t = ModeArg::All)]
    mode: ModeArg,
    /// How the mip chain is made: GPU blits (the classic loop) or the exact CPU area filter.
    #[arg(long, value_enum, default_value_t = MipGen::Blit)]
    mipgen: MipGen,
    /// Added to every LOD (negative: sharper and noisier, positive: blurrier).
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    lod_bias: f32,
    /// Image width in pixels.
    #[arg(long, default_value_t = 512, value_parser = clap::value_parser!(u32).range(16..=4096))]
    width: u32,
    /// Image height in pixels.
    #[arg(long, default_value_t = 384, value_parser = clap::value_parser!(u32).range(16..=4096))]
    height: u32,
}

/// `--mode`: all images, or one of [`MODES`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum ModeArg {
    /// Every mode.
    All,
    /// No mipmaps (level 0 only).
    None,
    /// Slide mode 1.
    NearestMipmapNearest,
    /// Slide mode 2 (the slide calls it "nearest-mipmap-linear").
    LinearMipmapNearest,
    /// Slide mode 3 (the slide calls it "linear-mipmap-nearest").
    NearestMipmapLinear,
    /// Slide mode 4, trilinear.
    LinearMipmapLinear,
}

impl ModeArg {
    /// Whether the image of `MODES[index]` is wanted.
    fn wants(self, index: usize) -> bool {
        self == ModeArg::All || self as usize - 1 == index
    }
}

/// A sampler for the plane with every field written out. Only three fields choose the mode:
/// `min_filter` (nearest or bilinear *inside* a level), `mipmap_mode` (the nearest level, or
/// a blend of the two nearest) and `max_lod` (0 = level 0 only, i.e. no mipmapping).
const fn mode_sampler(min_filter: vk::Filter, mipmap_mode: vk::SamplerMipmapMode, max_lod: f32) -> SamplerDesc {
    SamplerDesc {
        // Near the camera the plane is magnified; use the same filter there, as the
        // engine's presets do, so each image shows one filter.
        mag_filter: min_filter,
        min_filter,
        mipmap_mode,
        // The texture tiles the plane.
        address: [vk::SamplerAddressMode::REPEAT; 3],
        border: vk::BorderColor::FLOAT_TRANSPARENT_BLACK,
        anisotropy: None,
        lod_bias: 0.0,
        min_lod: 0.0,
        max_lod,
    }
}

/// The four modes of the slide plus "no mipmaps", in slide order, with file names. The names
/// are OpenGL's (filter, then mip selection); the slide swaps modes 2 and 3 (see above).
const MODES: [(&str, SamplerDesc); 5] = {
    use vk::Filter as F;
    use vk::SamplerMipmapMode as M;
    [
        // max_lod 0: the sampler never leaves level 0, whatever the footprint.
        ("no_mipmaps", mode_sampler(F::NEAREST, M::NEAREST, 0.0)),
        // Slide mode 1, GL_NEAREST_MIPMAP_NEAREST.
        ("nearest_mipmap_nearest", mode_sampler(F::NEAREST, M::NEAREST, vk::LOD_CLAMP_NONE)),
        // Slide mode 2 (the slide: "nearest-mipmap-linear"), GL_LINEAR_MIPMAP_NEAREST.
        ("linear_mipmap_nearest", mode_sampler(F::LINEAR, M::NEAREST, vk::LOD_CLAMP_NONE)),
        // Slide mode 3 (the slide: "linear-mipmap-nearest"), GL_NEAREST_MIPMAP_LINEAR.
        ("nearest_mipmap_linear", mode_sampler(F::NEAREST, M::LINEAR, vk::LOD_CLAMP_NONE)),
        // Slide mode 4, GL_LINEAR_MIPMAP_LINEAR: trilinear.
        ("linear_mipmap_linear", mode_sampler(F::LINEAR, M::LINEAR, vk::LOD_CLAMP_NONE)),
    ]
};

/// The tint of level `level`: level 0 white (untinted), then red, green, blue, yellow,
/// magenta, cyan, orange, and grey for the rest.
fn tint(level: usize) -> [f32; 3] {
    const TINTS: [[f32; 3]; 8] = [
        [1.0, 1.0, 1.0],
        [1.0, 0.25, 0.25],
        [0.3, 1.0, 0.3],
        [0.35, 0.45, 1.0],
        [1.0, 1.0, 0.2],
        [1.0, 0.3, 1.0],
        [0.3, 1.0, 1.0],
        [1.0, 0.6, 0.2],
    ];
    TINTS.get(level).copied().unwrap_or([0.5, 0.5, 0.5])
}

/// A chain whose every level is multiplied by its [`tint`] (in linear light), so the picture
/// shows which level the sampler read.
fn tinted_levels(chain: &MipChain) -> Vec<Vec<u8>> {
    let mut tinted = chain.clone();
    for (l, level) in tinted.levels.iter_mut().enumerate() {
        let t = tint(l);
        for texel in &mut level.texels {
            for c in 0..3 {
                texel[c] *= t[c];
            }
        }
    }
    tinted.to_bytes()
}

/// The slide's chain, level by level: each level enlarged with nearest filtering (every texel
/// a block of k×k pixels, k as large as fits 256×64) so even the 1×1 level can be seen, with
/// its size and the enlargement written under it, three levels a row.
fn chain_picture(levels: &[(u32, u32, Vec<u8>)]) -> Result<image::RgbaImage> {
    let mut cells = Vec::new();
    for (w, h, bytes) in levels {
        let level = image::RgbaImage::from_raw(*w, *h, bytes.clone())
            .ok_or_else(|| parvo::Error::invalid("chain level", format!("{} bytes for {w}x{h}", bytes.len())))?;
        let k = (256 / w).min(64 / h).max(1);
        let big = image::imageops::resize(&level, w * k, h * k, image::imageops::FilterType::Nearest);
        let mut cell = image::RgbaImage::from_pixel(256, 64, image::Rgba([48, 48, 48, 255]));
        image::imageops::replace(&mut cell, &big, i64::from((256 - w * k) / 2), i64::from((64 - h * k) / 2));
        let caption = if k == 1 { format!("{w}×{h}") } else { format!("{w}×{h}, shown ×{k}") };
        cells.push(label::captioned_below(&cell, &[&caption])?);
    }
    Ok(lesson::grid(&cells.iter().collect::<Vec<_>>(), 3))
}

/// A 256×64 texture for the non-square chain: a hue ramp across, bars every 16 texels.
fn slide_texture() -> image::RgbaImage {
    image::RgbaImage::from_fn(256, 64, |x, y| {
        if x % 32 < 2 || y % 16 < 2 {
            return image::Rgba([20, 20, 20, 255]);
        }
        let t = x as f32 / 255.0;
        let r = (255.0 * (1.0 - t)) as u8;
        let b = (255.0 * t) as u8;
        let g = (40 + y * 3) as u8;
        image::Rgba([r, g, b, 255])
    })
}

/// Generates the slide's 256×64 chain with GPU blits and reads every level back.
fn slide_chain(device: &Arc<Device>) -> Result<Vec<(u32, u32, Vec<u8>)>> {
    let tex = slide_texture();
    let format = vk::Format::R8G8B8A8_SRGB;
    let image = blit_chain::upload_with_blits(device, "256x64 chain", tex.as_raw(), tex.dimensions(), format)?;
    (0..image.desc.mip_levels)
        .map(|l| {
            let e = image.level_extent(l);
            Ok((
                e.width,
                e.height,
                mip_chain::read_level(device, &image, l, vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL)?,
            ))
        })
        .collect()
}

/// The plane's texture (256×256 sRGB) with every level tinted by [`tint`] (tinting needs the
/// CPU chain, so it uses the exact filter).
fn tinted_plane_texture(device: &Arc<Device>) -> Result<Arc<Image>> {
    let tex = plane_texture(256);
    let chain = MipChain::build(tex.as_raw(), [256, 256, 1], FilterMode::Srgb)?;
    texture::upload_levels(
        device,
        "tinted plane texture",
        &tinted_levels(&chain),
        (256, 256),
        vk::Format::R8G8B8A8_SRGB,
    )
}

/// Draws the plane with `sampler` from `camera` (REPEAT is set here: the texture tiles the plane).
fn render_plane_from(
    device: &Arc<Device>,
    texture: &Arc<Image>,
    sampler: SamplerDesc,
    size: (u32, u32),
    camera: PlaneCamera,
) -> Result<image::RgbaImage> {
    let scene = PlaneScene::new(device, texture, size, camera)?;
    let sampler = Sampler::new(device, "plane sampler", sampler.with_address(vk::SamplerAddressMode::REPEAT))?;
    scene.render(&sampler, Shading::Hardware)
}

/// Flicker, made visible in a still picture: the plane drawn twice from `start`, the camera
/// moved forward by `step` world units in between (0.01 is about one texel: a tiny move). Returns the
/// per-pixel change (×4, as grey) and its mean over the upper half of the image (the far
/// plane and the sky) in 8-bit levels. Without mipmaps far pixels jump to unrelated texels
/// (the slide's flicker); with mipmaps they change about as little as the camera moved.
fn flicker(
    device: &Arc<Device>,
    texture: &Arc<Image>,
    sampler: SamplerDesc,
    size: (u32, u32),
    start: PlaneCamera,
    step: f32,
) -> Result<(image::RgbaImage, f64)> {
    let a = render_plane_from(device, texture, sampler, size, start)?;
    let b = render_plane_from(device, texture, sampler, size, PlaneCamera { forward: start.forward + step, ..start })?;
    let mut far = (0.0f64, 0u64);
    let diff = image::RgbaImage::from_fn(size.0, size.1, |x, y| {
        let (p, q) = (a.get_pixel(x, y), b.get_pixel(x, y));
        let d = (0..3).map(|c| i32::from(p[c]).abs_diff(i32::from(q[c]))).max().unwrap_or(0);
        if y < size.1 / 2 {
            far = (far.0 + f64::from(d), far.1 + 1);
        }
        let g = (d * 4).min(255) as u8;
        image::Rgba([g, g, g, 255])
    });
    Ok((diff, far.0 / far.1.max(1) as f64))
}

/// The still flicker picture: the per-pixel change without mipmaps and with trilinear side by
/// side, labelled (unless `bare`: the picture as the window would show it).
fn flicker_picture(none: &image::RgbaImage, tri: &image::RgbaImage, bare: bool) -> Result<image::RgbaImage> {
    if bare {
        return Ok(lesson::grid(&[none, tri], 2));
    }
    let grid = label::labelled_grid(&[(none, "no mipmaps"), (tri, "trilinear (mode 4)")], 2)?;
    label::captioned_below(&grid, &["change of each pixel (×4) when the camera moves about one texel forward"])
}

/// `frames` frames of the plane seen from a camera moving forward by about one texel (0.01
/// world units) a frame from `start`, without mipmaps (left) and with trilinear (right): the
/// far plane sparkles on the left and glides on the right. One scene per filter, made once;
/// only the camera changes from frame to frame.
fn flicker_animation(
    device: &Arc<Device>,
    texture: &Arc<Image>,
    size: (u32, u32),
    start: PlaneCamera,
    frames: u32,
) -> Result<Vec<image::RgbaImage>> {
    let repeat = vk::SamplerAddressMode::REPEAT;
    let mut sides = Vec::new();
    for desc in [SamplerDesc::NEAREST, SamplerDesc::LINEAR_MIPMAP_LINEAR] {
        let sampler = Sampler::new(device, "flicker sampler", desc.with_address(repeat))?;
        sides.push((PlaneScene::new(device, texture, size, start)?, sampler));
    }
    (0..frames)
        .map(|f| {
            let images = sides
                .iter_mut()
                .map(|(scene, sampler)| {
                    scene.camera = PlaneCamera { forward: start.forward + 0.01 * f as f32, ..start };
                    scene.render(sampler, Shading::Hardware)
                })
                .collect::<Result<Vec<_>>>()?;
            label::labelled_grid(&[(&images[0], "no mipmaps"), (&images[1], "trilinear (mode 4)")], 2)
        })
        .collect()
}

/// How fast the camera moves forward, in world units per second (1 unit = 128 texels of the
/// plane): slow enough to follow, fast enough that the far plane sparkles without mipmaps.
/// Time 0 is the lesson's still pictures (`PlaneCamera::CLASSIC`).
const CAMERA_SPEED: f32 = 0.25;

/// The plane pictures the lesson writes, in the order `←`/`→` steps through them; the first
/// (no mipmaps: the problem) is where the window starts.
const PICTURES: [&str; 7] = [
    "06_no_mipmaps",
    "06_nearest_mipmap_nearest",
    "06_linear_mipmap_nearest",
    "06_nearest_mipmap_linear",
    "06_linear_mipmap_linear",
    "06_tinted_levels",
    "06_tinted_trilinear",
];

/// What each picture of [`PICTURES`] is, written into it (issue: a picture should say what it
/// shows): the slide's mode number and name, OpenGL's name and Vulkan's fields.
const CAPTIONS: [[&str; 2]; 7] = [
    ["no mipmaps: level 0 only", "Vulkan: min_filter NEAREST, max_lod 0"],
    [
        "slide mode 1 \"nearest-mipmap-nearest\": GL_NEAREST_MIPMAP_NEAREST",
        "Vulkan: min_filter NEAREST, mipmap_mode NEAREST",
    ],
    [
        "slide mode 2 (slide: \"nearest-mipmap-linear\"): GL_LINEAR_MIPMAP_NEAREST",
        "Vulkan: min_filter LINEAR, mipmap_mode NEAREST",
    ],
    [
        "slide mode 3 (slide: \"linear-mipmap-nearest\"): GL_NEAREST_MIPMAP_LINEAR",
        "Vulkan: min_filter NEAREST, mipmap_mode LINEAR",
    ],
    [
        "slide mode 4 \"linear-mipmap-linear\" (trilinear): GL_LINEAR_MIPMAP_LINEAR",
        "Vulkan: min_filter LINEAR, mipmap_mode LINEAR",
    ],
    [
        "tinted levels, mode 2: level 0 untinted, 1 red, 2 green, 3 blue, 4 yellow",
        "sharp bands where the sampler switches levels",
    ],
    ["tinted levels, mode 4 (trilinear)", "the bands blend: two levels are mixed"],
];

/// Picture `index` of [`PICTURES`] with its [`CAPTIONS`] above it.
fn captioned(index: usize, img: &image::RgbaImage) -> Result<image::RgbaImage> {
    label::captioned(img, &CAPTIONS[index])
}

/// The keys of the window (`--help` lists them too).
const CONTROLS: &[(&str, &str)] = &[
    ("m", "next of the slide's four mip modes"),
    ("n", "mip chain off/on (off: level 0 only, the far plane sparkles)"),
    ("t", "tinted levels off/on (which level the sampler reads)"),
    ("+/-", "LOD bias up/down by 0.5"),
    ("r", "reset the camera"),
    ("drag", "tilt the camera (pitch)"),
    ("wheel", "zoom (field of view)"),
];

/// The lesson's scene: the plane with one of the four modes, the mip chain on or off, plain
/// or tinted levels, a LOD bias, the camera moving forward with time. The PNGs and the
/// window are both drawn from it.
struct MipmapScene {
    plain: PlanePass,
    tinted: PlanePass,
    /// Index into [`MODES`] of the slide mode, 1..=4.
    mode: usize,
    mips: bool,
    tint: bool,
    lod_bias: f32,
    camera: PlaneCamera,
    // The sampler of the current setting, inside the set (made when a setting changes,
    // never per frame).
    set: DescriptorSet,
    device: Arc<Device>,
}

impl MipmapScene {
    /// The scene with the plane texture's chain made by `mipgen`, showing picture 0.
    fn new(device: &Arc<Device>, mipgen: MipGen, lod_bias: f32) -> Result<Self> {
        let plain = PlanePass::new(device, &plane_texture_image(device, mipgen)?)?;
        let tinted = PlanePass::new(device, &tinted_plane_texture(device)?)?;
        let sampler = Sampler::new(device, "plane sampler", MODES[0].1)?;
        let set = plain.descriptor_set(&sampler)?;
        let mut scene = MipmapScene {
            plain,
            tinted,
            mode: 1,
            mips: false,
            tint: false,
            lod_bias,
            camera: PlaneCamera::CLASSIC,
            set,
            device: device.clone(),
        };
        scene.show_picture(0)?;
        Ok(scene)
    }

    /// The sampler of the current setting: the mode's filters, its mip chain or level 0 only
    /// (`max_lod` 0, as the no-mipmap picture), and the bias.
    fn sampler_desc(&self) -> SamplerDesc {
        let mode = MODES[self.mode].1;
        let max_lod = if self.mips { mode.max_lod } else { 0.0 };
        SamplerDesc { max_lod, lod_bias: self.lod_bias, ..mode }
    }

    /// A new sampler and descriptor set for the current setting (the caller has waited for
    /// the GPU, so the old set may go).
    fn rebuild(&mut self) -> Result<()> {
        let sampler = Sampler::new(&self.device, "plane sampler", self.sampler_desc())?;
        let pass = if self.tint { &self.tinted } else { &self.plain };
        self.set = pass.descriptor_set(&sampler)?;
        Ok(())
    }
}

impl Scene for MipmapScene {
    fn name(&self) -> &str {
        "06_mipmaps"
    }

    fn status(&self) -> String {
        format!(
            "{}, mip chain {}{}, LOD bias {:+.1}",
            MODES[self.mode].0.replace('_', "-"),
            if self.mips { "on" } else { "off (level 0 only)" },
            if self.tint { ", levels tinted" } else { "" },
            self.lod_bias
        )
    }

    fn controls(&self) -> &'static [(&'static str, &'static str)] {
        CONTROLS
    }

    fn key(&mut self, key: Key) -> Result<bool> {
        match key {
            Key::Char('m') => self.mode = self.mode % 4 + 1,
            Key::Char('n') => self.mips = !self.mips,
            Key::Char('t') => self.tint = !self.tint,
            Key::Plus => self.lod_bias = (self.lod_bias + 0.5).min(8.0),
            Key::Minus => self.lod_bias = (self.lod_bias - 0.5).max(-8.0),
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
        // Picture 0 is slide mode 1 without its chain; 1..=4 the four modes; then the tinted
        // levels with mode 2 (bands) and mode 4 (blended).
        (self.mode, self.mips, self.tint) = match index {
            0 => (1, false, false),
            1..=4 => (index, true, false),
            5 => (2, true, true),
            _ => (4, true, true),
        };
        self.rebuild()
    }

    fn picture(&self) -> Option<usize> {
        match (self.mode, self.mips, self.tint) {
            (1, false, false) => Some(0),
            (m, true, false) => Some(m),
            (2, true, true) => Some(5),
            (4, true, true) => Some(6),
            _ => None,
        }
    }

    fn animates(&self) -> bool {
        true
    }

    fn target(&self) -> TargetDesc {
        TargetDesc { format: PLANE_FORMAT, depth: false }
    }

    fn record(&mut self, frame: &mut Frame<'_>) -> Result<()> {
        let camera = PlaneCamera { forward: self.camera.forward + CAMERA_SPEED * frame.time as f32, ..self.camera };
        let pass = if self.tint { &self.tinted } else { &self.plain };
        pass.record(frame.cmd, frame.target, &camera, &self.set, Shading::Hardware)
    }
}

fn run(args: Args) -> Result<()> {
    let device = args.common.open_device()?;
    let out = &args.common.out;
    let size = (args.width, args.height);

    // The slide's chain: 9 levels for 256×64, each dimension clamped at 1.
    let chain = slide_chain(&device)?;
    let sizes: Vec<String> = chain.iter().map(|(w, h, _)| format!("{w}x{h}")).collect();
    println!("256x64 chain, {} levels: {}", chain.len(), sizes.join(", "));
    let m = mip_chain::memory(256, 64, 1, 4);
    println!(
        "memory: {} bytes without the chain, {} with it (x{:.3}, the slide's 'one third more')",
        m.base_bytes,
        m.chain_bytes,
        m.ratio()
    );
    save_png(&out.join("06_chain_256x64.png"), &chain_picture(&chain)?)?;

    let texture = plane_texture_image(&device, args.mipgen)?;
    let plane = mip_chain::memory(256, 256, 1, 4);
    println!(
        "plane texture 256x256 RGBA8: {} bytes alone, {} with its {} levels; the driver allocated {} bytes",
        plane.base_bytes, plane.chain_bytes, texture.desc.mip_levels, texture.memory_bytes
    );
    // The five mode pictures and the two tinted ones, drawn by the scene the window shows, at
    // `--time` (0: the camera at its start).
    let time = args.window.time;
    let mut scene = MipmapScene::new(&device, args.mipgen, args.lod_bias)?;
    for (i, name) in PICTURES.iter().enumerate() {
        if i < MODES.len() && !args.mode.wants(i) {
            continue;
        }
        scene.show_picture(i)?;
        let img = render_headless(&device, &mut scene, size, time)?;
        // The labels are drawn into the PNG only (the window's status line says the same).
        let img = if args.window.no_overlay { img } else { captioned(i, &img)? };
        save_png(&out.join(format!("{name}.png")), &img)?;
    }
    drop(scene);
    // Flicker: the change between two frames a tiny camera step apart.
    let start = PlaneCamera { forward: CAMERA_SPEED * time as f32, ..PlaneCamera::CLASSIC };
    let (none, none_change) = flicker(&device, &texture, SamplerDesc::NEAREST, size, start, 0.01)?;
    let (tri, tri_change) = flicker(&device, &texture, SamplerDesc::LINEAR_MIPMAP_LINEAR, size, start, 0.01)?;
    println!(
        "a camera step of 0.01 changes the far half by {none_change:.2} levels per pixel without mipmaps, \
         {tri_change:.2} with trilinear"
    );
    save_png(&out.join("06_flicker.png"), &flicker_picture(&none, &tri, args.window.no_overlay)?)?;
    // Flicker is motion: the camera moving forward by about one texel a frame, both filters
    // side by side, as an animated GIF.
    let frames = flicker_animation(&device, &texture, (256, 192), start, 24)?;
    lesson::save_gif(&out.join("06_flicker.gif"), &frames, 1000 / 12)?;
    lesson::finish(&device)
}

fn main() -> ExitCode {
    let args: Args = lesson::parse(CONTROLS);
    let (window, common, size) = (args.window.clone(), args.common.clone(), (args.width, args.height));
    let (mipgen, lod_bias) = (args.mipgen, args.lod_bias);
    lesson::run(window, common, size, |device| MipmapScene::new(device, mipgen, lod_bias), || run(args))
}

#[cfg(test)]
mod tests {
    //! Lesson 06: screenshots of the plane without mipmaps, with the four modes, with tinted
    //! levels, and of the slide's 256×64 chain; and that mipmapping really removes the noise.

    use super::*;
    use parvo::measure::metrics::flip_mean;
    use parvo::measure::screenshot::{assert_clean, check_screenshot, lavapipe, Thresholds};
    use parvo::scenes::plane::{ground_truth, plane_texture, PlaneCamera};
    use parvo::SamplerDesc;

    /// Draws the plane with `sampler` (REPEAT is set here: the texture tiles the plane).
    fn render_plane(
        device: &Arc<Device>,
        texture: &Arc<Image>,
        sampler: SamplerDesc,
        size: (u32, u32),
    ) -> Result<image::RgbaImage> {
        render_plane_from(device, texture, sampler, size, PlaneCamera::CLASSIC)
    }

    /// Test size of the measurements: small enough for a few seconds on lavapipe, large enough
    /// to show the horizon.
    const SIZE: (u32, u32) = (256, 192);
    /// The lesson's own picture size (its `--width`, `--height` defaults): the README pictures.
    const PICTURE_SIZE: (u32, u32) = (512, 384);

    /// Threshold for the plane images: lavapipe is byte-identical run to run; the no-mipmap image
    /// is high-frequency noise where other CPUs' rounding could flip single texels, and FLIP
    /// weighs such isolated flips lightly, so a mean of 0.02 (percentile 99 % under 0.5). A wrong
    /// mip mode changes the whole far half (checked below: far above the threshold).
    const PLANE: Thresholds = Thresholds { mean: 0.02, percentile: Some((0.99, 0.5)) };

    /// The README's pictures: every plane picture at the lesson's size, with its caption (the
    /// text is drawn on the CPU from the font atlas, the same on every machine).
    #[test]
    fn screenshots_of_the_four_modes() {
        let device = lavapipe();
        let texture = plane_texture_image(&device, MipGen::Blit).unwrap();
        let mut images = Vec::new();
        for (i, (name, desc)) in MODES.into_iter().enumerate() {
            let img = render_plane(&device, &texture, desc, PICTURE_SIZE).unwrap();
            check_screenshot(&format!("06_{name}"), &captioned(i, &img).unwrap(), PLANE);
            images.push(img);
        }
        let tinted = tinted_plane_texture(&device).unwrap();
        for (i, desc) in [(5, SamplerDesc::LINEAR_MIPMAP_NEAREST), (6, SamplerDesc::LINEAR_MIPMAP_LINEAR)] {
            let img = render_plane(&device, &tinted, desc, PICTURE_SIZE).unwrap();
            check_screenshot(PICTURES[i], &captioned(i, &img).unwrap(), PLANE);
        }
        // The modes really differ: no mipmaps against trilinear is far above the threshold.
        let m = flip_mean(&images[0], &images[4]);
        assert!(m > 3.0 * PLANE.mean, "no mipmaps vs trilinear differ only by {m}");
        assert_clean(&device);
    }

    /// The lesson's field-by-field samplers are the engine's named presets (whose docs carry
    /// the slide's, OpenGL's and Vulkan's names), with REPEAT addressing.
    #[test]
    fn lesson_modes_are_the_engine_presets() {
        let repeat = parvo::vk::SamplerAddressMode::REPEAT;
        let presets = [
            SamplerDesc::NEAREST,
            SamplerDesc::NEAREST_MIPMAP_NEAREST,
            SamplerDesc::LINEAR_MIPMAP_NEAREST,
            SamplerDesc::NEAREST_MIPMAP_LINEAR,
            SamplerDesc::LINEAR_MIPMAP_LINEAR,
        ];
        for ((name, desc), preset) in MODES.iter().zip(presets) {
            assert_eq!(*desc, preset.with_address(repeat), "{name}");
        }
    }

    /// Mipmapping removes the flicker: a camera step of about one texel changes the far half of
    /// the picture several times more without mipmaps than with trilinear filtering.
    #[test]
    fn mipmaps_remove_the_flicker() {
        let device = lavapipe();
        let texture = plane_texture_image(&device, MipGen::Blit).unwrap();
        let (none, none_change) =
            flicker(&device, &texture, SamplerDesc::NEAREST, PICTURE_SIZE, PlaneCamera::CLASSIC, 0.01).unwrap();
        let (tri, tri_change) =
            flicker(&device, &texture, SamplerDesc::LINEAR_MIPMAP_LINEAR, PICTURE_SIZE, PlaneCamera::CLASSIC, 0.01)
                .unwrap();
        println!("far-half change per pixel: no mipmaps {none_change:.2} levels, trilinear {tri_change:.2}");
        assert!(none_change > 3.0 * tri_change, "no mipmaps {none_change} vs trilinear {tri_change}");
        check_screenshot("06_flicker", &flicker_picture(&none, &tri, false).unwrap(), PLANE);
        assert_clean(&device);
    }

    /// The animation shows what the still picture measures: from frame to frame the far half
    /// of the no-mipmap side changes several times more than the trilinear side; and it is
    /// written as a GIF that decodes back to its frames.
    #[test]
    fn flicker_animation_sparkles_only_without_mipmaps() {
        let device = lavapipe();
        let texture = plane_texture_image(&device, MipGen::Blit).unwrap();
        let frames = flicker_animation(&device, &texture, (128, 96), PlaneCamera::CLASSIC, 4).unwrap();
        let (w, h) = frames[0].dimensions();
        // Mean change of the far half (upper half of the plane panels) of one side.
        let change = |a: &image::RgbaImage, b: &image::RgbaImage, left: bool| {
            let xs = if left { 4..w / 2 - 2 } else { w / 2 + 2..w - 4 };
            let mut sum = 0.0f64;
            let mut n = 0u32;
            for y in h / 3..h * 2 / 3 {
                for x in xs.clone() {
                    let (p, q) = (a.get_pixel(x, y), b.get_pixel(x, y));
                    sum += (0..3).map(|c| f64::from(p[c].abs_diff(q[c]))).sum::<f64>();
                    n += 1;
                }
            }
            sum / f64::from(n.max(1))
        };
        let (left, right) = (change(&frames[1], &frames[2], true), change(&frames[1], &frames[2], false));
        assert!(left > 3.0 * right, "frame to frame: no mipmaps {left:.2}, trilinear {right:.2}");
        let path = std::env::temp_dir().join(format!("parvo-flicker-{}.gif", std::process::id()));
        lesson::save_gif(&path, &frames, 80).unwrap();
        let file = std::io::BufReader::new(std::fs::File::open(&path).unwrap());
        let decoded = image::codecs::gif::GifDecoder::new(file).unwrap();
        let count = image::AnimationDecoder::into_frames(decoded).count();
        let _ = std::fs::remove_file(&path);
        assert_eq!(count, frames.len());
        assert_clean(&device);
    }

    /// Mipmapping removes the noise: against the supersampled ground truth, trilinear is much
    /// closer than no mipmaps.
    #[test]
    fn mipmaps_are_closer_to_the_ground_truth() {
        let device = lavapipe();
        let texture = plane_texture_image(&device, MipGen::Blit).unwrap();
        let truth = ground_truth(&PlaneCamera::CLASSIC, &plane_texture(256), SIZE);
        let none = render_plane(&device, &texture, SamplerDesc::NEAREST, SIZE).unwrap();
        let tri = render_plane(&device, &texture, SamplerDesc::LINEAR_MIPMAP_LINEAR, SIZE).unwrap();
        let (e_none, e_tri) = (flip_mean(&truth, &none), flip_mean(&truth, &tri));
        println!("FLIP against ground truth: no mipmaps {e_none:.4}, trilinear {e_tri:.4}");
        assert!(e_tri < 0.8 * e_none, "trilinear {e_tri} not clearly better than no mipmaps {e_none}");
        assert_clean(&device);
    }

    /// Tinted levels: level 0 (untinted) at the bottom, then red (level 1), green (level 2) and
    /// blue (level 3) bands further up, in that order; with trilinear the bands blend.
    #[test]
    fn tinted_levels_show_where_the_levels_switch() {
        let device = lavapipe();
        let tinted = tinted_plane_texture(&device).unwrap();
        let img = render_plane(&device, &tinted, SamplerDesc::LINEAR_MIPMAP_NEAREST, SIZE).unwrap();
        // Which tint dominates a row (centre column average): the first row (from the bottom)
        // where red, green and blue each dominates must come in level order.
        let dominant = |y: u32| {
            let (mut r, mut g, mut b) = (0u32, 0u32, 0u32);
            for x in SIZE.0 / 4..3 * SIZE.0 / 4 {
                let p = img.get_pixel(x, y);
                r += u32::from(p[0]);
                g += u32::from(p[1]);
                b += u32::from(p[2]);
            }
            if g > r && g > b {
                'g'
            } else if b > r && b > g {
                'b'
            } else {
                'r'
            }
        };
        let first = |c: char| (0..SIZE.1).rev().find(|&y| dominant(y) == c);
        let (g, b) = (first('g').unwrap(), first('b').unwrap());
        assert!(g > b, "green band (level 2) must lie below blue (level 3): rows {g} and {b}");
        assert_clean(&device);
    }

    /// The slide's chain written out level by level.
    #[test]
    fn screenshot_of_the_256x64_chain() {
        let device = lavapipe();
        let chain = slide_chain(&device).unwrap();
        let picture = chain_picture(&chain).unwrap();
        // Box-filtered bars and ramps, enlarged by nearest; same reasoning as lesson 01's
        // threshold.
        check_screenshot("06_chain_256x64", &picture, Thresholds { mean: 0.01, percentile: Some((0.999, 0.2)) });
        assert_clean(&device);
    }

    /// The slide's example: 256×64 has 9 levels, each dimension halving and clamped at 1, and the
    /// GPU chain of lesson 06 has exactly those levels (read back level by level).
    #[test]
    fn slide_chain_has_nine_levels_on_the_gpu() {
        let expected = [[256, 64], [128, 32], [64, 16], [32, 8], [16, 4], [8, 2], [4, 1], [2, 1], [1, 1]];
        let sizes: Vec<[u32; 2]> = mip_chain::level_extents(256, 64, 1).iter().map(|e| [e[0], e[1]]).collect();
        assert_eq!(sizes, expected);
        let device = lavapipe();
        let chain = slide_chain(&device).unwrap();
        let gpu: Vec<[u32; 2]> = chain.iter().map(|(w, h, _)| [*w, *h]).collect();
        assert_eq!(gpu, expected);
        for (w, h, bytes) in &chain {
            assert_eq!(bytes.len() as u32, w * h * 4, "level {w}x{h}");
        }
        // One third more memory (a little less, because the small levels round down).
        let m = mip_chain::memory(256, 64, 1, 4);
        assert_eq!(m.base_bytes, 65536);
        assert!((m.ratio() - 4.0 / 3.0).abs() < 1e-3, "ratio {}", m.ratio());
        assert_clean(&device);
    }
}
