//! # Lesson 03: tiling, address modes and the precision of large texture coordinates
//!
//! **Slides:** Part 1, topic 5, "Tiling" [Тайлинг], and the repeat/clamp rules of topic 3.
//!
//! Texture coordinates outside [0, 1] are legal; the sampler's *address mode* says what they
//! mean. `REPEAT` keeps only the fractional part, so a UV range of [0, 4] shows the texture
//! four times "like wallpaper". With a well-made (seamless) tile the joins are invisible; a
//! tile whose left and right edges differ (here: a photo with uneven lighting) shows a seam
//! at every join. The other modes mirror every second repetition (`MIRRORED_REPEAT`), repeat
//! the edge texel (`CLAMP_TO_EDGE`), return a fixed colour (`CLAMP_TO_BORDER`), or mirror
//! once and then clamp (`MIRROR_CLAMP_TO_EDGE`: the texture and its mirror image, then edges).
//!
//! Tiling invites very large coordinates (a terrain tiled a million times), and float32 has
//! only 24 significant bits: at u ≈ 2^16 the spacing between floats is 2^-7, so a 16-texel
//! tile keeps only 1/8 of a texel of resolution and the picture jitters in steps. The fix
//! costs nothing: on the CPU, in f64, subtract the integer part of the offset before it goes
//! into a float. With `REPEAT` the picture is unchanged and every bit stays sub-texel.
//!
//! ## Output
//! - `out/03_tiling_wallpaper.png`: a seamless tile and a seamed tile, each repeated 4×4.
//! - `out/03_tiling_address_modes.png`: UVs from −1 to 2 with REPEAT, MIRRORED_REPEAT,
//!   CLAMP_TO_EDGE, CLAMP_TO_BORDER (black border) and, where the device supports it,
//!   MIRROR_CLAMP_TO_EDGE.
//! - `out/03_tiling_precision.png`: columns k = 0, 10, 14, 16 of the offset 2^k + 0.37.
//!   Top row: the naive float32 image. Middle row: its error against the offset-free image,
//!   ×8. Bottom row: the error of the fixed path, ×8 (black: none).
//!
//! Every panel says what it is in a caption above it (the precision picture names its rows
//! and columns). The wallpaper and the address modes are drawn by the lesson's scene, one
//! viewport per panel, over a backdrop of gaps and captions (`parvo::scenes::panel_grid`),
//! so the window shows exactly the PNG; the precision picture is composed on the CPU from
//! measured renders (differences need both images) and the window shows it as a texture.
//!
//! The two paths, naive and fixed, are `parvo::scenes::uv_precision` (read it with this
//! lesson: `naive` and `fixed` are three lines each); they live in the engine because
//! `make report` (the `report_texcoords` program) measures both paths for every k from 0 to
//! 16 and writes `out/report/uv_precision.csv` and a plot.
//!
//! ## In a window
//! `--window` shows the wallpaper; drag moves the texture in every panel at once and the wheel
//! zooms in, down to single texels, so the seam at a join or a texel's filtered edge can be
//! followed pixel by pixel. `+`/`-` double or halve the repeats, `f` switches nearest and
//! linear filtering, `r` resets; `→` steps to the address modes and the precision picture
//! (zoom into its error rows to see the float32 staircase).
//!
//! ## Try this
//! - `--repeats 16` and look for the seams in the right half of the wallpaper.
//! - `--window`, `→` to the address modes, `f` for linear filtering, and zoom into the
//!   border of CLAMP_TO_BORDER: the black blends into the texture's edge texels.
//! - `make report` and compare the naive error column of `out/report/uv_precision.csv` with
//!   the predicted bound beside it.

use std::process::ExitCode;
use std::sync::Arc;

use glam::{Mat3, Vec2};
use parvo::geometry::pan_zoom::PanZoom;
use parvo::lesson::{self, grid, save_png, CommonArgs, WindowArgs};
use parvo::scene::{render_headless, Frame, Key, Pointer, Scene, TargetDesc};
use parvo::scenes::panel_grid::{plain_background, PanelGrid};
use parvo::scenes::textured_quad::QuadPass;
use parvo::scenes::uv_precision::{PrecisionScene, FRACTION, PRECISION_SIZE};
use parvo::text::label::{captioned, labelled_grid, GridLayout};
use parvo::vulkan::offscreen::Load;
use parvo::{texture, vk, DescriptorSet, Device, Image, Result, Sampler, SamplerDesc};

