//! Task #6's scene (Задача #6): the Earth drawn with a normal map, in the slide's three steps
//! (slides Part 2, "Normal mapping" [Модуляция нормалей]). `samples/task6_earth.rs` runs it
//! and explains it; the normal-mapping report and the tests measure it.
//!
//! - Stage a ([`render_stage_a`]): one directional light, diffuse only, on a coarse sphere,
//!   per vertex against per pixel.
//! - Stage b ([`Output::Relief`]): the normal from the normal map (made from the height map
//!   by [`crate::shading::normal_map`] with a slope [`Stencil`]) in a tangent frame
//!   ([`TangentFrame`]), grey: the relief alone.
//! - Stage c ([`Output::Earth`]): the Blue Marble colour on top, a highlight on the oceans
//!   (and on land too with [`EarthView::land_specular`], the report's glossy-land variant).
//!
//! The shaders are `shaders-glsl/earth.vert` and `earth.frag`, one variant per output, frame
//! and normal-map mip scheme ([`NormalMips`], `shaders_for`); every texture has a full mip
//! chain built on the CPU.

use std::path::Path;
use std::sync::Arc;

use ash::vk;
use glam::{DMat3, DVec3, Mat4, Vec3};

use crate::error::{Error, Result};
use crate::geometry::camera::Camera;
use crate::geometry::sphere::{self, SphereMesh, VertexLayout};
use crate::measure::normal_truth::SphereView;
use crate::scenes::sphere_pass::SpherePass;
use crate::shading::normal_map::{self, HeightMap, NormalMap, Relief};
use crate::shading::normal_mips::{LeanChains, NormalMips};
use crate::shading::stencil::Stencil;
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
    /// How the normal map's slopes are estimated from the heights: five_point (default,
    /// isotropic), wide_k (before issue 13), nearest_k, matched or scharr.
    #[cfg_attr(feature = "cli", arg(long, value_enum, default_value_t = EarthView::DEFAULT.stencil))]
    pub stencil: Stencil,
    /// What the normal map's mip levels keep of the relief: toksvig (default), renormalize
    /// (before issue 13) or lean.
    #[cfg_attr(feature = "cli", arg(long = "normal-mips", value_enum, default_value_t = EarthView::DEFAULT.normal_mips))]
    pub normal_mips: NormalMips,
    /// Strength of the sun's highlight on land (0 = matte land, the default; the mip report's
    /// glossy-land variant sets it, so the highlight meets the relief).
    #[cfg_attr(feature = "cli", arg(long, default_value_t = EarthView::DEFAULT.land_specular))]
    pub land_specular: f32,
    /// Upload the colour map and the water mask from their level 0 whatever the view needs
    /// (by default levels finer than any pixel reads are left out; see `top_level`).
    #[cfg_attr(feature = "cli", arg(long))]
    pub full_resolution: bool,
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
        stencil: Stencil::DEFAULT,
        normal_mips: NormalMips::DEFAULT,
        land_specular: 0.0,
        full_resolution: false,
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

    /// Stage a's view: its sphere has no texture, so only the angle between the sun and the
    /// view matters. The view is turned to look at a point 95° from the sub-solar point, so
    /// the terminator (90° from it) crosses the disc a little left of its centre: the lit and
    /// the dark side both show, and the border between them is where per-vertex lighting
    /// goes wrong.
    pub fn stage_a(&self) -> EarthView {
        EarthView { view_lat: self.sun_lat.clamp(-60.0, 60.0), view_lon: self.sun_lon + 95.0, ..self.clone() }
    }

    /// World-space direction towards the sun: the sub-solar point, turned with the Earth.
    pub fn light(&self) -> DVec3 {
        self.model() * sphere::lat_lon_to_dir(self.sun_lat.to_radians(), self.sun_lon.to_radians())
    }

    /// The sub-solar point (degrees) whose mirror reflection on the smooth sphere at (`lat`,
    /// `lon`) (degrees) reaches the eye, L = 2(N·V)N − V there: where to put the sun so the
    /// highlight lands on a given place.
    pub fn sun_for_glint(&self, lat: f64, lon: f64) -> (f64, f64) {
        let model = self.model();
        let n = model * sphere::lat_lon_to_dir(lat.to_radians(), lon.to_radians());
        let v = (DVec3::new(0.0, 0.0, self.distance) - n).normalize();
        let l = 2.0 * n.dot(v) * n - v;
        let (slat, slon) = sphere::dir_to_lat_lon(model.transpose() * l);
        (slat.to_degrees(), slon.to_degrees())
    }

    /// The three views the normal-map mip schemes are measured in (`report_normal_mips` and
    /// Task #6's tests), `size`×`size` pixels: a close view from 1.5 radii with a 90° field of
    /// view, Tibet and the Himalaya near the top limb at grazing angles; the default view;
    /// and twice as far. Land is glossy (`land_specular` 0.5) and the sun is placed so its
    /// highlight falls on the Himalaya (30° N, 86° E), where specular meets relief.
    pub fn mip_views(size: u32) -> [(&'static str, EarthView); 3] {
        let base = EarthView { width: size, height: size, land_specular: 0.5, ..EarthView::DEFAULT };
        let close = EarthView { distance: 1.5, fov: 90.0, view_lat: 5.0, view_lon: 85.0, ..base.clone() };
        let far = EarthView { distance: 2.0 * base.distance, ..base.clone() };
        [("limb", close), ("default", base), ("far", far)].map(|(name, mut v)| {
            (v.sun_lat, v.sun_lon) = v.sun_for_glint(30.0, 86.0);
            (name, v)
        })
    }

    /// The radius of the Earth's disc in pixels.
    pub fn disc_radius_px(&self) -> f64 {
        sphere::projected_radius_px(1.0, self.distance, self.fov.to_radians(), f64::from(self.height))
    }

    /// Whether pixel (`x`, `y`) lies inside the Earth's disc, at least `margin` pixels from
    /// its silhouette (the camera looks at the centre, so the disc is centred in the image).
    pub fn in_disc(&self, x: u32, y: u32, margin: f64) -> bool {
        let r = self.disc_radius_px();
        let (dx, dy) =
            (f64::from(x) + 0.5 - f64::from(self.width) / 2.0, f64::from(y) + 0.5 - f64::from(self.height) / 2.0);
        dx.hypot(dy) < r - margin
    }

    /// The fewest texels of a `tex_width`×`tex_height` equirectangular texture that one pixel
    /// of this view covers, anywhere on the disc, as the GPU measures it to choose a mip level.
    ///
    /// For every fourth pixel (in x and y) the rays through it and its right and lower
    /// neighbours hit the sphere at three texture coordinates; the differences, in texels, are
    /// the derivatives (∂u/∂x, ∂v/∂x) and (∂u/∂y, ∂v/∂y). Vulkan lets a GPU approximate the
    /// footprint ρ = max(|∂(u,v)/∂x|, |∂(u,v)/∂y|) by anything from max(|∂u/∂x|, |∂v/∂x|, …)
    /// up, so that lower bound is what is taken, and its minimum over the disc is returned. The
    /// smallest footprint is near the disc's centre, the point nearest the eye and facing it;
    /// at the default view (800 px, 2.4 radii, 50°) one pixel there spans
    /// (2.4 − 1)·2·tan 25° / 800 = 0.00163 radians of arc, and the 4096×2048 colour map has
    /// 2048/π = 652 texels per radian north-south and 4096/(2π·cos 18°) = 686 east-west: about
    /// 1.1 texels per pixel.
    pub fn min_texels_per_pixel(&self, tex_width: u32, tex_height: u32) -> f64 {
        let (camera, to_local) = (self.camera(), self.model().transpose());
        let uv = |x: f64, y: f64| {
            let (origin, dir) = camera.pixel_ray(x, y, self.width, self.height);
            sphere::ray_unit_sphere(to_local * origin, to_local * dir).map(sphere::dir_to_uv)
        };
        let (tw, th) = (f64::from(tex_width), f64::from(tex_height));
        // u wraps at the date line: a difference of 0.99 is really −0.01.
        let du = |a: f64, b: f64| {
            let d = b - a;
            (d - d.round()) * tw
        };
        let mut fewest = f64::INFINITY;
        for y in (0..self.height).step_by(4) {
            for x in (0..self.width).step_by(4) {
                let (px, py) = (f64::from(x) + 0.5, f64::from(y) + 0.5);
                let (Some(c), Some(r), Some(d)) = (uv(px, py), uv(px + 1.0, py), uv(px, py + 1.0)) else { continue };
                let along_x = du(c.0, r.0).abs().max(((r.1 - c.1) * th).abs());
                let along_y = du(c.0, d.0).abs().max(((d.1 - c.1) * th).abs());
                fewest = fewest.min(along_x.max(along_y));
            }
        }
        fewest
    }

    /// The first mip level of a `tex_width`×`tex_height` texture this view reads: the largest
    /// l with 2^l texels per pixel everywhere, less 5 % (the GPU keeps the level of detail to
    /// `mipmapPrecisionBits` fractional bits, 4 on lavapipe: steps of 2^(1/16) = 1.044). The
    /// levels above it are never sampled, so they need not be uploaded: at the default 800 px
    /// the minimum is 1.1 texels per pixel of the colour map and level 0 stays; at 400 px it is
    /// about 2.2 and the chain starts at level 1 (2048×1024, a quarter of the memory). Always 0
    /// with `--no-mipmaps` (which reads level 0) and `--full-resolution`.
    pub fn top_level(&self, tex_width: u32, tex_height: u32) -> u32 {
        if !self.mipmaps || self.full_resolution {
            return 0;
        }
        let fewest = self.min_texels_per_pixel(tex_width, tex_height) / 1.05;
        let levels = crate::texture::mip_chain::level_count(tex_width, tex_height, 1);
        if fewest >= 1.0 {
            (fewest.log2().floor() as u32).min(levels - 1)
        } else {
            0
        }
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
    /// Land specular strength, three unused floats (std140 pads to a vec4 anyway).
    surface: [f32; 4],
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
            surface: [opts.land_specular, 0.0, 0.0, 0.0],
        }
    }
}

