//! Task #6's scene [Задача #6]: the Earth drawn with a normal map, in the slide's three steps
//! (slides Part 2, "Normal mapping" [Модуляция нормалей]). `samples/task6_earth.rs` runs it
//! and explains it; the normal-mapping report and the tests measure it.
//!
//! - Stage a ([`render_stage_a`]): one directional light, diffuse only, on a coarse sphere,
//!   per vertex against per pixel.
//! - Stage b ([`Output::Relief`]): the normal from the normal map (made from the height map
//!   by [`crate::shading::normal_map`]) in a tangent frame ([`TangentFrame`]), grey: the relief
//!   alone.
//! - Stage c ([`Output::Earth`]): the Blue Marble colour on top, a highlight on the oceans.
//!
//! The shaders are `shaders-glsl/earth.vert` and `earth.frag`, one variant per output and
//! frame ([`shaders_for`]); every texture has a full mip chain built on the CPU.

use std::path::Path;
use std::sync::Arc;

use ash::vk;
use glam::{DMat3, DVec3, Mat4, Vec3};

use crate::error::Result;
use crate::geometry::camera::Camera;
use crate::geometry::sphere::{self, SphereMesh, VertexLayout};
use crate::measure::normal_truth::SphereView;
use crate::scenes::sphere_pass::SpherePass;
use crate::shading::normal_map::{self, HeightMap, NormalMap, Relief};
use crate::shading::tangent_frames::TangentFrame;
use crate::texture::{self, mip_chain::FilterMode, upload_with_mips};
use crate::vulkan::device::Device;
use crate::vulkan::image::Image;
use crate::vulkan::offscreen::OffscreenTarget;
use crate::vulkan::sampler::{Sampler, SamplerDesc};
use crate::vulkan::shaders;

/// The Earth textures, next to their provenance (`assets/earth/PROVENANCE.md`).
pub const ASSETS: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/assets/earth");

/// What Task #6 draws and how: image size, view, sun, relief, tangent frame, tessellation.
/// [`EarthView::DEFAULT`] is the README's picture; with the `cli` feature the same fields are
/// `task6_earth`'s command-line options, with those defaults.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "cli", derive(clap::Args))]
pub struct EarthView {
    /// Image width in pixels (stage a is two images side by side).
    #[cfg_attr(feature = "cli", arg(long, default_value_t = EarthView::DEFAULT.width, value_parser = clap::value_parser!(u32).range(16..=4096)))]
    pub width: u32,
    /// Image height in pixels.
    #[cfg_attr(feature = "cli", arg(long, default_value_t = EarthView::DEFAULT.height, value_parser = clap::value_parser!(u32).range(16..=4096)))]
    pub height: u32,
    /// Latitude in degrees of the point of the Earth at the image centre.
    #[cfg_attr(feature = "cli", arg(long, default_value_t = EarthView::DEFAULT.view_lat, value_parser = latitude, allow_hyphen_values = true))]
    pub view_lat: f64,
    /// Longitude in degrees (east positive) of the point at the image centre.
    #[cfg_attr(feature = "cli", arg(long, default_value_t = EarthView::DEFAULT.view_lon, allow_hyphen_values = true))]
    pub view_lon: f64,
    /// Distance of the eye from the Earth's centre, in Earth radii.
    #[cfg_attr(feature = "cli", arg(long, default_value_t = EarthView::DEFAULT.distance, value_parser = distance))]
    pub distance: f64,
    /// Vertical field of view in degrees.
    #[cfg_attr(feature = "cli", arg(long, default_value_t = EarthView::DEFAULT.fov, value_parser = field_of_view))]
    pub fov: f64,
    /// Latitude in degrees of the sub-solar point (where the sun is overhead).
    #[cfg_attr(feature = "cli", arg(long, default_value_t = EarthView::DEFAULT.sun_lat, value_parser = latitude, allow_hyphen_values = true))]
    pub sun_lat: f64,
    /// Longitude in degrees of the sub-solar point. 80° west of the view: a low sun from the
    /// west over Tibet, so slopes facing it light up and the others fall into shade.
    #[cfg_attr(feature = "cli", arg(long, default_value_t = EarthView::DEFAULT.sun_lon, allow_hyphen_values = true))]
    pub sun_lon: f64,
    /// Vertical exaggeration of the relief (1 = true slopes).
    #[cfg_attr(feature = "cli", arg(long, default_value_t = EarthView::DEFAULT.exaggeration))]
    pub exaggeration: f64,
    /// Tangent frame: analytic, mikktspace, derivatives, stable_onb or slide.
    #[cfg_attr(feature = "cli", arg(long, value_enum, default_value_t = EarthView::DEFAULT.frame))]
    pub frame: TangentFrame,
    /// Segments of the coarse sphere of stage a.
    #[cfg_attr(feature = "cli", arg(long, default_value_t = EarthView::DEFAULT.lighting_segments, value_parser = clap::value_parser!(u32).range(4..=8192)))]
    pub lighting_segments: u32,
    /// Segments of the Earth sphere; default: the fewest that keep its silhouette within
    /// half a pixel of a true sphere at this size.
    #[cfg_attr(feature = "cli", arg(long, value_parser = clap::value_parser!(u32).range(4..=8192)))]
    pub segments: Option<u32>,
    /// Strength of the sun's highlight on the oceans (0 = none).
    #[cfg_attr(feature = "cli", arg(long, default_value_t = EarthView::DEFAULT.specular))]
    pub specular: f32,
    /// Sample the textures' level 0 only (bilinear), as before mipmaps: aliased coastlines.
    #[cfg_attr(feature = "cli", arg(long = "no-mipmaps", action = clap::ArgAction::SetFalse))]
    pub mipmaps: bool,
}