/// Lesson 03: tiling, address modes, and float precision far from the origin.
#[derive(clap::Parser, Debug)]
#[command(about = "Lesson 03: tiling, address modes and texture-coordinate precision")]
struct Args {
    #[command(flatten)]
    common: CommonArgs,
    #[command(flatten)]
    window: WindowArgs,
    /// How many times the wallpaper tiles repeat in each direction.
    #[arg(long, default_value_t = 4, value_parser = clap::value_parser!(u32).range(1..=256))]
    repeats: u32,
}

/// A 64×64 brick tile. Its pattern (32×16 bricks, every other row shifted by half a brick)
/// has a period that divides 64 in both directions, so copies join without a seam. With
/// `lighting_gradient` the tile gets a left-to-right brightness ramp, like a photo lit from
/// one side: the right edge no longer matches the left and every join shows.
fn brick_tile(lighting_gradient: bool) -> image::RgbaImage {
    image::RgbaImage::from_fn(64, 64, |x, y| {
        let row = y / 16;
        let shifted = (x + if row % 2 == 1 { 16 } else { 0 }) % 64;
        let mortar = y % 16 < 2 || shifted % 32 < 2;
        // Each brick's shade comes from its index inside the tile, so it repeats with the tile.
        let brick = (row * 2 + shifted / 32) % 8;
        let base: [f32; 3] = if mortar { [0.75, 0.72, 0.68] } else { [0.55 + 0.04 * brick as f32, 0.25, 0.18] };
        let light = if lighting_gradient { 0.55 + 0.7 * x as f32 / 63.0 } else { 1.0 };
        let c = |v: f32| (v * light * 255.0).clamp(0.0, 255.0) as u8;
        image::Rgba([c(base[0]), c(base[1]), c(base[2]), 255])
    })
}

/// A 32×32 texture that is easy to follow through the address modes: a blue-to-yellow ramp
/// in u, darker in v, with a white square in the top-left corner.
fn marker_texture() -> image::RgbaImage {
    image::RgbaImage::from_fn(32, 32, |x, y| {
        if x < 8 && y < 8 {
            return image::Rgba([255, 255, 255, 255]);
        }
        let u = x as f32 / 31.0;
        let shade = 1.0 - 0.6 * y as f32 / 31.0;
        let c = |v: f32| (v * shade * 255.0) as u8;
        image::Rgba([c(u), c(u), c(1.0 - u), 255])
    })
}

/// UNORM textures and target: texel bytes are filtered and stored as they are.
const FORMAT: vk::Format = vk::Format::R8G8B8A8_UNORM;

/// The scene's target: no depth (flat quads).
const TARGET: TargetDesc = TargetDesc { format: FORMAT, depth: false };

/// The address modes, in the order of the picture, with their captions. MIRROR_CLAMP_TO_EDGE
/// needs the `samplerMirrorClampToEdge` feature (core in Vulkan 1.2, optional); where a device
/// lacks it, the picture has four panels.
fn address_mode_list(device: &Device) -> Vec<(vk::SamplerAddressMode, &'static str)> {
    let mut modes = vec![
        (vk::SamplerAddressMode::REPEAT, "repeat"),
        (vk::SamplerAddressMode::MIRRORED_REPEAT, "mirrored repeat"),
        (vk::SamplerAddressMode::CLAMP_TO_EDGE, "clamp to edge"),
        (vk::SamplerAddressMode::CLAMP_TO_BORDER, "clamp to border"),
    ];
    if device.mirror_clamp_supported {
        modes.push((vk::SamplerAddressMode::MIRROR_CLAMP_TO_EDGE, "mirror clamp to edge"));
    }
    modes
}

/// The address modes' sampler: black border, so the texture's own white corner square stays
/// visible against it.
fn address_sampler(mode: vk::SamplerAddressMode, filter: Filter) -> SamplerDesc {
    SamplerDesc { border: vk::BorderColor::FLOAT_OPAQUE_BLACK, ..filter.desc().with_address(mode) }
}

