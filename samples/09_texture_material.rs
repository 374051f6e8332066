//! # Lesson 09: combining a texture with the material
//!
//! **Slides:** Part 1, topic 11, "Texture and material" [Взаимодействие с материалом].
//!
//! The lit material gives a colour Cf per pixel; the texture gives Ct. How to combine them is
//! a choice, and the slide lists the classic ones (OpenGL's "texture environment"):
//! - **replace**: Ct, material and lighting ignored;
//! - **modulate**: Cf · Ct, the usual choice: the texture colours the lit surface;
//! - **blend**: per channel, from Cf to a constant colour Cc by Ct: Cf·(1 − Ct) + Cc·Ct;
//! - textures with only **some components**: luminance only, RGB only, alpha only, luminance
//!   and alpha.
//!
//! Vulkan has no luminance formats and no texture environment (and, before
//! `VK_KHR_maintenance5`'s `A8_UNORM_KHR`, no alpha-only format either). The Vulkan way is a
//! one- or two-channel format (`R8_UNORM`, `R8G8_UNORM`: a quarter or half the memory of
//! RGBA8) and an **image-view component swizzle** that says which stored channel each of r,
//! g, b, a reads: luminance is `(R, R, R, ONE)`, alpha only `(ONE, ONE, ONE, R)`, luminance
//! and alpha `(R, R, R, G)`, RGB only `(R, G, B, ONE)`. The shader then always modulates; the
//! view decides what the texture contributes. The sphere is lit per pixel (ambient + diffuse)
//! and the texture is projected onto it from the front (planar projection, lesson 02).
//!
//! The eighth panel is the material alone, Cf: the same lit sphere through a view whose
//! swizzle is `(ONE, ONE, ONE, ONE)`, a texture that contributes nothing. Beside replace (Ct
//! alone) it shows the two inputs every other panel combines.
//!
//! ## Output
//! - `out/09_texture_material.png`: replace, modulate, blend, luminance, RGB only, alpha only,
//!   luminance + alpha and the material alone, each panel under a caption naming its mode and
//!   format, over a checkerboard where the result is transparent.
//!
//! ## In a window
//! `--window` shows the eight panels live: drag moves the picture and the wheel zooms into it
//! down to single texels (all panels together), the right button drags the light around the
//! sphere, `c` steps the material colour, `1`…`8` show one mode alone, `0` all eight, `r`
//! resets.
//!
//! ## Try this
//! - `--material 1,0.2,0.2` and see which panels change (replace does not).
//! - `--light 0,0,1` for a headlight: the centre is brightest and the rim falls to the
//!   ambient level (diffuse = n·l = n.z there).
//! - `--window`, then drag the light behind the sphere with the right button: replace stays
//!   as it is, every other panel darkens to the ambient level.

use std::process::ExitCode;
use std::sync::Arc;

use glam::Vec3;
use parvo::geometry::pan_zoom::PanZoom;
use parvo::lesson::{self, save_png, CommonArgs, WindowArgs};
use parvo::scene::{render_headless, Button, Frame, Key, Pointer, Scene, TargetDesc};
use parvo::scenes::panel_grid::PanelGrid;
use parvo::text::label::GridLayout;
use parvo::vulkan::commands::draw;
use parvo::vulkan::shaders;
use parvo::{texture, vk, Binding, DescriptorSet, Device, GraphicsDesc, GraphicsPipeline, ImageView};
use parvo::{Result, Sampler, SamplerDesc};

/// Lesson 09: texture combine modes and component swizzles.
#[derive(clap::Parser, Debug)]
#[command(about = "Lesson 09: texture and material combine modes, the Vulkan way")]
struct Args {
    #[command(flatten)]
    common: CommonArgs,
    #[command(flatten)]
    window: WindowArgs,
    /// Material diffuse colour r,g,b in [0, 1].
    #[arg(long, default_value = "0.9,0.85,0.7", value_parser = colour)]
    material: [f32; 3],
    /// Direction towards the light x,y,z (view space, y up, z towards the viewer).
    #[arg(long, default_value = "-0.5,0.6,0.6", value_parser = direction, allow_hyphen_values = true)]
    light: [f32; 3],
    /// Size of each panel in pixels.
    #[arg(long, default_value_t = 224, value_parser = clap::value_parser!(u32).range(16..=2048))]
    size: u32,
}

