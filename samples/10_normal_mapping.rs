//! # Lesson 10: normal mapping, the basic idea
//!
//! **Slides:** Part 2, "Normal mapping" [Normal mapping, Модуляция нормалей], topics 1 to 3:
//! the idea ("Основная идея") and the normal map ("карта нормалей").
//!
//! Take the slide's plane of two triangles: all four vertices have the same normal, so a
//! lit plane is one flat colour. Normal mapping takes the normal not from the vertex but from
//! a texture, per pixel, in the fragment shader: a brick wall's grooves and bevels appear
//! without a single extra triangle. The normal map is made here from a height field
//! ([`normal_map_from_heights`], written out in full): the slope of the heights in u and v
//! tilts the normal, (x, y, z) = normalize(−∂h/∂u, −∂h/∂v, 1), and each unit vector is stored
//! as a colour, (R, G, B) = ((x, y, z) + 1) / 2. The vector is in **tangent space**: x along
//! the texture's u (the tangent T), y along v (the bitangent B), z along the surface normal
//! N. The shader (`shaders-glsl/normal_plane.frag`) decodes it, n = (R, G, B)·2 − 1, and turns
//! it into world space with the T, B, N frame that each vertex carries
//! ([`PlaneVertex::tangent`]).
//!
//! Normal mapping only changes lighting. With the light off, the mapped plane is as flat as
//! the plain one; seen at a grazing angle, the shading still shows bricks but the outline of
//! the plane stays a straight line: no geometry moved (the slide: "at a grazing view one
//! still sees it is flat").
//!
//! ## Output
//! - `out/10_normal_mapping.png`: four views of the same two triangles, each under a caption
//!   that says what it shows. Top left: the vertex normal, lit (flat). Top right: the normal
//!   map, lit (bricks). Bottom left: the normal map, light off (flat again: ambient only).
//!   Bottom right: the normal map at a grazing angle (shaded bricks, straight outline).
//! - `out/10_normal_map.png`: the height field (grey) and the normal map made from it. The map
//!   is mostly light blue: where the surface is flat, (0, 0, 1) is stored as (128, 128, 255);
//!   its caption gives the mean blue, and the lesson prints the mean of each channel (the
//!   slide's "why normal maps are blue").
//!
//! ## In a window
//! `--window` shows the four views live. The right button drags the light over the plane
//! (the relief's lit and shaded sides follow it); `m` switches the normal map off and on, `l`
//! the light, `g` the front and the grazing view, each showing that one view as large as the
//! window, and `v` the four views again; drag turns the camera of the front views, the wheel
//! moves it closer; `r` resets camera and light. `→` shows the height field and the normal map
//! (drag and wheel then pan and zoom into their texels).
//!
//! ## Erratum on the slide
//! The slide gives the encoding as (R, G, B) = ((x, y, z) − 1) / 2. That maps every
//! component into [−1, 0], which no texture stores; the inverse of (x, y, z) = (R, G, B)·2 − 1
//! is (R, G, B) = ((x, y, z) + 1) / 2.
//!
//! ## Try this
//! - `--light-elevation 80`: light from straight ahead flattens the relief; `5` makes every
//!   bevel facing the light glow.
//! - `--light-azimuth -45`: light from the lower right; the grooves' lit and shaded sides swap.
//! - `--strength 3`: steeper slopes in the map; the mean blue drops.
//! - `--window`, `g`, then drag the light with the right button: the bricks' shading moves,
//!   the outline of the plane never does.

use std::process::ExitCode;
use std::sync::Arc;

use glam::{Mat3, Vec2, Vec3};
use parvo::geometry::camera::Camera;
use parvo::geometry::orbit::Orbit;
use parvo::geometry::pan_zoom::PanZoom;
use parvo::geometry::vertex::VertexLayout;
use parvo::lesson::{self, save_png, CommonArgs, WindowArgs};
use parvo::scene::{render_headless, Button, Frame, Key, Pointer, Scene, TargetDesc};
use parvo::scenes::panel_grid::PanelGrid;
use parvo::scenes::textured_quad::QuadPass;
use parvo::text::label::GridLayout;
use parvo::vulkan::commands::draw_indexed;
use parvo::vulkan::shaders;
use parvo::{texture, vk, Binding, Buffer, DescriptorSet, Device, FilterMode, GraphicsDesc, GraphicsPipeline};
use parvo::{Result, Sampler, SamplerDesc};