impl EarthView {
    /// The defaults: an 800×800 view of the Himalaya and Tibet, lit by a low sun from the west.
    pub const DEFAULT: EarthView = EarthView {
        width: 800,
        height: 800,
        view_lat: 18.0,
        view_lon: 80.0,
        distance: 2.4,
        fov: 50.0,
        sun_lat: 30.0,
        sun_lon: 10.0,
        exaggeration: normal_map::DEFAULT_EXAGGERATION,
        frame: TangentFrame::Analytic,
        lighting_segments: 12,
        segments: None,
        specular: 0.35,
        mipmaps: true,
    };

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

/// `--view-lat`, `--sun-lat`: a latitude in degrees, −90 to 90.
#[cfg(feature = "cli")]
fn latitude(s: &str) -> std::result::Result<f64, String> {
    let v: f64 = s.parse().map_err(|e| format!("{e}"))?;
    if (-90.0..=90.0).contains(&v) {
        Ok(v)
    } else {
        Err(format!("{v} is not a latitude: use −90 to 90 degrees"))
    }
}

/// `--distance`: the eye must be outside the Earth (radius 1) and not absurdly far.
#[cfg(feature = "cli")]
fn distance(s: &str) -> std::result::Result<f64, String> {
    let v: f64 = s.parse().map_err(|e| format!("{e}"))?;
    if (1.05..=1000.0).contains(&v) {
        Ok(v)
    } else {
        Err(format!("{v}: the eye must be 1.05 to 1000 Earth radii from the centre"))
    }
}

/// `--fov`: a vertical field of view in degrees, 1 to 170.
#[cfg(feature = "cli")]
fn field_of_view(s: &str) -> std::result::Result<f64, String> {
    let v: f64 = s.parse().map_err(|e| format!("{e}"))?;
    if (1.0..=170.0).contains(&v) {
        Ok(v)
    } else {
        Err(format!("{v}: the field of view must be 1 to 170 degrees"))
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
    pub fn new(opts: &EarthView, albedo: f32, ambient: f32) -> Self {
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
pub fn load_textures(device: &Arc<Device>, opts: &EarthView) -> Result<EarthTextures> {
    let assets = Path::new(ASSETS);
    let heights = texture::load_luma8(&assets.join("earth-topology.png"))?;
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
    let colour = texture::load_rgba8(&assets.join("earth-blue-marble.jpg"))?;
    // Colour photographs are sRGB-encoded: the sampler converts to linear light for lighting,
    // and the mips are averaged in linear light too (sRGB codes averaged directly darken
    // every coastline).
    let (colour, ms_c) =
        upload_with_mips(device, "earth colour", &colour, vk::Format::R8G8B8A8_SRGB, FilterMode::Srgb, readable)?;
    let water = texture::load_rgba8(&assets.join("earth-water.png"))?;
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

/// One of Task #6's sphere draws with its look (grey albedo, ambient light, colour format):
/// made once, then drawn from any view into any target. The headless renders below draw it
/// with the view it was made for; the window (`samples/task6_earth.rs`) updates its uniform
/// block every frame with the view of the moment ([`EarthPass::update`]).
pub struct EarthPass {
    pass: SpherePass,
    albedo: f32,
    ambient: f32,
    /// The colour format the pass draws into.
    pub format: vk::Format,
    layout: VertexLayout,
    // The tessellation: fixed (stage a's coarse sphere) or chosen for the view (`None`).
    fixed_segments: Option<u32>,
    segments: u32,
}

impl EarthPass {
    /// Stage a's sphere of `segments` segments, lit per vertex (`per_vertex`) or per pixel,
    /// with grey `albedo` and `ambient` light, into `format`.
    pub fn diffuse(
        device: &Arc<Device>,
        opts: &EarthView,
        segments: u32,
        per_vertex: bool,
        (albedo, ambient, format): (f32, f32, vk::Format),
    ) -> Result<Self> {
        let layout = VertexLayout::POSITION_NORMAL;
        let mesh = SphereMesh::new(segments, layout)?;
        let shaders = if per_vertex {
            (shaders::EARTH_VERT_GOURAUD, shaders::EARTH_FRAG_GOURAUD)
        } else {
            (shaders::EARTH_VERT_LIT, shaders::EARTH_FRAG_LIT_VERTEX_NORMAL)
        };
        let name = if per_vertex { "per-vertex sphere" } else { "per-pixel sphere" };
        let globals = Globals::new(opts, albedo, ambient);
        let pass = SpherePass::new(device, name, &mesh, shaders, &[], None, &globals, format)?;
        Ok(EarthPass { pass, albedo, ambient, format, layout, fixed_segments: Some(segments), segments })
    }

    /// The normal-mapped Earth (`output`) in tangent frame `frame`, tessellated for `opts`.
    pub fn stage(
        device: &Arc<Device>,
        opts: &EarthView,
        textures: &EarthTextures,
        frame: TangentFrame,
        output: Output,
    ) -> Result<Self> {
        let (vert, frag, layout) = shaders_for(frame, output);
        let segments = opts.earth_segments()?;
        let mesh = SphereMesh::new(segments, layout)?;
        let (srgb, normals) = (vk::Format::R8G8B8A8_SRGB, &textures.normal_map_image);
        let (format, (albedo, ambient), images) = match output {
            Output::Relief => (srgb, (0.8, 0.02), vec![normals]),
            Output::Earth => (srgb, (1.0, 0.02), vec![normals, &textures.colour, &textures.water]),
            Output::Normals => (vk::Format::R32G32B32A32_SFLOAT, (1.0, 0.0), vec![normals]),
        };
        let globals = Globals::new(opts, albedo, ambient);
        let name = format!("earth {output:?} {}", frame.name());
        // The normals measurement compares with a CPU truth that samples level 0 bilinearly, so
        // it must read exactly that; the pictures use trilinear (unless `--no-mipmaps`).
        let sampler = if output == Output::Normals || !opts.mipmaps { &textures.level0 } else { &textures.trilinear };
        let pass = SpherePass::new(device, &name, &mesh, (vert, frag), &images, Some(sampler), &globals, format)?;
        Ok(EarthPass { pass, albedo, ambient, format, layout, fixed_segments: None, segments })
    }

    /// Tessellates the Earth again if `opts` (a closer eye, a taller window) needs another
    /// segment count; stage a's coarse sphere keeps its own. The GPU must be idle.
    pub fn retessellate(&mut self, opts: &EarthView) -> Result<()> {
        let wanted = match self.fixed_segments {
            Some(n) => n,
            None => opts.earth_segments()?,
        };
        if wanted != self.segments {
            self.pass.set_mesh(&SphereMesh::new(wanted, self.layout)?)?;
            self.segments = wanted;
        }
        Ok(())
    }

    /// Records, outside a render pass, the uniform block for the view `opts` (camera, model
    /// rotation, sun; the aspect ratio from `opts.width` and `opts.height`).
    pub fn update(&self, cmd: vk::CommandBuffer, opts: &EarthView) {
        self.pass.update_uniforms(cmd, &Globals::new(opts, self.albedo, self.ambient));
    }

    /// Records the draw, inside a render pass of [`EarthPass::format`].
    pub fn draw(&self, cmd: vk::CommandBuffer) {
        self.pass.draw(cmd);
    }
}

/// Stage a's two spheres: per vertex (`per_vertex`) or per pixel, `segments` segments, into a
/// target of `format`. Grey albedo 1 and no ambient in a float target give the diffuse term
/// itself; returns the target (for readback) and the GPU milliseconds of each of `repeats`
/// frames.
pub fn render_diffuse(
    device: &Arc<Device>,
    opts: &EarthView,
    segments: u32,
    per_vertex: bool,
    look: (f32, f32, vk::Format),
    repeats: usize,
) -> Result<(OffscreenTarget, Vec<f64>)> {
    let pass = EarthPass::diffuse(device, opts, segments, per_vertex, look)?;
    let name = if per_vertex { "per-vertex sphere" } else { "per-pixel sphere" };
    let target = OffscreenTarget::new(device, name, opts.width, opts.height, look.2, false)?;
    let times = (0..repeats.max(1)).map(|_| pass.pass.render(&target, name)).collect::<Result<Vec<f64>>>()?;
    Ok((target, times))
}

/// Stage a's look: albedo 0.8 (a light grey) and a faint ambient so the night side is not
/// pure black, in sRGB.
pub const STAGE_A_LOOK: (f32, f32, vk::Format) = (0.8, 0.02, vk::Format::R8G8B8A8_SRGB);

/// Stage a: per-vertex (left) and per-pixel (right) diffuse lighting of the coarse sphere.
pub fn render_stage_a(device: &Arc<Device>, opts: &EarthView) -> Result<image::RgbaImage> {
    let (left, _) = render_diffuse(device, opts, opts.lighting_segments, true, STAGE_A_LOOK, 1)?;
    let (right, _) = render_diffuse(device, opts, opts.lighting_segments, false, STAGE_A_LOOK, 1)?;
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
    opts: &EarthView,
    textures: &EarthTextures,
    frame: TangentFrame,
    output: Output,
    repeats: usize,
) -> Result<(OffscreenTarget, Vec<f64>)> {
    let pass = EarthPass::stage(device, opts, textures, frame, output)?;
    let name = format!("earth {output:?} {}", frame.name());
    let target = OffscreenTarget::new(device, &name, opts.width, opts.height, pass.format, false)?;
    let times = (0..repeats.max(1)).map(|_| pass.pass.render(&target, &name)).collect::<Result<Vec<f64>>>()?;
    Ok((target, times))
}

/// Stage b (relief) or c (Earth) as an image.
pub fn render_stage(
    device: &Arc<Device>,
    opts: &EarthView,
    textures: &EarthTextures,
    output: Output,
) -> Result<image::RgbaImage> {
    render_earth_sphere(device, opts, textures, opts.frame, output, 1)?.0.read_rgba8()
}

/// The world-space normals the GPU computes with `frame` (RGBA32F; alpha 1 where the sphere
/// covers the pixel) and the GPU milliseconds of each of `repeats` frames.
pub fn render_normals(
    device: &Arc<Device>,
    opts: &EarthView,
    textures: &EarthTextures,
    frame: TangentFrame,
    repeats: usize,
) -> Result<(Vec<f32>, Vec<f64>)> {
    let (target, times) = render_earth_sphere(device, opts, textures, frame, Output::Normals, repeats)?;
    Ok((target.read_f32()?, times))
}
