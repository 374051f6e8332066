//! # Task #6 [Задача #6]: draw the Earth using a normal map
//!
//! Slide part 2, "Normal mapping" [Normal mapping, Модуляция нормалей]. A normal map
//! ("карта нормалей") stores, per texel, the direction the surface faces; the fragment shader
//! reads it instead of the interpolated vertex normal, so a smooth sphere of a few thousand
//! triangles shows mountains it does not have. The lesson follows the slide's three steps,
//! each its own image in `out/`:
//!
//! * `task6_earth_a_lighting.png`: step 1. One directional light (the sun), diffuse only, on
//!   a deliberately coarse sphere (`--lighting-segments`, 12 by default). Left: lighting per
//!   vertex (Task #3's vertex shader; the colour is interpolated). Right: the same
//!   lighting per pixel with the interpolated vertex normal. The left one shows the mesh
//!   (a star-shaped, blotchy terminator); the right one is smooth. Per-pixel lighting is
//!   also the only place a normal map can be read.
//! * `task6_earth_b_normal_map.png`: step 3a. The normal from the normal map, in the tangent
//!   frame `--frame` (the sphere's exact east/north frame by default), grey, no colour: the
//!   relief alone. The Himalaya and the Tibetan plateau stand out in the upper half.
//! * `task6_earth_c_earth.png`: step 3b. The Blue Marble colour texture on top, with a
//!   specular highlight on the oceans only (the water mask).
//!
//! It also writes the normal map it generated from the height map,
//! `task6_earth_normal_map.png`, and prints its mean blue. All three textures get a full mip
//! chain built on the CPU (`parvo::texture::mip_chain`: sRGB colour averaged in linear light, the
//! normal map averaged and renormalised, the mask averaged) and are sampled trilinearly, so
//! the coastlines towards the limb, where one pixel covers many texels, do not alias.
//!
//! **Errata.** The slide's encoding formula (R, G, B) = ((x, y, z) − 1) / 2 is wrong; it is
//! ((x, y, z) + 1) / 2 (see `parvo::shading::normal_map`). The slide's frame t = cross(n, (1,1,1)) is
//! NaN where n ∥ ±(1,1,1)/√3 and rotates the relief by an arbitrary angle elsewhere;
//! `--frame slide` shows it (the shader then calls the slide's `calcNormalFromNormalMap`,
//! compiled as written). `docs/normal_mapping.md` has the measurements (`parvo::measure::normal_truth`).
//!
//! **Try this.**
//! * `--frame slide`: the mountains are lit from the wrong side, differently in each place;
//!   look at the Zagros and Caucasus near (35° N, 45° E), where the slide's frame is NaN.
//! * `--sun-lon 150 --sun-lat 20`: light from the east; the relief flips its shading.
//! * `--exaggeration 1`: true-scale slopes. At this resolution the Earth is very smooth.
//! * `--lighting-segments 48`: the per-vertex sphere catches up with the per-pixel one.
//! * `--no-mipmaps --width 300 --height 300`: level 0 only; the coastlines and the relief
//!   near the limb break into noise (one pixel now covers about three colour texels at the
//!   centre, and the bilinear filter reads only four of them).

use std::path::Path;
use std::process::ExitCode;
use std::sync::Arc;

use clap::Parser;
use glam::{DMat3, DVec3, Mat4, Vec3};
use parvo::geometry::camera::Camera;
use parvo::geometry::sphere::{self, SphereMesh, VertexLayout};
use parvo::lesson::{self, CommonArgs};
use parvo::measure::normal_truth::SphereView;
use parvo::scenes::sphere_pass::SpherePass;
use parvo::shading::normal_map::{self, HeightMap, NormalMap, Relief};
use parvo::shading::tangent_frames::TangentFrame;
use parvo::texture::upload_with_mips;
use parvo::vulkan::shaders;
use parvo::{vk, Device, FilterMode, Image, OffscreenTarget, Result, Sampler, SamplerDesc};

/// The Earth textures, next to their provenance (`assets/earth/PROVENANCE.md`).
pub const ASSETS: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/assets/earth");