/// Three comma-separated numbers, `x,y,z`.
fn three(s: &str) -> std::result::Result<[f32; 3], String> {
    let v: Vec<f32> = s
        .split(',')
        .map(|t| t.trim().parse::<f32>())
        .collect::<std::result::Result<_, _>>()
        .map_err(|e| format!("{s:?}: {e}; give three comma-separated numbers, e.g. 0.9,0.85,0.7"))?;
    match v[..] {
        [x, y, z] if v.iter().all(|c| c.is_finite()) => Ok([x, y, z]),
        _ => Err(format!("{s:?}: give three comma-separated finite numbers, e.g. 0.9,0.85,0.7")),
    }
}

/// `--material`: r,g,b, each in [0, 1].
fn colour(s: &str) -> std::result::Result<[f32; 3], String> {
    let c = three(s)?;
    c.iter().all(|v| (0.0..=1.0).contains(v)).then_some(c).ok_or_else(|| format!("{s:?}: each of r,g,b in 0 to 1"))
}

/// `--light`: x,y,z, not all 0.
fn direction(s: &str) -> std::result::Result<[f32; 3], String> {
    let d = three(s)?;
    (Vec3::from(d).length() > 1e-6).then_some(d).ok_or_else(|| format!("{s:?}: a direction cannot be 0,0,0"))
}

/// The combinations the slide lists, and the material alone.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Combine {
    /// Ct.
    Replace,
    /// Cf · Ct.
    Modulate,
    /// Cf · (1 − Ct) + Cc · Ct per channel (OpenGL's GL_BLEND), alpha modulated.
    Blend,
    /// An `R8` texture read as `(L, L, L, 1)`, modulated.
    Luminance,
    /// An RGBA texture read as `(R, G, B, 1)`, modulated: its alpha ignored.
    RgbOnly,
    /// An `R8` texture read as `(1, 1, 1, A)`, modulated: only opacity changes.
    AlphaOnly,
    /// An `R8G8` texture read as `(L, L, L, A)`, modulated.
    LuminanceAlpha,
    /// Any texture read as `(1, 1, 1, 1)`, modulated: Cf, the material without a texture.
    MaterialOnly,
}

impl Combine {
    /// Every mode, in the picture's order.
    pub const ALL: [Combine; 8] = [
        Combine::Replace,
        Combine::Modulate,
        Combine::Blend,
        Combine::Luminance,
        Combine::RgbOnly,
        Combine::AlphaOnly,
        Combine::LuminanceAlpha,
        Combine::MaterialOnly,
    ];

    /// The shader's mode: 0 replace, 1 modulate, 2 blend.
    fn shader_mode(self) -> i32 {
        match self {
            Combine::Replace => 0,
            Combine::Blend => 2,
            _ => 1,
        }
    }

    /// The caption of its panel: the mode, and the format where it is not RGBA8.
    fn label(self) -> &'static str {
        match self {
            Combine::Replace => "replace",
            Combine::Modulate => "modulate",
            Combine::Blend => "blend",
            Combine::Luminance => "luminance, R8",
            Combine::RgbOnly => "RGB only",
            Combine::AlphaOnly => "alpha only, R8",
            Combine::LuminanceAlpha => "lum. + alpha, R8G8",
            Combine::MaterialOnly => "material only",
        }
    }
}

/// What each texture stores: RGBA colour with an alpha pattern; its luminance; its alpha.
struct TextureSet {
    /// 64×64 RGBA: colour stripes, alpha falling off in rings.
    pub rgba: image::RgbaImage,
    /// The same picture's luma (Rec. 709 weights on the stored, gamma-encoded bytes: Y′, not
    /// the linear-light luminance Y), one byte per texel.
    pub luminance: Vec<u8>,
    /// Its alpha, one byte per texel.
    pub alpha: Vec<u8>,
}

