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
struct VolumeScene {
    // Drop order: pipelines, then the set, then the samplers and images it points at.
    strip: GraphicsPipeline,
    slice: GraphicsPipeline,
    xray: GraphicsPipeline,
    set: DescriptorSet,
    /// The 3D texture (`R8_UNORM`).
    pub volume: Arc<Image>,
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
                Binding::Texture { image: volume.clone(), sampler: volume_sampler.clone(), stages: frag },
                Binding::Texture { image: colormap.clone(), sampler: colormap_sampler.clone(), stages: frag },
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
        Ok(VolumeScene { strip, slice, xray, set, volume, target, device: device.clone() })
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
        let scene = VolumeScene::new(&device, 16, 256).unwrap();
        let strip = scene.colormap_strip().unwrap();
        let table = colormap();
        for x in 0..256 {
            assert_eq!(strip.get_pixel(x, 100).0, table[x as usize * 4..x as usize * 4 + 4], "texel {x}");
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
        let scene = VolumeScene::new(&device, 64, 128).unwrap();
        let axial = scene.slice(0, 0.5).unwrap();
        let table = colormap();
        let entry = |i: usize| [table[4 * i], table[4 * i + 1], table[4 * i + 2], 255];
        let close = |a: [u8; 4], b: [u8; 4]| a == b;
        // Pixel (64, 64) is the centre (x = 0, y = 0): brain.
        assert!(close(axial.get_pixel(64, 64).0, entry(51)), "{:?} vs {:?}", axial.get_pixel(64, 64).0, entry(51));
        // x = 0.22 → pixel 64 + 0.22·64 ≈ 78: the right ventricle.
        assert!(close(axial.get_pixel(78, 64).0, entry(0)), "{:?}", axial.get_pixel(78, 64).0);
        // Outside the head: density 0 from CLAMP_TO_BORDER and the empty corner.
        assert!(close(axial.get_pixel(2, 2).0, entry(0)));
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
    /// axis or a flipped slice moves the ellipses and scores above 0.05.
    #[test]
    fn screenshots() {
        let device = lavapipe();
        let scene = VolumeScene::new(&device, 64, 128).unwrap();
        let t = Thresholds { mean: 0.01, percentile: Some((0.999, 0.3)) };
        let slices: Vec<image::RgbaImage> = (0..3).map(|a| scene.slice(a, 0.5).unwrap()).collect();
        check_screenshot(
            "04_texture_dimensions_slices",
            &parvo::lesson::grid(&slices.iter().collect::<Vec<_>>(), 3),
            t,
        );
        check_screenshot("04_texture_dimensions_xray", &scene.xray(30.0, 128).unwrap(), t);
        let strip = scene.colormap_strip().unwrap();
        check_screenshot("04_texture_dimensions_1d", &image::imageops::crop_imm(&strip, 0, 0, 128, 32).to_image(), t);
        assert_clean(&device);
    }
}