/// Command-line options (every one has a default: `make run` passes none).
#[derive(Parser, Clone, Debug)]
#[command(about = "Task #6: the Earth with a normal map, in the slide's three steps")]
pub struct Options {
    /// Device and output folder.
    #[command(flatten)]
    pub common: CommonArgs,
    /// Image width in pixels (stage a is two images side by side).
    #[arg(long, default_value_t = 800)]
    pub width: u32,
    /// Image height in pixels.
    #[arg(long, default_value_t = 800)]
    pub height: u32,
    /// Latitude in degrees of the point of the Earth at the image centre.
    #[arg(long, default_value_t = 18.0, allow_hyphen_values = true)]
    pub view_lat: f64,
    /// Longitude in degrees (east positive) of the point at the image centre.
    #[arg(long, default_value_t = 80.0, allow_hyphen_values = true)]
    pub view_lon: f64,
    /// Distance of the eye from the Earth's centre, in Earth radii.
    #[arg(long, default_value_t = 2.4)]
    pub distance: f64,
    /// Vertical field of view in degrees.
    #[arg(long, default_value_t = 50.0)]
    pub fov: f64,
    /// Latitude in degrees of the sub-solar point (where the sun is overhead).
    #[arg(long, default_value_t = 30.0, allow_hyphen_values = true)]
    pub sun_lat: f64,
    /// Longitude in degrees of the sub-solar point. 80° west of the view: a low sun from the
    /// west over Tibet, so slopes facing it light up and the others fall into shade.
    #[arg(long, default_value_t = 10.0, allow_hyphen_values = true)]
    pub sun_lon: f64,
    /// Vertical exaggeration of the relief (1 = true slopes).
    #[arg(long, default_value_t = normal_map::DEFAULT_EXAGGERATION)]
    pub exaggeration: f64,
    /// Tangent frame: analytic, mikktspace, derivatives, stable_onb or slide.
    #[arg(long, default_value = "analytic")]
    pub frame: TangentFrame,
    /// Segments of the coarse sphere of stage a.
    #[arg(long, default_value_t = 12)]
    pub lighting_segments: u32,
    /// Segments of the Earth sphere; default: the fewest that keep its silhouette within
    /// half a pixel of a true sphere at this size.
    #[arg(long)]
    pub segments: Option<u32>,
    /// Strength of the sun's highlight on the oceans (0 = none).
    #[arg(long, default_value_t = 0.35)]
    pub specular: f32,
    /// Sample the textures' level 0 only (bilinear), as before mipmaps: aliased coastlines.
    #[arg(long = "no-mipmaps", action = clap::ArgAction::SetFalse)]
    pub mipmaps: bool,
}

impl Options {
    /// The options with every default, for tests and the report.
    pub fn defaults() -> Self {
        Options::parse_from(["task6_earth"])
    }

    /// The Earth's orientation: turn longitude `view_lon` to face +z (the camera), then tilt
    /// latitude `view_lat` down to the centre. Rotations about y add to the longitude.
    pub fn model(&self) -> DMat3 {
        DMat3::from_rotation_x(self.view_lat.to_radians()) * DMat3::from_rotation_y(-self.view_lon.to_radians())
    }

    /// The camera on the +z axis looking at the Earth's centre, north up.
    pub fn camera(&self) -> Camera {
        Camera {
            eye: Vec3::new(0.0, 0.0, self.distance as f32),
            target: Vec3::ZERO,
            up: Vec3::Y,
            fov_y: self.fov.to_radians() as f32,
            aspect: self.width as f32 / self.height as f32,
            near: 0.1,
            far: (self.distance + 2.0) as f32,
        }
    }

    /// The view the CPU truth (`parvo::measure::normal_truth`) is computed for: the GPU's camera,
    /// model rotation and image size.
    pub fn view(&self) -> SphereView {
        SphereView { camera: self.camera(), model: self.model(), width: self.width, height: self.height }
    }

    /// World-space direction towards the sun: the sub-solar point, turned with the Earth.
    pub fn light(&self) -> DVec3 {
        self.model() * sphere::lat_lon_to_dir(self.sun_lat.to_radians(), self.sun_lon.to_radians())
    }