/// The wallpaper's sampler: REPEAT tiles the texture.
fn wallpaper_sampler(filter: Filter) -> SamplerDesc {
    filter.desc().with_address(vk::SamplerAddressMode::REPEAT)
}

/// The sampler's filter, which `f` switches.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Filter {
    Nearest,
    Linear,
}

impl Filter {
    fn desc(self) -> SamplerDesc {
        match self {
            Filter::Nearest => SamplerDesc::NEAREST,
            Filter::Linear => SamplerDesc::LINEAR,
        }
    }

    fn other(self) -> Filter {
        match self {
            Filter::Nearest => Filter::Linear,
            Filter::Linear => Filter::Nearest,
        }
    }
}

/// |a − b| per channel, multiplied by 8 so that an error of a few levels becomes visible.
fn amplified_difference(a: &image::RgbaImage, b: &image::RgbaImage) -> image::RgbaImage {
    image::RgbaImage::from_fn(a.width(), a.height(), |x, y| {
        let (p, q) = (a.get_pixel(x, y), b.get_pixel(x, y));
        let d = |i: usize| p[i].abs_diff(q[i]).saturating_mul(8);
        image::Rgba([d(0), d(1), d(2), 255])
    })
}

/// The precision picture: for k = 0, 10, 14, 16 (the columns), the naive image, its error ×8,
/// and the fixed path's error ×8 (the rows), each a 96×96 crop (about 6×6 texels, enough to
/// see the staircase). Every row has a caption band naming it, every panel its offset.
fn precision_picture(scene: &PrecisionScene) -> Result<image::RgbaImage> {
    let shown = [0u32, 10, 14, 16];
    let truth = scene.naive(FRACTION)?;
    let (mut images, mut naive_err, mut fixed_err) = (Vec::new(), Vec::new(), Vec::new());
    for &k in &shown {
        let offset = f64::from(1u32 << k) + FRACTION;
        let crop = |img: &image::RgbaImage| image::imageops::crop_imm(img, 0, 0, 96, 96).to_image();
        let naive = scene.naive(offset)?;
        naive_err.push(crop(&amplified_difference(&truth, &naive)));
        fixed_err.push(crop(&amplified_difference(&truth, &scene.fixed(offset)?)));
        images.push(crop(&naive));
    }
    let columns: Vec<String> = shown.iter().map(|k| format!("2^{k} + 0.37")).collect();
    let rows = [
        ("float32 UVs at the offset 2^k + 0.37", &images),
        ("their error ×8 (against the offset-free image)", &naive_err),
        ("offset reduced in f64 first: error ×8 (black: none)", &fixed_err),
    ];
    let mut labelled_rows = Vec::new();
    for (title, panels) in rows {
        let cells: Vec<(&image::RgbaImage, &str)> = panels.iter().zip(&columns).map(|(p, c)| (p, c.as_str())).collect();
        labelled_rows.push(captioned(&labelled_grid(&cells, shown.len())?, &[title])?);
    }
    Ok(grid(&labelled_rows.iter().collect::<Vec<_>>(), 1))
}

/// The lesson's pictures, in the order `←`/`→` steps through them.
const PICTURES: [&str; 3] = ["03_tiling_wallpaper", "03_tiling_address_modes", "03_tiling_precision"];

/// The wallpaper's captions.
const WALLPAPER_LABELS: [&str; 2] = ["seamless tile (edges match)", "seamed tile (lit from one side)"];

/// Panel sizes of the wallpaper and of the address modes, in pixels.
const WALLPAPER_PANEL: u32 = 384;
const ADDRESS_PANEL: u32 = 192;

/// The address modes are drawn on UVs from −1 to 2: the texture itself sits in the middle ninth.
const ADDRESS_UVS: ([f32; 2], [f32; 2]) = ([-1.0, -1.0], [2.0, 2.0]);

/// Behind the panels (the quads cover them whole, so it shows nowhere in the pictures).
const BACKGROUND: [f32; 4] = [0.25, 0.25, 0.25, 1.0];

