//! # Lesson 04: 1D, 2D and 3D textures
//!
//! **Slides:** Part 1, topic 6, "Texture dimensions" [Размерность текстур].
//!
//! A texture can have one, two or three dimensions; the sampler works the same in each, with
//! one, two or three coordinates. A **1D** texture is a lookup table: here 256 colours (a
//! colormap) addressed by a single number. A **3D** texture is a volume: here the 3D
//! Shepp–Logan head phantom, the classic test object of tomography, built from ten
//! ellipsoids. We look at it two ways: three slices (a 2D cut is just a 3D lookup with one
//! coordinate fixed) and an X-ray, the integral of density along parallel rays, which is
//! what a CT scanner measures before it reconstructs the volume. The X-ray is shown as a
//! radiograph shows it, through a second 1D lookup table (the film's greys): what absorbs
//! most, the skull where the rays graze it, is white.
//!
//! Volumes are big: the slide's 256×256×256 texture with 4 bytes per texel is 64 MiB. A
//! density needs one channel, so `R8_UNORM` holds the same volume in 16 MiB: pick the format
//! for what the shader reads. The lesson prints both figures from real allocations.
//!
//! ## Output
//! - `out/04_texture_dimensions_1d.png`: the 1D colormap, drawn through a `sampler1D`.
//! - `out/04_texture_dimensions_slices.png`: axial, coronal and sagittal slices of the volume,
//!   each labelled (the panels are viewports of one pass, over a backdrop of gaps and captions
//!   drawn by `parvo::scenes::panel_grid`, so the window shows exactly the PNG).
//! - `out/04_texture_dimensions_xray.png`: the X-ray of the phantom from the front (the skull's
//!   outline, the two ventricles dark inside it), turned by `--angle`.
//!
//! ## In a window
//! `--window` shows the X-ray; drag turns the head (around its vertical axis, and tilts it),
//! the wheel zooms, `+`/`-` double or halve the samples per ray (with fewer, the X-ray bands
//! into rings, too few samples for the volume's detail: at 64 they hide the ventricles). `→` shows the slices, where `↑`/`↓`
//! move the cut through the volume, then the 1D colormap; `r` resets.
//!
//! ## Try this
//! - `--slice 0.625` to cut through the two small ellipsoids at z = 0.25 (the default slice
//!   already shows the three tiny ones near the bottom of the axial view).
//! - `--angle 90` for a side view; `--steps 16` and watch the X-ray band as it undersamples.
//! - `--window`, then drag the head round and up: the ventricles line up behind each other.
//! - `--volume 64` and compare the slices: a coarser volume, magnified by the sampler.

use std::process::ExitCode;
use std::sync::Arc;

use glam::{Mat3, Vec3};
use parvo::geometry::orbit::Orbit;
use parvo::lesson::{self, save_png, CommonArgs, WindowArgs};
use parvo::scene::{render_headless, Frame, Key, Pointer, Scene, TargetDesc};
use parvo::scenes::panel_grid::{plain_background, PanelGrid};
use parvo::text::label::GridLayout;
use parvo::vulkan::commands::draw;
use parvo::vulkan::offscreen::Load;
use parvo::vulkan::shaders;
use parvo::{texture, vk, Binding, DescriptorSet, Device, GraphicsDesc, GraphicsPipeline, Image, ImageDesc};
use parvo::{Result, Sampler, SamplerDesc};

/// Lesson 04: a 1D colormap, slices of a 3D volume, and an X-ray through it.
#[derive(clap::Parser, Debug)]
#[command(about = "Lesson 04: 1D, 2D and 3D textures")]
struct Args {
    #[command(flatten)]
    common: CommonArgs,
    #[command(flatten)]
    window: WindowArgs,
    /// Voxels along each side of the phantom volume.
    #[arg(long, default_value_t = 256, value_parser = clap::value_parser!(u32).range(8..=512))]
    volume: u32,
    /// Where the slices cut, in [0, 1].
    #[arg(long, default_value_t = 0.5, value_parser = parse_unit)]
    slice: f32,
    /// X-ray view angle around the vertical axis, in degrees (0: from the front, 90: the side).
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    angle: f32,
    /// Samples along each X-ray.
    #[arg(long, default_value_t = 256, value_parser = clap::value_parser!(i32).range(1..=4096))]
    steps: i32,
    /// Output size of each picture, in pixels.
    #[arg(long, default_value_t = 320, value_parser = clap::value_parser!(u32).range(16..=4096))]
    size: u32,
}