/// Lesson 10: a plane of two triangles with and without a normal map.
#[derive(clap::Parser, Debug)]
#[command(about = "Lesson 10: normal mapping on the slide's plane of two triangles")]
struct Args {
    #[command(flatten)]
    common: CommonArgs,
    #[command(flatten)]
    window: WindowArgs,
    /// Direction the light comes from, in the plane: degrees counter-clockwise from +u (135 =
    /// upper left).
    #[arg(long, default_value_t = 135.0, allow_hyphen_values = true)]
    light_azimuth: f32,
    /// Height of the light above the plane in degrees (90 = straight ahead).
    #[arg(long, default_value_t = 30.0, value_parser = elevation)]
    light_elevation: f32,
    /// Steepness of the relief in the normal map (1 = the height field as drawn).
    #[arg(long, default_value_t = 1.0, value_parser = strength)]
    strength: f32,
    /// Size of each of the four panels in pixels (square).
    #[arg(long, default_value_t = 256, value_parser = clap::value_parser!(u32).range(32..=4096))]
    size: u32,
}

/// `--light-elevation`: 0 to 90 degrees above the plane.
fn elevation(s: &str) -> std::result::Result<f32, String> {
    let v: f32 = s.parse().map_err(|e| format!("{e}"))?;
    (0.0..=90.0).contains(&v).then_some(v).ok_or_else(|| format!("{v}: use 0 (grazing) to 90 (straight ahead)"))
}

/// `--strength`: 0 (flat) to 20.
fn strength(s: &str) -> std::result::Result<f32, String> {
    let v: f32 = s.parse().map_err(|e| format!("{e}"))?;
    (0.0..=20.0).contains(&v).then_some(v).ok_or_else(|| format!("{v}: use 0 (flat) to 20"))
}

/// Texels per side of the height field and the normal map.
const MAP_SIZE: u32 = 256;

/// A height field of bricks, in texels (so its slopes are per texel): 64×32-texel bricks in
/// rows shifted by half a brick, 4-texel mortar grooves 3 texels deep, bevels 6 texels wide,
/// and a faint grain on the brick faces. It tiles: every period divides 256.
fn brick_heights() -> Vec<f32> {
    let n = MAP_SIZE as usize;
    let mut h = vec![0.0f32; n * n];
    for y in 0..n {
        for x in 0..n {
            let row = y / 32;
            let shift = if row % 2 == 1 { 32 } else { 0 };
            let (bx, by) = ((x + shift) % 64, y % 32);
            // Distance inside the brick from its nearest mortar edge (mortar: 2 texels each side).
            let edge = (bx.min(63 - bx).min(by.min(31 - by)) as f32 - 1.5).max(0.0);
            let bevel = (edge / 6.0).min(1.0);
            // A smooth profile (0 in the groove, 3 on the face) keeps the slopes continuous.
            let profile = 3.0 * bevel * bevel * (3.0 - 2.0 * bevel);
            let mut g = (x as u32).wrapping_mul(0x9E37_79B1) ^ (y as u32).wrapping_mul(0x85EB_CA77);
            g ^= g >> 15;
            g = g.wrapping_mul(0x2C1B_3C6D);
            let grain = (g >> 24) as f32 / 255.0 * 0.25 * bevel;
            h[y * n + x] = profile + grain;
        }
    }
    h
}

/// The normal map of `heights` (`MAP_SIZE`² texels): for each texel, the slopes by central
/// differences (neighbours wrap around, as the texture repeats), the tangent-space normal
/// normalize(−s·∂h/∂u, −s·∂h/∂v, 1), and its encoding ((x, y, z) + 1) / 2 in 8 bits.
fn normal_map_from_heights(heights: &[f32], strength: f32) -> image::RgbaImage {
    let n = MAP_SIZE as i64;
    let h = |x: i64, y: i64| heights[(y.rem_euclid(n) * n + x.rem_euclid(n)) as usize];
    image::RgbaImage::from_fn(MAP_SIZE, MAP_SIZE, |x, y| {
        let (x, y) = (i64::from(x), i64::from(y));
        // ∂h/∂u and ∂h/∂v in height per texel: the difference across two texels, halved.
        let du = (h(x + 1, y) - h(x - 1, y)) * 0.5;
        let dv = (h(x, y + 1) - h(x, y - 1)) * 0.5;
        let normal = Vec3::new(-strength * du, -strength * dv, 1.0).normalize();
        let encode = |c: f32| ((c + 1.0) * 0.5 * 255.0).round() as u8;
        image::Rgba([encode(normal.x), encode(normal.y), encode(normal.z), 255])
    })
}

/// The mean of the R, G and B channels of `map`, each in [0, 1].
fn channel_means(map: &image::RgbaImage) -> [f64; 3] {
    let mut sum = [0.0f64; 3];
    for p in map.pixels() {
        for (c, s) in sum.iter_mut().enumerate() {
            *s += f64::from(p[c]) / 255.0;
        }
    }
    sum.map(|s| s / f64::from(map.width() * map.height()))
}