/// The window's keys (`--help` lists them too).
const CONTROLS: &[(&str, &str)] = &[
    ("+/-", "twice or half as many wallpaper repeats (1 to 256)"),
    ("f", "nearest / linear filtering"),
    ("r", "back to the picture's own setting and view"),
    ("drag", "move the texture (every panel)"),
    ("wheel", "zoom in, down to single texels"),
];

/// The UV matrix that maps (u, v) from 0 to 1 across a panel onto `uv0`..`uv1`.
fn uv_range(uv0: [f32; 2], uv1: [f32; 2]) -> Mat3 {
    Mat3::from_translation(Vec2::from(uv0)) * Mat3::from_scale(Vec2::from(uv1) - Vec2::from(uv0))
}

/// The lesson as one scene: the wallpaper and the address modes drawn panel by panel, the
/// precision picture shown as a texture; the repeats, the filter and a pan/zoom view shared by
/// every panel of the picture.
struct TilingScene {
    quad: QuadPass,
    grid: PanelGrid,
    /// The address modes' captions (the modes this device supports).
    mode_labels: Vec<&'static str>,
    /// The target's size, which the grid's panels fill.
    size: (u32, u32),
    /// The seamless and the seamed tile, and the address modes' marker texture.
    tiles: [Arc<Image>; 2],
    marker: Arc<Image>,
    modes: Vec<vk::SamplerAddressMode>,
    /// One set per panel of the current picture (made when a setting changes, never per frame).
    sets: Vec<DescriptorSet>,
    /// The precision picture, composed once on the CPU, and its set.
    precision: image::RgbaImage,
    precision_set: DescriptorSet,
    picture: usize,
    start_repeats: u32,
    repeats: u32,
    filter: Filter,
    view: PanZoom,
    device: Arc<Device>,
}

impl TilingScene {
    fn new(device: &Arc<Device>, repeats: u32) -> Result<Self> {
        let upload = |name, img: &image::RgbaImage| texture::upload_rgba8(device, name, img, FORMAT);
        let tiles = [upload("seamless tile", &brick_tile(false))?, upload("seamed tile", &brick_tile(true))?];
        let marker = upload("marker texture", &marker_texture())?;
        let modes = address_mode_list(device);
        let grid = PanelGrid::new(device, TARGET, plain_background)?;
        let precision = precision_picture(&PrecisionScene::new(device, PRECISION_SIZE)?)?;
        // Outside the picture (a window larger than it) the border's black shows.
        let border = SamplerDesc { border: vk::BorderColor::FLOAT_OPAQUE_BLACK, ..SamplerDesc::NEAREST }
            .with_address(vk::SamplerAddressMode::CLAMP_TO_BORDER);
        let precision_image = upload("precision picture", &precision)?;
        let border = Sampler::new(device, "precision picture", border)?;
        let precision_set = QuadPass::descriptor_set(device, &precision_image, &border)?;
        let quad = QuadPass::new(device, FORMAT, &precision_image, &border)?;
        let mut scene = TilingScene {
            quad,
            grid,
            mode_labels: modes.iter().map(|m| m.1).collect(),
            size: (1, 1),
            tiles,
            marker,
            modes: modes.iter().map(|m| m.0).collect(),
            sets: Vec::new(),
            precision,
            precision_set,
            picture: 0,
            start_repeats: repeats,
            repeats,
            filter: Filter::Linear,
            view: PanZoom::new(1.0, [0.0, 0.0, 1.0, 1.0]),
            device: device.clone(),
        };
        scene.show_picture(0)?;
        Ok(scene)
    }

    /// The filter picture `index` is drawn with: bilinear wallpaper, nearest address modes
    /// (so every texel the mode picks is seen as it is).
    fn own_filter(index: usize) -> Filter {
        if index == 0 {
            Filter::Linear
        } else {
            Filter::Nearest
        }
    }

    /// The size of picture `index` as the lesson writes it.
    fn picture_size(&self, index: usize) -> Result<(u32, u32)> {
        Ok(match index {
            0 => GridLayout::new(WALLPAPER_LABELS.len(), 2, (WALLPAPER_PANEL, WALLPAPER_PANEL))?.size(),
            1 => {
                let n = self.modes.len();
                GridLayout::new(n, n, (ADDRESS_PANEL, ADDRESS_PANEL))?.size()
            }
            _ => self.precision.dimensions(),
        })
    }