fn parse_unit(s: &str) -> std::result::Result<f32, String> {
    match s.parse::<f32>() {
        Ok(v) if (0.0..=1.0).contains(&v) => Ok(v),
        _ => Err(format!("{s:?}: a position from 0 to 1")),
    }
}

/// One ellipsoid of the phantom: density added inside it, semi-axes, centre, rotation about z.
struct Ellipsoid {
    density: f32,
    axes: [f32; 3],
    centre: [f32; 3],
    phi_deg: f32,
}

/// The 3D Shepp–Logan phantom: Toft's "modified" densities (higher contrast than the
/// original 2, −0.98, −0.02, ...) on ellipsoids extended to 3D, as in Schabel's `phantom3d`.
/// Coordinates in [−1, 1]³, y up the face, z up the head. The two ventricles are turned by
/// ±18° about z; the extra 10° tilt that `phantom3d` gives them is left out.
const PHANTOM: [Ellipsoid; 10] = [
    Ellipsoid { density: 1.0, axes: [0.69, 0.92, 0.81], centre: [0.0, 0.0, 0.0], phi_deg: 0.0 },
    Ellipsoid { density: -0.8, axes: [0.6624, 0.874, 0.78], centre: [0.0, -0.0184, 0.0], phi_deg: 0.0 },
    Ellipsoid { density: -0.2, axes: [0.11, 0.31, 0.22], centre: [0.22, 0.0, 0.0], phi_deg: -18.0 },
    Ellipsoid { density: -0.2, axes: [0.16, 0.41, 0.28], centre: [-0.22, 0.0, 0.0], phi_deg: 18.0 },
    Ellipsoid { density: 0.1, axes: [0.21, 0.25, 0.41], centre: [0.0, 0.35, -0.15], phi_deg: 0.0 },
    Ellipsoid { density: 0.1, axes: [0.046, 0.046, 0.05], centre: [0.0, 0.1, 0.25], phi_deg: 0.0 },
    Ellipsoid { density: 0.1, axes: [0.046, 0.046, 0.05], centre: [0.0, -0.1, 0.25], phi_deg: 0.0 },
    Ellipsoid { density: 0.1, axes: [0.046, 0.023, 0.05], centre: [-0.08, -0.605, 0.0], phi_deg: 0.0 },
    Ellipsoid { density: 0.1, axes: [0.023, 0.023, 0.02], centre: [0.0, -0.606, 0.0], phi_deg: 0.0 },
    Ellipsoid { density: 0.1, axes: [0.023, 0.046, 0.02], centre: [0.06, -0.605, 0.0], phi_deg: 0.0 },
];

/// The phantom's density at a point of [−1, 1]³ (the sum over the ellipsoids containing it).
fn phantom_density(p: Vec3) -> f32 {
    PHANTOM
        .iter()
        .filter(|e| {
            let (s, c) = e.phi_deg.to_radians().sin_cos();
            let d = p - Vec3::from(e.centre);
            // Rotate the point into the ellipsoid's frame (inverse rotation about z).
            let q = Vec3::new(c * d.x + s * d.y, -s * d.x + c * d.y, d.z) / Vec3::from(e.axes);
            q.length_squared() <= 1.0
        })
        .map(|e| e.density)
        .sum()
}

