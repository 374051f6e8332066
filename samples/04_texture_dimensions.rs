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
//! what a CT scanner measures before it reconstructs the volume.
//!
//! Volumes are big: the slide's 256×256×256 texture with 4 bytes per texel is 64 MiB. A
//! density needs one channel, so `R8_UNORM` holds the same volume in 16 MiB: pick the format
//! for what the shader reads. The lesson prints both figures from real allocations.
//!
//! ## Output
//! - `out/04_texture_dimensions_1d.png`: the 1D colormap, drawn through a `sampler1D`.
//! - `out/04_texture_dimensions_slices.png`: axial, coronal and sagittal slices of the volume.
//! - `out/04_texture_dimensions_xray.png`: the X-ray of the phantom, turned by `--angle`.
//!
//! ## Try this
//! - `--slice 0.625` to cut through the two small ellipsoids at z = 0.25 (the default slice
//!   already shows the three tiny ones near the bottom of the axial view).
//! - `--angle 90` for a side view; `--steps 16` and watch the X-ray band as it undersamples.
//! - `--volume 64` and compare the slices: a coarser volume, magnified by the sampler.

use std::process::ExitCode;
use std::sync::Arc;

use clap::Parser;
use glam::{Mat3, Vec3};
use parvo::lesson::{self, grid, save_png, CommonArgs};
use parvo::vulkan::commands::draw;
use parvo::vulkan::shaders;
use parvo::{texture, vk, Binding, DescriptorSet, Device, GraphicsDesc, GraphicsPipeline, Image, ImageDesc};
use parvo::{OffscreenTarget, Result, Sampler, SamplerDesc};