/// One vertex of the plane: position, normal, texture coordinate and tangent, the layout
/// [`VertexLayout::POSITION_NORMAL_UV_TANGENT`] describes (locations 0 to 3).
#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct PlaneVertex {
    position: [f32; 3],
    /// The same for all four vertices: the plane faces +z.
    normal: [f32; 3],
    uv: [f32; 2],
    /// T = +x, the direction in which u grows. v grows downwards in the picture, along −y,
    /// so B = −cross(N, T): w = −1 says so (the shader computes B = w·cross(N, T)).
    tangent: [f32; 4],
}

/// The slide's plane: the square [−1, 1]² at z = 0, two triangles, u to the right, v down.
fn plane() -> ([PlaneVertex; 4], [u32; 6]) {
    let v = |x: f32, y: f32, u: f32, t: f32| PlaneVertex {
        position: [x, y, 0.0],
        normal: [0.0, 0.0, 1.0],
        uv: [u, t],
        tangent: [1.0, 0.0, 0.0, -1.0],
    };
    let vertices = [v(-1.0, 1.0, 0.0, 0.0), v(-1.0, -1.0, 0.0, 1.0), v(1.0, -1.0, 1.0, 1.0), v(1.0, 1.0, 1.0, 0.0)];
    (vertices, [0, 1, 2, 0, 2, 3])
}

/// The push constants of `normal_plane.vert` and `.frag`.
#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct Push {
    view_proj: [[f32; 4]; 4],
    /// Direction towards the light; w = 1 light on, 0 off.
    light: [f32; 4],
    /// x: 1 = use the normal map; y: ambient; z: albedo.
    params: [f32; 4],
}

/// How one panel is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct View {
    normal_map: bool,
    light_on: bool,
    grazing: bool,
}

impl View {
    /// Its caption: which normal, whether lit, and the grazing view.
    fn label(self) -> String {
        format!(
            "{}, {}{}",
            if self.normal_map { "normal map" } else { "vertex normal" },
            if self.light_on { "lit" } else { "light off" },
            if self.grazing { ", grazing" } else { "" }
        )
    }
}

/// The four panels of the lesson's picture, in reading order.
const VIEWS: [View; 4] = [
    View { normal_map: false, light_on: true, grazing: false },
    View { normal_map: true, light_on: true, grazing: false },
    View { normal_map: true, light_on: false, grazing: false },
    View { normal_map: true, light_on: true, grazing: true },
];

/// The lesson's colour format: the shader computes linear light, the target encodes it.
const FORMAT: vk::Format = vk::Format::R8G8B8A8_SRGB;

/// The plane, its normal map and the pipeline, made once and drawn with any [`Push`].
struct Plane {
    pipeline: GraphicsPipeline,
    set: DescriptorSet,
    vertices: Buffer,
    indices: Buffer,
    device: Arc<Device>,
}

impl Plane {
    fn new(device: &Arc<Device>, map: &image::RgbaImage) -> Result<Self> {
        // A normal map is data, not colour: UNORM (an sRGB format would bend the vectors),
        // and its mips average the vectors and renormalise them.
        let (map, _) = texture::upload_with_mips(
            device,
            "brick normal map",
            map,
            vk::Format::R8G8B8A8_UNORM,
            FilterMode::NormalMap,
            vk::ImageUsageFlags::empty(),
        )?;
        let sampler = Sampler::new(
            device,
            "normal map trilinear",
            SamplerDesc::LINEAR_MIPMAP_LINEAR.with_address(vk::SamplerAddressMode::REPEAT),
        )?;
        let set = DescriptorSet::new(device, "lesson 10 set", &[Binding::fragment_texture(&map, &sampler)])?;
        let layout = VertexLayout::POSITION_NORMAL_UV_TANGENT;
        // The Rust struct and the layout must agree byte for byte.
        debug_assert_eq!(layout.stride() as usize, std::mem::size_of::<PlaneVertex>());
        let pipeline = GraphicsPipeline::new(
            device,
            &GraphicsDesc {
                vertex_layout: Some(layout),
                set_layouts: &[set.layout],
                push_constant_bytes: std::mem::size_of::<Push>() as u32,
                ..GraphicsDesc::new(
                    "normal-mapped plane",
                    shaders::NORMAL_PLANE_VERT,
                    shaders::NORMAL_PLANE_FRAG,
                    FORMAT,
                )
            },
        )?;
        let (quad, quad_indices) = plane();
        let vertices = Buffer::with_data(device, "plane vertices", vk::BufferUsageFlags::VERTEX_BUFFER, &quad)?;
        let indices = Buffer::with_data(device, "plane indices", vk::BufferUsageFlags::INDEX_BUFFER, &quad_indices)?;
        Ok(Plane { pipeline, set, vertices, indices, device: device.clone() })
    }

    /// Draws the two triangles into the current viewport, inside a pass.
    fn record(&self, cmd: vk::CommandBuffer, push: &Push) {
        self.pipeline.bind(cmd, Some(self.set.set));
        self.pipeline.push(cmd, push);
        draw_indexed(&self.device, cmd, &self.vertices, &self.indices, 6);
    }
}