/// The phantom sampled at voxel centres into an `n`³ R8 volume (x fastest, then y, then z).
/// Densities lie in [0, 1]; they are stored as `round(255 · density)`.
fn phantom_volume(n: u32) -> Vec<u8> {
    let mut voxels = Vec::with_capacity((n * n * n) as usize);
    let coord = |i: u32| (i as f32 + 0.5) / n as f32 * 2.0 - 1.0;
    for z in 0..n {
        for y in 0..n {
            for x in 0..n {
                // Texture v grows downwards and the face's y upwards: flip y so images stand upright.
                let d = phantom_density(Vec3::new(coord(x), -coord(y), coord(z)));
                voxels.push((d.clamp(0.0, 1.0) * 255.0).round() as u8);
            }
        }
    }
    voxels
}

/// A 256-entry colormap from black through purple and orange to pale yellow ("inferno"-like),
/// as RGBA8 texels for a 1D texture.
fn colormap() -> Vec<u8> {
    const STOPS: [(f32, [f32; 3]); 5] = [
        (0.0, [0.0, 0.0, 0.02]),
        (0.3, [0.34, 0.06, 0.43]),
        (0.55, [0.73, 0.21, 0.33]),
        (0.8, [0.98, 0.55, 0.04]),
        (1.0, [0.99, 1.0, 0.64]),
    ];
    (0..256)
        .flat_map(|i| {
            let t = i as f32 / 255.0;
            let k = STOPS.iter().rposition(|s| s.0 <= t).unwrap_or(0).min(STOPS.len() - 2);
            let (a, b) = (STOPS[k], STOPS[k + 1]);
            let f = (t - a.0) / (b.0 - a.0);
            let c = |j: usize| ((a.1[j] + (b.1[j] - a.1[j]) * f) * 255.0).round() as u8;
            [c(0), c(1), c(2), 255]
        })
        .collect()
}

/// The X-ray film: 256 greys from black to a cool white (a radiograph on a light box), the
/// second 1D lookup table of the lesson.
fn film() -> Vec<u8> {
    (0..256u32)
        .flat_map(|i| {
            let t = i as f32 / 255.0;
            let c = |white: f32| (t * white * 255.0).round() as u8;
            [c(0.93), c(0.96), c(1.0), 255]
        })
        .collect()
}

/// Push constants of `volume_slice.frag`.
#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct SlicePush {
    axis: i32,
    position: f32,
}

/// Push constants of `volume_xray.frag`: camera axes as vec4s (std430 aligns vec3 to 16).
#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct XrayPush {
    right: [f32; 4],
    down: [f32; 4],
    forward: [f32; 4],
    steps: i32,
    lo: f32,
    hi: f32,
    _pad: f32,
}

/// The film's latitude, as line integrals of density (head units): a ray through the middle
/// of the head integrates about 0.44 (1.5 units of brain at 0.2 between two walls of skull at
/// 1), one through a ventricle about 0.32, one just inside the skull about 0.35, and one that
/// grazes the skull's inner edge about 0.52. Black below 0.25, white from 0.5: the skull's
/// outline white, the brain grey, the ventricles dark.
const FILM_LATITUDE: (f32, f32) = (0.25, 0.5);

/// How the X-ray is looked at: around the head's vertical axis, tilted, zoomed.
#[derive(Clone, Copy, Debug, PartialEq)]
struct XrayView {
    angle_deg: f32,
    pitch_deg: f32,
    zoom: f32,
    steps: i32,
}

impl XrayView {
    fn push(&self) -> XrayPush {
        // Volume z is up the head; at pitch 0 we look horizontally at it, from the front at
        // angle 0 (along +y: the face's y points up the axial slice, towards the nose). Image
        // rows grow downwards, so "down" is −z in texture space; a positive pitch looks down
        // from above, turning forward and down together about the right axis.
        let turn = Mat3::from_rotation_z(self.angle_deg.to_radians());
        let (f0, right) = (turn * Vec3::Y, turn * Vec3::X);
        let (sp, cp) = self.pitch_deg.to_radians().sin_cos();
        let forward = cp * f0 - sp * Vec3::Z;
        let down = -(cp * Vec3::Z + sp * f0);
        let v4 = |v: Vec3| [v.x, v.y, v.z, 0.0];
        let (lo, hi) = FILM_LATITUDE;
        XrayPush {
            right: v4(right / self.zoom),
            down: v4(down / self.zoom),
            forward: v4(forward),
            steps: self.steps,
            lo,
            hi,
            _pad: 0.0,
        }
    }
}