    /// The Earth sphere's segment count (see `--segments`).
    pub fn earth_segments(&self) -> Result<u32> {
        match self.segments {
            Some(n) => Ok(n),
            None => sphere::segments_for_view(self.distance, self.fov.to_radians(), f64::from(self.height), 0.5),
        }
    }
}

/// The uniform block of `shaders-glsl/include/earth_globals.glsl` (std140).
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub struct Globals {
    model: [f32; 16],
    view_proj: [f32; 16],
    normal_matrix: [f32; 16],
    light_dir: [f32; 4],
    camera_pos: [f32; 4],
    /// Grey albedo, ambient, ocean specular strength, shininess.
    material: [f32; 4],
}

impl Globals {
    /// The block for `opts`, with grey `albedo` and `ambient` light.
    pub fn new(opts: &Options, albedo: f32, ambient: f32) -> Self {
        let model = Mat4::from_mat3(opts.model().as_mat3());
        // The inverse transpose; for a pure rotation it equals the model matrix itself, but
        // the general formula is the one to remember.
        let normal_matrix = model.inverse().transpose();
        let camera = opts.camera();
        let l = opts.light().as_vec3();
        Globals {
            model: model.to_cols_array(),
            view_proj: camera.view_proj().to_cols_array(),
            normal_matrix: normal_matrix.to_cols_array(),
            light_dir: [l.x, l.y, l.z, 0.0],
            camera_pos: [camera.eye.x, camera.eye.y, camera.eye.z, 1.0],
            // Shininess 60: a highlight a few degrees wide, like sunglint seen from orbit.
            material: [albedo, ambient, opts.specular, 60.0],
        }
    }
}

/// The normal map (generated here from the height map) and the Earth textures on the GPU,
/// each with its full mip chain.
pub struct EarthTextures {
    /// The tangent-space normal map, as generated.
    pub normal_map: NormalMap,
    /// The same, encoded to 8 bits: exactly what the GPU samples at mip level 0.
    pub normal_map_rgba: image::RgbaImage,
    /// CPU milliseconds spent building the three mip chains (not counting file decoding).
    pub mip_ms: f64,
    /// The normal map on the GPU (`R8G8B8A8_UNORM`, full mip chain).
    pub normal_map_image: Arc<Image>,
    /// The Blue Marble colour (`R8G8B8A8_SRGB`, full mip chain).
    pub colour: Arc<Image>,
    /// The water mask, 1 on the oceans (`R8G8B8A8_UNORM`, full mip chain).
    pub water: Arc<Image>,
    /// Trilinear: what the stage images use.
    trilinear: Arc<Sampler>,
    /// Bilinear on level 0 only: what the accuracy measurement (and `--no-mipmaps`) uses.
    level0: Arc<Sampler>,
}