/// The front view's eye: in front of the plane and a little below it.
const FRONT_EYE: Vec3 = Vec3::new(0.0, -1.0, 3.2);

/// The camera: at `eye` in front of the plane, or low at its side (grazing).
fn camera(grazing: bool, eye: Vec3, aspect: f32) -> Camera {
    // Grazing: 9° above the plane, looking along it; z (the plane's normal) is up, so the
    // plane lies flat across the image and its far edge is the outline.
    let (eye, up) = if grazing { (Vec3::new(2.9, 0.0, 0.45), Vec3::Z) } else { (eye, Vec3::Y) };
    Camera { eye, target: Vec3::ZERO, up, fov_y: 0.75, aspect, near: 0.1, far: 10.0 }
}

/// The push constants of `view` with the light towards `light`, the front camera at `eye`.
fn push(view: View, light: Vec3, eye: Vec3, aspect: f32) -> Push {
    Push {
        view_proj: camera(view.grazing, eye, aspect).view_proj().to_cols_array_2d(),
        light: light.extend(if view.light_on { 1.0 } else { 0.0 }).to_array(),
        // Ambient 0.08 keeps the unlit side visible; albedo 0.8, a light grey plaster.
        params: [if view.normal_map { 1.0 } else { 0.0 }, 0.08, 0.8, 0.0],
    }
}

/// The direction towards a light at `azimuth` degrees in the plane (from +u, counter-clockwise
/// as seen from the front) and `elevation` degrees above it.
fn light_direction(azimuth: f32, elevation: f32) -> Vec3 {
    let (a, e) = (azimuth.to_radians(), elevation.to_radians());
    Vec3::new(e.cos() * a.cos(), e.cos() * a.sin(), e.sin())
}

/// Behind the plane: a dark blue-grey, linear (0.08, 0.08, 0.1) as the alone-drawn tests
/// clear to.
const BACKGROUND: [f32; 3] = [0.08, 0.08, 0.1];

/// A panel's place in the picture, under the plane: [`BACKGROUND`] as the sRGB target stores it.
fn plane_background(width: u32, height: u32) -> image::RgbaImage {
    // The sRGB encoding of a linear value, to 8 bits (what the GPU writes for the clear colour).
    let encode = |v: f32| {
        let e = if v <= 0.003_130_8 { 12.92 * v } else { 1.055 * v.powf(1.0 / 2.4) - 0.055 };
        (e * 255.0).round() as u8
    };
    let [r, g, b] = BACKGROUND.map(encode);
    image::RgbaImage::from_pixel(width, height, image::Rgba([r, g, b, 255]))
}

/// The second picture's two panels, the height field and the normal map, as textures drawn
/// through a UV matrix (lesson 01's textured quad, the engine's [`QuadPass`]): 1:1 they are the
/// images themselves.
struct MapPanels {
    quad: QuadPass,
    // Height field, normal map: each set keeps its texture alive.
    sets: [DescriptorSet; 2],
}

impl MapPanels {
    fn new(device: &Arc<Device>, heights: &image::RgbaImage, map: &image::RgbaImage) -> Result<Self> {
        // Shown as pictures: sRGB textures into the sRGB target, so each byte arrives as it is
        // (decoded on read, encoded on write), and NEAREST to see single texels.
        let sampler = Sampler::new(device, "map picture nearest", SamplerDesc::NEAREST)?;
        let heights = texture::upload_rgba8(device, "height field picture", heights, FORMAT)?;
        let map = texture::upload_rgba8(device, "normal map picture", map, FORMAT)?;
        let sets =
            [QuadPass::descriptor_set(device, &heights, &sampler)?, QuadPass::descriptor_set(device, &map, &sampler)?];
        Ok(MapPanels { quad: QuadPass::new(device, FORMAT, &heights, &sampler)?, sets })
    }

    /// Draws panel `index` (0 heights, 1 map) into the current viewport through `uv`.
    fn record(&self, cmd: vk::CommandBuffer, index: usize, uv: Mat3) {
        self.quad.draw(cmd, &self.sets[index.min(1)], uv);
    }
}

/// The height field as grey: 0 black, the tallest point white.
fn height_picture(heights: &[f32]) -> image::RgbaImage {
    let top = heights.iter().copied().fold(f32::MIN, f32::max).max(1e-6);
    image::RgbaImage::from_fn(MAP_SIZE, MAP_SIZE, |x, y| {
        let g = (heights[(y * MAP_SIZE + x) as usize] / top * 255.0).round() as u8;
        image::Rgba([g, g, g, 255])
    })
}