/// The lesson's pictures, in the order `←`/`→` steps through them (the X-ray first).
const PICTURES: [&str; 3] = ["04_texture_dimensions_xray", "04_texture_dimensions_slices", "04_texture_dimensions_1d"];

/// The captions of the slices, one per axis.
const SLICE_LABELS: [&str; 3] = ["axial (from above)", "coronal (front)", "sagittal (side)"];

/// Height of the 1D picture: a strip, every row the same.
const STRIP_HEIGHT: u32 = 32;

/// The size of picture `index` with pictures (panels) of `size` pixels.
fn picture_size(index: usize, size: u32) -> Result<(u32, u32)> {
    Ok(match index {
        0 => (size, size),
        1 => GridLayout::new(SLICE_LABELS.len(), 3, (size, size))?.size(),
        _ => (size, STRIP_HEIGHT),
    })
}

/// The window's keys (`--help` lists them too).
const CONTROLS: &[(&str, &str)] = &[
    ("+/-", "X-ray: twice or half as many samples per ray (1 to 4096)"),
    ("↑/↓", "slices: move the cut by 1/32 of the volume"),
    ("r", "back to the picture's own setting"),
    ("drag", "X-ray: turn the head (left/right) and tilt it (up/down)"),
    ("wheel", "X-ray: zoom"),
];

/// The lesson's textures and pipelines, and what the student changes: the X-ray's view and
/// samples, where the slices cut. Each picture is drawn into a pass of the caller's target.
struct VolumeScene {
    // Drop order: pipelines and panels, then the set (which keeps the samplers and images).
    strip: GraphicsPipeline,
    slice: GraphicsPipeline,
    xray: GraphicsPipeline,
    grid: PanelGrid,
    set: DescriptorSet,
    /// The 3D texture (`R8_UNORM`).
    volume: Arc<Image>,
    picture: usize,
    start: (XrayView, f32),
    view: XrayView,
    /// Turns the head: yaw is the X-ray's angle, pitch its tilt, distance 1/zoom.
    orbit: Orbit,
    slice_at: f32,
    device: Arc<Device>,
}

/// The orbit of an X-ray view (distance 1 is zoom 1): zoom from 4× (a ventricle fills the
/// view) down to 0.67× (the whole cube with a margin).
fn orbit_of(view: &XrayView) -> Orbit {
    Orbit::new(f64::from(view.angle_deg), f64::from(view.pitch_deg), 1.0 / f64::from(view.zoom), (0.25, 1.5))
}

/// The format of every picture: the lookup tables' bytes reach the image as stored.
const FORMAT: vk::Format = vk::Format::R8G8B8A8_UNORM;