impl TextureSet {
    /// Builds the three textures' texels on the CPU.
    pub fn new() -> Self {
        let rgba = image::RgbaImage::from_fn(64, 64, |x, y| {
            let stripe = (x / 8 + y / 16) % 4;
            let rgb = [[220, 60, 40], [240, 200, 40], [40, 140, 220], [60, 180, 90]][stripe as usize];
            let (dx, dy) = (x as f32 - 31.5, y as f32 - 31.5);
            let ring = ((dx * dx + dy * dy).sqrt() / 6.0).floor() as u32;
            let a = if ring.is_multiple_of(2) { 255 } else { 96 };
            image::Rgba([rgb[0], rgb[1], rgb[2], a])
        });
        let luminance = rgba
            .pixels()
            .map(|p| (0.2126 * f32::from(p[0]) + 0.7152 * f32::from(p[1]) + 0.0722 * f32::from(p[2])).round() as u8)
            .collect();
        let alpha = rgba.pixels().map(|p| p[3]).collect();
        TextureSet { rgba, luminance, alpha }
    }

    /// The texture `mode` reads, after its swizzle, as floats in [0, 1] (the tests' CPU side).
    #[cfg(test)]
    fn texel(&self, mode: Combine, x: u32, y: u32) -> [f32; 4] {
        let i = (y * 64 + x) as usize;
        let n = |b: u8| f32::from(b) / 255.0;
        let p = self.rgba.get_pixel(x, y);
        let (l, a) = (n(self.luminance[i]), n(self.alpha[i]));
        match mode {
            Combine::Replace | Combine::Modulate | Combine::Blend => [n(p[0]), n(p[1]), n(p[2]), n(p[3])],
            Combine::Luminance => [l, l, l, 1.0],
            Combine::RgbOnly => [n(p[0]), n(p[1]), n(p[2]), 1.0],
            Combine::AlphaOnly => [1.0, 1.0, 1.0, a],
            Combine::LuminanceAlpha => [l, l, l, a],
            Combine::MaterialOnly => [1.0; 4],
        }
    }
}

impl Default for TextureSet {
    fn default() -> Self {
        Self::new()
    }
}

/// The combine formula on the CPU (what the shader computes after lighting), for the tests.
#[cfg(test)]
fn combine(mode: Combine, lit: [f32; 4], constant: [f32; 4], t: [f32; 4]) -> [f32; 4] {
    match mode.shader_mode() {
        0 => t,
        1 => [lit[0] * t[0], lit[1] * t[1], lit[2] * t[2], lit[3] * t[3]],
        _ => {
            let mix = |c: usize| lit[c] * (1.0 - t[c]) + constant[c] * t[c];
            [mix(0), mix(1), mix(2), lit[3] * t[3]]
        }
    }
}

/// Push constants of `combine.frag`.
#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct Push {
    /// Material colour.
    pub material: [f32; 4],
    /// Constant colour of the blend mode.
    pub constant: [f32; 4],
    /// Direction towards the light.
    pub light: [f32; 4],
    /// The window's pan and zoom: uv = uv · xy + zw ((1, 1, 0, 0): the whole picture).
    pub view: [f32; 4],
    mode: i32,
    flat_lit: i32,
    _pad: [i32; 2],
}

impl Push {
    /// Constants for `mode`; `flat_lit` skips the sphere and lighting (Cf = material).
    pub fn new(mode: Combine, material: [f32; 4], light: [f32; 3], flat_lit: bool) -> Self {
        Push {
            material,
            // A cold blue, far from every texture colour, so the blend mode is easy to see.
            constant: [0.1, 0.3, 0.9, 1.0],
            light: [light[0], light[1], light[2], 0.0],
            view: [1.0, 1.0, 0.0, 0.0],
            mode: mode.shader_mode(),
            flat_lit: i32::from(flat_lit),
            _pad: [0; 2],
        }
    }
}