    /// The descriptor sets of the current picture and filter.
    fn rebuild(&mut self) -> Result<()> {
        let sampler = |desc| Sampler::new(&self.device, "lesson 03 sampler", desc);
        self.sets = match self.picture {
            0 => {
                let s = sampler(wallpaper_sampler(self.filter))?;
                self.tiles.iter().map(|t| QuadPass::descriptor_set(&self.device, t, &s)).collect::<Result<_>>()?
            }
            1 => self
                .modes
                .iter()
                .map(|&m| {
                    QuadPass::descriptor_set(&self.device, &self.marker, &sampler(address_sampler(m, self.filter))?)
                })
                .collect::<Result<_>>()?,
            _ => Vec::new(),
        };
        self.arrange()?;
        self.fit_view();
        Ok(())
    }

    /// Lays the current picture's panels out for the target's size (the precision picture
    /// has none).
    fn arrange(&mut self) -> Result<()> {
        match self.picture {
            0 => self.grid.arrange(&WALLPAPER_LABELS, 2, self.size)?,
            1 => self.grid.arrange(&self.mode_labels, self.mode_labels.len(), self.size)?,
            _ => return Ok(()),
        };
        Ok(())
    }

    /// Points the pan/zoom view at panel 0 of the picture (the other panels follow it), or
    /// at the precision picture, drawn one texel per pixel from the top left.
    fn fit_view(&mut self) {
        let (rect, texels) = match self.picture {
            0 | 1 => {
                let rect = self.grid.layout().map_or([0, 0, 1, 1], |l| l.panel_rect(0)).map(f64::from);
                let texels = if self.picture == 0 { 64.0 * f64::from(self.repeats) } else { 3.0 * 32.0 };
                (rect, texels)
            }
            _ => {
                let (w, h) = self.precision.dimensions();
                ([0.0, 0.0, f64::from(w), f64::from(h)], f64::from(w))
            }
        };
        self.view.set_view(rect, texels);
    }

    /// The UV matrix of every panel: the view first (on the panel's 0…1), then the picture's
    /// UV range (0 to the repeats, or −1 to 2).
    fn panel_matrix(&self) -> Mat3 {
        let range = if self.picture == 0 {
            let r = self.repeats as f32;
            uv_range([0.0, 0.0], [r, r])
        } else {
            uv_range(ADDRESS_UVS.0, ADDRESS_UVS.1)
        };
        range * self.view.matrix()
    }
}

impl Scene for TilingScene {
    fn name(&self) -> &str {
        "03_tiling"
    }

    fn status(&self) -> String {
        let zoom = format!("zoom {:.1}×", self.view.zoom);
        let filter = format!("{:?}", self.filter).to_lowercase();
        match self.picture {
            0 => format!("wallpaper: seamless | seamed tile, {r}×{r} repeats, {filter}, {zoom}", r = self.repeats),
            1 => format!("address modes on UVs from -1 to 2, {filter}, {zoom}"),
            _ => format!("precision: float32 UVs at 2^k + 0.37 and their errors ×8 (composed on the CPU), {zoom}"),
        }
    }