impl VolumeScene {
    /// Builds the phantom (`n`³ voxels), the colormap and the film, uploads them, makes the
    /// pipelines; the X-ray is seen from `angle_deg` with `steps` samples per ray, the slices
    /// cut at `slice_at`.
    fn new(device: &Arc<Device>, n: u32, angle_deg: f32, steps: i32, slice_at: f32) -> Result<Self> {
        // The 1D textures: width 256, height and depth 1.
        let table = |name, texels: &[u8]| {
            texture::upload(
                device,
                ImageDesc {
                    dimension: vk::ImageType::TYPE_1D,
                    extent: vk::Extent3D { width: 256, height: 1, depth: 1 },
                    ..ImageDesc::new_2d(name, 256, 1, vk::Format::R8G8B8A8_UNORM, vk::ImageUsageFlags::SAMPLED)
                },
                &[texels],
            )
        };
        let colormap = table("colormap", &colormap())?;
        let film = table("film", &film())?;
        // The 3D texture: one byte per voxel is all a density needs.
        let volume = texture::upload(
            device,
            ImageDesc {
                dimension: vk::ImageType::TYPE_3D,
                extent: vk::Extent3D { width: n, height: n, depth: n },
                ..ImageDesc::new_2d("phantom", n, n, vk::Format::R8_UNORM, vk::ImageUsageFlags::SAMPLED)
            },
            &[&phantom_volume(n)],
        )?;
        // Trilinear interpolation between voxels; outside the volume, density 0.
        let volume_sampler = Sampler::new(
            device,
            "volume",
            SamplerDesc { border: vk::BorderColor::FLOAT_TRANSPARENT_BLACK, ..SamplerDesc::LINEAR }
                .with_address(vk::SamplerAddressMode::CLAMP_TO_BORDER),
        )?;
        // The lookup tables interpolate between neighbouring entries and clamp at their ends.
        let table_sampler = Sampler::new(device, "lookup table", SamplerDesc::LINEAR)?;
        let frag = vk::ShaderStageFlags::FRAGMENT;
        let set = DescriptorSet::new(
            device,
            "volume + colormap + film",
            &[
                Binding::Texture { image: volume.clone(), sampler: volume_sampler.clone(), stages: frag },
                Binding::Texture { image: colormap.clone(), sampler: table_sampler.clone(), stages: frag },
                Binding::Texture { image: film.clone(), sampler: table_sampler.clone(), stages: frag },
            ],
        )?;
        let pipeline = |name, fs: &[u32], push: usize| {
            GraphicsPipeline::new(
                device,
                &GraphicsDesc {
                    set_layouts: &[set.layout],
                    push_constant_bytes: push as u32,
                    ..GraphicsDesc::new(name, shaders::FULLSCREEN_VERT, fs, FORMAT)
                },
            )
        };
        let strip = pipeline("colormap strip", shaders::COLORMAP_STRIP_FRAG, 0)?;
        let slice = pipeline("volume slice", shaders::VOLUME_SLICE_FRAG, std::mem::size_of::<SlicePush>())?;
        let xray = pipeline("volume x-ray", shaders::VOLUME_XRAY_FRAG, std::mem::size_of::<XrayPush>())?;
        let grid = PanelGrid::new(device, TargetDesc { format: FORMAT, depth: false }, plain_background)?;
        let view = XrayView { angle_deg, pitch_deg: 0.0, zoom: 1.0, steps };
        Ok(VolumeScene {
            strip,
            slice,
            xray,
            grid,
            set,
            volume,
            picture: 0,
            start: (view, slice_at),
            view,
            orbit: orbit_of(&view),
            slice_at,
            device: device.clone(),
        })
    }
}

impl Scene for VolumeScene {
    fn name(&self) -> &str {
        "04_texture_dimensions"
    }

    fn status(&self) -> String {
        let v = &self.view;
        match self.picture {
            0 => format!(
                "X-ray at {:.0}°, tilted {:.0}°, {} samples per ray, zoom {:.1}×",
                v.angle_deg, v.pitch_deg, v.steps, v.zoom
            ),
            1 => format!("slices axial | coronal | sagittal at {:.3}", self.slice_at),
            _ => "the 1D colormap: 256 texels through a sampler1D".to_string(),
        }
    }