/// The normal map (generated here from the height map) and the Earth textures on the GPU,
/// each with its full mip chain.
pub struct EarthTextures {
    /// The tangent-space normal map, encoded to 8 bits: exactly what the GPU samples at mip
    /// level 0. (The unit vectors it was made from, 12 bytes a texel, are not kept.)
    pub normal_map_rgba: image::RgbaImage,
    /// The normal map's mean blue (see [`NormalMap::mean_blue`]).
    pub mean_blue: f64,
    /// Milliseconds spent building the three mip chains and uploading them (not counting
    /// file decoding).
    pub mip_ms: f64,
    /// The colour map's first uploaded level ([`EarthView::top_level`]): the image's level 0
    /// is level `colour_top_level` of the 4096×2048 original.
    pub colour_top_level: u32,
    /// The water mask's first uploaded level.
    pub water_top_level: u32,
    /// The normal map on the GPU (`R8G8B8A8_UNORM`, full mip chain).
    pub normal_map_image: Arc<Image>,
    /// The Blue Marble colour (`R8G8B8A8_SRGB`, its mip chain from `colour_top_level`).
    pub colour: Arc<Image>,
    /// The water mask, 1 on the oceans (`R8_UNORM`, its mip chain from `water_top_level`).
    pub water: Arc<Image>,
    /// LEAN mapping's moment textures ((B.x, B.y, M.xx, M.yy) and M.xy, half floats, full mip
    /// chains), made only when the view asks for [`NormalMips::Lean`].
    pub lean: Option<[Arc<Image>; 2]>,
    /// Trilinear: what the stage images use.
    trilinear: Arc<Sampler>,
    /// Bilinear on level 0 only: what the accuracy measurement (and `--no-mipmaps`) uses.
    level0: Arc<Sampler>,
}