/// Loads the height map, builds the normal map with `opts.exaggeration` and uploads it with
/// the colour texture and the water mask, each with its mip chain.
pub fn load_textures(device: &Arc<Device>, opts: &Options) -> Result<EarthTextures> {
    let assets = Path::new(ASSETS);
    let heights = parvo::texture::load_luma8(&assets.join("earth-topology.png"))?;
    let heights = HeightMap::from_gray8(&heights, normal_map::EARTH_TOPOLOGY_METRES_PER_LEVEL)?;
    let relief = Relief { exaggeration: opts.exaggeration, ..Relief::default() };
    let normal_map = NormalMap::from_height_map(&heights, &relief)?;
    let normal_map_rgba = normal_map.to_rgba8();
    // Each texture gets its full mip chain, built on the CPU by the exact area filter in the
    // mode that suits its contents; level 0 goes up exactly as given. TRANSFER_SRC as well as
    // SAMPLED, so the tests can read each level back and compare it with the CPU's chain.
    let readable = vk::ImageUsageFlags::TRANSFER_SRC;
    // Normal maps are data: UNORM. An sRGB format would "linearise" the numbers on read. Its
    // mips average the vectors and renormalise them (a plain average would shorten them).
    let (normal_map_image, ms_n) = upload_with_mips(
        device,
        "earth normal map",
        &normal_map_rgba,
        vk::Format::R8G8B8A8_UNORM,
        FilterMode::NormalMap,
        readable,
    )?;
    let colour = parvo::texture::load_rgba8(&assets.join("earth-blue-marble.jpg"))?;
    // Colour photographs are sRGB-encoded: the sampler converts to linear light for lighting,
    // and the mips are averaged in linear light too (sRGB codes averaged directly darken
    // every coastline).
    let (colour, ms_c) =
        upload_with_mips(device, "earth colour", &colour, vk::Format::R8G8B8A8_SRGB, FilterMode::Srgb, readable)?;
    let water = parvo::texture::load_rgba8(&assets.join("earth-water.png"))?;
    // A mask is linear data: its mips are plain averages, so a coastal texel of a small mip
    // is partly water, and the highlight fades out instead of flickering.
    let (water, ms_w) =
        upload_with_mips(device, "earth water mask", &water, vk::Format::R8G8B8A8_UNORM, FilterMode::Unorm, readable)?;
    // u repeats (the date line: texel 0 and texel W−1 are neighbours; the mesh duplicates the
    // seam column, so u never jumps inside a triangle and the LOD stays continuous); v clamps
    // (nothing lies beyond the poles in the image).
    let address =
        [vk::SamplerAddressMode::REPEAT, vk::SamplerAddressMode::CLAMP_TO_EDGE, vk::SamplerAddressMode::CLAMP_TO_EDGE];
    // Trilinear: bilinear in the two levels nearest the pixel's footprint, blended. At 800
    // px one pixel covers about 1.1 colour texels at the centre of the disc (so level 0 is
    // needed there) and many more towards the limb, where the surface is foreshortened: there,
    // without mips, the coastlines alias.
    let trilinear =
        Sampler::new(device, "earth trilinear", SamplerDesc { address, ..SamplerDesc::LINEAR_MIPMAP_LINEAR })?;
    // max_lod 0: level 0 only, whatever the footprint.
    let level0 = Sampler::new(device, "earth bilinear level 0", SamplerDesc { address, ..SamplerDesc::LINEAR })?;
    Ok(EarthTextures {
        normal_map,
        normal_map_rgba,
        mip_ms: ms_n + ms_c + ms_w,
        normal_map_image,
        colour,
        water,
        trilinear,
        level0,
    })
}

/// What an Earth render writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Output {
    /// Stage b: grey, normal-mapped.
    Relief,
    /// Stage c: the colour texture, normal-mapped, ocean highlight.
    Earth,
    /// The world-space normal as a float colour (accuracy measurements).
    Normals,
}

/// The vertex shader, fragment shader and vertex layout for `frame` and `output`. Only the
/// MikkTSpace variant carries a tangent per vertex.
fn shaders_for(frame: TangentFrame, output: Output) -> (&'static [u32], &'static [u32], VertexLayout) {
    use TangentFrame as F;
    let frag = match (output, frame) {
        (Output::Relief, F::Slide) => shaders::EARTH_FRAG_RELIEF_SLIDE,
        (Output::Relief, F::StableOnb) => shaders::EARTH_FRAG_RELIEF_STABLE_ONB,
        (Output::Relief, F::Analytic) => shaders::EARTH_FRAG_RELIEF_ANALYTIC,
        (Output::Relief, F::MikkTSpace) => shaders::EARTH_FRAG_RELIEF_MIKKTSPACE,
        (Output::Relief, F::Derivatives) => shaders::EARTH_FRAG_RELIEF_DERIVATIVES,
        (Output::Earth, F::Slide) => shaders::EARTH_FRAG_EARTH_SLIDE,
        (Output::Earth, F::StableOnb) => shaders::EARTH_FRAG_EARTH_STABLE_ONB,
        (Output::Earth, F::Analytic) => shaders::EARTH_FRAG_EARTH_ANALYTIC,
        (Output::Earth, F::MikkTSpace) => shaders::EARTH_FRAG_EARTH_MIKKTSPACE,
        (Output::Earth, F::Derivatives) => shaders::EARTH_FRAG_EARTH_DERIVATIVES,
        (Output::Normals, F::Slide) => shaders::EARTH_FRAG_NORMALS_SLIDE,
        (Output::Normals, F::StableOnb) => shaders::EARTH_FRAG_NORMALS_STABLE_ONB,
        (Output::Normals, F::Analytic) => shaders::EARTH_FRAG_NORMALS_ANALYTIC,
        (Output::Normals, F::MikkTSpace) => shaders::EARTH_FRAG_NORMALS_MIKKTSPACE,
        (Output::Normals, F::Derivatives) => shaders::EARTH_FRAG_NORMALS_DERIVATIVES,
    };
    // The fragment shader needs the position for the view vector (stage c) and for the
    // derivative frame; the vertex shader passes it on only then.
    let position = output == Output::Earth || frame == F::Derivatives;
    let vert = match (frame, position) {
        (F::MikkTSpace, false) => shaders::EARTH_VERT_MIKKTSPACE,
        (F::MikkTSpace, true) => shaders::EARTH_VERT_MIKKTSPACE_POSITION,
        (_, false) => shaders::EARTH_VERT_UV,
        (_, true) => shaders::EARTH_VERT_UV_POSITION,
    };
    let layout = match frame {
        F::MikkTSpace => VertexLayout::POSITION_NORMAL_UV_TANGENT,
        _ => VertexLayout::POSITION_NORMAL_UV,
    };
    (vert, frag, layout)
}