    fn controls(&self) -> &'static [(&'static str, &'static str)] {
        CONTROLS
    }

    fn key(&mut self, key: Key) -> Result<bool> {
        match key {
            // The samples belong to the X-ray, the cut to the slices: these keys switch to them.
            Key::Plus | Key::Minus if self.picture != 0 => {
                self.show_picture(0)?;
                return self.key(key);
            }
            Key::Up | Key::Down if self.picture != 1 => {
                self.show_picture(1)?;
                return self.key(key);
            }
            Key::Plus if self.view.steps < 4096 => self.view.steps *= 2,
            Key::Minus if self.view.steps > 1 => self.view.steps /= 2,
            Key::Up => self.slice_at = (self.slice_at + 1.0 / 32.0).min(1.0),
            Key::Down => self.slice_at = (self.slice_at - 1.0 / 32.0).max(0.0),
            Key::Char('r') => {
                let picture = self.picture;
                self.show_picture(picture)?;
            }
            _ => return Ok(false),
        }
        Ok(true)
    }

    fn pointer(&mut self, input: Pointer) -> bool {
        // Only the X-ray has a camera to turn.
        if self.picture != 0 || !self.orbit.pointer(input) {
            return false;
        }
        // The orbit's yaw follows the pointer; its distance is the inverse of the zoom.
        self.view.angle_deg = self.orbit.yaw_deg as f32;
        self.view.pitch_deg = self.orbit.pitch_deg as f32;
        self.view.zoom = (1.0 / self.orbit.distance) as f32;
        true
    }

    fn pictures(&self) -> &'static [&'static str] {
        &PICTURES
    }

    fn show_picture(&mut self, index: usize) -> Result<()> {
        self.picture = index.min(PICTURES.len() - 1);
        (self.view, self.slice_at) = self.start;
        self.orbit = orbit_of(&self.view);
        Ok(())
    }

    fn picture(&self) -> Option<usize> {
        ((self.view, self.slice_at) == self.start).then_some(self.picture)
    }

    fn target(&self) -> TargetDesc {
        TargetDesc { format: FORMAT, depth: false }
    }

    fn resize(&mut self, width: u32, height: u32) -> Result<()> {
        // The slices' grid (the other pictures are one image each).
        self.grid.arrange(&SLICE_LABELS, 3, (width, height))?;
        Ok(())
    }

    fn record(&mut self, frame: &mut Frame<'_>) -> Result<()> {
        let (set, device) = (self.set.set, &self.device);
        let black = Load::Clear([0.0, 0.0, 0.0, 1.0]);
        match self.picture {
            0 => {
                let (xray, push) = (&self.xray, self.view.push());
                frame.target.record_pass(frame.cmd, black, |cmd| {
                    xray.bind(cmd, Some(set));
                    xray.push(cmd, &push);
                    draw(device, cmd, 3);
                    Ok(())
                })
            }
            1 => {
                let (slice, position) = (&self.slice, self.slice_at);
                self.grid.record(frame.cmd, frame.target, |cmd, axis| {
                    // Bound per panel: the grid's backdrop was drawn with its own pipeline.
                    slice.bind(cmd, Some(set));
                    slice.push(cmd, &SlicePush { axis: axis as i32, position });
                    draw(device, cmd, 3);
                    Ok(())
                })
            }
            _ => {
                let strip = &self.strip;
                frame.target.record_pass(frame.cmd, black, |cmd| {
                    strip.bind(cmd, Some(set));
                    draw(device, cmd, 3);
                    Ok(())
                })
            }
        }
    }
}

/// Allocates (without filling) a 256³ volume in `format` and returns the bytes the driver
/// asked for: the real cost of the format choice.
fn volume_memory(device: &Arc<Device>, format: vk::Format) -> Result<u64> {
    let image = Image::new(
        device,
        ImageDesc {
            dimension: vk::ImageType::TYPE_3D,
            extent: vk::Extent3D { width: 256, height: 256, depth: 256 },
            ..ImageDesc::new_2d("256^3 volume", 256, 256, format, vk::ImageUsageFlags::SAMPLED)
        },
    )?;
    Ok(image.memory_bytes)
}

/// Picture `index` at `size` (each slice panel, the X-ray, the strip's width), drawn by the
/// scene the window shows.
fn render_picture(device: &Arc<Device>, scene: &mut VolumeScene, index: usize, size: u32) -> Result<image::RgbaImage> {
    scene.show_picture(index)?;
    render_headless(device, scene, picture_size(index, size)?, 0.0)
}