/// Loads the height map, builds the normal map with `opts.exaggeration` and `opts.stencil`
/// and uploads it with the colour texture and the water mask, each with its mip chain (and
/// LEAN's moment textures if `opts.normal_mips` is [`NormalMips::Lean`]).
///
/// Memory: one texture at a time, each decoded, uploaded with [`texture::upload_streamed`]
/// (its levels made and sent a few rows at a time, never a whole level in `f32`) and its
/// decoded pixels freed before the next file is read. The colour map and the mask start at
/// the first level the view reads ([`EarthView::top_level`]); the normal map is always whole,
/// as the accuracy measurements sample its level 0.
pub fn load_textures(device: &Arc<Device>, opts: &EarthView) -> Result<EarthTextures> {
    let assets = Path::new(ASSETS);
    // Each texture gets its mip chain, built on the CPU by the exact area filter in the mode
    // that suits its contents; level 0 goes up exactly as given. TRANSFER_SRC as well as
    // SAMPLED, so the tests can read each level back and compare it with the CPU's chain.
    let readable = vk::ImageUsageFlags::TRANSFER_SRC;

    let (normal_map_rgba, mean_blue) = {
        let grey = texture::load_luma8(&assets.join("earth-topology.png"))?;
        let heights = HeightMap::from_gray8(&grey, normal_map::EARTH_TOPOLOGY_METRES_PER_LEVEL)?;
        drop(grey);
        let relief = Relief { exaggeration: opts.exaggeration, ..Relief::default() };
        let map = NormalMap::from_height_map_with(&heights, &relief, opts.stencil)?;
        (map.to_rgba8(), map.mean_blue())
    };
    // Normal maps are data: UNORM. An sRGB format would "linearise" the numbers on read. Its
    // mips average the vectors and renormalise them (a plain average would shorten them), and
    // keep the average's length in alpha for Toksvig's scheme.
    let (normal_map_image, ms_n) = upload_with_mips(
        device,
        "earth normal map",
        &normal_map_rgba,
        vk::Format::R8G8B8A8_UNORM,
        FilterMode::NormalMap,
        readable,
    )?;

    // Colour photographs are sRGB-encoded: the sampler converts to linear light for lighting,
    // and the mips are averaged in linear light too (sRGB codes averaged directly darken
    // every coastline). The JPEG decodes to RGB (3 bytes a texel); each row gains its alpha
    // on the way to the GPU.
    let colour = texture::load_rgb8(&assets.join("earth-blue-marble.jpg"))?;
    let colour_top_level = opts.top_level(colour.width(), colour.height());
    let (colour_image, ms_c) = texture::upload_streamed(
        device,
        "earth colour",
        colour.dimensions(),
        |y, out| rgb_row_to_rgba(&colour, y, out),
        (vk::Format::R8G8B8A8_SRGB, FilterMode::Srgb, colour_top_level),
        readable,
    )?;
    drop(colour);

    // A mask is linear data: its mips are plain averages, so a coastal texel of a small mip
    // is partly water, and the highlight fades out instead of flickering. One channel is all
    // it holds (the file is grey stored as RGB): R8_UNORM, a quarter of RGBA.
    let water = texture::load_rgb8(&assets.join("earth-water.png"))?;
    let water_top_level = opts.top_level(water.width(), water.height());
    let (water_image, ms_w) = texture::upload_streamed(
        device,
        "earth water mask",
        water.dimensions(),
        |y, out| rgb_row_to_rgba(&water, y, out),
        (vk::Format::R8_UNORM, FilterMode::Unorm, water_top_level),
        readable,
    )?;
    drop(water);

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
    let lean = if opts.normal_mips == NormalMips::Lean {
        let chains = LeanChains::build(&normal_map_rgba)?;
        let size = chains.extent;
        Some([
            texture::upload_levels(
                device,
                "earth LEAN moments",
                &chains.moments,
                size,
                vk::Format::R16G16B16A16_SFLOAT,
            )?,
            texture::upload_levels(device, "earth LEAN cross moment", &chains.cross, size, vk::Format::R16_SFLOAT)?,
        ])
    } else {
        None
    };
    Ok(EarthTextures {
        normal_map_rgba,
        mean_blue,
        mip_ms: ms_n + ms_c + ms_w,
        colour_top_level,
        water_top_level,
        normal_map_image,
        colour: colour_image,
        water: water_image,
        lean,
        trilinear,
        level0,
    })
}