/// Lesson 04: a 1D colormap, slices of a 3D volume, and an X-ray through it.
#[derive(Parser, Debug)]
#[command(about = "Lesson 04: 1D, 2D and 3D textures")]
struct Args {
    #[command(flatten)]
    common: CommonArgs,
    /// Voxels along each side of the phantom volume.
    #[arg(long, default_value_t = 256, value_parser = clap::value_parser!(u32).range(8..=512))]
    volume: u32,
    /// Where the slices cut, in [0, 1].
    #[arg(long, default_value_t = 0.5)]
    slice: f32,
    /// X-ray view angle around the vertical axis, in degrees.
    #[arg(long, default_value_t = 30.0)]
    angle: f32,
    /// Samples along each X-ray.
    #[arg(long, default_value_t = 256, value_parser = clap::value_parser!(i32).range(1..=4096))]
    steps: i32,
    /// Output size of each picture, in pixels.
    #[arg(long, default_value_t = 320, value_parser = clap::value_parser!(u32).range(16..=4096))]
    size: u32,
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
pub fn phantom_density(p: Vec3) -> f32 {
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
pub fn phantom_volume(n: u32) -> Vec<u8> {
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
pub fn colormap() -> Vec<u8> {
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
    up: [f32; 4],
    forward: [f32; 4],
    steps: i32,
    k: f32,
    _pad: [f32; 2],
}

/// The lesson's textures and pipelines.
pub struct VolumeScene {
    // Drop order: pipelines, then the set, then the samplers and images it points at.
    strip: GraphicsPipeline,
    slice: GraphicsPipeline,
    xray: GraphicsPipeline,
    set: DescriptorSet,
    _samplers: [Sampler; 2],
    /// The 3D texture (`R8_UNORM`).
    pub volume: Image,
    /// The 1D texture (256 × `R8G8B8A8_UNORM`).
    pub colormap: Image,
    target: OffscreenTarget,
    device: Arc<Device>,
}

impl VolumeScene {
    /// Builds the phantom (`n`³ voxels) and the colormap, uploads both, makes the pipelines.
    pub fn new(device: &Arc<Device>, n: u32, size: u32) -> Result<Self> {
        // The 1D texture: width 256, height and depth 1.
        let colormap = texture::upload(
            device,
            ImageDesc {
                dimension: vk::ImageType::TYPE_1D,
                extent: vk::Extent3D { width: 256, height: 1, depth: 1 },
                ..ImageDesc::new_2d("colormap", 256, 1, vk::Format::R8G8B8A8_UNORM, vk::ImageUsageFlags::SAMPLED)
            },
            &[&colormap()],
        )?;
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
        // The lookup table interpolates between neighbouring colours and clamps at its ends.
        let colormap_sampler = Sampler::new(device, "colormap", SamplerDesc::LINEAR)?;
        let frag = vk::ShaderStageFlags::FRAGMENT;
        let set = DescriptorSet::new(
            device,
            "volume + colormap",
            &[
                Binding::Texture { view: volume.view, sampler: volume_sampler.raw, stages: frag },
                Binding::Texture { view: colormap.view, sampler: colormap_sampler.raw, stages: frag },
            ],
        )?;
        let format = vk::Format::R8G8B8A8_UNORM;
        let pipeline = |name, fs: &[u32], push: usize| {
            GraphicsPipeline::new(
                device,
                &GraphicsDesc {
                    set_layouts: &[set.layout],
                    push_constant_bytes: push as u32,
                    ..GraphicsDesc::new(name, shaders::FULLSCREEN_VERT, fs, format)
                },
            )
        };
        let strip = pipeline("colormap strip", shaders::COLORMAP_STRIP_FRAG, 0)?;
        let slice = pipeline("volume slice", shaders::VOLUME_SLICE_FRAG, std::mem::size_of::<SlicePush>())?;
        let xray = pipeline("volume x-ray", shaders::VOLUME_XRAY_FRAG, std::mem::size_of::<XrayPush>())?;
        let target = OffscreenTarget::new(device, "lesson 04 target", size, size, format, false)?;
        Ok(VolumeScene {
            strip,
            slice,
            xray,
            set,
            _samplers: [volume_sampler, colormap_sampler],
            volume,
            colormap,
            target,
            device: device.clone(),
        })
    }

    fn draw_fullscreen<T: bytemuck::Pod>(
        &self,
        what: &str,
        pipeline: &GraphicsPipeline,
        push: Option<&T>,
    ) -> Result<image::RgbaImage> {
        self.target.render(what, [0.0, 0.0, 0.0, 1.0], |cmd| {
            pipeline.bind(cmd, Some(self.set.set));
            if let Some(push) = push {
                pipeline.push(cmd, push);
            }
            draw(&self.device, cmd, 3);
            Ok(())
        })?;
        self.target.read_rgba8()
    }

    /// The colormap as a strip (every row the same).
    pub fn colormap_strip(&self) -> Result<image::RgbaImage> {
        self.draw_fullscreen("colormap strip", &self.strip, None::<&SlicePush>)
    }

    /// A slice through the volume: `axis` 0 axial, 1 coronal, 2 sagittal, at `position` in [0, 1].
    pub fn slice(&self, axis: i32, position: f32) -> Result<image::RgbaImage> {
        let push = SlicePush { axis, position };
        self.draw_fullscreen("volume slice", &self.slice, Some(&push))
    }

    /// An X-ray seen from `angle_deg` around the head's vertical axis, with `steps` samples.
    pub fn xray(&self, angle_deg: f32, steps: i32) -> Result<image::RgbaImage> {
        // Volume z is up the head; we look horizontally at it. The camera's "up" is −z in
        // texture space because image rows grow downwards.
        let turn = Mat3::from_rotation_z(angle_deg.to_radians());
        let forward = turn * Vec3::Y;
        let right = turn * Vec3::X;
        let up = Vec3::NEG_Z;
        let v4 = |v: Vec3| [v.x, v.y, v.z, 0.0];
        // k = 3: a ray through the middle crosses about 1.5 units of brain (density 0.2) and
        // two walls of skull (density 1, about 0.04 units each), so it absorbs about 1 − e^(−1.1)
        // ≈ 67 %; rays through the skull's rim absorb more. Brain and bone both stay readable.
        let push = XrayPush { right: v4(right), up: v4(up), forward: v4(forward), steps, k: 3.0, _pad: [0.0; 2] };
        self.draw_fullscreen("volume x-ray", &self.xray, Some(&push))
    }
}

/// Allocates (without filling) a 256³ volume in `format` and returns the bytes the driver
/// asked for: the real cost of the format choice.
pub fn volume_memory(device: &Arc<Device>, format: vk::Format) -> Result<u64> {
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

    let scene = VolumeScene::new(&device, args.volume, args.size)?;
    println!("this lesson's {}^3 R8 phantom: {:.1} MiB", args.volume, mib(scene.volume.memory_bytes));
    let strip = scene.colormap_strip()?;
    save_png(
        &out.join("04_texture_dimensions_1d.png"),
        &image::imageops::crop_imm(&strip, 0, 0, args.size, 32).to_image(),
    )?;
    let slices: Vec<image::RgbaImage> = (0..3).map(|axis| scene.slice(axis, args.slice)).collect::<Result<_>>()?;
    save_png(&out.join("04_texture_dimensions_slices.png"), &grid(&slices.iter().collect::<Vec<_>>(), 3))?;
    save_png(&out.join("04_texture_dimensions_xray.png"), &scene.xray(args.angle, args.steps)?)?;
    lesson::finish(&device)
}

fn main() -> ExitCode {
    let args = Args::parse();
    lesson::main(|| run(args))
}