/// The textures, their views (with the swizzles), one descriptor set per mode, and two
/// pipelines: `opaque` writes the combined colour and alpha as they are (what the tests
/// compare with the CPU formula), `over` blends it over what the target holds (the picture's
/// checkerboard, so transparency shows).
struct Combiner {
    opaque: GraphicsPipeline,
    over: GraphicsPipeline,
    // The sets hold the views, which hold their images, and the sampler.
    sets: Vec<DescriptorSet>,
    device: Arc<Device>,
}

/// UNORM textures and target: the combine formulas work on the stored values.
const FORMAT: vk::Format = vk::Format::R8G8B8A8_UNORM;

impl Combiner {
    /// Uploads the textures and makes the views, sets and pipelines.
    pub fn new(device: &Arc<Device>, textures: &TextureSet) -> Result<Self> {
        use vk::ComponentSwizzle as S;
        let rgba = texture::upload_rgba8(device, "rgba", &textures.rgba, FORMAT)?;
        let one = |name, data: &[u8]| {
            texture::upload(
                device,
                parvo::ImageDesc::new_2d(name, 64, 64, vk::Format::R8_UNORM, vk::ImageUsageFlags::SAMPLED),
                &[data],
            )
        };
        let lum = one("luminance R8", &textures.luminance)?;
        let alpha = one("alpha R8", &textures.alpha)?;
        // Two channels: R = luminance, G = alpha, interleaved.
        let la: Vec<u8> = textures.luminance.iter().zip(&textures.alpha).flat_map(|(&l, &a)| [l, a]).collect();
        let lum_alpha = texture::upload(
            device,
            parvo::ImageDesc::new_2d(
                "luminance+alpha R8G8",
                64,
                64,
                vk::Format::R8G8_UNORM,
                vk::ImageUsageFlags::SAMPLED,
            ),
            &[&la],
        )?;
        // NEAREST: panels in tests are drawn 1:1 and compared texel by texel.
        let sampler = Sampler::new(device, "combine", SamplerDesc::NEAREST)?;
        let swizzle = |r, g, b, a| vk::ComponentMapping { r, g, b, a };
        let mut sets = Vec::new();
        for mode in Combine::ALL {
            let (image, mapping) = match mode {
                Combine::Replace | Combine::Modulate | Combine::Blend => (&rgba, swizzle(S::R, S::G, S::B, S::A)),
                Combine::Luminance => (&lum, swizzle(S::R, S::R, S::R, S::ONE)),
                Combine::RgbOnly => (&rgba, swizzle(S::R, S::G, S::B, S::ONE)),
                Combine::AlphaOnly => (&alpha, swizzle(S::ONE, S::ONE, S::ONE, S::R)),
                Combine::LuminanceAlpha => (&lum_alpha, swizzle(S::R, S::R, S::R, S::G)),
                // Every component a constant 1: the image is never read.
                Combine::MaterialOnly => (&lum, swizzle(S::ONE, S::ONE, S::ONE, S::ONE)),
            };
            // The view holds its image, and the set holds the view and the sampler.
            let view = ImageView::new(image, vk::ImageViewType::TYPE_2D, mapping, &format!("{mode:?} view"))?;
            let stages = vk::ShaderStageFlags::FRAGMENT;
            sets.push(DescriptorSet::new(
                device,
                &format!("{mode:?}"),
                &[Binding::TextureView { view, sampler: sampler.clone(), stages }],
            )?);
        }
        let pipeline = |name, alpha_blend| {
            GraphicsPipeline::new(
                device,
                &GraphicsDesc {
                    set_layouts: &[sets[0].layout],
                    push_constant_bytes: std::mem::size_of::<Push>() as u32,
                    alpha_blend,
                    ..GraphicsDesc::new(name, shaders::FULLSCREEN_VERT, shaders::COMBINE_FRAG, FORMAT)
                },
            )
        };
        let opaque = pipeline("combine", false)?;
        // "Over": colour = Cs·As + Cd·(1 − As), the target's alpha kept (the checkerboard is
        // opaque, so the picture is too).
        let over = pipeline("combine over", true)?;
        Ok(Combiner { opaque, over, sets, device: device.clone() })
    }