fn run(args: Args) -> Result<()> {
    let device = args.common.open_device()?;
    let out = &args.common.out;
    let mib = |b: u64| b as f64 / (1024.0 * 1024.0);
    println!(
        "256^3 RGBA8 volume: {:.1} MiB (the slide's 64 MB)",
        mib(volume_memory(&device, vk::Format::R8G8B8A8_UNORM)?)
    );
    println!(
        "256^3 R8 volume:    {:.1} MiB (one channel is all a density needs)",
        mib(volume_memory(&device, vk::Format::R8_UNORM)?)
    );

    let mut scene = VolumeScene::new(&device, args.volume, args.angle, args.steps, args.slice)?;
    println!("this lesson's {}^3 R8 phantom: {:.1} MiB", args.volume, mib(scene.volume.memory_bytes));
    for (index, name) in PICTURES.iter().enumerate() {
        let picture = render_picture(&device, &mut scene, index, args.size)?;
        save_png(&out.join(format!("{name}.png")), &picture)?;
    }
    drop(scene);
    lesson::finish(&device)
}

fn main() -> ExitCode {
    let args: Args = lesson::parse(CONTROLS);
    let (window, common, size) = (args.window.clone(), args.common.clone(), (args.size, args.size));
    let (n, angle, steps, slice) = (args.volume, args.angle, args.steps, args.slice);
    lesson::run(window, common, size, |device| VolumeScene::new(device, n, angle, steps, slice), || run(args))
}

#[cfg(test)]
mod tests {
    //! Lesson 04: the phantom, the 1D lookup, 3D slices, the X-ray, and the memory of volumes.

    use super::*;
    use glam::Vec3;
    use parvo::measure::screenshot::{assert_clean, check_screenshot, lavapipe, Thresholds};
    use parvo::vk;

    #[test]
    fn phantom_densities_at_known_points() {
        let d = phantom_density;
        assert!((d(Vec3::ZERO) - 0.2).abs() < 1e-6, "brain: 1 − 0.8");
        assert!((d(Vec3::new(0.0, 0.9, 0.0)) - 1.0).abs() < 1e-6, "skull: inside the outer ellipsoid only");
        assert!(d(Vec3::new(0.22, 0.0, 0.0)).abs() < 1e-6, "ventricle: 1 − 0.8 − 0.2");
        assert!((d(Vec3::new(0.0, 0.35, -0.15)) - 0.3).abs() < 1e-6, "the large blob: 0.2 + 0.1");
        assert_eq!(d(Vec3::new(0.0, 0.0, 0.95)), 0.0, "outside the head");
        let v = phantom_volume(16);
        assert_eq!(v.len(), 16 * 16 * 16);
    }

    /// Drawn 1:1, a `sampler1D` reproduces the 256-entry table exactly (pixel centres land on
    /// texel centres, as lesson 01 showed for 2D).
    #[test]
    fn one_dimensional_lookup_is_exact() {
        let device = lavapipe();
        let mut scene = VolumeScene::new(&device, 16, 0.0, 16, 0.5).unwrap();
        let strip = render_picture(&device, &mut scene, 2, 256).unwrap();
        let table = colormap();
        for x in 0..256 {
            assert_eq!(strip.get_pixel(x, 10).0, table[x as usize * 4..x as usize * 4 + 4], "texel {x}");
        }
        assert_clean(&device);
    }

    /// A slice is a 3D lookup with one coordinate fixed: in the middle of the brain the axial
    /// slice shows exactly colormap[51] (density 0.2 · 255 = 51, looked up at entry 51's centre),
    /// in a ventricle colormap[0]. Exact: inside each region all voxels are equal, so trilinear
    /// interpolation returns the stored code, and the 1D lookup hits a texel centre.
    #[test]
    fn slices_sample_the_volume() {
        let device = lavapipe();
        let mut scene = VolumeScene::new(&device, 64, 0.0, 16, 0.5).unwrap();
        let slices = render_picture(&device, &mut scene, 1, 128).unwrap();
        // The axial slice is the first panel of the labelled picture.
        let [x, y, ..] = GridLayout::new(SLICE_LABELS.len(), 3, (128, 128)).unwrap().panel_rect(0);
        let axial = image::imageops::crop_imm(&slices, x, y, 128, 128).to_image();
        let table = colormap();
        let entry = |i: usize| [table[4 * i], table[4 * i + 1], table[4 * i + 2], 255];
        // Pixel (64, 64) is the centre (x = 0, y = 0): brain.
        assert_eq!(axial.get_pixel(64, 64).0, entry(51));
        // x = 0.22 → pixel 64 + 0.22·64 ≈ 78: the right ventricle.
        assert_eq!(axial.get_pixel(78, 64).0, entry(0));
        // Outside the head: density 0 from CLAMP_TO_BORDER and the empty corner.
        assert_eq!(axial.get_pixel(2, 2).0, entry(0));
        assert_clean(&device);
    }