/// The captions of the second picture: the mean blue says why normal maps look blue.
fn map_labels(map: &image::RgbaImage) -> [String; 2] {
    ["height field (white: high)".to_string(), format!("normal map, mean blue {:.3}", channel_means(map)[2])]
}

/// What the scene shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Show {
    /// The four views of the picture.
    Four,
    /// One view as large as the window.
    One(View),
    /// The height field and the normal map.
    Map,
}

/// The window's keys (`--help` lists them too).
const CONTROLS: &[(&str, &str)] = &[
    ("m", "normal map on/off (one view, as large as the window)"),
    ("l", "light on/off (one view)"),
    ("g", "grazing / front view (one view)"),
    ("v", "the four views again"),
    ("r", "back to the picture's camera and light"),
    ("right drag", "move the light over the plane"),
    ("drag", "turn the front camera (on the map picture: move it)"),
    ("wheel", "camera closer/further (on the map picture: zoom into texels)"),
];

/// The lesson in a window and in its pictures: the four views, one view, or the map picture,
/// each a labelled grid; the light and the front camera shared by every view.
struct NormalMapScene {
    plane: Plane,
    maps: MapPanels,
    map_labels: [String; 2],
    grid: PanelGrid,
    show: Show,
    /// The light as `--light-azimuth` and `--light-elevation` give it, and now, in degrees.
    start_light: (f32, f32),
    light: (f32, f32),
    /// The front views' eye (the grazing view's is fixed).
    eye: Vec3,
    /// Pan and zoom of the map picture.
    map_view: PanZoom,
    size: (u32, u32),
}

/// How far the light moves over the plane per pixel of a right-button drag: the light's
/// direction, projected onto the plane, follows the pointer (200 pixels from overhead to the
/// horizon).
const LIGHT_PER_PIXEL: f32 = 1.0 / 200.0;

impl NormalMapScene {
    fn new(device: &Arc<Device>, heights: &[f32], map: &image::RgbaImage, light: (f32, f32)) -> Result<Self> {
        Ok(NormalMapScene {
            plane: Plane::new(device, map)?,
            maps: MapPanels::new(device, &height_picture(heights), map)?,
            map_labels: map_labels(map),
            grid: PanelGrid::new(device, TargetDesc { format: FORMAT, depth: false }, plane_background)?,
            show: Show::Four,
            start_light: light,
            light,
            eye: FRONT_EYE,
            map_view: PanZoom::new(f64::from(MAP_SIZE), [0.0, 0.0, 1.0, 1.0]),
            size: (1, 1),
        })
    }

    /// The views on show (none for the map picture).
    fn views(&self) -> Vec<View> {
        match self.show {
            Show::Four => VIEWS.to_vec(),
            Show::One(v) => vec![v],
            Show::Map => Vec::new(),
        }
    }

    /// Lays the panels out for the target's size.
    fn arrange(&mut self) -> Result<()> {
        let labels: Vec<String> = match self.show {
            Show::Map => self.map_labels.to_vec(),
            _ => self.views().iter().map(|v| v.label()).collect(),
        };
        let labels: Vec<&str> = labels.iter().map(String::as_str).collect();
        let layout = self.grid.arrange(&labels, 2, self.size)?;
        let [x, y, w, h] = layout.panel_rect(0).map(f64::from);
        self.map_view.set_view([x, y, w, h], f64::from(MAP_SIZE));
        Ok(())
    }

    /// Toggles one property of the view on show; from the four views or the map picture it
    /// starts from the main view (the normal map, lit, from the front).
    fn toggle(&mut self, change: impl Fn(&mut View)) -> Result<()> {
        let mut view = match self.show {
            Show::One(v) => v,
            _ => VIEWS[1],
        };
        change(&mut view);
        self.show = Show::One(view);
        self.arrange()
    }

    /// The light's direction.
    fn light(&self) -> Vec3 {
        light_direction(self.light.0, self.light.1)
    }
}

impl Scene for NormalMapScene {
    fn name(&self) -> &str {
        "10_normal_mapping"
    }

    fn status(&self) -> String {
        let what = match self.show {
            Show::Four => "four views".to_string(),
            Show::One(v) => v.label(),
            Show::Map => return format!("height field and normal map, zoom {:.1}×", self.map_view.zoom),
        };
        format!("{what}, light azimuth {:.0}°, elevation {:.0}°", self.light.0, self.light.1)
    }