    /// Records one mode's draw into the current viewport, inside a pass: blended over the
    /// target, or written as it is (`blend` false).
    pub fn record(&self, cmd: vk::CommandBuffer, mode: Combine, push: &Push, blend: bool) {
        let index = Combine::ALL.iter().position(|&m| m == mode).unwrap_or(0);
        let pipeline = if blend { &self.over } else { &self.opaque };
        // Every set has the same layout (one texture), so one pipeline serves them all.
        pipeline.bind(cmd, Some(self.sets[index].set));
        pipeline.push(cmd, push);
        draw(&self.device, cmd, 3);
    }
}

/// The grey checkerboard of 16-pixel squares under a panel, where transparency shows.
fn checkerboard(width: u32, height: u32) -> image::RgbaImage {
    image::RgbaImage::from_fn(width, height, |x, y| {
        let v = if (x / 16 + y / 16) % 2 == 0 { 90 } else { 150 };
        image::Rgba([v, v, v, 255])
    })
}

/// Material colours `c` steps through: the lesson's, then the "try this" red, a blue, white.
const MATERIALS: [[f32; 3]; 3] = [[1.0, 0.2, 0.2], [0.3, 0.5, 1.0], [1.0, 1.0, 1.0]];

/// The window's keys (`--help` lists them too).
const CONTROLS: &[(&str, &str)] = &[
    ("1…8", "one mode alone (in the picture's order)"),
    ("0", "all eight side by side"),
    ("c", "next material colour: yours, red, blue, white"),
    ("r", "back to the picture: whole view, your light and material"),
    ("drag", "move the picture (in every panel)"),
    ("wheel", "zoom in, down to single texels"),
    ("right drag", "move the light around the sphere"),
];

/// The eight modes side by side, each in a labelled panel over a checkerboard, all through
/// one pan/zoom view: the picture, and the window.
struct MaterialScene {
    combiner: Combiner,
    grid: PanelGrid,
    /// One mode alone, or `None`: all eight.
    alone: Option<Combine>,
    /// The lesson's material and light (`--material`, `--light`).
    start: ([f32; 3], Vec3),
    /// Which material: 0 the lesson's, then [`MATERIALS`].
    material: usize,
    light: Vec3,
    view: PanZoom,
    size: (u32, u32),
}

impl MaterialScene {
    fn new(device: &Arc<Device>, material: [f32; 3], light: Vec3) -> Result<Self> {
        Ok(MaterialScene {
            combiner: Combiner::new(device, &TextureSet::new())?,
            grid: PanelGrid::new(device, TargetDesc { format: FORMAT, depth: false }, checkerboard)?,
            alone: None,
            start: (material, light),
            material: 0,
            light,
            view: PanZoom::new(64.0, [0.0, 0.0, 1.0, 1.0]),
            size: (1, 1),
        })
    }

    /// The modes on show, in the picture's order.
    fn modes(&self) -> Vec<Combine> {
        self.alone.map_or(Combine::ALL.to_vec(), |m| vec![m])
    }

    fn material(&self) -> [f32; 3] {
        if self.material == 0 {
            self.start.0
        } else {
            MATERIALS[self.material - 1]
        }
    }

    /// Lays the panels out for the target's size, four to a row; the view maps the first.
    fn arrange(&mut self) -> Result<()> {
        let modes = self.modes();
        let labels: Vec<&str> = modes.iter().map(|m| m.label()).collect();
        let layout = self.grid.arrange(&labels, 4, self.size)?;
        let [x, y, w, h] = layout.panel_rect(0).map(f64::from);
        self.view.set_view([x, y, w, h], 64.0);
        Ok(())
    }

    /// The push constants of `mode` in the current setting.
    fn push(&self, mode: Combine) -> Push {
        let m = self.material();
        let (z, c) = (self.view.zoom, self.view.centre);
        Push {
            // uv' = centre + (uv − ½) / zoom, written as a scale and an offset.
            view: [(1.0 / z) as f32, (1.0 / z) as f32, (c.x - 0.5 / z) as f32, (c.y - 0.5 / z) as f32],
            ..Push::new(mode, [m[0], m[1], m[2], 1.0], self.light.to_array(), false)
        }
    }
}