    fn controls(&self) -> &'static [(&'static str, &'static str)] {
        CONTROLS
    }

    fn key(&mut self, key: Key) -> Result<bool> {
        match key {
            // The repeats belong to the wallpaper: these keys switch to it.
            Key::Plus | Key::Minus if self.picture != 0 => {
                self.show_picture(0)?;
                return self.key(key);
            }
            Key::Plus if self.repeats < 256 => self.repeats *= 2,
            Key::Minus if self.repeats > 1 => self.repeats /= 2,
            Key::Char('f') if self.picture < 2 => self.filter = self.filter.other(),
            Key::Char('r') => {
                let picture = self.picture;
                self.show_picture(picture)?;
                return Ok(true);
            }
            _ => return Ok(false),
        }
        self.rebuild()?;
        Ok(true)
    }

    fn pointer(&mut self, input: Pointer) -> bool {
        // Every panel shows the same texture region as panel 0: input over any panel acts
        // as if over the same place of panel 0, which the view maps.
        let input = if self.picture < 2 { self.grid.to_first_panel(input) } else { input };
        self.view.pointer(input)
    }

    fn pictures(&self) -> &'static [&'static str] {
        &PICTURES
    }

    fn show_picture(&mut self, index: usize) -> Result<()> {
        self.picture = index.min(PICTURES.len() - 1);
        self.repeats = self.start_repeats;
        self.filter = Self::own_filter(self.picture);
        self.view.reset();
        self.rebuild()
    }

    fn picture(&self) -> Option<usize> {
        let own = self.repeats == self.start_repeats
            && self.filter == Self::own_filter(self.picture)
            && self.view.is_identity();
        own.then_some(self.picture)
    }

    fn target(&self) -> TargetDesc {
        TARGET
    }

    fn resize(&mut self, width: u32, height: u32) -> Result<()> {
        self.size = (width, height);
        self.arrange()?;
        self.fit_view();
        Ok(())
    }

    fn record(&mut self, frame: &mut Frame<'_>) -> Result<()> {
        let (picture, quad) = (self.picture, &self.quad);
        if picture == 2 {
            // One texel per pixel from the top left: the view's 0…1 spans the picture, which
            // spans (picture size / target size) of the quad's 0…1.
            let (w, h) = frame.target.size();
            let (pw, ph) = self.precision.dimensions();
            let m = self.view.matrix() * Mat3::from_scale(Vec2::new(w as f32 / pw as f32, h as f32 / ph as f32));
            let set = &self.precision_set;
            return frame.target.record_pass(frame.cmd, Load::Clear(BACKGROUND), |cmd| {
                quad.draw(cmd, set, m);
                Ok(())
            });
        }
        let (sets, m) = (&self.sets, self.panel_matrix());
        self.grid.record(frame.cmd, frame.target, |cmd, i| {
            quad.draw(cmd, &sets[i], m);
            Ok(())
        })
    }
}

/// Picture `index` as the lesson writes it: the wallpaper and the address modes drawn by the
/// scene the window shows, the precision picture as composed.
fn render_picture(device: &Arc<Device>, scene: &mut TilingScene, index: usize) -> Result<image::RgbaImage> {
    scene.show_picture(index)?;
    if index == 2 {
        return Ok(scene.precision.clone());
    }
    let size = scene.picture_size(index)?;
    render_headless(device, scene, size, 0.0)
}

fn run(args: Args) -> Result<()> {
    let device = args.common.open_device()?;
    let mut scene = TilingScene::new(&device, args.repeats)?;
    for (index, name) in PICTURES.iter().enumerate() {
        let picture = render_picture(&device, &mut scene, index)?;
        save_png(&args.common.out.join(format!("{name}.png")), &picture)?;
    }
    drop(scene);
    lesson::finish(&device)
}

fn main() -> ExitCode {
    let args: Args = lesson::parse(CONTROLS);
    let size = match GridLayout::new(WALLPAPER_LABELS.len(), 2, (WALLPAPER_PANEL, WALLPAPER_PANEL)) {
        Ok(layout) => layout.size(),
        Err(e) => return lesson::main(|| Err(e)),
    };
    let (window, common, repeats) = (args.window.clone(), args.common.clone(), args.repeats);
    lesson::run(window, common, size, |device| TilingScene::new(device, repeats), || run(args))
}

#[cfg(test)]
mod tests {
    //! Lesson 03: tiling seams, address modes, and float precision of large UV offsets.

    use super::*;
    use parvo::measure::screenshot::{assert_clean, check_screenshot, lavapipe, Thresholds};
    use parvo::scenes::textured_quad::{quad, QuadRenderer};
    use parvo::scenes::uv_precision::{precision_table, predicted_bound};
    use parvo::{vk, SamplerDesc};

    /// Flat-colour bricks and ramps: identical run to run on one machine; a mean FLIP of 0.01
    /// leaves room for other CPUs' rounding, while a wrong address mode changes whole panels
    /// (mean > 0.1). The percentile bound catches a single wrong panel corner.
    const T: Thresholds = Thresholds { mean: 0.01, percentile: Some((0.999, 0.3)) };