    fn controls(&self) -> &'static [(&'static str, &'static str)] {
        CONTROLS
    }

    fn key(&mut self, key: Key) -> Result<bool> {
        match key {
            Key::Char('m') => self.toggle(|v| v.normal_map = !v.normal_map)?,
            Key::Char('l') => self.toggle(|v| v.light_on = !v.light_on)?,
            Key::Char('g') => self.toggle(|v| v.grazing = !v.grazing)?,
            Key::Char('v') => {
                self.show = Show::Four;
                self.arrange()?;
            }
            Key::Char('r') => {
                (self.light, self.eye) = (self.start_light, FRONT_EYE);
                self.map_view.reset();
            }
            _ => return Ok(false),
        }
        Ok(true)
    }

    fn pointer(&mut self, input: Pointer) -> bool {
        match input {
            Pointer::Drag { button: Button::Right, dx, dy, .. } if self.show != Show::Map => {
                // The light's direction seen from above the plane follows the pointer (right
                // is +u, up is +v as the front view shows them); its height follows from
                // staying a unit vector.
                let l = self.light();
                let mut flat = Vec2::new(l.x, l.y) + Vec2::new(dx, -dy) * LIGHT_PER_PIXEL;
                flat = flat.clamp_length_max(1.0);
                let up = (1.0 - flat.length_squared()).max(0.0).sqrt();
                self.light = (flat.y.atan2(flat.x).to_degrees(), up.asin().to_degrees());
                dx != 0.0 || dy != 0.0
            }
            _ if self.show == Show::Map => self.map_view.pointer(self.grid.to_first_panel(input)),
            // The grazing view keeps its place: it shows what normal mapping cannot do, from
            // where that shows best.
            _ if matches!(self.show, Show::One(View { grazing: true, .. })) => false,
            // The front camera orbits the plane's centre.
            _ => {
                let d = self.eye.length();
                let pitch = f64::from((self.eye.y / d).asin().to_degrees());
                let yaw = f64::from(self.eye.x.atan2(self.eye.z).to_degrees());
                let mut orbit = Orbit::new(yaw, pitch, f64::from(d), (1.5, 8.0));
                let changed = orbit.pointer(input);
                if changed {
                    self.eye = orbit.eye(Vec3::ZERO);
                }
                changed
            }
        }
    }

    fn pictures(&self) -> &'static [&'static str] {
        &["10_normal_mapping", "10_normal_map"]
    }

    fn show_picture(&mut self, index: usize) -> Result<()> {
        self.show = if index == 1 { Show::Map } else { Show::Four };
        (self.light, self.eye) = (self.start_light, FRONT_EYE);
        self.map_view.reset();
        self.arrange()
    }

    fn picture(&self) -> Option<usize> {
        match self.show {
            Show::Four if self.light == self.start_light && self.eye == FRONT_EYE => Some(0),
            Show::Map if self.map_view.is_identity() => Some(1),
            _ => None,
        }
    }

    fn target(&self) -> TargetDesc {
        TargetDesc { format: FORMAT, depth: false }
    }

    fn resize(&mut self, width: u32, height: u32) -> Result<()> {
        self.size = (width, height);
        self.arrange()
    }

    fn record(&mut self, frame: &mut Frame<'_>) -> Result<()> {
        let (plane, maps) = (&self.plane, &self.maps);
        if self.show == Show::Map {
            let uv = self.map_view.matrix();
            return self.grid.record(frame.cmd, frame.target, |cmd, i| {
                maps.record(cmd, i, uv);
                Ok(())
            });
        }
        let (w, h) = self.grid.layout().map_or((1, 1), |l| l.panel);
        let aspect = w as f32 / h as f32;
        let pushes: Vec<Push> = self.views().iter().map(|&v| push(v, self.light(), self.eye, aspect)).collect();
        self.grid.record(frame.cmd, frame.target, |cmd, i| {
            plane.record(cmd, &pushes[i]);
            Ok(())
        })
    }
}

/// The sizes of the two pictures: four views of `size` pixels, two to a row; and the two
/// `MAP_SIZE` panels of the map picture.
fn picture_sizes(size: u32) -> Result<[(u32, u32); 2]> {
    Ok([GridLayout::new(4, 2, (size, size))?.size(), GridLayout::new(2, 2, (MAP_SIZE, MAP_SIZE))?.size()])
}

/// The lesson's two pictures, drawn by the window's scene.
fn pictures(scene: &mut NormalMapScene, device: &Arc<Device>, size: u32) -> Result<[image::RgbaImage; 2]> {
    let sizes = picture_sizes(size)?;
    scene.show_picture(0)?;
    let views = render_headless(device, scene, sizes[0], 0.0)?;
    scene.show_picture(1)?;
    let map = render_headless(device, scene, sizes[1], 0.0)?;
    Ok([views, map])
}

fn run(args: Args) -> Result<()> {
    let device = args.common.open_device()?;
    let out = &args.common.out;
    let heights = brick_heights();
    let map = normal_map_from_heights(&heights, args.strength);
    let [r, g, b] = channel_means(&map);
    println!(
        "normal map {MAP_SIZE}x{MAP_SIZE}: mean R {r:.3}, G {g:.3}, B {b:.3} \
         (a flat texel is (0.5, 0.5, 1.0): normal maps are blue because most of a surface faces out)"
    );
    let mut scene = NormalMapScene::new(&device, &heights, &map, (args.light_azimuth, args.light_elevation))?;
    let [views, map_picture] = pictures(&mut scene, &device, args.size)?;
    save_png(&out.join("10_normal_map.png"), &map_picture)?;
    save_png(&out.join("10_normal_mapping.png"), &views)?;
    drop(scene);
    lesson::finish(&device)
}