/// Degrees the light turns per pixel of a right-button drag.
const LIGHT_DEGREES_PER_PIXEL: f32 = 0.5;

impl Scene for MaterialScene {
    fn name(&self) -> &str {
        "09_texture_material"
    }

    fn status(&self) -> String {
        let what = match self.alone {
            None => "all eight modes".to_string(),
            Some(m) => format!("{} alone", m.label()),
        };
        let (m, l) = (self.material(), self.light);
        format!(
            "{what}, material {:.2},{:.2},{:.2}, light {:.2},{:.2},{:.2}, zoom {:.1}×",
            m[0], m[1], m[2], l.x, l.y, l.z, self.view.zoom
        )
    }

    fn controls(&self) -> &'static [(&'static str, &'static str)] {
        CONTROLS
    }

    fn key(&mut self, key: Key) -> Result<bool> {
        match key {
            Key::Char(c @ '1'..='8') => self.alone = Some(Combine::ALL[c as usize - '1' as usize]),
            Key::Char('0') => self.alone = None,
            Key::Char('c') => {
                self.material = (self.material + 1) % (MATERIALS.len() + 1);
                return Ok(true);
            }
            Key::Char('r') => {
                (self.material, self.light) = (0, self.start.1);
                self.view.reset();
                return Ok(true);
            }
            _ => return Ok(false),
        }
        self.arrange()?;
        Ok(true)
    }

    fn pointer(&mut self, input: Pointer) -> bool {
        match input {
            // The light turns around the sphere's vertical axis with x and over it with y,
            // following the pointer (right: towards the right; up: towards the top).
            Pointer::Drag { button: Button::Right, dx, dy, .. } => {
                let l = self.light.normalize_or(Vec3::Z);
                let yaw = l.x.atan2(l.z) + (dx * LIGHT_DEGREES_PER_PIXEL).to_radians();
                let pitch = (l.y.asin() - (dy * LIGHT_DEGREES_PER_PIXEL).to_radians()).clamp(-1.55, 1.55);
                self.light = Vec3::new(pitch.cos() * yaw.sin(), pitch.sin(), pitch.cos() * yaw.cos());
                dx != 0.0 || dy != 0.0
            }
            // Every panel shows the same part of the picture: input over any of them acts as
            // if over the same place of the first, which the view maps.
            _ => self.view.pointer(self.grid.to_first_panel(input)),
        }
    }

    fn pictures(&self) -> &'static [&'static str] {
        &["09_texture_material"]
    }

    fn show_picture(&mut self, _index: usize) -> Result<()> {
        (self.alone, self.material, self.light) = (None, 0, self.start.1);
        self.view.reset();
        self.arrange()
    }

    fn picture(&self) -> Option<usize> {
        let own = self.alone.is_none() && self.material == 0 && self.light == self.start.1;
        (own && self.view.is_identity()).then_some(0)
    }

    fn target(&self) -> TargetDesc {
        TargetDesc { format: FORMAT, depth: false }
    }

    fn resize(&mut self, width: u32, height: u32) -> Result<()> {
        self.size = (width, height);
        self.arrange()
    }

    fn record(&mut self, frame: &mut Frame<'_>) -> Result<()> {
        let pushes: Vec<(Combine, Push)> = self.modes().into_iter().map(|m| (m, self.push(m))).collect();
        let combiner = &self.combiner;
        self.grid.record(frame.cmd, frame.target, |cmd, i| {
            let (mode, push) = &pushes[i];
            combiner.record(cmd, *mode, push, true);
            Ok(())
        })
    }
}

/// The size of the lesson's picture: eight labelled panels of `size` pixels, four to a row.
fn picture_size(size: u32) -> Result<(u32, u32)> {
    Ok(GridLayout::new(Combine::ALL.len(), 4, (size, size))?.size())
}