/// Appends row `y` of an RGB image as RGBA (alpha 255).
fn rgb_row_to_rgba(img: &image::RgbImage, y: u32, out: &mut Vec<u8>) {
    let w = img.width() as usize;
    for p in img.as_raw()[y as usize * 3 * w..][..3 * w].chunks_exact(3) {
        out.extend_from_slice(&[p[0], p[1], p[2], 255]);
    }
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

/// The vertex shader, fragment shader and vertex layout for `frame`, `output` and the
/// normal-map mip scheme `mips` (which [`Output::Normals`] ignores: it reads level 0 only).
/// Only the MikkTSpace variant carries a tangent per vertex.
fn shaders_for(
    frame: TangentFrame,
    output: Output,
    mips: NormalMips,
) -> (&'static [u32], &'static [u32], VertexLayout) {
    use shaders::*;
    use NormalMips as M;
    use TangentFrame as F;
    let frag = match (output, mips, frame) {
        (Output::Relief, M::Renormalize, F::Slide) => EARTH_FRAG_RELIEF_SLIDE,
        (Output::Relief, M::Renormalize, F::StableOnb) => EARTH_FRAG_RELIEF_STABLE_ONB,
        (Output::Relief, M::Renormalize, F::Analytic) => EARTH_FRAG_RELIEF_ANALYTIC,
        (Output::Relief, M::Renormalize, F::MikkTSpace) => EARTH_FRAG_RELIEF_MIKKTSPACE,
        (Output::Relief, M::Renormalize, F::Derivatives) => EARTH_FRAG_RELIEF_DERIVATIVES,
        (Output::Relief, M::Toksvig, F::Slide) => EARTH_FRAG_RELIEF_SLIDE_TOKSVIG,
        (Output::Relief, M::Toksvig, F::StableOnb) => EARTH_FRAG_RELIEF_STABLE_ONB_TOKSVIG,
        (Output::Relief, M::Toksvig, F::Analytic) => EARTH_FRAG_RELIEF_ANALYTIC_TOKSVIG,
        (Output::Relief, M::Toksvig, F::MikkTSpace) => EARTH_FRAG_RELIEF_MIKKTSPACE_TOKSVIG,
        (Output::Relief, M::Toksvig, F::Derivatives) => EARTH_FRAG_RELIEF_DERIVATIVES_TOKSVIG,
        (Output::Relief, M::Lean, F::Slide) => EARTH_FRAG_RELIEF_SLIDE_LEAN,
        (Output::Relief, M::Lean, F::StableOnb) => EARTH_FRAG_RELIEF_STABLE_ONB_LEAN,
        (Output::Relief, M::Lean, F::Analytic) => EARTH_FRAG_RELIEF_ANALYTIC_LEAN,
        (Output::Relief, M::Lean, F::MikkTSpace) => EARTH_FRAG_RELIEF_MIKKTSPACE_LEAN,
        (Output::Relief, M::Lean, F::Derivatives) => EARTH_FRAG_RELIEF_DERIVATIVES_LEAN,
        (Output::Earth, M::Renormalize, F::Slide) => EARTH_FRAG_EARTH_SLIDE,
        (Output::Earth, M::Renormalize, F::StableOnb) => EARTH_FRAG_EARTH_STABLE_ONB,
        (Output::Earth, M::Renormalize, F::Analytic) => EARTH_FRAG_EARTH_ANALYTIC,
        (Output::Earth, M::Renormalize, F::MikkTSpace) => EARTH_FRAG_EARTH_MIKKTSPACE,
        (Output::Earth, M::Renormalize, F::Derivatives) => EARTH_FRAG_EARTH_DERIVATIVES,
        (Output::Earth, M::Toksvig, F::Slide) => EARTH_FRAG_EARTH_SLIDE_TOKSVIG,
        (Output::Earth, M::Toksvig, F::StableOnb) => EARTH_FRAG_EARTH_STABLE_ONB_TOKSVIG,
        (Output::Earth, M::Toksvig, F::Analytic) => EARTH_FRAG_EARTH_ANALYTIC_TOKSVIG,
        (Output::Earth, M::Toksvig, F::MikkTSpace) => EARTH_FRAG_EARTH_MIKKTSPACE_TOKSVIG,
        (Output::Earth, M::Toksvig, F::Derivatives) => EARTH_FRAG_EARTH_DERIVATIVES_TOKSVIG,
        (Output::Earth, M::Lean, F::Slide) => EARTH_FRAG_EARTH_SLIDE_LEAN,
        (Output::Earth, M::Lean, F::StableOnb) => EARTH_FRAG_EARTH_STABLE_ONB_LEAN,
        (Output::Earth, M::Lean, F::Analytic) => EARTH_FRAG_EARTH_ANALYTIC_LEAN,
        (Output::Earth, M::Lean, F::MikkTSpace) => EARTH_FRAG_EARTH_MIKKTSPACE_LEAN,
        (Output::Earth, M::Lean, F::Derivatives) => EARTH_FRAG_EARTH_DERIVATIVES_LEAN,
        (Output::Normals, _, F::Slide) => EARTH_FRAG_NORMALS_SLIDE,
        (Output::Normals, _, F::StableOnb) => EARTH_FRAG_NORMALS_STABLE_ONB,
        (Output::Normals, _, F::Analytic) => EARTH_FRAG_NORMALS_ANALYTIC,
        (Output::Normals, _, F::MikkTSpace) => EARTH_FRAG_NORMALS_MIKKTSPACE,
        (Output::Normals, _, F::Derivatives) => EARTH_FRAG_NORMALS_DERIVATIVES,
    };
    // The fragment shader needs the position for the view vector (stage c) and for the
    // derivative frame; the vertex shader passes it on only then.
    let position = output == Output::Earth || frame == F::Derivatives;
    let vert = match (frame, position) {
        (F::MikkTSpace, false) => EARTH_VERT_MIKKTSPACE,
        (F::MikkTSpace, true) => EARTH_VERT_MIKKTSPACE_POSITION,
        (_, false) => EARTH_VERT_UV,
        (_, true) => EARTH_VERT_UV_POSITION,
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
        let (vert, frag, layout) = shaders_for(frame, output, opts.normal_mips);
        let segments = opts.earth_segments()?;
        let mesh = SphereMesh::new(segments, layout)?;
        let (srgb, normals) = (vk::Format::R8G8B8A8_SRGB, &textures.normal_map_image);
        let (format, (albedo, ambient), mut images) = match output {
            Output::Relief => (srgb, (0.8, 0.02), vec![normals]),
            Output::Earth => (srgb, (1.0, 0.02), vec![normals, &textures.colour, &textures.water]),
            Output::Normals => (vk::Format::R32G32B32A32_SFLOAT, (1.0, 0.0), vec![normals]),
        };
        // `--no-mipmaps` samples level 0 only: the colour map and the mask must have theirs.
        if output == Output::Earth && !opts.mipmaps && (textures.colour_top_level != 0 || textures.water_top_level != 0)
        {
            return Err(Error::invalid(
                "Earth without mipmaps",
                "the textures were loaded without their level 0; load them with mipmaps = false or full_resolution = true",
            ));
        }
        // LEAN's moments follow the other textures (earth.frag's bindings say where).
        if opts.normal_mips == NormalMips::Lean && output != Output::Normals {
            let lean = textures.lean.as_ref().ok_or_else(|| {
                Error::invalid(
                    "LEAN mapping",
                    "the textures were loaded without LEAN's moments: load them with normal_mips = lean",
                )
            })?;
            images.extend(lean.iter());
        }
        let globals = Globals::new(opts, albedo, ambient);
        let name = format!("earth {output:?} {} {}", frame.name(), opts.normal_mips.name());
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

/// Stage a: per-vertex (left) and per-pixel (right) diffuse lighting of the coarse sphere,
/// seen from [`EarthView::stage_a`] (the terminator across the disc).
pub fn render_stage_a(device: &Arc<Device>, opts: &EarthView) -> Result<image::RgbaImage> {
    let opts = &opts.stage_a();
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
    let name = format!("earth {output:?} {} {}", frame.name(), opts.normal_mips.name());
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

/// The supersampled reference of `output` in `opts`'s view: rendered `factor` times larger in
/// both directions from level 0 only (bilinear, no mips) on the same mesh, then each
/// `factor`×`factor` block averaged in linear light. `factor²` samples per pixel, each
/// covering less than a texel wherever a pixel covers fewer than `factor` texels, and nothing
/// owed to the mip chains: the truth every mip scheme is measured against, each with its own
/// shading (`opts.normal_mips`; at level 0 renormalised and Toksvig shade alike).
pub fn render_supersampled(
    device: &Arc<Device>,
    opts: &EarthView,
    textures: &EarthTextures,
    output: Output,
    factor: u32,
) -> Result<image::RgbaImage> {
    if textures.colour_top_level != 0 || textures.water_top_level != 0 {
        return Err(Error::invalid(
            "supersampled Earth",
            "the textures were loaded without their level 0; load them with full_resolution = true",
        ));
    }
    let big = EarthView {
        width: opts.width * factor,
        height: opts.height * factor,
        segments: Some(opts.earth_segments()?),
        mipmaps: false,
        ..opts.clone()
    };
    let img = render_stage(device, &big, textures, output)?;
    texture::mip_chain::box_downsample_srgb(&img, factor)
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

#[cfg(test)]
mod tests {
    use super::*;

    /// The arithmetic of `top_level` (issue 12): at the default view one pixel spans about 1.1
    /// colour texels where the disc is nearest, so level 0 stays; at 400 px about 2.2, and the
    /// chain starts at level 1.
    #[test]
    fn the_view_decides_the_first_level() {
        let at = |size: u32| EarthView { width: size, height: size, ..EarthView::DEFAULT };
        // The centre, by hand: (d − 1)·2·tan(fov/2)/height radians of arc per pixel, times
        // 4096/(2π cos 18°) colour texels per radian east-west.
        let centre =
            1.4 * 2.0 * 25f64.to_radians().tan() / 800.0 * 4096.0 / (std::f64::consts::TAU * 18f64.to_radians().cos());
        let fewest = at(800).min_texels_per_pixel(4096, 2048);
        eprintln!("800 px: {fewest:.3} colour texels per pixel at the least (centre by hand {centre:.3})");
        assert!((centre - 1.119).abs() < 0.005 && fewest <= centre && fewest > 0.9 * centre, "{fewest} vs {centre}");
        assert_eq!(at(800).top_level(4096, 2048), 0);
        let fewest = at(400).min_texels_per_pixel(4096, 2048);
        assert!(fewest > 2.1 && fewest < 2.3, "400 px: {fewest}");
        assert_eq!(at(400).top_level(4096, 2048), 1);
        // The water mask (1600×800) is magnified at both sizes: its level 0 stays.
        assert_eq!(at(400).top_level(1600, 800), 0);
        // Without mipmaps (level 0 is what is sampled) or on request, nothing is left out.
        assert_eq!(EarthView { mipmaps: false, ..at(100) }.top_level(4096, 2048), 0);
        assert_eq!(EarthView { full_resolution: true, ..at(100) }.top_level(4096, 2048), 0);
    }
}