    /// The X-ray reads as a head, as a radiograph does. Along the row through the head's
    /// middle (z = 0): the skull's outline, where rays graze the bone, is much brighter than
    /// the brain just inside it, the left ventricle (no density) darker than the brain between
    /// it and the skull, and the air black. At 64³ and 128 samples, as the screenshot below
    /// (measured there: outline 161, just inside 78, brain 110, ventricle 47).
    #[test]
    fn xray_shows_the_skull_white_and_the_ventricles_dark() {
        let device = lavapipe();
        let mut scene = VolumeScene::new(&device, 64, 0.0, 128, 0.5).unwrap();
        let xray = render_picture(&device, &mut scene, 0, 128).unwrap();
        // Pixel x shows volume x = 1.2 · ((x + 0.5) / 64 − 1): the skull's outline at x = ±0.69
        // lies at pixels 27 and 100, its inner edge (±0.66) at 28 and 99, the left ventricle
        // (−0.38 to −0.06) at pixels 43 to 60.
        let grey = |x: u32| f64::from(xray.get_pixel(x, 64)[1]);
        let mean = |r: std::ops::Range<u32>| r.clone().map(grey).sum::<f64>() / r.len() as f64;
        let outline = (26..31).chain(97..102).map(grey).fold(0.0, f64::max);
        let inside = mean(29..35).max(mean(93..99));
        let (brain, ventricle) = (mean(35..42), mean(43..54));
        println!(
            "x-ray row z = 0: outline {outline}, just inside {inside:.0}, brain {brain:.0}, ventricle {ventricle:.0}"
        );
        assert!(outline > inside + 50.0, "the skull's outline must stand out: {outline} against {inside}");
        assert!(ventricle < brain - 40.0, "the ventricle must be darker than the brain: {ventricle} against {brain}");
        assert_eq!(grey(2), 0.0, "air is black");
        assert_clean(&device);
    }

    /// The slide's figure, from real allocations: 256³ RGBA8 is 64 MiB, R8 a quarter of it.
    #[test]
    fn volume_memory_matches_the_slide() {
        let device = lavapipe();
        let rgba = volume_memory(&device, vk::Format::R8G8B8A8_UNORM).unwrap();
        let r8 = volume_memory(&device, vk::Format::R8_UNORM).unwrap();
        assert!(rgba >= 256 * 256 * 256 * 4, "{rgba} bytes");
        assert!(r8 >= 256 * 256 * 256 && r8 * 4 <= rgba + rgba / 20, "R8 {r8} vs RGBA8 {rgba}");
        assert_clean(&device);
    }

    /// Smooth colormapped images: a mean FLIP of 0.01 absorbs other CPUs' rounding; a wrong
    /// axis or a flipped slice moves the ellipses and scores above 0.05. A reduced volume (64³,
    /// 128 samples per ray, 128-pixel pictures) keeps the test fast; the README shows the
    /// lesson's own 256³ pictures from `docs/lesson04/`.
    #[test]
    fn screenshots() {
        let device = lavapipe();
        let mut scene = VolumeScene::new(&device, 64, 0.0, 128, 0.5).unwrap();
        let t = Thresholds { mean: 0.01, percentile: Some((0.999, 0.3)) };
        for (index, name) in PICTURES.iter().enumerate() {
            check_screenshot(name, &render_picture(&device, &mut scene, index, 128).unwrap(), t);
        }
        assert_clean(&device);
    }
}