/// The lesson's picture: every mode on the lit sphere, labelled, drawn by the window's scene.
fn picture(device: &Arc<Device>, material: [f32; 3], light: [f32; 3], size: u32) -> Result<image::RgbaImage> {
    let mut scene = MaterialScene::new(device, material, Vec3::from(light))?;
    render_headless(device, &mut scene, picture_size(size)?, 0.0)
}

fn run(args: Args) -> Result<()> {
    let device = args.common.open_device()?;
    let img = picture(&device, args.material, args.light, args.size)?;
    save_png(&args.common.out.join("09_texture_material.png"), &img)?;
    lesson::finish(&device)
}

fn main() -> ExitCode {
    let args: Args = lesson::parse(CONTROLS);
    let (window, common) = (args.window.clone(), args.common.clone());
    let size = match picture_size(args.size) {
        Ok(size) => size,
        Err(e) => return lesson::main(|| Err(e)),
    };
    let (material, light) = (args.material, Vec3::from(args.light));
    lesson::run(window, common, size, |device| MaterialScene::new(device, material, light), || run(args))
}

#[cfg(test)]
mod tests {
    //! Lesson 09: every combine mode and every swizzle against the same formula on the CPU.

    use super::*;
    use parvo::measure::screenshot::{assert_clean, check_screenshot, lavapipe, Thresholds};
    use parvo::OffscreenTarget;

    /// One mode drawn alone and unblended into a 64×64 target (the texture 1:1): the combined
    /// colour and alpha exactly as the shader computes them.
    struct Alone {
        combiner: Combiner,
        target: OffscreenTarget,
    }

    impl Alone {
        fn new(device: &Arc<Device>, textures: &TextureSet) -> Self {
            let target = OffscreenTarget::new(device, "combine target", 64, 64, FORMAT, false).unwrap();
            Alone { combiner: Combiner::new(device, textures).unwrap(), target }
        }

        fn draw(&self, mode: Combine, push: &Push) -> image::RgbaImage {
            self.target
                .render("combine", [0.0; 4], |cmd| {
                    self.combiner.record(cmd, mode, push, false);
                    Ok(())
                })
                .unwrap();
            self.target.read_rgba8().unwrap()
        }
    }

    /// Largest 8-bit difference between the GPU image and the CPU formula applied to `expect_mode`.
    fn max_error(scene: &Alone, textures: &TextureSet, mode: Combine, expect_mode: Combine) -> u8 {
        let material = [0.8, 0.5, 0.3, 0.75];
        let push = Push::new(mode, material, [0.0, 0.0, 1.0], true);
        let img = scene.draw(mode, &push);
        let mut worst = 0u8;
        for (x, y, p) in img.enumerate_pixels() {
            let expected = combine(expect_mode, material, push.constant, textures.texel(expect_mode, x, y));
            for c in 0..4 {
                let e = (expected[c].clamp(0.0, 1.0) * 255.0).round() as u8;
                worst = worst.max(e.abs_diff(p[c]));
            }
        }
        worst
    }

    /// With lighting off (Cf = the material colour) and the 64×64 texture drawn 1:1 with
    /// NEAREST, each pixel is the formula applied to one texel: within 1 LSB (float rounding of
    /// the UNORM conversion), for all eight modes and their swizzles.
    #[test]
    fn every_mode_matches_the_cpu_formula() {
        let device = lavapipe();
        let textures = TextureSet::new();
        let scene = Alone::new(&device, &textures);
        for mode in Combine::ALL {
            let e = max_error(&scene, &textures, mode, mode);
            assert!(e <= 1, "{mode:?}: {e} LSB from the CPU formula");
        }
        // Not blind: the luminance view checked against the RGB-only formula is far off, and so
        // is alpha-only against luminance+alpha.
        assert!(max_error(&scene, &textures, Combine::Luminance, Combine::RgbOnly) > 50);
        assert!(max_error(&scene, &textures, Combine::AlphaOnly, Combine::LuminanceAlpha) > 50);
        assert!(max_error(&scene, &textures, Combine::MaterialOnly, Combine::Modulate) > 50);
        assert_clean(&device);
    }