/// Stage a's two spheres: per vertex (`per_vertex`) or per pixel, `segments` segments, into a
/// target of `format`. Grey albedo 1 and no ambient in a float target give the diffuse term
/// itself; returns the target (for readback) and the GPU milliseconds of each of `repeats`
/// frames.
pub fn render_diffuse(
    device: &Arc<Device>,
    opts: &Options,
    segments: u32,
    per_vertex: bool,
    (albedo, ambient, format): (f32, f32, vk::Format),
    repeats: usize,
) -> Result<(OffscreenTarget, Vec<f64>)> {
    let mesh = SphereMesh::new(segments, VertexLayout::POSITION_NORMAL)?;
    let shaders = if per_vertex {
        (shaders::EARTH_VERT_GOURAUD, shaders::EARTH_FRAG_GOURAUD)
    } else {
        (shaders::EARTH_VERT_LIT, shaders::EARTH_FRAG_LIT_VERTEX_NORMAL)
    };
    let name = if per_vertex { "per-vertex sphere" } else { "per-pixel sphere" };
    let globals = Globals::new(opts, albedo, ambient);
    let pass = SpherePass::new(device, name, &mesh, shaders, &[], None, &globals, format)?;
    let target = OffscreenTarget::new(device, name, opts.width, opts.height, format, false)?;
    let times = (0..repeats.max(1)).map(|_| pass.render(&target, name)).collect::<Result<Vec<f64>>>()?;
    Ok((target, times))
}

/// Stage a: per-vertex (left) and per-pixel (right) diffuse lighting of the coarse sphere.
pub fn render_stage_a(device: &Arc<Device>, opts: &Options) -> Result<image::RgbaImage> {
    // Albedo 0.8 (a light grey) and a faint ambient so the night side is not pure black.
    let look = (0.8, 0.02, vk::Format::R8G8B8A8_SRGB);
    let (left, _) = render_diffuse(device, opts, opts.lighting_segments, true, look, 1)?;
    let (right, _) = render_diffuse(device, opts, opts.lighting_segments, false, look, 1)?;
    let (left, right) = (left.read_rgba8()?, right.read_rgba8()?);
    let mut both = image::RgbaImage::new(opts.width * 2, opts.height);
    image::imageops::replace(&mut both, &left, 0, 0);
    image::imageops::replace(&mut both, &right, i64::from(opts.width), 0);
    Ok(both)
}