    /// Draws `tex` over the whole `size`×`size` target with UVs from `uv0` to `uv1` (the tests'
    /// exact checks of the tiles and modes, one image each).
    fn draw_full(
        device: &Arc<Device>,
        tex: &image::RgbaImage,
        sampler: SamplerDesc,
        uv0: [f32; 2],
        uv1: [f32; 2],
        size: u32,
    ) -> Result<image::RgbaImage> {
        let image = texture::upload_rgba8(device, "lesson 03 texture", tex, FORMAT)?;
        let sampler = Sampler::new(device, "lesson 03 sampler", sampler)?;
        let renderer = QuadRenderer::new(device, &image, &sampler, (size, size))?;
        Ok(renderer.draw(&[quad(-1.0, -1.0, 1.0, 1.0, uv0, uv1)], Mat3::IDENTITY)?.0)
    }

    /// The lesson's three pictures at its own sizes, captions included.
    #[test]
    fn screenshots() {
        let device = lavapipe();
        let mut scene = TilingScene::new(&device, 4).unwrap();
        for (index, name) in PICTURES.iter().enumerate() {
            check_screenshot(name, &render_picture(&device, &mut scene, index).unwrap(), T);
        }
        assert_clean(&device);
    }

    /// Mean absolute colour jump between pixel columns x−1 and x of an image.
    fn column_jump(img: &image::RgbaImage, x: u32) -> f64 {
        let total: u32 = (0..img.height())
            .map(|y| {
                (0..3).map(|c| u32::from(img.get_pixel(x - 1, y)[c].abs_diff(img.get_pixel(x, y)[c]))).sum::<u32>()
            })
            .sum();
        f64::from(total) / f64::from(img.height() * 3)
    }

    /// With the seamless tile a join looks like any other column boundary; with the unevenly
    /// lit tile it is a visible step. 256 pixels for 4 repeats: one texel per pixel.
    #[test]
    fn seamless_tile_has_no_seam_and_seamed_tile_has_one() {
        let device = lavapipe();
        let sampler = SamplerDesc::NEAREST.with_address(vk::SamplerAddressMode::REPEAT);
        for (seamed, name) in [(false, "seamless"), (true, "seamed")] {
            let img = draw_full(&device, &brick_tile(seamed), sampler, [0.0, 0.0], [4.0, 4.0], 256).unwrap();
            // Exactly periodic: tile copies are identical pixel for pixel.
            for x in 0..64 {
                for y in 0..256 {
                    assert_eq!(img.get_pixel(x, y), img.get_pixel(x + 128, y), "{name}: copies differ at {x},{y}");
                }
            }
            let joins: f64 = [64, 128, 192].iter().map(|&x| column_jump(&img, x)).sum::<f64>() / 3.0;
            let inside: f64 = (40..56).map(|x| column_jump(&img, x)).sum::<f64>() / 16.0;
            if seamed {
                assert!(joins > 60.0 && joins > 10.0 * inside, "{name}: join step {joins:.1}, inside {inside:.1}");
            } else {
                assert!(joins < 40.0, "{name}: join step {joins:.1} (inside {inside:.1})");
            }
        }
        assert_clean(&device);
    }