    /// Flat-coloured rings on a smoothly lit sphere, under the panels' captions: 0.01 mean FLIP
    /// absorbs other CPUs' rounding; a wrong swizzle changes a whole panel's colours and scores
    /// above 0.05.
    ///
    /// Each panel is the unblended draw composited over the checkerboard: the GPU's "over"
    /// blend against the same formula on the CPU from the 8-bit colour and alpha, within
    /// 1 level (the blend uses the shader's unrounded values).
    #[test]
    fn screenshot() {
        let device = lavapipe();
        let (material, light) = ([0.9, 0.85, 0.7], [-0.5, 0.6, 0.6]);
        let img = picture(&device, material, light, 128).unwrap();
        check_screenshot("09_texture_material", &img, Thresholds { mean: 0.01, percentile: Some((0.999, 0.3)) });

        let layout = GridLayout::new(Combine::ALL.len(), 4, (64, 64)).unwrap();
        let small = picture(&device, material, light, 64).unwrap();
        let alone = Alone::new(&device, &TextureSet::new());
        let board = checkerboard(64, 64);
        for (i, &mode) in Combine::ALL.iter().enumerate() {
            let raw = alone.draw(mode, &Push::new(mode, [0.9, 0.85, 0.7, 1.0], light, false));
            let [x, y, w, h] = layout.panel_rect(i);
            let panel = image::imageops::crop_imm(&small, x, y, w, h).to_image();
            let mut worst = 0u8;
            for ((p, b), q) in raw.pixels().zip(board.pixels()).zip(panel.pixels()) {
                let a = f32::from(p[3]) / 255.0;
                for c in 0..3 {
                    let over = (f32::from(p[c]) * a + f32::from(b[c]) * (1.0 - a)).round() as u8;
                    worst = worst.max(over.abs_diff(q[c]));
                }
            }
            assert!(worst <= 1, "{mode:?}: the panel is {worst} levels from the draw over the checkerboard");
        }
        assert_clean(&device);
    }

    /// The lit path too: inside the sphere each pixel is the formula applied to the texel and to
    /// the material lit by ambient 0.15 + 0.85·max(n·l, 0) with n = (x, y, √(1 − x² − y²));
    /// outside it the shader writes transparent black. Within 1 LSB for every mode.
    #[test]
    fn lit_sphere_matches_the_cpu_lighting() {
        let device = lavapipe();
        let textures = TextureSet::new();
        let scene = Alone::new(&device, &textures);
        let material = [0.9, 0.85, 0.7, 1.0];
        let light = glam::Vec3::new(-0.5, 0.6, 0.6);
        let l = light.normalize();
        for mode in Combine::ALL {
            let push = Push::new(mode, material, light.to_array(), false);
            let img = scene.draw(mode, &push);
            let mut worst = 0u8;
            for (x, y, p) in img.enumerate_pixels() {
                let (px, py) = ((x as f32 + 0.5) / 64.0 * 2.0 - 1.0, 1.0 - (y as f32 + 0.5) / 64.0 * 2.0);
                let r2 = px * px + py * py;
                // Pixels right at the rim may fall either side of r² = 1 in float: skip a thin band.
                if (r2 - 1.0).abs() < 0.05 {
                    continue;
                }
                let expected = if r2 > 1.0 {
                    [0.0; 4]
                } else {
                    let n = glam::Vec3::new(px, py, (1.0 - r2).sqrt());
                    let shade = 0.15 + 0.85 * n.dot(l).max(0.0);
                    let lit = [material[0] * shade, material[1] * shade, material[2] * shade, material[3]];
                    combine(mode, lit, push.constant, textures.texel(mode, x, y))
                };
                for c in 0..4 {
                    worst = worst.max(((expected[c].clamp(0.0, 1.0) * 255.0).round() as u8).abs_diff(p[c]));
                }
            }
            assert!(worst <= 1, "{mode:?}: lit sphere {worst} LSB from the CPU");
        }
        assert_clean(&device);
    }
}