/// Renders the normal-mapped Earth sphere (`output`, tangent frame `frame`) `repeats` times;
/// returns the target and the GPU milliseconds of each frame.
pub fn render_earth_sphere(
    device: &Arc<Device>,
    opts: &Options,
    textures: &EarthTextures,
    frame: TangentFrame,
    output: Output,
    repeats: usize,
) -> Result<(OffscreenTarget, Vec<f64>)> {
    let (vert, frag, layout) = shaders_for(frame, output);
    let mesh = SphereMesh::new(opts.earth_segments()?, layout)?;
    let (srgb, normals) = (vk::Format::R8G8B8A8_SRGB, &textures.normal_map_image);
    let (format, globals, images) = match output {
        Output::Relief => (srgb, Globals::new(opts, 0.8, 0.02), vec![normals]),
        Output::Earth => (srgb, Globals::new(opts, 1.0, 0.02), vec![normals, &textures.colour, &textures.water]),
        Output::Normals => (vk::Format::R32G32B32A32_SFLOAT, Globals::new(opts, 1.0, 0.0), vec![normals]),
    };
    let name = format!("earth {output:?} {}", frame.name());
    // The normals measurement compares with a CPU truth that samples level 0 bilinearly, so
    // it must read exactly that; the pictures use trilinear (unless `--no-mipmaps`).
    let sampler = if output == Output::Normals || !opts.mipmaps { &textures.level0 } else { &textures.trilinear };
    let pass = SpherePass::new(device, &name, &mesh, (vert, frag), &images, Some(sampler), &globals, format)?;
    let target = OffscreenTarget::new(device, &name, opts.width, opts.height, format, false)?;
    let times = (0..repeats.max(1)).map(|_| pass.render(&target, &name)).collect::<Result<Vec<f64>>>()?;
    Ok((target, times))
}

/// Stage b (relief) or c (Earth) as an image.
pub fn render_stage(
    device: &Arc<Device>,
    opts: &Options,
    textures: &EarthTextures,
    output: Output,
) -> Result<image::RgbaImage> {
    render_earth_sphere(device, opts, textures, opts.frame, output, 1)?.0.read_rgba8()
}

/// The world-space normals the GPU computes with `frame` (RGBA32F; alpha 1 where the sphere
/// covers the pixel) and the GPU milliseconds of each of `repeats` frames.
pub fn render_normals(
    device: &Arc<Device>,
    opts: &Options,
    textures: &EarthTextures,
    frame: TangentFrame,
    repeats: usize,
) -> Result<(Vec<f32>, Vec<f64>)> {
    let (target, times) = render_earth_sphere(device, opts, textures, frame, Output::Normals, repeats)?;
    Ok((target.read_f32()?, times))
}

fn main() -> ExitCode {
    lesson::main(|| {
        let opts = Options::parse();
        let device = opts.common.open_device()?;
        let segments = opts.earth_segments()?;
        let radius_px = sphere::projected_radius_px(1.0, opts.distance, opts.fov.to_radians(), f64::from(opts.height));
        println!(
            "Earth sphere: {segments} segments, {} triangles; on-screen radius {radius_px:.0} px, silhouette error {:.2} px",
            SphereMesh::new(segments, VertexLayout::POSITION_NORMAL)?.triangle_count(),
            sphere::silhouette_error_px(segments, opts.distance, opts.fov.to_radians(), f64::from(opts.height))
        );

        lesson::save_png(&opts.common.out.join("task6_earth_a_lighting.png"), &render_stage_a(&device, &opts)?)?;

        let textures = load_textures(&device, &opts)?;
        println!(
            "normal map {}x{} at exaggeration {}: mean blue {:.4} (1 = every texel flat; normal maps are blue because most of a surface is nearly flat)",
            textures.normal_map.width,
            textures.normal_map.height,
            opts.exaggeration,
            textures.normal_map.mean_blue()
        );
        println!(
            "mip chains of the normal map, colour and water mask built on the CPU in {:.0} ms{}",
            textures.mip_ms,
            if opts.mipmaps { "" } else { " (not sampled: --no-mipmaps)" }
        );
        lesson::save_png(&opts.common.out.join("task6_earth_normal_map.png"), &textures.normal_map_rgba)?;
        println!("tangent frame: {}", opts.frame.name());
        let b = render_stage(&device, &opts, &textures, Output::Relief)?;
        lesson::save_png(&opts.common.out.join("task6_earth_b_normal_map.png"), &b)?;
        let c = render_stage(&device, &opts, &textures, Output::Earth)?;
        lesson::save_png(&opts.common.out.join("task6_earth_c_earth.png"), &c)?;
        drop(textures);
        lesson::finish(&device)
    })
}