fn main() -> ExitCode {
    let args: Args = lesson::parse(CONTROLS);
    let (window, common) = (args.window.clone(), args.common.clone());
    let size = match picture_sizes(args.size) {
        Ok(sizes) => sizes[0],
        Err(e) => return lesson::main(|| Err(e)),
    };
    let (light, strength) = ((args.light_azimuth, args.light_elevation), args.strength);
    lesson::run(
        window,
        common,
        size,
        |device| {
            let heights = brick_heights();
            NormalMapScene::new(device, &heights, &normal_map_from_heights(&heights, strength), light)
        },
        || run(args),
    )
}

#[cfg(test)]
mod tests {
    //! Lesson 10: the picture, and what the slide claims: relief only with the map and only
    //! with a light, a flat silhouette, blue maps, and the encoding's round trip.

    use super::*;
    use parvo::measure::screenshot::{assert_clean, check_screenshot, lavapipe, Thresholds};
    use parvo::text::label::labelled_grid;
    use parvo::OffscreenTarget;

    /// The plane drawn alone, unlabelled, into a 256×256 target of its own: the images the
    /// tests measure.
    struct Alone {
        plane: Plane,
        target: OffscreenTarget,
    }

    impl Alone {
        fn draw(&self, view: View) -> image::RgbaImage {
            let push = push(view, light_direction(135.0, 30.0), FRONT_EYE, 1.0);
            self.target
                .render("lesson 10 plane", [BACKGROUND[0], BACKGROUND[1], BACKGROUND[2], 1.0], |cmd| {
                    self.plane.record(cmd, &push);
                    Ok(())
                })
                .unwrap();
            self.target.read_rgba8().unwrap()
        }
    }

    fn scene(device: &Arc<Device>) -> Alone {
        let map = normal_map_from_heights(&brick_heights(), 1.0);
        let target = OffscreenTarget::new(device, "lesson 10 target", 256, 256, FORMAT, false).unwrap();
        Alone { plane: Plane::new(device, &map).unwrap(), target }
    }

    /// Standard deviation of the luminance (0..255) of the pixels the plane covers (those
    /// that differ from the background colour).
    fn relief_contrast(img: &image::RgbaImage) -> f64 {
        let background = img.get_pixel(0, 0).0;
        let lum: Vec<f64> = img
            .pixels()
            .filter(|p| p.0 != background)
            .map(|p| 0.2126 * f64::from(p[0]) + 0.7152 * f64::from(p[1]) + 0.0722 * f64::from(p[2]))
            .collect();
        let mean = lum.iter().sum::<f64>() / lum.len().max(1) as f64;
        (lum.iter().map(|l| (l - mean).powi(2)).sum::<f64>() / lum.len().max(1) as f64).sqrt()
    }

    /// Threshold: smooth shading of a procedural map, byte-identical run to run on lavapipe;
    /// mean FLIP 0.01 leaves room for other CPUs' rounding, as in the other lessons. Turning
    /// the normal map off in the top right panel moves the mean far above it (checked).
    ///
    /// The pictures are the scene's labelled grids; each panel of the four views is the plane
    /// drawn alone (the same pixels in a viewport of its own), and the map picture, drawn as
    /// textures into the sRGB target, is byte for byte `labelled_grid` of the CPU images:
    /// NEAREST at texel centres and an sRGB decode and encode change no byte.
    #[test]
    fn screenshot() {
        let device = lavapipe();
        let heights = brick_heights();
        let map = normal_map_from_heights(&heights, 1.0);
        let mut window_scene = NormalMapScene::new(&device, &heights, &map, (135.0, 30.0)).unwrap();
        let [img, map_img] = pictures(&mut window_scene, &device, 256).unwrap();
        let t = Thresholds { mean: 0.01, percentile: Some((0.999, 0.25)) };
        check_screenshot("10_normal_mapping", &img, t);
        check_screenshot("10_normal_map", &map_img, t);
        let labels = map_labels(&map);
        let cpu = labelled_grid(&[(&height_picture(&heights), &labels[0]), (&map, &labels[1])], 2).unwrap();
        assert!(map_img == cpu, "the map picture drawn on the GPU differs from labelled_grid");

        let scene = scene(&device);
        let layout = GridLayout::new(4, 2, (256, 256)).unwrap();
        for (i, &view) in VIEWS.iter().enumerate() {
            let [x, y, w, h] = layout.panel_rect(i);
            let panel = image::imageops::crop_imm(&img, x, y, w, h).to_image();
            let alone = scene.draw(view);
            let e = parvo::measure::metrics::flip_mean(&alone, &panel);
            assert!(e < 1e-3, "{view:?}: panel against the plane drawn alone: FLIP {e}");
        }
        let flat = scene.draw(View { normal_map: false, ..VIEWS[1] });
        let mapped = scene.draw(VIEWS[1]);
        let m = parvo::measure::metrics::flip_mean(&mapped, &flat);
        assert!(m > 5.0 * t.mean, "the map changes the lit plane by only {m}");
        assert_clean(&device);
    }