    /// REPEAT keeps the fraction, MIRRORED_REPEAT mirrors odd copies, CLAMP_TO_EDGE repeats the
    /// edge texel, CLAMP_TO_BORDER returns the border colour: checked on exact texels.
    #[test]
    fn address_modes_follow_the_spec() {
        let device = lavapipe();
        let tex = marker_texture();
        // 96 pixels for u in [−1, 2]: 32 pixels per unit, one pixel per texel.
        let draw = |mode| {
            let s =
                SamplerDesc { border: vk::BorderColor::FLOAT_OPAQUE_BLACK, ..SamplerDesc::NEAREST.with_address(mode) };
            draw_full(&device, &tex, s, [-1.0, -1.0], [2.0, 2.0], 96).unwrap()
        };
        let texel = |x: u32, y: u32| *tex.get_pixel(x, y);
        let repeat = draw(vk::SamplerAddressMode::REPEAT);
        let mirror = draw(vk::SamplerAddressMode::MIRRORED_REPEAT);
        let clamp = draw(vk::SamplerAddressMode::CLAMP_TO_EDGE);
        let border = draw(vk::SamplerAddressMode::CLAMP_TO_BORDER);
        assert!(device.mirror_clamp_supported, "lavapipe offers samplerMirrorClampToEdge");
        let mirror_clamp = draw(vk::SamplerAddressMode::MIRROR_CLAMP_TO_EDGE);
        for (px, py) in [(5u32, 40u32), (20, 70), (90, 3)] {
            // Pixel p shows u = p/32 − 1 (+ half a texel): texel coordinate p − 32, wrapped.
            let (u, v) = (px as i32 - 32, py as i32 - 32);
            let wrap = |t: i32| t.rem_euclid(32) as u32;
            let mirror_of = |t: i32| {
                let m = t.rem_euclid(64);
                if m < 32 {
                    m as u32
                } else {
                    (63 - m) as u32
                }
            };
            let clamp_of = |t: i32| t.clamp(0, 31) as u32;
            // The spec: clamp(mirror(t), 0, size − 1), with mirror(t) = t ≥ 0 ? t : −(1 + t).
            let mirror_clamp_of = |t: i32| (if t >= 0 { t } else { -(1 + t) }).clamp(0, 31) as u32;
            assert_eq!(*repeat.get_pixel(px, py), texel(wrap(u), wrap(v)), "repeat at {px},{py}");
            assert_eq!(*mirror.get_pixel(px, py), texel(mirror_of(u), mirror_of(v)), "mirror at {px},{py}");
            assert_eq!(*clamp.get_pixel(px, py), texel(clamp_of(u), clamp_of(v)), "clamp at {px},{py}");
            assert_eq!(
                *mirror_clamp.get_pixel(px, py),
                texel(mirror_clamp_of(u), mirror_clamp_of(v)),
                "mirror clamp at {px},{py}"
            );
            let inside = (0..32).contains(&u) && (0..32).contains(&v);
            let expected = if inside { texel(u as u32, v as u32) } else { image::Rgba([0, 0, 0, 255]) };
            assert_eq!(*border.get_pixel(px, py), expected, "border at {px},{py}");
        }
        assert_clean(&device);
    }

    /// Against the exact result (Vulkan's bilinear equations in f64, coordinates in f64), the
    /// naive float32 path's error grows with the offset and stays inside the predicted bound; the
    /// f64-reduced path stays within the bound of an offset-free UV (the sampler's own rounding)
    /// at every offset, and it is identical to the offset-free GPU image.
    #[test]
    fn large_offsets_lose_precision_unless_reduced_in_f64() {
        let device = lavapipe();
        let scene = PrecisionScene::new(&device, PRECISION_SIZE).unwrap();
        let bits = device.limits().sub_texel_precision_bits;
        let rows = precision_table(&scene, &[0, 4, 10, 13, 14, 15, 16]).unwrap();
        for r in &rows {
            let bound = predicted_bound(r.k, bits);
            assert!(r.naive <= bound, "k={}: naive error {:.2} above the predicted {bound:.2}", r.k, r.naive);
            let fixed_bound = predicted_bound(0, bits);
            assert!(
                r.fixed <= fixed_bound,
                "k={}: the fixed path is off by {:.2} (bound {fixed_bound:.2})",
                r.k,
                r.fixed
            );
            assert_eq!(r.fixed_vs_origin, 0, "k={}: the fixed path changed the picture", r.k);
        }
        let at = |k| rows.iter().find(|r| r.k == k).map(|r| r.naive).unwrap();
        assert!(at(16) >= 16.0, "at 2^16 float32 keeps 1/8 texel: expected a visible error, got {}", at(16));
        assert!(at(16) > 2.0 * at(14) && at(14) > at(10), "the error must grow: {rows:?}");
        // The exact reference is not blind: the naive error at 2^16 is far above the fixed one.
        assert!(at(16) > 8.0 * rows[0].fixed.max(1.0));
        assert_clean(&device);
    }
}