    /// The relief appears only with the normal map and a light: the lit mapped plane varies
    /// by tens of levels (bevels facing the light against those facing away), the plain plane
    /// and the unlit mapped plane by less than one level (one normal, or no light at all).
    #[test]
    fn relief_needs_the_map_and_a_light() {
        let device = lavapipe();
        let scene = scene(&device);
        let plain = relief_contrast(&scene.draw(VIEWS[0]));
        let mapped = relief_contrast(&scene.draw(VIEWS[1]));
        let unlit = relief_contrast(&scene.draw(VIEWS[2]));
        assert!(mapped > 10.0, "lit and mapped: contrast {mapped:.2}");
        assert!(plain < 1.0, "no map: contrast {plain:.2}");
        assert!(unlit < 1.0, "no light: contrast {unlit:.2}");
        assert_clean(&device);
    }

    /// At a grazing angle the outline stays straight: the plane's far edge is the top of its
    /// image, and in the middle third of the columns the plane covers (where the top is that
    /// edge, not a side edge) the first plane pixel lies on one straight line within a pixel.
    #[test]
    fn silhouette_stays_flat() {
        let device = lavapipe();
        let img = scene(&device).draw(VIEWS[3]);
        let background = img.get_pixel(0, 0).0;
        let edge: Vec<(f64, f64)> = (0..img.width())
            .filter_map(|x| {
                (0..img.height()).find(|&y| img.get_pixel(x, y).0 != background).map(|y| (f64::from(x), f64::from(y)))
            })
            .collect();
        assert!(edge.len() > 150, "the plane covers only {} columns", edge.len());
        let third = edge.len() / 3;
        let edge = &edge[third..2 * third];
        // Least-squares line through the edge, then the largest distance from it.
        let n = edge.len() as f64;
        let (sx, sy) = edge.iter().fold((0.0, 0.0), |(a, b), p| (a + p.0, b + p.1));
        let (mx, my) = (sx / n, sy / n);
        let sxx: f64 = edge.iter().map(|p| (p.0 - mx).powi(2)).sum();
        let sxy: f64 = edge.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
        let slope = sxy / sxx;
        let worst = edge.iter().map(|p| (p.1 - (my + slope * (p.0 - mx))).abs()).fold(0.0, f64::max);
        assert!(worst <= 1.0, "the outline deviates from a straight line by {worst:.2} px");
        assert_clean(&device);
    }

    /// Normal maps are blue: the mean of B is above the means of R and G (both near 0.5,
    /// because slopes to each side cancel), and well above 0.9 for this wall.
    #[test]
    fn normal_maps_are_blue() {
        let [r, g, b] = channel_means(&normal_map_from_heights(&brick_heights(), 1.0));
        assert!(b > r && b > g, "means R {r}, G {g}, B {b}");
        assert!((r - 0.5).abs() < 0.01 && (g - 0.5).abs() < 0.01, "R {r}, G {g}");
        assert!(b > 0.9, "B {b}");
    }

    /// The encoding and the shader's decoding are inverse: decoding a texel gives back the
    /// unit vector it stores within the 8-bit step (1/255 per component, after rounding).
    #[test]
    fn encoding_round_trips() {
        let heights = brick_heights();
        let map = normal_map_from_heights(&heights, 1.0);
        let (x, y) = (40u32, 5u32); // on a brick's bevel: a tilted normal
        let n = MAP_SIZE as usize;
        let h = |x: usize, y: usize| heights[(y % n) * n + (x % n)];
        let (xs, ys) = (x as usize, y as usize);
        let du = (h(xs + 1, ys) - h(xs - 1, ys)) * 0.5;
        let dv = (h(xs, ys + 1) - h(xs, ys - 1)) * 0.5;
        let exact = Vec3::new(-du, -dv, 1.0).normalize();
        assert!(exact.z < 0.95, "the test texel must be tilted, z = {}", exact.z);
        let p = map.get_pixel(x, y);
        let decoded = Vec3::new(p[0] as f32, p[1] as f32, p[2] as f32) / 255.0 * 2.0 - Vec3::ONE;
        assert!((decoded - exact).abs().max_element() <= 1.0 / 255.0 + 1e-6, "{decoded} vs {exact}");
    }
}
